// The result file's skeleton: result_writer::create and create_skeleton, every group, dataset and attribute of
// a new file before its first chunk (docs/hdf5-schema.md). The writer itself is result_file.cpp.
#include "relmc/engine/results/result_file.hpp"

#include "results/result_file_format.hpp"

#include "relmc/engine/evaluate/sample_status.hpp"
#include "relmc/engine/evaluate/trajectory_selection.hpp"
#include "relmc/engine/results/chunk_filter.hpp"
#include "relmc/engine/results/output_file.hpp"
#include "relmc/engine/results/version.hpp"
#include "relmc/kernels/core/models.hpp"

#include <fmt/core.h>
#include <hdf5_hl.h>
#include <malloc.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <ctime>
#include <exception>
#include <iomanip>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace relmc {

using namespace result_format;

namespace {

// What the truth's stored rotating-frame velocities are (its v_DC_H, the truth tables' vx0..).
constexpr const char* rotating_velocity_description =
    "rotating-frame rate: d/dt of the LVLH coordinates, frame angular velocity including the chief's perturbing "
    "acceleration";
const std::vector<std::string> lvlh_components{"x (radial)", "y (along-track)", "z (orbit normal)"};

// What a model's stored v_DC_H is: the velocity convention its registry entry declares (models.hpp model_velocity).
std::string model_velocity_description(const std::string& model)
{
    const std::optional<model_id> m = model_from_name(model);
    if (!m) return "rotating-frame rate in the model's own convention";
    const model_velocity_info& v = velocity_info(velocity_convention(**m));
    return fmt::format("{}: {} (docs/studies.md \"Velocity conventions\")", v.name, v.meaning);
}

void write_column_units(hid_t obj, std::span<const column_def> cols)
{
    std::vector<std::string> u;
    for (const auto& c : cols) u.emplace_back(c.units);
    h5::write_attribute_strings(obj, "units", u);
}

// An extendible per-sample table: rows are added as chunks are written, unwritten rows read as the fill row
// (sample_index 2^64 - 1, status -1, every float NaN); per-column units; `index_scale` (if valid) on dimension 0.
template <class Row>
h5::dataset create_row_table(hid_t loc, const std::string& name, std::span<const column_def> cols, hsize_t chunk_rows,
                             int gzip, std::string_view description, hid_t index_scale)
{
    const auto types = make_row_types(cols, sizeof(Row));
    const Row fill = nan_row<Row>(cols);
    const hsize_t zero = 0;
    const hsize_t unlimited = H5S_UNLIMITED;
    h5::dataset_options o;
    o.chunk = {chunk_rows};
    o.gzip_level = gzip;
    o.fill_value = &fill;
    o.fill_type = types.mem.id();
    h5::dataset ds = h5::create_dataset(loc, name, types.file.id(), std::span<const hsize_t>(&zero, 1),
                                        std::span<const hsize_t>(&unlimited, 1), o);
    write_column_units(ds.id(), cols);
    h5::write_attribute(ds.id(), "description", description);
    if (index_scale >= 0) h5::attach_dimension_scale(ds.id(), index_scale, 0);
    return ds;
}

// /sweep: the swept parameters (attribute `parameters`, nesting order), each one's values (/sweep/<key>, in the
// key's units) and the coordinates of every sweep point (/sweep/points [G, S], row g = /samples sweep_point).
void write_sweep(hid_t root, const result_metadata& meta, int gzip)
{
    h5::group g = h5::create_group(root, "sweep");
    std::vector<std::string> keys;
    for (const auto& a : meta.sweep) keys.push_back(a.key);
    h5::write_attribute_strings(g.id(), "parameters", keys);
    h5::write_attribute(g.id(), "description",
                        "sweep point g has value /sweep/<key>[points[g, s]] of parameters[s]; the last parameter "
                        "varies fastest; sample i is at sweep point i div samples");
    if (meta.sweep.empty()) return;
    const hsize_t S = meta.sweep.size();
    const hsize_t G = meta.sweep_points.size() / S;
    if (G * S != meta.sweep_points.size()) throw std::invalid_argument("result metadata: sweep_points is not G x S");
    h5::dataset_options o;
    o.gzip_level = gzip;
    for (const auto& a : meta.sweep) {
        const hsize_t n = a.values.size();
        o.chunk = {std::max<hsize_t>(1, n)};
        h5::dataset ds = h5::create_dataset(g.id(), a.key, H5T_IEEE_F64LE, std::span<const hsize_t>(&n, 1), {}, o);
        h5::write_all(ds.id(), H5T_NATIVE_DOUBLE, a.values.data());
        write_units(ds.id(), a.units);
    }
    const std::array<hsize_t, 2> d2{G, S};
    o.chunk = {std::min<hsize_t>(G, 65536), S};
    h5::dataset pts = h5::create_dataset(g.id(), "points", H5T_STD_U64LE, d2, {}, o);
    h5::write_all(pts.id(), H5T_NATIVE_UINT64, meta.sweep_points.data());
    write_units(pts.id(), "1");
    h5::write_attribute_strings(pts.id(), "columns", keys);
}

// Root attributes: provenance, study, progress, layout, the trajectory selection.
void write_root_attributes(hid_t root, const result_layout& l, const result_metadata& meta,
                           const writer_options& options)
{
    h5::write_attribute_i64(root, "schema_version", result_schema_version);
    h5::write_attribute(root, "engine_version", engine_version());
    h5::write_attribute(root, "engine_commit", engine_commit());
    h5::write_attribute(root, "engine_build", engine_build());
    if (!options.shard.whole()) { // a part file says which shard it is from its creation (docs/cluster.md)
        h5::write_attribute_u64(root, "shard_index", options.shard.index);
        h5::write_attribute_u64(root, "shard_count", options.shard.count);
    }
    h5::write_attribute(root, "creation_time", utc_now_iso8601());
    h5::write_attribute(root, "study_name", meta.study_name);
    h5::write_attribute_u64(root, "seed", meta.seed);
    h5::write_attribute(root, "status", "running");
    h5::write_attribute_u64(root, "samples_total", l.n_samples);
    h5::write_attribute_u64(root, "samples_done", 0);
    h5::write_attribute_u64(root, "chunk_size", l.chunk_size);
    h5::write_attribute_u64(root, "chunks_total", l.n_chunks());
    h5::write_attribute_u64(root, "chunks_done", 0);
    h5::write_attribute_strings(root, "rules", l.rules);
    h5::write_attribute_strings(root, "models", l.models);
    h5::write_attribute_u64(root, "n_trajectories", l.n_trajectories());
    h5::write_attribute_i64(root, "quantile_precision_bits", l.precision_bits);
    h5::write_attribute_u64(root, "sweep_points", l.sweep_points);
    h5::write_attribute_f64(root, "quantile_relative_accuracy", quantile_sketch(l.precision_bits).relative_accuracy());
    h5::write_attribute(root, "deputy_velocity", meta.deputy_velocity);
    // What [output] asked for, and where a sweep point could not give it (fewer valid draws than asked).
    const std::uint64_t K = meta.trajectories_per_sweep_point;
    const std::vector<std::uint64_t> kept = kept_per_sweep_point(
        l.trajectory_samples, l.sweep_points, l.n_samples / std::max<std::uint64_t>(1, l.sweep_points));
    h5::write_attribute_u64(root, "trajectories_per_sweep_point", K);
    h5::write_attribute(root, "trajectories_of", meta.trajectories_of);
    h5::write_attribute_u64(
        root, "trajectory_sweep_points_short",
        static_cast<std::uint64_t>(std::count_if(kept.begin(), kept.end(), [K](std::uint64_t n) { return n < K; })));
}

// /study, /truth (the truth as run, every force's parameters), /models (each model as run), /constants.
void write_study_records(hid_t root, const result_metadata& meta)
{
    {
        h5::group g = h5::create_group(root, "study");
        h5::write_string_dataset(g.id(), "text", meta.study_text);
        h5::write_attribute(g.id(), "format", "TOML");
    }
    {
        h5::group g = h5::create_group(root, "truth");
        h5::write_attribute(g.id(), "integrator", meta.truth_integrator);
        h5::write_attribute_f64(g.id(), "accuracy", meta.truth_accuracy);
        h5::write_attribute_strings(g.id(), "forces", meta.truth_forces);
        h5::write_attribute(g.id(), "epoch", meta.truth_epoch);
        h5::write_attribute_f64(g.id(), "rtol", meta.truth_rtol);
        h5::write_attribute_f64(g.id(), "rtol_chief", meta.truth_rtol_chief);
        for (const force_record& r : meta.truth_force_records) {
            h5::group fg = h5::create_group(g.id(), r.name);
            h5::write_attribute_strings(fg.id(), "parameter_names", r.parameter_names);
            h5::write_attribute_strings(fg.id(), "parameter_values", r.parameter_values);
        }
    }
    {
        h5::group g = h5::create_group(root, "models");
        for (const model_record& m : meta.models) {
            h5::group mg = h5::create_group(g.id(), m.name);
            h5::write_attribute(mg.id(), "source", m.source);
            h5::write_attribute(mg.id(), "validity", m.validity);
            h5::write_attribute_strings(mg.id(), "option_names", m.option_names);
            h5::write_attribute_f64s(mg.id(), "option_values", m.option_values);
            h5::write_attribute_strings(mg.id(), "option_texts", m.option_texts);
        }
    }
    h5::group g = h5::create_group(root, "constants");
    h5::write_attribute(g.id(), "preset", meta.constants_preset);
    const std::array<std::tuple<const char*, double, const char*>, 3> c{
        {{"mu", meta.constants.mu, "m^3/s^2"}, {"r_e", meta.constants.r_e, "m"}, {"j2", meta.constants.j2, "1"}}};
    for (const auto& [name, value, units] : c) {
        h5::dataset ds = h5::create_scalar_dataset(g.id(), name, H5T_IEEE_F64LE);
        h5::write_all(ds.id(), H5T_NATIVE_DOUBLE, &value);
        write_units(ds.id(), units);
    }
}

// /time/t, the time dimension scale.
h5::dataset create_time(hid_t root, const result_layout& l, int gz)
{
    h5::group g = h5::create_group(root, "time");
    const hsize_t n = l.time.size();
    h5::dataset_options o;
    o.chunk = {n};
    o.gzip_level = gz;
    h5::dataset time_ds = h5::create_dataset(g.id(), "t", H5T_IEEE_F64LE, std::span<const hsize_t>(&n, 1), {}, o);
    h5::write_all(time_ds.id(), H5T_NATIVE_DOUBLE, l.time.data());
    write_units(time_ds.id(), l.time_units);
    h5::make_dimension_scale(time_ds.id(), "time");
    return time_ds;
}

// /sample_index 0..N-1 (written in blocks of 2^20), the dimension scale of every per-sample table.
h5::dataset create_sample_index(hid_t root, const result_layout& l, int gz)
{
    const hsize_t n = l.n_samples;
    h5::dataset_options o;
    o.chunk = {std::min<hsize_t>(n, 65536)};
    o.gzip_level = gz;
    h5::dataset index_ds =
        h5::create_dataset(root, "sample_index", H5T_STD_U64LE, std::span<const hsize_t>(&n, 1), {}, o);
    std::vector<std::uint64_t> idx(std::min<std::uint64_t>(l.n_samples, 1U << 20));
    for (std::uint64_t first = 0; first < l.n_samples; first += idx.size()) {
        const hsize_t cnt = std::min<std::uint64_t>(idx.size(), l.n_samples - first);
        for (hsize_t i = 0; i < cnt; ++i) idx[i] = first + i;
        const hsize_t off = first;
        h5::write_block(index_ds.id(), H5T_NATIVE_UINT64, std::span<const hsize_t>(&off, 1),
                        std::span<const hsize_t>(&cnt, 1), idx.data());
    }
    write_units(index_ds.id(), "1");
    h5::make_dimension_scale(index_ds.id(), "sample index");
    return index_ds;
}

// /progress/chunk_written: one byte a chunk, allocated at creation.
void create_progress(hid_t root, const result_layout& l)
{
    h5::group g = h5::create_group(root, "progress");
    const hsize_t n = l.n_chunks();
    const std::uint8_t zero = 0;
    h5::dataset_options o; // contiguous, allocated at creation: marking a chunk is an in-place byte write
    o.fill_value = &zero;
    o.fill_type = H5T_NATIVE_UINT8;
    o.allocate_early = true;
    h5::dataset ds = h5::create_dataset(g.id(), "chunk_written", H5T_STD_U8LE, std::span<const hsize_t>(&n, 1), {}, o);
    write_units(ds.id(), "1");
    h5::write_attribute(ds.id(), "description", "1 once the rows of chunk c (samples [c C, (c+1) C)) are on disk");
}

// /results/<rule>/{truth,<model>}/samples, empty; the summaries and error_vs_time come with finalize.
void create_results(hid_t root, const result_layout& l, int gz, hid_t index_ds)
{
    h5::group res = h5::create_group(root, "results");
    std::vector<std::string> mn, mu;
    for (const auto& m : l.time_metrics) {
        mn.push_back(m.name);
        mu.push_back(m.units);
    }
    h5::write_attribute_strings(res.id(), "time_metrics", mn);
    h5::write_attribute_strings(res.id(), "time_metric_units", mu);
    for (std::size_t r = 0; r < l.rules.size(); ++r) {
        for (std::size_t m = 0; m <= l.models.size(); ++m) {
            const bool truth = m == l.models.size();
            h5::group g = h5::create_group(root, model_group(l, r, truth ? result_writer::npos : m));
            if (truth) {
                h5::dataset ds = create_row_table<truth_sample_row>(
                    g.id(), "samples", truth_sample_columns(), table_chunk_rows(l), gz,
                    "per sample: status, initialized state (both velocity conventions), formation drift", index_ds);
                h5::write_attribute(ds.id(), "velocity",
                                    std::string("vx0, vy0, vz0: ") + rotating_velocity_description +
                                        "; vx0_w, vy0_w, vz0_w: inertial difference v_D - v_C on LVLH axes");
            } else
                (void)create_row_table<model_sample_row>(
                    g.id(), "samples", model_sample_columns(), table_chunk_rows(l), gz,
                    "per sample: model prediction error against truth over the time grid", index_ds);
            h5::write_attribute(g.id(), "rule", l.rules[r]);
            h5::write_attribute(g.id(), "model", truth ? std::string(reserved_truth) : l.models[m]);
        }
    }
}

// /trajectories (K > 0 only): sample_index, the kept samples (row j of every dataset below is sample
// sample_index[j]), and each rule's t, truth and model states, NaN until written.
void create_trajectories(hid_t root, const result_layout& l, int gz, hid_t time_ds)
{
    h5::group tr = h5::create_group(root, "trajectories");
    const hsize_t K = l.n_trajectories();
    const hsize_t T = l.time.size();
    h5::dataset_options oi;
    oi.chunk = {K};
    oi.gzip_level = gz;
    h5::dataset ki =
        h5::create_dataset(tr.id(), "sample_index", H5T_STD_U64LE, std::span<const hsize_t>(&K, 1), {}, oi);
    h5::write_all(ki.id(), H5T_NATIVE_UINT64, l.trajectory_samples.data());
    write_units(ki.id(), "1");
    h5::write_attribute(ki.id(), "description",
                        "the sample (row of /samples) of each row of the trajectory datasets, sorted: the first "
                        "trajectories_per_sweep_point draws of each sweep point, valid at t = 0 under every rule "
                        "when the root attribute trajectories_of is valid (docs/studies.md [output])");
    h5::make_dimension_scale(ki.id(), "trajectory sample index");
    h5::dataset_options o;
    o.gzip_level = gz;
    o.fill_value = &nan_v;
    o.fill_type = H5T_NATIVE_DOUBLE;
    const hsize_t tc = trajectory_chunk_rows(l);
    for (const auto& rule : l.rules) {
        h5::group g = h5::create_group(tr.id(), rule);
        o.chunk = {tc, T};
        const std::array<hsize_t, 2> d2{K, T};
        h5::dataset t = h5::create_dataset(g.id(), "t", H5T_IEEE_F64LE, d2, {}, o);
        write_units(t.id(), "s");
        h5::attach_dimension_scale(t.id(), ki.id(), 0);
        h5::attach_dimension_scale(t.id(), time_ds, 1);
        for (std::size_t s = 0; s <= l.models.size(); ++s) {
            h5::group sg = h5::create_group(g.id(), s == 0 ? std::string(reserved_truth) : l.models[s - 1]);
            o.chunk = {tc, T, 3};
            const std::array<hsize_t, 3> d3{K, T, 3};
            for (const auto& [name, units] : {std::pair{"r_DC_H", "m"}, std::pair{"v_DC_H", "m/s"}}) {
                h5::dataset ds = h5::create_dataset(sg.id(), name, H5T_IEEE_F64LE, d3, {}, o);
                write_units(ds.id(), units);
                h5::attach_dimension_scale(ds.id(), ki.id(), 0);
                h5::attach_dimension_scale(ds.id(), time_ds, 1);
                // The axis names go in an attribute, not an H5DS dimension label: PyTables 3.7 crashes
                // (segfault) on dimension labels.
                h5::write_attribute_strings(ds.id(), "components", lvlh_components);
            }
            h5::write_attribute(sg.id(), "velocity",
                                s == 0 ? std::string(rotating_velocity_description)
                                       : model_velocity_description(l.models[s - 1]));
        }
    }
}

// /control/revolution: the revolution windows' centres, the scale of the revolution averages.
h5::dataset create_revolution_scale(hid_t cg, const result_layout& l, int gz)
{
    const hsize_t R = l.control_revolutions;
    h5::dataset_options o;
    o.chunk = {R};
    o.gzip_level = gz;
    h5::dataset rev_ds = h5::create_dataset(cg, "revolution", H5T_IEEE_F64LE, std::span<const hsize_t>(&R, 1), {}, o);
    std::vector<double> mid(R);
    for (hsize_t w = 0; w < R; ++w) mid[w] = static_cast<double>(w) + 0.5;
    h5::write_all(rev_ds.id(), H5T_NATIVE_DOUBLE, mid.data());
    write_units(rev_ds.id(), "orbit");
    h5::write_attribute(rev_ds.id(), "description", "centre of revolution window w = [w T, (w + 1) T)");
    h5::make_dimension_scale(rev_ds.id(), "revolution");
    return rev_ds;
}

// /control/<rule>/revolution_averages [K, R, 3] of the kept samples (rows as /trajectories/sample_index).
void create_revolution_averages(hid_t root, hid_t g, const result_layout& l, int gz, hid_t rev_ds)
{
    const hsize_t K = l.n_trajectories();
    const hsize_t R = l.control_revolutions;
    const std::array<hsize_t, 3> d3{K, R, 3};
    h5::dataset_options oa;
    oa.gzip_level = gz;
    oa.fill_value = &nan_v;
    oa.fill_type = H5T_NATIVE_DOUBLE;
    oa.chunk = {1, R, 3};
    h5::dataset ra = h5::create_dataset(g, "revolution_averages", H5T_IEEE_F64LE, d3, {}, oa);
    write_units(ra.id(), "rad");
    h5::write_attribute(ra.id(), "description",
                        "eq. (34) revolution averages of Delta Omega, Delta (M + omega), Delta M (deputy - "
                        "chief, osculating), per trajectory sample and revolution window");
    h5::attach_dimension_scale(ra.id(), h5::open_dataset(root, "/trajectories/sample_index").id(), 0);
    h5::attach_dimension_scale(ra.id(), rev_ds, 1);
    h5::write_attribute_strings(ra.id(), "components",
                                std::vector<std::string>{"d_raan", "d_arglat", "d_mean_anomaly"});
}

// /control (studies with [control] only): per rule the samples and maneuvers tables, and with trajectories the
// revolution averages.
void create_control(hid_t root, const result_layout& l, int gz, hid_t index_ds)
{
    h5::group cg = h5::create_group(root, "control");
    h5::write_attribute_u64(cg.id(), "maneuver_slots", l.control_slots);
    h5::write_attribute_u64(cg.id(), "revolutions", l.control_revolutions);
    h5::write_attribute(cg.id(), "description",
                        "Hou et al. 2012 sec. 4 loose control inside the truth integration (hou_control.hpp): "
                        "per sample the total delta-v and final drift rates, per maneuver slot the impulse on "
                        "LVLH axes and the drift rates estimated before it");
    h5::dataset rev_ds;
    if (l.n_trajectories() > 0) rev_ds = create_revolution_scale(cg.id(), l, gz);
    for (const auto& rule : l.rules) {
        h5::group g = h5::create_group(cg.id(), rule);
        h5::write_attribute(g.id(), "rule", rule);
        (void)create_row_table<control_sample_row>(g.id(), "samples", control_sample_columns(), table_chunk_rows(l), gz,
                                                   "per sample: outcome of the control loop", index_ds);
        (void)create_row_table<control_maneuver_row>(
            g.id(), "maneuvers", control_maneuver_columns(), table_chunk_rows(l) * l.control_slots, gz,
            "row sample * maneuver_slots + j: maneuver slot j of the sample; status 0 applied, 1 singular (not "
            "applied), 2 recorded only (apply = false), 3 no maneuver",
            H5I_INVALID_HID);
        if (l.n_trajectories() > 0) create_revolution_averages(root, g.id(), l, gz, rev_ds.id());
    }
}

// /checkpoint/state_0, state_1: empty, extendible.
void create_checkpoint(hid_t root)
{
    h5::group g = h5::create_group(root, "checkpoint");
    h5::write_attribute(g.id(), "description",
                        "internal: merged error-vs-time accumulator state (relmc statistics serialization) for "
                        "--resume; two slots written alternately, each with its own checksum");
    const hsize_t zero = 0;
    const hsize_t unlimited = H5S_UNLIMITED;
    h5::dataset_options o;
    o.chunk = {checkpoint_chunk_words};
    o.gzip_level = checkpoint_gzip_level;
    for (const char* name : {"state_0", "state_1"}) {
        h5::dataset ds = h5::create_dataset(g.id(), name, H5T_STD_U64LE, std::span<const hsize_t>(&zero, 1),
                                            std::span<const hsize_t>(&unlimited, 1), o);
        write_units(ds.id(), "1");
    }
}

} // namespace

