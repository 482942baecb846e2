// Numerical truth: nonlinear relative motion, integrated by a structure-of-arrays Runge-Kutta-Nystrom method of
// truth_nystrom.hpp (the RKN 8(6), the default, or DOP853) or by SUNDIALS CVODE (Adams, fixed-point iteration; the
// reference, and the fallback for a lane the Runge-Kutta-Nystrom method cannot finish).
//
// Formulation (Encke-like). Each sample is a (chief, deputy) pair; its 12 state variables are the chief's
// inertial state [r_C, v_C] and the deputy's inertial state relative to the chief [rho, rho_dot] = [r_D - r_C,
// v_D - v_C], all on N axes (Earth-centred inertial, equator = XY plane), SI units (m, m/s, s since epoch).
// The deputy's acceleration enters only as the differential a(r_C + rho) - a(r_C) of relmc/kernels/forces/forces.hpp,
// formed without cancellation, so that a 1 m separation keeps its digits next to a 7000 km radius.
//
// Accuracy. truth_options_for(accuracy) derives the tolerances from the accuracy the user asks for (the relative
// position error over the run relative to the separation, docs/targets.md section 2), per integrator, and each lane
// scales them to its own run (lane_tolerances_for: run length in chief periods, chief eccentricity). The chief gets the
// tighter tolerance: its phase error rotates the relative motion and drives the separation's error.
//
// RKN 8(6) (default) and DOP853. Every lane has its own steps and error control and goes through the same vector
// code, so a lane's result is bit-identical whatever its batch, position or thread (truth_nystrom.hpp).
//
// CVODE batching. B samples are integrated as one ODE system of 12 B variables stored structure-of-arrays
// (component j of lane i at j * B + i; components r_C x,y,z, v_C x,y,z, rho x,y,z, rho_dot x,y,z), with the
// vectorized right-hand side accelerations_batch. All lanes share one step-size sequence and one method order:
// the step is what the most demanding lane needs, and easier lanes take more steps than they would alone, so a
// lane's result depends on its batch-mates within the tolerance.
//
// CVODE error control. The tolerances are per lane and scaled to each lane's own magnitudes (CVodeWFtolerances):
// chief position and velocity components are weighted by 1 / (rtol_chief |r_C| + atol_pos) and
// 1 / (rtol_chief |v_C| + atol_vel); relative components by 1 / (rtol |rho| + atol_pos) and 1 / (rtol (|rho_dot| + n_C
// |rho|) + atol_vel) with n_C = |v_C| / |r_C|, so the relative state is controlled relative to the separation, not to
// the orbit radius (the Runge-Kutta-Nystrom methods weight their error norms the same way). The N_Vector's WRMS norm is
// replaced by the maximum over lanes of each lane's own WRMS norm (over its 12 components), so CVODE's error test, step
// and order selection and nonlinear convergence test require every lane to meet the test it would meet alone.
//
// Output. At each requested time (non-decreasing, >= 0, first time may be 0 = epoch): the Runge-Kutta-Nystrom
// methods interpolate within or end a step on it,
// CVODE interpolates (CV_NORMAL, with the stop time at the last output). Both convert to the chief's LVLH frame in
// one writer (engine/src/truth/truth_output.hpp, blocks of 16 outputs) with the frame's true rate, the roll from the
// chief's perturbing acceleration included (lvlh.hpp): rel_H's velocity is d/dt of the LVLH coordinates.
//
// Shadow contacts. Under srp with an Earth shadow the forces are not smooth where the chief or the deputy enters or
// leaves the penumbra or the umbra: every integrator ends a step on each such contact, per lane (event location,
// engine/src/truth/shadow_events.hpp; the Runge-Kutta-Nystrom methods retry the attempt that crossed it, CVODE finds it
// as a root and restarts there, all lanes of its system with it).
//
// Faults. A sample is flagged with a truth_status, never thrown:
//  - impact: the chief or the deputy reaches |r| = R_E, or under drag R_E + the drag force's re-entry altitude
//    (stop_radius, forces.hpp; root finding on min(|r_C|^2, |r_D|^2) / r_stop^2 - 1, decreasing crossings, per
//    lane); t_stop records the impact time; outputs after it are NaN. A lane that starts below r_stop is flagged at
//    t = 0. CVODE freezes the lane and restarts (CVodeReInit) so the other lanes continue smoothly.
//  - solver_failure: the lane could not be integrated (the Runge-Kutta-Nystrom method hands it to CVODE alone; CVODE
//  failed too; in a
//    CVODE batch every lane is re-run alone first). Outputs NaN from the failing interval on.
//  - invalid_input: non-finite initial values or chief elements outside 0 <= e < 1, a > 0; never integrated,
//    outputs NaN.
//
// Threads. A truth_propagator owns one SUNContext and its CVODE instances: use one per thread (the runner does,
// engine/src/run/runner.cpp).
#pragma once

