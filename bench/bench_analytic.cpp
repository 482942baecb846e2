// Analytic prediction models: throughput of the scalar and the batch kernel paths, docs/targets.md section 3 ("analytic
// kernels, batch of 4096 initial conditions x 256 times, errors reduced in cache").
//
// Workload, the same for every benchmark: 4096 initial conditions (chief a uniform in [7000, 7200] km,
// eccentricity 0.1, f0 uniform in [-3, 3] rad; relative positions uniform in [-1, 1] km, velocities in [-n, n] km/s),
// each predicted at the 256 times t_k = k T / 256 over one orbit (T = 5800 s): 4096 x 256 = 1048576 evaluations per
// iteration. "Errors reduced in cache": every predicted state is compared with a reference state and the error is
// folded into per-time accumulators (max and sum of squares of |position error| and of |velocity error|), and no
// prediction is ever written to a buffer larger than the cache:
//   - reference: ref(k, l), 8 states per time, lane i compared with ref(k, i mod 8) (98 KB, L2-resident; it stands
//     in for a truth tile held in cache, with the same arithmetic per evaluation);
//   - accumulators: for each time k and slot l = i mod 8, max |dr|^2, sum |dr|^2, max |dv|^2, sum |dv|^2 (64 KB per
//     thread), merged over threads and slots after the timed loop;
//   - batch path (path "batch"): the path studies use (engine/src/evaluate/evaluate.cpp): the initial conditions are
//   cut into
//     batches of B = truth_batch_lanes = 16 lanes (the study's truth batch); each batch is one call of
//     relmc::predict_batch_times at all 256 times into a 6 x 16 x 256 buffer (196 KB, L2-resident, as the study's
//     per-batch prediction buffer), which is then reduced;
//   - scalar path (path "scalar"): relmc::predict(model, ...) per initial condition and time, reduced at once.
// Threads: OpenMP over the batches, or over initial conditions for the scalar path, static
// schedule; each thread owns its accumulators and buffer. evals/s is per wall-clock second of the timed loop (the
// Time/CPU columns are Google Benchmark's, of the main thread).
//
// Every registered model (relmc::model_registry(), so a new model is benchmarked without an edit here) on the same
// workload with chief eccentricity 0.1 (the circular-reference models ignore e; their cost does not depend on it).
// A model with per-lane inputs (the koenig drag models' drag derivatives, models.hpp model_input) gets them as a study
// hands them over, one needs.size() x B block a batch, and runs with its default options (derivatives = gauss: the
// kernel reads the inputs; their computation is the engine's, drag_derivatives.hpp, and is not timed here).
// Names: bm_<model>/<path>/<B>/<threads> (B = 1 for the scalar path); counter evals/s = evaluations per second.
#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr std::size_t n_ic = 4096;
constexpr std::size_t n_t = 256;
constexpr std::size_t ref_lanes = 8;
constexpr double period_s = 5800.0;

// Per-thread accumulators, [time][slot] each.
struct accumulators {
    std::vector<double> pos_max, pos_ss, vel_max, vel_ss;
    accumulators()
        : pos_max(n_t * ref_lanes, 0.0), pos_ss(n_t * ref_lanes, 0.0), vel_max(n_t * ref_lanes, 0.0),
          vel_ss(n_t * ref_lanes, 0.0)
    {
    }
    [[nodiscard]] double sum() const
    {
        double s = 0.0;
        for (std::size_t q = 0; q < pos_max.size(); ++q) s += pos_max[q] + pos_ss[q] + vel_max[q] + vel_ss[q];
        return s;
    }
    void clear()
    {
        std::fill(pos_max.begin(), pos_max.end(), 0.0);
        std::fill(pos_ss.begin(), pos_ss.end(), 0.0);
        std::fill(vel_max.begin(), vel_max.end(), 0.0);
        std::fill(vel_ss.begin(), vel_ss.end(), 0.0);
    }
};

struct workload {
    std::vector<relmc::elements> chief;
    std::vector<relmc::state6> rel;
    //! per-lane model inputs (models.hpp model_input), the drag derivatives of the koenig drag models: input q of
    //! initial condition i at [3 i + q] (da_dot, dex_dot, dey_dot; a model reads the first needs.size())
    std::vector<double> lane_inputs;
    std::vector<double> t;
    std::vector<double> ref; //!< ref[(k * 6 + j) * ref_lanes + l]
};

