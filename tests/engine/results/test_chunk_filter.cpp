// Tests of relmc/engine/results/chunk_filter.hpp against HDF5 itself, the independent reference: a chunk HDF5 filters
// (H5Dwrite through the dataset's shuffle, deflate and Fletcher-32 filters) and the same chunk filtered by
// filter_chunk must be the same stored bytes (H5Dread_chunk), and a chunk stored with h5::write_raw_chunk must read
// back through HDF5's filters (which verify the checksum) as the data. Element sizes 1 (no shuffle), 8 and 13
// (an odd compound-like size), a single-element chunk, deflate levels 0, 1 and 4, random and smooth data (so that
// the compressed lengths are both odd and even, exercising the checksum's odd-byte tail).
#include "relmc/engine/results/chunk_filter.hpp"
#include "relmc/engine/results/hdf5_file.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace relmc;

struct file_case {
    std::size_t element_bytes;
    hsize_t chunk_elements;
    int gzip;
    bool smooth;
};

// A fixed-size opaque type of `n` bytes stands for any element (compound rows are stored packed, so an element
// is just its bytes to the filters).
hid_t element_type(std::size_t n)
{
    if (n == 1) return H5Tcopy(H5T_NATIVE_UINT8);
    if (n == 8) return H5Tcopy(H5T_IEEE_F64LE);
    const hid_t t = H5Tcreate(H5T_OPAQUE, n);
    H5Tset_tag(t, "relmc test element");
    return t;
}

std::vector<unsigned char> data_for(const file_case& c, std::size_t elements)
{
    std::vector<unsigned char> d(elements * c.element_bytes);
    std::mt19937_64 rng(c.element_bytes * 1000 + c.chunk_elements + static_cast<unsigned>(c.gzip));
    for (std::size_t i = 0; i < d.size(); ++i)
        d[i] = c.smooth ? static_cast<unsigned char>((i / 7) % 5) : static_cast<unsigned char>(rng());
    return d;
}

TEST(chunk_filter, stores_what_hdf5_stores)
{
    const fs::path p = fs::temp_directory_path() / ("relmc_test_chunk_filter_" + std::to_string(::getpid()) + ".h5");
    const std::vector<file_case> cases{{8, 64, 4, false}, {8, 64, 4, true}, {13, 31, 4, false}, {13, 31, 1, true},
                                       {1, 37, 4, false}, {8, 1, 4, false}, {8, 50, 0, false},  {13, 17, 0, true}};
    std::size_t odd_lengths = 0;
    {
        h5::file f = h5::create_file(p, true);
        for (std::size_t k = 0; k < cases.size(); ++k) {
            const file_case& c = cases[k];
            SCOPED_TRACE(k);
            const hsize_t n_chunks = 5;
            const hsize_t n = c.chunk_elements * n_chunks;
            const std::vector<unsigned char> data = data_for(c, n);
            const hid_t type = element_type(c.element_bytes);
            h5::dataset_options o;
            o.chunk = {c.chunk_elements};
            o.gzip_level = c.gzip;
            h5::dataset by_hdf5 =
                h5::create_dataset(f.id(), "hdf5_" + std::to_string(k), type, std::span<const hsize_t>(&n, 1), {}, o);
            h5::dataset by_us =
                h5::create_dataset(f.id(), "ours_" + std::to_string(k), type, std::span<const hsize_t>(&n, 1), {}, o);
            h5::write_all(by_hdf5.id(), type, data.data());
            for (hsize_t j = 0; j < n_chunks; ++j) {
                const std::size_t bytes = c.chunk_elements * c.element_bytes;
                const auto chunk = std::span<const unsigned char>(data).subspan(j * bytes, bytes);
                const std::vector<unsigned char> stored = filter_chunk(chunk, c.element_bytes, c.gzip);
                odd_lengths += (stored.size() - 4) % 2;
                const std::array<hsize_t, 1> off{j * c.chunk_elements};
                h5::write_raw_chunk(by_us.id(), off, stored);
                // The reference: HDF5's own stored bytes of the same chunk.
                hsize_t size = 0;
                ASSERT_GE(H5Dget_chunk_storage_size(by_hdf5.id(), off.data(), &size), 0);
                std::vector<unsigned char> ref(size);
                std::uint32_t mask = 1;
                ASSERT_GE(H5Dread_chunk(by_hdf5.id(), H5P_DEFAULT, off.data(), &mask, ref.data()), 0);
                EXPECT_EQ(mask, 0U);
                EXPECT_TRUE(ref == stored)
                    << "chunk " << j << ": " << ref.size() << " vs " << stored.size() << " bytes";
            }
            // Read back through HDF5's filters (Fletcher-32 verified, inflated, unshuffled).
            std::vector<unsigned char> back(data.size());
            h5::read_all(by_us.id(), type, back.data());
            EXPECT_TRUE(back == data);
            H5Tclose(type);
        }
    }
    fs::remove(p);
    EXPECT_GT(odd_lengths, 0U); // the checksum's odd tail was exercised
}

// Fletcher-32 as HDF5 defines it (H5checksum.c): big-endian 16-bit words, both sums mod 65535 with the end-around
// carry. Values derived by hand: "ab" is the word 0x6162: sum1 = sum2 = 0x6162; "abc" adds 0x6300: sum1 = 0xC462,
// sum2 = 0x6162 + 0xC462 = 0x125C4 -> 0x25C5; empty input gives 0.
TEST(chunk_filter, fletcher32_by_hand)
{
    const std::string ab = "ab", abc = "abc";
    auto bytes = [](const std::string& s) {
        return std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(s.data()), s.size());
    };
    EXPECT_EQ(fletcher32(bytes(ab)), 0x61626162U);
    EXPECT_EQ(fletcher32(bytes(abc)), 0x25C5C462U);
    EXPECT_EQ(fletcher32({}), 0U);
}

} // namespace
