// Tests of relmc/engine/statistics/statistics.hpp: exact sums, bit-identical merging in any split and order, quantile
// accuracy against exact order statistics, mean/RMS against a compensated long-double reference.
#include "relmc/engine/statistics/statistics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <limits>
#include <numeric>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace {

using relmc::exact_sum;
using relmc::quantile_sketch;
using relmc::scalar_accumulator;
using relmc::stat_summary;
using relmc::time_series_accumulator;

__extension__ typedef __int128 i128; // NOLINT(modernize-use-using): __extension__ silences -Wpedantic

constexpr double u = 0x1p-53; // unit roundoff of double

std::uint64_t bits(double x)
{
    return std::bit_cast<std::uint64_t>(x);
}

// Bitwise equality of every field of two summaries (NaN == NaN when the bit patterns agree).
void expect_bit_equal(const stat_summary& a, const stat_summary& b, const std::string& what)
{
    EXPECT_EQ(a.count, b.count) << what;
    EXPECT_EQ(bits(a.mean), bits(b.mean)) << what << " mean " << a.mean << " vs " << b.mean;
    EXPECT_EQ(bits(a.rms), bits(b.rms)) << what << " rms";
    EXPECT_EQ(bits(a.min), bits(b.min)) << what << " min";
    EXPECT_EQ(bits(a.max), bits(b.max)) << what << " max";
    const double qa[] = {a.p1, a.p5, a.p25, a.p50, a.p75, a.p90, a.p95, a.p99};
    const double qb[] = {b.p1, b.p5, b.p25, b.p50, b.p75, b.p90, b.p95, b.p99};
    for (std::size_t i = 0; i < std::size(qa); ++i)
        EXPECT_EQ(bits(qa[i]), bits(qb[i])) << what << " p" << relmc::summary_percents[i];
}

// Distributions the statistics must handle. Values span 1e-12 .. 1e6, include exact zeros, ties, negatives.
std::vector<double> make_data(const std::string& kind, std::size_t n, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::vector<double> x(n);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (auto& v : x) {
        if (kind == "uniform") {
            v = uni(rng);
        } else if (kind == "lognormal") {
            v = std::exp(3.0 * gauss(rng));
        } else if (kind == "log_uniform_1e-12_1e6") {
            v = std::pow(10.0, -12.0 + 18.0 * uni(rng));
        } else if (kind == "zeros_and_tiny") { // 30 % exact zeros, rest log-uniform over 1e-12 .. 1e6
            v = uni(rng) < 0.3 ? 0.0 : std::pow(10.0, -12.0 + 18.0 * uni(rng));
        } else if (kind == "normal_signed") {
            v = 1e3 * gauss(rng);
        } else if (kind == "ties") { // few distinct values: quantiles sit on ties
            v = std::ldexp(1.0, static_cast<int>(rng() % 5)) * 0.1;
        } else if (kind == "cancellation") { // huge values of both signs and tiny ones
            const double r = uni(rng);
            v = r < 0.4 ? 1e15 * (1.0 + uni(rng)) : (r < 0.8 ? -1e15 * (1.0 + uni(rng)) : 1e-9 * uni(rng));
        } else {
            throw std::invalid_argument(kind);
        }
    }
    return x;
}

const std::vector<std::string> kinds = {"uniform",       "lognormal", "log_uniform_1e-12_1e6", "zeros_and_tiny",
                                        "normal_signed", "ties",      "cancellation"};

// ------------------------------------------------------------------------------------------------------
// exact_sum

TEST(ExactSum, CancellationIsExact)
{
    // 1e100 + 1 - 1e100 = 1 exactly; naive double summation gives 0.
    exact_sum s;
    s.add(1e100);
    s.add(1.0);
    s.add(-1e100);
    EXPECT_EQ(s.value(), 1.0);
    // Smallest subnormal and largest finite survive together: (max + min_sub) - max = min_sub exactly.
    exact_sum t;
    t.add(std::numeric_limits<double>::max());
    t.add(std::numeric_limits<double>::denorm_min());
    t.add(-std::numeric_limits<double>::max());
    EXPECT_EQ(t.value(), std::numeric_limits<double>::denorm_min());
}

TEST(ExactSum, RoundsToNearestTiesToEven)
{
    // 1 + 2^-53 is exactly half-way between 1 and 1 + 2^-52: ties to even gives 1.
    exact_sum a;
    a.add(1.0);
    a.add(0x1p-53);
    EXPECT_EQ(a.value(), 1.0);
    // A sticky bit far below breaks the tie upwards.
    a.add(0x1p-200);
    EXPECT_EQ(a.value(), std::nextafter(1.0, 2.0));
    // (1 + 2^-52) + 2^-53 is a tie whose even neighbour is 1 + 2^-51.
    exact_sum b;
    b.add(1.0 + 0x1p-52);
    b.add(0x1p-53);
    EXPECT_EQ(b.value(), 1.0 + 0x1p-51);
    // Negative values round symmetrically.
    exact_sum c;
    c.add(-1.0);
    c.add(-0x1p-53);
    EXPECT_EQ(c.value(), -1.0);
}

