// Tests of relmc/kernels/rules/hou_loose_control.hpp: the maneuver of Hou et al. (2012) eq. (33) against the exact rate
// differences (j2_rate_differences, Hou eqs (14), (16)-(18) through the exact element map), its linearity, the
// flagged singular geometries, and the drift estimate of eqs (34)-(35) on a synthetic series.
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/rules/hou_loose_control.hpp"
#include "relmc/kernels/rules/j2_rules.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

using namespace relmc;

namespace {

// Hou sec. 4 chief at the initialization point (Figs 8-11): a = 1.3156e7 m, e = 0.5, i = 88 deg, Omega = 0,
// omega = f = 30 deg; constants hou2012.
const elements hou_chief_sec4{1.3156e7, 0.5, 88.0 * deg, 0.0, 30.0 * deg, 30.0 * deg};

// Hou sec. 4 deputy position (xi = eta = zeta = 6378.1363 m) with the velocities of rule 2 iterated to convergence
// (j2_rules.hpp: 6 chord-Newton steps), so that its exact rate differences vanish to round-off.
state6 sec4_deputy_converged()
{
    state6 s;
    s << 6378.1363, 6378.1363, 6378.1363, 0.0, 0.0, 0.0;
    return j2_solve(hou2012, hou_chief_sec4, s, j2_rule_kind::rule2, 6);
}

state6 with_impulse(const state6& s, const vec3& dv)
{
    state6 out = s;
    out.tail<3>() += dv;
    return out;
}

} // namespace

// (a) Reference: j2_rate_differences (exact). From a state with zero rate differences, an impulse dv0 creates
// the drift Delta = V dv0 + O(|dv0|^2) (+ O(|rho|/a) |dv0| from evaluating V at the chief instead of the deputy).
// The maneuver from that drift must satisfy eq. (33) to solver round-off and undo dv0 to first order.
TEST(hou_loose_control, maneuver_undoes_a_known_impulse)
{
    const constants c = hou2012;
    const mat3 V = hou_velocity_block(c, hou_chief_sec4);
    struct start {
        const char* name;
        state6 s0;
    };
    const start starts[] = {{"coincident deputy", state6::Zero()},
                            {"sec. 4 deputy, rule 2 converged", sec4_deputy_converged()}};
    const vec3 dv0_unit(0.6, -0.48, 0.64); // unit vector, all three axes excited
    for (const auto& st : starts) {
        const double d0 = j2_rate_differences(c, hou_chief_sec4, st.s0).norm();
        // The rates are of the size of the mean motion n (M_dot ~ n ~ 4e-4 rad/s); the zero is reached to
        // cancellation round-off, a few eps n (2.3e-19 rad/s measured for the coincident deputy).
        const double n = mean_motion(hou_chief_sec4.a, c.mu);
        EXPECT_LT(d0, 16 * std::numeric_limits<double>::epsilon() * n) << st.name;
        double prev_err = 0;
        for (const double mag : {1e-2, 5e-3, 2.5e-3}) {
            const vec3 dv0 = mag * dv0_unit;
            const state6 s1 = with_impulse(st.s0, dv0);
            const vec3 drift = j2_rate_differences(c, hou_chief_sec4, s1);
            const hou_maneuver_result m = hou_maneuver(c, hou_chief_sec4, drift);
            ASSERT_TRUE(m.solvable) << st.name;
            // Eq. (33) residual: the linear rate differences after the maneuver. Backward-stable LU: residual
            // ~ eps |V| |dv|; 1e-12 relative to the drift leaves the condition number (~7e4) room.
            const double linear_residual = (V * m.dv_H + drift).norm();
            EXPECT_LT(linear_residual, 1e-12 * drift.norm()) << st.name;
            // Recovery of -dv0: error = V^-1 (second-order terms), measured to scale as |dv0|^2 for the
            // coincident deputy; for the offset deputy an O(|rho|/a |dv0|) part adds (rho/a ~ 1e-3).
            const double err = (m.dv_H + dv0).norm();
            const state6 s2 = with_impulse(s1, m.dv_H);
            const double after = j2_rate_differences(c, hou_chief_sec4, s2).norm();
            std::printf("%-34s |dv0| = %.2e m/s: |dv + dv0| = %.3e m/s (%.3e of |dv0|), |Delta| before %.3e after "
                        "%.3e rad/s, linear residual %.2e\n",
                        st.name, mag, err, err / mag, drift.norm(), after, linear_residual);
            if (st.s0.isZero()) {
                // Second order: err / |dv0|^2 stays bounded; measured 1.35e-3 (m/s)^-1, bound 1e-2 (7x), and
                // halving dv0 must divide the error by ~4 (measured 4.36 and 4.44; 3 to 5 allowed).
                EXPECT_LT(err, 1e-2 * mag * mag) << st.name;
                if (prev_err > 0) {
                    EXPECT_GT(prev_err / err, 3.0) << st.name;
                    EXPECT_LT(prev_err / err, 5.0) << st.name;
                }
            } else {
                // First order in rho/a, independent of |dv0|: measured err / |dv0| = 1.11e-2 at all three sizes
                // (rho/a = 8.4e-4, amplified along the ill-conditioned direction of V); bound 2e-2.
                EXPECT_LT(err, 2e-2 * mag) << st.name;
                // ... but that error lies where V is weak: the exact drift drops by 2.7e3 (measured
                // after / before = 3.7e-4); bound 1e-3.
                EXPECT_LT(after, 1e-3 * drift.norm()) << st.name;
            }
            if (st.s0.isZero()) {
                // Exact drift after the maneuver second order in dv0: after / before measured 9e-5 * |dv0| [m/s];
                // bound 1e-3 * |dv0| (11x).
                EXPECT_LT(after, 1e-3 * mag * drift.norm()) << st.name;
            }
            prev_err = err;
        }
    }
}

