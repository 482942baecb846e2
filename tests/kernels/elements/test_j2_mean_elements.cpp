// Tests of relmc/kernels/elements/j2_mean_elements.hpp: the first-order Brouwer-Lyddane map (Schaub & Junkins, Appendix
// F).
//
// References, none of them the code under test:
//  - the round trip osculating -> mean -> osculating is the identity to O(J2^2): checked by its size and by its
//    scaling (J2 / 4 must shrink it 16 times; an O(J2) error in one of the two directions would shrink it 4 times);
//  - J2 truth (tests/support/truth_reference.hpp: a long-double Gragg-Bulirsch-Stoer integration of the textbook J2
//    acceleration, independent of relmc's force kernels): the mean a, e, i of a propagated orbit are constant and the
//    mean angles move at the classical secular rates, up to O(J2^2), while the osculating ones oscillate by O(J2);
//  - Hou eq. (17) (j2_short_period_a, an independent transcription of the same short-period term of a).
#include "relmc/kernels/elements/j2_mean_elements.hpp"

#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/j2_mean_rates.hpp"
#include "support/j2_model_cases.hpp"
#include "support/line_fit.hpp"
#include "support/truth_reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace relmc;

namespace {

const std::vector<test::orbit_case>& orbits = test::j2_chiefs;

double wrap(double x)
{
    return std::remainder(x, two_pi);
}

// Largest element difference of a round trip, in units of a for a and of radians for e, i and the angles on the
// regular combinations (e cos w, e sin w; the argument of latitude M + w; i; Omega).
double round_trip_error(const constants& c, const elements& osc)
{
    const elements back = osculating_from_mean(c, mean_from_osculating(c, osc));
    const double lambda0 = mean_from_true(osc.f, osc.e) + osc.argp;
    const double lambda1 = mean_from_true(back.f, back.e) + back.argp;
    const double errs[] = {
        std::abs(back.a - osc.a) / osc.a,
        std::abs(back.e * std::cos(back.argp) - osc.e * std::cos(osc.argp)),
        std::abs(back.e * std::sin(back.argp) - osc.e * std::sin(osc.argp)),
        std::abs(back.i - osc.i),
        std::abs(wrap(back.raan - osc.raan)),
        std::abs(wrap(lambda1 - lambda0)),
    };
    return *std::max_element(std::begin(errs), std::end(errs));
}

} // namespace

// Round trip: each direction is the first-order map, so the composition differs from the identity by O(J2^2).
// Measured over the 4 study orbits and 200 random LEO orbits (i 5..175 deg, e < 0.7): max error 17.8 J2^2 (egm2008;
// at i = 173 deg, where the long-period terms' cos^4 i / (1 - 5 cos^2 i) and di's 1 / tan i are largest) and a ratio
// J2 / (J2/4) of 15.96-16.05: second order. Bound 30 J2^2 (J2^2 = 1.17e-6); an O(J2) error would be ~1e-3.
TEST(j2_mean_elements, round_trip_is_identity_to_second_order_in_j2)
{
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<elements> cases;
    for (const auto& o : orbits) cases.push_back(o.el);
    for (int k = 0; k < 200; ++k) {
        elements el;
        el.e = 0.7 * u(rng);
        el.a = (6.378e6 + 4.0e5 + 1.5e6 * u(rng)) / (1.0 - el.e);
        el.i = (5.0 + 170.0 * u(rng)) * deg;
        if (std::abs(std::cos(el.i) * std::cos(el.i) - 0.2) < 0.05) continue; // critical inclination +- ~3 deg
        el.raan = two_pi * u(rng);
        el.argp = two_pi * u(rng);
        el.f = two_pi * u(rng);
        cases.push_back(el);
    }
    const double j2sq = egm2008.j2 * egm2008.j2;
    double worst = 0.0, min_ratio = 1e9, max_ratio = 0.0;
    for (const elements& el : cases) {
        constants quarter = egm2008;
        quarter.j2 /= 4.0;
        const double e1 = round_trip_error(egm2008, el);
        const double e4 = round_trip_error(quarter, el);
        worst = std::max(worst, e1);
        EXPECT_LT(e1, 30.0 * j2sq) << "a " << el.a << " e " << el.e << " i " << el.i / deg;
        if (e1 > 1e-3 * j2sq) { // ratios of errors near rounding level mean nothing
            min_ratio = std::min(min_ratio, e1 / e4);
            max_ratio = std::max(max_ratio, e1 / e4);
        }
    }
    std::printf("round trip: max error %.3g = %.3g J2^2, ratio J2/(J2/4) in [%.2f, %.2f]\n", worst, worst / j2sq,
                min_ratio, max_ratio);
    EXPECT_GT(min_ratio, 12.0);
    EXPECT_LT(max_ratio, 20.0);
}

