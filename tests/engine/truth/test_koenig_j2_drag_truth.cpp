// The drag models (koenig_j2_drag.hpp, koenig_j2_drag_eccentric.hpp) and their derivatives (drag_derivatives.hpp)
// against the engine's drag truth: two-body + J2 + drag (exponential and Harris-Priester at the epoch
// 2026-03-20T12:00:00Z), LEO chiefs near-circular and eccentric at a 400 km perigee, 1 km formations, 15 orbits.
//  - gauss's orbit-averaged rates against the truth's own mean-element drift (one spacecraft);
//  - the paper's qualitative result: with a 10 % C_D A / m difference a drag-blind J2 model's error grows with the
//    differential drag's quadratic along-track drift, a drag-aware one's stays near the J2 model's own level plus
//    what its derivatives miss (gauss and the one-orbit fit), and constant derivatives fitted to all 15 orbits show
//    how far the model itself can go;
//  - without drag in the truth, gauss gives zero derivatives and koenig_j2's predictions.
#include "relmc/engine/evaluate/drag_derivatives.hpp"

#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/sampling/sampling.hpp"
#include "relmc/engine/study/study.hpp"
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/elements/j2_mean_elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"
#include "relmc/kernels/models/koenig_j2_drag.hpp"
#include "relmc/kernels/models/koenig_j2_drag_eccentric.hpp"

#include "support/j2_model_cases.hpp"
#include "support/model_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace relmc;

namespace {

const constants& c = egm2008;

force_model drag_forces(const char* density)
{
    force_model sw;
    sw.j2 = true;
    sw.drag = true;
    force_settings s;
    s.epoch_utc = "2026-03-20T12:00:00Z";
    s.options["drag"]["density"] = std::string(density);
    return configure_forces(sw, s, 2.0 * 86400.0).model;
}

struct scenario {
    const char* name;
    elements chief;
};
// Perigee altitude 400 km (above the equatorial radius).
const std::vector<scenario> scenarios{
    {"e=0.001 i=51.6", {(6.378137e6 + 400e3) / 0.999, 0.001, 51.6 * deg, 0.3, 1.0, 0.5}},
    {"e=0.08 i=75", {(6.378137e6 + 400e3) / 0.92, 0.08, 75.0 * deg, 1.0, 2.0, 0.0}},
};
const spacecraft_pair ten_percent{0.02, 0.022, 0.0, 0.0};

// One formation's truth on the grid k T / 16, k = 0 .. 15 * 16, and what the models and the inputs need of it.
struct run {
    std::vector<double> t;
    initial_relative_state init;
    truth_trajectory truth;
    truth_batch_result batch; // the same, as the engine's batch (lane_input_context)
};
run truth_run(const force_model& fm, const elements& chief, const spacecraft_pair& sc, double rho, double orbits)
{
    run r;
    const double T = two_pi / mean_motion(chief.a, c.mu);
    for (int k = 0; k <= static_cast<int>(orbits * 16); ++k) r.t.push_back(T * k / 16.0);
    r.init = initialize_deputy(&given_init, c, fm, chief, test::formation(c, chief, rho), velocity_frame::osculating,
                               {}, sc);
    r.truth =
        truth_propagate(c, fm, chief, r.init.rotating, r.t, truth_options_for(1e-9, truth_integrator::dop853), sc);
    r.batch.resize(1, r.t.size());
    for (std::size_t k = 0; k < r.t.size(); ++k)
        for (std::size_t j = 0; j < 6; ++j) {
            r.batch.chief_N[6 * k + j] = r.truth.chief_N[k][static_cast<Eigen::Index>(j)];
            r.batch.rel_N[6 * k + j] = r.truth.rel_N[k][static_cast<Eigen::Index>(j)];
        }
    return r;
}

// The per-lane inputs of model m with the options opt for the run's lane (the engine's evaluate_chunk path).
std::vector<double> inputs_of(const model_entry& m, std::span<const double> opt, const force_model& fm,
                              const elements& chief, const spacecraft_pair& sc, const run& r)
{
    double chief_soa[6], rel_soa[6], sc_soa[spacecraft_rows];
    set_lane_elements(soa_view{chief_soa, 1}, 0, chief);
    set_lane6(soa_view{rel_soa, 1}, 0, r.init.osculating);
    const auto rows = rows_of(sc);
    std::copy(rows.begin(), rows.end(), sc_soa);
    const std::vector<std::vector<double>> lane_t{r.t};
    const lane_input_context ctx{c,       fm,    soa_cview{chief_soa, 1}, soa_cview{rel_soa, 1}, soa_cview{sc_soa, 1},
                                 r.batch, lane_t};
    return model_lane_inputs(m, opt, ctx);
}

// The largest position error of model m over the first k_end outputs of the run.
double worst_error(const model_entry& m, std::span<const double> opt, std::span<const double> inputs,
                   const elements& chief, const run& r, std::size_t k_end)
{
    double w = 0.0;
    for (std::size_t k = 0; k < k_end; ++k) {
        const state6 p = predict(m, c, chief, r.init.osculating, r.t[k], opt, inputs);
        w = std::max(w, (p - r.truth.rel_H[k]).head<3>().norm());
    }
    return w;
}

std::vector<double> options_with(const model_entry& m, drag_derivatives d)
{
    std::vector<double> v = default_options(m);
    v[*option_index(m, "derivatives")] = static_cast<double>(d);
    return v;
}

// Least-squares slope of y over x.
double slope(const std::vector<double>& x, const std::vector<double>& y)
{
    double mx = 0.0, my = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        mx += x[k];
        my += y[k];
    }
    mx /= static_cast<double>(x.size());
    my /= static_cast<double>(x.size());
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        sxy += (x[k] - mx) * (y[k] - my);
        sxx += (x[k] - mx) * (x[k] - mx);
    }
    return sxy / sxx;
}

} // namespace

