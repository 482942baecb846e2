// Exact, mergeable cross-sample statistics; see statistics.hpp for the method and its accuracy.
#include "relmc/engine/statistics/statistics.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace relmc {

namespace {

__extension__ typedef unsigned __int128 u128; // NOLINT(modernize-use-using): __extension__ silences -Wpedantic

constexpr std::uint64_t mantissa_mask = (std::uint64_t{1} << 52) - 1;
constexpr std::uint64_t digit_mask = 0xffffffffULL;
constexpr std::int64_t digit_base = std::int64_t{1} << 32;
// Carries are propagated every 2^20 adds: after normalization every digit is in [0, 2^32) and each add contributes
// less than 2^32 to a limb, so no limb exceeds 2^53 in magnitude (2^63 would be the limit); the 70-limb pass costs
// well under 1e-4 of the adds it follows.
constexpr std::uint32_t pending_limit = std::uint32_t{1} << 20;

std::uint64_t take(std::span<const std::uint64_t>& in, const char* what)
{
    if (in.empty()) throw std::invalid_argument(std::string("statistics state truncated while reading ") + what);
    const std::uint64_t v = in.front();
    in = in.subspan(1);
    return v;
}

double nan_value() noexcept
{
    return std::numeric_limits<double>::quiet_NaN();
}

} // namespace

// ---------------------------------------------------------------------------------------------------------
// exact_sum

void exact_sum::add(double x)
{
    const auto bits = std::bit_cast<std::uint64_t>(x);
    const auto biased = static_cast<int>((bits >> 52) & 0x7ff);
    std::uint64_t mant = bits & mantissa_mask;
    const bool negative = (bits >> 63) != 0;
    if (biased == 0x7ff) {
        if (mant != 0)
            special_ |= 4;
        else
            special_ |= negative ? 2 : 1;
        return;
    }
    int e = -1074; // exponent of the mantissa's unit bit
    if (biased != 0) {
        mant |= std::uint64_t{1} << 52;
        e = biased - 1075;
    }
    if (mant == 0) return;
    const int pos = e - bit0_exponent; // >= 14
    const int k = pos >> 5;
    const int s = pos & 31;
    const u128 v = static_cast<u128>(mant) << s; // < 2^85
    const auto d0 = static_cast<std::int64_t>(static_cast<std::uint64_t>(v) & digit_mask);
    const auto d1 = static_cast<std::int64_t>(static_cast<std::uint64_t>(v >> 32) & digit_mask);
    const auto d2 = static_cast<std::int64_t>(static_cast<std::uint64_t>(v >> 64));
    // One limb above the three touched ones takes the carries of the next normalization. The window usually holds
    // them already (values of one metric span few binades): cover() only when it does not.
    if (k < first_ || k + 3 >= first_ + static_cast<int>(limb_.size())) cover(k, k + 3);
    std::int64_t* l = limb_.data() + (k - first_);
    if (negative) {
        l[0] -= d0;
        l[1] -= d1;
        l[2] -= d2;
    } else {
        l[0] += d0;
        l[1] += d1;
        l[2] += d2;
    }
    if (++pending_ >= pending_limit) normalize();
}

void exact_sum::add(std::span<const double> xs)
{
    // As add(x) for each x in turn, with the three digits of consecutive values of the same limb index summed in
    // registers and added to the limbs once a run of that index (values of one metric at one time point mostly share
    // it: a limb spans 32 binary exponents). The limbs are the same integers after each normalization (every
    // 2^20 adds, at the same add as add(x)'s), so the state is the same.
    int run = -1; // limb index of the run held in a0..a2
    std::int64_t a0 = 0, a1 = 0, a2 = 0;
    const auto flush = [&] {
        if (run < 0) return;
        if (run < first_ || run + 3 >= first_ + static_cast<int>(limb_.size())) cover(run, run + 3);
        std::int64_t* l = limb_.data() + (run - first_);
        l[0] += a0;
        l[1] += a1;
        l[2] += a2;
        a0 = a1 = a2 = 0;
        run = -1;
    };
    for (const double x : xs) {
        const auto bits = std::bit_cast<std::uint64_t>(x);
        const auto biased = static_cast<int>((bits >> 52) & 0x7ff);
        std::uint64_t mant = bits & mantissa_mask;
        const bool negative = (bits >> 63) != 0;
        if (biased == 0x7ff) {
            if (mant != 0)
                special_ |= 4;
            else
                special_ |= negative ? 2 : 1;
            continue;
        }
        int e = -1074;
        if (biased != 0) {
            mant |= std::uint64_t{1} << 52;
            e = biased - 1075;
        }
        if (mant == 0) continue;
        const int pos = e - bit0_exponent;
        const int k = pos >> 5;
        const u128 v = static_cast<u128>(mant) << (pos & 31);
        const auto d0 = static_cast<std::int64_t>(static_cast<std::uint64_t>(v) & digit_mask);
        const auto d1 = static_cast<std::int64_t>(static_cast<std::uint64_t>(v >> 32) & digit_mask);
        const auto d2 = static_cast<std::int64_t>(static_cast<std::uint64_t>(v >> 64));
        if (k != run) {
            flush();
            run = k;
        }
        if (negative) {
            a0 -= d0;
            a1 -= d1;
            a2 -= d2;
        } else {
            a0 += d0;
            a1 += d1;
            a2 += d2;
        }
        if (++pending_ >= pending_limit) {
            flush();
            normalize();
        }
    }
    flush();
}

