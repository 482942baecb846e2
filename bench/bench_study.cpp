// End-to-end study throughput (docs/targets.md section 3 "default study end to end"): studies/default.toml run in-process by
// run_study (relmc/engine/runner.hpp) exactly as `relmc run` does it (engine/cli/cmd_run.cpp), at 1 and 2 OpenMP
// threads.
//
//  - bm_study_default/<threads>: result_sink writing a temporary HDF5 result file (removed afterwards), the whole of
//    `relmc run` except parsing the study (done once, outside the timing) and printing the summary table;
//  - bm_study_discard/<threads>: the same run with a sink that drops every chunk, to show what the file costs.
//
// Counters: seconds (wall time of one run, run_report::seconds), samples/s (wall clock), threads. CPU time is the
// process's (all threads).
// Each benchmark runs once (Iterations(1)): a run of the default study takes ~8 s on 2 threads.
//
// The study file is studies/default.toml of the source tree, or the file named by the environment variable
// RELMC_BENCH_STUDY (the ctest smoke run uses a small study, bench/studies/smoke_study.toml).
#include "relmc/engine/result_sink.hpp"
#include "relmc/engine/runner.hpp"
#include "relmc/engine/study.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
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

std::filesystem::path study_path()
{
    if (const char* p = std::getenv("RELMC_BENCH_STUDY"); p != nullptr && *p != '\0') return p;
    return std::filesystem::path(RELMC_SOURCE_DIR) / "studies" / "default.toml";
}

const study& the_study()
{
    static const study st = parse_study_file(study_path());
    return st;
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
    const study& st = the_study();
    const int threads = static_cast<int>(state.range(0));
    run_options ro;
    ro.threads = threads;
    ro.progress = false;
    const auto out = std::filesystem::temp_directory_path() /
                     ("relmc_bench_study_" + std::to_string(static_cast<long>(::getpid())) + ".h5");
    run_report rep;
    for (auto _ : state) {
        result_sink sink(st, out, ro.chunk_samples, /*force=*/true, /*resume=*/false, threads);
        rep = run_study(st, ro, sink);
    }
    std::error_code ec;
    std::filesystem::remove(out, ec);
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

BENCHMARK_MAIN();