#include "relmc/engine/study/truth_integrator.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/types.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace relmc {

enum class truth_status : std::uint8_t {
    ok = 0,             //!< integrated to the last output time
    impact = 1,         //!< chief or deputy reached |r| = R_E at t_stop, or re-entered under drag (stop_radius)
    solver_failure = 2, //!< the integrators failed at t_stop
    invalid_input = 3,  //!< initial conditions not finite or not an elliptic chief orbit
};
[[nodiscard]] std::string_view to_string(truth_status s) noexcept;

// Integrator tolerances (the weights of the error norm; see the header comment and truth_nystrom.hpp).
// The relative state's error is driven by the chief's: a chief phase error d_theta rotates the relative motion by
// d_theta (|rho| d_theta of error), and in eccentric orbits a timing error near perigee moves it along its fast
// perigee arc. So the chief is integrated to a tighter relative tolerance than the separation.
struct truth_tolerances {
    double rtol = 1e-13;             //!< [-] relative tolerance on each lane's |rho| and |rho_dot| + n_C |rho|
    double rtol_chief = 1e-15;       //!< [-] relative tolerance on each lane's |r_C| and |v_C|
    double atol_pos = 1e-30;         //!< [m] floor of the position scales (only keeps the weights finite for rho = 0)
    double atol_vel = 1e-33;         //!< [m/s] floor of the velocity scales
    double rtol_floor = 1e-15;       //!< [-] a lane's rtol is never below this (lane_tolerances_for)
    double rtol_chief_floor = 1e-16; //!< [-] a lane's rtol_chief is never below this
    //! the integrator truth_tolerances_for calibrated these for; nothing for tolerances set by hand. The propagator
    //! refuses tolerances calibrated for another integrator than the one it runs (an options struct whose
    //! integrator was changed without truth_options_for).
    std::optional<truth_integrator> calibrated_for;
};

// A lane's own tolerances, derived from the options' tolerances (which are those of a one-orbit circular run) and the
// lane's chief and run length: the chief's phase error, which drives the separation's, grows faster than linearly
// with the number of orbits (an energy error turns into a phase drift) and with the eccentricity (perigee passages),
// so both tolerances are divided by
//   s = N^2 ((1 + e) / (1 - e))^3,   N = max(1, t_end / T) chief periods of the run, e the chief's
// osculating eccentricity at t = 0 (clamped to 0.9), an envelope fitted to the measured error growth of both
// integrators (tests/engine/truth/test_truth_accuracy.cpp). The tolerances are floored at the integrator's floors
// (truth_tolerances: DOP853 and CVODE 1e-16 chief and 1e-15 relative state, where double rounding is the limit; the RKN
// 8(6) 300 times that, where it reaches the same accuracy, truth_calibration.cpp).
struct lane_tolerances {
    double rtol = 0.0;       //!< [-] relative state
    double rtol_chief = 0.0; //!< [-] chief
};
[[nodiscard]] lane_tolerances lane_tolerances_for(const truth_tolerances& tol, const state6& chief0_N, double t_end,
                                                  double mu) noexcept;

// The tolerances that give `accuracy` [-] (the relative position error over the run, relative to the separation,
// docs/targets.md section 2) with integrator i. Calibrated against quad-precision Kepler references and long-double
// reference integrations (tests/engine/truth/test_truth_accuracy.cpp, which gives the numbers behind each factor);
// accuracy is clamped to [1e-12, 1e-3] (below 1e-12 the chief's tolerance would reach double rounding).
[[nodiscard]] truth_tolerances truth_tolerances_for(truth_integrator i, double accuracy) noexcept;

inline constexpr double default_truth_accuracy = 1e-9; //!< [-] docs/targets.md section 2

struct truth_options {
    truth_integrator integrator = truth_integrator::rkn86;
    //! [-] tolerances of `integrator` (default: those of default_truth_accuracy)
    truth_tolerances tol = truth_tolerances_for(truth_integrator::rkn86, default_truth_accuracy);
    //! [-] CVODE's tolerances when it re-runs a lane the Runge-Kutta-Nystrom method could not finish
    truth_tolerances cvode_tol = truth_tolerances_for(truth_integrator::cvode, default_truth_accuracy);
    bool detect_impact = true;   //!< [-] root finding on |r| = R_E for chief and deputy
    int max_order = 12;          //!< [-] maximum Adams order (1..12), CVODE only
    long max_steps = 10'000'000; //!< [-] maximum steps between two output times before the lane fails
};
// Options of integrator i with the tolerances of `accuracy` (and CVODE's as fallback).
[[nodiscard]] truth_options truth_options_for(double accuracy, truth_integrator i = truth_integrator::rkn86) noexcept;
// Expert overrides ([truth] rtol / atol_m, relmc propagate --rtol), each ignored when <= 0: rtol replaces the
// relative state's tolerance and scales the chief's with it (keeping the derived ratio; the floors become the rounding
// limits, 1e-15 and 1e-16, for every integrator); atol_m [m] replaces the
// relative position floor, and the velocity floor becomes atol_m times 1e-3 rad/s (a LEO mean motion).
void apply_tolerance_overrides(truth_options& o, double rtol, double atol_m) noexcept;

