// Which samples of a study keep their full trajectories ([output] trajectories, trajectories_of; docs/studies.md
// [output]). Decided from the study alone, before any integration, so that the selection is the same whatever the
// threads, chunk size, MPI ranks, shards or a resume.
//
// K = trajectories draws per sweep point: at sweep point g, the draws k = 0, 1, .. in order (sample g S + k, S the
// draws a sweep point), the first K of them with trajectories_of = "all", the first K that are valid at t = 0 under
// every rule of the study among its first min(S, 64 K) draws with "valid" (the bound keeps the work before the run
// proportional to what is stored: at a sweep point where no draw is valid, e.g. a circular chief under the J2 rules,
// it would otherwise be every draw's initialization). A sweep point with fewer valid draws keeps those it has.
//
// Valid at t = 0 under a rule: the status evaluate_chunk gives the sample's truth row before the integration has
// said anything is ok, i.e. neither invalid_input nor unbound (sample_status.hpp):
//   - the truth's initial inertial states are finite (truth_initial_states of the chief's elements and the rule's
//     initialized deputy with its true-rate velocity: the J2 rules return NaN at e = 0, where they divide by e), and
//   - the deputy is bound, specific energy |v_D|^2 / 2 - mu / |r_D| < 0 (bound_orbit of the rule's inertial state).
// An impact or a solver failure happens during the integration and cannot be known before it: a kept sample may
// still end with status 1 or 2 (its trajectory NaN after t_stop). tests/engine/evaluate/test_trajectory_selection.cpp
// checks the prediction against evaluate_chunk's status on every sample of the default study.
#pragma once

#include "relmc/engine/sampling/sampling.hpp"
#include "relmc/engine/study/study.hpp"

#include <cstdint>
#include <vector>

namespace relmc {

inline constexpr std::uint64_t trajectory_scan_factor = 64; //!< [-] "valid" looks at the first 64 K draws a point

// Whether sample s is valid at t = 0 under rule `rule` (above). Costs one rule initialization.
[[nodiscard]] bool valid_at_start(const study& st, rule_id rule, const sample_values& s);

// The sorted sample indices that keep trajectories (above); empty when [output] trajectories = 0. Costs
// sweep points x (K + the invalid draws before the K-th valid one, at most 64 K) x rules initializations with
// "valid", nothing with "all".
[[nodiscard]] std::vector<std::uint64_t> select_trajectory_samples(const study& st);

// The study with its selection made (output.selection = select_trajectory_samples): what a run, its layout, a merge,
// relmc validate and the Python module read. The parser leaves it unmade because it initializes every rule, a
// later stage than parsing (docs/architecture.md: engine/study includes nothing of engine/evaluate).
[[nodiscard]] study with_trajectory_selection(study st);

// [-] 1 where sample first + i keeps its trajectory, i < count (evaluate_chunk's predicate; out of line on purpose:
// evaluate_chunk's code, and so its floating-point contractions, stay those of a plain array read).
[[nodiscard]] std::vector<std::uint8_t> trajectory_flags(const study& st, std::uint64_t first, std::uint64_t count);

// [-] Kept samples per sweep point of a sorted list (samples_per_point = [study] samples): row g counts g's.
[[nodiscard]] std::vector<std::uint64_t> kept_per_sweep_point(const std::vector<std::uint64_t>& kept,
                                                              std::uint64_t sweep_points,
                                                              std::uint64_t samples_per_point);

} // namespace relmc
