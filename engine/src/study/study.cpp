// Study-file parsing and validation (see study.hpp and docs/studies.md).
#include "relmc/engine/study/study.hpp"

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

// A value in the study together with where it was written and how to name it in a message.
struct field {
    const toml::node* node = nullptr;
    toml::source_position pos{};
    std::string label; //!< "[chief] e", "[deputy] rho_m[1]", "[chief] e.count"
};

// Text of a scalar value as it would be written in TOML (nothing for arrays and tables).
std::optional<std::string> display(const toml::node& n)
{
    if (const auto* v = n.as_integer()) return fmt::format("{}", v->get());
    if (const auto* v = n.as_floating_point()) {
        const double d = v->get();
        if (std::isnan(d)) return std::string("nan");
        if (std::isinf(d)) return std::string(d > 0 ? "inf" : "-inf");
        // Shortest %g form that reads back to the same double: 1.2, 7e+06, -3.986e+14.
        for (int prec = 1; prec < 17; ++prec) {
            std::string t = fmt::format("{:.{}g}", d, prec);
            if (std::strtod(t.c_str(), nullptr) == d) return t;
        }
        return fmt::format("{:.17g}", d);
    }
    if (const auto* v = n.as_string()) return fmt::format("\"{}\"", v->get());
    if (const auto* v = n.as_boolean()) return std::string(v->get() ? "true" : "false");
    return std::nullopt;
}

class parser {
  public:
    parser(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const field& f, const std::string& reason) const
    {
        std::string key = f.label;
        if (f.node != nullptr) {
            if (auto d = display(*f.node)) key += " = " + *d;
        }
        throw study_error(file_, static_cast<int>(f.pos.line), static_cast<int>(f.pos.column), key, reason);
    }
    [[noreturn]] void fail_at(toml::source_position pos, const std::string& key, const std::string& reason) const
    {
        throw study_error(file_, static_cast<int>(pos.line), static_cast<int>(pos.column), key, reason);
    }

    const std::string& file() const noexcept { return file_; }

  private:
    std::string file_;
};

// One section of the study: its table, where its header is, and the keys it allows.
struct section {
    const parser* p = nullptr;
    std::string name;
    const toml::table* tbl = nullptr; //!< nullptr when the section is absent
    toml::source_position pos{};

    [[nodiscard]] bool present() const noexcept { return tbl != nullptr; }

    // The key's field, or nothing when absent.
    [[nodiscard]] std::optional<field> get(std::string_view key) const
    {
        if (tbl == nullptr) return std::nullopt;
        auto it = tbl->find(key);
        if (it == tbl->end()) return std::nullopt;
        return field{&it->second, it->first.source().begin, fmt::format("[{}] {}", name, key)};
    }
    [[nodiscard]] field require(std::string_view key, std::string_view what) const
    {
        if (auto f = get(key)) return *f;
        p->fail_at(pos, fmt::format("[{}]", name), fmt::format("missing key {} ({})", key, what));
    }
    void allow_only(std::initializer_list<std::string_view> keys) const
    {
        allow_only(std::span<const std::string_view>(keys.begin(), keys.size()));
    }
    void allow_only(std::span<const std::string_view> keys) const
    {
        if (tbl == nullptr) return;
        for (auto&& [k, v] : *tbl) {
            if (std::find(keys.begin(), keys.end(), k.str()) == keys.end()) {
                std::string list;
                for (auto key : keys) list += (list.empty() ? "" : ", ") + std::string(key);
                p->fail_at(k.source().begin, fmt::format("[{}] {}", name, k.str()),
                           fmt::format("unknown key (allowed in [{}]: {})", name, list));
            }
        }
    }
};

field sub(const field& parent, const toml::key& k, const toml::node& n)
{
    return field{&n, k.source().begin, fmt::format("{}.{}", parent.label, k.str())};
}

field element(const field& parent, std::size_t idx, const toml::node& n)
{
    return field{&n, n.source().begin, fmt::format("{}[{}]", parent.label, idx)};
}

// --- scalar readers -----------------------------------------------------------------------------------------------

double get_number(const parser& p, const field& f)
{
    double v = 0.0;
    if (const auto* i = f.node->as_integer())
        v = static_cast<double>(i->get());
    else if (const auto* d = f.node->as_floating_point())
        v = d->get();
    else
        p.fail(f, "expected a number");
    if (!std::isfinite(v)) p.fail(f, "must be a finite number");
    return v;
}

