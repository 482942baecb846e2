// Up-front estimate of what a run of a study needs: peak memory and output size, compared with what the machine
// has, so that `relmc validate` and `relmc run` can refuse a study that cannot finish before doing any work.
//
// Memory model (bytes), with R rules, M models, T grid points, C samples a chunk, W threads, K trajectories:
//  - error-vs-time statistics: one accumulator per (rule, model, grid point, sweep point) merged in the result
//    writer, plus one per sweep point a chunk touches (g <= G) for each chunk in flight (each thread's chunk, moved
//    into the file's chunk): (G + 2 W g) R M T a, with a the size of an accumulator (statistics.hpp: about 120
//    buckets of 1-2 bytes per decade its values span plus ~330 bytes; `time_point_bytes` is the measured typical
//    size: 445 bytes of heap a merged one in the default study at 5001 points), and the checkpoint state read
//    back by --resume (the writer streams it);
//  - per-sample rows of the chunks in flight: 2 W C R (M + 1) 200;
//  - trajectories of the chunks that hold them: (w + 1) K R (M + 2) T 7 8 with w = min(W, chunks holding
//    trajectories) (each thread's evaluated states and the file's copy of one chunk), K the most kept samples
//    (study output.trajectory_samples) one chunk holds;
//  - the truth integrator and model batches: W (M + 2) 6 L T 8 (L = truth_batch_lanes), plus a fixed base.
// The output size is result_file.hpp's estimate_file_bytes (uncompressed, an upper bound).
#pragma once

#include "relmc/engine/study/study.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace relmc {

inline constexpr std::uint64_t time_point_bytes = 640; //!< [bytes] typical per-time accumulator (measured)

struct run_estimate {
    std::uint64_t memory_bytes = 0;     //!< [bytes] estimated peak resident memory of the run
    std::uint64_t file_bytes = 0;       //!< [bytes] estimated size of the complete result file (upper bound)
    std::uint64_t memory_available = 0; //!< [bytes] MemAvailable of the machine (or the cgroup limit), 0 unknown
    std::uint64_t disk_available = 0;   //!< [bytes] free space in the output's directory, 0 unknown
};

// Estimate a run of `st` on `threads` threads (<= 0: all cores) in chunks of `chunk_samples`, writing `output`.
[[nodiscard]] run_estimate estimate_run(const study& st, int threads, std::uint64_t chunk_samples,
                                        const std::filesystem::path& output);

// One line "estimated peak memory ... MB of ... MB available, output up to ... MB of ... MB free".
[[nodiscard]] std::string describe(const run_estimate& e);

// Empty when the run fits (memory within 80 % of what is available, output within the free space); otherwise
// one line saying what exceeds what and which study keys to change.
// `existing_file_bytes`: the size of the file a resumed run continues (it already holds part of the output).
[[nodiscard]] std::string refusal(const run_estimate& e, const study& st, std::uint64_t existing_file_bytes = 0);

} // namespace relmc
