// Tests of relmc/kernels/elements/lvlh.hpp: frame axes, the velocity conventions, round trips, and the frame's true
// rate under J2 and the Moon in the truth output and the engine's initial states.
#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/sampling/sampling.hpp"
#include "relmc/engine/study/study.hpp"
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/rules/j2_rules.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <vector>

using namespace relmc;

TEST(lvlh, frame_is_orthonormal_and_rate_is_h_over_r2)
{
    const elements chief{1.3156e7, 0.5, 45.0 * deg, 10.0 * deg, 30.0 * deg, 30.0 * deg};
    const state6 rv = cartesian_from_elements(chief, egm2008.mu);
    const lvlh_frame fr = lvlh_from_chief(rv);
    EXPECT_LT((fr.dcm_HN * fr.dcm_HN.transpose() - mat3::Identity()).norm(), 1e-15);
    EXPECT_NEAR(fr.dcm_HN.determinant(), 1.0, 1e-15);
    // x along r, z along h
    EXPECT_LT((fr.dcm_HN.row(0).transpose() - rv.head<3>().normalized()).norm(), 1e-15);
    // f_dot = sqrt(mu / p^3) (1 + e cos f)^2, the two-body rate of the LVLH frame.
    const double p = chief.a * (1 - chief.e * chief.e);
    const double fdot = std::sqrt(egm2008.mu / (p * p * p)) * std::pow(1 + chief.e * std::cos(chief.f), 2);
    EXPECT_NEAR(fr.omega_HN_H.z(), fdot, 1e-15 * fdot);
    EXPECT_EQ(fr.omega_HN_H.x(), 0.0);
}

// The rotating-frame rate must equal the time derivative of the LVLH coordinates: check it against a central
// difference of two-body-propagated chief and deputy.
TEST(lvlh, rotating_velocity_is_derivative_of_coordinates)
{
    const elements chief{7.0e6, 0.1, 50.0 * deg, 0.3, 0.2, 1.0};
    const state6 rvC = cartesian_from_elements(chief, egm2008.mu);
    const lvlh_frame fr = lvlh_from_chief(rvC);
    state6 rel;
    rel << 1000.0, -2000.0, 500.0, 0.3, -1.1, 0.7;
    const state6 rvD = inertial_from_relative(rvC, rel, fr, velocity_frame::rotating);
    const double h = 0.5;
    auto rel_at = [&](double dt) {
        const state6 c = kepler_propagate(rvC, egm2008.mu, dt);
        const state6 d = kepler_propagate(rvD, egm2008.mu, dt);
        return relative_from_inertial(c, d, lvlh_from_chief(c), velocity_frame::rotating);
    };
    const vec3 fd = (rel_at(h).head<3>() - rel_at(-h).head<3>()) / (2 * h);
    // Central difference error ~ h^2 |rho'''| / 6 ~ 1e-6 m/s here, plus 1e-9 m / 1 s round-off.
    EXPECT_LT((fd - rel.tail<3>()).norm(), 1e-5);
}

TEST(lvlh, conventions_round_trip)
{
    const elements chief{1.3156e7, 0.5, 45.0 * deg, 0.0, 30.0 * deg, 30.0 * deg};
    const state6 rvC = cartesian_from_elements(chief, hou2012.mu);
    const lvlh_frame fr = lvlh_from_chief(rvC);
    state6 rel;
    rel << 344.2817, 0.0, 68.8564, 0.9664, -0.4864, 0.1070;
    const state6 w = convert_velocity(rel, velocity_frame::inertial, velocity_frame::rotating, fr.omega_HN_H);
    const state6 back = convert_velocity(w, velocity_frame::rotating, velocity_frame::inertial, fr.omega_HN_H);
    EXPECT_LT((back - rel).norm(), 1e-15);
    const state6 rvD = inertial_from_relative(rvC, rel, fr, velocity_frame::inertial);
    const state6 again = relative_from_inertial(rvC, rvD, fr, velocity_frame::inertial);
    EXPECT_LT((again - rel).head<3>().norm(), 1e-8);
    EXPECT_LT((again - rel).tail<3>().norm(), 1e-11);
    // v_D - v_C on H axes equals the inertial-difference velocity.
    EXPECT_LT((fr.dcm_HN * (rvD - rvC).tail<3>() - rel.tail<3>()).norm(), 1e-11);
}