std::int64_t get_integer(const parser& p, const field& f)
{
    if (const auto* i = f.node->as_integer()) return i->get();
    if (const auto* d = f.node->as_floating_point()) {
        const double v = d->get();
        if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15)
            p.fail(f, fmt::format("expected an integer (write {:.0f} without a decimal point or exponent)", v));
    }
    p.fail(f, "expected an integer");
}

std::uint64_t get_count(const parser& p, const field& f, std::int64_t min, std::string_view what)
{
    const std::int64_t v = get_integer(p, f);
    if (v < min) p.fail(f, fmt::format("{} must be >= {}", what, min));
    return static_cast<std::uint64_t>(v);
}

std::string get_string(const parser& p, const field& f)
{
    if (const auto* s = f.node->as_string()) return s->get();
    p.fail(f, "expected a string");
}

bool get_bool(const parser& p, const field& f)
{
    if (const auto* b = f.node->as_boolean()) return b->get();
    p.fail(f, "expected true or false");
}

template <class Choices>
std::string get_choice(const parser& p, const field& f, const Choices& choices, std::string_view what)
{
    const std::string s = get_string(p, f);
    std::string list;
    for (const auto& c : choices) {
        if (s == c) return s;
        list += (list.empty() ? "" : ", ") + fmt::format("\"{}\"", c);
    }
    p.fail(f, fmt::format("unknown {} (expected one of {})", what, list));
}

const toml::array& get_array(const parser& p, const field& f, std::string_view what)
{
    const auto* a = f.node->as_array();
    if (a == nullptr) p.fail(f, fmt::format("expected a list of {}", what));
    if (a->empty()) p.fail(f, fmt::format("the list of {} is empty", what));
    return *a;
}

// --- domains (domains.hpp), in file units ------------------------------------------------------------------

// Value of a field in file units, checked against its domain.
double get_in_domain(const parser& p, const field& f, const value_domain& d)
{
    const double v = get_number(p, f);
    if (!d.contains(v)) p.fail(f, d.reason());
    return v;
}

// --- one sampleable parameter -----------------------------------------------------------------------------------

