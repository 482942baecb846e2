// The journaling HDF5 driver (engine/src/results/hdf5_journal.hpp): a process that dies at any point of a flush leaves
// the file at the previous flush's complete state (journal incomplete) or, once the journal is complete, at the new
// one.
//
// Each case forks a child that builds state one, flushes it, builds state two (a dataset extended into new chunks,
// an attribute rewritten in place, a group added) and dies inside the commit of that flush at a chosen point
// (stop_commits_for_test). The parent reopens the file and checks it holds exactly one of the two states, every
// dataset's checksum included (verify_datasets: fletcher32 and gzip streams read back), for relmc and for HDF5's
// own driver (what h5py reads with) alike.
#include "relmc/engine/results/hdf5_file.hpp"
#include "results/hdf5_journal.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using namespace relmc;

namespace {

constexpr hsize_t n_one = 1000; // values in state one
constexpr hsize_t n_two = 5000; // and in state two (new chunks past the first state's end of file)

std::vector<std::uint64_t> iota(hsize_t n)
{
    std::vector<std::uint64_t> v(n);
    std::iota(v.begin(), v.end(), std::uint64_t{7});
    return v;
}

void write_values(hid_t ds, hsize_t n)
{
    h5::ensure_extent0(ds, n);
    const auto v = iota(n);
    const hsize_t off = 0;
    h5::write_block(ds, H5T_NATIVE_UINT64, std::span<const hsize_t>(&off, 1), std::span<const hsize_t>(&n, 1),
                    v.data());
}

// Build state one, flush; arm the stop; build state two, flush (the child dies in that commit). Exit code 86 is
// the stop; 0 means the commit finished, which a case that stops must not see.
[[noreturn]] void child(const fs::path& p, h5::commit_stop stop)
{
    try {
        h5::file f = h5::create_file(p, true);
        h5::dataset_options o;
        o.chunk = {256};
        const hsize_t zero = 0;
        const hsize_t unlimited = H5S_UNLIMITED;
        h5::dataset ds = h5::create_dataset(f.id(), "x", H5T_STD_U64LE, std::span<const hsize_t>(&zero, 1),
                                            std::span<const hsize_t>(&unlimited, 1), o);
        write_values(ds.id(), n_one);
        h5::write_attribute(f.id(), "stage", "one");
        h5::group g1 = h5::create_group(f.id(), "g1");
        h5::flush(f);
        h5::stop_commits_for_test(stop);
        write_values(ds.id(), n_two);
        h5::write_attribute(f.id(), "stage", "two");
        h5::group g2 = h5::create_group(f.id(), "g2");
        h5::write_attribute_u64(g2.id(), "n", n_two);
        h5::flush(f);
    } catch (...) {
        _exit(1);
    }
    _exit(0);
}

int run_child(const fs::path& p, h5::commit_stop stop)
{
    const pid_t pid = fork();
    if (pid == 0) child(p, stop);
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The file holds state `stage` ("one" or "two") exactly.
void expect_state(const fs::path& p, const std::string& stage)
{
    h5::file f = h5::open_file(p, false);
    EXPECT_EQ(h5::read_attribute_string(f.id(), "stage"), stage);
    const hsize_t n = stage == "one" ? n_one : n_two;
    h5::dataset ds = h5::open_dataset(f.id(), "x");
    ASSERT_EQ(h5::dims(ds.id()), std::vector<hsize_t>{n});
    std::vector<std::uint64_t> got(n);
    h5::read_all(ds.id(), H5T_NATIVE_UINT64, got.data());
    EXPECT_EQ(got, iota(n));
    EXPECT_TRUE(h5::exists(f.id(), "g1"));
    EXPECT_EQ(h5::exists(f.id(), "g2"), stage == "two");
    if (stage == "two") {
        EXPECT_EQ(h5::read_attribute_u64(h5::open_group(f.id(), "g2").id(), "n"), n_two);
    }
    h5::verify_datasets(f.id());
}

std::uint64_t u64_at(const fs::path& p, std::uint64_t at)
{
    std::ifstream in(p, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(at));
    unsigned char b[8]{};
    in.read(reinterpret_cast<char*>(b), 8);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t{b[i]} << (8 * i);
    return v;
}

// The journal that ends the file, if its trailer is there (hdf5_journal.cpp: ... [checksum][start]["COMMITTD"]):
// its first byte and its length; {0, 0} if the file does not end with one.
std::pair<std::uint64_t, std::uint64_t> journal_at_end(const fs::path& p)
{
    const std::uint64_t size = fs::file_size(p);
    std::ifstream in(p, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(size - 8));
    char trailer[9]{};
    in.read(trailer, 8);
    if (std::string(trailer) != "COMMITTD") return {0, 0};
    const std::uint64_t start = u64_at(p, size - 16);
    return {start, size - start};
}

// The stage attribute as HDF5's own driver (the one h5py uses) reads it.
std::string stage_through_hdf5_default_driver(const fs::path& p)
{
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) return "unreadable";
    const hid_t a = H5Aopen(f, "stage", H5P_DEFAULT);
    const hid_t t = H5Aget_type(a);
    char* s = nullptr;
    std::string stage = H5Aread(a, t, &s) >= 0 && s != nullptr ? s : "unreadable";
    H5free_memory(s);
    H5Tclose(t);
    H5Aclose(a);
    H5Fclose(f);
    return stage;
}

class Hdf5Journal : public ::testing::Test {
  protected:
    void SetUp() override
    {
        dir_ = fs::temp_directory_path() / ("relmc_test_hdf5_journal_" + std::to_string(::getpid()));
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    [[nodiscard]] fs::path file(const std::string& name) const { return dir_ / name; }
    fs::path dir_;
};

TEST_F(Hdf5Journal, EveryStopInsideACommitLeavesOneOfTheTwoStates)
{
    // Complete journal, nothing applied yet: the file itself is still state one, for any reader.
    const fs::path p = file("complete.h5");
    ASSERT_EQ(run_child(p, {.journal_bytes = -1, .applied_ops = 0}), 86);
    const auto [start, length] = journal_at_end(p);
    ASSERT_GT(length, 0U) << "no journal at the end of the file";
    const auto n_writes = static_cast<long>(u64_at(p, start + 8));
    ASSERT_GE(n_writes, 2) << "state two rewrites at least the superblock and the root group's header in place";
    EXPECT_EQ(stage_through_hdf5_default_driver(p), "one") << "h5py would see a half-made state";
    expect_state(p, "two"); // relmc's open applies the journal ...
    EXPECT_EQ(journal_at_end(p).second, 0U) << "... and spends it";
    expect_state(p, "two");

    struct stop_case {
        const char* name;
        h5::commit_stop stop;
        const char* stage;
    };
    const auto len = static_cast<long>(length);
    const stop_case cases[] = {
        {"nothing of the journal written", {.journal_bytes = 0, .applied_ops = -1}, "one"},
        {"half a journal", {.journal_bytes = len / 2, .applied_ops = -1}, "one"},
        {"journal without its last byte", {.journal_bytes = len - 1, .applied_ops = -1}, "one"},
        {"one write applied", {.journal_bytes = -1, .applied_ops = 1}, "two"},
        {"all but one applied", {.journal_bytes = -1, .applied_ops = n_writes - 1}, "two"},
    };
    int i = 0;
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const fs::path q = file("case_" + std::to_string(i++) + ".h5");
        ASSERT_EQ(run_child(q, c.stop), 86) << "the child did not stop inside the commit";
        expect_state(q, c.stage);
        EXPECT_EQ(stage_through_hdf5_default_driver(q), c.stage) << "after relmc's open, any reader";
    }
    // Without a stop the commit completes; the file closes at its end of address, with no journal left.
    const fs::path done = file("done.h5");
    ASSERT_EQ(run_child(done, {}), 0);
    EXPECT_EQ(journal_at_end(done).second, 0U);
    expect_state(done, "two");
}

TEST_F(Hdf5Journal, AJournalOfALiveWriterIsLeftAlone)
{
    // While a writer holds the file's lock, another open must neither apply nor spend the writer's journal: it
    // reads the last checkpoint. The writer's lock is taken here on a descriptor of its own (flock locks belong to
    // an open file description, so even this process's open sees it held).
    const fs::path p = file("live.h5");
    ASSERT_EQ(run_child(p, {.journal_bytes = -1, .applied_ops = 0}), 86);
    {
        const int writer = ::open(p.c_str(), O_RDWR);
        ASSERT_GE(writer, 0);
        ASSERT_EQ(flock(writer, LOCK_EX | LOCK_NB), 0);
        {
            h5::file r = h5::open_file_unlocked(p);
            EXPECT_EQ(h5::read_attribute_string(r.id(), "stage"), "one");
        }
        EXPECT_GT(journal_at_end(p).second, 0U) << "the live writer's journal was taken";
        ::close(writer);
    }
    expect_state(p, "two"); // once the writer is gone, the next open finishes its commit
}

} // namespace
