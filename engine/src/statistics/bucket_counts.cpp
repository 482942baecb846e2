#include "relmc/engine/statistics/bucket_counts.hpp"

#include <algorithm>
#include <cstring>

namespace relmc {

std::uint64_t bucket_counts::operator[](std::size_t i) const noexcept
{
    const std::uint8_t* p = bytes_.data() + (i << shift_);
    switch (shift_) {
    case 0:
        return *p;
    case 1: {
        std::uint16_t v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }
    case 2: {
        std::uint32_t v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }
    default: {
        std::uint64_t v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }
    }
}

std::size_t bucket_counts::first_nonzero() const noexcept
{
    for (std::size_t b = 0; b < bytes_.size(); ++b)
        if (bytes_[b] != 0) return b >> shift_;
    return size();
}

std::size_t bucket_counts::last_nonzero() const noexcept
{
    for (std::size_t b = bytes_.size(); b-- > 0;)
        if (bytes_[b] != 0) return b >> shift_;
    return size();
}

void bucket_counts::set(std::size_t i, std::uint64_t v) noexcept
{
    std::uint8_t* p = bytes_.data() + (i << shift_);
    switch (shift_) {
    case 0:
        *p = static_cast<std::uint8_t>(v);
        break;
    case 1: {
        const auto w = static_cast<std::uint16_t>(v);
        std::memcpy(p, &w, sizeof w);
        break;
    }
    case 2: {
        const auto w = static_cast<std::uint32_t>(v);
        std::memcpy(p, &w, sizeof w);
        break;
    }
    default:
        std::memcpy(p, &v, sizeof v);
        break;
    }
}

void bucket_counts::add_widening(std::size_t i, std::uint64_t n)
{
    const std::uint64_t v = (*this)[i] + n;
    unsigned need = shift_;
    while (need < 3 && (v >> (8U << need)) != 0) ++need;
    if (need != shift_) widen_to(need);
    set(i, v);
}

void bucket_counts::assign_zeros(std::size_t n)
{
    bytes_.assign(n, 0);
    bytes_.shrink_to_fit();
    shift_ = 0;
}

void bucket_counts::assign(std::span<const std::uint64_t> values)
{
    assign_zeros(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) add(i, values[i]);
}

bucket_counts bucket_counts::window(std::ptrdiff_t first, std::size_t n) const
{
    bucket_counts w;
    w.shift_ = shift_;
    w.bytes_.assign(n << shift_, 0);
    const auto old = static_cast<std::ptrdiff_t>(size());
    const std::ptrdiff_t j0 = std::max<std::ptrdiff_t>(0, -first);
    const std::ptrdiff_t j1 = std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(n), old - first);
    if (j1 > j0)
        std::memcpy(w.bytes_.data() + (static_cast<std::size_t>(j0) << shift_),
                    bytes_.data() + (static_cast<std::size_t>(j0 + first) << shift_),
                    static_cast<std::size_t>(j1 - j0) << shift_);
    return w;
}

void bucket_counts::widen_to(unsigned shift)
{
    bucket_counts w;
    w.shift_ = shift;
    w.bytes_.assign(size() << shift, 0);
    for (std::size_t i = 0; i < size(); ++i) w.set(i, (*this)[i]);
    *this = std::move(w);
}

} // namespace relmc
