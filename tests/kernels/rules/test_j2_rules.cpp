// Tests of relmc/kernels/rules/j2_rules.hpp: Hou et al. (2012) rules (28), (30), (31)+(32) against the published
// numbers, the chain-rule coefficients against a finite-difference Jacobian of the exact rates and against the
// appendix closed forms (A.1)-(A.16), the nonlinear compensation, and batch lanes against the conditions of the
// exact rates.
// GCC 12 reports -Wmaybe-uninitialized inside avx512fintrin.h (the _mm256_undefined_pd() pass-through operand of
// _mm512_extractf64x4_pd), a known false positive, wherever Eigen's AVX-512 packet code is inlined (as in
// kernels/src/forces/forces.cpp); here also -Warray-bounds for the masked AVX-512 loads of Eigen's dynamic-size blocks
// (topRows(m), head(m) of fixed 3-vectors), which read only within bounds.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/elements/j2_mean_rates.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/rules/j2_rules.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

using namespace relmc;

namespace {

// Hou sec. 3 chief and deputy (Fig. 1): a = 1.3156e7 m, e = 0.5, i = 45 deg, Omega = 0, omega = f = 30 deg.
const elements hou_chief_sec3{1.3156e7, 0.5, 45.0 * deg, 0.0, 30.0 * deg, 30.0 * deg};
// Hou sec. 4 (Figs 10-11): the same with i = 88 deg.
const elements hou_chief_sec4{1.3156e7, 0.5, 88.0 * deg, 0.0, 30.0 * deg, 30.0 * deg};

state6 sec3_deputy()
{
    state6 s;
    s << 344.2817, 0.0, 68.8564, 0.0, 0.0, 0.1070; // z velocity identical in both conventions (see header)
    return s;
}

state6 sec4_deputy()
{
    state6 s;
    s << 6378.1363, 6378.1363, 6378.1363, 0.0, 0.0, 0.0;
    return s;
}

state6 to_inertial(const elements& chief, const state6& rel_H)
{
    const vec3 w = lvlh_from_elements(chief, hou2012.mu).omega_HN_H;
    return convert_velocity(rel_H, velocity_frame::rotating, velocity_frame::inertial, w);
}

const std::vector<elements> chiefs{
    hou_chief_sec3,
    hou_chief_sec4,
    {7.0e6, 0.01, 98.0 * deg, 0.3, 1.0, 2.0},
    {2.6e7, 0.74, 63.4 * deg, 1.0, 4.0, 5.5},
    {9.0e6, 0.3, 140.0 * deg, 2.0, 0.5, -0.7},
    {4.0e7, 0.2, 20.0 * deg, 5.0, 3.0, 3.5},
};

// Hou appendix (A.1)-(A.16) in the paper's units (R_E = 1, mu = 1), columns [x, y, z, wx, wy, wz]
// (paper: A1 x, A2 y, A3 x-rate, A4 y-rate, A5 z, A6 z-rate). `corrected` = false: as transcribed, except that
// B1's first term is read as -3(1 + e cos f)^2 / ... (the OCR dropped "1 +"). `corrected` = true: the
// typos fixed as found by this test (see the table in appendix_closed_forms_agree_after_corrections).
mat36 appendix(const elements& el, double j2, bool corrected)
{
    using std::pow;
    const double a = el.a, e = el.e, u = el.argp + el.f;
    const double cf = std::cos(el.f), sf = std::sin(el.f), ci = std::cos(el.i), si = std::sin(el.i);
    const double k = 1 + e * cf, e2 = 1 - e * e, q = k / e2, sp = si * std::sin(u);
    const double lat = 1 - 3 * sp * sp, W = 2 - 2.5 * si * si;
    const double a45 = pow(a, 4.5), a3 = a * a * a;
    const double poly4 = 21 + 18 * e * cf - 12 * e * e + 9 * e * e * cf * cf;
    mat36 M;
    M(0, 0) = j2 * ci / (a45 * pow(e2, 4)) *
              ((corrected ? 10.5 : 7.5) + 15 * e * cf + 4.5 * e * e * cf * cf - 6 * e * e - 6 * e * e * e * cf); // A1
    M(0, 1) = -6 * j2 * e * ci / (a45 * pow(e2, 3)) * sf;                                                        // A2
    M(0, 3) = (corrected ? 1 : -1) * 9 * j2 * e * ci / (2 * a3 * pow(e2, 2.5)) * sf;                             // A3
    M(0, 4) = j2 * ci / (2 * a3 * pow(e2, 2.5)) * poly4 / k;                                                     // A4
    M(0, 2) =
        (corrected ? 1.0 : -e) * 3 * j2 * si / (2 * a45 * pow(e2, 3)) * (std::sin(u) + e * std::sin(el.argp)); // A5
    M(0, 5) = 3 * j2 * si / (2 * a3 * pow(e2, 1.5)) * std::cos(u) / k;                                         // A6
    M(1, 0) = -3 * k * k / (pow(a, 2.5) * e2 * e2) - 1.5 * j2 / a45 * pow(q, 4) * lat * (q + 3) -
              j2 / (a45 * pow(e2, 3)) * (10.5 + 4.5 * e * cf - 6 * e * e) * W * q; // B1
    M(1, 1) = corrected ? -9 * j2 / a45 * pow(q, 4) * si * si * std::sin(u) * std::cos(u) +
                              6 * j2 / (a45 * pow(e2, 3)) * e * sf * W
                        : -4.5 * j2 / a45 * pow(q, 4) * sp * sp + 6 * j2 / (a45 * pow(e2, 3)) * (2 - 2.5 * sf); // B2
    M(1, 3) = -3 * e * sf / (a * std::sqrt(e2)) - 1.5 * j2 / (a3 * pow(e2, 1.5)) * q * q * lat * e * sf * k -
              4.5 * j2 * e / (a3 * pow(e2, 2.5)) * W * sf; // B3
    M(1, 4) = -3 * k / (a * std::sqrt(e2)) - 1.5 * j2 / (a3 * pow(e2, 1.5)) * q * q * lat * k * k -
              j2 * W / (2 * a3 * pow(e2, 2.5) * (corrected ? 1.0 : k)) * poly4 / k; // B4
    M(1, 2) = -9 * j2 / a45 * pow(q, 4) * ci * sp -
              15 * j2 * si * ci / (2 * a45 * pow(e2, 3)) * (std::sin(u) + e * std::sin(el.argp));             // B5
    M(1, 5) = -15 * j2 * si * ci / (2 * a3 * pow(e2, 1.5) * k) * std::cos(u);                                 // B6
    M(2, 0) = -3 / pow(a, 2.5) * q * q - 1.5 * j2 / a45 * pow(q, 5) * lat - 4.5 * j2 / a45 * pow(q, 4) * lat; // C1
    M(2, 1) = -9 * j2 / a45 * pow(q, 4) * sp * si * std::cos(u);                                              // C2
    const double c34 = corrected ? std::sqrt(a3 / e2) : 1 / std::sqrt(a3 * e2);
    M(2, 3) = -(3 / pow(a, 2.5) + 1.5 * j2 / a45 * pow(q, 3) * lat) * e * sf * c34; // C3
    M(2, 4) = -(3 / pow(a, 2.5) + 1.5 * j2 / a45 * pow(q, 3) * lat) * k * c34;      // C4
    M(2, 2) = -9 * j2 / a45 * pow(q, 4) * sp * ci;                                  // C5
    M(2, 5) = 0;                                                                    // C6
    return M;
}

// Our SI coefficients in the paper's units: positions times R_E * TU, velocities times R_E.
mat36 to_paper_units(const constants& c, const mat36& J)
{
    const double tu = std::sqrt(c.r_e * c.r_e * c.r_e / c.mu);
    mat36 P = J;
    P.leftCols<3>() *= c.r_e * tu;
    P.rightCols<3>() *= c.r_e;
    return P;
}

// Paper name of column j of row r.
std::string coef_name(int r, int j)
{
    static const int paper_index[6] = {1, 2, 5, 3, 4, 6};
    const char name[3] = {"ABC"[r], static_cast<char>('0' + paper_index[j]), 0};
    return name;
}

// Solve rule 1 or 2 with a coefficient matrix in the paper's units (linear only).
state6 solve_with(const constants& c, const mat36& paper, const state6& rel_w, int m)
{
    const double tu = std::sqrt(c.r_e * c.r_e * c.r_e / c.mu);
    mat36 J = paper;
    J.leftCols<3>() /= c.r_e * tu;
    J.rightCols<3>() /= c.r_e;
    state6 s = rel_w;
    s.segment(3, m).setZero();
    const Eigen::VectorXd rhs = -(J.topRows(m) * s);
    s.segment(3, m) = J.block(0, 3, m, m).partialPivLu().solve(rhs);
    return s;
}

} // namespace

