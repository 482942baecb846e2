// The truth's Runge-Kutta-Nystrom tableaus (engine/src/truth/nystrom_rkn86.hpp, nystrom_dop853.hpp) against the order
// they claim, measured on the Kepler problem, independently of the batch integrator that runs them (truth_nystrom.cpp).
//
// Problem: mu = 1, e = 0.5, from pericentre; after exactly one period T = 2 pi the exact state is the initial one, so
// the global error needs no reference solution. Arithmetic in __float128 (113-bit significand) with the tableaus'
// double coefficients.
//  - The propagated solution (bx, bv) with N fixed steps: the error ratio between N and 2N steps is 2^p for order
//    p = 8. The coefficients' rounding to double breaks the quadrature conditions by ~1e-17, a global error of
//    ~2e-15 whatever the step (measured: the RKN 8(6)'s error stops falling at 1.9e-15 from 800 steps on), so the
//    ratio is taken where the errors are 1e-9 .. 1e-14 (RKN 8(6): 100 to 200 steps; DOP853: 200 to 400).
//  - The error estimates (ex, ev; DOP853 also ex3, ev3) over one step from pericentre: they are local errors of the
//    embedded solutions, O(h^(q+1)) for an embedded order q (RKN 8(6): q = 6; DOP853: 5 and 3), so halving h divides
//    them by 2^(q+1).
// Each tolerance on a measured order is +-0.4: a wrong coefficient drops an order by one or more (the quadrature
// conditions checked at compile time cannot catch a wrong entry of a that keeps its row sum).
#include "truth/nystrom_dop853.hpp"
#include "truth/nystrom_rkn86.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "support/truth_reference.hpp"

namespace {

using relmc::nystrom_method;
using truth_reference::quad;
using vec = std::array<quad, 2>;

vec kepler_acceleration(const vec& r)
{
    const quad r2 = r[0] * r[0] + r[1] * r[1];
    const quad ir3 = 1 / (r2 * truth_reference::sqrt(r2));
    return {-r[0] * ir3, -r[1] * ir3};
}

constexpr double ecc = 0.5;
const vec r0{quad(1.0 - ecc), 0};
const vec v0{0, truth_reference::sqrt(quad(1.0 + ecc) / quad(1.0 - ecc))};

struct step_result {
    vec x, v;             // new point
    vec ex, ev, ex3, ev3; // error estimates (position h^2 ex . F, velocity h ev . F)
};

step_result nystrom_step(const nystrom_method& M, const vec& x, const vec& v, quad h)
{
    std::array<vec, relmc::nystrom_max_evals> F{};
    F[0] = kepler_acceleration(x);
    for (std::size_t S = 1; S <= M.m; ++S) {
        vec xs;
        for (int j = 0; j < 2; ++j) {
            quad acc = 0;
            for (std::size_t k = 0; k < S; ++k) acc += quad(M.a[S][k]) * F[k][j];
            xs[j] = x[j] + h * (quad(M.c[S]) * v[j] + h * acc);
        }
        F[S] = kepler_acceleration(xs);
    }
    step_result out;
    for (int j = 0; j < 2; ++j) {
        quad ax = 0, av = 0;
        for (std::size_t k = 0; k <= M.m; ++k) {
            ax += quad(M.bx[k]) * F[k][j];
            av += quad(M.bv[k]) * F[k][j];
        }
        out.x[j] = x[j] + h * (v[j] + h * ax);
        out.v[j] = v[j] + h * av;
    }
    F[M.m + 1] = kepler_acceleration(out.x);
    for (int j = 0; j < 2; ++j) {
        quad ex = 0, ev = 0, ex3 = 0, ev3 = 0;
        for (std::size_t k = 0; k <= M.m + 1; ++k) {
            ex += quad(M.ex[k]) * F[k][j];
            ev += quad(M.ev[k]) * F[k][j];
            ex3 += quad(M.ex3[k]) * F[k][j];
            ev3 += quad(M.ev3[k]) * F[k][j];
        }
        out.ex[j] = h * h * ex;
        out.ev[j] = h * ev;
        out.ex3[j] = h * h * ex3;
        out.ev3[j] = h * ev3;
    }
    return out;
}

double norm(const vec& a, const vec& b)
{
    return std::hypot(static_cast<double>(a[0] - b[0]), static_cast<double>(a[1] - b[1]));
}
double norm(const vec& a)
{
    return norm(a, vec{0, 0});
}

// Position plus velocity error after one period in n steps.
double orbit_error(const nystrom_method& M, int n)
{
    const quad h = 2 * truth_reference::quad_pi / n; // the period itself, not its double rounding (4e-16 off)
    vec x = r0, v = v0;
    for (int i = 0; i < n; ++i) {
        const step_result s = nystrom_step(M, x, v, h);
        x = s.x;
        v = s.v;
    }
    return norm(x, r0) + norm(v, v0);
}

double observed_order(double coarse, double fine)
{
    return std::log2(coarse / fine);
}

void expect_global_order(const char* name, const nystrom_method& M, int n)
{
    const double e1 = orbit_error(M, n), e2 = orbit_error(M, 2 * n);
    const double p = observed_order(e1, e2);
    std::printf("%s: error after one orbit %.3e (%d steps), %.3e (%d steps): order %.2f\n", name, e1, n, e2, 2 * n, p);
    EXPECT_NEAR(p, M.order, 0.4) << name;
}

// Order of an error estimate: log2 of its size at h over its size at h / 2, minus one (local error h^(q+1)).
void expect_estimate_order(const char* name, const nystrom_method& M, double h, bool third_order_estimate, int q)
{
    const step_result a = nystrom_step(M, r0, v0, quad(h)), b = nystrom_step(M, r0, v0, quad(h / 2));
    const double ea = third_order_estimate ? norm(a.ex3) + norm(a.ev3) : norm(a.ex) + norm(a.ev);
    const double eb = third_order_estimate ? norm(b.ex3) + norm(b.ev3) : norm(b.ex) + norm(b.ev);
    const double p = observed_order(ea, eb) - 1.0;
    std::printf("%s: estimate %.3e (h = %.4f), %.3e (h / 2): embedded order %.2f\n", name, ea, h, eb, p);
    EXPECT_NEAR(p, q, 0.4) << name;
}

} // namespace

TEST(nystrom_methods, rkn86_is_of_order_8_with_a_6th_order_estimate)
{
    expect_global_order("rkn86", relmc::rkn86_method, 100);
    expect_estimate_order("rkn86 estimate", relmc::rkn86_method, 0.01, false, 6);
}

TEST(nystrom_methods, dop853_is_of_order_8_with_5th_and_3rd_order_estimates)
{
    expect_global_order("dop853", relmc::dop853_method, 200); // 100 -> 200: 7.5, still pre-asymptotic
    expect_estimate_order("dop853 5th-order estimate", relmc::dop853_method, 0.01, false, 5);
    expect_estimate_order("dop853 3rd-order estimate", relmc::dop853_method, 0.01, true, 3);
}
