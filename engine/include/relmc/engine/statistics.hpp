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
//  - Quantiles come from a log-linear histogram with FIXED bucket boundaries (HDR-histogram style): the bucket
//    of |x| is its IEEE-754 bit pattern shifted right by (52 - p), i.e. the binary exponent and the top p
//    mantissa bits. Bucket keys are pure bit operations (no libm), counts are integers, so merging is exact and
//    order-independent. Zeros are counted exactly and negative values have a mirrored histogram.
//    Quantile q is the order statistic x_(k), k = ceil(q n) (1-based, k clamped to [1, n]; q is rounded to a
//    multiple of 1e-6 before use so that 0.9 * 10 gives k = 9); the estimate is the midpoint of the bucket
//    that holds x_(k), clamped to [min, max], with
//        |estimate - x_(k)| <= 2^-(p+1) |x_(k)|     for |x_(k)| >= 2^-1022 (normal doubles),
//    exact when x_(k) == 0, and exact for k == 1 (min) and k == n (max).
//    Default p = 7: relative error <= 2^-8 = 0.39 %, 128 buckets per binade (about 425 per decade).
//  - Non-finite values (NaN, +-inf) are not part of any statistic; they are counted in `nonfinite_count()`.
//
//  - Bounded sketches (max_binades B > 0, used for every per-time accumulator): each sign's histogram keeps at
//    most B 2^p buckets, the window [top - B 2^p + 1, top] below the highest key `top` seen; a value below the
//    window counts in the window's lowest bucket. top only grows and collapsing twice equals collapsing once, so
//    the state is still a function of the multiset of values (merging stays exact and order-independent). The
//    accuracy bound above then holds for every x_(k) with |x_(k)| >= 2^-B max|x|; a smaller x_(k) is reported as
//    at most the lowest window bucket (<= 2^-B max|x| (1 + 2^-p)), never below min.
//
// Memory (sizes measured by allocated_limbs() / allocated_buckets()): an exact_sum stores only the window of its
// 70 limbs that the added values touched (a few limbs for values spanning a few binades; 70 at most, 560 B), an
// unbounded sketch the buckets between the smallest and the largest |x| seen (8 bytes a bucket). A
// `time_series_accumulator` holds one accumulator per time grid point with sketches bounded to
// time_series_binades at time_series_max_precision_bits: at most 2 x 8 x 2^3 x 16 + 2 x 560 + 224 bytes a time
// point (3.4 kB), in practice 0.3-1 kB (one sign, the errors at one time point span 5-15 binades).
//
// Units: the accumulators are unit-agnostic; whatever the caller adds (e.g. [m]) comes out in the same unit.
#pragma once

#include "relmc/engine/bucket_counts.hpp"

#include <array>
#include <limits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace relmc {

// Exact sum of doubles (fixed-point superaccumulator). See the header comment.
class exact_sum {
public:
    // Add x exactly. NaN and +-inf are remembered and make value() NaN / +-inf. May allocate (std::bad_alloc).
    void add(double x);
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

    static constexpr int n_limbs = 70;     //!< [-] 64-bit limbs, 32-bit digits each
    static constexpr int limb_bits = 32;   //!< [-] bits of a digit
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
    static constexpr int max_precision_bits = 12;

    // precision_bits p in [0, 12]: 2^p buckets per binade, relative error <= 2^-(p+1). max_binades B > 0 bounds
    // the memory to B 2^p buckets per sign (see the header comment); 0: unbounded.
    explicit quantile_sketch(int precision_bits = default_precision_bits, int max_binades = 0);

    void add(double x); // finite x only (callers filter); -0.0 counts as zero. May allocate.
    // Bound the sketch to max_binades from now on (collapsing what is below the window); 0: unbounded.
    void bound(int max_binades);
    [[nodiscard]] int max_binades() const noexcept { return max_binades_; }
    // Throws std::invalid_argument if the precisions differ.
    void merge(const quantile_sketch& other);

    [[nodiscard]] int precision_bits() const noexcept { return p_; }
    [[nodiscard]] std::uint64_t count() const noexcept { return neg_.total + zero_ + pos_.total; }
    // Representative of the bucket holding the order statistic of 1-based rank k (1 <= k <= count()),
    // not yet clamped to [min, max]; NaN if k is out of range.
    [[nodiscard]] double value_at_rank(std::uint64_t k) const noexcept;
    // Bound on the relative error of a quantile: 2^-(p+1).
    [[nodiscard]] double relative_accuracy() const noexcept;

    [[nodiscard]] bool operator==(const quantile_sketch& other) const noexcept;
    void serialize(std::vector<std::uint64_t>& out) const;
    [[nodiscard]] static quantile_sketch deserialize(std::span<const std::uint64_t>& in);

    // Number of histogram buckets currently allocated (memory diagnostics).
    [[nodiscard]] std::size_t allocated_buckets() const noexcept { return neg_.counts.size() + pos_.counts.size(); }

private:
    struct store {
        std::int64_t offset = 0;            //!< [-] key of counts[0]
        bucket_counts counts;               //!< [-] dense window of bucket counts
        std::uint64_t total = 0;            //!< [-] sum of counts
        std::int64_t top = std::numeric_limits<std::int64_t>::min(); //!< [-] highest key with a count
        void add(std::int64_t key, std::uint64_t n);
        // Add with at most max_buckets keys below and including `top` (0: unbounded): keys below the window
        // count in its lowest bucket. The state is a function of the multiset of keys (top only grows).
        void add_bounded(std::int64_t key, std::uint64_t n, std::int64_t max_buckets);
        void collapse_below(std::int64_t floor); // counts of keys < floor move to key floor
        void merge(const store& other, std::int64_t max_buckets);
        [[nodiscard]] bool same_as(const store& other) const noexcept; // trimmed comparison
        void serialize(std::vector<std::uint64_t>& out) const;
        static store deserialize(std::span<const std::uint64_t>& in);
    };
    [[nodiscard]] std::int64_t key_of(double magnitude) const noexcept;
    [[nodiscard]] double midpoint_of(std::int64_t key) const noexcept;

