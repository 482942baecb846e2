// Tests of relmc/engine/run/chunk_wire.hpp: a chunk packed on one MPI rank and unpacked on the writer rank is the same
// chunk (every row byte, trajectory, control row and accumulator state, and the HDF5 chunks the sending rank
// filtered), and a message that does not fit the writer's layout is refused instead of being written.
#include "relmc/engine/run/chunk_wire.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace {

using namespace relmc;

result_layout wire_layout()
{
    result_layout l;
    l.rules = {"cw_no_drift", "j2_rule1"};
    l.models = {"cw", "yamanaka_ankersen"};
    for (int k = 0; k < 12; ++k) l.time.push_back(100.0 * k);
    l.n_samples = 100;
    l.chunk_size = 32;
    for (std::uint64_t i = 0; i < 40; ++i) l.trajectory_samples.push_back(i); // chunk 1 holds samples 32..39
    l.control_slots = 3;                                                      // control tables present
    l.control_revolutions = 4;
    return l;
}

// Every element of the chunk set from (index, position): a packing that drops or shifts anything shows.
void fill(chunk_data& c, const result_layout& l)
{
    double v = 1.0 + static_cast<double>(c.index());
    auto next = [&] { return v *= 1.000123; };
    for (auto& row : c.input_rows()) row.a_m = next(), row.vz_w = next();
    for (std::size_t r = 0; r < l.rules.size(); ++r) {
        for (auto& row : c.truth_rows(r)) row.status = 1, row.max_separation_rate = next();
        for (std::size_t m = 0; m < l.models.size(); ++m) {
            for (auto& row : c.model_rows(r, m)) row.status = 0, row.vel_err_norm_final = next();
            std::vector<double> series(l.time.size());
            for (double& x : series) x = next();
            c.time_stats(r, m, 0).add_series(series);
        }
        for (auto& row : c.control_rows(r)) row.dv_total = next();
        for (auto& row : c.maneuver_rows(r)) row.condition = next();
        for (std::size_t j = 0; j < c.trajectory_count(); ++j) {
            for (double& x : c.trajectory_t(r, j)) x = next();
            for (std::size_t s = 0; s <= l.models.size(); ++s)
                for (double& x : c.trajectory_v(r, s, j)) x = next();
            for (double& x : c.revolution_averages(r, j)) x = next();
        }
    }
}

chunk_summary summary_for()
{
    chunk_summary s;
    s.count = 32;
    s.work.rhs_evals = 123456;
    return s;
}

