// Tests of relmc/kernels/models/gim_alfriend.hpp: the Gim & Alfriend (2003) structure Sigma D Phi_mean D^-1 Sigma^-1.
//
// References: (1) J2 = 0: D = I and the STM is the two-body linearization about the chief, which the Yamanaka-Ankersen
// STM (an independent closed form, yamanaka_ankersen.hpp) also is; (2) with J2, koenig_j2 (exact maps, linear ROE
// dynamics) agrees with it to first order in the separation; (3) the engine's J2 truth.
#include "relmc/kernels/models/gim_alfriend.hpp"

#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/elements/j2_mean_elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/elements/roe.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"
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
state6 gim_alfriend_at(const constants& c, const elements& chief0, const state6& rel0_H, double t)
{
    return predict(gim_alfriend_model, c, chief0, rel0_H, t);
}

// The registered model through the registry's dispatch (models.hpp), one lane at one time.
state6 koenig_j2_at(const constants& c, const elements& chief0, const state6& rel0_H, double t)
{
    return predict(koenig_j2_model, c, chief0, rel0_H, t);
}

const std::vector<test::orbit_case>& chiefs = test::j2_chiefs;

} // namespace

// J2 = 0: equal to the Yamanaka-Ankersen STM. Entries compared per block in the units of the state (position rows in
// m per m or per m/s times n...): the STMs are scaled by diag(1, 1, 1, 1/n, 1/n, 1/n) on both sides so every entry is
// dimensionless, then the difference is bounded by 1e-7 of the scaled matrix's norm over 15 orbits (measured: printed;
// the 1 / e of Sigma at e = 0.001 costs ~3 digits of the ~1e-13 of the element algebra).
TEST(gim_alfriend, keplerian_case_is_the_yamanaka_ankersen_stm)
{
    constants c = egm2008;
    c.j2 = 0.0;
    for (const auto& o : chiefs) {
        const double n = mean_motion(o.el.a, c.mu);
        mat6 S = mat6::Identity();
        for (int j = 3; j < 6; ++j) S(j, j) = 1.0 / n;
        double worst = 0.0;
        for (double orbits : {0.3, 1.0, 7.5, 15.0}) {
            const double t = orbits * two_pi / n;
            const mat6 ga = S * gim_alfriend_stm(c, o.el, t) * S.inverse();
            const mat6 ya = S * yamanaka_ankersen_stm(c.mu, o.el.a, o.el.e, o.el.f, t) * S.inverse();
            worst = std::max(worst, (ga - ya).norm() / ya.norm());
        }
        std::printf("%-14s J2 = 0: |gim_alfriend - yamanaka_ankersen STM| / |STM| %.3g\n", o.name, worst);
        EXPECT_LT(worst, 1e-7) << o.name;
    }
}

// With J2: koenig_j2 (exact maps) and gim_alfriend (linearized maps) share the mean dynamics, so they differ at second
// order in the separation only: dividing it by 10 divides the difference / separation by at least 8 (measured
// 9.9-15), and at 100 m over 15 orbits it is 5e-4 .. 8e-4 of the separation for e <= 0.3 (bound 2e-3) and 0.40 at
// e = 0.7 (bound 0.5), the size of Yamanaka-Ankersen's own second-order error there (test_koenig_j2.cpp).
TEST(gim_alfriend, agrees_with_koenig_j2_to_first_order)
{
    const constants c = egm2008;
    for (const auto& o : chiefs) {
        const double n = mean_motion(o.el.a, c.mu);
        double prev = 0.0;
        for (double rho : {1e4, 1e3, 1e2}) {
            const state6 rel0 = formation(c, o.el, rho);
            double worst = 0.0;
            for (int k = 1; k <= 30; ++k) {
                const double t = 0.5 * k * two_pi / n;
                const state6 d = gim_alfriend_at(c, o.el, rel0, t) - koenig_j2_at(c, o.el, rel0, t);
                worst = std::max(worst, d.head<3>().norm() / rho);
            }
            std::printf("%-14s rho %.0e m: |gim_alfriend - koenig_j2| / rho over 15 orbits %.3g\n", o.name, rho, worst);
            if (prev > 0.0) {
                EXPECT_GT(prev / worst, 8.0) << o.name;
            }
            prev = worst;
        }
        EXPECT_LT(prev, o.el.e < 0.5 ? 2e-3 : 0.5) << o.name;
    }
}

