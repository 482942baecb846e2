// Tests of relmc/kernels/models/lawden_periodic.hpp (Hou et al. 2012 eqs (4)-(12)): the periodic solution satisfies
// eq. (6), the fit and scaling round-trip, the rule (11) (sign corrected) gives Delta a = O(rho^2) under two-body
// motion while the transcribed sign gives O(rho), the rule equals the model's velocity at epoch, the model's
// error against two-body truth is second order in the separation, and batch lanes equal the linearized equations
// integrated numerically.
// GCC 12 reports -Wmaybe-uninitialized inside avx512fintrin.h (the _mm256_undefined_pd() pass-through operand of
// _mm512_extractf64x4_pd), a known false positive, wherever Eigen's AVX-512 packet code is inlined (as in
// kernels/src/forces/forces.cpp).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/elements/j2_linear_map.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/models/lawden_periodic.hpp"

#include "support/linearized_reference.hpp"
#include "support/model_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace relmc;

namespace {

const std::vector<elements> chiefs{
    {1.3156e7, 0.5, 45.0 * deg, 0.0, 30.0 * deg, 30.0 * deg},
    {7.0e6, 0.0, 98.0 * deg, 0.3, 0.0, 2.0},
    {1.3156e7, 0.1, 45.0 * deg, 0.2, 30.0 * deg, 130.0 * deg},
    {2.6e7, 0.8, 63.4 * deg, 1.0, 4.0, 5.5},
    {9.0e6, 0.3, 140.0 * deg, 2.0, 0.5, -0.7},
};

// Semi-major axis difference deputy - chief under two-body motion, from the deputy's exact osculating elements.
double delta_a(const constants& c, const elements& chief, const state6& rel_H)
{
    const state6 rv_C = cartesian_from_elements(chief, c.mu);
    const state6 rv_D = inertial_from_relative(rv_C, rel_H, lvlh_from_chief(rv_C), velocity_frame::rotating);
    return elements_from_cartesian(rv_D, c.mu).a - elements_from_cartesian(rv_C, c.mu).a;
}

state6 deputy(double rho)
{
    state6 s;
    s << 0.6 * rho, 0.5 * rho, 0.62 * rho, 0.0, 0.0, 3e-4 * rho;
    return s;
}

} // namespace

// Eq. (6) by central differences in f of the closed form (7): h = 1e-4 gives truncation h^2/12 |q''''| ~ 1e-8
// (frequencies up to 2 in f) and round-off 1e-16 / h^2 ~ 1e-8 for unit amplitudes; tolerance 1e-6.
TEST(lawden_periodic, solution_satisfies_eq6)
{
    const double h = 1e-4;
    for (double e : {0.0, 0.1, 0.5, 0.8, 0.95}) {
        const lawden_amplitudes k{1.0, 0.7, 0.8, -1.3};
        for (double f = -3.0; f <= 9.0; f += 0.5) {
            const state6 q0 = lawden_periodic_scaled(k, e, f);
            const state6 qp = lawden_periodic_scaled(k, e, f + h);
            const state6 qm = lawden_periodic_scaled(k, e, f - h);
            const state6 d1 = (qp - qm) / (2 * h);
            const state6 d2 = (qp - 2 * q0 + qm) / (h * h);
            // The rates of the closed form are the f-derivatives of its positions.
            for (int j = 0; j < 3; ++j) EXPECT_NEAR(d1[j], q0[j + 3], 1e-6) << "e = " << e << " f = " << f;
            EXPECT_NEAR(d2[0] - 2 * q0[4], 3 * q0[0] / (1 + e * std::cos(f)), 1e-6) << "e = " << e << " f = " << f;
            EXPECT_NEAR(d2[1] + 2 * q0[3], 0.0, 1e-6) << "e = " << e << " f = " << f;
            EXPECT_NEAR(d2[2] + q0[2], 0.0, 1e-6) << "e = " << e << " f = " << f;
        }
    }
}

