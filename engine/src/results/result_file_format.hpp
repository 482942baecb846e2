// What the result file's writer (result_file.cpp), its chunk model (result_chunk.cpp) and its reader
// (result_reader.cpp) share about the file's format: the reserved group name of the truth, the NaN fill rows, the
// summary tables' row type, HDF5 compound types of the column tables, the names a group may have, and the bytes a
// chunk of results takes. Private to engine/src.
#pragma once

#include "parallel/first_failure.hpp"
#include "relmc/engine/results/chunk_filter.hpp"
#include "relmc/engine/results/result_file.hpp"

#include <omp.h>

#include <malloc.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstddef>
#include <cstring>
#include <ctime>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <vector>

namespace relmc::result_format {

constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();
constexpr const char* reserved_truth = "truth";

using ck = column_def::kind;

// Row with every f64 column NaN (fill value of the tables).
template <class Row> Row nan_row(std::span<const column_def> cols)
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
    double mean, rms, min, max, p1, p5, p25, p50, p75, p90, p95, p99;
};

// A row of a per-sweep-point summary table: the sweep point, then the summary row of one column at it.
struct sweep_summary_row {
    std::uint64_t sweep_point; // row of /sweep/points
    summary_row s;
};

struct row_types {
    h5::datatype mem;
    h5::datatype file;
};

inline row_types make_row_types(std::span<const column_def> cols, std::size_t struct_size)
{
    h5::compound_builder b(struct_size);
    for (const auto& c : cols) {
        switch (c.type) {
        case ck::u64:
            b.add(c.name, c.offset, H5T_NATIVE_UINT64, H5T_STD_U64LE);
            break;
        case ck::i32:
            b.add(c.name, c.offset, H5T_NATIVE_INT32, H5T_STD_I32LE);
            break;
        case ck::f64:
            b.add(c.name, c.offset, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
            break;
        }
    }
    return {b.memory_type(), b.file_type()};
}

// The summary row's columns after `column`, `units` and the three counts, in order (file and docs use these names).
inline constexpr std::array<const char*, 12> summary_value_names{"mean", "rms", "min", "max", "p1",  "p5",
                                                                 "p25",  "p50", "p75", "p90", "p95", "p99"};

// The summary table's compound type (sweep = false) or the per-sweep-point one (a `sweep_point` column first).
inline row_types summary_types(bool sweep = false)
{
    const std::size_t base = sweep ? offsetof(sweep_summary_row, s) : 0;
    h5::compound_builder b(sweep ? sizeof(sweep_summary_row) : sizeof(summary_row));
    const h5::datatype s32 = h5::string_type(32);
    const h5::datatype s16 = h5::string_type(16);
    if (sweep) b.add("sweep_point", offsetof(sweep_summary_row, sweep_point), H5T_NATIVE_UINT64, H5T_STD_U64LE);
    b.add("column", base + offsetof(summary_row, column), s32.id(), s32.id());
    b.add("units", base + offsetof(summary_row, units), s16.id(), s16.id());
    b.add("count", base + offsetof(summary_row, count), H5T_NATIVE_UINT64, H5T_STD_U64LE);
    b.add("nonfinite", base + offsetof(summary_row, nonfinite), H5T_NATIVE_UINT64, H5T_STD_U64LE);
    b.add("excluded", base + offsetof(summary_row, excluded), H5T_NATIVE_UINT64, H5T_STD_U64LE);
    for (std::size_t j = 0; j < summary_value_names.size(); ++j)
        b.add(summary_value_names[j], base + offsetof(summary_row, mean) + j * sizeof(double), H5T_NATIVE_DOUBLE,
              H5T_IEEE_F64LE);
    return {b.memory_type(), b.file_type()};
}

// Whether n may name a rule or model group (HDF5-safe, no path separators).
inline bool valid_name(const std::string& n)
{
    if (n.empty() || n.size() > 63 || n == "." || n == "..") return false;
    return std::all_of(n.begin(), n.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
    });
}

// Bytes of a chunk of `samples` samples, `trajectories` of them with trajectories, in memory.
inline std::uint64_t chunk_bytes(const result_layout& l, std::uint64_t samples, std::uint64_t trajectories)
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

inline std::string join(const std::vector<std::string>& v, const char* sep)
{
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
    return s;
}

inline std::string model_group(const result_layout& l, std::size_t r, std::size_t m)
{
    return "/results/" + l.rules[r] + "/" + (m == result_writer::npos ? std::string(reserved_truth) : l.models[m]);
}

// The checkpoint's format and the hashing that guards it (result_checkpoint.cpp; the writer's resume reads it).
constexpr std::uint64_t state_magic = 0x3154534d4c4552ULL; // "RELMST1" little-endian

constexpr std::uint64_t state_format = 2; // 2: per-sweep-point groups, packed histogram counts

// The /checkpoint state datasets: HDF5 chunks of 65536 words, deflated at level 1 (written often: speed over size);
// a checkpoint stores its whole chunks in batches of 16 (1 MiB words), so that no more of the state than
// checkpoint_kept_words exists twice in memory.
constexpr std::size_t checkpoint_chunk_words = 65536;

constexpr int checkpoint_gzip_level = 1;

constexpr std::size_t checkpoint_batch_chunks = 16;

// [words] the serialized series a checkpoint keeps from its sizing pass for its writing pass (64 MiB): the default
// study's state is 2.2 M words, bench/studies/truth_dominated.toml's 3.7 M.
constexpr std::size_t checkpoint_kept_words = std::size_t{8} << 20;

