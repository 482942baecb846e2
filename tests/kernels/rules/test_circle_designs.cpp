// Tests of relmc/kernels/rules/circle_designs.hpp: Zhang et al. (2002) Example 1 (zhang_circle) and the Hill design of
// Fig. 3 (hill_circle), at the paper's R0 = 7500 km and track radii 10, 150, 1000 km, mu of Zhang eq. (1).
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/models/zhang_exact.hpp"
#include "relmc/kernels/rules/circle_designs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace relmc;

namespace {

const elements chief7500{7.5e6, 0.0, 40.0 * deg, 20.0 * deg, 0.0, 0.0};

// Two-body propagation through the elements route (independent of the Zhang formulas).
state6 kepler_relative(const elements& chief, const state6& rel0, double t, double mu)
{
    const state6 rvC = cartesian_from_elements(chief, mu);
    const state6 rvD = inertial_from_relative(rvC, rel0, lvlh_from_chief(rvC));
    const state6 c1 = cartesian_from_elements(kepler_advance(chief, mu, t), mu);
    return relative_from_inertial(c1, kepler_propagate(rvD, mu, t), lvlh_from_chief(c1));
}

double deputy_a(const elements& chief, const state6& rel, double mu)
{
    const state6 rvC = cartesian_from_elements(chief, mu);
    return elements_from_cartesian(inertial_from_relative(rvC, rel, lvlh_from_chief(rvC)), mu).a;
}

struct drift_result {
    double per_orbit;  //!< [m] along-track drift per orbit over 10 orbits, as R0 times the along-track angle
    double period_err; //!< [-] (T_D - T_C) / T_C
    double track_dev;  //!< [-] max | sqrt(y^2 + z^2) - rho | / rho over the first orbit (Fig. 3 circle)
};

drift_result measure(const state6& rel0, double rho)
{
    const double mu = zhang2002.mu;
    const double T = two_pi / mean_motion(chief7500.a, mu);
    drift_result d{};
    const double aD = deputy_a(chief7500, rel0, mu);
    d.period_err = std::pow(aD / chief7500.a, 1.5) - 1.0;
    // y after 10 chief periods, by two-body Kepler propagation; cross-checked with zhang_exact.
    const state6 r10 = kepler_relative(chief7500, rel0, 10.0 * T, mu);
    const state6 z10 = predict(zhang_exact_model, zhang2002, chief7500, rel0, 10.0 * T);
    EXPECT_LT((r10 - z10).head<3>().norm(), 1e-9 * rho); // two independent exact propagations agree
    // Along-track angle seen from the Earth's centre (exact for any separation), times R0.
    const double phi0 = std::atan2(rel0[1], chief7500.a + rel0[0]);
    const double phi10 = std::atan2(r10[1], chief7500.a + r10[0]);
    d.per_orbit = chief7500.a * (phi10 - phi0) / 10.0;
    for (int k = 0; k <= 100; ++k) {
        const state6 r = predict(zhang_exact_model, zhang2002, chief7500, rel0, T * k / 100.0);
        d.track_dev = std::max(d.track_dev, std::abs(std::hypot(r[1], r[2]) - rho) / rho);
    }
    return d;
}

} // namespace

// The Newton solution satisfies the 4th equation of Example 1 to round-off, and x0 -> -rho/2 for small rho.
TEST(circle_designs, zhang_x0_solves_the_energy_equation)
{
    for (double s : {0.0, 1e-9, 1e-6, 1.0 / 750.0, 0.02, 2.0 / 15.0, 0.5, 1.0}) {
        const double u = zhang_circle_x0_scaled(s);
        ASSERT_TRUE(std::isfinite(u)) << s;
        // Residual in the paper's form (dimensionless, divided by mu / R0), in long double so the check does not
        // inherit the cancellation the kernel avoids: terms O(1) cancel to O(s).
        using ld = long double;
        const ld ul = u, sl = s;
        const ld q = std::sqrt((1 + ul) * (1 + ul) + sl * sl);
        const ld res = (1 + ul + sl) * (1 + ul + sl) + 1 - 2 / q;
        // The root in double is exact to half an ulp of u; the residual is then ~ |G'| ulp(u) ~ 4 eps |u|.
        EXPECT_LT(std::abs(static_cast<double>(res)), 8.0 * 2.2e-16 * std::max(std::abs(u), 1e-300) + 1e-300) << s;
        if (s > 0 && s < 1e-3) {
            EXPECT_NEAR(u / s, -0.5, 2.0 * s);
        }
    }
    EXPECT_TRUE(std::isnan(zhang_circle_x0_scaled(1.5))); // s > sqrt(2): no root
}

