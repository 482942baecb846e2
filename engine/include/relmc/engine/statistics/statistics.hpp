// Cross-sample statistics of scalar metrics: count, mean, RMS, min, max and quantiles, mergeable so that the
// result is bit-for-bit the same however the samples were split into chunks, threads or processes and in
// whatever order the parts were merged.
//
// How reproducibility is obtained (floating-point addition is not associative, so plain sums are not enough):
//  - Sums (of x and of x*x) are kept EXACTLY in a fixed-point superaccumulator (`exact_sum`): every finite
//    double is an integer multiple of 2^-1074, so the sum is held as a signed integer of 2^-1088 units in
//    32-bit digits carried in 64-bit limbs. Integer addition is associative, so the state after any sequence
//    of adds and merges of the same multiset of values is identical; `value()` rounds it once, to nearest
//    (ties to even). x*x is rounded to double before it is summed; that product depends on the sample only,
//    never on the grouping.
//  - mean = fl(S / n) with S the correctly rounded exact sum: relative error <= 2 u (u = 2^-53) against the
//    exact mean. rms = sqrt(fl(Q / n)) with Q the exactly summed rounded squares: relative error <= 2 u.
//  - min and max are order-independent; -0.0 is stored as +0.0 so that min(-0, +0) cannot depend on order.
//  - Quantiles come from a log-linear histogram with FIXED bucket boundaries (HDR-histogram style) over the whole
//    double range: the bucket of |x| is its IEEE-754 bit pattern shifted right by (52 - p), i.e. the binary
//    exponent and the top p mantissa bits. Bucket keys are pure bit operations (no libm), counts are integers, so
//    merging is exact and order-independent. Zeros are counted exactly and negative values have a mirrored
//    histogram. Nothing is clamped or collapsed: every bucket holds exactly the values inside its boundaries.
//    Quantile q is the order statistic x_(k), k = ceil(q n) (1-based, k clamped to [1, n]; q is rounded to a
//    multiple of 1e-6 before use so that 0.9 * 10 gives k = 9; no interpolation between order statistics); the
//    estimate is the midpoint of the bucket that holds x_(k), clamped to [min, max], with
//        |estimate - x_(k)| <= 2^-(p+1) |x_(k)|     for |x_(k)| >= 2^-1022 (normal doubles),
//    whatever the other values are (a bucket [2^e (1 + j 2^-p), 2^e (1 + (j+1) 2^-p)) has half-width 2^(e-p-1) <=
//    2^-(p+1) |x|), exact when x_(k) == 0, and exact for k == 1 (min) and k == n (max).
//    Default p = 7: relative error <= 2^-8 = 0.39 %, 128 buckets per binade (about 425 per decade).
//  - The logarithmic scheme (precision code percent_buckets = 13; relmc runs use it, statistics_precision_bits in
//    evaluate.hpp): the same IEEE key at 10 mantissa bits, with the 1024 fine buckets of a binade joined by a fixed
//    table into G = 36 buckets of mantissa [1 + s/1024, 1 + e/1024) each with e/s ratio (1024 + e) / (1024 + s) <=
//    51/50 (greedy from s = 0, integer arithmetic: the table is the same everywhere). The estimate is the bucket's
//    harmonic mean r = 2 lo hi / (lo + hi) (one rounding), so |r - x| / x <= (hi - lo) / (hi + lo) <= 1/101 for
//    every x in the bucket: percent_accuracy() = 0.991 % (the largest over the table, rounded up). Still pure bit
//    operations, integer counts and fixed boundaries; 36 buckets per binade (about 120 per decade), 0.56x the
//    buckets of p = 6 (0.78 %). Subnormal magnitudes (< 2^-1022) get midpoints and no relative bound.
//  - Non-finite values (NaN, +-inf) are not part of any statistic; they are counted in `nonfinite_count()`.
//
// Memory (sizes measured by allocated_limbs() / allocated_buckets() / allocated_bytes()): an exact_sum stores only
// the window of its 70 limbs that the added values touched (a few limbs for values spanning a few binades; 70 at
// most, 560 B), a sketch the dense window of buckets between the smallest and the largest |x| seen in counts of 1, 2,
// 4 or 8 bytes (bucket_counts.hpp: 1 byte while every count is < 256). A per-time accumulator of n values spanning
// D decades (min to max) therefore holds at most 2^p x 3.33 D x 9/8 + 4 buckets (1/8 growth slack) of 1 byte while
// every count is < 256, 2 bytes while < 65536 (its largest count decides), plus about 330 bytes of fixed state (sums,
// counts, min, max): p = 6, 15 decades: <= 3.6 k buckets, 4.1 kB measured for 65535 values spread over them
// (tests/engine/statistics/test_statistics.cpp). The logarithmic scheme: 120 x D x 9/8 + 4 buckets, 2.4 kB for those
// 65535 values.
//
// Units: the accumulators are unit-agnostic; whatever the caller adds (e.g. [m]) comes out in the same unit.
#pragma once

