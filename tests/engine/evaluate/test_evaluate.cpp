// evaluate.hpp: a study's per-sample errors through evaluate_chunk (the path of relmc run). Velocities are compared
// in each model's declared convention (models.hpp model_velocity), and a chief outside a model's declared domain
// gives that model's row a status, not a number (sample_status.hpp).
#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"
#include "relmc/kernels/models/koenig_j2_drag_eccentric.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace relmc {
namespace {

// Every registered model, as a study's [models] list (generated from the registry, not a hand list).
std::string all_models()
{
    std::string s;
    for (const model_id m : model_registry()) s += (s.empty() ? "\"" : ", \"") + std::string(m->name) + "\"";
    return s;
}

// A deputy 5 km cross-track with zero inertial velocity difference, about an eccentric LEO chief, under two-body + J2,
// output at t = 0 only: each model's velocity error there is how far its velocity at t = 0 is from the truth's in the
// same convention. The chief frame's J2 roll omega_x ~ 1.4e-6 rad/s makes the osculating and the true-rate readings
// of the same state differ by omega_x |z| ~ 7e-3 m/s (lvlh.hpp: v_osc - v_rot = (0, -omega_x z, omega_x y)): what the
// comparison with the truth's true-rate velocity counted as every osculating model's error.
//
// Tolerances. A model whose kernel returns its input state at t = 0 (every osculating model: an STM is the identity
// there) must agree to rounding: the frame terms omega x rho are ~5 m/s, so the conversions round at ~1e-15 m/s
// (measured 5e-16 .. 1.2e-12 m/s, the largest zhang_exact's, whose closed form differences absolute positions of
// ~7.5e6 m: 2.2e-9 m in position); 1e-9 m/s and 1e-8 m leave margin, and 1e-9 m/s is 7e6 times below the roll term.
// The j2_rolling models (the mean-element theories) map the state through the Brouwer-Lyddane mean elements and
// back at t = 0, which is exact only to the map's first order in J2: their residual at t = 0, measured 1.9e-6 m/s
// (gim_alfriend) and 6.2e-5 m/s, 0.040 m (koenig_j2 and the drag models, which share its maps), is held to 2e-4 m/s
// (34 times below the roll term) and 0.1 m.
TEST(evaluate, velocity_error_at_t0_is_zero_in_each_models_convention)
{
    const std::string text = R"(
[study]
name = "velocity_conventions"
seed = 1
samples = 1
[chief]
a_m = 7.5e6
e = 0.1
i_deg = 51.6
raan_deg = 20.0
argp_deg = 30.0
f_deg = 45.0
[deputy]
velocity = "inertial"
x_m = 0.0
y_m = 0.0
z_m = 5000.0
vx_mps = 0.0
vy_mps = 0.0
vz_mps = 0.0
[initializations]
rules = ["given"]
[models]
list = [)" + all_models() + R"(]
[truth]
forces = ["two_body", "j2"]
[time]
t_s = [0.0]
)";
    const study st = parse_study_text(text, "velocity_conventions.toml");
    truth_propagator prop(st.consts, study_forces(st), study_truth_options(st));
    const chunk_result res = evaluate_chunk(st, 0, st.total_samples, prop);
    const rule_sample_row& truth = res.rule_rows[0][0];
    ASSERT_EQ(truth.status, sample_status::ok);
    // Not vacuous: the two readings of the initial state differ by the roll term.
    const initial_relative_state init =
        initialize_deputy(&given_init, st.consts, study_forces(st), res.samples[0].chief, res.samples[0].deputy_H,
                          res.samples[0].velocity, res.samples[0].rule, spacecraft_of(res.samples[0]));
    const double roll_term = (init.osculating.tail<3>() - init.rotating.tail<3>()).norm();
    EXPECT_GT(roll_term, 5e-3);
    EXPECT_LT(roll_term, 9e-3);
    for (std::size_t m = 0; m < st.models.size(); ++m) {
        const model_entry& model = *st.models[m];
        const model_error_row& e = res.model_rows[0][m][0];
        EXPECT_EQ(e.status, sample_status::ok) << model.name;
        EXPECT_EQ(e.position.final, e.position.max) << model.name; // one grid point: t = 0
        const bool rolling = velocity_convention(model) == model_velocity::j2_rolling;
        const double tol = rolling ? 2e-4 : 1e-9;
        std::printf("%-26s %-11s velocity error at t = 0: %.3g m/s (roll term %.3g m/s)\n",
                    std::string(model.name).c_str(),
                    std::string(velocity_info(velocity_convention(model)).name).c_str(), e.velocity.final, roll_term);
        EXPECT_LE(e.velocity.final, tol) << model.name;
        EXPECT_LE(e.position.final, rolling ? 0.1 : 1e-8) << model.name;
    }
}

