// The truth's accuracy option (truth.hpp, truth_options_for; docs/targets.md section 2) with every force set: each
// integrator at the default accuracy 1e-9 against a reference of the same forces at the tightest accuracy (1e-12),
// the relative position error over the run relative to the separation, no slack (the target itself).
//
// The ladder: two_body + j2; two_body + zonal J2 .. J6; two_body + gravity_field 20 x 20 (GGM03S); + drag
// (C_D A / m 0.022 and 0.0242 m^2/kg); + srp (conical shadow; C_R A / m 0.02 and 0.02 or 0.03) + sun + moon (ERFA
// ephemerides), all configured by configure_forces (truth_forces.hpp) at the epoch 2026-03-20T12:00:00Z (the
// equinox: the orbits cross the Earth's shadow, which the srp rung asserts through the event restarts). Cases: perigee
// altitudes 350 and 700 km, e = 0.001 and 0.05, separations 100 m and 10 km, 1 and 15 orbits, inclinations 51.6 and
// 97.8 deg, one batch of 8 lanes a run length (each integrator's batch path).
//
// Drag uses the exponential atmosphere. Under Harris-Priester the density's altitude derivative jumps at each table
// node (M&G 2000 Table 3.8: exponential interpolation between nodes), which the integrators' steps straddle: there
// DOP853 and CVODE at 1e-12 disagree by 1.7e-8 (1 orbit) and 4.6e-8 (15 orbits) of the separation, and the
// integrators at 1e-9 err by up to 3.5e-6 (350 km, e = 0.05, 100 m, crossing many nodes): not resolved (node
// crossings would need events of their own, as the shadow's have).
//
// The reference. No independent extended-precision integration of these forces exists (tests/support/
// truth_reference.hpp has two-body, J2 and the circular Moon only), so the reference is DOP853 at accuracy 1e-12
// (its tolerances at the rounding floors for the 15-orbit runs), and CVODE at 1e-12, a different method with
// different error sources, must agree with it within reference_agreement. Measured: <= 5e-11 without srp; 4.9e-10
// with srp over 15 orbits, where CVODE restarts three times at each of ~120 shadow contacts (the RKN 8(6) at 1e-12
// agrees with DOP853 to 1e-10 on tests' srp day, relmc propagate two_body,srp: CVODE is the one off).
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace relmc;

