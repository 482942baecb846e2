// The registry of prediction models and initialization rules, and one dispatch entry point for each kind.
//
// A model or a rule is declared once, by an entry (model_entry, rule_entry) defined in the kernel's own source file
// next to its formulas: its name, source equations, validity domain, the inputs it needs and its kernel. The
// registry (kernels/src/models/registry.cpp) lists the entries, one line each; everything else (the CLI's models, init
// and propagate commands, the study parser and its validation, the HDF5 layout's names, bench_analytic, the plotting
// scripts through `relmc models --json`, the generated model list of docs/studies.md) reads from it.
// docs/adding-a-model.md walks through adding a model.
//
// Models. A model's kernel predicts, for a batch of n lanes, the relative state at the times t[k]:
//     void kernel(const model_batch& in, std::span<const double> t, std::span<double> out)
// in.chief0 holds the chief's osculating elements and in.rel0 the deputy's relative state at epoch (LVLH,
// rotating-frame rate of the chief's osculating two-body orbit, lvlh.hpp's `osculating` convention); out receives
// the predicted relative states (LVLH of the chief at epoch + t[k], same convention) as t.size() consecutive 6 x n
// blocks: component j of lane i at t[k] at out[(6 k + j) n + i]. A model that needs more than that declares it in
// its entry and finds it in model_batch:
//  - chief_inputs: chief elements derived from the osculating ones by a transform kernel (chief_transform), e.g.
//    the mean J2 elements of a mean/osculating map; the dispatch runs each transform once per batch and hands the
//    results to the kernel in the same order (in.chief_inputs[q] is the output of entry.chief_inputs[q]);
//  - options: named numeric settings with a default and a domain, handed to the kernel in declaration order
//    (in.options[q] is the value of entry.options[q]); callers of the dispatch may pass values, else the defaults
//    apply. Study files set them in a sub-table of [models] (docs/studies.md), `relmc propagate` with --option.
//    A choice option names its values (model_option::choices; its number is the index of the name);
//  - needs: per-lane inputs (model_input) that depend on more than the lane's initial state, e.g. the drag
//    derivatives the engine derives from the truth's density model or fits to the truth
//    (engine/src/evaluate/drag_derivatives.cpp); the caller of the dispatch hands them over as in.lane_inputs (row q:
//    input entry.needs[q]), or none (an empty view), and the entry's `validity` says what the kernel does then.
// Kernels evaluate every lane through one vector code path of prediction_block_lanes lanes (vector_math.hpp), so
// a lane's bits never depend on the batch it is in or on the entry point used (predict, predict_batch,
// predict_batch_times).
//
// Rules. Every initialization rule has the signature
//     state6 rule(const constants& c, const elements& chief, const state6& rel_H, const rule_params& p)
// : it returns rel_H with the components it solves for overwritten (osculating two-body frame rate, lvlh.hpp, on
// input and output; rules whose equations use the inertial difference convert inside). A rule that needs a per-sample
// input besides the state (the circle designs' track radius) lists it in its entry (rule_entry::needs) and reads it
// from p (p[rule_input::rho]).
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/types.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace relmc {

// ---- models --------------------------------------------------------------------------------------------------------

// A transform of the chief's osculating elements into elements a model reads instead or as well (e.g. mean J2
// elements). kernel maps the 6 x n osculating elements (a, e, i, raan, argp, f) to 6 x n elements of the same layout
// (what each component means is the transform's to state in `source`); it must give a lane the same bits in any
// batch.
struct chief_transform {
    std::string_view name;   //!< identifier, e.g. "mean_j2"
    std::string_view source; //!< paper and equations implemented, and the meaning of the six output components
    void (*kernel)(const constants& c, soa_cview osculating, soa_view out) noexcept;
};

// A model option: a number in [min, max] (a whole number when `whole`), default_value unless the caller of the
// dispatch passes one. A whole-number option on [0, 1] is a switch: study files may write it true / false. A choice
// option lists the names of its values in `choices` (whole, min 0, max choices.size() - 1; its number is the index
// of the name): study files and --option write the name, result files record it (choice_name).
struct model_option {
    std::string_view name;    //!< identifier in study files, on the command line and in result files
    std::string_view unit;    //!< e.g. "m", "-"
    std::string_view meaning; //!< one line for `relmc models`
    double default_value;
    double min;
    double max;
    bool whole;                                  //!< only whole numbers (a count, a choice, a switch)
    std::span<const std::string_view> choices{}; //!< a choice option's value names (value = index), else empty

    [[nodiscard]] bool is_choice() const noexcept { return !choices.empty(); }
    [[nodiscard]] bool is_switch() const noexcept { return whole && min == 0.0 && max == 1.0 && !is_choice(); }
};

// A per-lane input of a model (model_entry::needs): declared once, with its key, unit and meaning.
enum class model_input : std::uint8_t {
    da_dot,  //!< drag derivative of the relative semi-major axis (koenig_j2_drag.hpp)
    dex_dot, //!< drag derivative of the relative eccentricity vector, x in the chief's perigee frame
    dey_dot, //!< the same, y
};
struct model_input_info {
    model_input id;
    std::string_view key;     //!< name in listings
    std::string_view unit;    //!< e.g. "1/s"
    std::string_view meaning; //!< one line for `relmc models`
};
inline constexpr std::array<model_input_info, 3> model_inputs{{
    {model_input::da_dot, "da_dot", "1/s", "drag derivative of the relative semi-major axis"},
    {model_input::dex_dot, "dex_dot", "1/s", "drag derivative of the relative eccentricity vector, chief perigee x"},
    {model_input::dey_dot, "dey_dot", "1/s", "drag derivative of the relative eccentricity vector, chief perigee y"},
}};
[[nodiscard]] constexpr const model_input_info& input_info(model_input q) noexcept
{
    return model_inputs[static_cast<std::size_t>(q)];
}

// Everything a model kernel reads for a batch of n lanes (see the header comment).
struct model_batch {
    const constants& c;
    soa_cview chief0;                        //!< [6 x n] osculating chief elements at epoch (a, e, i, raan, argp, f)
    std::span<const soa_cview> chief_inputs; //!< [6 x n each] the entry's chief_inputs, in order
    soa_cview rel0;                          //!< [6 x n] relative state at epoch, LVLH, osculating frame rate
    std::span<const double> options;         //!< the entry's options, in order
    //! [needs.size() x n] the entry's per-lane inputs (row q: entry.needs[q]), or empty (data.empty()): none
    soa_cview lane_inputs{};
};

using model_kernel = void (*)(const model_batch& in, std::span<const double> t, std::span<double> out);

struct model_entry {
    std::string_view name;                                //!< identifier in study files and on the command line
    std::string_view source;                              //!< paper and equations implemented
    std::string_view validity;                            //!< where the model holds
    std::span<const chief_transform* const> chief_inputs; //!< derived chief elements the kernel reads
    std::span<const model_option> options;                //!< settings the kernel reads
    model_kernel kernel;
    std::span<const model_input> needs{}; //!< per-lane inputs the kernel reads (model_batch::lane_inputs)
};

// A model of the registry. Compares by identity: there is one entry per model.
using model_id = const model_entry*;

// What the velocity a model kernel returns is (its input velocity is always the osculating one, above):
//  - osculating: the rotating-frame rate of the chief's osculating two-body orbit, omega = (0, 0, |h| / r^2);
//  - j2_rolling: the rotating-frame rate of the chief's frame under two-body + J2, with its roll omega_x =
//    r (a_J2 . h_hat) / |h| (lvlh.hpp): the J2 mean-element theories (koenig_j2, gim_alfriend) map back to the
//    osculating LVLH state of a J2 chief, whose frame rolls.
// Each model's is declared in the registry (registry.cpp, beside its line in the model list).
enum class model_velocity : std::uint8_t { osculating, j2_rolling };
[[nodiscard]] model_velocity velocity_convention(const model_entry& m) noexcept;
// Each convention's name and meaning, declared once (relmc models, the result file's trajectory groups).
struct model_velocity_info {
    model_velocity id;
    std::string_view name;
    std::string_view meaning; //!< one line
};
inline constexpr std::array<model_velocity_info, 2> model_velocities{{
    {model_velocity::osculating, "osculating",
     "rotating-frame rate of the chief's osculating two-body orbit, omega = (0, 0, |h| / r^2): no roll"},
    {model_velocity::j2_rolling, "j2_rolling",
     "rotating-frame rate of the chief's frame under two-body + J2, its roll omega_x = r (a_J2 . h_hat) / |h| "
     "included"},
}};
[[nodiscard]] constexpr const model_velocity_info& velocity_info(model_velocity v) noexcept
{
    return model_velocities[static_cast<std::size_t>(v)];
}
// The frame rate omega_HN_H [rad/s] (LVLH components) that turns model m's output velocity into the inertial
// difference, w = v + omega x rho, for a chief at the inertial state chief_N: (0, 0, |h| / r^2) plus, for a
// j2_rolling model, the J2 roll omega_x. The osculating convention ignores omega_x (convert_velocity).
[[nodiscard]] vec3 model_frame_rate(const model_entry& m, const constants& c, const state6& chief_N) noexcept;
// [m/s^2] The acceleration whose part normal to the orbit plane rolls model m's velocity frame (lvlh.hpp): the J2
// acceleration at chief_N for a j2_rolling model, zero for an osculating one; model_frame_rate is
// lvlh_from_chief(chief_N, model_frame_acceleration(m, c, chief_N)).omega_HN_H.
[[nodiscard]] vec3 model_frame_acceleration(const model_entry& m, const constants& c, const state6& chief_N) noexcept;

// Where model m's declared domain excludes a chief (registry.cpp, the one place a domain is declared): a one-line
// reason, or empty. chief: osculating elements at epoch; c and options (m's, declaration order; empty: the defaults)
// give the elements the model reads. Declared:
//  - the J2 mean-element theories (koenig_j2, koenig_j2_drag, koenig_j2_drag_eccentric, gim_alfriend) exclude
//    inclinations within critical_inclination_margin_deg of the critical 63.435 / 116.565 deg, where the long-period
//    terms of their Brouwer-Lyddane map divide by 1 - 5 cos^2 i. The margin, measured against the truth (two-body +
//    J2, 5 orbits, 1 km deputy): koenig_j2's error is 1.6x its value far from it at 0.53 deg off (e = 0.05) but 100x
//    at e = 0.3; at ~1 deg off 1.2x-9x for e = 0.05 and 0.3; larger eccentricities need a larger margin (not
//    measured);
//  - the same four exclude inclinations within equatorial_margin_deg of 0 and 180 deg, where the relative orbital
//    elements' diy = sin(i) dOmega (roe.hpp) make dOmega of order one for any cross-track separation; at i = 0 the
//    kernels return NaN (gim_alfriend also at 179.9 deg). Measured against the truth (two-body + J2, 5 orbits,
//    e = 0.05, deputies of 0.23, 2.3 and 23 km; ratios to koenig_j2's error at i = 5 deg, 3 cm, 2.7 m, 330 m): 0.65x,
//    2.2x, 1.6x at 0.1 deg; 10x, 11x, 3.4x at 0.03 deg; 7e4x, 760x, 7.5x at 1e-6 deg; within 1.1x from 0.3 to 5 deg.
//    Retrograde it grows earlier: 22x, 2.6x, 1.0x at 179 deg (1 deg off, not flagged), 59x, 6.6x, 1.2x at 179.5 deg,
//    2.9e3x, 330x, 24x at 179.9 deg. gim_alfriend's grows below 1e-3 deg and above 179.5 deg;
//  - gim_alfriend excludes circular chiefs, e = 0 (its Sigma passes through 1 / e: gim_alfriend.hpp; NaN there);
//  - koenig_j2_drag_eccentric excludes chiefs of mean e < koenig_eccentric_min_e = 0.05 (koenig_j2_drag_eccentric.hpp:
//    its kernel returns NaN there), e the mean e it reads (the osculating one with mean_map off).
// Studies give such a sample the status outside_domain in that model's table (sample_status.hpp); relmc propagate
// prints the reason on one line: a warning where the model still gives finite states (exit 0), an error where it
// gives none (exit 2); relmc.propagate gives the lane the status outside_domain.
inline constexpr double critical_inclination_margin_deg = 1.0;
inline constexpr double equatorial_margin_deg = 1.0;
[[nodiscard]] std::string outside_domain(const model_entry& m, const elements& chief, const constants& c = egm2008,
                                         std::span<const double> options = {});

// Registered models, in the order `relmc models` lists them.
[[nodiscard]] std::span<const model_id> model_registry() noexcept;
[[nodiscard]] std::optional<model_id> model_from_name(std::string_view name) noexcept;
// The registered models' names, comma separated (for messages).
[[nodiscard]] std::string model_names();
// Default option values of a model, in declaration order.
[[nodiscard]] std::vector<double> default_options(const model_entry& m);
// Index of the option called `name` in m.options, or nothing.
[[nodiscard]] std::optional<std::size_t> option_index(const model_entry& m, std::string_view name) noexcept;
// Whether v is an allowed value of o (in [min, max], whole when o.whole).
[[nodiscard]] bool option_allows(const model_option& o, double v) noexcept;
// The names of m's options, comma separated, or "none" (for messages).
[[nodiscard]] std::string option_names(const model_entry& m);
// The value of choice option o called `name` (the index of the name in o.choices), or nothing.
[[nodiscard]] std::optional<double> choice_value(const model_option& o, std::string_view name) noexcept;
// The name of value v of choice option o ("" if v names none).
[[nodiscard]] std::string_view choice_name(const model_option& o, double v) noexcept;
// Value v of option o as text: a choice option's name, else the shortest decimal that reads back to v.
[[nodiscard]] std::string option_value_text(const model_option& o, double v);

// Lanes per block of the batch kernels (vector_math.hpp): batches are evaluated in blocks of this many lanes.
inline constexpr std::size_t prediction_block_lanes = 16;

// Multi-time batch prediction: chief0 and rel0 are 6 x n structure-of-arrays; out holds t.size() consecutive 6 x n
// blocks (component j of lane i at t[k] at out[(6 k + j) n + i]), out.size() >= 6 n t.size(). options are the model's
// option values in declaration order (empty: the defaults). The chief inputs the model needs are computed here.
// lane_inputs: m.needs.size() x n per-lane inputs (row q: m.needs[q]), or empty (none given; the model's validity
// says what it does then).
void predict_batch_times(const model_entry& m, const constants& c, soa_cview chief0, soa_cview rel0,
                         std::span<const double> t, std::span<double> out, std::span<const double> options = {},
                         soa_cview lane_inputs = {});
// Batch prediction at one time: out is 6 x n and may be the same storage as rel0. Same bits as predict_batch_times.
void predict_batch(const model_entry& m, const constants& c, soa_cview chief0, soa_cview rel0, double t, soa_view out,
                   std::span<const double> options = {}, soa_cview lane_inputs = {});
// One lane at one time (lane_inputs: the m.needs.size() inputs of the lane, or empty). Same bits as the batch forms.
[[nodiscard]] state6 predict(const model_entry& m, const constants& c, const elements& chief0, const state6& rel0_H,
                             double t, std::span<const double> options = {}, std::span<const double> lane_inputs = {});

// ---- rules ---------------------------------------------------------------------------------------------------------

// Per-sample inputs of the rules beyond the given state components, each declared once here: its key (the study's
// [deputy] key, drawn per sample like every [deputy] key, and the name `relmc init --param` takes), unit and
// meaning. A rule lists the ones it reads in its entry (rule_entry::needs) and finds them in rule_params. A new input
// is an enumerator and a row here, and a sampled parameter with the same key in the engine's catalogue
// (engine/include/relmc/engine/study/parameter.hpp; tests/engine/sampling/test_sampling.cpp checks that every input
// has one).
// docs/adding-a-model.md.
enum class rule_input : std::uint8_t {
    rho, //!< [m] track radius of the circle designs
};
struct rule_input_info {
    rule_input id;
    std::string_view key;     //!< [deputy] key and --param name
    std::string_view unit;    //!< SI unit
    std::string_view meaning; //!< one line for `relmc models`
};
inline constexpr auto rule_inputs = std::to_array<rule_input_info>({
    {rule_input::rho, "rho_m", "m", "track radius of the circle designs"},
});
static_assert(
    [] {
        for (std::size_t k = 0; k < rule_inputs.size(); ++k)
            if (static_cast<std::size_t>(rule_inputs[k].id) != k) return false;
        return true;
    }(),
    "rule_inputs must list every rule_input once, in its order");
[[nodiscard]] constexpr const rule_input_info& input_info(rule_input q) noexcept
{
    return rule_inputs[static_cast<std::size_t>(q)];
}
[[nodiscard]] std::optional<rule_input> rule_input_from_key(std::string_view key) noexcept;

// The per-sample inputs of one sample, by rule_input (0 where the study gives none).
struct rule_params {
    std::array<double, rule_inputs.size()> values{};
    [[nodiscard]] double operator[](rule_input q) const noexcept { return values[static_cast<std::size_t>(q)]; }
    [[nodiscard]] double& operator[](rule_input q) noexcept { return values[static_cast<std::size_t>(q)]; }
};

// Which of [x, y, z, vx, vy, vz] a rule solves for (rule_entry::solves).
inline constexpr std::array<bool, 6> solves_none{false, false, false, false, false, false};
inline constexpr std::array<bool, 6> solves_vy{false, false, false, false, true, false};
inline constexpr std::array<bool, 6> solves_vx_vy{false, false, false, true, true, false};
inline constexpr std::array<bool, 6> solves_v{false, false, false, true, true, true};
inline constexpr std::array<bool, 6> solves_all{true, true, true, true, true, true};

using rule_kernel = state6 (*)(const constants& c, const elements& chief, const state6& rel_H, const rule_params& p);

struct rule_entry {
    std::string_view name;
    std::string_view source;
    std::string_view validity;
    std::array<bool, 6> solves;        //!< which of [x, y, z, vx, vy, vz] the rule sets (the others are inputs)
    std::span<const rule_input> needs; //!< the per-sample inputs the rule reads (rule_params)
    rule_kernel kernel;
};

// A rule of the registry; compares by identity.
using rule_id = const rule_entry*;

[[nodiscard]] std::span<const rule_id> rule_registry() noexcept;
[[nodiscard]] std::optional<rule_id> rule_from_name(std::string_view name) noexcept;
[[nodiscard]] std::string rule_names();
// Whether rule r reads the input q.
[[nodiscard]] bool rule_needs(const rule_entry& r, rule_input q) noexcept;
// The rule that changes nothing: all six components given (registry.cpp).
extern const rule_entry given_init;

// Initialization by a rule; see the header comment.
[[nodiscard]] state6 initialize(const rule_entry& r, const constants& c, const elements& chief, const state6& rel_H,
                                const rule_params& p);

} // namespace relmc