// Fit the amplitudes to a point of a known solution and get the solution back.
TEST(lawden_periodic, fit_recovers_the_solution)
{
    for (double e : {0.0, 0.3, 0.8}) {
        const lawden_amplitudes k{2.5e-4, 1.1, 1.7e-4, -0.4};
        for (double f : {-2.0, 0.0, 0.9, 4.0}) {
            const lawden_amplitudes g = lawden_fit(e, f, lawden_periodic_scaled(k, e, f));
            EXPECT_NEAR(g.alpha, k.alpha, 1e-15);
            EXPECT_NEAR(g.beta, k.beta, 1e-15);
            EXPECT_NEAR(std::remainder(g.theta10 - k.theta10, two_pi), 0.0, 1e-12);
            EXPECT_NEAR(std::remainder(g.theta20 - k.theta20, two_pi), 0.0, 1e-12);
            const state6 a = lawden_periodic_scaled(k, e, f + 2.0);
            const state6 b = lawden_periodic_scaled(g, e, f + 2.0);
            EXPECT_LT((a - b).norm(), 1e-15);
        }
    }
}

// Scaling (10) both ways, and the scaled rate is the f-derivative of the scaled position: d(x/r)/df =
// (x_dot - r_dot x / r) / (r f_dot).
TEST(lawden_periodic, scaling_round_trip)
{
    for (const elements& ch : chiefs) {
        state6 rel;
        rel << 120.0, -340.0, 75.0, 0.3, -0.02, 0.05;
        const state6 q = lawden_scaled_from_lvlh(hou2012, ch, rel);
        const state6 back = lvlh_from_lawden_scaled(hou2012, ch, q);
        EXPECT_LT((back - rel).norm(), 1e-12 * rel.norm());
        const double p = ch.a * (1 - ch.e * ch.e);
        const double r = p / (1 + ch.e * std::cos(ch.f));
        EXPECT_NEAR(q[0], rel[0] / r, 1e-18);
    }
}

// Hou eq. (23) says Lawden's solution has Delta a = 0 to first order. Under exact two-body motion the deputy
// initialized by the rule must then have |Delta a| = O(rho^2): Delta a / rho^2 nearly constant from 1 m to 100 km
// (the ratio drifts by the third-order term ~ rho / r, a few per cent at 100 km).
TEST(lawden_periodic, rule_gives_second_order_semi_major_axis_difference)
{
    const constants c = hou2012;
    for (const elements& ch : chiefs) {
        const double ref = delta_a(c, ch, lawden_periodic_rule(c, ch, deputy(100.0), {})) / (100.0 * 100.0);
        ASSERT_GT(std::abs(ref), 0.0);
        for (double rho : {1.0, 10.0, 1e3, 1e4, 1e5}) {
            const double da = delta_a(c, ch, lawden_periodic_rule(c, ch, deputy(rho), {}));
            const double ratio = da / (rho * rho) / ref;
            std::printf("e = %.2f rho = %.0e m: Delta a = %.4e m, Delta a / rho^2 = %.5e 1/m (%.4f of rho = 100 m)\n",
                        ch.e, rho, da, da / (rho * rho), ratio);
            // 1 m: Delta a ~ 1e-7 m against the round-off of the exact a (1e7 m * 1e-16 * condition ~5, i.e.
            // ~5e-9 m): up to 5 % seen, 10 % allowed. 1e4 m: third order ~1e-2.
            // 1e5 m: third order up to 25 % at e = 0.8 (rho / r ~ 0.04 at the chief's radius 2.8e6 m).
            const double tol = rho <= 1.0 ? 0.10 : rho <= 1e4 ? 0.03 : 0.25;
            EXPECT_NEAR(ratio, 1.0, tol) << "e = " << ch.e << " rho = " << rho;
        }
    }
}