// The semi-major axis term agrees with Hou eq. (17) (a_s at mean elements, j2_mean_rates.hpp): both are Brouwer's
// short-period a; equal to O(J2^2) because Hou's factor 1/a and this map's a gamma2 are taken at mean a.
TEST(j2_mean_elements, semi_major_axis_term_matches_hou_eq17)
{
    for (const auto& o : orbits) {
        const elements osc = osculating_from_mean(egm2008, o.el);
        const double as = j2_short_period_a(egm2008, o.el.a, o.el.e, o.el.i, o.el.f, o.el.argp);
        EXPECT_NEAR(osc.a - o.el.a, as, 1e-12 * o.el.a) << o.name;
    }
}

using test::fit_line;
using test::line_fit;

// Mean elements along a J2 orbit: constant a, e, i and angles linear in time at the secular rates, to O(J2^2).
// Truth: 3 orbits, 240 outputs, long-double GBS (truth_reference.hpp, rounding ~1e-15 of the state).
// Measured (printed; egm2008, the four study orbits): mean a spread (max - min) / a 1.0-5.2 J2^2 against 800-2400 J2^2
// for the osculating a; mean e and i spreads <= 1.5 J2^2; the fitted rates of raan, M + omega and M differ from
// j2_secular_rates_of by <= 2.0 J2^2 n (M: e dM <= 0.6 J2^2) (the first-order theory leaves the J2^2 secular terms
// out), while J2's first-order rates are ~1e3 J2^2 n; residuals about the fitted lines <= 2 J2^2 rad. Bounds: 8 J2^2
// (spreads), 5 J2^2 n (rates), 5 J2^2 (residuals). Without the e eta^2 / (1 + eta) term of M + omega + Omega (header
// comment) the M + omega residual was 130 J2^2 at e = 0.3: this test fails on it.
TEST(j2_mean_elements, mean_elements_are_secular_under_j2_truth)
{
    using namespace truth_reference;
    const constants c = egm2008;
    force_model fm;
    fm.j2 = true;
    const double j2sq = c.j2 * c.j2;
    for (const auto& o : orbits) {
        // Start from the osculating state whose mean elements are o.el.
        const elements osc0 = osculating_from_mean(c, o.el);
        const state6 rv0 = cartesian_from_elements(osc0, c.mu);
        const double n = mean_motion(o.el.a, c.mu);
        const double T = two_pi / n;
        std::vector<double> t;
        for (int k = 0; k <= 240; ++k) t.push_back(3.0 * T * k / 240.0);
        const reference_trajectory ref = reference_integrate(c, fm, rv0, state6::Zero(), t, 2);

        const elements m0 = mean_from_osculating(c, elements_from_cartesian(ref.chief_N[0], c.mu));
        const j2_secular_rates rates = j2_secular_rates_of(c, m0);
        double a_lo = 1e300, a_hi = -1e300, ao_lo = 1e300, ao_hi = -1e300;
        double e_lo = 1e300, e_hi = -1e300, i_lo = 1e300, i_hi = -1e300;
        // Angles unwrapped relative to their values at t = 0.
        std::vector<double> raan, lambda, M;
        const double lambda0 = mean_from_true(m0.f, m0.e) + m0.argp, M0 = mean_from_true(m0.f, m0.e);
        for (std::size_t k = 0; k < t.size(); ++k) {
            const elements osc = elements_from_cartesian(ref.chief_N[k], c.mu);
            const elements m = mean_from_osculating(c, osc);
            a_lo = std::min(a_lo, m.a);
            a_hi = std::max(a_hi, m.a);
            ao_lo = std::min(ao_lo, osc.a);
            ao_hi = std::max(ao_hi, osc.a);
            e_lo = std::min(e_lo, m.e);
            e_hi = std::max(e_hi, m.e);
            i_lo = std::min(i_lo, m.i);
            i_hi = std::max(i_hi, m.i);
            const double lam_rate = rates.mean_anomaly_dot + rates.argp_dot;
            raan.push_back(rates.raan_dot * t[k] + wrap(m.raan - m0.raan - rates.raan_dot * t[k]));
            lambda.push_back(lam_rate * t[k] + wrap(mean_from_true(m.f, m.e) + m.argp - lambda0 - lam_rate * t[k]));
            M.push_back(rates.mean_anomaly_dot * t[k] +
                        wrap(mean_from_true(m.f, m.e) - M0 - rates.mean_anomaly_dot * t[k]));
        }
        const line_fit f_raan = fit_line(t, raan), f_lambda = fit_line(t, lambda), f_M = fit_line(t, M);
        const double a_spread = (a_hi - a_lo) / o.el.a, ao_spread = (ao_hi - ao_lo) / o.el.a;
        const double u = j2sq * n; // rate unit
        const double d_raan = std::abs(f_raan.slope - rates.raan_dot) / u;
        const double d_lambda = std::abs(f_lambda.slope - rates.mean_anomaly_dot - rates.argp_dot) / u;
        const double d_M = std::abs(f_M.slope - rates.mean_anomaly_dot) / u;
        std::printf("%-14s spreads: a %.3g J2^2 (osculating %.3g), e %.3g, i %.3g; rate errors raan %.3g, lambda %.3g,"
                    " M %.3g J2^2 n (J2 rates: %.3g J2^2 n); residuals %.3g %.3g %.3g J2^2\n",
                    o.name, a_spread / j2sq, ao_spread / j2sq, (e_hi - e_lo) / j2sq, (i_hi - i_lo) / j2sq, d_raan,
                    d_lambda, d_M, std::abs(rates.raan_dot) / u, f_raan.max_residual / j2sq,
                    f_lambda.max_residual / j2sq, f_M.max_residual / j2sq);
        EXPECT_LT(a_spread, 8.0 * j2sq) << o.name;
        EXPECT_GT(ao_spread, 300.0 * j2sq) << o.name;
        EXPECT_LT(e_hi - e_lo, 8.0 * j2sq) << o.name;
        EXPECT_LT(i_hi - i_lo, 8.0 * j2sq) << o.name;
        EXPECT_LT(d_raan, 5.0) << o.name;
        EXPECT_LT(d_lambda, 5.0) << o.name;
        EXPECT_LT(f_raan.max_residual, 5.0 * j2sq) << o.name;
        EXPECT_LT(f_lambda.max_residual, 5.0 * j2sq) << o.name;
        // M alone (and omega alone) carry Brouwer's 1 / e terms, so their O(J2^2) remainder is O(J2^2 / e): bounded
        // as e dM, where the perigee is defined (e >= 0.01).
        if (o.el.e >= 0.01) {
            EXPECT_LT(o.el.e * d_M, 5.0) << o.name;
            EXPECT_LT(o.el.e * f_M.max_residual, 5.0 * j2sq) << o.name;
        }
    }
}