// How a propagator call integrates its lanes.
enum class truth_mode {
    batch,      //!< all lanes as one system (the fast path)
    per_sample, //!< each lane alone, B = 1 (the reference path and benchmark baseline)
};

// Integrator work of one call, summed over the systems it integrated.
struct truth_stats {
    long steps = 0;      //!< [-] steps: CVODE's of each system; the DOP853's of each lane (systems = lanes)
    long rhs_evals = 0;  //!< [-] right-hand-side calls (CVODE: each over all lanes of its system; DOP853: per lane)
    long err_fails = 0;  //!< [-] local error test failures
    long restarts = 0;   //!< [-] restarts at events: CVodeReInit after impacts and shadow contacts; attempts of the
                         //!< Runge-Kutta-Nystrom methods retried to end on a shadow contact (shadow_events.hpp)
    long systems = 0;    //!< [-] systems integrated (CVODE: 1 per batch, n per per-sample call, + re-runs; DOP853:
                         //!< 1 per lane)
    long lane_steps = 0; //!< [-] sum over systems of steps x lanes

    truth_stats& operator+=(const truth_stats& o) noexcept
    {
        steps += o.steps;
        rhs_evals += o.rhs_evals;
        err_fails += o.err_fails;
        restarts += o.restarts;
        systems += o.systems;
        lane_steps += o.lane_steps;
        return *this;
    }
};

// Output times of a batch: one grid all lanes share (times.size() == m), or a grid of m times for each lane (lane
// i's at times[i m, (i + 1) m)), each non-decreasing from t >= 0. Lanes whose chiefs have different periods have
// different orbit grids; with a grid each they are integrated to their own last time and output only at their own
// times, rather than at the union of the batch's grids (which cost every lane the outputs of all of them).
struct output_grid {
    std::span<const double> times;
    std::size_t m = 0; //!< [-] outputs per lane
    [[nodiscard]] static output_grid shared(std::span<const double> t) noexcept { return {t, t.size()}; }
    [[nodiscard]] bool per_lane() const noexcept { return times.size() != m; }
    [[nodiscard]] std::span<const double> of(std::size_t lane) const noexcept
    {
        return per_lane() ? times.subspan(lane * m, m) : times;
    }
};

// Results of n samples on a grid of m output times (shared, or one a lane: see output_grid). Each trajectory array
// holds m blocks of 6 x n structure-of-arrays: component j of lane i at output k sits at 6 n k + j n + i (see block()).
struct truth_batch_result {
    std::size_t n = 0;                //!< [-] samples (lanes)
    std::size_t m = 0;                //!< [-] output times
    std::vector<double> t;            //!< [s] output times: m values (shared grid), or n x m (a grid a lane)
    std::vector<double> rel_H;        //!< [m, m/s] r_DC_H and its rotating-frame rate, LVLH of the chief at t
    std::vector<double> rel_w_H;      //!< [m, m/s] r_DC_H and the inertial difference v_D - v_C on H axes
    std::vector<double> chief_N;      //!< [m, m/s] chief inertial state
    std::vector<double> rel_N;        //!< [m, m/s] deputy minus chief inertial state on N axes (deputy = chief + rel)
    std::vector<truth_status> status; //!< [-] per lane
    std::vector<double> t_stop;       //!< [s] per lane: last output time if ok, impact or failure time otherwise
    //! [rad/s] roll omega_x of the chief's LVLH frame under the truth's forces (lvlh.hpp; 0 under two-body), the rate
    //! rel_H's velocity holds: output k of lane i at k n + i
    std::vector<double> roll;
    truth_stats stats{};

    // Resize for n lanes and m times (values unspecified until a propagator call fills them).
    void resize(std::size_t n_lanes, std::size_t n_times);
    // Lane i's output times (m values).
    [[nodiscard]] std::span<const double> times_of(std::size_t i) const noexcept { return output_grid{t, m}.of(i); }
    // Lane `lane` at outputs k >= k0 set to NaN in every trajectory array and roll (an impacted, failed or invalid
    // lane).
    void set_nan_from(std::size_t lane, std::size_t k0) noexcept;
    // The 6 x n block of output k of one of the trajectory arrays.
    [[nodiscard]] soa_cview block(const std::vector<double>& arr, std::size_t k) const noexcept
    {
        return {std::span<const double>(arr).subspan(6 * n * k, 6 * n), n};
    }
    // One lane's state6 at output k of one of the trajectory arrays.
    [[nodiscard]] state6 lane(const std::vector<double>& arr, std::size_t k, std::size_t i) const noexcept
    {
        return lane6(block(arr, k), i);
    }
};

