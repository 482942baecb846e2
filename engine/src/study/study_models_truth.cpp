// What a study compares (docs/studies.md "[models]", "[truth]"): the prediction models with their options, and
// the truth's forces, their options, integrator, accuracy and epoch.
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

// An option value: a number in the option's domain; a switch (models.hpp) may also be written true / false, a choice
// is written by name.
double get_model_option(const parser& p, const field& f, const model_option& o)
{
    if (o.is_choice()) {
        const auto* name = f.node->as_string();
        const auto v = name ? choice_value(o, name->get()) : std::nullopt;
        if (!v) p.fail(f, fmt::format("{} takes {}", o.name, option_domain(o)));
        return *v;
    }
    if (const auto* b = f.node->as_boolean()) {
        if (!o.is_switch()) p.fail(f, fmt::format("{} takes {}, not true / false", o.name, option_domain(o)));
        return b->get() ? 1.0 : 0.0;
    }
    const double v = get_number(p, f);
    if (!option_allows(o, v)) p.fail(f, fmt::format("{} takes {}", o.name, option_domain(o)));
    return v;
}

// A force option's value as the study wrote it: text for text options, a number (integers too) for the others.
force_option_value get_force_option(const parser& p, const field& f, const force_option& o)
{
    force_option_value v;
    if (o.text) {
        if (f.node->as_string() == nullptr) p.fail(f, fmt::format("expected text ({})", force_option_domain(o)));
        v = get_string(p, f);
    } else {
        if (f.node->as_integer() == nullptr && f.node->as_floating_point() == nullptr)
            p.fail(f, fmt::format("expected a number ({})", force_option_domain(o)));
        v = get_number(p, f);
    }
    if (const std::string why = force_option_violation(o, v); !why.empty()) p.fail(f, why);
    return v;
}

// [models] list: the names given, or "all": every registered model in the registry's order (`relmc models`), so
// that a study of every model takes in a model registered later without an edit; less the names of exclude = [...].
std::vector<model_id> parse_model_list(const parser& p, const section& sec)
{
    const field list = sec.require("list", "list of prediction model names, or \"all\"");
    std::vector<model_id> models;
    if (const auto* all = list.node->as_string()) {
        if (all->get() != "all") p.fail(list, "expected a list of model names or \"all\"");
        const auto registry = model_registry();
        models.assign(registry.begin(), registry.end());
    } else {
        models = parse_names<model_id>(p, list, model_from_name, model_names, "model");
    }
    if (const auto ex = sec.get("exclude")) {
        const std::vector<model_id> out = parse_names<model_id>(p, *ex, model_from_name, model_names, "model");
        for (std::size_t j = 0; j < out.size(); ++j) {
            const auto at = std::find(models.begin(), models.end(), out[j]);
            if (at == models.end()) p.fail(element(*ex, j, *ex->node->as_array()->get(j)), "not in [models] list");
            models.erase(at);
        }
        if (models.empty()) p.fail(*ex, "excludes every model of [models] list");
    }
    return models;
}

} // namespace

// [models]: list (parse_model_list) and, for a listed model that declares options, a sub-table [models.<model>] of
// option values; the options not given keep their defaults (models.hpp).
void parse_models_section(const parser& p, const section& sec, study& st)
{
    if (!sec.present()) p.fail_at({}, "[models]", "missing section (list = [...])");
    st.models = parse_model_list(p, sec);
    st.model_options.clear();
    for (const model_id m : st.models) st.model_options.push_back(default_options(*m));
    for (auto&& [k, v] : *sec.tbl) {
        if (k.str() == "list" || k.str() == "exclude") continue;
        const field f{&v, k.source().begin, fmt::format("[models] {}", k.str())};
        const auto id = model_from_name(k.str());
        if (!id)
            p.fail(f,
                   fmt::format("unknown key (allowed in [models]: list, exclude, and a table of options for a listed "
                               "model: {})",
                               model_names()));
        const auto at = std::find(st.models.begin(), st.models.end(), *id);
        if (at == st.models.end()) p.fail(f, "options of a model that is not in [models] list");
        if ((*id)->options.empty()) p.fail(f, fmt::format("{} has no options", k.str()));
        const toml::table* tbl = v.as_table();
        if (tbl == nullptr)
            p.fail(f,
                   fmt::format("expected a table of options ([models.{}], options: {})", k.str(), option_names(**id)));
        std::vector<double>& values = st.model_options[static_cast<std::size_t>(at - st.models.begin())];
        for (auto&& [ok, ov] : *tbl) {
            const field of = sub(f, ok, ov);
            const auto q = option_index(**id, ok.str());
            if (!q) p.fail(of, fmt::format("unknown option of {} (options: {})", k.str(), option_names(**id)));
            values[*q] = get_model_option(p, of, (*id)->options[*q]);
        }
    }
}

