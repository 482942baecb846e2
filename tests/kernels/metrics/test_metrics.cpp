// Tests of relmc/kernels/metrics/drift_metrics.hpp and error_metrics.hpp on series whose answers are known in closed
// form.
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/metrics/drift_metrics.hpp"
#include "relmc/kernels/metrics/error_metrics.hpp"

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
        d.push_back(
            {1e-6 + 2e-7 * tk / T + 1e-5 * std::sin(phase), -3e-7 * tk / T + 1e-5 * std::cos(phase), 5e-8 * tk / T});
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

namespace {

// Mean anomaly from the true anomaly in long double by the tangent half-angle relation (an independent route from
// elements_simd.hpp's atan2 form): tan(E/2) = sqrt((1 - e) / (1 + e)) tan(f/2), M = E - e sin E.
long double mean_anomaly_reference(long double f, long double e)
{
    const long double E =
        2.0L * std::atan2(std::sqrt(1.0L - e) * std::sin(f / 2.0L), std::sqrt(1.0L + e) * std::cos(f / 2.0L));
    return E - e * std::sin(E);
}

// x wrapped to within pi of `near`.
long double wrap_near(long double x, long double near)
{
    const long double tau = 2.0L * 3.14159265358979323846264338327950288L;
    return x - tau * std::nearbyint((x - near) / tau);
}

} // namespace

// element_differences_batch against the elements the states were built from: chief and deputy from known elements
// (cartesian_from_elements), the differences of raan, M + argp and M computed in long double from those elements.
// Cases cover a circular and an equatorial chief (the conventions argp = 0 and raan = 0 of elements_from_cartesian),
// e up to 0.7, angles near the 0 / 2 pi seam and 37 lanes (two full vector blocks and a padded one). Tolerance
// 2e-12 rad: the round trip elements -> Cartesian -> angles loses a few ulp of the 7e6 m state (~1e-16 relative,
// amplified by 1 / e in argp and M for the e = 1e-3 lanes), far below any drift the metrics resolve (the smallest
// rates of the studies are ~1e-9 rad/rev); a wrong branch or a swapped angle is off by O(1).
TEST(drift_metrics, element_differences_batch_matches_the_elements_they_come_from)
{
    const double mu = 3.986004418e14;
    const std::size_t n = 37;
    std::vector<double> chief(6 * n), rel(6 * n), prev(3 * n, 0.0), out(3 * n);
    std::vector<elements> C(n), D(n);
    for (std::size_t l = 0; l < n; ++l) {
        const double s = static_cast<double>(l);
        elements c{6.9e6 + 1e4 * s,
                   l % 5 == 0 ? 0.0 : 1e-3 + 0.02 * s,
                   l % 7 == 0 ? 0.0 : 0.1 + 0.07 * s,
                   std::fmod(6.2 + 0.37 * s, two_pi),
                   std::fmod(0.3 + 1.1 * s, two_pi),
                   std::fmod(6.25 + 0.9 * s, two_pi)};
        if (c.e > 0.7) c.e = 0.7;
        if (c.e == 0.0) c.argp = 0.0;
        if (c.i == 0.0) c.raan = 0.0;
        elements d = c;
        d.a += 300.0 - 20.0 * s;
        d.e = c.e == 0.0 ? 0.0 : c.e + 1e-5;
        d.i = c.i == 0.0 ? 0.0 : c.i + 2e-5;
        d.raan = c.i == 0.0 ? 0.0 : c.raan + 3e-5 * (s - 18.0);
        d.f = c.f + 1e-4;
        C[l] = c;
        D[l] = d;
        const state6 xc = cartesian_from_elements(c, mu);
        const state6 xd = cartesian_from_elements(d, mu);
        for (std::size_t j = 0; j < 6; ++j) {
            chief[j * n + l] = xc[static_cast<Eigen::Index>(j)];
            rel[j * n + l] = xd[static_cast<Eigen::Index>(j)] - xc[static_cast<Eigen::Index>(j)];
        }
    }
    element_differences_batch(mu, {chief, n}, {rel, n}, {prev, n}, {out, n});
    for (std::size_t l = 0; l < n; ++l) {
        const elements& c = C[l];
        const elements& d = D[l];
        const long double Mc = mean_anomaly_reference(c.f, c.e), Md = mean_anomaly_reference(d.f, d.e);
        const long double d_raan = wrap_near(static_cast<long double>(d.raan) - c.raan, 0.0L);
        const long double d_arglat = wrap_near((Md + d.argp) - (Mc + c.argp), 0.0L);
        const long double d_mean = wrap_near(Md - Mc, 0.0L);
        EXPECT_NEAR(out[l], static_cast<double>(d_raan), 2e-12) << "lane " << l;
        EXPECT_NEAR(out[n + l], static_cast<double>(d_arglat), 2e-12) << "lane " << l;
        EXPECT_NEAR(out[2 * n + l], static_cast<double>(d_mean), 2e-12) << "lane " << l;
    }
    // A lane's bits do not depend on its batch: lane 20 alone gives the same three values.
    std::vector<double> c1(6), r1(6), p1(3, 0.0), o1(3);
    for (std::size_t j = 0; j < 6; ++j) c1[j] = chief[j * n + 20], r1[j] = rel[j * n + 20];
    element_differences_batch(mu, {c1, 1}, {r1, 1}, {p1, 1}, {o1, 1});
    for (std::size_t q = 0; q < 3; ++q) EXPECT_EQ(o1[q], out[q * n + 20]) << "component " << q;
}
