#include "relmc/engine/results/shard.hpp"

#include "relmc/engine/results/hdf5_file.hpp"

#include <fmt/core.h>

#include <charconv>
#include <stdexcept>

namespace relmc {

namespace {

constexpr std::uint64_t max_shards = 1'000'000;

bool parse_u64(std::string_view s, std::uint64_t& v)
{
    if (s.empty()) return false;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc{} && end == s.data() + s.size();
}

} // namespace

shard_spec parse_shard_spec(std::string_view text)
{
    const auto slash = text.find('/');
    shard_spec s;
    if (slash == std::string_view::npos || !parse_u64(text.substr(0, slash), s.index) ||
        !parse_u64(text.substr(slash + 1), s.count))
        throw std::invalid_argument(
            fmt::format("--shard {}: expected K/N with whole numbers 0 <= K < N, e.g. 0/8", text));
    if (s.count == 0 || s.count > max_shards)
        throw std::invalid_argument(fmt::format("--shard {}: N = {} outside 1..{}", text, s.count, max_shards));
    if (s.index >= s.count)
        throw std::invalid_argument(fmt::format("--shard {}: K = {} must be below N = {} (shards are numbered 0..N-1)",
                                                text, s.index, s.count));
    return s;
}

std::string to_string(const shard_spec& s)
{
    return fmt::format("{}/{}", s.index, s.count);
}

std::optional<shard_spec> read_shard_attributes(const std::filesystem::path& file)
{
    h5::file f = h5::open_file_unlocked(file);
    if (!h5::has_attribute(f.id(), "shard_count")) return std::nullopt;
    return shard_spec{h5::read_attribute_u64(f.id(), "shard_index"), h5::read_attribute_u64(f.id(), "shard_count")};
}

} // namespace relmc
