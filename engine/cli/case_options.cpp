#include "case_options.hpp"

#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/kernels/forces/force_registry.hpp"

#include <fmt/core.h>

#include <array>
#include <filesystem>

namespace relmc::cli {

CLI::Validator domain_check(const value_domain& d)
{
    return CLI::Validator([&d](const std::string& text) { return domain_violation(text, d); }, d.interval());
}

void add_case_options(CLI::App& cmd, case_options& o, bool deputy_required)
{
    cmd.add_option("--chief", o.chief,
                   "Chief osculating elements at epoch: a_m=..,e=..[,i_deg=..,raan_deg=..,argp_deg=..,f_deg=..]\n"
                   "(a_m and e required; angles default to 0). 0 <= e < 1, perigee above the surface.")
        ->required();
    auto* dep = cmd.add_option("--deputy", o.deputy,
                               "Deputy relative state in the chief's LVLH frame at epoch:\n"
                               "x_m=..,y_m=..,z_m=..,vx_mps=..,vy_mps=..,vz_mps=.. (x radial, y along-track,\n"
                               "z orbit normal). Components the rule solves for may be omitted.");
    if (deputy_required) dep->required();
    cmd.add_option("--velocity", o.velocity,
                   "How the given deputy velocities are to be read: rotating (d/dt of the LVLH coordinates)\n"
                   "or inertial (v_deputy - v_chief on LVLH axes, Hou's convention)")
        ->capture_default_str();
    std::string inputs;
    for (const rule_input_info& q : rule_inputs)
        inputs += fmt::format("{}{} ({}, {})", inputs.empty() ? "" : "; ", q.key, q.meaning, q.unit);
    cmd.add_option("--param", o.params, "Rule parameters NAME=VALUE,..: " + inputs);
    cmd.add_option("--constants", o.preset, "Constants preset: one of " + constant_preset_names())
        ->capture_default_str();
    cmd.add_option("--mu", o.mu, "Override the gravitational parameter [m^3/s^2]")->check(domain_check(domains::mu));
    cmd.add_option("--re", o.re, "Override the Earth's equatorial radius [m]")->check(domain_check(domains::r_e));
    cmd.add_option("--j2", o.j2, "Override J2 [-]")->check(domain_check(domains::j2));
    for (const std::string& f : default_force_names()) (o.forces += o.forces.empty() ? "" : ",") += f;
    cmd.add_option("--forces", o.forces,
                   fmt::format("Forces, comma separated, of {} (relmc models lists them): the truth's, and\n"
                               "those that set the LVLH frame's true rate (its roll r (a_p . h_hat) / |h| under the\n"
                               "perturbations), which rotating velocities use",
                               force_names()))
        ->capture_default_str();
    for (std::size_t k = 0; k < force_parameters.size(); ++k) {
        const force_parameter& q = force_parameters[k];
        cmd.add_option(fmt::format("--{}", q.key), o.force_parameters[k],
                       fmt::format("[{}] {} (with --forces ..,{})", q.domain.unit, q.meaning, q.force))
            ->capture_default_str()
            ->check(domain_check(q.domain));
    }
    cmd.add_option("--epoch", o.epoch,
                   "UTC epoch, ISO 8601 (e.g. 2026-03-20T12:00:00Z): the Earth's orientation and the Sun and Moon\n"
                   "for gravity_field, drag (Harris-Priester), srp, sun and moon");
    std::string opts;
    for (const force_option& q : force_options())
        opts += fmt::format("\n  {}.{} [{}] {} (default {}; {})", q.force, q.name, q.unit.empty() ? "-" : q.unit,
                            q.meaning, q.default_text, force_option_domain(q));
    cmd.add_option("--force-option", o.force_options, "A force's option FORCE.NAME=VALUE (repeatable):" + opts);
    cmd.add_option("--cd_area_over_mass", o.cd_area_over_mass,
                   "C_D A / m of chief and deputy, CHIEF,DEPUTY [m^2/kg] (the drag force's; default 0,0)");
    cmd.add_option("--cr_area_over_mass", o.cr_area_over_mass,
                   "C_R A / m of chief and deputy, CHIEF,DEPUTY [m^2/kg] (the srp force's; default 0,0)");
    cmd.add_flag("--json", o.json, "Print JSON instead of a table");
}

single_case resolve_case(const case_options& o, const std::string& rule_name)
{
    single_case sc;
    const auto rule = rule_from_name(rule_name);
    if (!rule) throw input_error(fmt::format("--rule: unknown rule '{}' (known: {})", rule_name, rule_names()));
    sc.rule = *rule;
    sc.c = resolve_constants(o.preset, o.mu, o.re, o.j2);
    sc.chief = parse_chief(o.chief, sc.c);
    sc.params = parse_rule_params(o.params, sc.rule);
    sc.fm = parse_forces(o);
    sc.spacecraft = parse_spacecraft(o);
    const velocity_frame frame = velocity_frame_from_name(o.velocity);
    const state6 given = assemble_deputy(parse_deputy(o.deputy), sc.rule);
    sc.rel0 = initialize_deputy(sc.rule, sc.c, sc.fm, sc.chief, given, frame, sc.params, sc.spacecraft);
    if (!sc.rel0.osculating.allFinite())
        throw input_error(fmt::format("--rule: {} has no solution for this chief and deputy", rule_name));
    return sc;
}

force_model parse_forces(const case_options& o)
{
    return forces_from_request(
        {split_nonempty_list("--forces", o.forces), o.force_parameters, o.epoch, o.force_options});
}

spacecraft_pair parse_spacecraft(const case_options& o)
{
    auto pair = [](const char* flag, const std::string& text) -> std::array<double, 2> {
        if (text.empty()) return {0.0, 0.0};
        const std::vector<std::string> parts = split_nonempty_list(flag, text);
        if (parts.size() != 2) throw input_error(fmt::format("{} '{}': expected CHIEF,DEPUTY", flag, text));
        return {parse_number(flag, "chief", parts[0]), parse_number(flag, "deputy", parts[1])};
    };
    return spacecraft_from_values(pair("--cd_area_over_mass", o.cd_area_over_mass),
                                  pair("--cr_area_over_mass", o.cr_area_over_mass));
}

printed_state both_conventions(const state6& rel_H_osculating, const vec3& omega_HN_H)
{
    const state6 w =
        convert_velocity(rel_H_osculating, velocity_frame::osculating, velocity_frame::inertial, omega_HN_H);
    return {rel_H_osculating.head<3>(), rel_H_osculating.tail<3>(), w.tail<3>()};
}

} // namespace relmc::cli
