// The sampled parameters of a study (docs/studies.md "Parameters"): one parameter's value, list, sweep or
// distribution in file units checked against its domain, and the [chief] and [deputy] sections of the catalogue's
// parameters (parameter.hpp).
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

// --- one sampleable parameter -----------------------------------------------------------------------------------

// The sub-fields of a parameter's inline table ({grid = ...} or {dist = ...}), with their keys' positions.
struct parameter_table {
    const parser& p;
    const field& f;
    const toml::table& tbl;

    [[nodiscard]] std::optional<field> get(std::string_view key) const
    {
        auto it = tbl.find(key);
        if (it == tbl.end()) return std::nullopt;
        return sub(f, it->first, it->second);
    }
    [[nodiscard]] field require(std::string_view key, std::string_view what) const
    {
        if (auto sf = get(key)) return *sf;
        p.fail(f, fmt::format("missing {} ({})", key, what));
    }
    void allow_only(std::initializer_list<std::string_view> keys, std::string_view kind) const
    {
        for (auto&& [k, v] : tbl) {
            if (std::find(keys.begin(), keys.end(), k.str()) == keys.end()) {
                std::string list;
                for (auto key : keys) list += (list.empty() ? "" : ", ") + std::string(key);
                p.fail(sub(f, k, v), fmt::format("unknown key in a {} (allowed: {})", kind, list));
            }
        }
    }
};

// A list of values, each in the domain (file units), converted by to_si.
void parse_list(const parser& p, const field& f, const toml::array& arr, const value_domain& dom, double to_si,
                parameter& out)
{
    if (arr.empty()) p.fail(f, "the list of values is empty");
    out.kind = param_kind::list;
    for (std::size_t j = 0; j < arr.size(); ++j) {
        const field el = element(f, j, *arr.get(j));
        if (!el.node->is_number()) p.fail(el, "expected a number");
        out.values.push_back(to_si * get_in_domain(p, el, dom));
    }
}

// {grid = "linear" | "log", from, to, count}: the grid's values, rounded to their 12-digit decimals.
void parse_grid(const parameter_table& t, const value_domain& dom, double to_si, parameter& out)
{
    const parser& p = t.p;
    t.allow_only({"grid", "from", "to", "count"}, "grid");
    const std::string type = get_choice(p, *t.get("grid"), std::array{"linear", "log"}, "grid type");
    const field ff = t.require("from", "first value of the grid");
    const field ft = t.require("to", "last value of the grid");
    const field fc = t.require("count", "number of grid values");
    const double from = get_in_domain(p, ff, dom);
    const double to = get_in_domain(p, ft, dom);
    const std::uint64_t count = get_count(p, fc, 2, "count");
    if (count > max_grid_count) p.fail(fc, fmt::format("count must be <= {}", max_grid_count));
    if (from == to) p.fail(ft, "to must differ from from");
    out.kind = param_kind::grid;
    out.values.resize(count);
    if (type == "log") {
        if (from <= 0.0) p.fail(ff, "a log grid needs from > 0");
        if (to <= 0.0) p.fail(ft, "a log grid needs to > 0");
        const double l0 = std::log10(from);
        const double l1 = std::log10(to);
        for (std::uint64_t j = 0; j < count; ++j)
            out.values[j] = std::pow(10.0, l0 + (l1 - l0) * static_cast<double>(j) / static_cast<double>(count - 1));
    } else {
        for (std::uint64_t j = 0; j < count; ++j)
            out.values[j] = from + (to - from) * static_cast<double>(j) / static_cast<double>(count - 1);
    }
    out.values.front() = from;
    out.values.back() = to;
    // Grid values are the nearest doubles of their 12-significant-digit decimals (docs/studies.md): a decimal
    // grid then holds exact decimals (0.3, not 0.1 * 3 = 0.30000000000000004), so that df[df.e == 0.3] finds
    // them; a log grid moves by < 5e-13 relative.
    for (double& v : out.values) v = std::stod(fmt::format("{:.12g}", v)) * to_si;
}

