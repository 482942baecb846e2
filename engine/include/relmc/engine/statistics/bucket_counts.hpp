// The counts of a quantile sketch's window of histogram buckets, in words of 1, 2, 4 or 8 bytes: a count is at most
// the number of values added (a chunk's samples, or a run's), so most counts fit in a byte or two. The window starts
// with 1-byte words and every word of it widens to the next size once some count needs it. The per-time sketches
// are most of a run's memory (statistics.hpp); this keeps their buckets at 1-2 bytes without bounding any count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

namespace relmc {

class bucket_counts {
  public:
    [[nodiscard]] std::size_t size() const noexcept { return bytes_.size() >> shift_; }
    [[nodiscard]] bool empty() const noexcept { return bytes_.empty(); }
    [[nodiscard]] std::uint64_t operator[](std::size_t i) const noexcept;
    // Add n to count i (i < size()); may widen the storage (std::bad_alloc). Inline for the common case, a sum that
    // still fits the current width: one add per value of every per-time sketch.
    void add(std::size_t i, std::uint64_t n)
    {
        switch (shift_) {
        case 0:
            if (add_in_place<std::uint8_t>(i, n)) return;
            break;
        case 1:
            if (add_in_place<std::uint16_t>(i, n)) return;
            break;
        case 2:
            if (add_in_place<std::uint32_t>(i, n)) return;
            break;
        default:
            break;
        }
        add_widening(i, n);
    }
    // n zero counts.
    void assign_zeros(std::size_t n);
    // The counts, from 64-bit values (deserialization).
    void assign(std::span<const std::uint64_t> values);
    // A new window of exactly n counts (allocated to size: std::vector's doubling would waste the memory this class
    // saves) whose count j is this window's count j + first, zero outside this window.
    [[nodiscard]] bucket_counts window(std::ptrdiff_t first, std::size_t n) const;
    // f(i, count) for i = lo .. hi - 1 in order, until f returns true (stop). The word width is switched on once a
    // scan, not once a count: these scans (quantiles, merges, serialization) are most of a run's statistics time.
    template <class F> void scan(std::size_t lo, std::size_t hi, F&& f) const;
    // Index of the first / last nonzero count (a count is zero iff all its bytes are); size() when all are zero.
    [[nodiscard]] std::size_t first_nonzero() const noexcept;
    [[nodiscard]] std::size_t last_nonzero() const noexcept;
    // Bytes a count takes now: 1, 2, 4 or 8 (memory diagnostics).
    [[nodiscard]] std::size_t word_bytes() const noexcept { return std::size_t{1} << shift_; }

  private:
    template <class Word> bool add_in_place(std::size_t i, std::uint64_t n) noexcept
    {
        Word v;
        std::uint8_t* p = bytes_.data() + i * sizeof(Word);
        std::memcpy(&v, p, sizeof v);
        constexpr std::uint64_t top = static_cast<Word>(~Word{0});
        if (n > top - v) return false;
        v = static_cast<Word>(v + n);
        std::memcpy(p, &v, sizeof v);
        return true;
    }
    void add_widening(std::size_t i, std::uint64_t n);
    template <class Word, class F> void scan_words(std::size_t lo, std::size_t hi, F& f) const
    {
        const std::uint8_t* p = bytes_.data();
        for (std::size_t i = lo; i < hi; ++i) {
            Word v;
            std::memcpy(&v, p + i * sizeof(Word), sizeof v);
            if (f(i, std::uint64_t{v})) return;
        }
    }
    void set(std::size_t i, std::uint64_t v) noexcept;
    void widen_to(unsigned shift);
    std::vector<std::uint8_t> bytes_;
    unsigned shift_ = 0; //!< [-] log2 of the bytes of a count
};

template <class F> void bucket_counts::scan(std::size_t lo, std::size_t hi, F&& f) const
{
    switch (shift_) {
    case 0:
        scan_words<std::uint8_t>(lo, hi, f);
        break;
    case 1:
        scan_words<std::uint16_t>(lo, hi, f);
        break;
    case 2:
        scan_words<std::uint32_t>(lo, hi, f);
        break;
    default:
        scan_words<std::uint64_t>(lo, hi, f);
        break;
    }
}

} // namespace relmc
