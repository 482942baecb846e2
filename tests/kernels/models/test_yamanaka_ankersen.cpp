// Tests of relmc/kernels/models/yamanaka_ankersen.hpp: the Yamanaka-Ankersen (2002) solution of the Tschauner-Hempel /
// Lawden equations, in relmc's LVLH axes (x radial, y along-track, z normal).
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/models/cw.hpp"
#include "relmc/kernels/models/yamanaka_ankersen.hpp"

#include "support/linearized_reference.hpp"
#include "support/model_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace relmc;
using relmc::test::random_rel;

namespace {

// Size of a linear relative motion after time t: (|r0| + |v0| / n) (1 + 3 n t) (the secular growth of CW / YA).
double motion_scale(const state6& rel0, double n, double t)
{
    return (rel0.head<3>().norm() + rel0.tail<3>().norm() / n) * (1.0 + 3.0 * n * t);
}

} // namespace

// e = 0: YA reduces to CW (Zhang eq. (11)); YA's paper states it, and it follows from Phi at e = 0.
TEST(yamanaka_ankersen, equals_cw_for_circular_chief)
{
    std::mt19937_64 rng(41);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0.0;
    for (int k = 0; k < 200; ++k) {
        const elements chief{6.8e6 + 3.0e7 * u(rng), 0.0, 1.0, 2.0, 3.0, two_pi * u(rng)};
        const double n = mean_motion(chief.a, egm2008.mu);
        const state6 rel0 = random_rel(rng, n, 1.0e4);
        for (double t : {0.0, 100.0, 0.3 * two_pi / n, 2.0 * two_pi / n, 10.0 * two_pi / n}) {
            const state6 ya = predict(yamanaka_ankersen_model, egm2008, chief, rel0, t);
            const state6 cw = predict(cw_model, egm2008, chief, rel0, t);
            const double S = motion_scale(rel0, n, t);
            const double err = std::max((ya - cw).head<3>().norm() / S, (ya - cw).tail<3>().norm() / (n * S));
            worst = std::max(worst, err);
            // 1e-12 relative to the size of the motion: the two closed forms are algebraically equal at e = 0;
            // YA goes through Kepler's equation and the f0-dependent pseudo-initial values, ~100 roundings.
            EXPECT_LT(err, 1e-12) << "t " << t;
        }
    }
    std::printf("yamanaka_ankersen vs cw at e = 0: worst %.3g of the motion size\n", worst);
}

// Phi(f0) Phi^-1(f0) = I: at t = 0 the initial state comes back, for eccentricities up to 0.9.
TEST(yamanaka_ankersen, initial_state_is_reproduced)
{
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (double e : {0.0, 0.01, 0.1, 0.5, 0.9}) {
        for (int k = 0; k < 50; ++k) {
            const double a = 2.0e7;
            const double f0 = two_pi * u(rng) - pi;
            const double n = mean_motion(a, egm2008.mu);
            const state6 rel0 = random_rel(rng, n, 1.0e3);
            const state6 back = yamanaka_ankersen_propagate(egm2008.mu, a, e, f0, rel0, 0.0);
            const double S = motion_scale(rel0, n, 0.0);
            // Round-off grows as 1 / (1 - e^2)^2 through the inverse (tested 3e-14 at e = 0.9 in the derivation).
            const double tol = 1e-14 / std::pow(1.0 - e * e, 2);
            EXPECT_LT((back - rel0).head<3>().norm(), tol * S) << "e " << e;
            EXPECT_LT((back - rel0).tail<3>().norm(), tol * n * S / std::pow(1.0 - e, 2)) << "e " << e;
        }
    }
}

