// Tests of relmc/engine/truth/truth.hpp: two-body truth against Kepler propagation of both spacecraft, J2 secular
// rates, the Moon's term, batch lanes against the per-sample path, impact flagging.
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

using namespace relmc;

#include "support/line_fit.hpp"
#include "support/truth_reference.hpp"

using namespace truth_reference;

// Two-body truth against quad-precision Kepler propagation (docs/targets.md section 2, e = 0 .. 0.7, 1 m .. 100 km, up
// to 50 orbits): tests/engine/truth/test_truth_accuracy.cpp.

// ---- J2: secular node and perigee rates ------------------------------------------------------------------------

namespace {
double unwrap(double x, double prev)
{
    return x + two_pi * std::nearbyint((prev - x) / two_pi);
}

} // namespace

// Hou eqs (14)-(15) (classical first-order secular rates, e.g. Vallado eqs 9-41, 9-39):
//   dOmega/dt = -3/2 n J2 (R_E/p)^2 cos i,   domega/dt = 3/4 n J2 (R_E/p)^2 (5 cos^2 i - 1).
// Truth with J2 over 20 orbits; osculating elements of the chief at 64 points per orbit are averaged over each
// revolution (removing the short-period terms to O(J2^2)) and the rate is the least-squares slope of the 20
// revolution means. The formula is evaluated with the run-averaged a, e, i (mean elements to O(J2)); first-order
// theory and that O(J2) element offset leave ~1e-3 relative disagreement, so 1% is the test's tolerance.
// Tolerances carry the integrator they were calibrated for (truth_tolerances_for); a propagator refuses options whose
// integrator was changed afterwards (the default options hold the RKN 8(6)'s, 3e4 times CVODE's), and accepts
// tolerances set by hand (no calibration recorded) for any integrator.
TEST(truth, options_with_another_integrators_tolerances_are_refused)
{
    const force_model fm = classic_forces(true, true, false);
    for (const truth_integrator i : all_truth_integrators) {
        EXPECT_EQ(truth_tolerances_for(i, 1e-9).calibrated_for, i);
        EXPECT_NO_THROW(truth_propagator(egm2008, fm, truth_options_for(1e-9, i))) << to_string(i);
        truth_options o = truth_options_for(1e-9, i);
        apply_tolerance_overrides(o, 1e-11, 0.0);
        EXPECT_NO_THROW(truth_propagator(egm2008, fm, o)) << to_string(i) << " with an rtol override";
    }
    truth_options trap;
    trap.integrator = truth_integrator::cvode;
    EXPECT_THROW(truth_propagator(egm2008, fm, trap), std::invalid_argument);
    trap.tol.calibrated_for.reset(); // tolerances set by hand
    EXPECT_NO_THROW(truth_propagator(egm2008, fm, trap));
    truth_options fallback = truth_options_for(1e-9, truth_integrator::rkn86);
    fallback.cvode_tol = truth_tolerances_for(truth_integrator::dop853, 1e-9);
    EXPECT_THROW(truth_propagator(egm2008, fm, fallback), std::invalid_argument);
}

