// Tests of relmc/kernels/models/cw.hpp: the Clohessy-Wiltshire closed form (Zhang et al. 2002 eq. (11)) and the
// no-drift rule.
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/models/cw.hpp"

#include "support/model_test_support.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace relmc;
using relmc::test::random_rel;

namespace {

using mat6l = Eigen::Matrix<long double, 6, 6>;

// Independent reference: exp(A t) of the CW system matrix A (first-order form of the CW ODEs
//   x'' = 2 n y' + 3 n^2 x,  y'' = -2 n x',  z'' = -n^2 z)
// in long double (64-bit mantissa, eps_ld = 1.1e-19). The system is made dimensionless first (time unit 1/n,
// velocities divided by n) so that every entry of A is O(1); exp(A tau) is then computed by scaling and squaring a
// 30-term Taylor series: with |A tau / 2^s| <= 0.5 the Taylor remainder is < 3^31 0.5^31 / 31! ~ 1e-27 relative,
// and s <= 9 squarings for tau <= 70 multiply the round-off by at most ~2^9: <= 1e-16 relative, i.e. the reference
// carries 16 correct digits. Finally Phi = D^-1 exp(A tau) D with D = diag(1, 1, 1, 1/n, 1/n, 1/n).
mat6l cw_expm_reference(long double n, long double t)
{
    mat6l A = mat6l::Zero();
    A(0, 3) = A(1, 4) = A(2, 5) = 1.0L;
    A(3, 0) = 3.0L;
    A(3, 4) = 2.0L;
    A(4, 3) = -2.0L;
    A(5, 2) = -1.0L;
    mat6l At = A * (n * t);
    int s = 0;
    while (At.cwiseAbs().rowwise().sum().maxCoeff() > 0.5L) {
        At /= 2.0L;
        ++s;
    }
    mat6l term = mat6l::Identity();
    mat6l sum = mat6l::Identity();
    for (int k = 1; k <= 30; ++k) {
        term = term * At / static_cast<long double>(k);
        sum += term;
    }
    for (int k = 0; k < s; ++k) sum = sum * sum;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            if (i < 3 && j >= 3) sum(i, j) /= n; // position from velocity: [s]
            if (i >= 3 && j < 3) sum(i, j) *= n; // velocity from position: [1/s]
        }
    return sum;
}

} // namespace

// 16-digit reference: eq. (11) equals exp(A t) rel0 computed in long double.
TEST(cw, equals_long_double_matrix_exponential)
{
    const double a = 7.5e6;
    const double n = mean_motion(a, zhang2002.mu);
    std::mt19937_64 rng(11);
    double worst = 0.0;
    for (double t : {0.0, 1.0, 100.0, 1234.5, 6000.0, 3.0e4, 6.3e4}) {
        const mat6l ref_stm = cw_expm_reference(static_cast<long double>(n), static_cast<long double>(t));
        for (int k = 0; k < 20; ++k) {
            const state6 rel0 = random_rel(rng, n, 1.0e4);
            const Eigen::Matrix<long double, 6, 1> ref = ref_stm * rel0.cast<long double>();
            const state6 got = cw_propagate(n, rel0, t);
            const state6 got_stm = cw_stm(n, t) * rel0;
            // Scale: position of the size (|r0| + |v0| / n) (1 + 3 n t) (the secular term), velocity that times n.
            const double scale = (rel0.head<3>().norm() + rel0.tail<3>().norm() / n) * (1.0 + 3.0 * n * t);
            for (int j = 0; j < 6; ++j) {
                const double sj = j < 3 ? scale : n * scale;
                const double err = std::abs(static_cast<double>(ref[j] - static_cast<long double>(got[j]))) / sj;
                const double err_stm =
                    std::abs(static_cast<double>(ref[j] - static_cast<long double>(got_stm[j]))) / sj;
                worst = std::max({worst, err, err_stm});
            }
        }
        if (t == 1234.5) {
            // One value printed with 17 digits for the record (state rel0 = [100, -50, 20, 0.1, -0.2, 0.05]).
            state6 r0;
            r0 << 100.0, -50.0, 20.0, 0.1, -0.2, 0.05;
            const Eigen::Matrix<long double, 6, 1> ref = ref_stm * r0.cast<long double>();
            const state6 got = cw_propagate(n, r0, t);
            std::printf("cw reference at t = 1234.5 s, a = 7500 km: y = %.17Lg m (kernel %.17g), vy = %.17Lg m/s "
                        "(kernel %.17g)\n",
                        ref[1], got[1], ref[4], got[4]);
        }
    }
    std::printf("cw vs long double expm: worst error %.3g of (|r0| + |v0| / n) (1 + 3 n t)\n", worst);
    // A few double roundings of terms of the size of the scale: 1e-15 is ~5 eps.
    EXPECT_LT(worst, 1e-15);
}

