// Atmospheric drag on the chief and the deputy-minus-chief difference, formed from O(rho) terms only, for
// forces.cpp's all_forces (drag.hpp states the model, the inputs and their frames).
//
// a = -1/2 B rho(r) |w| w, w = v - omega_E x r (the atmosphere co-rotates with the Earth about N's Z), B = C_D A / m.
// Differential, r_D = r_C + rho, v_D = v_C + Delta v, w_D = w_C + Delta w with Delta w = Delta v - omega_E x rho:
//     B_D rho_D |w_D| w_D - B_C rho_C |w_C| w_C
//         = (B_D - B_C) rho_D |w_D| w_D + B_C (Delta rho |w_D| w_D + rho_C (|w_D| Delta w + Delta|w| w_C)),
//     Delta|w| = Delta w . (2 w_C + Delta w) / (|w_C| + |w_D|),
// Delta rho from atmosphere_lanes.hpp. Drag depends on the velocities: the caller passes them (the chief's absolute
// and the relative one, N axes, inertial d/dt of the N coordinates).
#pragma once

#include "core/lane_ops.hpp"
#include "forces/atmosphere_lanes.hpp"

namespace relmc {
namespace {

// B_C, B_D [m^2/kg] the ballistic coefficients C_D A / m of chief and deputy; e_sun [-] the Sun's unit vector on N
// (Harris-Priester's bulge; unused by the exponential model); omega [rad/s] the atmosphere's rotation rate about Z.
template <class T>
inline void add_drag(const atmosphere_model& m, double omega, const T rc[3], const T rh[3], const T vc[3],
                     const T vh[3], const T& B_C, const T& B_D, const T e_sun[3], T ac[3], T da[3]) noexcept
{
    const density_pair<T> dp = density_lanes<T>(m, rc, rh, e_sun);
    const T rho_C = dp.rho_C, d_rho = dp.d_rho;
    const T rho_D = rho_C + d_rho;
    // w = v - omega z x r = (vx + omega y, vy - omega x, vz).
    const T wc[3] = {vc[0] + omega * rc[1], vc[1] - omega * rc[0], vc[2]};
    const T dw[3] = {vh[0] + omega * rh[1], vh[1] - omega * rh[0], vh[2]};
    const T wd[3] = {wc[0] + dw[0], wc[1] + dw[1], wc[2] + dw[2]};
    const T wcn = vsqrt(wc[0] * wc[0] + wc[1] * wc[1] + wc[2] * wc[2]);
    const T wdn = vsqrt(wd[0] * wd[0] + wd[1] * wd[1] + wd[2] * wd[2]);
    const T dwn =
        (dw[0] * (2.0 * wc[0] + dw[0]) + dw[1] * (2.0 * wc[1] + dw[1]) + dw[2] * (2.0 * wc[2] + dw[2])) / (wcn + wdn);
    const T kC = -0.5 * B_C * rho_C * wcn;
    const T dB = B_D - B_C;
    const T kB = -0.5 * dB * rho_D * wdn;  // (B_D - B_C) term, times w_D
    const T kR = -0.5 * B_C * d_rho * wdn; // Delta rho term, times w_D
    const T kW = -0.5 * B_C * rho_C * wdn; // times Delta w
    const T kN = -0.5 * B_C * rho_C * dwn; // Delta|w| term, times w_C
    for (int j = 0; j < 3; ++j) {
        ac[j] += kC * wc[j];
        da[j] += (kB + kR) * wd[j] + (kW * dw[j] + kN * wc[j]);
    }
}

} // namespace
} // namespace relmc
