// Tests of relmc/kernels/models/koenig_j2_drag.hpp and koenig_j2_drag_eccentric.hpp: the Koenig, Guffanti & D'Amico
// (2017) J2 + differential-drag state transition matrices (9 x 9, any e; 7 x 7, e >= 0.05) and the models built on
// them.
//
// The reference for the STMs is a direct numerical integration of the paper's linear dynamics, independent of the
// closed forms:
//   d/dt roe = A_J2(t) roe + B(t) d,  d/dt d = 0,
// with A_J2(t) the Jacobian of the ROE rates that the secular J2 rates of the deputy's mean elements give
// (Omega_dot = -2 kappa cos i, omega_dot = kappa (5 cos^2 i - 1), M_dot = n + kappa eta (3 cos^2 i - 1), each
// spacecraft at its own a, e, i), taken by complex-step differentiation (no subtraction: exact to rounding), at the
// chief's mean elements at t (a, e, i fixed, omega(t) = omega0 + omega_dot t), and B(t) the drag forcing (da_dot on
// da; [dex_dot', dey_dot'] turned by the chief's omega(t) on [dex, dey]; the eccentric model: dex_dot' = (1 - e)
// da_dot). Classical RK4 at T / 400 integrates it (the dlambda and da parts are polynomials of degree <= 2, exact for
// RK4; the apsidal rotation's truncation is (omega_dot h)^5 ~ 1e-28). Then: the limits (drag derivatives zero:
// koenig_j2 bit for bit; J2 = 0: the Keplerian drag STM; the eccentric model's e = 0.05 boundary and its equality with
// the 9-state one under the circularization constraint), and the kernel's batch determinism.
#include "relmc/kernels/models/koenig_j2_drag.hpp"

#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/elements/j2_mean_elements.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"
#include "relmc/kernels/models/koenig_j2_drag_eccentric.hpp"

#include "support/j2_batch_reference.hpp"
#include "support/j2_model_cases.hpp"
#include "support/model_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

using namespace relmc;

