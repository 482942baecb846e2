// schweighart_sedwick (kernels/include/relmc/kernels/models/schweighart_sedwick.hpp) against independent references:
//  - its closed form against a numerical integration (RK4) of the SS equations with the model's own coefficients,
//    at an exaggerated J2 so that c, q, l are far from their two-body values (the algebra of the solution);
//  - its cross-track coefficients against finite differences of the two orbit planes precessing at their J2 nodal
//    rates (the geometry), and the coplanar limit q = k of SS 2002;
//  - J2 = 0: it equals cw to rounding;
//  - J2 truth (the engine's default truth, RKN 8(6), two-body + J2), circular LEO chiefs, 15 orbits: its cross-track
//  error is 1.5x
//    below cw's (the brief's "orders of magnitude below cw's, O(rho^2)" is NOT met from osculating initial
//    states: see the test and docs/schweighart-sedwick.md).
#include "relmc/kernels/models/schweighart_sedwick.hpp"

#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/models/cw.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"
#include "support/model_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace relmc {
namespace {

using test::random_rel;

// The SS equations (header comment) as a first-order system, integrated by classical RK4 with a fixed step.
state6 integrate_ss(const schweighart_sedwick_coefficients& k, const state6& s0, double t_end, int steps)
{
    auto f = [&](double t, const state6& s) {
        const double nc = k.n * k.c;
        state6 d;
        d << s[3], s[4], s[5], 2.0 * nc * s[4] + (5.0 * k.c * k.c - 2.0) * k.n * k.n * s[0], -2.0 * nc * s[3],
            -k.q * k.q * s[2] + 2.0 * k.l * k.q * std::cos(k.q * t + k.phi);
        return d;
    };
    state6 s = s0;
    const double h = t_end / steps;
    for (int i = 0; i < steps; ++i) {
        const double t = h * i;
        const state6 k1 = f(t, s), k2 = f(t + h / 2, s + h / 2 * k1), k3 = f(t + h / 2, s + h / 2 * k2),
                     k4 = f(t + h, s + h * k3);
        s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return s;
}

TEST(schweighart_sedwick, closed_form_solves_the_ss_equations)
{
    constants c = egm2008;
    c.j2 = 0.05; // 46x Earth's: c - 1 ~ 1e-2 and l, q - n of the same relative size, so a wrong term shows
    std::mt19937_64 rng(81);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0.0;
    for (int trial = 0; trial < 12; ++trial) {
        const elements chief{6.9e6 + 1.0e6 * u(rng), 0.0, 3.1 * u(rng), two_pi * u(rng), two_pi * u(rng),
                             two_pi * u(rng)};
        const double n = mean_motion(chief.a, c.mu);
        const state6 rel0 = random_rel(rng, n, 1.0e3);
        const schweighart_sedwick_coefficients k = schweighart_sedwick_coefficients_of(c, chief, rel0);
        const double t = 3.0 * two_pi / n;
        const state6 model = predict(schweighart_sedwick_model, c, chief, rel0, t);
        const state6 ode = integrate_ss(k, rel0, t, 20000);
        const double scale = rel0.head<3>().norm() + rel0.tail<3>().norm() / n;
        const double err = (model.head<3>() - ode.head<3>()).norm() + (model.tail<3>() - ode.tail<3>()).norm() / n;
        worst = std::max(worst, err / scale);
        EXPECT_LT(err, 1e-9 * scale) << "trial " << trial;
    }
    std::printf("closed form vs RK4 of the SS equations: worst %.3g of the motion size\n", worst);
    // RK4 at n h = 9.4e-4 over 3 orbits: truncation ~ (n h)^4 n t ~ 1e-11; measured worst given above. A wrong
    // coefficient of the solution (e.g. w = n instead of n sqrt(1 - s)) is off by ~ s n t ~ 0.2 here.
}

// SS 2002's s and c, and its cross-track frequency k in the coplanar limit (no inclination or node difference).
TEST(schweighart_sedwick, coefficients_of_the_paper)
{
    const constants c = egm2008;
    const double r = 7.0e6;
    for (double inc : {0.0, 0.7, 1.2, 98.0 * deg}) {
        const elements chief{r, 0.0, inc, 0.4, 0.0, 0.0}; // r_ref = a
        const state6 in_plane = (state6() << 100.0, 50.0, 0.0, 0.01, -0.2, 0.0).finished();
        const schweighart_sedwick_coefficients k = schweighart_sedwick_coefficients_of(c, chief, in_plane);
        const double r_ref = r;
        EXPECT_NEAR(k.r_ref, r_ref, 1e-9 * r);
        const double kj = c.j2 * c.r_e * c.r_e / (r_ref * r_ref);
        EXPECT_NEAR(k.s, 3.0 * kj / 8.0 * (1.0 + 3.0 * std::cos(2.0 * inc)), 1e-15);
        EXPECT_NEAR(k.c, std::sqrt(1.0 + k.s), 1e-15);
        const double n = std::sqrt(c.mu / (r_ref * r_ref * r_ref));
        EXPECT_NEAR(k.n, n, 1e-15 * n);
        EXPECT_EQ(k.l, 0.0); // coplanar: the planes precess together
        EXPECT_NEAR(k.q, n * k.c + 1.5 * n * kj * std::cos(inc) * std::cos(inc), 1e-12 * n);
    }
}

// q, l and phi against the plane geometry: the chief's and the deputy's orbit normals (from their inertial states)
// turned about the pole at Omega_dot_j = -3/2 n J2 (R/r_ref)^2 cos i_j; l = r_ref dPhi/dt and q = n c minus the rate
// of the planes' intersection line within the chief's plane, by central differences over +-100 s.
TEST(schweighart_sedwick, cross_track_coefficients_follow_the_precessing_planes)
{
    const constants c = egm2008;
    std::mt19937_64 rng(82);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
        const elements chief{7.0e6 + 5.0e5 * u(rng), 0.0, 0.2 + 2.7 * u(rng), two_pi * u(rng), two_pi * u(rng),
                             two_pi * u(rng)};
        const double n0 = mean_motion(chief.a, c.mu);
        state6 rel0 = random_rel(rng, n0, 2.0e3);
        if (trial == 0) rel0[2] = 0.0; // node difference only at epoch
        if (trial == 1) rel0[5] = 0.0;
        const schweighart_sedwick_coefficients k = schweighart_sedwick_coefficients_of(c, chief, rel0);
        const state6 rv1 = cartesian_from_elements(chief, c.mu);
        const lvlh_frame fr = lvlh_from_elements(chief, c.mu);
        const state6 rv2 = inertial_from_relative(rv1, rel0, fr, velocity_frame::osculating);
        const vec3 pole(0.0, 0.0, 1.0);
        const vec3 h1 = rv1.head<3>().cross(rv1.tail<3>()).normalized();
        const vec3 h2 = rv2.head<3>().cross(rv2.tail<3>()).normalized();
        const double kk = -1.5 * k.n * c.j2 * c.r_e * c.r_e / (k.r_ref * k.r_ref);
        const double w1 = kk * h1.dot(pole), w2 = kk * h2.dot(pole);
        auto turned = [&](const vec3& h, double w, double t) { return Eigen::AngleAxisd(w * t, pole) * h; };
        auto big_phi = [&](double t) {
            const vec3 a = turned(h1, w1, t), b = turned(h2, w2, t);
            return std::atan2(a.cross(b).norm(), a.dot(b));
        };
        auto line = [&](double t) { return turned(h1, w1, t).cross(turned(h2, w2, t)).normalized(); };
        const double dt = 100.0;
        const double l_fd = k.r_ref * (big_phi(dt) - big_phi(-dt)) / (2.0 * dt);
        const vec3 d0 = line(0.0);
        const double omega_d = (line(dt) - line(-dt)).dot(h1.cross(d0)) / (2.0 * dt);
        const double q_fd = k.n * k.c - omega_d;
        EXPECT_NEAR(k.l, l_fd, 1e-6 * std::abs(l_fd) + 1e-12) << "trial " << trial;
        EXPECT_NEAR(k.q, q_fd, 1e-9 * k.n) << "trial " << trial;
        // phi: the chief's angle from the intersection line, about h1.
        const vec3 r1 = rv1.head<3>().normalized();
        const double phi = std::atan2(d0.cross(r1).dot(h1), d0.dot(r1));
        EXPECT_NEAR(std::remainder(k.phi - phi, two_pi), 0.0, 1e-9) << "trial " << trial;
    }
    // Tolerances: central differences over 100 s of rates ~1e-6 rad/s: relative truncation ~ (w dt)^2 ~ 1e-8;
    // rounding of the acos differences ~ 1e-16 / (2 dt) rad/s in l / r_ref.
}

TEST(schweighart_sedwick, equals_cw_without_j2)
{
    constants c = egm2008;
    c.j2 = 0.0;
    std::mt19937_64 rng(83);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
        const elements chief{6.8e6 + 3.0e7 * u(rng), 0.5 * u(rng),    3.1 * u(rng),
                             two_pi * u(rng),        two_pi * u(rng), two_pi * u(rng)};
        const double n = mean_motion(chief.a, c.mu);
        const state6 rel0 = random_rel(rng, n, 1.0e3);
        for (double orbits : {0.0, 0.3, 1.0, 10.0}) {
            const double t = orbits * two_pi / n;
            const state6 ss = predict(schweighart_sedwick_model, c, chief, rel0, t);
            const state6 cw = predict(cw_model, c, chief, rel0, t);
            const double scale = (rel0.head<3>().norm() + rel0.tail<3>().norm() / n) * (1.0 + n * t);
            const double err = (ss.head<3>() - cw.head<3>()).norm() + (ss.tail<3>() - cw.tail<3>()).norm() / n;
            worst = std::max(worst, err / scale);
            EXPECT_LT(err, 1e-13 * scale) << "trial " << trial << " t " << t;
        }
    }
    std::printf("schweighart_sedwick vs cw at J2 = 0: worst %.3g of the motion size\n", worst);
    // Rounding: the two closed forms group the same terms differently (each a few ulp of the motion size, the
    // secular along-track term growing with n t, hence the (1 + n t) scale); 1e-13 is ~500 ulp.
}

