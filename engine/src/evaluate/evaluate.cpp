#include "relmc/engine/evaluate/evaluate.hpp"

#include "relmc/engine/evaluate/drag_derivatives.hpp"
#include "relmc/engine/evaluate/trajectory_selection.hpp"
#include "relmc/engine/sampling/sampling.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/vector_math.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "truth/truth_drift.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <span>

namespace relmc {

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

namespace {

// One batch of lanes of one rule: its samples' initial states as the truth and the models take them, and the grids.
struct rule_batch {
    std::size_t B = 0;
    std::vector<double> chief_soa, rel_soa, rel_truth_soa, spacecraft_soa; // 6 x B (x3), spacecraft_rows x B
    std::vector<initial_relative_state> init;
    std::vector<std::vector<double>> lane_t; // lane i's output times
    std::vector<double> t_all;               // the shared grid (same_grid), else every lane's in lane order
    bool same_grid = true;

    [[nodiscard]] soa_view chief() { return {chief_soa, B}; }
    [[nodiscard]] soa_view rel() { return {rel_soa, B}; }             // models' input: osculating frame rate (lvlh.hpp)
    [[nodiscard]] soa_view rel_truth() { return {rel_truth_soa, B}; } // truth's input: true rotating-frame rate
};

// The batch `samples` of `rule`: chief elements, initial relative states in both conventions, coefficients, grids.
void set_up_batch(const study& st, const force_model& fm, rule_id rule, std::span<const sample_values> samples,
                  rule_batch& b)
{
    const std::size_t B = b.B = samples.size();
    b.chief_soa.assign(6 * B, 0.0);
    b.rel_soa.assign(6 * B, 0.0);
    b.rel_truth_soa.assign(6 * B, 0.0);
    b.spacecraft_soa.assign(spacecraft_rows * B, 0.0);
    b.init.resize(B);
    b.lane_t.resize(B);
    b.same_grid = true;
    for (std::size_t i = 0; i < B; ++i) {
        const sample_values& s = samples[i];
        set_lane_elements(b.chief(), i, s.chief);
        const spacecraft_pair sc = spacecraft_of(s);
        b.init[i] = initialize_deputy(rule, st.consts, fm, s.chief, s.deputy_H, s.velocity, s.rule, sc);
        const auto sc_rows = rows_of(sc);
        for (std::size_t q = 0; q < spacecraft_rows; ++q) b.spacecraft_soa[q * B + i] = sc_rows[q];
        set_lane6(b.rel(), i, b.init[i].osculating);
        set_lane6(b.rel_truth(), i, b.init[i].rotating);
        b.lane_t[i] = output_times(st, s);
        b.same_grid = b.same_grid && b.lane_t[i] == b.lane_t[0];
    }
    // Lanes with different grids (different chief periods) are integrated each on its own grid (output_grid), in one
    // batch: output k of lane i is lane_t[i][k] either way.
    if (b.same_grid) {
        b.t_all = b.lane_t[0];
    } else {
        b.t_all.clear();
        for (const auto& t : b.lane_t) b.t_all.insert(b.t_all.end(), t.begin(), t.end());
    }
}

// The batch's truth into tr; controlled samples (one lane a batch) through the control loop, their records into
// `control`. keep_trajectory: whether each lane's trajectory is kept (trajectory_flags).
void propagate_batch(const study& st, truth_propagator& prop, std::span<const std::uint8_t> keep_trajectory,
                     rule_batch& b, truth_batch_result& tr, std::span<control_record> control)
{
    const std::size_t B = b.B;
    if (st.control.enabled) {
        if (!b.same_grid) throw std::logic_error("evaluate_chunk: a control batch holds one lane, one grid");
        std::unique_ptr<bool[]> keep(new bool[B]);
        for (std::size_t i = 0; i < B; ++i) keep[i] = keep_trajectory[i] != 0;
        propagate_with_control_batch(st, prop, soa_cview(b.chief()), soa_cview(b.rel_truth()), b.t_all,
                                     std::span<const bool>(keep.get(), B), tr, control);
    } else {
        const soa_cview spacecraft =
            depends_on_spacecraft(prop.forces()) ? soa_cview{b.spacecraft_soa, B} : soa_cview{};
        const output_grid grid = b.same_grid ? output_grid::shared(b.t_all) : output_grid{b.t_all, b.t_all.size() / B};
        prop.propagate(soa_cview(b.chief()), soa_cview(b.rel_truth()), grid, tr, truth_mode::batch, spacecraft);
    }
}

// Each lane's truth row (status, initial states, drift metrics) and, if kept, its truth trajectory (into lane_traj).
void truth_rows(const study& st, std::span<const sample_values> samples, std::span<const std::uint8_t> keep_trajectory,
                const rule_batch& b, const truth_batch_result& tr, std::span<rule_sample_row> rows,
                std::vector<sample_trajectory>& lane_traj)
{
    const constants& c = st.consts;
    const std::size_t B = b.B, K = tr.m;
    lane_traj.assign(B, {});
    std::unique_ptr<bool[]> lane_valid(new bool[B]);
    std::vector<double> periods(B);
    for (std::size_t i = 0; i < B; ++i) {
        const sample_values& s = samples[i];
        rule_sample_row& row = rows[i];
        row.sample = s.index;
        row.t_stop = tr.status[i] == truth_status::ok ? b.lane_t[i].back() : tr.t_stop[i];
        row.rel0_H = b.init[i].rotating;
        row.rel0_w_H = b.init[i].inertial;
        const lvlh_frame frame0 = lvlh_from_elements(s.chief, c.mu); // axes only: the velocity is inertial
        const state6 chief0_N = cartesian_from_elements(s.chief, c.mu);
        const bool bound =
            bound_orbit(inertial_from_relative(chief0_N, row.rel0_w_H, frame0, velocity_frame::inertial), c.mu);
        row.status = tr.status[i] == truth_status::invalid_input || bound ? to_sample_status(tr.status[i])
                                                                          : sample_status::unbound;
        row.separation0 = row.rel0_H.head<3>().norm();
        lane_valid[i] = row.status == sample_status::ok;
        periods[i] = two_pi / mean_motion(s.chief.a, c.mu);
        if (keep_trajectory[i] != 0) {
            sample_trajectory& traj = lane_traj[i];
            traj.sample = s.index;
            traj.t = b.lane_t[i];
            traj.truth.resize(K);
            for (std::size_t k = 0; k < K; ++k) traj.truth[k] = tr.lane(tr.rel_H, k, i);
        }
    }
    const std::vector<drift_metrics> drift =
        truth_drift(c, tr, b.lane_t, periods, std::span<const bool>(lane_valid.get(), B));
    for (std::size_t i = 0; i < B; ++i) rows[i].drift = drift[i];
}

// Model m's predictions for the batch into pred (component j of lane i at grid point k at (6 k + j) B + i): one
// multi-time batch call when the lanes share the grid, else one per lane on its own grid (the kernels give a lane the
// same bits either way, models.hpp).
void predict_batch(const study& st, std::size_t m, std::span<const sample_values> samples, rule_batch& b,
                   const std::vector<double>& inputs, std::size_t K, std::vector<double>& pred)
{
    const std::size_t B = b.B;
    const model_entry& model = *st.models[m];
    if (b.same_grid) {
        predict_batch_times(model, st.consts, b.chief(), b.rel(), std::span<const double>(b.t_all).first(K), pred,
                            st.options_of(m), {inputs, B});
        return;
    }
    std::vector<double> el1(6), rel1(6), one(6 * K);
    for (std::size_t i = 0; i < B; ++i) {
        set_lane_elements({el1, 1}, 0, samples[i].chief);
        set_lane6({rel1, 1}, 0, lane6(b.rel(), i));
        predict_batch_times(model, st.consts, {el1, 1}, {rel1, 1}, std::span<const double>(b.lane_t[i]).first(K), one,
                            st.options_of(m), {lane_inputs_of(inputs, B, i), 1});
        for (std::size_t k = 0; k < K; ++k)
            for (std::size_t j = 0; j < 6; ++j) pred[(6 * k + j) * B + i] = one[6 * k + j];
    }
}

// Position and velocity errors of predictions pred (predict_batch's layout) against the truth, its velocity read with
// the roll smaller by d_roll (in_frame_with_less_roll, lvlh.hpp; at k B + i): lane i's series at i K + k. Over the
// lanes of a grid point in vectors of simd::width (the same operations per lane, so a lane's bits do not depend on its
// neighbours); a NaN truth (a stopped lane) gives NaN errors there.
void prediction_errors(std::span<const double> pred, const truth_batch_result& tr, std::span<const double> d_roll,
                       std::vector<double>& pos_err, std::vector<double>& vel_err)
{
    using simd::vd;
    constexpr std::size_t W = simd::width;
    const std::size_t B = tr.n, K = tr.m;
    pos_err.resize(B * K);
    vel_err.resize(B * K);
    double pos[W], vel[W];
    for (std::size_t k = 0; k < K; ++k) {
        const double* x = tr.rel_H.data() + 6 * B * k;
        const double* p = pred.data() + 6 * B * k;
        const double* d = d_roll.data() + B * k;
        for (std::size_t i0 = 0; i0 < B; i0 += W) {
            const std::size_t w = std::min(W, B - i0);
            const auto at = [&](const double* a, std::size_t j) { return simd::load(a + j * B + i0, w); };
            const vd dr = simd::load(d + i0, w);
            const vd e0 = at(p, 0) - at(x, 0), e1 = at(p, 1) - at(x, 1), e2 = at(p, 2) - at(x, 2);
            const vd e3 = at(p, 3) - at(x, 3);
            const vd e4 = at(p, 4) - (at(x, 4) - dr * at(x, 2));
            const vd e5 = at(p, 5) - (at(x, 5) + dr * at(x, 1));
            simd::store(pos, simd::sqrt(e0 * e0 + e1 * e1 + e2 * e2), w);
            simd::store(vel, simd::sqrt(e3 * e3 + e4 * e4 + e5 * e5), w);
            for (std::size_t l = 0; l < w; ++l) {
                pos_err[(i0 + l) * K + k] = pos[l];
                vel_err[(i0 + l) * K + k] = vel[l];
            }
        }
    }
}

// The error-vs-time series of one model's valid lanes over several batches of a rule, added to the statistics
// together (time_series_accumulator::add_series_of, which gives the state adding them one at a time gives): each
// time point's accumulator is then touched once a flush instead of once a batch, and its sums' limbs and sketch
// buckets (a separate allocation each, per time point) are mostly cache misses when touched once a batch (the
// cpu-clock profile of bench/studies/truth_dominated.toml has exact_sum::add's samples on its first limb load).
// Kept up to budget_values doubles (at least one batch's), the caller flushes at the end of a rule.
struct pending_series {
    std::vector<double> values;       // lane j's series at j K
    std::vector<std::uint64_t> group; // lane j's sweep point
    std::size_t budget_values = 0;

