// Solar radiation pressure of the truth (cannonball model) with the Earth's shadow: the chief's acceleration and the
// deputy-minus-chief difference without cancellation (lane formulas in kernels/src/forces/force_srp.hpp, which
// forces.cpp includes; these scalar entry points go through the same template with T = double).
//
//     a = nu P_sun (AU / |r - r_sun|)^2 (C_R A / m) (r - r_sun) / |r - r_sun|      (Montenbruck & Gill 2000 eq. 3.75)
//
// P_sun = 4.56e-6 N/m^2 at 1 AU (M&G sec. 3.4.1: the solar flux 1367 W/m^2 over c), nu the shadow function:
//  - conical (default; M&G sec. 3.4.2, eqs. 3.80-3.85): the Sun's and the Earth's apparent radii a = asin(R_sun /
//    |r_sun - r|), b = asin(R_E / |r|) and their separation c; nu = 1 for c >= a + b, 0 for c < b - a (umbra),
//    1 - b^2 / a^2 for c < a - b (annular, never in Earth orbit), else 1 - A / (pi a^2) with the occulted area
//    A = a^2 acos(x / a) + b^2 acos((c - x) / b) - c y, x = (c^2 + a^2 - b^2) / (2 c), y = sqrt(a^2 - x^2);
//  - cylindrical (M&G eq. 3.79): nu = 0 behind the Earth (r . e_sun < 0) inside the cylinder of radius R_E along the
//    Sun line, else 1 (no penumbra);
//  - none: nu = 1.
// Spherical Earth of radius R_E; its atmosphere's refraction and the flattening neglected (the shadow's edge is
// uncertain by ~20 km, a few seconds of the umbra entry time, either way).
// Frame N (epoch.hpp); r_sun the geocentric Sun on N (ephemerides.hpp) [m]; cr_am = C_R A / m [m^2/kg].
//
// Differential, r_D = r_C + rho, s = r_sun - r (so a = -K nu cr s / |s|^3, K = P_sun AU^2): s_D = s_C - rho, the
// Encke form of forces.hpp's Moon term gives Delta(s / |s|^3) = -(rho + F(q) s_C) / |s_D|^3, q = rho . (rho -
// 2 s_C) / |s_C|^2, and
//     Delta a = -K [((cr_D - cr_C) nu_D + cr_C (nu_D - nu_C)) s_D / |s_D|^3 + nu_C cr_C Delta(s / |s|^3)].
// nu_D - nu_C is a direct difference (exactly 0 in full sun and in the umbra; in the penumbra nu changes by 1 over
// ~20 km of flight in LEO, so a 1 m separation gives ~5e-5 and a relative error ~2e-12 of that term). Measured in full
// sun, 1 m .. 10 km, equal and different C_R A / m: worst 9.1e-16 relative against quad
// (tests/kernels/forces/test_drag_srp.cpp). Cost (16-lane path, tests/kernels/forces/test_drag_srp.cpp, 2 loaded
// cores): ~57-70 ns a lane with lanes on both sides of the Earth, 4-17 ns when every lane is on the sunward side (an
// exact fast path: nu = 1 there without the cone geometry).
#pragma once

#include "relmc/kernels/core/types.hpp"
#include "relmc/kernels/forces/ephemerides.hpp"

namespace relmc {

enum class shadow_model {
    none,        //!< always lit
    cylindrical, //!< umbra only, cylinder of radius R_E
    conical,     //!< umbra and penumbra (M&G sec. 3.4.2)
};

struct srp_model {
    double p_sun = 4.56e-6;        //!< [N/m^2] radiation pressure at 1 AU (M&G 2000 sec. 3.4.1)
    double au = astronomical_unit; //!< [m] 1 AU
    double r_sun = 6.957e8;        //!< [m] solar radius (IAU 2015 Resolution B3 nominal value)
    double r_earth = 6378137.0;    //!< [m] radius of the shadowing Earth (WGS-84 equatorial)
    shadow_model shadow = shadow_model::conical;
};

// Fraction of the solar disk seen from r_N, 0 (umbra) .. 1 (full sun) [-].
[[nodiscard]] double shadow_function(const srp_model& m, const vec3& r_N, const vec3& r_sun_N) noexcept;

// Radiation-pressure acceleration of a body at r_N with C_R A / m = cr_am [m/s^2].
[[nodiscard]] vec3 accel_srp(const srp_model& m, const vec3& r_N, const vec3& r_sun_N, double cr_am) noexcept;

// a_D - a_C for the deputy at r_C + rho with cr_am_D, the chief at r_C with cr_am_C [m/s^2].
[[nodiscard]] vec3 daccel_srp(const srp_model& m, const vec3& r_C_N, const vec3& rho_N, const vec3& r_sun_N,
                              double cr_am_C, double cr_am_D) noexcept;

// The 16-lane simd::vd path, for tests: x[j][l] component j of lane l.
struct srp_lane_inputs {
    double r_C[3][16], rho[3][16], r_sun[3][16], cr_C[16], cr_D[16];
};
void srp_lanes(const srp_model& m, const srp_lane_inputs& in, double (&a_C)[3][16], double (&da)[3][16]) noexcept;

} // namespace relmc
