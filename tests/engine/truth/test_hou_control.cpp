// Tests of relmc/engine/truth/hou_control.hpp: the Hou et al. (2012) sec. 4 loose control run inside the truth
// integration. The case is the paper's sec. 4 formation (chief a = 1.3156e7 m, e = 0.5, i = 88 deg, Omega = 0, omega =
// f = 30 deg; deputy xi = eta = zeta = 6378.1363 m with the velocities of eqs (31) + (32)), shortened to 200
// revolutions with a maneuver every 50 so that the whole file runs in about 2 s. The maneuver solve itself (eq. (33) on
// a constructed drift) is tested in tests/kernels/rules/test_hou_loose_control.cpp.
#include "relmc/engine/truth/hou_control.hpp"
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/rules/hou_loose_control.hpp"
#include "relmc/kernels/rules/j2_rules.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace relmc;

namespace {

const elements sec4_chief{1.3156e7, 0.5, 88.0 * deg, 0.0, 30.0 * deg, 30.0 * deg};
constexpr std::size_t revs = 200;
constexpr std::size_t every = 50;
constexpr std::size_t ppr = 8;          // study grid points per revolution
constexpr std::size_t control_ppr = 32; // control grid (drift estimates), as in studies/hou2012_control.toml

// Deputy of Hou sec. 4 with the rule 2 + compensation velocities (eqs (31) + (32)), rotating-frame rate.
state6 sec4_deputy()
{
    state6 s;
    s << 6378.1363, 6378.1363, 6378.1363, 0.0, 0.0, 0.0;
    const state6 w = j2_solve(hou2012, sec4_chief, s, j2_rule_kind::rule2, j2_nl_steps);
    return convert_velocity(w, velocity_frame::inertial, velocity_frame::rotating,
                            lvlh_from_elements(sec4_chief, hou2012.mu).omega_HN_H);
}

double period()
{
    return two_pi / mean_motion(sec4_chief.a, hou2012.mu);
}

std::vector<double> grid(std::size_t r)
{
    std::vector<double> t(r * ppr + 1);
    for (std::size_t k = 0; k < t.size(); ++k) t[k] = period() * static_cast<double>(k) / static_cast<double>(ppr);
    return t;
}

// The truth options of studies/hou2012_control.toml (rtol 1e-12, atol 1e-6 m; evaluate.cpp study_truth_options).
truth_options options()
{
    truth_options o;
    o.tol.rtol = 1e-12;
    o.tol.rtol_chief = 1e-12;
    o.tol.atol_pos = 1e-6;
    o.tol.atol_vel = 1e-9;
    return o;
}

// Tighter truth (the truth.hpp defaults): the chief to 1e-15.
truth_options tight_options()
{
    return truth_options{};
}

struct run {
    truth_batch_result out;
    control_record rec;
};

run control_run(bool moon, bool apply, std::size_t r = revs, std::size_t k = every, double f_c = sec4_chief.f,
                const truth_options& opt = options())
{
    force_model fm;
    fm.j2 = true;
    fm.moon_circular = moon;
    truth_propagator prop(hou2012, fm, opt);
    const std::vector<double> t = grid(r);
    run x;
    x.out.resize(1, t.size());
    hou_control_settings s;
    s.every_revs = k;
    s.apply = apply;
    s.f_control = f_c;
    s.points_per_rev = control_ppr;
    propagate_with_control(prop, s, sec4_chief, sec4_deputy(), t, period(), ppr, x.out, 0, x.rec);
    return x;
}

void print(const char* name, const control_record& rec)
{
    std::printf("%s: dv_total %.6e m/s\n", name, rec.dv_total);
    for (const auto& m : rec.maneuvers)
        std::printf("  #%d rev %.4f dv %.4e m/s, rates (%.3e, %.3e, %.3e) rad/s, N %d, condition %.3e\n", m.index,
                    m.revolution, m.dv, m.drift_rates.x(), m.drift_rates.y(), m.drift_rates.z(), m.revolutions,
                    m.condition);
}

} // namespace