// (b) Eq. (33) is linear in Delta: scaling the drift scales the impulse; zero drift gives zero impulse.
TEST(hou_loose_control, maneuver_is_linear_in_the_drift)
{
    const constants c = hou2012;
    const vec3 d(3e-12, -7e-11, 5e-11); // rad/s, the size of the drift after a few-cm/s error
    const hou_maneuver_result m1 = hou_maneuver(c, hou_chief_sec4, d);
    ASSERT_TRUE(m1.solvable);
    for (const double k : {-2.0, 0.5, 10.0, 1e3}) {
        const hou_maneuver_result mk = hou_maneuver(c, hou_chief_sec4, k * d);
        // Same factorization, right-hand side scaled: equal to a few ulp of the result.
        EXPECT_LT((mk.dv_H - k * m1.dv_H).norm(), 1e-14 * std::abs(k) * m1.dv_H.norm()) << k;
        EXPECT_EQ(mk.condition, m1.condition);
    }
    // Superposition of two drifts.
    const vec3 d2(-1e-11, 2e-11, 4e-11);
    const vec3 sum = hou_maneuver(c, hou_chief_sec4, d + d2).dv_H;
    const vec3 parts = m1.dv_H + hou_maneuver(c, hou_chief_sec4, d2).dv_H;
    // Round-off amplified by the condition number (~7e4) relative to the parts' size.
    EXPECT_LT((sum - parts).norm(), 1e-16 * 1e5 * (m1.dv_H.norm() + parts.norm()));
    const hou_maneuver_result z = hou_maneuver(c, hou_chief_sec4, vec3::Zero());
    ASSERT_TRUE(z.solvable);
    EXPECT_EQ(z.dv_H, vec3::Zero());
    std::printf("condition number of V at the Hou sec. 4 control point (f = 30 deg): %.6e\n", m1.condition);
    // The superposition bound above amplifies round-off by at most 1e5: the condition number must stay below it
    // (measured 7e4), and far from the singular threshold.
    EXPECT_LT(m1.condition, 1e5);
    EXPECT_LT(m1.condition, 1e-3 * hou_max_condition);
    std::printf("dv for Delta = (3e-12, -7e-11, 5e-11) rad/s: (%.6e, %.6e, %.6e) m/s\n", m1.dv_H.x(), m1.dv_H.y(),
                m1.dv_H.z());
}

