// Tests of relmc/kernels/elements/j2_mean_rates.hpp: Hou et al. (2012) eqs (14)-(18) against the classical secular
// rates, the (16)+(17) -> (18) substitution, the analytic partial derivatives, and batch lanes against scalar calls.
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/elements/j2_mean_rates.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace relmc;

namespace {

const std::vector<elements> sample_orbits{
    {7.0e6, 0.001, 98.0 * deg, 0.3, 1.0, 2.0},
    {1.3156e7, 0.5, 45.0 * deg, 0.0, 30.0 * deg, 30.0 * deg},
    {1.3156e7, 0.5, 88.0 * deg, 0.0, 30.0 * deg, 30.0 * deg},
    {2.6e7, 0.74, 63.4 * deg, 1.0, 4.0, 5.5},
    {4.2e7, 0.0, 0.1 * deg, 0.0, 0.0, 1.2},
    {9.0e6, 0.3, 140.0 * deg, 2.0, 0.5, -0.7},
};

} // namespace

// Eqs (14), (15) in SI are the classical first-order secular rates (e.g. Vallado, Fundamentals of Astrodynamics,
// eqs 9-41, 9-42): Omega_dot = -3/2 n J2 (R/p)^2 cos i, omega_dot = 3/4 n J2 (R/p)^2 (5 cos^2 i - 1).
TEST(j2_mean_rates, node_and_perigee_rates_are_the_classical_secular_rates)
{
    for (const constants& c : {hou2012, egm2008}) {
        for (const elements& el : sample_orbits) {
            const j2_rates r = j2_mean_rates(c, el);
            const double n = std::sqrt(c.mu / (el.a * el.a * el.a));
            const double p = el.a * (1 - el.e * el.e);
            const double g = n * c.j2 * (c.r_e / p) * (c.r_e / p);
            const double ci = std::cos(el.i);
            // Different algebraic forms of the same expression: a few ulp of the rate.
            EXPECT_NEAR(r.raan_dot, -1.5 * g * ci, 1e-14 * g);
            EXPECT_NEAR(r.argp_dot, 0.75 * g * (5 * ci * ci - 1), 1e-14 * g);
            EXPECT_DOUBLE_EQ(r.argp_mean_dot, r.mean_anomaly_dot + r.argp_dot);
        }
    }
}

// Hou's (18) is (15) plus (16) with n_bar = (a - a_s)^-3/2 expanded to first order in a_s, a_s from (17).
// Evaluate (16) exactly at mean elements (a_bar, e, i) with the osculating a = a_bar + a_s of (17), and compare
// with our mean_anomaly_dot at the osculating a: they must differ by O(J2^2) only, i.e. the difference scales
// as J2^2 (ratio 16 when J2 is divided by 4) and stays below a few J2^2 n. A wrong substitution (e.g. a sign of
// the cos 2u term, or a missing (1 - e^2)^-3/2 cancellation) would leave an O(J2) difference with ratio 4.
TEST(j2_mean_rates, mean_anomaly_rate_with_eq17_substituted_is_first_order_consistent)
{
    for (const elements& el : sample_orbits) {
        double diff[2] = {0, 0};
        for (int k = 0; k < 2; ++k) {
            constants c = hou2012;
            if (k == 1) c.j2 /= 4;
            const double a_bar = el.a;
            const double as = j2_short_period_a(c, a_bar, el.e, el.i, el.f, el.argp);
            const double m16 = j2_mean_anomaly_rate_eq16(c, a_bar, el.e, el.i);
            j2_rate_args x = j2_rate_args_from_elements(el); // a_bar / r_bar and sin(phi_bar) at the mean elements
            x.a = a_bar + as;
            const double m18 = j2_mean_rates(c, x).mean_anomaly_dot;
            const double n = std::sqrt(c.mu / (a_bar * a_bar * a_bar));
            diff[k] = m18 - m16;
            // The remainder is (15/8) n (a_s/a)^2 from the expansion of (a - a_s)^-3/2 plus (a_s/a) times the J2
            // terms (K evaluated at a instead of a_bar, a_s/a vs a_s/a_bar): bounded by 3 n (a_s/a)^2 +
            // 5 (a_s/a) K (a/r)^3.
            const double k2 = 1.5 * c.j2 * n * (c.r_e / a_bar) * (c.r_e / a_bar) * std::pow(x.a_over_r, 3);
            const double sa = std::abs(as) / a_bar;
            EXPECT_LT(std::abs(diff[k]), 3 * n * sa * sa + 5 * sa * k2);
        }
        if (std::abs(diff[0]) > 1e-17) {
            const double ratio = diff[0] / diff[1];
            EXPECT_GT(ratio, 14.0) << "a = " << el.a << " e = " << el.e;
            EXPECT_LT(ratio, 18.0) << "a = " << el.a << " e = " << el.e;
        }
    }
}