// gauss's orbit average for one spacecraft (averaged_drag_element_rates at its mean elements at t0) against the
// least-squares slope of the truth's mean a (and, for the eccentric chief, of its mean e) over 10 orbits (16 points
// an orbit; the first-order mean map leaves O(J2^2) meter-level short-period residuals, which the slope averages).
// Measured: a_dot within 0.03 % (near-circular) and 2.3 .. 3.0 % (e = 0.08: the density the spacecraft sees near
// perigee changes as the perigee decays and turns), e_dot within 1.0 % and 0.0 %; bounds 4 % and 6 %.
TEST(koenig_j2_drag_truth, gauss_rates_match_the_truths_mean_element_drift)
{
    for (const char* density : {"exponential", "harris_priester"}) {
        const force_model fm = drag_forces(density);
        for (const scenario& s : scenarios) {
            const run r = truth_run(fm, s.chief, ten_percent, 1000.0, 10.0);
            ASSERT_EQ(r.truth.status, truth_status::ok);
            std::vector<double> a, e;
            for (const state6& x : r.truth.chief_N) {
                const elements m = mean_from_osculating(c, elements_from_cartesian(x, c.mu));
                a.push_back(m.a);
                e.push_back(m.e);
            }
            const elements mean0 = mean_from_osculating(c, s.chief);
            const auto g = averaged_drag_element_rates(c, fm, mean0, ten_percent.cd_area_over_mass_chief);
            const double a_dot = slope(r.t, a);
            // The rate of |e| is the e-vector rate's component along the eccentricity vector.
            const double e_dot_gauss = g[1] * std::cos(mean0.argp) + g[2] * std::sin(mean0.argp);
            const double e_dot = slope(r.t, e);
            std::printf("%s %s: a_dot gauss %.5g, truth %.5g m/s (%.2g); e_dot gauss %.4g, truth %.4g 1/s\n", density,
                        s.name, g[0], a_dot, g[0] / a_dot - 1.0, e_dot_gauss, e_dot);
            EXPECT_NEAR(g[0] / a_dot, 1.0, 0.04) << density << " " << s.name;
            if (s.chief.e > 0.05) {
                EXPECT_NEAR(e_dot_gauss / e_dot, 1.0, 0.06) << density << " " << s.name;
            }
        }
    }
}