    [[nodiscard]] std::int64_t max_buckets() const noexcept
    {
        return static_cast<std::int64_t>(max_binades_) << p_;
    }

    int p_;
    int max_binades_ = 0;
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
    double p50 = 0;          //!< [unit] median, order statistic k = ceil(0.5 n)
    double p90 = 0;          //!< [unit] k = ceil(0.9 n)
    double p99 = 0;          //!< [unit] k = ceil(0.99 n)
};

// Mergeable accumulator of one scalar metric across samples.
class scalar_accumulator {
public:
    explicit scalar_accumulator(int precision_bits = quantile_sketch::default_precision_bits, int max_binades = 0);

    void add(double x);                   // may allocate (std::bad_alloc)
    void add(std::span<const double> xs);
    // Bound the quantile sketch to max_binades below the largest magnitude (quantile_sketch::bound).
    void bound_quantiles(int max_binades) { sketch_.bound(max_binades); }
    // Throws std::invalid_argument if the quantile precisions differ.
    void merge(const scalar_accumulator& other);

    [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
    [[nodiscard]] std::uint64_t nonfinite_count() const noexcept { return nonfinite_; }
    [[nodiscard]] double sum() const noexcept;      //!< correctly rounded exact sum; 0 when empty
    [[nodiscard]] double mean() const noexcept;     //!< NaN when empty
    [[nodiscard]] double rms() const noexcept;      //!< NaN when empty
    [[nodiscard]] double min() const noexcept;      //!< NaN when empty
    [[nodiscard]] double max() const noexcept;      //!< NaN when empty
    // Quantile for q in [0, 1] (rounded to a multiple of 1e-6); NaN when empty or q outside [0, 1].
    [[nodiscard]] double quantile(double q) const noexcept;
    // Quantile of rational level num/den exactly: order statistic k = ceil(num * n / den) clamped to [1, n].
    [[nodiscard]] double quantile_ratio(std::uint64_t num, std::uint64_t den) const noexcept;
    [[nodiscard]] stat_summary summary() const noexcept;
    [[nodiscard]] int precision_bits() const noexcept { return sketch_.precision_bits(); }
    [[nodiscard]] double quantile_relative_accuracy() const noexcept { return sketch_.relative_accuracy(); }
    [[nodiscard]] std::size_t allocated_buckets() const noexcept { return sketch_.allocated_buckets(); }

    [[nodiscard]] bool operator==(const scalar_accumulator& other) const noexcept;
    void serialize(std::vector<std::uint64_t>& out) const;
    [[nodiscard]] static scalar_accumulator deserialize(std::span<const std::uint64_t>& in);

private:
    std::uint64_t count_ = 0;
    std::uint64_t nonfinite_ = 0;
    double min_ = 0; //!< valid when count_ > 0
    double max_ = 0;
    exact_sum sum_;
    exact_sum sumsq_;
    quantile_sketch sketch_;
};

// Binades kept by every per-time quantile sketch (bounded sketch, header comment): quantiles of values down to
// 2^-16 = 1/65536 of the largest value at that time point keep the sketch's relative accuracy.
inline constexpr int time_series_binades = 16;
// Finest quantile precision of a per-time sketch: a time_series_accumulator made with a finer precision uses
// this one (2^3 buckets per binade, relative accuracy 2^-4 = 6.25 %). The per-time sketches are most of a run's
// memory (one per rule, model and grid point); bands over time need less precision than the per-sample tables.
inline constexpr int time_series_max_precision_bits = 3;

// One accumulator per time grid point, for error-vs-time statistics and percentile bands. Sketches bounded to
// time_series_binades.
class time_series_accumulator {
public:
    time_series_accumulator() = default;
    // Precision min(precision_bits, time_series_max_precision_bits), sketches bounded to time_series_binades.
    time_series_accumulator(std::size_t n_times, int precision_bits = quantile_sketch::default_precision_bits);

    [[nodiscard]] std::size_t size() const noexcept { return acc_.size(); }
    // Add value x at time index k (k < size(); checked only in debug builds).
    void add(std::size_t k, double x) { acc_[k].add(x); }
    // Add one sample's whole series: series[k] at time index k; series.size() must equal size().
    void add_series(std::span<const double> series);
    // Throws std::invalid_argument if sizes or precisions differ.
    void merge(const time_series_accumulator& other);

    [[nodiscard]] const scalar_accumulator& at(std::size_t k) const { return acc_.at(k); }
    [[nodiscard]] std::vector<stat_summary> summaries() const;
    [[nodiscard]] int precision_bits() const noexcept { return p_; }
    [[nodiscard]] double quantile_relative_accuracy() const noexcept { return std::ldexp(1.0, -(p_ + 1)); }

    [[nodiscard]] bool operator==(const time_series_accumulator& other) const noexcept;
    void serialize(std::vector<std::uint64_t>& out) const;
    [[nodiscard]] static time_series_accumulator deserialize(std::span<const std::uint64_t>& in);

private:
    int p_ = quantile_sketch::default_precision_bits;
    std::vector<scalar_accumulator> acc_;
};

} // namespace relmc
