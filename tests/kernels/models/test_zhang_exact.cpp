// Tests of relmc/kernels/models/zhang_exact.hpp: Zhang et al. (2002) Corollary 1 (eqs (6)-(8), erratum 1) against two
// independent two-body propagations of chief and deputy.
//
// Reference 1 (all separations): a long double propagation written here, independent of the kernel's formulation:
// chief on its circular orbit, deputy by Lagrange f and g functions in eccentric-anomaly difference form (Kepler's
// equation solved by Newton), both transformed to the chief's LVLH frame at t. Long double (eps 1.1e-19) because
// differencing two 7000-km positions in double already loses ~1e-9 m, which would be the whole 1e-9 budget of a
// 1 m separation.
// Reference 2 (separations >= 1 km, where double differencing is harmless): the elements route of elements.hpp /
// lvlh.hpp (cartesian_from_elements, kepler_propagate, relative_from_inertial).
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/models/zhang_exact.hpp"

#include "support/model_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

using namespace relmc;

namespace {

using ld = long double;
using v3l = Eigen::Matrix<ld, 3, 1>;
using m3l = Eigen::Matrix<ld, 3, 3>;

struct circ_chief {
    ld mu, R0, inc, raan, u0; // circular orbit: radius, orientation, argument of latitude at t = 0
};

// Chief position and velocity on its circular orbit at time t.
void chief_at(const circ_chief& c, ld t, v3l& r, v3l& v)
{
    const ld w = std::sqrt(c.mu / (c.R0 * c.R0 * c.R0));
    const ld u = c.u0 + w * t;
    const ld cO = std::cos(c.raan), sO = std::sin(c.raan), ci = std::cos(c.inc), si = std::sin(c.inc);
    const v3l p{cO, sO, 0.0L};          // node direction
    const v3l q{-sO * ci, cO * ci, si}; // 90 deg ahead in the plane
    r = c.R0 * (std::cos(u) * p + std::sin(u) * q);
    v = c.R0 * w * (-std::sin(u) * p + std::cos(u) * q);
}

// LVLH rows and rate of a chief state.
void lvlh_of(const v3l& r, const v3l& v, m3l& dcm, v3l& omega)
{
    const v3l h = r.cross(v);
    const v3l xh = r.normalized(), zh = h.normalized();
    const v3l yh = zh.cross(xh);
    dcm.row(0) = xh.transpose();
    dcm.row(1) = yh.transpose();
    dcm.row(2) = zh.transpose();
    omega = v3l(0.0L, 0.0L, h.norm() / r.squaredNorm());
}

// Two-body propagation by f and g functions with the eccentric-anomaly difference dE.
void fg_propagate(ld mu, const v3l& r0, const v3l& v0, ld dt, v3l& r, v3l& v)
{
    const ld r0n = r0.norm();
    const ld a = 1.0L / (2.0L / r0n - v0.squaredNorm() / mu);
    const ld sa = std::sqrt(a);
    const ld n = std::sqrt(mu / (a * a * a));
    const ld sig = r0.dot(v0) / std::sqrt(mu);
    const ld c1 = 1.0L - r0n / a; // e cos E0
    const ld c2 = sig / sa;       // e sin E0
    ld dE = n * dt;
    for (int it = 0; it < 100; ++it) {
        const ld F = dE + c2 * (1.0L - std::cos(dE)) - c1 * std::sin(dE) - n * dt;
        const ld dF = 1.0L + c2 * std::sin(dE) - c1 * std::cos(dE);
        const ld step = F / dF;
        dE -= step;
        if (std::abs(step) < 1e-19L * std::max(1.0L, std::abs(dE))) break;
    }
    const ld rn = a + (r0n - a) * std::cos(dE) + sig * sa * std::sin(dE);
    const ld f = 1.0L - (a / r0n) * (1.0L - std::cos(dE));
    const ld g = dt + (std::sin(dE) - dE) / n;
    const ld fd = -std::sqrt(mu * a) * std::sin(dE) / (rn * r0n);
    const ld gd = 1.0L - (a / rn) * (1.0L - std::cos(dE));
    r = f * r0 + g * v0;
    v = fd * r0 + gd * v0;
}

// Reference relative state (rotating-frame rate) t seconds after rel0 about the circular chief c.
state6 reference_ld(const circ_chief& c, const state6& rel0, ld t)
{
    v3l rc, vc;
    m3l dcm;
    v3l om;
    chief_at(c, 0.0L, rc, vc);
    lvlh_of(rc, vc, dcm, om);
    const v3l rho = rel0.head<3>().cast<ld>();
    const v3l rhod = rel0.tail<3>().cast<ld>();
    const v3l rd = rc + dcm.transpose() * rho;
    const v3l vd = vc + dcm.transpose() * (rhod + om.cross(rho));
    v3l rd1, vd1;
    fg_propagate(c.mu, rd, vd, t, rd1, vd1);
    chief_at(c, t, rc, vc);
    lvlh_of(rc, vc, dcm, om);
    const v3l rho1 = dcm * (rd1 - rc);
    const v3l rhod1 = dcm * (vd1 - vc) - om.cross(rho1);
    state6 out;
    for (int j = 0; j < 3; ++j) {
        out[j] = static_cast<double>(rho1[j]);
        out[j + 3] = static_cast<double>(rhod1[j]);
    }
    return out;
}

struct sample {
    circ_chief chief;
    elements el; // the same chief as elements (e = 0, argp = 0, f = u0)
    state6 rel0;
    double rho; // [m] initial separation
};

// Random circular chief, separation log-uniform in [rho_min, rho_max], velocity of random direction and magnitude
// up to 2 omega_r rho (bound, drifting, out-of-plane states alike).
sample random_sample(std::mt19937_64& rng, double rho_min, double rho_max)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 1.0);
    sample s;
    const double R0 = 6.8e6 + 3.5e7 * u(rng) * u(rng);
    s.el = {R0, 0.0, 3.0 * u(rng), two_pi * u(rng), 0.0, two_pi * u(rng)};
    s.chief = {static_cast<ld>(egm2008.mu), static_cast<ld>(R0), static_cast<ld>(s.el.i), static_cast<ld>(s.el.raan),
               static_cast<ld>(s.el.f)};
    s.rho = rho_min * std::pow(rho_max / rho_min, u(rng));
    const double w = mean_motion(R0, egm2008.mu);
    vec3 d{g(rng), g(rng), g(rng)};
    vec3 dv{g(rng), g(rng), g(rng)};
    s.rel0.head<3>() = s.rho * d.normalized();
    s.rel0.tail<3>() = 2.0 * u(rng) * w * s.rho * dv.normalized();
    return s;
}

} // namespace