struct truth_errors {
    double ss_y, ss_z, cw_y, cw_z; //!< [m] largest along-track and cross-track position errors over the grid
};

// Largest errors of schweighart_sedwick and of cw against J2 truth (the engine's default truth, RKN 8(6), two-body +
// J2) over 15 orbits, one point an orbit and 24 an orbit.
truth_errors errors_against_j2_truth(const elements& chief, const state6& rel0_osc)
{
    const constants c = egm2008;
    const force_model fm = classic_forces(true, true, false);
    const double T = two_pi / mean_motion(chief.a, c.mu);
    std::vector<double> t;
    for (int k = 0; k <= 15 * 24; ++k) t.push_back(T * k / 24.0);
    const vec3 omega = lvlh_from_chief(c, fm, 0.0, cartesian_from_elements(chief, c.mu)).omega_HN_H;
    const state6 rel0_rot = convert_velocity(rel0_osc, velocity_frame::osculating, velocity_frame::rotating, omega);
    const truth_trajectory tr = truth_propagate(c, fm, chief, rel0_rot, t);
    EXPECT_EQ(tr.status, truth_status::ok);
    truth_errors e{0.0, 0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < t.size(); ++k) {
        const vec3 truth = tr.rel_H[k].head<3>();
        const vec3 ss = predict(schweighart_sedwick_model, c, chief, rel0_osc, t[k]).head<3>() - truth;
        const vec3 cw = predict(cw_model, c, chief, rel0_osc, t[k]).head<3>() - truth;
        e.ss_y = std::max(e.ss_y, std::abs(ss[1]));
        e.ss_z = std::max(e.ss_z, std::abs(ss[2]));
        e.cw_y = std::max(e.cw_y, std::abs(cw[1]));
        e.cw_z = std::max(e.cw_z, std::abs(cw[2]));
    }
    return e;
}

