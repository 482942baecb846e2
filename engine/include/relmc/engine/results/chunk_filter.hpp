// The filter pipeline of the result file's chunked datasets (hdf5_file.hpp create_dataset: byte shuffle, deflate,
// Fletcher-32), applied outside HDF5: a worker thread filters the HDF5 chunks of its own run chunk before it takes
// the output lock, and the writer stores them as they are (H5Dwrite_chunk), so that compression does not run under
// the lock. The bytes are those HDF5's own filters store (the same zlib call, compress2 at the dataset's level), so
// that any HDF5 reader (h5py, MATLAB) reads the chunks and checks their checksums as usual.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace relmc {

// HDF5's Fletcher-32 checksum (H5Z fletcher32 filter): 16-bit words taken big-endian, sums reduced every 360 words,
// a last odd byte as the high byte of a word.
[[nodiscard]] std::uint32_t fletcher32(std::span<const unsigned char> bytes) noexcept;

// One HDF5 chunk as stored: `raw` (the chunk in the file type's byte layout, element_bytes a element) byte-shuffled
// (skipped, as HDF5 does, for 1-byte elements or a single element), deflated at gzip_level (0: no deflate filter),
// then its Fletcher-32 checksum appended little-endian. Throws std::runtime_error if zlib fails.
[[nodiscard]] std::vector<unsigned char> filter_chunk(std::span<const unsigned char> raw, std::size_t element_bytes,
                                                      int gzip_level);

} // namespace relmc
