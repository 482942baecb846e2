// End-to-end study throughput (docs/targets.md section 3 "default study end to end"): studies/default.toml run
// in-process by run_study (relmc/engine/run/runner.hpp) exactly as `relmc run` does it (engine/cli/cmd_run.cpp), at 1
// and 2 OpenMP threads.
//
//  - bm_study_default/<threads>: result_sink writing a temporary HDF5 result file (removed afterwards), the whole of
//    `relmc run` except parsing the study (done once, outside the timing) and printing the summary table;
//  - bm_study_discard/<threads>: the same run with a sink that drops every chunk, to show what the file costs;
//  - bm_study_truth_vs_cvode/2: a run the truth dominates (bench/studies/truth_dominated.toml: the default study's
//    samples over 50 orbits, cw only, no trajectories) with the default truth and again with [truth] integrator =
//    "cvode", one after the other in the same benchmark, result file written each time: counters seconds_default,
//    seconds_cvode and ratio (docs/targets.md: the study path at the truth's speed);
//  - bm_study_truth_share/1: the same study on one thread, and the truth alone on the same samples and rules (each
//    rule's initial states propagated in batches of truth_batch_lanes as evaluate_chunk does, nothing else):
//    counters seconds_study, seconds_truth and outside_truth (the share of the study's time spent outside the truth),
//    and the same from process CPU times (cpu_seconds_study, cpu_seconds_truth, cpu_outside_truth: the figure under
//    load).
//
// Counters: seconds (wall time of one run, run_report::seconds), samples/s (wall clock), threads. CPU time is the
// process's (all threads).
// Each benchmark runs once (Iterations(1)).
//
// The study file is studies/default.toml (bench/studies/truth_dominated.toml for the truth rows) of the source tree,
// or for all of them the file named by the environment variable RELMC_BENCH_STUDY (the ctest smoke run uses a small
// study, bench/studies/smoke_study.toml).
#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/evaluate/trajectory_selection.hpp"
#include "relmc/engine/run/result_sink.hpp"
#include "relmc/engine/run/runner.hpp"
#include "relmc/engine/sampling/sampling.hpp"
#include "relmc/engine/study/study.hpp"
#include "relmc/engine/truth/truth.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <unistd.h>

using namespace relmc;

