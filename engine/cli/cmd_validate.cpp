// relmc validate: check a study file without running it.
#include "commands.hpp"

#include "case_input.hpp"

#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/evaluate/trajectory_selection.hpp"
#include "relmc/engine/run/run_estimate.hpp"
#include "relmc/engine/run/runner.hpp"
#include "relmc/engine/study/domains.hpp"
#include "relmc/engine/study/study.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/forces/force_registry.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <memory>

namespace relmc::cli {

namespace {

// The samples that will keep their trajectories ([output] trajectories, trajectories_of), and the sweep points that
// have fewer valid draws than asked.
void print_trajectory_selection(const study& st)
{
    const std::uint64_t K = st.output.per_sweep_point;
    if (K == 0) return;
    const bool all = st.output.trajectories_of == trajectory_choice::all;
    const std::vector<std::uint64_t> per =
        kept_per_sweep_point(st.output.trajectory_samples(), st.sweep_points, st.samples);
    const auto shorter = std::find_if(per.begin(), per.end(), [K](std::uint64_t n) { return n < K; });
    fmt::print("  trajectories: {} samples, the first {} draw{} of each sweep point{}",
               st.output.trajectory_samples().size(), K, K == 1 ? "" : "s",
               all ? "" : " valid at t = 0 under every rule");
    if (shorter != per.end())
        fmt::print("; {} of {} sweep points have fewer (sweep point {}: {})",
                   std::count_if(per.begin(), per.end(), [K](std::uint64_t n) { return n < K; }), per.size(),
                   shorter - per.begin(), *shorter);
    fmt::print("\n");
}

} // namespace

void add_validate_command(CLI::App& app)
{
    auto path = std::make_shared<std::string>();
    auto bounds = std::make_shared<bool>(false);
    auto* cmd =
        app.add_subcommand("validate", "Check a study file without running it (exit 2 and one message if invalid)");
    cmd->add_option("STUDY", *path, "Study file (TOML), see docs/studies.md");
    cmd->add_flag("--bounds", *bounds,
                  "Print the range every number of a study or flag must lie in (Markdown; the table of docs/studies.md "
                  "Bounds) instead of checking a study");
    cmd->callback([path, bounds] {
        if (*bounds) {
            fmt::print("{}", bounds_markdown());
            return;
        }
        if (path->empty()) throw input_error("validate: give a STUDY file (or --bounds)");
        const study st = with_trajectory_selection(parse_study_file(*path));
        std::string rules, models;
        for (auto r : st.rules) rules += fmt::format("{}{}", rules.empty() ? "" : ", ", r->name);
        for (std::size_t m = 0; m < st.models.size(); ++m)
            models +=
                fmt::format("{}{}", models.empty() ? "" : ", ", model_with_options(*st.models[m], st.options_of(m)));
        fmt::print("{}: valid study '{}'\n", *path, st.name);
        fmt::print("  samples: {} ({} sweep points x {} draws, {} sampling, seed {})\n", st.total_samples,
                   st.sweep_points, st.samples, name(st.method), st.seed);
        fmt::print("  rules:   {}\n  models:  {}\n", rules, models);
        fmt::print("  truth:   {}, {}, accuracy {:g}{}\n", enabled_force_names(st.truth.forces, " + "),
                   to_string(st.truth.integrator), st.truth.accuracy,
                   st.truth.rtol > 0.0 ? fmt::format(" (rtol override {:g})", st.truth.rtol) : std::string());
        if (!st.truth.epoch_utc.empty()) fmt::print("  epoch:   {} (UTC)\n", st.truth.epoch_utc);
        // The forces' parameters that decide what the truth is (the full record is in the result file's /truth).
        for (const force_record& r : st.truth.force_records) {
            std::string shown;
            for (std::size_t q = 0; q < r.parameter_names.size(); ++q) {
                const std::string& n = r.parameter_names[q];
                if (n == "file" || n == "degree" || n == "order" || n == "density" || n == "shadow" || n == "sha256")
                    shown += fmt::format("{}{} = {}", shown.empty() ? "" : ", ", n, r.parameter_values[q]);
            }
            if (!shown.empty()) fmt::print("  {:<8} {}\n", r.name + ":", shown);
        }
        fmt::print("  time:    {} grid points{}\n", grid_points(st),
                   st.time.explicit_times
                       ? std::string(" (explicit)")
                       : fmt::format(" ({} orbits x {} per orbit)", st.time.orbits, st.time.points_per_orbit));
        if (st.control.enabled)
            fmt::print(
                "  control: Hou sec. 4 loose control, a maneuver every {} revolutions ({} slots){}, control grid "
                "{} per orbit\n",
                st.control.every_revs, st.time.orbits / st.control.every_revs,
                st.control.apply ? "" : ", not applied (recorded only)", st.control.points_per_orbit);
        fmt::print("  output:  {}\n", st.output.path);
        print_trajectory_selection(st);
        // What a run on this machine would need (all cores, the run's chunk size), and whether it fits.
        const run_estimate est = estimate_run(st, 0, study_chunk_samples(st), st.output.path);
        fmt::print("  needs:   {}\n", describe(est));
        if (const std::string why = refusal(est, st); !why.empty())
            throw input_error(fmt::format("{}: {}", *path, why));
    });
}

} // namespace relmc::cli
