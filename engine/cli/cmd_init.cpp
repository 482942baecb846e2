// relmc init: the initialized deputy state of one rule.
#include "case_options.hpp"
#include "commands.hpp"
#include "json_out.hpp"

#include <fmt/core.h>

#include <memory>

namespace relmc::cli {

void add_init_command(CLI::App& app)
{
    struct init_options {
        case_options c;
        std::string rule;
    };
    auto o = std::make_shared<init_options>();
    auto* cmd =
        app.add_subcommand("init", "Initialize a deputy by a rule and print its state (relmc models lists the rules)");
    cmd->add_option("--rule", o->rule, "Initialization rule, e.g. j2_rule1, lawden_periodic, zhang_circle")->required();
    add_case_options(*cmd, o->c, false);
    cmd->footer(
        "Velocities (docs/studies.md \"Velocity conventions\"): rotating = d/dt of the LVLH coordinates with the\n"
        "frame's true rate under --forces (its roll included); inertial = v_D - v_C on LVLH axes; osculating (the\n"
        "table only) = the rotating-frame rate of the chief's osculating two-body orbit, no roll: what every\n"
        "model is handed (relmc models lists the convention each returns). Under two-body forces rotating =\n"
        "osculating.\n\n"
        "Example (Hou 2012 sec. 3, eq. 28):\n"
        "  relmc init --rule j2_rule1 --constants hou2012 \\\n"
        "    --chief a_m=1.3156e7,e=0.5,i_deg=45,raan_deg=0,argp_deg=30,f_deg=30 \\\n"
        "    --deputy x_m=344.2817,y_m=0,z_m=68.8564,vz_mps=0.1070 --velocity inertial --json");
    cmd->callback([o] {
        const single_case sc = resolve_case(o->c, o->rule);
        // Rotating: the true rate of the chief's frame under --forces (lvlh.hpp); inertial: v_D - v_C on LVLH axes.
        const printed_state s{sc.rel0.rotating.head<3>(), sc.rel0.rotating.tail<3>(), sc.rel0.inertial.tail<3>()};
        if (o->c.json) {
            fmt::print(
                "{{\"rule\": {}, \"position_m\": {}, \"velocity_rotating_mps\": {}, \"velocity_inertial_mps\": {}}}\n",
                json_string(o->rule), json_vec3(s.position_m), json_vec3(s.velocity_rotating_mps),
                json_vec3(s.velocity_inertial_mps));
            return;
        }
        fmt::print("rule {} ({})\n", o->rule, sc.rule->source);
        fmt::print("{:>26} {:>16} {:>16} {:>16}\n", "", "x", "y", "z");
        auto row = [](const char* name, const vec3& v) {
            fmt::print("{:>26} {:>16.10g} {:>16.10g} {:>16.10g}\n", name, v.x(), v.y(), v.z());
        };
        row("position [m]", s.position_m);
        row("velocity rotating [m/s]", s.velocity_rotating_mps);
        row("velocity inertial [m/s]", s.velocity_inertial_mps);
        // What the models start from (models.hpp: every kernel takes the osculating velocity).
        row("velocity osculating [m/s]", sc.rel0.osculating.tail<3>());
    });
}

} // namespace relmc::cli
