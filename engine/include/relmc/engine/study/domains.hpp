// The valid range of every number a user gives relmc, in the units the user writes it (degrees where the key
// ends in _deg), shared by the study parser (study.cpp) and the command line (engine/cli/case_input.cpp), so
// that a value refused in one is refused in the other with the same reason.
//
// A domain (value_domain.hpp) is a physical interval and a magnitude limit. A normal distribution must be truncated
// (min/max) at a finite physical end, and its mean +- 9 sd (beyond what the inverse-CDF sampling of a 53-bit uniform
// reaches, |z| < 8.3) must lie within the limit.
#pragma once

#include "relmc/engine/study/parameter.hpp"
#include "relmc/engine/study/value_domain.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>

namespace relmc {

// The domain of a sampleable study parameter ([chief] / [deputy] keys), in the file's units: its catalogue row's
// (parameter.hpp).
[[nodiscard]] const value_domain& param_domain(param_id id) noexcept;

namespace domains {
inline constexpr double inf = std::numeric_limits<double>::infinity();
inline constexpr value_domain mu{"gravitational parameter", "m^3/s^2", 0.0, inf, true, false, 1e18};
inline constexpr value_domain r_e{"Earth radius", "m", 0.0, inf, true, false, 1e8};
inline constexpr value_domain j2{"J2", "", 0.0, 0.1, false, false, inf};
inline constexpr value_domain rtol{"relative tolerance", "", 1e-15, 1e-3, false, false, inf};
inline constexpr value_domain atol_m{"absolute tolerance", "m", 1e-15, 1e3, false, false, inf};
inline constexpr value_domain time_s{"output time", "s", 0.0, inf, false, false, 1e10};
inline constexpr value_domain accuracy{"truth accuracy", "", 1e-12, 1e-3, false, false, inf};
inline constexpr value_domain control_f_deg{"control anomaly", "deg", -inf, inf, false, false, 1e6};
} // namespace domains

// Largest number of chief orbits of a [time] grid.
inline constexpr std::uint64_t max_orbits = 1'000'000;
// Largest number of output times of a study ([time] t_s, or orbits x points_per_orbit).
inline constexpr std::uint64_t max_time_points = 10'000'000;
// Largest number of values of a grid (count).
inline constexpr std::uint64_t max_grid_count = 1'000'000;
// Most stored trajectories ([output] trajectories x sweep points): the run set-up lists the kept samples and, for
// trajectories_of = "valid", initializes each rule for up to 64 draws a kept one (trajectory_selection.hpp), before
// any estimate of the run's size can refuse it. 65536 keeps that under a second where it costs most (about 17 us a
// draw and rule under the sanitizers, measured: a study asking for 600000 took over 10 s to select);
// 65536 trajectories of the default study's 5001 times are already 15 GB a rule and model.
inline constexpr std::uint64_t max_trajectories = 65'536;
// Longest study name ([study] name; it names the default output file).
inline constexpr std::size_t max_name_length = 200;
// Largest study file relmc reads (a study is a few kB; this bounds a read of a wrong file).
inline constexpr std::uintmax_t max_study_bytes = 16u << 20;

// One row of the bounds table: where a value is written (study key and CLI flag) and its domain. The table is
// what docs/studies.md's generated "Bounds" section prints (relmc validate --bounds), so the docs state exactly
// what the parser enforces.
struct bound_row {
    std::string_view study_key; //!< "[chief] a_m", "" when only a flag takes it
    std::string_view cli;       //!< "--chief a_m", "" when only a study takes it
    const value_domain* domain;
};
[[nodiscard]] std::span<const bound_row> bound_table() noexcept;
// The bounds table in Markdown (one row a value, then the counts and sizes above).
[[nodiscard]] std::string bounds_markdown();

} // namespace relmc
