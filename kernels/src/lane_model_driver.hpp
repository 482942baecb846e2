// The registry kernel (models.hpp) of a model evaluated lane by lane in scalar Eigen code (koenig_j2, gim_alfriend):
// the per-lane epoch work (mean elements, ROE, inverse maps) is done once per lane and every output time reuses it.
// Private to kernels/src. Each lane goes through the same scalar code whatever the batch, so its bits never depend on
// the batch it is in.
//
// make_epoch(i) -> Epoch for lane i of the batch;  predict(const Epoch&, double t) -> state6.
#pragma once

#include "relmc/kernels/models.hpp"
#include "relmc/kernels/types.hpp"

#include <span>

namespace relmc::lane_model {

// out[(6 k + j) n + i]: component j of lane i at t[k] (models.hpp).
template <class MakeEpoch, class Predict>
void batch_times(const model_batch& in, std::span<const double> t, std::span<double> out, MakeEpoch make_epoch,
                 Predict predict)
{
    const std::size_t n = in.rel0.n;
    for (std::size_t i = 0; i < n; ++i) {
        const auto ep = make_epoch(i);
        for (std::size_t k = 0; k < t.size(); ++k) {
            const state6 s = predict(ep, t[k]);
            for (std::size_t j = 0; j < 6; ++j) out[(6 * k + j) * n + i] = s[static_cast<Eigen::Index>(j)];
        }
    }
}

} // namespace relmc::lane_model