// Identities (9a) and (9b) of the paper between v1..v6: a consistency check of (8b) and of Delta_i.
TEST(zhang_exact, coefficients_satisfy_9a_9b)
{
    std::mt19937_64 rng(21);
    for (int k = 0; k < 200; ++k) {
        const sample s = random_sample(rng, 1.0e2, 1.0e6);
        const auto z = zhang_exact_coefficients_of(egm2008.mu, s.el.a, s.rel0);
        const double V = z.theta_dot0 * z.r0; // sqrt(1 - e^2) (R_f / r0) omega_f R_f
        const double a13 = z.v[0] * z.v[0] + z.v[2] * z.v[2];
        const double a24 = z.v[1] * z.v[1] + z.v[3] * z.v[3];
        const double a56 = z.v[4] * z.v[4] + z.v[5] * z.v[5];
        // (9b): |(v1, v3)| + |(v2, v4)| = 2 V; round-off of terms of size V.
        EXPECT_NEAR(std::sqrt(a13) + std::sqrt(a24), 2.0 * V, 1e-13 * V);
        // (9a): (v1^2 + v3^2)(v2^2 + v4^2) = (v5^2 + v6^2)^2 = V^4 sin^4(Delta_i). Compared as square roots of
        // sqrt, in units of V^2: each side is sin^2(Delta_i) V^2 with round-off ~eps V^2.
        EXPECT_NEAR(std::sqrt(a13 * a24), a56, 1e-12 * V * V);
        // The deputy's angular momentum normal from the inertial state gives the same sin(Delta_i).
        const double w = z.omega_r;
        const vec3 R{s.rel0[0] + s.el.a, s.rel0[1], s.rel0[2]};
        const vec3 Vi{s.rel0[3] - w * s.rel0[1], s.rel0[4] + w * R.x(), s.rel0[5]};
        const vec3 hh = R.cross(Vi).normalized();
        const double sin2 = 1.0 - hh.z() * hh.z();
        EXPECT_NEAR(a56, sin2 * V * V, 1e-12 * V * V);
    }
}

