// Initialization rule energy_match: the along-track rate that gives the deputy exactly the chief's two-body
// semi-major axis (hence period), Zhang et al. (2002) Example 1, 4th equation, generalized to an elliptic chief.
//
// Relative state [x, y, z, vx, vy, vz] in the chief's LVLH frame H (x radial, y along-track, z orbit normal),
// rotating-frame rate, m and m/s; the chief is a two-body orbit given by its elements (SI, rad).
// The deputy's inertial velocity on H axes is W = v_C_H + omega_HN_H x rho + rho_dot, with v_C_H = (r_dot, h / r, 0)
// and omega_HN_H = (0, 0, h / r^2) of the chief; vis-viva |W|^2 = mu (2 / |r_C + rho| - 1 / a_C) is a quadratic in vy:
//   (B + vy)^2 = B^2 + D,  B = (h / r^2)(r + x),
// where D is formed from the relative state without cancellation of orbital-speed terms (energy_match.cpp).
// Of the two roots vy = -B +- sqrt(B^2 + D) the one nearest the cw_no_drift value -2 n x is returned (the prograde
// root for any ordinary formation), computed in the cancellation-free form D / (B + sqrt(B^2 + D)).
// No real root (B^2 + D < 0: the radial and normal velocities alone exceed the escape-to-a_C energy): vy = NaN.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include <span>

namespace relmc {

// Returns rel_H with vy overwritten (the other five components are inputs); p is unused.
[[nodiscard]] state6 energy_match_rule(const constants& c, const elements& chief, const state6& rel_H,
                                       const rule_params& p) noexcept;

// The along-track rate alone, for a chief at radius r, radial rate r_dot, angular momentum h, semi-major axis a
// (target) and mean motion n (root selection): the building block of the rule and of zhang_circle.
[[nodiscard]] double energy_match_vy(double mu, double r, double r_dot, double h, double n, double x, double y,
                                     double z, double vx, double vz) noexcept;

extern const rule_entry energy_match_init; //!< registry entry of the rule `energy_match` (models.hpp)

} // namespace relmc
