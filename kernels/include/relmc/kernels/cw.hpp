// Hill / Clohessy-Wiltshire closed-form relative motion about a circular chief (Zhang et al. 2002 eq. (11)), and the
// CW no-drift initialization rule (Zhang sec. 3, text after eq. (11): y-rate0 = -2 n x0).
//
// State [x, y, z, vx, vy, vz] in the chief's LVLH frame H (x radial outward, y along-track, z orbit normal), velocity
// the rotating-frame rate (d/dt of the H coordinates); m, m/s, s. n = sqrt(mu / a^3) is the chief's mean motion
// (eq. (11)'s omega_r). The chief's eccentricity, orientation and anomaly do not enter: the model is the circular-
// reference linearization, used as is for any chief.
#pragma once

#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/elements.hpp"
#include "relmc/kernels/models.hpp"
#include "relmc/kernels/types.hpp"

#include <span>

namespace relmc {

// State transition matrix of the CW equations  x'' - 2 n y' - 3 n^2 x = 0,  y'' + 2 n x' = 0,  z'' + n^2 z = 0:
// rel(t) = cw_stm(n, t) * rel(0). Rows/columns [x, y, z, vx, vy, vz]; eq. (11) and its time derivative.
[[nodiscard]] mat6 cw_stm(double n, double t) noexcept;

// Eq. (11) with mean motion n [rad/s]: the relative state t seconds after rel0_H.
[[nodiscard]] state6 cw_propagate(double n, const state6& rel0_H, double t) noexcept;

// Uniform model signature (models.hpp): n from the chief's semi-major axis chief0.a and c.mu.
[[nodiscard]] state6 cw_predict(const constants& c, const elements& chief0, const state6& rel0_H, double t) noexcept;

// Batch: chief0 is 6 x n elements (a, e, i, raan, argp, f), rel0 and out are 6 x n relative states; out may be the
// same storage as rel0.
void cw_predict_batch(const constants& c, soa_cview chief0, soa_cview rel0, double t, soa_view out) noexcept;
// Multi-time batch: the n lanes at every time t[k]; out holds t.size() consecutive 6 x n blocks (component j of lane
// i at t[k] at out[(6 k + j) n + i]), out.size() >= 6 n t.size(). Same bits as the single-time and scalar forms.
void cw_predict_batch_times(const constants& c, soa_cview chief0, soa_cview rel0, std::span<const double> t,
                            std::span<double> out) noexcept;
// Multi-time batch into a sink (models.hpp predict_batch_reduce).
void cw_predict_batch_reduce(const constants& c, soa_cview chief0, soa_cview rel0, std::span<const double> t,
                             prediction_sink& sink, std::size_t k0 = 0);

// Rule cw_no_drift: returns rel_H with vy = -2 n x (n = sqrt(mu / a^3) of the chief), which makes the secular
// along-track rate -(6 n x0 + 3 vy0) of eq. (11) vanish. Only vy is overwritten; p is unused.
[[nodiscard]] state6 cw_no_drift_rule(const constants& c, const elements& chief, const state6& rel_H,
                                      const rule_params& p) noexcept;
// Batch: chief is 6 x n elements, rel is 6 x n (read and overwritten); rho_m is unused (may be empty).
void cw_no_drift_rule_batch(const constants& c, soa_cview chief, soa_view rel, std::span<const double> rho_m) noexcept;

} // namespace relmc