// Hou's statement under eq. (27): Lawden's solution substituted into eq. (23) gives Delta a = 0. Check it with
// the linear map of eq. (23) (inertial-difference velocity) for rule-initialized deputies: zero to round-off
// against the size of its terms (2 a^2/r^2 x ~ 1e3 m for x ~ 300 m).
TEST(lawden_periodic, rule_has_zero_linear_delta_a_of_eq23)
{
    for (const elements& ch : chiefs) {
        const state6 rel = lawden_periodic_rule(hou2012, ch, deputy(500.0), {});
        const vec3 w = lvlh_from_elements(ch, hou2012.mu).omega_HN_H;
        const state6 rel_w = convert_velocity(rel, velocity_frame::rotating, velocity_frame::inertial, w);
        const mat56 L = j2_linear_map(hou2012, ch);
        const double terms = (L.row(0).cwiseProduct(rel_w.transpose())).cwiseAbs().sum();
        EXPECT_LT(std::abs((L.row(0) * rel_w)(0)), 1e-13 * terms) << "e = " << ch.e;
    }
}

// The transcribed sign of the y term in the second line of (11) breaks the first-order condition: Delta a
// becomes proportional to rho (erratum 2), by orders of magnitude at rho = 1 km.
TEST(lawden_periodic, transcribed_eq11_sign_gives_first_order_drift)
{
    const constants c = hou2012;
    const elements ch = chiefs[0]; // e = 0.5, f = 30 deg: e sin f != 0
    const double rho = 1e3;
    const state6 good = lawden_periodic_rule(c, ch, deputy(rho), {});
    state6 bad = good;
    const double ec = ch.e * std::cos(ch.f), es = ch.e * std::sin(ch.f);
    const double coef = lawden_f_dot(c, ch) * es * (2 - ec) / ((4 + ec) * (1 + ec));
    bad[4] -= 2 * coef * good[1]; // flip the sign of the y term
    const double da_good = delta_a(c, ch, good);
    const double da_bad = delta_a(c, ch, bad);
    std::printf("rho = 1 km: Delta a = %.4e m (corrected), %.4e m (transcribed sign)\n", da_good, da_bad);
    EXPECT_GT(std::abs(da_bad), 1e3 * std::abs(da_good));
    // And it scales as rho.
    state6 bad10 = lawden_periodic_rule(c, ch, deputy(10 * rho), {});
    bad10[4] -= 2 * coef * bad10[1];
    EXPECT_NEAR(delta_a(c, ch, bad10) / da_bad, 10.0, 0.2);
}

// The rule sets the velocity of the periodic solution, so the model at t = 0 returns the rule's state.
TEST(lawden_periodic, rule_equals_model_velocity_at_epoch)
{
    for (const elements& ch : chiefs) {
        state6 in = deputy(500.0);
        in[3] = 0.7; // ignored by both
        in[4] = -0.1;
        const state6 ruled = lawden_periodic_rule(hou2012, ch, in, {});
        const state6 model = predict(lawden_periodic_model, hou2012, ch, in, 0.0);
        // Same formula through different algebra (eq. (9)+(10) vs (11)): round-off of |v| ~ 1 m/s.
        EXPECT_LT((model - ruled).norm(), 1e-12 * ruled.norm()) << "e = " << ch.e;
        EXPECT_EQ(ruled[0], in[0]);
        EXPECT_EQ(ruled[1], in[1]);
        EXPECT_EQ(ruled[2], in[2]);
        EXPECT_EQ(ruled[5], in[5]);
    }
}

// Against two-body truth over one orbit: for a rule-initialized deputy the model's position error is second
// order, max error / rho^2 the same at 100 m and 10 km within the third-order change (~ rho / r).
TEST(lawden_periodic, model_error_against_two_body_truth_is_second_order)
{
    const constants c = hou2012;
    for (const elements& ch : chiefs) {
        const state6 rv_C = cartesian_from_elements(ch, c.mu);
        const double T = two_pi / mean_motion(ch.a, c.mu);
        double ratio[2];
        int idx = 0;
        for (double rho : {100.0, 1e4}) {
            const state6 rel = lawden_periodic_rule(c, ch, deputy(rho), {});
            const state6 rv_D = inertial_from_relative(rv_C, rel, lvlh_from_chief(rv_C), velocity_frame::rotating);
            double worst = 0;
            for (int k = 1; k <= 40; ++k) {
                const double t = T * k / 40.0;
                const state6 cc = kepler_propagate(rv_C, c.mu, t);
                const state6 dd = kepler_propagate(rv_D, c.mu, t);
                const state6 truth = relative_from_inertial(cc, dd, lvlh_from_chief(cc), velocity_frame::rotating);
                worst = std::max(worst, (predict(lawden_periodic_model, c, ch, rel, t) - truth).head<3>().norm());
            }
            ratio[idx++] = worst / (rho * rho);
            std::printf("e = %.2f rho = %.0e m: max position error over one orbit %.3e m\n", ch.e, rho, worst);
        }
        EXPECT_NEAR(ratio[1] / ratio[0], 1.0, 0.05) << "e = " << ch.e;
        // Second order means the error is small compared with rho (a first-order defect would give ~rho).
        EXPECT_LT(ratio[0] * 100.0, 1e-2);
    }
}