TEST(ExactSum, MatchesInt128Reference)
{
    // Values k * 2^-30 with |k| < 2^62: the exact sum is an int128 times 2^-30; (double)int128 rounds to nearest
    // (GCC's __floattidf), so the superaccumulator must agree bit for bit.
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        exact_sum s;
        i128 ref = 0;
        for (int i = 0; i < 5000; ++i) {
            auto k = static_cast<std::int64_t>(rng() >> 2) * ((rng() & 1) ? 1 : -1);
            k = static_cast<std::int64_t>(static_cast<double>(k)); // keep k representable as a double
            ref += k;
            s.add(std::ldexp(static_cast<double>(k), -30));
        }
        EXPECT_EQ(s.value(), std::ldexp(static_cast<double>(ref), -30)) << "trial " << trial;
    }
}

TEST(ExactSum, SurvivesCarryPropagation)
{
    // More adds than the carry-propagation interval (2^20), of a value with all 53 mantissa bits set, so that
    // every digit is large. Reference: the exact sum is n * x, and fl(n * x) is its correctly rounded value.
    exact_sum s;
    const double x = std::nextafter(2.0, 0.0);
    const std::int64_t n = 3 * (std::int64_t{1} << 20) + 1000;
    for (std::int64_t i = 0; i < n; ++i) s.add(x);
    EXPECT_EQ(s.value(), static_cast<double>(n) * x);
}

// exact_sum::add of a span (the register runs of one limb index) must leave the state add(x) of each value leaves:
// same serialized words, through runs that share a limb index and runs that do not, both signs, subnormals, inf and
// NaN, and past the 2^20 adds after which the carries are propagated. A value changed by one ulp must show.
TEST(ExactSum, SpanAddEqualsOneValueAtATime)
{
    std::mt19937_64 rng(17);
    std::lognormal_distribution<double> near(0.0, 0.3);
    std::uniform_int_distribution<int> binade(-1074, 1000);
    std::vector<double> xs;
    for (int i = 0; i < (1 << 20) + 5000; ++i) {
        double x = i % 7 == 0 ? std::ldexp(1.0 + near(rng), binade(rng)) : near(rng) * 1e3;
        if (i % 11 == 0) x = -x;
        xs.push_back(x);
    }
    xs[10] = 0x1p-1074;
    xs[11] = -0.0;
    xs[12] = std::numeric_limits<double>::infinity();
    xs[13] = std::numeric_limits<double>::quiet_NaN();
    exact_sum one, span;
    for (const double x : xs) one.add(x);
    span.add(std::span<const double>(xs).first(777));
    span.add(std::span<const double>(xs).subspan(777));
    std::vector<std::uint64_t> a, b;
    one.serialize(a);
    span.serialize(b);
    EXPECT_EQ(a, b);
    EXPECT_TRUE(one == span);

    xs[20] = std::nextafter(xs[20], 1e300);
    exact_sum changed;
    changed.add(xs);
    EXPECT_FALSE(changed == one);
}

TEST(ExactSum, NonFiniteFlags)
{
    exact_sum s;
    s.add(1.0);
    s.add(std::numeric_limits<double>::infinity());
    EXPECT_EQ(s.value(), std::numeric_limits<double>::infinity());
    s.add(-std::numeric_limits<double>::infinity());
    EXPECT_TRUE(std::isnan(s.value()));
}

TEST(ExactSum, SerializationRoundTrip)
{
    exact_sum s;
    for (double v : make_data("cancellation", 1000, 3)) s.add(v);
    std::vector<std::uint64_t> w;
    s.serialize(w);
    std::span<const std::uint64_t> in(w);
    const auto r = exact_sum::deserialize(in);
    EXPECT_TRUE(in.empty());
    EXPECT_TRUE(r == s);
    EXPECT_EQ(bits(r.value()), bits(s.value()));
}

// ------------------------------------------------------------------------------------------------------
// Reproducibility: any split, any merge order -> bit-identical state and summaries.

