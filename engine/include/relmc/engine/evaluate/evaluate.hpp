// Evaluation of one chunk of study samples: initialization by every rule, truth propagation in batches, every
// model's prediction from the same initialized state, per-sample error and drift metrics, and mergeable
// cross-sample statistics.
//
// Reproducibility. The default truth (RKN 8(6); DOP853 alike) gives every sample its own steps on its own output grid
// (output_grid, truth.hpp): a sample's truth has the bits it has alone. CVODE (`integrator = "cvode"`) shares one step
// sequence over a batch, on the union of the batch's grids: its samples' truth depends (within tolerance) on the
// samples they are batched with. Batches are therefore fixed by the sample index alone: samples [b L, (b + 1) L) of one
// rule form batch b, with L = truth_batch_lanes, and chunks are whole numbers of batches. Thread count, chunk size and
// how a run is split or resumed then never change a result bit. Statistics are exact-sum / fixed-bucket accumulators
// (statistics.hpp): merging chunks in any order gives the same bits.
//
// Time axis. A study's grid is either explicit times [s] (the same for every sample), or `orbits` x
// `points_per_orbit` steps of the sample's own chief period: then every sample has the same number of grid
// points, and point k is the same phase k / points_per_orbit [orbits] for all samples, whatever their period.
// Error-vs-time statistics are indexed by grid point k.
//
// Control. A study with [control] runs each sample's truth through its own control loop (hou_control.hpp) instead
// of the batched truth: batches of one lane, so that a chunk's samples are independent and only the chunks run in
// parallel. Every per-sample metric below is then of the controlled trajectory.
#pragma once

#include "relmc/engine/evaluate/sample_status.hpp"
#include "relmc/engine/sampling/sampling.hpp"
#include "relmc/engine/statistics/statistics.hpp"
#include "relmc/engine/study/study.hpp"
#include "relmc/engine/truth/hou_control.hpp"
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/metrics/drift_metrics.hpp"
#include "relmc/kernels/metrics/error_metrics.hpp"

#include <cstdint>
#include <vector>

namespace relmc {

inline constexpr std::size_t truth_batch_lanes = 16; //!< [-] samples per truth system (see header comment)
// Quantile scheme of every statistic of a run (and of its result file): the logarithmic buckets, 36 per binade,
// relative accuracy 0.991 % (<= 1 % as docs/hdf5-schema.md promises) for every quantile of every summary and time
// point, over the whole normal double range (statistics.hpp). The error-vs-time statistics hold one accumulator
// per (rule, model, grid point, sweep point) (32 100 in the default study): their buckets are most of a run's
// memory, and the linear p = 6 (0.78 %) took 1.8x as many.
inline constexpr int statistics_precision_bits = quantile_sketch::percent_buckets;

// Per-sample error of one model against truth. Velocities are compared in the model's declared convention
// (models.hpp model_velocity): the truth's rotating-frame rate read in a frame with the roll that convention gives
// the truth's chief (none for osculating, the J2 roll for j2_rolling), so that the roll the model's convention does
// not carry is not counted as its error (a model exact at t = 0 has zero velocity error there; tests/
// test_evaluate.cpp).
struct model_error_row {
    //! the rule's status, or outside_domain / not_finite for this model (sample_status.hpp)
    sample_status status = sample_status::ok;
    error_summary position;            //!< [m] |r_model - r_truth| over the grid
    error_summary position_normalized; //!< [-] the same divided by the initial separation |rho_0|
    error_summary velocity;            //!< [m/s] |v_model - v_truth|, rotating-frame rates in the model's convention
    error_summary velocity_normalized; //!< [1/s] the same divided by |rho_0|
};

// The sample status (sample_status.hpp) of a truth outcome: the same code.
[[nodiscard]] constexpr sample_status to_sample_status(truth_status s) noexcept
{
    return static_cast<sample_status>(static_cast<std::int32_t>(s));
}
static_assert(to_sample_status(truth_status::impact) == sample_status::impact &&
              to_sample_status(truth_status::solver_failure) == sample_status::solver_failure &&
              to_sample_status(truth_status::invalid_input) == sample_status::invalid_input);

// True when the inertial state rv_N [m, m/s] is on a bound two-body orbit: finite, specific energy
// |v|^2 / 2 - mu / |r| < 0.
[[nodiscard]] inline bool bound_orbit(const state6& rv_N, double mu) noexcept
{
    const double energy = 0.5 * rv_N.tail<3>().squaredNorm() - mu / rv_N.head<3>().norm();
    return std::isfinite(energy) && energy < 0.0;
}

// Per-sample truth outcome for one rule.
struct rule_sample_row {
    std::uint64_t sample = 0; //!< [-] global sample index
    sample_status status = sample_status::ok;
    double t_stop = 0;                //!< [s] see truth_batch_result::t_stop
    state6 rel0_H = state6::Zero();   //!< [m, m/s] initialized deputy state, rotating-frame rate
    state6 rel0_w_H = state6::Zero(); //!< [m, m/s] the same with the inertial-difference velocity
    double separation0 = 0;           //!< [m] |rho_0|
    drift_metrics drift;              //!< formation drift under truth
};

// Trajectory of one sample for one rule: truth and every model, relative state (rotating rate) per grid point.
struct sample_trajectory {
    std::uint64_t sample = 0;
    std::vector<double> t;                  //!< [s]
    std::vector<state6> truth;              //!< [m, m/s]
    std::vector<std::vector<state6>> model; //!< [model][k], [m, m/s]
};

// Everything a chunk produces. Index order: rules r (study.rules order), models m (study.models order).
struct chunk_result {
    std::uint64_t first = 0;                                           //!< [-] first sample index
    std::uint64_t count = 0;                                           //!< [-] samples in the chunk
    std::vector<std::vector<rule_sample_row>> rule_rows;               //!< [r][sample in chunk]
    std::vector<std::vector<std::vector<model_error_row>>> model_rows; //!< [r][m][sample in chunk]
    //! [r][m] [m] per grid point, the position error over the valid samples (status 0); the per-sample columns'
    //! statistics are made from the rows (to_chunk_data, result_statistics.hpp)
    std::vector<std::vector<time_series_accumulator>> position_vs_time;
    std::vector<std::vector<sample_trajectory>> trajectories; //!< [r][kept sample]
    std::vector<std::vector<control_record>> control;         //!< [r][sample in chunk]; empty without [control]
    std::vector<sample_values> samples;                       //!< [sample in chunk] the drawn inputs
    truth_stats work;                                         //!< integrator work of the chunk
};

// Number of grid points every sample has (see header comment).
[[nodiscard]] std::size_t grid_points(const study& st) noexcept;
// Grid axis for output: explicit times [s], or the phase k / points_per_orbit [orbits].
[[nodiscard]] std::vector<double> grid_axis(const study& st);
[[nodiscard]] bool grid_in_orbits(const study& st) noexcept;

// The force model the study's [truth] section asks for.
[[nodiscard]] force_model study_forces(const study& st);
[[nodiscard]] truth_options study_truth_options(const study& st);

// Evaluate samples [first, first + count). first and count must be multiples of truth_batch_lanes, except that
// the chunk may end at the study's last sample. `prop` must have been made with study_forces / study_truth_options.
[[nodiscard]] chunk_result evaluate_chunk(const study& st, std::uint64_t first, std::uint64_t count,
                                          truth_propagator& prop);

} // namespace relmc
