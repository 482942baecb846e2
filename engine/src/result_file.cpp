// The relmc result file; see result_file.hpp and docs/hdf5-schema.md.
#include "relmc/engine/result_file.hpp"

#include "result_file_format.hpp"

#include "relmc/engine/chunk_filter.hpp"
#include "relmc/engine/output_file.hpp"
#include "relmc/engine/sample_status.hpp"
#include "relmc/engine/version.hpp"

#include <fmt/core.h>
#include <hdf5_hl.h>
#include <malloc.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <exception>
#include <ctime>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace relmc {

using namespace result_format;

namespace {


// What every stored rotating-frame velocity is (v_DC_H, the truth tables' vx0.. and the model errors).
constexpr const char* rotating_velocity_description =
    "rotating-frame rate: d/dt of the LVLH coordinates, frame angular velocity including the chief's perturbing "
    "acceleration";
const std::vector<std::string> lvlh_components{"x (radial)", "y (along-track)", "z (orbit normal)"};




// The error-vs-time datasets of a metric: count, then the summary's values (result_file_format.hpp).
const std::array<const char*, 1 + summary_value_names.size()> stat_names{
    "count", "mean", "rms", "min", "max", "p1", "p5", "p25", "p50", "p75", "p90", "p95", "p99"};





// zlib allocates and frees ~270 kB of deflate state for every compressed HDF5 chunk. With glibc's default dynamic
// thresholds each free at the top of the heap trims it (brk), and on virtual machines the TLB shootdown of that
// trim cost milliseconds: it dominated append() (measured 50 ms per 64-sample chunk, 2 rules x 4 tables). Keep
// freed memory up to 256 MiB in the heap instead; this raises neither the peak RSS nor the work done. Process-wide,
// set once.
void tune_allocator_once()
{
    static const bool done = [] {
        mallopt(M_MMAP_THRESHOLD, 32 << 20);
        mallopt(M_TRIM_THRESHOLD, 256 << 20);
        return true;
    }();
    (void)done;
}

std::string utc_now_iso8601()
{
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}






// HDF5 chunk rows for per-sample tables: a divisor of the run's chunk size, so that every run chunk writes whole
// HDF5 chunks (written once, never rewritten in place), and not larger than 16384 rows when a divisor allows.
hsize_t table_chunk_rows(const result_layout& l)
{
    const std::uint64_t c = l.chunk_size;
    std::uint64_t rows = c;
    if (c > 16384) {
        for (std::uint64_t d = 16384; d >= 256; --d)
            if (c % d == 0) {
                rows = d;
                break;
            }
    }
    return std::max<hsize_t>(1, std::min<std::uint64_t>(rows, l.n_samples));
}

// HDF5 chunk rows (samples) for trajectories: a divisor of the chunk size with at most ~1 MiB per HDF5 chunk of
// a [K, T, 3] dataset. One sample per HDF5 chunk would cost a deflate setup (~270 kB zeroed state) per sample.
hsize_t trajectory_chunk_rows(const result_layout& l)
{
    const std::uint64_t per_sample = std::max<std::uint64_t>(1, l.time.size() * 3 * sizeof(double));
    const std::uint64_t cap = std::max<std::uint64_t>(1, (std::uint64_t{1} << 20) / per_sample);
    std::uint64_t rows = 1;
    for (std::uint64_t d = std::min(cap, l.chunk_size); d >= 1; --d)
        if (l.chunk_size % d == 0) {
            rows = d;
            break;
        }
    return std::max<hsize_t>(1, std::min<std::uint64_t>(rows, l.n_trajectories));
}


void write_units(hid_t obj, std::string_view units) { h5::write_attribute(obj, "units", units); }

void write_column_units(hid_t obj, std::span<const column_def> cols)
{
    std::vector<std::string> u;
    for (const auto& c : cols) u.emplace_back(c.units);
    h5::write_attribute_strings(obj, "units", u);
}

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

// Add the rows of the given chunks of table `ds` to `stats` (what each chunk's worker added when it made them).
// Rows are read chunk by chunk (memory O(chunk)).
template <class Row>
void add_table_rows(hid_t ds, const result_layout& l, const std::vector<bool>& chunks, table_statistics& stats)
{
    const auto types = make_row_types(columns_of<Row>(), sizeof(Row));
    std::vector<Row> rows;
    for (std::uint64_t c = 0; c < l.n_chunks(); ++c) {
        if (!chunks[c]) continue;
        const hsize_t off = l.chunk_first(c);
        const hsize_t cnt = l.chunk_length(c);
        rows.assign(cnt, Row{});
        h5::read_block(ds, types.mem.id(), std::span<const hsize_t>(&off, 1), std::span<const hsize_t>(&cnt, 1),
                       rows.data());
        stats.add_rows(std::span<const Row>(rows));
    }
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

// An extendible per-sample table: rows are added as chunks are written, unwritten rows read as the fill row
// (sample_index 2^64 - 1, status -1, every float NaN); per-column units; `index_scale` (if valid) on dimension 0.
template <class Row>
h5::dataset create_row_table(hid_t loc, const std::string& name, std::span<const column_def> cols, hsize_t chunk_rows,
                             int gzip, std::string_view description, hid_t index_scale)
{
    const auto types = make_row_types(cols, sizeof(Row));
    const Row fill = nan_row<Row>(cols);
    const hsize_t zero = 0;
    const hsize_t unlimited = H5S_UNLIMITED;
    h5::dataset_options o;
    o.chunk = {chunk_rows};
    o.gzip_level = gzip;
    o.fill_value = &fill;
    o.fill_type = types.mem.id();
    h5::dataset ds = h5::create_dataset(loc, name, types.file.id(), std::span<const hsize_t>(&zero, 1),
                                        std::span<const hsize_t>(&unlimited, 1), o);
    write_column_units(ds.id(), cols);
    h5::write_attribute(ds.id(), "description", description);
    if (index_scale >= 0) h5::attach_dimension_scale(ds.id(), index_scale, 0);
    return ds;
}

// /sweep: the swept parameters (attribute `parameters`, nesting order), each one's values (/sweep/<key>, in the
// key's units) and the coordinates of every sweep point (/sweep/points [G, S], row g = /samples sweep_point).
void write_sweep(hid_t root, const result_metadata& meta, int gzip)
{
    h5::group g = h5::create_group(root, "sweep");
    std::vector<std::string> keys;
    for (const auto& a : meta.sweep) keys.push_back(a.key);
    h5::write_attribute_strings(g.id(), "parameters", keys);
    h5::write_attribute(g.id(), "description",
                        "sweep point g has value /sweep/<key>[points[g, s]] of parameters[s]; the last parameter "
                        "varies fastest; sample i is at sweep point i div samples");
    if (meta.sweep.empty()) return;
    const hsize_t S = meta.sweep.size();
    const hsize_t G = meta.sweep_points.size() / S;
    if (G * S != meta.sweep_points.size()) throw std::invalid_argument("result metadata: sweep_points is not G x S");
    h5::dataset_options o;
    o.gzip_level = gzip;
    for (const auto& a : meta.sweep) {
        const hsize_t n = a.values.size();
        o.chunk = {std::max<hsize_t>(1, n)};
        h5::dataset ds = h5::create_dataset(g.id(), a.key, H5T_IEEE_F64LE, std::span<const hsize_t>(&n, 1), {}, o);
        h5::write_all(ds.id(), H5T_NATIVE_DOUBLE, a.values.data());
        write_units(ds.id(), a.units);
    }
    const std::array<hsize_t, 2> d2{G, S};
    o.chunk = {std::min<hsize_t>(G, 65536), S};
    h5::dataset pts = h5::create_dataset(g.id(), "points", H5T_STD_U64LE, d2, {}, o);
    h5::write_all(pts.id(), H5T_NATIVE_UINT64, meta.sweep_points.data());
    write_units(pts.id(), "1");
    h5::write_attribute_strings(pts.id(), "columns", keys);
}


// [bytes] uncompressed size of what append() writes for a chunk of `samples` rows holding `trajectories`
// trajectory samples (an upper bound of the compressed size on disk, chunk indexes aside).

} // namespace


// ---------------------------------------------------------------------------------------------------------
// result_writer

result_writer::result_writer(result_writer&&) noexcept = default;
result_writer& result_writer::operator=(result_writer&& o) noexcept
{
    if (this != &o) {
        try {
            close();
        } catch (...) { // NOLINT(bugprone-empty-catch): nothing sensible to do while being overwritten
        }
        path_ = std::move(o.path_);
        layout_ = std::move(o.layout_);
        options_ = o.options_;
        file_ = std::move(o.file_);
        done_ = std::move(o.done_);
        merged_ = std::move(o.merged_);
        tables_ = std::move(o.tables_);
        active_slot_ = o.active_slot_;
        dirty_ = o.dirty_;
        finalized_ = o.finalized_;
        last_checkpoint_ = o.last_checkpoint_;
        written_ = std::move(o.written_);
        chunks_written_ = o.chunks_written_;
        samples_written_ = o.samples_written_;
        last_checkpoint_bytes_ = o.last_checkpoint_bytes_;
    }
    return *this;
}

result_writer::~result_writer()
{
    try {
        close();
    } catch (...) { // NOLINT(bugprone-empty-catch): a destructor must not throw; the last flushed state stays valid
    }
}

void result_writer::init_state()
{
    done_.assign(layout_.n_chunks(), false);
    written_.assign(layout_.n_chunks(), false);
    merged_.assign(layout_.rules.size() * layout_.models.size() * layout_.time_metrics.size(),
                   time_series_accumulator(layout_.time.size(), layout_.precision_bits, layout_.sweep_points));
    tables_ = result_statistics(layout_.rules.size(), layout_.models.size(), layout_.control_slots > 0,
                                layout_.precision_bits, layout_.groups());
    last_checkpoint_ = std::chrono::steady_clock::now();
}

result_writer result_writer::create(const std::filesystem::path& path, const result_layout& layout,
                                    const result_metadata& meta, const writer_options& options)
{
    layout.validate();
    std::vector<std::string> recorded;
    for (const model_record& m : meta.models) recorded.push_back(m.name);
    if (recorded != layout.models)
        throw std::invalid_argument("result_metadata: model records " + join(recorded, ", ") +
                                    " are not the layout's models " + join(layout.models, ", "));
    tune_allocator_once();
    std::error_code ec;
    if (!options.force && std::filesystem::exists(path, ec))
        throw result_file_error(path.string() + " already exists; it is never overwritten without --force");
    // Built under a temporary name and renamed into place once its skeleton is on disk: the output path holds
    // either the previous file or a complete skeleton, never a half-made file. A partial file left by a killed
    // run is stale (the caller holds the output's lock).
    const std::filesystem::path partial = partial_path(path);
    std::filesystem::remove(partial, ec);
    register_partial_output(partial);
    try {
        result_writer w = create_skeleton(partial, layout, meta, options);
        publish(partial, path);
        w.path_ = path;
        return w;
    } catch (...) { // the writer of the partial file is closed by now
        std::filesystem::remove(partial, ec);
        register_partial_output({});
        throw;
    }
}

result_writer result_writer::create_skeleton(const std::filesystem::path& path, const result_layout& layout,
                                             const result_metadata& meta, const writer_options& options)
{
    result_writer w;
    w.path_ = path;
    w.layout_ = layout;
    w.options_ = options;
    w.file_ = h5::create_file(path, true);
    w.init_state();
    const hid_t root = w.file_.id();
    const auto& l = w.layout_;
    const int gz = options.gzip_level;

    // Root attributes: provenance, study, progress, layout.
    h5::write_attribute_i64(root, "schema_version", result_schema_version);
    h5::write_attribute(root, "engine_version", engine_version());
    h5::write_attribute(root, "engine_commit", engine_commit());
    h5::write_attribute(root, "engine_build", engine_build());
    if (!options.shard.whole()) { // a part file says which shard it is from its creation (docs/cluster.md)
        h5::write_attribute_u64(root, "shard_index", options.shard.index);
        h5::write_attribute_u64(root, "shard_count", options.shard.count);
    }
    h5::write_attribute(root, "creation_time", utc_now_iso8601());
    h5::write_attribute(root, "study_name", meta.study_name);
    h5::write_attribute_u64(root, "seed", meta.seed);
    h5::write_attribute(root, "status", "running");
    h5::write_attribute_u64(root, "samples_total", l.n_samples);
    h5::write_attribute_u64(root, "samples_done", 0);
    h5::write_attribute_u64(root, "chunk_size", l.chunk_size);
    h5::write_attribute_u64(root, "chunks_total", l.n_chunks());
    h5::write_attribute_u64(root, "chunks_done", 0);
    h5::write_attribute_strings(root, "rules", l.rules);
    h5::write_attribute_strings(root, "models", l.models);
    h5::write_attribute_u64(root, "n_trajectories", l.n_trajectories);
    h5::write_attribute_i64(root, "quantile_precision_bits", l.precision_bits);
    h5::write_attribute_u64(root, "sweep_points", l.sweep_points);
    h5::write_attribute_f64(root, "quantile_relative_accuracy", quantile_sketch(l.precision_bits).relative_accuracy());
    h5::write_attribute(root, "deputy_velocity", meta.deputy_velocity);

    {
        h5::group g = h5::create_group(root, "study");
        h5::write_string_dataset(g.id(), "text", meta.study_text);
        h5::write_attribute(g.id(), "format", "TOML");
    }
    {
        h5::group g = h5::create_group(root, "truth");
        h5::write_attribute(g.id(), "integrator", meta.truth_integrator);
        h5::write_attribute_f64(g.id(), "accuracy", meta.truth_accuracy);
        h5::write_attribute_strings(g.id(), "forces", meta.truth_forces);
        h5::write_attribute(g.id(), "epoch", meta.truth_epoch);
        h5::write_attribute_f64(g.id(), "rtol", meta.truth_rtol);
        h5::write_attribute_f64(g.id(), "rtol_chief", meta.truth_rtol_chief);
        for (const force_record& r : meta.truth_force_records) {
            h5::group fg = h5::create_group(g.id(), r.name);
            h5::write_attribute_strings(fg.id(), "parameter_names", r.parameter_names);
            h5::write_attribute_strings(fg.id(), "parameter_values", r.parameter_values);
        }
    }
    {
        h5::group g = h5::create_group(root, "models");
        for (const model_record& m : meta.models) {
            h5::group mg = h5::create_group(g.id(), m.name);
            h5::write_attribute(mg.id(), "source", m.source);
            h5::write_attribute(mg.id(), "validity", m.validity);
            h5::write_attribute_strings(mg.id(), "option_names", m.option_names);
            h5::write_attribute_f64s(mg.id(), "option_values", m.option_values);
            h5::write_attribute_strings(mg.id(), "option_texts", m.option_texts);
        }
    }
    {
        h5::group g = h5::create_group(root, "constants");
        h5::write_attribute(g.id(), "preset", meta.constants_preset);
        const std::array<std::tuple<const char*, double, const char*>, 3> c{{
            {"mu", meta.constants.mu, "m^3/s^2"}, {"r_e", meta.constants.r_e, "m"}, {"j2", meta.constants.j2, "1"}}};
        for (const auto& [name, value, units] : c) {
            h5::dataset ds = h5::create_scalar_dataset(g.id(), name, H5T_IEEE_F64LE);
            h5::write_all(ds.id(), H5T_NATIVE_DOUBLE, &value);
            write_units(ds.id(), units);
        }
    }
    h5::dataset time_ds;
    {
        h5::group g = h5::create_group(root, "time");
        const hsize_t n = l.time.size();
        h5::dataset_options o;
        o.chunk = {n};
        o.gzip_level = gz;
        time_ds = h5::create_dataset(g.id(), "t", H5T_IEEE_F64LE, std::span<const hsize_t>(&n, 1), {}, o);
        h5::write_all(time_ds.id(), H5T_NATIVE_DOUBLE, l.time.data());
        write_units(time_ds.id(), l.time_units);
        h5::make_dimension_scale(time_ds.id(), "time");
    }
    h5::dataset index_ds;
    {
        const hsize_t n = l.n_samples;
        h5::dataset_options o;
        o.chunk = {std::min<hsize_t>(n, 65536)};
        o.gzip_level = gz;
        index_ds = h5::create_dataset(root, "sample_index", H5T_STD_U64LE, std::span<const hsize_t>(&n, 1), {}, o);
        std::vector<std::uint64_t> idx(std::min<std::uint64_t>(l.n_samples, 1U << 20));
        for (std::uint64_t first = 0; first < l.n_samples; first += idx.size()) {
            const hsize_t cnt = std::min<std::uint64_t>(idx.size(), l.n_samples - first);
            for (hsize_t i = 0; i < cnt; ++i) idx[i] = first + i;
            const hsize_t off = first;
            h5::write_block(index_ds.id(), H5T_NATIVE_UINT64, std::span<const hsize_t>(&off, 1),
                            std::span<const hsize_t>(&cnt, 1), idx.data());
        }
        write_units(index_ds.id(), "1");
        h5::make_dimension_scale(index_ds.id(), "sample index");
    }
    (void)create_row_table<sample_input_row>(
        root, "samples", sample_input_columns(), table_chunk_rows(l), gz,
        "per sample, shared by every rule: the drawn inputs (chief osculating elements at t = 0, deputy LVLH state "
        "before any rule, track radius) and the chief period that scales an orbit time grid; columns named as the "
        "study keys are in the study's units",
        index_ds.id());
    write_sweep(root, meta, gz);
    {
        h5::group g = h5::create_group(root, "progress");
        const hsize_t n = l.n_chunks();
        const std::uint8_t zero = 0;
        h5::dataset_options o; // contiguous, allocated at creation: marking a chunk is an in-place byte write
        o.fill_value = &zero;
        o.fill_type = H5T_NATIVE_UINT8;
        o.allocate_early = true;
        h5::dataset ds = h5::create_dataset(g.id(), "chunk_written", H5T_STD_U8LE, std::span<const hsize_t>(&n, 1), {}, o);
        write_units(ds.id(), "1");
        h5::write_attribute(ds.id(), "description", "1 once the rows of chunk c (samples [c C, (c+1) C)) are on disk");
    }
    {
        h5::group res = h5::create_group(root, "results");
        std::vector<std::string> mn, mu;
        for (const auto& m : l.time_metrics) {
            mn.push_back(m.name);
            mu.push_back(m.units);
        }
        h5::write_attribute_strings(res.id(), "time_metrics", mn);
        h5::write_attribute_strings(res.id(), "time_metric_units", mu);
        for (std::size_t r = 0; r < l.rules.size(); ++r) {
            for (std::size_t m = 0; m <= l.models.size(); ++m) {
                const bool truth = m == l.models.size();
                h5::group g = h5::create_group(root, model_group(l, r, truth ? npos : m));
                if (truth) {
                    h5::dataset ds = create_row_table<truth_sample_row>(
                        g.id(), "samples", truth_sample_columns(), table_chunk_rows(l), gz,
                        "per sample: status, initialized state (both velocity conventions), formation drift",
                        index_ds.id());
                    h5::write_attribute(ds.id(), "velocity",
                                        std::string("vx0, vy0, vz0: ") + rotating_velocity_description +
                                            "; vx0_w, vy0_w, vz0_w: inertial difference v_D - v_C on LVLH axes");
                } else
                    (void)create_row_table<model_sample_row>(
                        g.id(), "samples", model_sample_columns(), table_chunk_rows(l), gz,
                        "per sample: model prediction error against truth over the time grid", index_ds.id());
                h5::write_attribute(g.id(), "rule", l.rules[r]);
                h5::write_attribute(g.id(), "model", truth ? std::string(reserved_truth) : l.models[m]);
            }
        }
    }
    if (l.n_trajectories > 0) {
        h5::group tr = h5::create_group(root, "trajectories");
        const hsize_t K = l.n_trajectories;
        const hsize_t T = l.time.size();
        h5::dataset_options o;
        o.gzip_level = gz;
        o.fill_value = &nan_v;
        o.fill_type = H5T_NATIVE_DOUBLE;
        {
            h5::dataset_options oi;
            oi.chunk = {K};
            oi.gzip_level = gz;
            h5::dataset ki = h5::create_dataset(tr.id(), "sample_index", H5T_STD_U64LE, std::span<const hsize_t>(&K, 1), {}, oi);
            std::vector<std::uint64_t> idx(K);
            for (hsize_t i = 0; i < K; ++i) idx[i] = i;
            h5::write_all(ki.id(), H5T_NATIVE_UINT64, idx.data());
            write_units(ki.id(), "1");
            h5::make_dimension_scale(ki.id(), "trajectory sample index");
            for (const auto& rule : l.rules) {
                h5::group g = h5::create_group(tr.id(), rule);
                const hsize_t tc = trajectory_chunk_rows(l);
                o.chunk = {tc, T};
                const std::array<hsize_t, 2> d2{K, T};
                h5::dataset t = h5::create_dataset(g.id(), "t", H5T_IEEE_F64LE, d2, {}, o);
                write_units(t.id(), "s");
                h5::attach_dimension_scale(t.id(), ki.id(), 0);
                h5::attach_dimension_scale(t.id(), time_ds.id(), 1);
                for (std::size_t s = 0; s <= l.models.size(); ++s) {
                    h5::group sg = h5::create_group(g.id(), s == 0 ? std::string(reserved_truth) : l.models[s - 1]);
                    o.chunk = {tc, T, 3};
                    const std::array<hsize_t, 3> d3{K, T, 3};
                    for (const auto& [name, units] :
                         {std::pair{"r_DC_H", "m"}, std::pair{"v_DC_H", "m/s"}}) {
                        h5::dataset ds = h5::create_dataset(sg.id(), name, H5T_IEEE_F64LE, d3, {}, o);
                        write_units(ds.id(), units);
                        h5::attach_dimension_scale(ds.id(), ki.id(), 0);
                        h5::attach_dimension_scale(ds.id(), time_ds.id(), 1);
                        // The axis names go in an attribute, not an H5DS dimension label: PyTables 3.7 crashes
                        // (segfault) on dimension labels.
                        h5::write_attribute_strings(ds.id(), "components", lvlh_components);
                    }
                    h5::write_attribute(sg.id(), "velocity", rotating_velocity_description);
                }
            }
        }
    }
    if (l.control_slots > 0) {
        h5::group cg = h5::create_group(root, "control");
        h5::write_attribute_u64(cg.id(), "maneuver_slots", l.control_slots);
        h5::write_attribute_u64(cg.id(), "revolutions", l.control_revolutions);
        h5::write_attribute(cg.id(), "description",
                            "Hou et al. 2012 sec. 4 loose control inside the truth integration (hou_control.hpp): "
                            "per sample the total delta-v and final drift rates, per maneuver slot the impulse on "
                            "LVLH axes and the drift rates estimated before it");
        h5::dataset rev_ds;
        if (l.n_trajectories > 0) {
            const hsize_t R = l.control_revolutions;
            h5::dataset_options o;
            o.chunk = {R};
            o.gzip_level = gz;
            rev_ds = h5::create_dataset(cg.id(), "revolution", H5T_IEEE_F64LE, std::span<const hsize_t>(&R, 1), {}, o);
            std::vector<double> mid(R);
            for (hsize_t w = 0; w < R; ++w) mid[w] = static_cast<double>(w) + 0.5;
            h5::write_all(rev_ds.id(), H5T_NATIVE_DOUBLE, mid.data());
            write_units(rev_ds.id(), "orbit");
            h5::write_attribute(rev_ds.id(), "description", "centre of revolution window w = [w T, (w + 1) T)");
            h5::make_dimension_scale(rev_ds.id(), "revolution");
        }
        for (const auto& rule : l.rules) {
            h5::group g = h5::create_group(cg.id(), rule);
            h5::write_attribute(g.id(), "rule", rule);
            (void)create_row_table<control_sample_row>(g.id(), "samples", control_sample_columns(), table_chunk_rows(l),
                                                       gz, "per sample: outcome of the control loop", index_ds.id());
            (void)create_row_table<control_maneuver_row>(
                g.id(), "maneuvers", control_maneuver_columns(), table_chunk_rows(l) * l.control_slots, gz,
                "row sample * maneuver_slots + j: maneuver slot j of the sample; status 0 applied, 1 singular (not "
                "applied), 2 recorded only (apply = false), 3 no maneuver",
                H5I_INVALID_HID);
            if (l.n_trajectories > 0) {
                const hsize_t K = l.n_trajectories;
                const hsize_t R = l.control_revolutions;
                const std::array<hsize_t, 3> d3{K, R, 3};
                h5::dataset_options oa;
                oa.gzip_level = gz;
                oa.fill_value = &nan_v;
                oa.fill_type = H5T_NATIVE_DOUBLE;
                oa.chunk = {1, R, 3};
                h5::dataset ra = h5::create_dataset(g.id(), "revolution_averages", H5T_IEEE_F64LE, d3, {}, oa);
                write_units(ra.id(), "rad");
                h5::write_attribute(ra.id(), "description",
                                    "eq. (34) revolution averages of Delta Omega, Delta (M + omega), Delta M (deputy - "
                                    "chief, osculating), per trajectory sample and revolution window");
                h5::attach_dimension_scale(ra.id(), h5::open_dataset(root, "/trajectories/sample_index").id(), 0);
                h5::attach_dimension_scale(ra.id(), rev_ds.id(), 1);
                h5::write_attribute_strings(ra.id(), "components",
                                            std::vector<std::string>{"d_raan", "d_arglat", "d_mean_anomaly"});
            }
        }
    }
    {
        h5::group g = h5::create_group(root, "checkpoint");
        h5::write_attribute(g.id(), "description",
                            "internal: merged error-vs-time accumulator state (relmc statistics serialization) for "
                            "--resume; two slots written alternately, each with its own checksum");
        const hsize_t zero = 0;
        const hsize_t unlimited = H5S_UNLIMITED;
        h5::dataset_options o;
        o.chunk = {checkpoint_chunk_words};
        o.gzip_level = checkpoint_gzip_level;
        for (const char* name : {"state_0", "state_1"}) {
            h5::dataset ds = h5::create_dataset(g.id(), name, H5T_STD_U64LE, std::span<const hsize_t>(&zero, 1),
                                                std::span<const hsize_t>(&unlimited, 1), o);
            write_units(ds.id(), "1");
        }
    }
    h5::flush(w.file_);
    return w;
}

result_writer result_writer::resume(const std::filesystem::path& path, const result_layout& layout,
                                    const writer_options& options)
{
    tune_allocator_once();
    const result_layout stored = read_result_layout(path);
    auto mismatch = [&](const std::string& what, const std::string& file_v, const std::string& now_v) {
        throw result_file_error("cannot resume " + path.string() + ": " + what + " in the file is " + file_v +
                                ", the study gives " + now_v);
    };
    if (stored.rules != layout.rules) mismatch("rules", join(stored.rules, ","), join(layout.rules, ","));
    if (stored.models != layout.models) mismatch("models", join(stored.models, ","), join(layout.models, ","));
    if (stored.n_samples != layout.n_samples)
        mismatch("samples_total", std::to_string(stored.n_samples), std::to_string(layout.n_samples));
    if (stored.chunk_size != layout.chunk_size)
        mismatch("chunk_size", std::to_string(stored.chunk_size), std::to_string(layout.chunk_size));
    if (stored.time.size() != layout.time.size())
        mismatch("number of time points", std::to_string(stored.time.size()), std::to_string(layout.time.size()));
    for (std::size_t k = 0; k < stored.time.size(); ++k)
        if (std::bit_cast<std::uint64_t>(stored.time[k]) != std::bit_cast<std::uint64_t>(layout.time[k]))
            mismatch("time[" + std::to_string(k) + "]", std::to_string(stored.time[k]), std::to_string(layout.time[k]));
    if (stored.time_units != layout.time_units) mismatch("time units", stored.time_units, layout.time_units);
    if (stored.time_metrics != layout.time_metrics) mismatch("time metrics", "different", "different");
    if (stored.n_trajectories != layout.n_trajectories)
        mismatch("n_trajectories", std::to_string(stored.n_trajectories), std::to_string(layout.n_trajectories));
    if (stored.control_slots != layout.control_slots || stored.control_revolutions != layout.control_revolutions)
        mismatch("control maneuver slots / revolutions",
                 std::to_string(stored.control_slots) + "/" + std::to_string(stored.control_revolutions),
                 std::to_string(layout.control_slots) + "/" + std::to_string(layout.control_revolutions));
    if (stored.precision_bits != layout.precision_bits)
        mismatch("quantile_precision_bits", std::to_string(stored.precision_bits), std::to_string(layout.precision_bits));
    if (stored.sweep_points != layout.sweep_points)
        mismatch("sweep_points", std::to_string(stored.sweep_points), std::to_string(layout.sweep_points));

    result_writer w;
    w.path_ = path;
    w.layout_ = layout;
    w.options_ = options;
    // Read back and check everything on disk first: a damaged chunk would otherwise be kept as "complete".
    h5::repair_end_of_address(path); // a run killed inside a flush (hdf5_file.hpp)
    verify_result_file(path);
    w.file_ = h5::open_file(path, true);
    if (h5::read_attribute_string(w.file_.id(), "status") == "complete")
        throw result_already_complete(path.string() + ": the run is already complete; nothing to resume");
    w.init_state();
    w.load_checkpoint();
    // Only chunks both in the checkpoint and marked written count as done.
    h5::dataset prog = h5::open_dataset(w.file_.id(), "/progress/chunk_written");
    std::vector<std::uint8_t> written(layout.n_chunks());
    if (!written.empty()) h5::read_all(prog.id(), H5T_NATIVE_UINT8, written.data());
    for (std::uint64_t c = 0; c < layout.n_chunks(); ++c) {
        if (w.done_[c] && written[c] == 0)
            throw result_file_error("cannot resume " + path.string() + ": checkpoint holds chunk " + std::to_string(c) +
                                    " whose rows are not marked written (file modified?)");
        w.written_[c] = written[c] != 0;
        if (w.written_[c]) {
            ++w.chunks_written_;
            w.samples_written_ += layout.chunk_length(c);
        }
    }
    w.restore_table_statistics();
    return w;
}

std::uint64_t result_writer::samples_done() const noexcept
{
    std::uint64_t n = 0;
    for (std::uint64_t c = 0; c < done_.size(); ++c)
        if (done_[c]) n += layout_.chunk_length(c);
    return n;
}

namespace {

// How a block's elements are laid out: rows of a table (the column list, the row struct's size) or doubles, and the
// HDF5 chunk dims of its dataset (as create_skeleton makes them; the first `rank` entries are used).
struct block_format {
    std::span<const column_def> columns;    //!< compound rows; empty: doubles
    std::size_t row_bytes = sizeof(double); //!< [bytes] an element in memory
    std::array<hsize_t, 3> chunk{};         //!< [-] HDF5 chunk dims of the dataset
};

template <class Row> block_format table_format(hsize_t chunk_rows)
{
    return {columns_of<Row>(), sizeof(Row), {chunk_rows, 0, 0}};
}

// Every block of the file a chunk's data occupy: f(dataset path, format, offset, count, the chunk's buffer, rows the
// dataset must have, 0 for fixed-size ones). One list for writing (result_writer::append), filtering
// (filter_result_chunks, in a worker thread: no HDF5 call here) and reading (read_result_chunk), so that
// they cannot disagree. Chunk is chunk_data or const chunk_data.
template <class Chunk, class F>
void for_each_chunk_block(const result_layout& l, Chunk& chunk, F&& f)
{
    const hsize_t off = chunk.first_sample();
    const hsize_t cnt = chunk.size();
    const std::array<hsize_t, 1> o1{off}, c1{cnt};
    const hsize_t rows = table_chunk_rows(l);
    f("/samples", table_format<sample_input_row>(rows), o1, c1, chunk.input_rows().data(), off + cnt);
    for (std::size_t r = 0; r < l.rules.size(); ++r) {
        for (std::size_t m = 0; m <= l.models.size(); ++m) {
            const bool truth = m == l.models.size();
            const std::string path = model_group(l, r, truth ? result_writer::npos : m) + "/samples";
            if (truth)
                f(path, table_format<truth_sample_row>(rows), o1, c1, chunk.truth_rows(r).data(), off + cnt);
            else
                f(path, table_format<model_sample_row>(rows), o1, c1, chunk.model_rows(r, m).data(), off + cnt);
        }
    }
    if (l.control_slots > 0) {
        const std::array<hsize_t, 1> mo{off * l.control_slots}, mc{cnt * l.control_slots};
        for (std::size_t r = 0; r < l.rules.size(); ++r) {
            const std::string base = "/control/" + l.rules[r];
            f(base + "/samples", table_format<control_sample_row>(rows), o1, c1, chunk.control_rows(r).data(),
              off + cnt);
            f(base + "/maneuvers", table_format<control_maneuver_row>(rows * l.control_slots), mo, mc,
              chunk.maneuver_rows(r).data(), mo[0] + mc[0]);
            if (chunk.trajectory_count() > 0) {
                const std::array<hsize_t, 3> o3{off, 0, 0};
                const std::array<hsize_t, 3> c3{chunk.trajectory_count(), l.control_revolutions, 3};
                f(base + "/revolution_averages", block_format{{}, sizeof(double), {1, l.control_revolutions, 3}}, o3,
                  c3, chunk.revolution_averages(r, 0).data(), 0);
            }
        }
    }
    const std::uint64_t nt = chunk.trajectory_count();
    if (nt > 0) {
        const hsize_t T = l.time.size();
        const hsize_t tc = trajectory_chunk_rows(l);
        for (std::size_t r = 0; r < l.rules.size(); ++r) {
            const std::string base = "/trajectories/" + l.rules[r];
            const std::array<hsize_t, 2> o2{off, 0}, c2{nt, T};
            f(base + "/t", block_format{{}, sizeof(double), {tc, T, 0}}, o2, c2, chunk.trajectory_t(r, 0).data(), 0);
            for (std::size_t s = 0; s <= l.models.size(); ++s) {
                const std::string g = base + "/" + (s == 0 ? std::string(reserved_truth) : l.models[s - 1]);
                const std::array<hsize_t, 3> o3{off, 0, 0}, c3{nt, T, 3};
                const block_format f3{{}, sizeof(double), {tc, T, 3}};
                f(g + "/r_DC_H", f3, o3, c3, chunk.trajectory_r(r, s, 0).data(), 0);
                f(g + "/v_DC_H", f3, o3, c3, chunk.trajectory_v(r, s, 0).data(), 0);
            }
        }
    }
}



// The HDF5 memory type of a block's elements.
row_types block_types(const block_format& fmt)
{
    if (fmt.columns.empty()) return {h5::copy_type(H5T_NATIVE_DOUBLE), h5::copy_type(H5T_IEEE_F64LE)};
    return make_row_types(fmt.columns, fmt.row_bytes);
}

// [bytes] an element in the file (compound tables are stored packed, hdf5_file.hpp compound_builder).
std::size_t file_element_bytes(const block_format& fmt) noexcept
{
    if (fmt.columns.empty()) return sizeof(double);
    std::size_t n = 0;
    for (const column_def& c : fmt.columns) n += c.type == ck::i32 ? 4 : 8;
    return n;
}

// Elements [first, first + n) of a block in the file's byte layout (little-endian, compound columns packed).
void pack_elements(const block_format& fmt, const void* data, std::size_t first, std::size_t n,
                   std::vector<unsigned char>& out)
{
    static_assert(std::endian::native == std::endian::little, "the file types are little-endian");
    const auto* in = static_cast<const unsigned char*>(data) + first * fmt.row_bytes;
    const std::size_t eb = file_element_bytes(fmt);
    out.resize(n * eb);
    if (fmt.columns.empty()) {
        std::memcpy(out.data(), in, n * eb);
        return;
    }
    for (std::size_t i = 0; i < n; ++i) {
        unsigned char* o = out.data() + i * eb;
        for (const column_def& c : fmt.columns) {
            const std::size_t size = c.type == ck::i32 ? 4 : 8;
            std::memcpy(o, in + i * fmt.row_bytes + c.offset, size);
            o += size;
        }
    }
}

} // namespace

void filter_result_chunks(const result_layout& layout, int gzip_level, chunk_data& chunk)
{
    std::vector<std::vector<stored_chunk>> blocks;
    std::vector<unsigned char> raw;
    for_each_chunk_block(layout, std::as_const(chunk),
                         [&](const std::string&, const block_format& fmt, std::span<const hsize_t> off,
                             std::span<const hsize_t> cnt, const void* data, hsize_t) {
                             std::vector<stored_chunk>& out = blocks.emplace_back();
                             // Whole HDF5 chunks only: along dimension 0 a multiple of the chunk rows, the others
                             // complete. The rest (a short last chunk) is written through HDF5's own filters.
                             const hsize_t rows = fmt.chunk[0];
                             if (rows == 0 || off[0] % rows != 0 || cnt[0] % rows != 0) return;
                             hsize_t per_row = 1; // elements per index of dimension 0
                             for (std::size_t d = 1; d < off.size(); ++d) {
                                 if (off[d] != 0 || cnt[d] != fmt.chunk[d]) return;
                                 per_row *= cnt[d];
                             }
                             const std::size_t eb = file_element_bytes(fmt);
                             for (hsize_t k = 0; k < cnt[0] / rows; ++k) {
                                 pack_elements(fmt, data, k * rows * per_row, rows * per_row, raw);
                                 stored_chunk& c = out.emplace_back();
                                 c.offset.assign(off.begin(), off.end());
                                 c.offset[0] += k * rows;
                                 c.bytes = filter_chunk(raw, eb, gzip_level);
                             }
                         });
    chunk.set_stored_chunks(std::move(blocks));
}

void result_writer::write_rows(const chunk_data& chunk)
{
    const hid_t root = file_.id();
    const auto& stored = chunk.stored_chunks();
    std::size_t block = 0;
    for_each_chunk_block(layout_, chunk,
                         [&](const std::string& path, const block_format& fmt, std::span<const hsize_t> off,
                             std::span<const hsize_t> cnt, const void* data, hsize_t rows) {
                             h5::dataset ds = h5::open_dataset(root, path);
                             if (rows > 0) h5::ensure_extent0(ds.id(), rows);
                             const std::size_t b = block++;
                             if (b < stored.size() && !stored[b].empty()) {
                                 for (const stored_chunk& c : stored[b])
                                     h5::write_raw_chunk(ds.id(), c.offset, c.bytes);
                                 return;
                             }
                             h5::write_block(ds.id(), block_types(fmt).mem.id(), off, cnt, data);
                         });
}

chunk_data read_result_chunk(const h5::file& file, const result_layout& layout, std::uint64_t chunk_index)
{
    chunk_data chunk(layout, chunk_index);
    for_each_chunk_block(layout, chunk,
                         [&](const std::string& path, const block_format& fmt, std::span<const hsize_t> off,
                             std::span<const hsize_t> cnt, void* data, hsize_t) {
                             h5::dataset ds = h5::open_dataset(file.id(), path);
                             h5::read_block(ds.id(), block_types(fmt).mem.id(), off, cnt, data);
                         });
    chunk.summarize_rows();
    return chunk;
}

void result_writer::append(const chunk_data& chunk)
{
    if (!file_.valid()) throw std::logic_error("result_writer::append: file is closed");
    if (finalized_) throw std::logic_error("result_writer::append: file is finalized");
    const std::uint64_t c = chunk.index();
    if (c >= done_.size() || chunk.first_sample() != layout_.chunk_first(c) || chunk.size() != layout_.chunk_length(c))
        throw std::invalid_argument("result_writer::append: chunk " + std::to_string(c) + " does not fit the layout");
    if (done_[c]) throw std::logic_error("result_writer::append: chunk " + std::to_string(c) + " is already complete");
    for (std::size_t i = 0; i < chunk.size(); ++i)
        if (chunk.input_rows()[i].sample_index != chunk.first_sample() + i)
            throw std::invalid_argument("result_writer::append: input row " + std::to_string(i) + " of chunk " +
                                        std::to_string(c) + " has a wrong sample_index");
    for (std::size_t r = 0; r < layout_.rules.size(); ++r) {
        for (std::size_t i = 0; i < chunk.size(); ++i) {
            if (chunk.truth_rows(r)[i].sample_index != chunk.first_sample() + i)
                throw std::invalid_argument("result_writer::append: truth row " + std::to_string(i) + " of chunk " +
                                            std::to_string(c) + " has sample_index " +
                                            std::to_string(chunk.truth_rows(r)[i].sample_index));
            for (std::size_t m = 0; m < layout_.models.size(); ++m)
                if (chunk.model_rows(r, m)[i].sample_index != chunk.first_sample() + i)
                    throw std::invalid_argument("result_writer::append: model row " + std::to_string(i) + " of chunk " +
                                                std::to_string(c) + " has a wrong sample_index");
        }
    }
    // 0. room on the disk for the rows, the flushes and the next checkpoint; otherwise stop before writing, so
    //    that the file stays at its last flushed, resumable state.
    require_space(chunk_bytes(layout_, chunk.size(), chunk.trajectory_count()));
    // 1. rows, then flush: the chunk's data are on disk before it is marked.
    write_rows(chunk);
    h5::flush(file_);
    // 2. mark the chunk and update the progress attributes, flush.
    {
        h5::dataset prog = h5::open_dataset(file_.id(), "/progress/chunk_written");
        const std::uint8_t one = 1;
        const hsize_t off = c;
        const hsize_t cnt = 1;
        h5::write_block(prog.id(), H5T_NATIVE_UINT8, std::span<const hsize_t>(&off, 1),
                        std::span<const hsize_t>(&cnt, 1), &one);
        // Counted in memory (written_ mirrors /progress/chunk_written): O(1) per chunk, not O(chunks).
        if (!written_[c]) {
            written_[c] = true;
            ++chunks_written_;
            samples_written_ += layout_.chunk_length(c);
        }
        h5::write_attribute_u64(file_.id(), "chunks_done", chunks_written_);
        h5::write_attribute_u64(file_.id(), "samples_done", samples_written_);
    }
    h5::flush(file_);
    // 3. merge the statistics; checkpoint when due.
    for (std::size_t p = 0; p < merged_.size(); ++p) {
        const std::size_t k = p % layout_.time_metrics.size();
        const std::size_t rm = p / layout_.time_metrics.size();
        const time_series_accumulator& part = chunk.time_stats(rm / layout_.models.size(), rm % layout_.models.size(), k);
        if (part.size() > 0) merged_[p].merge(part); // size 0: the chunk never touched this series
    }
    if (chunk.summarized())
        tables_.merge(chunk.statistics());
    else
        tables_.merge(chunk.rows_statistics());
    done_[c] = true;
    dirty_ = true;
    const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint_).count();
    if (since >= options_.checkpoint_interval_s) checkpoint();
}

