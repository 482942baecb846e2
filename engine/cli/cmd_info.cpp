// relmc info FILE: what a result file holds. By default one screen (study, provenance, progress, rules, models,
// time grid, and per rule the samples by status and the best and worst model's error); --datasets lists every
// dataset with its shape, type and units.
#include "case_input.hpp"
#include "commands.hpp"

#include "relmc/engine/results/hdf5_file.hpp"
#include "relmc/engine/results/result_file.hpp"

#include <fmt/core.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <thread>

namespace relmc::cli {

namespace {

// The flags of `relmc info`; each report is one field and one branch of run_info.
struct info_options {
    std::string path;
    bool datasets = false; //!< print the full dataset listing after the summary
    bool verify = false;   //!< read every dataset back and check its checksums
};

// A file HDF5 opens and that carries relmc's schema_version: what fails to read in it is damage (exit 1), not a
// wrong argument (exit 2).
bool is_relmc_file(const std::string& path)
{
    try {
        const h5::file f = h5::open_file_unlocked(path);
        return h5::has_attribute(f.id(), "schema_version");
    } catch (const h5::error&) {
        return false;
    }
}

// Exit 1 with the first damaged dataset verify_result_file names, or `what` when it finds none.
[[noreturn]] void report_damage(const std::string& path, const std::string& what)
{
    std::string why = what;
    try {
        verify_result_file(path);
    } catch (const std::exception& e) {
        why = e.what();
    }
    fmt::print(stderr, "relmc: {}\n", why);
    throw command_exit{1};
}

void run_info(const info_options& o)
{
    // stat follows symlinks; a FIFO, device or socket is refused before anything opens it (a FIFO without a
    // writer would block the open).
    struct stat st {};
    if (::stat(o.path.c_str(), &st) != 0) throw input_error(fmt::format("{}: {}", o.path, std::strerror(errno)));
    if (S_ISDIR(st.st_mode)) throw input_error(fmt::format("{}: is a directory", o.path));
    if (!S_ISREG(st.st_mode))
        throw input_error(
            fmt::format("{}: is not a regular file (a device, pipe or socket is not a result file)", o.path));
    // A run writing the file may be in the middle of a flush: a read that fails then is tried again.
    result_info info;
    for (int attempt = 0;; ++attempt) {
        try {
            info = read_result_info(o.path);
            break;
        } catch (const std::exception& e) {
            if (attempt < 4) {
                std::this_thread::sleep_for(std::chrono::milliseconds(200));
                continue;
            }
            if (is_relmc_file(o.path)) report_damage(o.path, e.what());
            throw input_error(e.what());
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
        } catch (const std::exception& e) { // result_file_error, or h5::error from a dataset HDF5 cannot read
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
    cmd->footer("Exit code 2: not a relmc result file (missing, a directory, a pipe or device, not HDF5, another\n"
                "program's HDF5); exit code 1: a relmc result file that is damaged (what cannot be read is named).\n"
                "Works on a file a run is still writing (read-only, without the writer's lock): it shows the\n"
                "progress of the last chunk the run has flushed.");
    cmd->callback([o] { run_info(*o); });
}

} // namespace relmc::cli