parameter parse_parameter(const parser& p, const field& f, const param_info& pi)
{
    const value_domain& dom = param_domain(pi.id);
    const double s = pi.to_si;
    parameter out;
    out.present = true;

    if (f.node->is_number()) {
        out.kind = param_kind::fixed;
        out.values = {s * get_in_domain(p, f, dom)};
        return out;
    }
    if (const auto* arr = f.node->as_array()) {
        if (arr->empty()) p.fail(f, "the list of values is empty");
        out.kind = param_kind::list;
        for (std::size_t j = 0; j < arr->size(); ++j) {
            const field el = element(f, j, *arr->get(j));
            if (!el.node->is_number()) p.fail(el, "expected a number");
            out.values.push_back(s * get_in_domain(p, el, dom));
        }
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

    // Sub-fields of the inline table, with their keys' positions.
    auto subfield = [&](std::string_view key) -> std::optional<field> {
        auto it = tbl->find(key);
        if (it == tbl->end()) return std::nullopt;
        return sub(f, it->first, it->second);
    };
    auto require_sub = [&](std::string_view key, std::string_view what) -> field {
        if (auto sf = subfield(key)) return *sf;
        p.fail(f, fmt::format("missing {} ({})", key, what));
    };
    auto allow_sub = [&](std::initializer_list<std::string_view> keys, std::string_view kind) {
        for (auto&& [k, v] : *tbl) {
            if (std::find(keys.begin(), keys.end(), k.str()) == keys.end()) {
                std::string list;
                for (auto key : keys) list += (list.empty() ? "" : ", ") + std::string(key);
                p.fail(sub(f, k, v), fmt::format("unknown key in a {} (allowed: {})", kind, list));
            }
        }
    };

    if (g != nullptr) {
        allow_sub({"grid", "from", "to", "count"}, "grid");
        const std::string type = get_choice(p, *subfield("grid"), std::array{"linear", "log"}, "grid type");
        const field ff = require_sub("from", "first value of the grid");
        const field ft = require_sub("to", "last value of the grid");
        const field fc = require_sub("count", "number of grid values");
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
                out.values[j] =
                    std::pow(10.0, l0 + (l1 - l0) * static_cast<double>(j) / static_cast<double>(count - 1));
        } else {
            for (std::uint64_t j = 0; j < count; ++j)
                out.values[j] = from + (to - from) * static_cast<double>(j) / static_cast<double>(count - 1);
        }
        out.values.front() = from;
        out.values.back() = to;
        // Grid values are the nearest doubles of their 12-significant-digit decimals (docs/studies.md): a decimal
        // grid then holds exact decimals (0.3, not 0.1 * 3 = 0.30000000000000004), so that df[df.e == 0.3] finds
        // them; a log grid moves by < 5e-13 relative.
        for (double& v : out.values) v = std::stod(fmt::format("{:.12g}", v)) * s;
        return out;
    }

    const std::string dist = get_choice(p, *subfield("dist"), std::array{"uniform", "normal"}, "distribution");
    if (dist == "uniform") {
        allow_sub({"dist", "min", "max"}, "uniform distribution");
        const field fmin = require_sub("min", "lower bound");
        const field fmax = require_sub("max", "upper bound");
        const double lo = get_in_domain(p, fmin, dom);
        const double hi = get_in_domain(p, fmax, dom);
        if (!(lo < hi)) p.fail(fmax, "max must be > min");
        out.kind = param_kind::uniform;
        out.lo = s * lo;
        out.hi = s * hi;
        return out;
    }
    allow_sub({"dist", "mean", "sd", "min", "max"}, "normal distribution");
    const field fmean = require_sub("mean", "mean value");
    const field fsd = require_sub("sd", "standard deviation");
    const double mean = get_number(p, fmean);
    const double sd = get_number(p, fsd);
    if (!(sd > 0.0)) p.fail(fsd, "sd must be > 0");
    out.kind = param_kind::normal;
    out.mean = s * mean;
    out.sd = s * sd;
    const auto fmin = subfield("min");
    const auto fmax = subfield("max");
    if (!fmin && dom.bounded_below())
        p.fail(f, fmt::format("a normal distribution is unbounded; give min (truncation) with {} in {}", pi.key,
                              dom.interval()));
    if (!fmax && dom.bounded_above())
        p.fail(f, fmt::format("a normal distribution is unbounded; give max (truncation) with {} in {}", pi.key,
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
    out.lo = s * lo;
    out.hi = s * hi;
    return out;
}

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

void parse_parameters(const parser& p, const section& sec, study& st, std::string_view section_name)
{
    for (const auto& pi : param_catalogue()) {
        if (pi.section != section_name) continue;
        if (auto f = sec.get(pi.key)) st.params[index(pi.id)] = parse_parameter(p, *f, pi);
    }
}

// The keys a section allows: its parameters of the catalogue (parameter.cpp), then `extra`.
std::vector<std::string_view> catalogue_keys(std::string_view section,
                                             std::initializer_list<std::string_view> extra = {})
{
    std::vector<std::string_view> keys;
    for (const param_info& pi : param_catalogue())
        if (pi.section == section) keys.push_back(pi.key);
    keys.insert(keys.end(), extra.begin(), extra.end());
    return keys;
}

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

template <class Id, class FromName, class Names>
std::vector<Id> parse_names(const parser& p, const field& f, FromName from_name, Names names, std::string_view what)
{
    const toml::array& arr = get_array(p, f, fmt::format("{} names", what));
    std::vector<Id> out;
    for (std::size_t j = 0; j < arr.size(); ++j) {
        const field el = element(f, j, *arr.get(j));
        const std::string s = get_string(p, el);
        const auto id = from_name(s);
        if (!id) p.fail(el, fmt::format("unknown {} (known: {})", what, names()));
        if (std::find(out.begin(), out.end(), *id) != out.end()) p.fail(el, fmt::format("{} listed twice", what));
        out.push_back(*id);
    }
    return out;
}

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

// [models]: list = [...] and, for a listed model that declares options, a sub-table [models.<model>] of option
// values; the options not given keep their defaults (models.hpp).
void parse_models_section(const parser& p, const section& sec, study& st)
{
    if (!sec.present()) p.fail_at({}, "[models]", "missing section (list = [...])");
    st.models = parse_names<model_id>(p, sec.require("list", "list of prediction model names"), model_from_name,
                                      model_names, "model");
    st.model_options.clear();
    for (const model_id m : st.models) st.model_options.push_back(default_options(*m));
    for (auto&& [k, v] : *sec.tbl) {
        if (k.str() == "list") continue;
        const field f{&v, k.source().begin, fmt::format("[models] {}", k.str())};
        const auto id = model_from_name(k.str());
        if (!id)
            p.fail(f, fmt::format("unknown key (allowed in [models]: list, and a table of options for a listed "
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

void parse_truth_section(const parser& p, const section& sec, study& st)
{
    std::vector<std::string_view> allowed{"forces", "accuracy", "integrator",           "rtol",
                                          "atol_m", "epoch",    "moon_inclination_deg", "moon_phase_deg"};
    for (const force_id f : force_registry())
        if (!options_of_force(f->name).empty()) allowed.push_back(f->name);
    sec.allow_only(allowed);
    force_model fm = st.truth.forces;
    std::optional<field> forces_field = sec.get("forces");
    if (forces_field) {
        const toml::array& arr = get_array(p, *forces_field, "forces");
        switch_off_all_forces(fm);
        for (std::size_t j = 0; j < arr.size(); ++j) {
            const field el = element(*forces_field, j, *arr.get(j));
            const auto x = force_from_name(get_string(p, el));
            if (!x) p.fail(el, fmt::format("unknown force (known: {})", force_names()));
            if (fm.*((*x)->on)) p.fail(el, "force listed twice");
            fm.*((*x)->on) = true;
        }
        if (const auto x = missing_required_force(fm))
            p.fail(*forces_field, fmt::format("forces must include \"{}\"", (*x)->name));
    } else { // the default forces (force_registry.hpp default_force_names), as relmc propagate's
        switch_off_all_forces(fm);
        for (const std::string& name : default_force_names()) fm.*((*force_from_name(name))->on) = true;
    }
    if (auto f = sec.get("accuracy")) {
        st.truth.accuracy = get_in_domain(p, *f, domains::accuracy);
    }
    if (auto f = sec.get("integrator")) {
        std::array<std::string_view, all_truth_integrators.size()> names;
        std::transform(all_truth_integrators.begin(), all_truth_integrators.end(), names.begin(),
                       [](truth_integrator i) { return to_string(i); });
        st.truth.integrator = *truth_integrator_from_string(get_choice(p, *f, names, "integrator"));
    }
    if (auto f = sec.get("rtol")) st.truth.rtol = get_in_domain(p, *f, domains::rtol);
    if (auto f = sec.get("atol_m")) st.truth.atol_m = get_in_domain(p, *f, domains::atol_m);
    if (auto f = sec.get("moon_inclination_deg"))
        fm.moon_params.inclination = get_in_domain(p, *f, domains::moon_inclination_deg) * deg;
    if (auto f = sec.get("moon_phase_deg")) fm.moon_params.phase = get_in_domain(p, *f, domains::moon_phase_deg) * deg;

    // The forces' parameters: [truth] epoch and a [truth.<force>] table a force.
    force_settings& fs = st.truth.force_options;
    fs.base_dir = std::filesystem::path(p.file()).parent_path();
    std::optional<field> epoch_field = sec.get("epoch");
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
    try {
        configured_forces cf = configure_forces(fm, fs);
        st.truth.forces = std::move(cf.model);
        st.truth.force_records = std::move(cf.records);
        st.truth.epoch_utc = std::move(cf.epoch_utc);
        // The RKN 8(6) is a method for y'' = F(t, y): under drag its stage velocities need tolerances 1000 times
        // tighter (truth_nystrom.cpp), 2.3x DOP853's force evaluations for the same accuracy (tests/
        // test_truth_forces.cpp): without an integrator named, a study with drag runs DOP853.
        if (!sec.get("integrator") && depends_on_velocity(st.truth.forces))
            st.truth.integrator = truth_integrator::dop853;
    } catch (const force_config_error& e) {
        // The message points at the option it concerns, else at the list of forces.
        if (e.option == "epoch" && epoch_field) p.fail(*epoch_field, e.reason);
        if (!e.force.empty())
            if (const auto t = sec.get(e.force)) {
                if (const toml::table* tbl = t->node->as_table(); tbl != nullptr && !e.option.empty())
                    if (const auto it = tbl->find(e.option); it != tbl->end())
                        p.fail(field{&it->second, it->first.source().begin,
                                     fmt::format("[truth.{}] {}", e.force, e.option)},
                               e.reason);
                p.fail(*t, e.reason);
            }
        p.fail(forces_field ? *forces_field : field{nullptr, sec.pos, "[truth]"}, e.what());
    }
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

study parse_table(const parser& p, const toml::table& root, std::string_view text)
{
    // Unknown top-level entries first: a misspelt section would otherwise hide behind a "missing section".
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

    study st;
    st.file = p.file();
    st.text = std::string(text);

    std::optional<field> samples_field;
    std::optional<field> traj_field;
    const section s_study = get_section("study");
    if (!s_study.present()) p.fail_at({}, "[study]", "missing section (name, seed, samples)");
    parse_study_section(p, s_study, st, samples_field);
    parse_sampling_section(p, get_section("sampling"), st);
    parse_constants_section(p, get_section("constants"), st);
    parse_chief_section(p, get_section("chief"), st);
    parse_deputy_section(p, get_section("deputy"), st);

    const section s_init = get_section("initializations");
    if (!s_init.present()) p.fail_at({}, "[initializations]", "missing section (rules = [...])");
    s_init.allow_only({"rules"});
    const field frules = s_init.require("rules", "list of initialization rule names");
    st.rules = parse_names<rule_id>(p, frules, rule_from_name, rule_names, "rule");

    parse_models_section(p, get_section("models"), st);

    parse_truth_section(p, get_section("truth"), st);
    parse_time_section(p, get_section("time"), st);
    parse_output_section(p, get_section("output"), st, traj_field);
    parse_control_section(p, get_section("control"), st);
    if (st.control.enabled && depends_on_spacecraft(st.truth.forces))
        p.fail_at(get_section("control").pos, "[control]",
                  "the loose control runs with position-only forces: drop drag and srp from [truth] forces");

    // A rule's per-sample inputs (models.hpp rule_inputs) must be given: e.g. a circle design needs its radius.
    for (std::size_t j = 0; j < st.rules.size(); ++j)
        for (const rule_input q : st.rules[j]->needs)
            if (!st.param(param_of(q)).present)
                p.fail(element(frules, j, *frules.node->as_array()->get(j)),
                       fmt::format("this rule needs [deputy] {} ({})", input_info(q).key, input_info(q).meaning));

    // Derived sweep and sampling structure.
    for (const auto& pi : param_catalogue()) {
        const parameter& prm = st.param(pi.id);
        if (!prm.present) continue;
        if (prm.swept()) st.swept.push_back(pi.id);
        if (prm.random()) st.random.push_back(pi.id);
    }
    st.sweep_points = 1;
    for (param_id id : st.swept) {
        const auto n = static_cast<std::uint64_t>(st.param(id).values.size());
        if (st.sweep_points > max_total_samples / n) {
            const auto& pi = info(id);
            p.fail_at(s_study.pos, "[study]",
                      fmt::format("the sweep has more than {} points (at {})", max_total_samples, pi.key));
        }
        st.sweep_points *= n;
    }
    if (st.random.empty() && st.samples > 1)
        p.fail(*samples_field, "no parameter is a distribution, so every sweep point would repeat identically; "
                               "use samples = 1 or give a distribution");
    if (st.samples > max_total_samples / st.sweep_points)
        p.fail(
            samples_field ? *samples_field : field{nullptr, s_study.pos, "[study]"},
            fmt::format("sweep points * samples = {} * {} exceeds {}", st.sweep_points, st.samples, max_total_samples));
    if (st.method == sampling_method::sobol && st.samples > max_sobol_samples)
        p.fail(*samples_field,
               fmt::format("method = \"sobol\" allows at most {} samples per sweep point", max_sobol_samples));
    st.total_samples = st.sweep_points * st.samples;
    if (st.output.per_sweep_point > st.samples)
        p.fail(*traj_field,
               fmt::format("trajectories must be <= [study] samples ({}): it is a count per sweep point", st.samples));
    if (st.output.per_sweep_point > max_trajectories / st.sweep_points)
        p.fail(*traj_field, fmt::format("trajectories x sweep points = {} x {} exceeds {} stored trajectories",
                                        st.output.per_sweep_point, st.sweep_points, max_trajectories));
    if (st.output.per_sweep_point == 0) st.output.selection.emplace(); // nothing to select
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
