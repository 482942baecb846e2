// Tests of relmc/kernels/models/zhang_first_order.hpp: Zhang et al. (2002) Theorem 2, eq. (10).
//
// Derivation check of the printed (10) (done by hand, summarized here; the tests below check its consequences).
// Coplanar part of Theorem 1 in the paper's proof: with phi = theta - w t,
//   x + R0 = (r_theta / r0) [(x0 + R0) cos phi - y0 sin phi],   y = (r_theta / r0) [y0 cos phi + (x0 + R0) sin phi].
// To first order in e with omega_f = w:  phi = 2e [sin(wt + f0) - sin f0],  r_theta / r0 = 1 + e cos f0 - e cos(wt +
// f0). Hence x = x0 + A - A cos wt + B sin wt and y = y0 + C - C cos wt + D sin wt with
//   A = e (x0 + R0) cos f0 + 2 e y0 sin f0,    B = e (x0 + R0) sin f0 - 2 e y0 cos f0,
//   C = e y0 cos f0 - 2 e (x0 + R0) sin f0,    D = e y0 sin f0 + 2 e (x0 + R0) cos f0.
// Initial rates: vx0 = w B and vy0 = w D. (6c) to first order: e cos f0 = R0/r0 - 1, e sin f0 = rdot0 / (w R0). Then
//   A = vy0 / (2w) + 1.5 (rdot0 / (w R0)) y0 (+ O(e^2)),   C = -2 vx0 / w - 3 (R0 / r0 - 1) y0,   D = vy0 / w,
// which are exactly the coefficients of (10a)-(10b); (10c) is the z part of Theorem 1 with e Delta_i neglected.
// The printed initial conditions hold: x(0) = x0, y(0) = y0, z(0) = z0, and the sin terms give vx0, vy0, vz0.
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/models/cw.hpp"
#include "relmc/kernels/models/zhang_exact.hpp"
#include "relmc/kernels/models/zhang_first_order.hpp"

#include "support/model_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace relmc;
using relmc::test::random_rel;

TEST(zhang_first_order, initial_conditions_and_derivatives)
{
    const double R0 = 7.0e6;
    const double w = mean_motion(R0, egm2008.mu);
    std::mt19937_64 rng(31);
    for (int k = 0; k < 50; ++k) {
        const state6 rel0 = random_rel(rng, w, 1.0e5);
        const state6 at0 = zhang_first_order_propagate(egm2008.mu, R0, rel0, 0.0);
        // At t = 0, cos = 1 and sin = 0: the constant and cos terms cancel to round-off of their size (~|rho|).
        EXPECT_LT((at0 - rel0).head<3>().norm(), 1e-15 * 10.0 * rel0.head<3>().norm());
        EXPECT_LT((at0 - rel0).tail<3>().norm(), 1e-15 * 10.0 * rel0.tail<3>().norm());
        // Velocity output = d/dt of position output (central difference, h = 1 s: truncation (w h)^2 / 6 ~ 2e-7).
        for (double t : {300.0, 4000.0}) {
            const state6 p = zhang_first_order_propagate(egm2008.mu, R0, rel0, t + 1.0);
            const state6 m = zhang_first_order_propagate(egm2008.mu, R0, rel0, t - 1.0);
            const state6 c = zhang_first_order_propagate(egm2008.mu, R0, rel0, t);
            const double vscale = w * (rel0.head<3>().norm() + rel0.tail<3>().norm() / w);
            EXPECT_LT(((p - m).head<3>() / 2.0 - c.tail<3>()).norm(), 1e-6 * 10.0 * vscale);
        }
    }
}

