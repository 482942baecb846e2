// The relmc result file; see result_file.hpp and docs/hdf5-schema.md.
#include "relmc/engine/result_file.hpp"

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

namespace {

std::string join(const std::vector<std::string>& v, const char* sep)
{
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
    return s;
}

constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();
constexpr std::uint64_t state_magic = 0x3154534d4c4552ULL; // "RELMST1" little-endian
constexpr std::uint64_t state_format = 1;
constexpr const char* reserved_truth = "truth";
// What every stored rotating-frame velocity is (v_DC_H, the truth tables' vx0.. and the model errors).
constexpr const char* rotating_velocity_description =
    "rotating-frame rate: d/dt of the LVLH coordinates, frame angular velocity including the chief's perturbing "
    "acceleration";
const std::vector<std::string> lvlh_components{"x (radial)", "y (along-track)", "z (orbit normal)"};
// The /checkpoint state datasets: HDF5 chunks of 65536 words, deflated at level 1 (written often: speed over size);
// a checkpoint stores its whole chunks in batches of 16 (1 MiB words), so that the state never exists twice in memory.
constexpr std::size_t checkpoint_chunk_words = 65536;
constexpr int checkpoint_gzip_level = 1;
constexpr std::size_t checkpoint_batch_chunks = 16;

using ck = column_def::kind;

// Row with every f64 column NaN (fill value of the tables).
template <class Row>
Row nan_row(std::span<const column_def> cols)
{
    Row r{};
    for (const auto& c : cols)
        if (c.type == ck::f64) std::memcpy(reinterpret_cast<char*>(&r) + c.offset, &nan_v, sizeof nan_v);
    return r;
}

// One row of a summary table: statistics of one column over the samples with status 0.
struct summary_row {
    char column[32];
    char units[16];
    std::uint64_t count;     // finite values among rows with status 0
    std::uint64_t nonfinite; // NaN / inf among rows with status 0
    std::uint64_t excluded;  // rows with status != 0
    double mean, rms, min, max, p50, p90, p99;
};

const std::array<const char*, 8> stat_names{"count", "mean", "rms", "min", "max", "p50", "p90", "p99"};

struct row_types {
    h5::datatype mem;
    h5::datatype file;
};

row_types make_row_types(std::span<const column_def> cols, std::size_t struct_size)
{
    h5::compound_builder b(struct_size);
    for (const auto& c : cols) {
        switch (c.type) {
        case ck::u64: b.add(c.name, c.offset, H5T_NATIVE_UINT64, H5T_STD_U64LE); break;
        case ck::i32: b.add(c.name, c.offset, H5T_NATIVE_INT32, H5T_STD_I32LE); break;
        case ck::f64: b.add(c.name, c.offset, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE); break;
        }
    }
    return {b.memory_type(), b.file_type()};
}

row_types summary_types()
{
    h5::compound_builder b(sizeof(summary_row));
    const h5::datatype s32 = h5::string_type(32);
    const h5::datatype s16 = h5::string_type(16);
    b.add("column", offsetof(summary_row, column), s32.id(), s32.id());
    b.add("units", offsetof(summary_row, units), s16.id(), s16.id());
    b.add("count", offsetof(summary_row, count), H5T_NATIVE_UINT64, H5T_STD_U64LE);
    b.add("nonfinite", offsetof(summary_row, nonfinite), H5T_NATIVE_UINT64, H5T_STD_U64LE);
    b.add("excluded", offsetof(summary_row, excluded), H5T_NATIVE_UINT64, H5T_STD_U64LE);
    b.add("mean", offsetof(summary_row, mean), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
    b.add("rms", offsetof(summary_row, rms), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
    b.add("min", offsetof(summary_row, min), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
    b.add("max", offsetof(summary_row, max), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
    b.add("p50", offsetof(summary_row, p50), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
    b.add("p90", offsetof(summary_row, p90), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
    b.add("p99", offsetof(summary_row, p99), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
    return {b.memory_type(), b.file_type()};
}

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

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ULL) noexcept
{
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

// Checksum of the checkpoint words (word-wise multiply-xorshift; detects torn or partial writes), fed in pieces.
class word_hasher {
public:
    explicit word_hasher(std::size_t n_words) noexcept : h_(0x9E3779B97F4A7C15ULL ^ n_words) {}
    void add(const std::uint64_t* w, std::size_t n) noexcept
    {
        for (std::size_t i = 0; i < n; ++i) {
            h_ = (h_ ^ w[i]) * 0xBF58476D1CE4E5B9ULL;
            h_ ^= h_ >> 31;
        }
    }
    [[nodiscard]] std::uint64_t value() const noexcept { return h_; }

private:
    std::uint64_t h_;
};

std::uint64_t word_checksum(const std::uint64_t* w, std::size_t n) noexcept
{
    word_hasher h(n);
    h.add(w, n);
    return h.value();
}

std::uint64_t layout_fingerprint(const result_layout& l)
{
    std::ostringstream s;
    for (const auto& r : l.rules) s << r << '\x1f';
    s << '\x1e';
    for (const auto& m : l.models) s << m << '\x1f';
    s << '\x1e';
    for (double t : l.time) s << std::bit_cast<std::uint64_t>(t) << ',';
    s << '\x1e' << l.time_units << '\x1e' << l.n_samples << '\x1e' << l.chunk_size << '\x1e';
    for (const auto& m : l.time_metrics) s << m.name << '\x1f' << m.units << '\x1f';
    s << '\x1e' << l.n_trajectories << '\x1e' << l.precision_bits;
    if (l.control_slots > 0) s << '\x1e' << "control" << '\x1f' << l.control_slots << '\x1f' << l.control_revolutions;
    const std::string str = s.str();
    return fnv1a(str.data(), str.size());
}

bool valid_name(const std::string& n)
{
    if (n.empty() || n.size() > 63 || n == "." || n == "..") return false;
    return std::all_of(n.begin(), n.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
    });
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

std::string model_group(const result_layout& l, std::size_t r, std::size_t m)
{
    return "/results/" + l.rules[r] + "/" + (m == result_writer::npos ? std::string(reserved_truth) : l.models[m]);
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
    std::vector<summary_row> rows;
    for (std::size_t i = 0; i < cols.size(); ++i) {
        if (cols[i].type != ck::f64) continue;
        const scalar_accumulator& acc = stats.column(i);
        const auto s = acc.summary();
        summary_row r{};
        copy_fixed(r.column, sizeof r.column, cols[i].name);
        copy_fixed(r.units, sizeof r.units, cols[i].units);
        r.count = s.count;
        r.nonfinite = acc.nonfinite_count();
        r.excluded = stats.excluded();
        r.mean = s.mean;
        r.rms = s.rms;
        r.min = s.min;
        r.max = s.max;
        r.p50 = s.p50;
        r.p90 = s.p90;
        r.p99 = s.p99;
        rows.push_back(r);
    }
    h5::unlink_if_exists(loc, name);
    const auto types = summary_types();
    const hsize_t n = rows.size();
    h5::dataset_options o;
    o.chunk = {std::max<hsize_t>(1, n)};
    o.gzip_level = gzip;
    h5::dataset ds = h5::create_dataset(loc, name, types.file.id(), std::span<const hsize_t>(&n, 1), {}, o);
    if (n > 0) h5::write_all(ds.id(), types.mem.id(), rows.data());
    h5::write_attribute_strings(ds.id(), "units", std::vector<std::string>{"", "", "1", "1", "1", "(units column)",
                                                                           "(units column)", "(units column)",
                                                                           "(units column)", "(units column)",
                                                                           "(units column)", "(units column)"});
    h5::write_attribute(ds.id(), "description",
                        "statistics of each numeric column of `samples` over the rows with status 0; quantile k = "
                        "ceil(q n) order statistic within quantile_relative_accuracy");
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

std::vector<std::uint64_t> read_u64_dataset(hid_t ds)
{
    std::vector<std::uint64_t> v(h5::element_count(ds));
    if (!v.empty()) h5::read_all(ds, H5T_NATIVE_UINT64, v.data());
    return v;
}

// [bytes] uncompressed size of what append() writes for a chunk of `samples` rows holding `trajectories`
// trajectory samples (an upper bound of the compressed size on disk, chunk indexes aside).
std::uint64_t chunk_bytes(const result_layout& l, std::uint64_t samples, std::uint64_t trajectories)
{
    const std::uint64_t R = l.rules.size();
    const std::uint64_t M = l.models.size();
    const std::uint64_t T = l.time.size();
    std::uint64_t b = samples * R * (M * sizeof(model_sample_row) + sizeof(truth_sample_row));
    b += samples * sizeof(sample_input_row); // the /samples table
    b += trajectories * R * (T + (1 + M) * 6 * T) * sizeof(double);
    if (l.control_slots > 0) {
        b += samples * R * (sizeof(control_sample_row) + l.control_slots * sizeof(control_maneuver_row));
        b += trajectories * R * l.control_revolutions * 3 * sizeof(double);
    }
    return b;
}

} // namespace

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
    if (n_trajectories > n_samples) fail("n_trajectories > n_samples");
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
      precision_bits_(l.precision_bits),
      table_stats_(l.rules.size(), l.models.size(), l.control_slots > 0, l.precision_bits)
{
    if (chunk_index >= l.n_chunks())
        throw std::out_of_range("chunk index " + std::to_string(chunk_index) + " >= " + std::to_string(l.n_chunks()));
    n_traj_ = first_ >= l.n_trajectories ? 0 : std::min(size_, l.n_trajectories - first_);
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

std::span<control_sample_row> chunk_data::control_rows(std::size_t r)
{
    return n_slots_ ? std::span<control_sample_row>(control_rows_.data() + r * size_, size_) : std::span<control_sample_row>{};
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
    return n_slots_ ? std::span<const control_maneuver_row>(maneuver_rows_.data() + r * size_ * n_slots_,
                                                            size_ * n_slots_)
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
    result_statistics s(n_rules_, n_models_, n_slots_ > 0, precision_bits_);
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
std::span<truth_sample_row> chunk_data::truth_rows(std::size_t r) { return {truth_rows_.data() + r * size_, size_}; }
std::span<const truth_sample_row> chunk_data::truth_rows(std::size_t r) const
{
    return {truth_rows_.data() + r * size_, size_};
}
time_series_accumulator& chunk_data::time_stats(std::size_t r, std::size_t m, std::size_t k)
{
    time_series_accumulator& a = stats_.at((r * n_models_ + m) * n_metrics_ + k);
    if (a.size() == 0 && n_times_ > 0) a = time_series_accumulator(n_times_, precision_bits_);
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
                   time_series_accumulator(layout_.time.size(), layout_.precision_bits));
    tables_ = result_statistics(layout_.rules.size(), layout_.models.size(), layout_.control_slots > 0,
                                layout_.precision_bits);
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
    h5::write_attribute_f64(root, "quantile_relative_accuracy", std::ldexp(1.0, -(l.precision_bits + 1)));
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

// f(i) for i in [0, n) on `threads` OpenMP threads (dynamic schedule); the first exception thrown is rethrown.
template <class F> void for_each_parallel(std::size_t n, int threads, F&& f)
{
    std::exception_ptr failure;
    const auto count = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, threads)) default(none) shared(f, count, failure)
    for (std::int64_t i = 0; i < count; ++i) {
        try {
            f(static_cast<std::size_t>(i));
        } catch (...) {
#pragma omp critical(relmc_parallel_failure)
            if (!failure) failure = std::current_exception();
        }
    }
    if (failure) std::rethrow_exception(failure);
}

template <class T> std::span<const unsigned char> bytes_of(std::span<const T> v) noexcept
{
    return {reinterpret_cast<const unsigned char*>(v.data()), v.size_bytes()};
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

void result_writer::write_checkpoint_slot(int slot)
{
    std::vector<std::uint64_t> w;
    w.push_back(state_magic);
    w.push_back(state_format);
    w.push_back(layout_fingerprint(layout_));
    w.push_back(done_.size());
    const std::size_t nwords = (done_.size() + 63) / 64;
    w.push_back(nwords);
    const std::size_t base = w.size();
    w.resize(base + nwords, 0);
    for (std::size_t c = 0; c < done_.size(); ++c)
        if (done_[c]) w[base + c / 64] |= std::uint64_t{1} << (c % 64);
    w.push_back(merged_.size());
    // The state is written in blocks, serialized one series at a time, so that it never exists twice in memory
    // (it is as large as the merged error-vs-time statistics). Pass 1 sizes it (the checksum is seeded with the
    // length; on the run's threads), pass 2 writes it.
    const int threads = std::max(1, options_.threads);
    std::uint64_t n = w.size();
    const auto n_series = static_cast<std::int64_t>(merged_.size());
#pragma omp parallel num_threads(threads) default(none) shared(n_series) reduction(+ : n)
    {
        std::vector<std::uint64_t> series;
#pragma omp for schedule(static)
        for (std::int64_t i = 0; i < n_series; ++i) {
            series.clear();
            merged_[static_cast<std::size_t>(i)].serialize(series);
            n += series.size();
        }
    }
    last_checkpoint_bytes_ = (n + 1) * sizeof(std::uint64_t);
    require_space(0);
    h5::dataset ds = h5::open_dataset(file_.id(), "/checkpoint/state_" + std::to_string(slot));
    const hsize_t total = n + 1;
    h5::set_extent(ds.id(), std::span<const hsize_t>(&total, 1));
    word_hasher hash(n);
    hsize_t offset = 0;
    // Whole HDF5 chunks of the state are filtered on options_.threads threads (the run's: this is the serial end of
    // a run) and stored as they are; the short last one goes through HDF5's filters. The same stored bytes.
    std::vector<std::vector<unsigned char>> stored;
    auto write_out = [&](bool last) {
        const std::size_t full = w.size() / checkpoint_chunk_words;
        if (!last && full < checkpoint_batch_chunks) return;
        stored.assign(full, {});
        for_each_parallel(full, threads, [&](std::size_t i) {
            const auto words =
                std::span<const std::uint64_t>(w).subspan(i * checkpoint_chunk_words, checkpoint_chunk_words);
            stored[i] = filter_chunk(bytes_of(words), sizeof(std::uint64_t), checkpoint_gzip_level);
        });
        for (std::size_t i = 0; i < full; ++i) {
            const std::array<hsize_t, 1> at{offset + i * checkpoint_chunk_words};
            h5::write_raw_chunk(ds.id(), at, stored[i]);
        }
        offset += full * checkpoint_chunk_words;
        w.erase(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(full * checkpoint_chunk_words));
        if (last && !w.empty()) {
            const hsize_t cnt = w.size();
            h5::write_block(ds.id(), H5T_NATIVE_UINT64, std::span<const hsize_t>(&offset, 1),
                            std::span<const hsize_t>(&cnt, 1), w.data());
            offset += cnt;
            w.clear();
        }
    };
    hash.add(w.data(), w.size());
    for (const auto& s : merged_) {
        write_out(false);
        const std::size_t at = w.size();
        s.serialize(w);
        hash.add(w.data() + at, w.size() - at);
    }
    w.push_back(hash.value());
    write_out(true);
}

void result_writer::checkpoint()
{
    if (!file_.valid()) throw std::logic_error("result_writer::checkpoint: file is closed");
    const int slot = active_slot_ == 0 ? 1 : 0;
    write_checkpoint_slot(slot);
    h5::flush(file_);
    active_slot_ = slot;
    dirty_ = false;
    last_checkpoint_ = std::chrono::steady_clock::now();
}

std::optional<result_checkpoint> read_result_checkpoint(const h5::file& file, const result_layout& layout)
{
    const std::uint64_t fp = layout_fingerprint(layout);
    const std::uint64_t n_chunks = layout.n_chunks();
    const std::size_t n_series = layout.rules.size() * layout.models.size() * layout.time_metrics.size();
    std::optional<result_checkpoint> best;
    std::size_t best_count = 0;
    for (int slot = 0; slot < 2; ++slot) {
        std::vector<std::uint64_t> w;
        try {
            h5::dataset ds = h5::open_dataset(file.id(), "/checkpoint/state_" + std::to_string(slot));
            w = read_u64_dataset(ds.id());
        } catch (const h5::error&) { // unreadable slot (interrupted write): ignore it
            continue;
        }
        if (w.size() < 7 || w[0] != state_magic || w[1] != state_format || w[2] != fp || w[3] != n_chunks) continue;
        if (word_checksum(w.data(), w.size() - 1) != w.back()) continue;
        try {
            std::span<const std::uint64_t> in(w.data() + 4, w.size() - 5);
            const std::uint64_t nwords = in.front();
            in = in.subspan(1);
            if (nwords != (n_chunks + 63) / 64 || in.size() < nwords + 1) continue;
            result_checkpoint cp;
            cp.slot = slot;
            cp.chunks.resize(n_chunks);
            std::size_t count = 0;
            for (std::size_t c = 0; c < n_chunks; ++c) {
                cp.chunks[c] = ((in[c / 64] >> (c % 64)) & 1U) != 0;
                count += cp.chunks[c] ? 1 : 0;
            }
            in = in.subspan(nwords);
            const std::uint64_t nseries = in.front();
            in = in.subspan(1);
            if (nseries != n_series) continue;
            for (std::uint64_t i = 0; i < nseries; ++i) cp.series.push_back(time_series_accumulator::deserialize(in));
            if (!in.empty()) continue;
            if (!best || count > best_count) {
                best_count = count;
                best = std::move(cp);
            }
        } catch (const std::invalid_argument&) {
            continue;
        }
    }
    return best;
}

void result_writer::load_checkpoint()
{
    std::optional<result_checkpoint> cp = read_result_checkpoint(file_, layout_);
    if (!cp) return;
    done_ = std::move(cp->chunks);
    merged_ = std::move(cp->series);
    active_slot_ = cp->slot;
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
    // Every error-vs-time column (count, mean, rms, min, max, p50, p90, p99 of each merged series) computed and
    // filtered as stored (one HDF5 chunk a dataset) on the run's threads: this is the serial end of a run.
    std::vector<std::array<std::vector<unsigned char>, stat_names.size()>> evt_stored(merged_.size());
    for_each_parallel(merged_.size(), options_.threads, [&](std::size_t p) {
        const auto s = merged_[p].summaries();
        std::vector<std::uint64_t> count(T);
        std::array<std::vector<double>, stat_names.size() - 1> cols;
        for (auto& c : cols) c.resize(T);
        for (hsize_t t = 0; t < T; ++t) {
            count[t] = s[t].count;
            cols[0][t] = s[t].mean;
            cols[1][t] = s[t].rms;
            cols[2][t] = s[t].min;
            cols[3][t] = s[t].max;
            cols[4][t] = s[t].p50;
            cols[5][t] = s[t].p90;
            cols[6][t] = s[t].p99;
        }
        evt_stored[p][0] = filter_chunk(bytes_of(std::span<const std::uint64_t>(count)), 8, options_.gzip_level);
        for (std::size_t j = 1; j < stat_names.size(); ++j)
            evt_stored[p][j] = filter_chunk(bytes_of(std::span<const double>(cols[j - 1])), 8, options_.gzip_level);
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
                "RMS, min, max and order-statistic quantiles k = ceil(q n)");
            for (std::size_t k = 0; k < l.time_metrics.size(); ++k) {
                const auto& stored = evt_stored[(r * l.models.size() + m) * l.time_metrics.size() + k];
                h5::group mg = h5::create_group(evt.id(), l.time_metrics[k].name);
                h5::dataset_options o;
                o.chunk = {T};
                o.gzip_level = options_.gzip_level;
                for (std::size_t j = 0; j < stat_names.size(); ++j) {
                    h5::dataset d = h5::create_dataset(mg.id(), stat_names[j], j == 0 ? H5T_STD_U64LE : H5T_IEEE_F64LE,
                                                       std::span<const hsize_t>(&T, 1), {}, o);
                    const std::array<hsize_t, 1> origin{0};
                    h5::write_raw_chunk(d.id(), origin, stored[j]); // the dataset is one chunk
                    write_units(d.id(), j == 0 ? std::string("1") : l.time_metrics[k].units);
                    h5::attach_dimension_scale(d.id(), time_ds.id(), 0);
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

// ---------------------------------------------------------------------------------------------------------
// reader

result_layout read_result_layout(const std::filesystem::path& path)
{
    h5::file f;
    try {
        f = h5::open_file_unlocked(path);
    } catch (const h5::error& e) {
        throw result_file_error(std::string("cannot open result file: ") + e.what());
    }
    const hid_t root = f.id();
    if (!h5::has_attribute(root, "schema_version"))
        throw result_file_error(path.string() + " is not a relmc result file (no schema_version attribute)");
    const auto v = h5::read_attribute_i64(root, "schema_version");
    if (v != result_schema_version)
        throw result_file_error(path.string() + ": schema_version " + std::to_string(v) + ", this engine reads " +
                                std::to_string(result_schema_version));
    result_layout l;
    l.rules = h5::read_attribute_strings(root, "rules");
    l.models = h5::read_attribute_strings(root, "models");
    l.n_samples = h5::read_attribute_u64(root, "samples_total");
    l.chunk_size = h5::read_attribute_u64(root, "chunk_size");
    l.n_trajectories = h5::read_attribute_u64(root, "n_trajectories");
    l.precision_bits = static_cast<int>(h5::read_attribute_i64(root, "quantile_precision_bits"));
    if (h5::exists(root, "control")) {
        h5::group cg = h5::open_group(root, "control");
        l.control_slots = h5::read_attribute_u64(cg.id(), "maneuver_slots");
        l.control_revolutions = h5::read_attribute_u64(cg.id(), "revolutions");
    }
    {
        h5::dataset t = h5::open_dataset(root, "/time/t");
        l.time.resize(h5::element_count(t.id()));
        h5::read_all(t.id(), H5T_NATIVE_DOUBLE, l.time.data());
        l.time_units = h5::read_attribute_string(t.id(), "units");
    }
    {
        h5::group res = h5::open_group(root, "results");
        const auto names = h5::read_attribute_strings(res.id(), "time_metrics");
        const auto units = h5::read_attribute_strings(res.id(), "time_metric_units");
        l.time_metrics.clear();
        for (std::size_t i = 0; i < names.size() && i < units.size(); ++i) l.time_metrics.push_back({names[i], units[i]});
    }
    return l;
}

std::string read_study_text(const std::filesystem::path& path)
{
    h5::file f = h5::open_file_unlocked(path);
    return h5::read_string_dataset(f.id(), "/study/text");
}

namespace {

// Rows per status code of a per-sample table's status column (read alone, chunk by chunk).
std::vector<std::pair<std::int32_t, std::uint64_t>> count_statuses(hid_t ds)
{
    h5::compound_builder b(sizeof(std::int32_t));
    b.add(column(truth_column::status).name, 0, H5T_NATIVE_INT32, H5T_STD_I32LE);
    const h5::datatype mem = b.memory_type();
    const hsize_t n = h5::dims(ds).at(0);
    std::map<std::int32_t, std::uint64_t> counts;
    std::vector<std::int32_t> status;
    for (hsize_t first = 0; first < n; first += 1U << 16) {
        const hsize_t cnt = std::min<hsize_t>(1U << 16, n - first);
        status.resize(cnt);
        h5::read_block(ds, mem.id(), std::span<const hsize_t>(&first, 1), std::span<const hsize_t>(&cnt, 1),
                       status.data());
        for (std::int32_t v : status) ++counts[v];
    }
    return {counts.begin(), counts.end()};
}

// The median and p90 of pos_err_max from a model's summary table.
result_info::model_headline read_model_headline(hid_t summary, const std::string& model)
{
    const auto types = summary_types();
    std::vector<summary_row> rows(h5::element_count(summary));
    if (!rows.empty()) h5::read_all(summary, types.mem.id(), rows.data());
    result_info::model_headline h{model, nan_v, nan_v};
    for (const auto& r : rows)
        if (std::string_view(r.column) == column(model_column::pos_err_max).name) {
            h.pos_err_max_p50 = r.p50;
            h.pos_err_max_p90 = r.p90;
        }
    return h;
}

std::string fmt_g3(double v)
{
    std::ostringstream s;
    s << std::setprecision(3) << v;
    return s.str();
}

} // namespace

std::uint64_t estimate_file_bytes(const result_layout& l)
{
    const std::uint64_t chunks = l.n_chunks();
    const std::uint64_t T = l.time.size();
    const std::uint64_t pairs = l.rules.size() * l.models.size() * l.time_metrics.size();
    std::uint64_t b = chunk_bytes(l, l.n_samples, l.n_trajectories);
    b += l.n_samples * sizeof(std::uint64_t);                      // /sample_index
    b += chunks * (64 + l.rules.size() * (l.models.size() + 1) * 64); // progress flags and chunk index entries
    b += pairs * T * (8 * sizeof(double) + 2 * 64 * sizeof(std::uint64_t)); // error-vs-time tables, checkpoints
    return b + (std::uint64_t{1} << 20);                            // skeleton, attributes, study text
}

void verify_result_file(const std::filesystem::path& path)
{
    h5::file f;
    try {
        f = h5::open_file_unlocked(path);
    } catch (const h5::error& e) {
        throw result_file_error(path.string() + ": cannot be opened as HDF5: " + e.what());
    }
    try {
        // The checkpoint slots carry their own checksums and a damaged slot is skipped (result_file.hpp).
        h5::verify_datasets(f.id(), "/checkpoint/");
    } catch (const h5::error& e) {
        throw result_file_error(path.string() + ": " + e.what());
    }
}

result_info read_result_info(const std::filesystem::path& path)
{
    const result_layout l = read_result_layout(path);
    h5::file f = h5::open_file_unlocked(path);
    const hid_t root = f.id();
    result_info i;
    i.path = path;
    i.schema_version = h5::read_attribute_i64(root, "schema_version");
    i.engine_version = h5::read_attribute_string(root, "engine_version");
    i.engine_commit = h5::read_attribute_string(root, "engine_commit");
    i.creation_time = h5::read_attribute_string(root, "creation_time");
    if (h5::has_attribute(root, "completion_time"))
        i.completion_time = h5::read_attribute_string(root, "completion_time");
    i.study_name = h5::read_attribute_string(root, "study_name");
    i.status = h5::read_attribute_string(root, "status");
    i.seed = h5::read_attribute_u64(root, "seed");
    if (h5::exists(root, "truth")) {
        const h5::group g = h5::open_group(root, "truth");
        i.truth_integrator = h5::read_attribute_string(g.id(), "integrator");
        i.truth_accuracy = h5::read_attribute_f64(g.id(), "accuracy");
        i.truth_forces = h5::read_attribute_strings(g.id(), "forces");
        if (h5::has_attribute(g.id(), "epoch")) i.truth_epoch = h5::read_attribute_string(g.id(), "epoch");
        for (const std::string& name : i.truth_forces) {
            if (!h5::exists(g.id(), name.c_str())) continue; // files written before the records
            const h5::group fg = h5::open_group(g.id(), name);
            i.truth_force_records.push_back({name, h5::read_attribute_strings(fg.id(), "parameter_names"),
                                             h5::read_attribute_strings(fg.id(), "parameter_values")});
        }
    }
    if (h5::exists(root, "models")) {
        const h5::group g = h5::open_group(root, "models");
        for (const std::string& name : l.models) {
            const h5::group mg = h5::open_group(g.id(), name);
            model_record m{name, h5::read_attribute_string(mg.id(), "source"),
                           h5::read_attribute_string(mg.id(), "validity"),
                           h5::read_attribute_strings(mg.id(), "option_names"),
                           h5::read_attribute_f64s(mg.id(), "option_values")};
            i.model_records.push_back(std::move(m));
        }
    }
    i.samples_total = l.n_samples;
    i.samples_done = h5::read_attribute_u64(root, "samples_done");
    i.chunks_total = l.n_chunks();
    i.chunks_done = h5::read_attribute_u64(root, "chunks_done");
    i.chunk_size = l.chunk_size;
    i.n_trajectories = l.n_trajectories;
    i.rules = l.rules;
    i.models = l.models;
    i.time = l.time;
    i.time_units = l.time_units;
    for (std::size_t r = 0; r < l.rules.size(); ++r) {
        result_info::rule_headline h;
        h.rule = l.rules[r];
        h5::dataset truth = h5::open_dataset(root, model_group(l, r, result_writer::npos) + "/samples");
        h.status_counts = count_statuses(truth.id());
        for (std::size_t m = 0; m < l.models.size(); ++m) {
            const std::string summary = model_group(l, r, m) + "/summary";
            if (!h5::exists(root, summary)) continue;
            h5::dataset ds = h5::open_dataset(root, summary);
            h.models.push_back(read_model_headline(ds.id(), l.models[m]));
        }
        i.headlines.push_back(std::move(h));
    }
    i.objects = h5::describe_objects(root);
    return i;
}

void print_result_summary(const result_info& i, std::ostream& out)
{
    out << "file:      " << i.path.string() << "\n";
    out << "study:     " << i.study_name << " (seed " << i.seed << ")\n";
    out << "engine:    relmc " << i.engine_version << " (" << i.engine_commit << "), schema " << i.schema_version
        << ", created " << i.creation_time;
    if (!i.completion_time.empty()) out << ", completed " << i.completion_time;
    out << "\n";
    out << "status:    " << i.status << ", " << i.samples_done << " / " << i.samples_total
        << " samples written (chunks " << i.chunks_done << " / " << i.chunks_total << " of " << i.chunk_size << ")\n";
    out << "rules:     " << i.rules.size() << ": " << join(i.rules, ", ") << "\n";
    out << "models:    " << i.models.size() << ": " << join(i.models, ", ") << "\n";
    // One line "<prefix><name>: a = 1, b = 2" of a model's options or a force's parameters (none if it has none).
    const auto named_values = [&out](std::string_view prefix, const std::string& name, const auto& names,
                                     const auto& values) {
        if (names.empty()) return;
        out << prefix << name << ":";
        for (std::size_t q = 0; q < names.size() && q < values.size(); ++q)
            out << (q == 0 ? " " : ", ") << names[q] << " = " << values[q];
        out << "\n";
    };
    for (const model_record& m : i.model_records) named_values("options:   ", m.name, m.option_names, m.option_values);
    if (!i.truth_integrator.empty())
        out << "truth:     " << i.truth_integrator << ", accuracy " << i.truth_accuracy << ", forces "
            << join(i.truth_forces, ", ") << (i.truth_epoch.empty() ? "" : ", epoch " + i.truth_epoch) << "\n";
    for (const force_record& r : i.truth_force_records)
        named_values("  ", r.name, r.parameter_names, r.parameter_values);
    out << "time grid: " << i.time.size() << " points";
    if (!i.time.empty()) out << ", " << i.time.front() << " .. " << i.time.back() << " [" << i.time_units << "]";
    out << "; trajectories stored for " << i.n_trajectories << " samples\n";
    out << "\nSamples by status, and the maximum position error over the grid [m] of the best and worst model\n"
           "(median / p90 over the valid samples; status 0 = ok, others are excluded from every statistic)\n";
    std::size_t width = 4;
    for (const auto& h : i.headlines) width = std::max(width, h.rule.size());
    const auto w = static_cast<int>(width);
    out << "  " << std::left << std::setw(w) << "rule"
        << "  " << std::setw(34) << "samples by status"
        << "  " << std::setw(30) << "best model"
        << "  "
        << "worst model\n";
    for (const auto& h : i.headlines) {
        std::string counts;
        for (const auto& [code, n] : h.status_counts)
            counts += (counts.empty() ? "" : ", ") + std::string(sample_status_name(code)) + " " + std::to_string(n);
        std::string best = "(not finalized)";
        std::string worst;
        const auto by_median = [](const result_info::model_headline& a, const result_info::model_headline& b) {
            return a.pos_err_max_p50 < b.pos_err_max_p50;
        };
        if (!h.models.empty()) {
            const auto lo = std::min_element(h.models.begin(), h.models.end(), by_median);
            const auto hi = std::max_element(h.models.begin(), h.models.end(), by_median);
            best = lo->model + " " + fmt_g3(lo->pos_err_max_p50) + " / " + fmt_g3(lo->pos_err_max_p90);
            worst = hi->model + " " + fmt_g3(hi->pos_err_max_p50) + " / " + fmt_g3(hi->pos_err_max_p90);
        }
        out << "  " << std::setw(w) << h.rule << "  " << std::setw(34) << counts << "  " << std::setw(30) << best
            << "  " << worst << "\n";
    }
    out << std::right << "\n" << i.objects.size() << " objects; `relmc info --datasets` lists every dataset\n";
}

void print_result_datasets(const result_info& i, std::ostream& out)
{
    std::size_t width = 0;
    for (const auto& o : i.objects)
        if (!o.is_group) width = std::max(width, o.path.size());
    for (const auto& o : i.objects) {
        if (o.is_group) continue;
        std::string shape;
        if (o.dims.empty()) {
            shape = "scalar";
        } else {
            for (std::size_t k = 0; k < o.dims.size(); ++k) shape += (k ? " x " : "") + std::to_string(o.dims[k]);
        }
        std::string type = o.type;
        if (type.rfind("compound{", 0) == 0) {
            const auto n = static_cast<std::size_t>(std::count(type.begin(), type.end(), ',')) + 1;
            type = "table(" + std::to_string(n) + " columns)";
        }
        out << std::left << std::setw(static_cast<int>(width)) << o.path << "  " << std::setw(14) << shape << "  "
            << std::setw(18) << type;
        if (!o.units.empty()) out << "  [" << o.units << "]";
        out << std::right << "\n";
    }
}

} // namespace relmc
