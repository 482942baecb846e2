// The truth's force options and their configuration (truth_forces.hpp).
#include "relmc/engine/study/truth_forces.hpp"

#include "relmc/engine/study/input_file.hpp"

#include "relmc/kernels/core/sha256.hpp"
#include "relmc/kernels/forces/atmosphere.hpp"
#include "relmc/kernels/forces/ephemerides.hpp"
#include "relmc/kernels/forces/epoch.hpp"
#include "relmc/kernels/forces/force_registry.hpp"
#include "relmc/kernels/forces/gravity_field.hpp"
#include "relmc/kernels/forces/srp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#ifndef RELMC_DATA_DIR_DEFAULT
#define RELMC_DATA_DIR_DEFAULT "data"
#endif

namespace relmc {

namespace {

constexpr std::string_view density_choices[] = {"harris_priester", "exponential"};
constexpr std::string_view shadow_choices[] = {"conical", "cylindrical", "none"};

// The degree limit of the options: what the shipped field and the recursion support (docs/gravity-fields.md).
constexpr double max_degree_option = 180.0;

const exponential_atmosphere default_exponential{};
const srp_model default_srp{};

// clang-format off
const force_option options_table[] = {
    {"zonal", "file", "", "coefficient file: a shipped field by name (GGM03S) or a path (docs/gravity-fields.md)",
     "GGM03S", 0, 0, false, {}, true},
    {"zonal", "degree", "-", "highest zonal degree n of J2 .. Jn", "6", 2, max_degree_option, true, {}, false},
    {"gravity_field", "file", "", "coefficient file: a shipped field by name (GGM03S) or a path", "GGM03S", 0, 0,
     false, {}, true},
    {"gravity_field", "degree", "-", "highest degree N", "20", 2, max_degree_option, true, {}, false},
    {"gravity_field", "order", "-", "highest order M <= N (default: N)", "degree", 0, max_degree_option, true, {},
     false},
    {"drag", "density", "", "density model", "harris_priester", 0, 0, false, density_choices, true},
    {"drag", "hp_exponent", "-", "Harris-Priester exponent n of cos(psi / 2): 2 low inclination .. 6 polar", "2",
     1, 10, false, {}, false},
    {"drag", "rho0_kgpm3", "kg/m^3", "exponential model: density at h0_m", "3.725e-12", 1e-20, 1e3, false, {},
     false},
    {"drag", "h0_m", "m", "exponential model: reference altitude", "400000", 0, 5e6, false, {}, false},
    {"drag", "scale_height_m", "m", "exponential model: scale height", "58515", 1e3, 1e6, false, {}, false},
    {"drag", "reentry_altitude_m", "m", "a spacecraft below this altitude has re-entered (status impact)", "100000",
     0, 1e6, false, {}, false},
    {"srp", "shadow", "", "Earth shadow model", "conical", 0, 0, false, shadow_choices, true},
    {"srp", "p_sun_npm2", "N/m^2", "solar radiation pressure at 1 AU", "4.56e-6", 0, 1e-3, false, {}, false},
};
// clang-format on

std::string number_text(double v)
{
    return fmt::format("{}", v); // shortest text that reads back to the same double
}

// The option's value in settings, or its default (numbers only; "degree" for order's default is resolved by the
// caller).
double number(const force_settings& s, std::string_view force, std::string_view name)
{
    const auto f = s.options.find(std::string(force));
    if (f != s.options.end()) {
        const auto o = f->second.find(std::string(name));
        if (o != f->second.end()) return std::get<double>(o->second);
    }
    const force_option* opt = find_force_option(force, name);
    return std::strtod(std::string(opt->default_text).c_str(), nullptr);
}

bool given(const force_settings& s, std::string_view force, std::string_view name)
{
    const auto f = s.options.find(std::string(force));
    return f != s.options.end() && f->second.count(std::string(name)) > 0;
}

std::string text(const force_settings& s, std::string_view force, std::string_view name)
{
    const auto f = s.options.find(std::string(force));
    if (f != s.options.end()) {
        const auto o = f->second.find(std::string(name));
        if (o != f->second.end()) return std::get<std::string>(o->second);
    }
    return std::string(find_force_option(force, name)->default_text);
}

// A coefficient file as loaded: the field, the name it was given by, the path read, its SHA-256.
struct loaded_field {
    gravity_field field;
    std::string given, path, sha256;
};

loaded_field load_field(const force_settings& s, std::string_view force)
{
    loaded_field lf;
    lf.given = text(s, force, "file");
    std::filesystem::path p(lf.given);
    // A bare name without a folder or an extension is a shipped field.
    if (lf.given.find('/') == std::string::npos && p.extension().empty())
        p = relmc_data_dir() / "gravity" / (lf.given + ".txt");
    else if (p.is_relative())
        p = s.base_dir / p;
    lf.path = p.string();
    std::string bytes;
    try { // a regular file of at most 1 GiB (EGM2008 to degree 2190 is ~0.25 GB); a device or FIFO is refused
        bytes = read_input_file(p, std::uintmax_t{1} << 30, "coefficient file");
    } catch (const input_file_error& e) {
        throw force_config_error(std::string(force), "file",
                                 e.io() ? fmt::format("cannot read {}", lf.path)
                                        : fmt::format("{} {}", lf.path, e.what()));
    }
    lf.sha256 = sha256_hex(bytes);
    try {
        lf.field = parse_gravity_field(bytes, lf.path);
    } catch (const std::invalid_argument& e) {
        throw force_config_error(std::string(force), "file", e.what());
    }
    return lf;
}

void add(force_record& r, std::string_view name, std::string value)
{
    r.parameter_names.emplace_back(name);
    r.parameter_values.push_back(std::move(value));
}

// The value a force runs with for one of its declared options, as text: the given value, else the default; a
// default that names another option of the force (gravity_field's order = "degree") is that option's value.
std::string option_value_text(const force_settings& s, const force_option& o)
{
    if (o.text) return text(s, o.force, o.name);
    if (!given(s, o.force, o.name))
        if (const force_option* other = find_force_option(o.force, o.default_text)) return option_value_text(s, *other);
    return number_text(number(s, o.force, o.name));
}

// Every declared option of a force (options_table) with the value it runs with: the record holds each parameter a
// study or --force-option can set, whether or not the chosen variant reads it (drag's exponential constants under
// Harris-Priester), so that the record and the declaration cannot drift apart (tests/cli/run_truth_forces.sh).
void record_options(force_record& r, const force_settings& s, std::string_view force)
{
    for (const force_option* o : options_of_force(force)) add(r, o->name, option_value_text(s, *o));
}

void record_field(force_record& r, const loaded_field& lf)
{
    add(r, "path", lf.path);
    add(r, "sha256", lf.sha256);
    add(r, "model", lf.field.name);
    add(r, "tide_system", lf.field.tide_system);
    add(r, "mu_m3ps2", number_text(lf.field.mu));
    add(r, "r_ref_m", number_text(lf.field.r_ref));
}

} // namespace

std::span<const force_option> force_options() noexcept
{
    return options_table;
}

std::vector<const force_option*> options_of_force(std::string_view force)
{
    std::vector<const force_option*> v;
    for (const force_option& o : options_table)
        if (o.force == force) v.push_back(&o);
    return v;
}

const force_option* find_force_option(std::string_view force, std::string_view name) noexcept
{
    for (const force_option& o : options_table)
        if (o.force == force && o.name == name) return &o;
    return nullptr;
}

std::string force_parameters_text(std::string_view force)
{
    std::string s;
    for (const force_parameter& q : force_parameters)
        if (q.force == force)
            s += fmt::format("{}[truth] {} = {} (in {}): {}", s.empty() ? "" : "; ", q.key,
                             number_text(q.default_value), q.domain.interval(), q.meaning);
    return s;
}

std::string force_option_domain(const force_option& o)
{
    if (!o.choices.empty()) {
        std::string s = "one of ";
        for (std::size_t i = 0; i < o.choices.size(); ++i) (s += i ? ", " : "") += o.choices[i];
        return s;
    }
    if (o.text) return "a shipped field's name or a file path";
    return fmt::format("{} in [{:g}, {:g}]", o.whole ? "a whole number" : "a number", o.min, o.max);
}

std::string force_option_violation(const force_option& o, const force_option_value& v)
{
    if (o.text) {
        const std::string* s = std::get_if<std::string>(&v);
        if (s == nullptr) return fmt::format("{} takes {}, not a number", o.name, force_option_domain(o));
        if (s->empty()) return fmt::format("{} must not be empty", o.name);
        if (!o.choices.empty() && std::find(o.choices.begin(), o.choices.end(), *s) == o.choices.end())
            return fmt::format("{} takes {}, not \"{}\"", o.name, force_option_domain(o), *s);
        return {};
    }
    const double* x = std::get_if<double>(&v);
    if (x == nullptr) return fmt::format("{} takes {}, not text", o.name, force_option_domain(o));
    if (!std::isfinite(*x) || *x < o.min || *x > o.max || (o.whole && *x != std::floor(*x)))
        return fmt::format("{} takes {}, not {:g}", o.name, force_option_domain(o), *x);
    return {};
}

std::filesystem::path relmc_data_dir()
{
    if (const char* env = std::getenv("RELMC_DATA_DIR"); env != nullptr && *env != '\0') return env;
    // The source tree's data/ (a build tree's relmc), else share/relmc/data beside an installed relmc's bin/.
    std::error_code ec;
    if (std::filesystem::is_directory(RELMC_DATA_DIR_DEFAULT, ec)) return RELMC_DATA_DIR_DEFAULT;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "relmc" / "data";
        if (std::filesystem::is_directory(installed, ec)) return installed;
    }
    return RELMC_DATA_DIR_DEFAULT;
}

