// One attempted step of an embedded Runge-Kutta-Nystrom method (nystrom_method.hpp) on a chunk of 16 slots, each
// slot with its own time and step (truth_nystrom.hpp "Layout and fusion", "Per-lane control"): the chunk's storage,
// the stage sums over the tableau's nonzero entries (unrolled at compile time), the stages' force evaluations, and
// the attempt itself (the new state, the forces there, the error norm, the impact function, the finiteness check).
//
// A private header of truth_nystrom.cpp, its only includer: its functions keep the internal linkage they had in that
// file (the unnamed namespace), so the split changes no instruction of the integrator.
#pragma once

#include "truth/nystrom_method.hpp"
#include "truth/shadow_events.hpp"
#include "truth/truth_lanes.hpp"
#include "truth/truth_nystrom.hpp"

#include "relmc/kernels/forces/forces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>

namespace relmc {

namespace {

constexpr std::size_t W = nystrom_chunk_lanes;

// Rows of a state: chief position 0..2, chief velocity 3..5, relative position 6..8, relative velocity 9..11; the
// accelerations F of a stage: chief 0..2, deputy minus chief 3..5. Position-type variable p = 3 b + j (body b: 0
// chief, 1 relative; axis j) is row 6 b + j of the state, its velocity row 6 b + j + 3. (Loops run over b and j:
// a 16-lane copy loop indexed by p < 3 ? p : p + 3 gave wrong rows in this file under GCC 12 -O3; seen in a debug
// run, not reduced to a compiler report.)
constexpr std::size_t npos = 6;

// The position-type rows of the states y.
inline void positions_of(const double (&y)[nvar][W], double (&x)[npos][W]) noexcept
{
    for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t l = 0; l < W; ++l) {
            x[j][l] = y[j][l];
            x[3 + j][l] = y[6 + j][l];
        }
}

// One chunk of W slots for method M. Variable r of slot l at [r][l]; F[0] = accelerations at (t, y), F[1..m] those of
// the stages, F[m + 1] those at (t + h, y_new).
template <const nystrom_method& M> struct alignas(64) chunk {
    static constexpr std::size_t n_new = M.m + 1; //!< index of F(t + h, y_new)
    double y[nvar][W];
    double F[M.m + 2][npos][W];
    double ys[npos][W];            // stage positions
    double vs[npos][W];            // stage velocities (velocity-dependent forces only; nystrom_method.hpp)
    double sc[spacecraft_rows][W]; // [m^2/kg] slot's spacecraft coefficients (forces.hpp)
    double yn[nvar][W];            // candidate state at t + h
    double t[W];                   // [s] slot time
    double h[W];                   // [s] step being attempted
    double ts[W];                  // [s] stage time
    double err[W];                 // [-] error norm of the attempt
    double err_scale[W];           // [-] factor on the error norm, the tolerances' divisor (floored_tolerance_factor)
    double q[W];                   // [-] err^(-1/8), the controller's step factor before safety and limits
    double g[W];                   // [-] impact function at y_new
    double fin[W];                 // [-] sum of y_new and F[m + 1]: finite iff both are
    double rtol[W];                // [-] slot's relative-state tolerance (lane_tolerances_for)
    double rtol_c[W];              // [-] slot's chief tolerance
    // The last accepted step's start (dense output): time, state and accelerations.
    double t_prev[W];
    double y_prev[nvar][W];
    double F_prev[npos][W];
    double t_new[W]; // [s] time the slot moves to if its attempt is accepted
};

// acc = sum_j coef[j] F[j] over the non-zero coefficients j < J, expanded at compile time.
template <const double* coef, class Chunk, std::size_t... J>
inline void combine(const Chunk& ch, [[maybe_unused]] std::size_t p, double (&acc)[W],
                    std::index_sequence<J...>) noexcept
{
    for (std::size_t l = 0; l < W; ++l) acc[l] = 0.0;
    (
        [&] {
            if constexpr (coef[J] != 0.0)
                for (std::size_t l = 0; l < W; ++l) acc[l] += coef[J] * ch.F[J][p][l];
        }(),
        ...);
}

// The W lanes of one chunk row as a GCC vector (two AVX-512 registers): the sums below stay in registers.
using lanes_v = double __attribute__((vector_size(sizeof(double) * W)));
using lanes_u = std::uint64_t __attribute__((vector_size(sizeof(double) * W))); // bit masks over the lanes
inline constexpr std::uint64_t all_lanes_set = ~std::uint64_t{0};
[[nodiscard]] inline lanes_v load_lanes(const double (&x)[W]) noexcept
{
    lanes_v v;
    std::memcpy(&v, x, sizeof v);
    return v;
}
inline void store_lanes(double (&x)[W], const lanes_v& v) noexcept
{
    std::memcpy(x, &v, sizeof v);
}

// Weighted sums of a step's accelerations, several weight vectors in ONE pass over the stages (each stage's
// accelerations loaded once): acc[i] = sum_j w[i][j] F[j] of variable p, every sum adding its non-zero terms in
// increasing j from 0 (the same operations as one combine() per row).
template <std::size_t rows> struct weight_rows {
    double w[rows][nystrom_max_evals] = {};
};
template <const auto& T, std::size_t i, std::size_t j> inline void add_weighted(lanes_v& acc, const lanes_v& f) noexcept
{
    if constexpr (T.w[i][j] != 0.0) acc += T.w[i][j] * f;
}
template <const auto& T, std::size_t j, class Chunk, std::size_t... I>
inline void add_stage(const Chunk& ch, std::size_t p, lanes_v* acc, std::index_sequence<I...>) noexcept
{
    const lanes_v f = load_lanes(ch.F[j][p]);
    (add_weighted<T, I, j>(acc[I], f), ...);
}
template <const auto& T, std::size_t rows, class Chunk, std::size_t... J>
inline void combine_rows(const Chunk& ch, std::size_t p, lanes_v (&acc)[rows], std::index_sequence<J...>) noexcept
{
    for (lanes_v& a : acc) a = lanes_v{};
    (add_stage<T, J>(ch, p, acc, std::make_index_sequence<rows>{}), ...);
}

// The new point's weights (velocity bv, position bx) and the error estimates' (ev, ex; ev3, ex3 with two estimates).
template <const nystrom_method& M>
inline constexpr weight_rows<2> new_point_weights = [] {
    weight_rows<2> t;
    for (std::size_t j = 0; j < nystrom_max_evals; ++j) {
        t.w[0][j] = M.bv[j];
        t.w[1][j] = M.bx[j];
    }
    return t;
}();
template <const nystrom_method& M> inline constexpr std::size_t n_error_rows = M.two_estimates ? 4 : 2;
template <const nystrom_method& M>
inline constexpr weight_rows<n_error_rows<M>> error_weights = [] {
    weight_rows<n_error_rows<M>> t;
    for (std::size_t j = 0; j < nystrom_max_evals; ++j) {
        t.w[0][j] = M.ev[j];
        t.w[1][j] = M.ex[j];
        if constexpr (M.two_estimates) {
            t.w[2][j] = M.ev3[j];
            t.w[3][j] = M.ex3[j];
        }
    }
    return t;
}();

// For each force row p of stage S (chief 0..2, relative 3..5) with its position row r of the states y:
// store(p, r, acc), acc = sum_k coef_k F_k over the stage's coefficient row coef (k < S). Always inlined: left to
// GCC, DOP853's 12 stages ran 5 % slower (bench_truth bm_truth/64/1/0/512/1, alternated with the two loops written
// out).
template <const double* coef, std::size_t S, class Chunk, class Store>
[[gnu::always_inline]] inline void for_stage_rows(Chunk& ch, Store store) noexcept
{
    for (std::size_t b = 0; b < 2; ++b)
        for (std::size_t j = 0; j < 3; ++j) {
            const std::size_t p = 3 * b + j, r = 6 * b + j;
            double acc[W];
            combine<coef>(ch, p, acc, std::make_index_sequence<S>{});
            store(p, r, acc);
        }
}

// Stage S's positions x + h (c_S v + h sum_k a_Sk F_k) and time.
template <const nystrom_method& M, std::size_t S> inline void stage_positions(chunk<M>& ch) noexcept
{
    for_stage_rows<M.a[S], S>(ch, [&ch](std::size_t p, std::size_t r, const double(&acc)[W]) {
        for (std::size_t l = 0; l < W; ++l)
            ch.ys[p][l] = ch.y[r][l] + ch.h[l] * (M.c[S] * ch.y[r + 3][l] + ch.h[l] * acc[l]);
    });
    for (std::size_t l = 0; l < W; ++l) ch.ts[l] = ch.t[l] + M.c[S] * ch.h[l];
}

// Stage S's velocities v + h sum_k av_Sk F_k (velocity-dependent forces only).
template <const nystrom_method& M, std::size_t S> inline void stage_velocities(chunk<M>& ch) noexcept
{
    for_stage_rows<M.av[S], S>(ch, [&ch](std::size_t p, std::size_t r, const double(&acc)[W]) {
        for (std::size_t l = 0; l < W; ++l) ch.vs[p][l] = ch.y[r + 3][l] + ch.h[l] * acc[l];
    });
}

// The velocity-type rows of the states y (chief 0..2, relative 3..5).
inline void velocities_of(const double (&y)[nvar][W], double (&v)[npos][W]) noexcept
{
    for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t l = 0; l < W; ++l) {
            v[j][l] = y[3 + j][l];
            v[3 + j][l] = y[9 + j][l];
        }
}

