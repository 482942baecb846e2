// First-order simplified relative motion about a circular reference orbit: Zhang, Xu & Zhang (2002) Theorem 2,
// eq. (10), as printed (e^2 and Delta_i^2 neglected, omega_f = omega_r):
//   x = x0 + vy0/(2w) + 1.5 (rdot0/(w R0)) y0 - {vy0/(2w) + 1.5 (rdot0/(w R0)) y0} cos wt + (vx0/w) sin wt
//   y = y0 - 2 vx0/w - 3 (R0/r0 - 1) y0 + {2 vx0/w + 3 (R0/r0 - 1) y0} cos wt + (vy0/w) sin wt
//   z = z0 cos wt + (vz0/w) sin wt
// with w = omega_r = sqrt(mu / R0^3), r0 and rdot0 from (6a), (6b). Velocities are the time derivatives.
//
// Check of the printed form (derivation in tests/kernels/models/test_zhang_first_order.cpp): at t = 0 it returns the
// initial position and velocity exactly; expanding Theorem 1 to first order in e (r_theta/r0 = 1 + e cos f0 - e cos(wt
// + f0), theta - wt = 2e (sin(wt + f0) - sin f0)) and eliminating e cos f0, e sin f0 with (6c) and the initial
// velocities reproduces every coefficient of (10a)-(10c). No typo was found.
//
// State [x, y, z, vx, vy, vz] in the LVLH frame of the circular reference (x radial, y along-track, z normal),
// rotating-frame rate; m, m/s, s. Valid for a deputy with the reference orbit's period (energy matched) and small
// eccentricity and relative inclination; the error then falls as e^2 (it has no secular drift term, so it does not
// follow a deputy whose period differs from the chief's).
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include <span>

namespace relmc {

// Eq. (10) for a reference orbit of radius r0_ref [m].
[[nodiscard]] state6 zhang_first_order_propagate(double mu, double r0_ref, const state6& rel0_H, double t) noexcept;

// Registry entry of the model `zhang_first_order` (models.hpp): R0 = chief0.a (the chief taken as circular).
extern const model_entry zhang_first_order_model;

} // namespace relmc
