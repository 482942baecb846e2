// Linearized relative motion about a chief on any elliptic orbit (0 <= e < 1): the Yamanaka & Ankersen (JGCD 25(1),
// 2002) state transition matrix of the Tschauner-Hempel / Lawden equations, for arbitrary initial states.
//
// State [x, y, z, vx, vy, vz] in the chief's LVLH frame H (x radial outward, y along-track, z orbit normal), velocity
// the rotating-frame rate; m, m/s, s. Propagation from the chief's true anomaly f0 to f(t) by Kepler's equation.
//
// Axes: YA write the equations in the frame x_YA = along-track, y_YA = -orbit normal, z_YA = radial inward, i.e.
//   x_YA = y,  y_YA = -z,  z_YA = -x.
// Inside, the in-plane part uses YA's variables (x_YA, z_YA) = (y, -x) and the fundamental matrix of their paper,
// in the scaled variables x~ = rho x (rho = 1 + e cos f), with true anomaly as independent variable and
// k^2 = sqrt(mu / p^3) (f_dot = k^2 rho^2), J = k^2 (t - t0):
//   Phi(f) rows [x~, z~, x~', z~'] = [1, -c(1 + 1/rho), s(1 + 1/rho), 3 rho^2 J]
//                                    [0, s, c, 2 - 3 e s J]
//                                    [0, 2 s, 2 c - e, 3 (1 - 2 e s J)]
//                                    [0, s', c', -3 e (s' J + s / rho^2)]
// with s = rho sin f, c = rho cos f, s' = cos f + e cos 2f, c' = -(sin f + e sin 2f), and YA's closed-form inverse
// at f0 (J = 0) for the pseudo-initial values. The out-of-plane part is z~'' + z~ = 0 (sign-free, so it is written in
// our z directly). Each fundamental solution was checked against the transformed equations by hand and the inverse
// numerically (tests/kernels/models/test_yamanaka_ankersen.cpp).
// At e = 0 the solution is the CW solution (Zhang eq. (11)).
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include <span>

namespace relmc {

// The relative state t seconds after rel0_H, for a chief of semi-major axis a [m], eccentricity e and true anomaly
// f0 [rad] at t = 0.
[[nodiscard]] state6 yamanaka_ankersen_propagate(double mu, double a, double e, double f0, const state6& rel0_H,
                                                 double t) noexcept;
// The same as a 6 x 6 state transition matrix: rel(t) = stm * rel(0).
[[nodiscard]] mat6 yamanaka_ankersen_stm(double mu, double a, double e, double f0, double t) noexcept;

// Registry entry of the model `yamanaka_ankersen` (models.hpp): a, e, f from chief0 (orientation angles do not enter).
extern const model_entry yamanaka_ankersen_model;

} // namespace relmc