// Hou sec. 3 (text under Fig. 1): eq. (28) gives 0.9664 / -0.4864 m/s (inertial-difference convention,
// docs/conventions.md erratum 3); text under Fig. 3: eq. (30) gives 0.9660 / -0.4864. The paper prints 4 decimals: 2e-4
// covers its rounding (5e-5) and the unknown rounding of its inputs.
TEST(j2_rules, rule1_reproduces_hou_section3)
{
    const rule_params p{};
    const state6 in = sec3_deputy();
    const state6 lin = to_inertial(hou_chief_sec3, j2_rule1_rule(hou2012, hou_chief_sec3, in, p));
    const state6 nl = to_inertial(hou_chief_sec3, j2_rule1_nl_rule(hou2012, hou_chief_sec3, in, p));
    std::printf("eq. (28): xi_dot = %.5f, eta_dot = %.5f m/s\n", lin[3], lin[4]);
    std::printf("eq. (30): xi_dot = %.5f, eta_dot = %.5f m/s\n", nl[3], nl[4]);
    EXPECT_NEAR(lin[3], 0.9664, 2e-4);
    EXPECT_NEAR(lin[4], -0.4864, 2e-4);
    EXPECT_NEAR(nl[3], 0.9660, 2e-4);
    EXPECT_NEAR(nl[4], -0.4864, 2e-4);
    // Given components untouched.
    for (int j : {0, 1, 2, 5}) {
        EXPECT_EQ(lin[j], in[j]);
        EXPECT_EQ(nl[j], in[j]);
    }
    // The rotating-rate reading of the same numbers would be off by f_dot * x ~ 0.2 m/s: the published
    // numbers are inertial differences (docs/conventions.md erratum 3).
    const state6 rot = j2_rule1_rule(hou2012, hou_chief_sec3, in, p);
    EXPECT_GT(std::abs(rot[4] - (-0.4864)), 0.05);
}

