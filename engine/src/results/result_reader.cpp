// Reading a result file back (result_file.hpp): its layout, its study text, the summary `relmc info` prints
// (provenance, the truth as run with every force's parameters, status counts, headline errors), its dataset list and
// the integrity check of `relmc info --verify`.
#include "relmc/engine/results/result_file.hpp"

#include "results/result_file_format.hpp"

#include "relmc/engine/evaluate/sample_status.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace relmc {

using namespace result_format;

// ---------------------------------------------------------------------------------------------------------
// reader

namespace {

// The kept samples (/trajectories/sample_index: the first K before the selection existed, so older files read the
// same way) and the HDF5 chunk rows their datasets were made with.
void read_trajectory_samples(hid_t root, result_layout& l)
{
    const std::uint64_t K = h5::read_attribute_u64(root, "n_trajectories");
    if (K == 0) return;
    h5::dataset idx = h5::open_dataset(root, "/trajectories/sample_index");
    l.trajectory_samples = read_u64_dataset(idx.id());
    if (l.trajectory_samples.size() != K)
        throw result_file_error("/trajectories/sample_index holds " + std::to_string(l.trajectory_samples.size()) +
                                " samples, the root attribute n_trajectories says " + std::to_string(K));
    h5::dataset t = h5::open_dataset(root, "/trajectories/" + l.rules.at(0) + "/t");
    const h5::plist dcpl(H5Dget_create_plist(t.id()));
    std::array<hsize_t, 2> chunk{};
    if (H5Pget_chunk(dcpl.id(), 2, chunk.data()) != 2)
        throw result_file_error("/trajectories/" + l.rules.at(0) + "/t is not a chunked [K, T] dataset");
    l.trajectory_chunk = chunk[0];
}

} // namespace

result_layout read_result_layout(const std::filesystem::path& path)
{
    h5::file f;
    try {
        f = h5::open_file_unlocked(path);
    } catch (const h5::error& e) {
        throw result_file_error(std::string("cannot open result file: ") + e.what());
    }
    const hid_t root = f.id();
    if (!h5::has_attribute(root, "schema_version"))
        throw result_file_error(path.string() + " is not a relmc result file (no schema_version attribute)");
    const auto v = h5::read_attribute_i64(root, "schema_version");
    if (v != result_schema_version)
        throw result_file_error(path.string() + ": schema_version " + std::to_string(v) + ", this engine reads " +
                                std::to_string(result_schema_version));
    result_layout l;
    l.rules = h5::read_attribute_strings(root, "rules");
    l.models = h5::read_attribute_strings(root, "models");
    l.n_samples = h5::read_attribute_u64(root, "samples_total");
    l.chunk_size = h5::read_attribute_u64(root, "chunk_size");
    read_trajectory_samples(root, l);
    // Files written before the per-sweep-point statistics have no sweep_points (one group).
    if (h5::has_attribute(root, "sweep_points")) l.sweep_points = h5::read_attribute_u64(root, "sweep_points");
    l.precision_bits = static_cast<int>(h5::read_attribute_i64(root, "quantile_precision_bits"));
    if (h5::exists(root, "control")) {
        h5::group cg = h5::open_group(root, "control");
        l.control_slots = h5::read_attribute_u64(cg.id(), "maneuver_slots");
        l.control_revolutions = h5::read_attribute_u64(cg.id(), "revolutions");
    }
    {
        h5::dataset t = h5::open_dataset(root, "/time/t");
        l.time.resize(h5::element_count(t.id()));
        h5::read_all(t.id(), H5T_NATIVE_DOUBLE, l.time.data());
        l.time_units = h5::read_attribute_string(t.id(), "units");
    }
    {
        h5::group res = h5::open_group(root, "results");
        const auto names = h5::read_attribute_strings(res.id(), "time_metrics");
        const auto units = h5::read_attribute_strings(res.id(), "time_metric_units");
        l.time_metrics.clear();
        for (std::size_t i = 0; i < names.size() && i < units.size(); ++i)
            l.time_metrics.push_back({names[i], units[i]});
    }
    return l;
}

