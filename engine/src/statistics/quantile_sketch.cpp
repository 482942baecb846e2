// The fixed-bucket quantile sketch (statistics.hpp quantile_sketch): bucket keys from the IEEE bit pattern, the
// logarithmic scheme's table, the sparse stores of counts, ranks to values and the serialized state.
#include "relmc/engine/statistics/statistics.hpp"

#include "statistics/statistics_shared.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

namespace relmc {

// ---------------------------------------------------------------------------------------------------------
// quantile_sketch

namespace {

// The logarithmic scheme's table (statistics.hpp): fine bucket j (top 10 mantissa bits) -> bucket of its binade, and
// the first fine index of each bucket (start[G] = 1024).
struct percent_table {
    std::array<std::uint8_t, 1024> group{};
    std::array<std::uint16_t, 1025> start{};
    int n = 0;
    double accuracy = 0;
    percent_table()
    {
        int s = 0;
        while (s < 1024) {
            // The largest e with (1024 + e) * 50 <= (1024 + s) * 51, at least s + 1: fine indices [s, e).
            int e = std::max(s + 1, std::min(1024, ((1024 + s) * 51) / 50 - 1024));
            start[static_cast<std::size_t>(n)] = static_cast<std::uint16_t>(s);
            for (int j = s; j < e; ++j) group[static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(n);
            const double lo = 1024.0 + s;
            const double hi = 1024.0 + e;
            accuracy = std::max(accuracy, (hi - lo) / (hi + lo));
            ++n;
            s = e;
        }
        start[static_cast<std::size_t>(n)] = 1024;
        accuracy *= 1 + 0x1p-50; // the estimate's one rounding and the ratio's
    }
};

const percent_table& percent() noexcept
{
    static const percent_table t;
    return t;
}

} // namespace

double quantile_sketch::percent_accuracy() noexcept
{
    return percent().accuracy;
}
int quantile_sketch::percent_buckets_per_binade() noexcept
{
    return percent().n;
}

quantile_sketch::quantile_sketch(int precision_bits) : p_(precision_bits)
{
    if (precision_bits < 0 || precision_bits > max_precision_bits)
        throw std::invalid_argument("quantile_sketch: precision_bits = " + std::to_string(precision_bits) +
                                    " outside [0, " + std::to_string(max_precision_bits) + "]");
}

std::int64_t quantile_sketch::key_of(double magnitude) const noexcept
{
    const auto bits = std::bit_cast<std::uint64_t>(magnitude);
    if (p_ == percent_buckets) {
        const auto& t = percent();
        return static_cast<std::int64_t>(bits >> 52) * t.n + t.group[(bits >> 42) & 1023];
    }
    return static_cast<std::int64_t>(bits >> (52 - p_));
}

double quantile_sketch::midpoint_of(std::int64_t key) const noexcept
{
    if (p_ == percent_buckets) {
        const auto& t = percent();
        const auto e = static_cast<int>(key / t.n);
        const auto g = static_cast<std::size_t>(key % t.n);
        const double lo = t.start[g];
        const double hi = t.start[g + 1];
        if (e == 0) return std::ldexp(0.5 * (lo + hi), -1032); // subnormal: fine index j is j 2^-1032
        const double ml = 1024.0 + lo;
        const double mh = 1024.0 + hi;
        return std::ldexp(2.0 * ml * mh / (ml + mh), e - 1023 - 10); // harmonic mean; 2 ml mh and ml + mh exact
    }
    const int shift = 52 - p_;
    const double lo = std::bit_cast<double>(static_cast<std::uint64_t>(key) << shift);
    const double hi = std::bit_cast<double>(static_cast<std::uint64_t>(key + 1) << shift);
    if (std::isinf(hi)) return lo; // top bucket of the double range; the caller clamps to max
    return lo + 0.5 * (hi - lo);   // exact: p + 1 significant bits
}

double quantile_sketch::relative_accuracy() const noexcept
{
    return p_ == percent_buckets ? percent_accuracy() : std::ldexp(1.0, -(p_ + 1));
}

void quantile_sketch::store::add(std::int64_t key, std::uint64_t n)
{
    const auto size = static_cast<std::int64_t>(counts.size());
    if (counts.empty()) {
        offset = key;
        counts.assign_zeros(1);
    } else if (key < offset || key >= offset + size) {
        // A new window of the needed size plus 1/8 slack on the growing side, allocated exactly (std::vector's
        // own growth would double the capacity: the per-time sketches are most of a run's memory).
        const std::int64_t slack = std::max<std::int64_t>(2, size / 8);
        const std::int64_t lo = key < offset ? key - slack : offset;
        const std::int64_t hi = key < offset ? offset + size - 1 : key + slack;
        counts = counts.window(lo - offset, static_cast<std::size_t>(hi - lo + 1));
        offset = lo;
    }
    counts.add(static_cast<std::size_t>(key - offset), n);
    total += n;
}

void quantile_sketch::store::merge(const store& other)
{
    if (other.total == 0) return;
    const std::size_t lo = other.counts.first_nonzero();
    const std::size_t hi = other.counts.last_nonzero();
    // Make room for the whole range first, then add bucket by bucket.
    add(other.offset + static_cast<std::int64_t>(lo), 0);
    add(other.offset + static_cast<std::int64_t>(hi), 0);
    const std::int64_t shift = other.offset - offset;
    other.counts.scan(lo, hi + 1, [&](std::size_t i, std::uint64_t c) {
        if (c != 0) counts.add(static_cast<std::size_t>(static_cast<std::int64_t>(i) + shift), c);
        return false;
    });
    total += other.total;
}

bool quantile_sketch::store::same_as(const store& other) const noexcept
{
    if (total != other.total) return false;
    if (total == 0) return true;
    const std::size_t a0 = counts.first_nonzero();
    const std::size_t a1 = counts.last_nonzero();
    const std::size_t b0 = other.counts.first_nonzero();
    const std::size_t b1 = other.counts.last_nonzero();
    if (offset + static_cast<std::int64_t>(a0) != other.offset + static_cast<std::int64_t>(b0) || a1 - a0 != b1 - b0)
        return false;
    bool equal = true;
    counts.scan(a0, a1 + 1, [&](std::size_t i, std::uint64_t c) {
        equal = c == other.counts[b0 + (i - a0)];
        return !equal;
    });
    return equal;
}

// Encoding: [0] empty; [1, first key, n, w, ceil(n 2^w / 8) words] dense, the n counts packed little-endian in
// 2^w bytes each (w the smallest that holds the largest count); [2, nnz, nnz (key, count) pairs] sparse. The
// shorter one is used (dense on a tie), so equal histograms give equal words.
void quantile_sketch::store::serialize(std::vector<std::uint64_t>& out) const
{
    if (total == 0) {
        out.push_back(0);
        return;
    }
    const std::size_t lo = counts.first_nonzero();
    const std::size_t hi = counts.last_nonzero();
    const std::size_t n = hi - lo + 1;
    std::size_t nnz = 0;
    std::uint64_t largest = 0;
    counts.scan(lo, hi + 1, [&](std::size_t, std::uint64_t c) {
        nnz += c != 0 ? 1 : 0;
        largest = std::max(largest, c);
        return false;
    });
    unsigned w = 0;
    while (w < 3 && (largest >> (8U << w)) != 0) ++w;
    const std::size_t per_word = 8U >> w;
    const std::size_t words = (n + per_word - 1) / per_word;
    if (2 + words <= 2 * nnz) {
        out.push_back(1);
        out.push_back(static_cast<std::uint64_t>(offset + static_cast<std::int64_t>(lo)));
        out.push_back(n);
        out.push_back(w);
        const unsigned bits = 8U << w;
        const std::size_t first_word = out.size();
        out.resize(first_word + words, 0);
        counts.scan(lo, hi + 1, [&](std::size_t i, std::uint64_t c) {
            const std::size_t j = i - lo;
            out[first_word + j / per_word] |= c << (j % per_word * bits % 64);
            return false;
        });
        return;
    }
    out.push_back(2);
    out.push_back(nnz);
    counts.scan(lo, hi + 1, [&](std::size_t i, std::uint64_t c) {
        if (c != 0) {
            out.push_back(static_cast<std::uint64_t>(offset + static_cast<std::int64_t>(i)));
            out.push_back(c);
        }
        return false;
    });
}

quantile_sketch::store quantile_sketch::store::deserialize(std::span<const std::uint64_t>& in)
{
    store s;
    const auto mode = take(in, "histogram encoding");
    if (mode == 0) return s;
    if (mode == 1) {
        const auto first = take(in, "histogram offset");
        const auto n = take(in, "histogram length");
        const auto w = take(in, "histogram count width");
        if (w > 3) throw std::invalid_argument("statistics state: histogram count width " + std::to_string(w));
        const std::uint64_t per_word = 8U >> w;
        const std::uint64_t words = (n + per_word - 1) / per_word;
        if (n == 0 || n > (std::uint64_t{1} << 24) || words > in.size())
            throw std::invalid_argument("statistics state: histogram length " + std::to_string(n) +
                                        " is not plausible");
        const unsigned bits = 8U << w;
        const std::uint64_t mask = bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
        s.offset = static_cast<std::int64_t>(first);
        s.counts.assign_zeros(static_cast<std::size_t>(n));
        for (std::uint64_t i = 0; i < n; ++i) {
            const std::uint64_t v = (in[i / per_word] >> (i % per_word * bits % 64)) & mask;
            if (v != 0) s.counts.add(static_cast<std::size_t>(i), v);
        }
        in = in.subspan(words);
    } else if (mode == 2) {
        const auto nnz = take(in, "histogram bucket count");
        if (nnz == 0 || nnz > in.size() / 2)
            throw std::invalid_argument("statistics state: sparse histogram of " + std::to_string(nnz) + " buckets");
        std::int64_t prev = 0;
        for (std::uint64_t i = 0; i < nnz; ++i) {
            const auto key = static_cast<std::int64_t>(in[2 * i]);
            if (i > 0 && key <= prev) throw std::invalid_argument("statistics state: sparse keys not increasing");
            prev = key;
        }
        const auto first = static_cast<std::int64_t>(in[0]);
        const auto last = static_cast<std::int64_t>(in[2 * (nnz - 1)]);
        if (last - first >= (std::int64_t{1} << 24))
            throw std::invalid_argument("statistics state: sparse histogram range is not plausible");
        s.offset = first;
        s.counts.assign_zeros(static_cast<std::size_t>(last - first + 1));
        for (std::uint64_t i = 0; i < nnz; ++i)
            s.counts.add(static_cast<std::size_t>(static_cast<std::int64_t>(in[2 * i]) - first), in[2 * i + 1]);
        in = in.subspan(2 * nnz);
    } else {
        throw std::invalid_argument("statistics state: unknown histogram encoding " + std::to_string(mode));
    }
    s.counts.scan(0, s.counts.size(), [&](std::size_t, std::uint64_t c) {
        s.total += c;
        return false;
    });
    return s;
}

void quantile_sketch::add(double x)
{
    if (x == 0.0) {
        ++zero_;
    } else if (x > 0.0) {
        pos_.add(key_of(x), 1);
    } else {
        neg_.add(key_of(-x), 1);
    }
}

void quantile_sketch::merge(const quantile_sketch& other)
{
    if (other.p_ != p_)
        throw std::invalid_argument("quantile_sketch::merge: precision_bits differ (" + std::to_string(p_) + " vs " +
                                    std::to_string(other.p_) + ")");
    zero_ += other.zero_;
    neg_.merge(other.neg_);
    pos_.merge(other.pos_);
}

double quantile_sketch::value_at_rank(std::uint64_t k) const noexcept
{
    double v = nan_value();
    values_at_ranks(std::span<const std::uint64_t>(&k, 1), std::span<double>(&v, 1));
    return v;
}

void quantile_sketch::values_at_ranks(std::span<const std::uint64_t> ranks, std::span<double> out) const noexcept
{
    // Each side's histogram is scanned once, in key order, for all the ranks that fall in it. A negative value of
    // rank k (most negative first) is the |x| of ascending rank n_neg + 1 - k: so the negative side's ranks are
    // visited last to first.
    const std::uint64_t n_neg = neg_.total;
    const std::uint64_t n_low = n_neg + zero_;
    std::size_t first_pos = 0;
    while (first_pos < ranks.size() && ranks[first_pos] <= n_low) ++first_pos;
    std::size_t first_zero = first_pos;
    while (first_zero > 0 && ranks[first_zero - 1] > n_neg) --first_zero;
    for (std::size_t j = first_zero; j < first_pos; ++j) out[j] = 0.0;
    std::size_t next = first_zero; // negative side: ranks[next - 1] is the one still to find
    std::uint64_t seen = 0;
    neg_.counts.scan(0, neg_.counts.size(), [&](std::size_t i, std::uint64_t c) {
        seen += c;
        while (next > 0 && ranks[next - 1] > 0 && seen >= n_neg + 1 - ranks[next - 1])
            out[--next] = -midpoint_of(neg_.offset + static_cast<std::int64_t>(i));
        return next == 0;
    });
    for (std::size_t j = 0; j < next; ++j) out[j] = nan_value(); // k = 0
    std::size_t j = first_pos;
    seen = n_low;
    pos_.counts.scan(0, pos_.counts.size(), [&](std::size_t i, std::uint64_t c) {
        seen += c;
        while (j < ranks.size() && ranks[j] <= seen) out[j++] = midpoint_of(pos_.offset + static_cast<std::int64_t>(i));
        return j == ranks.size();
    });
    for (; j < ranks.size(); ++j) out[j] = nan_value(); // k > count()
}

bool quantile_sketch::operator==(const quantile_sketch& other) const noexcept
{
    return p_ == other.p_ && zero_ == other.zero_ && neg_.same_as(other.neg_) && pos_.same_as(other.pos_);
}

void quantile_sketch::serialize(std::vector<std::uint64_t>& out) const
{
    out.push_back(static_cast<std::uint64_t>(p_));
    out.push_back(zero_);
    neg_.serialize(out);
    pos_.serialize(out);
}

quantile_sketch quantile_sketch::deserialize(std::span<const std::uint64_t>& in)
{
    const auto p = take(in, "quantile precision");
    if (p > static_cast<std::uint64_t>(max_precision_bits))
        throw std::invalid_argument("statistics state: quantile precision " + std::to_string(p) + " out of range");
    quantile_sketch s(static_cast<int>(p));
    s.zero_ = take(in, "zero count");
    s.neg_ = store::deserialize(in);
    s.pos_ = store::deserialize(in);
    return s;
}

} // namespace relmc
