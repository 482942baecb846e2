#include "case_input.hpp"

#include "relmc/engine/study.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace relmc::cli {

namespace {

constexpr std::array<const char*, 6> deputy_keys{"x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"};

std::string trim(std::string s)
{
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string{} : s.substr(b, e - b + 1);
}

} // namespace

std::vector<std::string> split_list(const std::string& text)
{
    std::vector<std::string> items;
    std::size_t pos = 0;
    while (true) {
        const std::size_t comma = text.find(',', pos);
        items.push_back(trim(text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos)));
        if (comma == std::string::npos) return items;
        pos = comma + 1;
    }
}

std::vector<std::string> split_nonempty_list(const std::string& flag, const std::string& text)
{
    std::vector<std::string> items = split_list(text);
    for (std::size_t k = 0; k < items.size(); ++k)
        if (items[k].empty())
            throw input_error(text.find_first_not_of(" \t") == std::string::npos
                                  ? fmt::format("{}: the list is empty", flag)
                                  : fmt::format("{}: item {} of '{}' is empty (a doubled or trailing comma?)", flag,
                                                k + 1, text.size() > 60 ? text.substr(0, 60) + "..." : text));
    return items;
}

key_values split_key_values(const std::string& flag, const std::string& text)
{
    key_values kv{flag, {}};
    if (text.empty()) return kv; // the flag not given
    for (const std::string& item : split_nonempty_list(flag, text)) {
        const std::size_t eq = item.find('=');
        if (eq == std::string::npos)
            throw input_error(fmt::format("{}: '{}' is not of the form key=value", flag, item));
        const std::string key = trim(item.substr(0, eq));
        for (const auto& [k, v] : kv.items)
            if (k == key) throw input_error(fmt::format("{}: {} is given twice", flag, key));
        kv.items.emplace_back(key, trim(item.substr(eq + 1)));
    }
    return kv;
}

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

std::vector<double> parse_times(const std::string& text)
{
    std::vector<double> t;
    for (const std::string& item : split_nonempty_list("--t_s", text))
        t.push_back(parse_in_domain("--t_s", fmt::format("time #{}", t.size() + 1), item, domains::time_s));
    for (std::size_t k = 1; k < t.size(); ++k)
        if (t[k] < t[k - 1]) throw input_error("--t_s: times must be non-decreasing");
    return t;
}

elements parse_chief(const std::string& text, const constants& c)
{
    const key_values kv = split_key_values("--chief", text);
    std::optional<double> a, e;
    elements el{};
    // The study's [chief] keys and domains (domains.hpp), read from one table.
    const std::array<std::pair<const char*, param_id>, 6> keys{{{"a_m", param_id::a},
                                                                {"e", param_id::e},
                                                                {"i_deg", param_id::i},
                                                                {"raan_deg", param_id::raan},
                                                                {"argp_deg", param_id::argp},
                                                                {"f_deg", param_id::f}}};
    for (const auto& item : kv.items) {
        const std::string& key = item.first;
        const std::string& value = item.second;
        const auto it = std::find_if(keys.begin(), keys.end(), [&key](const auto& k) { return key == k.first; });
        if (it == keys.end())
            throw input_error(
                fmt::format("--chief: unknown element '{}' (expected a_m, e, i_deg, raan_deg, argp_deg, f_deg)", key));
        const double v = parse_in_domain(kv.flag, key, value, param_domain(it->second));
        switch (it->second) {
        case param_id::a:
            a = v;
            break;
        case param_id::e:
            e = v;
            break;
        case param_id::i:
            el.i = v * deg;
            break;
        case param_id::raan:
            el.raan = v * deg;
            break;
        case param_id::argp:
            el.argp = v * deg;
            break;
        default:
            el.f = v * deg;
            break;
        }
    }
    if (!a) throw input_error("--chief: a_m (semi-major axis, m) is missing");
    if (!e) throw input_error("--chief: e (eccentricity) is missing");
    el.a = *a;
    el.e = *e;
    const double perigee = el.a * (1.0 - el.e);
    if (perigee <= c.r_e)
        throw input_error(fmt::format("--chief: perigee radius a_m (1 - e) = {:.1f} m is inside the Earth (R_E = {} m)",
                                      perigee, c.r_e));
    return el;
}

deputy_components parse_deputy(const std::string& text)
{
    const key_values kv = split_key_values("--deputy", text);
    deputy_components d{};
    for (const auto& [key, value] : kv.items) {
        std::size_t j = 0;
        while (j < deputy_keys.size() && key != deputy_keys[j]) ++j;
        if (j == deputy_keys.size())
            throw input_error(
                fmt::format("--deputy: unknown component '{}' (expected x_m, y_m, z_m, vx_mps, vy_mps, vz_mps)", key));
        d[j] = parse_in_domain(kv.flag, key, value, param_domain(static_cast<param_id>(index(param_id::x) + j)));
    }
    return d;
}

rule_params parse_rule_params(const std::string& text, rule_id rule)
{
    const key_values kv = split_key_values("--param", text);
    std::string known;
    for (const rule_input_info& q : rule_inputs) known += fmt::format("{}{}", known.empty() ? "" : ", ", q.key);
    rule_params p;
    std::vector<rule_input> given;
    for (const auto& [key, value] : kv.items) {
        const auto q = rule_input_from_key(key);
        if (!q) throw input_error(fmt::format("--param: unknown parameter '{}' (expected {})", key, known));
        p[*q] = parse_in_domain(kv.flag, key, value, param_domain(param_of(*q)));
        given.push_back(*q);
    }
    for (const rule_input q : rule->needs)
        if (std::find(given.begin(), given.end(), q) == given.end())
            throw input_error(fmt::format("--param: rule {} needs {} ({}, {})", rule->name, input_info(q).key,
                                          input_info(q).meaning, input_info(q).unit));
    return p;
}

std::vector<double> parse_model_options(const std::string& text, const model_entry& model)
{
    std::vector<double> values = default_options(model);
    if (text.empty()) return values;
    const key_values kv = split_key_values("--option", text);
    for (const auto& [key, value] : kv.items) {
        const auto q = option_index(model, key);
        if (!q)
            throw input_error(
                fmt::format("--option: {} has no option '{}' (options: {})", model.name, key, option_names(model)));
        const model_option& o = model.options[*q];
        const double v = o.is_switch() && (value == "true" || value == "false") ? (value == "true" ? 1.0 : 0.0)
                                                                                : parse_number(kv.flag, key, value);
        if (!option_allows(o, v))
            throw input_error(fmt::format("--option: {} = {}: {} takes {}", key, value, key, option_domain(o)));
        values[*q] = v;
    }
    return values;
}

constants resolve_constants(const std::string& preset, std::optional<double> mu, std::optional<double> re,
                            std::optional<double> j2)
{
    const auto base = constants_preset(preset);
    if (!base)
        throw input_error(
            fmt::format("--constants: unknown preset '{}' (expected egm2008, hou2012, zhang2002)", preset));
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

velocity_frame parse_velocity_frame(const std::string& text)
{
    if (text == "rotating") return velocity_frame::rotating;
    if (text == "inertial") return velocity_frame::inertial;
    throw input_error(fmt::format("--velocity: '{}' is neither rotating nor inertial", text));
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

} // namespace relmc::cli