namespace {

using cplx = std::complex<double>;
using vec9 = Eigen::Matrix<double, 9, 1>;

// The rates of the ROE under the secular J2 motion of both spacecraft's mean elements, for a chief of mean elements
// (a, e, i) with argument of perigee w and a deputy at ROE roe (complex, for the complex step).
std::array<cplx, 6> roe_rates(const constants& c, double a, double e, double i, double w,
                              const std::array<cplx, 6>& roe)
{
    const auto rates = [&](cplx ad, cplx e2, cplx id, cplx& raan_dot, cplx& argp_dot, cplx& m_dot) {
        const cplx eta2 = 1.0 - e2;
        const cplx n = std::sqrt(c.mu / (ad * ad * ad));
        const cplx kappa = 0.75 * c.j2 * c.r_e * c.r_e * n / (ad * ad * eta2 * eta2);
        const cplx ci = std::cos(id);
        raan_dot = -2.0 * kappa * ci;
        argp_dot = kappa * (5.0 * ci * ci - 1.0);
        m_dot = n + kappa * std::sqrt(eta2) * (3.0 * ci * ci - 1.0);
    };
    const double ex = e * std::cos(w), ey = e * std::sin(w);
    cplx rc, wc, mc;
    rates(cplx(a), cplx(e * e), cplx(i), rc, wc, mc);
    const cplx ad = a * (1.0 + roe[0]);
    const cplx exd = ex + roe[2], eyd = ey + roe[3];
    const cplx id = i + roe[4];
    cplx rd, wd, md;
    rates(ad, exd * exd + eyd * eyd, id, rd, wd, md);
    return {cplx(0.0),           (md + wd) - (mc + wc) + (rd - rc) * std::cos(i),
            -eyd * wd + ey * wc, exd * wd - ex * wc,
            cplx(0.0),           (rd - rc) * std::sin(i)};
}

// The plant A_J2 at the chief's argument of perigee w, by complex step (h = 1e-30: the derivative to rounding).
mat6 plant(const constants& c, const elements& chief_mean, double w)
{
    mat6 A;
    const double h = 1e-30;
    for (int j = 0; j < 6; ++j) {
        std::array<cplx, 6> roe{};
        roe[static_cast<std::size_t>(j)] = cplx(0.0, h);
        const auto f = roe_rates(c, chief_mean.a, chief_mean.e, chief_mean.i, w, roe);
        for (int r = 0; r < 6; ++r) A(r, j) = f[static_cast<std::size_t>(r)].imag() / h;
    }
    return A;
}

// d/dt of the 9-state [roe, da_dot, dex_dot', dey_dot'] (eccentric: dex_dot' = (1 - e) da_dot, dey_dot' = 0).
vec9 rhs(const constants& c, const elements& cm, double t, const vec9& x, bool eccentric)
{
    const double kappa =
        0.75 * c.j2 * c.r_e * c.r_e * std::sqrt(c.mu / std::pow(cm.a, 7.0)) / std::pow(1.0 - cm.e * cm.e, 2.0);
    const double w = cm.argp + kappa * (5.0 * std::cos(cm.i) * std::cos(cm.i) - 1.0) * t;
    const state6 roe = x.head<6>();
    const double da_dot = x[6];
    const double dx = eccentric ? (1.0 - cm.e) * da_dot : x[7], dy = eccentric ? 0.0 : x[8];
    vec9 f = vec9::Zero();
    f.head<6>() = plant(c, cm, w) * roe;
    f[0] += da_dot;
    f[2] += std::cos(w) * dx - std::sin(w) * dy;
    f[3] += std::sin(w) * dx + std::cos(w) * dy;
    return f;
}

// The state at tau from x0 by RK4 at steps of at most T / 400.
vec9 integrate(const constants& c, const elements& cm, const vec9& x0, double tau, bool eccentric)
{
    const double T = two_pi / mean_motion(cm.a, c.mu);
    const int steps = std::max(1, static_cast<int>(std::ceil(400.0 * tau / T)));
    const double h = tau / steps;
    vec9 x = x0;
    for (int s = 0; s < steps; ++s) {
        const double t = s * h;
        const vec9 k1 = rhs(c, cm, t, x, eccentric);
        const vec9 k2 = rhs(c, cm, t + 0.5 * h, x + 0.5 * h * k1, eccentric);
        const vec9 k3 = rhs(c, cm, t + 0.5 * h, x + 0.5 * h * k2, eccentric);
        const vec9 k4 = rhs(c, cm, t + h, x + h * k3, eccentric);
        x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return x;
}

// The chiefs: test::j2_chiefs (e = 0.001 .. 0.7) and a near-circular and a circular LEO chief.
std::vector<test::orbit_case> chiefs()
{
    std::vector<test::orbit_case> v = test::j2_chiefs;
    v.push_back({"e=1e-4 i=97.8", {6.75e6, 1e-4, 97.8 * deg, 1.0, 2.5, 0.0}});
    v.push_back({"e=0 i=51.6", {6.78e6, 0.0, 51.6 * deg, 0.3, 0.0, 1.0}});
    return v;
}

// Options of model m: the defaults with the named ones replaced.
std::vector<double> options_of(const model_entry& m, std::initializer_list<std::pair<const char*, double>> set)
{
    std::vector<double> v = default_options(m);
    for (const auto& [name, value] : set) v.at(*option_index(m, name)) = value;
    return v;
}
double choice(const model_entry& m, drag_derivatives d)
{
    return *choice_value(m.options[*option_index(m, "derivatives")], drag_derivatives_names[static_cast<int>(d)]);
}

} // namespace

// The N x N STM stm(c, chief, tau) against the integration of the linear dynamics (N = 9: the full model; N = 7: the
// eccentric model, its state the first 7 of the integration's), every column (unit initial states), 1 and 15 orbits,
// each chief of chiefs(). Scale of the comparison: each column's norm; bound 1e-11. Returns the worst error.
template <int N, class Stm> double worst_stm_column_error(Stm stm, bool eccentric)
{
    double worst = 0.0;
    for (const auto& o : chiefs()) {
        const double T = two_pi / mean_motion(o.el.a, egm2008.mu);
        for (double orbits : {1.0, 15.0}) {
            const double tau = orbits * T;
            const Eigen::Matrix<double, N, N> phi = stm(egm2008, o.el, tau);
            for (int j = 0; j < N; ++j) {
                vec9 x0 = vec9::Zero();
                x0[j] = 1.0;
                const Eigen::Matrix<double, N, 1> ref = integrate(egm2008, o.el, x0, tau, eccentric).head<N>();
                const double err = (phi.col(j) - ref).norm() / ref.norm();
                worst = std::max(worst, err);
                EXPECT_LT(err, 1e-11) << o.name << " orbits " << orbits << " column " << j << "\nstm "
                                      << phi.col(j).transpose() << "\nref " << ref.transpose();
            }
        }
    }
    return worst;
}

// The 9 x 9 STM. Measured worst 1.1e-13 (printed).
TEST(koenig_j2_drag, stm_equals_the_integrated_linear_dynamics)
{
    const double worst = worst_stm_column_error<9>(koenig_j2_drag_stm, false);
    std::printf("koenig_j2_drag STM vs integrated linear dynamics: worst column error %.3g of the column's norm\n",
                worst);
}

// The 7 x 7 STM of the eccentric model (its drag column under the circularization constraint), for the chiefs it is
// for (e >= 0.05) and, as a statement about the formula, below. Measured worst 1.1e-13.
TEST(koenig_j2_drag_eccentric, stm_equals_the_integrated_linear_dynamics)
{
    const double worst = worst_stm_column_error<7>(koenig_j2_drag_eccentric_stm, true);
    std::printf("koenig_j2_drag_eccentric STM vs integrated linear dynamics: worst column error %.3g of the column's "
                "norm\n",
                worst);
}

// The dlambda entry of eq. C2 as the public koenig-roe implementation has it, (-3/4 n - 7/4 kappa eta P + 3/2 kappa e
// (1 - e) eta G P) tau^2, lacks the -kappa P (7/4 - 2 e (1 - e) G) tau^2 of the perigee's and the node's J2 rates
// (koenig_j2_drag_eccentric.hpp): against the integration of the linear dynamics it is off by 1e-3 of the entry
// (measured 2.3e-4 .. 1.3e-3, printed; bound > 1e-4), this model's entry by < 1e-12 (measured 6e-14).
TEST(koenig_j2_drag_eccentric, public_implementations_dlambda_entry_lacks_the_perigee_and_node_rates)
{
    for (const auto& o : chiefs()) {
        if (o.el.e < koenig_eccentric_min_e) continue;
        const double n = mean_motion(o.el.a, egm2008.mu);
        const double tau = 15.0 * two_pi / n;
        vec9 x0 = vec9::Zero();
        x0[6] = 1.0;
        const double ref = integrate(egm2008, o.el, x0, tau, true)[1];
        const double e = o.el.e, eta = std::sqrt(1.0 - e * e), G = 1.0 / (eta * eta);
        const double kappa = 0.75 * egm2008.j2 * egm2008.r_e * egm2008.r_e * n / (o.el.a * o.el.a) * G * G;
        const double P = 3.0 * std::cos(o.el.i) * std::cos(o.el.i) - 1.0;
        const double public_c1 =
            (-0.75 * n - 1.75 * kappa * eta * P + 1.5 * kappa * e * (1.0 - e) * eta * G * P) * tau * tau;
        const double ours = koenig_j2_drag_eccentric_column(egm2008, o.el, tau)[1];
        std::printf(
            "%-14s C2 dlambda entry after 15 orbits: this model %.3g, public form %.3g of the integrated %.6g\n",
            o.name, std::abs(ours - ref) / std::abs(ref), std::abs(public_c1 - ref) / std::abs(ref), ref);
        EXPECT_LT(std::abs(ours - ref), 1e-12 * std::abs(ref)) << o.name;
        EXPECT_GT(std::abs(public_c1 - ref), 1e-4 * std::abs(ref)) << o.name;
    }
}

// The plant of the reference is the J2 STM's: d Phi_J2 / d tau at tau = 0 (central difference of the closed form,
// step 1 s: truncation ~ (omega_dot h)^2 ~ 1e-13 of the rotation entries) equals the complex-step plant.
TEST(koenig_j2_drag, reference_plant_is_the_j2_stms)
{
    for (const auto& o : chiefs()) {
        const double h = 1.0;
        const mat6 d = (koenig_j2_stm(egm2008, o.el, h) - koenig_j2_stm(egm2008, o.el, -h)) / (2.0 * h);
        const mat6 A = plant(egm2008, o.el, o.el.argp);
        EXPECT_LT((d - A).norm(), 1e-11 * A.norm()) << o.name << "\nstm'\n" << d << "\nplant\n" << A;
    }
}

// The eccentric model's column is the 9-state's under the constraint: C = D [1, 1 - e, 0]^T (to rounding).
TEST(koenig_j2_drag_eccentric, column_is_the_9_state_under_the_circularization_constraint)
{
    for (const auto& o : chiefs())
        for (double orbits : {0.3, 1.0, 15.0}) {
            const double tau = orbits * two_pi / mean_motion(o.el.a, egm2008.mu);
            const drag_columns3 D = koenig_j2_drag_columns(egm2008, o.el, tau);
            const state6 expected = D.col(0) + (1.0 - o.el.e) * D.col(1);
            const state6 C = koenig_j2_drag_eccentric_column(egm2008, o.el, tau);
            EXPECT_LT((C - expected).norm(), 1e-15 * expected.norm()) << o.name << " orbits " << orbits;
        }
}

// J2 = 0: the Keplerian drag STM. da grows as da_dot tau, dlambda by -3/4 n da_dot tau^2 (the integral of
// -3/2 n da), de by tau R(omega) [dex_dot', dey_dot'] (no apsidal rotation): exactly these entries.
TEST(koenig_j2_drag, keplerian_limit)
{
    constants c = egm2008;
    c.j2 = 0.0;
    for (const auto& o : chiefs()) {
        const double n = mean_motion(o.el.a, c.mu);
        const double tau = 7.0 * two_pi / n;
        const drag_columns3 D = koenig_j2_drag_columns(c, o.el, tau);
        drag_columns3 K = drag_columns3::Zero();
        K(0, 0) = tau;
        K(1, 0) = -0.75 * n * tau * tau;
        K(2, 1) = std::cos(o.el.argp) * tau;
        K(3, 1) = std::sin(o.el.argp) * tau;
        K(2, 2) = -std::sin(o.el.argp) * tau;
        K(3, 2) = std::cos(o.el.argp) * tau;
        EXPECT_LT((D - K).norm(), 1e-15 * K.norm()) << o.name;
    }
}

// Drag derivatives zero: both models predict koenig_j2's states bit for bit, with mean_map on and off, derivatives =
// zero and derivatives = given with zero values, at 1 .. 15 orbits (the eccentric model for its chiefs, e >= 0.05).
TEST(koenig_j2_drag, zero_derivatives_reproduce_koenig_j2_exactly)
{
    std::mt19937_64 rng(24);
    for (const model_entry* m : {&koenig_j2_drag_model, &koenig_j2_drag_eccentric_model})
        for (const auto& o : test::j2_chiefs) {
            if (m == &koenig_j2_drag_eccentric_model && mean_from_osculating(egm2008, o.el).e < koenig_eccentric_min_e)
                continue; // NaN there (domain_boundary_at_e_0_05)
            const double n = mean_motion(o.el.a, egm2008.mu);
            for (double mean_map : {1.0, 0.0})
                for (drag_derivatives src : {drag_derivatives::zero, drag_derivatives::given}) {
                    const std::vector<double> opt =
                        options_of(*m, {{"mean_map", mean_map}, {"derivatives", choice(*m, src)}});
                    const std::vector<double> kopt{mean_map};
                    for (int s = 0; s < 4; ++s) {
                        const state6 rel0 = test::random_rel(rng, n, 2000.0);
                        for (double orbits : {0.0, 1.0, 7.5, 15.0}) {
                            const double t = orbits * two_pi / n;
                            const state6 a = predict(*m, egm2008, o.el, rel0, t, opt);
                            const state6 b = predict(koenig_j2_model, egm2008, o.el, rel0, t, kopt);
                            for (int j = 0; j < 6; ++j)
                                EXPECT_EQ(test::bits_of(a[j]), test::bits_of(b[j]))
                                    << m->name << " " << o.name << " mean_map " << mean_map << " t " << t;
                        }
                    }
                }
        }
}

// The model adds D(t) d to koenig_j2's mean ROE at t: the model's state is that of the drag columns' ROE rebuilt by
// koenig_j2's scalar back-map (koenig_state_at) to rounding (the batch path's lanes,
// kernels/src/models/koenig_j2_lanes.hpp, round differently: bound 64 eps a per orbit elapsed in position and 64 eps v
// in velocity, as koenig_j2.batch_equals_the_scalar_reference_to_rounding, measured below 16 and 30 there); and
// derivatives = gauss or fit read the lane inputs (equal to given with the same values, bit for bit), or give NaN
// without them.
TEST(koenig_j2_drag, prediction_is_koenig_j2_plus_the_drag_columns)
{
    const constants& c = egm2008;
    const auto& o = test::j2_chiefs[1]; // e = 0.05
    const double n = mean_motion(o.el.a, c.mu);
    const state6 rel0 = test::formation(c, o.el, 500.0);
    const std::array<double, 3> d{-3e-10, 2e-10, -1.5e-10};
    const std::vector<double> given =
        options_of(koenig_j2_drag_model, {{"derivatives", choice(koenig_j2_drag_model, drag_derivatives::given)},
                                          {"da_dot", d[0]},
                                          {"dex_dot", d[1]},
                                          {"dey_dot", d[2]}});
    const elements chief_mean = mean_from_osculating(c, o.el);
    const koenig_epoch ep = koenig_epoch_of(c, o.el, chief_mean, rel0, true);
    for (double orbits : {0.5, 3.0, 15.0}) {
        const double t = orbits * two_pi / n;
        const state6 s = predict(koenig_j2_drag_model, c, o.el, rel0, t, given);
        state6 roe_t = koenig_j2_stm(c, ep.chief_mean, t) * ep.roe;
        const drag_columns3 D = koenig_j2_drag_columns(c, ep.chief_mean, t);
        for (int q = 0; q < 3; ++q) roe_t += D.col(q) * d[static_cast<std::size_t>(q)];
        const state6 expected = koenig_state_at(c, ep, roe_t, t);
        constexpr double eps = std::numeric_limits<double>::epsilon();
        const double orbits_elapsed = 1.0 + orbits;
        EXPECT_LT((s - expected).head<3>().norm(), 64.0 * eps * o.el.a * orbits_elapsed) << "t " << t;
        EXPECT_LT((s - expected).tail<3>().norm(), 64.0 * eps * std::sqrt(c.mu / o.el.a) * orbits_elapsed) << "t " << t;
        EXPECT_GT((s - predict(koenig_j2_model, c, o.el, rel0, t)).head<3>().norm(), 1e-3) << "the drag adds nothing";
        for (drag_derivatives src : {drag_derivatives::gauss, drag_derivatives::fit}) {
            const std::vector<double> opt =
                options_of(koenig_j2_drag_model, {{"derivatives", choice(koenig_j2_drag_model, src)}});
            const state6 with = predict(koenig_j2_drag_model, c, o.el, rel0, t, opt, d);
            for (int j = 0; j < 6; ++j) EXPECT_EQ(test::bits_of(with[j]), test::bits_of(s[j]));
            const state6 without = predict(koenig_j2_drag_model, c, o.el, rel0, t, opt);
            EXPECT_TRUE(without.array().isNaN().all()) << without.transpose();
        }
    }
}

// The eccentric model's domain: NaN for a chief of mean e below 0.05, a prediction from 0.05 on; at the boundary it
// equals the 9-state model given the constrained derivatives (da_dot, (1 - e) da_dot, 0) (relative 1e-9 of the
// drag's effect: the two round the same column differently, and the back-map's rounding is ~1e-16 a).
TEST(koenig_j2_drag_eccentric, domain_boundary_at_e_0_05)
{
    const constants& c = egm2008;
    const double da_dot = -4e-10;
    for (double target_e : {0.049, 0.0505, 0.06}) {
        // A chief whose mean e is target_e (the mean map moves e by O(J2)): fixed-point corrections.
        elements osc{7.0e6, target_e, 51.6 * deg, 0.4, 1.0, 0.5};
        for (int it = 0; it < 8; ++it) osc.e += target_e - mean_from_osculating(c, osc).e;
        const double e_mean = mean_from_osculating(c, osc).e;
        ASSERT_NEAR(e_mean, target_e, 1e-10);
        const double n = mean_motion(osc.a, c.mu);
        const state6 rel0 = test::formation(c, osc, 800.0);
        const std::vector<double> ecc = options_of(
            koenig_j2_drag_eccentric_model,
            {{"derivatives", choice(koenig_j2_drag_eccentric_model, drag_derivatives::given)}, {"da_dot", da_dot}});
        const std::vector<double> nine =
            options_of(koenig_j2_drag_model, {{"derivatives", choice(koenig_j2_drag_model, drag_derivatives::given)},
                                              {"da_dot", da_dot},
                                              {"dex_dot", (1.0 - e_mean) * da_dot}});
        const std::vector<double> zero =
            options_of(koenig_j2_drag_model, {{"derivatives", choice(koenig_j2_drag_model, drag_derivatives::zero)}});
        for (double orbits : {1.0, 15.0}) {
            const double t = orbits * two_pi / n;
            const state6 a = predict(koenig_j2_drag_eccentric_model, c, osc, rel0, t, ecc);
            if (target_e < koenig_eccentric_min_e) {
                EXPECT_TRUE(a.array().isNaN().all()) << "e " << e_mean;
                continue;
            }
            const state6 b = predict(koenig_j2_drag_model, c, osc, rel0, t, nine);
            const state6 z = predict(koenig_j2_drag_model, c, osc, rel0, t, zero);
            ASSERT_TRUE(a.allFinite());
            EXPECT_LT((a - b).head<3>().norm(), 1e-9 * (b - z).head<3>().norm() + 1e-6)
                << "e " << e_mean << " t " << t << "\n"
                << a.transpose() << "\n"
                << b.transpose();
        }
    }
}

// A lane's bits do not depend on the batch it is in (lane inputs per lane, different in every lane), for both
// models, batches of 1, 2, 5, 16, 33 lanes, one and several output times.
TEST(koenig_j2_drag, lane_independent_of_batch)
{
    const constants& c = egm2008;
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const std::vector<double> t{0.0, 3000.0, 40000.0, 86400.0};
    for (const model_entry* m : {&koenig_j2_drag_model, &koenig_j2_drag_eccentric_model}) {
        const std::vector<double> opt = options_of(*m, {{"derivatives", choice(*m, drag_derivatives::gauss)}});
        const std::size_t k = m->needs.size();
        for (std::size_t n : {1u, 2u, 5u, 16u, 33u}) {
            std::vector<double> chief(6 * n), rel(6 * n), inputs(k * n), out(6 * n * t.size());
            std::vector<elements> ch(n);
            std::vector<state6> r(n);
            for (std::size_t i = 0; i < n; ++i) {
                ch[i] = {6.9e6 + 2e5 * u(rng), 0.07 + 0.01 * u(rng), (60.0 + 30.0 * u(rng)) * deg, u(rng), u(rng),
                         3.0 * u(rng)};
                r[i] = test::random_rel(rng, mean_motion(ch[i].a, c.mu), 1000.0);
                set_lane_elements({chief, n}, i, ch[i]);
                set_lane6({rel, n}, i, r[i]);
                for (std::size_t q = 0; q < k; ++q) inputs[q * n + i] = 1e-10 * u(rng);
            }
            predict_batch_times(*m, c, soa_cview{chief, n}, soa_cview{rel, n}, t, out, opt, soa_cview{inputs, n});
            for (std::size_t i = 0; i < n; ++i) {
                std::vector<double> li(k);
                for (std::size_t q = 0; q < k; ++q) li[q] = inputs[q * n + i];
                for (std::size_t kt = 0; kt < t.size(); ++kt) {
                    const state6 s = predict(*m, c, ch[i], r[i], t[kt], opt, li);
                    for (std::size_t j = 0; j < 6; ++j)
                        EXPECT_EQ(test::bits_of(out[(6 * kt + j) * n + i]),
                                  test::bits_of(s[static_cast<Eigen::Index>(j)]))
                            << m->name << " n " << n << " lane " << i;
                }
            }
        }
    }
}

// The registry entries: names, the mean_j2 chief input, the options (mean_map as koenig_j2's, the derivatives choice
// with zero / gauss / fit / given, default gauss) and the lane inputs each reads.
TEST(koenig_j2_drag, registry_entries)
{
    for (const model_entry* m : {&koenig_j2_drag_model, &koenig_j2_drag_eccentric_model}) {
        EXPECT_EQ(model_from_name(m->name), m);
        ASSERT_NE(koenig_drag_model_of(*m), nullptr);
        EXPECT_EQ(koenig_drag_model_of(*m)->n_inputs, m->needs.size());
        EXPECT_EQ(m->options[0].name, "mean_map");
        const model_option& d = m->options[*option_index(*m, "derivatives")];
        ASSERT_TRUE(d.is_choice());
        EXPECT_FALSE(d.is_switch());
        EXPECT_EQ(choice_name(d, d.default_value), "gauss");
        EXPECT_EQ(koenig_drag_source(*m, {}), drag_derivatives::gauss);
        for (std::size_t k = 0; k < drag_derivatives_names.size(); ++k)
            EXPECT_EQ(choice_value(d, drag_derivatives_names[k]), static_cast<double>(k));
        EXPECT_EQ(option_value_text(d, 2.0), "fit");
    }
    EXPECT_EQ(koenig_drag_model_of(koenig_j2_model), nullptr);
    EXPECT_EQ(koenig_j2_drag_eccentric_model.needs.size(), 1U);
    EXPECT_EQ(koenig_j2_drag_model.needs.size(), 3U);
    EXPECT_EQ(koenig_drag_model_of(koenig_j2_drag_eccentric_model)->min_e, 0.05);
}

// Both drag models' batch path against the scalar reference (koenig_epoch_of, koenig_j2_stm plus the drag columns,
// koenig_state_at) over the spread of support/j2_batch_reference.hpp with derivatives = given, mean_map = 1; the
// eccentric model's lanes of mean e < 0.05 are NaN among valid neighbours. Bounds as koenig_j2's (64 eps a and
// 64 eps v per orbit elapsed; measured: printed).
TEST(koenig_j2_drag, batch_equals_the_scalar_reference_to_rounding)
{
    const constants& c = egm2008;
    const std::array<double, 3> d{-3e-10, 2e-10, -1.5e-10};
    const std::vector<double> t = {0.0, 1234.5, 5800.0, 31900.0, 87000.0};
    for (const model_entry* m : {&koenig_j2_drag_model, &koenig_j2_drag_eccentric_model}) {
        const bool eccentric = m == &koenig_j2_drag_eccentric_model;
        auto cases = test::j2_batch_cases(c, {0.0, 0.001, 0.05, 0.07, 0.3, 0.7}, 1e3, 82);
        if (eccentric)
            for (auto& bc : cases)
                bc.valid = bc.valid && !(mean_from_osculating(c, bc.chief).e < koenig_eccentric_min_e);
        const std::vector<double> opt =
            eccentric ? options_of(*m, {{"derivatives", choice(*m, drag_derivatives::given)}, {"da_dot", d[0]}})
                      : options_of(*m, {{"derivatives", choice(*m, drag_derivatives::given)},
                                        {"da_dot", d[0]},
                                        {"dex_dot", d[1]},
                                        {"dey_dot", d[2]}});
        const auto reference = [&](const test::batch_case& bc, double tk) {
            const koenig_epoch ep = koenig_epoch_of(c, bc.chief, mean_from_osculating(c, bc.chief), bc.rel0, true);
            state6 roe_t = koenig_j2_stm(c, ep.chief_mean, tk) * ep.roe;
            if (eccentric) {
                roe_t += koenig_j2_drag_eccentric_column(c, ep.chief_mean, tk) * d[0];
            } else {
                const drag_columns3 D = koenig_j2_drag_columns(c, ep.chief_mean, tk);
                for (int q = 0; q < 3; ++q) roe_t += D.col(q) * d[static_cast<std::size_t>(q)];
            }
            return koenig_state_at(c, ep, roe_t, tk);
        };
        test::expect_batch_near_reference(*m, c, cases, t, reference, {64.0, 64.0}, opt);
    }
}
