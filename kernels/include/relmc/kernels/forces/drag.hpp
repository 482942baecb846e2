// Atmospheric drag of the truth: the chief's acceleration and the deputy-minus-chief difference without
// cancellation (lane formulas in kernels/src/forces/force_drag.hpp, which forces.cpp includes; these are the scalar
// entry points, through the same template with T = double).
//
//     a = -1/2 B rho(r) |w| w,   w = v - omega_E x r,   B = C_D A / m   (Montenbruck & Gill 2000 eq. 3.97, 3.98)
//
// with rho from atmosphere.hpp and omega_E = earth_rotation_rate (epoch.hpp) about N's Z (the atmosphere
// co-rotates with the Earth; winds neglected). Frame N (epoch.hpp); positions [m], velocities [m/s] (inertial, the
// d/dt of N coordinates), B [m^2/kg], accelerations [m/s^2]. Drag depends on velocity, unlike the other truth forces:
// the caller passes the chief's velocity and the relative velocity v_D - v_C. The Sun's unit vector enters only
// Harris-Priester's bulge. Differential precision (tests/kernels/forces/test_drag_srp.cpp, against a quad-precision
// direct difference, 1 m .. 10 km, Harris-Priester n = 2, 3, 6 and exponential, 255 .. 705 km, equal and different B):
// worst 1.5e-14 relative; 3.7e-12 for a 1 m pair straddling a table node (the documented direct difference,
// atmosphere_lanes.hpp). The naive double difference is off by 1.4e-8 at 1 m along-track. Cost of the 16-lane path
// (2 loaded cores): ~7 ns a lane exponential, ~36-44 ns Harris-Priester.
#pragma once

#include "relmc/kernels/core/types.hpp"
#include "relmc/kernels/forces/atmosphere.hpp"

namespace relmc {

// Drag acceleration of a body at r_N with velocity v_N and ballistic coefficient b = C_D A / m [m/s^2].
[[nodiscard]] vec3 accel_drag(const atmosphere_model& m, const vec3& r_N, const vec3& v_N, const vec3& e_sun_N,
                              double b) noexcept;

// a_D - a_C for the deputy at r_C + rho, v_C + dv with b_D, the chief at r_C, v_C with b_C [m/s^2].
[[nodiscard]] vec3 daccel_drag(const atmosphere_model& m, const vec3& r_C_N, const vec3& rho_N, const vec3& v_C_N,
                               const vec3& dv_N, const vec3& e_sun_N, double b_C, double b_D) noexcept;

// The 16-lane simd::vd path (what the truth's block calls), for tests: inputs x[j][l] component j of lane l,
// outputs the chief's drag acceleration a_C and the difference da.
struct drag_lane_inputs {
    double r_C[3][16], rho[3][16], v_C[3][16], dv[3][16], e_sun[3][16], b_C[16], b_D[16];
};
void drag_lanes(const atmosphere_model& m, const drag_lane_inputs& in, double (&a_C)[3][16],
                double (&da)[3][16]) noexcept;

} // namespace relmc