scalar_accumulator accumulate_split(const std::vector<double>& x, std::uint64_t seed, int precision)
{
    std::mt19937_64 rng(seed);
    // Random chunk boundaries.
    std::vector<std::size_t> cuts{0, x.size()};
    const std::size_t n_cuts = 1 + rng() % 40;
    for (std::size_t i = 0; i < n_cuts; ++i) cuts.push_back(rng() % (x.size() + 1));
    std::sort(cuts.begin(), cuts.end());
    std::vector<scalar_accumulator> parts;
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
        scalar_accumulator a(precision);
        // Within a chunk the order is also shuffled.
        std::vector<double> chunk(x.begin() + static_cast<std::ptrdiff_t>(cuts[c]),
                                  x.begin() + static_cast<std::ptrdiff_t>(cuts[c + 1]));
        std::shuffle(chunk.begin(), chunk.end(), rng);
        a.add(chunk);
        parts.push_back(std::move(a));
    }
    // Merge random pairs until one is left (a random merge tree).
    while (parts.size() > 1) {
        const std::size_t i = rng() % parts.size();
        std::size_t j = rng() % (parts.size() - 1);
        if (j >= i) ++j;
        parts[i].merge(parts[j]);
        parts.erase(parts.begin() + static_cast<std::ptrdiff_t>(j));
    }
    return parts.front();
}

TEST(ScalarAccumulator, MergeOrderAndSplitGiveBitIdenticalResults)
{
    for (const auto& kind : kinds) {
        const auto x = make_data(kind, 20000, 11);
        scalar_accumulator ref;
        ref.add(x);
        std::vector<std::uint64_t> ref_words;
        ref.serialize(ref_words);
        for (std::uint64_t seed = 1; seed <= 12; ++seed) {
            const auto a = accumulate_split(x, seed, relmc::quantile_sketch::default_precision_bits);
            EXPECT_TRUE(a == ref) << kind << " seed " << seed;
            std::vector<std::uint64_t> words;
            a.serialize(words);
            EXPECT_EQ(words, ref_words) << kind << " seed " << seed;
            expect_bit_equal(a.summary(), ref.summary(), kind + " seed " + std::to_string(seed));
        }
    }
}

TEST(ScalarAccumulator, NaiveSummationWouldNotBeReproducible)
{
    // Guard that the reproducibility test above is meaningful: on the cancellation data, plain double sums in
    // two different orders differ, while the exact sums agree.
    auto x = make_data("cancellation", 20000, 11);
    const double s1 = std::accumulate(x.begin(), x.end(), 0.0);
    std::reverse(x.begin(), x.end());
    const double s2 = std::accumulate(x.begin(), x.end(), 0.0);
    EXPECT_NE(bits(s1), bits(s2));
    scalar_accumulator a;
    scalar_accumulator b;
    a.add(x);
    std::reverse(x.begin(), x.end());
    b.add(x);
    EXPECT_EQ(bits(a.sum()), bits(b.sum()));
}

TEST(ScalarAccumulator, SignedZeroDoesNotDependOnOrder)
{
    scalar_accumulator a;
    scalar_accumulator b;
    a.add(-0.0);
    a.add(0.0);
    b.add(0.0);
    b.add(-0.0);
    EXPECT_EQ(bits(a.min()), bits(b.min()));
    EXPECT_EQ(bits(a.max()), bits(0.0));
}

TEST(ScalarAccumulator, NonFiniteValuesAreCountedApart)
{
    scalar_accumulator a;
    a.add(1.0);
    a.add(std::numeric_limits<double>::quiet_NaN());
    a.add(std::numeric_limits<double>::infinity());
    a.add(3.0);
    EXPECT_EQ(a.count(), 2U);
    EXPECT_EQ(a.nonfinite_count(), 2U);
    EXPECT_EQ(a.mean(), 2.0);
    EXPECT_EQ(a.max(), 3.0);
    scalar_accumulator empty;
    EXPECT_TRUE(std::isnan(empty.mean()));
    EXPECT_TRUE(std::isnan(empty.quantile(0.5)));
}

TEST(ScalarAccumulator, MergeRejectsDifferentPrecision)
{
    scalar_accumulator a(7);
    scalar_accumulator b(5);
    EXPECT_THROW(a.merge(b), std::invalid_argument);
}

// ------------------------------------------------------------------------------------------------------
// Accuracy

// Neumaier-compensated long-double sum: error <= 2 u_ld |S| + O(n u_ld^2) sum|x|, u_ld = 2^-64; far below the
// double-precision tolerance used below for the data sets here.
long double neumaier(const std::vector<double>& x, bool squares)
{
    long double s = 0;
    long double c = 0;
    for (double v : x) {
        const long double t = squares ? static_cast<long double>(v) * v : static_cast<long double>(v);
        const long double y = s + t;
        c += std::fabs(s) >= std::fabs(t) ? (s - y) + t : (t - y) + s;
        s = y;
    }
    return s + c;
}

