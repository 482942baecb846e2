// The valid range of every number a user gives relmc, in the units the user writes it (degrees where the key
// ends in _deg), shared by the study parser (study.cpp) and the command line (engine/cli/case_input.cpp), so
// that a value refused in one is refused in the other with the same reason.
//
// A domain has a physical interval [lo, hi] (open or closed ends; e in [0, 1), i in [0, 180] deg, a > 0) and a
// magnitude limit |v| <= limit that keeps the numbers where the models and the integrator are meaningful and
// finite (a chief beyond 1e9 m is not an Earth orbit; t = 1e300 s overflows every model). NaN and +-inf are never
// inside; subnormal numbers are inside only where zero is (they are then treated as the tiny values they are).
// A normal distribution must be truncated (min/max) at a finite physical end, and its mean +- 9 sd (beyond what
// the inverse-CDF sampling of a 53-bit uniform reaches, |z| < 8.3) must lie within the limit.
#pragma once

#include "relmc/engine/parameter.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

namespace relmc {

struct value_domain {
    std::string_view what; //!< "semi-major axis", for messages
    std::string_view unit; //!< "m", "deg", "" for dimensionless
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false;
    bool hi_open = false;
    double limit = std::numeric_limits<double>::infinity(); //!< |v| <= limit

    [[nodiscard]] bool contains(double v) const noexcept
    {
        return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi) &&
               std::fabs(v) <= limit;
    }
    [[nodiscard]] bool bounded_below() const noexcept { return std::isfinite(lo); }
    [[nodiscard]] bool bounded_above() const noexcept { return std::isfinite(hi); }
    // "[0, 1)", "(0, 1e+09] m", "[-1e+08, 1e+08] m": the interval the value must lie in.
    [[nodiscard]] std::string interval() const;
    // "semi-major axis must be in (0, 1e+09] m".
    [[nodiscard]] std::string reason() const;
};

// The domain of a sampleable study parameter ([chief] / [deputy] keys), in the file's units.
[[nodiscard]] const value_domain& param_domain(param_id id) noexcept;

namespace domains {
inline constexpr double inf = std::numeric_limits<double>::infinity();
inline constexpr value_domain mu{"gravitational parameter", "m^3/s^2", 0.0, inf, true, false, 1e18};
inline constexpr value_domain r_e{"Earth radius", "m", 0.0, inf, true, false, 1e8};
inline constexpr value_domain j2{"J2", "", 0.0, 0.1, false, false, inf};
inline constexpr value_domain rtol{"relative tolerance", "", 1e-15, 1e-3, false, false, inf};
inline constexpr value_domain atol_m{"absolute tolerance", "m", 1e-15, 1e3, false, false, inf};
inline constexpr value_domain moon_inclination_deg{"Moon inclination", "deg", 0.0, 180.0, false, false, inf};
inline constexpr value_domain moon_phase_deg{"Moon phase", "deg", -inf, inf, false, false, 1e6};
inline constexpr value_domain time_s{"output time", "s", 0.0, inf, false, false, 1e10};
} // namespace domains

// Largest number of chief orbits of a [time] grid.
inline constexpr std::uint64_t max_orbits = 1'000'000;

} // namespace relmc