// The output satisfies the linearized equations of relative motion about an elliptic chief (rotating frame,
// omega = f_dot z):
//   x'' = 2 f_dot y' + f_ddot y + f_dot^2 x + 2 mu x / r^3
//   y'' = -2 f_dot x' - f_ddot x + f_dot^2 y - mu y / r^3
//   z'' = -mu z / r^3
// with r, f_dot = h / r^2, f_ddot = -2 h r_dot / r^3 of the two-body chief at t (elements.hpp kepler_advance).
TEST(yamanaka_ankersen, satisfies_linearized_equations_for_elliptic_chief)
{
    const double mu = egm2008.mu;
    std::mt19937_64 rng(43);
    double worst = 0.0;
    for (double e : {0.05, 0.3, 0.7}) {
        const elements chief{1.5e7, e, 1.0, 0.5, 0.2, 0.4};
        const double n = mean_motion(chief.a, mu);
        const double p = chief.a * (1.0 - e * e);
        const double h = std::sqrt(mu * p);
        for (int k = 0; k < 10; ++k) {
            const state6 rel0 = random_rel(rng, n, 1.0e3);
            for (double t : {0.0, 2000.0, 9000.0, 30000.0}) {
                const double dt = 2.0; // [s]
                const state6 m = predict(yamanaka_ankersen_model, egm2008, chief, rel0, t - dt);
                const state6 c = predict(yamanaka_ankersen_model, egm2008, chief, rel0, t);
                const state6 pl = predict(yamanaka_ankersen_model, egm2008, chief, rel0, t + dt);
                const state6 acc = (pl - 2.0 * c + m) / (dt * dt);
                const state6 vel = (pl - m) / (2.0 * dt);
                const double f = kepler_advance(chief, mu, t).f;
                const double r = p / (1.0 + e * std::cos(f));
                const double rdot = std::sqrt(mu / p) * e * std::sin(f);
                const double fd = h / (r * r);
                const double fdd = -2.0 * h * rdot / (r * r * r);
                const double g = mu / (r * r * r);
                const vec3 rhs{2.0 * fd * c[4] + fdd * c[1] + fd * fd * c[0] + 2.0 * g * c[0],
                               -2.0 * fd * c[3] - fdd * c[0] + fd * fd * c[1] - g * c[1], -g * c[2]};
                // Scale: the largest acceleration term, f_dot_max^2 times the motion size. Central differences:
                // truncation (f_dot_max dt)^2 / 12 ~ 1e-5 relative at e = 0.7; round-off 4 eps S / dt^2.
                const double fdmax = n * std::pow(1.0 + e, 2) / std::pow(1.0 - e * e, 1.5);
                const double S = motion_scale(rel0, n, t) * std::pow(1.0 + e, 2) / (1.0 - e);
                const double err = (acc.head<3>() - rhs).norm() / (fdmax * fdmax * S);
                worst = std::max(worst, err);
                EXPECT_LT(err, 1e-4) << "e " << e << " t " << t;
                // Velocity output is the derivative of the position output (same truncation).
                EXPECT_LT((vel.head<3>() - c.tail<3>()).norm(), 1e-4 * fdmax * S) << "e " << e << " t " << t;
            }
        }
    }
    std::printf("yamanaka_ankersen linearized-EOM residual: worst %.3g of f_dot_max^2 times the motion size\n", worst);
}

// Against nonlinear two-body motion (elements.hpp / lvlh.hpp route) the error of a linear model is second order in
// the separation: scale a fixed relative state by rho and fit the log-log slope.
TEST(yamanaka_ankersen, error_against_kepler_scales_as_rho_squared)
{
    const double mu = egm2008.mu;
    std::mt19937_64 rng(44);
    for (double e : {0.0, 0.3, 0.6}) {
        const elements chief{1.6e7, e, 0.9, 0.3, 1.1, 2.0};
        const double n = mean_motion(chief.a, mu);
        const double T = two_pi / n;
        const state6 rvC = cartesian_from_elements(chief, mu);
        const lvlh_frame fr = lvlh_from_chief(rvC);
        const state6 unit = random_rel(rng, n, 1.0);
        const state6 rvC1 = cartesian_from_elements(kepler_advance(chief, mu, T), mu);
        const lvlh_frame fr1 = lvlh_from_chief(rvC1);
        std::vector<double> rhos{10.0, 100.0, 1.0e3, 1.0e4}, errs;
        for (double rho : rhos) {
            const state6 rel0 = rho * unit;
            const state6 rvD = inertial_from_relative(rvC, rel0, fr);
            const state6 truth = relative_from_inertial(rvC1, kepler_propagate(rvD, mu, T), fr1);
            const state6 ya = predict(yamanaka_ankersen_model, egm2008, chief, rel0, T);
            errs.push_back((ya - truth).head<3>().norm());
        }
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        const double m = static_cast<double>(rhos.size());
        for (std::size_t k = 0; k < rhos.size(); ++k) {
            const double lx = std::log(rhos[k]), ly = std::log(errs[k]);
            sx += lx;
            sy += ly;
            sxx += lx * lx;
            sxy += lx * ly;
        }
        const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
        std::printf(
            "yamanaka_ankersen vs Kepler after 1 orbit, e = %.1f: errors %.3g %.3g %.3g %.3g m at rho = 10 m .. "
            "10 km, slope %.4f\n",
            e, errs[0], errs[1], errs[2], errs[3], slope);
        // Linearization error O(rho^2 / a); the smallest case is ~1e-4 m, far above the ~1e-8 m round-off of the
        // double reference, so the slope is clean: 2 within 0.05.
        EXPECT_NEAR(slope, 2.0, 0.05) << "e " << e;
    }
}