TEST(ScalarAccumulator, MeanAndRmsAgainstLongDoubleReference)
{
    double worst_mean = 0; // observed relative errors, in units of u
    double worst_rms = 0;
    for (const auto& kind : kinds) {
        const auto x = make_data(kind, 50000, 5);
        scalar_accumulator a;
        a.add(x);
        const long double n = static_cast<long double>(x.size());
        const long double mean_ref = neumaier(x, false) / n;
        // The reference for rms sums exact squares; the accumulator sums squares rounded to double (relative
        // error <= u each, all positive), then divides (u) and takes sqrt (u/2 + half the relative error).
        const long double rms_ref = std::sqrt(neumaier(x, true) / n);
        // mean = fl(fl(S)/n): <= 2 u relative to the exact mean. For the cancellation data the exact mean is
        // small relative to the terms; the bound is relative to the exact value all the same, because S is exact.
        const double tol_mean = 2.0 * u * static_cast<double>(std::fabs(mean_ref)) + 1e-300;
        EXPECT_NEAR(a.mean(), static_cast<double>(mean_ref), tol_mean) << kind;
        // rms: (u from squares + u division)/2 + u sqrt = 2 u.
        const double tol_rms = 2.0 * u * static_cast<double>(rms_ref);
        EXPECT_NEAR(a.rms(), static_cast<double>(rms_ref), tol_rms) << kind;
        worst_mean =
            std::max(worst_mean, static_cast<double>(std::fabs(a.mean() - mean_ref) / std::fabs(mean_ref)) / u);
        worst_rms = std::max(worst_rms, static_cast<double>(std::fabs(a.rms() - rms_ref) / rms_ref) / u);
        const auto [mn, mx] = std::minmax_element(x.begin(), x.end());
        EXPECT_EQ(a.min(), *mn == 0.0 ? 0.0 : *mn) << kind;
        EXPECT_EQ(a.max(), *mx) << kind;
        EXPECT_EQ(a.count(), x.size());
    }
    std::cout << "worst relative error: mean " << worst_mean << " u, rms " << worst_rms << " u (bound 2 u)\n";
}

TEST(ScalarAccumulator, QuantilesWithinStatedRelativeAccuracy)
{
    for (int precision : {7, 4, 10, relmc::quantile_sketch::percent_buckets}) {
        double worst = 0; // observed max relative error

        for (const auto& kind : kinds) {
            for (std::size_t n : {1UL, 2UL, 7UL, 100UL, 30001UL}) {
                const auto x = make_data(kind, n, 17 + n);
                scalar_accumulator a(precision);
                a.add(x);
                auto sorted = x;
                for (auto& v : sorted)
                    if (v == 0.0) v = 0.0;
                std::sort(sorted.begin(), sorted.end());
                // Stated: 2^-(p+1); the logarithmic scheme: 1/101 (its buckets' (hi - lo) / (hi + lo) <= 1/101 for
                // hi / lo <= 51/50) plus its rounding.
                const double bound = precision == relmc::quantile_sketch::percent_buckets
                                         ? (1.0 / 101) * (1 + 0x1p-50)
                                         : std::ldexp(1.0, -(precision + 1));
                EXPECT_LE(a.quantile_relative_accuracy(), bound);
                EXPECT_GE(a.quantile_relative_accuracy(),
                          precision == relmc::quantile_sketch::percent_buckets ? 0.0098 : bound);
                for (double q : {0.0, 0.01, 0.1, 0.25, 0.5, 0.9, 0.99, 0.999, 1.0}) {
                    // Exact order statistic, rank k = ceil(q n) clamped to [1, n], computed in integers from
                    // q in millionths.
                    const auto qm = static_cast<std::uint64_t>(std::llround(q * 1e6));
                    std::uint64_t k = (qm * n + 999999) / 1000000;
                    k = std::clamp<std::uint64_t>(k, 1, n);
                    const double exact = sorted[k - 1];
                    const double est = a.quantile(q);
                    if (exact != 0.0) worst = std::max(worst, std::fabs(est - exact) / std::fabs(exact));
                    if (exact == 0.0) {
                        EXPECT_EQ(est, 0.0) << kind << " q=" << q << " n=" << n;
                    } else {
                        EXPECT_LE(std::fabs(est - exact), bound * std::fabs(exact))
                            << kind << " q=" << q << " n=" << n << " p=" << precision << " exact=" << exact
                            << " est=" << est;
                    }
                    if (k == 1 || k == n) {
                        EXPECT_EQ(est, exact) << "min/max are exact";
                    }
                }
            }
        }
        std::cout << "precision " << precision << ": worst quantile relative error " << worst << " (bound "
                  << relmc::quantile_sketch(precision).relative_accuracy() << ")\n";
    }
}