#include "relmc/engine/statistics/bucket_counts.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace relmc {

// Exact sum of doubles (fixed-point superaccumulator). See the header comment.
class exact_sum {
  public:
    // Add x exactly. NaN and +-inf are remembered and make value() NaN / +-inf. May allocate (std::bad_alloc).
    void add(double x);
    // add(x) for each x of xs in turn (the same state), faster for runs of values of similar magnitude.
    void add(std::span<const double> xs);
    // Add the exact value of another sum.
    void merge(const exact_sum& other);
    // The exact sum rounded once to the nearest double (ties to even); +-inf if it exceeds the double range.
    [[nodiscard]] double value() const noexcept;
    // Exact equality of the represented values (and of the non-finite flags).
    [[nodiscard]] bool operator==(const exact_sum& other) const noexcept;

    // Canonical serialization: equal values give equal words. `deserialize` consumes words from the front of
    // `in` and throws std::invalid_argument on malformed input.
    void serialize(std::vector<std::uint64_t>& out) const;
    [[nodiscard]] static exact_sum deserialize(std::span<const std::uint64_t>& in);

    static constexpr int n_limbs = 70;          //!< [-] 64-bit limbs, 32-bit digits each
    static constexpr int limb_bits = 32;        //!< [-] bits of a digit
    static constexpr int bit0_exponent = -1088; //!< [-] bit 0 of limb 0 weighs 2^-1088

    // Limbs held (memory diagnostics): only the window of limbs the added values touched is stored.
    [[nodiscard]] std::size_t allocated_limbs() const noexcept { return limb_.size(); }

  private:
    void normalize();
    void cover(int lo, int hi); // grow the window to hold limbs [lo, min(hi, n_limbs - 1)]
    [[nodiscard]] std::array<std::int64_t, n_limbs> normalized() const noexcept;

    std::vector<std::int64_t> limb_; //!< window: limb_[k] is limb first_ + k of the 70-limb number
    std::int32_t first_ = 0;
    std::uint32_t pending_ = 0; //!< [-] adds since the last carry propagation
    std::uint8_t special_ = 0;  //!< [-] bit 0: +inf seen, bit 1: -inf seen, bit 2: NaN seen
};

// Deterministic mergeable quantile sketch: log-linear histogram with fixed bucket boundaries.
class quantile_sketch {
  public:
    static constexpr int default_precision_bits = 7; //!< [-] 2^7 buckets per binade, rel. error <= 2^-8
    static constexpr int max_linear_precision_bits = 12;
    // Precision code of the logarithmic scheme (header comment): 36 buckets per binade, relative error <= 0.991 %.
    static constexpr int percent_buckets = 13;
    static constexpr int max_precision_bits = percent_buckets;

    // precision_bits p in [0, 12]: 2^p linear buckets per binade, relative error <= 2^-(p+1); p = percent_buckets:
    // the logarithmic ~1 % buckets.
    explicit quantile_sketch(int precision_bits = default_precision_bits);

    void add(double x); // finite x only (callers filter); -0.0 counts as zero. May allocate.
    // Throws std::invalid_argument if the precisions differ.
    void merge(const quantile_sketch& other);

    [[nodiscard]] int precision_bits() const noexcept { return p_; }
    [[nodiscard]] std::uint64_t count() const noexcept { return neg_.total + zero_ + pos_.total; }
    // Representative of the bucket holding the order statistic of 1-based rank k (1 <= k <= count()),
    // not yet clamped to [min, max]; NaN if k is out of range.
    [[nodiscard]] double value_at_rank(std::uint64_t k) const noexcept;
    // value_at_rank of every rank, ranks in ascending order, in one scan of each histogram (out.size() >=
    // ranks.size()).
    void values_at_ranks(std::span<const std::uint64_t> ranks, std::span<double> out) const noexcept;
    // Bound on the relative error of a quantile: 2^-(p+1), or percent_accuracy() for the logarithmic scheme.
    [[nodiscard]] double relative_accuracy() const noexcept;
    // The logarithmic scheme's bound: the largest (hi - lo) / (hi + lo) of its buckets, rounded up (0.991 %).
    [[nodiscard]] static double percent_accuracy() noexcept;
    // Buckets per binade of the logarithmic scheme (36).
    [[nodiscard]] static int percent_buckets_per_binade() noexcept;

