// The truth's batch integrators: explicit embedded Runge-Kutta-Nystrom methods (nystrom_method.hpp) on
// structure-of-arrays chunks of lanes, each lane with its own step size, error control, dense output and impact
// search. Two methods: the RKN 8(6) of Dormand, El-Mikkawy & Prince (nystrom_rkn86.hpp, 8 force evaluations a step,
// the default) and DOP853 in Nystrom form (nystrom_dop853.hpp, 12).
//
// State per lane: the 12 variables of truth.hpp (chief r_C, v_C; relative rho, rho_dot, N axes, SI units).
//
// Layout and fusion. Lanes are integrated in chunks of nystrom_chunk_lanes slots (16: two AVX-512 vectors, four AVX2
// vectors per component). The forces depend on positions only, so a stage needs sums over the 6 accelerations of the
// earlier stages, not over 12 derivatives. A chunk's state, its stage accelerations, the previous point and the stage
// positions (~25 KB for DOP853) stay in the L1 cache; each stage's sum is one straight-line pass over the chunk (the
// tableau's zeros skipped at compile time) followed by the force kernel's 16-lane block (accelerations_block, each
// slot at its own time). A slot whose lane finishes takes the next lane of the call, so the vectors stay full until
// the call's last lanes.
//
// Per-lane control. Every slot has its own t, h and error norm: its step is accepted, rejected or clipped on its own
// data only, and every slot goes through the same vector instructions, so a lane's result is bit-identical whatever
// its slot, its chunk-mates, the batch it came in, or the thread count.
//  - error norm: the method's embedded estimate (DOP853: Hairer's combined 5th/3rd-order one), RMS over the 12
//    components, each scaled like CVODE's weights in truth.hpp: chief position / velocity by rtol_chief |r_C| / |v_C|,
//    relative position by rtol |rho|, relative velocity by rtol (|rho_dot| + n_C |rho|), n_C = |v_C| / |r_C| (plus
//    the atol floors), at the step start;
//  - step factor 0.9 err^(-1/8) within [1/3, 6] (no increase right after a rejection);
//  - dense output: outputs inside a step come from the degree-8 Hermite interpolant through the previous step's
//    start, this step's start and its end (positions, velocities and accelerations at each: O(h^9), no extra force
//    evaluations); an output at a step's end is the state itself. Steps are clipped only at the last output time and,
//    for a lane's first step (no previous point yet), at its first output.
// Shadow contacts (srp with a conical or cylindrical shadow; shadow_events.hpp): after each attempt that passes the
// error test, the shadow event functions of the chief and the deputy are evaluated at its end; a function whose sign
// changed has a contact inside the step, located (Illinois) on the quintic Hermite interpolant of the step's ends
// (no force evaluations), and the attempt is retried to end contact_margin / 2 before the earliest contact, followed
// by a step across it (Hairer, Norsett & Wanner I, sec. II.6; shadow_events.hpp), so that no step's forces are
// non-smooth inside it; the step after it resumes the step the controller wanted. Near a conical shadow's contacts,
// and for the RKN 8(6) under drag or the gravity field, the error norm is scaled up (the tolerances divided:
// contact_tolerance_factor, floored_tolerance_factor; truth_nystrom.cpp). Without srp (or with shadow = none) none
// of the event code runs.
// Impacts: after each accepted step min(|r_C|^2, |r_C + rho|^2) / R_E^2 - 1 is checked; a sign change starts an
// Illinois root search on the step length from the step's start (each trial one step of the method), the lane stops at
// the root with status impact. Failures (non-finite state or error, step below rounding of t, more than max_steps
// steps between two outputs) are returned to the caller, which re-runs those lanes with CVODE.
#pragma once

#include "relmc/engine/truth/truth.hpp"

#include <span>
#include <vector>

namespace relmc {

inline constexpr std::size_t nystrom_chunk_lanes = 16; //!< [-] slots of a chunk

// Integrate the lanes `lanes` of y0 (12 x N structure-of-arrays over the N lanes of out, N = out.n) with `method`
// (rkn86 or dop853) to their output times (grid.of(lane): each lane to its own last time), with the lanes' spacecraft
// coefficients `spacecraft` (spacecraft_rows x N, forces.hpp; empty if fm needs none), writing out's outputs,
// status and t_stop for them; lanes the method could not finish are appended to `failed` (their outputs are then
// incomplete). Work is added to out.stats.
void nystrom_integrate(truth_integrator method, const constants& c, const force_model& fm, const truth_options& opt,
                       std::span<const std::size_t> lanes, const std::vector<double>& y0,
                       std::span<const double> spacecraft, output_grid grid, truth_batch_result& out,
                       std::vector<std::size_t>& failed);

} // namespace relmc
