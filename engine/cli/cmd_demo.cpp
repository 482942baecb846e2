// relmc demo: the kernels on the papers' own examples, against the published values and two-body truth.
// A built-in table that needs no study file; `make run` runs it until the study runner exists.
#include "commands.hpp"

#include "relmc/kernels/lvlh.hpp"
#include "relmc/kernels/models.hpp"

#include <fmt/core.h>

#include <cmath>

namespace relmc::cli {

namespace {

// Relative state of the deputy after dt of exact two-body motion of chief and deputy (elements route).
state6 two_body_reference(const constants& c, const elements& chief0, const state6& rel0_H, double dt)
{
    const state6 rvC0 = cartesian_from_elements(chief0, c.mu);
    const state6 rvD0 = inertial_from_relative(rvC0, rel0_H, lvlh_from_chief(rvC0));
    const state6 rvC = kepler_propagate(rvC0, c.mu, dt);
    const state6 rvD = kepler_propagate(rvD0, c.mu, dt);
    return relative_from_inertial(rvC, rvD, lvlh_from_chief(rvC));
}

void hou_velocities()
{
    fmt::print("Hou et al. 2012: J2-invariant initialization (inertial-difference velocities, m/s)\n");
    fmt::print("  {:<12} {:>10} {:>10} {:>10}   {:>28}\n", "rule", "vx", "vy", "vz", "paper (vx, vy, vz)");
    struct example {
        const char* rule;
        double inc_deg;
        state6 deputy;
        const char* paper;
    };
    state6 sec3, sec4;
    sec3 << 344.2817, 0.0, 68.8564, 0.0, 0.0, 0.1070;
    sec4 << 6378.1363, 6378.1363, 6378.1363, 0.0, 0.0, 0.0;
    const example examples[] = {
        {"j2_rule1", 45.0, sec3, "0.9664, -0.4864  (eq. 28)"},
        {"j2_rule1_nl", 45.0, sec3, "0.9660, -0.4864  (eq. 30)"},
        {"j2_rule2_nl", 88.0, sec4, "6.1608, -6.9738, -13.1340  (eq. 32)"},
    };
    for (const auto& ex : examples) {
        const elements chief{1.3156e7, 0.5, ex.inc_deg * deg, 0.0, 30.0 * deg, 30.0 * deg};
        const rule_id rule = *rule_from_name(ex.rule);
        const state6 rel = initialize(rule, hou2012, chief, ex.deputy, {});
        const vec3 omega = lvlh_from_elements(chief, hou2012.mu).omega_HN_H;
        const vec3 w = inertial_from_rotating_velocity(rel.head<3>(), rel.tail<3>(), omega);
        fmt::print("  {:<12} {:>10.4f} {:>10.4f} {:>10.4f}   {:>28}\n", ex.rule, w.x(), w.y(), w.z(), ex.paper);
    }
}

void zhang_tracks()
{
    fmt::print("\nZhang et al. 2002 Fig. 3: along-track drift of the circle designs, R0 = 7500 km, two-body\n");
    fmt::print("  {:>10} {:>22} {:>22}\n", "rho [km]", "zhang_circle [m/orbit]", "hill_circle [m/orbit]");
    const elements chief{7.5e6, 0.0, 0.0, 0.0, 0.0, 0.0};
    const double T = two_pi / mean_motion(chief.a, zhang2002.mu);
    for (double rho_km : {10.0, 150.0, 1000.0}) {
        double drift[2];
        const rule_id rules[2] = {rule_id::zhang_circle, rule_id::hill_circle};
        for (int k = 0; k < 2; ++k) {
            const state6 rel0 = initialize(rules[k], zhang2002, chief, state6::Zero(), {rho_km * 1e3});
            drift[k] = (two_body_reference(zhang2002, chief, rel0, 10.0 * T)[1] - rel0[1]) / 10.0;
        }
        fmt::print("  {:>10.0f} {:>22.6g} {:>22.6g}\n", rho_km, drift[0], drift[1]);
    }
}

void model_errors()
{
    fmt::print("\nModel position error after one chief orbit against exact two-body motion [m]\n");
    struct scenario {
        const char* name;
        elements chief;
        state6 rel0;
    };
    state6 leo, heo;
    leo << 100.0, 200.0, 50.0, 0.01, -0.2, 0.05;
    heo << 344.2817, 0.0, 68.8564, 0.3, -0.6, 0.107;
    const scenario scenarios[] = {
        {"LEO e=0, 240 m", {6.9e6, 0.0, 51.6 * deg, 0.0, 0.0, 0.0}, leo},
        {"HEO e=0.5, 350 m", {1.3156e7, 0.5, 45.0 * deg, 0.0, 30.0 * deg, 30.0 * deg}, heo},
    };
    fmt::print("  {:<20}", "model");
    for (const auto& s : scenarios) fmt::print(" {:>18}", s.name);
    fmt::print("\n");
    for (const auto& m : model_catalogue()) {
        fmt::print("  {:<20}", m.name);
        for (const auto& s : scenarios) {
            const double T = two_pi / mean_motion(s.chief.a, egm2008.mu);
            const state6 ref = two_body_reference(egm2008, s.chief, s.rel0, T);
            const state6 got = predict(m.id, egm2008, s.chief, s.rel0, T);
            fmt::print(" {:>18.4g}", (got.head<3>() - ref.head<3>()).norm());
        }
        fmt::print("\n");
    }
}

} // namespace

void add_demo_command(CLI::App& app)
{
    auto* cmd = app.add_subcommand("demo", "Run the kernels on the papers' examples and print a table");
    cmd->callback([] {
        hou_velocities();
        zhang_tracks();
        model_errors();
    });
}

} // namespace relmc::cli
