// Relative motion under J2 and differential drag: the density-model-free state transition matrices of Koenig,
// Guffanti & D'Amico, "New state transition matrices for spacecraft relative motion in perturbed orbits", JGCD 40(7),
// 2017, sec. VIII and App. D (any eccentricity, the 9-element state; this header, model `koenig_j2_drag`) and sec.
// VII and App. C (e >= 0.05, the 7-element state; koenig_j2_drag_eccentric.hpp).
//
// State. The mean quasi-nonsingular ROE of koenig_j2.hpp, roe = [da, dlambda, dex, dey, dix, diy], augmented with the
// drag part of the time derivatives of da and of the relative eccentricity vector, taken constant over the
// prediction: d = [da_dot, dex_dot', dey_dot'] [1/s]. The eccentricity derivatives are components in the chief's
// perigee frame (the paper's modified state, rotated by -omega): along the chief's mean eccentricity vector and
// normal to it, 90 deg ahead in the orbit plane. In the ROE frame the drag adds d(de)/dt = R(omega(t)) [dex_dot',
// dey_dot'], R the rotation by the chief's argument of perigee omega(t) = omega + omega_dot t: the drag rate turns with
// the apsides. (At t0 the two frames differ by omega only; the engine's derivatives are formed in this frame,
// engine/include/relmc/engine/evaluate/drag_derivatives.hpp.)
//
// Dynamics (linear, about the chief's mean J2 orbit; the chief's own drag decay is not modelled):
//   d/dt roe = A_J2(t) roe + B(t) d,  d/dt d = 0,
// A_J2(t) the plant of the J2 STM (koenig_j2.hpp: the partials of the secular J2 rates of the deputy's mean elements;
// it depends on t through the chief's e_x(t), e_y(t)), B(t) = [1 0 0; 0 0 0; 0 cos w(t) -sin w(t); 0 sin w(t)
// cos w(t); 0 0 0; 0 0 0]. Exact solution (derived here; tests/kernels/models/test_koenig_j2_drag.cpp integrates the
// equations above numerically, with A_J2 from complex-step derivatives of the secular rates, and compares): Phi =
// [Phi_J2 D; 0 I], Phi_J2 = koenig_j2_stm, and with the symbols of koenig_j2.hpp (kappa, E, F, G, P, Q, S, omega_f =
// omega + omega_dot tau, e_xf = e cos omega_f, e_yf = e sin omega_f) and c_f = cos omega_f, s_f = sin omega_f, the drag
// columns D (rows [da, dlambda, dex, dey, dix, diy], entries not listed are zero):
//   da_dot:   D_0 = tau,  D_1 = -(3/4 n + 7/4 kappa E P) tau^2,  D_2 = 7/4 kappa e_yf Q tau^2,
//             D_3 = -7/4 kappa e_xf Q tau^2,  D_5 = 7/4 kappa S tau^2;
//   dex_dot': D_1 = 1/2 kappa e F G P tau^2,  D_2 = c_f tau - 2 kappa e e_yf G Q tau^2,
//             D_3 = s_f tau + 2 kappa e e_xf G Q tau^2,  D_5 = -2 kappa e G S tau^2;
//   dey_dot': D_2 = -s_f tau,  D_3 = c_f tau.
// Where the terms come from: da grows as da_dot t, and the J2 plant's da column (the Keplerian -3/2 n and the
// J2 rates' a^-7/2) integrates it once more (t^2 / 2); the drag-induced eccentricity difference grows as
// t R(omega(t)) [dex_dot', dey_dot'] (the J2 rotation of de carries it with the apsides), and only its component
// along the chief's eccentricity vector, e t dex_dot', changes the deputy's e and hence its J2 rates (the plant's
// e_x dex + e_y dey columns, G = 1 / eta^2 from d eta / d e); the normal component only turns with the apsides. Each
// such rate is linear in t, so the solution is quadratic: Phi is exact for the linear dynamics. These are the
// entries of the paper's eq. D2 as transcribed by the public implementation koenig-roe (src/orbital/stm/
// drag-arbitrary.ts), which agrees with this derivation term by term.
//
// Derivatives (option `derivatives`, where d comes from; each lane has its own):
//   zero:  d = 0: the prediction is koenig_j2's, bit for bit (drag-blind);
//   gauss: the engine derives d from the truth's density model and both spacecraft's C_D A / m at t0, through Gauss's
//          variational equations averaged over one orbit of each spacecraft's mean ellipse;
//   fit:   the engine fits d by least squares to the truth's mean ROE at the output times of the first orbit (an
//          ideal navigation filter: optimistic, it has seen the truth);
//   given: d from the options da_dot, dex_dot, dey_dot (the same for every lane; relmc propagate, tests).
// With gauss or fit the kernel reads d from model_batch::lane_inputs (rows da_dot, dex_dot, dey_dot, models.hpp),
// which the engine forms for a study (evaluate_chunk) and for relmc propagate (from --forces and the coefficients;
// fit from a truth run over the first orbit); called without them (a caller of the dispatch that has no truth) it
// predicts NaN.
//
// Prediction: koenig_j2's (mean maps at epoch and at t, option mean_map, koenig_j2.hpp), with the ROE at t
// Phi_J2 roe0 + D d. Validity: koenig_j2's (J2; linear in the ROE; i away from 0 and the critical inclinations), plus
// differential drag whose derivatives are constant over the prediction: density and ballistic coefficients steady,
// the chief's own decay small over the horizon (it is not modelled: the chief's mean elements advance by the
// secular J2 rates only).
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

