// Command-line input of a single case (relmc init / relmc propagate): chief elements, deputy components,
// constants, rule parameters. Values arrive as "key=value,key=value" lists in SI units (degrees where a key
// ends in _deg); their numbers go to the engine's checks (relmc/engine/evaluate/case_values.hpp, which the Python
// module calls too) and leave as validated SI / radian values. Every rejection names the flag and the field.
#pragma once

#include "relmc/engine/evaluate/case_values.hpp"
#include "relmc/engine/study/domains.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/elements/lvlh.hpp"

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace relmc::cli {

// Bad input (main() prints what() on one line, exit code 2) and no finite prediction (exit code 1): the engine's.
using relmc::deputy_components;
using relmc::input_error;
using relmc::prediction_error;

// One "key=value" list as given after a flag, in the order given.
struct key_values {
    std::string flag;                                       //!< e.g. "--chief", for messages
    std::vector<std::pair<std::string, std::string>> items; //!< raw key and value text
};

// The comma-separated items of `text`, each trimmed of blanks (empty items kept, so callers can reject them).
[[nodiscard]] std::vector<std::string> split_list(const std::string& text);
// The same, with an empty item (",,", a trailing comma, an empty `text`) an input_error naming `flag`.
[[nodiscard]] std::vector<std::string> split_nonempty_list(const std::string& flag, const std::string& text);
[[nodiscard]] key_values split_key_values(const std::string& flag, const std::string& text);
// The numbers of a "key=value" list (parse_number: finite), keys as given, for the engine's checks.
[[nodiscard]] keyed_values numbers_of(const key_values& kv);

// Output times from --t_s T1,T2,..: each in domains::time_s, non-decreasing.
[[nodiscard]] std::vector<double> parse_times(const std::string& text);

// Chief from --chief a_m=..,e=..,i_deg=..,raan_deg=..,argp_deg=..,f_deg=.. (a_m and e required, angles
// default to 0). Every element in its study domain (domains.hpp), and the perigee a (1 - e) above the surface r_e.
[[nodiscard]] elements parse_chief(const std::string& text, const constants& c);

// Deputy components from --deputy x_m=..,y_m=..,z_m=..,vx_mps=..,vy_mps=..,vz_mps=..; absent ones are nullopt.
[[nodiscard]] deputy_components parse_deputy(const std::string& text);

// Rule parameters from --param NAME=VALUE,.. (rho_m).
[[nodiscard]] rule_params parse_rule_params(const std::string& text, rule_id rule);
// --option NAME=VALUE,..: option values of `model` in declaration order, defaults for those not given (models.hpp);
// a switch takes true / false as well as 1 / 0.
[[nodiscard]] std::vector<double> parse_model_options(const std::string& text, const model_entry& model);

} // namespace relmc::cli