// Batch lanes against an independent reference, the linearized equations integrated numerically
// (tests/support/linearized_reference.hpp): the rule's states are periodic (one revolution brings them back), and
// the model's batch predictions from them are the integrated motion. Chiefs e = 0 .. 0.8, separations ~100 m.
TEST(lawden_periodic, batch_lanes_equal_integrated_linear_motion)
{
    const constants c = hou2012;
    double worst_period = 0.0, worst_predict = 0.0;
    for (std::size_t n : {1u, 5u, 33u}) {
        std::vector<double> el(6 * n), rel(6 * n), out(6 * n);
        for (std::size_t k = 0; k < n; ++k) {
            const double t = static_cast<double>(k);
            elements ch = chiefs[k % chiefs.size()];
            ch.f += 0.37 * t;
            set_lane_elements({el, n}, k, ch);
            state6 s;
            s << 100 + t, -40 * t, 60 - t, 0.0, 0.0, 0.002 * t;
            set_lane6({rel, n}, k, s);
        }
        for (std::size_t k = 0; k < n; ++k)
            set_lane6(soa_view{rel, n}, k,
                      lawden_periodic_rule(c, lane_elements(soa_cview{el, n}, k), lane6(soa_cview{rel, n}, k), {}));
        const double t = 5432.1;
        predict_batch(lawden_periodic_model, c, soa_cview{el, n}, soa_cview{rel, n}, t, soa_view{out, n});
        for (std::size_t k = 0; k < n; ++k) {
            const elements ch = lane_elements(soa_cview{el, n}, k);
            const state6 r0 = lane6(soa_cview{rel, n}, k);
            const double nm = mean_motion(ch.a, c.mu);
            const double scale = r0.head<3>().norm() + r0.tail<3>().norm() / nm;
            // Periodic: one revolution of f (one orbital period) returns the state.
            const test::vec7 rev = test::integrate_linearized(c.mu, ch.a, ch.e, ch.f, r0, two_pi);
            const double dp = (rev.tail<6>() - r0).head<3>().norm() / scale;
            worst_period = std::max(worst_period, dp);
            EXPECT_LT(dp, 1e-11) << "lane " << k << " e " << ch.e;
            const state6 ref = test::linearized_reference(c.mu, ch.a, ch.e, ch.f, r0, t);
            const double dm = (lane6(soa_cview{out, n}, k) - ref).head<3>().norm() / scale;
            worst_predict = std::max(worst_predict, dm);
            EXPECT_LT(dm, 1e-11) << "lane " << k << " e " << ch.e;
        }
    }
    std::printf("batch lanes vs integrated linear equations: period closure %.3g, prediction %.3g of the motion\n",
                worst_period, worst_predict);
    // Measured 5.6e-13 and 1.1e-13: the reference's step error; 1e-11 bounds it. A rule off the periodic orbit by a
    // relative velocity error d would drift by ~3 pi d per revolution.
}

// A lane's bits do not depend on its position in a batch, the batch length or the batch form (support header).
TEST(lawden_periodic, lane_independent_of_batch_position_and_length)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    test::expect_lane_independent_of_batch(
        lawden_periodic_model, hou2012,
        [&](std::mt19937_64& rng) {
            return elements{6.8e6 + 3.0e7 * u(rng), 0.8 * u(rng), 1.0, 2.0, 3.0, two_pi * u(rng)};
        },
        1.0e3, 49);
}
