// The registry: every prediction model and initialization rule, one line each, in the order `relmc models` lists
// them, and the lists of models with a rolling velocity or a domain (below). An entry is defined in its kernel's
// source file (name, source, validity, inputs, kernel); this file only lists it (dispatch.cpp calls it).
// docs/adding-a-model.md: adding a model is its header, its source, its test and two lines here (the include and
// the entry's address).
#include "relmc/kernels/core/models.hpp"

#include "relmc/kernels/elements/j2_mean_elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include "relmc/kernels/models/cw.hpp"
#include "relmc/kernels/models/gim_alfriend.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"
#include "relmc/kernels/models/koenig_j2_drag.hpp"
#include "relmc/kernels/models/koenig_j2_drag_eccentric.hpp"
#include "relmc/kernels/models/lawden_periodic.hpp"
#include "relmc/kernels/models/schweighart_sedwick.hpp"
#include "relmc/kernels/models/yamanaka_ankersen.hpp"
#include "relmc/kernels/models/zhang_exact.hpp"
#include "relmc/kernels/models/zhang_first_order.hpp"
#include "relmc/kernels/rules/circle_designs.hpp"
#include "relmc/kernels/rules/energy_match.hpp"
#include "relmc/kernels/rules/j2_rules.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace relmc {

namespace {

// One entry a line, so that adding one is a one-line change.
// clang-format off
constexpr model_id models[] = {
    &cw_model,
    &zhang_exact_model,
    &zhang_first_order_model,
    &lawden_periodic_model,
    &yamanaka_ankersen_model,
    &schweighart_sedwick_model,
    &koenig_j2_model,
    &koenig_j2_drag_eccentric_model,
    &koenig_j2_drag_model,
    &gim_alfriend_model,
};
// The models whose domain excludes the critical inclination (models.hpp, outside_domain).
constexpr model_id critical_inclination_models[] = {&koenig_j2_model, &koenig_j2_drag_eccentric_model,
                                                    &koenig_j2_drag_model, &gim_alfriend_model};
// The models whose domain excludes chiefs within equatorial_margin_deg of i = 0 and 180 deg (models.hpp,
// outside_domain).
constexpr model_id non_equatorial_models[] = {&koenig_j2_model, &koenig_j2_drag_eccentric_model, &koenig_j2_drag_model,
                                              &gim_alfriend_model};
// The models whose domain excludes a circular chief, e = 0 (models.hpp, outside_domain).
constexpr model_id noncircular_models[] = {&gim_alfriend_model};
// The models whose domain is a chief of mean e >= koenig_eccentric_min_e (models.hpp, outside_domain); the mean
// elements are those the model reads (its option mean_map: Brouwer-Lyddane mean, or the osculating ones).
constexpr model_id eccentric_chief_models[] = {&koenig_j2_drag_eccentric_model};
// The models whose output velocity is j2_rolling (models.hpp, model_velocity); every other model's is osculating.
constexpr model_id j2_rolling_models[] = {&koenig_j2_model, &koenig_j2_drag_eccentric_model, &koenig_j2_drag_model,
                                          &gim_alfriend_model};
// clang-format on

state6 given_rule(const constants& /*c*/, const elements& /*chief*/, const state6& rel_H,
                  const rule_params& /*p*/) noexcept
{
    return rel_H;
}

} // namespace

constexpr rule_entry given_init{"given", "all six components given", "any", solves_none, {}, given_rule};

namespace {

// clang-format off
constexpr rule_id rules[] = {
    &given_init,
    &cw_no_drift_init,
    &energy_match_init,
    &zhang_circle_init,
    &hill_circle_init,
    &lawden_periodic_init,
    &j2_rule1_init,
    &j2_rule1_nl_init,
    &j2_rule2_init,
    &j2_rule2_nl_init,
};
// clang-format on

template <class Id> std::optional<Id> find_by_name(std::span<const Id> all, std::string_view name) noexcept
{
    const auto it = std::find_if(all.begin(), all.end(), [&](Id x) { return x->name == name; });
    if (it == all.end()) return std::nullopt;
    return *it;
}

template <class Id> std::string names_of(std::span<const Id> all)
{
    std::string s;
    for (Id x : all) (s += s.empty() ? "" : ", ") += x->name;
    return s;
}

} // namespace

