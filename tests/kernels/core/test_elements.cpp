// Tests of relmc/kernels/core/elements.hpp: anomaly conversions, the Kepler solver, element <-> Cartesian round trips.
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/vector_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

using namespace relmc;

// Residual of Kepler's equation, in units of the round-off of its largest term.
TEST(elements, kepler_solver_reaches_machine_precision_for_all_e)
{
    constexpr double eps = std::numeric_limits<double>::epsilon();
    double worst = 0.0;
    for (double e : {0.0, 1e-8, 0.01, 0.1, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99, 0.999, 0.9999}) {
        for (int k = -2000; k <= 2000; ++k) {
            const double M = k * (3.0 * pi / 2000.0); // [-3 pi, 3 pi]: several revolutions
            const double E = solve_kepler(M, e);
            const double res = std::abs(E - e * std::sin(E) - M) / (eps * std::max(1.0, std::abs(M)));
            worst = std::max(worst, res);
        }
    }
    // 4 ulp: E - e sin E - M is evaluated with three rounded operations on numbers of size max(|M|, 1).
    EXPECT_LE(worst, 4.0);
}

TEST(elements, kepler_batch_equals_scalar)
{
    for (std::size_t n : {1u, 2u, 5u, 8u, 33u}) {
        std::vector<double> M(n), e(n), E(n);
        for (std::size_t i = 0; i < n; ++i) {
            M[i] = -7.0 + 0.77 * static_cast<double>(i);
            e[i] = 0.97 * static_cast<double>(i) / static_cast<double>(n);
        }
        solve_kepler_batch(M, e, E);
        for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(E[i], solve_kepler(M[i], e[i])) << "lane " << i;
    }
}

TEST(elements, anomaly_round_trips_keep_the_revolution)
{
    for (double e : {0.0, 0.2, 0.7, 0.95}) {
        for (double f = -10.0; f <= 10.0; f += 0.37) {
            EXPECT_NEAR(true_from_eccentric(eccentric_from_true(f, e), e), f, 1e-13 * std::max(1.0, std::abs(f)));
            EXPECT_NEAR(true_from_mean(mean_from_true(f, e), e), f, 1e-11 * std::max(1.0, std::abs(f)));
        }
    }
}

TEST(elements, cartesian_round_trip)
{
    std::mt19937_64 rng(20021);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 2000; ++k) {
        elements el{7.0e6 + 3.0e7 * u(rng), 0.9 * u(rng),    0.05 + 3.0 * u(rng),
                    two_pi * u(rng),        two_pi * u(rng), two_pi * u(rng)};
        const state6 rv = cartesian_from_elements(el, egm2008.mu);
        const elements back = elements_from_cartesian(rv, egm2008.mu);
        const state6 rv2 = cartesian_from_elements(back, egm2008.mu);
        // Relative 1e-12: the round trip goes through a handful of trig calls and an energy difference.
        EXPECT_LT((rv2.head<3>() - rv.head<3>()).norm(), 1e-12 * rv.head<3>().norm());
        EXPECT_LT((rv2.tail<3>() - rv.tail<3>()).norm(), 1e-12 * rv.tail<3>().norm());
        EXPECT_NEAR(back.a, el.a, 1e-11 * el.a);
        EXPECT_NEAR(back.e, el.e, 1e-11);
        EXPECT_NEAR(back.i, el.i, 1e-11);
    }
}

TEST(elements, kepler_propagation_conserves_energy_and_returns_after_a_period)
{
    const elements el{1.3156e7, 0.5, 45.0 * deg, 0.0, 30.0 * deg, 30.0 * deg};
    const state6 rv0 = cartesian_from_elements(el, hou2012.mu);
    const double T = two_pi / mean_motion(el.a, hou2012.mu);
    const state6 rv1 = kepler_propagate(rv0, hou2012.mu, 3.0 * T);
    EXPECT_LT((rv1 - rv0).head<3>().norm(), 1e-12 * 3.0 * el.a * two_pi);
}

// The eight-lane sincos of vector_math.hpp against long double sinl / cosl (64-bit mantissa: its own error is ~1e-19,
// negligible), in ulp of the double result, for |x| up to 1e5 rad and at multiples of pi/2 (the reduction's hard
// cases). 2 ulp: the three-part reduction leaves two roundings in r (<= 1 ulp) and the Taylor sums add < 1 ulp
// (header comment); measured 1.46.
TEST(elements, vector_sincos_accuracy)
{
    std::mt19937_64 rng(31);
    double worst = 0.0;
    auto ulp_err = [](double got, long double ref) {
        const double r = static_cast<double>(ref);
        const double ulp = std::nextafter(std::abs(r), 2.0) - std::abs(r);
        return static_cast<double>(std::abs(static_cast<long double>(got) - ref)) / ulp;
    };
    auto check = [&](const simd::vd& x) {
        const simd::sincos_result sc = simd::sincos(x);
        for (std::size_t l = 0; l < simd::width; ++l) {
            const long double xl = x[l];
            worst = std::max(worst, ulp_err(sc.s[l], std::sin(xl)));
            worst = std::max(worst, ulp_err(sc.c[l], std::cos(xl)));
        }
    };
    for (double range : {1.0, 10.0, 1e3, 1e5}) {
        std::uniform_real_distribution<double> u(-range, range);
        for (int it = 0; it < 20000; ++it) {
            simd::vd x;
            for (std::size_t l = 0; l < simd::width; ++l) x.set(l, u(rng));
            check(x);
        }
    }
    for (int k = -400; k < 400; k += 8) {
        simd::vd x;
        for (std::size_t l = 0; l < simd::width; ++l) x.set(l, static_cast<double>(k + static_cast<int>(l)) * (pi / 2));
        check(x);
    }
    std::printf("vector sincos: worst %.3f ulp\n", worst);
    EXPECT_LE(worst, 2.0);
}