// The accelerations F at the positions x (chief 0..2, relative 3..5), velocities v (rows alike; read only by
// velocity-dependent forces) and the times tt of the W slots, with the slots' spacecraft coefficients sc.
inline void accelerations(const constants& c, const force_model& fm, const double (&tt)[W], const double (&x)[npos][W],
                          const double (&v)[npos][W], const double (&sc)[spacecraft_rows][W],
                          double (&F)[npos][W]) noexcept
{
    static_assert(W == force_block_lanes && npos == 6);
    accelerations_block(c, fm, tt, x, F, v, sc);
}

template <const nystrom_method& M, std::size_t S>
inline void stage(const constants& c, const force_model& fm, chunk<M>& ch)
{
    stage_positions<M, S>(ch);
    if (depends_on_velocity(fm)) stage_velocities<M, S>(ch);
    accelerations(c, fm, ch.ts, ch.ys, ch.vs, ch.sc, ch.F[S]);
}

template <const nystrom_method& M, std::size_t... S>
inline void all_stages(const constants& c, const force_model& fm, chunk<M>& ch, std::index_sequence<S...>) noexcept
{
    (stage<M, S + 1>(c, fm, ch), ...);
}

// One attempt of every slot from (t, y, F[0]) with its step h: y_new, F(t + h, y_new), the error norm, the impact
// function and the finiteness check.
template <const nystrom_method& M>
void attempt(const constants& c, const force_model& fm, const truth_tolerances& tol, chunk<M>& ch) noexcept
{
    constexpr std::size_t n_new = chunk<M>::n_new;
    all_stages<M>(c, fm, ch, std::make_index_sequence<M.m>{});
    for (std::size_t b = 0; b < 2; ++b)
        for (std::size_t j = 0; j < 3; ++j) {
            const std::size_t p = 3 * b + j, r = 6 * b + j;
            lanes_v acc[2];
            combine_rows<new_point_weights<M>>(ch, p, acc, std::make_index_sequence<M.m + 1>{});
            const lanes_v h = load_lanes(ch.h), x = load_lanes(ch.y[r]), v = load_lanes(ch.y[r + 3]);
            store_lanes(ch.yn[r], x + h * (v + h * acc[1]));
            store_lanes(ch.yn[r + 3], v + h * acc[0]);
        }
    for (std::size_t l = 0; l < W; ++l) ch.ts[l] = ch.t[l] + ch.h[l];
    double xn[npos][W], vn[npos][W];
    positions_of(ch.yn, xn);
    velocities_of(ch.yn, vn);
    accelerations(c, fm, ch.ts, xn, vn, ch.sc, ch.F[n_new]);
    // Error scales per slot from the state at the step start.
    double sc[4][W];
    for (std::size_t l = 0; l < W; ++l) {
        double n2[4];
        for (std::size_t v = 0; v < 4; ++v) {
            const double a = ch.y[3 * v][l], b = ch.y[3 * v + 1][l], d = ch.y[3 * v + 2][l];
            n2[v] = std::sqrt(a * a + b * b + d * d);
        }
        sc[0][l] = 1.0 / (ch.rtol_c[l] * n2[0] + tol.atol_pos);
        sc[1][l] = 1.0 / (ch.rtol_c[l] * n2[1] + tol.atol_vel);
        sc[2][l] = 1.0 / (ch.rtol[l] * n2[2] + tol.atol_pos);
        sc[3][l] = 1.0 / (ch.rtol[l] * (n2[3] + n2[1] / n2[0] * n2[2]) + tol.atol_vel);
    }
    // Scaled sums of squares of the estimates: position error h^2 (ex . F), velocity error h (ev . F), the common
    // factor |h| applied below.
    lanes_v s1{}, s3{};
    for (std::size_t b = 0; b < 2; ++b)
        for (std::size_t j = 0; j < 3; ++j) {
            const std::size_t p = 3 * b + j;
            lanes_v e[n_error_rows<M>];
            combine_rows<error_weights<M>>(ch, p, e, std::make_index_sequence<n_new + 1>{});
            const lanes_v h = load_lanes(ch.h), wx = load_lanes(sc[2 * b]), wv = load_lanes(sc[2 * b + 1]);
            const lanes_v dx = h * e[1] * wx, dv = e[0] * wv;
            s1 += dx * dx + dv * dv;
            if constexpr (M.two_estimates) {
                const lanes_v dx3 = h * e[3] * wx, dv3 = e[2] * wv;
                s3 += dx3 * dx3 + dv3 * dv3;
            }
        }
    double s1_l[W], s3_l[W];
    store_lanes(s1_l, s1);
    store_lanes(s3_l, s3);
    for (std::size_t l = 0; l < W; ++l) {
        if constexpr (M.two_estimates) {
            // Hairer's combination of the 5th- and 3rd-order estimates (dop853.f): an 8th-order-like error.
            const double den = s1_l[l] + 0.01 * s3_l[l];
            ch.err[l] = den > 0.0 ? std::abs(ch.h[l]) * s1_l[l] / std::sqrt(den * double(nvar)) : 0.0;
        } else {
            ch.err[l] = std::abs(ch.h[l]) * std::sqrt(s1_l[l] / double(nvar));
        }
        ch.err[l] *= ch.err_scale[l];
    }
    // err^(-1/8) as three square roots, for all slots in one vector pass (the controller reads it per slot). For the
    // RKN 8(6), whose estimate is O(h^7), 1/7 would be the textbook exponent; 1/8 reacts a little more gently and
    // costs three square roots instead of a power.
    for (std::size_t l = 0; l < W; ++l) {
        const double e = ch.err[l];
        ch.q[l] = e > 0.0 ? 1.0 / std::sqrt(std::sqrt(std::sqrt(e))) : 1e3;
    }
    const double r_stop = stop_radius(c.r_e, fm), ire2 = 1.0 / (r_stop * r_stop);
    for (std::size_t l = 0; l < W; ++l) {
        double rc2 = 0.0, rd2 = 0.0, s = 0.0;
        for (std::size_t j = 0; j < 3; ++j) {
            const double a = ch.yn[j][l], b = a + ch.yn[6 + j][l];
            rc2 += a * a;
            rd2 += b * b;
        }
        for (std::size_t r = 0; r < nvar; ++r) s += ch.yn[r][l];
        for (std::size_t p = 0; p < npos; ++p) s += ch.F[n_new][p][l];
        ch.g[l] = std::min(rc2, rd2) * ire2 - 1.0;
        ch.fin[l] = s + ch.err[l];
    }
}

} // namespace

} // namespace relmc