namespace relmc {

using mat9 = Eigen::Matrix<double, 9, 9>;
using drag_columns3 = Eigen::Matrix<double, 6, 3>;

// The 6 x 3 drag columns D of the header comment over tau seconds for a chief with mean elements chief_mean at t0
// (only a, e, i, argp enter).
[[nodiscard]] drag_columns3 koenig_j2_drag_columns(const constants& c, const elements& chief_mean, double tau) noexcept;
// The 9 x 9 STM [Phi_J2 D; 0 I] of the state [roe, da_dot, dex_dot', dey_dot'].
[[nodiscard]] mat9 koenig_j2_drag_stm(const constants& c, const elements& chief_mean, double tau) noexcept;

// Where a drag model's derivatives come from (its option `derivatives`, a choice of these names in this order).
enum class drag_derivatives : std::uint8_t { zero, gauss, fit, given };
inline constexpr std::array<std::string_view, 4> drag_derivatives_names{"zero", "gauss", "fit", "given"};

// What the engine needs to know of a drag model (engine/src/evaluate/drag_derivatives.cpp): its entry, the number of
// drag inputs it reads (entry->needs, a prefix of [da_dot, dex_dot, dey_dot]), the sensitivity of its mean ROE at tau
// to them (6 x n_inputs, column-major into out: the 9-state's D, the 7-state's single column) and the smallest chief
// mean eccentricity it predicts for (0: any).
struct koenig_drag_model {
    const model_entry* entry;
    std::size_t n_inputs;
    void (*sensitivity)(const constants& c, const elements& chief_mean, double tau, double* out) noexcept;
    double min_e;
};
// The drag model entry m is, or null.
[[nodiscard]] const koenig_drag_model* koenig_drag_model_of(const model_entry& m) noexcept;
// The derivative source of drag model m under its option values (empty: the defaults).
[[nodiscard]] drag_derivatives koenig_drag_source(const model_entry& m, std::span<const double> options) noexcept;

// Registry entry of the model `koenig_j2_drag` (models.hpp): reads the chief's mean elements (mean_j2_transform),
// options mean_map, derivatives, da_dot, dex_dot, dey_dot, lane inputs da_dot, dex_dot, dey_dot.
extern const model_entry koenig_j2_drag_model;

} // namespace relmc