TEST(zhang_exact, initial_state_is_reproduced)
{
    std::mt19937_64 rng(22);
    for (int k = 0; k < 200; ++k) {
        const sample s = random_sample(rng, 1.0, 1.0e6);
        const state6 p = predict(zhang_exact_model, egm2008, s.el, s.rel0, 0.0);
        const state6 q = zhang_exact_predict_extended(egm2008, s.el, s.rel0, 0.0);
        // Double: x = (R0-sized term) - R0 carries ~eps R0 per rounding; 8 eps R0.
        EXPECT_LT((p - s.rel0).head<3>().norm(), 8.0 * 2.2e-16 * s.el.a);
        // Velocity: cancellation among terms of the size of the orbital velocity, 8 eps V.
        const double V = std::sqrt(egm2008.mu / s.el.a);
        EXPECT_LT((p - s.rel0).tail<3>().norm(), 8.0 * 2.2e-16 * V);
        // Long double: the same round-offs with eps_ld = 1.1e-19, then rounding to double (0.5 ulp of the result).
        EXPECT_LT((q - s.rel0).head<3>().norm(), 8.0 * 1.1e-19 * s.el.a + 2.2e-16 * s.rho);
    }
}

// Main property: Corollary 1 equals two-body truth, separations 1 m to 1000 km, up to 10 reference orbits.
TEST(zhang_exact, equals_two_body_propagation_long_double_reference)
{
    std::mt19937_64 rng(23);
    double worst_ext = 0.0, worst_dbl = 0.0, worst_dbl_floor = 0.0, worst_vel_ext = 0.0;
    double worst_vel_dbl = 0.0;
    double worst_ext_abs_over_R0wt = 0.0; // the worst extended error in units of R0 (1 + w t)
    int count = 0;
    for (int k = 0; k < 300; ++k) {
        const sample s = random_sample(rng, 1.0, 1.0e6);
        const double w = mean_motion(s.el.a, egm2008.mu);
        const double T = two_pi / w;
        for (double t : {0.37 * T, 1.0 * T, 3.71 * T, 10.0 * T}) {
            const state6 ref = reference_ld(s.chief, s.rel0, static_cast<ld>(t));
            const state6 ext = zhang_exact_predict_extended(egm2008, s.el, s.rel0, t);
            const state6 dbl = predict(zhang_exact_model, egm2008, s.el, s.rel0, t);
            const double e_ext = (ext - ref).head<3>().norm() / s.rho;
            const double ev_ext = (ext - ref).tail<3>().norm() / (w * s.rho);
            const double e_dbl = (dbl - ref).head<3>().norm();
            // Double round-off floor of the formulation: (8a) forms x as an R0-sized term minus R0, so a few
            // eps R0 (the phases are formed without R0-scaled round-off, so the floor does not grow with t).
            const double floor = 2.2e-16 * s.el.a;
            if (e_ext > worst_ext) worst_ext_abs_over_R0wt = e_ext * s.rho / (s.el.a * (1.0 + w * t));
            worst_ext = std::max(worst_ext, e_ext);
            worst_vel_ext = std::max(worst_vel_ext, ev_ext);
            worst_dbl = std::max(worst_dbl, e_dbl / s.rho);
            worst_dbl_floor = std::max(worst_dbl_floor, e_dbl / (1e-9 * s.rho + floor));
            // Extended: 1e-9 of the separation, at every separation (the truth-verification budget of docs/targets.md
            // section 2).
            EXPECT_LT(e_ext, 1e-9) << "rho " << s.rho << " t " << t;
            EXPECT_LT(ev_ext, 1e-9) << "rho " << s.rho << " t " << t;
            // Double: 1e-9 of the separation above a floor of 8 eps R0 (1.2e-8 m for R0 = 7000 km), so 1e-9
            // relative holds in double for separations above ~10 m.
            EXPECT_LT(e_dbl, 1e-9 * s.rho + 8.0 * floor) << "rho " << s.rho << " t " << t;
            // Velocity likewise, with the floor eps V of the cancellation among orbital-speed terms.
            const double ev_dbl = (dbl - ref).tail<3>().norm();
            const double V = w * s.el.a;
            worst_vel_dbl = std::max(worst_vel_dbl, ev_dbl / (1e-9 * w * s.rho + 2.2e-16 * V));
            EXPECT_LT(ev_dbl, 1e-9 * w * s.rho + 8.0 * 2.2e-16 * V) << "rho " << s.rho << " t " << t;
            ++count;
        }
    }
    std::printf("zhang_exact vs long double f&g (%d cases, rho 1 m..1000 km, t <= 10 orbits):\n"
                "  extended: worst position error %.3g rho (= %.3g R0 (1 + w t): at the long double round-off of the\n"
                "            reference's own R0-scaled phases), velocity %.3g omega rho\n"
                "  double:   worst position error %.3g rho, %.3g of (1e-9 rho + eps R0); velocity %.3g of "
                "(1e-9 w rho + eps V)\n",
                count, worst_ext, worst_ext_abs_over_R0wt, worst_vel_ext, worst_dbl, worst_dbl_floor, worst_vel_dbl);
    // The explanation printed above: the extended form's worst error is the long double reference's own round-off
    // of R0-scaled phases, a few eps_ld R0 (1 + w t) (measured 5.2e-19, 4.8 eps_ld); 50 eps_ld bounds it.
    EXPECT_LT(worst_ext_abs_over_R0wt, 50.0 * std::numeric_limits<long double>::epsilon());
}

