// Tests of relmc/kernels/rules/energy_match.hpp: the deputy's two-body semi-major axis equals the chief's after the
// rule (Zhang et al. 2002 Example 1, 4th equation), for circular and elliptic chiefs.
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/models/cw.hpp"
#include "relmc/kernels/rules/energy_match.hpp"

#include "support/model_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace relmc;
using relmc::test::random_rel;

namespace {

// Deputy semi-major axis through the independent elements.hpp / lvlh.hpp route (vis-viva of the inertial state).
double deputy_a(const elements& chief, const state6& rel, double mu)
{
    const state6 rvC = cartesian_from_elements(chief, mu);
    const state6 rvD = inertial_from_relative(rvC, rel, lvlh_from_chief(rvC), velocity_frame::rotating);
    return elements_from_cartesian(rvD, mu).a;
}

} // namespace

TEST(energy_match, deputy_semi_major_axis_equals_chiefs)
{
    std::mt19937_64 rng(51);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0.0;
    for (double e : {0.0, 0.001, 0.1, 0.5, 0.8}) {
        for (int k = 0; k < 200; ++k) {
            const double a = (7.0e6 + 3.0e7 * u(rng)) / (1.0 - e); // perigee above 7000 km
            const elements chief{a, e, 3.0 * u(rng), two_pi * u(rng), two_pi * u(rng), two_pi * u(rng)};
            const double n = mean_motion(a, egm2008.mu);
            const double scale = std::pow(10.0, 5.0 * u(rng)); // 1 m .. 100 km
            const state6 rel = energy_match_rule(egm2008, chief, random_rel(rng, n, scale), {});
            const double aD = deputy_a(chief, rel, egm2008.mu);
            const double err = std::abs(aD - a) / a;
            worst = std::max(worst, err);
            // 1e-12: the elements route's vis-viva rounds to a few eps (2/r - v^2/mu cancels by ~1/2 for these
            // orbits), and the rule itself is cancellation-free.
            EXPECT_LT(err, 1e-12) << "e " << e << " scale " << scale;
        }
    }
    std::printf("energy_match: worst |a_D - a_C| / a_C = %.3g\n", worst);
}

// The root chosen is the one near the CW no-drift value: for a circular chief the two agree to O(n rho^2 / a)
// (first-order energy matching is vy = -2 n x); the other root is the retrograde one, ~ -2 orbital speed.
TEST(energy_match, root_is_the_one_near_cw_no_drift)
{
    std::mt19937_64 rng(52);
    const elements chief{7.0e6, 0.0, 1.0, 0.0, 0.0, 0.5};
    const double n = mean_motion(chief.a, egm2008.mu);
    for (double scale : {10.0, 1.0e3, 1.0e5}) {
        for (int k = 0; k < 20; ++k) {
            const state6 r0 = random_rel(rng, n, scale);
            const double vy_em = energy_match_rule(egm2008, chief, r0, {})[4];
            const double vy_cw = cw_no_drift_rule(egm2008, chief, r0, {})[4];
            const double rho = r0.head<3>().norm() + r0.tail<3>().norm() / n;
            // Second-order terms of vis-viva in rho / a: bounded by a few n rho^2 / a (5 with margin).
            EXPECT_LT(std::abs(vy_em - vy_cw), 5.0 * n * rho * rho / chief.a) << "scale " << scale;
        }
    }
}

TEST(energy_match, no_real_root_gives_nan)
{
    const elements chief{7.0e6, 0.0, 1.0, 0.0, 0.0, 0.5};
    state6 rel;
    rel << 0.0, 0.0, 0.0, 2.0e4, 0.0, 0.0; // 20 km/s radial: above escape whatever vy is
    EXPECT_TRUE(std::isnan(energy_match_rule(egm2008, chief, rel, {})[4]));
    rel << 0.0, 0.0, 0.0, 0.0, 0.0, 1.5e4; // 15 km/s normal
    EXPECT_TRUE(std::isnan(energy_match_rule(egm2008, chief, rel, {})[4]));
    // The other components are left as given.
    EXPECT_EQ(energy_match_rule(egm2008, chief, rel, {})[5], 1.5e4);
}