result_writer result_writer::create_skeleton(const std::filesystem::path& path, const result_layout& layout,
                                             const result_metadata& meta, const writer_options& options)
{
    result_writer w;
    w.path_ = path;
    w.layout_ = layout;
    w.options_ = options;
    w.file_ = h5::create_file(path, true);
    w.init_state();
    const hid_t root = w.file_.id();
    const auto& l = w.layout_;
    const int gz = options.gzip_level;
    write_root_attributes(root, l, meta, options);
    write_study_records(root, meta);
    const h5::dataset time_ds = create_time(root, l, gz);
    const h5::dataset index_ds = create_sample_index(root, l, gz);
    (void)create_row_table<sample_input_row>(
        root, "samples", sample_input_columns(), table_chunk_rows(l), gz,
        "per sample, shared by every rule: the drawn inputs (chief osculating elements at t = 0, deputy LVLH state "
        "before any rule, track radius) and the chief period that scales an orbit time grid; columns named as the "
        "study keys are in the study's units",
        index_ds.id());
    write_sweep(root, meta, gz);
    create_progress(root, l);
    create_results(root, l, gz, index_ds.id());
    if (l.n_trajectories() > 0) create_trajectories(root, l, gz, time_ds.id());
    if (l.control_slots > 0) create_control(root, l, gz, index_ds.id());
    create_checkpoint(root);
    h5::flush(w.file_);
    return w;
}