// ---- The frame's true rate under perturbations (lvlh.hpp header comment) ---------------------------------------

namespace {

// Two force models of the tests below: J2, and J2 with the Moon (on an inclined orbit, so that its pull has a
// component normal to every orbit plane).
force_model j2_forces()
{
    force_model fm;
    fm.j2 = true;
    return fm;
}

force_model j2_moon_forces()
{
    force_model fm = j2_forces();
    fm.moon_circular = true;
    fm.moon_params.inclination = 28.0 * deg;
    fm.moon_params.phase = 1.0;
    return fm;
}

// Fourth-order central difference of a sampled function at the middle of five points t - 2h .. t + 2h:
// f' = (8 (f(t+h) - f(t-h)) - (f(t+2h) - f(t-2h))) / (12 h) + h^4 f^(5) / 30 + ...
vec3 central_difference(const vec3 f[5], double h)
{
    return (8.0 * (f[3] - f[1]) - (f[4] - f[0])) / (12.0 * h);
}

} // namespace

// omega_HN_H of lvlh_from_chief(c, fm, t, rv) against the frame's own motion: with C = dcm_HN, dC/dt = -[omega x] C,
// so [omega x] = -C' C^T; C' by the central difference of the frames of a J2 (+ Moon) truth chief. The roll
// omega_x is the term a two-body rate leaves out.
TEST(lvlh, true_rate_is_the_rate_of_the_frame_axes)
{
    const elements chief{7.2e6, 0.05, 51.6 * deg, 0.4, 1.1, 2.0};
    const double h = 2.0;
    for (const force_model& fm : {j2_forces(), j2_moon_forces()}) {
        std::vector<double> t;
        for (double tk : {600.0, 2500.0, 4100.0})
            for (int j = -2; j <= 2; ++j) t.push_back(tk + j * h);
        const truth_trajectory tr = truth_propagate(egm2008, fm, chief, state6::Zero(), t);
        ASSERT_EQ(tr.status, truth_status::ok);
        double worst = 0.0, roll_min = 1.0, worst_j2_roll = 0.0;
        for (std::size_t k = 2; k < t.size(); k += 5) {
            mat3 C[5];
            for (int j = 0; j < 5; ++j) C[j] = lvlh_from_chief(tr.chief_N[k - 2 + j]).dcm_HN;
            const mat3 dC = (8.0 * (C[3] - C[1]) - (C[4] - C[0])) / (12.0 * h);
            const mat3 W = -dC * C[2].transpose();
            const vec3 omega_fd(W(2, 1), W(0, 2), W(1, 0));
            const vec3 omega = lvlh_from_chief(egm2008, fm, t[k], tr.chief_N[k]).omega_HN_H;
            worst = std::max(worst, (omega_fd - omega).norm());
            const vec3 omega_j2 = lvlh_from_chief(egm2008, j2_forces(), t[k], tr.chief_N[k]).omega_HN_H;
            worst_j2_roll = std::max(worst_j2_roll, (omega_fd - omega_j2).norm());
            roll_min = std::min(roll_min, std::abs(omega.x()));
            // roll_rate, the roll alone (a study's velocity comparison, evaluate.cpp): the same roll to rounding of
            // the reordered product r (a . h) / |h|^2 (a few ulp).
            const vec3 a = perturbing_acceleration(egm2008, fm, t[k], tr.chief_N[k].head<3>(), tr.chief_N[k].tail<3>());
            EXPECT_NEAR(roll_rate(tr.chief_N[k], a), omega.x(), 1e-14 * std::abs(omega.x()));
        }
        // The difference is h^4/30 of the fifth derivative (~ 16/30 n^5 = 1e-15 rad/s) plus rounding of the axes
        // (1e-16) over 2h.
        std::printf("moon %d: |omega - frame finite difference| %.2e rad/s (J2's roll alone: %.2e), min |omega_x| "
                    "%.2e rad/s\n",
                    fm.moon_circular ? 1 : 0, worst, worst_j2_roll, roll_min);
        // Measured 2.1e-15 rad/s; the roll itself is ~1e-6 rad/s under J2, the Moon's part ~1e-10 rad/s.
        EXPECT_LT(worst, 2e-14) << "moon " << fm.moon_circular;
        EXPECT_GT(roll_min, 1e-8) << "moon " << fm.moon_circular;
        if (fm.moon_circular) {
            EXPECT_GT(worst_j2_roll, 100.0 * worst);
        }
    }
}