// {dist = "uniform", min, max}.
void parse_uniform(const parameter_table& t, const value_domain& dom, double to_si, parameter& out)
{
    t.allow_only({"dist", "min", "max"}, "uniform distribution");
    const field fmin = t.require("min", "lower bound");
    const field fmax = t.require("max", "upper bound");
    const double lo = get_in_domain(t.p, fmin, dom);
    const double hi = get_in_domain(t.p, fmax, dom);
    if (!(lo < hi)) t.p.fail(fmax, "max must be > min");
    out.kind = param_kind::uniform;
    out.lo = to_si * lo;
    out.hi = to_si * hi;
}

// {dist = "normal", mean, sd[, min][, max]}: truncated where the domain ends, with a usable probability mass.
void parse_normal(const parameter_table& t, const param_info& param, const value_domain& dom, parameter& out)
{
    const parser& p = t.p;
    const field& f = t.f;
    const double to_si = param.to_si;
    t.allow_only({"dist", "mean", "sd", "min", "max"}, "normal distribution");
    const field fmean = t.require("mean", "mean value");
    const field fsd = t.require("sd", "standard deviation");
    const double mean = get_number(p, fmean);
    const double sd = get_number(p, fsd);
    if (!(sd > 0.0)) p.fail(fsd, "sd must be > 0");
    out.kind = param_kind::normal;
    out.mean = to_si * mean;
    out.sd = to_si * sd;
    const auto fmin = t.get("min");
    const auto fmax = t.get("max");
    if (!fmin && dom.bounded_below())
        p.fail(f, fmt::format("a normal distribution is unbounded; give min (truncation) with {} in {}", param.key,
                              dom.interval()));
    if (!fmax && dom.bounded_above())
        p.fail(f, fmt::format("a normal distribution is unbounded; give max (truncation) with {} in {}", param.key,
                              dom.interval()));
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    if (fmin) lo = get_in_domain(p, *fmin, dom);
    if (fmax) hi = get_in_domain(p, *fmax, dom);
    if (fmin && fmax && !(lo < hi)) p.fail(*fmax, "max must be > min");
    // Draws reach |z| < 8.3 (inverse CDF of a 53-bit uniform): an untruncated side must stay within the limit.
    if ((!fmin && !dom.contains(mean - 9.0 * sd)) || (!fmax && !dom.contains(mean + 9.0 * sd)))
        p.fail(f, fmt::format("mean +- 9 sd leaves {}; give min and max (truncation) or a smaller sd", dom.interval()));
    // The truncated normal must keep a usable probability mass for the inverse-CDF map.
    const double plo = fmin ? normal_cdf((lo - mean) / sd) : 0.0;
    const double phi = fmax ? normal_cdf((hi - mean) / sd) : 1.0;
    if (!(phi - plo > 1e-12))
        p.fail(f, "the truncation [min, max] holds almost no probability (< 1e-12) of the normal");
    out.lo = to_si * lo;
    out.hi = to_si * hi;
}

// One sampleable parameter: a number, a list, a grid or a distribution (docs/studies.md), in SI units.
parameter parse_parameter(const parser& p, const field& f, const param_info& param)
{
    const value_domain& dom = param_domain(param.id);
    parameter out;
    out.present = true;
    if (f.node->is_number()) {
        out.kind = param_kind::fixed;
        out.values = {param.to_si * get_in_domain(p, f, dom)};
        return out;
    }
    if (const auto* arr = f.node->as_array()) {
        parse_list(p, f, *arr, dom, param.to_si, out);
        return out;
    }
    const auto* tbl = f.node->as_table();
    if (tbl == nullptr)
        p.fail(f, "expected a number, a list of numbers, a grid {grid = ...} or a distribution {dist = ...}");
    const toml::node* g = tbl->get("grid");
    const toml::node* dn = tbl->get("dist");
    if ((g == nullptr) == (dn == nullptr))
        p.fail(f,
               "a table parameter needs exactly one of grid = \"linear\" | \"log\" or dist = \"uniform\" | \"normal\"");
    const parameter_table t{p, f, *tbl};
    if (g != nullptr)
        parse_grid(t, dom, param.to_si, out);
    else if (get_choice(p, *t.get("dist"), std::array{"uniform", "normal"}, "distribution") == "uniform")
        parse_uniform(t, dom, param.to_si, out);
    else
        parse_normal(t, param, dom, out);
    return out;
}