// Second reference: the double elements route of elements.hpp / lvlh.hpp, separations 10 km to 1000 km (the route's
// own round-off is a few eps R0 (1 + w t), up to ~2e-6 m for R0 = 42000 km after 10 orbits: 2e-10 of 10 km).
TEST(zhang_exact, equals_elements_route_for_km_separations)
{
    std::mt19937_64 rng(24);
    double worst = 0.0;
    for (int k = 0; k < 200; ++k) {
        const sample s = random_sample(rng, 1.0e4, 1.0e6);
        const state6 rvC = cartesian_from_elements(s.el, egm2008.mu);
        const state6 rvD = inertial_from_relative(rvC, s.rel0, lvlh_from_chief(rvC), velocity_frame::rotating);
        const double T = two_pi / mean_motion(s.el.a, egm2008.mu);
        for (double t : {0.5 * T, 10.0 * T}) {
            const state6 c1 = cartesian_from_elements(kepler_advance(s.el, egm2008.mu, t), egm2008.mu);
            const state6 d1 = kepler_propagate(rvD, egm2008.mu, t);
            const state6 ref = relative_from_inertial(c1, d1, lvlh_from_chief(c1), velocity_frame::rotating);
            const state6 got = predict(zhang_exact_model, egm2008, s.el, s.rel0, t);
            const double err = (got - ref).head<3>().norm() / s.rho;
            worst = std::max(worst, err);
            EXPECT_LT(err, 1e-9) << "rho " << s.rho << " t " << t;
        }
    }
    std::printf("zhang_exact vs elements route (rho 10 km..1000 km): worst %.3g rho\n", worst);
}

