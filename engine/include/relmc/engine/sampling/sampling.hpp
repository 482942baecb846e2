// Reproducible sampling of a study: the concrete initial conditions of sample i, computed from (seed, i) alone.
//
// Sample index layout. A study with swept parameters (lists, grids) of sizes n_1 .. n_m (canonical order of
// param_catalogue(), the last varying fastest) has G = n_1 * ... * n_m sweep points, and takes `samples` draws
// per sweep point: sample i is draw k = i mod samples at sweep point g = i div samples; total G * samples.
//
// Draws. Every distributed parameter p gets a unit value u in (0, 1) for draw k, mapped through its quantile
// function (parameter::quantile). u depends only on (seed, k, p) and the method, never on the sweep point: the
// k-th draw is the same at every sweep point (common random numbers, so differences across a sweep are not
// sampling noise), and never on thread count, batch size or how a run is split.
//  - random: u = Philox4x64-10 (Random123) of counter (k, p, 0, 0) under key (seed, "random"), 52 random bits + 1/2, in
//  (0, 1).
//  - lhs:    u = (pi_p(k) + v) / samples, where pi_p is a pseudo-random permutation of [0, samples) keyed by
//            (seed, p) (a 4-round Feistel network on the next even power of two, cycle-walked into range: a
//            bijection evaluated point-wise, no stored state) and v a Philox jitter in (0, 1). Each parameter
//            has exactly one draw in each stratum [j / samples, (j + 1) / samples).
//  - sobol:  u = coordinate d of Sobol point k, d = rank of p among the distributed parameters (Joe & Kuo 2008
//            direction numbers, 32-bit); with scramble = true (default) the 32 digits are Owen-scrambled
//            (nested uniform scrambling, keyed by (seed, d) through a hash of the digit prefix) and the digits
//            below 2^-32 are filled with uniform random bits; without scrambling u = (x + 1/2) 2^-32, the centre
//            of the point's finest cell (keeps u in (0, 1) for the normal quantile).
#pragma once

#include "relmc/engine/study/study.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/forces/forces.hpp"
#include "relmc/kernels/rules/initial_state.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace relmc {

// The concrete inputs of one sample.
struct sample_values {
    std::uint64_t index = 0;              //!< [-] global sample index i
    std::uint64_t sweep_point = 0;        //!< [-] g = i div samples
    std::uint64_t draw = 0;               //!< [-] k = i mod samples
    std::array<double, n_params> value{}; //!< [SI] every parameter, canonical order; a and hp both filled
    elements chief;                       //!< [m, rad] chief osculating elements at epoch
    state6 deputy_H = state6::Zero();     //!< [m, m/s] deputy LVLH components as given (velocity convention below)
    std::array<bool, 6> deputy_given{};   //!< which of [x, y, z, vx, vy, vz] the study gave (others are 0)
    velocity_frame velocity = velocity_frame::rotating; //!< convention of deputy_H's velocity
    rule_params rule; //!< the rules' per-sample inputs (models.hpp rule_inputs; 0 when not given)

    [[nodiscard]] double operator[](param_id id) const noexcept { return value[::relmc::index(id)]; }
};

// Sample i of the study (0 <= i < st.total_samples). Pure function of (st, i).
[[nodiscard]] sample_values draw_sample(const study& st, std::uint64_t i);
// Samples first .. first + out.size() - 1.
void draw_samples(const study& st, std::uint64_t first, std::span<sample_values> out);

// Index into each swept parameter's value list at sweep point g, in the order of st.swept.
[[nodiscard]] std::vector<std::size_t> sweep_coordinates(const study& st, std::uint64_t g);

// The unit draw u in (0, 1) of distributed parameter id for draw k (see the header comment).
[[nodiscard]] double unit_draw(const study& st, std::uint64_t k, param_id id);

// The deputy's initial state after its rule (initialize_deputy) is declared in
// kernels/include/relmc/kernels/rules/initial_state.hpp, included above.
// The sample's spacecraft coefficients ([chief] / [deputy] cd_area_over_mass, cr_area_over_mass).
[[nodiscard]] spacecraft_pair spacecraft_of(const sample_values& s) noexcept;
// The chief's two-body period 2 pi sqrt(a^3 / mu) [s]: the scale of an orbit time grid (output_times).
[[nodiscard]] double chief_period(const sample_values& s, const constants& c) noexcept;

// Output times of a sample: the study's explicit t_s, or k T / points_per_orbit for k = 0 .. orbits *
// points_per_orbit with T = 2 pi sqrt(a^3 / mu) the two-body period of the sample's chief. [s]
[[nodiscard]] std::vector<double> output_times(const study& st, const sample_values& s);

// --- building blocks (exposed for tests) -------------------------------------------------------------------------

inline constexpr unsigned sobol_max_dims = 16;

// Coordinate `dim` (0-based, < sobol_max_dims) of Sobol point k (Gray-code order, point 0 = origin) as a 32-bit
// fraction: the coordinate is sobol_u32(k, dim) * 2^-32. Requires k < 2^32.
[[nodiscard]] std::uint32_t sobol_u32(std::uint64_t k, unsigned dim) noexcept;
// The 32 direction numbers of dimension dim, V_1 .. V_32 as 32-bit fractions.
[[nodiscard]] const std::array<std::uint32_t, 32>& sobol_directions(unsigned dim) noexcept;
// Nested uniform (Owen) scrambling of a 32-digit binary fraction, keyed: a bijection of [0, 2^32) that maps
// every elementary interval [j 2^-b, (j + 1) 2^-b) onto another one of the same length.
[[nodiscard]] std::uint32_t owen_scramble(std::uint32_t x, std::uint64_t key) noexcept;
// A keyed pseudo-random permutation of [0, n), evaluated at k < n.
[[nodiscard]] std::uint64_t keyed_permutation(std::uint64_t k, std::uint64_t n, std::uint64_t key0,
                                              std::uint64_t key1) noexcept;
// Philox4x64-10 output word 0 for counter (c0, c1, c2, 0) and key (k0, k1), as a double in (0, 1).
[[nodiscard]] double philox_u01(std::uint64_t k0, std::uint64_t k1, std::uint64_t c0, std::uint64_t c1,
                                std::uint64_t c2) noexcept;

} // namespace relmc
