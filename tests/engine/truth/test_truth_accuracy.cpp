// The truth's accuracy option (truth.hpp truth_tolerances_for): the relative position error over the run, relative to
// the separation, stays below the requested accuracy, for both integrators, against quad-precision Kepler solutions
// (two-body) and a long-double Gragg-Bulirsch-Stoer integration (J2, Moon) of tests/support/truth_reference.hpp.
// Chiefs e = 0 .. 0.7 (perigee radius 7000 km), separations 1 m .. 100 km, 1 .. 50 orbits.
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "support/truth_reference.hpp"

using namespace relmc;
using namespace truth_reference;

namespace {

// Largest |rho - rho_ref| over the outputs, relative to the largest reference separation up to that output (the
// error "over the run relative to the separation").
double run_error(const truth_batch_result& r, std::size_t lane, const std::vector<vec3>& rho_ref)
{
    double worst = 0.0, rho_max = 0.0;
    for (std::size_t k = 0; k < rho_ref.size(); ++k) {
        rho_max = std::max(rho_max, rho_ref[k].norm());
        worst = std::max(worst, (r.lane(r.rel_N, k, lane).head<3>() - rho_ref[k]).norm() / rho_max);
    }
    return worst;
}

truth_batch_result run_one(const truth_options& opt, const force_model& fm, const state6& chief_N, const state6& rel_N,
                           const std::vector<double>& t)
{
    truth_propagator prop(egm2008, fm, opt);
    truth_batch_result res;
    prop.propagate_inertial({std::span<const double>(chief_N.data(), 6), 1},
                            {std::span<const double>(rel_N.data(), 6), 1}, t, res);
    return res;
}

std::vector<vec3> kepler_rho(const pair_case& pc, const std::vector<double>& t)
{
    const ref_state C0 = to_ld(pc.chief_N), D0 = to_ld(pc.chief_N, pc.rel_N);
    std::vector<vec3> out;
    for (double tk : t) {
        const ref_state C = kepler_ref(C0, egm2008.mu, tk), D = kepler_ref(D0, egm2008.mu, tk);
        out.emplace_back(double(D.r[0] - C.r[0]), double(D.r[1] - C.r[1]), double(D.r[2] - C.r[2]));
    }
    return out;
}

} // namespace

// Two-body: every chief e = 0, 0.1, 0.4, 0.7, separations 1 m, 1 km, 100 km, over 50 orbits (20 outputs an orbit, so
// the error over 1, 10 and 50 orbits are all inside the run's maximum), default accuracy 1e-9, every integrator.
TEST(truth_accuracy, two_body_within_target_against_quad_kepler)
{
    const force_model fm = classic_forces(true, false, false);
    for (truth_integrator integ : {truth_integrator::rkn86, truth_integrator::dop853, truth_integrator::cvode}) {
        const truth_options opt = truth_options_for(default_truth_accuracy, integ);
        for (double e : {0.0, 0.1, 0.4, 0.7}) {
            const double a = 7.0e6 / (1.0 - e);
            for (double sep : {1.0, 1e3, 1e5}) {
                const pair_case pc = make_pair(a, e, sep, egm2008.mu);
                const int orbits = integ == truth_integrator::cvode ? 10 : 50;
                const std::vector<double> t = grid(orbits * pc.period, 20 * orbits);
                const truth_batch_result res = run_one(opt, fm, pc.chief_N, pc.rel_N, t);
                ASSERT_EQ(res.status[0], truth_status::ok);
                const std::vector<vec3> ref = kepler_rho(pc, t);
                const double err = run_error(res, 0, ref);
                if (std::getenv("RELMC_TRUTH_ACCURACY_DETAIL"))
                    for (int o : {1, 2, 5, 10, 20, 50})
                        if (o <= orbits)
                            std::printf("   up to %2d orbits: %.2e\n", o,
                                        run_error(res, 0, std::vector<vec3>(ref.begin(), ref.begin() + 20 * o + 1)));
                std::printf("%-6s e = %.1f sep = %6.0e m, %2d orbits: max error / separation %.2e, %.1f steps/orbit\n",
                            std::string(to_string(integ)).c_str(), e, sep, orbits, err,
                            double(res.stats.steps) / orbits);
                EXPECT_LT(err, default_truth_accuracy) << to_string(integ) << " e = " << e << " sep = " << sep;
            }
        }
    }
}

