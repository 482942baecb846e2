// `relmc merge part_*.h5 --output study.h5`: joins the part files of a sharded study (shard.hpp) into the file one
// process writes for the whole study, with the same bits in every dataset and in the checkpoint.
//
// Parts are refused, with one line naming the file, when they are not parts (written without --shard), come from
// another study, another relmc version, commit or build (version.hpp engine_build: compiler, flags, RELMC_ARCH,
// sanitizer, integrator tables) than each other or than this program, another layout or shard
// count, when a shard is missing or given twice, when a part does not hold exactly its shard's chunks (an
// interrupted part: finish it with --resume), or when a part is damaged (checksums, verify_result_file).
//
// How. Chunk j's rows and trajectories are read from part j mod N and appended (result_writer::append) in any order;
// the error-vs-time statistics of a part's chunks exist only merged, in its checkpoint: they go with the first
// chunk appended from that part (the others carry empty ones). The merge is exact (statistics.hpp), so the joined
// statistics are those of a one-process run; the summaries are computed at finalize from the rows, as always.
#pragma once

#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>

namespace relmc {

// Thrown for parts that cannot be merged (exit code 2 in the CLI).
class merge_error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct merge_report {
    std::uint64_t parts = 0, chunks = 0, samples = 0;
};

// Writes `output` (refusing an existing file unless force) from every part. The caller holds the output's lock.
// `other_build`: accept parts of another build of the same version and commit (their bits may differ from this
// build's: the joined file then matches no single build's run).
merge_report merge_result_parts(std::span<const std::filesystem::path> parts, const std::filesystem::path& output,
                                bool force, bool other_build = false);

// "" when `file` was written by this program (engine version, commit and build alike), else one line saying by
// what ("written by relmc 0.3.0 (abc) built <...>; this is relmc 0.3.0 (abc) built <...>"). A file from before
// the build was recorded counts as another build. Throws h5::error for a file HDF5 cannot open.
[[nodiscard]] std::string other_build(const std::filesystem::path& file);

} // namespace relmc
