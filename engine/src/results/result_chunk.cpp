// The result file's layout and one chunk of results in memory (result_file.hpp): the partition of the samples
// into chunks, the layout's checks, and chunk_data's row tables, time-series statistics and trajectory arrays.
#include "relmc/engine/results/result_file.hpp"

#include "results/result_file_format.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace relmc {

using namespace result_format;

// ---------------------------------------------------------------------------------------------------------
// result_layout

std::uint64_t result_layout::n_chunks() const noexcept
{
    return chunk_size == 0 ? 0 : (n_samples + chunk_size - 1) / chunk_size;
}

std::uint64_t result_layout::chunk_length(std::uint64_t c) const noexcept
{
    const std::uint64_t first = chunk_first(c);
    return first >= n_samples ? 0 : std::min(chunk_size, n_samples - first);
}

result_layout::trajectory_rows result_layout::chunk_trajectory_rows(std::uint64_t c) const noexcept
{
    const auto lo = std::lower_bound(trajectory_samples.begin(), trajectory_samples.end(), chunk_first(c));
    const auto hi = std::lower_bound(lo, trajectory_samples.end(), chunk_first(c) + chunk_length(c));
    return {static_cast<std::uint64_t>(lo - trajectory_samples.begin()), static_cast<std::uint64_t>(hi - lo)};
}

void result_layout::validate() const
{
    auto fail = [](const std::string& m) { throw std::invalid_argument("result layout: " + m); };
    if (rules.empty()) fail("no initialization rules");
    if (models.empty()) fail("no models");
    auto check_names = [&](const std::vector<std::string>& v, const char* what) {
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (!valid_name(v[i])) fail(std::string(what) + " name '" + v[i] + "' is not a valid group name");
            for (std::size_t j = 0; j < i; ++j)
                if (v[i] == v[j]) fail(std::string(what) + " '" + v[i] + "' listed twice");
        }
    };
    check_names(rules, "rule");
    check_names(models, "model");
    for (const auto& m : models)
        if (m == reserved_truth) fail("model name 'truth' is reserved for the truth table");
    if (time.empty()) fail("empty time grid");
    for (std::size_t k = 0; k < time.size(); ++k) {
        if (!std::isfinite(time[k])) fail("time[" + std::to_string(k) + "] is not finite");
        if (k > 0 && !(time[k] > time[k - 1])) fail("time grid not strictly increasing at index " + std::to_string(k));
    }
    if (time_units.empty()) fail("time_units empty");
    if (n_samples == 0) fail("n_samples = 0");
    if (chunk_size == 0) fail("chunk_size = 0");
    for (std::size_t j = 0; j < trajectory_samples.size(); ++j)
        if (trajectory_samples[j] >= n_samples || (j > 0 && trajectory_samples[j] <= trajectory_samples[j - 1]))
            fail("trajectory_samples not strictly increasing sample indices below n_samples at " + std::to_string(j));
    if (sweep_points == 0 || n_samples % sweep_points != 0) fail("n_samples is not a multiple of sweep_points");
    std::vector<std::string> mnames;
    for (const auto& m : time_metrics) {
        mnames.push_back(m.name);
        if (m.units.empty()) fail("time metric '" + m.name + "' has no units");
    }
    check_names(mnames, "time metric");
    if (precision_bits < 0 || precision_bits > quantile_sketch::max_precision_bits)
        fail("precision_bits = " + std::to_string(precision_bits));
    if (control_slots > 0 && control_revolutions == 0) fail("control without revolution windows");
}

// ---------------------------------------------------------------------------------------------------------
// chunk_data

