// Helpers shared by the model tests: random relative states and the batch-equals-scalar check every model has.
#pragma once

#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/elements.hpp"
#include "relmc/kernels/types.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace relmc::test {

// Relative state with positions uniform in [-scale, scale] m and velocities in [-n scale, n scale] m/s.
inline state6 random_rel(std::mt19937_64& rng, double n, double scale)
{
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    state6 r;
    for (int j = 0; j < 3; ++j) r[j] = scale * u(rng);
    for (int j = 3; j < 6; ++j) r[j] = n * scale * u(rng);
    return r;
}

// Every lane of a model's batch form equals its scalar call bit for bit (the engine's results must not depend on
// the batch a sample is evaluated in), for n in {1, 2, 5, 8, 33} lanes, and in place (out aliasing rel0).
// make_chief(rng) draws one chief; relative states are random_rel at rel_scale.
template <class Scalar, class Batch, class ChiefGen>
void expect_batch_equals_scalar(Scalar scalar, Batch batch, const constants& c, ChiefGen make_chief, double rel_scale,
                                double t, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    for (std::size_t n : {1u, 2u, 5u, 8u, 33u}) {
        std::vector<double> chief(6 * n), rel(6 * n), out(6 * n);
        std::vector<elements> ch(n);
        std::vector<state6> r(n);
        for (std::size_t i = 0; i < n; ++i) {
            ch[i] = make_chief(rng);
            r[i] = random_rel(rng, mean_motion(ch[i].a, c.mu), rel_scale);
            set_lane_elements({chief, n}, i, ch[i]);
            set_lane6({rel, n}, i, r[i]);
        }
        batch(c, soa_cview{chief, n}, soa_cview{rel, n}, t, soa_view{out, n});
        for (std::size_t i = 0; i < n; ++i) {
            const state6 s = scalar(c, ch[i], r[i], t);
            for (int j = 0; j < 6; ++j) EXPECT_EQ(out[j * n + i], s[j]) << "n " << n << " lane " << i << " comp " << j;
        }
        batch(c, soa_cview{chief, n}, soa_cview{rel, n}, t, soa_view{rel, n});
        for (std::size_t k = 0; k < 6 * n; ++k) EXPECT_EQ(rel[k], out[k]) << "in place, n " << n;
    }
}

} // namespace relmc::test