// The rotating-frame velocity the truth stores (rel_H) against a fourth-order central difference of the LVLH
// positions it stores, under J2 and under J2 + Moon, on the deputy of the default study's `given` sample 777
// (its separation grows to ~1e5 m, where the two-body rate was off by up to 0.36 m/s).
TEST(lvlh, truth_rotating_velocity_is_derivative_of_lvlh_positions)
{
    const study st = parse_study_file(std::string(RELMC_SOURCE_DIR) + "/studies/default.toml");
    const sample_values s = draw_sample(st, 777);
    const double h = 4.0;
    std::vector<double> centre;
    const std::vector<double> grid = output_times(st, s);
    for (std::size_t k = 4; k < grid.size(); k += 4) centre.push_back(grid[k]);
    for (const force_model& fm : {study_forces(st), j2_moon_forces()}) {
        const initial_relative_state init =
            initialize_deputy(&given_init, st.consts, fm, s.chief, s.deputy_H, s.velocity, s.rule);
        std::vector<double> t;
        for (double tk : centre)
            for (int j = -2; j <= 2; ++j) t.push_back(tk + j * h);
        const truth_trajectory tr = truth_propagate(st.consts, fm, s.chief, init.rotating, t);
        ASSERT_EQ(tr.status, truth_status::ok);
        double err_true = 0.0, err_two_body = 0.0, err_no_moon = 0.0, rho_max = 0.0;
        for (std::size_t k = 2; k < t.size(); k += 5) {
            vec3 r[5];
            for (int j = 0; j < 5; ++j) r[j] = tr.rel_H[k - 2 + j].head<3>();
            const vec3 fd = central_difference(r, h);
            rho_max = std::max(rho_max, r[2].norm());
            err_true = std::max(err_true, (tr.rel_H[k].tail<3>() - fd).norm());
            // The same inertial state read with the two-body rate, and (with the Moon on) with J2's roll alone.
            const lvlh_frame fr = lvlh_from_chief(st.consts, fm, t[k], tr.chief_N[k]);
            const state6 osc =
                convert_velocity(tr.rel_w_H[k], velocity_frame::inertial, velocity_frame::osculating, fr.omega_HN_H);
            err_two_body = std::max(err_two_body, (osc.tail<3>() - fd).norm());
            const vec3 omega_j2 = lvlh_from_chief(st.consts, j2_forces(), t[k], tr.chief_N[k]).omega_HN_H;
            const state6 j2_only =
                convert_velocity(tr.rel_w_H[k], velocity_frame::inertial, velocity_frame::rotating, omega_j2);
            err_no_moon = std::max(err_no_moon, (j2_only.tail<3>() - fd).norm());
        }
        std::printf("moon %d: max |rho| %.3e m; |v - finite difference| true rate %.2e, J2 roll only %.2e, "
                    "two-body rate %.3f m/s\n",
                    fm.moon_circular ? 1 : 0, rho_max, err_true, err_no_moon, err_two_body);
        // Finite-difference accuracy: h^4/30 |rho^(5)| ~ 256/30 n^5 |rho| = 3.4e-9 m/s at |rho| = 2.5e5 m
        // (n = 1.1e-3 rad/s), plus the integrator's smooth position error differenced over 2h (below that). Measured
        // 1.5e-9 m/s with and without the Moon; the two-body rate is off by 0.35 m/s, J2's roll alone (Moon on) by
        // 1.5e-5 m/s.
        EXPECT_LT(err_true, 1e-8);
        EXPECT_GT(err_two_body, 0.1);
        if (fm.moon_circular) {
            EXPECT_GT(err_no_moon, 10.0 * err_true);
        }
    }
}