// Every maneuver cancels the drift it was computed from: the drift estimated over the next segment (before the
// next maneuver) is much smaller than the one before the first maneuver, and than the uncontrolled formation's
// drift over the same revolutions; delta-v is recorded and sums the impulses.
TEST(hou_control, drift_rates_fall_after_each_maneuver)
{
    const run ctl = control_run(false, true);
    const run free = control_run(false, false);
    print("controlled", ctl.rec);
    print("uncontrolled", free.rec);
    ASSERT_EQ(ctl.rec.status, truth_status::ok);
    ASSERT_EQ(free.rec.status, truth_status::ok);
    const std::size_t J = control_maneuver_slots(revs, every);
    ASSERT_EQ(J, 4U);
    ASSERT_EQ(ctl.rec.maneuvers.size(), J);
    ASSERT_EQ(free.rec.maneuvers.size(), J);

    double sum = 0;
    const double T = period();
    for (std::size_t j = 0; j < J; ++j) {
        const control_maneuver& m = ctl.rec.maneuvers[j];
        EXPECT_EQ(m.status, maneuver_status::applied);
        EXPECT_EQ(free.rec.maneuvers[j].status, maneuver_status::recorded_only);
        ASSERT_TRUE(m.dv_H.allFinite());
        EXPECT_GT(m.dv, 0.0);
        EXPECT_DOUBLE_EQ(m.dv, m.dv_H.norm());
        sum += m.dv;
        // The control point: the chief's f = 30 deg passage following (j + 1) K T, refined to 1e-11 rad
        // (hou_control.cpp; 1e-10 allows the last Newton step's round-off); within one period of (j + 1) K T.
        EXPECT_NEAR(m.chief_f, sec4_chief.f, 1e-10) << j;
        EXPECT_GT(m.t, static_cast<double>((j + 1) * every) * T) << j;
        EXPECT_LT(m.t, static_cast<double>((j + 1) * every + 1) * T) << j;
        // Eq. (35) N: windows 0..49 for the first segment, then from the first window after the maneuver to the
        // last one before the next.
        EXPECT_EQ(m.revolutions, j == 0 ? 49 : 48) << j;
    }
    EXPECT_DOUBLE_EQ(ctl.rec.dv_total, sum);
    EXPECT_EQ(free.rec.dv_total, 0.0);

    // Before the first maneuver both runs are the same integration: identical estimate and impulse.
    EXPECT_EQ(ctl.rec.maneuvers[0].drift_rates, free.rec.maneuvers[0].drift_rates);
    EXPECT_EQ(ctl.rec.maneuvers[0].dv_H, free.rec.maneuvers[0].dv_H);

    // Measured (rad/s): uncontrolled |Delta| = 2.44e-11 in every segment; controlled 2.44e-11 before the first
    // maneuver, then 7.6e-13, 1.0e-12 and 2.9e-12 (what is left is the estimate's floor over 50 revolutions: the
    // J2 long-period terms that eq. (35) reads as secular). Bounds: below 1/5 of the first and of the uncontrolled
    // drift (the smallest measured margin is 8x).
    const double before = ctl.rec.maneuvers[0].drift_rates.norm();
    for (std::size_t j = 1; j < J; ++j) {
        const double after = ctl.rec.maneuvers[j].drift_rates.norm();
        const double uncontrolled = free.rec.maneuvers[j].drift_rates.norm();
        EXPECT_LT(after, 0.2 * before) << j;
        EXPECT_LT(after, 0.2 * uncontrolled) << j;
    }

    // The revolution-averaged Delta (M + omega) drifts freely by (number of revolutions) x Delta_2 T without control;
    // with control it moves by much less (measured 5.2e-5 rad free against 1.4e-5 controlled over 199 revolutions,
    // the controlled change coming almost entirely from the first 50). Bound: half.
    const double free_change = free.rec.revolution_averages.back().y() - free.rec.revolution_averages.front().y();
    const double ctl_change = ctl.rec.revolution_averages.back().y() - ctl.rec.revolution_averages.front().y();
    std::printf("Delta(M + omega) revolution average, last - first: free %.3e rad, controlled %.3e rad\n", free_change,
                ctl_change);
    EXPECT_NEAR(free_change, free.rec.maneuvers[0].drift_rates.y() * T * (revs - 1), 0.1 * std::abs(free_change));
    EXPECT_LT(std::abs(ctl_change), 0.5 * std::abs(free_change));
}

