// relmc models: every prediction model and initialization rule with its source and validity domain.
#include "commands.hpp"
#include "json_out.hpp"

#include "relmc/kernels/models.hpp"

#include <fmt/core.h>

#include <memory>

namespace relmc::cli {

void add_models_command(CLI::App& app)
{
    auto json = std::make_shared<bool>(false);
    auto* cmd = app.add_subcommand("models", "List the prediction models and initialization rules");
    cmd->add_flag("--json", *json, "Print JSON");
    cmd->callback([json] {
        static constexpr std::array<const char*, 6> comp{"x", "y", "z", "vx", "vy", "vz"};
        auto solved = [](const rule_info& r) {
            std::string s;
            for (std::size_t j = 0; j < 6; ++j)
                if (r.solves[j]) s += fmt::format("{}{}", s.empty() ? "" : ",", comp[j]);
            return s.empty() ? std::string("none") : s;
        };
        if (*json) {
            std::string m, r;
            for (const auto& x : model_catalogue())
                m += fmt::format("{}{{\"name\": {}, \"source\": {}, \"validity\": {}}}", m.empty() ? "" : ", ",
                                 json_string(x.name), json_string(x.source), json_string(x.validity));
            for (const auto& x : rule_catalogue())
                r += fmt::format(
                    "{}{{\"name\": {}, \"solves\": {}, \"needs_rho\": {}, \"source\": {}, \"validity\": {}}}",
                    r.empty() ? "" : ", ", json_string(x.name), json_string(solved(x)), x.needs_rho ? "true" : "false",
                    json_string(x.source), json_string(x.validity));
            fmt::print("{{\"models\": [{}], \"rules\": [{}]}}\n", m, r);
            return;
        }
        fmt::print("Prediction models (relmc propagate --model NAME; [models] list in a study):\n");
        for (const auto& x : model_catalogue())
            fmt::print("  {:<20} {}\n  {:<20} valid: {}\n", x.name, x.source, "", x.validity);
        fmt::print("  {:<20} {}\n\n", "truth",
                   "numerical integration (DOP853 SIMD batch; SUNDIALS CVODE as reference), forces two_body, j2, moon");
        fmt::print("Initialization rules (relmc init --rule NAME; [initializations] in a study):\n");
        for (const auto& x : rule_catalogue())
            fmt::print("  {:<16} solves {:<9} {}\n  {:<16}        {:<9} valid: {}{}\n", x.name, solved(x), x.source, "",
                       "", x.validity, x.needs_rho ? " (needs --param rho_m=..)" : "");
    });
}

} // namespace relmc::cli
