// The counts of a quantile sketch's window of histogram buckets, in words of 1, 2, 4 or 8 bytes: a count is at most
// the number of values added (a chunk's samples, or a run's), so most counts fit in a byte or two. The window starts
// with 1-byte words and every word of it widens to the next size once some count needs it. The per-time sketches
// are most of a run's memory (statistics.hpp); this keeps their buckets at 1-2 bytes without bounding any count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace relmc {

class bucket_counts {
  public:
    [[nodiscard]] std::size_t size() const noexcept { return bytes_.size() >> shift_; }
    [[nodiscard]] bool empty() const noexcept { return bytes_.empty(); }
    [[nodiscard]] std::uint64_t operator[](std::size_t i) const noexcept;
    // Add n to count i (i < size()); may widen the storage (std::bad_alloc).
    void add(std::size_t i, std::uint64_t n);
    // n zero counts.
    void assign_zeros(std::size_t n);
    // The counts, from 64-bit values (deserialization).
    void assign(std::span<const std::uint64_t> values);
    // A new window of exactly n counts (allocated to size: std::vector's doubling would waste the memory this class
    // saves) whose count j is this window's count j + first, zero outside this window.
    [[nodiscard]] bucket_counts window(std::ptrdiff_t first, std::size_t n) const;
    // Bytes a count takes now: 1, 2, 4 or 8 (memory diagnostics).
    [[nodiscard]] std::size_t word_bytes() const noexcept { return std::size_t{1} << shift_; }

  private:
    void set(std::size_t i, std::uint64_t v) noexcept;
    void widen_to(unsigned shift);
    std::vector<std::uint8_t> bytes_;
    unsigned shift_ = 0; //!< [-] log2 of the bytes of a count
};

} // namespace relmc
