// Throughput of the numerical truth (relmc/engine/truth.hpp): sample-orbits per second of the default integrator
// (the structure-of-arrays RKN 8(6) of engine/src/truth_nystrom.hpp) beside DOP853 on the same path and the CVODE
// batch and per-sample paths, 1 and 2
// OpenMP threads (propagate_parallel below: one truth_propagator a thread, as the runner), all in one run so that
// the ratios are measured side by side.
//
// Problem: LEO two-body + J2 (egm2008), a Monte Carlo cloud around one nominal chief (a = 6978 km +- 10 km,
// e <= 0.002, i = 51.6 deg +- 0.5 deg, angles spread) with deputies at 100 m .. 10 km; 2 orbits with an output
// every 1/8 orbit. Every integrator runs the tolerances it derives from the default accuracy 1e-9 of the separation
// (truth_options_for), so the ratios are at equal accuracy target; max_rel_err reports what each run achieved.
//
// Counters: sample_orbits/s (wall clock), sample_orbits/cpu_s (per second of process CPU time), steps per orbit of one
// system (per lane for the Runge-Kutta-Nystrom methods: every lane has its own steps; per batch for CVODE), right-hand sides per orbit and
// system, lanes per system, and max_rel_err: the largest position error over all samples and output times, relative to
// the separation, against a reference run of the same cloud with CVODE at rtol 1e-15, chief 3e-16 (near the rounding
// limit), measured once per benchmark outside the timed loop, so that each rate is reported with the accuracy it was
// obtained at.
#include "relmc/engine/truth.hpp"
#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/elements.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

using namespace relmc;

