// The counts of a quantile sketch's window of histogram buckets, in 32-bit words: a count is at most the number of
// values added (a chunk's samples, or a run's), so the high 32 bits are almost always zero. They are stored only
// once some count needs them (then the window holds n low words followed by n high words). The per-time sketches
// are most of a run's memory (statistics.hpp); this halves their buckets without bounding any count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace relmc {

class bucket_counts {
  public:
    [[nodiscard]] std::size_t size() const noexcept { return wide_ ? words_.size() / 2 : words_.size(); }
    [[nodiscard]] bool empty() const noexcept { return words_.empty(); }
    [[nodiscard]] std::uint64_t operator[](std::size_t i) const noexcept
    {
        return wide_ ? (std::uint64_t{words_[size() + i]} << 32) | words_[i] : words_[i];
    }
    // Add n to count i (i < size()); may widen the storage (std::bad_alloc).
    void add(std::size_t i, std::uint64_t n);
    // n zero counts.
    void assign_zeros(std::size_t n);
    // The counts, from 64-bit values (deserialization).
    void assign(std::span<const std::uint64_t> values);
    // A new window of exactly n counts (allocated to size: std::vector's doubling would waste the memory this class
    // saves) whose count j is this window's count j + first, zero outside this window.
    [[nodiscard]] bucket_counts window(std::ptrdiff_t first, std::size_t n) const;

  private:
    void widen();
    std::vector<std::uint32_t> words_;
    bool wide_ = false;
};

} // namespace relmc