TEST(truth, j2_reproduces_secular_node_and_perigee_rates)
{
    const force_model fm = classic_forces(true, true, false);
    for (double inc_deg : {28.5, 50.0, 98.0}) {
        const elements chief0{8.0e6, 0.1, inc_deg * deg, 0.3, 0.7, 0.2};
        const double T = two_pi / mean_motion(chief0.a, egm2008.mu);
        constexpr int per_rev = 64, revs = 20;
        const std::vector<double> t = grid(revs * T, revs * per_rev);
        state6 rel0;
        rel0 << 100.0, 0.0, 50.0, 0.0, -0.2, 0.0;
        const truth_trajectory tr = truth_propagate(egm2008, fm, chief0, rel0, t);
        ASSERT_EQ(tr.status, truth_status::ok);
        std::vector<double> tm, Om, om;
        double a_sum = 0, e_sum = 0, i_sum = 0, raan_prev = 0, argp_prev = 0;
        for (int r = 0; r < revs; ++r) {
            double so = 0, sw = 0;
            for (int k = 0; k < per_rev; ++k) {
                const auto idx = static_cast<std::size_t>(r * per_rev + k);
                const elements el = elements_from_cartesian(tr.chief_N[idx], egm2008.mu);
                const double O = idx == 0 ? el.raan : unwrap(el.raan, raan_prev);
                const double w = idx == 0 ? el.argp : unwrap(el.argp, argp_prev);
                raan_prev = O;
                argp_prev = w;
                so += O;
                sw += w;
                a_sum += el.a;
                e_sum += el.e;
                i_sum += el.i;
            }
            tm.push_back((r + 0.5) * T);
            Om.push_back(so / per_rev);
            om.push_back(sw / per_rev);
        }
        const double N = revs * per_rev;
        const double a = a_sum / N, e = e_sum / N, i = i_sum / N;
        const double n = mean_motion(a, egm2008.mu), p = a * (1 - e * e);
        const double k = n * egm2008.j2 * std::pow(egm2008.r_e / p, 2);
        const double dOmega = -1.5 * k * std::cos(i);
        const double domega = 0.75 * k * (5 * std::cos(i) * std::cos(i) - 1);
        const double fit_O = test::fit_line(tm, Om).slope, fit_w = test::fit_line(tm, om).slope;
        std::printf("i = %5.1f deg: dOmega/dt fit %.6e formula %.6e (rel %.2e); domega/dt fit %.6e formula %.6e "
                    "(rel %.2e)\n",
                    inc_deg, fit_O, dOmega, fit_O / dOmega - 1, fit_w, domega, fit_w / domega - 1);
        EXPECT_NEAR(fit_O / dOmega, 1.0, 0.01) << "i = " << inc_deg;
        EXPECT_NEAR(fit_w / domega, 1.0, 0.01) << "i = " << inc_deg;
    }
}

// ---- Moon term inside the truth -------------------------------------------------------------------------------

