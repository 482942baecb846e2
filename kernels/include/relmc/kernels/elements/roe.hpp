// Quasi-nonsingular relative orbital elements (ROE) and their maps to and from LVLH relative states.
//
// Definition (D'Amico 2010, PhD thesis TU Delft; Koenig, Guffanti & D'Amico, JGCD 40(7) 2017),
// chief c, deputy d, u = M + omega the mean argument of latitude:
//   roe = [da, dlambda, dex, dey, dix, diy]
//       = [(a_d - a_c) / a_c, (u_d - u_c) + (Omega_d - Omega_c) cos i_c, e_d cos w_d - e_c cos w_c,
//          e_d sin w_d - e_c sin w_c, i_d - i_c, (Omega_d - Omega_c) sin i_c]
// (dimensionless; angles in rad, dlambda wrapped to (-pi, pi]). Nonsingular at e = 0, singular at i_c = 0 (the node).
//
// LVLH states are [x, y, z, vx, vy, vz] in the chief's H frame (lvlh.hpp), m and m/s, velocity the osculating
// convention (rotating-frame rate of the chief's two-body orbit, models.hpp). Both element sets are osculating
// two-body elements of the states they describe (or both mean elements, when the caller feeds mean elements: the
// maps are pure geometry).
//
// Two forms:
//  - exact (nonlinear): through the deputy's inertial state and its elements;
//  - linearized: rel_H = T roe + O(|roe|^2), T = d rel_H / d roe at roe = 0 (lvlh_from_roe_matrix), from the analytic
//    partials of the Cartesian state with respect to the classical elements (derived here:
//    dr/dM = v / n, dv/dM = -mu r / (n r^3), d/domega = h_hat x, d/dOmega = Z x, d/di = node_hat x, and the
//    eccentricity partials through dE/de = sin E / (1 - e cos E)) and d(classical) / d(roe). The classical partials
//    pass through 1 / e: T needs e > 0 (it is accurate to ~1e-16 / e relative; at e = 0 it is NaN). Its inverse is
//    roe_from_lvlh_matrix. For a circular chief T tends to D'Amico's closed form (tests/kernels/elements/test_roe.cpp).
#pragma once

#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/types.hpp"

namespace relmc {

// [da, dlambda, dex, dey, dix, diy] of deputy relative to chief.
[[nodiscard]] state6 roe_from_elements(const elements& chief, const elements& deputy) noexcept;
// The deputy's elements from the chief's and the ROE (inverse of roe_from_elements; argp and f continuous with the
// chief's revolution).
[[nodiscard]] elements elements_from_roe(const elements& chief, const state6& roe) noexcept;

// Exact maps, mu [m^3/s^2].
[[nodiscard]] state6 roe_from_lvlh(double mu, const elements& chief, const state6& rel_H) noexcept;
[[nodiscard]] state6 lvlh_from_roe(double mu, const elements& chief, const state6& roe) noexcept;

// Linearized maps at the chief (e > 0): rel_H ~ lvlh_from_roe_matrix * roe, roe ~ roe_from_lvlh_matrix * rel_H.
[[nodiscard]] mat6 lvlh_from_roe_matrix(double mu, const elements& chief) noexcept;
[[nodiscard]] mat6 roe_from_lvlh_matrix(double mu, const elements& chief) noexcept;

} // namespace relmc
