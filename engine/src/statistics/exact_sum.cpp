// The exact, mergeable sum of doubles (statistics.hpp exact_sum): a fixed-point superaccumulator of 32-bit digits
// in 64-bit limbs, its carries, its correctly rounded value and its serialized state.
#include "relmc/engine/statistics/statistics.hpp"

#include "statistics/statistics_shared.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

namespace relmc {

namespace {

constexpr std::uint64_t mantissa_mask = (std::uint64_t{1} << 52) - 1;
constexpr std::uint64_t digit_mask = 0xffffffffULL;
constexpr std::int64_t digit_base = std::int64_t{1} << 32;
// Carries are propagated every 2^20 adds: after normalization every digit is in [0, 2^32) and each add contributes
// less than 2^32 to a limb, so no limb exceeds 2^53 in magnitude (2^63 would be the limit); the 70-limb pass costs
// well under 1e-4 of the adds it follows.
constexpr std::uint32_t pending_limit = std::uint32_t{1} << 20;

// A double as the accumulator adds it: for a finite nonzero x, the limb index of its lowest digit and its three
// 32-bit digits, negated when x is (adding -d is subtracting d: the same limb integers); for a NaN or an infinity,
// its special_ bit (4 NaN, 1 +inf, 2 -inf); for +-0, nothing.
struct split_double {
    enum { zero, finite, special } kind;
    int limb;
    std::int64_t d0, d1, d2;
    std::uint8_t special_bit;
};

[[gnu::always_inline]] inline split_double split(double x, int bit0_exponent) noexcept
{
    const auto bits = std::bit_cast<std::uint64_t>(x);
    const auto biased = static_cast<int>((bits >> 52) & 0x7ff);
    std::uint64_t mant = bits & mantissa_mask;
    const bool negative = (bits >> 63) != 0;
    if (biased == 0x7ff)
        return {split_double::special, 0, 0, 0, 0, static_cast<std::uint8_t>(mant != 0 ? 4 : negative ? 2 : 1)};
    int e = -1074; // exponent of the mantissa's unit bit
    if (biased != 0) {
        mant |= std::uint64_t{1} << 52;
        e = biased - 1075;
    }
    if (mant == 0) return {split_double::zero, 0, 0, 0, 0, 0};
    const int pos = e - bit0_exponent;                    // >= 14
    const u128 v = static_cast<u128>(mant) << (pos & 31); // < 2^85
    const auto d0 = static_cast<std::int64_t>(static_cast<std::uint64_t>(v) & digit_mask);
    const auto d1 = static_cast<std::int64_t>(static_cast<std::uint64_t>(v >> 32) & digit_mask);
    const auto d2 = static_cast<std::int64_t>(static_cast<std::uint64_t>(v >> 64));
    return negative ? split_double{split_double::finite, pos >> 5, -d0, -d1, -d2, 0}
                    : split_double{split_double::finite, pos >> 5, d0, d1, d2, 0};
}

} // namespace

// ---------------------------------------------------------------------------------------------------------
// exact_sum

void exact_sum::add(double x)
{
    const split_double d = split(x, bit0_exponent);
    if (d.kind == split_double::special) special_ |= d.special_bit;
    if (d.kind != split_double::finite) return;
    const int k = d.limb;
    // One limb above the three touched ones takes the carries of the next normalization. The window usually holds
    // them already (values of one metric span few binades): cover() only when it does not.
    if (k < first_ || k + 3 >= first_ + static_cast<int>(limb_.size())) cover(k, k + 3);
    std::int64_t* l = limb_.data() + (k - first_);
    l[0] += d.d0;
    l[1] += d.d1;
    l[2] += d.d2;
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
        const split_double d = split(x, bit0_exponent);
        if (d.kind == split_double::special) special_ |= d.special_bit;
        if (d.kind != split_double::finite) continue;
        if (d.limb != run) {
            flush();
            run = d.limb;
        }
        a0 += d.d0;
        a1 += d.d1;
        a2 += d.d2;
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

} // namespace relmc
