// Shards of a study for schedulers without MPI (job arrays): `relmc run STUDY --shard K/N` computes the chunks
// j with j mod N == K (chunk j = samples [j C, min((j + 1) C, N_samples)), runner.hpp), into a part file that is a
// result file holding only those chunks; `relmc merge` (result_merge.hpp) joins the N parts into the file one
// process writes. Round-robin over chunks, not contiguous blocks: samples of a sweep are ordered by sweep point, so
// neighbouring chunks cost alike, and round-robin gives every shard the same mix of cheap and expensive ones.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace relmc {

struct shard_spec {
    std::uint64_t index = 0; //!< [-] K, 0 <= K < N
    std::uint64_t count = 1; //!< [-] N >= 1; 1: the whole study

    [[nodiscard]] bool owns(std::uint64_t chunk) const noexcept { return chunk % count == index; }
    [[nodiscard]] bool whole() const noexcept { return count == 1; }
    bool operator==(const shard_spec&) const = default;
};

// Parses "K/N" (decimal, 0 <= K < N <= 1e6). Throws std::invalid_argument with a one-line message naming the text.
[[nodiscard]] shard_spec parse_shard_spec(std::string_view text);
[[nodiscard]] std::string to_string(const shard_spec& s);

// The shard of a part file (root attributes shard_index, shard_count, written when the part is created:
// writer_options::shard); nullopt for a file written without --shard.
[[nodiscard]] std::optional<shard_spec> read_shard_attributes(const std::filesystem::path& file);

} // namespace relmc
