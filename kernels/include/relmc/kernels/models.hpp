// The catalogue of prediction models and initialization rules, and one dispatch entry point for each kind.
//
// Every model has the uniform signature
//     state6 model(const constants& c, const elements& chief0, const state6& rel0_H, double t)
// : the chief's osculating elements and the deputy's relative state at epoch (LVLH, rotating-frame rate of the
// chief's osculating two-body orbit, lvlh.hpp's `osculating` convention), and the predicted relative state (LVLH of
// the chief at epoch + t, same convention) t seconds later.
// The batch form takes per-lane chiefs and states in structure-of-arrays form (6 x n each) and one time; the
// multi-time batch form a list of times. All three forms give a lane the same bits (kernels evaluate every lane, also
// a scalar call, through one vector code path of prediction_block_lanes lanes: vector_math.hpp).
//
// Every initialization rule has the uniform signature
//     state6 rule(const constants& c, const elements& chief, const state6& rel_H, const rule_params& p)
// : it returns rel_H with the components it solves for overwritten (osculating two-body frame rate, lvlh.hpp, on
// input and output; rules whose equations use the inertial difference convert inside).
#pragma once

#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/elements.hpp"
#include "relmc/kernels/types.hpp"

#include <array>
#include <optional>
#include <span>
#include <string_view>

namespace relmc {

enum class model_id { cw, zhang_exact, zhang_first_order, lawden_periodic, yamanaka_ankersen, koenig_j2, gim_alfriend };

enum class rule_id {
    given,
    cw_no_drift,
    energy_match,
    zhang_circle,
    hill_circle,
    lawden_periodic,
    j2_rule1,
    j2_rule1_nl,
    j2_rule2,
    j2_rule2_nl,
};

struct model_info {
    model_id id;
    std::string_view name;     //!< identifier used in study files and on the command line
    std::string_view source;   //!< paper and equations implemented
    std::string_view validity; //!< where the model holds
};

struct rule_info {
    rule_id id;
    std::string_view name;
    std::string_view source;
    std::string_view validity;
    std::array<bool, 6> solves; //!< which of [x, y, z, vx, vy, vz] the rule sets (the others are inputs)
    bool needs_rho;             //!< takes the track radius rule_params::rho_m
};

// Parameters of the rules that need more than the given state components.
struct rule_params {
    double rho_m = 0.0; //!< [m] track radius of the circle designs (zhang_circle, hill_circle)
};

[[nodiscard]] std::span<const model_info> model_catalogue() noexcept;
[[nodiscard]] std::span<const rule_info> rule_catalogue() noexcept;
[[nodiscard]] std::optional<model_id> model_from_name(std::string_view name) noexcept;
[[nodiscard]] std::optional<rule_id> rule_from_name(std::string_view name) noexcept;
[[nodiscard]] const model_info& info(model_id id) noexcept;
[[nodiscard]] const rule_info& info(rule_id id) noexcept;

// Prediction by model `id`; see the header comment for the meaning of the arguments.
[[nodiscard]] state6 predict(model_id id, const constants& c, const elements& chief0, const state6& rel0_H, double t);
// Batch prediction: chief0 and rel0 are 6 x n structure-of-arrays, out is 6 x n.
void predict_batch(model_id id, const constants& c, soa_cview chief0, soa_cview rel0, double t, soa_view out);
// Multi-time batch prediction: the n lanes at every time t[k]; out holds t.size() consecutive 6 x n blocks (component j
// of lane i at t[k] at out[(6 k + j) n + i]), out.size() >= 6 n t.size(). Every lane has the same bits as from
// predict_batch and predict at the same time.
void predict_batch_times(model_id id, const constants& c, soa_cview chief0, soa_cview rel0, std::span<const double> t,
                         std::span<double> out);

// Lanes per block of the batch kernels (vector_math.hpp): batches are evaluated in blocks of this many lanes.
inline constexpr std::size_t prediction_block_lanes = 16;

// Consumer of predictions that are reduced at once instead of stored (e.g. errors against a truth tile in cache).
// consume(k, i0, m, s) receives the states of batch lanes [i0, i0 + m) (m <= prediction_block_lanes) at time index k:
// component j of lane i0 + l at s[j * prediction_block_lanes + l]; s is valid during the call only.
// consume is called from noexcept kernels: it must not throw (an exception would end the program).
class prediction_sink {
  public:
    virtual void consume(std::size_t k, std::size_t i0, std::size_t m, const double* s) = 0;

  protected:
    ~prediction_sink() = default;
};

// Batch prediction at the times t into a sink: the n lanes in blocks of prediction_block_lanes, each block at every
// time before the next block (per-lane constants formed once per block), time indices k0 + [0, t.size()). Same bits as
// predict_batch.
void predict_batch_reduce(model_id id, const constants& c, soa_cview chief0, soa_cview rel0, std::span<const double> t,
                          prediction_sink& sink, std::size_t k0 = 0);

// Initialization by rule `id`; see the header comment.
[[nodiscard]] state6 initialize(rule_id id, const constants& c, const elements& chief, const state6& rel_H,
                                const rule_params& p);
// Batch initialization: chief is 6 x n elements, rel (6 x n) is read and overwritten, rho_m has n values
// (or is empty for rules that take no track radius).
void initialize_batch(rule_id id, const constants& c, soa_cview chief, soa_view rel, std::span<const double> rho_m);

} // namespace relmc
