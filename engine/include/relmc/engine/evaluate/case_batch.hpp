// Many single cases at once: n deputies, each with its chief (one shared or one each), initialized by a rule and
// propagated to output times by one prediction model or by the numerical truth, over the engine's threads. The entry
// point of `relmc init` / `relmc propagate` (n = 1) and of the Python module's relmc.init / relmc.propagate (NumPy
// arrays of n lanes), so that both give a lane the same bits.
//
// Layout. Lane inputs are arrays of n (chiefs: 1 or n); outputs are lane-major, as NumPy's C order of an (n, m, 6)
// array: component j of lane i at output k at states[(i m + k) 6 + j]. Positions in the chief's LVLH frame [m],
// velocities [m/s] in one of two conventions (lvlh.hpp, docs/studies.md "Velocity conventions"):
//  - rotating: d/dt of the LVLH coordinates. The truth's is the frame's true rate under its forces (truth.hpp);
//    a model's is the rate of the frame it declares (models.hpp model_velocity: its osculating two-body frame, or the
//    J2 frame with its roll), as the model predicts it.
//  - inertial: v_D - v_C on LVLH axes (a model's converted through its declared convention, with the rate of its
//    chief advanced on the two-body orbit to t: model_frame_rate).
//
// Bits. Model kernels evaluate every lane through one vector code path, so a lane's prediction does not depend on
// its block (models.hpp); lanes are evaluated in blocks of whole prediction_block_lanes. The truth runs the
// integrator the options name: the Runge-Kutta-Nystrom methods in batches of truth_batch_lanes lanes (a lane's bits
// do not depend on its batch, truth_nystrom.hpp), CVODE one lane a system (its batches share steps, truth.hpp, so a
// lane alone is what relmc propagate computes). Threads never change a bit.
#pragma once

#include "relmc/engine/evaluate/case_values.hpp"
#include "relmc/engine/sampling/sampling.hpp"
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace relmc {

// Outcome of one lane of a propagation, with the codes of the result file's status column (sample_status.hpp): the
// truth's (truth_status), and for a model outside_domain where the registry's outside_domain excludes the lane's chief
// (models.hpp; the states are the model's, NaN where it has none) or not_finite for a state that is not finite
// elsewhere (a limit the model does not declare, e.g. an unbound deputy in zhang_exact).
enum class case_status : std::uint8_t {
    ok = 0,
    impact = 1,         //!< truth: chief or deputy reached the surface (or re-entered under drag); later states NaN
    solver_failure = 2, //!< truth: the integrators failed; later states NaN
    invalid_input = 3,  //!< truth: initial conditions not finite or not an elliptic chief orbit; states NaN
    outside_domain = 5, //!< model: the chief is outside the model's declared domain
    not_finite = 6,     //!< model: some predicted state is not finite, the chief inside the declared domain
};

// The lanes' common inputs.
struct case_setup {
    constants c;
    force_model fm;               //!< the truth's forces, and those that set the LVLH frame's true rate (lvlh.hpp)
    std::vector<elements> chiefs; //!< osculating chief elements at epoch: 1 (every lane's) or one a lane
    std::vector<spacecraft_pair> spacecraft; //!< [m^2/kg] 0 (all zero), 1 (every lane's) or one a lane

    [[nodiscard]] const elements& chief(std::size_t i) const noexcept { return chiefs[chiefs.size() == 1 ? 0 : i]; }
    [[nodiscard]] spacecraft_pair spacecraft_of(std::size_t i) const noexcept
    {
        return spacecraft.empty() ? spacecraft_pair{} : spacecraft[spacecraft.size() == 1 ? 0 : i];
    }
};

// Rule `rule` applied to n given deputies (velocity convention `given`, components the rule solves ignored) with
// parameters p (1 or one a lane): initialize_deputy lane by lane (sampling.hpp). ok[i] is false where the rule has no
// solution (a state that is not finite). out and ok hold n values.
void initialize_cases(const case_setup& s, rule_id rule, std::span<const state6> given, velocity_frame frame,
                      std::span<const rule_params> p, int threads, std::span<initial_relative_state> out,
                      std::span<bool> ok);

// What to propagate with: a model and its option values (declaration order; empty: defaults), or the truth (model
// null) with its options.
struct propagator_choice {
    model_id model = nullptr;
    std::vector<double> options;
    truth_options truth;
};

// The model `name` names (or the truth, "truth") with its options as --option texts (case_values.hpp
// model_options_from_texts), and the truth's options: the integrator `integrator` names ("": rkn86, or dop853 when the
// forces depend on velocity, as in a study: the RKN 8(6) needs far tighter tolerances there), the accuracy and, when
// rtol > 0, the relative tolerance overriding the derived one, each checked against its domain. What relmc propagate
// and relmc.propagate run; input_error naming --model, --option, --integrator, --accuracy or --rtol otherwise.
[[nodiscard]] propagator_choice choose_propagator(const std::string& name, const keyed_texts& options,
                                                  const force_model& fm, double accuracy, const std::string& integrator,
                                                  double rtol);

// Where propagate_cases writes, for n lanes on m outputs (layout above); any span may be empty (not wanted).
struct case_outputs {
    std::span<double> rotating;    //!< [m, m/s] n m 6: rotating-frame rate
    std::span<double> inertial;    //!< [m, m/s] n m 6: inertial difference
    std::span<case_status> status; //!< n
    std::span<double> t_stop;      //!< [s] n: truth only, truth_batch_result::t_stop
};

// Lanes rel0 (n, initialized: the models start from rel0[i].osculating, the truth from rel0[i].rotating) propagated to
// the times of `grid` (shared, or m a lane; checked by the caller: non-decreasing, t >= 0). threads <= 0: all cores.
void propagate_cases(const case_setup& s, std::span<const initial_relative_state> rel0, output_grid grid,
                     const propagator_choice& with, int threads, const case_outputs& out);

} // namespace relmc
