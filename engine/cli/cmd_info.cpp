// relmc info FILE: what a result file holds. By default one screen (study, provenance, progress, rules, models,
// time grid, and per rule the samples by status and the best and worst model's error); --datasets lists every
// dataset with its shape, type and units.
#include "case_input.hpp"
#include "commands.hpp"

#include "relmc/engine/result_file.hpp"

#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

namespace relmc::cli {

namespace {

// The flags of `relmc info`; each report is one field and one branch of run_info.
struct info_options {
    std::string path;
    bool datasets = false; //!< print the full dataset listing after the summary
    bool verify = false;   //!< read every dataset back and check its checksums
};

void run_info(const info_options& o)
{
    if (!std::filesystem::exists(o.path)) throw input_error(fmt::format("{}: no such file", o.path));
    if (std::filesystem::is_directory(o.path)) throw input_error(fmt::format("{}: is a directory", o.path));
    // A run writing the file may be in the middle of a flush: a read that fails then is tried again.
    result_info info;
    for (int attempt = 0;; ++attempt) {
        try {
            info = read_result_info(o.path);
            break;
        } catch (const std::exception& e) {
            if (attempt >= 4) throw input_error(e.what());
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
    }
    print_result_summary(info, std::cout);
    if (o.datasets) {
        std::cout << "\ndatasets:\n";
        print_result_datasets(info, std::cout);
    }
    if (o.verify) {
        try {
            verify_result_file(o.path);
        } catch (const result_file_error& e) {
            fmt::print(stderr, "relmc: {}\n", e.what());
            throw command_exit{1};
        }
        fmt::print("verify:    every dataset read back, checksums correct\n");
    }
}

} // namespace

void add_info_command(CLI::App& app)
{
    auto o = std::make_shared<info_options>();
    auto* cmd = app.add_subcommand(
        "info", "Describe a result file: study, status, progress, rules, models and headline errors (one screen)");
    cmd->add_option("FILE", o->path, "Result file (HDF5) written by relmc run")->required();
    cmd->add_flag("--datasets", o->datasets, "Also list every dataset with its shape, type and units");
    cmd->add_flag("--verify", o->verify,
                  "Also read every dataset back and check its checksums; exit 1 naming the first damaged one");
    cmd->footer("Works on a file a run is still writing (read-only, without the writer's lock): it shows the\n"
                "progress of the last chunk the run has flushed.");
    cmd->callback([o] { run_info(*o); });
}

} // namespace relmc::cli
