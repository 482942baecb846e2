// Flags shared by relmc init and relmc propagate, and their conversion into one validated case.
#pragma once

#include "case_input.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace relmc::cli {

struct case_options {
    std::string chief;
    std::string deputy;
    std::string velocity = "rotating";
    std::string params;
    std::string preset = "egm2008";
    std::optional<double> mu, re, j2;
    bool json = false;
};

// A validated single case: constants, chief at epoch, rule and its parameters, deputy components as given.
struct single_case {
    constants c;
    elements chief;
    rule_id rule = rule_id::given;
    rule_params params;
    state6 rel0_H; //!< deputy relative state after the rule, rotating-frame rate
};

void add_case_options(CLI::App& cmd, case_options& o, bool deputy_required);
[[nodiscard]] single_case resolve_case(const case_options& o, const std::string& rule_name);

// The relative state in both conventions, as printed by init and propagate (omega_HN_H of the chief then).
struct printed_state {
    vec3 position_m;
    vec3 velocity_rotating_mps;
    vec3 velocity_inertial_mps;
};
[[nodiscard]] printed_state both_conventions(const state6& rel_H_rotating, const vec3& omega_HN_H);

} // namespace relmc::cli
