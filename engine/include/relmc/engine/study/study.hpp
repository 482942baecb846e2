// Study files: parsing and validation of a TOML study into a `study` (SI units, radians inside).
//
// A study names the chief orbit, the deputy's initial LVLH components, the initialization rules and prediction
// models to compare, the truth force model, the time grid and the output. Numeric initial conditions may be fixed,
// swept (lists, grids: their full factorial) or drawn (uniform, normal) `samples` times per sweep point; see
// docs/studies.md for every key and sampling.hpp for how sample i is computed.
//
// Every error in a study, syntactic or physical, is reported as one `study_error` naming the file, line, column
// and key, before any work is done:
//     studies/x.toml:12:1: [chief] e = 1.2: eccentricity must be in [0, 1)
#pragma once

#include "relmc/engine/study/parameter.hpp"
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/engine/study/truth_integrator.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace relmc {

// An invalid study. what() is the full one-line message "file:line:col: context: reason" (line and column are
// omitted when 0, e.g. for a missing section). The CLI maps it to exit code 2.
class study_error : public std::runtime_error {
  public:
    study_error(std::string file, int line, int column, std::string key, std::string reason);

    [[nodiscard]] const std::string& file() const noexcept { return file_; }
    [[nodiscard]] int line() const noexcept { return line_; }     //!< 1-based, 0 if unknown
    [[nodiscard]] int column() const noexcept { return column_; } //!< 1-based, 0 if unknown
    // The offending key as "[section] key" (with ".sub" or "[index]" inside inline tables and arrays), possibly
    // followed by " = value"; empty for TOML syntax errors.
    [[nodiscard]] const std::string& key() const noexcept { return key_; }
    [[nodiscard]] const std::string& reason() const noexcept { return reason_; }

  private:
    std::string file_;
    int line_ = 0;
    int column_ = 0;
    std::string key_;
    std::string reason_;
};

enum class sampling_method { random, lhs, sobol };

[[nodiscard]] std::string_view name(sampling_method m) noexcept;

struct truth_config {
    //! [truth] forces (force_registry.hpp) and the Moon's orbit (inclination and phase from the study, radians);
    //! two-body is on in every valid study
    force_model forces{};
    force_settings force_options;            //!< [truth] epoch and [truth.<force>] tables as given (truth_forces.hpp)
    std::vector<force_record> force_records; //!< each enabled force with all its parameters (/truth/<force>)
    std::string epoch_utc;                   //!< [truth] epoch, normalized ("" if none)
    double accuracy = 1e-9; //!< [-] target relative position error over the run, relative to the separation
    //! [-] [truth] integrator (truth.hpp; the default is all_truth_integrators[0])
    truth_integrator integrator = all_truth_integrators[0];
    double rtol = 0.0;   //!< [-] expert override of the relative-state tolerance (0: derived from accuracy)
    double atol_m = 0.0; //!< [m] expert override of the relative position floor (0: derived)
};

// Output times: either `orbits` chief periods with `points_per_orbit` steps each (t_k = k T / points_per_orbit,
// k = 0 .. orbits * points_per_orbit, T the two-body period of the sample's chief), or explicit times.
struct time_config {
    bool explicit_times = false;
    std::uint64_t orbits = 0;           //!< [-] number of chief periods
    std::uint64_t points_per_orbit = 0; //!< [-] output steps per period
    std::vector<double> t_s;            //!< [s] explicit output times, strictly increasing, >= 0
};

// [output] trajectories_of: which draws of a sweep point keep their trajectories (docs/studies.md [output]).
enum class trajectory_choice {
    valid, //!< the first `trajectories` draws valid at t = 0 under every rule (trajectory_selection.hpp)
    all,   //!< the first `trajectories` draws
};

struct output_config {
    std::string path; //!< result file (as written in the study; default "<study name>.h5")
    //! [-] [output] trajectories, K: draws per sweep point that keep their trajectories (<= samples). Not named
    //! `trajectories`: it is no longer a count of samples from 0 (trajectory_samples lists them).
    std::uint64_t per_sweep_point = 0;
    trajectory_choice trajectories_of = trajectory_choice::valid; //!< which K draws
    //! [-] the kept sample indices, sorted: at most K a sweep point, fewer where a sweep point has fewer than K
    //! valid draws. Empty (made) when K = 0; otherwise made after parsing by with_trajectory_selection
    //! (trajectory_selection.hpp), which initializes every rule: a later stage than the parser's.
    std::optional<std::vector<std::uint64_t>> selection;

    //! The kept sample indices (selection). Throws std::logic_error when the study keeps trajectories and the
    //! selection was not made: a run, layout or merge of such a study must go through with_trajectory_selection.
    [[nodiscard]] const std::vector<std::uint64_t>& trajectory_samples() const
    {
        if (!selection)
            throw std::logic_error("[output] trajectories: the selection was not made (with_trajectory_selection)");
        return *selection;
    }

    //! Whether sample i keeps its trajectory (in trajectory_samples()).
    [[nodiscard]] bool keeps_trajectory(std::uint64_t i) const
    {
        const std::vector<std::uint64_t>& kept = trajectory_samples();
        return std::binary_search(kept.begin(), kept.end(), i);
    }
};

// [control]: Hou sec. 4 loose control inside the truth integration (hou_control.hpp); absent = no control.
struct control_config {
    bool enabled = false;         //!< [-] the study has a [control] table
    bool apply = true;            //!< [-] apply the impulses (false: uncontrolled reference, maneuvers only recorded)
    std::uint64_t every_revs = 0; //!< [-] chief revolutions between maneuvers (>= 3, < [time] orbits)
    bool f_given = false;         //!< [-] control_f_deg given; otherwise the control point is the chief's initial f
    double f_control = 0;         //!< [rad] chief true anomaly of the control point
    std::uint64_t points_per_orbit = 32; //!< [-] control grid (drift estimates), a multiple of [time] points_per_orbit
};

struct study {
    // --- provenance
    std::string file; //!< path as given to the parser (used in messages)
    std::string text; //!< full study text, verbatim (stored in the result file)

    // --- [study]
    std::string name;
    std::string description;
    std::uint64_t seed = 0;
    std::uint64_t samples = 1; //!< draws per sweep point

    // --- [sampling]
    sampling_method method = sampling_method::random;
    bool scramble = true; //!< Owen scrambling of the Sobol points (method = sobol only)

    // --- [constants]
    std::string constants_preset = "egm2008";
    constants consts = egm2008;

    // --- [chief], [deputy]: the sampleable parameters in canonical order (param_catalogue())
    std::array<parameter, n_params> params{};
    bool chief_by_perigee_altitude = false;                    //!< hp_m given instead of a_m
    velocity_frame deputy_velocity = velocity_frame::rotating; //!< convention of vx_mps, vy_mps, vz_mps

    // --- [initializations], [models]
    std::vector<rule_id> rules;
    std::vector<model_id> models;
    //! each model's option values, declaration order (models.hpp), defaults where [models.<model>] sets none; the
    //! parser fills one vector per model
    std::vector<std::vector<double>> model_options;

    truth_config truth;
    time_config time;
    output_config output;
    control_config control;

    // --- derived by the parser
    std::vector<param_id> swept;     //!< swept parameters, canonical order (last varies fastest)
    std::vector<param_id> random;    //!< distributed parameters, canonical order (Sobol dimension = rank)
    std::uint64_t sweep_points = 1;  //!< product of the swept parameters' value counts
    std::uint64_t total_samples = 1; //!< sweep_points * samples

    [[nodiscard]] const parameter& param(param_id id) const noexcept { return params[index(id)]; }
    // Option values of models[m], declaration order (models.hpp).
    [[nodiscard]] std::span<const double> options_of(std::size_t m) const noexcept { return model_options[m]; }
};

// "name (option = value, ..)" for a model with options, "name" for one without (run summary, validate, propagate);
// values: one per option, declaration order.
[[nodiscard]] std::string model_with_options(const model_entry& model, std::span<const double> values);
// What values an option takes, for messages and listings: "a switch: true / false (or 1 / 0)", "a whole number in
// [1, 4]", "a number in [0, 10]".
[[nodiscard]] std::string option_domain(const model_option& o);

// Parse and validate a study file. Throws study_error (also when the file cannot be read).
[[nodiscard]] study parse_study_file(const std::filesystem::path& path);
// Parse and validate study text; pseudo_path names it in error messages and in study::file.
[[nodiscard]] study parse_study_text(std::string_view text, std::string_view pseudo_path);

} // namespace relmc
