// One computed chunk as a flat message: its file rows and statistics (chunk_data) and what it adds to the run
// report (chunk_summary), so that a rank that computed it can hand it to the rank that writes the file (MPI runs,
// engine/mpi/include/relmc/mpi/mpi_runner.hpp). The message is 64-bit words: rows as their bytes (the same program on
// every rank, so the same struct layout), accumulators in their canonical serialization (statistics.hpp), and the HDF5
// chunks the sending rank already filtered (filter_result_chunks, result_file.hpp), so the writer rank appends exactly
// what a one-process run would have appended, and stores compressed chunks without compressing them itself.
#pragma once

#include "relmc/engine/results/result_file.hpp"
#include "relmc/engine/run/runner.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace relmc {

struct wire_chunk {
    chunk_data data;
    chunk_summary summary;
};

[[nodiscard]] std::vector<std::uint64_t> pack_chunk(const chunk_data& data, const chunk_summary& summary);
// Rebuilds the chunk for `layout` (the writer's). Throws std::invalid_argument for a message that does not fit it.
[[nodiscard]] wire_chunk unpack_chunk(std::span<const std::uint64_t> message, const result_layout& layout);

} // namespace relmc