namespace {
using ld = long double;
using ldv = std::array<ld, 3>;
// Direct textbook accelerations in long double: two-body plus the Moon as direct minus indirect term.
ldv accel_ref(const ldv& r, const ldv& rM, ld mu, ld muM, bool moon)
{
    const ld rn = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    ldv a;
    for (int j = 0; j < 3; ++j) a[j] = -mu * r[j] / (rn * rn * rn);
    if (moon) {
        const ldv s{rM[0] - r[0], rM[1] - r[1], rM[2] - r[2]};
        const ld sn = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        const ld mn = std::sqrt(rM[0] * rM[0] + rM[1] * rM[1] + rM[2] * rM[2]);
        for (int j = 0; j < 3; ++j) a[j] += muM * (s[j] / (sn * sn * sn) - rM[j] / (mn * mn * mn));
    }
    return a;
}
// Classical RK4 of one spacecraft in long double, fixed step h.
std::array<ld, 6> rk4_ref(std::array<ld, 6> y, double t_end, double h, const moon_model& m, bool moon)
{
    auto f = [&](double t, const std::array<ld, 6>& s) {
        const vec3 rM = moon_position(m, egm2008.mu, t);
        const ldv a = accel_ref({s[0], s[1], s[2]}, {rM[0], rM[1], rM[2]}, egm2008.mu, m.mu, moon);
        return std::array<ld, 6>{s[3], s[4], s[5], a[0], a[1], a[2]};
    };
    const int steps = static_cast<int>(std::lround(t_end / h));
    for (int k = 0; k < steps; ++k) {
        const double t = k * h;
        std::array<ld, 6> k1 = f(t, y), y2, y3, y4;
        for (int j = 0; j < 6; ++j) y2[j] = y[j] + 0.5L * h * k1[j];
        const auto k2 = f(t + 0.5 * h, y2);
        for (int j = 0; j < 6; ++j) y3[j] = y[j] + 0.5L * h * k2[j];
        const auto k3 = f(t + 0.5 * h, y3);
        for (int j = 0; j < 6; ++j) y4[j] = y[j] + h * k3[j];
        const auto k4 = f(t + h, y4);
        for (int j = 0; j < 6; ++j) y[j] += h / 6.0L * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    return y;
}
} // namespace

// The lunar perturbation of the chief and of the relative motion over one LEO orbit equals that of an independent
// long-double RK4 integration of both spacecraft with the direct-minus-indirect formula (forces.hpp's Battin/Encke
// forms are not used by the reference). Perturbation = (with Moon) - (without); its RK4 error (h = 2 s, global
// ~(n h)^4 ~ 1e-11 relative of the orbit) is far below the effect: chief ~10 m, relative ~1e-3 m at 1 km.
TEST(truth, moon_perturbation_matches_independent_integration)
{
    moon_model m;
    m.inclination = 0.3;
    m.phase = 0.8;
    force_model with = classic_forces(true, false, true, m), without = classic_forces(true, false, false, m);
    const elements chief0{6.9e6, 0.01, 51.6 * deg, 0.2, 0.4, 0.1};
    const double T = two_pi / mean_motion(chief0.a, egm2008.mu);
    const std::vector<double> t{0.0, T};
    state6 rel0;
    rel0 << 1000.0, 0.0, 0.0, 0.0, -2.0, 0.0;
    const truth_trajectory a = truth_propagate(egm2008, with, chief0, rel0, t);
    const truth_trajectory b = truth_propagate(egm2008, without, chief0, rel0, t);
    ASSERT_EQ(a.status, truth_status::ok);
    ASSERT_EQ(b.status, truth_status::ok);
    const state6 c0 = a.chief_N[0], d0 = a.chief_N[0] + a.rel_N[0];
    std::array<ld, 6> yc, yd;
    for (int j = 0; j < 6; ++j) {
        yc[j] = c0[j];
        yd[j] = ld(c0[j]) + ld(a.rel_N[0][j]);
    }
    (void)d0;
    const double h = T / std::round(T / 2.0);
    const auto cw = rk4_ref(yc, T, h, m, true), cn = rk4_ref(yc, T, h, m, false);
    const auto dw = rk4_ref(yd, T, h, m, true), dn = rk4_ref(yd, T, h, m, false);
    vec3 dchief_ref, drel_ref;
    for (int j = 0; j < 3; ++j) {
        dchief_ref[j] = double(cw[j] - cn[j]);
        drel_ref[j] = double((dw[j] - cw[j]) - (dn[j] - cn[j]));
    }
    const vec3 dchief = (a.chief_N[1] - b.chief_N[1]).head<3>();
    const vec3 drel = (a.rel_N[1] - b.rel_N[1]).head<3>();
    std::printf("Moon effect after one orbit: chief %.4e m (ref %.4e, rel diff %.2e), relative %.4e m (ref %.4e, "
                "rel diff %.2e)\n",
                dchief.norm(), dchief_ref.norm(), (dchief - dchief_ref).norm() / dchief_ref.norm(), drel.norm(),
                drel_ref.norm(), (drel - drel_ref).norm() / drel_ref.norm());
    EXPECT_LT((dchief - dchief_ref).norm(), 1e-6 * dchief_ref.norm());
    EXPECT_LT((drel - drel_ref).norm(), 1e-3 * drel_ref.norm());
}

// ---- batch lanes against the per-sample path ------------------------------------------------------------------

namespace {
// n samples with different chiefs (a 7000-7450 km, e up to 0.07, perigee >= 6900 km, various planes) and
// separations 1 m .. 100 km.
void sample_set(std::size_t n, std::vector<double>& el, std::vector<double>& rel)
{
    el.assign(6 * n, 0.0);
    rel.assign(6 * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const double u = static_cast<double>(i);
        const double a = 7.0e6 + 1.5e5 * std::fmod(u * 0.37, 3.0);
        const double e = std::min(0.1 * std::fmod(u * 0.61, 3.0), 1.0 - 6.9e6 / a); // perigee >= 6900 km
        const elements c{a, e, (20.0 + 7.0 * u) * deg, 0.1 * u, 0.3 + 0.2 * u, 0.5 * u};
        set_lane_elements({el, n}, i, c);
        const double sep = std::pow(10.0, static_cast<double>(i % 6));
        const double nn = mean_motion(c.a, egm2008.mu);
        state6 r;
        r << 0.5 * sep, 0.3 * sep, 0.8 * sep, 0.1 * nn * sep, -nn * sep, 0.2 * nn * sep;
        set_lane6({rel, n}, i, r);
    }
}
} // namespace

// docs/targets.md section 2: a sample's result does not depend on the batch it was integrated in. Each lane of batches
// B = 1, 2, 5, 8, 33 (J2 + Moon, 3 orbits of the first chief; 33 lanes fill two 16-slot chunks and part of a third)
// is compared with the same sample integrated alone. The Runge-Kutta-Nystrom methods give every lane its own steps
// through the same vector code (truth_nystrom.hpp): the bits must be identical. CVODE shares one step sequence over a
// batch: its lanes must agree within the accuracy target, 1e-9 of the separation (both runs are within it of the exact
// solution, tests/engine/truth/test_truth_accuracy.cpp), chiefs within 1e-10 of the radius (a chief error of that
// relative size turns the relative motion by at most ~1e-10 rad, a tenth of the target; measured up to 4e-11).
TEST(truth, batch_lanes_equal_per_sample_path)
{
    force_model fm = classic_forces(true, true, true);
    fm.moon_params.inclination = 0.2;
    const std::vector<double> t = grid(3 * 5830.0, 30);
    for (truth_integrator integ : {truth_integrator::rkn86, truth_integrator::dop853, truth_integrator::cvode}) {
        truth_propagator prop(egm2008, fm, truth_options_for(default_truth_accuracy, integ));
        const bool bitwise = integ != truth_integrator::cvode;
        for (std::size_t n : {1, 2, 5, 8, 33}) {
            std::vector<double> el, rel;
            sample_set(n, el, rel);
            truth_batch_result rb, rs;
            prop.propagate({el, n}, {rel, n}, t, rb, truth_mode::batch);
            prop.propagate({el, n}, {rel, n}, t, rs, truth_mode::per_sample);
            double worst = 0.0;
            for (std::size_t i = 0; i < n; ++i) {
                ASSERT_EQ(rb.status[i], truth_status::ok);
                ASSERT_EQ(rs.status[i], truth_status::ok);
                double rho_max = 0.0, err = 0.0, chief_err = 0.0;
                for (std::size_t k = 0; k < t.size(); ++k) {
                    const state6 b = rb.lane(rb.rel_H, k, i), s = rs.lane(rs.rel_H, k, i);
                    rho_max = std::max(rho_max, s.head<3>().norm());
                    err = std::max(err, (b - s).head<3>().norm());
                    const state6 cb = rb.lane(rb.chief_N, k, i), cs = rs.lane(rs.chief_N, k, i);
                    chief_err = std::max(chief_err, (cb - cs).head<3>().norm() / cs.head<3>().norm());
                    if (bitwise) {
                        for (int j = 0; j < 6; ++j) {
                            ASSERT_EQ(b[j], s[j]) << "n = " << n << " lane " << i << " k " << k;
                            ASSERT_EQ(cb[j], cs[j]) << "n = " << n << " lane " << i << " k " << k;
                        }
                    }
                }
                worst = std::max(worst, err / rho_max);
                EXPECT_LT(err, default_truth_accuracy * rho_max) << "n = " << n << " lane " << i;
                EXPECT_LT(chief_err, 0.1 * default_truth_accuracy) << "n = " << n << " lane " << i;
            }
            std::printf("%s B = %2zu: worst batch vs per-sample |d rho| / max|rho| = %.2e; steps batch %ld, "
                        "per-sample %ld\n",
                        std::string(to_string(integ)).c_str(), n, worst, rb.stats.steps, rs.stats.steps);
        }
    }
}

// Lanes whose chiefs have different periods each get their own orbit grid (output_grid): 3 periods of the lane's
// chief, 31 outputs, in one batch of 19 lanes (two 16-slot chunks). Each lane is compared with the same sample
// integrated alone on its own grid. DOP853: a lane's steps are its own and it ends at its own last time, so the bits
// must be identical, and the result records each lane's own times. CVODE integrates the batch on the union of the
// grids and picks each lane's outputs from it: within the accuracy target of the lane alone, as in
// batch_lanes_equal_per_sample_path.
TEST(truth, lanes_on_their_own_grids_equal_each_alone)
{
    force_model fm = classic_forces(true, true, true);
    fm.moon_params.inclination = 0.2;
    const std::size_t n = 19, m = 31; // grid(T, 30): 31 times from 0 to T
    std::vector<double> el, rel;
    sample_set(n, el, rel);
    std::vector<std::vector<double>> own(n);
    std::vector<double> times;
    for (std::size_t i = 0; i < n; ++i) {
        own[i] = grid(3 * two_pi / mean_motion(soa_cview{el, n}.at(0, i), egm2008.mu), 30);
        times.insert(times.end(), own[i].begin(), own[i].end());
    }
    ASSERT_NE(own[0].back(), own[1].back()) << "the test needs lanes with different periods";
    for (truth_integrator integ : {truth_integrator::rkn86, truth_integrator::dop853, truth_integrator::cvode}) {
        SCOPED_TRACE(std::string(to_string(integ)));
        truth_propagator prop(egm2008, fm, truth_options_for(default_truth_accuracy, integ));
        truth_batch_result rb;
        prop.propagate({el, n}, {rel, n}, output_grid{times, m}, rb);
        ASSERT_EQ(rb.m, m);
        for (std::size_t i = 0; i < n; ++i) {
            std::vector<double> el1(6), rel1(6);
            set_lane6({el1, 1}, 0, lane6(soa_cview{el, n}, i));
            set_lane6({rel1, 1}, 0, lane6(soa_cview{rel, n}, i));
            truth_batch_result rs;
            prop.propagate({el1, 1}, {rel1, 1}, own[i], rs);
            ASSERT_EQ(rb.status[i], truth_status::ok) << "lane " << i;
            ASSERT_EQ(rs.status[0], truth_status::ok) << "lane " << i;
            EXPECT_EQ(rb.t_stop[i], own[i].back()) << "lane " << i;
            const std::span<const double> tb = rb.times_of(i);
            ASSERT_TRUE(std::equal(tb.begin(), tb.end(), own[i].begin(), own[i].end())) << "lane " << i;
            double rho_max = 0.0, err = 0.0;
            for (std::size_t k = 0; k < m; ++k) {
                const state6 b = rb.lane(rb.rel_H, k, i), s = rs.lane(rs.rel_H, k, 0);
                rho_max = std::max(rho_max, s.head<3>().norm());
                err = std::max(err, (b - s).head<3>().norm());
                if (integ != truth_integrator::cvode) {
                    for (int j = 0; j < 6; ++j) ASSERT_EQ(b[j], s[j]) << "lane " << i << " k " << k;
                    const state6 cb = rb.lane(rb.chief_N, k, i), cs = rs.lane(rs.chief_N, k, 0);
                    for (int j = 0; j < 6; ++j) ASSERT_EQ(cb[j], cs[j]) << "lane " << i << " k " << k;
                }
            }
            EXPECT_LT(err, default_truth_accuracy * rho_max) << "lane " << i;
        }
    }
}

// ---- faults ----------------------------------------------------------------------------------------------------

// An impacting chief, an impacting deputy and a non-finite input in one batch are flagged; the other lanes equal
// their results in a batch without the bad lanes (within the batch tolerance) and are ok. The chief's impact time
// is checked against two-body Kepler timing: r = p / (1 + e cos f) = R_E at f_imp, t = (M(2 pi - f_imp) - M(pi)) / n
// from apogee; both integrators place the root to ~1e-10 s (CVODE by its root finding on its interpolant, the DOP853
// by an Illinois search on the step length, truth_dop853.hpp), and the states are accurate to ~1e-9 m / 8 km/s.
namespace {
void check_impacts_and_invalid_lanes(truth_integrator integ)
{
    SCOPED_TRACE(std::string(to_string(integ)));
    const force_model fm = classic_forces(true, false, false);
    truth_propagator prop(egm2008, fm, truth_options_for(default_truth_accuracy, integ));
    const std::size_t n = 7;
    std::vector<double> el, rel;
    sample_set(n, el, rel);
    // Lane 2: chief from apogee of an orbit with perigee 6000 km.
    const elements bad_chief{0.5 * (6.0e6 + 8.0e6), 2.0e6 / 14.0e6, 0.5, 0.1, 0.2, pi};
    set_lane_elements({el, n}, 2, bad_chief);
    state6 above;
    above << 100.0, 0.0, 0.0, 0.0, 0.0, 0.0; // deputy 100 m above: the chief reaches the surface first
    set_lane6({rel, n}, 2, above);
    // Lane 4: circular chief at 7000 km; deputy 620 km below it, co-rotating with the frame: it starts at the
    // apogee of an orbit that dips below the surface.
    set_lane_elements({el, n}, 4, elements{7.0e6, 0.0, 0.7, 0.0, 0.0, 0.0});
    state6 dive;
    dive << -6.2e5, 0.0, 0.0, 0.0, 0.0, 0.0;
    set_lane6({rel, n}, 4, dive);
    // Lane 5: not a number.
    rel[5] = std::numeric_limits<double>::quiet_NaN();
    const std::vector<double> t = grid(2 * 5830.0, 40);
    truth_batch_result r;
    prop.propagate({el, n}, {rel, n}, t, r);
    EXPECT_EQ(r.status[2], truth_status::impact);
    EXPECT_EQ(r.status[4], truth_status::impact);
    EXPECT_EQ(r.status[5], truth_status::invalid_input);
    for (std::size_t i : {0, 1, 3, 6}) EXPECT_EQ(r.status[i], truth_status::ok) << i;

    const double e = bad_chief.e, p = bad_chief.a * (1 - e * e);
    const double f_imp = std::acos((p / egm2008.r_e - 1) / e);
    const double t_imp =
        (mean_from_true(two_pi - f_imp, e) - mean_from_true(pi, e)) / mean_motion(bad_chief.a, egm2008.mu);
    std::printf("chief impact at %.6f s (Kepler %.6f s), deputy impact at %.3f s\n", r.t_stop[2], t_imp, r.t_stop[4]);
    EXPECT_NEAR(r.t_stop[2], t_imp, 1e-3);
    EXPECT_GT(r.t_stop[4], 0.0);
    EXPECT_LT(r.t_stop[4], t.back());
    // Outputs before the impact are finite and above the surface; after it NaN.
    for (std::size_t k = 0; k < t.size(); ++k) {
        const state6 c = r.lane(r.chief_N, k, 2);
        if (t[k] <= r.t_stop[2]) {
            EXPECT_GE(c.head<3>().norm(), egm2008.r_e * (1 - 1e-12));
        } else {
            EXPECT_TRUE(std::isnan(c[0]));
        }
        EXPECT_TRUE(std::isnan(r.lane(r.rel_H, k, 5)[0]));
    }
    // The deputy reached the surface at its t_stop: |r_C + rho| = R_E there (per-sample run with t_stop in the grid).
    {
        std::vector<double> el4(el.begin(), el.end()), rel4(rel.begin(), rel.end());
        std::vector<double> e1(6), r1(6);
        for (std::size_t j = 0; j < 6; ++j) {
            e1[j] = el[j * n + 4];
            r1[j] = rel[j * n + 4];
        }
        truth_batch_result one;
        const std::vector<double> t1{0.0, r.t_stop[4]};
        prop.propagate({e1, 1}, {r1, 1}, t1, one);
        // The two runs take different steps, so they place the root to their integration error: the DOP853's
        // ~1e-9 of the 620 km separation, ~6e-4 m, over a radial speed of ~100 m/s is ~1e-5 s. Either this run ends
        // at t_stop above the surface by at most that (|r_D| - R_E < 1e-3 m), or it finds its own impact within 1e-5 s.
        if (one.status[0] == truth_status::ok) {
            const vec3 rD = (one.lane(one.chief_N, 1, 0) + one.lane(one.rel_N, 1, 0)).head<3>();
            EXPECT_NEAR(rD.norm(), egm2008.r_e, 1e-3);
        } else {
            EXPECT_EQ(one.status[0], truth_status::impact);
            EXPECT_NEAR(one.t_stop[0], r.t_stop[4], 1e-5);
            std::printf("per-sample deputy impact at %.9f s, batch %.9f s\n", one.t_stop[0], r.t_stop[4]);
        }
    }
    // Neighbours: same as a batch of the good lanes only.
    const std::vector<std::size_t> good{0, 1, 3, 6};
    std::vector<double> eg(6 * good.size()), rg(6 * good.size());
    for (std::size_t g = 0; g < good.size(); ++g)
        for (std::size_t j = 0; j < 6; ++j) {
            eg[j * good.size() + g] = el[j * n + good[g]];
            rg[j * good.size() + g] = rel[j * n + good[g]];
        }
    truth_batch_result rgood;
    prop.propagate({eg, good.size()}, {rg, good.size()}, t, rgood);
    for (std::size_t g = 0; g < good.size(); ++g) {
        double rho_max = 0.0, err = 0.0;
        for (std::size_t k = 0; k < t.size(); ++k) {
            const state6 a = r.lane(r.rel_H, k, good[g]), b = rgood.lane(rgood.rel_H, k, g);
            rho_max = std::max(rho_max, b.head<3>().norm());
            err = std::max(err, (a - b).head<3>().norm());
        }
        EXPECT_LT(err, 1e-9 * rho_max) << "lane " << good[g];
    }
}

} // namespace

TEST(truth, impact_and_invalid_lanes_are_flagged_neighbours_unchanged)
{
    for (truth_integrator integ : {truth_integrator::rkn86, truth_integrator::dop853, truth_integrator::cvode})
        check_impacts_and_invalid_lanes(integ);
}

// Output conventions: at t = 0 the rotating-frame output reproduces the input; rel_w_H differs from it by
// omega_HN x rho (lvlh.hpp); deputy_N = chief_N + rel_N.
TEST(truth, outputs_follow_lvlh_conventions)
{
    const force_model fm = classic_forces(true, true, false);
    const elements chief0{7.2e6, 0.05, 0.9, 0.3, 0.2, 0.1};
    state6 rel0;
    rel0 << 300.0, -200.0, 100.0, 0.1, -0.3, 0.05;
    const std::vector<double> t{0.0, 100.0, 2000.0};
    const truth_trajectory tr = truth_propagate(egm2008, fm, chief0, rel0, t);
    ASSERT_EQ(tr.status, truth_status::ok);
    EXPECT_LT((tr.rel_H[0] - rel0).norm(), 1e-12 * rel0.norm());
    for (std::size_t k = 0; k < t.size(); ++k) {
        // The frame's true rate under the forces, relmc's convention for the rotating-frame velocity (lvlh.hpp).
        const lvlh_frame fr = lvlh_from_chief(egm2008, fm, t[k], tr.chief_N[k]);
        const state6 w =
            convert_velocity(tr.rel_H[k], velocity_frame::rotating, velocity_frame::inertial, fr.omega_HN_H);
        EXPECT_LT((w - tr.rel_w_H[k]).norm(), 1e-12 * rel0.norm());
        EXPECT_LT((tr.deputy_N[k] - tr.chief_N[k] - tr.rel_N[k]).norm(), 1e-6);
        EXPECT_LT((fr.dcm_HN * tr.rel_N[k].head<3>() - tr.rel_H[k].head<3>()).norm(), 1e-12 * rel0.norm());
    }
    // A grid of only t = 0 (twice) for more lanes than a DOP853 chunk holds: every lane's outputs are its initial
    // state, all ok.
    {
        const std::size_t n = 40;
        std::vector<double> el, rel;
        sample_set(n, el, rel);
        truth_propagator p0(egm2008, fm);
        truth_batch_result r0;
        const std::vector<double> t0{0.0, 0.0};
        p0.propagate({el, n}, {rel, n}, t0, r0);
        for (std::size_t i = 0; i < n; ++i) {
            ASSERT_EQ(r0.status[i], truth_status::ok) << i;
            EXPECT_LT((r0.lane(r0.rel_H, 1, i) - lane6({rel, n}, i)).norm(), 1e-9 * lane6({rel, n}, i).norm()) << i;
        }
    }
    // A bad grid is rejected.
    const std::vector<double> bad{0.0, 10.0, 5.0};
    EXPECT_THROW((void)truth_propagate(egm2008, fm, chief0, rel0, bad), std::invalid_argument);
}
