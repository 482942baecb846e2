// Tests of relmc/kernels/models/koenig_j2.hpp: the Koenig, Guffanti & D'Amico (2017) J2 state transition matrix in mean
// quasi-nonsingular ROE, and the model built on it.
//
// References, each independent of the STM's closed form:
//  - the exact secular J2 flow of the mean elements (j2_secular_advance: the classical rates,
//  tests/kernels/elements/test_j2_mean_rates),
//    differentiated by central differences (each STM entry) and propagated nonlinearly (the STM's error is
//    O(|roe|^2));
//  - Yamanaka-Ankersen (yamanaka_ankersen.hpp) for J2 = 0: equal to first order in the separation;
//  - the engine's J2 truth (the default RKN 8(6), tolerances from accuracy 1e-9): the error stays bounded where the
//  J2-free models
//    (cw, yamanaka_ankersen) drift.
#include "relmc/kernels/models/koenig_j2.hpp"

#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/elements/j2_mean_elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/elements/roe.hpp"
#include "relmc/kernels/models/cw.hpp"
#include "relmc/kernels/models/yamanaka_ankersen.hpp"

#include "support/j2_batch_reference.hpp"
#include "support/j2_model_cases.hpp"
#include "support/model_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace relmc;

namespace {

using test::formation;

// The registered model through the registry's dispatch (models.hpp), one lane at one time.
state6 koenig_j2_at(const constants& c, const elements& chief0, const state6& rel0_H, double t)
{
    return predict(koenig_j2_model, c, chief0, rel0_H, t);
}

const std::vector<test::orbit_case>& chiefs = test::j2_chiefs;

// The exact secular flow of the mean ROE over tau: both spacecraft's mean elements advanced at their own rates.
state6 secular_roe_flow(const constants& c, const elements& chief_mean, const state6& roe0, double tau)
{
    const elements dep = elements_from_roe(chief_mean, roe0);
    return roe_from_elements(j2_secular_advance(c, chief_mean, tau), j2_secular_advance(c, dep, tau));
}

} // namespace

// Each STM entry against central differences of the exact secular flow (step 1e-7: truncation ~1e-14 relative,
// rounding ~1e-16 * 1e2 rad / 1e-7 ~ 1e-7 absolute on the dlambda row's O(1e2) phase). Over 15 orbits, bound 1e-6 of
// the column's norm (the largest column, da's, is ~1e2: its dlambda entry -3/2 n tau).
TEST(koenig_j2, stm_is_the_jacobian_of_the_secular_j2_flow)
{
    for (const auto& o : chiefs) {
        const double T = two_pi / mean_motion(o.el.a, egm2008.mu);
        for (double orbits : {1.0, 15.0}) {
            const double tau = orbits * T;
            const mat6 phi = koenig_j2_stm(egm2008, o.el, tau);
            const double h = 1e-7;
            for (int j = 0; j < 6; ++j) {
                state6 dp = state6::Zero(), dm = state6::Zero();
                dp[j] = h;
                dm[j] = -h;
                const state6 fd =
                    (secular_roe_flow(egm2008, o.el, dp, tau) - secular_roe_flow(egm2008, o.el, dm, tau)) / (2.0 * h);
                EXPECT_LT((fd - phi.col(j)).norm(), 1e-6 * std::max(1.0, phi.col(j).norm()))
                    << o.name << " orbits " << orbits << " column " << j << "\nfd " << fd.transpose() << "\nstm "
                    << phi.col(j).transpose();
            }
        }
    }
}

