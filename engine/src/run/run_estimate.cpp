// Resource estimate of a study run; see run_estimate.hpp.
#include "relmc/engine/run/run_estimate.hpp"
#include "relmc/engine/run/runner.hpp"

#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/results/output_file.hpp"
#include "relmc/engine/run/result_sink.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <algorithm>
#include <fstream>
#include <string>

namespace relmc {

namespace {

// [bytes] MemAvailable from /proc/meminfo, lowered to the cgroup v2 memory limit when there is one.
std::uint64_t available_memory() noexcept
{
    std::uint64_t avail = 0;
    {
        std::ifstream in("/proc/meminfo");
        std::string key;
        std::uint64_t kb = 0;
        std::string unit;
        while (in >> key >> kb >> unit)
            if (key == "MemAvailable:") {
                avail = kb * 1024;
                break;
            }
    }
    std::ifstream cg("/sys/fs/cgroup/memory.max");
    std::string limit;
    if (cg >> limit && limit != "max") {
        std::uint64_t l = 0;
        try {
            l = std::stoull(limit);
        } catch (...) { // NOLINT(bugprone-empty-catch): no usable limit
        }
        if (l > 0) avail = avail == 0 ? l : std::min(avail, l);
    }
    return avail;
}

double mb(std::uint64_t b)
{
    return static_cast<double>(b) / 1e6;
}

// a * b saturating at UINT64_MAX (sample counts up to 2^48 times row sizes).
std::uint64_t sat_mul(std::uint64_t a, std::uint64_t b) noexcept
{
    std::uint64_t r = 0;
    return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}

} // namespace

run_estimate estimate_run(const study& st, int threads, std::uint64_t chunk_samples,
                          const std::filesystem::path& output)
{
    const std::uint64_t W = static_cast<std::uint64_t>(threads > 0 ? threads : omp_get_max_threads());
    const std::uint64_t R = st.rules.size();
    const std::uint64_t M = st.models.size();
    const std::uint64_t T = grid_points(st);
    const std::uint64_t C =
        std::min<std::uint64_t>(rounded_chunk_samples(chunk_samples), std::max<std::uint64_t>(st.total_samples, 1));
    // The kept samples' chunks: K the most any one holds, traj_held how many hold some.
    std::uint64_t K = 0, traj_held = 0;
    const std::vector<std::uint64_t>& kept = st.output.trajectory_samples();
    for (std::size_t j = 0, run = 0; j < kept.size(); ++j) {
        const std::uint64_t c = kept[j] / C;
        run = j > 0 && kept[j - 1] / C == c ? run + 1 : 1;
        traj_held += run == 1 ? 1 : 0;
        K = std::max<std::uint64_t>(K, run);
    }
    const std::uint64_t accumulators = R * M * T;
    // The merged statistics hold one accumulator per sweep point G, a chunk's those of the sweep points it touches.
    const std::uint64_t G = std::max<std::uint64_t>(1, st.sweep_points);
    const std::uint64_t per_point = std::max<std::uint64_t>(1, st.total_samples / G);
    const bool aligned = per_point % C == 0 || C % per_point == 0; // chunks never straddle a sweep point's edge
    const std::uint64_t chunk_groups = std::min<std::uint64_t>(G, (C + per_point - 1) / per_point + (aligned ? 0 : 1));
    run_estimate e;
    e.memory_bytes = (G + 2 * W * chunk_groups) * accumulators * time_point_bytes; // merged + chunks in flight
    e.memory_bytes += accumulators * 16 * sizeof(std::uint64_t);                   // checkpoint read back on --resume
    e.memory_bytes += 2 * W * C * R * (M + 1) * 200;
    // Chunks holding trajectories in flight at once (each thread's), plus the file's copy of one.
    const std::uint64_t traj_chunks = std::min<std::uint64_t>(W, traj_held);
    e.memory_bytes += (traj_chunks + (traj_chunks > 0 ? 1 : 0)) * K * R * (M + 2) * T * 7 * sizeof(double);
    e.memory_bytes += W * (M + 2) * 6 * truth_batch_lanes * T * sizeof(double);
    e.memory_bytes += std::uint64_t{64} << 20; // program, HDF5 caches, deflate state

    // The file: a fixed part (skeleton, error-vs-time tables) plus rows per chunk plus trajectories, each from
    // result_file.hpp's estimate on a one-chunk layout; sample-proportional terms saturate instead of overflowing.
    result_layout l = study_result_layout(st, chunk_samples);
    const std::uint64_t n = l.n_samples;
    const std::uint64_t n_traj = l.n_trajectories();
    l.n_samples = 0;
    l.trajectory_samples.clear();
    const std::uint64_t fixed = estimate_file_bytes(l);
    l.n_samples = C;
    const std::uint64_t one_chunk = estimate_file_bytes(l) - fixed;
    l.trajectory_samples = {0};
    const std::uint64_t one_trajectory = estimate_file_bytes(l) - fixed - one_chunk;
    const std::uint64_t chunks = (n + C - 1) / C;
    e.file_bytes = fixed + sat_mul(chunks, one_chunk);
    e.file_bytes += std::min(UINT64_MAX - e.file_bytes, sat_mul(n_traj, one_trajectory));

    e.memory_available = available_memory();
    e.disk_available = available_bytes(output);
    return e;
}

std::string describe(const run_estimate& e)
{
    return fmt::format("estimated peak memory {:.0f} MB ({:.0f} MB available), output up to {:.0f} MB ({:.0f} MB free)",
                       mb(e.memory_bytes), mb(e.memory_available), mb(e.file_bytes), mb(e.disk_available));
}

std::string refusal(const run_estimate& e, const study& st, std::uint64_t existing_file_bytes)
{
    const std::string time_keys = st.time.explicit_times ? std::string("the number of [time] t_s")
                                                         : std::string("[time] points_per_orbit or orbits");
    // A fifth of the available memory stays for the page cache, the other processes and the estimate's error.
    if (e.memory_available > 0 && e.memory_bytes > e.memory_available / 5 * 4)
        return fmt::format(
            "the run needs about {:.0f} MB of memory, {:.0f} MB are available: reduce {}{}, or --threads",
            mb(e.memory_bytes), mb(e.memory_available), time_keys,
            st.output.per_sweep_point > 0 ? ", [output] trajectories" : "");
    const std::uint64_t still = e.file_bytes > existing_file_bytes ? e.file_bytes - existing_file_bytes : 0;
    if (e.disk_available > 0 && still > e.disk_available)
        return fmt::format("the result file needs up to {:.0f} MB, {:.0f} MB are free on its file system: reduce "
                           "[study] samples (or the sweep){}, or write it elsewhere (--output)",
                           mb(still), mb(e.disk_available),
                           st.output.per_sweep_point > 0 ? ", [output] trajectories" : "");
    return {};
}

} // namespace relmc