template <class T> bool same_bytes(std::span<const T> a, std::span<const T> b)
{
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

std::vector<std::uint64_t> state(const time_series_accumulator& a)
{
    std::vector<std::uint64_t> w;
    a.serialize(w);
    return w;
}

TEST(chunk_wire, round_trip_keeps_every_byte)
{
    const result_layout l = wire_layout();
    chunk_data c(l, 1);
    fill(c, l);
    c.summarize_rows();
    ASSERT_EQ(c.trajectory_count(), 8U);
    const chunk_summary s = summary_for();
    const wire_chunk back = unpack_chunk(pack_chunk(c, s), l);
    const chunk_data& d = back.data;
    EXPECT_EQ(d.index(), 1U);
    // Row structs hold padding: compare the columns' bytes through the same span types the writer uses.
    EXPECT_TRUE(same_bytes(std::span<const sample_input_row>(c.input_rows()), d.input_rows()));
    for (std::size_t r = 0; r < l.rules.size(); ++r) {
        for (std::size_t i = 0; i < c.size(); ++i) {
            EXPECT_EQ(c.truth_rows(r)[i].max_separation_rate, d.truth_rows(r)[i].max_separation_rate);
            EXPECT_EQ(c.control_rows(r)[i].dv_total, d.control_rows(r)[i].dv_total);
        }
        EXPECT_TRUE(same_bytes(std::span<const control_maneuver_row>(c.maneuver_rows(r)), d.maneuver_rows(r)));
        for (std::size_t m = 0; m < l.models.size(); ++m) {
            for (std::size_t i = 0; i < c.size(); ++i)
                EXPECT_EQ(c.model_rows(r, m)[i].vel_err_norm_final, d.model_rows(r, m)[i].vel_err_norm_final);
            EXPECT_EQ(state(c.time_stats(r, m, 0)), state(d.time_stats(r, m, 0)));
        }
        for (std::size_t j = 0; j < c.trajectory_count(); ++j) {
            EXPECT_TRUE(same_bytes(std::span<const double>(c.trajectory_t(r, j)), d.trajectory_t(r, j)));
            EXPECT_TRUE(same_bytes(std::span<const double>(c.trajectory_v(r, 2, j)), d.trajectory_v(r, 2, j)));
            EXPECT_TRUE(same_bytes(std::span<const double>(c.revolution_averages(r, j)), d.revolution_averages(r, j)));
        }
    }
    const chunk_summary& t = back.summary;
    EXPECT_EQ(t.count, 32U);
    // The rows' statistics travel as the compute rank made them; the truth rows have status 1 (all excluded).
    ASSERT_TRUE(d.summarized());
    EXPECT_TRUE(d.statistics() == c.statistics());
    EXPECT_TRUE(d.statistics() == d.rows_statistics());
    EXPECT_EQ(d.statistics().of_model(1, 0)[model_column::vel_err_norm_final].count(), c.size());
    EXPECT_EQ(d.statistics().truth[0].excluded(), c.size());
    EXPECT_EQ(t.work.rhs_evals, 123456);
}

TEST(chunk_wire, refuses_messages_that_do_not_fit)
{
    const result_layout l = wire_layout();
    chunk_data c(l, 3); // the short last chunk: 4 samples
    fill(c, l);
    const std::vector<std::uint64_t> msg = pack_chunk(c, summary_for());
    EXPECT_NO_THROW((void)unpack_chunk(msg, l));
    std::vector<std::uint64_t> cut(msg.begin(), msg.end() - 1);
    EXPECT_THROW((void)unpack_chunk(cut, l), std::invalid_argument);
    std::vector<std::uint64_t> longer = msg;
    longer.push_back(0);
    EXPECT_THROW((void)unpack_chunk(longer, l), std::invalid_argument);
    std::vector<std::uint64_t> bad_magic = msg;
    bad_magic[0] ^= 1U;
    EXPECT_THROW((void)unpack_chunk(bad_magic, l), std::invalid_argument);
    result_layout other = l;
    other.models.pop_back(); // the writer's layout has one model fewer
    EXPECT_THROW((void)unpack_chunk(msg, other), std::invalid_argument);
}

// A compute rank filters its chunk before sending it (filter_result_chunks): the stored chunks arrive as they left,
// offsets and bytes (deflated, so of lengths that are not whole words), and a length that runs past the message's end
// is refused.
TEST(chunk_wire, filtered_chunks_travel_as_stored)
{
    const result_layout l = wire_layout();
    chunk_data c(l, 1);
    fill(c, l);
    filter_result_chunks(l, 4, c);
    std::size_t n_stored = 0, odd_lengths = 0;
    for (const auto& block : c.stored_chunks())
        for (const stored_chunk& sc : block) {
            ++n_stored;
            odd_lengths += sc.bytes.size() % 8 != 0 ? 1 : 0;
        }
    ASSERT_GT(n_stored, 0U);    // chunk 1 of 32 samples fills whole HDF5 chunks of its tables
    ASSERT_GT(odd_lengths, 0U); // the padding to whole words is exercised
    const std::vector<std::uint64_t> msg = pack_chunk(c, summary_for());
    const chunk_data d = unpack_chunk(msg, l).data;
    ASSERT_EQ(d.stored_chunks().size(), c.stored_chunks().size());
    for (std::size_t b = 0; b < c.stored_chunks().size(); ++b) {
        ASSERT_EQ(d.stored_chunks()[b].size(), c.stored_chunks()[b].size()) << "block " << b;
        for (std::size_t k = 0; k < c.stored_chunks()[b].size(); ++k) {
            EXPECT_EQ(d.stored_chunks()[b][k].offset, c.stored_chunks()[b][k].offset) << "block " << b;
            EXPECT_EQ(d.stored_chunks()[b][k].bytes, c.stored_chunks()[b][k].bytes) << "block " << b;
        }
    }
    // The first stored chunk's byte length sits after its offsets; make it reach past the message.
    chunk_data unfiltered(l, 1);
    fill(unfiltered, l);
    const std::size_t stored_at = pack_chunk(unfiltered, summary_for()).size() - 6 - 1; // before the 6 work words
    std::size_t first_block = 0;
    while (c.stored_chunks()[first_block].empty()) ++first_block;
    const std::size_t length_at = stored_at + 1 + first_block + 1 + 1 + c.stored_chunks()[first_block][0].offset.size();
    ASSERT_EQ(msg[length_at], c.stored_chunks()[first_block][0].bytes.size());
    std::vector<std::uint64_t> bad = msg;
    bad[length_at] = 8 * msg.size();
    EXPECT_THROW((void)unpack_chunk(bad, l), std::invalid_argument);
}

} // namespace
