// Study-file parsing and validation (see study.hpp and docs/studies.md): the file's sections in order, the small
// ones here ([study], [sampling], [constants], [time], [output], [control]) and the checks across sections. The TOML
// readers: toml_fields.hpp; [chief] and [deputy]: study_parameters.cpp; [models] and [truth]: study_models_truth.cpp.
#include "relmc/engine/study/study.hpp"

#include "study/study_sections.hpp"

#include "relmc/kernels/forces/epoch.hpp"

#include "relmc/engine/study/domains.hpp"
#include "relmc/engine/study/input_file.hpp"
#include "relmc/kernels/forces/force_registry.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>

namespace relmc {

namespace {

std::string format_message(const std::string& file, int line, int column, const std::string& key,
                           const std::string& reason)
{
    std::string out = file;
    if (line > 0) {
        out += fmt::format(":{}", line);
        if (column > 0) out += fmt::format(":{}", column);
    }
    out += ": ";
    if (!key.empty()) out += key + ": ";
    out += reason;
    return out;
}

} // namespace

study_error::study_error(std::string file, int line, int column, std::string key, std::string reason)
    : std::runtime_error(format_message(file, line, column, key, reason)), file_(std::move(file)), line_(line),
      column_(column), key_(std::move(key)), reason_(std::move(reason))
{
}

std::string_view name(sampling_method m) noexcept
{
    switch (m) {
    case sampling_method::random:
        return "random";
    case sampling_method::lhs:
        return "lhs";
    case sampling_method::sobol:
        return "sobol";
    }
    return "?";
}

namespace {

// Upper limits that keep index arithmetic exact and runs finite.
constexpr std::uint64_t max_total_samples = std::uint64_t{1} << 48;
constexpr std::uint64_t max_sobol_samples = std::uint64_t{1} << 32;

// --- sections -------------------------------------------------------------------------------------------------

constexpr std::array<std::string_view, 11> section_names{"study",  "sampling",        "constants", "chief",
                                                         "deputy", "initializations", "models",    "truth",
                                                         "time",   "output",          "control"};

bool valid_name(std::string_view s)
{
    if (s.empty()) return false;
    return std::all_of(s.begin(), s.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
               c == '.';
    });
}

void parse_study_section(const parser& p, const section& sec, study& st, std::optional<field>& samples_field)
{
    sec.allow_only({"name", "seed", "samples", "description"});
    const field fname = sec.require("name", "a short identifier of the study");
    st.name = get_string(p, fname);
    if (!valid_name(st.name) || st.name.front() == '.' || st.name.front() == '-' || st.name.size() > max_name_length)
        p.fail(fname, fmt::format("name must start with a letter, a digit or '_', use only letters, digits, '_', '-' "
                                  "and '.', and have at most {} characters (it names the default output file)",
                                  max_name_length));
    const field fseed = sec.require("seed", "the integer seed of the random draws");
    st.seed = get_count(p, fseed, 0, "seed");
    if (auto f = sec.get("samples")) {
        st.samples = get_count(p, *f, 1, "samples");
        samples_field = f;
    }
    if (auto f = sec.get("description")) st.description = get_string(p, *f);
}

void parse_sampling_section(const parser& p, const section& sec, study& st)
{
    sec.allow_only({"method", "scramble"});
    if (auto f = sec.get("method")) {
        const std::string m = get_choice(p, *f, std::array{"random", "lhs", "sobol"}, "sampling method");
        st.method = m == "lhs" ? sampling_method::lhs : m == "sobol" ? sampling_method::sobol : sampling_method::random;
    }
    if (auto f = sec.get("scramble")) {
        st.scramble = get_bool(p, *f);
        if (st.method != sampling_method::sobol) p.fail(*f, "scramble applies to method = \"sobol\" only");
    }
}

void parse_constants_section(const parser& p, const section& sec, study& st)
{
    sec.allow_only({"preset", "mu_m3ps2", "re_m", "j2"});
    if (auto f = sec.get("preset")) {
        std::vector<std::string> names;
        for (const auto& c : constant_presets) names.emplace_back(c.name);
        st.constants_preset = get_choice(p, *f, names, "constants preset");
        st.consts = *constants_preset(st.constants_preset);
    }
    if (auto f = sec.get("mu_m3ps2")) st.consts.mu = get_in_domain(p, *f, domains::mu);
    if (auto f = sec.get("re_m")) st.consts.r_e = get_in_domain(p, *f, domains::r_e);
    if (auto f = sec.get("j2")) st.consts.j2 = get_in_domain(p, *f, domains::j2);
}

void parse_time_section(const parser& p, const section& sec, study& st)
{
    if (!sec.present()) p.fail_at({}, "[time]", "missing section (orbits and points_per_orbit, or t_s)");
    sec.allow_only({"orbits", "points_per_orbit", "t_s"});
    const auto ft = sec.get("t_s");
    const auto fo = sec.get("orbits");
    const auto fp = sec.get("points_per_orbit");
    if (ft) {
        if (fo) p.fail(*fo, "give either t_s or orbits (with points_per_orbit), not both");
        if (fp) p.fail(*fp, "points_per_orbit goes with orbits, not with t_s");
        const toml::array& arr = get_array(p, *ft, "times");
        if (arr.size() > max_time_points) p.fail(*ft, fmt::format("more than {} output times", max_time_points));
        st.time.explicit_times = true;
        for (std::size_t j = 0; j < arr.size(); ++j) {
            const field el = element(*ft, j, *arr.get(j));
            const double t = get_in_domain(p, el, domains::time_s);
            if (!st.time.t_s.empty() && !(t > st.time.t_s.back())) p.fail(el, "times must be strictly increasing");
            st.time.t_s.push_back(t);
        }
        return;
    }
    if (!fo) p.fail_at(sec.pos, "[time]", "missing key orbits (or t_s)");
    st.time.orbits = get_count(p, *fo, 1, "orbits");
    if (st.time.orbits > max_orbits) p.fail(*fo, fmt::format("orbits must be <= {}", max_orbits));
    st.time.points_per_orbit = 64;
    if (fp) st.time.points_per_orbit = get_count(p, *fp, 1, "points_per_orbit");
    if (st.time.orbits > max_time_points || st.time.points_per_orbit > max_time_points ||
        st.time.orbits * st.time.points_per_orbit > max_time_points)
        p.fail(fp ? *fp : *fo, fmt::format("orbits * points_per_orbit must be <= {}", max_time_points));
    // The grid t_k = k T / points_per_orbit (sampling.cpp output_times) with the chief's period T = 2 pi sqrt(a^3 /
    // mu) over every a the study can take: its last time within the output time's domain, its first step above
    // zero, so that every time is finite and the grid increasing.
    const double a_max = st.chief_by_perigee_altitude
                             ? (st.consts.r_e + st.param(param_id::hp).max_value()) /
                                   (1.0 - (st.param(param_id::e).present ? st.param(param_id::e).max_value() : 0.0))
                             : st.param(param_id::a).max_value();
    const double a_min = st.chief_by_perigee_altitude ? st.consts.r_e + st.param(param_id::hp).min_value()
                                                      : st.param(param_id::a).min_value();
    const double t_last =
        static_cast<double>(st.time.orbits) * two_pi * std::sqrt(a_max / st.consts.mu * a_max * a_max);
    const double t_step =
        two_pi * std::sqrt(a_min / st.consts.mu * a_min * a_min) / static_cast<double>(st.time.points_per_orbit);
    if (!domains::time_s.contains(t_last) || !(t_step >= std::numeric_limits<double>::min()))
        p.fail(*fo, fmt::format("the last output time, orbits x 2 pi sqrt(a^3 / mu) = {:g} s at the largest a_m and "
                                "[constants] mu_m3ps2 = {:g}, is outside {}",
                                t_last, st.consts.mu, domains::time_s.interval()));
}

void parse_output_section(const parser& p, const section& sec, study& st, std::optional<field>& traj_field)
{
    sec.allow_only({"path", "trajectories", "trajectories_of"});
    st.output.path = st.name + ".h5";
    if (auto f = sec.get("path")) {
        st.output.path = get_string(p, *f);
        if (st.output.path.empty()) p.fail(*f, "path must not be empty");
    }
    if (auto f = sec.get("trajectories")) {
        st.output.per_sweep_point = get_count(p, *f, 0, "trajectories");
        traj_field = f;
    }
    if (auto f = sec.get("trajectories_of"))
        st.output.trajectories_of = get_choice(p, *f, std::array{"valid", "all"}, "trajectories_of") == "all"
                                        ? trajectory_choice::all
                                        : trajectory_choice::valid;
}

// [control] (optional): Hou sec. 4 loose control (hou_control.hpp). Needs the [time] grid in chief revolutions.
void parse_control_section(const parser& p, const section& sec, study& st)
{
    if (!sec.present()) return;
    sec.allow_only({"every_revs", "apply", "control_f_deg", "points_per_orbit"});
    st.control.enabled = true;
    const field fk = sec.require("every_revs", "chief revolutions between maneuvers");
    st.control.every_revs = get_count(p, fk, 3, "every_revs");
    if (auto f = sec.get("apply")) st.control.apply = get_bool(p, *f);
    if (auto f = sec.get("control_f_deg")) {
        st.control.f_given = true;
        st.control.f_control = get_in_domain(p, *f, domains::control_f_deg) * deg;
    }
    if (st.time.explicit_times)
        p.fail_at(sec.pos, "[control]",
                  "needs [time] orbits and points_per_orbit (the drift estimate averages whole revolutions), not t_s");
    if (st.control.every_revs >= st.time.orbits)
        p.fail(fk, fmt::format("every_revs must be < [time] orbits = {} (at least one maneuver)", st.time.orbits));
    if (auto f = sec.get("points_per_orbit")) {
        st.control.points_per_orbit = get_count(p, *f, 8, "points_per_orbit");
        if (st.control.points_per_orbit > 4096) p.fail(*f, "points_per_orbit must be <= 4096");
    }
    if (st.control.points_per_orbit % st.time.points_per_orbit != 0) {
        const auto f = sec.get("points_per_orbit");
        const std::string why = fmt::format("the control grid ({} points per orbit) must contain the [time] grid: "
                                            "a multiple of [time] points_per_orbit = {}",
                                            st.control.points_per_orbit, st.time.points_per_orbit);
        if (f) p.fail(*f, why);
        p.fail_at(sec.pos, "[control]", why);
    }
}

// Unknown top-level entries first: a misspelt section would otherwise hide behind a "missing section".
void check_top_level_entries(const parser& p, const toml::table& root)
{
    for (auto&& [k, v] : root) {
        const bool known = std::find(section_names.begin(), section_names.end(), k.str()) != section_names.end();
        if (!known) {
            if (v.is_table())
                p.fail_at(k.source().begin, fmt::format("[{}]", k.str()),
                          "unknown section (sections: study, sampling, constants, chief, deputy, initializations, "
                          "models, truth, time, output, control)");
            p.fail_at(k.source().begin, std::string(k.str()),
                      "unknown top-level key (every key belongs in a section such as [study])");
        }
        if (!v.is_table())
            p.fail(field{&v, k.source().begin, std::string(k.str())},
                   fmt::format("expected a section [{}], not a value", k.str()));
    }
}

// Where later checks point: [study] (and its samples), [initializations] rules, [output] trajectories.
struct checked_fields {
    toml::source_position study_pos{};
    std::optional<field> samples, trajectories;
    field rules;
};

// Every section into st, in the order of docs/studies.md.
checked_fields parse_sections(const parser& p, const toml::table& root, study& st)
{
    auto get_section = [&](std::string_view name) {
        section s;
        s.p = &p;
        s.name = std::string(name);
        if (const auto* n = root.get(name)) {
            s.tbl = n->as_table();
            s.pos = n->source().begin;
        }
        return s;
    };
    checked_fields cf;
    const section s_study = get_section("study");
    if (!s_study.present()) p.fail_at({}, "[study]", "missing section (name, seed, samples)");
    cf.study_pos = s_study.pos;
    parse_study_section(p, s_study, st, cf.samples);
    parse_sampling_section(p, get_section("sampling"), st);
    parse_constants_section(p, get_section("constants"), st);
    parse_chief_section(p, get_section("chief"), st);
    parse_deputy_section(p, get_section("deputy"), st);

    const section s_init = get_section("initializations");
    if (!s_init.present()) p.fail_at({}, "[initializations]", "missing section (rules = [...])");
    s_init.allow_only({"rules"});
    cf.rules = s_init.require("rules", "list of initialization rule names");
    st.rules = parse_names<rule_id>(p, cf.rules, rule_from_name, rule_names, "rule");

    parse_models_section(p, get_section("models"), st);

    parse_truth_section(p, get_section("truth"), st);
    parse_time_section(p, get_section("time"), st);
    parse_output_section(p, get_section("output"), st, cf.trajectories);
    parse_control_section(p, get_section("control"), st);
    if (st.control.enabled && depends_on_spacecraft(st.truth.forces))
        p.fail_at(get_section("control").pos, "[control]",
                  "the loose control runs with position-only forces: drop drag and srp from [truth] forces");
    return cf;
}

// A rule's per-sample inputs (models.hpp rule_inputs) must be given: e.g. a circle design needs its radius.
void check_rule_inputs_given(const parser& p, const field& rules, const study& st)
{
    for (std::size_t j = 0; j < st.rules.size(); ++j)
        for (const rule_input q : st.rules[j]->needs)
            if (!st.param(param_of(q)).present)
                p.fail(element(rules, j, *rules.node->as_array()->get(j)),
                       fmt::format("this rule needs [deputy] {} ({})", input_info(q).key, input_info(q).meaning));
}

// The sweep and sampling structure derived from the parameters (swept and random ones, sweep points, total
// samples), each count within its limit.
void derive_sampling_structure(const parser& p, const checked_fields& cf, study& st)
{
    const toml::source_position study_pos = cf.study_pos;
    for (const param_info& param : param_catalogue()) {
        const parameter& prm = st.param(param.id);
        if (!prm.present) continue;
        if (prm.swept()) st.swept.push_back(param.id);
        if (prm.random()) st.random.push_back(param.id);
    }
    st.sweep_points = 1;
    for (param_id id : st.swept) {
        const auto n = static_cast<std::uint64_t>(st.param(id).values.size());
        if (st.sweep_points > max_total_samples / n)
            p.fail_at(study_pos, "[study]",
                      fmt::format("the sweep has more than {} points (at {})", max_total_samples, info(id).key));
        st.sweep_points *= n;
    }
    if (st.random.empty() && st.samples > 1)
        p.fail(*cf.samples, "no parameter is a distribution, so every sweep point would repeat identically; "
                            "use samples = 1 or give a distribution");
    if (st.samples > max_total_samples / st.sweep_points)
        p.fail(
            cf.samples ? *cf.samples : field{nullptr, study_pos, "[study]"},
            fmt::format("sweep points * samples = {} * {} exceeds {}", st.sweep_points, st.samples, max_total_samples));
    if (st.method == sampling_method::sobol && st.samples > max_sobol_samples)
        p.fail(*cf.samples,
               fmt::format("method = \"sobol\" allows at most {} samples per sweep point", max_sobol_samples));
    st.total_samples = st.sweep_points * st.samples;
}

// [output] trajectories: a count per sweep point, within the samples and the stored-trajectory limit.
void check_trajectory_count(const parser& p, const checked_fields& cf, study& st)
{
    if (st.output.per_sweep_point > st.samples)
        p.fail(*cf.trajectories,
               fmt::format("trajectories must be <= [study] samples ({}): it is a count per sweep point", st.samples));
    if (st.output.per_sweep_point > max_trajectories / st.sweep_points)
        p.fail(*cf.trajectories, fmt::format("trajectories x sweep points = {} x {} exceeds {} stored trajectories",
                                             st.output.per_sweep_point, st.sweep_points, max_trajectories));
    if (st.output.per_sweep_point == 0) st.output.selection.emplace(); // nothing to select
}

study parse_table(const parser& p, const toml::table& root, std::string_view text)
{
    check_top_level_entries(p, root);
    study st;
    st.file = p.file();
    st.text = std::string(text);
    const checked_fields cf = parse_sections(p, root, st);
    check_rule_inputs_given(p, cf.rules, st);
    derive_sampling_structure(p, cf, st);
    check_trajectory_count(p, cf, st);
    return st;
}

} // namespace

