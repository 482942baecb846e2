#include "relmc/engine/result_statistics.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

namespace relmc {

table_statistics::table_statistics(std::span<const column_def> columns, int precision_bits)
    : columns_(columns), acc_(columns.size(), scalar_accumulator(precision_bits))
{
}

void table_statistics::add_row(const void* row, std::int32_t status)
{
    if (status != sample_status_ok) {
        ++excluded_;
        return;
    }
    for (std::size_t i = 0; i < columns_.size(); ++i) {
        if (columns_[i].type != column_def::kind::f64) continue;
        double v;
        std::memcpy(&v, static_cast<const char*>(row) + columns_[i].offset, sizeof v);
        acc_[i].add(v);
    }
}

void table_statistics::merge(const table_statistics& other)
{
    if (other.acc_.size() != acc_.size())
        throw std::invalid_argument("table_statistics::merge: " + std::to_string(other.acc_.size()) + " columns into " +
                                    std::to_string(acc_.size()));
    for (std::size_t i = 0; i < acc_.size(); ++i) acc_[i].merge(other.acc_[i]);
    excluded_ += other.excluded_;
}

bool table_statistics::operator==(const table_statistics& other) const noexcept
{
    return excluded_ == other.excluded_ && acc_ == other.acc_;
}

void table_statistics::serialize(std::vector<std::uint64_t>& out) const
{
    out.push_back(acc_.size());
    out.push_back(excluded_);
    for (const auto& a : acc_) a.serialize(out);
}

table_statistics table_statistics::deserialize(std::span<const std::uint64_t>& in, std::span<const column_def> columns)
{
    if (in.size() < 2 || in[0] != columns.size())
        throw std::invalid_argument("table_statistics: stored column count does not match the table's " +
                                    std::to_string(columns.size()));
    table_statistics t;
    t.columns_ = columns;
    t.excluded_ = in[1];
    in = in.subspan(2);
    t.acc_.reserve(columns.size());
    for (std::size_t i = 0; i < columns.size(); ++i) t.acc_.push_back(scalar_accumulator::deserialize(in));
    return t;
}

result_statistics::result_statistics(std::size_t rules, std::size_t models, bool with_control, int precision_bits)
    : n_models(models), model(rules * models, table_statistics(model_sample_columns(), precision_bits)),
      truth(rules, table_statistics(truth_sample_columns(), precision_bits))
{
    if (with_control) control.assign(rules, table_statistics(control_sample_columns(), precision_bits));
}

namespace {
void merge_tables(std::vector<table_statistics>& into, const std::vector<table_statistics>& from, const char* what)
{
    if (into.size() != from.size())
        throw std::invalid_argument(std::string("result_statistics::merge: ") + what + " tables " +
                                    std::to_string(from.size()) + " into " + std::to_string(into.size()));
    for (std::size_t i = 0; i < into.size(); ++i) into[i].merge(from[i]);
}
} // namespace

void result_statistics::merge(const result_statistics& other)
{
    merge_tables(model, other.model, "model");
    merge_tables(truth, other.truth, "truth");
    merge_tables(control, other.control, "control");
}

void result_statistics::serialize(std::vector<std::uint64_t>& out) const
{
    out.push_back(truth.size());
    out.push_back(n_models);
    out.push_back(control.size());
    for (const auto& t : model) t.serialize(out);
    for (const auto& t : truth) t.serialize(out);
    for (const auto& t : control) t.serialize(out);
}

result_statistics result_statistics::deserialize(std::span<const std::uint64_t>& in, std::size_t rules,
                                                 std::size_t models, bool with_control, int precision_bits)
{
    if (in.size() < 3 || in[0] != rules || in[1] != models || in[2] != (with_control ? rules : 0))
        throw std::invalid_argument("result_statistics: stored shape does not match " + std::to_string(rules) +
                                    " rules x " + std::to_string(models) + " models");
    in = in.subspan(3);
    result_statistics s(0, models, false, precision_bits);
    for (std::size_t i = 0; i < rules * models; ++i)
        s.model.push_back(table_statistics::deserialize(in, model_sample_columns()));
    for (std::size_t r = 0; r < rules; ++r)
        s.truth.push_back(table_statistics::deserialize(in, truth_sample_columns()));
    if (with_control)
        for (std::size_t r = 0; r < rules; ++r)
            s.control.push_back(table_statistics::deserialize(in, control_sample_columns()));
    return s;
}

} // namespace relmc