// The STM against the nonlinear secular propagation of the mean ROE: the difference is second order in |roe|
// (dividing roe0 by 10 divides the relative error by 10: measured ratios printed, bound 8-12), and at |roe| ~ 1e-4
// (700 m in LEO) after 15 orbits it is below 1e-3 of |roe| ... the da-driven along-track drift dominates.
TEST(koenig_j2, stm_error_against_the_secular_flow_is_second_order)
{
    for (const auto& o : chiefs) {
        const double tau = 15.0 * two_pi / mean_motion(o.el.a, egm2008.mu);
        state6 dir;
        dir << 0.3, -0.5, 0.4, -0.2, 0.6, 0.35;
        double prev = 0.0;
        for (double s : {1e-3, 1e-4, 1e-5}) {
            const state6 roe0 = s * dir;
            const state6 exact = secular_roe_flow(egm2008, o.el, roe0, tau);
            const state6 lin = koenig_j2_stm(egm2008, o.el, tau) * roe0;
            const double rel = (exact - lin).norm() / exact.norm();
            std::printf("%-14s |roe0| %.0e: STM vs secular flow after 15 orbits %.3g of |roe|\n", o.name, s, rel);
            if (prev > 0.0) {
                EXPECT_GT(prev / rel, 8.0) << o.name;
                EXPECT_LT(prev / rel, 12.0) << o.name;
            }
            prev = rel;
        }
        EXPECT_LT(prev, 1e-4) << o.name;
    }
}

// J2 = 0: mean = osculating and the STM is the Keplerian one (only dlambda drifts, by -3/2 n tau da): the model is the
// linearized two-body solution, so it equals Yamanaka-Ankersen to first order in the separation: their difference
// relative to the separation falls 10x per 10x separation (measured 9.98-10.02, printed; bound 8-12). At 100 m it is
// 4.7e-4 .. 9.3e-4 of the separation for e <= 0.3 and 0.37 at e = 0.7, where Yamanaka-Ankersen's own second-order
// error is large (the formation spans 350 m at perigee and several km at apogee). For da = 0 the linearization drops
// out entirely: the model is exact two-body motion, checked against Kepler propagation of both spacecraft
// (kepler_propagate) to 1e-6 of the separation (rounding of the element conversions).
TEST(koenig_j2, keplerian_case_matches_yamanaka_ankersen_to_first_order)
{
    constants c = egm2008;
    c.j2 = 0.0;
    for (const auto& o : chiefs) {
        const double n = mean_motion(o.el.a, c.mu);
        const state6 rv_c = cartesian_from_elements(o.el, c.mu);
        double prev = 0.0;
        for (double rho : {1e4, 1e3, 1e2}) {
            const state6 rel0 = formation(c, o.el, rho);
            const state6 rv_d =
                inertial_from_relative(rv_c, rel0, lvlh_from_elements(o.el, c.mu), velocity_frame::osculating);
            double worst = 0.0, worst_kepler = 0.0;
            for (int k = 1; k <= 30; ++k) {
                const double t = 0.5 * k * two_pi / n;
                const state6 kj = koenig_j2_at(c, o.el, rel0, t);
                const state6 d = kj - predict(yamanaka_ankersen_model, c, o.el, rel0, t);
                worst = std::max(worst, d.head<3>().norm() / rho);
                const state6 rc = kepler_propagate(rv_c, c.mu, t);
                const state6 kepler = relative_from_inertial(rc, kepler_propagate(rv_d, c.mu, t), lvlh_from_chief(rc));
                worst_kepler = std::max(worst_kepler, (kj - kepler).head<3>().norm() / rho);
            }
            std::printf("%-14s rho %.0e m, 15 orbits: |koenig_j2 - yamanaka_ankersen| / rho %.3g, |koenig_j2 - "
                        "kepler| / rho %.3g\n",
                        o.name, rho, worst, worst_kepler);
            EXPECT_LT(worst_kepler, 1e-6) << o.name << " rho " << rho;
            if (prev > 0.0) {
                EXPECT_GT(prev / worst, 8.0) << o.name;
                EXPECT_LT(prev / worst, 12.0) << o.name;
            }
            prev = worst;
        }
        EXPECT_LT(prev, o.el.e < 0.5 ? 2e-3 : 0.5) << o.name;
    }
}

