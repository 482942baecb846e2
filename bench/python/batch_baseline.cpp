// The C++ batch path that relmc.propagate is measured against (bench/python/bench_python.py): n lanes read from raw
// float64 files, propagated by one model's multi-time batch kernel (predict_batch_times, blocks of 1024 lanes, into a
// buffer of each thread's, then copied block by block) or by the truth (truth_propagator, batches of
// truth_batch_lanes, its rel_H copied) over OpenMP threads, into one structure-of-arrays output allocated in the timed
// region as NumPy's is (2 MB aligned and madvise(MADV_HUGEPAGE), as NumPy does for large arrays on Linux: with 4 kB
// pages the first touch of 480 MB alone cost more than the kernels). No initialization, validation or layout change:
// the kernels and one copy of their output.
// (Writing the kernels' output straight into the fresh array is 4x slower: each 16-lane block touches 600 scattered
// pieces of fresh pages.)
//   python_batch_baseline MODEL CHIEF.f64 REL.f64 TIMES.f64 THREADS REPEATS
// CHIEF: n x 6 osculating elements (a [m], e, i, raan, argp, f [rad]); REL: n x 6 LVLH states (under two-body
// forces the rotating and osculating conventions coincide: the models' and the truth's input); TIMES: m [s].
// Prints one line of JSON: {"model", "n", "m", "threads", "seconds": [..], "cpu_seconds": [..], "sys_seconds": [..]}
// (wall, process CPU and its system part for each repeat: on a loaded machine the CPU time is the steadier measure).
#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/forces/force_registry.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <sys/mman.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

std::vector<double> read_f64(const std::string& path)
{
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw std::runtime_error("cannot read " + path);
    const auto bytes = static_cast<std::size_t>(in.tellg());
    std::vector<double> v(bytes / sizeof(double));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
    return v;
}

// Blocks of `lanes` lanes in structure-of-arrays form (component j of lane q at j * nb + q), built before timing.
struct block {
    std::vector<double> el, rel;
    std::size_t nb = 0;
};
std::vector<block> blocks_of(const std::vector<double>& chief, const std::vector<double>& rel, std::size_t lanes)
{
    const std::size_t n = rel.size() / 6;
    std::vector<block> bs;
    for (std::size_t i0 = 0; i0 < n; i0 += lanes) {
        block b;
        b.nb = std::min(lanes, n - i0);
        b.el.resize(6 * b.nb);
        b.rel.resize(6 * b.nb);
        for (std::size_t q = 0; q < b.nb; ++q)
            for (std::size_t j = 0; j < 6; ++j) {
                b.el[j * b.nb + q] = chief[6 * (i0 + q) + j];
                b.rel[j * b.nb + q] = rel[6 * (i0 + q) + j];
            }
        bs.push_back(std::move(b));
    }
    return bs;
}

} // namespace

int main(int argc, char** argv)
{
    using namespace relmc;
    if (argc != 7) {
        fmt::print(stderr, "usage: python_batch_baseline MODEL CHIEF.f64 REL.f64 TIMES.f64 THREADS REPEATS\n");
        return 2;
    }
    const std::string model_name = argv[1];
    const std::vector<double> chief = read_f64(argv[2]), rel = read_f64(argv[3]), t = read_f64(argv[4]);
    const int threads = std::stoi(argv[5]), repeats = std::stoi(argv[6]);
    const std::size_t n = rel.size() / 6, m = t.size();
    const constants c = *constants_preset("egm2008");
    const bool truth = model_name == "truth";
    const auto model = model_from_name(model_name);
    if (!truth && !model) throw std::runtime_error("unknown model " + model_name);
    const std::size_t lanes = truth ? truth_batch_lanes : 1024;
    const std::vector<block> bs = blocks_of(chief, rel, lanes);
    force_model fm;
    switch_off_all_forces(fm);
    fm.two_body = true;
    fm.j2 = true;
    fm = configure_forces(fm, {}).model; // as relmc.propagate's forces=["two_body", "j2"]
    const truth_options topt = truth_options_for(default_truth_accuracy);
    auto cpu_now = [] {
        timespec ts{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
        return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    };
    auto sys_now = [] {
        rusage u{};
        getrusage(RUSAGE_SELF, &u);
        return static_cast<double>(u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_stime.tv_usec);
    };
    std::vector<double> seconds, cpu_seconds, sys_seconds;
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_now(), s0 = sys_now();
        const std::size_t bytes =
            (6 * n * m * sizeof(double) + (std::size_t{2} << 20) - 1) / (std::size_t{2} << 20) * (std::size_t{2} << 20);
        const std::unique_ptr<double, decltype(&std::free)> out(
            static_cast<double*>(std::aligned_alloc(std::size_t{2} << 20, bytes)),
            &std::free); // uninitialized, as numpy.empty
        madvise(out.get(), bytes, MADV_HUGEPAGE);
        const auto nblocks = static_cast<std::int64_t>(bs.size());
#pragma omp parallel num_threads(threads) default(none) shared(bs, nblocks, out, t, m, model, truth, c, fm, topt, lanes)
        {
            std::unique_ptr<truth_propagator> prop;
            truth_batch_result tr;
            std::vector<double> buf(truth ? 0 : 6 * m * lanes);
            if (truth) prop = std::make_unique<truth_propagator>(c, fm, topt);
#pragma omp for schedule(dynamic, 1)
            for (std::int64_t b = 0; b < nblocks; ++b) {
                const block& x = bs[static_cast<std::size_t>(b)];
                double* o = out.get() + 6 * m * lanes * static_cast<std::size_t>(b);
                if (truth) {
                    prop->propagate({x.el, x.nb}, {x.rel, x.nb}, t, tr, truth_mode::batch);
                    std::copy(tr.rel_H.begin(), tr.rel_H.end(), o);
                } else {
                    predict_batch_times(**model, c, {x.el, x.nb}, {x.rel, x.nb}, t, buf);
                    std::copy(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(6 * m * x.nb), o);
                }
            }
        }
        seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        cpu_seconds.push_back(cpu_now() - c0);
        sys_seconds.push_back(sys_now() - s0);
    }
    auto list = [](const std::vector<double>& v) {
        std::string s;
        for (double x : v) s += fmt::format("{}{}", s.empty() ? "" : ", ", x);
        return s;
    };
    fmt::print("{{\"model\": \"{}\", \"n\": {}, \"m\": {}, \"threads\": {}, \"seconds\": [{}], \"cpu_seconds\": [{}], "
               "\"sys_seconds\": [{}]}}\n",
               model_name, n, m, threads, list(seconds), list(cpu_seconds), list(sys_seconds));
    return 0;
}
