// The run loop of `relmc run`: chunks of samples over OpenMP threads, each thread with its own truth propagator,
// completed chunks handed to a sink (the HDF5 result file) in completion order under one lock, statistics merged
// exactly, progress on stderr, and a clean stop after the current chunks on SIGINT / SIGTERM.
//
// Chunks are fixed by the sample index: chunk j holds samples [j C, min((j + 1) C, N)) with C = chunk_samples
// (a multiple of truth_batch_lanes). A resumed run skips the chunks its sink reports as complete. See
// evaluate.hpp for why results do not depend on threads, chunk size or resumption.
#pragma once

#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/results/result_statistics.hpp"
#include "relmc/engine/results/shard.hpp"
#include "relmc/engine/study/study.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <vector>

namespace relmc {

// Where completed chunks go. Calls come from one thread at a time.
class chunk_sink {
  public:
    virtual ~chunk_sink() = default;
    // Chunks already complete (a resumed run): flags per chunk index, or empty when none.
    [[nodiscard]] virtual std::vector<bool> completed_chunks(std::uint64_t n_chunks) = 0;
    // Called by the thread that computed the chunk, outside the output lock, before write_chunk: work that needs
    // no shared state (result_sink formats the chunk's rows and statistics here), so that what runs under the lock
    // is the writing alone. Calls for different chunks may run concurrently. Default: nothing. The sink may move
    // the chunk's error-vs-time statistics out (they are the largest part of a chunk): after prepare_chunk and
    // write_chunk the chunk's position_vs_time may be empty.
    virtual void prepare_chunk(std::uint64_t /*chunk_index*/, chunk_result& /*chunk*/) {}
    virtual void write_chunk(std::uint64_t chunk_index, chunk_result& chunk) = 0;
    // After the last chunk (also after an interruption: complete = false).
    virtual void finish(bool complete) = 0;
    // Statistics of the per-sample tables over every complete chunk, including those of earlier (resumed) runs:
    // what the sink merged from the chunks it was given (result_statistics.hpp). Default: none.
    [[nodiscard]] virtual result_statistics statistics() const { return {}; }
};

struct run_options {
    int threads = 0;                   //!< [-] OpenMP threads; <= 0: all cores
    std::uint64_t chunk_samples = 256; //!< [-] samples per chunk, rounded up to a multiple of truth_batch_lanes
    bool progress = true;              //!< [-] progress on stderr
    shard_spec shard;                  //!< the chunks to compute (shard.hpp); default: all of them
};

// The chunk size a study runs with (run_options::chunk_samples): the default, or truth_batch_lanes for a study
// with [control], whose samples each run their own control loop (the smallest chunks spread them over the threads).
[[nodiscard]] std::uint64_t study_chunk_samples(const study& st) noexcept;
// A requested chunk size as the runner uses it: rounded up to a multiple of truth_batch_lanes (run_plan).
[[nodiscard]] std::uint64_t rounded_chunk_samples(std::uint64_t requested) noexcept;

struct run_report {
    std::uint64_t samples_total = 0;
    std::uint64_t samples_done = 0; //!< [-] including chunks done by earlier (resumed) runs
    std::uint64_t samples_this_run = 0;
    std::uint64_t chunks_total = 0;
    bool interrupted = false;
    double seconds = 0; //!< [s] wall time of this run
    int threads = 0;
    truth_stats work; //!< integrator work of this run
    //! the sink's statistics of the per-sample tables at the end of the run (chunk_sink::statistics): every
    //! complete chunk, earlier runs' included
    result_statistics statistics;
};

// The stop flag the signal handlers set (install_stop_handlers). A run checks it before each chunk.
[[nodiscard]] std::atomic<bool>& stop_requested() noexcept;
// SIGINT and SIGTERM set stop_requested(); a second signal ends the process at once (exit code 130), removing a
// result file still under construction (output_file.hpp). Completed chunks are already on disk either way.
// Install them before any file work: a signal that arrives while the file is created stops the run before its
// first chunk, with a complete, resumable skeleton.
void install_stop_handlers();

[[nodiscard]] run_report run_study(const study& st, const run_options& opt, chunk_sink& sink);

// The pieces run_study is made of, shared with the MPI run loop (engine/mpi/include/relmc/mpi/mpi_runner.hpp).
//
// What a run is to do: the report as it stands before the first new chunk (statistics of the chunks the sink
// already holds merged in), and the chunks still to compute, in index order (the shard's only).
struct run_plan {
    run_report report;
    std::uint64_t chunk_samples = 0; //!< [-] C, the rounded chunk size
    std::vector<std::uint64_t> todo; //!< chunk indices
    std::uint64_t shard_samples = 0; //!< [-] samples of the shard's chunks (done or not); N for the whole study
};
[[nodiscard]] run_plan plan_run(const study& st, const run_options& opt, chunk_sink& sink);
// Samples [first, first + count) of chunk j of the plan.
[[nodiscard]] std::uint64_t chunk_first_sample(const run_plan& plan, std::uint64_t chunk) noexcept;
[[nodiscard]] std::uint64_t chunk_sample_count(const run_plan& plan, std::uint64_t chunk) noexcept;

// What a completed chunk adds to the run report: its sample count and integrator work (its statistics travel with
// its rows, chunk_data::statistics). Small, so that it can travel with the chunk between MPI ranks.
struct chunk_summary {
    std::uint64_t count = 0; //!< [-] samples
    truth_stats work;
};
[[nodiscard]] chunk_summary summarize_chunk(const chunk_result& chunk);
void add_chunk(run_report& report, const chunk_summary& chunk);
// The end of a run: interrupted unless every chunk of the shard is done; the sink finishes (finalized when the
// whole study is complete) and gives its statistics; seconds since t0.
void finish_run(run_plan& plan, chunk_sink& sink, std::chrono::steady_clock::time_point t0);

// The end-of-run table (from report.statistics): per rule and model, median / p90 / max of the per-sample maximum
// position error, per rule the median drift rates, and with [control] the total delta-v.
[[nodiscard]] std::string summary_table(const study& st, const run_report& report);

} // namespace relmc
