#include "relmc/engine/evaluate/case_values.hpp"

#include "relmc/engine/study/study.hpp"
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/kernels/forces/force_registry.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace relmc {

namespace {

// The study's [chief] keys (domains.hpp), in the order of elements: a, e, i, raan, argp, f.
constexpr std::array<std::pair<const char*, param_id>, 6> chief_keys{{{"a_m", param_id::a},
                                                                      {"e", param_id::e},
                                                                      {"i_deg", param_id::i},
                                                                      {"raan_deg", param_id::raan},
                                                                      {"argp_deg", param_id::argp},
                                                                      {"f_deg", param_id::f}}};

elements checked_chief(elements el, const constants& c)
{
    const double perigee = el.a * (1.0 - el.e);
    if (perigee <= c.r_e)
        throw input_error(fmt::format("--chief: perigee radius a_m (1 - e) = {:.1f} m is inside the Earth (R_E = {} m)",
                                      perigee, c.r_e));
    return el;
}

} // namespace

namespace {

// Why `text` is not a finite number in `d` ("" when it is; then v holds it): "'x' is not a number", "nan is not a
// finite number", "1e-320: gravitational parameter must be in ...". The one check of every number the command line
// reads, against the study parser's domains.
std::string number_violation(const std::string& text, const value_domain* d, double& v)
{
    if (text.empty()) return "no value";
    errno = 0;
    char* end = nullptr;
    v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size()) return fmt::format("'{}' is not a number", text);
    // ERANGE on underflow gives the subnormal (or zero) the text denotes, which domains then judge; on overflow
    // HUGE_VAL, refused with NaN and inf.
    if (!std::isfinite(v) || (errno == ERANGE && std::fabs(v) == HUGE_VAL))
        return fmt::format("{} is not a finite number", text);
    if (d != nullptr && !d->contains(v)) return fmt::format("{}: {}", text, d->reason());
    return {};
}

double checked_number(const std::string& flag, const std::string& key, const std::string& text, const value_domain* d)
{
    if (text.empty()) throw input_error(fmt::format("{}: {} has no value", flag, key));
    double v = 0.0;
    if (const std::string why = number_violation(text, d, v); !why.empty())
        throw input_error(fmt::format("{}: {} = {}", flag, key, why));
    return v;
}

} // namespace

double parse_number(const std::string& flag, const std::string& key, const std::string& text)
{
    return checked_number(flag, key, text, nullptr);
}

double parse_in_domain(const std::string& flag, const std::string& key, const std::string& text, const value_domain& d)
{
    return checked_number(flag, key, text, &d);
}

std::string domain_violation(const std::string& text, const value_domain& d)
{
    double v = 0.0;
    return number_violation(text, &d, v);
}

std::string threads_violation(const std::string& text)
{
    int v = -1;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec == std::errc() && ptr == end && v >= 0 && v <= max_threads) return {};
    return fmt::format("{}: expected a whole number in [0, {}] (0: all cores)", text, max_threads);
}

double check_in_domain(const std::string& flag, const std::string& key, double v, const value_domain& d)
{
    if (d.contains(v)) return v;
    if (!std::isfinite(v)) throw input_error(fmt::format("{}: {} = {} is not a finite number", flag, key, v));
    throw input_error(fmt::format("{}: {} = {}: {}", flag, key, v, d.reason()));
}

elements chief_from_values(const keyed_values& items, const constants& c)
{
    std::array<std::optional<double>, 6> given{};
    for (const auto& item : items) {
        const std::string& key = item.first; // a plain reference: clang 14 (the fuzz build) captures no bindings
        const double value = item.second;
        const auto it =
            std::find_if(chief_keys.begin(), chief_keys.end(), [&key](const auto& k) { return key == k.first; });
        if (it == chief_keys.end())
            throw input_error(
                fmt::format("--chief: unknown element '{}' (expected a_m, e, i_deg, raan_deg, argp_deg, f_deg)", key));
        const auto q = static_cast<std::size_t>(it - chief_keys.begin());
        if (given[q]) throw input_error(fmt::format("--chief: {} is given twice", key));
        given[q] = check_in_domain("--chief", key, value, param_domain(it->second));
    }
    if (!given[0]) throw input_error("--chief: a_m (semi-major axis, m) is missing");
    if (!given[1]) throw input_error("--chief: e (eccentricity) is missing");
    return checked_chief({*given[0], *given[1], given[2].value_or(0.0) * deg, given[3].value_or(0.0) * deg,
                          given[4].value_or(0.0) * deg, given[5].value_or(0.0) * deg},
                         c);
}

