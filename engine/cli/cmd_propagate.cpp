// relmc propagate: the relative state predicted by one model (or numerical truth) at given times, through the engine's
// path of many cases (case_batch.hpp's propagate_cases, one lane), the one the Python module's relmc.propagate runs.
#include "case_options.hpp"
#include "commands.hpp"
#include "json_out.hpp"

#include "relmc/engine/evaluate/case_batch.hpp"
#include "relmc/engine/study/study.hpp"
#include "relmc/engine/truth/truth.hpp"

#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <span>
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
    bool integrator_given = false; //!< --integrator on the command line (else choose_propagator's default)
    double rtol = 0.0;
};

// The truth flags: --accuracy, --integrator, --rtol.
void add_truth_flags(CLI::App& cmd, propagate_options& o, CLI::Option*& integrator_option)
{
    cmd.add_option("--accuracy", o.accuracy,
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
    integrator_option =
        cmd.add_option("--integrator", o.integrator, integrator_help)->check(CLI::IsMember(integrators));
    cmd.add_option("--rtol", o.rtol,
                   "Truth only, expert override: the relative state's tolerance instead of the one\n"
                   "derived from --accuracy (the chief's keeps its derived ratio to it)")
        ->check(domain_check(domains::rtol));
}

constexpr const char* propagate_footer =
    "Positions and velocities are printed in the chief's LVLH frame at each time. A given rotating\n"
    "velocity is d/dt of the LVLH coordinates with the frame's true rate under --forces. Truth prints\n"
    "that rate; a model prints its own prediction of it in its declared convention: the osculating\n"
    "two-body frame of its chief (omega_x = 0), or for koenig_j2 and gim_alfriend the chief's frame\n"
    "under J2 (its roll included); every model starts from the deputy's exact inertial state, and\n"
    "velocity_inertial_mps converts through that convention (docs/studies.md).\n"
    "A chief outside the model's declared domain (docs/studies.md \"Model domains\", e.g. koenig_j2 within 1 deg\n"
    "of an equatorial or the critical inclination) gets one line on stderr: a warning, with the states, where\n"
    "the model still gives finite ones; an error (exit 2) where it gives none.\n"
    "--json prints {\"model\", \"states\": [{t_s, position_m, velocity_rotating_mps,\n"
    "velocity_inertial_mps}, ..]}, and \"options\": {NAME: VALUE} for a model that has options.\n"
    "Example: relmc propagate --model yamanaka_ankersen --chief a_m=7.5e6,e=0.1 \\\n"
    "           --deputy x_m=100,y_m=0,z_m=50,vx_mps=0,vy_mps=-0.2,vz_mps=0.1 --t_s 0,3000,6000 --json";

// One case propagated: the states at the m times in both conventions, (m, 6) each, and the lane's outcome.
struct propagated {
    std::vector<double> rotating, inertial;
    case_status status = case_status::ok;
    double t_stop = 0.0; //!< [s] truth: where it stopped (truth_batch_result::t_stop)
};

propagated propagate_case(const single_case& sc, const propagator_choice& with, std::span<const double> times)
{
    case_setup s;
    s.c = sc.c;
    s.fm = sc.fm;
    s.chiefs = {sc.chief};
    s.spacecraft = {sc.spacecraft};
    const std::size_t m = times.size();
    propagated p{std::vector<double>(6 * m), std::vector<double>(6 * m)};
    propagate_cases(s, {&sc.rel0, 1}, output_grid::shared(times), with, 1,
                    {p.rotating, p.inertial, {&p.status, 1}, {&p.t_stop, 1}});
    return p;
}

[[nodiscard]] vec3 part(const std::vector<double>& x, std::size_t k, std::size_t at)
{
    return {x[6 * k + at], x[6 * k + at + 1], x[6 * k + at + 2]};
}

// "options": {NAME: VALUE, ..}, for a model that has options (the others' JSON keeps its shape).
std::string json_options(const propagator_choice& with)
{
    std::string opts;
    if (with.model == nullptr) return opts;
    for (std::size_t q = 0; q < with.model->options.size(); ++q) {
        const model_option& o = with.model->options[q];
        opts +=
            fmt::format("{}{}: {}", q ? ", " : "", json_string(o.name),
                        o.is_choice() ? json_string(choice_name(o, with.options[q])) : json_number(with.options[q]));
    }
    return opts.empty() ? opts : fmt::format("\"options\": {{{}}}, ", opts);
}

void print_json(const std::string& name, const propagator_choice& with, std::span<const double> times,
                const propagated& p)
{
    std::string body;
    for (std::size_t k = 0; k < times.size(); ++k)
        body += fmt::format("{}{{\"t_s\": {}, \"position_m\": {}, \"velocity_rotating_mps\": {}, "
                            "\"velocity_inertial_mps\": {}}}",
                            k ? ", " : "", json_number(times[k]), json_vec3(part(p.rotating, k, 0)),
                            json_vec3(part(p.rotating, k, 3)), json_vec3(part(p.inertial, k, 3)));
    fmt::print("{{\"model\": {}, {}\"states\": [{}]}}\n", json_string(name), json_options(with), body);
}

void print_table(const propagate_options& o, const propagator_choice& with, std::span<const double> times,
                 const propagated& p)
{
    if (with.model == nullptr)
        fmt::print("model {} ({}, forces {}, accuracy {:g}{})\n", o.model, describe(with.truth.integrator), o.c.forces,
                   o.accuracy, o.rtol > 0.0 ? fmt::format(", rtol {:g}", o.rtol) : std::string());
    else
        fmt::print("model {} ({})\n", model_with_options(*with.model, with.options), with.model->source);
    fmt::print("{:>12} {:>15} {:>15} {:>15} {:>13} {:>13} {:>13}\n", "t [s]", "x [m]", "y [m]", "z [m]", "vx [m/s]",
               "vy [m/s]", "vz [m/s]");
    for (std::size_t k = 0; k < times.size(); ++k) {
        const double* s = p.rotating.data() + 6 * k;
        fmt::print("{:>12.6g} {:>15.8g} {:>15.8g} {:>15.8g} {:>13.6g} {:>13.6g} {:>13.6g}\n", times[k], s[0], s[1],
                   s[2], s[3], s[4], s[5]);
    }
    fmt::print("(velocities: rotating-frame rate; --json also gives the inertial difference)\n");
}

void run_propagate(propagate_options& o)
{
    const std::vector<double> times = parse_times(o.times);
    const single_case sc = resolve_case(o.c, o.rule);
    const propagator_choice with =
        choose_propagator(o.model, o.options.empty() ? keyed_texts{} : split_key_values("--option", o.options).items,
                          sc.fm, o.accuracy, o.integrator_given ? o.integrator : std::string(), o.rtol);
    const propagated p = propagate_case(sc, with, times);
    if (with.model == nullptr && p.status != case_status::ok)
        fmt::print(stderr, "relmc: truth: {} at t = {} s; later states are NaN\n",
                   to_string(static_cast<truth_status>(p.status)), p.t_stop);
    std::size_t bad = 6 * times.size(); // the first component that is not finite
    for (std::size_t x = 0; x < 6 * times.size() && bad == 6 * times.size(); ++x)
        if (!std::isfinite(p.rotating[x]) || !std::isfinite(p.inertial[x])) bad = x;
    const bool finite = bad == 6 * times.size();
    // Outside the model's declared domain (models.hpp outside_domain): one line, a warning with the states where the
    // model gives finite ones, an input error (exit 2) where it gives none.
    if (const std::string why = with.model ? outside_domain(*with.model, sc.chief, sc.c, with.options) : "";
        !why.empty()) {
        if (!finite) throw input_error(fmt::format("--chief: {}; it gives no finite state there", why));
        fmt::print(stderr, "relmc: warning: {}; the state printed is not reliable\n", why);
    }
    // A state that is not finite elsewhere is not an answer: say which and fail (a study flags such samples instead).
    if (!finite)
        throw prediction_error(
            fmt::format("{} gives no finite state at t = {:g} s (time #{})", o.model, times[bad / 6], bad / 6 + 1));
    if (o.c.json)
        print_json(o.model, with, times, p);
    else
        print_table(o, with, times, p);
}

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
    CLI::Option* integrator_option = nullptr;
    add_truth_flags(*cmd, *o, integrator_option);
    add_case_options(*cmd, o->c, true);
    cmd->footer(propagate_footer);
    cmd->callback([o, integrator_option] {
        o->integrator_given = integrator_option->count() > 0;
        run_propagate(*o);
    });
}

} // namespace relmc::cli
