// Relative motion under J2 and differential drag for eccentric chiefs (e >= 0.05): the 7-element density-model-free
// state transition matrix of Koenig, Guffanti & D'Amico, JGCD 40(7), 2017, sec. VII and App. C (model
// `koenig_j2_drag_eccentric`). koenig_j2_drag.hpp has the 9-element form, the state and the derivation.
//
// State: the mean ROE [da, dlambda, dex, dey, dix, diy] and da_dot [1/s], the drag part of d(da)/dt. For an eccentric
// orbit drag acts mostly near perigee, which lowers the apogee and keeps the perigee radius a (1 - e): d/dt[a (1 - e)]
// = 0, i.e. e_dot = (1 - e) a_dot / a, along the eccentricity vector. The paper's circularization constraint makes the
// relative eccentricity derivative (1 - e) da_dot along the chief's eccentricity vector: in the 9-element state
// dex_dot' = (1 - e) da_dot, dey_dot' = 0. The STM is [Phi_J2 C; 0 1], C = D [1, 1 - e, 0]^T of koenig_j2_drag.hpp:
// with W = 7/4 - 2 e (1 - e) G and the symbols of koenig_j2.hpp,
//   C_0 = tau,
//   C_1 = (-3/4 n - 7/4 kappa E P + 1/2 kappa e (1 - e) F G P) tau^2
//       = (-3/4 n - kappa eta P (7/4 - 3/2 e (1 - e) G) - kappa P W) tau^2,
//   C_2 = (1 - e) cos omega_f tau + kappa e_yf Q W tau^2,
//   C_3 = (1 - e) sin omega_f tau - kappa e_xf Q W tau^2,
//   C_4 = 0,
//   C_5 = kappa S W tau^2.
// C_2, C_3 and C_5 are the entries of the paper's eq. C2 as transcribed by the public implementation koenig-roe
// (src/orbital/stm/drag-eccentric.ts). Its C_1 is -3/4 n - kappa eta P (7/4 - 3/2 e (1 - e) G) alone: the mean
// anomaly's part of dlambda, without the -kappa P W tau^2 that the perigee's and the node's J2 rates (omega_dot +
// Omega_dot cos i, the same factor W as in C_5) add; the linear dynamics (tests/kernels/models/test_koenig_j2_drag.cpp
// integrates them) and the 9-element D2 under the constraint both have it. It is 1e-3 of the Keplerian term 3/4 n
// (kappa / n ~ 1e-3 in LEO).
//
// Validity: koenig_j2_drag's, for chiefs of mean e >= 0.05 (koenig_eccentric_min_e), where the constraint holds;
// below that every prediction of the lane is NaN (outside the domain: use koenig_j2_drag). Derivatives: option
// `derivatives` as for koenig_j2_drag, with da_dot only (option da_dot for `given`; lane input da_dot).
#pragma once

#include "relmc/kernels/models/koenig_j2_drag.hpp"

namespace relmc {

using mat7 = Eigen::Matrix<double, 7, 7>;

// The smallest chief mean eccentricity koenig_j2_drag_eccentric predicts for.
inline constexpr double koenig_eccentric_min_e = 0.05;

// The drag column C of the header comment (6 values, rows [da, dlambda, dex, dey, dix, diy]).
[[nodiscard]] state6 koenig_j2_drag_eccentric_column(const constants& c, const elements& chief_mean,
                                                     double tau) noexcept;
// The 7 x 7 STM [Phi_J2 C; 0 1] of the state [roe, da_dot].
[[nodiscard]] mat7 koenig_j2_drag_eccentric_stm(const constants& c, const elements& chief_mean, double tau) noexcept;

// Registry entry of the model `koenig_j2_drag_eccentric` (models.hpp): options mean_map, derivatives, da_dot; lane
// input da_dot.
extern const model_entry koenig_j2_drag_eccentric_model;

} // namespace relmc