// Inertial initial conditions of a batch from chief elements (6 x n SoA: a, e, i, raan, argp, f) and LVLH
// relative states (6 x n SoA, rotating-frame rate): chief0_N and rel0_N are resized to 6 x n. The LVLH frame at
// epoch has its true rate under the forces fm (lvlh.hpp), the convention of the output rel_H.
// spacecraft: the lanes' coefficients (spacecraft_rows x n, forces.hpp; the chief's enter the frame's roll), or empty.
void truth_initial_states(const constants& c, const force_model& fm, soa_cview chief0_el, soa_cview rel0_H,
                          std::vector<double>& chief0_N, std::vector<double>& rel0_N, soa_cview spacecraft = {});
// Lane i of a spacecraft_rows x n coefficient view (all zero for an empty view).
[[nodiscard]] spacecraft_pair spacecraft_of(soa_cview spacecraft, std::size_t i) noexcept;

// Per-thread propagator: one SUNContext and a small cache of CVODE instances (one per system size; a size
// change re-creates, same size re-initializes with CVodeReInit). Not thread-safe: one object per thread.
class truth_propagator {
  public:
    truth_propagator(const constants& c, const force_model& fm, const truth_options& opt = {});
    ~truth_propagator();
    truth_propagator(truth_propagator&&) noexcept;
    truth_propagator& operator=(truth_propagator&&) noexcept;
    truth_propagator(const truth_propagator&) = delete;
    truth_propagator& operator=(const truth_propagator&) = delete;

    // Propagate n samples from inertial initial conditions (chief0_N, rel0_N: 6 x n SoA, N axes) to the times t
    // (non-decreasing, t[0] >= 0; throws std::invalid_argument otherwise). out is resized to n x t.size().
    // spacecraft: each lane's coefficients (spacecraft_rows x n, rows of spacecraft_pair: forces.hpp), required when
    // the forces read them (drag, srp; std::invalid_argument otherwise), ignored when they do not.
    void propagate_inertial(soa_cview chief0_N, soa_cview rel0_N, std::span<const double> t, truth_batch_result& out,
                            truth_mode mode = truth_mode::batch, soa_cview spacecraft = {});
    // Same with a grid of output times for each lane (output_grid; each lane's checked as t above). DOP853 gives a
    // lane the same bits as alone on its own grid; CVODE's batch integrates on the union of the grids.
    void propagate_inertial(soa_cview chief0_N, soa_cview rel0_N, output_grid grid, truth_batch_result& out,
                            truth_mode mode = truth_mode::batch, soa_cview spacecraft = {});
    // Same from chief elements and LVLH relative states (rotating-frame rate), see truth_initial_states.
    void propagate(soa_cview chief0_el, soa_cview rel0_H, std::span<const double> t, truth_batch_result& out,
                   truth_mode mode = truth_mode::batch, soa_cview spacecraft = {});
    void propagate(soa_cview chief0_el, soa_cview rel0_H, output_grid grid, truth_batch_result& out,
                   truth_mode mode = truth_mode::batch, soa_cview spacecraft = {});

    [[nodiscard]] const constants& constants_used() const noexcept;
    [[nodiscard]] const force_model& forces() const noexcept;
    [[nodiscard]] const truth_options& options() const noexcept;

  private:
    struct impl;
    std::unique_ptr<impl> impl_;
    void run_cvode_on_union(std::span<const std::size_t> lanes, const std::vector<double>& y0, output_grid grid,
                            truth_batch_result& out);
};

// One case, as the CLI needs it (relmc propagate --model truth).
struct truth_trajectory {
    truth_status status = truth_status::ok;
    double t_stop = 0.0;          //!< [s] see truth_batch_result::t_stop
    std::vector<double> t;        //!< [s] output times
    std::vector<state6> rel_H;    //!< [m, m/s] LVLH of the chief at t, rotating-frame rate
    std::vector<state6> rel_w_H;  //!< [m, m/s] LVLH positions, inertial-difference velocity
    std::vector<state6> chief_N;  //!< [m, m/s] chief inertial state
    std::vector<state6> deputy_N; //!< [m, m/s] deputy inertial state (chief_N + rel_N)
    std::vector<state6> rel_N;    //!< [m, m/s] deputy minus chief, N axes
    truth_stats stats{};
};
[[nodiscard]] truth_trajectory truth_propagate(const constants& c, const force_model& fm, const elements& chief0,
                                               const state6& rel0_H, std::span<const double> t,
                                               const truth_options& opt = {}, const spacecraft_pair& sc = {});

} // namespace relmc