// Under J2 truth (1 km formation, 10 orbits) the error stays bounded where yamanaka_ankersen drifts (measured:
// printed, gim_alfriend 4.3e-3 .. 6.4e-3 of the separation for e <= 0.3 against yamanaka_ankersen's 0.066 .. 0.23;
// the linearized maps' O(rho^2) error in da becomes an along-track drift, which koenig_j2's exact maps do not have).
// Bounds for e <= 0.3: < 1e-2 of the separation and 10x below yamanaka_ankersen. At e = 0.7 this formation (several km
// at apogee) is beyond both linearizations: measured 2.6 against yamanaka_ankersen's 4.5 (koenig_j2: 1.6e-3); only
// gim_alfriend < yamanaka_ankersen is asserted there.
TEST(gim_alfriend, bounded_error_under_j2_truth)
{
    for (const auto& o : chiefs) {
        const test::j2_truth_errors e = test::worst_errors_under_j2_truth(gim_alfriend_at, egm2008, o.el, 1e3, 10.0);
        std::printf("%-14s 1 km, 10 orbits, worst position error / separation: gim_alfriend %.3g, yamanaka_ankersen "
                    "%.3g\n",
                    o.name, e.model, e.yamanaka_ankersen);
        if (o.el.e < 0.5) {
            EXPECT_LT(e.model, 1e-2) << o.name;
            EXPECT_LT(10.0 * e.model, e.yamanaka_ankersen) << o.name;
        } else {
            EXPECT_LT(e.model, e.yamanaka_ankersen) << o.name;
        }
    }
}

// Every entry point through the dispatch (models.hpp: the registration) gives a lane the scalar call's bits, wherever
// the lane sits in a batch (the lane driver's indexing of the structure-of-arrays layout and of the sink's blocks).
TEST(gim_alfriend, lane_independent_of_batch_position_and_length_through_dispatch)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    test::expect_lane_independent_of_batch(
        gim_alfriend_model, egm2008,
        [&](std::mt19937_64& rng) {
            const double e = 0.01 + 0.6 * u(rng);
            return elements{(6.9e6 + 1e6 * u(rng)) / (1.0 - e),
                            e,
                            (20.0 + 30.0 * u(rng)) * deg,
                            6.0 * u(rng),
                            6.0 * u(rng),
                            6.0 * u(rng)};
        },
        500.0, 72);
}

// The batch path (vector lanes: D(t) Phi x0 as a central difference along Phi x0, kernels/src/models/gim_alfriend.cpp)
// against the scalar reference: gim_alfriend_stm (the full Jacobians D(t), D(t0) by central differences in each unit
// direction, the matrix products) times rel0, in the rotating convention of the J2 frame at the chief's osculating
// state (lvlh_from_chief with two_body_j2()). Spread of support/j2_batch_reference.hpp, with the e = 0 chiefs invalid
// (Sigma(t0) divides by e: NaN) among valid neighbours. Both forms take the derivative of the map by central
// differences of step 1e-6 in the mean ROE, whose rounding (~1e-16 of the elements over 2e-6, and in the scalar form
// ulp(M) of its unreduced mean anomaly, 1.4e-14 at 15 orbits, over 2e-6) is 1e-10 .. 1e-8 of D's entries, which
// Sigma's 1 / e and the e = 0.7 orbit's conditioning amplify: the two differ by that, not by the last bits. Measured
// worst (printed) 9.4e-8 of the reference's norm (velocity, e = 0.7, t = 0; positions <= 2.5e-8); bound 5e-7.
TEST(gim_alfriend, batch_equals_the_scalar_reference_to_the_jacobians_rounding)
{
    const constants& c = egm2008;
    auto cases = test::j2_batch_cases(c, {0.0, 0.001, 0.05, 0.3, 0.7}, 1e3, 83);
    for (auto& bc : cases) bc.valid = bc.valid && bc.chief.e > 0.0;
    const std::vector<double> t = {0.0, 1234.5, 5800.0, 31900.0, 87000.0};
    const auto reference = [&](const test::batch_case& bc, double tk) {
        const elements mean_t = j2_secular_advance(c, mean_from_osculating(c, bc.chief), tk);
        const state6 rv_c = cartesian_from_elements(osculating_from_mean(c, mean_t), c.mu);
        return convert_velocity(gim_alfriend_stm(c, bc.chief, tk) * bc.rel0, velocity_frame::osculating,
                                velocity_frame::rotating, lvlh_from_chief(c, two_body_j2(), tk, rv_c).omega_HN_H);
    };
    test::expect_batch_near_reference(gim_alfriend_model, c, cases, t, reference, {0.0, 0.0, 5e-7});
}
