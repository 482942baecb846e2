// The Runge-Kutta-Nystrom 8(6) pair of Dormand, El-Mikkawy & Prince (IMA J. Numer. Anal. 7, 1987, 423-430): nine
// stages, the last at the new point (first same as last), so 8 force evaluations a step for an 8th-order solution
// with a 6th-order embedded one; the default truth integrator (truth_nystrom.hpp; docs/studies.md, [truth]).
//
// The coefficients are the paper's rationals, each rounded once to double by the division. Checked when written:
// every row of a sums to c^2 / 2 and the quadrature conditions below hold, in exact rational arithmetic; the orders 8
// and 6 are measured on the Kepler problem in tests/engine/truth/test_nystrom_methods.cpp.
#pragma once

#include "truth/nystrom_method.hpp"

namespace relmc {

inline constexpr nystrom_method rkn86_method = [] {
    nystrom_method M;
    M.m = 7;
    M.order = 8;
    const double c[8] = {0.0, 1.0 / 20.0, 1.0 / 10.0, 3.0 / 10.0, 1.0 / 2.0, 7.0 / 10.0, 9.0 / 10.0, 1.0};
    const double a[8][7] = {
        {},
        {1.0 / 800.0},
        {1.0 / 600.0, 1.0 / 300.0},
        {9.0 / 200.0, -9.0 / 100.0, 9.0 / 100.0},
        {-66701.0 / 197352.0, 28325.0 / 32892.0, -2665.0 / 5482.0, 2170.0 / 24669.0},
        {227015747.0 / 304251000.0, -54897451.0 / 30425100.0, 12942349.0 / 10141700.0, -9499.0 / 304251.0,
         539.0 / 9250.0},
        {-1131891597.0 / 901789000.0, 41964921.0 / 12882700.0, -6663147.0 / 3220675.0, 270954.0 / 644135.0,
         -108.0 / 5875.0, 114.0 / 1645.0},
        {13836959.0 / 3667458.0, -17731450.0 / 1833729.0, 1063919505.0 / 156478208.0, -33213845.0 / 39119552.0,
         13335.0 / 28544.0, -705.0 / 14272.0, 1645.0 / 57088.0},
    };
    // 8th-order weights (the ninth stage's row is bx: its position is the new point) and the 6th-order ones, whose
    // velocity weights use that ninth stage, F(t + h, x_new).
    const double bx[8] = {223.0 / 7938.0,   0.0, 1175.0 / 8064.0, 925.0 / 6048.0, 41.0 / 448.0, 925.0 / 14112.0,
                          1175.0 / 72576.0, 0.0};
    const double bv[8] = {223.0 / 7938.0,   0.0,           5875.0 / 36288.0,
                          4625.0 / 21168.0, 41.0 / 224.0,  4625.0 / 21168.0,
                          5875.0 / 36288.0, 223.0 / 7938.0};
    const double bx6[8] = {7987313.0 / 109941300.0, 0.0,
                           1610737.0 / 44674560.0,  10023263.0 / 33505920.0,
                           -497221.0 / 12409600.0,  10023263.0 / 78180480.0,
                           1610737.0 / 402071040.0, 0.0};
    const double bv6[9] = {7987313.0 / 109941300.0,
                           0.0,
                           1610737.0 / 40207104.0,
                           10023263.0 / 23454144.0,
                           -497221.0 / 6204800.0,
                           10023263.0 / 23454144.0,
                           1610737.0 / 40207104.0,
                           -4251941.0 / 54970650.0,
                           3.0 / 20.0};
    for (std::size_t k = 0; k < 8; ++k) {
        M.c[k] = c[k];
        for (std::size_t j = 0; j < 7; ++j) M.a[k][j] = a[k][j];
        M.bx[k] = bx[k];
        M.bv[k] = bv[k];
        M.ex[k] = bx[k] - bx6[k];
    }
    for (std::size_t k = 0; k < 9; ++k) M.ev[k] = (k < 8 ? bv[k] : 0.0) - bv6[k];
    set_stage_velocity_weights(M); // the pair has none of its own (nystrom_method.hpp)
    return M;
}();

// Rows of a sum to c^2 / 2 (exact for F constant); the 8th-order weights pass the quadrature conditions of order 8,
// the 6th-order ones those of order 6 (ex, ev are their differences: their moments vanish to order 6). Tolerance
// 1e-15: the coefficients (up to 9.7 in size) rounded to double; a wrong coefficient breaks a condition by far more.
constexpr bool rkn86_conditions_hold() noexcept
{
    using nystrom_checks::near;
    using nystrom_checks::power;
    const nystrom_method& M = rkn86_method;
    bool ok = nystrom_checks::quadrature_conditions_hold(M, 1e-15L);
    for (std::size_t S = 1; S <= M.m; ++S) {
        long double s = 0.0L;
        for (std::size_t k = 0; k < S; ++k) s += M.a[S][k];
        ok = ok && near(s, 0.5L * M.c[S] * M.c[S], 1e-15L);
    }
    for (int j = 0; j < 6; ++j) {
        long double sv = 0.0L, sx = 0.0L;
        for (std::size_t k = 0; k <= M.m + 1; ++k) {
            const long double ck = k <= M.m ? static_cast<long double>(M.c[k]) : 1.0L;
            sv += M.ev[k] * power(ck, j);
            sx += M.ex[k] * power(ck, j);
        }
        ok = ok && near(sv, 0.0L, 1e-15L) && (j >= 5 || near(sx, 0.0L, 1e-15L));
    }
    return ok;
}
static_assert(rkn86_conditions_hold(), "RKN 8(6): a coefficient breaks an order condition");

} // namespace relmc
