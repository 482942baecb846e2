// relmc models: every registered prediction model and initialization rule (models.hpp) and every force of the
// truth (force_registry.hpp) with its source, validity domain and inputs; --json for scripts (plot_study.py,
// bench_report.py), --markdown for docs/studies.md's generated section (scripts/update_docs_models.sh).
#include "commands.hpp"
#include "json_out.hpp"

#include "relmc/engine/study/study.hpp"
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/engine/study/truth_integrator.hpp"

#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/forces/force_registry.hpp"

#include <fmt/core.h>

#include <memory>

namespace relmc::cli {

namespace {

std::string solved(const rule_entry& r)
{
    static constexpr std::array<const char*, 6> comp{"x", "y", "z", "vx", "vy", "vz"};
    std::string s;
    for (std::size_t j = 0; j < 6; ++j)
        if (r.solves[j]) s += fmt::format("{}{}", s.empty() ? "" : ",", comp[j]);
    return s.empty() ? std::string("none") : s;
}

// The per-sample inputs a rule reads (models.hpp rule_inputs), their keys comma separated.
std::string needs(const rule_entry& r)
{
    std::string s;
    for (const rule_input q : r.needs) s += fmt::format("{}{}", s.empty() ? "" : ",", input_info(q).key);
    return s;
}

// The inputs a model reads beyond (constants, osculating chief, relative state, t), for the listings.
std::string chief_inputs(const model_entry& m)
{
    std::string s;
    for (const chief_transform* x : m.chief_inputs) s += fmt::format("{}{}", s.empty() ? "" : ", ", x->name);
    return s;
}

std::string options_text(const model_entry& m)
{
    std::string s;
    for (const model_option& o : m.options)
        s += fmt::format("{}{} [{}] = {} ({}): {}", s.empty() ? "" : "; ", o.name, o.unit,
                         o.is_choice() ? fmt::format("\"{}\"", choice_name(o, o.default_value))
                                       : fmt::format("{:g}", o.default_value),
                         option_domain(o), o.meaning);
    return s;
}

// The per-lane inputs a model reads (models.hpp model_inputs), "key [unit]: meaning; ..".
std::string lane_inputs_text(const model_entry& m)
{
    std::string s;
    for (const model_input q : m.needs)
        s += fmt::format("{}{} [{}]: {}", s.empty() ? "" : "; ", input_info(q).key, input_info(q).unit,
                         input_info(q).meaning);
    return s;
}

// A force's options (truth_forces.hpp) as "name [unit] = default (domain): meaning; ..." for the listings.
std::string force_options_text(std::string_view force)
{
    std::string s;
    for (const force_option* o : options_of_force(force))
        s += fmt::format("{}{}{} = {} ({}): {}", s.empty() ? "" : "; ", o->name,
                         o->unit.empty() ? std::string() : fmt::format(" [{}]", o->unit), o->default_text,
                         force_option_domain(*o), o->meaning);
    return s;
}

// A force's options and then its [truth] parameters (truth_forces.hpp force_parameters), for the Markdown table.
std::string force_settings_text(std::string_view force)
{
    const std::string options = force_options_text(force), parameters = force_parameters_text(force);
    return options.empty() || parameters.empty() ? options + parameters : options + "; " + parameters;
}

void print_json()
{
    std::string m, r;
    for (const model_id x : model_registry()) {
        std::string inputs, options;
        for (const chief_transform* t : x->chief_inputs)
            inputs += fmt::format("{}{{\"name\": {}, \"source\": {}}}", inputs.empty() ? "" : ", ",
                                  json_string(t->name), json_string(t->source));
        for (const model_option& o : x->options) {
            std::string choices;
            for (const std::string_view ch : o.choices)
                choices += fmt::format("{}{}", choices.empty() ? "" : ", ", json_string(ch));
            options += fmt::format(
                "{}{{\"name\": {}, \"unit\": {}, \"meaning\": {}, \"default\": {}, \"min\": {}, \"max\": {}, "
                "\"whole\": {}{}}}",
                options.empty() ? "" : ", ", json_string(o.name), json_string(o.unit), json_string(o.meaning),
                json_number(o.default_value), json_number(o.min), json_number(o.max), o.whole ? "true" : "false",
                o.is_choice() ? fmt::format(", \"choices\": [{}]", choices) : std::string());
        }
        std::string needs_json;
        for (const model_input q : x->needs)
            needs_json += fmt::format("{}{{\"name\": {}, \"unit\": {}, \"meaning\": {}}}",
                                      needs_json.empty() ? "" : ", ", json_string(input_info(q).key),
                                      json_string(input_info(q).unit), json_string(input_info(q).meaning));
        const model_velocity_info& v = velocity_info(velocity_convention(*x));
        m += fmt::format("{}{{\"name\": {}, \"source\": {}, \"validity\": {}, \"velocity\": {}, "
                         "\"velocity_meaning\": {}, \"chief_inputs\": [{}], \"options\": [{}], \"lane_inputs\": [{}]}}",
                         m.empty() ? "" : ", ", json_string(x->name), json_string(x->source), json_string(x->validity),
                         json_string(v.name), json_string(v.meaning), inputs, options, needs_json);
    }
    for (const rule_id x : rule_registry()) {
        std::string keys;
        for (const rule_input q : x->needs)
            keys += fmt::format("{}{}", keys.empty() ? "" : ", ", json_string(input_info(q).key));
        r += fmt::format("{}{{\"name\": {}, \"solves\": {}, \"needs\": [{}], \"source\": {}, \"validity\": {}}}",
                         r.empty() ? "" : ", ", json_string(x->name), json_string(solved(*x)), keys,
                         json_string(x->source), json_string(x->validity));
    }
    std::string f;
    for (const force_id x : force_registry()) {
        std::string options;
        for (const force_option* o : options_of_force(x->name))
            options += fmt::format("{}{{\"name\": {}, \"unit\": {}, \"default\": {}, \"domain\": {}, \"meaning\": {}}}",
                                   options.empty() ? "" : ", ", json_string(o->name), json_string(o->unit),
                                   json_string(o->default_text), json_string(force_option_domain(*o)),
                                   json_string(o->meaning));
        std::string parameters;
        for (const force_parameter& q : force_parameters)
            if (q.force == x->name)
                parameters +=
                    fmt::format("{}{{\"key\": {}, \"unit\": {}, \"default\": {}, \"domain\": {}, \"meaning\": {}}}",
                                parameters.empty() ? "" : ", ", json_string(q.key), json_string(q.domain.unit),
                                json_number(q.default_value), json_string(q.domain.interval()), json_string(q.meaning));
        f += fmt::format("{}{{\"name\": {}, \"required\": {}, \"source\": {}, \"validity\": {}, \"options\": [{}], "
                         "\"parameters\": [{}]}}",
                         f.empty() ? "" : ", ", json_string(x->name), x->required ? "true" : "false",
                         json_string(x->source), json_string(x->validity), options, parameters);
    }
    fmt::print("{{\"models\": [{}], \"rules\": [{}], \"forces\": [{}]}}\n", m, r, f);
}

// Markdown tables for docs/studies.md (between its "generated by relmc models --markdown" markers).
void print_markdown()
{
    auto cell = [](std::string_view s) {
        std::string out;
        for (char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
        return out;
    };
    fmt::print("| model | source | valid | velocity it returns | reads besides the osculating chief |\n"
               "|---|---|---|---|---|\n");
    for (const model_id x : model_registry()) {
        std::string extra = chief_inputs(*x);
        const std::string opts = options_text(*x);
        if (!opts.empty()) extra += (extra.empty() ? "options: " : "; options: ") + opts;
        const std::string lane = lane_inputs_text(*x);
        if (!lane.empty()) extra += (extra.empty() ? "per-lane inputs: " : "; per-lane inputs: ") + lane;
        fmt::print("| `{}` | {} | {} | `{}` | {} |\n", x->name, cell(x->source), cell(x->validity),
                   velocity_info(velocity_convention(*x)).name, extra.empty() ? "-" : cell(extra));
    }
    fmt::print("\n| rule | solves | source | valid |\n|---|---|---|---|\n");
    for (const rule_id x : rule_registry())
        fmt::print("| `{}` | {}{} | {} | {} |\n", x->name, solved(*x),
                   x->needs.empty() ? std::string() : fmt::format(" (needs `{}`)", needs(*x)), cell(x->source),
                   cell(x->validity));
    fmt::print("\n| force (`[truth] forces`) | source | valid | options (`[truth.<force>]`; `[truth]` parameters) |\n"
               "|---|---|---|---|\n");
    for (const force_id x : force_registry()) {
        const std::string opts = force_settings_text(x->name);
        fmt::print("| `{}`{} | {} | {} | {} |\n", x->name, x->required ? " (required)" : "", cell(x->source),
                   cell(x->validity), opts.empty() ? "-" : cell(opts));
    }
}

void print_text()
{
    fmt::print("Prediction models (relmc propagate --model NAME; [models] list in a study). Each takes the osculating\n"
               "relative velocity and returns its velocity in the convention it declares:\n");
    for (const model_velocity_info& v : model_velocities) fmt::print("  {:<20} {}\n", v.name, v.meaning);
    fmt::print("\n");
    for (const model_id x : model_registry()) {
        fmt::print("  {:<20} {}\n  {:<20} valid: {}\n", x->name, x->source, "", x->validity);
        fmt::print("  {:<20} velocity: {}\n", "", velocity_info(velocity_convention(*x)).name);
        if (!x->chief_inputs.empty()) fmt::print("  {:<20} reads: {}\n", "", chief_inputs(*x));
        if (!x->options.empty()) fmt::print("  {:<20} options: {}\n", "", options_text(*x));
        if (!x->needs.empty())
            fmt::print("  {:<20} per-lane inputs (from a study's truth): {}\n", "", lane_inputs_text(*x));
    }
    fmt::print("  {:<20} numerical integration, forces {}\n", "truth", force_names());
    for (const truth_integrator i : all_truth_integrators)
        fmt::print("  {:<20} --integrator {}: {}\n", "", to_string(i), describe(i));
    fmt::print("\n");
    fmt::print("Initialization rules (relmc init --rule NAME; [initializations] in a study):\n");
    for (const rule_id x : rule_registry())
        fmt::print("  {:<16} solves {:<9} {}\n  {:<16}        {:<9} valid: {}{}\n", x->name, solved(*x), x->source, "",
                   "", x->validity,
                   x->needs.empty() ? std::string() : fmt::format(" (needs --param {}=..)", needs(*x)));
    fmt::print("\nForces of the truth (--forces A,B; [truth] forces in a study):\n");
    for (const force_id x : force_registry()) {
        fmt::print("  {:<16} {}{}\n  {:<16} valid: {}\n", x->name, x->source, x->required ? " (required)" : "", "",
                   x->validity);
        if (const std::string opts = force_options_text(x->name); !opts.empty())
            fmt::print("  {:<16} options ([truth.{}], --force-option {}.NAME=VALUE): {}\n", "", x->name, x->name, opts);
        if (const std::string params = force_parameters_text(x->name); !params.empty())
            fmt::print("  {:<16} parameters ([truth] KEY, --KEY): {}\n", "", params);
    }
    fmt::print("  {:<16} [truth] epoch (--epoch): UTC, ISO 8601, for gravity_field, drag, srp, sun and moon\n", "");
}

} // namespace

void add_models_command(CLI::App& app)
{
    auto json = std::make_shared<bool>(false);
    auto markdown = std::make_shared<bool>(false);
    auto* cmd = app.add_subcommand("models", "List the prediction models, initialization rules and truth forces");
    cmd->add_flag("--json", *json, "Print JSON");
    cmd->add_flag("--markdown", *markdown, "Print the Markdown tables of docs/studies.md")->excludes("--json");
    cmd->callback([json, markdown] {
        if (*json)
            print_json();
        else if (*markdown)
            print_markdown();
        else
            print_text();
    });
}

} // namespace relmc::cli