inline std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ULL) noexcept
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

inline std::uint64_t word_checksum(const std::uint64_t* w, std::size_t n) noexcept
{
    word_hasher h(n);
    h.add(w, n);
    return h.value();
}

inline std::uint64_t layout_fingerprint(const result_layout& l)
{
    std::ostringstream s;
    for (const auto& r : l.rules) s << r << '\x1f';
    s << '\x1e';
    for (const auto& m : l.models) s << m << '\x1f';
    s << '\x1e';
    for (double t : l.time) s << std::bit_cast<std::uint64_t>(t) << ',';
    s << '\x1e' << l.time_units << '\x1e' << l.n_samples << '\x1e' << l.chunk_size << '\x1e';
    for (const auto& m : l.time_metrics) s << m.name << '\x1f' << m.units << '\x1f';
    s << '\x1e' << l.n_trajectories() << '\x1e' << l.precision_bits;
    if (l.sweep_points > 1) s << '\x1e' << "sweep" << '\x1f' << l.sweep_points;
    if (l.control_slots > 0) s << '\x1e' << "control" << '\x1f' << l.control_slots << '\x1f' << l.control_revolutions;
    const std::string str = s.str();
    return fnv1a(str.data(), str.size());
}

inline std::vector<std::uint64_t> read_u64_dataset(hid_t ds)
{
    std::vector<std::uint64_t> v(h5::element_count(ds));
    if (!v.empty()) h5::read_all(ds, H5T_NATIVE_UINT64, v.data());
    return v;
}

template <class T> inline std::span<const unsigned char> bytes_of(std::span<const T> v) noexcept
{
    return {reinterpret_cast<const unsigned char*>(v.data()), v.size_bytes()};
}

// ---- shared by the writer (result_file.cpp) and the skeleton it creates (result_skeleton.cpp) ----

// zlib allocates and frees ~270 kB of deflate state for every compressed HDF5 chunk. With glibc's default dynamic
// thresholds each free at the top of the heap trims it (brk), and on virtual machines the TLB shootdown of that
// trim cost milliseconds: it dominated append() (measured 50 ms per 64-sample chunk, 2 rules x 4 tables). Keep
// freed memory up to 256 MiB in the heap instead; this raises neither the peak RSS nor the work done. Process-wide,
// set once.
inline void tune_allocator_once()
{
    static const bool done = [] {
        mallopt(M_MMAP_THRESHOLD, 32 << 20);
        mallopt(M_TRIM_THRESHOLD, 256 << 20);
        return true;
    }();
    (void)done;
}

inline std::string utc_now_iso8601()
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
inline hsize_t table_chunk_rows(const result_layout& l)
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

// HDF5 chunk rows (samples) for trajectories: at most ~1 MiB per HDF5 chunk of a [K, T, 3] dataset, and a divisor
// of every run chunk's trajectory count but the last one's (which are then the offsets too: the rows are
// consecutive), so that every run chunk writes whole HDF5 chunks that no other chunk touches (filter_result_chunks;
// the last one's tail goes through HDF5's filters). With the first K samples kept that is a divisor of the chunk
// size, as before the trajectories were selected. One sample per HDF5 chunk would cost a deflate setup (~270 kB
// zeroed state) per sample, so selections with a common count a chunk do better than scattered ones.
// O(K): study_result_layout stores it in the layout (trajectory_chunk), the reader takes the file's.
inline hsize_t derived_trajectory_chunk_rows(const result_layout& l)
{
    if (l.trajectory_samples.empty()) return 0; // no trajectory datasets (and what a file without them reads)
    const std::uint64_t per_sample = std::max<std::uint64_t>(1, l.time.size() * 3 * sizeof(double));
    const std::uint64_t cap = std::max<std::uint64_t>(1, (std::uint64_t{1} << 20) / per_sample);
    // gcd of the trajectory counts of the run chunks holding trajectories, the last one's left out: one pass over
    // the sorted list, counting runs of equal chunk index.
    std::uint64_t g = 0, pending = 0, chunk = std::numeric_limits<std::uint64_t>::max();
    for (const std::uint64_t i : l.trajectory_samples) {
        const std::uint64_t c = l.chunk_size == 0 ? 0 : i / l.chunk_size;
        if (c != chunk) {
            g = std::gcd(g, pending);
            pending = 0;
            chunk = c;
        }
        ++pending;
    }
    if (g == 0) g = std::max<std::uint64_t>(1, pending); // one run chunk holds them all
    std::uint64_t rows = 1;
    for (std::uint64_t d = std::min(cap, g); d >= 1; --d)
        if (g % d == 0) {
            rows = d;
            break;
        }
    return std::max<hsize_t>(1, std::min<std::uint64_t>(rows, l.n_trajectories()));
}

// The layout's stored choice (a file's own chunking, or study_result_layout's), else derived now (O(K)).
inline hsize_t trajectory_chunk_rows(const result_layout& l)
{
    return l.trajectory_chunk > 0 ? l.trajectory_chunk : derived_trajectory_chunk_rows(l);
}

inline void write_units(hid_t obj, std::string_view units)
{
    h5::write_attribute(obj, "units", units);
}

// The error-vs-time datasets of a metric: count, then the summary's values (result_file_format.hpp).
inline const std::array<const char*, 1 + summary_value_names.size()> stat_names{
    "count", "mean", "rms", "min", "max", "p1", "p5", "p25", "p50", "p75", "p90", "p95", "p99"};

} // namespace relmc::result_format
