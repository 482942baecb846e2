// Analytic prediction models: batch throughput over 4096 initial conditions x 256 output times, single thread.
// Items = (initial condition, time) evaluations. Errors are reduced in cache (a running max of |rho| per lane stands
// in for the engine's error reduction) so that memory traffic does not dominate.
#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/cw.hpp"
#include "relmc/kernels/elements.hpp"
#include "relmc/kernels/yamanaka_ankersen.hpp"
#include "relmc/kernels/zhang_exact.hpp"
#include "relmc/kernels/zhang_first_order.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace {

using batch_fn = void (*)(const relmc::constants&, relmc::soa_cview, relmc::soa_cview, double, relmc::soa_view);

constexpr std::size_t n_ic = 4096;
constexpr int n_t = 256;

void run(benchmark::State& state, batch_fn fn, double ecc)
{
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> chief(6 * n_ic), rel(6 * n_ic), out(6 * n_ic), err(n_ic, 0.0);
    for (std::size_t i = 0; i < n_ic; ++i) {
        const double a = 7.0e6 + 1.0e5 * (u(rng) + 1.0);
        relmc::set_lane_elements({chief, n_ic}, i, {a, ecc, 1.0, 0.0, 0.0, 3.0 * u(rng)});
        const double n = relmc::mean_motion(a, relmc::egm2008.mu);
        for (int j = 0; j < 3; ++j) rel[j * n_ic + i] = 1.0e3 * u(rng);
        for (int j = 3; j < 6; ++j) rel[j * n_ic + i] = 1.0e3 * n * u(rng);
    }
    const double T = 5800.0;
    for (auto _ : state) {
        for (int k = 0; k < n_t; ++k) {
            fn(relmc::egm2008, {chief, n_ic}, {rel, n_ic}, T * k / n_t, {out, n_ic});
            for (std::size_t i = 0; i < n_ic; ++i) {
                const double d = std::abs(out[i]) + std::abs(out[n_ic + i]) + std::abs(out[2 * n_ic + i]);
                err[i] = std::max(err[i], d);
            }
        }
        benchmark::DoNotOptimize(err.data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n_ic) * n_t);
}

void bm_cw(benchmark::State& s) { run(s, relmc::cw_predict_batch, 0.0); }
void bm_zhang_first_order(benchmark::State& s) { run(s, relmc::zhang_first_order_predict_batch, 0.0); }
void bm_zhang_exact(benchmark::State& s) { run(s, relmc::zhang_exact_predict_batch, 0.0); }
void bm_zhang_exact_extended(benchmark::State& s) { run(s, relmc::zhang_exact_predict_extended_batch, 0.0); }
void bm_yamanaka_ankersen(benchmark::State& s) { run(s, relmc::yamanaka_ankersen_predict_batch, 0.1); }

} // namespace

BENCHMARK(bm_cw)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_zhang_first_order)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_zhang_exact)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_zhang_exact_extended)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_yamanaka_ankersen)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
