// relmc: Monte Carlo analysis of spacecraft relative-motion models against numerical truth.
#include "case_input.hpp"
#include "commands.hpp"

#include "relmc/engine/results/hdf5_file.hpp"
#include "relmc/engine/results/output_file.hpp"
#include "relmc/engine/results/version.hpp"
#include "relmc/engine/study/study.hpp"

#include <fmt/core.h>

#include <exception>
#include <string>

namespace {

// Messages end up on one line of stderr, whatever a library put in them.
std::string one_line(std::string s)
{
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"relmc: how good are relative-motion models? Monte Carlo sweeps of Hill/CW, Zhang, Lawden,\n"
                 "Yamanaka-Ankersen and the J2-invariant rules of Hou et al. against numerical truth.\n"
                 "Units are SI (m, m/s, s); angles in degrees only where a key or flag ends in _deg.\n"
                 "Relative states are in the chief's LVLH frame: x radial, y along-track, z orbit normal.",
                 "relmc"};
    app.set_version_flag("--version",
                         std::string(relmc::engine_version()) + " (" + std::string(relmc::engine_commit()) + ")\n" +
                             "build: " + std::string(relmc::engine_build()) + "\n" + relmc::cli::build_features());
    app.require_subcommand(1);
    relmc::cli::add_init_command(app);
    relmc::cli::add_propagate_command(app);
    relmc::cli::add_models_command(app);
    relmc::cli::add_run_command(app);
    relmc::cli::add_validate_command(app);
    relmc::cli::add_info_command(app);
    relmc::cli::add_merge_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        fmt::print(stderr, "relmc: {} (relmc --help explains every flag)\n", e.what());
        return 2;
    } catch (const relmc::study_error& e) {
        fmt::print(stderr, "relmc: {}\n", one_line(e.what()));
        return 2;
    } catch (const relmc::cli::input_error& e) {
        fmt::print(stderr, "relmc: {}\n", one_line(e.what()));
        return 2;
    } catch (const relmc::cli::command_exit& e) {
        return e.code;
    } catch (const std::bad_alloc&) {
        relmc::h5::close_all_files();
        fmt::print(stderr, "relmc: out of memory: the study needs more memory than this machine has; reduce the "
                           "time grid ([time] points_per_orbit, orbits or t_s), [output] trajectories or --threads\n");
        return 2;
    } catch (const relmc::disk_space_error& e) {
        relmc::h5::close_all_files();
        fmt::print(stderr, "relmc: {}\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        relmc::h5::close_all_files(); // nothing left for HDF5's exit handler to flush
        fmt::print(stderr, "relmc: error: {}\n", one_line(e.what()));
        return 1;
    }
    return 0;
}
