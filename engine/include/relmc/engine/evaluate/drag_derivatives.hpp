// The per-lane inputs of the prediction models (models.hpp model_input): the drag derivatives of the Koenig,
// Guffanti & D'Amico drag models (koenig_j2_drag.hpp, koenig_j2_drag_eccentric.hpp), formed by the engine because
// they depend on the truth's forces and on the truth itself, which the kernels never see. The model's option
// `derivatives` says which (koenig_j2_drag.hpp); for zero and given the kernel needs nothing from here.
//
// gauss: from the truth's density model and both spacecraft's C_D A / m at t0. For each spacecraft the drag
//   acceleration of the truth (drag.hpp: a = -1/2 B rho |w| w, the truth's atmosphere co-rotating, rho of its density
//   model with the Sun's direction at t0 for Harris-Priester's bulge) along its path over one orbit, the osculating
//   states (osculating_from_mean) of its mean elements at t0 (the model's epoch; with mean_map = 0 the mean elements
//   of its osculating ones) at the anomalies of the mean orbit (near an eccentric orbit's perigee, where drag acts,
//   J2's short-period terms move the altitude by kilometers: the mean ellipse alone is off by 5 % in e_dot at
//   e = 0.08), gives Gauss's variational equations in vector form,
//     a_dot = 2 a^2 (v . f) / mu,  h_dot = r x f,  e_dot = (f x h + v x h_dot) / mu  (e = v x h / mu - r / |r|),
//   and the rates of e_x = e . n, e_y = e . (h_hat x n) in the spacecraft's own node frame (n the node's unit vector,
//   its rate from Omega_dot = (h_x h_dot_y - h_y h_dot_x) / (h_x^2 + h_y^2), and h_hat's rate), time-averaged over one
//   orbit: the trapezoidal rule in the eccentric anomaly at gauss_nodes points, weight 1 - e cos E = dM / dE
//   (spectrally accurate for the smooth exponential density; Harris-Priester's piecewise exponential has kinks at its
//   table heights, where the rule is second order). Against the truth's mean-element drift: a spacecraft's a_dot
//   within 0.03 .. 3 %, a formation's da_dot within 0.3 .. 1.2 % (tests/engine/truth/test_koenig_j2_drag_truth.cpp).
//   Then, with delta a = (a_d - a_c) / a_c (a of Gauss's equation the osculating one of the state),
//     da_dot = (a_dot_d - a_dot_c) / a_c - delta a a_dot_c / a_c,  d(de)/dt = (e_x_dot, e_y_dot)_d - (..)_c,
//   and [dex_dot', dey_dot'] = R(-omega_c) d(de)/dt, the chief's perigee frame of the model's state.
// fit: a least-squares fit to the truth's mean ROE (koenig_roe_of_states: the first-order mean map of both
//   spacecraft's osculating elements, or the osculating ROE with mean_map = 0) at the lane's output times in
//   (0, T], T the chief's osculating period (the study's first orbit): with roe_k the truth's ROE at t_k, the
//   residuals roe_k - Phi_J2(t_k) roe0 (dlambda wrapped to (-pi, pi]) against the model's sensitivity S(t_k) to its
//   drag inputs (its drag columns: 6 x 3, or 6 x 1 for the eccentric model), all six ROE equally weighted, solved by
//   column-pivoting QR. An ideal navigation filter: it has seen the truth's first orbit, so over that orbit the model
//   is as good as its fit; the README calls it optimistic. At least one output time in (0, T] is needed, else NaN.
#pragma once

#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/forces/forces.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"
#include "relmc/kernels/models/koenig_j2_drag.hpp"

#include <array>
#include <span>
#include <vector>

namespace relmc {

// The drag derivatives [da_dot, dex_dot', dey_dot'] of koenig_j2_drag.hpp's state [1/s] (perigee frame).
using drag_rates = std::array<double, 3>;

// Nodes of the orbit average of gauss (header comment).
inline constexpr int gauss_nodes = 360;

// gauss of the header comment for the lane with epoch ep (koenig_epoch_of) and coefficients sc under the truth's
// forces fm (zero without drag).
[[nodiscard]] drag_rates gauss_drag_rates(const constants& c, const force_model& fm, const koenig_epoch& ep,
                                          const spacecraft_pair& sc);

// The time average over one orbit of an ellipse (elements el; f unused) of Gauss's rates of a, e_x, e_y under the
// drag of coefficient b [m^2/kg] (gauss_nodes points): [m/s, 1/s, 1/s].
[[nodiscard]] std::array<double, 3> averaged_drag_element_rates(const constants& c, const force_model& fm,
                                                                const elements& el, double b);

// fit of the header comment for drag model dm and the lane with epoch ep: t the truth's output times in (0, T],
// chief_N and deputy_N the truth's inertial states there. dm.n_inputs values are fitted (the rest are 0); NaN if t
// is empty or a state is not finite.
[[nodiscard]] drag_rates fit_drag_rates(const constants& c, const koenig_drag_model& dm, const koenig_epoch& ep,
                                        std::span<const double> t, std::span<const state6> chief_N,
                                        std::span<const state6> deputy_N);

// What a batch of B lanes offers to the inputs' computation (engine/src/evaluate/evaluate.cpp).
struct lane_input_context {
    const constants& c;
    const force_model& fm;                       //!< the truth's forces
    soa_cview chief0;                            //!< [6 x B] osculating chief elements at epoch
    soa_cview rel0;                              //!< [6 x B] relative states at epoch, osculating convention
    soa_cview spacecraft;                        //!< [spacecraft_rows x B] the lanes' coefficients (or empty)
    const truth_batch_result& truth;             //!< the batch's truth
    std::span<const std::vector<double>> lane_t; //!< [s] lane i's output times (the truth's grid for lane i)
};

// The per-lane inputs model m reads with option values `options` (empty: the defaults): m.needs.size() x B values
// (row q: m.needs[q], lane i at q B + i), or empty when the model reads none under these options (no needs, or a drag
// model with derivatives = zero or given). Throws std::logic_error for a model whose inputs nothing here provides.
[[nodiscard]] std::vector<double> model_lane_inputs(const model_entry& m, std::span<const double> options,
                                                    const lane_input_context& ctx);

// Lane i's values of a model_lane_inputs result for B lanes (empty for an empty one).
[[nodiscard]] std::vector<double> lane_inputs_of(const std::vector<double>& inputs, std::size_t B, std::size_t i);

// One case (relmc propagate): the inputs model m reads for the lane (chief0, rel0 in both conventions, sc) under fm;
// fit propagates the truth over the chief's first orbit at 32 points with truth options topt.
[[nodiscard]] std::vector<double> case_lane_inputs(const model_entry& m, std::span<const double> options,
                                                   const constants& c, const force_model& fm, const elements& chief0,
                                                   const state6& rel0_osculating, const state6& rel0_rotating,
                                                   const spacecraft_pair& sc, const truth_options& topt);

} // namespace relmc
