// Tests of relmc/engine/results/shard.hpp: the --shard K/N parser (the CLI's refusals, tests/mpi/mpi_shards_merge.sh,
// rest on it) and the round-robin ownership of chunks.
#include "relmc/engine/results/shard.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace {

using namespace relmc;

TEST(shard, parses_k_of_n_and_owns_chunks_round_robin)
{
    const shard_spec s = parse_shard_spec("2/5");
    EXPECT_EQ(s.index, 2U);
    EXPECT_EQ(s.count, 5U);
    EXPECT_EQ(to_string(s), "2/5");
    for (std::uint64_t j = 0; j < 20; ++j) EXPECT_EQ(s.owns(j), j % 5 == 2) << j;
    EXPECT_TRUE(parse_shard_spec("0/1").whole());
    for (const char* bad : {"5/5", "-1/5", "1", "1/0", "a/2", "1/2/3", " 1/2", "1/2 ", "", "/", "1/1000001"})
        EXPECT_THROW((void)parse_shard_spec(bad), std::invalid_argument) << bad;
}

} // namespace