// A 10 % C_D A / m difference (0.02 and 0.022 m^2/kg), 1 km formation, 15 orbits. Measured (worst position error
// over 15 orbits / over the first orbit):
//                       koenig_j2        gauss           fit (1 orbit)     fit to all 15 orbits
//   exp, e = 0.001      1550 / 6.4 m     5.4 / 1.1 m     114 / 0.64 m      4.0 m
//   exp, e = 0.08        296 / 1.4 m     1.4 / 0.21 m    66.5 / 0.28 m     0.92 m
//   HP,  e = 0.001      2140 / 6.4 m     30 / 2.8 m      575 / 1.1 m       10.5 m
//   HP,  e = 0.08        332 / 1.3 m     0.86 / 0.18 m   6.3 / 0.25 m      0.99 m
// (koenig_j2_drag_eccentric on the e = 0.08 chief: 1.45 and 1.47 m with gauss, 59.5 and 8.7 m with the fit). The
// one-orbit fit sees the within-orbit variation of the density (the oblate Earth's altitude, Harris-Priester's
// diurnal bulge) and extrapolates it: its da_dot is 2 .. 28 % off the truth's mean da slope; fitted to more
// orbits it converges (HP at e = 0.001, 1, 2, 5, 15 orbits: -3.94, -4.71, -5.16, -5.38e-11 / s; gauss -5.47e-11, the
// truth's mean da slope -5.49e-11). Bounds: gauss <= 1/10 of koenig_j2, fit <= 1/2 of it over 15 orbits, both <= it
// over the first orbit, the 15-orbit fit <= 1/20.
TEST(koenig_j2_drag_truth, drag_aware_models_beat_koenig_j2_under_differential_drag)
{
    for (const char* density : {"exponential", "harris_priester"}) {
        const force_model fm = drag_forces(density);
        for (const scenario& s : scenarios) {
            const run r = truth_run(fm, s.chief, ten_percent, 1000.0, 15.0);
            ASSERT_EQ(r.truth.status, truth_status::ok);
            const std::size_t all = r.t.size(), first = 17;
            const double kj = worst_error(koenig_j2_model, {}, {}, s.chief, r, all);
            const double kj1 = worst_error(koenig_j2_model, {}, {}, s.chief, r, first);
            std::printf("%s %s: koenig_j2 %.3g m over 15 orbits, %.3g m over 1\n", density, s.name, kj, kj1);
            for (const model_entry* m : {&koenig_j2_drag_model, &koenig_j2_drag_eccentric_model}) {
                if (m == &koenig_j2_drag_eccentric_model && mean_from_osculating(c, s.chief).e < koenig_eccentric_min_e)
                    continue;
                for (drag_derivatives d : {drag_derivatives::gauss, drag_derivatives::fit}) {
                    const std::vector<double> opt = options_with(*m, d);
                    const std::vector<double> in = inputs_of(*m, opt, fm, s.chief, ten_percent, r);
                    ASSERT_EQ(in.size(), m->needs.size());
                    const double w = worst_error(*m, opt, in, s.chief, r, all);
                    const double w1 = worst_error(*m, opt, in, s.chief, r, first);
                    std::printf("  %-25s %-5s", std::string(m->name).c_str(),
                                std::string(drag_derivatives_names[static_cast<std::size_t>(d)]).c_str());
                    for (double x : in) std::printf(" %10.4g", x);
                    std::printf(" /s: %.3g m over 15 orbits, %.3g m over 1\n", w, w1);
                    EXPECT_LT(w, (d == drag_derivatives::gauss ? 0.1 : 0.5) * kj) << density << " " << s.name;
                    EXPECT_LT(w1, kj1) << density << " " << s.name;
                }
                // Constant derivatives fitted to all 15 orbits: what the model can do with the best constant ones.
                const koenig_epoch ep =
                    koenig_epoch_of(c, s.chief, mean_from_osculating(c, s.chief), r.init.osculating, true);
                const std::vector<double> t(r.t.begin() + 1, r.t.end());
                const std::vector<state6> ch(r.truth.chief_N.begin() + 1, r.truth.chief_N.end());
                const std::vector<state6> de(r.truth.deputy_N.begin() + 1, r.truth.deputy_N.end());
                const drag_rates best = fit_drag_rates(c, *koenig_drag_model_of(*m), ep, t, ch, de);
                const std::vector<double> in(best.begin(), best.begin() + static_cast<long>(m->needs.size()));
                const double wb = worst_error(*m, options_with(*m, drag_derivatives::fit), in, s.chief, r, all);
                std::printf("  %-25s fit to 15 orbits:", std::string(m->name).c_str());
                for (double x : in) std::printf(" %10.4g", x);
                std::printf(" /s: %.3g m\n", wb);
                EXPECT_LT(wb, 0.05 * kj) << density << " " << s.name;
            }
        }
    }
}