// Round trips through the three conventions with a rolling frame, and the forms that change nothing bit for bit:
// the two-body force model (omega_x = 0 exactly) and rotating <-> osculating then.
TEST(lvlh, conventions_round_trip_with_roll)
{
    const elements chief{6.9e6, 0.02, 97.0 * deg, 1.0, 2.0, 0.5};
    const state6 rvC = cartesian_from_elements(chief, egm2008.mu);
    const lvlh_frame fr = lvlh_from_chief(egm2008, j2_moon_forces(), 300.0, rvC);
    ASSERT_GT(std::abs(fr.omega_HN_H.x()), 1e-7);
    state6 rel;
    rel << 2.0e4, -5.0e4, 3.0e4, 1.5, -40.0, 12.0;
    const std::array<velocity_frame, 3> all{velocity_frame::rotating, velocity_frame::osculating,
                                            velocity_frame::inertial};
    for (velocity_frame a : all)
        for (velocity_frame b : all) {
            const state6 there = convert_velocity(rel, a, b, fr.omega_HN_H);
            const state6 back = convert_velocity(there, b, a, fr.omega_HN_H);
            EXPECT_TRUE(there.head<3>() == rel.head<3>());
            // Rounding of v + omega x rho: |omega x rho| ~ 60 m/s, a few ulp of it.
            EXPECT_LT((back - rel).norm(), 1e-13);
            // Through the deputy's inertial state: the same as the direct conversion.
            const state6 rvD = inertial_from_relative(rvC, rel, fr, a);
            EXPECT_LT((relative_from_inertial(rvC, rvD, fr, b) - there).tail<3>().norm(), 1e-10);
        }
    // v_osc - v_rot = (omega_x, 0, 0) x rho = (0, -omega_x z, omega_x y), written out independently.
    const state6 osc = convert_velocity(rel, velocity_frame::rotating, velocity_frame::osculating, fr.omega_HN_H);
    const double wx = fr.omega_HN_H.x();
    EXPECT_EQ(osc[3], rel[3]);
    EXPECT_NEAR(osc[4], rel[4] - wx * rel[2], 1e-14);
    EXPECT_NEAR(osc[5], rel[5] + wx * rel[1], 1e-14);
    // Two-body forces: the frame of lvlh_from_chief(rv), omega_x = 0, and rotating == osculating bit for bit.
    const lvlh_frame kep = lvlh_from_chief(egm2008, force_model{}, 300.0, rvC);
    EXPECT_TRUE(kep.omega_HN_H == lvlh_from_chief(rvC).omega_HN_H);
    EXPECT_EQ(kep.omega_HN_H.x(), 0.0);
    EXPECT_TRUE(convert_velocity(rel, velocity_frame::rotating, velocity_frame::osculating, kep.omega_HN_H) == rel);
}