const time_series_accumulator& result_writer::merged_time_stats(std::size_t r, std::size_t m, std::size_t k) const
{
    return merged_.at((r * layout_.models.size() + m) * layout_.time_metrics.size() + k);
}

void result_writer::restore_table_statistics()
{
    const hid_t root = file_.id();
    for (std::size_t r = 0; r < layout_.rules.size(); ++r) {
        for (std::size_t m = 0; m < layout_.models.size(); ++m) {
            h5::dataset ds = h5::open_dataset(root, model_group(layout_, r, m) + "/samples");
            add_table_rows<model_sample_row>(ds.id(), layout_, done_, tables_.of_model(r, m));
        }
        h5::dataset ds = h5::open_dataset(root, model_group(layout_, r, npos) + "/samples");
        add_table_rows<truth_sample_row>(ds.id(), layout_, done_, tables_.truth[r]);
        if (layout_.control_slots > 0) {
            h5::dataset cs = h5::open_dataset(root, "/control/" + layout_.rules[r] + "/samples");
            add_table_rows<control_sample_row>(cs.id(), layout_, done_, tables_.control[r]);
        }
    }
}

void result_writer::finalize()
{
    if (!file_.valid()) throw std::logic_error("result_writer::finalize: file is closed");
    std::uint64_t missing = 0;
    for (bool d : done_) missing += d ? 0 : 1;
    if (missing > 0)
        throw std::logic_error("result_writer::finalize: " + std::to_string(missing) + " of " +
                               std::to_string(done_.size()) + " chunks are not complete");
    const auto& l = layout_;
    const hid_t root = file_.id();
    // Final accumulator state, then the other slot emptied (the file keeps the exact merged state).
    checkpoint();
    {
        h5::dataset other = h5::open_dataset(root, "/checkpoint/state_" + std::to_string(active_slot_ == 0 ? 1 : 0));
        const hsize_t zero = 0;
        h5::set_extent(other.id(), std::span<const hsize_t>(&zero, 1));
    }
    {
        h5::dataset inputs = h5::open_dataset(root, "/samples");
        h5::ensure_extent0(inputs.id(), l.n_samples);
    }
    h5::dataset time_ds = h5::open_dataset(root, "/time/t");
    const hsize_t T = l.time.size();
    // Every error-vs-time column (count, mean, rms, min, max, quantiles of each merged series: pooled, then per
    // sweep point g = 1..G when G > 1) computed and filtered as stored (one HDF5 chunk a dataset or, per sweep
    // point, a row) on the run's threads: this is the serial end of a run.
    const std::size_t G = l.sweep_points > 1 ? l.sweep_points : 0;
    using stored_stats = std::array<std::vector<unsigned char>, stat_names.size()>;
    std::vector<std::vector<stored_stats>> evt_stored(merged_.size(), std::vector<stored_stats>(1 + G));
    for_each_parallel(merged_.size() * (1 + G), options_.threads, [&](std::size_t q) {
        const std::size_t p = q / (1 + G);
        const std::size_t g = q % (1 + G);
        const auto s = g == 0 ? merged_[p].summaries() : merged_[p].summaries(g - 1);
        std::vector<std::uint64_t> count(T);
        std::array<std::vector<double>, stat_names.size() - 1> cols;
        for (auto& c : cols) c.resize(T);
        for (hsize_t t = 0; t < T; ++t) {
            count[t] = s[t].count;
            const auto v = summary_values(s[t]);
            for (std::size_t j = 0; j < v.size(); ++j) cols[j][t] = v[j];
        }
        evt_stored[p][g][0] = filter_chunk(bytes_of(std::span<const std::uint64_t>(count)), 8, options_.gzip_level);
        for (std::size_t j = 1; j < stat_names.size(); ++j)
            evt_stored[p][g][j] = filter_chunk(bytes_of(std::span<const double>(cols[j - 1])), 8, options_.gzip_level);
    });
    for (std::size_t r = 0; r < l.rules.size(); ++r) {
        for (std::size_t m = 0; m <= l.models.size(); ++m) {
            const bool truth = m == l.models.size();
            const std::string gname = model_group(l, r, truth ? npos : m);
            h5::group g = h5::open_group(root, gname);
            h5::dataset ds = h5::open_dataset(g.id(), "samples");
            h5::ensure_extent0(ds.id(), l.n_samples);
            if (truth) {
                write_summary_table(g.id(), "summary", truth_sample_columns(), tables_.truth[r], options_.gzip_level);
                continue;
            }
            write_summary_table(g.id(), "summary", model_sample_columns(), tables_.of_model(r, m), options_.gzip_level);
            h5::unlink_if_exists(g.id(), "error_vs_time");
            h5::group evt = h5::create_group(g.id(), "error_vs_time");
            h5::write_attribute_f64(evt.id(), "quantile_relative_accuracy",
                                    merged_time_stats(r, m, 0).quantile_relative_accuracy());
            h5::write_attribute(
                evt.id(), "description",
                "per time grid point, over the valid samples (status 0) with a finite value there: count, mean, "
                "RMS, min, max and order-statistic quantiles pq = x_(k), k = ceil(q n), no interpolation; "
                "<metric>/by_sweep_point/<stat> [G, T]: the same per sweep point (row g of /sweep/points)");
            for (std::size_t k = 0; k < l.time_metrics.size(); ++k) {
                const auto& stored = evt_stored[(r * l.models.size() + m) * l.time_metrics.size() + k];
                h5::group mg = h5::create_group(evt.id(), l.time_metrics[k].name);
                h5::group sg = G > 0 ? h5::create_group(mg.id(), "by_sweep_point") : h5::group{};
                h5::dataset_options o;
                o.chunk = {T};
                o.gzip_level = options_.gzip_level;
                h5::dataset_options og = o;
                og.chunk = {1, T};
                const std::array<hsize_t, 2> dims2{G, T};
                for (std::size_t j = 0; j < stat_names.size(); ++j) {
                    const hid_t type = j == 0 ? H5T_STD_U64LE : H5T_IEEE_F64LE;
                    const std::string units = j == 0 ? std::string("1") : l.time_metrics[k].units;
                    h5::dataset d = h5::create_dataset(mg.id(), stat_names[j], type, std::span<const hsize_t>(&T, 1),
                                                       {}, o);
                    const std::array<hsize_t, 1> origin{0};
                    h5::write_raw_chunk(d.id(), origin, stored[0][j]); // the dataset is one chunk
                    write_units(d.id(), units);
                    h5::attach_dimension_scale(d.id(), time_ds.id(), 0);
                    if (G == 0) continue;
                    h5::dataset dg = h5::create_dataset(sg.id(), stat_names[j], type, dims2, {}, og);
                    for (std::size_t g = 0; g < G; ++g) {
                        const std::array<hsize_t, 2> at{g, 0};
                        h5::write_raw_chunk(dg.id(), at, stored[1 + g][j]); // row g is one chunk
                    }
                    write_units(dg.id(), units);
                    h5::attach_dimension_scale(dg.id(), time_ds.id(), 1);
                }
            }
        }
    }
    if (l.control_slots > 0) {
        for (std::size_t r = 0; r < l.rules.size(); ++r) {
            h5::group g = h5::open_group(root, "/control/" + l.rules[r]);
            h5::dataset ds = h5::open_dataset(g.id(), "samples");
            h5::ensure_extent0(ds.id(), l.n_samples);
            h5::dataset md = h5::open_dataset(g.id(), "maneuvers");
            h5::ensure_extent0(md.id(), l.n_samples * l.control_slots);
            write_summary_table(g.id(), "summary", control_sample_columns(), tables_.control[r], options_.gzip_level);
        }
    }
    h5::write_attribute(root, "status", "complete");
    h5::write_attribute(root, "completion_time", utc_now_iso8601());
    h5::flush(file_);
    finalized_ = true;
}

