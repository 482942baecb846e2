#include "relmc/engine/bucket_counts.hpp"

namespace relmc {

void bucket_counts::add(std::size_t i, std::uint64_t n)
{
    const std::uint64_t v = (*this)[i] + n;
    if (!wide_ && (v >> 32) != 0) widen();
    words_[i] = static_cast<std::uint32_t>(v);
    if (wide_) words_[size() + i] = static_cast<std::uint32_t>(v >> 32);
}

void bucket_counts::assign_zeros(std::size_t n)
{
    words_.assign(n, 0);
    words_.shrink_to_fit();
    wide_ = false;
}

void bucket_counts::assign(std::span<const std::uint64_t> values)
{
    assign_zeros(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) add(i, values[i]);
}

bucket_counts bucket_counts::window(std::ptrdiff_t first, std::size_t n) const
{
    bucket_counts w;
    w.wide_ = wide_;
    w.words_.assign(wide_ ? 2 * n : n, 0);
    const auto old = static_cast<std::ptrdiff_t>(size());
    for (std::ptrdiff_t j = 0; j < static_cast<std::ptrdiff_t>(n); ++j) {
        const std::ptrdiff_t i = j + first;
        if (i < 0 || i >= old) continue;
        const auto ju = static_cast<std::size_t>(j);
        const auto iu = static_cast<std::size_t>(i);
        w.words_[ju] = words_[iu];
        if (wide_) w.words_[n + ju] = words_[static_cast<std::size_t>(old) + iu];
    }
    return w;
}

void bucket_counts::widen()
{
    const std::size_t n = words_.size();
    std::vector<std::uint32_t> w(2 * n, 0);
    std::copy(words_.begin(), words_.end(), w.begin());
    words_ = std::move(w);
    wide_ = true;
}

} // namespace relmc