TEST(ScalarAccumulator, QuantileRankConvention)
{
    // 10 values 1..10: p90 is the 9th (k = ceil(0.9 * 10) = 9, although 0.9 * 10 in exact arithmetic on the
    // double 0.9 is slightly above 9), p50 the 5th, p99 the 10th = max (exact). Inner ranks carry the
    // sketch's relative error bound.
    scalar_accumulator a;
    for (int i = 10; i >= 1; --i) a.add(static_cast<double>(i));
    const double b = a.quantile_relative_accuracy();
    EXPECT_NEAR(a.quantile(0.9), 9.0, 9.0 * b);
    EXPECT_NEAR(a.quantile(0.5), 5.0, 5.0 * b);
    EXPECT_EQ(a.quantile(0.99), 10.0);
    EXPECT_EQ(a.quantile(0.0), 1.0);
    const auto s = a.summary();
    EXPECT_EQ(bits(s.p90), bits(a.quantile(0.9)));
}

TEST(QuantileSketch, EveryRankInOneScanMatchesExactOrderStatistics)
{
    // values_at_ranks (the summaries' one scan a histogram) against the sorted data at every rank 0 .. n + 1:
    // negative, zero and positive values, so the scan crosses both histograms and the zero count; 300 repeats of
    // one value make a count of 300 (a bucket's 1-byte word widens to 2). Each estimate is within the sketch's
    // relative accuracy of the exact order statistic (the bucket's representative, unclamped), 0 for a zero, NaN
    // for ranks 0 and n + 1.
    std::mt19937_64 rng(11);
    std::vector<double> x;
    for (int i = 0; i < 2000; ++i)
        x.push_back(std::ldexp(std::uniform_real_distribution<double>(-1, 1)(rng), i % 40 - 20));
    for (int i = 0; i < 37; ++i) x.push_back(0.0);
    for (int i = 0; i < 300; ++i) x.push_back(-3.25);
    relmc::quantile_sketch q(relmc::quantile_sketch::percent_buckets);
    for (double v : x) q.add(v);
    std::sort(x.begin(), x.end());
    std::vector<std::uint64_t> ranks(x.size() + 2);
    std::iota(ranks.begin(), ranks.end(), 0);
    std::vector<double> est(ranks.size());
    q.values_at_ranks(ranks, est);
    const double bound = q.relative_accuracy();
    EXPECT_TRUE(std::isnan(est.front()));
    EXPECT_TRUE(std::isnan(est.back()));
    for (std::size_t k = 1; k <= x.size(); ++k) {
        const double exact = x[k - 1];
        if (exact == 0.0) {
            EXPECT_EQ(est[k], 0.0) << "rank " << k;
        } else {
            EXPECT_LE(std::fabs(est[k] - exact), bound * std::fabs(exact)) << "rank " << k << " exact " << exact;
        }
        EXPECT_EQ(bits(est[k]), bits(q.value_at_rank(k))) << "rank " << k;
    }
    // A subset of ranks gives each one the value it has in the full scan.
    const std::vector<std::uint64_t> some{3, 250, 251, 1000, 2337};
    std::vector<double> part(some.size());
    q.values_at_ranks(some, part);
    for (std::size_t j = 0; j < some.size(); ++j) EXPECT_EQ(bits(part[j]), bits(est[some[j]])) << "rank " << some[j];
}

// ------------------------------------------------------------------------------------------------------
// Time series

TEST(TimeSeriesAccumulator, SplitAndMergeOrderGiveIdenticalState)
{
    const std::size_t n_times = 16;
    const std::size_t n_samples = 3000;
    std::mt19937_64 rng(99);
    std::lognormal_distribution<double> ln(0.0, 2.0);
    std::vector<std::vector<double>> series(n_samples, std::vector<double>(n_times));
    for (auto& s : series)
        for (std::size_t k = 0; k < n_times; ++k) s[k] = (k == 0 ? 0.0 : ln(rng) * static_cast<double>(k));

    time_series_accumulator ref(n_times);
    for (const auto& s : series) ref.add_series(s);

    // Chunks of 256 samples merged in reverse order, and the samples of each chunk in reverse order.
    const std::size_t chunk = 256;
    std::vector<time_series_accumulator> parts;
    for (std::size_t c = 0; c * chunk < n_samples; ++c) {
        time_series_accumulator p(n_times);
        for (std::size_t i = std::min(n_samples, (c + 1) * chunk); i-- > c * chunk;) p.add_series(series[i]);
        parts.push_back(std::move(p));
    }
    time_series_accumulator merged(n_times);
    for (std::size_t c = parts.size(); c-- > 0;) merged.merge(parts[c]);
    EXPECT_TRUE(merged == ref);

    const auto a = merged.summaries();
    const auto b = ref.summaries();
    ASSERT_EQ(a.size(), n_times);
    for (std::size_t k = 0; k < n_times; ++k) expect_bit_equal(a[k], b[k], "time " + std::to_string(k));
    EXPECT_EQ(a[0].p99, 0.0); // all zeros at t = 0
    EXPECT_EQ(a[3].count, n_samples);

    std::vector<std::uint64_t> w;
    merged.serialize(w);
    std::span<const std::uint64_t> in(w);
    const auto back = time_series_accumulator::deserialize(in);
    EXPECT_TRUE(in.empty());
    EXPECT_TRUE(back == ref);

    time_series_accumulator wrong(n_times + 1);
    EXPECT_THROW(wrong.merge(ref), std::invalid_argument);
    EXPECT_THROW(wrong.add_series(series[0]), std::invalid_argument);
}

