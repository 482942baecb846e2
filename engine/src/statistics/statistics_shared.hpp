// What the sources of the cross-sample statistics share (statistics.hpp): the 128-bit integer of their exact
// products, the NaN of an empty statistic, and the reader of a serialized state (serialize / deserialize).
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>

namespace relmc {

__extension__ typedef unsigned __int128 u128; // NOLINT(modernize-use-using): __extension__ silences -Wpedantic

// The next word of a serialized state; throws if there is none (what: the field being read).
inline std::uint64_t take(std::span<const std::uint64_t>& in, const char* what)
{
    if (in.empty()) throw std::invalid_argument(std::string("statistics state truncated while reading ") + what);
    const std::uint64_t v = in.front();
    in = in.subspan(1);
    return v;
}

inline double nan_value() noexcept
{
    return std::numeric_limits<double>::quiet_NaN();
}

} // namespace relmc
