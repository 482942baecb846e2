// The relmc subcommands. Each add_* registers one subcommand on the application; its callback does the work
// and throws input_error for bad input (exit code 2).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace relmc::cli {

// Thrown by a subcommand that has cleaned up and wants the process to end with `code` (e.g. 130 after an
// interrupted run): main() returns it, so that destructors (locks, files) run first.
struct command_exit {
    int code;
};

void add_init_command(CLI::App& app);
void add_propagate_command(CLI::App& app);
void add_models_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_merge_command(CLI::App& app);
// What `relmc --version` says about optional parts of the build (MPI).
[[nodiscard]] std::string build_features();

} // namespace relmc::cli