// Short runs, where the per-lane tolerance scaling (lane_tolerances_for) gives the loosest tolerances: a quarter, one
// and two orbits, with one output (the end) or 8 an orbit, e = 0 .. 0.7, 1 m and 100 km, every integrator against
// the quad Kepler reference. The one-orbit runs are the worst case of the default accuracy (measured: RKN 8(6) up
// to 4.8e-10, DOP853 8.1e-10 at e = 0.1, 100 km, one output; a wider scan of e = 0 .. 0.7, 0.1 .. 3 orbits and
// 1 .. 200 outputs an orbit found nothing larger).
TEST(truth_accuracy, short_runs_within_target_against_quad_kepler)
{
    const force_model fm = classic_forces(true, false, false);
    for (const truth_integrator integ : all_truth_integrators) {
        const truth_options opt = truth_options_for(default_truth_accuracy, integ);
        double worst = 0.0;
        for (double e : {0.0, 0.1, 0.4, 0.7})
            for (double sep : {1.0, 1e5})
                for (double orbits : {0.25, 1.0, 2.0})
                    for (int per_orbit : {1, 8}) {
                        const pair_case pc = make_pair(7.0e6 / (1.0 - e), e, sep, egm2008.mu);
                        const int outputs = std::max(1, static_cast<int>(per_orbit * orbits));
                        const std::vector<double> t = grid(orbits * pc.period, outputs);
                        const truth_batch_result res = run_one(opt, fm, pc.chief_N, pc.rel_N, t);
                        ASSERT_EQ(res.status[0], truth_status::ok);
                        const double err = run_error(res, 0, kepler_rho(pc, t));
                        worst = std::max(worst, err);
                        EXPECT_LT(err, default_truth_accuracy) << to_string(integ) << " e = " << e << " sep = " << sep
                                                               << " orbits = " << orbits << " outputs = " << outputs;
                    }
        std::printf("%-6s short runs (0.25 .. 2 orbits): worst error / separation %.2e\n",
                    std::string(to_string(integ)).c_str(), worst);
    }
}

namespace {

// A chief with perigee radius 7000 km and eccentricity e, a deputy sep away (make_pair), both inertial.
struct perturbed_case {
    pair_case pc;
    std::vector<double> t;
};
perturbed_case make_case(double e, double sep, int orbits)
{
    perturbed_case c;
    c.pc = make_pair(7.0e6 / (1.0 - e), e, sep, egm2008.mu);
    c.t = grid(orbits * c.pc.period, 20 * orbits);
    return c;
}
// Reference macro steps an output interval (T / 20): 4 (80 an orbit) for near-circular chiefs, more at high e where
// the perigee passage is (1 + e)^2 / (1 - e^2)^1.5 times faster than the mean motion.
int macro_steps(double e)
{
    return e < 0.2 ? 4 : e < 0.5 ? 16 : 64;
}

std::vector<vec3> reference_rho(const force_model& fm, const perturbed_case& c, int per_output)
{
    // Quad differences where long double's would lose too much: separations below 100 m on the e = 0.7 chief
    // (period 35 000 s, apogee 40 000 km).
    const bool quad_difference = c.pc.rel_N.head<3>().norm() < 1e2 && c.pc.period > 3e4;
    const reference_trajectory ref =
        reference_integrate(egm2008, fm, c.pc.chief_N, c.pc.rel_N, c.t, per_output, quad_difference);
    std::vector<vec3> out;
    for (const state6& x : ref.rel_N) out.push_back(x.head<3>());
    return out;
}

double max_relative_difference(const std::vector<vec3>& a, const std::vector<vec3>& b)
{
    double worst = 0.0, rho_max = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        rho_max = std::max(rho_max, b[k].norm());
        worst = std::max(worst, (a[k] - b[k]).norm() / rho_max);
    }
    return worst;
}

} // namespace