// add_series_of (the run's path: a batch's valid lanes time point by time point) must leave the state add_series of
// each lane in turn leaves, with -0.0, NaN, inf and values over many binades among them, into two groups; and a lane
// left out must show (the comparison can fail).
TEST(TimeSeriesAccumulator, AddSeriesOfEqualsOneSeriesAtATime)
{
    const std::size_t n_times = 7;
    const std::size_t n_lanes = 37;
    std::mt19937_64 rng(5);
    std::lognormal_distribution<double> ln(0.0, 8.0);
    std::vector<double> series(n_lanes * n_times);
    for (double& x : series) x = ln(rng) * (rng() % 3 == 0 ? -1.0 : 1.0);
    series[3] = -0.0;
    series[n_times + 2] = std::numeric_limits<double>::quiet_NaN();
    series[2 * n_times + 5] = std::numeric_limits<double>::infinity();
    const std::vector<std::size_t> lanes{0, 1, 2, 3, 5, 8, 13, 21, 34, 36};
    const std::vector<std::size_t> other{4, 6, 7};

    time_series_accumulator one(n_times, quantile_sketch::percent_buckets, 2);
    for (const std::size_t i : lanes) one.add_series(std::span<const double>(series).subspan(i * n_times, n_times), 1);
    for (const std::size_t i : other) one.add_series(std::span<const double>(series).subspan(i * n_times, n_times), 0);
    time_series_accumulator batch(n_times, quantile_sketch::percent_buckets, 2);
    batch.add_series_of(series, lanes, 1);
    batch.add_series_of(series, other, 0);
    batch.add_series_of(series, {}, 0);
    EXPECT_TRUE(batch == one);
    std::vector<std::uint64_t> a, b;
    batch.serialize(a);
    one.serialize(b);
    EXPECT_EQ(a, b);

    time_series_accumulator fewer(n_times, quantile_sketch::percent_buckets, 2);
    fewer.add_series_of(series, std::span<const std::size_t>(lanes).first(lanes.size() - 1), 1);
    fewer.add_series_of(series, other, 0);
    EXPECT_FALSE(fewer == one);

    const std::vector<std::size_t> past_end{n_lanes};
    EXPECT_THROW(batch.add_series_of(series, past_end, 0), std::invalid_argument);
    EXPECT_THROW(batch.add_series_of(series, lanes, 2), std::invalid_argument);
}

TEST(TimeSeriesAccumulator, DeserializeRejectsTruncatedState)
{
    time_series_accumulator t(4);
    t.add_series(std::vector<double>{1.0, 2.0, 3.0, 4.0});
    std::vector<std::uint64_t> w;
    t.serialize(w);
    w.pop_back();
    std::span<const std::uint64_t> in(w);
    EXPECT_THROW((void)time_series_accumulator::deserialize(in), std::invalid_argument);
}

} // namespace

// --- memory bounded by design (docs/targets.md section 3) ------------------------------------------------------------

// The windowed exact_sum stores only the limbs the values touched: a sum of values within a few binades holds a
// handful of limbs (not the 70 of the full range), and widening the window later (a huge and a tiny value, then
// a negative sum) keeps the exact value. Reference: the same sums in one ordering, compared bit for bit, and
// values that are exactly representable as a fixed-point integer sum.
TEST(ExactSum, WindowHoldsOnlyTouchedLimbs)
{
    exact_sum s;
    for (int k = 0; k < 1000; ++k) s.add(1.0 + k * 0x1p-20);
    EXPECT_LE(s.allocated_limbs(), 6U) << "values in [1, 2) touch 3 limbs plus one for carries";
    // 1000 + 0x1p-20 * (0 + ... + 999) = 1000 + 499500 * 2^-20, exact in a double.
    EXPECT_EQ(s.value(), 1000.0 + 499500.0 * 0x1p-20);
    s.add(0x1p900);
    s.add(0x1p-1000);
    s.add(-0x1p900);
    s.add(-2000.0);
    EXPECT_EQ(s.value(), -1000.0 + 499500.0 * 0x1p-20 + 0x1p-1000);
    exact_sum t; // the same multiset in another order and split
    exact_sum t2;
    t2.add(-2000.0);
    t2.add(-0x1p900);
    t.add(0x1p-1000);
    t.add(0x1p900);
    for (int k = 999; k >= 0; --k) t.add(1.0 + k * 0x1p-20);
    t.merge(t2);
    EXPECT_TRUE(s == t);
    std::vector<std::uint64_t> ws, wt;
    s.serialize(ws);
    t.serialize(wt);
    EXPECT_EQ(ws, wt) << "canonical serialization must not depend on the window";
}

