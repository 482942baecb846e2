#include "case_options.hpp"

#include <fmt/core.h>

namespace relmc::cli {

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
    cmd.add_option("--param", o.params, "Rule parameters NAME=VALUE,..: rho_m (track radius of the circle designs)");
    cmd.add_option("--constants", o.preset, "Constants preset: egm2008, hou2012 or zhang2002")->capture_default_str();
    cmd.add_option("--mu", o.mu, "Override the gravitational parameter [m^3/s^2]");
    cmd.add_option("--re", o.re, "Override the Earth's equatorial radius [m]");
    cmd.add_option("--j2", o.j2, "Override J2 [-]");
    cmd.add_flag("--json", o.json, "Print JSON instead of a table");
}

single_case resolve_case(const case_options& o, const std::string& rule_name)
{
    single_case sc;
    const auto rule = rule_from_name(rule_name);
    if (!rule) {
        std::string names;
        for (const auto& r : rule_catalogue()) names += fmt::format("{}{}", names.empty() ? "" : ", ", r.name);
        throw input_error(fmt::format("--rule: unknown rule '{}' (known: {})", rule_name, names));
    }
    sc.rule = *rule;
    sc.c = resolve_constants(o.preset, o.mu, o.re, o.j2);
    sc.chief = parse_chief(o.chief, sc.c);
    sc.params = parse_rule_params(o.params, sc.rule);
    const velocity_frame frame = parse_velocity_frame(o.velocity);
    const state6 given = assemble_deputy(parse_deputy(o.deputy), frame, sc.rule, sc.chief, sc.c);
    sc.rel0_H = initialize(sc.rule, sc.c, sc.chief, given, sc.params);
    for (Eigen::Index j = 0; j < 6; ++j)
        if (!std::isfinite(sc.rel0_H[j]))
            throw input_error(fmt::format("--rule: {} has no solution for this chief and deputy", rule_name));
    return sc;
}

printed_state both_conventions(const state6& rel_H_rotating, const vec3& omega_HN_H)
{
    const vec3 r = rel_H_rotating.head<3>();
    const vec3 v = rel_H_rotating.tail<3>();
    return {r, v, inertial_from_rotating_velocity(r, v, omega_HN_H)};
}

} // namespace relmc::cli