// Under J2 truth the model's error stays bounded where cw and yamanaka_ankersen drift. 1 km formation (osculating
// da = 0), 10 orbits, worst position error relative to the separation scale (printed): measured koenig_j2 1.3e-4 ..
// 1.6e-3, yamanaka_ankersen 0.066 .. 4.5, cw 0.29 .. 800. Bounds: koenig_j2 < 5e-3, and at least 30x below
// yamanaka_ankersen.
TEST(koenig_j2, bounded_error_under_j2_truth_where_j2_free_models_drift)
{
    for (const auto& o : chiefs) {
        const test::j2_truth_errors e = test::worst_errors_under_j2_truth(koenig_j2_at, egm2008, o.el, 1e3, 10.0);
        std::printf("%-14s 1 km, 10 orbits, worst position error / separation: koenig_j2 %.3g, yamanaka_ankersen %.3g, "
                    "cw %.3g\n",
                    o.name, e.model, e.yamanaka_ankersen, e.cw);
        EXPECT_LT(e.model, 5e-3) << o.name;
        EXPECT_LT(30.0 * e.model, e.yamanaka_ankersen) << o.name;
    }
}

// The option mean_map (models.hpp). Without J2 the mean-element map is the identity, so both settings agree to
// rounding (the option changes the maps, not the STM; bound 1e-9 of the separation, rounding of the element round
// trips is ~1e-12). Under J2 truth the map is what holds the deputy's mean drift: 1 km formation, 10 orbits, worst
// position error / separation (printed), measured with mean_map = 1: 1.3e-4 .. 1.6e-3, with mean_map = 0: 0.068 ..
// 2.1 (250x .. 1300x more; docs/studies.md quotes them); bound: the map at least 50x better on every chief.
TEST(koenig_j2, mean_map_option_what_the_map_is_worth)
{
    const std::vector<double> off = {0.0};
    constants c0 = egm2008;
    c0.j2 = 0.0;
    for (const auto& o : chiefs) {
        const state6 rel0 = formation(c0, o.el, 1e3);
        const double n = mean_motion(o.el.a, c0.mu);
        for (int k = 1; k <= 10; ++k) {
            const double t = 1.5 * k * two_pi / n;
            const state6 d = predict(koenig_j2_model, c0, o.el, rel0, t, off) - koenig_j2_at(c0, o.el, rel0, t);
            EXPECT_LT(d.head<3>().norm(), 1e-9 * 1e3) << o.name << " t " << t;
        }
    }
    for (const auto& o : chiefs) {
        const auto osculating_as_mean = [&](const constants& c, const elements& chief0, const state6& rel0_H,
                                            double t) { return predict(koenig_j2_model, c, chief0, rel0_H, t, off); };
        const double with_map = test::worst_errors_under_j2_truth(koenig_j2_at, egm2008, o.el, 1e3, 10.0).model;
        const double without = test::worst_errors_under_j2_truth(osculating_as_mean, egm2008, o.el, 1e3, 10.0).model;
        std::printf("%-14s 1 km, 10 orbits, worst position error / separation: mean_map = 1 %.3g, mean_map = 0 %.3g\n",
                    o.name, with_map, without);
        EXPECT_LT(50.0 * with_map, without) << o.name;
    }
}

// Every entry point through the dispatch (models.hpp: the registration) gives a lane the scalar call's bits, wherever
// the lane sits in a batch (the lane driver's indexing of the structure-of-arrays layout and of the sink's blocks).
TEST(koenig_j2, lane_independent_of_batch_position_and_length_through_dispatch)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    test::expect_lane_independent_of_batch(
        koenig_j2_model, egm2008,
        [&](std::mt19937_64& rng) {
            const double e = 0.0 + 0.6 * u(rng);
            return elements{(6.9e6 + 1e6 * u(rng)) / (1.0 - e),
                            e,
                            (20.0 + 30.0 * u(rng)) * deg,
                            6.0 * u(rng),
                            6.0 * u(rng),
                            6.0 * u(rng)};
        },
        500.0, 71);
}