std::span<const model_id> model_registry() noexcept
{
    return models;
}
std::span<const rule_id> rule_registry() noexcept
{
    return rules;
}
std::optional<model_id> model_from_name(std::string_view name) noexcept
{
    return find_by_name(model_registry(), name);
}
std::optional<rule_id> rule_from_name(std::string_view name) noexcept
{
    return find_by_name(rule_registry(), name);
}
std::string model_names()
{
    return names_of(model_registry());
}
std::string rule_names()
{
    return names_of(rule_registry());
}
bool rule_needs(const rule_entry& r, rule_input q) noexcept
{
    return std::find(r.needs.begin(), r.needs.end(), q) != r.needs.end();
}
std::optional<rule_input> rule_input_from_key(std::string_view key) noexcept
{
    for (const rule_input_info& x : rule_inputs)
        if (x.key == key) return x.id;
    return std::nullopt;
}

model_velocity velocity_convention(const model_entry& m) noexcept
{
    return std::find(std::begin(j2_rolling_models), std::end(j2_rolling_models), &m) != std::end(j2_rolling_models)
               ? model_velocity::j2_rolling
               : model_velocity::osculating;
}

vec3 model_frame_acceleration(const model_entry& m, const constants& c, const state6& chief_N) noexcept
{
    return velocity_convention(m) == model_velocity::j2_rolling ? accel_j2(c, chief_N.head<3>()) : vec3::Zero();
}

vec3 model_frame_rate(const model_entry& m, const constants& c, const state6& chief_N) noexcept
{
    return lvlh_from_chief(chief_N, model_frame_acceleration(m, c, chief_N)).omega_HN_H;
}

namespace {

// x in 4 significant digits, for messages.
std::string g4(double x)
{
    std::array<char, 32> b{};
    std::snprintf(b.data(), b.size(), "%.4g", x);
    return b.data();
}

template <std::size_t N> bool listed(const model_id (&list)[N], const model_entry& m) noexcept
{
    return std::find(std::begin(list), std::end(list), &m) != std::end(list);
}

// The chief's elements as model m reads them: the mean J2 elements (mean_j2_transform) unless its option mean_map is
// off, one lane through the transform kernel the model's dispatch runs.
elements chief_as_read(const model_entry& m, const constants& c, const elements& chief, std::span<const double> options)
{
    const std::optional<std::size_t> q = option_index(m, "mean_map");
    const bool mean = !q || (options.empty() ? m.options[*q].default_value : options[*q]) != 0.0;
    if (!mean) return chief;
    std::array<double, 6> in{}, out{};
    set_lane_elements({in, 1}, 0, chief);
    mean_j2_transform.kernel(c, {in, 1}, {out, 1});
    return lane_elements({out, 1}, 0);
}

} // namespace

std::string outside_domain(const model_entry& m, const elements& chief, const constants& c,
                           std::span<const double> options)
{
    constexpr double deg_per_rad = 180.0 / 3.14159265358979323846;
    const double i_deg = chief.i * deg_per_rad;
    if (listed(critical_inclination_models, m)) {
        constexpr double critical_deg = 63.43494882292201; // acos(1 / sqrt(5))
        const double off = std::min(std::fabs(i_deg - critical_deg), std::fabs(i_deg - (180.0 - critical_deg)));
        if (off < critical_inclination_margin_deg)
            return std::string(m.name) + " is outside its domain: i = " + g4(i_deg) + " deg is " + g4(off) +
                   " deg from the critical inclination (margin " + g4(critical_inclination_margin_deg) +
                   " deg: its mean-element map is singular there)";
    }
    if (listed(non_equatorial_models, m)) {
        const double off = std::min(i_deg, 180.0 - i_deg);
        if (off < equatorial_margin_deg)
            return std::string(m.name) + " is outside its domain: i = " + g4(i_deg) + " deg is " + g4(off) +
                   " deg from an equatorial orbit (margin " + g4(equatorial_margin_deg) +
                   " deg: its relative orbital elements divide by sin i)";
    }
    if (listed(noncircular_models, m) && chief.e == 0.0)
        return std::string(m.name) +
               " is outside its domain: e = 0 (it needs 0 < e < 1: its state transition divides by e)";
    if (listed(eccentric_chief_models, m)) {
        const double e = chief_as_read(m, c, chief, options).e;
        if (!(e >= koenig_eccentric_min_e))
            return std::string(m.name) + " is outside its domain: the chief's mean e = " + g4(e) + " is below " +
                   g4(koenig_eccentric_min_e) +
                   " (its circularization constraint needs an eccentric chief; koenig_j2_drag holds there)";
    }
    return {};
}

} // namespace relmc
