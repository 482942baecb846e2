// Linearized relative motion under J2 for an eccentric chief: the state transition matrix of Gim & Alfriend, "State
// transition matrix of relative motion for the perturbed noncircular reference orbit", JGCD 26(6), 2003, built as
// the paper builds it:
//   rel_H(t) = Sigma(t) D(t) Phi_mean(t, t0) D(t0)^-1 Sigma(t0)^-1 rel_H(t0)
// with
//  - Sigma(t): d rel_H / d (osculating differential elements) at the chief's osculating elements at t (the geometric
//    transformation; here the analytic lvlh_from_roe_matrix of roe.hpp, the elements being quasi-nonsingular ROE);
//  - D(t): d (osculating differential elements) / d (mean differential elements) at the chief's mean elements at t,
//    the Jacobian of the first-order Brouwer-Lyddane mean -> osculating map (j2_mean_elements.hpp, short- and
//    long-period terms as in the paper). Gim & Alfriend differentiate Brouwer's expressions by hand over several pages;
//    relmc evaluates the same Jacobian by central differences of the analytic map (step 1e-6 in each ROE: truncation
//    ~1e-12, rounding ~1e-10 of an entry, far below the map's own O(J2^2) truncation);
//  - Phi_mean: the STM of the mean differential elements under the secular J2 rates, the Koenig et al. 2017 STM of
//    koenig_j2.hpp (the same linearized secular flow as Gim & Alfriend's phi-bar, in another element set: a
//    linearization does not depend on the coordinates it is written in).
// Unlike koenig_j2, every step is linear in the separation (the maps too), as in the paper.
//
// Evaluation: gim_alfriend_stm forms the matrices. The registry kernel forms each lane's D(t0)^-1 Sigma(t0)^-1
// rel_H(t0) once (scalar code, the full Jacobian) and every output time over blocks of 16 lanes in vector code, right
// to left: Phi_mean on that vector (koenig_j2's lanes, kernels/src/models/koenig_j2_lanes.hpp), D(t) on the result as
// one central difference along it (step 1e-6 in the direction, two maps instead of the Jacobian's twelve), Sigma(t) on
// that through the partials without forming the matrix. It equals the matrices' product to the finite differences'
// rounding (tests/kernels/models/test_gim_alfriend.cpp batch_equals_the_scalar_reference_to_the_jacobians_rounding).
//
// State [x, y, z, vx, vy, vz] in the chief's LVLH frame (m, m/s). Input rel0_H in the osculating convention
// (models.hpp); the prediction is returned with the frame's true rate under J2 (lvlh.hpp `rotating`, as koenig_j2).
// Validity: J2 only; e > 0 (Sigma passes through 1 / e: roe.hpp), i away from 0 and the critical inclination; error
// O(separation^2). With J2 = 0 it is the two-body linearization, i.e. the Yamanaka-Ankersen STM.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

namespace relmc {

// D: d (osculating ROE) / d (mean ROE) at a chief with mean elements chief_mean (central differences, header).
[[nodiscard]] mat6 mean_to_osculating_roe_jacobian(const constants& c, const elements& chief_mean) noexcept;

// The STM from t0 = 0 to t for a chief with osculating elements chief0 at t0; both ends in the osculating convention.
[[nodiscard]] mat6 gim_alfriend_stm(const constants& c, const elements& chief0, double t) noexcept;

// Registry entry of the model `gim_alfriend` (models.hpp): reads the chief's mean elements (mean_j2_transform); see the
// header comment.
extern const model_entry gim_alfriend_model;

} // namespace relmc