// Against J2 truth, circular LEO chiefs, 15 orbits, deputies started from osculating states (the engine's input):
// the cross-track motion of a deputy out of the chief's plane (the differential nodal precession SS model) is
// predicted better than by cw (1.5x, measured); the along-track error stays of cw's size (it comes from the
// osculating initial state: the J2 short-period terms differ between chief and deputy to first order in the
// separation and set the true along-track drift, which no circular-reference model holds; docs/schweighart-
// sedwick.md). The errors are first order in rho (linear in rho from 100 m to 10 km): the J2 modelling error, not
// the linearization, dominates.
TEST(schweighart_sedwick, against_j2_truth_cross_track_better_than_cw)
{
    struct chief_case {
        elements chief;
        double z_gain; //!< [-] cw / ss cross-track error asserted (measured value in the comment)
    };
    const chief_case cases[] = {
        {{7.0e6, 0.0, 51.6 * deg, 1.0, 0.7, 2.0}, 1.3}, // measured 1.45 at every rho
        {{7.0e6, 0.0, 97.8 * deg, 1.0, 0.7, 2.0}, 1.3}, // measured 1.6 at every rho
    };
    for (const chief_case& cc : cases) {
        std::vector<double> ss_z;
        for (double rho : {100.0, 1.0e3, 1.0e4}) {
            state6 rel0 = state6::Zero();
            rel0[2] = rho; // out of the chief's plane: node and inclination offsets
            const truth_errors e = errors_against_j2_truth(cc.chief, rel0);
            std::printf("i %.1f deg z0 %6.0f m: max cross-track error ss %.4g m, cw %.4g m (cw / ss %.1f); "
                        "along-track ss %.4g m, cw %.4g m\n",
                        cc.chief.i / deg, rho, e.ss_z, e.cw_z, e.cw_z / e.ss_z, e.ss_y, e.cw_y);
            EXPECT_LT(cc.z_gain * e.ss_z, e.cw_z) << "i " << cc.chief.i / deg << " rho " << rho;
            ss_z.push_back(e.ss_z);
        }
        // First order in rho: each decade of rho is a decade of error (within 20 %).
        EXPECT_NEAR(ss_z[1] / ss_z[0], 10.0, 2.0);
        EXPECT_NEAR(ss_z[2] / ss_z[1], 10.0, 2.0);
    }
    // An in-plane deputy (the CW no-drift ellipse): printed for the record, see the test comment.
    for (const chief_case& cc : cases) {
        const double n = mean_motion(cc.chief.a, egm2008.mu);
        state6 rel0 = state6::Zero();
        rel0[0] = 500.0;
        rel0[4] = -2.0 * n * 500.0;
        const truth_errors e = errors_against_j2_truth(cc.chief, rel0);
        std::printf("i %.1f deg in-plane x0 500 m: max along-track error ss %.4g m, cw %.4g m\n", cc.chief.i / deg,
                    e.ss_y, e.cw_y);
    }
}