result_writer result_writer::create(const std::filesystem::path& path, const result_layout& layout,
                                    const result_metadata& meta, const writer_options& options)
{
    layout.validate();
    std::vector<std::string> recorded;
    for (const model_record& m : meta.models) recorded.push_back(m.name);
    if (recorded != layout.models)
        throw std::invalid_argument("result_metadata: model records " + join(recorded, ", ") +
                                    " are not the layout's models " + join(layout.models, ", "));
    tune_allocator_once();
    std::error_code ec;
    if (!options.force && std::filesystem::exists(path, ec))
        throw result_file_error(path.string() + " already exists; it is never overwritten without --force");
    // Built under a temporary name and renamed into place once its skeleton is on disk: the output path holds
    // either the previous file or a complete skeleton, never a half-made file. A partial file left by a killed
    // run is stale (the caller holds the output's lock).
    const std::filesystem::path partial = partial_path(path);
    std::filesystem::remove(partial, ec);
    register_partial_output(partial);
    try {
        result_writer w = create_skeleton(partial, layout, meta, options);
        publish(partial, path);
        w.path_ = path;
        return w;
    } catch (...) { // the writer of the partial file is closed by now
        std::filesystem::remove(partial, ec);
        register_partial_output({});
        throw;
    }
}

} // namespace relmc
