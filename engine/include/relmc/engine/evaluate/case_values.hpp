// The inputs of single cases (relmc init / relmc propagate, and the Python module's init and propagate) as numbers:
// validated against the study's domains (domains.hpp) and turned into what the kernels take. The command line reads
// its "key=value" text into these functions (engine/cli/case_input.cpp); the Python module hands them its arrays and
// dictionaries; both therefore refuse the same values with the same one-line message, which names the command-line
// flag and the field (e.g. "--chief: e = 1.2: eccentricity must be in [0, 1)").
#pragma once

#include "relmc/engine/study/domains.hpp"
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/forces/force_registry.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <array>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace relmc {

// Bad input of a single case; the CLI prints what() on one line and exits with code 2, the Python module raises
// ValueError with it.
class input_error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// A model or truth produced no finite state for valid input; the CLI prints what() and exits with code 1.
class prediction_error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// Named numbers as given, in the order given: (key, value) pairs.
using keyed_values = std::vector<std::pair<std::string, double>>;

// The finite number in `text`, or input_error naming flag and key: "{flag}: {key} = 'x' is not a number".
[[nodiscard]] double parse_number(const std::string& flag, const std::string& key, const std::string& text);
// The same, inside domain `d` (domains.hpp: the study parser's ranges): "{flag}: {key} = {text}: {reason}".
[[nodiscard]] double parse_in_domain(const std::string& flag, const std::string& key, const std::string& text,
                                     const value_domain& d);
// The CLI11 check of a number flag (--accuracy, --rtol, --mu, ...): "" when `text` is a finite number inside `d`,
// else the reason, the same one parse_in_domain gives (NaN and inf included, which CLI::Range lets through).
[[nodiscard]] std::string domain_violation(const std::string& text, const value_domain& d);
// v, if it is inside d; input_error "{flag}: {key} = {v}: {reason}" otherwise (v in its shortest round-trip form).
double check_in_domain(const std::string& flag, const std::string& key, double v, const value_domain& d);

// The deputy's components [x, y, z, vx, vy, vz] as study keys: x_m, y_m, z_m, vx_mps, vy_mps, vz_mps.
inline constexpr std::array<const char*, 6> deputy_keys{"x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"};

// Chief from a_m, e, i_deg, raan_deg, argp_deg, f_deg (a_m and e required, angles default to 0). Every element in
// its study domain (domains.hpp), and the perigee a (1 - e) above the surface r_e. Messages name --chief.
[[nodiscard]] elements chief_from_values(const keyed_values& items, const constants& c);

// Deputy components by key (deputy_keys); absent ones are nullopt. Each in its domain. Messages name --deputy.
using deputy_components = std::array<std::optional<double>, 6>;
[[nodiscard]] deputy_components deputy_from_values(const keyed_values& items);
// Component j (deputy_keys order) checked against its domain.
double check_deputy_component(std::size_t j, double v);

// Rule parameters by key (rule_inputs: rho_m), each in its domain; every input the rule needs must be there.
[[nodiscard]] rule_params rule_params_from_values(const keyed_values& items, rule_id rule);
// Named texts as given, in the order given: (key, text) pairs.
using keyed_texts = std::vector<std::pair<std::string, std::string>>;
// Option values of `model` in declaration order from NAME = VALUE texts as --option writes them, defaults for those
// not given (models.hpp): a choice option's value by name (model_option::choices), a switch's true / false or a
// number, any other option's a number (parse_number) in its domain. Messages name --option.
[[nodiscard]] std::vector<double> model_options_from_texts(const keyed_texts& items, const model_entry& model);

// The preset names of constant_presets (constants.hpp), comma separated: what --constants takes.
[[nodiscard]] std::string constant_preset_names();

// Constants from a preset name (constant_presets) and the single overrides mu, re, j2 (each nullopt when
// not given). Messages name --constants, --mu, --re, --j2.
[[nodiscard]] constants resolve_constants(const std::string& preset, std::optional<double> mu, std::optional<double> re,
                                          std::optional<double> j2);

// "rotating" or "inertial" (the conventions a given deputy velocity may be in, lvlh.hpp). Message names --velocity.
[[nodiscard]] velocity_frame velocity_frame_from_name(const std::string& text);

// Worker threads as relmc run --threads and the Python module's threads= take them: a whole number in
// [0, max_threads], 0 meaning all cores. Results never depend on it; the bound keeps a typo from ending the process:
// libgomp exits the process when the system cannot create a parallel region's threads (threads=40000 did, from
// Python, on the 2-core test machine; 5000 still started), and no machine relmc runs on has more than 1024 cores.
inline constexpr int max_threads = 1024;
// "" when `text` is such a number, else the reason: "{text}: expected a whole number in [0, 1024] (0: all cores)".
[[nodiscard]] std::string threads_violation(const std::string& text);

// Output times: each in domains::time_s, non-decreasing. Messages name --t_s and the time's 1-based position.
void check_times(std::span<const double> t);

// The deputy's relative state ready for a rule, in the velocity convention it was given in: the given components,
// the components the rule solves set to zero (a velocity conversion mixes in positions only, which are either all
// given or all solved, so the zeros never leak into a given component). A component the rule needs but that is
// absent is an input_error naming it.
[[nodiscard]] state6 assemble_deputy(const deputy_components& given, rule_id rule);

// The truth's forces and the settings they read, as named by the user: --forces, the force parameters (the circular
// Moon's orbit, truth_forces.hpp), --epoch and --force-option FORCE.NAME=VALUE items (values as text: a file path, a
// density model or a number).
struct force_request {
    std::vector<std::string> names = default_force_names();               //!< force names (force_registry.hpp)
    force_parameter_values parameters = default_force_parameter_values(); //!< one a force_parameters row
    std::string epoch;                                                    //!< UTC ISO 8601, "" for none
    std::vector<std::string> options;                                     //!< "FORCE.NAME=VALUE"
};
// The force model of a request, configured (coefficient files read, epoch parsed; relative paths resolved against
// the working directory). Messages name --forces, --<key> of a force parameter, --epoch, --force-option.
[[nodiscard]] force_model forces_from_request(const force_request& r);

// The spacecraft coefficients C_D A / m and C_R A / m of chief and deputy [m^2/kg], each in the study's [chief] /
// [deputy] domain. Messages name --cd_area_over_mass, --cr_area_over_mass.
[[nodiscard]] spacecraft_pair spacecraft_from_values(const std::array<double, 2>& cd, const std::array<double, 2>& cr);

} // namespace relmc