namespace {

// A sink that keeps nothing (no rows, no statistics): what the run costs without its result file.
class discard_sink final : public chunk_sink {
  public:
    [[nodiscard]] std::vector<bool> completed_chunks(std::uint64_t /*n_chunks*/) override { return {}; }
    void write_chunk(std::uint64_t /*chunk_index*/, chunk_result& chunk) override
    {
        benchmark::DoNotOptimize(chunk.count);
    }
    void finish(bool /*complete*/) override {}
};

// RELMC_BENCH_STUDY, or `fallback` (relative to the source tree).
std::filesystem::path study_path(const char* fallback)
{
    if (const char* p = std::getenv("RELMC_BENCH_STUDY"); p != nullptr && *p != '\0') return p;
    return std::filesystem::path(RELMC_SOURCE_DIR) / fallback;
}

const study& the_study()
{
    static const study st = with_trajectory_selection(parse_study_file(study_path("studies/default.toml")));
    return st;
}

const study& truth_study()
{
    static const study st =
        with_trajectory_selection(parse_study_file(study_path("bench/studies/truth_dominated.toml")));
    return st;
}

std::filesystem::path temporary_result()
{
    return std::filesystem::temp_directory_path() /
           ("relmc_bench_study_" + std::to_string(static_cast<long>(::getpid())) + ".h5");
}

// One run of st into a temporary result file (removed afterwards).
run_report run_to_file(const study& st, int threads)
{
    run_options ro;
    ro.threads = threads;
    ro.progress = false;
    const auto out = temporary_result();
    run_report rep;
    {
        result_sink sink(st, out, ro.chunk_samples, /*force=*/true, /*resume=*/false, threads);
        rep = run_study(st, ro, sink);
    }
    std::error_code ec;
    std::filesystem::remove(out, ec);
    return rep;
}

// The truth of every sample and rule of st on one thread, as evaluate_chunk integrates it (batches of
// truth_batch_lanes lanes, each lane on its own grid), without models, metrics or statistics. [s] wall time.
double truth_alone_seconds(const study& st)
{
    truth_propagator prop(st.consts, study_forces(st), study_truth_options(st));
    std::vector<sample_values> samples(st.total_samples);
    draw_samples(st, 0, samples);
    const auto start = std::chrono::steady_clock::now();
    truth_batch_result tr;
    for (const rule_id rule : st.rules) {
        for (std::size_t b0 = 0; b0 < samples.size(); b0 += truth_batch_lanes) {
            const std::size_t B = std::min<std::size_t>(truth_batch_lanes, samples.size() - b0);
            std::vector<double> chief(6 * B), rel(6 * B), spacecraft(spacecraft_rows * B), t_all;
            for (std::size_t i = 0; i < B; ++i) {
                const sample_values& s = samples[b0 + i];
                set_lane_elements({chief, B}, i, s.chief);
                const spacecraft_pair sc = spacecraft_of(s);
                set_lane6({rel, B}, i,
                          initialize_deputy(rule, st.consts, prop.forces(), s.chief, s.deputy_H, s.velocity, s.rule, sc)
                              .rotating);
                const auto rows = rows_of(sc);
                for (std::size_t q = 0; q < spacecraft_rows; ++q) spacecraft[q * B + i] = rows[q];
                const std::vector<double> t = output_times(st, s);
                t_all.insert(t_all.end(), t.begin(), t.end());
            }
            const soa_cview sc_view = depends_on_spacecraft(prop.forces()) ? soa_cview{spacecraft, B} : soa_cview{};
            prop.propagate({chief, B}, {rel, B}, output_grid{t_all, t_all.size() / B}, tr, truth_mode::batch, sc_view);
            benchmark::DoNotOptimize(tr.rel_H.data());
        }
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void report(benchmark::State& state, const run_report& rep, int threads)
{
    if (rep.interrupted || rep.samples_this_run != rep.samples_total) state.SkipWithError("run incomplete");
    state.counters["seconds"] = rep.seconds;
    state.counters["samples/s"] =
        benchmark::Counter(static_cast<double>(rep.samples_this_run), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["samples"] = static_cast<double>(rep.samples_total);
    state.counters["threads"] = threads;
}

// arg: threads
void bm_study_default(benchmark::State& state)
{
    const int threads = static_cast<int>(state.range(0));
    run_report rep;
    for (auto _ : state) rep = run_to_file(the_study(), threads);
    report(state, rep, threads);
}

// arg: threads
void bm_study_discard(benchmark::State& state)
{
    const study& st = the_study();
    const int threads = static_cast<int>(state.range(0));
    run_options ro;
    ro.threads = threads;
    ro.progress = false;
    run_report rep;
    for (auto _ : state) {
        discard_sink sink;
        rep = run_study(st, ro, sink);
    }
    report(state, rep, threads);
}

// arg: threads. The truth-dominated study with the default truth, then with CVODE.
void bm_study_truth_vs_cvode(benchmark::State& state)
{
    const study& st = truth_study();
    study st_cvode = st;
    st_cvode.truth.integrator = truth_integrator::cvode;
    const int threads = static_cast<int>(state.range(0));
    run_report fast, cvode;
    for (auto _ : state) {
        fast = run_to_file(st, threads);
        cvode = run_to_file(st_cvode, threads);
    }
    report(state, fast, threads);
    if (cvode.interrupted || cvode.samples_this_run != cvode.samples_total) state.SkipWithError("cvode run incomplete");
    state.counters["seconds_default"] = fast.seconds;
    state.counters["seconds_cvode"] = cvode.seconds;
    state.counters["ratio"] = cvode.seconds / fast.seconds;
}

// [s] CPU time of this process so far (all threads).
double process_cpu_seconds()
{
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// arg: threads (1). The truth-dominated study, then its truth alone. outside_truth from wall times; on a shared
// machine a wall time also holds the time other processes had the CPU, so cpu_outside_truth, from the process CPU
// time of each part (one thread: the CPU time is the work), is the figure to read under load.
void bm_study_truth_share(benchmark::State& state)
{
    const study& st = truth_study();
    const int threads = static_cast<int>(state.range(0));
    run_report rep;
    double truth_s = 0, cpu_study = 0, cpu_truth = 0;
    for (auto _ : state) {
        const double c0 = process_cpu_seconds();
        rep = run_to_file(st, threads);
        const double c1 = process_cpu_seconds();
        truth_s = truth_alone_seconds(st);
        cpu_study = c1 - c0;
        cpu_truth = process_cpu_seconds() - c1;
    }
    report(state, rep, threads);
    state.counters["seconds_study"] = rep.seconds;
    state.counters["seconds_truth"] = truth_s;
    state.counters["outside_truth"] = 1.0 - truth_s / rep.seconds;
    state.counters["cpu_seconds_study"] = cpu_study;
    state.counters["cpu_seconds_truth"] = cpu_truth;
    state.counters["cpu_outside_truth"] = 1.0 - cpu_truth / cpu_study;
}

void once_at(benchmark::internal::Benchmark* b, int threads)
{
    b->Arg(threads)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kSecond);
}

// One run at 1 and one at 2 threads, wall time. Process CPU time (all threads): CPU time / (wall time x threads) shows
// how much of the cores the run got on a shared machine.
void at_one_and_two_threads(benchmark::internal::Benchmark* b)
{
    b->Arg(1)->Arg(2)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kSecond);
}

} // namespace

BENCHMARK(bm_study_default)->Apply(at_one_and_two_threads);
// The computation's own scaling, without the file's serial end (finalize: the last checkpoint and the summaries).
BENCHMARK(bm_study_discard)->Apply(at_one_and_two_threads);
BENCHMARK(bm_study_truth_vs_cvode)->Apply([](benchmark::internal::Benchmark* b) { once_at(b, 2); });
BENCHMARK(bm_study_truth_share)->Apply([](benchmark::internal::Benchmark* b) { once_at(b, 1); });

BENCHMARK_MAIN();