// --- per-time quantiles: no clamp, documented accuracy over the whole range -----------------------------------

namespace {

// Every stored quantile level (stat_summary) and every whole percent, checked against the exact order statistic
// x_(k), k = ceil(q n), of the same values sorted (the definition, docs/hdf5-schema.md). Returns the worst relative
// error seen; fails a test for any error above the sketch's 2^-(p+1) or above 1 %.
double check_against_order_statistics(const relmc::scalar_accumulator& a, std::vector<double> values,
                                      const std::string& what)
{
    std::sort(values.begin(), values.end());
    const auto n = values.size();
    const double bound = a.quantile_relative_accuracy();
    EXPECT_LE(bound, 0.01) << what;
    double worst = 0;
    for (unsigned pct = 0; pct <= 100; ++pct) {
        const auto k = std::clamp<std::size_t>((pct * n + 99) / 100, 1, n); // ceil(pct n / 100), exact in integers
        const double exact = values[k - 1];
        const double est = a.quantile_ratio(pct, 100);
        const double rel = exact == 0 ? std::fabs(est) : std::fabs(est - exact) / std::fabs(exact);
        worst = std::max(worst, rel);
        EXPECT_LE(rel, bound) << what << ": p" << pct << " = " << est << ", exact " << exact;
    }
    const auto s = a.summary();
    const std::pair<double, unsigned> stored[] = {{s.p1, 1},   {s.p5, 5},   {s.p25, 25}, {s.p50, 50},
                                                  {s.p75, 75}, {s.p90, 90}, {s.p95, 95}, {s.p99, 99}};
    for (const auto& [v, pct] : stored) EXPECT_EQ(v, a.quantile_ratio(pct, 100)) << what << " stored p" << pct;
    EXPECT_EQ(s.max, values.back()) << what;
    EXPECT_EQ(s.min, values.front()) << what;
    return worst;
}

} // namespace

// Adversarial per-time distributions, through the per-time accumulator the engine uses (time_series_accumulator in
// the logarithmic scheme, statistics_precision_bits; and the linear p = 6), split into 256-sample chunks and 2 groups,
// merged in reverse): (a) one 1e7 m outlier among 1 m errors (the J2-rule deputy that lifted the old sketch's floor to
// ~200 m); (b) log-uniform values over 15 decades; (c) two clusters 12 decades apart with the quantiles p1 / p5 in the
// low one; (d) values across the whole normal double range. Reference: the exact order statistics of the same values
// (std::sort). Tolerance: the sketch's stated bound (0.991 %: (hi - lo) / (hi + lo) of its widest bucket; p = 6: 2^-7 =
// 0.78 %, the bucket's half-width over its lower edge), both <= 1 %.
TEST(TimeSeriesAccumulator, AdversarialDistributionsMeetTheBoundAtEveryQuantile)
{
    for (const int p : {relmc::quantile_sketch::percent_buckets, 6}) {
        std::mt19937_64 rng(2512);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::vector<std::pair<std::string, std::vector<double>>> cases;
        {
            std::vector<double> v(1024);
            for (double& x : v) x = 1.0 + 0.5 * (u(rng) - 0.5); // 1 m errors, spread +-25 %
            v[517] = 1e7;
            cases.emplace_back("one 1e7 outlier among 1 m", v);
        }
        {
            std::vector<double> v(5000);
            for (double& x : v) x = std::pow(10.0, -8.0 + 15.0 * u(rng));
            cases.emplace_back("log-uniform over 15 decades", v);
        }
        {
            std::vector<double> v(2000);
            for (std::size_t i = 0; i < v.size(); ++i) v[i] = (i < 120 ? 1e-5 : 1e7) * (1.0 + u(rng));
            cases.emplace_back("clusters 12 decades apart", v);
        }
        {
            std::vector<double> v(3000);
            for (double& x : v) x = std::ldexp(1.0 + u(rng), static_cast<int>(-1020 + 2040 * u(rng)));
            v[0] = 0.0; // an exact zero
            cases.emplace_back("the normal double range", v);
        }
        for (const auto& [what, values] : cases) {
            time_series_accumulator whole(1, p, 2);
            std::vector<time_series_accumulator> chunks;
            for (std::size_t c = 0; c * 256 < values.size(); ++c) {
                time_series_accumulator part(1, p, 2);
                for (std::size_t i = c * 256; i < std::min(values.size(), (c + 1) * 256); ++i) {
                    const std::vector<double> one{values[i]};
                    part.add_series(one, i % 2);
                    whole.add_series(one, i % 2);
                }
                chunks.push_back(std::move(part));
            }
            time_series_accumulator merged(1, p, 2);
            for (std::size_t c = chunks.size(); c-- > 0;) merged.merge(chunks[c]);
            EXPECT_TRUE(merged == whole) << what;
            const double worst = check_against_order_statistics(merged.at(0), values, what);
            std::vector<double> even;
            for (std::size_t i = 0; i < values.size(); i += 2) even.push_back(values[i]);
            const double worst0 = check_against_order_statistics(merged.at(0, 0), even, what + ", group 0");
            std::cout << "precision " << p << ", " << what << ": worst quantile relative error " << worst << " pooled, "
                      << worst0 << " group 0 (bound " << merged.quantile_relative_accuracy() << ")\n";
        }
    }
}

