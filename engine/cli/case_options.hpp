// Flags shared by relmc init and relmc propagate, and their conversion into one validated case.
#pragma once

#include "case_input.hpp"

#include "relmc/engine/sampling/sampling.hpp"
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace relmc::cli {

struct case_options {
    std::string chief;
    std::string deputy;
    std::string velocity = "rotating";
    std::string params;
    std::string preset = "egm2008";
    std::optional<double> mu, re, j2;
    std::string forces; //!< --forces, comma separated (add_case_options sets the default: default_force_names)
    force_parameter_values force_parameters = default_force_parameter_values(); //!< --<key> of truth_forces.hpp
    std::string epoch;                                                          //!< --epoch (UTC ISO 8601)
    std::vector<std::string> force_options; //!< --force-option FORCE.NAME=VALUE, repeatable
    std::string cd_area_over_mass;          //!< --cd_area_over_mass CHIEF,DEPUTY [m^2/kg]
    std::string cr_area_over_mass;          //!< --cr_area_over_mass CHIEF,DEPUTY [m^2/kg]
    bool json = false;
};

// A validated single case: constants, forces, chief at epoch, rule and its parameters, the deputy after the rule.
struct single_case {
    constants c;
    force_model fm; //!< forces of the truth and of the LVLH frame's true rate (lvlh.hpp)
    elements chief;
    rule_id rule = &given_init;
    rule_params params;
    initial_relative_state rel0; //!< deputy after the rule: osculating (models), rotating (truth), inertial
    spacecraft_pair spacecraft;  //!< [m^2/kg] C_D A / m and C_R A / m of chief and deputy (drag, srp)
};

// The CLI11 check of a number flag against its domain (domain_violation): NaN, inf and out-of-range values refused
// with the study parser's reason.
[[nodiscard]] CLI::Validator domain_check(const value_domain& d);

void add_case_options(CLI::App& cmd, case_options& o, bool deputy_required);
[[nodiscard]] single_case resolve_case(const case_options& o, const std::string& rule_name);

// Forces from --forces two_body[,j2][,...], the force parameters' flags (the Moon's orbit), --epoch and --force-option
// (truth_forces.hpp).
[[nodiscard]] force_model parse_forces(const case_options& o);
// The spacecraft coefficients of --cd_area_over_mass and --cr_area_over_mass.
[[nodiscard]] spacecraft_pair parse_spacecraft(const case_options& o);

// The relative state in both conventions, as printed by init and propagate.
struct printed_state {
    vec3 position_m;
    vec3 velocity_rotating_mps;
    vec3 velocity_inertial_mps;
};
// A model's prediction (osculating frame rate of its own two-body chief, omega_HN_H that chief's rate then).
[[nodiscard]] printed_state both_conventions(const state6& rel_H_osculating, const vec3& omega_HN_H);

} // namespace relmc::cli
