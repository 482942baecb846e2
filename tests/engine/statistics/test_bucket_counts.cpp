// bucket_counts: 1-byte counts that widen to 2, 4 and 8 bytes when a count passes 2^8 - 1, 2^16 - 1, 2^32 - 1.
// Reference: plain uint64 arithmetic on the same operations (a std::vector<std::uint64_t> model kept beside it).
#include "relmc/engine/statistics/bucket_counts.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace {

using relmc::bucket_counts;

void expect_equal(const bucket_counts& c, const std::vector<std::uint64_t>& model)
{
    ASSERT_EQ(c.size(), model.size());
    for (std::size_t i = 0; i < model.size(); ++i) EXPECT_EQ(c[i], model[i]) << "count " << i;
}

TEST(BucketCounts, WidensAtEachWordBoundary)
{
    bucket_counts c;
    c.assign_zeros(3);
    std::vector<std::uint64_t> model(3, 0);
    EXPECT_EQ(c.word_bytes(), 1U);
    c.add(0, 255), model[0] += 255; // the largest 1-byte count
    EXPECT_EQ(c.word_bytes(), 1U);
    c.add(0, 1), model[0] += 1; // 256: 2 bytes, the other counts kept
    c.add(2, 17), model[2] += 17;
    EXPECT_EQ(c.word_bytes(), 2U);
    expect_equal(c, model);
    c.add(1, 0xffff), model[1] += 0xffff;
    EXPECT_EQ(c.word_bytes(), 2U);
    c.add(1, 1), model[1] += 1;
    EXPECT_EQ(c.word_bytes(), 4U);
    expect_equal(c, model);
    c.add(2, 1ULL << 50), model[2] += 1ULL << 50; // straight from 4 to 8 bytes
    EXPECT_EQ(c.word_bytes(), 8U);
    expect_equal(c, model);
}

TEST(BucketCounts, AddsAndWidensPastThirtyTwoBits)
{
    bucket_counts c;
    c.assign_zeros(5);
    std::vector<std::uint64_t> model(5, 0);
    c.add(1, 7), model[1] += 7;
    c.add(3, 0xffffffffULL), model[3] += 0xffffffffULL; // the largest narrow count: still narrow
    expect_equal(c, model);
    c.add(3, 1), model[3] += 1; // 2^32: the storage widens, every other count is kept
    c.add(4, 3ULL << 40), model[4] += 3ULL << 40;
    expect_equal(c, model);
    EXPECT_EQ(c[3], std::uint64_t{1} << 32);
}

TEST(BucketCounts, WindowShiftsAndPadsWithZeros)
{
    for (std::uint64_t big : {std::uint64_t{9}, std::uint64_t{300}, std::uint64_t{70000}, std::uint64_t{1} << 35}) {
        bucket_counts c;
        c.assign_zeros(4);
        std::vector<std::uint64_t> model{1, 2, big, 4};
        for (std::size_t i = 0; i < 4; ++i) c.add(i, model[i]);
        // Grow at the low end by 2: counts move up by 2.
        expect_equal(c.window(-2, 7), {0, 0, 1, 2, big, 4, 0});
        // Drop the first 2 counts.
        expect_equal(c.window(2, 2), {big, 4});
        // A window entirely past the end is all zeros.
        expect_equal(c.window(4, 1), {0});
    }
}

TEST(BucketCounts, AssignFromWideValues)
{
    const std::vector<std::uint64_t> v{0, 5, std::uint64_t{1} << 33, 0xffffffffULL};
    bucket_counts c;
    c.assign(v);
    expect_equal(c, v);
    c.assign_zeros(2);
    expect_equal(c, {0, 0});
}

} // namespace