// With y0 = 0 and vy0 = -2 w x0 (cw_no_drift), (10) and the CW solution (11) coincide term by term
// (x = x0 cos wt + (vx0/w) sin wt, y = y0 - 2 vx0/w + (2 vx0/w) cos wt - 2 x0 sin wt, same z).
TEST(zhang_first_order, equals_cw_for_no_drift_states_on_the_y0_zero_plane)
{
    const elements chief{7.5e6, 0.0, 1.0, 0.0, 0.0, 0.0};
    const double w = mean_motion(chief.a, zhang2002.mu);
    std::mt19937_64 rng(32);
    for (int k = 0; k < 50; ++k) {
        state6 rel0 = random_rel(rng, w, 1.0e4);
        rel0[1] = 0.0;
        rel0 = cw_no_drift_rule(zhang2002, chief, rel0, {});
        for (double t : {0.0, 1000.0, 7000.0, 50000.0}) {
            const state6 a = predict(zhang_first_order_model, zhang2002, chief, rel0, t);
            const state6 b = predict(cw_model, zhang2002, chief, rel0, t);
            // Round-off of terms of size |rho0| and |v0| / w: a few eps; CW's secular coefficient 6 w x0 + 3 vy0
            // cancels only to round-off (~eps 6 w |x0|), which the t factor carries.
            EXPECT_LT((a - b).head<3>().norm(), 1e-14 * 1.0e4 * (1.0 + w * t));
            EXPECT_LT((a - b).tail<3>().norm(), 1e-14 * w * 1.0e4);
        }
    }
}

// Energy-matched deputies (a = R0) of eccentricity e and relative inclination proportional to e: the error of (10)
// against the exact Theorem 1 solution must fall as e^2. Log-log slope of the max error over two orbits.
TEST(zhang_first_order, error_against_zhang_exact_is_order_e_squared)
{
    const double mu = egm2008.mu;
    const double R0 = 7.0e6;
    const elements chief{R0, 0.0, 50.0 * deg, 30.0 * deg, 0.0, 10.0 * deg};
    const state6 rvC = cartesian_from_elements(chief, mu);
    const lvlh_frame fr = lvlh_from_chief(rvC);
    const double T = two_pi / mean_motion(R0, mu);
    const double du = 0.01; // [rad] along-track phase offset (70 km), kept fixed as e -> 0
    std::vector<double> es{1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2}, errs;
    for (double e : es) {
        double worst = 0.0;
        for (double argp : {0.3, 1.9, 3.6, 5.2}) {
            const double u_d = chief.argp + chief.f + du;
            const elements dep{R0, e, chief.i + 0.5 * e, chief.raan + 0.7 * e, argp, u_d - argp};
            const state6 rel0 = relative_from_inertial(rvC, cartesian_from_elements(dep, mu), fr);
            for (int k = 0; k <= 40; ++k) {
                const double t = 2.0 * T * k / 40.0;
                const state6 ex = predict(zhang_exact_model, egm2008, chief, rel0, t);
                const state6 fo = predict(zhang_first_order_model, egm2008, chief, rel0, t);
                worst = std::max(worst, (ex - fo).head<3>().norm());
            }
        }
        errs.push_back(worst);
    }
    // Least-squares slope of log(err) against log(e).
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double m = static_cast<double>(es.size());
    for (std::size_t k = 0; k < es.size(); ++k) {
        const double lx = std::log(es[k]), ly = std::log(errs[k]);
        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
        std::printf("zhang_first_order: e = %.0e  max error over 2 orbits %.4g m  (= %.3g e^2 R0)\n", es[k], errs[k],
                    errs[k] / (es[k] * es[k] * R0));
    }
    const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    std::printf("zhang_first_order: log-log slope of the error against e: %.4f\n", slope);
    // O(e^2): slope 2; the band allows the O(e^3) terms at the largest e.
    EXPECT_GT(slope, 1.9);
    EXPECT_LT(slope, 2.1);
    // And the first-order terms are really gone: the error stays a modest multiple of e^2 R0 (an O(e) error would
    // give err / (e^2 R0) ~ 1 / e = 1e4 at the smallest e).
    for (std::size_t k = 0; k < es.size(); ++k) EXPECT_LT(errs[k] / (es[k] * es[k] * R0), 100.0);
}

TEST(zhang_first_order, batch_equals_scalar)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    test::expect_batch_equals_scalar(
        zhang_first_order_model, egm2008,
        [&](std::mt19937_64& rng) { return elements{6.8e6 + 3.0e7 * u(rng), 0.0, 1.0, 2.0, 3.0, 4.0}; }, 1.0e4, 2345.0,
        47);
}

// A lane's bits do not depend on its position in a batch, the batch length or the batch form (support header).
TEST(zhang_first_order, lane_independent_of_batch_position_and_length)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    test::expect_lane_independent_of_batch(
        zhang_first_order_model, egm2008,
        [&](std::mt19937_64& rng) { return elements{6.8e6 + 3.0e7 * u(rng), 0.0, 1.0, 2.0, 3.0, 4.0}; }, 1.0e4, 48);
}