// Why the along-track error of an out-of-plane deputy is cw's: the along-track drift it sees under J2 is outside
// SS's equations, whose in-plane part has no z coupling. Deputy z0 = 1 km (osculating convention, zero velocity),
// chief of the test above at i = 51.6 deg, 15 orbits; drift = least-squares slope of y over the orbits (printed).
// koenig_j2 (tested on its own against the secular J2 flow, test_koenig_j2) holds the truth's drift, so it is the
// reference for what SS leaves out. Of what SS misses, the differential-inclination term of the mean
// argument-of-latitude rate, Koenig et al.'s STM entry Phi_14 = -kappa (4 + 3 eta) sin 2i tau (e = 0: eta = 1) on
// dix = z0 sin u / a, is the larger part; the mean-element map (koenig_j2 with mean_map = 1 against 0) is most of the
// rest. Measured: truth -19.02 m/orbit, koenig_j2 -19.03, SS 0.00 (its in-plane state is zero); of the -19.02 SS
// misses, Phi_14 -12.34 and the map -5.34 (1.34 left). Bounds: koenig_j2 within 1 % of the truth; Phi_14 at least
// half of what SS misses; Phi_14 plus the map within 25 % of it. docs/schweighart-sedwick.md quotes the figures.
TEST(schweighart_sedwick, out_of_plane_along_track_drift_is_outside_the_model)
{
    const constants c = egm2008;
    const force_model fm = classic_forces(true, true, false);
    const elements chief{7.0e6, 0.0, 51.6 * deg, 1.0, 0.7, 2.0};
    const double n = mean_motion(chief.a, c.mu), T = two_pi / n;
    state6 rel0 = state6::Zero();
    rel0[2] = 1.0e3;
    std::vector<double> t, orbit;
    for (int k = 0; k <= 15 * 24; ++k) {
        t.push_back(T * k / 24.0);
        orbit.push_back(k / 24.0);
    }
    const vec3 omega = lvlh_from_chief(c, fm, 0.0, cartesian_from_elements(chief, c.mu)).omega_HN_H;
    const state6 rel0_rot = convert_velocity(rel0, velocity_frame::osculating, velocity_frame::rotating, omega);
    const truth_trajectory tr = truth_propagate(c, fm, chief, rel0_rot, t);
    ASSERT_EQ(tr.status, truth_status::ok);
    auto slope = [&](auto y_at) { // least-squares slope of y over the orbits [m / orbit]
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        const double m = static_cast<double>(t.size());
        for (std::size_t k = 0; k < t.size(); ++k) {
            const double y = y_at(k);
            sx += orbit[k], sy += y, sxx += orbit[k] * orbit[k], sxy += orbit[k] * y;
        }
        return (m * sxy - sx * sy) / (m * sxx - sx * sx);
    };
    const std::vector<double> map_off = {0.0};
    const double truth = slope([&](std::size_t k) { return tr.rel_H[k][1]; });
    const double ss = slope([&](std::size_t k) { return predict(schweighart_sedwick_model, c, chief, rel0, t[k])[1]; });
    const double kj = slope([&](std::size_t k) { return predict(koenig_j2_model, c, chief, rel0, t[k])[1]; });
    const double kj_osc =
        slope([&](std::size_t k) { return predict(koenig_j2_model, c, chief, rel0, t[k], map_off)[1]; });
    const double kappa = 0.75 * c.j2 * std::pow(c.r_e / chief.a, 2) * n;
    const double dix = rel0[2] * std::sin(chief.argp + chief.f) / chief.a;
    const double phi14 = -kappa * 7.0 * std::sin(2.0 * chief.i) * dix * chief.a * T;
    std::printf("along-track drift [m/orbit]: truth %.3f, koenig_j2 %.3f, schweighart_sedwick %.3f; SS misses %.3f, "
                "of which Phi_14 %.3f and the mean map %.3f\n",
                truth, kj, ss, truth - ss, phi14, kj - kj_osc);
    EXPECT_NEAR(kj, truth, 0.01 * std::abs(truth));
    EXPECT_GT(std::abs(truth - ss), 0.5 * std::abs(truth));
    EXPECT_GT(phi14 / (truth - ss), 0.5);
    EXPECT_LT(std::abs(truth - ss - phi14 - (kj - kj_osc)), 0.25 * std::abs(truth - ss));
}

TEST(schweighart_sedwick, lane_independent_of_batch_position_and_length)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    test::expect_lane_independent_of_batch(
        schweighart_sedwick_model, egm2008,
        [&](std::mt19937_64& rng) { return elements{6.8e6 + 3.0e7 * u(rng), 0.0, 3.0 * u(rng), 2.0, 3.0, 4.0}; }, 1.0e3,
        84);
}

} // namespace
} // namespace relmc