workload make_workload(double ecc)
{
    workload w;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    w.chief.resize(n_ic);
    w.rel.resize(n_ic);
    for (std::size_t i = 0; i < n_ic; ++i) {
        const double a = 7.0e6 + 1.0e5 * (u(rng) + 1.0);
        w.chief[i] = {a, ecc, 1.0, 0.0, 0.0, 3.0 * u(rng)};
        const double n = relmc::mean_motion(a, relmc::egm2008.mu);
        for (int j = 0; j < 3; ++j) w.rel[i][j] = 1.0e3 * u(rng);
        for (int j = 3; j < 6; ++j) w.rel[i][j] = 1.0e3 * n * u(rng);
    }
    // Drag derivatives of a 0 .. 20 % C_D A / m difference at 350 .. 700 km (drag_derivatives.hpp's gauss): |da_dot|
    // 1e-12 .. 1e-10 / s, the eccentricity ones a tenth of it.
    w.lane_inputs.resize(3 * n_ic);
    for (std::size_t i = 0; i < n_ic; ++i) {
        w.lane_inputs[3 * i] = -5e-11 * (1.0 + u(rng));
        w.lane_inputs[3 * i + 1] = 5e-12 * u(rng);
        w.lane_inputs[3 * i + 2] = 5e-12 * u(rng);
    }
    w.t.resize(n_t);
    for (std::size_t k = 0; k < n_t; ++k) w.t[k] = period_s * static_cast<double>(k) / static_cast<double>(n_t);
    w.ref.resize(n_t * 6 * ref_lanes);
    for (double& r : w.ref) r = 10.0 * u(rng);
    return w;
}

// Fold the states of lanes [0, m) (m a multiple of 8) at time k (component j of lane i at p[j * stride + i]) into
// acc. The accumulators go through local arrays so that the compiler sees no aliasing and vectorizes the 8 slots.
[[gnu::always_inline]] inline void reduce(const double* __restrict p, std::size_t stride, std::size_t m, std::size_t k,
                                          const double* __restrict ref, accumulators& acc)
{
    const double* __restrict rk = ref + k * 6 * ref_lanes;
    double pm[ref_lanes], ps[ref_lanes], vm[ref_lanes], vs[ref_lanes];
    for (std::size_t l = 0; l < ref_lanes; ++l) {
        pm[l] = acc.pos_max[k * ref_lanes + l];
        ps[l] = acc.pos_ss[k * ref_lanes + l];
        vm[l] = acc.vel_max[k * ref_lanes + l];
        vs[l] = acc.vel_ss[k * ref_lanes + l];
    }
    for (std::size_t b = 0; b < m; b += ref_lanes) {
        for (std::size_t l = 0; l < ref_lanes; ++l) {
            const std::size_t i = b + l;
            const double dx = p[i] - rk[l];
            const double dy = p[stride + i] - rk[ref_lanes + l];
            const double dz = p[2 * stride + i] - rk[2 * ref_lanes + l];
            const double dvx = p[3 * stride + i] - rk[3 * ref_lanes + l];
            const double dvy = p[4 * stride + i] - rk[4 * ref_lanes + l];
            const double dvz = p[5 * stride + i] - rk[5 * ref_lanes + l];
            const double dr2 = dx * dx + dy * dy + dz * dz;
            const double dv2 = dvx * dvx + dvy * dvy + dvz * dvz;
            pm[l] = std::max(pm[l], dr2);
            ps[l] += dr2;
            vm[l] = std::max(vm[l], dv2);
            vs[l] += dv2;
        }
    }
    for (std::size_t l = 0; l < ref_lanes; ++l) {
        acc.pos_max[k * ref_lanes + l] = pm[l];
        acc.pos_ss[k * ref_lanes + l] = ps[l];
        acc.vel_max[k * ref_lanes + l] = vm[l];
        acc.vel_ss[k * ref_lanes + l] = vs[l];
    }
}

// Each thread's accumulators, built (first touched) by the thread itself; each thread clears and reads its own in
// the timed region. Built and cleared by the main thread, and summed by it after every call, their cache lines
// moved to its CPU and back each call (docs/performance-bounds.md "Analytic kernels").
std::vector<std::unique_ptr<accumulators>> per_thread_accumulators(int threads)
{
    std::vector<std::unique_ptr<accumulators>> accs(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads) default(none) shared(accs)
    accs[static_cast<std::size_t>(omp_get_thread_num())] = std::make_unique<accumulators>();
    return accs;
}

using wall_clock = std::chrono::steady_clock;

// evals/s over the wall-clock time of the whole timed loop (the time columns are the main thread's CPU time).
void set_counters(benchmark::State& state, wall_clock::time_point t0)
{
    const double wall = std::chrono::duration<double>(wall_clock::now() - t0).count();
    const double evals = static_cast<double>(state.iterations()) * static_cast<double>(n_ic * n_t);
    state.counters["evals/s"] = benchmark::Counter(evals / wall);
}

