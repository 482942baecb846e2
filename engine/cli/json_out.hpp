// Minimal JSON writing for the command line: numbers in their shortest round-trip form, always with a decimal
// point or exponent so that every reader sees a floating-point value.
#pragma once

#include "relmc/kernels/core/types.hpp"

#include <fmt/core.h>

#include <string>
#include <string_view>

namespace relmc::cli {

[[nodiscard]] inline std::string json_number(double v)
{
    if (!std::isfinite(v)) return "null";
    std::string s = fmt::format("{}", v);
    if (s.find_first_of(".eE") == std::string::npos) s += ".0";
    return s;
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
