// Hou, Zhao & Liu (2012) section 4, the loose control strategy, run inside the numerical truth: every K chief
// revolutions the long-term drift rates of Delta Omega, Delta (M + omega) and Delta M are estimated from the
// element histories since the last maneuver (eqs (34)-(35)), the impulse of eq. (33) is solved at the control
// point and added to the deputy's velocity, and the truth integration continues from there.
//
// Time axis. The sample's study grid is t_k = k T / P_s, k = 0 .. R P_s (T the chief's two-body period at epoch,
// R revolutions; sampling.hpp output_times). The control loop works on its own finer grid of P points per
// revolution (settings.points_per_rev, a multiple of P_s; the element differences are needed densely, the study's
// per-time-step statistics cost memory per grid point), of which the study grid is a subset. Below, "grid" is the
// control grid. Revolution window w holds the grid points k with floor(k / P) = w, i.e. [w T, (w + 1) T): exactly P
// points each, the same windows as compute_drift_metrics.
//
// Segments. Segment j (j = 1, 2, ...) starts at t_{j-1} (t_0 = 0, otherwise the previous maneuver) from the state
// after that maneuver and is integrated, with a fresh truth_propagator call, through the grid points up to the
// control point t_j: the first passage of the chief's osculating true anomaly through f_c at or after j K T (f_c =
// the chief's true anomaly at epoch unless the study sets control_f_deg). The passage is bracketed on the grid and
// refined by Newton iterations on f(t) (f_dot = |h| / r^2), each a short truth integration from the bracket's left
// grid point, to |f - f_c| < 1e-11 rad. The drift estimate of segment j uses the complete windows inside
// [t_{j-1}, t_j]: from the first window starting at or after t_{j-1} to the last one ending at or before t_j (with
// K = 1000: windows 0..999 for the first segment, 1001..1999 for the second, ...; eq. (35) N = last - first), through
// hou_drift_estimate (kernels/include/relmc/kernels/rules/hou_loose_control.hpp). Eq. (33) is solved with the chief's
// osculating elements at t_j; the impulse dv_H (LVLH axes) is added to the deputy's inertial velocity as dcm_HN^T dv_H.
// There is a maneuver for every j with j K <= R: with R a multiple of K (Hou: 5000 revolutions, one maneuver every
// 1000, five maneuvers, whose sum reproduces the paper's 0.0944 m/s) the last control point lies just after the end of
// the grid; the truth is integrated on to reach it, the maneuver is computed and counted, and nothing is integrated
// after it. The final drift estimate is that of the last segment (the drift the formation had after the previous
// maneuver; from the last maneuver to the end of the grid when R is not a multiple of K).
//
// Outputs on the grid are those of the segment that covers each grid point (points after a control point come from
// the integration after the maneuver), so the usual per-sample metrics of evaluate.hpp apply to the controlled
// trajectory unchanged.
//
// Moon. The Moon's position depends on the absolute time; a segment starting at t_s is integrated by a propagator
// whose Moon phase is advanced by moon_rate * t_s, so that the force model is the one of an uninterrupted run.
//
// Settings `apply = false` runs the same loop but applies no impulse: the uncontrolled reference, with the maneuvers
// that would have been computed recorded (status recorded_only).
//
// Units SI: s, m, m/s, rad, rad/s.
#pragma once

#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/types.hpp"
#include "relmc/kernels/metrics/drift_metrics.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace relmc {

struct study;

struct hou_control_settings {
    std::uint64_t every_revs = 1000;   //!< [-] K: revolutions between maneuvers (>= 3)
    bool apply = true;                 //!< [-] false: estimate and record the maneuvers, do not apply them
    double f_control = 0;              //!< [rad] chief true anomaly of the control point
    std::uint64_t points_per_rev = 32; //!< [-] P of the control grid (>= 8, a multiple of the study grid's)
};

enum class maneuver_status : std::int32_t {
    applied = 0,       //!< impulse added to the deputy's velocity
    singular = 1,      //!< eq. (33) not solvable at the control point (e sin f ~ 0): nothing applied, dv NaN
    recorded_only = 2, //!< computed but not applied (settings.apply = false)
};

struct control_maneuver {
    int index = 0; //!< [-] 0-based maneuver number
    maneuver_status status = maneuver_status::applied;
    double t = 0;                    //!< [s] time of the impulse (control point)
    double revolution = 0;           //!< [orbit] t / T
    double chief_f = 0;              //!< [rad] chief osculating true anomaly at t
    vec3 dv_H = vec3::Zero();        //!< [m/s] impulse on LVLH axes (x radial, y along-track, z normal)
    double dv = 0;                   //!< [m/s] |dv_H|
    double condition = 0;            //!< [-] condition number of the 3x3 of eq. (33)
    vec3 drift_rates = vec3::Zero(); //!< [rad/s] Delta_1..3 (Omega, M + omega, M) estimated before the maneuver
    int revolutions = 0;             //!< [-] N of eq. (35) for that estimate
    int first_window = 0;            //!< [-] index of the first revolution window of the estimate
};

struct control_record {
    truth_status status = truth_status::ok;
    std::vector<control_maneuver> maneuvers;
    double dv_total = 0;                   //!< [m/s] sum of |dv| over the applied maneuvers
    vec3 final_drift_rates = vec3::Zero(); //!< [rad/s] estimate over the last segment (see the header comment)
    int final_revolutions = 0;             //!< [-] N of eq. (35) for that estimate
    std::vector<vec3> revolution_averages; //!< [rad] per window w = 0 .. R-1: eq. (34) averages of Delta Omega,
                                           //!< Delta (M + omega), Delta M (NaN where truth failed)
};

// Maneuver slots of a run of R revolutions with one maneuver every K: j = 1 .. R / K (integer division).
[[nodiscard]] constexpr std::uint64_t control_maneuver_slots(std::uint64_t revolutions, std::uint64_t every) noexcept
{
    return every == 0 ? 0 : revolutions / every;
}

// One sample: chief elements at epoch, deputy LVLH state (rotating-frame rate) at epoch, study grid t (R P_s + 1
// points, t_k = k T / P_s with T = period_s, P_s = points_per_rev). `out` must be resized for at least lane + 1 lanes
// and t.size() times (its t is set); lane `lane` of its trajectory arrays, status and t_stop are filled and out.stats
// is incremented. `prop` provides constants, forces and options (and integrates the segments when there is no Moon).
void propagate_with_control(truth_propagator& prop, const hou_control_settings& settings, const elements& chief0,
                            const state6& rel0_H, std::span<const double> t, double period_s,
                            std::uint64_t points_per_rev, truth_batch_result& out, std::size_t lane,
                            control_record& record);

// The settings a study's [control] table asks for, for a sample whose chief starts at true anomaly f0 [rad].
[[nodiscard]] hou_control_settings study_control_settings(const study& st, double chief_f0) noexcept;

// What evaluate_chunk calls for a study with [control]: every lane i of a batch (chief elements and initialized
// deputy states rel0_H, 6 x B SoA, rotating-frame rate) through its own control loop; t is the study grid of
// orbits x points_per_orbit of the lanes (all lanes must share it, i.e. the same chief period). out is resized to
// B x t.size(); records gets one entry per lane. Revolution averages are kept only for lanes with keep[i].
void propagate_with_control_batch(const study& st, truth_propagator& prop, soa_cview chief0_el, soa_cview rel0_H,
                                  std::span<const double> t, std::span<const bool> keep, truth_batch_result& out,
                                  std::span<control_record> records);

} // namespace relmc