chunk_data::chunk_data(const result_layout& l, std::uint64_t chunk_index)
    : n_rules_(l.rules.size()), n_models_(l.models.size()), n_metrics_(l.time_metrics.size()), n_times_(l.time.size()),
      index_(chunk_index), first_(l.chunk_first(chunk_index)), size_(l.chunk_length(chunk_index)),
      precision_bits_(l.precision_bits), n_groups_(l.sweep_points), groups_(l.groups()),
      table_stats_(l.rules.size(), l.models.size(), l.control_slots > 0, l.precision_bits)
{
    if (chunk_index >= l.n_chunks())
        throw std::out_of_range("chunk index " + std::to_string(chunk_index) + " >= " + std::to_string(l.n_chunks()));
    const result_layout::trajectory_rows kept = l.chunk_trajectory_rows(chunk_index);
    n_traj_ = kept.count;
    traj_row_ = kept.first;
    const auto kept_first = l.trajectory_samples.begin() + static_cast<std::ptrdiff_t>(kept.first);
    traj_samples_.assign(kept_first, kept_first + static_cast<std::ptrdiff_t>(kept.count));
    input_rows_.assign(size_, nan_row<sample_input_row>(sample_input_columns()));
    for (std::uint64_t i = 0; i < size_; ++i) input_rows_[i].sample_index = first_ + i;
    model_rows_.resize(n_rules_ * n_models_ * size_);
    truth_rows_.resize(n_rules_ * size_);
    for (std::size_t p = 0; p < n_rules_ * n_models_; ++p)
        for (std::uint64_t i = 0; i < size_; ++i) model_rows_[p * size_ + i].sample_index = first_ + i;
    for (std::size_t r = 0; r < n_rules_; ++r)
        for (std::uint64_t i = 0; i < size_; ++i) truth_rows_[r * size_ + i].sample_index = first_ + i;
    stats_.resize(n_rules_ * n_models_ * n_metrics_);
    traj_t_.assign(n_rules_ * n_traj_ * n_times_, nan_v);
    traj_r_.assign(n_rules_ * (1 + n_models_) * n_traj_ * n_times_ * 3, nan_v);
    traj_v_.assign(traj_r_.size(), nan_v);
    if (l.control_slots > 0) {
        n_slots_ = l.control_slots;
        n_revs_ = l.control_revolutions;
        control_rows_.assign(n_rules_ * size_, nan_row<control_sample_row>(control_sample_columns()));
        maneuver_rows_.assign(n_rules_ * size_ * n_slots_, nan_row<control_maneuver_row>(control_maneuver_columns()));
        for (std::size_t r = 0; r < n_rules_; ++r)
            for (std::uint64_t i = 0; i < size_; ++i) {
                control_rows_[r * size_ + i].sample_index = first_ + i;
                for (std::uint64_t j = 0; j < n_slots_; ++j) {
                    control_maneuver_row& row = maneuver_rows_[(r * size_ + i) * n_slots_ + j];
                    row.sample_index = first_ + i;
                    row.maneuver = static_cast<std::int32_t>(j);
                    row.status = maneuver_status_none;
                }
            }
        rev_avg_.assign(n_rules_ * n_traj_ * n_revs_ * 3, nan_v);
    }
}

std::size_t chunk_data::trajectory_slot(std::uint64_t i) const
{
    const auto it = std::lower_bound(traj_samples_.begin(), traj_samples_.end(), i);
    if (it == traj_samples_.end() || *it != i)
        throw std::out_of_range("chunk " + std::to_string(index_) + ": sample " + std::to_string(i) +
                                " keeps no trajectory");
    return static_cast<std::size_t>(it - traj_samples_.begin());
}

std::span<control_sample_row> chunk_data::control_rows(std::size_t r)
{
    return n_slots_ ? std::span<control_sample_row>(control_rows_.data() + r * size_, size_)
                    : std::span<control_sample_row>{};
}
std::span<const control_sample_row> chunk_data::control_rows(std::size_t r) const
{
    return n_slots_ ? std::span<const control_sample_row>(control_rows_.data() + r * size_, size_)
                    : std::span<const control_sample_row>{};
}
std::span<control_maneuver_row> chunk_data::maneuver_rows(std::size_t r)
{
    return n_slots_ ? std::span<control_maneuver_row>(maneuver_rows_.data() + r * size_ * n_slots_, size_ * n_slots_)
                    : std::span<control_maneuver_row>{};
}
std::span<const control_maneuver_row> chunk_data::maneuver_rows(std::size_t r) const
{
    return n_slots_
               ? std::span<const control_maneuver_row>(maneuver_rows_.data() + r * size_ * n_slots_, size_ * n_slots_)
               : std::span<const control_maneuver_row>{};
}
std::span<double> chunk_data::revolution_averages(std::size_t r, std::size_t j)
{
    return n_slots_ ? std::span<double>(rev_avg_.data() + (r * n_traj_ + j) * n_revs_ * 3, n_revs_ * 3)
                    : std::span<double>{};
}
std::span<const double> chunk_data::revolution_averages(std::size_t r, std::size_t j) const
{
    return n_slots_ ? std::span<const double>(rev_avg_.data() + (r * n_traj_ + j) * n_revs_ * 3, n_revs_ * 3)
                    : std::span<const double>{};
}