double check_deputy_component(std::size_t j, double v)
{
    const value_domain& d = param_domain(static_cast<param_id>(index(param_id::x) + j));
    return d.contains(v) ? v : check_in_domain("--deputy", deputy_keys[j], v, d);
}

deputy_components deputy_from_values(const keyed_values& items)
{
    deputy_components d{};
    for (const auto& [key, value] : items) {
        std::size_t j = 0;
        while (j < deputy_keys.size() && key != deputy_keys[j]) ++j;
        if (j == deputy_keys.size())
            throw input_error(
                fmt::format("--deputy: unknown component '{}' (expected x_m, y_m, z_m, vx_mps, vy_mps, vz_mps)", key));
        if (d[j]) throw input_error(fmt::format("--deputy: {} is given twice", key));
        d[j] = check_deputy_component(j, value);
    }
    return d;
}

rule_params rule_params_from_values(const keyed_values& items, rule_id rule)
{
    std::string known;
    for (const rule_input_info& q : rule_inputs) known += fmt::format("{}{}", known.empty() ? "" : ", ", q.key);
    rule_params p;
    std::vector<rule_input> given;
    for (const auto& [key, value] : items) {
        const auto q = rule_input_from_key(key);
        if (!q) throw input_error(fmt::format("--param: unknown parameter '{}' (expected {})", key, known));
        p[*q] = check_in_domain("--param", key, value, param_domain(param_of(*q)));
        given.push_back(*q);
    }
    for (const rule_input q : rule->needs)
        if (std::find(given.begin(), given.end(), q) == given.end())
            throw input_error(fmt::format("--param: rule {} needs {} ({}, {})", rule->name, input_info(q).key,
                                          input_info(q).meaning, input_info(q).unit));
    return p;
}

std::vector<double> model_options_from_texts(const keyed_texts& items, const model_entry& model)
{
    std::vector<double> values = default_options(model);
    for (const auto& [key, text] : items) {
        const auto q = option_index(model, key);
        if (!q)
            throw input_error(
                fmt::format("--option: {} has no option '{}' (options: {})", model.name, key, option_names(model)));
        const model_option& o = model.options[*q];
        const std::optional<double> v = o.is_choice() ? choice_value(o, text)
                                        : o.is_switch() && (text == "true" || text == "false")
                                            ? (text == "true" ? 1.0 : 0.0)
                                            : parse_number("--option", key, text);
        if (!v || !option_allows(o, *v))
            throw input_error(fmt::format("--option: {} = {}: {} takes {}", key, text, key, option_domain(o)));
        values[*q] = *v;
    }
    return values;
}

std::string constant_preset_names()
{
    std::string names;
    for (const named_constants& p : constant_presets) names += fmt::format("{}{}", names.empty() ? "" : ", ", p.name);
    return names;
}

constants resolve_constants(const std::string& preset, std::optional<double> mu, std::optional<double> re,
                            std::optional<double> j2)
{
    const auto base = constants_preset(preset);
    if (!base)
        throw input_error(
            fmt::format("--constants: unknown preset '{}' (expected {})", preset, constant_preset_names()));
    constants c = *base;
    auto check = [](const char* flag, double v, const value_domain& d) {
        if (!d.contains(v)) throw input_error(fmt::format("{} {:g}: {}", flag, v, d.reason()));
        return v;
    };
    if (mu) c.mu = check("--mu", *mu, domains::mu);
    if (re) c.r_e = check("--re", *re, domains::r_e);
    if (j2) c.j2 = check("--j2", *j2, domains::j2);
    return c;
}

velocity_frame velocity_frame_from_name(const std::string& text)
{
    if (text == "rotating") return velocity_frame::rotating;
    if (text == "inertial") return velocity_frame::inertial;
    throw input_error(fmt::format("--velocity: '{}' is neither rotating nor inertial", text));
}

