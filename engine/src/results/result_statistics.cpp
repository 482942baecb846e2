#include "relmc/engine/results/result_statistics.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

namespace relmc {

table_statistics::table_statistics(std::span<const column_def> columns, int precision_bits, sample_groups groups)
    : columns_(columns), precision_bits_(precision_bits), acc_(columns.size(), scalar_accumulator(precision_bits)),
      groups_(groups)
{
    if (groups_.count > 1) {
        group_acc_.resize(groups_.count);
        group_excluded_.assign(groups_.count, 0);
    }
}

void table_statistics::add_row(const void* row, std::int32_t status, std::uint64_t group)
{
    std::vector<scalar_accumulator>* in_group = nullptr;
    if (!group_acc_.empty()) {
        in_group = &group_acc_[group];
        if (in_group->empty()) in_group->assign(columns_.size(), scalar_accumulator(precision_bits_));
    }
    if (status != sample_status_ok) {
        ++excluded_;
        if (in_group != nullptr) ++group_excluded_[group];
        return;
    }
    for (std::size_t i = 0; i < columns_.size(); ++i) {
        if (columns_[i].type != column_def::kind::f64) continue;
        double v;
        std::memcpy(&v, static_cast<const char*>(row) + columns_[i].offset, sizeof v);
        acc_[i].add(v);
        if (in_group != nullptr) (*in_group)[i].add(v);
    }
}

scalar_accumulator table_statistics::group_column(std::uint64_t g, std::size_t i) const
{
    if (g >= groups_.count || i >= acc_.size())
        throw std::out_of_range("table_statistics::group_column: group or column out of range");
    if (group_acc_.empty()) return acc_[i];
    return group_acc_[g].empty() ? scalar_accumulator(precision_bits_) : group_acc_[g][i];
}

std::uint64_t table_statistics::group_excluded(std::uint64_t g) const
{
    if (g >= groups_.count) throw std::out_of_range("table_statistics::group_excluded: group out of range");
    return group_excluded_.empty() ? excluded_ : group_excluded_[g];
}

void table_statistics::merge(const table_statistics& other)
{
    if (other.acc_.size() != acc_.size() || !(other.groups_ == groups_))
        throw std::invalid_argument("table_statistics::merge: " + std::to_string(other.acc_.size()) + " columns, " +
                                    std::to_string(other.groups_.count) + " groups into " +
                                    std::to_string(acc_.size()) + ", " + std::to_string(groups_.count));
    for (std::size_t i = 0; i < acc_.size(); ++i) acc_[i].merge(other.acc_[i]);
    excluded_ += other.excluded_;
    for (std::size_t g = 0; g < group_acc_.size(); ++g) {
        group_excluded_[g] += other.group_excluded_[g];
        const auto& from = other.group_acc_[g];
        if (from.empty()) continue;
        auto& into = group_acc_[g];
        if (into.empty()) {
            into = from;
            continue;
        }
        for (std::size_t i = 0; i < into.size(); ++i) into[i].merge(from[i]);
    }
}

bool table_statistics::operator==(const table_statistics& other) const noexcept
{
    if (excluded_ != other.excluded_ || !(acc_ == other.acc_) || !(groups_ == other.groups_) ||
        group_excluded_ != other.group_excluded_)
        return false;
    const scalar_accumulator empty(precision_bits_);
    for (std::size_t g = 0; g < group_acc_.size(); ++g) {
        const auto& a = group_acc_[g];
        const auto& b = other.group_acc_[g];
        for (std::size_t i = 0; i < acc_.size(); ++i)
            if (!((a.empty() ? empty : a[i]) == (b.empty() ? empty : b[i]))) return false;
    }
    return true;
}

// Encoding: columns, excluded, the pooled accumulators; then G and per group (G > 1) its excluded count and a flag
// (1: its accumulators follow).
void table_statistics::serialize(std::vector<std::uint64_t>& out) const
{
    out.push_back(acc_.size());
    out.push_back(excluded_);
    for (const auto& a : acc_) a.serialize(out);
    out.push_back(group_acc_.size());
    for (std::size_t g = 0; g < group_acc_.size(); ++g) {
        out.push_back(group_excluded_[g]);
        out.push_back(group_acc_[g].empty() ? 0 : 1);
        for (const auto& a : group_acc_[g]) a.serialize(out);
    }
}

table_statistics table_statistics::deserialize(std::span<const std::uint64_t>& in, std::span<const column_def> columns,
                                               int precision_bits, sample_groups groups)
{
    if (in.size() < 2 || in[0] != columns.size())
        throw std::invalid_argument("table_statistics: stored column count does not match the table's " +
                                    std::to_string(columns.size()));
    table_statistics t(columns, precision_bits, groups);
    t.excluded_ = in[1];
    in = in.subspan(2);
    for (std::size_t i = 0; i < columns.size(); ++i) t.acc_[i] = scalar_accumulator::deserialize(in);
    if (in.empty() || in.front() != t.group_acc_.size())
        throw std::invalid_argument("table_statistics: stored group count does not match the layout's " +
                                    std::to_string(t.group_acc_.size()));
    in = in.subspan(1);
    for (std::size_t g = 0; g < t.group_acc_.size(); ++g) {
        if (in.size() < 2 || in[1] > 1) throw std::invalid_argument("table_statistics: malformed group header");
        t.group_excluded_[g] = in[0];
        const bool present = in[1] == 1;
        in = in.subspan(2);
        if (!present) continue;
        t.group_acc_[g].reserve(columns.size());
        for (std::size_t i = 0; i < columns.size(); ++i) t.group_acc_[g].push_back(scalar_accumulator::deserialize(in));
    }
    return t;
}

result_statistics::result_statistics(std::size_t rules, std::size_t models, bool with_control, int precision_bits,
                                     sample_groups groups)
    : n_models(models), model(rules * models, table_statistics(model_sample_columns(), precision_bits, groups)),
      truth(rules, table_statistics(truth_sample_columns(), precision_bits, groups))
{
    if (with_control) control.assign(rules, table_statistics(control_sample_columns(), precision_bits, groups));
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
                                                 std::size_t models, bool with_control, int precision_bits,
                                                 sample_groups groups)
{
    if (in.size() < 3 || in[0] != rules || in[1] != models || in[2] != (with_control ? rules : 0))
        throw std::invalid_argument("result_statistics: stored shape does not match " + std::to_string(rules) +
                                    " rules x " + std::to_string(models) + " models");
    in = in.subspan(3);
    result_statistics s(0, models, false, precision_bits, groups);
    for (std::size_t i = 0; i < rules * models; ++i)
        s.model.push_back(table_statistics::deserialize(in, model_sample_columns(), precision_bits, groups));
    for (std::size_t r = 0; r < rules; ++r)
        s.truth.push_back(table_statistics::deserialize(in, truth_sample_columns(), precision_bits, groups));
    if (with_control)
        for (std::size_t r = 0; r < rules; ++r)
            s.control.push_back(table_statistics::deserialize(in, control_sample_columns(), precision_bits, groups));
    return s;
}

} // namespace relmc
