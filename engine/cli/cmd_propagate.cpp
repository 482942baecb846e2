// relmc propagate: the relative state predicted by one model (or numerical truth) at given times.
#include "case_options.hpp"
#include "commands.hpp"
#include "json_out.hpp"

#include "relmc/engine/drag_derivatives.hpp"
#include "relmc/engine/study.hpp"
#include "relmc/engine/truth.hpp"

#include <fmt/core.h>

#include <memory>
#include <string>
#include <vector>

namespace relmc::cli {

namespace {

struct propagate_options {
    case_options c;
    std::string model;
    std::string rule = "given";
    std::string options;
    std::string times;
    double accuracy = default_truth_accuracy;
    std::string integrator{to_string(all_truth_integrators[0])};
    double rtol = 0.0;
};

} // namespace

void add_propagate_command(CLI::App& app)
{
    auto o = std::make_shared<propagate_options>();
    auto* cmd = app.add_subcommand("propagate", "Predict the deputy's relative state at given times with one model");
    cmd->add_option("--model", o->model, "Prediction model (relmc models lists them), or truth (numerical integration)")
        ->required();
    cmd->add_option("--t_s", o->times, "Times after epoch [s], comma separated, e.g. 0,600,1200")->required();
    cmd->add_option("--option", o->options,
                    "Model options NAME=VALUE,.. (relmc models lists each model's, with default and\n"
                    "range; a switch takes true / false), e.g. --option mean_map=false for koenig_j2");
    cmd->add_option("--rule", o->rule, "Initialize the deputy by this rule first (default: given, all six components)")
        ->capture_default_str();
    cmd->add_option("--accuracy", o->accuracy,
                    "Truth only: target relative position error over the run, relative to the\n"
                    "separation (the integrator's tolerances are derived from it)")
        ->capture_default_str()
        ->check(domain_check(domains::accuracy));
    std::vector<std::string> integrators;
    std::string integrator_help = "Truth only: the integrator:";
    for (const truth_integrator i : all_truth_integrators) {
        integrators.emplace_back(to_string(i));
        integrator_help += fmt::format("\n  {}: {}", to_string(i), describe(i));
    }
    integrator_help += "\n(default rkn86; dop853 when --forces has drag, as in a study: the RKN 8(6) needs 1000x\n"
                       "tighter tolerances under velocity-dependent forces)";
    CLI::Option* integrator_option =
        cmd->add_option("--integrator", o->integrator, integrator_help)->check(CLI::IsMember(integrators));
    cmd->add_option("--rtol", o->rtol,
                    "Truth only, expert override: the relative state's tolerance instead of the one\n"
                    "derived from --accuracy (the chief's keeps its derived ratio to it)")
        ->check(domain_check(domains::rtol));
    add_case_options(*cmd, o->c, true);
    cmd->footer("Positions and velocities are printed in the chief's LVLH frame at each time. A given rotating\n"
                "velocity is d/dt of the LVLH coordinates with the frame's true rate under --forces. Truth prints\n"
                "that rate; a model prints its own prediction of it in its declared convention: the osculating\n"
                "two-body frame of its chief (omega_x = 0), or for koenig_j2 and gim_alfriend the chief's frame\n"
                "under J2 (its roll included); every model starts from the deputy's exact inertial state, and\n"
                "velocity_inertial_mps converts through that convention (docs/studies.md).\n"
                "--json prints {\"model\", \"states\": [{t_s, position_m, velocity_rotating_mps,\n"
                "velocity_inertial_mps}, ..]}, and \"options\": {NAME: VALUE} for a model that has options.\n"
                "Example: relmc propagate --model yamanaka_ankersen --chief a_m=7.5e6,e=0.1 \\\n"
                "           --deputy x_m=100,y_m=0,z_m=50,vx_mps=0,vy_mps=-0.2,vz_mps=0.1 --t_s 0,3000,6000 --json");
    cmd->callback([o, integrator_option] {
        const bool truth = o->model == "truth";
        const auto model = model_from_name(o->model);
        if (!model && !truth)
            throw input_error(fmt::format("--model: unknown model '{}' (known: {}, truth)", o->model, model_names()));
        if (truth && !o->options.empty()) throw input_error("--option: the truth has no model options");
        const std::vector<double> options = truth ? std::vector<double>() : parse_model_options(o->options, **model);
        const std::vector<double> times = parse_times(o->times);
        const single_case sc = resolve_case(o->c, o->rule);
        if (integrator_option->count() == 0 && depends_on_velocity(sc.fm))
            o->integrator = to_string(truth_integrator::dop853);
        // A model outside its declared domain still prints its state, flagged on stderr (models.hpp).
        if (!truth)
            if (const std::string why = outside_domain(**model, sc.chief); !why.empty())
                fmt::print(stderr, "relmc: warning: {}\n", why);
        std::vector<printed_state> states;
        if (truth) {
            truth_options topt = truth_options_for(o->accuracy, *truth_integrator_from_string(o->integrator));
            apply_tolerance_overrides(topt, o->rtol, 0.0);
            const truth_trajectory tr =
                truth_propagate(sc.c, sc.fm, sc.chief, sc.rel0.rotating, times, topt, sc.spacecraft);
            if (tr.status != truth_status::ok)
                fmt::print(stderr, "relmc: truth: {} at t = {} s; later states are NaN\n", to_string(tr.status),
                           tr.t_stop);
            for (std::size_t k = 0; k < times.size(); ++k)
                states.push_back({tr.rel_H[k].head<3>(), tr.rel_H[k].tail<3>(), tr.rel_w_H[k].tail<3>()});
        }
        if (!truth) {
            // A drag model's derivatives from --forces and the coefficients (gauss) or the truth's first orbit (fit).
            truth_options topt = truth_options_for(o->accuracy, *truth_integrator_from_string(o->integrator));
            apply_tolerance_overrides(topt, o->rtol, 0.0);
            const std::vector<double> inputs = case_lane_inputs(
                **model, options, sc.c, sc.fm, sc.chief, sc.rel0.osculating, sc.rel0.rotating, sc.spacecraft, topt);
            for (double t : times) {
                const state6 rel = predict(**model, sc.c, sc.chief, sc.rel0.osculating, t, options, inputs);
                // The inertial difference through the model's declared velocity convention (models.hpp), the frame
                // of its chief advanced on the two-body orbit (exact at t = 0).
                const state6 chief_N = cartesian_from_elements(kepler_advance(sc.chief, sc.c.mu, t), sc.c.mu);
                const vec3 omega = model_frame_rate(**model, sc.c, chief_N);
                const velocity_frame frame = velocity_convention(**model) == model_velocity::j2_rolling
                                                 ? velocity_frame::rotating
                                                 : velocity_frame::osculating;
                const state6 w = convert_velocity(rel, frame, velocity_frame::inertial, omega);
                states.push_back({rel.head<3>(), rel.tail<3>(), w.tail<3>()});
            }
        }
        // A state that is not finite is not an answer: say which and fail (a study flags such samples instead).
        for (std::size_t k = 0; k < times.size(); ++k) {
            const auto& s = states[k];
            if (!s.position_m.allFinite() || !s.velocity_rotating_mps.allFinite() ||
                !s.velocity_inertial_mps.allFinite())
                throw prediction_error(
                    fmt::format("{} gives no finite state at t = {:g} s (time #{})", o->model, times[k], k + 1));
        }
        if (o->c.json) {
            std::string body;
            for (std::size_t k = 0; k < times.size(); ++k)
                body +=
                    fmt::format("{}{{\"t_s\": {}, \"position_m\": {}, \"velocity_rotating_mps\": {}, "
                                "\"velocity_inertial_mps\": {}}}",
                                k ? ", " : "", json_number(times[k]), json_vec3(states[k].position_m),
                                json_vec3(states[k].velocity_rotating_mps), json_vec3(states[k].velocity_inertial_mps));
            // "options" only for a model that has options, so that the shape of the others stays as it was.
            std::string opts;
            if (!truth)
                for (std::size_t q = 0; q < (*model)->options.size(); ++q)
                    opts += fmt::format("{}{}: {}", q ? ", " : "", json_string((*model)->options[q].name),
                                        (*model)->options[q].is_choice()
                                            ? json_string(choice_name((*model)->options[q], options[q]))
                                            : json_number(options[q]));
            fmt::print("{{\"model\": {}, {}\"states\": [{}]}}\n", json_string(o->model),
                       opts.empty() ? std::string() : fmt::format("\"options\": {{{}}}, ", opts), body);
            return;
        }
        fmt::print("model {} ({})\n", truth ? o->model : model_with_options(**model, options),
                   truth ? fmt::format("{}, forces {}, accuracy {:g}{}",
                                       describe(*truth_integrator_from_string(o->integrator)), o->c.forces, o->accuracy,
                                       o->rtol > 0.0 ? fmt::format(", rtol {:g}", o->rtol) : std::string())
                         : (*model)->source);
        fmt::print("{:>12} {:>15} {:>15} {:>15} {:>13} {:>13} {:>13}\n", "t [s]", "x [m]", "y [m]", "z [m]", "vx [m/s]",
                   "vy [m/s]", "vz [m/s]");
        for (std::size_t k = 0; k < times.size(); ++k) {
            const auto& s = states[k];
            fmt::print("{:>12.6g} {:>15.8g} {:>15.8g} {:>15.8g} {:>13.6g} {:>13.6g} {:>13.6g}\n", times[k],
                       s.position_m.x(), s.position_m.y(), s.position_m.z(), s.velocity_rotating_mps.x(),
                       s.velocity_rotating_mps.y(), s.velocity_rotating_mps.z());
        }
        fmt::print("(velocities: rotating-frame rate; --json also gives the inertial difference)\n");
    });
}

} // namespace relmc::cli
