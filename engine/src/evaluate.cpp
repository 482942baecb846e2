#include "relmc/engine/evaluate.hpp"

#include "relmc/engine/drag_derivatives.hpp"
#include "relmc/engine/sampling.hpp"
#include "relmc/engine/trajectory_selection.hpp"
#include "relmc/kernels/lvlh.hpp"
#include "relmc/kernels/models.hpp"
#include "truth_drift.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

namespace relmc {

bool bound_orbit(const state6& rv_N, double mu) noexcept
{
    const double energy = 0.5 * rv_N.tail<3>().squaredNorm() - mu / rv_N.head<3>().norm();
    return std::isfinite(energy) && energy < 0.0;
}

namespace {

// The truth's roll (truth_batch_result::roll, the rate its rel_H holds; at k B + i) minus the roll model m's declared
// velocity convention gives the truth's chief there (model_frame_acceleration through roll_rate: none for osculating,
// so the truth's roll itself; J2's for j2_rolling).
std::vector<double> roll_difference(const model_entry& m, const constants& c, const truth_batch_result& tr)
{
    std::vector<double> d = tr.roll;
    if (velocity_convention(m) == model_velocity::osculating) return d;
    for (std::size_t k = 0; k < tr.m; ++k)
        for (std::size_t i = 0; i < tr.n; ++i) {
            const state6 chief_N = tr.lane(tr.chief_N, k, i);
            d[k * tr.n + i] -= roll_rate(chief_N, model_frame_acceleration(m, c, chief_N));
        }
    return d;
}

// The status of a sample in model m's table: the rule's (truth) status, else outside_domain where the chief is
// outside m's declared domain, else not_finite where some error is not finite (sample_status.hpp).
sample_status model_status(sample_status truth, bool in_domain, std::span<const double> pos_err,
                           std::span<const double> vel_err) noexcept
{
    if (truth != sample_status::ok) return truth;
    if (!in_domain) return sample_status::outside_domain;
    const auto finite = [](std::span<const double> v) {
        return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    return finite(pos_err) && finite(vel_err) ? sample_status::ok : sample_status::not_finite;
}

} // namespace

std::size_t grid_points(const study& st) noexcept
{
    return st.time.explicit_times ? st.time.t_s.size()
                                  : static_cast<std::size_t>(st.time.orbits * st.time.points_per_orbit + 1);
}

bool grid_in_orbits(const study& st) noexcept
{
    return !st.time.explicit_times;
}

std::vector<double> grid_axis(const study& st)
{
    if (st.time.explicit_times) return st.time.t_s;
    std::vector<double> x(grid_points(st));
    for (std::size_t k = 0; k < x.size(); ++k)
        x[k] = static_cast<double>(k) / static_cast<double>(st.time.points_per_orbit);
    return x;
}

force_model study_forces(const study& st)
{
    return st.truth.forces;
}

truth_options study_truth_options(const study& st)
{
    // The tolerances follow from the accuracy the study asks for (truth_tolerances_for: the chief's is the tighter,
    // since its error drives the separation's); rtol and atol_m are expert overrides of the derived values.
    truth_options o = truth_options_for(st.truth.accuracy, st.truth.integrator);
    apply_tolerance_overrides(o, st.truth.rtol, st.truth.atol_m);
    return o;
}

chunk_result evaluate_chunk(const study& st, std::uint64_t first, std::uint64_t count, truth_propagator& prop)
{
    const constants& c = st.consts;
    const std::size_t R = st.rules.size();
    const std::size_t M = st.models.size();
    const std::size_t K = grid_points(st);

    chunk_result out;
    out.first = first;
    out.count = count;
    out.rule_rows.assign(R, std::vector<rule_sample_row>(count));
    out.model_rows.assign(R, std::vector<std::vector<model_error_row>>(M, std::vector<model_error_row>(count)));
    out.position_vs_time.assign(
        R, std::vector<time_series_accumulator>(
               M, time_series_accumulator(K, statistics_precision_bits, static_cast<std::size_t>(st.sweep_points))));
    out.trajectories.resize(R);
    if (st.control.enabled) out.control.assign(R, std::vector<control_record>(count));
    // Controlled samples are integrated one at a time (hou_control.hpp), uncontrolled ones in batches.
    const std::size_t lanes = st.control.enabled ? 1 : truth_batch_lanes;

    std::vector<sample_values> samples(count);
    draw_samples(st, first, samples);
    const std::vector<std::uint8_t> keep_trajectory = trajectory_flags(st, first, count);
    // [m count + i] whether sample i's chief is inside model m's declared domain (models.hpp outside_domain).
    std::vector<std::uint8_t> in_domain(M * count);
    for (std::size_t m = 0; m < M; ++m)
        for (std::size_t i = 0; i < count; ++i)
            in_domain[m * count + i] = outside_domain(*st.models[m], samples[i].chief, c, st.options_of(m)).empty();

    truth_batch_result tr;
    std::vector<double> chief_soa, rel_soa, rel_truth_soa, spacecraft_soa;
    std::vector<initial_relative_state> init;
    std::vector<double> pos_err(K), vel_err(K);

    for (std::size_t r = 0; r < R; ++r) {
        const rule_id rule = st.rules[r];
        for (std::size_t b0 = 0; b0 < count; b0 += lanes) {
            const std::size_t B = std::min<std::size_t>(lanes, count - b0);
            chief_soa.assign(6 * B, 0.0);
            rel_soa.assign(6 * B, 0.0);
            rel_truth_soa.assign(6 * B, 0.0);
            spacecraft_soa.assign(spacecraft_rows * B, 0.0);
            init.resize(B);
            const soa_view chief_v{chief_soa, B};
            const soa_view rel_v{rel_soa, B};             // models' input: osculating frame rate (lvlh.hpp)
            const soa_view rel_truth_v{rel_truth_soa, B}; // truth's input: true rotating-frame rate
            std::vector<std::vector<double>> lane_t(B);
            bool same_grid = true;
            for (std::size_t i = 0; i < B; ++i) {
                const sample_values& s = samples[b0 + i];
                set_lane_elements(chief_v, i, s.chief);
                const spacecraft_pair sc = spacecraft_of(s);
                init[i] = initialize_deputy(rule, c, prop.forces(), s.chief, s.deputy_H, s.velocity, s.rule, sc);
                const auto sc_rows = rows_of(sc);
                for (std::size_t q = 0; q < spacecraft_rows; ++q) spacecraft_soa[q * B + i] = sc_rows[q];
                set_lane6(rel_v, i, init[i].osculating);
                set_lane6(rel_truth_v, i, init[i].rotating);
                lane_t[i] = output_times(st, s);
                same_grid = same_grid && lane_t[i] == lane_t[0];
            }
            // Lanes with different grids (different chief periods) are integrated each on its own grid
            // (output_grid), in one batch: output k of lane i is lane_t[i][k] either way.
            std::vector<double> t_all;
            if (same_grid) {
                t_all = lane_t[0];
            } else {
                for (const auto& t : lane_t) t_all.insert(t_all.end(), t.begin(), t.end());
            }
            const output_grid grid = same_grid ? output_grid::shared(t_all) : output_grid{t_all, K};
            if (st.control.enabled) {
                if (!same_grid) throw std::logic_error("evaluate_chunk: a control batch holds one lane, one grid");
                std::unique_ptr<bool[]> keep(new bool[B]);
                for (std::size_t i = 0; i < B; ++i) keep[i] = keep_trajectory[b0 + i] != 0;
                propagate_with_control_batch(st, prop, soa_cview(chief_v), soa_cview(rel_truth_v), t_all,
                                             std::span<const bool>(keep.get(), B), tr,
                                             std::span<control_record>(out.control[r]).subspan(b0, B));
            } else {
                const soa_cview spacecraft = depends_on_spacecraft(prop.forces())
                                                 ? soa_cview{spacecraft_soa, B}
                                                 : soa_cview{};
                prop.propagate(soa_cview(chief_v), soa_cview(rel_truth_v), grid, tr, truth_mode::batch, spacecraft);
            }
            out.work += tr.stats;

            // Each lane's truth row and (if kept) its truth trajectory.
            std::vector<sample_trajectory> lane_traj(B);
            std::unique_ptr<bool[]> lane_valid(new bool[B]);
            std::vector<double> periods(B);
            for (std::size_t i = 0; i < B; ++i) {
                const sample_values& s = samples[b0 + i];
                rule_sample_row& row = out.rule_rows[r][b0 + i];
                row.sample = s.index;
                row.t_stop = tr.status[i] == truth_status::ok ? lane_t[i].back() : tr.t_stop[i];
                row.rel0_H = init[i].rotating;
                row.rel0_w_H = init[i].inertial;
                const lvlh_frame frame0 = lvlh_from_elements(s.chief, c.mu); // axes only: the velocity is inertial
                const state6 chief0_N = cartesian_from_elements(s.chief, c.mu);
                const bool bound =
                    bound_orbit(inertial_from_relative(chief0_N, row.rel0_w_H, frame0, velocity_frame::inertial), c.mu);
                row.status = tr.status[i] == truth_status::invalid_input || bound ? to_sample_status(tr.status[i])
                                                                                  : sample_status::unbound;
                const bool valid = row.status == sample_status::ok;
                row.separation0 = row.rel0_H.head<3>().norm();
                lane_valid[i] = valid;
                periods[i] = two_pi / mean_motion(s.chief.a, c.mu);
                if (keep_trajectory[b0 + i] != 0) {
                    sample_trajectory& traj = lane_traj[i];
                    traj.sample = s.index;
                    traj.t = lane_t[i];
                    traj.truth.resize(K);
                    for (std::size_t k = 0; k < K; ++k) traj.truth[k] = tr.lane(tr.rel_H, k, i);
                }
            }
            const std::vector<drift_metrics> drift =
                truth_drift(c, tr, lane_t, periods, std::span<const bool>(lane_valid.get(), B));
            for (std::size_t i = 0; i < B; ++i) out.rule_rows[r][b0 + i].drift = drift[i];

            // One model at a time (its predictions for the batch are 6 B K doubles: tens of MB on a fine grid),
            // pred: component j of lane i at grid point k at (6 k + j) B + i. One multi-time batch call when the
            // lanes share the grid, else one per lane on its own grid (the kernels give a lane the same bits
            // either way, models.hpp).
            std::vector<double> pred(6 * B * K);
            // A model's per-lane inputs (the drag models' derivatives, drag_derivatives.hpp), from the truth above.
            const lane_input_context inputs_from{c, prop.forces(), chief_v, rel_v, {spacecraft_soa, B}, tr, lane_t};
            // The truth's velocity is compared in each model's declared convention (models.hpp model_velocity): the
            // roll difference per convention, formed once a batch.
            std::array<std::vector<double>, model_velocities.size()> roll_diff;
            for (std::size_t m = 0; m < M; ++m) {
                auto& d = roll_diff[static_cast<std::size_t>(velocity_convention(*st.models[m]))];
                if (d.empty()) d = roll_difference(*st.models[m], c, tr);
            }
            for (std::size_t m = 0; m < M; ++m) {
                const std::vector<double>& d_roll =
                    roll_diff[static_cast<std::size_t>(velocity_convention(*st.models[m]))];
                const std::vector<double> inputs = model_lane_inputs(*st.models[m], st.options_of(m), inputs_from);
                if (same_grid) {
                    predict_batch_times(*st.models[m], c, chief_v, rel_v, std::span<const double>(t_all).first(K), pred,
                                        st.options_of(m), {inputs, B});
                } else {
                    std::vector<double> el1(6), rel1(6), one(6 * K);
                    for (std::size_t i = 0; i < B; ++i) {
                        set_lane_elements({el1, 1}, 0, samples[b0 + i].chief);
                        set_lane6({rel1, 1}, 0, lane6(rel_v, i));
                        predict_batch_times(*st.models[m], c, {el1, 1}, {rel1, 1},
                                            std::span<const double>(lane_t[i]).first(K), one, st.options_of(m),
                                            {lane_inputs_of(inputs, B, i), 1});
                        for (std::size_t k = 0; k < K; ++k)
                            for (std::size_t j = 0; j < 6; ++j) pred[(6 * k + j) * B + i] = one[6 * k + j];
                    }
                }
                auto predicted = [&](std::size_t i, std::size_t k) {
                    state6 x;
                    for (std::size_t j = 0; j < 6; ++j) x[static_cast<Eigen::Index>(j)] = pred[(6 * k + j) * B + i];
                    return x;
                };
                for (std::size_t i = 0; i < B; ++i) {
                    const rule_sample_row& row = out.rule_rows[r][b0 + i];
                    for (std::size_t k = 0; k < K; ++k) {
                        const state6 truth = in_frame_with_less_roll(tr.lane(tr.rel_H, k, i), d_roll[k * B + i]);
                        const state6 d = predicted(i, k) - truth;
                        pos_err[k] = d.head<3>().norm();
                        vel_err[k] = d.tail<3>().norm();
                    }
                    model_error_row& e = out.model_rows[r][m][b0 + i];
                    e.status = model_status(row.status, in_domain[m * count + b0 + i] != 0, pos_err, vel_err);
                    e.position = summarize_errors(pos_err);
                    e.velocity = summarize_errors(vel_err);
                    e.position_normalized = normalized(e.position, row.separation0);
                    e.velocity_normalized = normalized(e.velocity, row.separation0);
                    if (keep_trajectory[b0 + i] != 0) {
                        std::vector<state6> series(K);
                        for (std::size_t k = 0; k < K; ++k) series[k] = predicted(i, k);
                        lane_traj[i].model.push_back(std::move(series));
                    }
                    // Over the model's valid samples only (status 0), as the file's summary tables: an impacting
                    // sample's errors before its impact, an unbound deputy's, or a model's outside its domain would
                    // skew them.
                    if (e.status == sample_status::ok)
                        out.position_vs_time[r][m].add_series(pos_err, samples[b0 + i].sweep_point);
                }
            }
            for (std::size_t i = 0; i < B; ++i)
                if (keep_trajectory[b0 + i] != 0)
                    out.trajectories[r].push_back(std::move(lane_traj[i]));
        }
    }
    out.samples = std::move(samples);
    return out;
}

} // namespace relmc