// Hou sec. 4: i = 88 deg, xi = eta = zeta = 6378.1363 m, eqs (31)+(32) give 6.1608, -6.9738, -13.1340 m/s.
// Tolerance 5e-4: our one-step compensation lands 1.8e-4, 1.8e-4, 3.8e-4 from the printed values, which are
// insensitive to the constants (mu, R_E, J2 presets all agree to 3e-5); the residual gap is not explained by
// the paper (see the report), so the tolerance is the brief's, not a rounding bound.
TEST(j2_rules, rule2_nl_reproduces_hou_section4)
{
    const rule_params p{};
    const state6 in = sec4_deputy();
    const state6 lin = to_inertial(hou_chief_sec4, j2_rule2_rule(hou2012, hou_chief_sec4, in, p));
    const state6 nl = to_inertial(hou_chief_sec4, j2_rule2_nl_rule(hou2012, hou_chief_sec4, in, p));
    std::printf("eq. (31): %.5f %.5f %.5f m/s\n", lin[3], lin[4], lin[5]);
    std::printf("eqs (31)+(32): %.5f %.5f %.5f m/s\n", nl[3], nl[4], nl[5]);
    EXPECT_NEAR(nl[3], 6.1608, 5e-4);
    EXPECT_NEAR(nl[4], -6.9738, 5e-4);
    EXPECT_NEAR(nl[5], -13.1340, 5e-4);
    // The linear rule alone is 0.06 m/s away: the compensation matters at 11 km separation.
    EXPECT_GT(std::abs(lin[3] - 6.1608), 0.03);
    for (int j : {0, 1, 2}) EXPECT_EQ(nl[j], in[j]);
}