// Erratum 1 (docs/conventions.md): (8a) as printed, with omega_f t inside the trigonometric arguments, does not match
// two-body motion; with omega_r t it does (previous tests). Evaluated here from the kernel's own (8b) coefficients.
TEST(zhang_exact, printed_omega_f_in_8a_is_wrong)
{
    std::mt19937_64 rng(25);
    for (int k = 0; k < 20; ++k) {
        const sample s = random_sample(rng, 1.0e4, 1.0e5);
        const auto z = zhang_exact_coefficients_of(egm2008.mu, s.el.a, s.rel0);
        const double t = 0.8 * two_pi / z.omega_r;
        // theta from Kepler's equation, lambda from (7b); then x of (8a) with omega_f t.
        const double E0 = std::atan2(z.r0 * z.rdot0 / (z.omega_f * z.r_f * z.r_f), 1.0 - z.r0 / z.r_f);
        const double E = solve_kepler(E0 - z.e * std::sin(E0) + z.omega_f * t, z.e);
        const double th = true_from_eccentric(E, z.e) - true_from_eccentric(E0, z.e);
        const double lam = std::sqrt(1 - z.e * z.e) * z.r0 / (z.omega_f * z.r_f) /
                           (1 + z.e_cos_f0 * std::cos(th) - z.e_sin_f0 * std::sin(th));
        auto x_of = [&](double w) {
            const double ap = th + w * t, am = th - w * t;
            return 0.5 * lam *
                       (z.v[0] * std::cos(ap) + z.v[2] * std::sin(ap) + z.v[1] * std::cos(am) - z.v[3] * std::sin(am)) -
                   s.el.a;
        };
        const state6 ref = reference_ld(s.chief, s.rel0, static_cast<ld>(t));
        EXPECT_NEAR(x_of(z.omega_r), ref[0], 1e-9 * s.rho);
        // omega_f != omega_r by ~1.5 |R_f - R0| / R0; the printed form is off by far more than the tolerance
        // whenever the deputy's period differs measurably from the chief's.
        if (std::abs(z.omega_f - z.omega_r) * t > 1e-6) {
            EXPECT_GT(std::abs(x_of(z.omega_f) - ref[0]), 1e-6 * s.rho);
        }
    }
}

TEST(zhang_exact, batch_equals_scalar)
{
    std::mt19937_64 rng(26);
    for (std::size_t n : {1u, 2u, 5u, 8u, 33u}) {
        std::vector<double> chief(6 * n), rel(6 * n), out(6 * n);
        std::vector<sample> ss;
        for (std::size_t i = 0; i < n; ++i) {
            ss.push_back(random_sample(rng, 1.0, 1.0e6));
            set_lane_elements({chief, n}, i, ss.back().el);
            set_lane6({rel, n}, i, ss.back().rel0);
        }
        const double t = 12345.0;
        predict_batch(zhang_exact_model, egm2008, {chief, n}, {rel, n}, t, {out, n});
        for (std::size_t i = 0; i < n; ++i) {
            const state6 s = predict(zhang_exact_model, egm2008, ss[i].el, ss[i].rel0, t);
            for (int j = 0; j < 6; ++j) EXPECT_EQ(out[j * n + i], s[j]) << "lane " << i;
        }
        predict_batch(zhang_exact_model, egm2008, {chief, n}, {rel, n}, t, {rel, n}); // in place
        for (std::size_t k = 0; k < 6 * n; ++k) EXPECT_EQ(rel[k], out[k]);
    }
}

// A lane's bits do not depend on its position in a batch, the batch length or the batch form (support header).
TEST(zhang_exact, lane_independent_of_batch_position_and_length)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    test::expect_lane_independent_of_batch(
        zhang_exact_model, egm2008,
        [&](std::mt19937_64& rng) { return elements{6.8e6 + 3.0e7 * u(rng), 0.0, 1.0, 2.0, 3.0, 4.0}; }, 1.0e5, 27);
}
