// The valid range of one number a user gives relmc, in the unit the user writes it (degrees where the key ends in
// _deg): a physical interval [lo, hi] (open or closed ends; e in [0, 1), i in [0, 180] deg, a > 0) and a magnitude
// limit |v| <= limit that keeps the numbers where the models and the integrator are meaningful and finite (a chief
// beyond 1e9 m is not an Earth orbit; t = 1e300 s overflows every model). NaN and +-inf are never inside; subnormal
// numbers are inside only where zero is (they are then treated as the tiny values they are). The domains themselves
// are declared with what they bound: the sampled parameters' in their catalogue (parameter.hpp), the others in
// domains.hpp and truth_forces.hpp; interval() and reason() are defined in domains.cpp.
#pragma once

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
        // A subnormal stands for the zero it nearly is: inside only where zero is (1e-320 is no gravitational
        // parameter: the chief's period 2 pi sqrt(a^3 / mu) overflows).
        if (std::fpclassify(v) == FP_SUBNORMAL) return contains(0.0);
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

} // namespace relmc