// One compensation step is a chord-Newton step: it must shrink the exact residual of eq. (29) by orders of
// magnitude, and further steps converge. Converged rule 1 stays within the paper's rounding of eq. (30);
// converged rule 2 moves 5e-4 m/s away from the published (31)+(32), so the paper took one step.
TEST(j2_rules, nonlinear_compensation_is_a_newton_step)
{
    const constants c = hou2012;
    struct case_t {
        elements chief;
        state6 rel;
        j2_rule_kind kind;
        int m;
    };
    const case_t cases[2] = {{hou_chief_sec3, sec3_deputy(), j2_rule_kind::rule1, 2},
                             {hou_chief_sec4, sec4_deputy(), j2_rule_kind::rule2, 3}};
    for (const case_t& k : cases) {
        double res[5];
        state6 s[5];
        for (int steps = 0; steps < 5; ++steps) {
            s[steps] = j2_solve(c, k.chief, k.rel, k.kind, steps);
            res[steps] = j2_rate_differences(c, k.chief, s[steps]).head(k.m).norm();
            std::printf("m = %d, %d step(s): v = %.7f %.7f %.7f, |residual| = %.3e rad/s\n", k.m, steps, s[steps][3],
                        s[steps][4], s[steps][5], res[steps]);
        }
        EXPECT_LT(res[1], 1e-2 * res[0]);
        EXPECT_LT(res[4], 1e-4 * res[1]);
        // Linear convergence of the chord iteration: the step sizes shrink.
        EXPECT_LT((s[3] - s[2]).norm(), (s[2] - s[1]).norm());
    }
    const state6 conv1 = j2_solve(c, hou_chief_sec3, sec3_deputy(), j2_rule_kind::rule1, 6);
    EXPECT_NEAR(conv1[3], 0.9660, 2e-4);
    EXPECT_NEAR(conv1[4], -0.4864, 2e-4);
    const state6 one2 = j2_solve(c, hou_chief_sec4, sec4_deputy(), j2_rule_kind::rule2, 1);
    const state6 conv2 = j2_solve(c, hou_chief_sec4, sec4_deputy(), j2_rule_kind::rule2, 6);
    EXPECT_LT(std::abs(one2[3] - 6.1608), std::abs(conv2[3] - 6.1608));
}

