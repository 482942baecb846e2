// Tests of relmc/kernels/elements/roe.hpp: the quasi-nonsingular relative orbital elements and their LVLH maps.
//
// References: (1) the exact maps invert each other (round trip to rounding); (2) the linearized map T is the
// Jacobian of the exact map: central finite differences of lvlh_from_roe agree with T, and the exact map minus T roe
// shrinks as |roe|^2; (3) for a near-circular chief T equals D'Amico's closed form (D'Amico 2010, PhD thesis, the
// linear map with the rotating-frame velocity): x = a (da - dex cos u - dey sin u), y = a (dlambda + 2 dex sin u - 2
// dey cos u), z = a (dix sin u - diy cos u), vx = a n (dex sin u - dey cos u), vy = a n (-3/2 da + 2 dex cos u + 2 dey
// sin u), vz = a n (dix cos u + diy sin u), u the chief's argument of latitude.
#include "relmc/kernels/elements/roe.hpp"

#include "relmc/kernels/core/constants.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace relmc;

namespace {

const std::vector<elements> chiefs{
    {6.878e6, 0.001, 50.0 * deg, 0.4, 1.0, 0.3}, {7.2e6, 0.05, 98.0 * deg, 2.0, 0.5, 2.0},
    {9.8e6, 0.3, 28.5 * deg, -1.0, 2.0, 4.0},    {2.26e7, 0.7, 40.0 * deg, 0.5, -2.5, 1.0},
    {2.26e7, 0.7, 140.0 * deg, 3.0, 1.0, 3.0},
};

// A relative state of size rho m (and rho n m/s) with every component present.
state6 rel_of(double rho, double n)
{
    state6 x;
    x << 0.6 * rho, -0.8 * rho, 0.5 * rho, 0.3 * n * rho, -0.7 * n * rho, 0.4 * n * rho;
    return x;
}

} // namespace

// Exact maps: LVLH -> ROE -> LVLH returns the state. The rounding of the chief's and deputy's inertial states
// (ulp(7e6 m) ~ 1e-9 m) through two element conversions: measured <= 3e-8 m at 10 km, bound 1e-11 of the orbit radius.
TEST(roe, exact_maps_invert_each_other)
{
    for (const elements& c : chiefs) {
        const double n = mean_motion(c.a, egm2008.mu);
        for (double rho : {1.0, 100.0, 1e4, 1e5}) {
            const state6 x = rel_of(rho, n);
            const state6 back = lvlh_from_roe(egm2008.mu, c, roe_from_lvlh(egm2008.mu, c, x));
            EXPECT_LT((back - x).head<3>().norm(), 1e-11 * c.a) << "e " << c.e << " rho " << rho;
            EXPECT_LT((back - x).tail<3>().norm(), 1e-11 * c.a * n) << "e " << c.e << " rho " << rho;
        }
    }
}

// The linearized map is the Jacobian of the exact one: central differences (step 1e-6 in each ROE, truncation
// ~1e-12 relative, rounding ~1e-9 m / 1e-6 / a ~ 1e-10 relative) agree with T to 1e-7 of the column's norm.
TEST(roe, linear_map_is_the_jacobian_of_the_exact_map)
{
    for (const elements& c : chiefs) {
        const mat6 T = lvlh_from_roe_matrix(egm2008.mu, c);
        const double h = 1e-6;
        for (int j = 0; j < 6; ++j) {
            state6 dp = state6::Zero(), dm = state6::Zero();
            dp[j] = h;
            dm[j] = -h;
            const state6 fd = (lvlh_from_roe(egm2008.mu, c, dp) - lvlh_from_roe(egm2008.mu, c, dm)) / (2.0 * h);
            const double scale = T.col(j).norm();
            EXPECT_LT((fd - T.col(j)).norm(), 1e-7 * scale) << "e " << c.e << " column " << j;
        }
        // The inverse is the inverse.
        const mat6 Ti = roe_from_lvlh_matrix(egm2008.mu, c);
        EXPECT_LT((Ti * T - mat6::Identity()).norm(), 1e-9) << "e " << c.e;
    }
}

// The linearization error is second order: |exact(x) - T^-1 x| / |roe| ~ |roe|; dividing the separation by 10 must
// divide the relative error by 10 (measured ratios 9.9-10.1; bound 8-12), and at 100 m it is
// below 5e-4 of |roe| (measured 4e-6 .. 1.1e-4, the largest at e = 0.7 near perigee, where r is 0.37 a).
TEST(roe, linearization_error_is_second_order)
{
    for (const elements& c : chiefs) {
        const double n = mean_motion(c.a, egm2008.mu);
        const mat6 Ti = roe_from_lvlh_matrix(egm2008.mu, c);
        double prev = 0.0;
        for (double rho : {1e5, 1e4, 1e3, 1e2}) {
            const state6 x = rel_of(rho, n);
            const state6 exact = roe_from_lvlh(egm2008.mu, c, x);
            const double rel = (exact - Ti * x).norm() / exact.norm();
            if (prev > 0.0) {
                EXPECT_GT(prev / rel, 8.0) << "e " << c.e << " rho " << rho;
                EXPECT_LT(prev / rel, 12.0) << "e " << c.e << " rho " << rho;
            }
            prev = rel;
        }
        std::printf("e %.3f: linearization error at 100 m %.3g of |roe|\n", c.e, prev);
        EXPECT_LT(prev, 5e-4) << "e " << c.e;
    }
}

// Near-circular chief: T against D'Amico's closed form (header). Differences are O(e): at e = 1e-6 bounded by 1e-5 of
// a (per unit ROE) and a n.
TEST(roe, near_circular_linear_map_is_damicos_closed_form)
{
    for (double i : {30.0 * deg, 98.0 * deg}) {
        elements c{7.0e6, 1e-6, i, 0.7, 0.4, 1.9};
        const double a = c.a, n = mean_motion(a, egm2008.mu), u = c.argp + c.f;
        const double cu = std::cos(u), su = std::sin(u);
        mat6 D;
        D << a, 0, -a * cu, -a * su, 0, 0,                         //
            0, a, 2 * a * su, -2 * a * cu, 0, 0,                   //
            0, 0, 0, 0, a * su, -a * cu,                           //
            0, 0, a * n * su, -a * n * cu, 0, 0,                   //
            -1.5 * a * n, 0, 2 * a * n * cu, 2 * a * n * su, 0, 0, //
            0, 0, 0, 0, a * n * cu, a * n * su;
        const mat6 T = lvlh_from_roe_matrix(egm2008.mu, c);
        for (int r = 0; r < 6; ++r) {
            const double unit = r < 3 ? a : a * n;
            for (int k = 0; k < 6; ++k) EXPECT_NEAR(T(r, k), D(r, k), 1e-5 * unit) << "row " << r << " col " << k;
        }
    }
}