// The long-double reference itself: against the quad Kepler solution (two-body) it is within 2e-11 of the separation
// over 2 orbits at e = 0.7, 1 m (the hardest case: fastest perigee, smallest separation, 40 000 km apogee), and under
// J2 + Moon its macro-step count is converged (halving the macro step moves it by < 2e-11 of the separation). So it
// resolves the 1e-9 under test with more than an order to spare.
TEST(truth_accuracy, long_double_reference_is_converged)
{
    const perturbed_case c = make_case(0.7, 1.0, 2);
    const std::vector<vec3> ref = reference_rho(classic_forces(true, false, false), c, macro_steps(0.7));
    const double vs_kepler = max_relative_difference(ref, kepler_rho(c.pc, c.t));
    force_model fm = classic_forces(true, true, true);
    fm.moon_params.inclination = 0.4;
    const std::vector<vec3> a = reference_rho(fm, c, macro_steps(0.7)), b = reference_rho(fm, c, 2 * macro_steps(0.7));
    const double halving = max_relative_difference(a, b);
    std::printf("reference vs quad Kepler %.2e, J2 + Moon macro-step halving %.2e (of the separation)\n", vs_kepler,
                halving);
    EXPECT_LT(vs_kepler, 2e-11);
    EXPECT_LT(halving, 2e-11);
}

// J2 and J2 + Moon truth against the long-double reference: e = 0, 0.1, 0.7, separations 1 m .. 100 km, 10 orbits
// (50 for one near-circular and one eccentric case; 3 for e = 0.7 at 1 m, whose quad-difference reference is slow),
// every integrator, at the default accuracy 1e-9.
TEST(truth_accuracy, j2_and_moon_within_target_against_long_double_reference)
{
    force_model j2 = classic_forces(true, true, false), j2_moon = classic_forces(true, true, true);
    j2_moon.moon_params.inclination = 0.4;
    j2_moon.moon_params.phase = 1.0;
    struct spec {
        double e, sep;
        int orbits;
        const force_model* fm;
    };
    const std::vector<spec> cases{{0.0, 1.0, 10, &j2},     {0.0, 1e5, 50, &j2}, {0.1, 1.0, 10, &j2_moon},
                                  {0.1, 1e5, 10, &j2},     {0.7, 1.0, 3, &j2},  {0.7, 1e5, 10, &j2_moon},
                                  {0.7, 1e3, 50, &j2_moon}};
    for (const spec& s : cases) {
        const perturbed_case c = make_case(s.e, s.sep, s.orbits);
        const std::vector<vec3> ref = reference_rho(*s.fm, c, macro_steps(s.e));
        for (truth_integrator integ : {truth_integrator::rkn86, truth_integrator::dop853, truth_integrator::cvode}) {
            if (integ == truth_integrator::cvode && s.orbits > 10) continue; // CVODE: 10 orbits (its run time)
            const truth_batch_result res =
                run_one(truth_options_for(default_truth_accuracy, integ), *s.fm, c.pc.chief_N, c.pc.rel_N, c.t);
            ASSERT_EQ(res.status[0], truth_status::ok);
            const double err = run_error(res, 0, ref);
            std::printf("%-6s %-7s e = %.1f sep = %6.0e m, %2d orbits: max error / separation %.2e\n",
                        std::string(to_string(integ)).c_str(), s.fm->moon ? "J2+Moon" : "J2", s.e, s.sep, s.orbits,
                        err);
            EXPECT_LT(err, default_truth_accuracy) << to_string(integ) << " e = " << s.e << " sep = " << s.sep;
        }
    }
}

// A looser accuracy is honoured too (the tolerances scale with it): 1e-7 and 1e-11 on an eccentric J2 case, both
// within their target, and the looser one takes fewer steps.
TEST(truth_accuracy, requested_accuracy_is_met_and_buys_steps)
{
    const force_model fm = classic_forces(true, true, false);
    const perturbed_case c = make_case(0.4, 1e3, 10);
    const std::vector<vec3> ref = reference_rho(fm, c, macro_steps(0.4));
    long steps_loose = 0, steps_tight = 0;
    for (double acc : {1e-7, 1e-11}) {
        const truth_batch_result res = run_one(truth_options_for(acc), fm, c.pc.chief_N, c.pc.rel_N, c.t);
        const double err = run_error(res, 0, ref);
        std::printf("accuracy %.0e: error %.2e, %ld steps\n", acc, err, res.stats.steps);
        EXPECT_LT(err, acc);
        (acc > 1e-9 ? steps_loose : steps_tight) = res.stats.steps;
    }
    EXPECT_LT(steps_loose, steps_tight);
}