void check_times(std::span<const double> t)
{
    for (std::size_t k = 0; k < t.size(); ++k)
        if (!domains::time_s.contains(t[k]))
            (void)check_in_domain("--t_s", fmt::format("time #{}", k + 1), t[k], domains::time_s);
    for (std::size_t k = 1; k < t.size(); ++k)
        if (t[k] < t[k - 1]) throw input_error("--t_s: times must be non-decreasing");
}

state6 assemble_deputy(const deputy_components& given, rule_id rule)
{
    const rule_entry& r = *rule;
    state6 rel = state6::Zero();
    for (std::size_t j = 0; j < 6; ++j) {
        if (r.solves[j]) continue;
        if (!given[j])
            throw input_error(
                fmt::format("--deputy: {} is missing (rule {} does not solve it)", deputy_keys[j], r.name));
        rel[static_cast<Eigen::Index>(j)] = *given[j];
    }
    return rel;
}

force_model forces_from_request(const force_request& r)
{
    force_model fm;
    switch_off_all_forces(fm);
    for (const std::string& f : r.names) {
        const auto x = force_from_name(f);
        if (!x) throw input_error(fmt::format("--forces: unknown force '{}' (expected {})", f, force_names()));
        if (fm.*((*x)->on)) throw input_error(fmt::format("--forces: {} is listed twice", f));
        fm.*((*x)->on) = true;
    }
    if (const auto x = missing_required_force(fm))
        throw input_error(fmt::format("--forces: {} is required (the other forces perturb it)", (*x)->name));
    for (std::size_t k = 0; k < force_parameters.size(); ++k) {
        const force_parameter& q = force_parameters[k];
        if (!q.domain.contains(r.parameters[k]))
            throw input_error(fmt::format("--{} {:g}: {}", q.key, r.parameters[k], q.domain.reason()));
        q.in(fm) = r.parameters[k] * q.to_si;
    }
    force_settings fs;
    fs.epoch_utc = r.epoch;
    fs.epoch_key = "--epoch";
    fs.base_dir = std::filesystem::current_path();
    for (const std::string& item : r.options) {
        const auto eq = item.find('='), dot = item.find('.');
        if (eq == std::string::npos || dot == std::string::npos || dot > eq)
            throw input_error(fmt::format("--force-option '{}': expected FORCE.NAME=VALUE", item));
        const std::string force = item.substr(0, dot), name = item.substr(dot + 1, eq - dot - 1),
                          value = item.substr(eq + 1);
        const force_option* q = find_force_option(force, name);
        if (q == nullptr) {
            std::string known;
            for (const force_option& k : force_options())
                (known += known.empty() ? "" : ", ") += fmt::format("{}.{}", k.force, k.name);
            throw input_error(fmt::format("--force-option '{}': unknown option (known: {})", item, known));
        }
        force_option_value v;
        if (q->text)
            v = value;
        else
            v = parse_number("--force-option", item, value);
        if (const std::string why = force_option_violation(*q, v); !why.empty())
            throw input_error(fmt::format("--force-option '{}': {}", item, why));
        fs.options[force][name] = v;
    }
    try {
        return configure_forces(fm, fs).model;
    } catch (const force_config_error& e) {
        throw input_error(e.option == "epoch" ? fmt::format("--epoch '{}': {}", r.epoch, e.reason)
                          : e.force.empty()   ? fmt::format("--forces: {}", e.reason)
                          : e.option.empty()  ? fmt::format("--force-option {}: {}", e.force, e.reason)
                                              : fmt::format("--force-option {}.{}: {}", e.force, e.option, e.reason));
    }
}

spacecraft_pair spacecraft_from_values(const std::array<double, 2>& cd, const std::array<double, 2>& cr)
{
    // The study's [chief] / [deputy] domains of the coefficients (the parameter catalogue, parameter.hpp).
    return {check_in_domain("--cd_area_over_mass", "chief", cd[0], param_domain(param_id::cd_chief)),
            check_in_domain("--cd_area_over_mass", "deputy", cd[1], param_domain(param_id::cd_deputy)),
            check_in_domain("--cr_area_over_mass", "chief", cr[0], param_domain(param_id::cr_chief)),
            check_in_domain("--cr_area_over_mass", "deputy", cr[1], param_domain(param_id::cr_deputy))};
}

} // namespace relmc
