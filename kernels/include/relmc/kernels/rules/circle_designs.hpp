// Initialization rules for a circular sub-satellite track of radius rho in the y-z plane (Zhang et al. 2002,
// Example 1 and Fig. 3):
//  - zhang_circle: y0 = 0, vx0 = 0, vz0 = 0, z0 = rho, vy0 = omega_r z0, and x0 from the 4th equation of Example 1,
//        (vx0 - w y0)^2 + (vy0 + w x0 + w R0)^2 + vz0^2 = 2 mu / r0 - mu / R0,  r0 = sqrt((x0 + R0)^2 + y0^2 + z0^2),
//    i.e. the deputy's semi-major axis equals R0 (zero along-track drift under two-body motion). Solved for x0 by
//    Newton's method from the small-rho value x0 = -rho / 2, in a cancellation-free form (circle_designs.cpp), to
//    machine precision.
//  - hill_circle: the Hill (CW) design drawn dashed in Fig. 3: x0 = rho / 2, vy0 = -n rho, z0 = rho, all else 0.
//    It satisfies the CW no-drift condition vy0 = -2 n x0 but not the exact energy condition, so it drifts under
//    two-body motion, the more the larger rho (the energy error is O(rho^2 / R0)).
//
// R0 = chief a, omega_r = n = sqrt(mu / R0^3): a circular chief is assumed (e and the angles do not enter).
// Relative state [x, y, z, vx, vy, vz] in the chief's LVLH frame (x radial, y along-track, z normal), rotating-frame
// rate; m, m/s. All six components are set (the input rel_H is not read).
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include <span>

namespace relmc {

// x0 / R0 of the Zhang design for a track radius s = rho / R0 (dimensionless); NaN if Newton does not converge
// (no root exists for s >= sqrt(2)).
[[nodiscard]] double zhang_circle_x0_scaled(double s) noexcept;

[[nodiscard]] state6 zhang_circle_rule(const constants& c, const elements& chief, const state6& rel_H,
                                       const rule_params& p) noexcept;
[[nodiscard]] state6 hill_circle_rule(const constants& c, const elements& chief, const state6& rel_H,
                                      const rule_params& p) noexcept;

extern const rule_entry zhang_circle_init; //!< registry entry of the rule `zhang_circle` (models.hpp)
extern const rule_entry hill_circle_init;  //!< registry entry of the rule `hill_circle` (models.hpp)

} // namespace relmc
