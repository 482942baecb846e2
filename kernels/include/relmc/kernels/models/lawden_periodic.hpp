// Hou, Zhao & Liu (2012) eqs (4)-(12): the compact periodic solution of Lawden's equation (linearized two-body
// relative motion about an elliptic chief), its amplitude/phase fit, the prediction model built on it and the
// initialization rule of eq. (11).
//
// Scaled rotating LVLH frame (Hou sec. 2): positions divided by the chief's radius r = p / (1 + e cos f),
// derivatives with respect to the chief's true anomaly f:
//     (xi, eta, zeta) = (x, y, z) / r,   xi' = d xi / d f, ...
// In it the linearized equations are eq. (6):
//     xi'' - 2 eta' = 3 xi / (1 + e cos f),   eta'' + 2 xi' = 0,   zeta'' + zeta = 0,
// with the periodic solution of eqs (7)-(8), theta1 = f + theta10, theta2 = f + theta20:
//     xi   = alpha [cos theta1 + e cos(theta1 - f)/2 + e cos(theta1 + f)/2] = alpha (1 + e cos f) cos theta1,
//     eta  = alpha [-2 sin theta1 - e sin(theta1 + f)/2],
//     zeta = beta cos theta2.
// alpha, theta10 are fitted to (xi, eta) at the epoch, beta, theta20 to (zeta, zeta'). The in-plane part of the
// fit ignores the epoch's in-plane velocity: the model predicts the periodic orbit through the given positions
// (exact for linearized motion of states that are on it, e.g. those of lawden_periodic_rule).
//
// Dimensional <-> scaled, eq. (10): x = r xi, x_dot = r_dot xi + r xi' f_dot, r_dot = r e sin f f_dot / (1+e cos f),
// and f_dot of eq. (12) in SI: f_dot = sqrt(mu / p^3) (1 + e cos f)^2. Dimensional states are LVLH (x radial,
// y along-track, z orbit normal) with the ROTATING-FRAME RATE, m and m/s; scaled states are dimensionless.
//
// Rule (eq. (11), the periodic solution's x- and y-rates for given x, y; k = 1 + e cos f):
//     x_dot = f_dot [ e sin f / (4 + e cos f) x + 2 k / (4 + e cos f) y ],
//     y_dot = f_dot [ -(8 + 6 e cos f + e^2) / ((4 + e cos f) k) x + e sin f (2 - e cos f) / ((4 + e cos f) k) y ].
// Erratum (docs/conventions.md erratum 2): the transcription of the second line reads -[ ... x + e sin f (2 - e cos
// f)/(...) y ], i.e. the y term with a minus sign. Derivation from (9) and (10): y_dot = f_dot (e sin f / k y + r
// eta'), and (9) gives r eta' = -(8 + 6 e cos f + e^2)/((4 + e cos f) k) x - 2 e sin f/(4 + e cos f) y, so the y
// coefficient is e sin f [1/k - 2/(4 + e cos f)] = e sin f (2 - e cos f) / ((4 + e cos f) k), with a PLUS sign. The
// test tests/kernels/models/test_lawden_periodic.cpp shows the corrected rule gives Delta a = O(rho^2) and the printed
// one O(rho).
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include <span>

namespace relmc {

// Constants of integration of eqs (7)-(8).
struct lawden_amplitudes {
    double alpha = 0.0;   //!< [-] in-plane amplitude, in units of the chief's radius
    double theta10 = 0.0; //!< [rad] in-plane phase: theta1 = f + theta10
    double beta = 0.0;    //!< [-] out-of-plane amplitude, in units of the chief's radius
    double theta20 = 0.0; //!< [rad] out-of-plane phase: theta2 = f + theta20
};

// f_dot of eq. (12) in SI [rad/s]: sqrt(mu / p^3) (1 + e cos f)^2.
[[nodiscard]] double lawden_f_dot(const constants& c, const elements& chief) noexcept;

// LVLH state (rotating-frame rate) [m, m/s] -> scaled state (xi, eta, zeta, xi', eta', zeta') [-], and back.
[[nodiscard]] state6 lawden_scaled_from_lvlh(const constants& c, const elements& chief, const state6& rel_H) noexcept;
[[nodiscard]] state6 lvlh_from_lawden_scaled(const constants& c, const elements& chief, const state6& scaled) noexcept;

// Amplitudes and phases through the scaled positions xi, eta and the out-of-plane state zeta, zeta' at true
// anomaly f (the scaled in-plane rates are not used).
[[nodiscard]] lawden_amplitudes lawden_fit(double e, double f, const state6& scaled) noexcept;

// Scaled state of the periodic solution (7)-(8) and its f-derivatives at true anomaly f (f continuous: not
// reduced to [0, 2 pi)).
[[nodiscard]] state6 lawden_periodic_scaled(const lawden_amplitudes& k, double e, double f) noexcept;

// Registry entry of the model `lawden_periodic` (models.hpp): fit at epoch, chief's f(t) from Kepler's equation, back
// to LVLH with the rotating-frame rate. Elliptic chiefs, 0 <= e < 1.
extern const model_entry lawden_periodic_model;

// Initialization rule (eq. (11), corrected): overwrite the x- and y-rates (rotating-frame rate) of rel_H.
[[nodiscard]] state6 lawden_periodic_rule(const constants& c, const elements& chief, const state6& rel_H,
                                          const rule_params& p) noexcept;

extern const rule_entry lawden_periodic_init; //!< registry entry of the rule `lawden_periodic` (models.hpp)

} // namespace relmc