void run_batch(benchmark::State& state, relmc::model_id model, double ecc, int threads)
{
    constexpr std::size_t B = relmc::truth_batch_lanes;
    const workload w = make_workload(ecc);
    const std::size_t n_batches = n_ic / B;
    // Batch-major storage: batch b's 6 x B chief elements and relative states contiguous.
    std::vector<double> chief(6 * n_ic), rel(6 * n_ic);
    // A model's per-lane inputs as a study hands them over (evaluate_chunk): needs.size() x B a batch.
    const std::size_t q_n = model->needs.size();
    std::vector<double> inputs(q_n * n_ic);
    for (std::size_t b = 0; b < n_batches; ++b)
        for (std::size_t i = 0; i < B; ++i) {
            relmc::set_lane_elements({std::span<double>(chief).subspan(6 * B * b, 6 * B), B}, i, w.chief[b * B + i]);
            relmc::set_lane6({std::span<double>(rel).subspan(6 * B * b, 6 * B), B}, i, w.rel[b * B + i]);
            for (std::size_t q = 0; q < q_n; ++q) inputs[q_n * B * b + q * B + i] = w.lane_inputs[3 * (b * B + i) + q];
        }
    const auto accs = per_thread_accumulators(threads);
    // Each thread's prediction buffer (196 KB), allocated once: allocated in every call it was an mmap and munmap a
    // call and thread.
    std::vector<std::vector<double>> preds(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads) default(none) shared(preds)
    preds[static_cast<std::size_t>(omp_get_thread_num())].assign(6 * B * n_t, 0.0);
    const relmc::constants c = relmc::egm2008;
    const double* ref = w.ref.data();
    const std::span<const double> t(w.t);
    const auto t0 = wall_clock::now();
    for (auto _ : state) {
#pragma omp parallel num_threads(threads) default(none)                                                                \
    shared(accs, preds, chief, rel, inputs, c, ref, t, model, n_batches, q_n)
        {
            accumulators& acc = *accs[static_cast<std::size_t>(omp_get_thread_num())];
            std::vector<double>& pred = preds[static_cast<std::size_t>(omp_get_thread_num())];
            acc.clear();
#pragma omp for schedule(static)
            for (std::size_t b = 0; b < n_batches; ++b) {
                const relmc::soa_cview cv{std::span<const double>(chief).subspan(6 * B * b, 6 * B), B};
                const relmc::soa_cview rv{std::span<const double>(rel).subspan(6 * B * b, 6 * B), B};
                const relmc::soa_cview iv{std::span<const double>(inputs).subspan(q_n * B * b, q_n * B), B};
                relmc::predict_batch_times(*model, c, cv, rv, t, pred, {}, iv);
                for (std::size_t k = 0; k < n_t; ++k) reduce(pred.data() + 6 * B * k, B, B, k, ref, acc);
            }
            benchmark::DoNotOptimize(acc.sum());
        }
    }
    set_counters(state, t0);
}

void run_scalar(benchmark::State& state, relmc::model_id model, double ecc, int threads)
{
    const workload w = make_workload(ecc);
    const auto accs = per_thread_accumulators(threads);
    const relmc::constants c = relmc::egm2008;
    const double* ref = w.ref.data();
    const auto t0 = wall_clock::now();
    for (auto _ : state) {
#pragma omp parallel num_threads(threads) default(none) shared(accs, w, c, ref, model)
        {
            accumulators& acc = *accs[static_cast<std::size_t>(omp_get_thread_num())];
            acc.clear();
            // Lanes in groups of 8 (one per reference slot) so that the reduction is the batch path's.
#pragma omp for schedule(static)
            for (std::size_t g = 0; g < n_ic / ref_lanes; ++g) {
                for (std::size_t k = 0; k < n_t; ++k) {
                    double p[6 * ref_lanes];
                    for (std::size_t l = 0; l < ref_lanes; ++l) {
                        const std::size_t i = g * ref_lanes + l;
                        const relmc::state6 s =
                            relmc::predict(*model, c, w.chief[i], w.rel[i], w.t[k], {},
                                           std::span<const double>(w.lane_inputs).subspan(3 * i, model->needs.size()));
                        for (std::size_t j = 0; j < 6; ++j) p[j * ref_lanes + l] = s[static_cast<Eigen::Index>(j)];
                    }
                    reduce(p, ref_lanes, ref_lanes, k, ref, acc);
                }
            }
            benchmark::DoNotOptimize(acc.sum());
        }
    }
    set_counters(state, t0);
}

void register_all()
{
    constexpr double ecc = 0.1;
    for (const relmc::model_id m : relmc::model_registry()) {
        for (int threads : {1, 2}) {
            const std::string base = "bm_" + std::string(m->name);
            benchmark::RegisterBenchmark((base + "/scalar/1/" + std::to_string(threads)).c_str(),
                                         [m, threads](benchmark::State& s) { run_scalar(s, m, ecc, threads); })
                ->Unit(benchmark::kMillisecond);
            benchmark::RegisterBenchmark(
                (base + "/batch/" + std::to_string(relmc::truth_batch_lanes) + "/" + std::to_string(threads)).c_str(),
                [m, threads](benchmark::State& s) { run_batch(s, m, ecc, threads); })
                ->Unit(benchmark::kMillisecond);
        }
    }
}

} // namespace

int main(int argc, char** argv)
{
    register_all();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