void parse_parameters(const parser& p, const section& sec, study& st, std::string_view section_name)
{
    for (const auto& pi : param_catalogue()) {
        if (pi.section != section_name) continue;
        if (auto f = sec.get(pi.key)) st.params[index(pi.id)] = parse_parameter(p, *f, pi);
    }
}

// The keys a section allows: its parameters of the catalogue (parameter.hpp), then `extra`.
std::vector<std::string_view> catalogue_keys(std::string_view section,
                                             std::initializer_list<std::string_view> extra = {})
{
    std::vector<std::string_view> keys;
    for (const param_info& pi : param_catalogue())
        if (pi.section == section) keys.push_back(pi.key);
    keys.insert(keys.end(), extra.begin(), extra.end());
    return keys;
}

} // namespace

void parse_chief_section(const parser& p, const section& sec, study& st)
{
    if (!sec.present()) p.fail_at({}, "[chief]", "missing section (the chief's orbital elements)");
    sec.allow_only(catalogue_keys("chief"));
    parse_parameters(p, sec, st, "chief");
    const bool has_a = st.param(param_id::a).present;
    const bool has_hp = st.param(param_id::hp).present;
    if (!has_a && !has_hp)
        p.fail_at(sec.pos, "[chief]", "missing key a_m (semi-major axis) or hp_m (perigee altitude)");
    if (has_a && has_hp) p.fail(*sec.get("hp_m"), "give either a_m or hp_m, not both");
    st.chief_by_perigee_altitude = has_hp;
    if (has_hp) {
        // a = (R_E + hp) / (1 - e) at the largest hp and e must stay an Earth orbit.
        const double hp_max = st.param(param_id::hp).max_value();
        const double e_max = st.param(param_id::e).present ? st.param(param_id::e).max_value() : 0.0;
        const double a_max = (st.consts.r_e + hp_max) / (1.0 - e_max);
        if (!param_domain(param_id::a).contains(a_max))
            p.fail(*sec.get("hp_m"), fmt::format("semi-major axis (R_E + hp_m) / (1 - e) = {:g} m (largest hp_m and e) "
                                                 "is outside {}",
                                                 a_max, param_domain(param_id::a).interval()));
    }
    if (has_a) {
        // Worst case over every value the sweep or distribution can take: smallest a with largest e.
        const double a_min = st.param(param_id::a).min_value();
        const double e_max = st.param(param_id::e).present ? st.param(param_id::e).max_value() : 0.0;
        const double rp = a_min * (1.0 - e_max);
        if (!(rp > st.consts.r_e)) {
            field fa = *sec.get("a_m");
            p.fail(fa, fmt::format("perigee radius a (1 - e) = {:.1f} m (smallest a_m, largest e) is below the "
                                   "Earth's radius {} m",
                                   rp, st.consts.r_e));
        }
    }
}

void parse_deputy_section(const parser& p, const section& sec, study& st)
{
    sec.allow_only(catalogue_keys("deputy", {"velocity"}));
    parse_parameters(p, sec, st, "deputy");
    if (auto f = sec.get("velocity"))
        st.deputy_velocity = get_choice(p, *f, std::array{"rotating", "inertial"}, "velocity convention") == "inertial"
                                 ? velocity_frame::inertial
                                 : velocity_frame::rotating;
}

} // namespace relmc