// The state transition matrix and the propagation against an independent reference: the linearized equations of
// relative motion integrated numerically (tests/support/linearized_reference.hpp, extrapolated RK4 in the true
// anomaly), column by column for the STM and for random states for the propagation, at e = 0, 0.4 and 0.8 over up to
// 3.5 orbits.
TEST(yamanaka_ankersen, stm_and_propagate_equal_numerical_integration)
{
    std::mt19937_64 rng(45);
    const double a = 1.2e7;
    const double n = mean_motion(a, egm2008.mu);
    const double T = two_pi / n;
    constexpr int steps = 16000; // per revolution of f
    double worst = 0.0;
    for (double e : {0.0, 0.4, 0.8}) {
        const double f0 = 1.3;
        for (double t : {0.0, 0.37 * T, 3.5 * T}) {
            const mat6 stm = yamanaka_ankersen_stm(egm2008.mu, a, e, f0, t);
            // Columns: unit initial states, 1 m in position, n * 1 m in velocity (so every column has motion ~1 m).
            for (int j = 0; j < 6; ++j) {
                state6 u = state6::Zero();
                u[j] = j < 3 ? 1.0 : n;
                const state6 ref = test::linearized_reference(egm2008.mu, a, e, f0, u, t, steps);
                const double scale = motion_scale(u, n, t);
                const double err =
                    std::max((stm * u - ref).head<3>().norm() / scale, (stm * u - ref).tail<3>().norm() / (n * scale));
                worst = std::max(worst, err);
                EXPECT_LT(err, 1e-10) << "e " << e << " t " << t << " column " << j;
            }
            for (int k = 0; k < 3; ++k) {
                const state6 rel0 = random_rel(rng, n, 1.0e3);
                const state6 ref = test::linearized_reference(egm2008.mu, a, e, f0, rel0, t, steps);
                const state6 got = yamanaka_ankersen_propagate(egm2008.mu, a, e, f0, rel0, t);
                const double scale = motion_scale(rel0, n, t);
                EXPECT_LT((got - ref).head<3>().norm() / scale, 1e-10) << "e " << e << " t " << t;
                EXPECT_LT((got - ref).tail<3>().norm() / (n * scale), 1e-10) << "e " << e << " t " << t;
            }
        }
    }
    // Measured 1.8e-11 (worst at e = 0.8, 3.5 orbits): two independent computations agreeing to that bound both
    // errors; with 8000 steps the reference alone is off by 3e-10 there. A wrong term of YA would be off by O(e).
    std::printf("yamanaka_ankersen vs integrated linear equations: worst %.3g of the motion size\n", worst);
}

TEST(yamanaka_ankersen, batch_equals_scalar)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    test::expect_batch_equals_scalar(
        yamanaka_ankersen_model, egm2008,
        [&](std::mt19937_64& rng) {
            return elements{6.8e6 + 3.0e7 * u(rng), 0.9 * u(rng), 1.0, 2.0, 3.0, two_pi * u(rng)};
        },
        1.0e3, 7654.0, 46);
}

// A lane's bits do not depend on its position in a batch, the batch length or the batch form (support header).
TEST(yamanaka_ankersen, lane_independent_of_batch_position_and_length)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    test::expect_lane_independent_of_batch(
        yamanaka_ankersen_model, egm2008,
        [&](std::mt19937_64& rng) {
            return elements{6.8e6 + 3.0e7 * u(rng), 0.9 * u(rng), 1.0, 2.0, 3.0, two_pi * u(rng)};
        },
        1.0e3, 47);
}