    void add(std::span<const double> series, std::uint64_t g)
    {
        values.insert(values.end(), series.begin(), series.end());
        group.push_back(g);
    }
    void flush(time_series_accumulator& into)
    {
        // Each sweep point's lanes in the order they came (add_series_of of a group), the groups one after another
        // (independent accumulators: their order does not matter).
        std::vector<std::size_t> order(group.size());
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return group[a] < group[b]; });
        for (auto run = order.begin(); run != order.end();) {
            const auto end = std::find_if(run, order.end(), [&](std::size_t j) { return group[j] != group[*run]; });
            into.add_series_of(values, std::span<const std::size_t>(&*run, static_cast<std::size_t>(end - run)),
                               group[*run]);
            run = end;
        }
        values.clear();
        group.clear();
    }
};

// A model's rows for the batch (errors, their summaries, status), its valid series for the error-vs-time statistics
// (into vs_time, flushed into the statistics once over its budget) and, for kept samples, its predicted trajectory
// (into lane_traj).
void model_rows(std::span<const sample_values> samples, std::span<const std::uint8_t> keep_trajectory,
                std::span<const rule_sample_row> rows, std::span<const std::uint8_t> in_domain,
                std::span<const double> pred, const std::vector<double>& pos_err, const std::vector<double>& vel_err,
                std::span<model_error_row> out, pending_series& vs_time, time_series_accumulator& statistics,
                std::vector<sample_trajectory>& lane_traj)
{
    const std::size_t B = samples.size(), K = pos_err.size() / B;
    for (std::size_t i = 0; i < B; ++i) {
        const rule_sample_row& row = rows[i];
        const std::span<const double> pos(pos_err.data() + i * K, K), vel(vel_err.data() + i * K, K);
        model_error_row& e = out[i];
        e.status = model_status(row.status, in_domain[i] != 0, pos, vel);
        e.position = summarize_errors(pos);
        e.velocity = summarize_errors(vel);
        e.position_normalized = normalized(e.position, row.separation0);
        e.velocity_normalized = normalized(e.velocity, row.separation0);
        if (keep_trajectory[i] != 0) {
            std::vector<state6> series(K);
            for (std::size_t k = 0; k < K; ++k)
                for (std::size_t j = 0; j < 6; ++j) series[k][static_cast<Eigen::Index>(j)] = pred[(6 * k + j) * B + i];
            lane_traj[i].model.push_back(std::move(series));
        }
        // Over the model's valid samples only (status 0), as the file's summary tables: an impacting sample's errors
        // before its impact, an unbound deputy's, or a model's outside its domain would skew them.
        if (e.status == sample_status::ok) vs_time.add(pos, samples[i].sweep_point);
    }
    if (vs_time.values.size() >= vs_time.budget_values) vs_time.flush(statistics);
}

} // namespace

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
    rule_batch b;
    std::vector<sample_trajectory> lane_traj;
    // One model at a time (its predictions for the batch are 6 B K doubles: tens of MB on a fine grid).
    std::vector<double> pred, pos_err, vel_err;
    // 8 MB of pending series over the models (a whole chunk's on the studies' grids), at least a batch a model.
    std::vector<pending_series> pending(M);
    for (auto& p : pending)
        p.budget_values = std::max<std::size_t>(lanes * K, (std::size_t{1} << 20) / std::max<std::size_t>(M, 1));
    for (std::size_t r = 0; r < R; ++r) {
        for (std::size_t b0 = 0; b0 < count; b0 += lanes) {
            const std::size_t B = std::min<std::size_t>(lanes, count - b0);
            const std::span<const sample_values> batch = std::span<const sample_values>(samples).subspan(b0, B);
            const std::span<const std::uint8_t> keep = std::span<const std::uint8_t>(keep_trajectory).subspan(b0, B);
            set_up_batch(st, prop.forces(), st.rules[r], batch, b);
            propagate_batch(st, prop, keep, b, tr,
                            st.control.enabled ? std::span<control_record>(out.control[r]).subspan(b0, B)
                                               : std::span<control_record>{});
            out.work += tr.stats;
            const std::span<rule_sample_row> rows = std::span<rule_sample_row>(out.rule_rows[r]).subspan(b0, B);
            truth_rows(st, batch, keep, b, tr, rows, lane_traj);

            pred.resize(6 * B * K);
            // A model's per-lane inputs (the drag models' derivatives, drag_derivatives.hpp), from the truth above.
            const lane_input_context inputs_from{c,  prop.forces(), b.chief(), b.rel(), {b.spacecraft_soa, B},
                                                 tr, b.lane_t};
            // The truth's velocity is compared in each model's declared convention (models.hpp model_velocity): the
            // roll difference per convention, formed once a batch.
            std::array<std::vector<double>, model_velocities.size()> roll_diff;
            for (std::size_t m = 0; m < M; ++m) {
                auto& d = roll_diff[static_cast<std::size_t>(velocity_convention(*st.models[m]))];
                if (d.empty()) d = roll_difference(*st.models[m], c, tr);
            }
            for (std::size_t m = 0; m < M; ++m) {
                const std::vector<double> inputs = model_lane_inputs(*st.models[m], st.options_of(m), inputs_from);
                predict_batch(st, m, batch, b, inputs, K, pred);
                prediction_errors(pred, tr, roll_diff[static_cast<std::size_t>(velocity_convention(*st.models[m]))],
                                  pos_err, vel_err);
                model_rows(batch, keep, rows, std::span<const std::uint8_t>(in_domain).subspan(m * count + b0, B), pred,
                           pos_err, vel_err, std::span<model_error_row>(out.model_rows[r][m]).subspan(b0, B),
                           pending[m], out.position_vs_time[r][m], lane_traj);
            }
            for (std::size_t i = 0; i < B; ++i)
                if (keep[i] != 0) out.trajectories[r].push_back(std::move(lane_traj[i]));
        }
        for (std::size_t m = 0; m < M; ++m) pending[m].flush(out.position_vs_time[r][m]);
    }
    out.samples = std::move(samples);
    return out;
}

} // namespace relmc
