// The HDF5 result file as the run loop's chunk sink: converts each evaluated chunk (evaluate.hpp) into the
// result file's rows (result_file.hpp) and hands them to the writer; on resume reports the chunks already on disk.
#pragma once

#include "relmc/engine/results/result_file.hpp"
#include "relmc/engine/run/runner.hpp"

#include <filesystem>
#include <map>
#include <mutex>

namespace relmc {

// The file layout a study produces (rules x models, time grid, chunking, trajectories).
[[nodiscard]] result_layout study_result_layout(const study& st, std::uint64_t chunk_samples);
[[nodiscard]] result_metadata study_result_metadata(const study& st);

// A computed chunk as the file's rows and statistics (what result_sink::prepare_chunk does; also on the MPI ranks
// that compute chunks for a writer rank), with the statistics of its rows (chunk_data::summarize_rows). Moves the
// chunk's error-vs-time statistics and trajectories out of `chunk`.
[[nodiscard]] chunk_data to_chunk_data(const study& st, const result_layout& layout, std::uint64_t chunk_index,
                                       chunk_result& chunk);

class result_sink final : public chunk_sink {
  public:
    // Create `path` (refusing an existing file unless force) or, with resume, reopen it; a resumed file must
    // hold the same study text and layout (result_file_error otherwise). `threads`: the run's, which also compress
    // the checkpoints (writer_options::threads). `shard`: the part a new file is (stamped at creation).
    result_sink(const study& st, const std::filesystem::path& path, std::uint64_t chunk_samples, bool force,
                bool resume, int threads = 1, const shard_spec& shard = {});

    [[nodiscard]] std::vector<bool> completed_chunks(std::uint64_t n_chunks) override;
    // Converts the chunk into the file's rows and statistics (thread-safe; kept until write_chunk takes it).
    void prepare_chunk(std::uint64_t chunk_index, chunk_result& chunk) override;
    // Appends the prepared chunk (prepares it first if prepare_chunk was not called).
    void write_chunk(std::uint64_t chunk_index, chunk_result& chunk) override;
    // Appends a chunk converted elsewhere (to_chunk_data on another MPI rank).
    void write_converted(const chunk_data& chunk);
    void finish(bool complete) override;
    [[nodiscard]] result_statistics statistics() const override { return writer_.statistics(); }

    [[nodiscard]] const result_writer& writer() const noexcept { return writer_; }

  private:
    [[nodiscard]] chunk_data convert(std::uint64_t chunk_index, chunk_result& chunk) const;

    const study& st_;
    result_writer writer_;
    std::mutex prepared_mutex_;
    std::map<std::uint64_t, chunk_data> prepared_; //!< chunks converted by prepare_chunk, not yet written
};

} // namespace relmc