// With apply = false the loop only restarts the integration at the control points; the trajectory must then be the
// uninterrupted truth's, within the integrator's tolerance. With the Moon this checks that each segment's
// propagator carries the Moon's phase at the absolute time (a segment restarted with the epoch's phase would put
// the Moon 2 rad off after 50 revolutions).
TEST(hou_control, uncontrolled_segments_equal_one_integration_with_the_moon)
{
    const run free = control_run(true, false, revs, every, sec4_chief.f, tight_options());
    force_model fm;
    fm.j2 = true;
    fm.moon_circular = true;
    truth_propagator prop(hou2012, fm, tight_options());
    const std::vector<double> t = grid(revs);
    std::vector<double> el(6), rel(6);
    set_lane_elements(soa_view{el, 1}, 0, sec4_chief);
    set_lane6(soa_view{rel, 1}, 0, sec4_deputy());
    truth_batch_result ref;
    prop.propagate(soa_cview{el, 1}, soa_cview{rel, 1}, t, ref);
    ASSERT_EQ(ref.status[0], truth_status::ok);
    double worst = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        const vec3 a = free.out.lane(free.out.rel_H, k, 0).head<3>();
        const vec3 b = ref.lane(ref.rel_H, k, 0).head<3>();
        worst = std::max(worst, (a - b).norm() / b.norm());
    }
    // Measured 2.2e-8 of the separation over 200 revolutions with the truth.hpp default tolerances (restarting from
    // interpolated states perturbs each segment at the tolerance level; the along-track phase error then grows over
    // the remaining revolutions; at the studies' rtol 1e-12 it is 2.6e-5, below that truth's own error of 1.2e-4
    // against rtol 1e-14). The Moon's effect on the relative motion over the run is 9e-4 of the separation, so a
    // wrong phase would fail by orders of magnitude. Bound 1e-6.
    std::printf("uncontrolled segments vs one integration (J2 + Moon, %zu rev): max |d rho| / |rho| = %.3e\n", revs,
                worst);
    EXPECT_LT(worst, 1e-6);
    // The frame's roll (truth_batch_result::roll, what evaluate_chunk reads the models' conventions with) is carried
    // through the segments too: the chief's J2 + Moon roll (at most 7.8e-8 rad/s for this chief, through zero twice an
    // orbit), equal to the uninterrupted run's to the chief's own difference (bound 1e-6 of its largest value, as
    // above; a roll not copied would be off by up to all of it).
    double roll_scale = 0, worst_roll = 0;
    for (std::size_t k = 0; k < t.size(); ++k) roll_scale = std::max(roll_scale, std::abs(ref.roll[k]));
    ASSERT_GT(roll_scale, 1e-8);
    for (std::size_t k = 0; k < t.size(); ++k)
        worst_roll = std::max(worst_roll, std::abs(free.out.roll[k] - ref.roll[k]) / roll_scale);
    std::printf("uncontrolled segments vs one integration: max |d omega_x| / max |omega_x| = %.3e (max %.3e rad/s)\n",
                worst_roll, roll_scale);
    EXPECT_LT(worst_roll, 1e-6);

    // Without restarting, the Moon's influence itself: J2-only truth differs by far more than the bound above.
    force_model j2only;
    j2only.j2 = true;
    truth_propagator p2(hou2012, j2only, tight_options());
    truth_batch_result no_moon;
    p2.propagate(soa_cview{el, 1}, soa_cview{rel, 1}, t, no_moon);
    const std::size_t k_end = t.size() - 1;
    const double moon_effect =
        (no_moon.lane(no_moon.rel_H, k_end, 0).head<3>() - ref.lane(ref.rel_H, k_end, 0).head<3>()).norm() /
        ref.lane(ref.rel_H, k_end, 0).head<3>().norm();
    std::printf("Moon's effect on the separation after %zu rev: %.3e of |rho|\n", revs, moon_effect);
    EXPECT_GT(moon_effect, 100 * 1e-6);
}

// A control point at perigee (e sin f = 0) makes eq. (33) singular (hou_loose_control.hpp): every maneuver is
// flagged, nothing is applied, the delta-v stays 0 and the trajectory is the uncontrolled one.
TEST(hou_control, singular_control_point_applies_nothing)
{
    const run x = control_run(false, true, 12, 4, 0.0);
    ASSERT_EQ(x.rec.status, truth_status::ok);
    ASSERT_EQ(x.rec.maneuvers.size(), 3U);
    for (const auto& m : x.rec.maneuvers) {
        EXPECT_EQ(m.status, maneuver_status::singular);
        EXPECT_TRUE(std::isnan(m.dv));
        EXPECT_NEAR(std::remainder(m.chief_f, two_pi), 0.0, 1e-10);
        EXPECT_GT(m.condition, hou_max_condition);
    }
    EXPECT_EQ(x.rec.dv_total, 0.0);
}

// Bad arguments are refused before any work.
TEST(hou_control, rejects_bad_grids)
{
    force_model fm;
    fm.j2 = true;
    truth_propagator prop(hou2012, fm, options());
    std::vector<double> t = grid(10);
    truth_batch_result out;
    out.resize(1, t.size());
    control_record rec;
    hou_control_settings s;
    s.every_revs = 2;
    EXPECT_THROW(propagate_with_control(prop, s, sec4_chief, sec4_deputy(), t, period(), ppr, out, 0, rec),
                 std::invalid_argument);
    s.every_revs = 3;
    EXPECT_THROW(propagate_with_control(prop, s, sec4_chief, sec4_deputy(), t, period(), ppr + 1, out, 0, rec),
                 std::invalid_argument);
    s.points_per_rev = 12; // not a multiple of the grid's 8
    EXPECT_THROW(propagate_with_control(prop, s, sec4_chief, sec4_deputy(), t, period(), ppr, out, 0, rec),
                 std::invalid_argument);
    s.points_per_rev = control_ppr;
    EXPECT_THROW(propagate_with_control(prop, s, sec4_chief, sec4_deputy(), t, period(), ppr, out, 1, rec),
                 std::invalid_argument);
}
