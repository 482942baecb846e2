// relmc info FILE: what a result file holds. By default one screen (study, provenance, progress, rules, models,
// time grid, and per rule the samples by status and the best and worst model's error); --datasets lists every
// dataset with its shape, type and units.
#include "case_input.hpp"
#include "commands.hpp"

#include "relmc/engine/result_file.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace relmc::cli {

namespace {

// The flags of `relmc info`; each report is one field and one branch of run_info.
struct info_options {
    std::string path;
    bool datasets = false; //!< print the full dataset listing after the summary
};

void run_info(const info_options& o)
{
    if (!std::filesystem::exists(o.path)) throw input_error(fmt::format("{}: no such file", o.path));
    result_info info;
    try {
        info = read_result_info(o.path);
    } catch (const result_file_error& e) {
        throw input_error(e.what());
    }
    print_result_summary(info, std::cout);
    if (o.datasets) {
        std::cout << "\ndatasets:\n";
        print_result_datasets(info, std::cout);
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
    cmd->callback([o] { run_info(*o); });
}

} // namespace relmc::cli