TEST(circle_designs, rules_set_the_designs)
{
    const double n = mean_motion(chief7500.a, zhang2002.mu);
    state6 junk;
    junk << 1, 2, 3, 4, 5, 6;
    const state6 z = zhang_circle_rule(zhang2002, chief7500, junk, {1.5e5});
    EXPECT_EQ(z[1], 0.0);
    EXPECT_EQ(z[2], 1.5e5);
    EXPECT_EQ(z[3], 0.0);
    EXPECT_EQ(z[5], 0.0);
    EXPECT_DOUBLE_EQ(z[4], n * 1.5e5);
    EXPECT_NEAR(z[0], -0.75e5, 0.02 * 0.75e5); // ~ -rho/2
    const state6 h = hill_circle_rule(zhang2002, chief7500, junk, {1.5e5});
    EXPECT_EQ(h[0], 0.75e5);
    EXPECT_EQ(h[1], 0.0);
    EXPECT_EQ(h[2], 1.5e5);
    EXPECT_EQ(h[3], 0.0);
    EXPECT_DOUBLE_EQ(h[4], -n * 1.5e5);
    EXPECT_EQ(h[5], 0.0);
}

// Zhang Fig. 3: the Example 1 design does not drift (deputy period = chief period), the Hill design does, the more
// the larger the track.
TEST(circle_designs, zhang_design_does_not_drift_hill_design_does)
{
    std::vector<double> hill_drift;
    for (double rho : {1.0e4, 1.5e5, 1.0e6}) {
        const drift_result z = measure(zhang_circle_rule(zhang2002, chief7500, state6::Zero(), {rho}), rho);
        const drift_result h = measure(hill_circle_rule(zhang2002, chief7500, state6::Zero(), {rho}), rho);
        std::printf("rho = %6.0f km: zhang_circle drift %+.3e m/orbit, period error %+.2e, track deviation %.3e rho\n"
                    "                hill_circle  drift %+.3e m/orbit, period error %+.2e, track deviation %.3e rho\n",
                    rho / 1e3, z.per_orbit, z.period_err, z.track_dev, h.per_orbit, h.period_err, h.track_dev);
        // Period equal to 1e-12 (the Newton root and the elements route are exact to a few eps).
        EXPECT_LT(std::abs(z.period_err), 1e-12);
        // A period error of 1e-12 would drift 1.5 * 2 pi R0 * 1e-12 = 7e-5 m per orbit; the Kepler route's own
        // round-off is ~1e-8 m. Bound: 1e-4 m per orbit.
        EXPECT_LT(std::abs(z.per_orbit), 1e-4);
        // A period error dT/T drifts the deputy by -2 pi R0 dT / (T + dT) per chief orbit on average; the
        // deputy's own equation of centre (e ~ rho / (2 R0)) adds a periodic part, small below ~150 km: 5 %.
        if (rho <= 1.5e5) {
            EXPECT_NEAR(h.per_orbit, -two_pi * chief7500.a * h.period_err / (1.0 + h.period_err),
                        0.05 * std::abs(h.per_orbit));
        }
        EXPECT_GT(std::abs(h.per_orbit), 1.0e3 * std::abs(z.per_orbit) + 1e-3);
        // Track (the printed deviations): Zhang's design keeps |(y, z)| = rho to the first-order geometric term
        // rho / R0 (measured 1.00, 1.00, 0.97 rho / R0 at 10, 150, 1000 km); Hill's departs 4.6x to 5.8x more.
        EXPECT_LT(z.track_dev, 1.1 * rho / chief7500.a);
        EXPECT_GT(h.track_dev, 3.0 * z.track_dev);
        hill_drift.push_back(std::abs(h.per_orbit));
    }
    EXPECT_LT(hill_drift[0], hill_drift[1]);
    EXPECT_LT(hill_drift[1], hill_drift[2]);
}
