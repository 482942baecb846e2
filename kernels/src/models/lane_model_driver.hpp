// The registry kernel (models.hpp) of a model whose epoch work is scalar code once per lane and whose per-time work is
// vector code over blocks of simd::width lanes (koenig_j2 and its drag variants, gim_alfriend). Private to
// kernels/src.
//
//   make_lane(i) -> Lane: the epoch work of lane i of the batch (scalar);
//   make_block(const Lane* p) -> Block: the block of the lanes p[0 .. simd::width) (a block's lanes past the batch's
//       end are copies of its first lane, as simd::load pads);
//   predict(const Block&, double t, vd (&out)[6]): the block's states at t.
// A lane's epoch goes through the same scalar code and its per-time work through the same vector code whatever the
// batch, so its bits never depend on the batch it is in or on its position there.
#pragma once

#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/vector_math.hpp"

#include <algorithm>
#include <span>

namespace relmc::lane_model {

// out[(6 k + j) n + i]: component j of lane i at t[k] (models.hpp). A block reads all its lanes before it writes, so
// out may alias in.rel0 for one time (predict_batch).
template <class MakeLane, class MakeBlock, class Predict>
void batch_blocks(const model_batch& in, std::span<const double> t, std::span<double> out, MakeLane make_lane,
                  MakeBlock make_block, Predict predict)
{
    using lane_t = decltype(make_lane(std::size_t{0}));
    const std::size_t n = in.rel0.n;
    for (std::size_t i0 = 0; i0 < n; i0 += simd::width) {
        const std::size_t m = std::min(simd::width, n - i0);
        lane_t lanes[simd::width];
        for (std::size_t l = 0; l < simd::width; ++l) lanes[l] = l < m ? make_lane(i0 + l) : lanes[0];
        const auto block = make_block(static_cast<const lane_t*>(lanes));
        const simd::block_out o{out.data() + i0, n, 6 * n, m};
        for (std::size_t k = 0; k < t.size(); ++k) {
            simd::vd s[6];
            predict(block, t[k], s);
            o.put(k, s);
        }
    }
}

} // namespace relmc::lane_model
