// Minimal JSON writing for the command line: numbers with 17 significant digits (round-trip exact).
#pragma once

#include "relmc/kernels/types.hpp"

#include <fmt/core.h>

#include <string>
#include <string_view>

namespace relmc::cli {

[[nodiscard]] inline std::string json_number(double v)
{
    if (!std::isfinite(v)) return "null";
    return fmt::format("{:.17g}", v);
}

[[nodiscard]] inline std::string json_vec3(const vec3& v)
{
    return fmt::format("[{}, {}, {}]", json_number(v.x()), json_number(v.y()), json_number(v.z()));
}

[[nodiscard]] inline std::string json_string(std::string_view s)
{
    std::string out = "\"";
    for (char ch : s) {
        if (ch == '"' || ch == '\\') out += '\\';
        out += ch;
    }
    return out + "\"";
}

} // namespace relmc::cli