// in_frame_with_less_roll (the truth's rotating-frame state read with another roll, as the models' conventions need):
// against the same deputy read through its inertial state in a frame whose roll is smaller by d, built independently
// (lvlh_frame with omega_x - d, relative_from_inertial). d = omega_x is the osculating reading, d = 0 changes no bit.
// Tolerance: a few ulp of |w| + |omega| |rho| (~100 m/s here); a sign or component error is off by 2 |d| |rho|,
// ~0.1 m/s.
TEST(lvlh, state_in_frame_with_less_roll_is_the_inertial_state_in_that_frame)
{
    const elements chief{6.9e6, 0.02, 97.0 * deg, 1.0, 2.0, 0.5};
    const state6 rvC = cartesian_from_elements(chief, egm2008.mu);
    const lvlh_frame fr = lvlh_from_chief(egm2008, j2_moon_forces(), 300.0, rvC);
    const double wx = fr.omega_HN_H.x();
    ASSERT_GT(std::abs(wx), 1e-7);
    state6 rel;
    rel << 2.0e4, -5.0e4, 3.0e4, 1.5, -40.0, 12.0;
    const state6 rvD = inertial_from_relative(rvC, rel, fr, velocity_frame::rotating);
    for (const double d : {wx, -3.0 * wx, 0.5 * wx, 1e-3}) {
        lvlh_frame less = fr;
        less.omega_HN_H.x() -= d;
        const state6 want = relative_from_inertial(rvC, rvD, less, velocity_frame::rotating);
        const state6 got = in_frame_with_less_roll(rel, d);
        EXPECT_TRUE(got.head<3>() == rel.head<3>());
        EXPECT_LT((got - want).tail<3>().norm(), 1e-10) << "d = " << d;
        EXPECT_GT((got - rel).tail<3>().norm(), 0.9 * std::abs(d) * 3.0e4) << "d = " << d; // not vacuous
    }
    EXPECT_LT((in_frame_with_less_roll(rel, wx) -
               convert_velocity(rel, velocity_frame::rotating, velocity_frame::osculating, fr.omega_HN_H))
                  .norm(),
              1e-14 * 1e2);
    EXPECT_TRUE(in_frame_with_less_roll(rel, 0.0) == rel);
}

// The engine's initial states (initialize_deputy): a given deputy keeps its components in the convention it was
// given in, and a J2 rule's inertial difference (Hou eq. 28, solved by j2_solve) is the inertial state the truth
// integrates, under J2 truth, to rounding.
TEST(lvlh, initial_states_keep_the_given_convention_and_the_rules_inertial_velocity)
{
    const force_model fm = j2_forces();
    // Hou et al. 2012 sec. 3 chief and deputy (inertial-difference velocity, eq. 28 solves wx, wy).
    const elements chief{1.3156e7, 0.5, 45.0 * deg, 0.0, 30.0 * deg, 30.0 * deg};
    state6 given;
    given << 344.2817, 0.0, 68.8564, 0.0, 0.0, 0.1070;
    const vec3 omega = lvlh_from_chief(hou2012, fm, 0.0, cartesian_from_elements(chief, hou2012.mu)).omega_HN_H;
    ASSERT_NE(omega.x(), 0.0);

    const initial_relative_state rule1 =
        initialize_deputy(&j2_rule1_init, hou2012, fm, chief, given, velocity_frame::inertial, {});
    const state6 w = j2_solve(hou2012, chief, given, j2_rule_kind::rule1, 0);
    // Through the kernel's two-body conversion and back: a few ulp of the 1 m/s velocities.
    EXPECT_LT((rule1.inertial - w).norm(), 1e-15);
    const std::vector<double> t0{0.0};
    const truth_trajectory tr = truth_propagate(hou2012, fm, chief, rule1.rotating, t0);
    ASSERT_EQ(tr.status, truth_status::ok);
    EXPECT_LT((tr.rel_w_H[0] - w).tail<3>().norm(), 1e-15);
    EXPECT_LT((tr.rel_H[0] - rule1.rotating).norm(), 1e-12);

    // `given` in each convention: that convention's components come back, the others are its conversions.
    state6 rel;
    rel << 500.0, -300.0, 200.0, 0.1, -0.2, 0.3;
    for (velocity_frame v : {velocity_frame::rotating, velocity_frame::inertial}) {
        const initial_relative_state g = initialize_deputy(&given_init, hou2012, fm, chief, rel, v, {});
        const state6& back = v == velocity_frame::rotating ? g.rotating : g.inertial;
        EXPECT_LT((back - rel).norm(), 1e-15);
        EXPECT_LT((convert_velocity(rel, v, velocity_frame::osculating, omega) - g.osculating).norm(), 1e-15);
    }
}