// (d) Singular geometries: the radial-velocity column of V is proportional to e sin f (radial impulse at fixed
// position changes a and e only through r_dot and e sin E), so it vanishes at perigee, apogee and for e = 0.
// These must be flagged with NaN, not return a garbage impulse.
TEST(hou_loose_control, singular_geometry_is_flagged)
{
    const constants c = hou2012;
    const vec3 d(3e-12, -7e-11, 5e-11);
    struct geom {
        const char* name;
        double e, f;
    };
    for (const geom g : {geom{"perigee e = 0.5", 0.5, 0.0}, geom{"apogee e = 0.5", 0.5, pi},
                         geom{"circular f = 30 deg", 0.0, 30.0 * deg}, geom{"circular f = 90 deg", 0.0, 90.0 * deg}}) {
        elements ch = hou_chief_sec4;
        ch.e = g.e;
        ch.f = g.f;
        const mat3 V = hou_velocity_block(c, ch);
        const hou_maneuver_result m = hou_maneuver(c, ch, d);
        std::printf("%-22s |V(:,0)| = %.3e, |V(:,1)| = %.3e, condition %.3e, solvable %d\n", g.name, V.col(0).norm(),
                    V.col(1).norm(), m.condition, static_cast<int>(m.solvable));
        EXPECT_FALSE(m.solvable) << g.name;
        EXPECT_TRUE(m.dv_H.array().isNaN().all()) << g.name;
        EXPECT_GT(m.condition, hou_max_condition) << g.name;
        // The degenerate column: zero to round-off compared with the along-track column.
        EXPECT_LT(V.col(0).norm(), 1e-14 * V.col(1).norm()) << g.name;
    }
    // Column 0 proportional to e sin f: f = 90 deg gives twice the f = 30 deg column (sin ratio 2) to 1e-3, the
    // size of the f-dependence of the other factors that was measured (a/r enters only through Delta a).
    elements c30 = hou_chief_sec4, c90 = hou_chief_sec4;
    c90.f = 90.0 * deg;
    const double ratio = hou_velocity_block(c, c90).col(0).norm() / hou_velocity_block(c, c30).col(0).norm();
    std::printf("|V(:,0)| ratio f = 90 / f = 30 deg: %.6f\n", ratio);
    EXPECT_NEAR(ratio, 2.0, 1e-2);
}

// (c) Eqs (34)-(35) on a synthetic series: q(t) = q0 + rate t + periodic terms with the revolution period T,
// sampled K times per revolution. The mean of K equispaced samples of sin/cos(2 pi m t / T) is zero and the mean
// of the linear term moves by rate T per revolution, so Delta_i = rate exactly up to round-off.
TEST(hou_loose_control, drift_estimate_recovers_linear_rate)
{
    const double T = two_pi / mean_motion(hou_chief_sec4.a, hou2012.mu);
    const vec3 q0(1e-3, -2e-3, 5e-4);      // rad
    const vec3 rate(2e-12, -3e-10, 7e-11); // rad/s
    const vec3 amp(1e-4, 3e-4, 2e-4);      // rad
    const int K = 200;
    for (const int revolutions : {2, 6, 51}) {
        std::vector<double> t;
        std::vector<element_differences> diffs;
        for (int k = 0; k <= revolutions * K; ++k) {
            const double tk = k * (T / K);
            const double ph = two_pi * tk / T;
            vec3 q = q0 + rate * tk;
            q += amp.cwiseProduct(vec3(std::sin(ph + 0.3), std::cos(ph) + 0.5 * std::sin(2 * ph), std::sin(3 * ph)));
            t.push_back(tk);
            diffs.push_back({q.x(), q.y(), q.z()});
        }
        const hou_drift d = hou_drift_estimate(t, diffs, T);
        EXPECT_EQ(d.revolutions, revolutions);
        // Round-off: averages of numbers of size ~|q| carry ~K eps |q| error; divided by N T.
        const double N = revolutions - 1;
        for (int j = 0; j < 3; ++j) {
            const double qmax = std::abs(q0[j]) + std::abs(rate[j]) * revolutions * T + std::abs(amp[j]);
            const double tol = 4.0 * K * std::numeric_limits<double>::epsilon() * qmax / (N * T);
            EXPECT_NEAR(d.rates[j], rate[j], tol) << revolutions << " " << j;
            std::printf("revolutions %2d, component %d: rate error %.3e rad/s (tolerance %.1e, rate %.1e)\n",
                        revolutions, j, d.rates[j] - rate[j], tol, rate[j]);
        }
        // Eq. (34): the first average is q0 + rate (mean sample time) exactly for the periodic part zero.
        const double t_mean = T * (K - 1) / (2.0 * K);
        for (int j = 0; j < 3; ++j)
            EXPECT_NEAR(d.first_average[j], q0[j] + rate[j] * t_mean, 4.0 * K * 1e-16 * (std::abs(q0[j]) + amp[j]));
    }
    // Fewer than two complete revolutions: no rate.
    std::vector<double> t{0.0, 0.5 * T, 1.5 * T};
    std::vector<element_differences> diffs(3, element_differences{0.0, 0.0, 0.0});
    const hou_drift d = hou_drift_estimate(t, diffs, T);
    EXPECT_TRUE(d.rates.array().isNaN().all());
}