namespace {

// The study path's truth over OpenMP threads, as the runner drives it: samples cut into consecutive batches of
// batch_size lanes (the last may be shorter), each thread owning a truth_propagator and taking batches dynamically;
// out holds all N lanes in input order, out.stats every thread's work.
void propagate_parallel(const constants& c, const force_model& fm, const truth_options& opt, soa_cview chief0_el,
                        soa_cview rel0_H, std::span<const double> t, std::size_t batch_size, int n_threads,
                        truth_batch_result& out, truth_mode mode)
{
    if (rel0_H.n != chief0_el.n) throw std::invalid_argument("truth: chief and relative batches differ in size");
    if (batch_size == 0) throw std::invalid_argument("truth: batch size 0");
    const std::size_t N = chief0_el.n, M = t.size();
    out.resize(N, M);
    std::copy(t.begin(), t.end(), out.t.begin());
    const std::size_t n_batches = (N + batch_size - 1) / batch_size;
    const int threads = n_threads > 0 ? n_threads : omp_get_max_threads();
    const long nb_long = static_cast<long>(n_batches);
    std::exception_ptr error;
    truth_stats total{};

#pragma omp parallel num_threads(threads) default(none)                                                                \
    shared(c, fm, opt, chief0_el, rel0_H, t, batch_size, out, mode, N, M, nb_long, error, total)
    {
        truth_stats mine{};
        std::unique_ptr<truth_propagator> prop;
        try {
            prop = std::make_unique<truth_propagator>(c, fm, opt);
        } catch (...) {
#pragma omp critical(relmc_truth_error)
            if (!error) error = std::current_exception();
        }
        truth_batch_result part;
        std::vector<double> el, rel;
#pragma omp for schedule(dynamic, 1)
        for (long b = 0; b < nb_long; ++b) {
            if (!prop) continue;
            // Exceptions must not leave an iteration of a worksharing loop: caught here, rethrown after the region.
            try {
                const std::size_t i0 = static_cast<std::size_t>(b) * batch_size;
                const std::size_t nb = std::min(batch_size, N - i0);
                el.resize(6 * nb);
                rel.resize(6 * nb);
                for (std::size_t j = 0; j < 6; ++j)
                    for (std::size_t i = 0; i < nb; ++i) {
                        el[j * nb + i] = chief0_el.at(j, i0 + i);
                        rel[j * nb + i] = rel0_H.at(j, i0 + i);
                    }
                prop->propagate({el, nb}, {rel, nb}, t, part, mode);
                for (std::size_t k = 0; k < M; ++k)
                    for (std::size_t j = 0; j < 6; ++j)
                        for (std::size_t i = 0; i < nb; ++i) {
                            const std::size_t src = 6 * nb * k + j * nb + i, dst = 6 * N * k + j * N + i0 + i;
                            out.rel_H[dst] = part.rel_H[src];
                            out.rel_w_H[dst] = part.rel_w_H[src];
                            out.chief_N[dst] = part.chief_N[src];
                            out.rel_N[dst] = part.rel_N[src];
                        }
                for (std::size_t i = 0; i < nb; ++i) {
                    out.status[i0 + i] = part.status[i];
                    out.t_stop[i0 + i] = part.t_stop[i];
                }
                mine += part.stats;
            } catch (...) {
#pragma omp critical(relmc_truth_error)
                if (!error) error = std::current_exception();
            }
        }
#pragma omp critical(relmc_truth_stats)
        total += mine;
    }
    if (error) std::rethrow_exception(error);
    out.stats = total;
}

struct cloud {
    std::vector<double> el, rel, t;
    std::size_t n = 0;
    double orbits = 2.0;
};

cloud make_cloud(std::size_t n)
{
    cloud c;
    c.n = n;
    c.el.resize(6 * n);
    c.rel.resize(6 * n);
    const double a0 = 6.978e6;
    for (std::size_t i = 0; i < n; ++i) {
        const double u = static_cast<double>(i) / static_cast<double>(n);
        const double s1 = std::sin(12.9898 * static_cast<double>(i)), s2 = std::cos(78.233 * static_cast<double>(i));
        const elements ch{a0 + 1.0e4 * s1, 0.001 * (1.0 + s2), (51.6 + 0.5 * s2) * deg, 0.3 * u, 1.0 + s1, two_pi * u};
        set_lane_elements({c.el, n}, i, ch);
        const double sep = 100.0 * std::pow(100.0, u); // 100 m .. 10 km
        const double nn = mean_motion(ch.a, egm2008.mu);
        state6 r;
        r << 0.5 * sep * s1, sep, 0.5 * sep * s2, 0.5 * nn * sep * s2, -nn * sep * s1, nn * sep * s1;
        set_lane6({c.rel, n}, i, r);
    }
    const double T = two_pi / mean_motion(a0, egm2008.mu);
    const int outputs = static_cast<int>(8 * c.orbits);
    for (int k = 0; k <= outputs; ++k) c.t.push_back(c.orbits * T * k / outputs);
    return c;
}

// Largest |rho - rho_ref| / |rho_ref| over samples and output times.
double max_relative_error(const truth_batch_result& x, const truth_batch_result& ref)
{
    double worst = 0.0;
    for (std::size_t k = 1; k < ref.m; ++k)
        for (std::size_t i = 0; i < ref.n; ++i) {
            const state6 a = ref.lane(ref.rel_N, k, i), b = x.lane(x.rel_N, k, i);
            worst = std::max(worst, (a - b).head<3>().norm() / a.head<3>().norm());
        }
    return worst;
}

const truth_batch_result& reference_run(const cloud& c)
{
    static truth_batch_result ref;
    if (ref.n != c.n) {
        // CVODE's options (and its floors, 1e-15 / 1e-16: tolerances of the other integrators would floor the
        // reference at theirs) with the tolerances near the rounding limit.
        truth_options tight = truth_options_for(default_truth_accuracy, truth_integrator::cvode);
        tight.tol.rtol = 1e-15;
        tight.tol.rtol_chief = 3e-16;
        propagate_parallel(egm2008, classic_forces(true, true, false), tight, {c.el, c.n}, {c.rel, c.n}, c.t, 64, 0, ref,
                           truth_mode::batch);
    }
    return ref;
}

// args: batch size, threads, mode (0 batch, 1 per-sample), samples, integrator (truth_integrator: 0 rkn86, 1 dop853,
// 2 cvode)
void bm_truth(benchmark::State& state)
{
    const auto batch = static_cast<std::size_t>(state.range(0));
    const int threads = static_cast<int>(state.range(1));
    const truth_mode mode = state.range(2) == 0 ? truth_mode::batch : truth_mode::per_sample;
    const auto n = static_cast<std::size_t>(state.range(3));
    const auto integrator = static_cast<truth_integrator>(state.range(4));
    state.SetLabel(std::string(to_string(integrator)) + (mode == truth_mode::batch ? " batch" : " per-sample"));
    const cloud c = make_cloud(n);
    const force_model fm = classic_forces(true, true, false);
    const truth_options opt = truth_options_for(default_truth_accuracy, integrator);
    truth_batch_result out;
    long steps = 0, systems = 0, rhs = 0;
    const std::clock_t cpu0 = std::clock();
    for (auto _ : state) {
        propagate_parallel(egm2008, fm, opt, {c.el, n}, {c.rel, n}, c.t, batch, threads, out, mode);
        benchmark::DoNotOptimize(out.rel_H.data());
        steps += out.stats.steps;
        systems += out.stats.systems;
        rhs += out.stats.rhs_evals;
    }
    const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    for (std::size_t i = 0; i < n; ++i)
        if (out.status[i] != truth_status::ok) state.SkipWithError("a sample failed");
    state.counters["sample_orbits/s"] = benchmark::Counter(
        static_cast<double>(n) * c.orbits * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    // The same work per second of the process's CPU time (all threads): comparable on a loaded machine, where the
    // wall-clock rate is not; its ratio to the wall rate is the parallel speed-up actually obtained.
    state.counters["sample_orbits/cpu_s"] =
        static_cast<double>(n) * c.orbits * static_cast<double>(state.iterations()) / std::max(cpu_s, 1e-9);
    state.counters["steps/orbit"] = static_cast<double>(steps) / static_cast<double>(systems) / c.orbits;
    state.counters["rhs/orbit"] = static_cast<double>(rhs) / static_cast<double>(systems) / c.orbits;
    state.counters["lanes/system"] =
        static_cast<double>(n) * static_cast<double>(state.iterations()) / static_cast<double>(systems);
    state.counters["threads"] = threads;
    state.counters["max_rel_err"] = max_relative_error(out, reference_run(c));
}

} // namespace

// CVODE (the reference integrator): per-sample path (B = 1) and batch path.
BENCHMARK(bm_truth)
    ->Args({1, 1, 1, 64, 2})
    ->Args({1, 2, 1, 64, 2})
    ->Args({64, 1, 0, 512, 2})
    ->Args({64, 2, 0, 512, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
// DOP853 on the same structure-of-arrays path: batches of 64 lanes (the study path's) and 16, 1 and 2 threads.
BENCHMARK(bm_truth)
    ->Args({64, 1, 0, 512, 1})
    ->Args({64, 2, 0, 512, 1})
    ->Args({16, 1, 0, 512, 1})
    ->Args({16, 2, 0, 512, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
// RKN 8(6) (the default): batches of 64 lanes (the study path's), 256, and 16 (one integrator chunk: a finer split of
// the 512 samples over the threads; a lane's bits do not depend on its batch) on 1 and 2 threads.
BENCHMARK(bm_truth)
    ->Args({64, 1, 0, 512, 0})
    ->Args({64, 2, 0, 512, 0})
    ->Args({256, 2, 0, 1024, 0})
    ->Args({16, 1, 0, 512, 0})
    ->Args({16, 2, 0, 512, 0})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
