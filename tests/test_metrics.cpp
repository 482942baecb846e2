// Tests of relmc/kernels/drift_metrics.hpp and error_metrics.hpp on series whose answers are known in closed form.
#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/drift_metrics.hpp"
#include "relmc/kernels/error_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace relmc;

// A linear drift plus a periodic term of period T: the revolution average removes the periodic term exactly on a
// uniform grid of P points per revolution, so eq. (35) returns the linear rate to round-off.
TEST(drift_metrics, linear_drift_with_periodic_term_gives_exact_rate)
{
    const double T = 5400.0;
    const int P = 64, revs = 10;
    std::vector<double> t;
    std::vector<element_differences> d;
    std::vector<vec3> r;
    for (int k = 0; k <= P * revs; ++k) {
        const double tk = k * T / P;
        const double phase = two_pi * tk / T;
        t.push_back(tk);
        d.push_back({1e-6 + 2e-7 * tk / T + 1e-5 * std::sin(phase), -3e-7 * tk / T + 1e-5 * std::cos(phase),
                     5e-8 * tk / T});
        r.push_back(vec3(100.0 * std::cos(phase), 7.0 * tk / T + 200.0 * std::sin(phase), 0.0));
    }
    const drift_metrics m = compute_drift_metrics(t, d, r, T);
    EXPECT_EQ(m.revolutions, revs);
    // Tolerance: sums of 64 terms of size 1e-5 leave ~1e-20 of round-off, far below these bounds.
    EXPECT_NEAR(m.d_raan_rate, 2e-7, 1e-18);
    EXPECT_NEAR(m.d_arglat_rate, -3e-7, 1e-18);
    EXPECT_NEAR(m.d_mean_anomaly_rate, 5e-8, 1e-18);
    EXPECT_NEAR(m.along_track_rate, 7.0, 1e-11);
    // Revolution average of 1e-6 + 2e-7 (t/T) over [0, T) on the grid: 1e-6 + 2e-7 (P - 1) / (2 P).
    EXPECT_NEAR(m.d_raan_first, 1e-6 + 2e-7 * (P - 1) / (2.0 * P), 1e-18);
}

TEST(drift_metrics, element_differences_stay_continuous_across_two_pi)
{
    elements c{7e6, 0.01, 0.5, 6.28, 0.1, 0.2};
    elements dpt = c;
    dpt.raan = 0.01; // 6.28 + 0.0132 wrapped
    const element_differences x = element_difference(c, dpt, {0, 0, 0});
    EXPECT_NEAR(x.d_raan, 0.01 - 6.28 + two_pi, 1e-15);
    const element_differences y = element_difference(c, dpt, {6.0, 0, 0}); // previous value near 2 pi
    EXPECT_NEAR(y.d_raan, 0.01 - 6.28 + 2 * two_pi, 1e-14);
}

TEST(drift_metrics, short_grid_gives_nan_rates)
{
    std::vector<double> t{0.0, 100.0};
    std::vector<element_differences> d{{0, 0, 0}, {0, 0, 0}};
    std::vector<vec3> r{vec3::Zero(), vec3::Zero()};
    const drift_metrics m = compute_drift_metrics(t, d, r, 5400.0);
    EXPECT_EQ(m.revolutions, 0);
    EXPECT_TRUE(std::isnan(m.d_raan_rate));
}

TEST(error_metrics, summary_of_known_series)
{
    const std::vector<double> e{0.0, 3.0, 4.0};
    const error_summary s = summarize_errors(e);
    EXPECT_EQ(s.max, 4.0);
    EXPECT_EQ(s.final, 4.0);
    EXPECT_DOUBLE_EQ(s.rms, std::sqrt(25.0 / 3.0));
    const error_summary n = normalized(s, 2.0);
    EXPECT_EQ(n.max, 2.0);
    const std::vector<double> bad{1.0, std::nan("")};
    EXPECT_TRUE(std::isnan(summarize_errors(bad).max));
}
