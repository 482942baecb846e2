// The mergeable accumulators of cross-sample statistics (statistics.hpp): scalar_accumulator (count, min, max, the
// exact sums of x and x^2, the quantile sketch) and time_series_accumulator (one per output time and group). The exact
// sums are in exact_sum.cpp, the sketch in quantile_sketch.cpp.
#include "relmc/engine/statistics/statistics.hpp"

#include "statistics/statistics_shared.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace relmc {

// ---------------------------------------------------------------------------------------------------------
// scalar_accumulator

scalar_accumulator::scalar_accumulator(int precision_bits) : sketch_(precision_bits) {}

bool scalar_accumulator::admit(double& x)
{
    if (!std::isfinite(x)) {
        ++nonfinite_;
        return false;
    }
    if (x == 0.0) x = 0.0; // -0.0 -> +0.0, so that min/max do not depend on the order of +-0
    if (count_ == 0) {
        min_ = x;
        max_ = x;
    } else {
        min_ = std::min(min_, x);
        max_ = std::max(max_, x);
    }
    ++count_;
    sketch_.add(x);
    return true;
}

void scalar_accumulator::add(double x)
{
    if (!admit(x)) return;
    sum_.add(x);
    sumsq_.add(x * x);
}

void scalar_accumulator::add(std::span<const double> xs)
{
    // add(x) for each x, the sums through exact_sum::add of a span (the same state), a block at a time.
    constexpr std::size_t block = 64;
    double finite[block], squares[block];
    for (std::size_t i0 = 0; i0 < xs.size(); i0 += block) {
        const std::size_t n = std::min(block, xs.size() - i0);
        std::size_t m = 0;
        for (std::size_t i = i0; i < i0 + n; ++i) {
            double x = xs[i];
            if (!admit(x)) continue;
            finite[m] = x;
            squares[m] = x * x;
            ++m;
        }
        sum_.add(std::span<const double>(finite, m));
        sumsq_.add(std::span<const double>(squares, m));
    }
}

void scalar_accumulator::merge(const scalar_accumulator& other)
{
    if (other.precision_bits() != precision_bits())
        throw std::invalid_argument("scalar_accumulator::merge: quantile precision_bits differ (" +
                                    std::to_string(precision_bits()) + " vs " + std::to_string(other.precision_bits()) +
                                    ")");
    if (other.count_ > 0) {
        if (count_ == 0) {
            min_ = other.min_;
            max_ = other.max_;
        } else {
            min_ = std::min(min_, other.min_);
            max_ = std::max(max_, other.max_);
        }
    }
    count_ += other.count_;
    nonfinite_ += other.nonfinite_;
    sum_.merge(other.sum_);
    sumsq_.merge(other.sumsq_);
    sketch_.merge(other.sketch_);
}

double scalar_accumulator::sum() const noexcept
{
    return sum_.value();
}

double scalar_accumulator::mean() const noexcept
{
    return count_ == 0 ? nan_value() : sum_.value() / static_cast<double>(count_);
}

double scalar_accumulator::rms() const noexcept
{
    return count_ == 0 ? nan_value() : std::sqrt(sumsq_.value() / static_cast<double>(count_));
}

double scalar_accumulator::min() const noexcept
{
    return count_ == 0 ? nan_value() : min_;
}
double scalar_accumulator::max() const noexcept
{
    return count_ == 0 ? nan_value() : max_;
}

namespace {

// Rank k = ceil(num n / den) of the order statistic of quantile num / den among n > 0 values, in [1, n].
std::uint64_t quantile_rank(std::uint64_t num, std::uint64_t den, std::uint64_t n) noexcept
{
    const auto prod = static_cast<u128>(num) * n;
    return std::clamp<std::uint64_t>(static_cast<std::uint64_t>((prod + den - 1) / den), 1, n);
}

} // namespace

double scalar_accumulator::value_of_rank(std::uint64_t k, double sketched) const noexcept
{
    if (k == 1) return min_;
    if (k == count_) return max_;
    return std::clamp(sketched, min_, max_);
}

double scalar_accumulator::quantile_ratio(std::uint64_t num, std::uint64_t den) const noexcept
{
    if (count_ == 0 || den == 0 || num > den) return nan_value();
    const std::uint64_t k = quantile_rank(num, den, count_);
    return value_of_rank(k, k == 1 || k == count_ ? 0.0 : sketch_.value_at_rank(k));
}

double scalar_accumulator::quantile(double q) const noexcept
{
    if (!(q >= 0.0 && q <= 1.0)) return nan_value();
    constexpr std::uint64_t den = 1000000;
    return quantile_ratio(static_cast<std::uint64_t>(std::llround(q * static_cast<double>(den))), den);
}