// Model domains in a study (tests/data/studies/e2e/model_domains.toml): i swept over 51.6 deg and 63.4 deg (0.035 deg
// from the critical inclination), a chief of osculating e = 0.01 (mean e ~ 0.01, below koenig_j2_drag_eccentric's
// 0.05). koenig_j2 and gim_alfriend are outside their domain at 63.4 deg only, koenig_j2_drag_eccentric everywhere
// (the critical inclination or the eccentricity), yamanaka_ankersen nowhere; the truth's status is ok throughout, and
// error_vs_time counts a model's valid samples only.
TEST(evaluate, a_chief_outside_a_models_domain_gets_its_status_in_that_models_rows)
{
    const study st = parse_study_file(std::string(RELMC_SOURCE_DIR) + "/tests/data/studies/e2e/model_domains.toml");
    truth_propagator prop(st.consts, study_forces(st), study_truth_options(st));
    const chunk_result res = evaluate_chunk(st, 0, st.total_samples, prop);
    for (std::size_t i = 0; i < st.total_samples; ++i) {
        ASSERT_EQ(res.rule_rows[0][i].status, sample_status::ok) << "sample " << i;
        const bool critical = res.samples[i].sweep_point == 1;
        const auto status = [&](std::size_t m) { return res.model_rows[0][m][i].status; };
        EXPECT_EQ(status(0), sample_status::ok) << "yamanaka_ankersen, sample " << i;
        for (std::size_t m : {1, 2})
            EXPECT_EQ(status(m), critical ? sample_status::outside_domain : sample_status::ok)
                << st.models[m]->name << ", sample " << i;
        EXPECT_EQ(status(3), sample_status::outside_domain) << "koenig_j2_drag_eccentric, sample " << i;
    }
    const std::size_t K = grid_points(st);
    EXPECT_EQ(res.position_vs_time[0][0].at(K - 1).count(), 8u); // yamanaka_ankersen: every sample
    EXPECT_EQ(res.position_vs_time[0][1].at(K - 1).count(), 4u); // koenig_j2: i = 51.6 deg only
    EXPECT_EQ(res.position_vs_time[0][3].at(K - 1).count(), 0u); // koenig_j2_drag_eccentric: none
}

// The domain is the registry's (models.hpp outside_domain): koenig_j2_drag_eccentric's limit is on the e it reads,
// the mean e by default (osculating 0.04 outside, 0.2 inside), the osculating e with mean_map off (0.05 inside,
// 0.0499 outside); koenig_j2 has no such limit.
TEST(evaluate, koenig_j2_drag_eccentric_domain_is_on_the_e_it_reads)
{
    const model_entry& m = koenig_j2_drag_eccentric_model;
    const elements low{7.0e6, 0.04, 0.9, 0.3, 0.5, 0.7};
    const elements high{7.0e6, 0.2, 0.9, 0.3, 0.5, 0.7};
    EXPECT_NE(outside_domain(m, low, egm2008), "");
    EXPECT_EQ(outside_domain(m, high, egm2008), "");
    EXPECT_EQ(outside_domain(koenig_j2_model, low, egm2008), ""); // koenig_j2 holds at any e
    std::vector<double> osc = default_options(m);
    osc[*option_index(m, "mean_map")] = 0.0;
    const elements at_limit{7.0e6, koenig_eccentric_min_e, 0.9, 0.3, 0.5, 0.7};
    EXPECT_EQ(outside_domain(m, at_limit, egm2008, osc), "");
    const elements below{7.0e6, 0.0499, 0.9, 0.3, 0.5, 0.7};
    EXPECT_NE(outside_domain(m, below, egm2008, osc), "");
}

} // namespace
} // namespace relmc