std::string read_study_text(const std::filesystem::path& path)
{
    h5::file f = h5::open_file_unlocked(path);
    return h5::read_string_dataset(f.id(), "/study/text");
}

namespace {

// Rows per status code of a per-sample table's status column (read alone, chunk by chunk).
std::vector<std::pair<std::int32_t, std::uint64_t>> count_statuses(hid_t ds)
{
    h5::compound_builder b(sizeof(std::int32_t));
    b.add(column(truth_column::status).name, 0, H5T_NATIVE_INT32, H5T_STD_I32LE);
    const h5::datatype mem = b.memory_type();
    const hsize_t n = h5::dims(ds).at(0);
    std::map<std::int32_t, std::uint64_t> counts;
    std::vector<std::int32_t> status;
    for (hsize_t first = 0; first < n; first += 1U << 16) {
        const hsize_t cnt = std::min<hsize_t>(1U << 16, n - first);
        status.resize(cnt);
        h5::read_block(ds, mem.id(), std::span<const hsize_t>(&first, 1), std::span<const hsize_t>(&cnt, 1),
                       status.data());
        for (std::int32_t v : status) ++counts[v];
    }
    return {counts.begin(), counts.end()};
}

// The median and p90 of pos_err_max from a model's summary table.
result_info::model_headline read_model_headline(hid_t summary, const std::string& model)
{
    const auto types = summary_types();
    std::vector<summary_row> rows(h5::element_count(summary));
    if (!rows.empty()) h5::read_all(summary, types.mem.id(), rows.data());
    result_info::model_headline h{model, nan_v, nan_v};
    for (const auto& r : rows)
        if (std::string_view(r.column) == column(model_column::pos_err_max).name) {
            h.pos_err_max_p50 = r.p50;
            h.pos_err_max_p90 = r.p90;
        }
    return h;
}

std::string fmt_g3(double v)
{
    std::ostringstream s;
    s << std::setprecision(3) << v;
    return s.str();
}

} // namespace

std::uint64_t estimate_file_bytes(const result_layout& l)
{
    const std::uint64_t chunks = l.n_chunks();
    const std::uint64_t T = l.time.size();
    const std::uint64_t pairs = l.rules.size() * l.models.size() * l.time_metrics.size();
    std::uint64_t b = chunk_bytes(l, l.n_samples, l.n_trajectories());
    b += l.n_samples * sizeof(std::uint64_t);                               // /sample_index
    b += chunks * (64 + l.rules.size() * (l.models.size() + 1) * 64);       // progress flags and chunk index entries
    b += pairs * T * (8 * sizeof(double) + 2 * 64 * sizeof(std::uint64_t)); // error-vs-time tables, checkpoints
    return b + (std::uint64_t{1} << 20);                                    // skeleton, attributes, study text
}

void verify_result_file(const std::filesystem::path& path)
{
    h5::file f;
    try {
        f = h5::open_file_unlocked(path);
    } catch (const h5::error& e) {
        throw result_file_error(path.string() + ": cannot be opened as HDF5: " + e.what());
    }
    try {
        // The checkpoint slots carry their own checksums and a damaged slot is skipped (result_file.hpp).
        h5::verify_datasets(f.id(), "/checkpoint/");
    } catch (const h5::error& e) {
        throw result_file_error(path.string() + ": " + e.what());
    }
}