// The simplification of (16)+(17): 3/2 a_s / a + (16)'s J2 term = K (a/r)^3 (1 - 3 sin^2 phi), checked as an
// algebraic identity at equal a (no J2^2 remainder when everything is evaluated at one a).
TEST(j2_mean_rates, simplified_mean_anomaly_rate_equals_expanded_eq16_eq17)
{
    for (const elements& el : sample_orbits) {
        const constants c = hou2012;
        const double as = j2_short_period_a(c, el.a, el.e, el.i, el.f, el.argp);
        const double n = std::sqrt(c.mu / (el.a * el.a * el.a));
        // (16) with n_bar ~ n (1 + 3/2 a_s / a)
        const double expanded = n * (1 + 1.5 * as / el.a) + (j2_mean_anomaly_rate_eq16(c, el.a, el.e, el.i) - n);
        const double simplified = j2_mean_rates(c, el).mean_anomaly_dot;
        const double k = 1.5 * c.j2 * n * (c.r_e / el.a) * (c.r_e / el.a);
        // Both are n + O(J2); their J2 parts must agree to the round-off of n: 1e-16 n / k < 1e-12.
        EXPECT_NEAR((simplified - expanded) / k, 0.0, 1e-11);
    }
}

// Analytic partials against central differences of j2_mean_rates in each of the five variables.
TEST(j2_mean_rates, partials_equal_finite_differences)
{
    for (const elements& el : sample_orbits) {
        const constants c = hou2012;
        const j2_rate_args x0 = j2_rate_args_from_elements(el);
        const mat35 P = j2_rate_partials(c, x0);
        const double steps[5] = {1.0, 1e-6, 1e-6, 1e-6, 1e-6};
        for (int j = 0; j < 5; ++j) {
            auto at = [&](double h) {
                j2_rate_args x = x0;
                double* v[5] = {&x.a, &x.e, &x.i, &x.a_over_r, &x.sin_phi};
                *v[j] += h;
                const j2_rates r = j2_mean_rates(c, x);
                return vec3(r.raan_dot, r.argp_mean_dot, r.mean_anomaly_dot);
            };
            const vec3 fd = (at(steps[j]) - at(-steps[j])) / (2 * steps[j]);
            for (int r = 0; r < 3; ++r) {
                // Round-off: ~1e-16 |rate| / h, with n ~ 1e-3 rad/s dominating rows 1, 2 (1e-13 / 1e-6 ~ 1e-13
                // absolute), taken 100 times; truncation h^2 |f'''| / 6 ~ 1e-12 relative, taken as 1e-8.
                const double tol = 1e-8 * std::abs(P(r, j)) + 1e-14 * std::abs(at(0.0)[r]) / steps[j];
                EXPECT_NEAR(fd[r], P(r, j), tol) << "row " << r << " column " << j;
            }
        }
    }
}

TEST(j2_mean_rates, args_from_cartesian_equal_args_from_elements)
{
    for (const elements& el : sample_orbits) {
        const j2_rate_args x = j2_rate_args_from_elements(el);
        const j2_rate_args y = j2_rate_args_from_cartesian(cartesian_from_elements(el, hou2012.mu), hou2012.mu);
        // Element round trip: ~1e-15 relative in a, a few 1e-16 in e, i, sin phi.
        EXPECT_NEAR(y.a, x.a, 1e-13 * x.a);
        EXPECT_NEAR(y.e, x.e, 1e-13);
        EXPECT_NEAR(y.i, x.i, 1e-13);
        EXPECT_NEAR(y.a_over_r, x.a_over_r, 1e-13 * x.a_over_r);
        EXPECT_NEAR(y.sin_phi, x.sin_phi, 1e-13);
    }
}