    [[nodiscard]] bool operator==(const quantile_sketch& other) const noexcept;
    void serialize(std::vector<std::uint64_t>& out) const;
    [[nodiscard]] static quantile_sketch deserialize(std::span<const std::uint64_t>& in);

    // Number of histogram buckets currently allocated (memory diagnostics).
    [[nodiscard]] std::size_t allocated_buckets() const noexcept { return neg_.counts.size() + pos_.counts.size(); }
    // Heap bytes of the bucket windows (memory diagnostics).
    [[nodiscard]] std::size_t allocated_bytes() const noexcept
    {
        return neg_.counts.size() * neg_.counts.word_bytes() + pos_.counts.size() * pos_.counts.word_bytes();
    }

  private:
    struct store {
        std::int64_t offset = 0; //!< [-] key of counts[0]
        bucket_counts counts;    //!< [-] dense window of bucket counts
        std::uint64_t total = 0; //!< [-] sum of counts
        void add(std::int64_t key, std::uint64_t n);
        void merge(const store& other);
        [[nodiscard]] bool same_as(const store& other) const noexcept; // trimmed comparison
        void serialize(std::vector<std::uint64_t>& out) const;
        static store deserialize(std::span<const std::uint64_t>& in);
    };
    [[nodiscard]] std::int64_t key_of(double magnitude) const noexcept;
    [[nodiscard]] double midpoint_of(std::int64_t key) const noexcept;

    int p_;
    std::uint64_t zero_ = 0;
    store neg_; //!< histogram of |x| for x < 0
    store pos_; //!< histogram of x for x > 0
};

// The statistics reported for one metric.
struct stat_summary {
    std::uint64_t count = 0; //!< [-] finite values
    double mean = 0;         //!< [unit of the metric]; NaN when count == 0 (likewise below)
    double rms = 0;          //!< [unit] sqrt(mean of x^2)
    double min = 0;          //!< [unit]
    double max = 0;          //!< [unit]
    double p1 = 0;           //!< [unit] order statistic k = ceil(0.01 n)
    double p5 = 0;           //!< [unit] k = ceil(0.05 n)
    double p25 = 0;          //!< [unit] k = ceil(0.25 n)
    double p50 = 0;          //!< [unit] median, the lower one for even n: k = ceil(0.5 n)
    double p75 = 0;          //!< [unit] k = ceil(0.75 n)
    double p90 = 0;          //!< [unit] k = ceil(0.9 n)
    double p95 = 0;          //!< [unit] k = ceil(0.95 n)
    double p99 = 0;          //!< [unit] k = ceil(0.99 n)
};

// The quantile levels of a stat_summary, in percent, in member order (p1 .. p99).
inline constexpr std::array<unsigned, 8> summary_percents{1, 5, 25, 50, 75, 90, 95, 99};

// Mergeable accumulator of one scalar metric across samples.
class scalar_accumulator {
  public:
    explicit scalar_accumulator(int precision_bits = quantile_sketch::default_precision_bits);

    void add(double x); // may allocate (std::bad_alloc)
    void add(std::span<const double> xs);
    // Throws std::invalid_argument if the quantile precisions differ.
    void merge(const scalar_accumulator& other);

