// relmc run: a whole study, written to one HDF5 file, with a summary table at the end.
#include "case_input.hpp"
#include "commands.hpp"

#include "relmc/engine/output_file.hpp"
#include "relmc/engine/result_sink.hpp"
#include "relmc/engine/run_estimate.hpp"
#include "relmc/engine/runner.hpp"
#include "relmc/engine/study.hpp"

#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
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
};

} // namespace

void add_run_command(CLI::App& app)
{
    auto o = std::make_shared<run_cli_options>();
    auto* cmd =
        app.add_subcommand("run", "Run a study: sample, initialize, propagate truth, compare every model, write HDF5");
    cmd->add_option("STUDY", o->study_path, "Study file (TOML); docs/studies.md documents every key")->required();
    cmd->add_option("--output", o->output, "Result file (default: the study's [output] path)");
    cmd->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
    cmd->add_flag("--force", o->force, "Overwrite an existing result file");
    cmd->add_flag("--resume", o->resume,
                  "Finish an interrupted run: keep its completed chunks, compute the rest (same study file)");
    cmd->add_flag("--quiet", o->quiet, "No progress on stderr");
    cmd->footer(
        "Ctrl-C or SIGTERM stops after the chunks in progress and leaves a valid file holding every\n"
        "completed chunk (exit code 130); `relmc run STUDY --resume` completes it. A second Ctrl-C stops at once.\n"
        "Results do not depend on --threads: samples, batches and statistics are fixed by the study.");
    cmd->callback([o] {
        // Before any file work: a Ctrl-C from now on stops cleanly (runner.hpp).
        install_stop_handlers();
        if (o->force && o->resume) throw input_error("--force and --resume exclude each other");
        const study st = parse_study_file(o->study_path);
        const std::filesystem::path out =
            o->output.empty() ? std::filesystem::path(st.output.path) : std::filesystem::path(o->output);
        run_options ro;
        ro.threads = o->threads;
        ro.progress = !o->quiet;
        // Controlled samples each run their own control loop: the smallest chunks spread them over the threads.
        if (st.control.enabled) ro.chunk_samples = truth_batch_lanes;
        output_lock lock;
        std::uint64_t existing_bytes = 0;
        try {
            check_output_path(out, o->resume);
            const run_estimate est = estimate_run(st, ro.threads, ro.chunk_samples, out);
            std::error_code ec;
            if (o->resume) existing_bytes = std::filesystem::file_size(out, ec);
            if (!o->quiet) fmt::print(stderr, "relmc: {}\n", describe(est));
            if (const std::string why = refusal(est, st, existing_bytes); !why.empty())
                throw input_error(fmt::format("{}: {}", o->study_path, why));
            // The lock first: nothing below touches an existing file without it.
            lock = output_lock::acquire(out);
            if (!o->resume && !o->force && std::filesystem::exists(out))
                throw input_error(
                    fmt::format("{}: exists; use --force to overwrite it or --resume to finish it", out.string()));
        } catch (const output_error& e) {
            throw input_error(e.what());
        }
        std::unique_ptr<result_sink> sink;
        try {
            sink = std::make_unique<result_sink>(st, out, ro.chunk_samples, o->force, o->resume);
        } catch (const result_file_error& e) {
            throw input_error(e.what());
        } catch (const output_error& e) {
            throw input_error(e.what());
        }
        const run_report rep = run_study(st, ro, *sink);
        sink.reset();
        lock.release();
        fmt::print("{}", summary_table(st, rep));
        if (rep.interrupted) {
            fmt::print(stderr, "relmc: interrupted: {} of {} samples are in {}; finish with: relmc run {} --resume{}\n",
                       rep.samples_done, rep.samples_total, out.string(), o->study_path,
                       o->output.empty() ? "" : " --output " + o->output);
            throw command_exit{130};
        }
        fmt::print("\nwrote {}\n", out.string());
    });
}

} // namespace relmc::cli
