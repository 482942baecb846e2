// evaluate.hpp: a study's per-sample errors through evaluate_chunk (the path of relmc run). Velocities are compared
// in each model's declared convention (models.hpp model_velocity), and a chief outside a model's declared domain
// gives that model's row a status, not a number (sample_status.hpp).
#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/evaluate/trajectory_selection.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"
#include "relmc/kernels/models/koenig_j2_drag_eccentric.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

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

// The run loop evaluates a chunk in pieces when chunks are few (runner.hpp): the pieces joined must be the bits of
// one evaluate_chunk call over the chunk. 2 sweep points x 32 samples (the error-vs-time statistics' groups), two
// rules, two models, kept trajectories; pieces of 16, 32 and 16 samples. Exact: no tolerance (the statistics merge
// exactly, statistics.hpp; every sample's truth and prediction is its batch's, evaluate.hpp).
TEST(evaluate, a_chunk_evaluated_in_pieces_and_joined_has_the_bits_of_one_evaluation)
{
    const std::string text = R"(
[study]
name = "pieces"
seed = 7
samples = 32
[sampling]
method = "lhs"
[chief]
hp_m = 500.0e3
e = [0.0, 0.1]
i_deg = 51.6
f_deg = {dist = "uniform", min = 0.0, max = 360.0}
[deputy]
x_m = {dist = "uniform", min = -1000.0, max = 1000.0}
y_m = {dist = "uniform", min = -1000.0, max = 1000.0}
z_m = {dist = "uniform", min = -1000.0, max = 1000.0}
[initializations]
rules = ["given", "cw_no_drift"]
[models]
list = ["cw", "yamanaka_ankersen"]
[truth]
forces = ["two_body", "j2"]
[time]
orbits = 1
points_per_orbit = 16
[output]
trajectories = 2
)";
    const study st = with_trajectory_selection(parse_study_text(text, "pieces.toml"));
    ASSERT_EQ(st.total_samples, 64u);
    truth_propagator prop(st.consts, study_forces(st), study_truth_options(st));
    const chunk_result whole = evaluate_chunk(st, 0, 64, prop);
    std::vector<chunk_result> pieces;
    pieces.push_back(evaluate_chunk(st, 0, 16, prop));
    pieces.push_back(evaluate_chunk(st, 16, 32, prop));
    pieces.push_back(evaluate_chunk(st, 48, 16, prop));
    const chunk_result joined = join_chunk_pieces(pieces);

    const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
    const auto same_summary = [&](const error_summary& a, const error_summary& b) {
        return bits(a.max) == bits(b.max) && bits(a.rms) == bits(b.rms) && bits(a.final) == bits(b.final);
    };
    const auto words = [](const time_series_accumulator& a) {
        std::vector<std::uint64_t> w;
        a.serialize(w);
        return w;
    };
    ASSERT_EQ(joined.first, 0u);
    ASSERT_EQ(joined.count, 64u);
    ASSERT_EQ(joined.samples.size(), 64u);
    for (std::size_t i = 0; i < 64; ++i) EXPECT_EQ(joined.samples[i].index, whole.samples[i].index);
    EXPECT_EQ(joined.work.steps, whole.work.steps);
    EXPECT_EQ(joined.work.rhs_evals, whole.work.rhs_evals);
    std::size_t kept = 0;
    for (std::size_t r = 0; r < st.rules.size(); ++r) {
        for (std::size_t i = 0; i < 64; ++i) {
            const rule_sample_row &a = joined.rule_rows[r][i], &b = whole.rule_rows[r][i];
            EXPECT_EQ(a.sample, b.sample);
            EXPECT_EQ(a.status, b.status);
            EXPECT_EQ(bits(a.t_stop), bits(b.t_stop));
            EXPECT_EQ(bits(a.drift.d_raan_rate), bits(b.drift.d_raan_rate)) << "rule " << r << " sample " << i;
            EXPECT_EQ(bits(a.drift.max_separation_rate), bits(b.drift.max_separation_rate));
            for (std::size_t m = 0; m < st.models.size(); ++m) {
                const model_error_row &x = joined.model_rows[r][m][i], &y = whole.model_rows[r][m][i];
                EXPECT_EQ(x.status, y.status);
                EXPECT_TRUE(same_summary(x.position, y.position) && same_summary(x.velocity, y.velocity))
                    << "rule " << r << " model " << m << " sample " << i;
            }
        }
        for (std::size_t m = 0; m < st.models.size(); ++m)
            EXPECT_EQ(words(joined.position_vs_time[r][m]), words(whole.position_vs_time[r][m]))
                << "rule " << r << " model " << m;
        ASSERT_EQ(joined.trajectories[r].size(), whole.trajectories[r].size());
        for (std::size_t j = 0; j < whole.trajectories[r].size(); ++j) {
            const sample_trajectory &a = joined.trajectories[r][j], &b = whole.trajectories[r][j];
            EXPECT_EQ(a.sample, b.sample);
            ASSERT_EQ(a.truth.size(), b.truth.size());
            for (std::size_t k = 0; k < a.truth.size(); ++k)
                for (Eigen::Index c = 0; c < 6; ++c) EXPECT_EQ(bits(a.truth[k][c]), bits(b.truth[k][c]));
        }
        kept += whole.trajectories[r].size();
    }
    EXPECT_GT(kept, 0u); // not vacuous: trajectories were kept and joined
    // Not vacuous: a piece alone holds part of the statistics only.
    const chunk_result first_piece = evaluate_chunk(st, 0, 16, prop);
    EXPECT_NE(words(first_piece.position_vs_time[0][0]), words(whole.position_vs_time[0][0]));
}

} // namespace
} // namespace relmc