result_info read_result_info(const std::filesystem::path& path)
{
    const result_layout l = read_result_layout(path);
    h5::file f = h5::open_file_unlocked(path);
    const hid_t root = f.id();
    result_info i;
    i.path = path;
    i.schema_version = h5::read_attribute_i64(root, "schema_version");
    i.engine_version = h5::read_attribute_string(root, "engine_version");
    i.engine_commit = h5::read_attribute_string(root, "engine_commit");
    i.creation_time = h5::read_attribute_string(root, "creation_time");
    if (h5::has_attribute(root, "completion_time"))
        i.completion_time = h5::read_attribute_string(root, "completion_time");
    i.study_name = h5::read_attribute_string(root, "study_name");
    i.status = h5::read_attribute_string(root, "status");
    i.seed = h5::read_attribute_u64(root, "seed");
    if (h5::exists(root, "truth")) {
        const h5::group g = h5::open_group(root, "truth");
        i.truth_integrator = h5::read_attribute_string(g.id(), "integrator");
        i.truth_accuracy = h5::read_attribute_f64(g.id(), "accuracy");
        i.truth_forces = h5::read_attribute_strings(g.id(), "forces");
        if (h5::has_attribute(g.id(), "epoch")) i.truth_epoch = h5::read_attribute_string(g.id(), "epoch");
        for (const std::string& name : i.truth_forces) {
            if (!h5::exists(g.id(), name.c_str())) continue; // files written before the records
            const h5::group fg = h5::open_group(g.id(), name);
            i.truth_force_records.push_back({name, h5::read_attribute_strings(fg.id(), "parameter_names"),
                                             h5::read_attribute_strings(fg.id(), "parameter_values")});
        }
    }
    if (h5::exists(root, "models")) {
        const h5::group g = h5::open_group(root, "models");
        for (const std::string& name : l.models) {
            const h5::group mg = h5::open_group(g.id(), name);
            model_record m{
                name, h5::read_attribute_string(mg.id(), "source"), h5::read_attribute_string(mg.id(), "validity"),
                h5::read_attribute_strings(mg.id(), "option_names"), h5::read_attribute_f64s(mg.id(), "option_values")};
            if (h5::has_attribute(mg.id(), "option_texts"))
                m.option_texts = h5::read_attribute_strings(mg.id(), "option_texts");
            i.model_records.push_back(std::move(m));
        }
    }
    i.samples_total = l.n_samples;
    i.samples_done = h5::read_attribute_u64(root, "samples_done");
    i.chunks_total = l.n_chunks();
    i.chunks_done = h5::read_attribute_u64(root, "chunks_done");
    i.chunk_size = l.chunk_size;
    i.n_trajectories = l.n_trajectories();
    i.rules = l.rules;
    i.models = l.models;
    i.time = l.time;
    i.time_units = l.time_units;
    for (std::size_t r = 0; r < l.rules.size(); ++r) {
        result_info::rule_headline h;
        h.rule = l.rules[r];
        h5::dataset truth = h5::open_dataset(root, model_group(l, r, result_writer::npos) + "/samples");
        h.status_counts = count_statuses(truth.id());
        for (std::size_t m = 0; m < l.models.size(); ++m) {
            const std::string summary = model_group(l, r, m) + "/summary";
            if (!h5::exists(root, summary)) continue;
            h5::dataset ds = h5::open_dataset(root, summary);
            h.models.push_back(read_model_headline(ds.id(), l.models[m]));
        }
        i.headlines.push_back(std::move(h));
    }
    i.objects = h5::describe_objects(root);
    return i;
}

