// Kepler solver and the vector sin/cos of the batch kernels: scalar and batch throughput, side by side.
//
// bm_kepler_scalar: solve_kepler per element; bm_kepler_batch: solve_kepler_batch (16-lane blocks, vector_math.hpp).
// bm_sincos: the kernels' own sin+cos of 16 lanes (vector_math.hpp sincos); bm_sincos_libmvec: glibc libmvec's
// _ZGVeN8v_sin and _ZGVeN8v_cos on the same 16 lanes (two calls per 8-lane half): the library alternative it replaces.
// Items = elements (anomalies) processed.
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/vector_math.hpp"

#include <benchmark/benchmark.h>

#include <vector>

namespace {

std::vector<double> anomalies(std::size_t n)
{
    std::vector<double> M(n);
    for (std::size_t i = 0; i < n; ++i) M[i] = 0.001 * static_cast<double>(i) - 2.0;
    return M;
}

void bm_kepler_scalar(benchmark::State& state)
{
    const auto n = static_cast<std::size_t>(state.range(0));
    const std::vector<double> M = anomalies(n);
    std::vector<double> E(n);
    for (auto _ : state) {
        for (std::size_t i = 0; i < n; ++i) E[i] = relmc::solve_kepler(M[i], 0.5);
        benchmark::DoNotOptimize(E.data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}

void bm_kepler_batch(benchmark::State& state)
{
    const auto n = static_cast<std::size_t>(state.range(0));
    const std::vector<double> M = anomalies(n);
    const std::vector<double> e(n, 0.5);
    std::vector<double> E(n);
    for (auto _ : state) {
        relmc::solve_kepler_batch(M, e, E);
        benchmark::DoNotOptimize(E.data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}

template <class F> void sincos_loop(benchmark::State& state, F f)
{
    const auto n = static_cast<std::size_t>(state.range(0));
    const std::vector<double> x = anomalies(n);
    std::vector<double> out(n);
    constexpr std::size_t w = relmc::simd::width;
    for (auto _ : state) {
        for (std::size_t i0 = 0; i0 + w <= n; i0 += w) {
            const relmc::simd::vd v = relmc::simd::load(x.data() + i0, w);
            relmc::simd::store(out.data() + i0, f(v), w);
        }
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}

void bm_sincos(benchmark::State& state)
{
    sincos_loop(state, [](relmc::simd::vd v) {
        const relmc::simd::sincos_result sc = relmc::simd::sincos(v);
        return sc.s + sc.c;
    });
}

#if defined(__AVX512F__)
extern "C" {
relmc::simd::v8df _ZGVeN8v_sin(relmc::simd::v8df);
relmc::simd::v8df _ZGVeN8v_cos(relmc::simd::v8df);
}
void bm_sincos_libmvec(benchmark::State& state)
{
    sincos_loop(state, [](relmc::simd::vd v) {
        return relmc::simd::by_halves(_ZGVeN8v_sin, v) + relmc::simd::by_halves(_ZGVeN8v_cos, v);
    });
}
BENCHMARK(bm_sincos_libmvec)->Arg(4096);
#endif

} // namespace

BENCHMARK(bm_kepler_scalar)->Arg(4096);
BENCHMARK(bm_kepler_batch)->Arg(4096);
BENCHMARK(bm_sincos)->Arg(4096);

BENCHMARK_MAIN();
