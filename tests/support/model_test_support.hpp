// Helpers shared by the model tests: random relative states and the batch-equals-scalar check every model has.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include <gtest/gtest.h>

#include <cstring>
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
template <class ChiefGen>
void expect_batch_equals_scalar(const model_entry& m, const constants& c, ChiefGen make_chief, double rel_scale,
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
        predict_batch(m, c, soa_cview{chief, n}, soa_cview{rel, n}, t, soa_view{out, n});
        for (std::size_t i = 0; i < n; ++i) {
            const state6 s = predict(m, c, ch[i], r[i], t);
            for (int j = 0; j < 6; ++j) EXPECT_EQ(out[j * n + i], s[j]) << "n " << n << " lane " << i << " comp " << j;
        }
        predict_batch(m, c, soa_cview{chief, n}, soa_cview{rel, n}, t, soa_view{rel, n});
        for (std::size_t k = 0; k < 6 * n; ++k) EXPECT_EQ(rel[k], out[k]) << "in place, n " << n;
    }
}

// Bits of a double, for identity checks that also hold for NaN.
inline std::uint64_t bits_of(double x)
{
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

// Determinism of the batch forms (the engine's results must not depend on how samples fall into batches): one probe
// lane, placed at every position of batches of lengths 1..19 and 37 (blocks of 16 lanes) (so it falls in vector
// bodies and in padded tails), gets bit for bit the scalar call's result from predict_batch and predict_batch_times,
// at three times.
template <class ChiefGen>
void expect_lane_independent_of_batch(const model_entry& id, const constants& c, ChiefGen make_chief, double rel_scale,
                                      std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    const elements probe_chief = make_chief(rng);
    const state6 probe_rel = random_rel(rng, mean_motion(probe_chief.a, c.mu), rel_scale);
    const std::vector<double> t = {0.0, 1234.5, 17000.25};
    std::vector<state6> want(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) want[k] = predict(id, c, probe_chief, probe_rel, t[k]);
    std::vector<std::size_t> lengths;
    for (std::size_t n = 1; n <= 19; ++n) lengths.push_back(n);
    lengths.push_back(37);
    for (std::size_t n : lengths) {
        for (std::size_t pos = 0; pos < n; ++pos) {
            std::vector<double> chief(6 * n), rel(6 * n), out(6 * n), out_t(6 * n * t.size());
            for (std::size_t i = 0; i < n; ++i) {
                const elements ch = i == pos ? probe_chief : make_chief(rng);
                set_lane_elements({chief, n}, i, ch);
                set_lane6({rel, n}, i, i == pos ? probe_rel : random_rel(rng, mean_motion(ch.a, c.mu), rel_scale));
            }
            predict_batch_times(id, c, soa_cview{chief, n}, soa_cview{rel, n}, t, out_t);
            for (std::size_t k = 0; k < t.size(); ++k) {
                predict_batch(id, c, soa_cview{chief, n}, soa_cview{rel, n}, t[k], soa_view{out, n});
                for (std::size_t j = 0; j < 6; ++j) {
                    const std::uint64_t w = bits_of(want[k][static_cast<Eigen::Index>(j)]);
                    EXPECT_EQ(bits_of(out[j * n + pos]), w) << "batch, n " << n << " pos " << pos << " t " << t[k];
                    EXPECT_EQ(bits_of(out_t[(6 * k + j) * n + pos]), w) << "times, n " << n << " pos " << pos;
                }
            }
        }
    }
}

} // namespace relmc::test