    [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
    [[nodiscard]] std::uint64_t nonfinite_count() const noexcept { return nonfinite_; }
    [[nodiscard]] double sum() const noexcept;  //!< correctly rounded exact sum; 0 when empty
    [[nodiscard]] double mean() const noexcept; //!< NaN when empty
    [[nodiscard]] double rms() const noexcept;  //!< NaN when empty
    [[nodiscard]] double min() const noexcept;  //!< NaN when empty
    [[nodiscard]] double max() const noexcept;  //!< NaN when empty
    // Quantile for q in [0, 1] (rounded to a multiple of 1e-6); NaN when empty or q outside [0, 1].
    [[nodiscard]] double quantile(double q) const noexcept;
    // Quantile of rational level num/den exactly: order statistic k = ceil(num * n / den) clamped to [1, n].
    [[nodiscard]] double quantile_ratio(std::uint64_t num, std::uint64_t den) const noexcept;
    [[nodiscard]] stat_summary summary() const noexcept;
    [[nodiscard]] int precision_bits() const noexcept { return sketch_.precision_bits(); }
    [[nodiscard]] double quantile_relative_accuracy() const noexcept { return sketch_.relative_accuracy(); }
    [[nodiscard]] std::size_t allocated_buckets() const noexcept { return sketch_.allocated_buckets(); }
    // Heap and inline bytes of this accumulator (memory diagnostics; malloc's own overhead not included).
    [[nodiscard]] std::size_t allocated_bytes() const noexcept
    {
        return sizeof *this + sketch_.allocated_bytes() + 8 * (sum_.allocated_limbs() + sumsq_.allocated_limbs());
    }

    [[nodiscard]] bool operator==(const scalar_accumulator& other) const noexcept;
    void serialize(std::vector<std::uint64_t>& out) const;
    [[nodiscard]] static scalar_accumulator deserialize(std::span<const std::uint64_t>& in);

  private:
    // The value of order statistic k (1 <= k <= count_): min or max at the ends (exact), else the sketch's
    // representative `sketched` clamped to [min, max].
    [[nodiscard]] double value_of_rank(std::uint64_t k, double sketched) const noexcept;
    // Everything add(x) does but the two sums: false (and counted) for a non-finite x; else x with -0.0 made +0.0,
    // in min, max, count and the sketch. The caller adds x and x^2 to the sums, one at a time or a span at a time.
    [[nodiscard]] bool admit(double& x);

    std::uint64_t count_ = 0;
    std::uint64_t nonfinite_ = 0;
    double min_ = 0; //!< valid when count_ > 0
    double max_ = 0;
    exact_sum sum_;
    exact_sum sumsq_;
    quantile_sketch sketch_;
};

// One accumulator per time grid point and group, for error-vs-time statistics and percentile bands. A group is a
// part of the samples whose statistics are also wanted on their own (a sweep point); the pooled statistics of a
// time point are the merge of its groups' accumulators (made when asked: only the groups are stored). A group's
// accumulators are allocated when its first series is added (a chunk holds one or two sweep points of many).
class time_series_accumulator {
  public:
    time_series_accumulator() = default;
    // n_times time points, n_groups >= 1 groups, quantile sketches of precision_bits.
    time_series_accumulator(std::size_t n_times, int precision_bits = quantile_sketch::default_precision_bits,
                            std::size_t n_groups = 1);

    [[nodiscard]] std::size_t size() const noexcept { return n_times_; }
    [[nodiscard]] std::size_t groups() const noexcept { return groups_.size(); }
    // Add one sample's whole series to group g: series[k] at time index k; series.size() must equal size().
    void add_series(std::span<const double> series, std::size_t group = 0);
    // add_series of several samples' series: sample i's value at time index k at series[i * size() + k], for each i
    // in lanes. The same state as add_series of each in turn (every statistic here is independent of the order of its
    // values); the values of one time point are added together, so that one accumulator's memory is touched at a time
    // rather than size() accumulators a sample.
    void add_series_of(std::span<const double> series, std::span<const std::size_t> lanes, std::size_t group = 0);
    // Throws std::invalid_argument if sizes, group counts or precisions differ.
    void merge(const time_series_accumulator& other);

    // The pooled accumulator of time point k (the merge of every group's), and group g's (empty if g holds none).
    [[nodiscard]] scalar_accumulator at(std::size_t k) const;
    [[nodiscard]] scalar_accumulator at(std::size_t k, std::size_t group) const;
    [[nodiscard]] std::vector<stat_summary> summaries() const;                  //!< pooled, [time point]
    [[nodiscard]] std::vector<stat_summary> summaries(std::size_t group) const; //!< of group g, [time point]
    [[nodiscard]] int precision_bits() const noexcept { return p_; }
    [[nodiscard]] double quantile_relative_accuracy() const { return quantile_sketch(p_).relative_accuracy(); }
    // Bytes of every accumulator held (memory diagnostics, scalar_accumulator::allocated_bytes).
    [[nodiscard]] std::size_t allocated_bytes() const noexcept;

    [[nodiscard]] bool operator==(const time_series_accumulator& other) const noexcept;
    void serialize(std::vector<std::uint64_t>& out) const;
    [[nodiscard]] static time_series_accumulator deserialize(std::span<const std::uint64_t>& in);

  private:
    int p_ = quantile_sketch::default_precision_bits;
    std::size_t n_times_ = 0;
    std::vector<std::vector<scalar_accumulator>> groups_; //!< [group][time point]; empty: the group holds nothing
};

} // namespace relmc
