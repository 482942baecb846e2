// Command-line input of a single case (relmc init / relmc propagate): chief elements, deputy components,
// constants, rule parameters. Values arrive as "key=value,key=value" lists in SI units (degrees where a key
// ends in _deg) and leave as validated SI / radian values. Every rejection names the flag and the field.
#pragma once

#include "relmc/engine/domains.hpp"
#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/elements.hpp"
#include "relmc/kernels/lvlh.hpp"
#include "relmc/kernels/models.hpp"

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace relmc::cli {

// Bad command-line input; main() prints what() on one line and exits with code 2.
class input_error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// A model or truth produced no finite state for valid input; main() prints what() and exits with code 1.
class prediction_error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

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
// The finite number in `text`, or input_error naming flag and key.
[[nodiscard]] double parse_number(const std::string& flag, const std::string& key, const std::string& text);
// The same, inside domain `d` (domains.hpp: the study parser's ranges).
[[nodiscard]] double parse_in_domain(const std::string& flag, const std::string& key, const std::string& text,
                                     const value_domain& d);

// The CLI11 check of a number flag (--accuracy, --rtol, --mu, ...): "" when `text` is a finite number inside `d`,
// else the reason parse_in_domain gives ("= nan is not a finite number"; CLI::Range lets NaN through).
[[nodiscard]] std::string domain_violation(const std::string& text, const value_domain& d);

// Output times from --t_s T1,T2,..: each in domains::time_s, non-decreasing.
[[nodiscard]] std::vector<double> parse_times(const std::string& text);

// Chief from --chief a_m=..,e=..,i_deg=..,raan_deg=..,argp_deg=..,f_deg=.. (a_m and e required, angles
// default to 0). Every element in its study domain (domains.hpp), and the perigee a (1 - e) above the surface r_e.
[[nodiscard]] elements parse_chief(const std::string& text, const constants& c);

// Deputy components from --deputy x_m=..,y_m=..,z_m=..,vx_mps=..,vy_mps=..,vz_mps=..; absent ones are nullopt.
using deputy_components = std::array<std::optional<double>, 6>;
[[nodiscard]] deputy_components parse_deputy(const std::string& text);

// Rule parameters from --param NAME=VALUE,.. (rho_m).
[[nodiscard]] rule_params parse_rule_params(const std::string& text, rule_id rule);
// --option NAME=VALUE,..: option values of `model` in declaration order, defaults for those not given (models.hpp);
// a switch takes true / false as well as 1 / 0.
[[nodiscard]] std::vector<double> parse_model_options(const std::string& text, const model_entry& model);

// Constants from --constants PRESET and the single overrides --mu, --re, --j2 (each nullopt when not given).
[[nodiscard]] constants resolve_constants(const std::string& preset, std::optional<double> mu, std::optional<double> re,
                                          std::optional<double> j2);

[[nodiscard]] velocity_frame parse_velocity_frame(const std::string& text);

// The deputy's relative state ready for a rule, in the velocity convention it was given in: the given components,
// the components the rule solves set to zero (a velocity conversion mixes in positions only, which are either all
// given or all solved, so the zeros never leak into a given component). A component the rule needs but that is
// absent is an input_error naming it.
[[nodiscard]] state6 assemble_deputy(const deputy_components& given, rule_id rule);

} // namespace relmc::cli