// The chain-rule rows [A; B; C] against a central-difference Jacobian of the exact rate differences of
// (14), (18), (16)+(17) through the exact element map (perturb the LVLH state, build the deputy's Cartesian
// state, take its osculating elements, evaluate the rates).
TEST(j2_rules, coefficients_equal_finite_difference_jacobian_of_exact_rates)
{
    const constants c = hou2012;
    double worst = 0;
    for (const elements& chief : chiefs) {
        const mat36 J = j2_rate_coefficients(c, chief);
        const double n = mean_motion(chief.a, c.mu);
        for (int j = 0; j < 6; ++j) {
            // 1 m, 1 mm/s: second-order terms ~1e-7 relative, round-off of the rate differences
            // (~1e-16 n / (1e-7 n) per metre) ~ 1e-9 relative.
            const double h = j < 3 ? 1.0 : 1e-3;
            state6 d = state6::Zero();
            d[j] = h;
            const vec3 fd = (j2_rate_differences(c, chief, d) - j2_rate_differences(c, chief, -d)) / (2 * h);
            for (int r = 0; r < 3; ++r) {
                double scale = 0; // largest entry of the row, velocity columns weighted by n (1 m <-> n m/s)
                for (int k = 0; k < 6; ++k) scale = std::max(scale, std::abs(J(r, k)) * (k < 3 ? 1.0 : n));
                const double err = std::abs(fd[r] - J(r, j)) * (j < 3 ? 1.0 : n) / scale;
                worst = std::max(worst, err);
                EXPECT_LT(err, 1e-6) << coef_name(r, j) << " a = " << chief.a << " e = " << chief.e;
            }
        }
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3e", worst);
    RecordProperty("worst_relative_error", buf);
    std::printf("chain rule vs finite differences: worst %.3e of the row scale\n", worst);
}

// Appendix (A.1)-(A.16) coefficient by coefficient. As transcribed, A2, A4, A6, B1 (with the OCR "1 +"), B3,
// B5, B6, C1, C2, C5, C6 agree with the chain rule to round-off; A1, A3, A5, B2, B4, C3, C4 do not:
//   A1: constant 15/2 -> 21/2;  A3: sign (+9/2);  A5: no factor e, positive sign;
//   B2: -9/2 J2 a^-9/2 (a/r)^4 sin^2 i sin 2u + 6 J2 e sin f (2 - 5/2 sin^2 i) / (a^9/2 (1-e^2)^3);
//   B4: no extra 1/(1 + e cos f) in the last term;  C3, C4: factor sqrt(a^3 / (1 - e^2)) = 1/(n sqrt(1-e^2)),
//   not 1/sqrt(a^3 (1 - e^2)).
// With those corrections every coefficient agrees to round-off.
TEST(j2_rules, appendix_closed_forms_agree_after_corrections)
{
    const constants c = hou2012;
    const std::vector<std::string> typos{"A1", "A3", "A5", "B2", "B4", "C3", "C4"};
    for (const elements& chief : chiefs) {
        const mat36 ours = to_paper_units(c, j2_rate_coefficients(c, chief));
        elements paper_el = chief;
        paper_el.a /= c.r_e;
        const mat36 printed = appendix(paper_el, c.j2, false);
        const mat36 fixed = appendix(paper_el, c.j2, true);
        for (int r = 0; r < 3; ++r) {
            for (int j = 0; j < 6; ++j) {
                const std::string name = coef_name(r, j);
                const double ref = std::abs(ours(r, j));
                if (name == "C6") {
                    EXPECT_EQ(ours(r, j), 0.0);
                    continue;
                }
                // Same expression rearranged: round-off, 1e-12 relative.
                EXPECT_NEAR(fixed(r, j), ours(r, j), 1e-12 * ref) << name;
                const bool typo = std::find(typos.begin(), typos.end(), name) != typos.end();
                const double rel = std::abs(printed(r, j) - ours(r, j)) / ref;
                if (chief.a == hou_chief_sec3.a && chief.i == hou_chief_sec3.i)
                    std::printf("%s: chain rule %+.6e, printed %+.6e (rel. diff %.2e)\n", name.c_str(), ours(r, j),
                                printed(r, j), rel);
                if (typo) {
                    // Shown at Hou's two chiefs (a = 1.3156e7 m, e = 0.5, f = 30 deg). B4's typo only touches its
                    // J2 term, by a factor 1/(1 + e cos f): 2e-4 of the coefficient there, less at small e.
                    if (chief.a == hou_chief_sec3.a) {
                        EXPECT_GT(rel, name == "B4" ? 1e-4 : 1e-2) << name << " i = " << chief.i;
                    }
                } else {
                    EXPECT_LT(rel, 1e-12) << name;
                }
            }
        }
    }
}

// The published numbers of sec. 3 come from the corrected coefficients: the transcribed appendix gives a
// different (wrong) rule-1 velocity.
TEST(j2_rules, published_numbers_need_the_corrected_appendix)
{
    const constants c = hou2012;
    elements pe = hou_chief_sec3;
    pe.a /= c.r_e;
    const state6 printed = solve_with(c, appendix(pe, c.j2, false), sec3_deputy(), 2);
    const state6 fixed = solve_with(c, appendix(pe, c.j2, true), sec3_deputy(), 2);
    std::printf("eq. (28) with the transcribed appendix: %.5f %.5f; corrected: %.5f %.5f\n", printed[3], printed[4],
                fixed[3], fixed[4]);
    EXPECT_NEAR(fixed[3], 0.9664, 2e-4);
    EXPECT_NEAR(fixed[4], -0.4864, 2e-4);
    EXPECT_GT(std::abs(printed[3] - 0.9664), 0.1);
}

// The solved state satisfies the linear conditions of (28) / (31), for arbitrary chiefs and deputies.
TEST(j2_rules, solutions_satisfy_the_linear_conditions)
{
    const constants c = hou2012;
    for (const elements& chief : chiefs) {
        const mat36 J = j2_rate_coefficients(c, chief);
        state6 in;
        in << 120.0, -340.0, 75.0, 0.0, 0.0, 0.03;
        const state6 s1 = j2_solve(c, chief, in, j2_rule_kind::rule1, 0);
        const state6 s2 = j2_solve(c, chief, in, j2_rule_kind::rule2, 0);
        const double n = mean_motion(chief.a, c.mu);
        // Cancellation of terms ~ |J| * 300 m ~ 1e-9 rad/s in rows B, C: round-off 1e-16 relative of that.
        const double tol = 1e-13 * n;
        EXPECT_NEAR((J.row(0) * s1)(0), 0.0, tol);
        EXPECT_NEAR((J.row(1) * s1)(0), 0.0, tol);
        EXPECT_EQ(s1[5], in[5]);
        for (int r = 0; r < 3; ++r) EXPECT_NEAR((J.row(r) * s2)(0), 0.0, tol);
    }
}

// Batch lanes against references independent of the chain-rule coefficients: the linear rules' inertial velocities
// satisfy the linear conditions with the finite-difference Jacobian of the exact rates (the rows of the test
// above), and the *_nl rules' one compensation step shrinks the exact rate differences of eq. (29) by orders of
// magnitude. Given components come back bit for bit.
TEST(j2_rules, batch_lanes_meet_the_conditions_of_the_exact_rates)
{
    const constants c = hou2012;
    struct rule_case {
        const rule_entry& rule;
        int m;          // conditions imposed (rows of [A; B; C]) = velocity components solved
        bool nonlinear; // one compensation step
    };
    const rule_case rules[4] = {
        {j2_rule1_init, 2, false}, {j2_rule1_nl_init, 2, true}, {j2_rule2_init, 3, false}, {j2_rule2_nl_init, 3, true}};
    double worst_linear = 0.0, worst_ratio = 0.0;
    for (const rule_case& rc : rules) {
        const std::size_t n = 13;
        std::vector<double> el(6 * n), rel(6 * n);
        for (std::size_t k = 0; k < n; ++k) {
            const double t = static_cast<double>(k);
            elements ch = chiefs[k % chiefs.size()];
            ch.f += 0.3 * t;
            set_lane_elements({el, n}, k, ch);
            state6 s;
            s << 200 + t, -30 * t, 80 - t, 0.1, -0.2, 0.01 * t;
            set_lane6({rel, n}, k, s);
        }
        const std::vector<double> rel0 = rel;
        for (std::size_t k = 0; k < n; ++k)
            set_lane6(soa_view{rel, n}, k,
                      initialize(rc.rule, c, lane_elements(soa_cview{el, n}, k), lane6(soa_cview{rel0, n}, k), {}));
        for (std::size_t k = 0; k < n; ++k) {
            const elements ch = lane_elements(soa_cview{el, n}, k);
            const state6 in = lane6(soa_cview{rel0, n}, k), out = lane6(soa_cview{rel, n}, k);
            for (int j = 0; j < 6; ++j)
                if (j < 3 || j >= 3 + rc.m) {
                    EXPECT_EQ(out[j], in[j]) << "lane " << k << " comp " << j;
                }
            const state6 w = to_inertial(ch, out);
            const double nm = mean_motion(ch.a, c.mu);
            // Central-difference Jacobian of the exact rate differences (1 m, 1 mm/s), row by row.
            Eigen::Matrix<double, 3, 6> F;
            for (int j = 0; j < 6; ++j) {
                const double h = j < 3 ? 1.0 : 1e-3;
                state6 d = state6::Zero();
                d[j] = h;
                F.col(j) = (j2_rate_differences(c, ch, d) - j2_rate_differences(c, ch, -d)) / (2 * h);
            }
            double size = 0.0;
            for (int j = 0; j < 6; ++j) size += std::abs(w[j]) / (j < 3 ? 1.0 : nm);
            if (!rc.nonlinear) {
                for (int r = 0; r < rc.m; ++r) {
                    double scale = 0.0;
                    for (int j = 0; j < 6; ++j) scale = std::max(scale, std::abs(F(r, j)) * (j < 3 ? 1.0 : nm));
                    // The Jacobian's error (1e-6 of the row scale, test above) times the state's size bounds it.
                    const double err = std::abs((F.row(r) * w)(0)) / (scale * size);
                    worst_linear = std::max(worst_linear, err);
                    EXPECT_LT(err, 1e-6) << "lane " << k << " row " << r;
                }
            } else if (ch.e >= 0.1) {
                // Near e sin f = 0 the rules are singular (catalogue: validity). At the e = 0.01 chief rule 1's
                // radial velocity is 18 m/s for this 200 m deputy, the second-order terms are as large as the
                // first-order ones, and chord steps converge slowly (residual ratio 0.42 per step, measured): the
                // one-step property is checked on the properly elliptic chiefs.
                // The linear solution from the same given components, the rows' exact residual before and after.
                const state6 lin =
                    j2_solve(c, ch, to_inertial(ch, in), rc.m == 2 ? j2_rule_kind::rule1 : j2_rule_kind::rule2, 0);
                const double before = j2_rate_differences(c, ch, lin).head(rc.m).norm();
                const double after = j2_rate_differences(c, ch, w).head(rc.m).norm();
                worst_ratio = std::max(worst_ratio, after / before);
                // The linear residual is second order; one chord step removes its leading part. Measured: the
                // residual falls to 5.0e-3 of the linear rule's at worst over these lanes (printed below), 1e-2
                // allowed; no step at all would leave 1.
                EXPECT_LT(after, 1e-2 * before) << "lane " << k;
            }
        }
    }
    std::printf("batch lanes: linear conditions %.3e of the row scale x state size; compensation shrinks the exact "
                "residual to %.3e of the linear rule's\n",
                worst_linear, worst_ratio);
}