namespace {

// The switches that exclude each other, and options of a force that is not switched on.
void check_force_combination(const force_model& fm, const force_settings& s)
{
    if (fm.zonal && fm.j2) throw force_config_error("", "", "zonal includes J2: list j2 or zonal, not both");
    if (fm.gravity_field && (fm.j2 || fm.zonal))
        throw force_config_error("", "", "gravity_field includes J2 and the zonal terms: list neither with it");
    for (const auto& [force, opts] : s.options) {
        const auto id = force_from_name(force);
        if (!id || !(fm.*((*id)->on)))
            throw force_config_error(force, "", "options of a force that is not in [truth] forces");
    }
}

// [truth] epoch parsed (nothing without one), required by the forces that depend on the date.
std::optional<epoch> required_epoch(const force_model& fm, const force_settings& s)
{
    std::optional<epoch> ep;
    if (!s.epoch_utc.empty()) {
        try {
            ep = parse_epoch_utc(s.epoch_utc);
        } catch (const std::invalid_argument& e) {
            throw force_config_error("", "epoch", e.what());
        }
    }
    const bool hp = fm.drag && text(s, "drag", "density") == "harris_priester";
    if ((fm.gravity_field || hp || fm.srp || fm.sun || fm.moon) && !ep) {
        std::string which;
        for (const force_id f : enabled_forces(fm))
            if (f->on == &force_model::gravity_field || (f->on == &force_model::drag && hp) ||
                f->on == &force_model::srp || f->on == &force_model::sun || f->on == &force_model::moon)
                (which += which.empty() ? "" : ", ") += f->name;
        throw force_config_error("", "",
                                 fmt::format("{} need{} {} (UTC, e.g. \"2026-03-20T12:00:00Z\")", which,
                                             which.find(',') == std::string::npos ? "s" : "", s.epoch_key));
    }
    return ep;
}

void configure_zonal(const force_settings& s, force_model& fm, force_record& r)
{
    const loaded_field lf = load_field(s, "zonal");
    const int n = static_cast<int>(number(s, "zonal", "degree"));
    if (n > lf.field.max_degree)
        throw force_config_error("zonal", "degree",
                                 fmt::format("the file {} stops at degree {}", lf.given, lf.field.max_degree));
    fm.zonal_terms = std::make_shared<const gravity_terms>(make_gravity_terms(lf.field, n, 0));
    record_field(r, lf);
}

void configure_gravity_field(const force_settings& s, const epoch& ep, force_model& fm, force_record& r)
{
    const loaded_field lf = load_field(s, "gravity_field");
    const int n = static_cast<int>(number(s, "gravity_field", "degree"));
    const int m = given(s, "gravity_field", "order") ? static_cast<int>(number(s, "gravity_field", "order")) : n;
    if (n > lf.field.max_degree)
        throw force_config_error("gravity_field", "degree",
                                 fmt::format("the file {} stops at degree {}", lf.given, lf.field.max_degree));
    if (m > n) throw force_config_error("gravity_field", "order", fmt::format("must not exceed degree = {}", n));
    fm.field_terms = std::make_shared<const gravity_terms>(make_gravity_terms(lf.field, n, m));
    fm.earth_rotation_angle0 = earth_rotation_angle(ep);
    record_field(r, lf);
    add(r, "earth_rotation_angle0_rad", number_text(fm.earth_rotation_angle0));
    add(r, "earth_rotation",
        "ERA(UT1 = UTC) + omega t, IERS 2010 eq. 5.15; N = CIRS of the epoch, frozen; "
        "no polar motion");
}

void configure_drag(const force_settings& s, force_model& fm, force_record& r)
{
    atmosphere_model am;
    const std::string density = text(s, "drag", "density");
    am.kind = density == "exponential" ? atmosphere_kind::exponential : atmosphere_kind::harris_priester;
    am.harris_priester.n = number(s, "drag", "hp_exponent");
    am.exponential.rho0 = number(s, "drag", "rho0_kgpm3");
    am.exponential.h0 = number(s, "drag", "h0_m");
    am.exponential.scale_height = number(s, "drag", "scale_height_m");
    fm.reentry_altitude = number(s, "drag", "reentry_altitude_m");
    fm.atmosphere = std::make_shared<const atmosphere_model>(am);
    if (am.kind == atmosphere_kind::harris_priester) {
        add(r, "hp_lag_rad", number_text(am.harris_priester.lag));
        add(r, "hp_table", "Montenbruck & Gill 2000 Table 3.8, mean solar activity");
    }
    add(r, "altitude_reference", fmt::format("ellipsoid a = {:.17g} m, f = {:.17g}", am.r_ref, am.flattening));
    add(r, "atmosphere_rotation_radps", number_text(earth_rotation_rate));
    add(r, "coefficients", "per sample: [chief] / [deputy] cd_area_over_mass (/samples columns)");
}

void configure_srp(const force_settings& s, force_model& fm, force_record& r)
{
    srp_model sm = default_srp;
    const std::string shadow = text(s, "srp", "shadow");
    sm.shadow = shadow == "none"          ? shadow_model::none
                : shadow == "cylindrical" ? shadow_model::cylindrical
                                          : shadow_model::conical;
    sm.p_sun = number(s, "srp", "p_sun_npm2");
    fm.radiation = std::make_shared<const srp_model>(sm);
    add(r, "au_m", number_text(sm.au));
    add(r, "r_sun_m", number_text(sm.r_sun));
    add(r, "r_earth_shadow_m", number_text(sm.r_earth));
    add(r, "coefficients", "per sample: [chief] / [deputy] cr_area_over_mass (/samples columns)");
}

// The third bodies have no options: their record is their GM and where their position comes from.
void record_third_body(const force_model& fm, const force_entry& f, force_record& r)
{
    if (f.on == &force_model::sun) {
        add(r, "mu_m3ps2", number_text(mu_sun));
        add(r, "ephemeris", "ERFA eraEpv00 (geometric), Chebyshev table (ephemerides.hpp)");
    } else if (f.on == &force_model::moon) {
        add(r, "mu_m3ps2", number_text(mu_moon));
        add(r, "ephemeris", "ERFA eraMoon98, Chebyshev table (ephemerides.hpp)");
    } else if (f.on == &force_model::moon_circular) {
        add(r, "mu_m3ps2", number_text(fm.moon_params.mu));
        add(r, "radius_m", number_text(fm.moon_params.radius));
        add(r, "inclination_rad", number_text(fm.moon_params.inclination));
        add(r, "phase_rad", number_text(fm.moon_params.phase));
    }
}

} // namespace

