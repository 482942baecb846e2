// Kepler solver: scalar and batch throughput.
#include "relmc/kernels/elements.hpp"

#include <benchmark/benchmark.h>

#include <vector>

static void bm_kepler_batch(benchmark::State& state)
{
    const auto n = static_cast<std::size_t>(state.range(0));
    std::vector<double> M(n), e(n), E(n);
    for (std::size_t i = 0; i < n; ++i) {
        M[i] = 0.001 * static_cast<double>(i);
        e[i] = 0.5;
    }
    for (auto _ : state) {
        relmc::solve_kepler_batch(M, e, E);
        benchmark::DoNotOptimize(E.data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}
BENCHMARK(bm_kepler_batch)->Arg(4096);

BENCHMARK_MAIN();