// Groups (sweep points): a group's statistics are those of an accumulator fed only that group's series, the pooled
// ones those of an accumulator fed every series; a group that received nothing is empty; serialization round-trips
// with empty groups. Reference: separately fed single-group accumulators, compared bit for bit.
TEST(TimeSeriesAccumulator, GroupsAreTheirOwnSamplesAndPoolToAll)
{
    const std::size_t n_times = 5;
    std::mt19937_64 rng(7);
    std::lognormal_distribution<double> ln(0.0, 3.0);
    time_series_accumulator grouped(n_times, 6, 3);
    time_series_accumulator all(n_times, 6);
    time_series_accumulator g2(n_times, 6);
    for (int i = 0; i < 700; ++i) {
        std::vector<double> s(n_times);
        for (double& x : s) x = ln(rng);
        const std::size_t g = i % 3 == 1 ? 2 : 0; // group 1 stays empty
        grouped.add_series(s, g);
        all.add_series(s);
        if (g == 2) g2.add_series(s);
    }
    const auto pooled = grouped.summaries();
    const auto ref = all.summaries();
    const auto in2 = grouped.summaries(2);
    const auto ref2 = g2.summaries();
    for (std::size_t k = 0; k < n_times; ++k) {
        expect_bit_equal(pooled[k], ref[k], "pooled " + std::to_string(k));
        expect_bit_equal(in2[k], ref2[k], "group 2 " + std::to_string(k));
        EXPECT_EQ(grouped.summaries(1)[k].count, 0U);
    }
    std::vector<std::uint64_t> w;
    grouped.serialize(w);
    std::span<const std::uint64_t> in(w);
    const auto back = time_series_accumulator::deserialize(in);
    EXPECT_TRUE(in.empty());
    EXPECT_TRUE(back == grouped);
    EXPECT_EQ(back.groups(), 3U);
    EXPECT_THROW(grouped.add_series(std::vector<double>(n_times), 3), std::invalid_argument);
    // A long series no group holds (a chunk whose samples are all invalid) is a few words and reads back, also as
    // the last state of a checkpoint (nothing after it).
    const time_series_accumulator none(5001, 6, 2);
    std::vector<std::uint64_t> wn;
    none.serialize(wn);
    EXPECT_EQ(wn.size(), 5U);
    std::span<const std::uint64_t> inn(wn);
    EXPECT_TRUE(time_series_accumulator::deserialize(inn) == none);
    EXPECT_TRUE(inn.empty());
    time_series_accumulator two(n_times, 6, 2);
    EXPECT_THROW(two.merge(grouped), std::invalid_argument);
}

// Memory per time point (statistics.hpp's figure): n values spanning D decades hold at most 120 D x 9/8 + 4 buckets
// (logarithmic scheme, 36 a binade) of 1 byte while every count is < 256, and the whole accumulator stays under the
// documented 2.6 kB for 65535 values spread over 15 decades. Reference: allocated_bytes() of the accumulator (heap
// windows and inline).
TEST(TimeSeriesAccumulator, MemoryPerTimePointIsBounded)
{
    constexpr int p = relmc::quantile_sketch::percent_buckets;
    EXPECT_EQ(relmc::quantile_sketch::percent_buckets_per_binade(), 36);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    {
        relmc::scalar_accumulator a(p);
        for (int i = 0; i < 255; ++i) a.add(std::pow(10.0, 5.0 * u(rng)));
        EXPECT_LE(a.allocated_buckets(), static_cast<std::size_t>(120 * 5 * 9 / 8 + 4));
    }
    relmc::scalar_accumulator a(p);
    for (int i = 0; i < 65535; ++i) a.add(std::pow(10.0, -8.0 + 15.0 * u(rng)));
    EXPECT_LE(a.allocated_bytes(), 2600U);
    std::cout << "65535 values over 15 decades: " << a.allocated_bytes() << " bytes, " << a.allocated_buckets()
              << " buckets\n";
}
