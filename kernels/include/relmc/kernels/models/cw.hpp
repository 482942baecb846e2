// Hill / Clohessy-Wiltshire closed-form relative motion about a circular chief (Zhang et al. 2002 eq. (11)), and the
// CW no-drift initialization rule (Zhang sec. 3, text after eq. (11): y-rate0 = -2 n x0).
//
// State [x, y, z, vx, vy, vz] in the chief's LVLH frame H (x radial outward, y along-track, z orbit normal), velocity
// the rotating-frame rate (d/dt of the H coordinates); m, m/s, s. n = sqrt(mu / a^3) is the chief's mean motion
// (eq. (11)'s omega_r). The chief's eccentricity, orientation and anomaly do not enter: the model is the circular-
// reference linearization, used as is for any chief.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include <span>

namespace relmc {

// State transition matrix of the CW equations  x'' - 2 n y' - 3 n^2 x = 0,  y'' + 2 n x' = 0,  z'' + n^2 z = 0:
// rel(t) = cw_stm(n, t) * rel(0). Rows/columns [x, y, z, vx, vy, vz]; eq. (11) and its time derivative.
[[nodiscard]] mat6 cw_stm(double n, double t) noexcept;

// Eq. (11) with mean motion n [rad/s]: the relative state t seconds after rel0_H.
[[nodiscard]] state6 cw_propagate(double n, const state6& rel0_H, double t) noexcept;

// Registry entry of the model `cw` (models.hpp): n from the chief's semi-major axis chief0.a and c.mu.
extern const model_entry cw_model;

// Rule cw_no_drift: returns rel_H with vy = -2 n x (n = sqrt(mu / a^3) of the chief), which makes the secular
// along-track rate -(6 n x0 + 3 vy0) of eq. (11) vanish. Only vy is overwritten; p is unused.
[[nodiscard]] state6 cw_no_drift_rule(const constants& c, const elements& chief, const state6& rel_H,
                                      const rule_params& p) noexcept;

extern const rule_entry cw_no_drift_init; //!< registry entry of the rule `cw_no_drift` (models.hpp)

} // namespace relmc