configured_forces configure_forces(const force_model& switches, const force_settings& s, double ephemeris_span_s)
{
    configured_forces out;
    force_model& fm = out.model;
    fm = switches;
    fm.zonal_terms.reset();
    fm.field_terms.reset();
    fm.atmosphere.reset();
    fm.radiation.reset();
    fm.ephemeris.reset();
    check_force_combination(fm, s);
    const std::optional<epoch> ep = required_epoch(fm, s);
    if (ep) out.epoch_utc = ep->utc_iso;

    for (const force_id f : enabled_forces(fm)) {
        force_record r;
        r.name = std::string(f->name);
        record_options(r, s, f->name);
        if (f->on == &force_model::zonal)
            configure_zonal(s, fm, r);
        else if (f->on == &force_model::gravity_field)
            configure_gravity_field(s, *ep, fm, r);
        else if (f->on == &force_model::drag)
            configure_drag(s, fm, r);
        else if (f->on == &force_model::srp)
            configure_srp(s, fm, r);
        else
            record_third_body(fm, *f, r);
        if (!out.epoch_utc.empty() && f->on != &force_model::two_body) add(r, "epoch_utc", out.epoch_utc);
        out.records.push_back(std::move(r));
    }
    if (needs_ephemeris(fm)) {
        fm.ephemeris = std::make_shared<const sun_moon_ephemeris>(*ep, 0.0, std::max(ephemeris_span_s, 0.0));
    }
    return out;
}

void cover_ephemeris(force_model& fm, double t_end)
{
    if (!needs_ephemeris(fm) || !fm.ephemeris || fm.ephemeris->t_end() >= t_end) return;
    fm.ephemeris = std::make_shared<const sun_moon_ephemeris>(fm.ephemeris->epoch_of(), 0.0, t_end);
}

} // namespace relmc
