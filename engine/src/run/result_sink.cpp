#include "relmc/engine/run/result_sink.hpp"
#include "relmc/engine/run/runner.hpp"

#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/sampling/sampling.hpp"

#include "results/result_file_format.hpp"

#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/forces/force_registry.hpp"

#include <fmt/core.h>

namespace relmc {

namespace {

result_writer open_writer(const study& st, const std::filesystem::path& path, std::uint64_t chunk_samples, bool force,
                          bool resume, int threads, const shard_spec& shard)
{
    const result_layout layout = study_result_layout(st, chunk_samples);
    writer_options o;
    o.force = force;
    o.threads = threads;
    o.shard = shard;
    if (!resume) return result_writer::create(path, layout, study_result_metadata(st), o);
    if (!std::filesystem::exists(path))
        throw result_file_error(fmt::format("{}: --resume given but the file does not exist", path.string()));
    if (read_study_text(path) != st.text)
        throw result_file_error(
            fmt::format("{}: holds a different study than {}; cannot resume", path.string(), st.file));
    return result_writer::resume(path, layout, o);
}

// The file's units of a parameter's study key: degrees for _deg keys, else the SI unit ("-" written as "1").
std::string key_units(const param_info& p)
{
    if (p.key.ends_with("_deg")) return "deg";
    return p.unit == "-" ? std::string("1") : std::string(p.unit);
}

// The drawn deputy in both velocity conventions through the chief's LVLH frame with its true rate under the study's
// forces, the frame the truth uses (initialize_deputy with rule `given` keeps the drawn components).
void fill_input_row(sample_input_row& row, const sample_values& s, const constants& c, const force_model& fm)
{
    auto in_key_units = [&](param_id id) { return s[id] / info(id).to_si; };
    row.sweep_point = s.sweep_point;
    row.draw = s.draw;
    row.a_m = s[param_id::a];
    row.hp_m = s[param_id::hp];
    row.e = s[param_id::e];
    row.i_deg = in_key_units(param_id::i);
    row.raan_deg = in_key_units(param_id::raan);
    row.argp_deg = in_key_units(param_id::argp);
    row.f_deg = in_key_units(param_id::f);
    row.i_rad = s.chief.i;
    row.raan_rad = s.chief.raan;
    row.argp_rad = s.chief.argp;
    row.f_rad = s.chief.f;
    row.period = chief_period(s, c);
    row.x_m = s.deputy_H[0], row.y_m = s.deputy_H[1], row.z_m = s.deputy_H[2];
    row.vx_mps = s.deputy_H[3], row.vy_mps = s.deputy_H[4], row.vz_mps = s.deputy_H[5];
    const initial_relative_state drawn =
        initialize_deputy(&given_init, c, fm, s.chief, s.deputy_H, s.velocity, s.rule, spacecraft_of(s));
    const state6& rot = drawn.rotating;
    const state6& w = drawn.inertial;
    row.vx_rot = rot[3], row.vy_rot = rot[4], row.vz_rot = rot[5];
    row.vx_w = w[3], row.vy_w = w[4], row.vz_w = w[5];
    row.rho_m = s.rule[rule_input::rho];
    row.cd_area_over_mass_chief = s[param_id::cd_chief];
    row.cd_area_over_mass_deputy = s[param_id::cd_deputy];
    row.cr_area_over_mass_chief = s[param_id::cr_chief];
    row.cr_area_over_mass_deputy = s[param_id::cr_deputy];
}

void fill_model_row(model_sample_row& row, const model_error_row& e)
{
    row.status = static_cast<std::int32_t>(e.status);
    row.pos_err_max = e.position.max;
    row.pos_err_rms = e.position.rms;
    row.pos_err_final = e.position.final;
    row.pos_err_norm_max = e.position_normalized.max;
    row.pos_err_norm_rms = e.position_normalized.rms;
    row.pos_err_norm_final = e.position_normalized.final;
    row.vel_err_max = e.velocity.max;
    row.vel_err_rms = e.velocity.rms;
    row.vel_err_final = e.velocity.final;
    row.vel_err_norm_max = e.velocity_normalized.max;
    row.vel_err_norm_rms = e.velocity_normalized.rms;
    row.vel_err_norm_final = e.velocity_normalized.final;
}

void fill_truth_row(truth_sample_row& row, const rule_sample_row& t)
{
    row.status = static_cast<std::int32_t>(t.status);
    row.revolutions = t.drift.revolutions;
    row.t_stop = t.t_stop;
    row.x0 = t.rel0_H[0], row.y0 = t.rel0_H[1], row.z0 = t.rel0_H[2];
    row.vx0 = t.rel0_H[3], row.vy0 = t.rel0_H[4], row.vz0 = t.rel0_H[5];
    row.vx0_w = t.rel0_w_H[3], row.vy0_w = t.rel0_w_H[4], row.vz0_w = t.rel0_w_H[5];
    row.separation0 = t.separation0;
    row.d_raan_first = t.drift.d_raan_first;
    row.d_raan_rate = t.drift.d_raan_rate;
    row.d_arglat_first = t.drift.d_arglat_first;
    row.d_arglat_rate = t.drift.d_arglat_rate;
    row.d_mean_anomaly_first = t.drift.d_mean_anomaly_first;
    row.d_mean_anomaly_rate = t.drift.d_mean_anomaly_rate;
    row.along_track_rate = t.drift.along_track_rate;
    row.max_separation_rate = t.drift.max_separation_rate;
}

void copy_trajectory(std::span<double> r, std::span<double> v, const std::vector<state6>& states)
{
    for (std::size_t k = 0; k < states.size(); ++k)
        for (std::size_t c = 0; c < 3; ++c) {
            r[3 * k + c] = states[k][static_cast<Eigen::Index>(c)];
            v[3 * k + c] = states[k][static_cast<Eigen::Index>(3 + c)];
        }
}

// The control records of a chunk's samples as rows. The drift rates, Hou's Delta_1..3 in rad/s as eq. (33) takes
// them, are stored per revolution of the chief (times its period, /samples `period`), the truth table's unit.
void fill_control_rows(std::span<control_sample_row> rows, std::span<control_maneuver_row> mrows, std::uint64_t J,
                       const std::vector<control_record>& recs, std::span<const sample_input_row> inputs)
{
    for (std::size_t i = 0; i < recs.size(); ++i) {
        const control_record& cr = recs[i];
        const double per_rev = inputs[i].period; // [s/rev]
        control_sample_row& row = rows[i];
        row.status = static_cast<std::int32_t>(cr.status);
        row.maneuvers = 0;
        for (const auto& mv : cr.maneuvers) row.maneuvers += mv.status == maneuver_status::applied ? 1 : 0;
        row.final_revolutions = cr.final_revolutions;
        row.dv_total = cr.dv_total;
        row.final_d_raan_rate = cr.final_drift_rates.x() * per_rev;
        row.final_d_arglat_rate = cr.final_drift_rates.y() * per_rev;
        row.final_d_mean_anomaly_rate = cr.final_drift_rates.z() * per_rev;
        for (const auto& mv : cr.maneuvers) {
            if (mv.index < 0 || static_cast<std::uint64_t>(mv.index) >= J) continue;
            control_maneuver_row& m = mrows[i * J + static_cast<std::size_t>(mv.index)];
            m.status = static_cast<std::int32_t>(mv.status);
            m.revolutions = mv.revolutions;
            m.first_window = mv.first_window;
            m.t = mv.t;
            m.revolution = mv.revolution;
            m.chief_f = mv.chief_f;
            m.dv_x = mv.dv_H.x();
            m.dv_y = mv.dv_H.y();
            m.dv_z = mv.dv_H.z();
            m.dv = mv.dv;
            m.condition = mv.condition;
            m.d_raan_rate = mv.drift_rates.x() * per_rev;
            m.d_arglat_rate = mv.drift_rates.y() * per_rev;
            m.d_mean_anomaly_rate = mv.drift_rates.z() * per_rev;
        }
    }
}

} // namespace

result_layout study_result_layout(const study& st, std::uint64_t chunk_samples)
{
    result_layout l;
    for (auto r : st.rules) l.rules.emplace_back(r->name);
    for (auto m : st.models) l.models.emplace_back(m->name);
    l.time = grid_axis(st);
    l.time_units = grid_in_orbits(st) ? "orbit" : "s";
    l.n_samples = st.total_samples;
    l.sweep_points = st.sweep_points;
    l.chunk_size = rounded_chunk_samples(chunk_samples);
    l.trajectory_samples = st.output.trajectory_samples();
    l.trajectory_chunk = result_format::derived_trajectory_chunk_rows(l);
    l.precision_bits = statistics_precision_bits;
    if (st.control.enabled) {
        l.control_slots = control_maneuver_slots(st.time.orbits, st.control.every_revs);
        l.control_revolutions = st.time.orbits;
    }
    return l;
}

result_metadata study_result_metadata(const study& st)
{
    result_metadata m;
    m.study_name = st.name;
    m.study_text = st.text;
    m.seed = st.seed;
    m.constants_preset = st.constants_preset;
    m.constants = st.consts;
    m.deputy_velocity = st.deputy_velocity == velocity_frame::inertial ? "inertial" : "rotating";
    m.trajectories_per_sweep_point = st.output.per_sweep_point;
    m.trajectories_of = st.output.trajectories_of == trajectory_choice::all ? "all" : "valid";
    const truth_options truth = study_truth_options(st);
    m.truth_integrator = std::string(to_string(truth.integrator));
    m.truth_accuracy = st.truth.accuracy;
    for (const force_id f : enabled_forces(st.truth.forces)) m.truth_forces.emplace_back(f->name);
    m.truth_epoch = st.truth.epoch_utc;
    m.truth_force_records = st.truth.force_records;
    m.truth_rtol = truth.tol.rtol;
    m.truth_rtol_chief = truth.tol.rtol_chief;
    for (std::size_t k = 0; k < st.models.size(); ++k) {
        const model_entry& e = *st.models[k];
        const std::span<const double> values = st.options_of(k);
        model_record r{std::string(e.name),
                       std::string(e.source),
                       std::string(e.validity),
                       {},
                       std::vector<double>(values.begin(), values.end())};
        for (std::size_t q = 0; q < e.options.size(); ++q) {
            r.option_names.emplace_back(e.options[q].name);
            r.option_texts.push_back(option_value_text(e.options[q], values[q]));
        }
        m.models.push_back(std::move(r));
    }
    for (param_id id : st.swept) {
        const param_info& p = info(id);
        sweep_axis a{std::string(p.key), key_units(p), {}};
        for (double v : st.param(id).values) a.values.push_back(v / p.to_si);
        m.sweep.push_back(std::move(a));
    }
    if (!st.swept.empty())
        for (std::uint64_t g = 0; g < st.sweep_points; ++g)
            for (std::size_t c : sweep_coordinates(st, g)) m.sweep_points.push_back(c);
    return m;
}

result_sink::result_sink(const study& st, const std::filesystem::path& path, std::uint64_t chunk_samples, bool force,
                         bool resume, int threads, const shard_spec& shard)
    : st_(st), writer_(open_writer(st, path, chunk_samples, force, resume, threads, shard))
{
}

std::vector<bool> result_sink::completed_chunks(std::uint64_t)
{
    return writer_.completed_chunks();
}

chunk_data to_chunk_data(const study& st, const result_layout& layout, std::uint64_t chunk_index, chunk_result& res)
{
    chunk_data cd(layout, chunk_index);
    const force_model fm = study_forces(st);
    for (std::size_t i = 0; i < res.count; ++i) fill_input_row(cd.input_rows()[i], res.samples[i], st.consts, fm);
    for (std::size_t r = 0; r < st.rules.size(); ++r) {
        auto truth = cd.truth_rows(r);
        for (std::size_t i = 0; i < res.count; ++i) fill_truth_row(truth[i], res.rule_rows[r][i]);
        for (std::size_t m = 0; m < st.models.size(); ++m) {
            auto rows = cd.model_rows(r, m);
            for (std::size_t i = 0; i < res.count; ++i) fill_model_row(rows[i], res.model_rows[r][m][i]);
            cd.time_stats(r, m, 0) = std::move(res.position_vs_time[r][m]); // moved: no copy
        }
        if (!res.control.empty()) {
            fill_control_rows(cd.control_rows(r), cd.maneuver_rows(r), layout.control_slots, res.control[r],
                              cd.input_rows());
            for (std::size_t j = 0; j < cd.trajectory_count(); ++j) {
                const auto& avg = res.control[r][cd.trajectory_sample(j) - cd.first_sample()].revolution_averages;
                auto dst = cd.revolution_averages(r, j);
                for (std::size_t w = 0; w < avg.size() && 3 * w + 2 < dst.size(); ++w)
                    for (std::size_t c = 0; c < 3; ++c) dst[3 * w + c] = avg[w][static_cast<Eigen::Index>(c)];
            }
        }
        for (sample_trajectory& tr : res.trajectories[r]) {
            const std::size_t j = cd.trajectory_slot(tr.sample);
            std::copy(tr.t.begin(), tr.t.end(), cd.trajectory_t(r, j).begin());
            copy_trajectory(cd.trajectory_r(r, 0, j), cd.trajectory_v(r, 0, j), tr.truth);
            for (std::size_t m = 0; m < tr.model.size(); ++m)
                copy_trajectory(cd.trajectory_r(r, 1 + m, j), cd.trajectory_v(r, 1 + m, j), tr.model[m]);
            tr = sample_trajectory{}; // copied: freed now, so that a chunk's trajectories exist once at a time
        }
    }
    cd.summarize_rows();
    return cd;
}

chunk_data result_sink::convert(std::uint64_t chunk_index, chunk_result& res) const
{
    return to_chunk_data(st_, writer_.layout(), chunk_index, res);
}

void result_sink::prepare_chunk(std::uint64_t chunk_index, chunk_result& res)
{
    chunk_data cd = convert(chunk_index, res);
    filter_result_chunks(writer_.layout(), writer_.gzip_level(), cd); // in the worker, not under the output lock
    const std::lock_guard<std::mutex> lock(prepared_mutex_);
    prepared_.insert_or_assign(chunk_index, std::move(cd));
}

void result_sink::write_chunk(std::uint64_t chunk_index, chunk_result& res)
{
    std::unique_lock<std::mutex> lock(prepared_mutex_);
    auto it = prepared_.find(chunk_index);
    if (it == prepared_.end()) {
        lock.unlock();
        writer_.append(convert(chunk_index, res));
        return;
    }
    const chunk_data cd = std::move(it->second);
    prepared_.erase(it);
    lock.unlock();
    writer_.append(cd);
}

void result_sink::write_converted(const chunk_data& chunk)
{
    writer_.append(chunk);
}

void result_sink::finish(bool complete)
{
    if (complete) writer_.finalize();
    writer_.close();
}

} // namespace relmc