// Without drag in the truth, gauss finds nothing (zero derivatives: koenig_j2's predictions bit for bit).
TEST(koenig_j2_drag_truth, gauss_is_zero_without_drag)
{
    force_model fm;
    fm.j2 = true;
    const scenario& s = scenarios[0];
    const run r = truth_run(fm, s.chief, ten_percent, 1000.0, 1.0);
    const std::vector<double> opt = options_with(koenig_j2_drag_model, drag_derivatives::gauss);
    const std::vector<double> in = inputs_of(koenig_j2_drag_model, opt, fm, s.chief, ten_percent, r);
    ASSERT_EQ(in.size(), 3U);
    for (double x : in) EXPECT_EQ(x, 0.0);
    for (double t : {0.0, 3000.0, 9000.0}) {
        const state6 a = predict(koenig_j2_drag_model, c, s.chief, r.init.osculating, t, opt, in);
        const state6 b = predict(koenig_j2_model, c, s.chief, r.init.osculating, t);
        for (int j = 0; j < 6; ++j) EXPECT_EQ(test::bits_of(a[j]), test::bits_of(b[j]));
    }
}

// gauss's da_dot of the formation against the least-squares slope of the truth's mean da over 15 orbits, with and
// without a C_D A / m difference (without one, da_dot comes from the separation alone: the density and the velocity
// the deputy sees on its own orbit), 1 and 3 km formations. Measured within 0.3 .. 1.2 % (10 %) and 0.4 .. 0.6 %
// (equal coefficients; the exponential atmosphere's near-circular case has |da_dot| ~ 5e-15 / s, at the level of the
// mean elements' residuals, and is only printed); bound 2 %.
TEST(koenig_j2_drag_truth, gauss_da_dot_matches_the_truths_mean_da_drift)
{
    for (const char* density : {"exponential", "harris_priester"}) {
        const force_model fm = drag_forces(density);
        for (const scenario& s : scenarios)
            for (double dB : {0.0, 0.1})
                for (double rho : {1000.0, 3000.0}) {
                    const spacecraft_pair sc{0.02, 0.02 * (1 + dB), 0.0, 0.0};
                    const run r = truth_run(fm, s.chief, sc, rho, 15.0);
                    ASSERT_EQ(r.truth.status, truth_status::ok);
                    std::vector<double> da;
                    for (std::size_t k = 0; k < r.t.size(); ++k)
                        da.push_back(koenig_roe_of_states(c, r.truth.chief_N[k], r.truth.deputy_N[k], true)[0]);
                    const std::vector<double> opt = options_with(koenig_j2_drag_model, drag_derivatives::gauss);
                    const std::vector<double> in = inputs_of(koenig_j2_drag_model, opt, fm, s.chief, sc, r);
                    const double truth = slope(r.t, da);
                    std::printf("%s %s dB %.1f rho %.0f m: da_dot gauss %.5g, truth %.5g /s (%.2g)\n", density, s.name,
                                dB, rho, in[0], truth, in[0] / truth - 1.0);
                    if (std::abs(truth) > 1e-13) {
                        EXPECT_NEAR(in[0] / truth, 1.0, 0.02) << density << " " << s.name;
                    }
                }
    }
}

