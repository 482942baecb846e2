// relmc run: a whole study, written to one HDF5 file, with a summary table at the end.
#include "case_input.hpp"
#include "commands.hpp"

#include "relmc/engine/evaluate/case_values.hpp"
#include "relmc/engine/evaluate/trajectory_selection.hpp"
#include "relmc/engine/results/hdf5_file.hpp"
#include "relmc/engine/results/output_file.hpp"
#include "relmc/engine/results/shard.hpp"
#include "relmc/engine/run/result_merge.hpp"
#include "relmc/engine/run/result_sink.hpp"
#include "relmc/engine/run/run_estimate.hpp"
#include "relmc/engine/run/runner.hpp"
#include "relmc/engine/run/study_run.hpp"
#include "relmc/engine/study/study.hpp"

#if RELMC_HAVE_MPI
#include "relmc/mpi/mpi_runner.hpp"
#endif

#include <fmt/core.h>
#include <omp.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string_view>
#include <thread>

namespace relmc::cli {

namespace {

struct run_cli_options {
    std::string study_path;
    std::string output;
    int threads = 0;
    bool force = false;
    bool resume = false;
    bool quiet = false;
    bool other_build = false;
    std::string shard;
};

// The shard to compute (--shard K/N).
shard_spec shard_option(const run_cli_options& o)
{
    shard_spec s;
    if (!o.shard.empty()) {
        try {
            s = parse_shard_spec(o.shard);
        } catch (const std::invalid_argument& e) {
            throw input_error(e.what());
        }
    }
    return s;
}

#if RELMC_HAVE_MPI
// The end of the writer rank's run: what one writer sustained (docs/cluster.md, capacity plan).
void print_writer_stats(const mpi::writer_stats& w)
{
    fmt::print(
        stderr,
        "relmc: MPI: {} ranks; the writer (rank 0) appended {} chunks ({} from other ranks), {} rows in {:.3f} s "
        "of {:.3f} s ({:.0f} rows/s while writing, {:.1f} % busy)\n",
        w.ranks, w.chunks, w.remote_chunks, w.rows, w.write_seconds, w.seconds,
        w.write_seconds > 0 ? static_cast<double>(w.rows) / w.write_seconds : 0.0,
        w.seconds > 0 ? 100.0 * w.write_seconds / w.seconds : 0.0);
}
#endif

// The flags' combinations that cannot run, before the study is read.
void check_run_flags(const run_cli_options& o, const CLI::Option* output_flag, const CLI::Option* shard_flag)
{
    if (o.force && o.resume) throw input_error("--force and --resume exclude each other");
    if (output_flag->count() > 0 && o.output.empty()) throw input_error("--output: the path is empty");
    if (shard_flag->count() > 0 && o.shard.empty()) throw input_error("--shard: empty; expected K/N, e.g. 0/8");
}

run_options run_options_of(const run_cli_options& o, const study& st)
{
    run_options ro;
    ro.shard = shard_option(o);
    ro.threads = o.threads;
    ro.progress = !o.quiet;
    ro.chunk_samples = study_chunk_samples(st);
    return ro;
}

study_output_request output_request_of(const run_cli_options& o, const std::filesystem::path& out,
                                       const shard_spec& shard)
{
    study_output_request req;
    req.out = out;
    req.study_label = o.study_path;
    req.force = o.force;
    req.resume = o.resume;
    req.other_build = o.other_build;
    req.shard = shard;
    if (!o.quiet) req.on_estimate = [](const std::string& e) { fmt::print(stderr, "relmc: {}\n", e); };
    return req;
}

// The summary table and where the results went (exit code 130 and the command that finishes the run when it was
// interrupted).
void report_run_end(const run_cli_options& o, const study& st, const run_options& ro, const run_report& rep,
                    const std::filesystem::path& out)
{
    fmt::print("{}", summary_table(st, rep));
    if (rep.interrupted) {
        fmt::print(stderr, "relmc: interrupted: {} of {} samples are in {}; finish with: relmc run {} --resume{}\n",
                   rep.samples_done, rep.samples_total, out.string(), o.study_path,
                   (o.output.empty() ? "" : " --output " + o.output) +
                       (ro.shard.whole() ? "" : " --shard " + to_string(ro.shard)));
        throw command_exit{130};
    }
    if (!ro.shard.whole())
        fmt::print("\nwrote shard {} to {}; join the parts with: relmc merge PART... --output FILE\n",
                   to_string(ro.shard), out.string());
    else
        fmt::print("\nwrote {}\n", out.string());
}

} // namespace

void add_run_command(CLI::App& app)
{
    auto o = std::make_shared<run_cli_options>();
    auto* cmd =
        app.add_subcommand("run", "Run a study: sample, initialize, propagate truth, compare every model, write HDF5");
    cmd->add_option("STUDY", o->study_path, "Study file (TOML); docs/studies.md documents every key")->required();
    CLI::Option* output_flag =
        cmd->add_option("--output", o->output, "Result file (default: the study's [output] path)");
    cmd->add_option("--threads", o->threads,
                    fmt::format("Worker threads, at most {} (default: all cores)", max_threads))
        ->check(CLI::Validator(threads_violation, fmt::format("[0, {}]", max_threads)));
    cmd->add_flag("--force", o->force, "Overwrite an existing result file");
    cmd->add_flag("--resume", o->resume,
                  "Finish an interrupted run: keep its completed chunks, compute the rest (same study file); "
                  "a file whose run is already complete is left as it is (exit code 0)");
    cmd->add_flag("--quiet", o->quiet, "No progress on stderr");
    cmd->add_flag("--force-build-mismatch", o->other_build,
                  "With --resume: continue a file started by another build of relmc (compiler, flags, RELMC_ARCH,\n"
                  "sanitizer: relmc --version); the finished file then need not match any one build's run");
    CLI::Option* shard_flag =
        cmd->add_option("--shard", o->shard,
                        "Compute only shard K of N (chunks j with j mod N = K, 0 <= K < N) into a part file for "
                        "`relmc merge` (job arrays; docs/cluster.md)");
    cmd->footer(
        "Ctrl-C or SIGTERM stops after the chunks in progress and leaves a valid file holding every\n"
        "completed chunk (exit code 130); `relmc run STUDY --resume` completes it. A second Ctrl-C stops at once.\n"
        "Results do not depend on --threads: samples, batches and statistics are fixed by the study.\n"
        "Under mpirun (relmc built with MPI: relmc --version) the chunks are spread over the ranks, rank 0\n"
        "writes the file, and the bits are those of one process; docs/cluster.md.");
    cmd->callback([o, output_flag, shard_flag] {
        // Before any file work: a Ctrl-C from now on stops cleanly (runner.hpp).
        install_stop_handlers();
#if RELMC_HAVE_MPI
        const mpi::session mpi_session; // MPI_Init when started by mpirun / srun; nothing otherwise
        if (mpi_session.rank() > 0) {
            if (const int code = mpi::run_compute_rank(mpi_session, o->threads); code != 0) throw command_exit{code};
            return;
        }
        mpi::setup_guard mpi_setup(mpi_session); // a set-up error below ends the compute ranks too
#else
        if (const char* n = std::getenv("OMPI_COMM_WORLD_SIZE"); n != nullptr && std::string(n) != "1")
            throw input_error("this relmc is built without MPI (relmc --version), so under mpirun every rank would run "
                              "the whole study; rebuild with MPI (Debian 12: libopenmpi-dev) or run it once");
#endif
        check_run_flags(*o, output_flag, shard_flag);
        const study st = with_trajectory_selection(parse_study_file(o->study_path));
        if (stop_requested()) { // a signal while the study was read: nothing is written yet
            fmt::print(stderr, "relmc: stopped before the run started; nothing was written\n");
            throw command_exit{130};
        }
        const std::filesystem::path out =
            o->output.empty() ? std::filesystem::path(st.output.path) : std::filesystem::path(o->output);
        const run_options ro = run_options_of(*o, st);
        study_output so = prepare_study_output(st, ro, output_request_of(*o, out, ro.shard));
        if (!so.complete.empty()) {
            fmt::print(stderr, "relmc: {} (relmc info {} shows it)\n", so.complete, out.string());
            throw command_exit{0};
        }
        std::unique_ptr<result_sink>& sink = so.sink;
#if RELMC_HAVE_MPI
        mpi::writer_stats wstats;
        const run_report rep = mpi_session.parallel()
                                   ? mpi::run_writer_rank(mpi_session, mpi_setup, st, ro, *sink, wstats)
                                   : run_study(st, ro, *sink);
        if (mpi_session.parallel() && !o->quiet) print_writer_stats(wstats);
#else
        const run_report rep = run_study(st, ro, *sink);
#endif
        sink.reset();
        so.lock.release();
        report_run_end(*o, st, ro, rep, out);
    });
}

} // namespace relmc::cli