void result_writer::close()
{
    if (!file_.valid()) return;
    // The handle is closed whatever happens before (a failed flush must not leave HDF5 an open file to flush
    // again from its exit handler); the first error is reported.
    std::exception_ptr failure;
    try {
        if (dirty_ && !finalized_) checkpoint();
        h5::flush(file_);
    } catch (...) {
        failure = std::current_exception();
    }
    try {
        h5::close(file_);
    } catch (...) {
        if (!failure) failure = std::current_exception();
    }
    release_reserved_blocks(path_);
    if (failure) std::rethrow_exception(failure);
}

void result_writer::require_space(std::uint64_t bytes)
{
    // Margin: the flushes rewrite metadata (B-tree nodes, attributes) and a checkpoint is as large as the last.
    constexpr std::uint64_t metadata_margin = std::uint64_t{4} << 20;
    const std::uint64_t need = bytes + 2 * last_checkpoint_bytes_ + metadata_margin;
    // Held, not only checked: the blocks are this file's before HDF5 writes into them (output_file.hpp).
    const int fd = h5::posix_descriptor(file_);
    const block_reservation r = fd >= 0 ? reserve_blocks(fd, need) : block_reservation::unsupported;
    if (r == block_reservation::reserved) return;
    const std::uint64_t have = available_bytes(path_);
    if (r == block_reservation::no_space || have < need)
        throw disk_space_error(fmt::format("{}: disk nearly full ({:.1f} MB free, the next chunk needs about {:.1f} "
                                           "MB); the file holds every completed chunk: free space, then finish "
                                           "with --resume",
                                           path_.string(), static_cast<double>(have) / 1e6,
                                           static_cast<double>(need) / 1e6));
}

} // namespace relmc
