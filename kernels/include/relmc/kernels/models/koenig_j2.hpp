// Relative motion under J2 for a chief of any eccentricity (0 <= e < 1): the state transition matrix of Koenig,
// Guffanti & D'Amico, "New state transition matrices for spacecraft relative motion in perturbed orbits", JGCD 40(7),
// 2017, for the quasi-nonsingular relative orbital elements of mean elements (roe.hpp), sec. "J2" of the paper.
//
// With the chief's mean elements (a, e, i, omega) at t0, tau = t - t0, eta = sqrt(1 - e^2), n = sqrt(mu / a^3),
//   kappa = 3/4 J2 R_E^2 sqrt(mu) / (a^7/2 eta^4),  E = 1 + eta,  F = 4 + 3 eta,  G = 1 / eta^2,
//   P = 3 cos^2 i - 1,  Q = 5 cos^2 i - 1,  S = sin 2i,  T = sin^2 i,  omega_dot = kappa Q,
//   (e_xi, e_yi) = e (cos omega, sin omega) at t0,  (e_xf, e_yf) = the same at omega + omega_dot tau,
// the STM Phi (rows and columns [da, dlambda, dex, dey, dix, diy]; c = cos(omega_dot tau), s = sin(omega_dot tau);
// entries not listed are those of the identity) is
//   dlambda row: Phi_10 = -(7/2 kappa E P + 3/2 n) tau, Phi_12 = kappa e_xi F G P tau, Phi_13 = kappa e_yi F G P tau,
//                Phi_14 = -kappa F S tau;
//   dex row:     Phi_20 = 7/2 kappa e_yf Q tau, Phi_22 = c - 4 kappa e_xi e_yf G Q tau,
//                Phi_23 = -s - 4 kappa e_yi e_yf G Q tau, Phi_24 = 5 kappa e_yf S tau;
//   dey row:     Phi_30 = -7/2 kappa e_xf Q tau, Phi_32 = s + 4 kappa e_xi e_xf G Q tau,
//                Phi_33 = c + 4 kappa e_yi e_xf G Q tau, Phi_34 = -5 kappa e_xf S tau;
//   diy row:     Phi_50 = 7/2 kappa S tau, Phi_52 = -4 kappa e_xi G S tau, Phi_53 = -4 kappa e_yi G S tau,
//                Phi_54 = 2 kappa T tau.
// It is the linearization of the secular J2 motion of the mean elements (j2_mean_elements.hpp) about the chief's;
// every entry was re-derived from the rates Omega_dot = -2 kappa cos i, omega_dot = kappa Q, M_dot = n + kappa eta P
// and is tested against finite differences of the exact secular flow (tests/kernels/models/test_koenig_j2.cpp).
//
// Prediction (models.hpp): chief0 and rel0_H (LVLH, osculating convention) give the osculating chief and
// deputy; both go to mean elements (the chief's from the registry's chief input mean_j2) (first-order Brouwer-Lyddane
// map, j2_mean_elements.hpp); their mean ROE (roe_from_elements) are propagated by the STM; the chief's mean elements
// by the secular rates; the deputy's mean elements at t are rebuilt from the propagated ROE, both sets are mapped back
// to osculating elements, and the result is the deputy's state in the chief's LVLH frame at t with the frame's true
// rate under J2 (lvlh.hpp `rotating`, the truth's convention; omega_x = O(J2)). Only the STM is linear in the
// separation; the maps are exact. Validity: J2-perturbed (no drag, no third body) motion, separations small enough for
// the linear ROE dynamics (error O(|roe|^2) per orbit), inclination away from 0 (ROE) and from the critical 63.43 /
// 116.57 deg (the long-period terms of the mean-element map). With J2 = 0 it is the linearized two-body solution in
// ROE, equal to Yamanaka-Ankersen to first order in the separation.
//
// Evaluation: the registry kernel forms each lane's epoch (both mean maps at t0, the mean ROE) once in scalar code
// and every output time over blocks of 16 lanes in vector code (kernels/src/models/koenig_j2_lanes.hpp: the STM, the
// secular advance, the deputy's elements, both mean -> osculating maps, the LVLH state), equal to koenig_state_at to
// rounding.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

namespace relmc {

// The STM over tau seconds for a chief with mean elements chief_mean at t0 (only a, e, i, argp enter).
[[nodiscard]] mat6 koenig_j2_stm(const constants& c, const elements& chief_mean, double tau) noexcept;

// What a prediction needs from the epoch, formed once per lane (koenig_j2 and the drag models of
// koenig_j2_drag.hpp): the chief's mean elements and the mean ROE (with mean_map = false: the osculating elements
// and ROE, taken as mean).
struct koenig_epoch {
    elements chief_mean;
    state6 roe;
    bool mean_map = true;
};
// The epoch of a lane: chief0 its osculating chief, chief_mean the chief's mean elements (the mean_j2 transform's),
// rel0_H its relative state (LVLH, osculating convention).
[[nodiscard]] koenig_epoch koenig_epoch_of(const constants& c, const elements& chief0, const elements& chief_mean,
                                           const state6& rel0_H, bool mean_map) noexcept;
// The relative state at t (LVLH of the chief at t, rotating convention) of the ROE roe_t of the lane at epoch ep:
// the chief's mean elements advanced by the secular J2 rates, the deputy's rebuilt from roe_t, both mapped back to
// osculating (when ep.mean_map). The scalar form of the prediction: the registry kernels (koenig_j2 and the drag
// models) evaluate the same formulas over vector lanes (kernels/src/models/koenig_j2_lanes.hpp), equal to this to
// rounding (tests/kernels/models/test_koenig_j2.cpp batch_equals_the_scalar_reference_to_rounding).
[[nodiscard]] state6 koenig_state_at(const constants& c, const koenig_epoch& ep, const state6& roe_t,
                                     double t) noexcept;
// The ROE of a deputy relative to its chief from their inertial states, of their mean elements when mean_map (what
// the epoch forms from the relative state; the drag models' fit of the truth,
// engine/src/evaluate/drag_derivatives.cpp).
[[nodiscard]] state6 koenig_roe_of_states(const constants& c, const state6& chief_N, const state6& deputy_N,
                                          bool mean_map) noexcept;

// Registry entry of the model `koenig_j2` (models.hpp): reads the chief's mean elements (mean_j2_transform) and the
// osculating chief and relative state; see the header comment.
extern const model_entry koenig_j2_model;

} // namespace relmc
