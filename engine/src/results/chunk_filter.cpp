#include "relmc/engine/results/chunk_filter.hpp"

#include <zlib.h>

#include <stdexcept>
#include <string>

namespace relmc {

std::uint32_t fletcher32(std::span<const unsigned char> bytes) noexcept
{
    const unsigned char* p = bytes.data();
    std::size_t words = bytes.size() / 2;
    std::uint32_t sum1 = 0;
    std::uint32_t sum2 = 0;
    while (words > 0) {
        // 360 words keep both sums below 2^32 before the reduction.
        std::size_t n = words > 360 ? 360 : words;
        words -= n;
        for (; n > 0; --n, p += 2) {
            sum1 += (static_cast<std::uint32_t>(p[0]) << 8) | static_cast<std::uint32_t>(p[1]);
            sum2 += sum1;
        }
        sum1 = (sum1 & 0xffffU) + (sum1 >> 16);
        sum2 = (sum2 & 0xffffU) + (sum2 >> 16);
    }
    if (bytes.size() % 2 != 0) {
        sum1 += static_cast<std::uint32_t>(*p) << 8;
        sum2 += sum1;
        sum1 = (sum1 & 0xffffU) + (sum1 >> 16);
        sum2 = (sum2 & 0xffffU) + (sum2 >> 16);
    }
    sum1 = (sum1 & 0xffffU) + (sum1 >> 16);
    sum2 = (sum2 & 0xffffU) + (sum2 >> 16);
    return (sum2 << 16) | sum1;
}

std::vector<unsigned char> filter_chunk(std::span<const unsigned char> raw, std::size_t element_bytes, int gzip_level)
{
    // Shuffle: byte j of element i goes to j * n + i; a tail shorter than an element stays at the end.
    std::vector<unsigned char> shuffled;
    std::span<const unsigned char> in = raw;
    const std::size_t n = element_bytes > 0 ? raw.size() / element_bytes : 0;
    if (element_bytes > 1 && n > 1) {
        shuffled.resize(raw.size());
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < element_bytes; ++j) shuffled[j * n + i] = raw[i * element_bytes + j];
        for (std::size_t k = n * element_bytes; k < raw.size(); ++k) shuffled[k] = raw[k];
        in = shuffled;
    }
    std::vector<unsigned char> out;
    if (gzip_level > 0) {
        uLongf size = compressBound(static_cast<uLong>(in.size()));
        out.resize(size + 4);
        const int status = compress2(out.data(), &size, in.data(), static_cast<uLong>(in.size()), gzip_level);
        if (status != Z_OK)
            throw std::runtime_error("filter_chunk: zlib compress2 failed (" + std::to_string(status) + ")");
        out.resize(size);
    } else {
        out.assign(in.begin(), in.end());
    }
    const std::uint32_t sum = fletcher32(out);
    for (int b = 0; b < 4; ++b) out.push_back(static_cast<unsigned char>(sum >> (8 * b)));
    return out;
}

} // namespace relmc
