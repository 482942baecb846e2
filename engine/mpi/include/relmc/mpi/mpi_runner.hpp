// `mpirun -np N relmc run STUDY`: one study over N MPI ranks, one result file, the same bits as one process.
//
// Rank 0 is the writer: it owns the result file (result_sink), hands out chunk indices one at a time on request
// (dynamic load balancing: truth cost varies per sample), receives each finished chunk as a message (chunk_wire.hpp:
// rows and statistics, already in file form, its HDF5 chunks already compressed by the rank that computed it) and
// stores it; it also computes chunks with its own OpenMP threads. Ranks 1..N-1 compute chunks with their OpenMP
// threads, each thread holding one granted chunk in reserve so that it never waits for rank 0's answer. On every rank
// the main thread does all MPI calls (MPI_THREAD_FUNNELED) and the compute threads run in a thread of their own, so
// a request is answered while the rank computes. Waits poll with sleeps instead of spinning in MPI (ranks share
// cores with compute threads), woken at once by the rank's own threads.
//
// Bits. A chunk's results depend on (study, chunk index) only (evaluate.hpp), rows go to fixed positions and the
// statistics merge exactly, so which rank computed which chunk, and in which order they arrive, never shows in the
// file.
//
// Stopping. SIGINT / SIGTERM on any rank set its stop flag (runner.hpp); a compute rank tells rank 0, which stops
// granting and tells every compute rank to stop (their reserved chunks are not started); chunks in progress are
// finished and written, then every rank ends with exit code 130 and the file is a
// valid, resumable one (`--resume`, with any rank count or none). A rank that dies (kill -9): Open MPI ends the whole
// job; the writer's file is then in its last flushed state, which is resumable by the file's design (result_file.hpp:
// rows flushed before they are marked, checkpoints of the merged statistics), and resume recomputes what is missing.
#pragma once

#include "relmc/engine/run/result_sink.hpp"
#include "relmc/engine/run/runner.hpp"

#include <string>

namespace relmc::mpi {

// True when the process was started by an MPI launcher (mpirun / mpiexec / srun set these variables).
[[nodiscard]] bool launched_by_mpi() noexcept;
// "MPI 3.1: Open MPI v4.1.4, ..." (first line of MPI_Get_library_version), for `relmc --version`.
[[nodiscard]] std::string library_description();

// MPI for the lifetime of the object when launched_by_mpi(), nothing otherwise (rank 0 of 1).
class session {
  public:
    session();
    ~session();
    session(const session&) = delete;
    session& operator=(const session&) = delete;
    [[nodiscard]] int rank() const noexcept { return rank_; }
    [[nodiscard]] int size() const noexcept { return size_; }
    [[nodiscard]] bool parallel() const noexcept { return size_ > 1; }

  private:
    bool initialized_ = false;
    int rank_ = 0, size_ = 1;
};

// Rank 0, until the run starts: if it is destroyed before run_writer_rank took over (the set-up threw: a bad study,
// an existing output, ...), it tells the compute ranks to end with `exit code` 2 (the writer reports the error).
class setup_guard {
  public:
    explicit setup_guard(const session& s) : session_(s) {}
    ~setup_guard();
    setup_guard(const setup_guard&) = delete;
    setup_guard& operator=(const setup_guard&) = delete;
    void release() noexcept { released_ = true; }

  private:
    const session& session_;
    bool released_ = false;
};

// What the writer rank measured: the throughput one writer sustains, which bounds the ranks it can feed.
struct writer_stats {
    int ranks = 0;
    std::uint64_t chunks = 0;        //!< [-] chunks appended in this run
    std::uint64_t rows = 0;          //!< [-] table rows appended (/samples, every truth and model table, control)
    std::uint64_t remote_chunks = 0; //!< [-] of which computed by other ranks
    double write_seconds = 0;        //!< [s] wall time in unpacking and appending
    double seconds = 0;              //!< [s] wall time of the run loop
};

// Rank 0: runs the study over every rank, writing through `sink` (created or resumed by the caller).
[[nodiscard]] run_report run_writer_rank(const session& s, setup_guard& guard, const study& st, const run_options& opt,
                                         result_sink& sink, writer_stats& stats);
// Ranks > 0: computes the chunks rank 0 grants; returns the exit code of the run (0, 130 interrupted, 1 failed,
// 2 rank 0's set-up failed).
[[nodiscard]] int run_compute_rank(const session& s, int threads);

} // namespace relmc::mpi
