// An explicit embedded Runge-Kutta-Nystrom method for y'' = F(t, y), as the truth's batch integrator runs it
// (truth_nystrom.hpp): its tableau and the compile-time checks every tableau must pass.
//
// A step from (t, x, v) with accelerations F_0 = F(t, x) (the last step's new point) takes the stages S = 1 .. m
//     x_S = x + h (c_S v + h sum_{k<S} a_Sk F_k),   F_S = F(t + c_S h, x_S),
// the new point
//     x_new = x + h (v + h sum_k bx_k F_k),   v_new = v + h sum_k bv_k F_k   (k = 0 .. m),
// and F_{m+1} = F(t + h, x_new), the next step's F_0 ("first same as last": m + 1 force evaluations a step). The
// error estimates may use F_{m+1} too:
//     position  h^2 sum_k ex_k F_k,   velocity  h sum_k ev_k F_k   (k = 0 .. m + 1),
// and a method with a second estimate (DOP853's 3rd-order one, ex3 / ev3) combines the two as Hairer does
// (truth_nystrom.cpp).
//
// Velocity-dependent forces (drag: y'' = F(t, y, y')) need a velocity at each stage:
//     v_S = v + h sum_{k<S} av_Sk F_k.
// A Runge-Kutta method written in this form has them exactly (DOP853: av = its own stage matrix, so the method is
// DOP853 on the first-order system). A Nystrom method built for y'' = F(t, y) has none; stage_velocity_weights()
// gives each stage the weights that integrate v' = F exactly for F a polynomial of degree < S in t over the nodes
// c_0 .. c_{S-1} (sum_k av_Sk c_k^j = c_S^{j+1} / (j + 1), j < S), so stage S's velocity is of order S. The forces
// that use it are ~1e-7 of the central term in LEO, so the order they lose costs the truth far less than its
// tolerance: tests/engine/study/test_truth_forces.cpp measures the RKN 8(6) with drag against DOP853 and CVODE.
#pragma once

#include <cstddef>

