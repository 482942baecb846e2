// Batch entry points for models evaluated lane by lane in scalar Eigen code (koenig_j2, gim_alfriend): the per-lane
// epoch work (mean elements, ROE, inverse maps) is done once per lane and every time reuses it. Private to
// kernels/src. Each lane goes through the same scalar code whatever the entry point, so its bits never depend on the
// batch it is in.
//
// MakeEpoch: (const elements& chief0, const state6& rel0_H) -> Epoch;  Predict: (const Epoch&, double t) -> state6.
#pragma once

#include "relmc/kernels/elements.hpp"
#include "relmc/kernels/models.hpp"
#include "relmc/kernels/types.hpp"

#include <algorithm>
#include <array>
#include <span>
#include <vector>

namespace relmc::lane_model {

// One time, out 6 x n (may alias rel0: a lane is read before it is written).
template <class MakeEpoch, class Predict>
void batch(soa_cview chief0, soa_cview rel0, double t, soa_view out, MakeEpoch make_epoch, Predict predict)
{
    for (std::size_t i = 0; i < rel0.n; ++i)
        set_lane6(out, i, predict(make_epoch(lane_elements(chief0, i), lane6(rel0, i)), t));
}

// Many times, out[(6 k + j) n + i].
template <class MakeEpoch, class Predict>
void batch_times(soa_cview chief0, soa_cview rel0, std::span<const double> t, std::span<double> out,
                 MakeEpoch make_epoch, Predict predict)
{
    const std::size_t n = rel0.n;
    for (std::size_t i = 0; i < n; ++i) {
        const auto ep = make_epoch(lane_elements(chief0, i), lane6(rel0, i));
        for (std::size_t k = 0; k < t.size(); ++k) {
            const state6 s = predict(ep, t[k]);
            for (std::size_t j = 0; j < 6; ++j) out[(6 * k + j) * n + i] = s[static_cast<Eigen::Index>(j)];
        }
    }
}

// Many times into a sink, lanes in blocks of prediction_block_lanes (models.hpp predict_batch_reduce).
template <class MakeEpoch, class Predict>
void batch_sink(soa_cview chief0, soa_cview rel0, std::span<const double> t, prediction_sink& sink, std::size_t k0,
                MakeEpoch make_epoch, Predict predict)
{
    constexpr std::size_t w = prediction_block_lanes;
    using epoch = decltype(make_epoch(elements{}, state6{}));
    const std::size_t n = rel0.n;
    std::vector<epoch> ep;
    std::array<double, 6 * w> buf{};
    for (std::size_t i0 = 0; i0 < n; i0 += w) {
        const std::size_t m = std::min(w, n - i0);
        ep.clear();
        for (std::size_t l = 0; l < m; ++l)
            ep.push_back(make_epoch(lane_elements(chief0, i0 + l), lane6(rel0, i0 + l)));
        for (std::size_t k = 0; k < t.size(); ++k) {
            for (std::size_t l = 0; l < m; ++l) {
                const state6 s = predict(ep[l], t[k]);
                for (std::size_t j = 0; j < 6; ++j) buf[j * w + l] = s[static_cast<Eigen::Index>(j)];
            }
            sink.consume(k0 + k, i0, m, buf.data());
        }
    }
}

} // namespace relmc::lane_model
