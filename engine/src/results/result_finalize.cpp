// The end of a complete run (result_writer::finalize, result_file.hpp): the final checkpoint, the summary tables of
// the per-sample tables and the error-vs-time columns of the merged series. The columns' statistics and deflate run
// as OpenMP tasks on the run's threads while this thread writes the summary tables (HDF5 is called from this thread
// only): this is the serial end of a run, and the two overlap.
#include "relmc/engine/results/result_file.hpp"

#include "results/result_file_format.hpp"

#include "relmc/engine/results/chunk_filter.hpp"

#include <hdf5_hl.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace relmc {

using namespace result_format;

namespace {

void copy_fixed(char* dst, std::size_t n, const std::string& s)
{
    std::memset(dst, 0, n);
    std::memcpy(dst, s.data(), std::min(s.size(), n - 1));
}

// The values of a summary in summary_value_names order.
std::array<double, summary_value_names.size()> summary_values(const stat_summary& s)
{
    return {s.mean, s.rms, s.min, s.max, s.p1, s.p5, s.p25, s.p50, s.p75, s.p90, s.p95, s.p99};
}

summary_row make_summary_row(const column_def& col, const scalar_accumulator& acc, std::uint64_t excluded)
{
    summary_row r{};
    copy_fixed(r.column, sizeof r.column, col.name);
    copy_fixed(r.units, sizeof r.units, col.units);
    const auto s = acc.summary();
    r.count = s.count;
    r.nonfinite = acc.nonfinite_count();
    r.excluded = excluded;
    const auto v = summary_values(s);
    std::memcpy(&r.mean, v.data(), sizeof v);
    static_assert(offsetof(summary_row, p99) - offsetof(summary_row, mean) == sizeof v - sizeof(double));
    return r;
}

void write_summary_table(hid_t loc, const std::string& name, std::span<const column_def> cols,
                         const table_statistics& stats, int gzip)
{
    // The pooled table, then (with more than one sweep point) name + "_by_sweep_point": G rows per column, sweep
    // point fastest.
    std::vector<summary_row> rows;
    std::vector<sweep_summary_row> by_point;
    const sample_groups& groups = stats.groups();
    for (std::size_t i = 0; i < cols.size(); ++i) {
        if (cols[i].type != ck::f64) continue;
        rows.push_back(make_summary_row(cols[i], stats.column(i), stats.excluded()));
        if (groups.count > 1)
            for (std::uint64_t g = 0; g < groups.count; ++g)
                by_point.push_back({g, make_summary_row(cols[i], stats.group_column(g, i), stats.group_excluded(g))});
    }
    auto write_table = [&](const std::string& table, bool sweep, const void* data, hsize_t n) {
        h5::unlink_if_exists(loc, table);
        const auto types = summary_types(sweep);
        h5::dataset_options o;
        o.chunk = {std::max<hsize_t>(1, n)};
        o.gzip_level = gzip;
        h5::dataset ds = h5::create_dataset(loc, table, types.file.id(), std::span<const hsize_t>(&n, 1), {}, o);
        if (n > 0) h5::write_all(ds.id(), types.mem.id(), data);
        std::vector<std::string> units{"", "", "1", "1", "1"};
        if (sweep) units.insert(units.begin(), "1");
        units.resize(units.size() + summary_value_names.size(), "(units column)");
        h5::write_attribute_strings(ds.id(), "units", units);
        h5::write_attribute(ds.id(), "description",
                            std::string("statistics of each numeric column of `samples` over the rows with status 0") +
                                (sweep ? " of each sweep point (column sweep_point: row of /sweep/points)" : "") +
                                "; quantile pq: the order statistic x_(k), k = ceil(q n), no interpolation, within "
                                "quantile_relative_accuracy");
    };
    write_table(name, false, rows.data(), rows.size());
    if (groups.count > 1) write_table(name + "_by_sweep_point", true, by_point.data(), by_point.size());
}

// The error-vs-time columns of one series as stored: count, then the summary values, each deflated as its dataset
// stores it (one HDF5 chunk of T values).
using stored_columns = std::array<std::vector<unsigned char>, stat_names.size()>;

// Series `series`'s columns pooled (g = 0) or of sweep point g - 1.
stored_columns time_columns(const time_series_accumulator& series, std::size_t g, std::size_t T, int gzip)
{
    const auto s = g == 0 ? series.summaries() : series.summaries(g - 1);
    std::vector<std::uint64_t> count(T);
    std::array<std::vector<double>, stat_names.size() - 1> cols;
    for (auto& c : cols) c.resize(T);
    for (std::size_t t = 0; t < T; ++t) {
        count[t] = s[t].count;
        const auto v = summary_values(s[t]);
        for (std::size_t j = 0; j < v.size(); ++j) cols[j][t] = v[j];
    }
    stored_columns out;
    out[0] = filter_chunk(bytes_of(std::span<const std::uint64_t>(count)), 8, gzip);
    for (std::size_t j = 1; j < stat_names.size(); ++j)
        out[j] = filter_chunk(bytes_of(std::span<const double>(cols[j - 1])), 8, gzip);
    return out;
}

// Metric k's datasets in a model's error_vs_time group `evt`: [T] per statistic, and with G > 1 sweep points
// by_sweep_point/<stat> [G, T], from the stored columns (pooled first, then sweep point by sweep point).
void write_time_metric(hid_t evt, const result_layout& l, std::size_t k, const std::vector<stored_columns>& stored,
                       hid_t time_ds, int gzip)
{
    const hsize_t T = l.time.size();
    const std::size_t G = stored.size() - 1;
    h5::group mg = h5::create_group(evt, l.time_metrics[k].name);
    h5::group sg = G > 0 ? h5::create_group(mg.id(), "by_sweep_point") : h5::group{};
    h5::dataset_options o;
    o.chunk = {T};
    o.gzip_level = gzip;
    h5::dataset_options og = o;
    og.chunk = {1, T};
    const std::array<hsize_t, 2> dims2{G, T};
    for (std::size_t j = 0; j < stat_names.size(); ++j) {
        const hid_t type = j == 0 ? H5T_STD_U64LE : H5T_IEEE_F64LE;
        const std::string units = j == 0 ? std::string("1") : l.time_metrics[k].units;
        h5::dataset d = h5::create_dataset(mg.id(), stat_names[j], type, std::span<const hsize_t>(&T, 1), {}, o);
        const std::array<hsize_t, 1> origin{0};
        h5::write_raw_chunk(d.id(), origin, stored[0][j]); // the dataset is one chunk
        write_units(d.id(), units);
        h5::attach_dimension_scale(d.id(), time_ds, 0);
        if (G == 0) continue;
        h5::dataset dg = h5::create_dataset(sg.id(), stat_names[j], type, dims2, {}, og);
        for (std::size_t point = 0; point < G; ++point) {
            const std::array<hsize_t, 2> at{point, 0};
            h5::write_raw_chunk(dg.id(), at, stored[1 + point][j]); // row point is one chunk
        }
        write_units(dg.id(), units);
        h5::attach_dimension_scale(dg.id(), time_ds, 1);
    }
}

// The per-sample tables extended to every sample, and their summary tables (pooled and per sweep point).
void write_summary_tables(hid_t root, const result_layout& l, const result_statistics& tables, int gzip)
{
    h5::dataset inputs = h5::open_dataset(root, "/samples");
    h5::ensure_extent0(inputs.id(), l.n_samples);
    for (std::size_t r = 0; r < l.rules.size(); ++r) {
        for (std::size_t m = 0; m <= l.models.size(); ++m) {
            const bool truth = m == l.models.size();
            h5::group g = h5::open_group(root, model_group(l, r, truth ? result_writer::npos : m));
            h5::dataset ds = h5::open_dataset(g.id(), "samples");
            h5::ensure_extent0(ds.id(), l.n_samples);
            if (truth)
                write_summary_table(g.id(), "summary", truth_sample_columns(), tables.truth[r], gzip);
            else
                write_summary_table(g.id(), "summary", model_sample_columns(), tables.of_model(r, m), gzip);
        }
        if (l.control_slots == 0) continue;
        h5::group g = h5::open_group(root, "/control/" + l.rules[r]);
        h5::dataset ds = h5::open_dataset(g.id(), "samples");
        h5::ensure_extent0(ds.id(), l.n_samples);
        h5::dataset md = h5::open_dataset(g.id(), "maneuvers");
        h5::ensure_extent0(md.id(), l.n_samples * l.control_slots);
        write_summary_table(g.id(), "summary", control_sample_columns(), tables.control[r], gzip);
    }
}

// Every model group's error_vs_time from the merged series' stored columns ([series][g], series (r, m, k) at
// (r M + m) K + k).
void write_error_vs_time(hid_t root, const result_layout& l, const std::vector<time_series_accumulator>& merged,
                         const std::vector<std::vector<stored_columns>>& stored, int gzip)
{
    h5::dataset time_ds = h5::open_dataset(root, "/time/t");
    for (std::size_t r = 0; r < l.rules.size(); ++r)
        for (std::size_t m = 0; m < l.models.size(); ++m) {
            h5::group g = h5::open_group(root, model_group(l, r, m));
            h5::unlink_if_exists(g.id(), "error_vs_time");
            h5::group evt = h5::create_group(g.id(), "error_vs_time");
            h5::write_attribute_f64(
                evt.id(), "quantile_relative_accuracy",
                merged[(r * l.models.size() + m) * l.time_metrics.size()].quantile_relative_accuracy());
            h5::write_attribute(
                evt.id(), "description",
                "per time grid point, over the valid samples (status 0) with a finite value there: count, mean, "
                "RMS, min, max and order-statistic quantiles pq = x_(k), k = ceil(q n), no interpolation; "
                "<metric>/by_sweep_point/<stat> [G, T]: the same per sweep point (row g of /sweep/points)");
            for (std::size_t k = 0; k < l.time_metrics.size(); ++k)
                write_time_metric(evt.id(), l, k, stored[(r * l.models.size() + m) * l.time_metrics.size() + k],
                                  time_ds.id(), gzip);
        }
}

} // namespace

