// Physical constants of the central body and the third body, with the named presets of docs/conventions.md section 4.
//
// All values SI. A study or CLI call picks a preset by name and may override single values.
#pragma once

#include <array>
#include <numbers>
#include <optional>
#include <string_view>

namespace relmc {

inline constexpr double pi = std::numbers::pi;
inline constexpr double two_pi = 2.0 * std::numbers::pi;
inline constexpr double deg = std::numbers::pi / 180.0; //!< [rad] one degree

struct constants {
    double mu = 0.0;  //!< [m^3/s^2] gravitational parameter of the central body
    double r_e = 0.0; //!< [m] equatorial radius of the central body
    double j2 = 0.0;  //!< [-] second zonal harmonic
};

// EGM2008 (Pavlis et al. 2012, NGA tide-free model): GM = 3.986004415e14 m^3/s^2, a = 6378136.3 m,
// J2 = -sqrt(5) * C20 with normalized C20 = -4.84165371736e-4.
inline constexpr constants egm2008{3.986004415e14, 6378136.3, 1.08262668e-3};
// Hou, Zhao & Liu (2012) section 3: J2 = 1.0820e-3, Earth radius as length unit.
inline constexpr constants hou2012{3.986004415e14, 6378136.3, 1.0820e-3};
// Zhang, Xu & Zhang (2002) eq. (1): mu = 3.986e5 km^3/s^2; no J2 value in the paper, EGM2008's is kept.
inline constexpr constants zhang2002{3.986e14, 6378136.3, 1.08262668e-3};

struct named_constants {
    std::string_view name;
    constants value;
};
inline constexpr std::array<named_constants, 3> constant_presets{{
    {"egm2008", egm2008},
    {"hou2012", hou2012},
    {"zhang2002", zhang2002},
}};

// The preset called `name`, or nothing if there is none.
[[nodiscard]] constexpr std::optional<constants> constants_preset(std::string_view name) noexcept
{
    for (const auto& p : constant_presets)
        if (p.name == name) return p.value;
    return std::nullopt;
}

// Third body of Hou section 4: the Moon on a circular orbit about the Earth.
// At t = 0 the Moon is at angle `phase` from the +X axis in its orbital plane, which is the equatorial plane
// turned by `inclination` about +X. Its rate follows Kepler's third law with mu_earth + mu.
struct moon_model {
    double mu = 4.9028e12;  //!< [m^3/s^2] gravitational parameter of the Moon (Hou section 4)
    double radius = 3.84e8; //!< [m] radius of the Moon's circular orbit (Hou section 4)
    double inclination = 0; //!< [rad] inclination of the Moon's orbit to the Earth's equator
    double phase = 0;       //!< [rad] argument of latitude of the Moon at t = 0
};

} // namespace relmc