namespace {

// [truth] forces: fm's switches (the registry's default forces without the key).
void parse_force_list(const parser& p, const std::optional<field>& forces_field, force_model& fm)
{
    switch_off_all_forces(fm);
    if (!forces_field) { // the default forces (force_registry.hpp default_force_names), as relmc propagate's
        for (const std::string& name : default_force_names()) fm.*((*force_from_name(name))->on) = true;
        return;
    }
    const toml::array& arr = get_array(p, *forces_field, "forces");
    for (std::size_t j = 0; j < arr.size(); ++j) {
        const field el = element(*forces_field, j, *arr.get(j));
        const auto x = force_from_name(get_string(p, el));
        if (!x) p.fail(el, fmt::format("unknown force (known: {})", force_names()));
        if (fm.*((*x)->on)) p.fail(el, "force listed twice");
        fm.*((*x)->on) = true;
    }
    if (const auto x = missing_required_force(fm))
        p.fail(*forces_field, fmt::format("forces must include \"{}\"", (*x)->name));
}

// [truth] accuracy, integrator, rtol, atol_m.
void parse_integrator_settings(const parser& p, const section& sec, study& st)
{
    if (auto f = sec.get("accuracy")) st.truth.accuracy = get_in_domain(p, *f, domains::accuracy);
    if (auto f = sec.get("integrator")) {
        std::array<std::string_view, all_truth_integrators.size()> names;
        std::transform(all_truth_integrators.begin(), all_truth_integrators.end(), names.begin(),
                       [](truth_integrator i) { return to_string(i); });
        st.truth.integrator = *truth_integrator_from_string(get_choice(p, *f, names, "integrator"));
    }
    if (auto f = sec.get("rtol")) st.truth.rtol = get_in_domain(p, *f, domains::rtol);
    if (auto f = sec.get("atol_m")) st.truth.atol_m = get_in_domain(p, *f, domains::atol_m);
}

// [truth] epoch (checked here, normalized by configure_forces) and a [truth.<force>] table of options a force.
void parse_force_settings(const parser& p, const section& sec, const std::optional<field>& epoch_field,
                          const force_model& fm, force_settings& fs)
{
    fs.base_dir = std::filesystem::path(p.file()).parent_path();
    if (epoch_field) {
        fs.epoch_utc = get_string(p, *epoch_field);
        try {
            (void)parse_epoch_utc(fs.epoch_utc);
        } catch (const std::invalid_argument& e) {
            p.fail(*epoch_field, e.what());
        }
    }
    for (const force_id force : force_registry()) {
        const auto f = sec.get(force->name);
        if (!f) continue;
        const toml::table* tbl = f->node->as_table();
        if (tbl == nullptr) p.fail(*f, fmt::format("expected a table of options ([truth.{}])", force->name));
        if (!(fm.*(force->on))) p.fail(*f, "options of a force that is not in [truth] forces");
        for (auto&& [k, v] : *tbl) {
            const field of{&v, k.source().begin, fmt::format("[truth.{}] {}", force->name, k.str())};
            const force_option* o = find_force_option(force->name, k.str());
            if (o == nullptr) {
                std::string names;
                for (const force_option* q : options_of_force(force->name))
                    (names += names.empty() ? "" : ", ") += q->name;
                p.fail(of, fmt::format("unknown option of {} (options: {})", force->name, names));
            }
            fs.options[std::string(force->name)][std::string(k.str())] = get_force_option(p, of, *o);
        }
    }
}

// A configuration configure_forces refused, reported at the option it concerns, else at the list of forces.
[[noreturn]] void fail_force_config(const parser& p, const section& sec, const std::optional<field>& forces_field,
                                    const std::optional<field>& epoch_field, const force_config_error& e)
{
    if (e.option == "epoch" && epoch_field) p.fail(*epoch_field, e.reason);
    if (!e.force.empty())
        if (const auto t = sec.get(e.force)) {
            if (const toml::table* tbl = t->node->as_table(); tbl != nullptr && !e.option.empty())
                if (const auto it = tbl->find(e.option); it != tbl->end())
                    p.fail(
                        field{&it->second, it->first.source().begin, fmt::format("[truth.{}] {}", e.force, e.option)},
                        e.reason);
            p.fail(*t, e.reason);
        }
    p.fail(forces_field ? *forces_field : field{nullptr, sec.pos, "[truth]"}, e.what());
}

} // namespace

void parse_truth_section(const parser& p, const section& sec, study& st)
{
    std::vector<std::string_view> allowed{"forces", "accuracy", "integrator", "rtol", "atol_m", "epoch"};
    for (const force_parameter& q : force_parameters) allowed.push_back(q.key);
    for (const force_id f : force_registry())
        if (!options_of_force(f->name).empty()) allowed.push_back(f->name);
    sec.allow_only(allowed);
    force_model fm = st.truth.forces;
    const std::optional<field> forces_field = sec.get("forces");
    parse_force_list(p, forces_field, fm);
    parse_integrator_settings(p, sec, st);
    for (const force_parameter& q : force_parameters)
        if (auto f = sec.get(q.key)) q.in(fm) = get_in_domain(p, *f, q.domain) * q.to_si;
    const std::optional<field> epoch_field = sec.get("epoch");
    parse_force_settings(p, sec, epoch_field, fm, st.truth.force_options);
    try {
        configured_forces cf = configure_forces(fm, st.truth.force_options);
        st.truth.forces = std::move(cf.model);
        st.truth.force_records = std::move(cf.records);
        st.truth.epoch_utc = std::move(cf.epoch_utc);
        // The RKN 8(6) is a method for y'' = F(t, y): under drag its stage velocities need tolerances 1000 times
        // tighter (truth_nystrom.cpp), 2.3x DOP853's force evaluations for the same accuracy
        // (tests/engine/study/test_truth_forces.cpp): without an integrator named, a study with drag runs DOP853.
        if (!sec.get("integrator") && depends_on_velocity(st.truth.forces))
            st.truth.integrator = truth_integrator::dop853;
    } catch (const force_config_error& e) {
        fail_force_config(p, sec, forces_field, epoch_field, e);
    }
}

} // namespace relmc