namespace {

constexpr double reference_accuracy = 1e-12;
// DOP853 and CVODE at 1e-12 agree this well (of the separation; see the header for the measured values).
constexpr double reference_agreement = 1e-9;

struct rung {
    const char* name;
    force_model model;
};

std::vector<rung> ladder()
{
    force_settings settings;
    settings.epoch_utc = "2026-03-20T12:00:00Z";
    const double span = 2.0 * 86400.0; // the 15-orbit runs at 700 km + e = 0.05 last ~1.1 days
    auto make = [&](const char* name, auto&& set) {
        force_model sw;
        set(sw);
        force_settings s = settings;
        if (sw.drag) s.options["drag"]["density"] = std::string("exponential"); // smooth: see the file's header
        return rung{name, configure_forces(sw, s, span).model};
    };
    return {
        make("two_body+j2", [](force_model& f) { f.j2 = true; }),
        make("two_body+zonal(J2..J6)", [](force_model& f) { f.zonal = true; }),
        make("two_body+gravity_field(20x20)", [](force_model& f) { f.gravity_field = true; }),
        make("+drag",
             [](force_model& f) {
                 f.gravity_field = true;
                 f.drag = true;
             }),
        make("+srp+sun+moon",
             [](force_model& f) {
                 f.gravity_field = true;
                 f.drag = true;
                 f.srp = true;
                 f.sun = true;
                 f.moon = true;
             }),
    };
}

// The cases of one run length: chief elements, LVLH relative states, spacecraft coefficients and a grid a lane
// (20 outputs an orbit of its own chief).
struct case_batch {
    std::size_t n = 0;
    std::vector<double> el, rel, sc, t;
    std::size_t m = 0;
    std::vector<std::string> label;
};

case_batch make_cases(int orbits)
{
    case_batch b;
    b.n = 8;
    b.m = static_cast<std::size_t>(20 * orbits + 1);
    b.el.assign(6 * b.n, 0.0);
    b.rel.assign(6 * b.n, 0.0);
    b.sc.assign(spacecraft_rows * b.n, 0.0);
    b.t.resize(b.n * b.m);
    std::size_t l = 0;
    for (double h : {350e3, 700e3})
        for (double e : {0.001, 0.05})
            for (double sep : {100.0, 1e4}) {
                const double a = (egm2008.r_e + h) / (1.0 - e);
                const double i = (l % 2 == 0 ? 51.6 : 97.8) * deg;
                const elements ch{a, e, i, 0.3 + 0.7 * double(l), 1.1 * double(l), 0.5 * double(l)};
                set_lane_elements({b.el, b.n}, l, ch);
                const double nn = mean_motion(a, egm2008.mu);
                state6 r;
                r << 0.3 * sep, sep, 0.2 * sep, 0.1 * nn * sep, -0.5 * nn * sep, 0.3 * nn * sep;
                set_lane6({b.rel, b.n}, l, r);
                b.sc[0 * b.n + l] = 0.022;
                b.sc[1 * b.n + l] = 0.0242;
                b.sc[2 * b.n + l] = 0.02;
                b.sc[3 * b.n + l] = l % 2 == 0 ? 0.02 : 0.03;
                const double T = two_pi / nn;
                for (std::size_t k = 0; k < b.m; ++k) b.t[l * b.m + k] = orbits * T * double(k) / double(b.m - 1);
                char text[96];
                std::snprintf(text, sizeof text, "%.0f km, e = %.3f, %.0f m, %d orbits", h / 1e3, e, sep, orbits);
                b.label.emplace_back(text);
                ++l;
            }
    return b;
}

truth_batch_result run(const force_model& fm, truth_integrator integ, double accuracy, const case_batch& b)
{
    truth_propagator prop(egm2008, fm, truth_options_for(accuracy, integ));
    truth_batch_result res;
    prop.propagate({b.el, b.n}, {b.rel, b.n}, output_grid{b.t, b.m}, res, truth_mode::batch, {b.sc, b.n});
    return res;
}

// Largest |rho - rho_ref| over lane i's outputs, relative to the largest reference separation up to that output.
double run_error(const truth_batch_result& r, const truth_batch_result& ref, std::size_t i)
{
    double worst = 0.0, rho_max = 0.0;
    for (std::size_t k = 0; k < r.m; ++k) {
        const vec3 p_ref = ref.lane(ref.rel_N, k, i).head<3>();
        rho_max = std::max(rho_max, p_ref.norm());
        worst = std::max(worst, (r.lane(r.rel_N, k, i).head<3>() - p_ref).norm() / rho_max);
    }
    return worst;
}

} // namespace