void result_writer::finalize()
{
    if (!file_.valid()) throw std::logic_error("result_writer::finalize: file is closed");
    std::uint64_t missing = 0;
    for (bool d : done_) missing += d ? 0 : 1;
    if (missing > 0)
        throw std::logic_error("result_writer::finalize: " + std::to_string(missing) + " of " +
                               std::to_string(done_.size()) + " chunks are not complete");
    // Final accumulator state, then the other slot emptied (the file keeps the exact merged state).
    checkpoint();
    h5::dataset other = h5::open_dataset(file_.id(), "/checkpoint/state_" + std::to_string(active_slot_ == 0 ? 1 : 0));
    const hsize_t zero = 0;
    h5::set_extent(other.id(), std::span<const hsize_t>(&zero, 1));
    // Every error-vs-time column of every merged series (pooled, then per sweep point when G > 1) computed and
    // filtered as tasks, which the region's other threads take while this one writes the summary tables.
    const std::size_t G = layout_.sweep_points > 1 ? layout_.sweep_points : 0;
    std::vector<std::vector<stored_columns>> stored(merged_.size(), std::vector<stored_columns>(1 + G));
    const auto n_items = static_cast<std::int64_t>(merged_.size() * (1 + G));
    const std::size_t T = layout_.time.size();
    const int gzip = options_.gzip_level;
    const std::vector<time_series_accumulator>& merged = merged_;
    first_failure failure;
#pragma omp parallel num_threads(std::max(1, options_.threads)) default(none)                                          \
    shared(stored, n_items, G, T, gzip, merged, failure)
#pragma omp single
    {
#pragma omp taskloop nogroup num_tasks(32) default(none) shared(stored, n_items, G, T, gzip, merged, failure)
        for (std::int64_t q = 0; q < n_items; ++q)
            failure.run([&] {
                const auto p = static_cast<std::size_t>(q) / (1 + G), g = static_cast<std::size_t>(q) % (1 + G);
                stored[p][g] = time_columns(merged[p], g, T, gzip);
            });
        failure.run([&] { write_summary_tables(file_.id(), layout_, tables_, gzip); });
#pragma omp taskwait
    }
    failure.rethrow();
    write_error_vs_time(file_.id(), layout_, merged_, stored, gzip);
    h5::write_attribute(file_.id(), "status", "complete");
    h5::write_attribute(file_.id(), "completion_time", utc_now_iso8601());
    h5::flush(file_);
    finalized_ = true;
}

} // namespace relmc
