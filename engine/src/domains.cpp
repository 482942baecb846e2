// Valid ranges of user-given numbers; see domains.hpp.
#include "relmc/engine/domains.hpp"

#include <fmt/format.h>

#include <array>

namespace relmc {

std::string value_domain::interval() const
{
    std::string u;
    if (!unit.empty()) u.append(1, ' ').append(unit);
    const double l = bounded_below() ? lo : -limit;
    const double h = bounded_above() ? hi : limit;
    const bool lo_o = bounded_below() ? lo_open : false;
    const bool hi_o = bounded_above() ? hi_open : false;
    return fmt::format("{}{:g}, {:g}{}{}", lo_o ? "(" : "[", std::max(l, -limit), std::min(h, limit), hi_o ? ")" : "]",
                       u);
}

std::string value_domain::reason() const
{
    return fmt::format("{} must be in {}", what, interval());
}

const value_domain& param_domain(param_id id) noexcept
{
    constexpr double inf = domains::inf;
    // Order of param_id.
    static constexpr std::array<value_domain, n_params> table{{
        {"semi-major axis", "m", 0.0, inf, true, false, 1e9},
        {"perigee altitude", "m", 0.0, inf, true, false, 1e9},
        {"eccentricity", "", 0.0, 1.0, false, true, inf},
        {"inclination", "deg", 0.0, 180.0, false, false, inf},
        {"right ascension of the node", "deg", -inf, inf, false, false, 1e6},
        {"argument of perigee", "deg", -inf, inf, false, false, 1e6},
        {"true anomaly", "deg", -inf, inf, false, false, 1e6},
        {"radial offset", "m", -inf, inf, false, false, 1e8},
        {"along-track offset", "m", -inf, inf, false, false, 1e8},
        {"cross-track offset", "m", -inf, inf, false, false, 1e8},
        {"radial velocity", "m/s", -inf, inf, false, false, 1e4},
        {"along-track velocity", "m/s", -inf, inf, false, false, 1e4},
        {"cross-track velocity", "m/s", -inf, inf, false, false, 1e4},
        {"track radius", "m", 0.0, inf, true, false, 1e8},
        {"chief C_D A / m", "m^2/kg", 0.0, inf, false, false, 100.0},
        {"deputy C_D A / m", "m^2/kg", 0.0, inf, false, false, 100.0},
        {"chief C_R A / m", "m^2/kg", 0.0, inf, false, false, 100.0},
        {"deputy C_R A / m", "m^2/kg", 0.0, inf, false, false, 100.0},
    }};
    return table[index(id)];
}

} // namespace relmc
