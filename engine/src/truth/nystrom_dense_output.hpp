// Dense output of a Runge-Kutta-Nystrom step (truth_nystrom.hpp "dense output"): the degree-8 Hermite interpolant
// through the previous step's start, this step's start and its end, built for every slot of a chunk at once and
// evaluated for one slot at one time.
//
// A private header of truth_nystrom.cpp, its only includer: its functions keep the internal linkage they had in that
// file (the unnamed namespace), so the split changes no instruction of the integrator.
#pragma once

#include "truth/nystrom_step.hpp"

#include <utility>

namespace relmc {

namespace {

// Dense output: the degree-8 Hermite interpolant of each position-type variable through the last three points of its
// lane (the accepted step's start t0, the current step's start t1 and end t2 = t1 + h), matching value, first and
// second derivative (position, velocity, acceleration) at each. Its error is
// f^(9) (t - t0)^3 (t - t1)^3 (t - t2)^3 / 9!, O(h^9) like the method's local error, and it needs no extra force
// evaluations; the velocity is its derivative (O(h^8)). Newton form on the nodes z = (x0, x0, x0, 0, 0, 0, h, h, h)
// in local time x = t - t1 (x0 = t0 - t1 < 0): p(x) = sum_j newton_j prod_{i < j} (x - z_i), the coefficients the
// confluent divided differences, for every slot at once (one vector operation per table entry and variable).
// Node group of table row i: i / 3; the three distinct node differences per slot are h - 0, 0 - x0 and h - x0.
struct dense_output {
    double newton[9][npos][W]; // Newton coefficients per variable and slot
    double x0[W];              // [s] t0 - t1
};

template <const nystrom_method& M> void make_dense_output(const chunk<M>& ch, dense_output& d) noexcept
{
    double inv[3][W]; // [1/s] 1 / (z_b - z_a) for node groups (a, b) = (0, 1), (1, 2), (0, 2)
    for (std::size_t l = 0; l < W; ++l) {
        d.x0[l] = ch.t_prev[l] - ch.t[l];
        inv[0][l] = 1.0 / -d.x0[l];
        inv[1][l] = 1.0 / ch.h[l];
        inv[2][l] = 1.0 / (ch.h[l] - d.x0[l]);
    }
    // Values, first and second derivatives at the three nodes (variable v = 3 b + j is state row 6 b + j).
    const double(*const y[3])[W] = {ch.y_prev, ch.y, ch.yn};
    const double(*const acc[3])[W] = {ch.F_prev, ch.F[0], ch.F[chunk<M>::n_new]};
    for (std::size_t b = 0; b < 2; ++b)
        for (std::size_t j = 0; j < 3; ++j) {
            const std::size_t v = 3 * b + j, r = 6 * b + j;
            double dd[9][W];
            for (std::size_t i = 0; i < 9; ++i)
                for (std::size_t l = 0; l < W; ++l) dd[i][l] = y[i / 3][r][l];
            for (std::size_t l = 0; l < W; ++l) d.newton[0][v][l] = dd[0][l];
#pragma GCC unroll 8
            for (std::size_t k = 1; k < 9; ++k) {
#pragma GCC unroll 8
                for (std::size_t i = 0; i + k < 9; ++i) {
                    const std::size_t ga = i / 3, gb = (i + k) / 3;
                    if (ga == gb) { // one node: the k-th derivative / k! (k <= 2)
                        for (std::size_t l = 0; l < W; ++l) dd[i][l] = k == 1 ? y[ga][r + 3][l] : 0.5 * acc[ga][v][l];
                    } else {
                        const double(&w)[W] = inv[ga == 0 && gb == 1 ? 0 : ga == 1 ? 1 : 2];
                        for (std::size_t l = 0; l < W; ++l) dd[i][l] = (dd[i + 1][l] - dd[i][l]) * w[l];
                    }
                }
                for (std::size_t l = 0; l < W; ++l) d.newton[k][v][l] = dd[0][l];
            }
        }
}

// Position and velocity of variable v of slot l at local time x from the Newton form (Horner, with its derivative).
[[nodiscard]] std::pair<double, double> dense_eval(const dense_output& d, const double (&h)[W], std::size_t v,
                                                   std::size_t l, double x) noexcept
{
    const double z[3] = {d.x0[l], 0.0, h[l]};
    double p = d.newton[8][v][l], dp = 0.0;
    for (std::size_t j = 8; j-- > 0;) {
        const double u = x - z[j / 3];
        dp = dp * u + p;
        p = p * u + d.newton[j][v][l];
    }
    return {p, dp};
}

} // namespace

} // namespace relmc