stat_summary scalar_accumulator::summary() const noexcept
{
    stat_summary s{count_, mean(), rms(), min(), max()};
    double* q[] = {&s.p1, &s.p5, &s.p25, &s.p50, &s.p75, &s.p90, &s.p95, &s.p99};
    static_assert(std::size(q) == summary_percents.size());
    if (count_ == 0) {
        for (double* v : q) *v = nan_value();
        return s;
    }
    // All eight quantiles from one scan of the histogram (summary_percents ascend, so do their ranks).
    std::array<std::uint64_t, summary_percents.size()> ranks{};
    std::array<double, summary_percents.size()> sketched{};
    for (std::size_t i = 0; i < ranks.size(); ++i) ranks[i] = quantile_rank(summary_percents[i], 100, count_);
    sketch_.values_at_ranks(ranks, sketched);
    for (std::size_t i = 0; i < ranks.size(); ++i) *q[i] = value_of_rank(ranks[i], sketched[i]);
    return s;
}

bool scalar_accumulator::operator==(const scalar_accumulator& other) const noexcept
{
    if (count_ != other.count_ || nonfinite_ != other.nonfinite_) return false;
    if (count_ > 0 && (std::bit_cast<std::uint64_t>(min_) != std::bit_cast<std::uint64_t>(other.min_) ||
                       std::bit_cast<std::uint64_t>(max_) != std::bit_cast<std::uint64_t>(other.max_)))
        return false;
    return sum_ == other.sum_ && sumsq_ == other.sumsq_ && sketch_ == other.sketch_;
}

void scalar_accumulator::serialize(std::vector<std::uint64_t>& out) const
{
    out.push_back(count_);
    out.push_back(nonfinite_);
    out.push_back(count_ > 0 ? std::bit_cast<std::uint64_t>(min_) : 0);
    out.push_back(count_ > 0 ? std::bit_cast<std::uint64_t>(max_) : 0);
    sum_.serialize(out);
    sumsq_.serialize(out);
    sketch_.serialize(out);
}

scalar_accumulator scalar_accumulator::deserialize(std::span<const std::uint64_t>& in)
{
    const auto count = take(in, "count");
    const auto nonfinite = take(in, "non-finite count");
    const auto mn = std::bit_cast<double>(take(in, "min"));
    const auto mx = std::bit_cast<double>(take(in, "max"));
    auto sum = exact_sum::deserialize(in);
    auto sumsq = exact_sum::deserialize(in);
    auto sketch = quantile_sketch::deserialize(in);
    if (sketch.count() != count)
        throw std::invalid_argument("statistics state: histogram holds " + std::to_string(sketch.count()) +
                                    " values, count says " + std::to_string(count));
    scalar_accumulator a(sketch.precision_bits());
    a.count_ = count;
    a.nonfinite_ = nonfinite;
    a.min_ = count > 0 ? mn : 0.0;
    a.max_ = count > 0 ? mx : 0.0;
    a.sum_ = sum;
    a.sumsq_ = sumsq;
    a.sketch_ = std::move(sketch);
    return a;
}

// ---------------------------------------------------------------------------------------------------------
// time_series_accumulator

time_series_accumulator::time_series_accumulator(std::size_t n_times, int precision_bits, std::size_t n_groups)
    : p_(precision_bits), n_times_(n_times), groups_(n_groups)
{
    (void)quantile_sketch(precision_bits); // validates the precision
    if (n_groups == 0) throw std::invalid_argument("time_series_accumulator: no groups");
}

void time_series_accumulator::add_series(std::span<const double> series, std::size_t group)
{
    if (series.size() != n_times_ || group >= groups_.size())
        throw std::invalid_argument("time_series_accumulator::add_series: series of " + std::to_string(series.size()) +
                                    " values for " + std::to_string(n_times_) + " time points, group " +
                                    std::to_string(group) + " of " + std::to_string(groups_.size()));
    auto& acc = groups_[group];
    if (acc.empty()) acc.assign(n_times_, scalar_accumulator(p_));
    for (std::size_t k = 0; k < n_times_; ++k) acc[k].add(series[k]);
}

void time_series_accumulator::add_series_of(std::span<const double> series, std::span<const std::size_t> lanes,
                                            std::size_t group)
{
    for (const std::size_t i : lanes)
        if (series.size() / std::max<std::size_t>(n_times_, 1) <= i || group >= groups_.size())
            throw std::invalid_argument("time_series_accumulator::add_series_of: series " + std::to_string(i) + " of " +
                                        std::to_string(series.size()) + " values for " + std::to_string(n_times_) +
                                        " time points, group " + std::to_string(group) + " of " +
                                        std::to_string(groups_.size()));
    if (lanes.empty()) return;
    auto& acc = groups_[group];
    if (acc.empty()) acc.assign(n_times_, scalar_accumulator(p_));
    std::vector<double> at_k(lanes.size());
    for (std::size_t k = 0; k < n_times_; ++k) {
        for (std::size_t j = 0; j < lanes.size(); ++j) at_k[j] = series[lanes[j] * n_times_ + k];
        acc[k].add(at_k);
    }
}