std::string model_with_options(const model_entry& model, std::span<const double> values)
{
    assert(values.size() == model.options.size());
    std::string s;
    for (std::size_t q = 0; q < model.options.size(); ++q)
        s += model.options[q].is_choice()
                 ? fmt::format("{}{} = {}", s.empty() ? "" : ", ", model.options[q].name,
                               choice_name(model.options[q], values[q]))
                 : fmt::format("{}{} = {:g}", s.empty() ? "" : ", ", model.options[q].name, values[q]);
    return s.empty() ? std::string(model.name) : fmt::format("{} ({})", model.name, s);
}

std::string option_domain(const model_option& o)
{
    if (o.is_switch()) return "a switch: true / false (or 1 / 0)";
    if (o.is_choice()) {
        std::string s = "one of ";
        for (std::size_t k = 0; k < o.choices.size(); ++k) s += fmt::format("{}\"{}\"", k ? ", " : "", o.choices[k]);
        return s;
    }
    return fmt::format("{} in [{:g}, {:g}]", o.whole ? "a whole number" : "a number", o.min, o.max);
}

study parse_study_text(std::string_view text, std::string_view pseudo_path)
{
    const parser p{std::string(pseudo_path)};
    toml::table root;
    try {
        root = toml::parse(text, pseudo_path);
    } catch (const toml::parse_error& err) {
        throw study_error(std::string(pseudo_path), static_cast<int>(err.source().begin.line),
                          static_cast<int>(err.source().begin.column), "",
                          fmt::format("TOML syntax error: {}", err.description()));
    }
    return parse_table(p, root, text);
}

study parse_study_file(const std::filesystem::path& path)
{
    std::string text;
    try {
        text = read_input_file(path, max_study_bytes, "study file");
    } catch (const input_file_error& e) {
        throw study_error(path.string(), 0, 0, "",
                          e.io() ? fmt::format("cannot read the study file ({})", e.what()) : std::string(e.what()));
    }
    return parse_study_text(text, path.string());
}

} // namespace relmc
