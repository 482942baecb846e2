// The truth's output at one output time, shared by both integrators (truth.cpp's CVODE path and truth_dop853.cpp):
// the chief's and the relative inertial states, and the relative state on the chief's LVLH axes in both velocity
// conventions. One function, so that the two integrators' outputs differ only by their integration error.
#pragma once

#include "relmc/engine/truth.hpp"

namespace relmc {

// Output k of lane `lane` of out from the chief's inertial state chief_N and the deputy-minus-chief state rel_N
// (N axes) at time t [s] under the force model fm. A lane that stopped before t (status not ok, t > t_stop) gets NaN.
void store_truth_output(const constants& c, const force_model& fm, double t, const state6& chief_N, const state6& rel_N,
                        std::size_t k, std::size_t lane, truth_batch_result& out) noexcept;

} // namespace relmc