// The block form the truth's outputs use (relative_from_inertial_block) against the scalar frame and conversions, lane
// by lane, for 16 different chiefs (e = 0 .. 0.6, inclinations 0.1 .. 100 deg) with J2 + Moon perturbing accelerations
// (so the roll omega_x is not zero) and deputies 1 m .. 100 km away. Tolerance: a few ulp of each quantity's scale
// (|rho| for positions, |w| + |omega| |rho| for velocities); an axis, sign or index error is off by O(1) of it.
TEST(lvlh, block_form_equals_scalar_frame_and_conversions)
{
    constexpr std::size_t W = force_block_lanes;
    double chief[6][W], acc[3][W], rel[6][W], w_H[6][W], v_H[6][W], om_x[W];
    std::vector<state6> rvC(W), rho(W);
    std::vector<vec3> a(W);
    for (std::size_t l = 0; l < W; ++l) {
        const double u = static_cast<double>(l) / W;
        const elements el{7.0e6 / (1.0 - 0.6 * u), 0.6 * u, (0.1 + 100.0 * u) * deg, 3.0 * u, 1.0 + u, 6.0 * u};
        rvC[l] = cartesian_from_elements(el, egm2008.mu);
        a[l] = perturbing_acceleration(egm2008, j2_moon_forces(), 1e3 * u, rvC[l].head<3>());
        const double sep = std::pow(10.0, 5.0 * u);
        rho[l] << sep * std::sin(7.0 * u), -sep, 0.5 * sep * std::cos(3.0 * u), 1e-3 * sep, 2e-3 * sep * u, -1e-3 * sep;
        for (std::size_t j = 0; j < 6; ++j) {
            chief[j][l] = rvC[l][static_cast<Eigen::Index>(j)];
            rel[j][l] = rho[l][static_cast<Eigen::Index>(j)];
        }
        for (std::size_t j = 0; j < 3; ++j) acc[j][l] = a[l][static_cast<Eigen::Index>(j)];
    }
    relative_from_inertial_block(chief, acc, rel, w_H, v_H, om_x);
    for (std::size_t l = 0; l < W; ++l) {
        const lvlh_frame fr = lvlh_from_chief(rvC[l], a[l]);
        ASSERT_GT(std::abs(fr.omega_HN_H.x()), 1e-12);
        // The roll the block's rel_H holds: the scalar frame's and roll_rate's, to a few ulp of itself.
        EXPECT_NEAR(om_x[l], fr.omega_HN_H.x(), 1e-14 * std::abs(fr.omega_HN_H.x())) << "lane " << l;
        EXPECT_NEAR(om_x[l], roll_rate(rvC[l], a[l]), 1e-14 * std::abs(fr.omega_HN_H.x())) << "lane " << l;
        // The scalar path from rho itself (relative_from_inertial would round rho through r_D = r_C + rho).
        state6 w;
        w.head<3>() = fr.dcm_HN * rho[l].head<3>();
        w.tail<3>() = fr.dcm_HN * rho[l].tail<3>();
        const state6 v = convert_velocity(w, velocity_frame::inertial, velocity_frame::rotating, fr.omega_HN_H);
        const double pos_scale = rho[l].head<3>().norm();
        const double vel_scale = w.tail<3>().norm() + fr.omega_HN_H.norm() * pos_scale;
        for (std::size_t j = 0; j < 6; ++j) {
            const double scale = j < 3 ? pos_scale : vel_scale;
            EXPECT_NEAR(w_H[j][l], w[static_cast<Eigen::Index>(j)], 1e-14 * scale) << "lane " << l << " row " << j;
            EXPECT_NEAR(v_H[j][l], v[static_cast<Eigen::Index>(j)], 1e-14 * scale) << "lane " << l << " row " << j;
        }
    }
    // No perturbing acceleration (two-body forces): no roll, exactly.
    const double none[3][W] = {};
    relative_from_inertial_block(chief, none, rel, w_H, v_H, om_x);
    for (std::size_t l = 0; l < W; ++l) EXPECT_EQ(om_x[l], 0.0) << "lane " << l;
}