result_statistics chunk_data::rows_statistics() const
{
    result_statistics s(n_rules_, n_models_, n_slots_ > 0, precision_bits_, groups_);
    for (std::size_t r = 0; r < n_rules_; ++r) {
        for (std::size_t m = 0; m < n_models_; ++m) s.of_model(r, m).add_rows(model_rows(r, m));
        s.truth[r].add_rows(truth_rows(r));
        if (n_slots_ > 0) s.control[r].add_rows(control_rows(r));
    }
    return s;
}

void chunk_data::summarize_rows()
{
    if (summarized_) return;
    table_stats_ = rows_statistics();
    summarized_ = true;
}

void chunk_data::set_statistics(result_statistics stats)
{
    table_stats_ = std::move(stats);
    summarized_ = true;
}

std::span<sample_input_row> chunk_data::input_rows()
{
    return input_rows_;
}
std::span<const sample_input_row> chunk_data::input_rows() const
{
    return input_rows_;
}
std::span<model_sample_row> chunk_data::model_rows(std::size_t r, std::size_t m)
{
    return {model_rows_.data() + (r * n_models_ + m) * size_, size_};
}
std::span<const model_sample_row> chunk_data::model_rows(std::size_t r, std::size_t m) const
{
    return {model_rows_.data() + (r * n_models_ + m) * size_, size_};
}
std::span<truth_sample_row> chunk_data::truth_rows(std::size_t r)
{
    return {truth_rows_.data() + r * size_, size_};
}
std::span<const truth_sample_row> chunk_data::truth_rows(std::size_t r) const
{
    return {truth_rows_.data() + r * size_, size_};
}
time_series_accumulator& chunk_data::time_stats(std::size_t r, std::size_t m, std::size_t k)
{
    time_series_accumulator& a = stats_.at((r * n_models_ + m) * n_metrics_ + k);
    if (a.size() == 0 && n_times_ > 0) a = time_series_accumulator(n_times_, precision_bits_, n_groups_);
    return a;
}
const time_series_accumulator& chunk_data::time_stats(std::size_t r, std::size_t m, std::size_t k) const
{
    return stats_.at((r * n_models_ + m) * n_metrics_ + k);
}
std::span<double> chunk_data::trajectory_t(std::size_t r, std::size_t j)
{
    return {traj_t_.data() + (r * n_traj_ + j) * n_times_, n_times_};
}
std::span<const double> chunk_data::trajectory_t(std::size_t r, std::size_t j) const
{
    return {traj_t_.data() + (r * n_traj_ + j) * n_times_, n_times_};
}
std::span<double> chunk_data::trajectory_r(std::size_t r, std::size_t s, std::size_t j)
{
    return {traj_r_.data() + ((r * (1 + n_models_) + s) * n_traj_ + j) * n_times_ * 3, n_times_ * 3};
}
std::span<const double> chunk_data::trajectory_r(std::size_t r, std::size_t s, std::size_t j) const
{
    return {traj_r_.data() + ((r * (1 + n_models_) + s) * n_traj_ + j) * n_times_ * 3, n_times_ * 3};
}
std::span<double> chunk_data::trajectory_v(std::size_t r, std::size_t s, std::size_t j)
{
    return {traj_v_.data() + ((r * (1 + n_models_) + s) * n_traj_ + j) * n_times_ * 3, n_times_ * 3};
}
std::span<const double> chunk_data::trajectory_v(std::size_t r, std::size_t s, std::size_t j) const
{
    return {traj_v_.data() + ((r * (1 + n_models_) + s) * n_traj_ + j) * n_times_ * 3, n_times_ * 3};
}
} // namespace relmc
