// The options of the truth's forces, declared once: what a study's [truth.<force>] tables and `relmc propagate
// --force-option` may set, their defaults and ranges, and how a set of settings becomes the force_model the
// integrators run (coefficient files read and checksummed, fields truncated, the epoch parsed, the Sun and Moon
// tabled) and the record /truth keeps of it (docs/hdf5-schema.md, /truth).
//
// Which forces act is force_model's switches (force_registry.hpp); this header adds their parameters:
//   gravity_field  file (a shipped field by name, or a path), degree, order
//   zonal          file, degree (J2 .. Jn of the same file; order 0, inertial axes, no epoch needed)
//   drag           density (harris_priester | exponential), hp_exponent, rho0_kgpm3, h0_m, scale_height_m,
//                  reentry_altitude_m
//   srp            shadow (conical | cylindrical | none), p_sun_npm2
//   sun, moon      none (ERFA's series at the epoch, ephemerides.hpp)
//   moon_circular  the orbit's inclination and phase, [truth] keys of their own (force_parameters below)
// and the epoch ([truth] epoch, UTC ISO 8601), which gravity_field, drag, srp, sun and moon need.
#pragma once

#include "relmc/engine/study/domains.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <array>
#include <cstddef>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace relmc {

// One option of one force.
struct force_option {
    std::string_view force;        //!< the force's registry name
    std::string_view name;         //!< key in [truth.<force>] and in --force-option <force>.<name>=<value>
    std::string_view unit;         //!< e.g. "m", "-", "" for text
    std::string_view meaning;      //!< one line for `relmc models` and the docs
    std::string_view default_text; //!< the default as a study would write it
    double min = 0.0, max = 0.0;   //!< numbers: the allowed range (closed)
    bool whole = false;            //!< numbers: whole only
    std::span<const std::string_view> choices{}; //!< text with a fixed set of values (empty: free text or a number)
    bool text = false;                           //!< a text value (a choice, or a file)
};

// Every force option, grouped by force in registry order.
[[nodiscard]] std::span<const force_option> force_options() noexcept;
// The options of one force (empty for a force without any).
[[nodiscard]] std::vector<const force_option*> options_of_force(std::string_view force);
// The option `name` of `force`, or null.
[[nodiscard]] const force_option* find_force_option(std::string_view force, std::string_view name) noexcept;
// "number in [lo, hi]", "whole number in [lo, hi]", "one of a, b", "a file name or path": for messages.
[[nodiscard]] std::string force_option_domain(const force_option& o);

// A force's parameter set by a [truth] key of its own rather than a [truth.<force>] option: the circular Moon's orbit
// (Hou et al. 2012 section 4 leaves it free; docs/hou-control.md). Each is declared once, here, and read by the study
// parser ([truth] <key>), relmc init and propagate (--<key>), the Python module (the case's <key>) and the docs
// (relmc models: the force's parameters; relmc validate --bounds).
struct force_parameter {
    std::string_view force;         //!< the force's registry name
    std::string_view key;           //!< [truth] key, the flag --<key>, the Python keyword
    std::string_view meaning;       //!< one line for --help and the docs
    value_domain domain;            //!< allowed values, in the key's unit (domain.unit)
    double default_value;           //!< [key's unit] the value of force_model{} (moon_model's defaults)
    double to_si;                   //!< [-] factor from the key's unit to the force model's
    double& (*in)(force_model& fm); //!< where the value goes, in SI
};
inline constexpr std::array<force_parameter, 2> force_parameters{{
    {"moon_circular",
     "moon_inclination_deg",
     "the circular Moon's orbit plane turned about +X from the equator",
     {"Moon inclination", "deg", 0.0, 180.0, false, false, domains::inf},
     0.0,
     deg,
     [](force_model& fm) -> double& { return fm.moon_params.inclination; }},
    {"moon_circular",
     "moon_phase_deg",
     "the circular Moon's argument of latitude at t = 0",
     {"Moon phase", "deg", -domains::inf, domains::inf, false, false, 1e6},
     0.0,
     deg,
     [](force_model& fm) -> double& { return fm.moon_params.phase; }},
}};
// One value a force_parameters row, in the key's unit.
using force_parameter_values = std::array<double, force_parameters.size()>;
[[nodiscard]] constexpr force_parameter_values default_force_parameter_values() noexcept
{
    force_parameter_values v{};
    for (std::size_t k = 0; k < force_parameters.size(); ++k) v[k] = force_parameters[k].default_value;
    return v;
}
// The force parameters of `force` as "[truth] key [unit] = default (interval): meaning; ..." ("" for none).
[[nodiscard]] std::string force_parameters_text(std::string_view force);

using force_option_value = std::variant<double, std::string>;

// What a study or a command line set: the epoch and the options given (the others keep their defaults).
struct force_settings {
    std::string epoch_utc; //!< [truth] epoch as given ("" if none)
    //! how the caller's user gives the epoch, for the message when a force needs one ("--epoch" on the command line)
    std::string epoch_key = "[truth] epoch";
    std::map<std::string, std::map<std::string, force_option_value>> options; //!< [force][option]
    //! where relative coefficient-file paths are resolved (the study file's folder; the working directory on the
    //! command line)
    std::filesystem::path base_dir;
};

// Checks a value against an option: the message of the first violation, or "" if it is allowed.
[[nodiscard]] std::string force_option_violation(const force_option& o, const force_option_value& v);

// The folder of the coefficient files shipped with relmc: $RELMC_DATA_DIR, else the source tree's data/, else
// share/relmc/data of an installed relmc.
[[nodiscard]] std::filesystem::path relmc_data_dir();

// The record of one enabled force (/truth/<force> in the result file): its parameters as text, in a fixed order.
struct force_record {
    std::string name;
    std::vector<std::string> parameter_names;
    std::vector<std::string> parameter_values;
};

// A configuration that cannot be built: the force and option it concerns ("" where none: the force list; option
// "epoch" for [truth] epoch), and the reason, for the study parser's and the command line's messages.
struct force_config_error : std::invalid_argument {
    std::string force, option, reason;
    force_config_error(std::string f, std::string o, std::string why)
        : std::invalid_argument(f.empty() ? why : "[truth." + f + "] " + o + ": " + why), force(std::move(f)),
          option(std::move(o)), reason(std::move(why))
    {
    }
};

// fm's switches with the parameter objects of settings built (coefficient file read and truncated, epoch, Sun and
// Moon table for [0, ephemeris_span_s], atmosphere, radiation). Throws force_config_error (unreadable or malformed
// file, degree beyond the file's, a missing or malformed epoch, forces that exclude each other).
struct configured_forces {
    force_model model;
    std::vector<force_record> records; //!< each enabled force, registry order
    std::string epoch_utc;             //!< normalized epoch ("" if none)
};
[[nodiscard]] configured_forces configure_forces(const force_model& switches, const force_settings& settings,
                                                 double ephemeris_span_s = 86400.0);

// fm with its Sun and Moon table covering [0, t_end] (rebuilt from the table's epoch when the current one ends
// earlier; a table's values at a time do not depend on its span, ephemerides.hpp). No-op when fm needs none.
void cover_ephemeris(force_model& fm, double t_end);

} // namespace relmc