// The batch path (vector lanes, kernels/src/models/koenig_j2_lanes.hpp) against the scalar reference composed of the
// public scalar functions (koenig_epoch_of, koenig_j2_stm, koenig_state_at: the per-lane code the kernel ran before),
// over e = 0 .. 0.7, i = 10 .. 140 deg, random angles, 1 km, t = 0 .. 87000 s, both settings of mean_map, with invalid
// lanes in the batch (support/j2_batch_reference.hpp). The two differ in rounding only: the lanes carry M with the
// Kepler solution's sin E, cos E instead of f, reduce M to [-pi, pi], use libmvec's atan2 and the own sincos
// (<= 4 and 1.5 ulp) where the scalar code calls libm, and take what the maps move by O(J2) from the unmoved set
// (j2_mean_elements_simd.hpp: near Kepler solutions, angle sums, atan series). Measured worst (printed): 14.1 eps a
// and 24.7 eps v per orbit elapsed (15 and 26 before the fast paths; support/j2_batch_reference.hpp's units; 125
// eps a = 2e-7 m at 15 orbits of a 7000 km chief, most of it the scalar reference's unreduced M); bounds 64 of each.
TEST(koenig_j2, batch_equals_the_scalar_reference_to_rounding)
{
    const constants& c = egm2008;
    const auto cases = test::j2_batch_cases(c, {0.0, 0.001, 0.05, 0.3, 0.7}, 1e3, 81);
    const std::vector<double> t = {0.0, 1234.5, 5800.0, 31900.0, 87000.0};
    for (double mean_map : {1.0, 0.0}) {
        const auto reference = [&](const test::batch_case& bc, double tk) {
            const koenig_epoch ep =
                koenig_epoch_of(c, bc.chief, mean_from_osculating(c, bc.chief), bc.rel0, mean_map != 0.0);
            return koenig_state_at(c, ep, koenig_j2_stm(c, ep.chief_mean, tk) * ep.roe, tk);
        };
        test::expect_batch_near_reference(koenig_j2_model, c, cases, t, reference, {64.0, 64.0}, {mean_map});
    }
}

// The same where the lanes' fast paths fall back (j2_mean_elements_simd.hpp solve_kepler_near, sincos_turned,
// atan2_small): 50 km separations (the deputy's eccentric anomaly up to ~7e-3 from the chief's, beyond the two Halley
// steps' range: solve_kepler's root) and e = 0.5, 0.7 (the equation of the centre's atan2) beside e = 0 and 0.001
// (the map turns M by O(1): atan2 and sincos), so that blocks mix lanes on either path; each lane keeps the bits it
// has alone (support/j2_batch_reference.hpp). Measured worst (printed) 15 eps a, 28.4 eps v per orbit; bounds 64 as
// above. (At e = 0.9 the velocity reaches ~370 eps v in these units, whose v = sqrt(mu / a) is 4.4x below the perigee
// speed there, with the fast paths as without them: measured with every lane forced onto the fallbacks.)
TEST(koenig_j2, batch_equals_the_scalar_reference_where_the_fast_paths_fall_back)
{
    const constants& c = egm2008;
    const auto cases = test::j2_batch_cases(c, {0.0, 0.001, 0.1, 0.5, 0.7}, 5e4, 91);
    const std::vector<double> t = {0.0, 2345.6, 31900.0, 87000.0};
    const auto reference = [&](const test::batch_case& bc, double tk) {
        const koenig_epoch ep = koenig_epoch_of(c, bc.chief, mean_from_osculating(c, bc.chief), bc.rel0, true);
        return koenig_state_at(c, ep, koenig_j2_stm(c, ep.chief_mean, tk) * ep.roe, tk);
    };
    test::expect_batch_near_reference(koenig_j2_model, c, cases, t, reference, {64.0, 64.0}, {1.0});
}