void time_series_accumulator::merge(const time_series_accumulator& other)
{
    if (other.n_times_ != n_times_ || other.p_ != p_ || other.groups_.size() != groups_.size())
        throw std::invalid_argument("time_series_accumulator::merge: " + std::to_string(n_times_) + " time points, " +
                                    std::to_string(groups_.size()) + " groups, precision " + std::to_string(p_) +
                                    " vs " + std::to_string(other.n_times_) + ", " +
                                    std::to_string(other.groups_.size()) + ", " + std::to_string(other.p_));
    for (std::size_t g = 0; g < groups_.size(); ++g) {
        const auto& from = other.groups_[g];
        if (from.empty()) continue;
        auto& into = groups_[g];
        if (into.empty()) {
            into = from;
            continue;
        }
        for (std::size_t k = 0; k < n_times_; ++k) into[k].merge(from[k]);
    }
}

scalar_accumulator time_series_accumulator::at(std::size_t k) const
{
    if (k >= n_times_) throw std::out_of_range("time_series_accumulator::at: time index out of range");
    scalar_accumulator a(p_);
    for (const auto& g : groups_)
        if (!g.empty()) a.merge(g[k]);
    return a;
}

scalar_accumulator time_series_accumulator::at(std::size_t k, std::size_t group) const
{
    if (k >= n_times_ || group >= groups_.size())
        throw std::out_of_range("time_series_accumulator::at: time index or group out of range");
    return groups_[group].empty() ? scalar_accumulator(p_) : groups_[group][k];
}

std::vector<stat_summary> time_series_accumulator::summaries() const
{
    std::vector<stat_summary> out;
    out.reserve(n_times_);
    for (std::size_t k = 0; k < n_times_; ++k)
        out.push_back(groups_.size() == 1 && !groups_[0].empty() ? groups_[0][k].summary() : at(k).summary());
    return out;
}

std::vector<stat_summary> time_series_accumulator::summaries(std::size_t group) const
{
    if (group >= groups_.size()) throw std::out_of_range("time_series_accumulator::summaries: group out of range");
    std::vector<stat_summary> out;
    out.reserve(n_times_);
    const scalar_accumulator empty(p_);
    for (std::size_t k = 0; k < n_times_; ++k)
        out.push_back(groups_[group].empty() ? empty.summary() : groups_[group][k].summary());
    return out;
}

std::size_t time_series_accumulator::allocated_bytes() const noexcept
{
    std::size_t n = 0;
    for (const auto& g : groups_)
        for (const auto& a : g) n += a.allocated_bytes();
    return n;
}

bool time_series_accumulator::operator==(const time_series_accumulator& other) const noexcept
{
    if (p_ != other.p_ || n_times_ != other.n_times_ || groups_.size() != other.groups_.size()) return false;
    const scalar_accumulator empty(p_);
    for (std::size_t g = 0; g < groups_.size(); ++g) {
        const auto& a = groups_[g];
        const auto& b = other.groups_[g];
        for (std::size_t k = 0; k < n_times_; ++k)
            if (!((a.empty() ? empty : a[k]) == (b.empty() ? empty : b[k]))) return false;
    }
    return true;
}

// Encoding: p, n_times, n_groups, then per group a flag (0: holds nothing, 1: n_times accumulators follow).
void time_series_accumulator::serialize(std::vector<std::uint64_t>& out) const
{
    out.push_back(static_cast<std::uint64_t>(p_));
    out.push_back(n_times_);
    out.push_back(groups_.size());
    for (const auto& g : groups_) {
        bool any = false;
        for (const auto& a : g) any = any || a.count() > 0 || a.nonfinite_count() > 0;
        out.push_back(any ? 1 : 0);
        if (any)
            for (const auto& a : g) a.serialize(out);
    }
}

time_series_accumulator time_series_accumulator::deserialize(std::span<const std::uint64_t>& in)
{
    const auto p = take(in, "series precision");
    const auto n = take(in, "series length");
    const auto groups = take(in, "series groups");
    // n is checked against the words left only where a group holds accumulators: a series no group holds is 3 + G
    // words whatever its length (e.g. a rule none of whose samples in a chunk is valid).
    if (p > static_cast<std::uint64_t>(quantile_sketch::max_precision_bits) || groups == 0 || groups > in.size())
        throw std::invalid_argument("statistics state: malformed time series header");
    time_series_accumulator s(static_cast<std::size_t>(n), static_cast<int>(p), static_cast<std::size_t>(groups));
    for (auto& g : s.groups_) {
        const auto flag = take(in, "series group flag");
        if (flag > 1) throw std::invalid_argument("statistics state: malformed time series group flag");
        if (flag == 0) continue;
        if (n > in.size()) throw std::invalid_argument("statistics state: time series longer than its state");
        g.reserve(n);
        for (std::uint64_t k = 0; k < n; ++k) {
            g.push_back(scalar_accumulator::deserialize(in));
            if (g.back().precision_bits() != s.p_)
                throw std::invalid_argument("statistics state: time point precision differs from the series");
        }
    }
    return s;
}

} // namespace relmc
