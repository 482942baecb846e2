// Tests of relmc/engine/results/result_file.hpp (and the hdf5_file.hpp layer under it): layout and contents checked
// with the HDF5 C API, refusal to overwrite, interrupted writes (graceful close, process exit without close, SIGKILL at
// random times) that reopen readable and resume to the same data bytes as an uninterrupted write, and an h5py +
// pandas check of the finished file (tests/py/check_result_file.py).
#include "relmc/engine/results/result_file.hpp"
#include "relmc/engine/results/version.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <hdf5_hl.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>
#include <thread>

namespace {

// The path of the one dimension scale attached to dimension dim of ds ("" for none or several), through the
// dataset's DIMENSION_LIST alone (H5DSiterate_scales), as h5py's .dims reads it.
std::string attached_scale_name(hid_t ds, unsigned dim)
{
    if (H5DSget_num_scales(ds, dim) != 1) return {};
    std::string name;
    auto visit = [](hid_t, unsigned, hid_t scale, void* out) -> herr_t {
        std::array<char, 256> buf{};
        if (H5Iget_name(scale, buf.data(), buf.size()) < 0) return -1;
        *static_cast<std::string*>(out) = buf.data();
        return 1;
    };
    if (H5DSiterate_scales(ds, dim, nullptr, visit, &name) < 0) return {};
    return name;
}

namespace fs = std::filesystem;
using namespace relmc;

// Deterministic pseudo-random values of a sample (splitmix64 of a key): the "computation" of the synthetic runs.
double synth(std::uint64_t a, std::uint64_t b, std::uint64_t c = 0, std::uint64_t d = 0)
{
    std::uint64_t z = a * 0x9E3779B97F4A7C15ULL ^ (b + 0x632BE59BD9B4E019ULL) * 0xBF58476D1CE4E5B9ULL ^
                      (c + 17) * 0x94D049BB133111EBULL ^ (d + 3) * 0xD6E8FEB86659FD93ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    const double u = static_cast<double>(z >> 11) * 0x1p-53;
    return std::exp(18.0 * (u - 0.5)); // spans about 1e-4 .. 1e4
}

std::int32_t synth_status(std::uint64_t sample)
{
    return sample % 37 == 5 ? 2 : 0;
}

// Samples 0 .. n - 1 (the trajectory selection of the first n samples).
std::vector<std::uint64_t> first_samples(std::uint64_t n)
{
    std::vector<std::uint64_t> v(n);
    for (std::uint64_t i = 0; i < n; ++i) v[i] = i;
    return v;
}

result_layout small_layout()
{
    result_layout l;
    l.rules = {"cw_no_drift", "j2_rule1"};
    l.models = {"cw", "yamanaka_ankersen", "zhang_exact"};
    for (int k = 0; k < 24; ++k) l.time.push_back(60.0 * k);
    l.n_samples = 1000;
    l.chunk_size = 250;
    l.time_metrics = {{"position_error", "m"}, {"velocity_error", "m/s"}};
    l.trajectory_samples = first_samples(300); // chunk 0 and part of chunk 1
    return l;
}

result_layout long_layout()
{
    result_layout l = small_layout();
    l.n_samples = 3000;
    l.chunk_size = 64; // 47 chunks, the last one partial
    l.trajectory_samples = first_samples(70);
    return l;
}

result_metadata meta()
{
    result_metadata m;
    m.study_name = "synthetic test study";
    m.study_text = "[study]\nname = \"synthetic test study\"\nseed = 42\n# UTF-8: \xce\x94\xce\xa9\n";
    m.seed = 42;
    m.constants_preset = "egm2008";
    m.constants = egm2008;
    m.deputy_velocity = "inertial";
    for (const std::string& name : small_layout().models)
        m.models.push_back({name, "test source", "test validity", {}, {}});
    // Two swept keys, 2 x 3 sweep points: [g * 2 + s].
    m.sweep = {{"e", "1", {0.0, 0.1}}, {"i_deg", "deg", {10.0, 50.0, 90.0}}};
    m.sweep_points = {0, 0, 0, 1, 0, 2, 1, 0, 1, 1, 1, 2};
    return m;
}

void fill_chunk(const result_layout& l, chunk_data& c)
{
    const std::size_t T = l.time.size();
    std::vector<double> series(T);
    for (std::size_t i = 0; i < c.size(); ++i) {
        const std::uint64_t s = c.first_sample() + i;
        sample_input_row& in = c.input_rows()[i];
        // Consistent with meta(): sweep point g = s % 6 at (e, i_deg) = coordinates (g / 3, g % 3).
        in.sweep_point = s % 6;
        in.draw = s / 6;
        in.a_m = 7e6 + synth(s, 0, 200);
        in.e = meta().sweep[0].values[in.sweep_point / 3];
        in.i_deg = meta().sweep[1].values[in.sweep_point % 3];
        in.i_rad = in.i_deg * deg;
        in.period = two_pi * std::sqrt(in.a_m * in.a_m * in.a_m / egm2008.mu);
        in.rho_m = synth(s, 0, 202);
    }
    for (std::size_t r = 0; r < l.rules.size(); ++r) {
        auto tr = c.truth_rows(r);
        for (std::size_t i = 0; i < c.size(); ++i) {
            const std::uint64_t s = c.first_sample() + i;
            auto& row = tr[i];
            row.status = synth_status(s);
            row.revolutions = 3;
            row.t_stop = l.time.back();
            row.x0 = synth(s, r, 1) - 1.0;
            row.y0 = synth(s, r, 2);
            row.z0 = synth(s, r, 3);
            row.vx0 = synth(s, r, 4) * 1e-3;
            row.vy0 = -synth(s, r, 5) * 1e-3;
            row.vz0 = synth(s, r, 6) * 1e-3;
            row.vx0_w = row.vx0 + 1e-4;
            row.vy0_w = row.vy0 - 1e-4;
            row.vz0_w = row.vz0;
            row.separation0 = std::hypot(row.x0, row.y0, row.z0);
            row.d_raan_first = synth(s, r, 7) * 1e-9;
            row.d_raan_rate = (synth(s, r, 8) - 1.0) * 1e-10;
            row.d_arglat_first = synth(s, r, 9) * 1e-9;
            row.d_arglat_rate = (synth(s, r, 10) - 1.0) * 1e-10;
            row.d_mean_anomaly_first = synth(s, r, 11) * 1e-9;
            row.d_mean_anomaly_rate = -synth(s, r, 12) * 1e-10;
            row.along_track_rate = synth(s, r, 13) - 1.0;
            row.max_separation_rate = synth(s, r, 14);
        }
        for (std::size_t m = 0; m < l.models.size(); ++m) {
            auto mr = c.model_rows(r, m);
            for (std::size_t i = 0; i < c.size(); ++i) {
                const std::uint64_t s = c.first_sample() + i;
                auto& row = mr[i];
                row.status = synth_status(s);
                for (std::size_t metric = 0; metric < l.time_metrics.size(); ++metric) {
                    for (std::size_t k = 0; k < T; ++k)
                        series[k] = k == 0 ? 0.0 : synth(s, r, 100 + m, k + 50 * metric) * static_cast<double>(k);
                    if (row.status == sample_status_ok) c.time_stats(r, m, metric).add_series(series);
                    double mx = 0;
                    double ss = 0;
                    for (double e : series) {
                        mx = std::max(mx, e);
                        ss += e * e;
                    }
                    const double rms = std::sqrt(ss / static_cast<double>(T));
                    const double rho0 = c.truth_rows(r)[i].separation0;
                    if (metric == 0) {
                        row.pos_err_max = mx;
                        row.pos_err_rms = rms;
                        row.pos_err_final = series.back();
                        row.pos_err_norm_max = mx / rho0;
                        row.pos_err_norm_rms = rms / rho0;
                        row.pos_err_norm_final = series.back() / rho0;
                    } else {
                        row.vel_err_max = mx;
                        row.vel_err_rms = rms;
                        row.vel_err_final = series.back();
                        row.vel_err_norm_max = mx / rho0;
                        row.vel_err_norm_rms = rms / rho0;
                        row.vel_err_norm_final = series.back() / rho0;
                    }
                }
            }
        }
        for (std::size_t j = 0; j < c.trajectory_count(); ++j) {
            const std::uint64_t s = c.trajectory_sample(j);
            auto t = c.trajectory_t(r, j);
            for (std::size_t k = 0; k < T; ++k) t[k] = l.time[k];
            for (std::size_t src = 0; src <= l.models.size(); ++src) {
                auto rr = c.trajectory_r(r, src, j);
                auto vv = c.trajectory_v(r, src, j);
                for (std::size_t q = 0; q < rr.size(); ++q) {
                    rr[q] = synth(s, r, 200 + src, q);
                    vv[q] = synth(s, r, 300 + src, q) * 1e-3;
                }
            }
        }
    }
}

void append_chunk(result_writer& w, std::uint64_t c)
{
    auto chunk = w.make_chunk(c);
    fill_chunk(w.layout(), chunk);
    w.append(chunk);
}

class ResultFile : public ::testing::Test {
  protected:
    void SetUp() override
    {
        dir_ = fs::temp_directory_path() / ("relmc_test_result_file_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override
    {
        if (!HasFailure()) fs::remove_all(dir_);
    }
    fs::path file(const std::string& name) const { return dir_ / name; }

    fs::path write_uninterrupted(const std::string& name, const result_layout& l)
    {
        const auto p = file(name);
        writer_options o;
        o.checkpoint_interval_s = 0;
        auto w = result_writer::create(p, l, meta(), o);
        for (std::uint64_t c = 0; c < l.n_chunks(); ++c) append_chunk(w, c);
        w.finalize();
        w.close();
        return p;
    }

    fs::path dir_;
};

// Every dataset of a file (except the internal /checkpoint) with its stored bytes.
std::map<std::string, std::vector<unsigned char>> data_bytes(const fs::path& p)
{
    std::map<std::string, std::vector<unsigned char>> out;
    h5::file f = h5::open_file(p, false);
    for (const auto& o : h5::describe_objects(f.id())) {
        if (o.is_group || o.path.rfind("/checkpoint", 0) == 0) continue;
        h5::dataset ds = h5::open_dataset(f.id(), o.path);
        out[o.path] = h5::read_raw(ds.id());
    }
    return out;
}

void expect_same_data(const fs::path& a, const fs::path& b)
{
    const auto da = data_bytes(a);
    const auto db = data_bytes(b);
    ASSERT_EQ(da.size(), db.size());
    std::size_t compared = 0;
    for (const auto& [path, bytes] : da) {
        ASSERT_TRUE(db.count(path)) << path;
        EXPECT_TRUE(bytes == db.at(path)) << "dataset " << path << " differs";
        compared += bytes.size();
    }
    EXPECT_GT(compared, 100000U); // the comparison covered the tables, not just a few scalars
}

std::vector<std::uint8_t> chunk_written(const fs::path& p)
{
    h5::file f = h5::open_file(p, false);
    h5::dataset ds = h5::open_dataset(f.id(), "/progress/chunk_written");
    std::vector<std::uint8_t> v(h5::element_count(ds.id()));
    h5::read_all(ds.id(), H5T_NATIVE_UINT8, v.data());
    return v;
}

// Rows of chunk c in the file equal the synthetic ones, read through the plain C API with a hand-made type.
void expect_chunk_rows(const fs::path& p, const result_layout& l, std::uint64_t c)
{
    chunk_data ref(l, c);
    fill_chunk(l, ref);
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    struct pick {
        std::uint64_t sample_index;
        std::int32_t status;
        double pos_err_max;
        double vel_err_final;
    };
    const hid_t t = H5Tcreate(H5T_COMPOUND, sizeof(pick));
    H5Tinsert(t, "sample_index", offsetof(pick, sample_index), H5T_NATIVE_UINT64);
    H5Tinsert(t, "status", offsetof(pick, status), H5T_NATIVE_INT32);
    H5Tinsert(t, "pos_err_max", offsetof(pick, pos_err_max), H5T_NATIVE_DOUBLE);
    H5Tinsert(t, "vel_err_final", offsetof(pick, vel_err_final), H5T_NATIVE_DOUBLE);
    const std::string path = "/results/" + l.rules[1] + "/" + l.models[2] + "/samples";
    const hid_t ds = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    const hid_t fsp = H5Dget_space(ds);
    const hsize_t off = l.chunk_first(c);
    const hsize_t cnt = l.chunk_length(c);
    H5Sselect_hyperslab(fsp, H5S_SELECT_SET, &off, nullptr, &cnt, nullptr);
    const hid_t msp = H5Screate_simple(1, &cnt, nullptr);
    std::vector<pick> rows(cnt);
    ASSERT_GE(H5Dread(ds, t, msp, fsp, H5P_DEFAULT, rows.data()), 0);
    for (hsize_t i = 0; i < cnt; ++i) {
        const auto& e = ref.model_rows(1, 2)[i];
        EXPECT_EQ(rows[i].sample_index, off + i);
        EXPECT_EQ(rows[i].status, e.status);
        EXPECT_EQ(rows[i].pos_err_max, e.pos_err_max); // stored bytes, no arithmetic: exact
        EXPECT_EQ(rows[i].vel_err_final, e.vel_err_final);
    }
    H5Sclose(msp);
    H5Sclose(fsp);
    H5Dclose(ds);
    H5Tclose(t);
    H5Fclose(f);
}

// ------------------------------------------------------------------------------------------------------

TEST_F(ResultFile, RefusesToOverwriteWithoutForce)
{
    const auto l = small_layout();
    const auto p = file("a.h5");
    {
        auto w = result_writer::create(p, l, meta());
    }
    const auto size = fs::file_size(p);
    try {
        auto w = result_writer::create(p, l, meta());
        FAIL() << "created over an existing file";
    } catch (const result_file_error& e) {
        EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
    EXPECT_EQ(fs::file_size(p), size); // untouched
    writer_options o;
    o.force = true;
    EXPECT_NO_THROW({ auto w = result_writer::create(p, l, meta(), o); });
}

TEST_F(ResultFile, InvalidLayoutIsRejected)
{
    auto l = small_layout();
    l.models.push_back("truth");
    EXPECT_THROW((void)result_writer::create(file("x.h5"), l, meta()), std::invalid_argument);
    l = small_layout();
    l.time[3] = l.time[2];
    EXPECT_THROW((void)result_writer::create(file("x.h5"), l, meta()), std::invalid_argument);
    l = small_layout();
    l.rules[0] = "a/b";
    EXPECT_THROW((void)result_writer::create(file("x.h5"), l, meta()), std::invalid_argument);
    // The metadata holds one model record per layout model, in the layout's order (/models).
    result_metadata m = meta();
    std::swap(m.models[0], m.models[1]);
    EXPECT_THROW((void)result_writer::create(file("x.h5"), small_layout(), m), std::invalid_argument);
    m.models.pop_back();
    EXPECT_THROW((void)result_writer::create(file("x.h5"), small_layout(), m), std::invalid_argument);
    EXPECT_FALSE(fs::exists(file("x.h5"))); // nothing is written for an invalid layout
}

TEST_F(ResultFile, UninterruptedWriteHasTheDocumentedContents)
{
    const auto l = small_layout();
    const auto p = write_uninterrupted("full.h5", l);
    h5::file f = h5::open_file(p, false);
    const hid_t root = f.id();
    EXPECT_EQ(h5::read_attribute_i64(root, "schema_version"), result_schema_version);
    EXPECT_EQ(h5::read_attribute_string(root, "engine_version"), std::string(engine_version()));
    EXPECT_EQ(h5::read_attribute_string(root, "engine_commit"), std::string(engine_commit()));
    EXPECT_EQ(h5::read_attribute_string(root, "status"), "complete");
    EXPECT_EQ(h5::read_attribute_string(root, "study_name"), meta().study_name);
    EXPECT_EQ(h5::read_attribute_u64(root, "seed"), 42U);
    EXPECT_EQ(h5::read_attribute_u64(root, "samples_done"), l.n_samples);
    EXPECT_EQ(h5::read_attribute_strings(root, "models"), l.models);
    const auto ct = h5::read_attribute_string(root, "creation_time");
    EXPECT_EQ(ct.size(), 20U) << ct; // YYYY-MM-DDTHH:MM:SSZ
    EXPECT_EQ(ct.back(), 'Z');
    EXPECT_EQ(h5::read_string_dataset(root, "/study/text"), meta().study_text);
    {
        h5::dataset mu = h5::open_dataset(root, "/constants/mu");
        double v = 0;
        h5::read_all(mu.id(), H5T_NATIVE_DOUBLE, &v);
        EXPECT_EQ(v, egm2008.mu);
        EXPECT_EQ(h5::read_attribute_string(mu.id(), "units"), "m^3/s^2");
    }

    // Every numeric dataset has units; compound tables have one unit per column.
    for (const auto& o : h5::describe_objects(root)) {
        if (o.is_group || o.path == "/study/text") continue;
        EXPECT_FALSE(o.units.empty()) << o.path << " has no units";
    }
    h5::dataset samples = h5::open_dataset(root, "/results/j2_rule1/cw/samples");
    EXPECT_EQ(h5::read_attribute_strings(samples.id(), "units").size(), model_sample_columns().size());
    EXPECT_EQ(h5::dims(samples.id()), std::vector<hsize_t>{l.n_samples});

    // Dimension scales.
    h5::dataset t = h5::open_dataset(root, "/time/t");
    h5::dataset idx = h5::open_dataset(root, "/sample_index");
    EXPECT_GT(H5DSis_scale(t.id()), 0);
    h5::dataset p90 = h5::open_dataset(root, "/results/j2_rule1/cw/error_vs_time/position_error/p90");
    // Attached one way (hdf5_file.hpp attach_dimension_scale): each dataset's DIMENSION_LIST names its scale, which
    // keeps no REFERENCE_LIST (PyTables 3.7 fails on the whole file over it: tests/py/check_pytables.py).
    EXPECT_EQ(attached_scale_name(samples.id(), 0), "/sample_index");
    EXPECT_EQ(attached_scale_name(p90.id(), 0), "/time/t");
    EXPECT_EQ(H5Aexists(t.id(), "REFERENCE_LIST"), 0);
    EXPECT_EQ(H5Aexists(idx.id(), "REFERENCE_LIST"), 0);
    h5::dataset traj = h5::open_dataset(root, "/trajectories/cw_no_drift/zhang_exact/r_DC_H");
    EXPECT_EQ(h5::dims(traj.id()), (std::vector<hsize_t>{300, 24, 3}));

    // Filters: chunked, shuffle + deflate + Fletcher32 checksum on the tables.
    {
        const hid_t dcpl = H5Dget_create_plist(samples.id());
        EXPECT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED);
        EXPECT_EQ(H5Pget_nfilters(dcpl), 3);
        EXPECT_GE(H5Pget_filter_by_id2(dcpl, H5Z_FILTER_FLETCHER32, nullptr, nullptr, nullptr, 0, nullptr, nullptr), 0);
        unsigned flags = 0;
        EXPECT_GE(H5Pget_filter_by_id2(dcpl, H5Z_FILTER_SHUFFLE, &flags, nullptr, nullptr, 0, nullptr, nullptr), 0);
        EXPECT_GE(H5Pget_filter_by_id2(dcpl, H5Z_FILTER_DEFLATE, &flags, nullptr, nullptr, 0, nullptr, nullptr), 0);
        H5Pclose(dcpl);
    }

    // Error-vs-time statistics equal an independent accumulation over the same synthetic samples (the merged
    // accumulators are exact, so bit equality is the expected outcome).
    const std::size_t r = 1;
    const std::size_t m = 0;
    time_series_accumulator ref(l.time.size(), l.precision_bits);
    scalar_accumulator ref_max(l.precision_bits);
    std::uint64_t excluded = 0;
    for (std::uint64_t c = 0; c < l.n_chunks(); ++c) {
        chunk_data ch(l, c);
        fill_chunk(l, ch);
        ref.merge(ch.time_stats(r, m, 0));
        for (const auto& row : ch.model_rows(r, m)) {
            if (row.status == 0)
                ref_max.add(row.pos_err_max);
            else
                ++excluded;
        }
    }
    const auto s = ref.summaries();
    std::vector<double> got(l.time.size());
    h5::read_all(p90.id(), H5T_NATIVE_DOUBLE, got.data());
    for (std::size_t k = 0; k < got.size(); ++k) EXPECT_EQ(got[k], s[k].p90) << "k=" << k;
    h5::dataset cnt = h5::open_dataset(root, "/results/j2_rule1/cw/error_vs_time/position_error/count");
    std::vector<std::uint64_t> counts(l.time.size());
    h5::read_all(cnt.id(), H5T_NATIVE_UINT64, counts.data());
    EXPECT_EQ(counts[5], l.n_samples - excluded);
    EXPECT_GT(excluded, 0U);

    // The summary table row for pos_err_max equals the independent accumulator.
    struct srow {
        char column[32];
        std::uint64_t count;
        std::uint64_t excluded;
        double mean;
        double p99;
    };
    const hid_t st = H5Tcreate(H5T_COMPOUND, sizeof(srow));
    const hid_t s32 = H5Tcopy(H5T_C_S1);
    H5Tset_size(s32, 32);
    H5Tset_cset(s32, H5T_CSET_UTF8);
    H5Tinsert(st, "column", offsetof(srow, column), s32);
    H5Tinsert(st, "count", offsetof(srow, count), H5T_NATIVE_UINT64);
    H5Tinsert(st, "excluded", offsetof(srow, excluded), H5T_NATIVE_UINT64);
    H5Tinsert(st, "mean", offsetof(srow, mean), H5T_NATIVE_DOUBLE);
    H5Tinsert(st, "p99", offsetof(srow, p99), H5T_NATIVE_DOUBLE);
    h5::dataset sum = h5::open_dataset(root, "/results/j2_rule1/cw/summary");
    std::vector<srow> rows(h5::element_count(sum.id()));
    h5::read_all(sum.id(), st, rows.data());
    H5Tclose(st);
    H5Tclose(s32);
    bool found = false;
    for (const auto& row : rows) {
        if (std::string(row.column) != "pos_err_max") continue;
        found = true;
        EXPECT_EQ(row.count, ref_max.count());
        EXPECT_EQ(row.excluded, excluded);
        EXPECT_EQ(row.mean, ref_max.mean());
        EXPECT_EQ(row.p99, ref_max.quantile_ratio(99, 100));
    }
    EXPECT_TRUE(found);
    EXPECT_EQ(rows.size(), 12U); // the 12 numeric columns of model_sample_row
}

TEST_F(ResultFile, ChunkOrderDoesNotChangeTheData)
{
    const auto l = small_layout();
    const auto a = write_uninterrupted("in_order.h5", l);
    const auto b = file("shuffled.h5");
    {
        auto w = result_writer::create(b, l, meta());
        for (std::uint64_t c : {3, 1, 0, 2}) append_chunk(w, c);
        w.finalize();
    }
    expect_same_data(a, b);
}

TEST_F(ResultFile, InterruptedGracefullyThenResumed)
{
    const auto l = small_layout();
    const auto ref = write_uninterrupted("ref.h5", l);
    const auto p = file("interrupted.h5");
    {
        writer_options o;
        o.checkpoint_interval_s = 1e9; // no periodic checkpoint: close() must save the state
        auto w = result_writer::create(p, l, meta(), o);
        append_chunk(w, 2);
        append_chunk(w, 0);
        EXPECT_THROW(w.finalize(), std::logic_error);
        EXPECT_THROW(append_chunk(w, 2), std::logic_error);
        w.close();
    }
    // Readable, holding the two chunks; rows of the others are fill rows.
    EXPECT_EQ(chunk_written(p), (std::vector<std::uint8_t>{1, 0, 1, 0}));
    expect_chunk_rows(p, l, 0);
    expect_chunk_rows(p, l, 2);
    {
        const auto info = read_result_info(p);
        EXPECT_EQ(info.samples_done, 500U);
        EXPECT_EQ(info.status, "running");
        h5::file f = h5::open_file(p, false);
        h5::dataset ds = h5::open_dataset(f.id(), "/results/cw_no_drift/truth/samples");
        EXPECT_EQ(h5::dims(ds.id()), std::vector<hsize_t>{750}); // extent grows to the highest chunk written
    }
    {
        auto w = result_writer::resume(p, l);
        EXPECT_EQ(w.completed_chunks(), (std::vector<bool>{true, false, true, false}));
        EXPECT_EQ(w.samples_done(), 500U);
        // Accumulators restored from the checkpoint equal those of the two chunks.
        time_series_accumulator expect(l.time.size(), l.precision_bits);
        for (std::uint64_t c : {0, 2}) {
            chunk_data ch(l, c);
            fill_chunk(l, ch);
            expect.merge(ch.time_stats(1, 2, 1));
        }
        EXPECT_TRUE(w.merged_time_stats(1, 2, 1) == expect);
        // Column statistics rebuilt from the rows in the file.
        const auto& col = w.statistics().of_model(0, 1)[model_column::vel_err_rms];
        scalar_accumulator col_ref(l.precision_bits);
        for (std::uint64_t c : {0, 2}) {
            chunk_data ch(l, c);
            fill_chunk(l, ch);
            for (const auto& row : ch.model_rows(0, 1))
                if (row.status == 0) col_ref.add(row.vel_err_rms);
        }
        EXPECT_TRUE(col == col_ref);
        // Every table's statistics rebuilt from the rows on disk equal those the chunks' rows make in memory (what
        // an uninterrupted writer merged from them), excluded rows included.
        result_statistics expect_tables(l.rules.size(), l.models.size(), false, l.precision_bits);
        for (std::uint64_t c : {0, 2}) {
            chunk_data ch(l, c);
            fill_chunk(l, ch);
            expect_tables.merge(ch.rows_statistics());
        }
        EXPECT_TRUE(w.statistics() == expect_tables);
        EXPECT_GT(w.statistics().truth[0].excluded(), 0U); // the synthetic rows include invalid samples
        append_chunk(w, 3);
        append_chunk(w, 1);
        w.finalize();
    }
    expect_same_data(ref, p);
}

TEST_F(ResultFile, ProcessDiesWithoutCloseThenResumed)
{
    // The child appends two chunks with no checkpoint due and ends with _exit (no close, no HDF5 atexit):
    // what kill -9 right after the second chunk leaves.
    const auto l = small_layout();
    const auto ref = write_uninterrupted("ref.h5", l);
    const auto q = file("crashed.h5");
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        writer_options o;
        o.checkpoint_interval_s = 1e9;
        auto* w = new result_writer(result_writer::create(q, l, meta(), o)); // never destroyed
        append_chunk(*w, 0);
        append_chunk(*w, 1);
        _exit(0); // no destructor, no H5Fclose, no atexit handlers
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_EQ(WEXITSTATUS(status), 0);
    EXPECT_EQ(chunk_written(q), (std::vector<std::uint8_t>{1, 1, 0, 0}));
    expect_chunk_rows(q, l, 0);
    expect_chunk_rows(q, l, 1);
    EXPECT_EQ(read_result_info(q).samples_done, 500U);
    {
        auto w = result_writer::resume(q, l);
        // No checkpoint was written: the chunks' error-vs-time statistics are lost, so they count as not done.
        EXPECT_EQ(w.completed_chunks(), (std::vector<bool>(4, false)));
        for (std::uint64_t c = 0; c < 4; ++c) append_chunk(w, c);
        w.finalize();
    }
    expect_same_data(ref, q);
}

TEST_F(ResultFile, SigkillAtRandomTimesLeavesAReadableResumableFile)
{
    const auto l = long_layout();
    const auto t0 = std::chrono::steady_clock::now();
    const auto ref = write_uninterrupted("ref.h5", l);
    const double t_ref = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "uninterrupted write of " << l.n_chunks() << " chunks: " << t_ref << " s\n";
    std::mt19937 rng(2024);
    int killed_mid_run = 0;
    for (int trial = 0; trial < 6; ++trial) {
        const auto p = file("killed_" + std::to_string(trial) + ".h5");
        int fds[2];
        ASSERT_EQ(pipe(fds), 0);
        const pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            close(fds[0]);
            writer_options o;
            o.checkpoint_interval_s = trial % 2 == 0 ? 0.0 : 0.05; // after every chunk, or time-based
            auto* w = new result_writer(result_writer::create(p, l, meta(), o));
            const char ready = 'r';
            (void)!write(fds[1], &ready, 1); // file created and flushed
            for (std::uint64_t c = 0; c < l.n_chunks(); ++c) append_chunk(*w, c);
            w->finalize();
            _exit(0);
        }
        close(fds[1]);
        char ready = 0;
        ASSERT_EQ(read(fds[0], &ready, 1), 1);
        close(fds[0]);
        // Kill somewhere in the run: a random fraction of the time an uninterrupted write took.
        // Time-based checkpoints make the child faster than the reference, so its window is shorter.
        const double frac = std::uniform_real_distribution<double>(0.02, 0.95)(rng) * (trial % 2 == 0 ? 1.0 : 0.3);
        std::this_thread::sleep_for(std::chrono::duration<double>(frac * t_ref));
        kill(pid, SIGKILL);
        int status = 0;
        waitpid(pid, &status, 0);
        if (WIFSIGNALED(status)) ++killed_mid_run;

        // Readable; every chunk marked written holds the right rows. Before the journaling driver
        // (hdf5_journal.hpp) about 1 run of this test in 3 failed here at load 9 (a kill inside H5Fflush: "truncated
        // file" or "addr overflow"); now every flush is atomic and no kill may leave an unreadable file.
        const auto written = chunk_written(p);
        std::uint64_t n_written = 0;
        for (std::uint64_t c = 0; c < written.size(); ++c)
            if (written[c]) {
                ++n_written;
                expect_chunk_rows(p, l, c);
            }
        const auto info = read_result_info(p);
        std::cout << "trial " << trial << ": " << n_written << " of " << l.n_chunks() << " chunks written, status "
                  << info.status << (WIFSIGNALED(status) ? " (killed)" : " (finished first)") << "\n";
        if (info.status == "complete") {
            expect_same_data(ref, p);
            continue;
        }
        auto w = result_writer::resume(p, l);
        std::uint64_t done = 0;
        for (std::uint64_t c = 0; c < l.n_chunks(); ++c) {
            if (w.completed_chunks()[c]) {
                ++done;
                continue;
            }
            append_chunk(w, c);
        }
        // With a checkpoint after every chunk, at most the chunk being checkpointed is lost; with time-based
        // checkpoints, the chunks since the last one (they are recomputed, same values).
        if (trial % 2 == 0) {
            EXPECT_GE(done + 1, n_written);
        }
        EXPECT_LE(done, n_written);
        w.finalize();
        w.close();
        expect_same_data(ref, p);
    }
    EXPECT_GT(killed_mid_run, 0) << "no trial was killed during the run; the test did not test anything";
}

TEST_F(ResultFile, ResumeRefusesAnotherLayoutOrAFinishedFile)
{
    const auto l = small_layout();
    const auto p = file("r.h5");
    {
        auto w = result_writer::create(p, l, meta());
        append_chunk(w, 0);
    }
    auto other = l;
    other.chunk_size = 200;
    try {
        (void)result_writer::resume(p, other);
        FAIL() << "resumed with a different chunk size";
    } catch (const result_file_error& e) {
        EXPECT_NE(std::string(e.what()).find("chunk_size"), std::string::npos) << e.what();
    }
    other = l;
    other.models[1] = "lawden_periodic";
    EXPECT_THROW((void)result_writer::resume(p, other), result_file_error);
    const auto full = write_uninterrupted("full.h5", l);
    EXPECT_THROW((void)result_writer::resume(full, l), result_file_error);
    EXPECT_THROW((void)read_result_info(file("missing.h5")), result_file_error);
}

TEST_F(ResultFile, InfoListsStudyProgressAndDatasets)
{
    const auto l = small_layout();
    const auto p = file("info.h5");
    {
        auto w = result_writer::create(p, l, meta());
        append_chunk(w, 1);
        append_chunk(w, 0);
    }
    const result_info info = read_result_info(p);
    std::ostringstream summary;
    print_result_summary(info, summary);
    const std::string out = summary.str();
    // Samples 0..499 are written; synth_status gives 2 (solver failure) to s % 37 == 5: 14 of them.
    for (const char* expect :
         {"synthetic test study", "seed 42", "running, 500 / 1000 samples written", "chunks 2 / 4",
          "2: cw_no_drift, j2_rule1", "3: cw, yamanaka_ankersen, zhang_exact", "24 points, 0 .. 1380 [s]",
          "ok 486, solver_failure 14", "(not finalized)", "relmc info --datasets"})
        EXPECT_NE(out.find(expect), std::string::npos) << "missing '" << expect << "' in\n" << out;
    EXPECT_EQ(out.find("/results/j2_rule1/zhang_exact/samples"), std::string::npos) << "summary lists datasets";
    EXPECT_LE(std::count(out.begin(), out.end(), '\n'), 25) << out;
    std::ostringstream datasets;
    print_result_datasets(info, datasets);
    const std::string all = datasets.str();
    for (const char* expect :
         {"/results/j2_rule1/zhang_exact/samples", "table(14 columns)", "/samples ", "table(32 columns)",
          "/trajectories/j2_rule1/truth/v_DC_H", "300 x 24 x 3", "[m/s]", "/sweep/points", "6 x 2"})
        EXPECT_NE(all.find(expect), std::string::npos) << "missing '" << expect << "' in\n" << all;
}

// Schema 2 contents: /samples keyed by sample index and complete after finalize, /sweep from the metadata, string
// attributes variable-length UTF-8 (h5py reads them as str), no H5DS dimension labels (PyTables crashes on them).
TEST_F(ResultFile, InputsSweepAndStringAttributes)
{
    const auto l = small_layout();
    const auto p = write_uninterrupted("inputs.h5", l);
    h5::file f = h5::open_file(p, false);
    const hid_t root = f.id();
    h5::dataset in = h5::open_dataset(root, "/samples");
    ASSERT_EQ(h5::dims(in.id()), std::vector<hsize_t>{l.n_samples});
    std::vector<sample_input_row> rows(l.n_samples);
    h5::compound_builder b(sizeof(sample_input_row));
    for (const auto& c : sample_input_columns())
        b.add(c.name, c.offset, c.type == column_def::kind::u64 ? H5T_NATIVE_UINT64 : H5T_NATIVE_DOUBLE,
              c.type == column_def::kind::u64 ? H5T_STD_U64LE : H5T_IEEE_F64LE);
    h5::read_all(in.id(), b.memory_type().id(), rows.data());
    for (std::uint64_t s = 0; s < l.n_samples; ++s) {
        ASSERT_EQ(rows[s].sample_index, s);
        EXPECT_EQ(rows[s].sweep_point, s % 6);
        EXPECT_EQ(rows[s].rho_m, synth(s, 0, 202));
        EXPECT_TRUE(std::isnan(rows[s].hp_m)) << "a column the chunk did not set keeps the NaN fill";
    }
    EXPECT_EQ(h5::read_attribute_string(root, "deputy_velocity"), "inertial");
    h5::group sweep = h5::open_group(root, "sweep");
    EXPECT_EQ(h5::read_attribute_strings(sweep.id(), "parameters"), (std::vector<std::string>{"e", "i_deg"}));
    h5::dataset pts = h5::open_dataset(root, "/sweep/points");
    EXPECT_EQ(h5::dims(pts.id()), (std::vector<hsize_t>{6, 2}));
    std::vector<std::uint64_t> coords(12);
    h5::read_all(pts.id(), H5T_NATIVE_UINT64, coords.data());
    EXPECT_EQ(coords, meta().sweep_points);
    h5::dataset ideg = h5::open_dataset(root, "/sweep/i_deg");
    EXPECT_EQ(h5::read_attribute_string(ideg.id(), "units"), "deg");
    // Variable-length UTF-8 string attributes, scalar and array.
    for (const char* name : {"status", "rules"}) {
        h5::attribute a(H5Aopen(root, name, H5P_DEFAULT));
        h5::datatype t(H5Aget_type(a.id()));
        EXPECT_GT(H5Tis_variable_str(t.id()), 0) << name;
        EXPECT_EQ(H5Tget_cset(t.id()), H5T_CSET_UTF8) << name;
    }
    // Dimension labels replaced by a components attribute.
    h5::dataset r = h5::open_dataset(root, "/trajectories/cw_no_drift/truth/r_DC_H");
    EXPECT_LE(H5DSget_label(r.id(), 2, nullptr, 0), 0);
    EXPECT_EQ(h5::read_attribute_strings(r.id(), "components").size(), 3U);
    h5::group truth_traj = h5::open_group(root, "/trajectories/cw_no_drift/truth");
    EXPECT_NE(h5::read_attribute_string(truth_traj.id(), "velocity").find("perturbing acceleration"),
              std::string::npos);
    // The study text is not ASCII here (it holds a Greek Delta Omega): stored as UTF-8, read back unchanged.
    EXPECT_EQ(h5::read_string_dataset(root, "/study/text"), meta().study_text);
}

// h5py + pandas read the file as documented (tests/py/check_result_file.py).
TEST_F(ResultFile, PythonH5pyAndPandasReadTheFile)
{
    std::string python;
    for (const char* candidate :
         {static_cast<const char*>(std::getenv("RELMC_PYTHON")), "/usr/bin/python3", "python3"}) {
        if (candidate == nullptr) continue;
        const std::string probe = std::string(candidate) + " -c 'import h5py, pandas' >/dev/null 2>&1";
        if (std::system(probe.c_str()) == 0) {
            python = candidate;
            break;
        }
    }
    if (python.empty()) GTEST_SKIP() << "no python3 with h5py and pandas";
    const auto l = small_layout();
    const auto p = write_uninterrupted("py.h5", l);
    const std::string cmd = python + " " RELMC_SOURCE_DIR "/tests/py/check_result_file.py " + p.string();
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// Each column is declared once (result_columns.hpp); the file's tables carry exactly the declared columns, in order,
// with the declared kinds and units. Read through the plain C API, not through the writer's own type builder.
TEST_F(ResultFile, EveryDeclaredColumnIsInTheFileWithItsUnits)
{
    result_layout l = small_layout();
    l.control_slots = 3;
    l.control_revolutions = 2;
    const auto p = file("columns.h5");
    {
        auto w = result_writer::create(p, l, meta());
        w.close();
    }
    h5::file f = h5::open_file(p, false);
    const std::vector<std::pair<std::string, std::span<const column_def>>> tables{
        {"/samples", sample_input_columns()},
        {"/results/j2_rule1/zhang_exact/samples", model_sample_columns()},
        {"/results/cw_no_drift/truth/samples", truth_sample_columns()},
        {"/control/j2_rule1/samples", control_sample_columns()},
        {"/control/cw_no_drift/maneuvers", control_maneuver_columns()},
    };
    for (const auto& [path, cols] : tables) {
        SCOPED_TRACE(path);
        h5::dataset ds = h5::open_dataset(f.id(), path);
        const hid_t type = H5Dget_type(ds.id());
        ASSERT_EQ(H5Tget_nmembers(type), static_cast<int>(cols.size()));
        const auto units = h5::read_attribute_strings(ds.id(), "units");
        ASSERT_EQ(units.size(), cols.size());
        for (std::size_t i = 0; i < cols.size(); ++i) {
            char* name = H5Tget_member_name(type, static_cast<unsigned>(i));
            EXPECT_STREQ(name, cols[i].name);
            H5free_memory(name);
            const hid_t mt = H5Tget_member_type(type, static_cast<unsigned>(i));
            const bool is_float = H5Tget_class(mt) == H5T_FLOAT;
            EXPECT_EQ(is_float, cols[i].type == column_def::kind::f64) << cols[i].name;
            EXPECT_EQ(H5Tget_size(mt), cols[i].type == column_def::kind::i32 ? 4U : 8U) << cols[i].name;
            H5Tclose(mt);
            EXPECT_EQ(units[i], cols[i].units) << cols[i].name;
            EXPECT_GT(std::strlen(cols[i].description), 0U) << cols[i].name;
        }
        H5Tclose(type);
    }
    // The column indices name the columns they index.
    EXPECT_STREQ(column(model_column::vel_err_rms).name, "vel_err_rms");
    EXPECT_STREQ(column(truth_column::max_separation_rate).name, "max_separation_rate");
    EXPECT_STREQ(column(control_column::dv_total).name, "dv_total");
    EXPECT_STREQ(column(maneuver_column::condition).name, "condition");
    EXPECT_STREQ(column(input_column::rho_m).name, "rho_m");
}

// Chunks filtered in the worker (filter_result_chunks, stored with H5Dwrite_chunk) give the file HDF5's own filters
// give: the same data and the same stored bytes of every chunk (H5Dread_chunk), which HDF5 reads and checksums as
// usual. small_layout's chunk 1 holds 50 of a 250-row trajectory chunk: that block goes through HDF5's filters.
TEST_F(ResultFile, ChunksFilteredInTheWorkerAreStoredAsHdf5StoresThem)
{
    const auto l = small_layout();
    const auto ref = write_uninterrupted("hdf5_filters.h5", l);
    const auto p = file("worker_filters.h5");
    std::size_t direct = 0;
    {
        writer_options o;
        o.checkpoint_interval_s = 0;
        auto w = result_writer::create(p, l, meta(), o);
        for (std::uint64_t c = 0; c < l.n_chunks(); ++c) {
            auto chunk = w.make_chunk(c);
            fill_chunk(l, chunk);
            filter_result_chunks(l, w.gzip_level(), chunk);
            for (const auto& block : chunk.stored_chunks()) direct += block.size();
            w.append(chunk);
        }
        w.finalize();
    }
    EXPECT_GT(direct, 4U * (1 + 2 * 4)); // every table chunk and chunk 0's trajectories went the direct way
    expect_same_data(ref, p);
    h5::file fa = h5::open_file(ref, false);
    h5::file fb = h5::open_file(p, false);
    std::size_t chunks = 0;
    for (const auto& o : h5::describe_objects(fa.id())) {
        if (o.is_group || o.dims.empty() || o.path.rfind("/checkpoint", 0) == 0) continue;
        h5::dataset a = h5::open_dataset(fa.id(), o.path);
        h5::dataset b = h5::open_dataset(fb.id(), o.path);
        const hid_t plist = H5Dget_create_plist(a.id());
        const bool chunked = H5Pget_layout(plist) == H5D_CHUNKED;
        H5Pclose(plist);
        if (!chunked) continue;
        const hid_t space = H5Dget_space(a.id());
        hsize_t n = 0;
        ASSERT_GE(H5Dget_num_chunks(a.id(), space, &n), 0) << o.path;
        for (hsize_t i = 0; i < n; ++i) {
            std::array<hsize_t, 3> off{};
            unsigned mask = 0;
            haddr_t addr = 0;
            hsize_t size_a = 0, size_b = 0;
            ASSERT_GE(H5Dget_chunk_info(a.id(), space, i, off.data(), &mask, &addr, &size_a), 0);
            ASSERT_GE(H5Dget_chunk_storage_size(b.id(), off.data(), &size_b), 0) << o.path;
            ASSERT_EQ(size_a, size_b) << o.path << " chunk " << i;
            std::vector<unsigned char> ba(size_a), bb(size_b);
            std::uint32_t ma = 0, mb = 0;
            ASSERT_GE(H5Dread_chunk(a.id(), H5P_DEFAULT, off.data(), &ma, ba.data()), 0);
            ASSERT_GE(H5Dread_chunk(b.id(), H5P_DEFAULT, off.data(), &mb, bb.data()), 0);
            EXPECT_EQ(ma, mb);
            EXPECT_TRUE(ba == bb) << o.path << " chunk " << i << " stored differently";
            ++chunks;
        }
        H5Sclose(space);
    }
    EXPECT_GT(chunks, direct);
}

// Kept samples anywhere in the run (the per-sweep-point selection, trajectory_selection.hpp): row j of every
// trajectory dataset is sample trajectory_samples[j], whatever order the chunks are written in; the reader gives the
// list and the HDF5 chunking back; every run chunk writes whole HDF5 chunks (a common count: 10 a chunk), or the
// chunking falls to one row (scattered counts 3, 2, 1, 1).
TEST_F(ResultFile, SelectedTrajectorySamplesAreStoredAtTheirRows)
{
    struct scenario {
        std::vector<std::uint64_t> kept;
        hsize_t hdf5_rows; // derived_trajectory_chunk_rows, by hand: gcd of the counts but the last
    };
    std::vector<std::uint64_t> common;
    for (std::uint64_t c = 0; c < 4; ++c)
        for (std::uint64_t k = 0; k < 10; ++k) common.push_back(c * 250 + 3 * k + 1);
    for (const scenario& sc : {scenario{{3, 17, 249, 250, 251, 600, 999}, 1}, scenario{common, 10}}) {
        result_layout l = small_layout();
        l.trajectory_samples = sc.kept;
        const auto p = file("selected_" + std::to_string(sc.hdf5_rows) + ".h5");
        {
            writer_options o;
            o.checkpoint_interval_s = 0;
            auto w = result_writer::create(p, l, meta(), o);
            for (const std::uint64_t c : {2U, 0U, 3U, 1U}) {
                auto chunk = w.make_chunk(c);
                fill_chunk(l, chunk);
                filter_result_chunks(l, w.gzip_level(), chunk); // the worker's way: whole HDF5 chunks direct
                w.append(chunk);
            }
            w.finalize();
        }
        const result_layout back = read_result_layout(p);
        EXPECT_EQ(back.trajectory_samples, sc.kept);
        EXPECT_EQ(back.trajectory_chunk, sc.hdf5_rows);
        h5::file f = h5::open_file(p, false);
        h5::dataset idx = h5::open_dataset(f.id(), "/trajectories/sample_index");
        std::vector<std::uint64_t> stored(h5::element_count(idx.id()));
        h5::read_all(idx.id(), H5T_NATIVE_UINT64, stored.data());
        EXPECT_EQ(stored, sc.kept);
        const std::size_t T = l.time.size();
        h5::dataset r = h5::open_dataset(f.id(), "/trajectories/j2_rule1/zhang_exact/r_DC_H");
        ASSERT_EQ(h5::dims(r.id()), (std::vector<hsize_t>{sc.kept.size(), T, 3}));
        std::vector<double> all(sc.kept.size() * T * 3);
        h5::read_all(r.id(), H5T_NATIVE_DOUBLE, all.data());
        for (std::size_t j = 0; j < sc.kept.size(); ++j)
            for (std::size_t q = 0; q < 3 * T; ++q)
                ASSERT_EQ(all[j * 3 * T + q], synth(sc.kept[j], 1, 200 + 3, q)) << "row " << j << " element " << q;
        for (std::uint64_t c = 0; c < l.n_chunks(); ++c) { // and read back through the chunk model
            const chunk_data cd = read_result_chunk(f, back, c);
            for (std::size_t j = 0; j < cd.trajectory_count(); ++j)
                EXPECT_EQ(cd.trajectory_r(0, 0, j)[5], synth(cd.trajectory_sample(j), 0, 200, 5));
        }
    }
}

} // namespace