void exact_sum::cover(int lo, int hi)
{
    hi = std::min(hi, n_limbs - 1);
    if (limb_.empty()) {
        first_ = lo;
        limb_.assign(static_cast<std::size_t>(hi - lo + 1), 0);
        return;
    }
    const int last = first_ + static_cast<int>(limb_.size()) - 1;
    if (lo >= first_ && hi <= last) return;
    // A new window of exactly the needed size (std::vector's own growth would double the capacity).
    const int new_first = std::min(lo, first_);
    const int new_last = std::max(hi, last);
    std::vector<std::int64_t> w(static_cast<std::size_t>(new_last - new_first + 1), 0);
    std::copy(limb_.begin(), limb_.end(), w.begin() + (first_ - new_first));
    limb_ = std::move(w);
    first_ = new_first;
}

void exact_sum::normalize()
{
    // Carries within the window; the window's top limb stays signed. The window grows upward (memory was
    // reserved by cover() one limb ahead; growing further is rare) while the top is not a digit.
    for (std::size_t k = 0; k + 1 < limb_.size(); ++k) {
        const std::int64_t carry = limb_[k] >> 32; // floor division by 2^32 (arithmetic shift)
        limb_[k] -= carry * digit_base;
        limb_[k + 1] += carry;
    }
    while (!limb_.empty() && first_ + static_cast<int>(limb_.size()) < n_limbs &&
           (limb_.back() >= digit_base || limb_.back() < -digit_base)) {
        const std::int64_t carry = limb_.back() >> 32;
        limb_.back() -= carry * digit_base;
        const int top = first_ + static_cast<int>(limb_.size());
        cover(top, top);
        limb_.back() = carry;
    }
    pending_ = 0;
}

std::array<std::int64_t, exact_sum::n_limbs> exact_sum::normalized() const noexcept
{
    std::array<std::int64_t, n_limbs> d{};
    for (std::size_t k = 0; k < limb_.size(); ++k) d[static_cast<std::size_t>(first_) + k] = limb_[k];
    for (int k = 0; k + 1 < n_limbs; ++k) {
        const std::int64_t carry = d[k] >> 32;
        d[k] -= carry * digit_base;
        d[k + 1] += carry;
    }
    return d;
}

void exact_sum::merge(const exact_sum& other)
{
    special_ |= other.special_;
    if (other.limb_.empty()) return;
    normalize();
    cover(other.first_, other.first_ + static_cast<int>(other.limb_.size()));
    std::int64_t* l = limb_.data() + (other.first_ - first_);
    for (std::size_t k = 0; k < other.limb_.size(); ++k) l[k] += other.limb_[k];
    normalize();
}

bool exact_sum::operator==(const exact_sum& other) const noexcept
{
    return special_ == other.special_ && normalized() == other.normalized();
}