namespace relmc {

inline constexpr std::size_t nystrom_max_evals = 13; //!< [-] F_0 .. F_{m+1} of the largest method (DOP853: m = 11)

struct nystrom_method {
    std::size_t m = 0;                                    //!< [-] stages between a step's start and its new point
    int order = 0;                                        //!< [-] order of the propagated solution
    double c[nystrom_max_evals] = {};                     //!< [-] nodes of F_0 .. F_m (c_0 = 0)
    double a[nystrom_max_evals][nystrom_max_evals] = {};  //!< [-] stage position weights a_Sk, k < S <= m
    double bx[nystrom_max_evals] = {};                    //!< [-] new position weights over F_0 .. F_m
    double bv[nystrom_max_evals] = {};                    //!< [-] new velocity weights over F_0 .. F_m
    double ex[nystrom_max_evals] = {};                    //!< [-] position error weights over F_0 .. F_{m+1}
    double ev[nystrom_max_evals] = {};                    //!< [-] velocity error weights over F_0 .. F_{m+1}
    bool two_estimates = false;                           //!< [-] Hairer's combined estimate with ex3 / ev3
    double ex3[nystrom_max_evals] = {};                   //!< [-] second estimate, position (two_estimates only)
    double ev3[nystrom_max_evals] = {};                   //!< [-] second estimate, velocity (two_estimates only)
    double av[nystrom_max_evals][nystrom_max_evals] = {}; //!< [-] stage velocity weights av_Sk, k < S <= m
};

// The stage velocity weights of the header comment for the nodes of M (distinct, as every Nystrom method's here
// are): for each stage S the Vandermonde system over c_0 .. c_{S-1}, solved in long double by Gaussian elimination.
constexpr void set_stage_velocity_weights(nystrom_method& M) noexcept
{
    for (std::size_t S = 1; S <= M.m; ++S) {
        long double A[nystrom_max_evals][nystrom_max_evals + 1] = {};
        for (std::size_t j = 0; j < S; ++j) {
            long double cj = 1.0L, cs = M.c[S];
            for (std::size_t k = 0; k < S; ++k) {
                long double p = 1.0L;
                for (std::size_t q = 0; q < j; ++q) p *= M.c[k];
                A[j][k] = p;
            }
            for (std::size_t q = 0; q < j; ++q) cj *= cs;
            A[j][S] = cj * cs / static_cast<long double>(j + 1);
        }
        for (std::size_t col = 0; col < S; ++col) {
            std::size_t piv = col;
            for (std::size_t r = col + 1; r < S; ++r)
                if ((A[r][col] < 0 ? -A[r][col] : A[r][col]) > (A[piv][col] < 0 ? -A[piv][col] : A[piv][col])) piv = r;
            for (std::size_t k = 0; k <= S; ++k) {
                const long double tmp = A[col][k];
                A[col][k] = A[piv][k];
                A[piv][k] = tmp;
            }
            for (std::size_t r = 0; r < S; ++r) {
                if (r == col) continue;
                const long double f = A[r][col] / A[col][col];
                for (std::size_t k = col; k <= S; ++k) A[r][k] -= f * A[col][k];
            }
        }
        for (std::size_t k = 0; k < S; ++k) M.av[S][k] = static_cast<double>(A[k][S] / A[k][k]);
    }
}

namespace nystrom_checks {

[[nodiscard]] constexpr bool near(long double x, long double y, long double tol) noexcept
{
    return (x > y ? x - y : y - x) < tol;
}

[[nodiscard]] constexpr long double power(long double x, int k) noexcept
{
    long double p = 1.0L;
    for (int i = 0; i < k; ++i) p *= x;
    return p;
}

// The quadrature conditions of order p: sum_k bv_k c_k^j = 1 / (j + 1) for j < p and
// sum_k bx_k c_k^j = 1 / ((j + 1)(j + 2)) for j < p - 1 (the solution is exact for polynomial F(t) of degree < p),
// within tol (the coefficients rounded to double); the error weights vanish on constants (sum ex = sum ev = 0), and
// the weights of F_{m+1} are zero where the method's new point cannot use it. Necessary, not sufficient, for order p:
// tests/engine/truth/test_nystrom_methods.cpp measures the order on the Kepler problem.
[[nodiscard]] constexpr bool quadrature_conditions_hold(const nystrom_method& M, long double tol) noexcept
{
    bool ok = M.m + 2 <= nystrom_max_evals && M.c[0] == 0.0 && M.bx[M.m + 1] == 0.0 && M.bv[M.m + 1] == 0.0;
    for (int j = 0; j < M.order; ++j) {
        long double sv = 0.0L, sx = 0.0L;
        for (std::size_t k = 0; k <= M.m; ++k) {
            sv += static_cast<long double>(M.bv[k]) * power(M.c[k], j);
            sx += static_cast<long double>(M.bx[k]) * power(M.c[k], j);
        }
        ok = ok && near(sv, 1.0L / (j + 1), tol);
        if (j < M.order - 1) ok = ok && near(sx, 1.0L / ((j + 1) * (j + 2)), tol);
    }
    long double sex = 0.0L, sev = 0.0L, sex3 = 0.0L, sev3 = 0.0L;
    for (std::size_t k = 0; k <= M.m + 1; ++k) {
        sex += M.ex[k];
        sev += M.ev[k];
        sex3 += M.ex3[k];
        sev3 += M.ev3[k];
    }
    for (std::size_t S = 1; S <= M.m; ++S)
        for (std::size_t k = S; k < nystrom_max_evals; ++k) ok = ok && M.a[S][k] == 0.0; // explicit
    return ok && near(sex, 0.0L, tol) && near(sev, 0.0L, tol) && near(sex3, 0.0L, tol) && near(sev3, 0.0L, tol);
}

} // namespace nystrom_checks

} // namespace relmc