// Through a study (evaluate_chunk, the path of relmc run): the engine forms each sample's derivatives from the truth
// it integrated and hands them to the drag model; with derivatives = "zero" the drag model's per-sample errors are
// koenig_j2's to the bit. 8 samples of a 1 km Lawden formation at 400 km, 10 % C_D A / m difference, exponential
// atmosphere, 15 orbits. Measured: koenig_j2 worst 1.56 .. 1.92 km, gauss 3.5 .. 13 m, fit 21 .. 119 m; bounds 1/10 and
// 1/2 of koenig_j2's, sample by sample.
TEST(koenig_j2_drag_truth, a_study_hands_the_derivatives_to_the_drag_models)
{
    const std::string base = R"(
[study]
name = "drag_models_in_a_study"
seed = 24
samples = 8
[sampling]
method = "lhs"
[chief]
hp_m = 400.0e3
e = 0.001
i_deg = 51.6
raan_deg = {dist = "uniform", min = 0.0, max = 360.0}
argp_deg = {dist = "uniform", min = 0.0, max = 360.0}
f_deg = {dist = "uniform", min = 0.0, max = 360.0}
cd_area_over_mass = 0.02
[deputy]
velocity = "rotating"
x_m = 700.0
z_m = 700.0
cd_area_over_mass = 0.022
[initializations]
rules = ["lawden_periodic"]
[models]
list = ["koenig_j2", "koenig_j2_drag"]
[models.koenig_j2_drag]
derivatives = "DERIVATIVES"
[truth]
forces = ["two_body", "j2", "drag"]
[truth.drag]
density = "exponential"
[time]
orbits = 15
points_per_orbit = 16
)";
    std::vector<double> kj;
    for (const char* d : {"zero", "gauss", "fit"}) {
        std::string text = base;
        text.replace(text.find("DERIVATIVES"), 11, d);
        const study st = parse_study_text(text, "drag_models_in_a_study.toml");
        EXPECT_EQ(choice_name(koenig_j2_drag_model.options[1], st.options_of(1)[1]), d);
        truth_propagator prop(st.consts, study_forces(st), study_truth_options(st));
        const chunk_result res = evaluate_chunk(st, 0, st.total_samples, prop);
        for (std::size_t i = 0; i < st.total_samples; ++i) {
            ASSERT_EQ(res.rule_rows[0][i].status, sample_status::ok);
            const double k = res.model_rows[0][0][i].position.max, m = res.model_rows[0][1][i].position.max;
            if (std::string(d) == "zero") {
                EXPECT_EQ(test::bits_of(m), test::bits_of(k)) << "sample " << i;
                EXPECT_EQ(test::bits_of(res.model_rows[0][1][i].velocity.max),
                          test::bits_of(res.model_rows[0][0][i].velocity.max));
                continue;
            }
            std::printf("study, derivatives = %s, sample %zu: koenig_j2 %.3g m, koenig_j2_drag %.3g m\n", d, i, k, m);
            EXPECT_LT(m, (std::string(d) == "gauss" ? 0.1 : 0.5) * k) << d << " sample " << i;
        }
    }
}