double exact_sum::value() const noexcept
{
    if ((special_ & 4) != 0 || (special_ & 3) == 3) return nan_value();
    if ((special_ & 1) != 0) return std::numeric_limits<double>::infinity();
    if ((special_ & 2) != 0) return -std::numeric_limits<double>::infinity();

    auto d = normalized(); // digits 0..n-2 in [0, 2^32), top limb signed
    const bool negative = d[n_limbs - 1] < 0;
    if (negative) { // magnitude: negate every limb and propagate carries again
        for (auto& x : d) x = -x;
        for (int k = 0; k + 1 < n_limbs; ++k) {
            const std::int64_t carry = d[k] >> 32;
            d[k] -= carry * digit_base;
            d[k + 1] += carry;
        }
    }
    int h = n_limbs - 1;
    while (h >= 0 && d[h] == 0) --h;
    if (h < 0) return 0.0;
    if (h == n_limbs - 1 && d[h] >= digit_base) // beyond 2^1120: far outside the double range
        return negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    const int lead = h * limb_bits + (63 - std::countl_zero(static_cast<std::uint64_t>(d[h])));
    auto bit = [&d](int i) -> std::uint64_t { return (static_cast<std::uint64_t>(d[i >> 5]) >> (i & 31)) & 1U; };
    constexpr int min_ulp_bit = -1074 - bit0_exponent; // bit index of 2^-1074
    const int ulp = std::max(lead - 52, min_ulp_bit);
    std::uint64_t m = 0;
    for (int i = lead; i >= ulp; --i) m = (m << 1) | bit(i);
    bool round_bit = false;
    bool sticky = false;
    if (ulp > 0) {
        round_bit = bit(ulp - 1) != 0;
        const int below = ulp - 1; // bits [0, below) form the sticky part
        const int full = below >> 5;
        for (int k = 0; k < full && !sticky; ++k) sticky = d[k] != 0;
        if (!sticky && (below & 31) != 0)
            sticky = (static_cast<std::uint64_t>(d[full]) & ((std::uint64_t{1} << (below & 31)) - 1)) != 0;
    }
    if (round_bit && (sticky || (m & 1U) != 0)) ++m; // round to nearest, ties to even
    const double r = std::ldexp(static_cast<double>(m), ulp + bit0_exponent);
    return negative ? -r : r;
}

void exact_sum::serialize(std::vector<std::uint64_t>& out) const
{
    const auto d = normalized();
    int first = 0;
    while (first < n_limbs && d[first] == 0) ++first;
    int last = n_limbs - 1;
    while (last >= first && d[last] == 0) --last;
    const int count = first > last ? 0 : last - first + 1;
    out.push_back(special_);
    out.push_back(static_cast<std::uint64_t>(count == 0 ? 0 : first));
    out.push_back(static_cast<std::uint64_t>(count));
    for (int k = 0; k < count; ++k) out.push_back(std::bit_cast<std::uint64_t>(d[first + k]));
}

exact_sum exact_sum::deserialize(std::span<const std::uint64_t>& in)
{
    exact_sum s;
    const auto special = take(in, "exact_sum flags");
    const auto first = take(in, "exact_sum first limb");
    const auto count = take(in, "exact_sum limb count");
    if (special > 7 || first > static_cast<std::uint64_t>(n_limbs) || count > n_limbs - first)
        throw std::invalid_argument("statistics state: malformed exact_sum header");
    s.special_ = static_cast<std::uint8_t>(special);
    for (std::uint64_t k = 0; k < count; ++k) {
        const auto v = std::bit_cast<std::int64_t>(take(in, "exact_sum limb"));
        const bool top = first + k == static_cast<std::uint64_t>(n_limbs - 1);
        if (!top && (v < 0 || v >= digit_base))
            throw std::invalid_argument("statistics state: exact_sum digit out of range");
        if (k == 0) s.cover(static_cast<int>(first), static_cast<int>(first + count - 1));
        s.limb_[k] = v;
    }
    return s;
}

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

// ---------------------------------------------------------------------------------------------------------
// scalar_accumulator

scalar_accumulator::scalar_accumulator(int precision_bits) : sketch_(precision_bits) {}

void scalar_accumulator::add(double x)
{
    if (!std::isfinite(x)) {
        ++nonfinite_;
        return;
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
    sum_.add(x);
    sumsq_.add(x * x);
    sketch_.add(x);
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
            if (!std::isfinite(x)) {
                ++nonfinite_;
                continue;
            }
            if (x == 0.0) x = 0.0; // -0.0 -> +0.0 (add(x))
            if (count_ == 0) {
                min_ = x;
                max_ = x;
            } else {
                min_ = std::min(min_, x);
                max_ = std::max(max_, x);
            }
            ++count_;
            sketch_.add(x);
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
