// The drift metrics (drift_metrics.hpp: Hou et al. 2012 eqs (34)-(35)) of every lane of a truth batch, from its
// outputs. The element differences of the whole batch are computed at once, output by output, in vector lanes
// (element_differences_batch: a lane's bits do not depend on the batch it is in), at every output of the first and
// the last complete revolution (the two averages the metrics are made of) and at a stride between them, which keeps
// the bits of the every-output chain (truth_drift.cpp, tests/engine/truth/test_truth_drift.cpp).
#pragma once

#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/metrics/drift_metrics.hpp"

#include <span>
#include <vector>

namespace relmc {

// Every metric NaN (a sample whose truth is not valid).
[[nodiscard]] drift_metrics nan_drift() noexcept;

// Lane i of tr on its grid lane_t[i] (tr's output k at lane_t[i][k]) with revolution length periods[i] [s]; lanes
// with valid[i] false get nan_drift().
[[nodiscard]] std::vector<drift_metrics> truth_drift(const constants& c, const truth_batch_result& tr,
                                                     std::span<const std::vector<double>> lane_t,
                                                     std::span<const double> periods, std::span<const bool> valid);

} // namespace relmc