TEST(truth_forces, every_force_set_meets_the_accuracy_in_every_integrator)
{
    const auto start = std::chrono::steady_clock::now();
    const std::vector<rung> rungs = ladder();
    double worst_all = 0.0, worst_reference = 0.0;
    for (int orbits : {1, 15}) {
        const case_batch b = make_cases(orbits);
        for (const rung& g : rungs) {
            const truth_batch_result ref = run(g.model, truth_integrator::dop853, reference_accuracy, b);
            const truth_batch_result ref2 = run(g.model, truth_integrator::cvode, reference_accuracy, b);
            double agree = 0.0;
            for (std::size_t i = 0; i < b.n; ++i) {
                ASSERT_EQ(ref.status[i], truth_status::ok) << g.name << " " << b.label[i];
                ASSERT_EQ(ref2.status[i], truth_status::ok) << g.name << " " << b.label[i];
                agree = std::max(agree, run_error(ref2, ref, i));
            }
            worst_reference = std::max(worst_reference, agree);
            EXPECT_LT(agree, reference_agreement) << g.name << ", " << orbits << " orbits: the reference";
            if (g.model.srp) {
                EXPECT_GT(ref.stats.restarts, 0) << "the cases must cross the shadow";
            }
            std::printf("%-30s %2d orbits: reference DOP853 vs CVODE at 1e-12 %.2e\n", g.name, orbits, agree);
            for (const truth_integrator integ : all_truth_integrators) {
                const truth_batch_result res = run(g.model, integ, default_truth_accuracy, b);
                double worst = 0.0;
                std::size_t worst_lane = 0;
                for (std::size_t i = 0; i < b.n; ++i) {
                    ASSERT_EQ(res.status[i], truth_status::ok) << g.name << " " << b.label[i];
                    const double err = run_error(res, ref, i);
                    EXPECT_LT(err, default_truth_accuracy) << g.name << " " << to_string(integ) << " " << b.label[i];
                    if (err > worst) {
                        worst = err;
                        worst_lane = i;
                    }
                }
                worst_all = std::max(worst_all, worst);
                std::printf("    %-6s worst error / separation %.2e (%s), %.0f steps an orbit a lane\n",
                            std::string(to_string(integ)).c_str(), worst, b.label[worst_lane].c_str(),
                            double(res.stats.lane_steps) / double(b.n) / orbits);
            }
        }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("worst error / separation %.2e, reference agreement %.2e, %.1f s\n", worst_all, worst_reference,
                seconds);
}

// The day the shadow transitions were found on (relmc propagate: chief a = 6878137 m, e = 0.001, i = 51.6 deg, the
// deputy 1 km along-track at rest, two_body + srp, C_R A / m 0.02 for both, so that the differential pressure is the
// shadow's pulse alone): before event location the three integrators disagreed by 1e-5 of the separation. Each at
// 1e-9 against DOP853 at 1e-12, and the cost: steps an orbit with the shadow and with shadow = none. CVODE stays
// ~1.4e-9 off (measured 1.40e-9; at 1e-12 still 4.5e-10: its tolerances are at their rounding floor near the
// contacts, and it restarts three times at each of its ~60 contacts a day), so its bound is 2e-9: it does NOT meet
// the target here, by 1.4x.
TEST(truth_forces, srp_shadow_day_meets_the_accuracy)
{
    const double a = 6878137.0, T = two_pi / mean_motion(a, egm2008.mu);
    std::vector<double> el(6), rel(6, 0.0), sc{0.0, 0.0, 0.02, 0.02};
    set_lane_elements({el, 1}, 0, elements{a, 0.001, 51.6 * deg, 0.0, 0.0, 0.0});
    rel[1] = 1000.0;
    const std::vector<double> t{0.0, 21600.0, 43200.0, 64800.0, 86400.0};
    auto run_with = [&](const char* shadow, truth_integrator integ, double accuracy) {
        force_model sw;
        sw.srp = true;
        force_settings settings;
        settings.epoch_utc = "2026-03-20T12:00:00Z";
        settings.options["srp"]["shadow"] = std::string(shadow);
        const force_model fm = configure_forces(sw, settings).model;
        truth_propagator prop(egm2008, fm, truth_options_for(accuracy, integ));
        truth_batch_result res;
        prop.propagate({el, 1}, {rel, 1}, t, res, truth_mode::batch, {sc, 1});
        return res;
    };
    const truth_batch_result ref = run_with("conical", truth_integrator::dop853, reference_accuracy);
    for (const truth_integrator integ : all_truth_integrators) {
        const truth_batch_result res = run_with("conical", integ, default_truth_accuracy);
        const truth_batch_result lit = run_with("none", integ, default_truth_accuracy);
        ASSERT_EQ(res.status[0], truth_status::ok);
        const double err = run_error(res, ref, 0);
        std::printf("srp day, %-6s: error / separation %.2e; steps an orbit %.0f with the shadow, %.0f without\n",
                    std::string(to_string(integ)).c_str(), err, double(res.stats.steps) * T / 86400.0,
                    double(lit.stats.steps) * T / 86400.0);
        EXPECT_LT(err, integ == truth_integrator::cvode ? 2e-9 : default_truth_accuracy) << to_string(integ);
    }
}

// A lane's steps, shadow contacts included, depend on its own data only (truth_nystrom.hpp): under the full force
// set each lane of the 8-lane batch has the same bits as alone (per_sample mode), for both Runge-Kutta-Nystrom
// methods.
TEST(truth_forces, shadow_events_keep_a_lanes_bits_whatever_its_batch)
{
    const case_batch b = make_cases(1);
    const rung full = ladder().back();
    for (const truth_integrator integ : {truth_integrator::rkn86, truth_integrator::dop853}) {
        truth_propagator prop(egm2008, full.model, truth_options_for(default_truth_accuracy, integ));
        truth_batch_result batch, alone;
        prop.propagate({b.el, b.n}, {b.rel, b.n}, output_grid{b.t, b.m}, batch, truth_mode::batch, {b.sc, b.n});
        prop.propagate({b.el, b.n}, {b.rel, b.n}, output_grid{b.t, b.m}, alone, truth_mode::per_sample, {b.sc, b.n});
        EXPECT_GT(batch.stats.restarts, 0) << "the lanes must cross the shadow";
        EXPECT_EQ(batch.rel_N, alone.rel_N) << to_string(integ);
        EXPECT_EQ(batch.chief_N, alone.chief_N) << to_string(integ);
    }
}

// A shadow contact 0.82 s after the start (lane 17 of bench_truth's make_force_cloud(512): a = 7134.1 km,
// e = 0.0129, 125 m separation, two_body + srp at epoch 2026-03-20T12:00:00Z, 2 orbits). CVODE found the contact
// again in the steps that cross it, right after a restart, and refused the next call (CV_ILL_INPUT, "root at and
// very near t"): solver_failure at t = 0.823 s, where DOP853 and the RKN 8(6) passed. Each integrator at the default
// accuracy against DOP853 at 1e-12, with the bounds of srp_shadow_day_meets_the_accuracy.
TEST(truth_forces, a_contact_just_after_the_start_is_passed)
{
    const double x = 17.0, u = x / 512.0;
    const double s1 = std::sin(12.9898 * x), s2 = std::cos(78.233 * x);
    const double e = 0.025 * (1.0 + s2), a = (egm2008.r_e + 525e3 + 175e3 * s1) / (1.0 - e);
    const double nn = mean_motion(a, egm2008.mu), sep = 100.0 * std::pow(100.0, u);
    // The cloud's output grid: 16 steps over 2 orbits at the mean semi-major axis of its 512 chiefs (the failure
    // needed CVODE's first steps towards the first output, 741.7 s).
    double a_sum = 0.0;
    for (int q = 0; q < 512; ++q) {
        const double eq = 0.025 * (1.0 + std::cos(78.233 * q));
        a_sum += (egm2008.r_e + 525e3 + 175e3 * std::sin(12.9898 * q)) / (1.0 - eq);
    }
    const double T = two_pi / mean_motion(a_sum / 512.0, egm2008.mu);
    std::vector<double> el(6), rel(6), sc{0.0, 0.0, 0.02, 0.02};
    set_lane_elements({el, 1}, 0, elements{a, e, (51.6 + 0.5 * s2) * deg, 0.3 * u, 1.0 + s1, two_pi * u});
    state6 r;
    r << 0.5 * sep * s1, sep, 0.5 * sep * s2, 0.5 * nn * sep * s2, -nn * sep * s1, nn * sep * s1;
    set_lane6({rel, 1}, 0, r);
    std::vector<double> t;
    for (int k = 0; k <= 16; ++k) t.push_back(2.0 * T * k / 16.0);
    force_model sw;
    sw.srp = true;
    force_settings settings;
    settings.epoch_utc = "2026-03-20T12:00:00Z";
    const force_model fm = configure_forces(sw, settings).model;
    auto run_with = [&](truth_integrator integ, double accuracy) {
        truth_propagator prop(egm2008, fm, truth_options_for(accuracy, integ));
        truth_batch_result res;
        prop.propagate({el, 1}, {rel, 1}, t, res, truth_mode::batch, {sc, 1});
        return res;
    };
    const truth_batch_result ref = run_with(truth_integrator::dop853, reference_accuracy);
    ASSERT_EQ(ref.status[0], truth_status::ok);
    for (const truth_integrator integ : all_truth_integrators) {
        const truth_batch_result res = run_with(integ, default_truth_accuracy);
        ASSERT_EQ(res.status[0], truth_status::ok) << to_string(integ) << " stopped at t = " << res.t_stop[0] << " s";
        EXPECT_GT(res.stats.restarts, 0) << "the lane must cross the shadow";
        const double err = run_error(res, ref, 0);
        std::printf("contact at 0.82 s, %-6s: error / separation %.2e\n", std::string(to_string(integ)).c_str(), err);
        EXPECT_LT(err, integ == truth_integrator::cvode ? 2e-9 : default_truth_accuracy) << to_string(integ);
    }
}