// The closed form satisfies the CW ODEs: central differences of the position and of the velocity output.
TEST(cw, satisfies_cw_equations)
{
    const double n = mean_motion(7.0e6, egm2008.mu);
    std::mt19937_64 rng(12);
    for (int k = 0; k < 20; ++k) {
        const state6 rel0 = random_rel(rng, n, 1.0e3);
        for (double t : {0.0, 500.0, 3000.0, 20000.0}) {
            const double h = 0.5; // [s] n h ~ 5e-4
            const state6 m = cw_propagate(n, rel0, t - h);
            const state6 c = cw_propagate(n, rel0, t);
            const state6 p = cw_propagate(n, rel0, t + h);
            const state6 acc = (p - 2.0 * c + m) / (h * h);
            const state6 vel = (p - m) / (2.0 * h);
            // Size of the motion: S = (|r0| + |v0| / n) (1 + 3 n t); accelerations are ~n^2 S, velocities ~n S.
            const double S = (rel0.head<3>().norm() + rel0.tail<3>().norm() / n) * (1.0 + 3.0 * n * t);
            // Central differences: truncation (n h)^2 / 12 ~ 2e-8 relative; round-off of the second difference
            // 4 eps S / h^2 ~ 1e-8 n^2 S. Tolerance 1e-6 of the size.
            EXPECT_NEAR(acc[0], 2.0 * n * c[4] + 3.0 * n * n * c[0], 1e-6 * n * n * S);
            EXPECT_NEAR(acc[1], -2.0 * n * c[3], 1e-6 * n * n * S);
            EXPECT_NEAR(acc[2], -n * n * c[2], 1e-6 * n * n * S);
            // Velocity output is the derivative of the position output.
            for (int j = 0; j < 3; ++j) EXPECT_NEAR(vel[j], c[j + 3], 1e-6 * n * S);
        }
    }
}

TEST(cw, stm_composes_and_matches_propagate)
{
    const double n = mean_motion(6.9e6, egm2008.mu);
    // Phi(t1 + t2) = Phi(t2) Phi(t1): the group property of a state transition matrix (exact up to round-off).
    const mat6 p12 = cw_stm(n, 1700.0) * cw_stm(n, 2300.0);
    const mat6 p = cw_stm(n, 4000.0);
    EXPECT_LT((p12 - p).cwiseAbs().maxCoeff(), 1e-12 * p.cwiseAbs().maxCoeff());
    EXPECT_LT((cw_stm(n, 0.0) - mat6::Identity()).norm(), 1e-300);
}

TEST(cw, batch_equals_scalar)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    test::expect_batch_equals_scalar(
        cw_model, egm2008,
        [&](std::mt19937_64& rng) { return elements{6.8e6 + 3.0e7 * u(rng), 0.3 * u(rng), 1.0, 2.0, 3.0, 4.0}; }, 1.0e3,
        4321.0, 13);
}

// cw_no_drift: vy = -2 n x, and with it the secular term of eq. (11) vanishes: the state returns after one period.
TEST(cw, no_drift_rule_removes_secular_term)
{
    const elements chief{7.5e6, 0.0, 0.5, 0.1, 0.2, 0.3};
    const double n = mean_motion(chief.a, zhang2002.mu);
    std::mt19937_64 rng(14);
    for (int k = 0; k < 10; ++k) {
        const state6 rel = cw_no_drift_rule(zhang2002, chief, random_rel(rng, n, 1.0e3), {});
        EXPECT_DOUBLE_EQ(rel[4], -2.0 * n * rel[0]);
        const state6 back = cw_propagate(n, rel, two_pi / n);
        // After one period only round-off of terms of size |rho| remains (sin(2 pi) ~ 2e-16 times 1e3 m).
        EXPECT_LT((back - rel).head<3>().norm(), 1e-9 * rel.head<3>().norm());
    }
}

// A lane's bits do not depend on its position in a batch, the batch length or the batch form (support header).
TEST(cw, lane_independent_of_batch_position_and_length)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    test::expect_lane_independent_of_batch(
        cw_model, egm2008,
        [&](std::mt19937_64& rng) { return elements{6.8e6 + 3.0e7 * u(rng), 0.0, 1.0, 2.0, 3.0, 4.0}; }, 1.0e3, 113);
}

// cw_propagate with n and cw_predict with the a of that n run the same code: identical bits.
TEST(cw, propagate_equals_predict)
{
    const elements chief{7.1e6, 0.0, 0.5, 0.1, 0.2, 0.3};
    std::mt19937_64 rng(114);
    const double n = mean_motion(chief.a, egm2008.mu);
    for (int k = 0; k < 20; ++k) {
        const state6 rel = random_rel(rng, n, 1.0e3);
        const state6 a = cw_propagate(n, rel, 100.0 * k);
        const state6 b = predict(cw_model, egm2008, chief, rel, 100.0 * k);
        for (int j = 0; j < 6; ++j) EXPECT_EQ(test::bits_of(a[j]), test::bits_of(b[j]));
    }
}