// docs/targets.md section 2: each Runge-Kutta-Nystrom method and CVODE agree within the accuracy target, on a cloud
// like bench/bench_truth.cpp's (LEO two-body + J2, a = 6978 km +- 10 km, e <= 0.002, 100 m .. 10 km, 2 orbits) and on
// eccentric chiefs (e = 0.3 .. 0.7, 5 orbits).
TEST(truth_accuracy, nystrom_methods_and_cvode_agree_within_target)
{
    const force_model fm = classic_forces(true, true, false);
    auto compare = [&](const char* what, const std::vector<double>& el, const std::vector<double>& rel, std::size_t n,
                       const std::vector<double>& t) {
        truth_propagator b(egm2008, fm, truth_options_for(default_truth_accuracy, truth_integrator::cvode));
        truth_batch_result rb;
        b.propagate({el, n}, {rel, n}, t, rb);
        for (const truth_integrator method : {truth_integrator::rkn86, truth_integrator::dop853}) {
            truth_propagator a(egm2008, fm, truth_options_for(default_truth_accuracy, method));
            truth_batch_result ra;
            a.propagate({el, n}, {rel, n}, t, ra);
            double worst = 0.0;
            for (std::size_t i = 0; i < n; ++i) {
                ASSERT_EQ(ra.status[i], truth_status::ok);
                ASSERT_EQ(rb.status[i], truth_status::ok);
                std::vector<vec3> pa, pb;
                for (std::size_t k = 0; k < t.size(); ++k) {
                    pa.push_back(ra.lane(ra.rel_N, k, i).head<3>());
                    pb.push_back(rb.lane(rb.rel_N, k, i).head<3>());
                }
                worst = std::max(worst, max_relative_difference(pa, pb));
            }
            std::printf("%s: worst |rho_%s - rho_cvode| / max|rho| = %.2e over %zu samples\n", what,
                        std::string(to_string(method)).c_str(), worst, n);
            EXPECT_LT(worst, default_truth_accuracy) << what << " " << to_string(method);
        }
    };
    {
        const std::size_t n = 48;
        std::vector<double> el(6 * n), rel(6 * n);
        const double a0 = 6.978e6;
        for (std::size_t i = 0; i < n; ++i) {
            const double u = double(i) / double(n), s1 = std::sin(12.9898 * double(i)),
                         s2 = std::cos(78.233 * double(i));
            const elements ch{a0 + 1.0e4 * s1, 0.001 * (1.0 + s2), (51.6 + 0.5 * s2) * deg,
                              0.3 * u,         1.0 + s1,           two_pi * u};
            set_lane_elements({el, n}, i, ch);
            const double sep = 100.0 * std::pow(100.0, u), nn = mean_motion(ch.a, egm2008.mu);
            state6 r;
            r << 0.5 * sep * s1, sep, 0.5 * sep * s2, 0.5 * nn * sep * s2, -nn * sep * s1, nn * sep * s1;
            set_lane6({rel, n}, i, r);
        }
        const double T = two_pi / mean_motion(a0, egm2008.mu);
        compare("benchmark cloud", el, rel, n, grid(2 * T, 16));
    }
    {
        const std::size_t n = 5;
        std::vector<double> el(6 * n), rel(6 * n);
        for (std::size_t i = 0; i < n; ++i) {
            const double e = 0.3 + 0.1 * double(i);
            set_lane_elements({el, n}, i,
                              elements{7.0e6 / (1.0 - e), e, 0.9 + 0.1 * double(i), 0.4, 1.3, 0.2 * double(i)});
            const double sep = std::pow(10.0, double(i)), nn = mean_motion(7.0e6 / (1.0 - e), egm2008.mu);
            state6 r;
            r << 0.5 * sep, 0.3 * sep, 0.8 * sep, 0.1 * nn * sep, -nn * sep, 0.2 * nn * sep;
            set_lane6({rel, n}, i, r);
        }
        const double T = two_pi / mean_motion(7.0e6 / 0.3, egm2008.mu); // the longest period of the set
        compare("eccentric chiefs e = 0.3 .. 0.7", el, rel, n, grid(5 * T, 100));
    }
}
