// A deputy's initial relative state after its initialization rule, in each velocity convention: the rule applied in
// the chief's LVLH frame at epoch with the frame's true rate under the truth's forces (lvlh.hpp). What a study's
// samples (engine/sampling), relmc init / propagate and the Python module start every model and the truth from.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"
#include "relmc/kernels/elements/lvlh.hpp"

namespace relmc {

// A deputy's initial relative state after its rule, in each velocity convention (lvlh.hpp).
struct initial_relative_state {
    state6 osculating; //!< [m, m/s] the rule's result: the models' input (osculating two-body frame rate)
    state6 rotating;   //!< [m, m/s] the same deputy with the true rotating-frame rate: the truth's input, rel0_H
    state6 inertial;   //!< [m, m/s] the same deputy, inertial-difference velocity: rel0_w_H
};

// Rule `rule` applied to the deputy deputy_H (velocity convention `given`) of a chief at epoch moving under the
// forces fm: deputy_H converted to the osculating convention the rule kernels take, the rule, and its result in
// the three conventions, all through the chief's LVLH frame at t = 0 with its true rate. The inertial velocity of
// the rule's result (e.g. the inertial difference a J2 rule solves for) is therefore what the truth integrates, to
// rounding. sc: the spacecraft coefficients (the chief's enter the frame's roll under drag and srp).
[[nodiscard]] initial_relative_state initialize_deputy(rule_id rule, const constants& c, const force_model& fm,
                                                       const elements& chief, const state6& deputy_H,
                                                       velocity_frame given, const rule_params& p,
                                                       const spacecraft_pair& sc = {});
// Its two parts, for many deputies of one chief (engine/include/relmc/engine/evaluate/case_batch.hpp): the true rate
// omega_HN_H [rad/s] of the chief's LVLH frame at epoch under fm, and the rule in that frame (the same bits as
// initialize_deputy).
[[nodiscard]] vec3 initial_frame_rate(const constants& c, const force_model& fm, const elements& chief,
                                      const spacecraft_pair& sc = {});
[[nodiscard]] initial_relative_state initialize_deputy_in_frame(rule_id rule, const constants& c, const elements& chief,
                                                                const state6& deputy_H, velocity_frame given,
                                                                const rule_params& p, const vec3& omega_HN_H);

} // namespace relmc