void print_result_summary(const result_info& i, std::ostream& out)
{
    out << "file:      " << i.path.string() << "\n";
    out << "study:     " << i.study_name << " (seed " << i.seed << ")\n";
    out << "engine:    relmc " << i.engine_version << " (" << i.engine_commit << "), schema " << i.schema_version
        << ", created " << i.creation_time;
    if (!i.completion_time.empty()) out << ", completed " << i.completion_time;
    out << "\n";
    out << "status:    " << i.status << ", " << i.samples_done << " / " << i.samples_total
        << " samples written (chunks " << i.chunks_done << " / " << i.chunks_total << " of " << i.chunk_size << ")\n";
    out << "rules:     " << i.rules.size() << ": " << join(i.rules, ", ") << "\n";
    out << "models:    " << i.models.size() << ": " << join(i.models, ", ") << "\n";
    // One line "<prefix><name>: a = 1, b = 2" of a model's options or a force's parameters (none if it has none).
    const auto named_values = [&out](std::string_view prefix, const std::string& name, const auto& names,
                                     const auto& values) {
        if (names.empty()) return;
        out << prefix << name << ":";
        for (std::size_t q = 0; q < names.size() && q < values.size(); ++q)
            out << (q == 0 ? " " : ", ") << names[q] << " = " << values[q];
        out << "\n";
    };
    for (const model_record& m : i.model_records)
        if (m.option_texts.size() == m.option_names.size())
            named_values("options:   ", m.name, m.option_names, m.option_texts);
        else
            named_values("options:   ", m.name, m.option_names, m.option_values);
    if (!i.truth_integrator.empty())
        out << "truth:     " << i.truth_integrator << ", accuracy " << i.truth_accuracy << ", forces "
            << join(i.truth_forces, ", ") << (i.truth_epoch.empty() ? "" : ", epoch " + i.truth_epoch) << "\n";
    for (const force_record& r : i.truth_force_records)
        named_values("  ", r.name, r.parameter_names, r.parameter_values);
    out << "time grid: " << i.time.size() << " points";
    if (!i.time.empty()) out << ", " << i.time.front() << " .. " << i.time.back() << " [" << i.time_units << "]";
    out << "; trajectories stored for " << i.n_trajectories << " samples\n";
    out << "\nSamples by status, and the maximum position error over the grid [m] of the best and worst model\n"
           "(median / p90 over the valid samples; status 0 = ok, others are excluded from every statistic)\n";
    std::size_t width = 4;
    for (const auto& h : i.headlines) width = std::max(width, h.rule.size());
    const auto w = static_cast<int>(width);
    out << "  " << std::left << std::setw(w) << "rule"
        << "  " << std::setw(34) << "samples by status"
        << "  " << std::setw(30) << "best model"
        << "  "
        << "worst model\n";
    for (const auto& h : i.headlines) {
        std::string counts;
        for (const auto& [code, n] : h.status_counts)
            counts += (counts.empty() ? "" : ", ") + std::string(sample_status_name(code)) + " " + std::to_string(n);
        std::string best = "(not finalized)";
        std::string worst;
        const auto by_median = [](const result_info::model_headline& a, const result_info::model_headline& b) {
            return a.pos_err_max_p50 < b.pos_err_max_p50;
        };
        if (!h.models.empty()) {
            const auto lo = std::min_element(h.models.begin(), h.models.end(), by_median);
            const auto hi = std::max_element(h.models.begin(), h.models.end(), by_median);
            best = lo->model + " " + fmt_g3(lo->pos_err_max_p50) + " / " + fmt_g3(lo->pos_err_max_p90);
            worst = hi->model + " " + fmt_g3(hi->pos_err_max_p50) + " / " + fmt_g3(hi->pos_err_max_p90);
        }
        out << "  " << std::setw(w) << h.rule << "  " << std::setw(34) << counts << "  " << std::setw(30) << best
            << "  " << worst << "\n";
    }
    out << std::right << "\n" << i.objects.size() << " objects; `relmc info --datasets` lists every dataset\n";
}

void print_result_datasets(const result_info& i, std::ostream& out)
{
    std::size_t width = 0;
    for (const auto& o : i.objects)
        if (!o.is_group) width = std::max(width, o.path.size());
    for (const auto& o : i.objects) {
        if (o.is_group) continue;
        std::string shape;
        if (o.dims.empty()) {
            shape = "scalar";
        } else {
            for (std::size_t k = 0; k < o.dims.size(); ++k) shape += (k ? " x " : "") + std::to_string(o.dims[k]);
        }
        std::string type = o.type;
        if (type.rfind("compound{", 0) == 0) {
            const auto n = static_cast<std::size_t>(std::count(type.begin(), type.end(), ',')) + 1;
            type = "table(" + std::to_string(n) + " columns)";
        }
        out << std::left << std::setw(static_cast<int>(width)) << o.path << "  " << std::setw(14) << shape << "  "
            << std::setw(18) << type;
        if (!o.units.empty()) out << "  [" << o.units << "]";
        out << std::right << "\n";
    }
}

} // namespace relmc
