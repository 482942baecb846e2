// Writer rank or parallel HDF5 (docs/cluster.md, "Writer rank or parallel HDF5"): how fast can P MPI
// ranks put the rows they computed into one HDF5 file?
//
//   mpirun -np P bench_parallel_hdf5 DIR [CHUNKS] [CHUNK_ROWS]
//
// Rank r owns the chunks j = r, r + P, ... (a chunk = CHUNK_ROWS rows of 112 bytes, the size of a row of relmc's
// per-(rule, model) tables, and one HDF5 chunk, as relmc lays its tables out). The rows are filled before the clock
// starts, so only the way they reach the file is timed, from a barrier to after H5Fclose on every rank:
//
//   writer          every rank sends its chunks to rank 0 (MPI), which writes them to a serial HDF5 file with
//                   shuffle + deflate 4: relmc's format and relmc's way (mpi_runner.cpp)
//   writer_raw      the same without filters
//   writer_precomp  the same file as `writer`, but each rank shuffles and deflates its own chunks (zlib, as HDF5's
//                   filters do) and rank 0 stores the bytes with H5Dwrite_chunk: the compression is spread over
//                   the ranks and the writer only copies. The stored chunks are compared byte for byte with those
//                   of `writer`.
//   mpio_indep      each rank writes its own chunks into one file opened with MPI-IO (H5Pset_fapl_mpio),
//                   independent I/O, no filters: HDF5 1.10 writes filtered datasets only collectively
//   mpio_coll       all ranks write one chunk each per collective H5Dwrite, no filters
//   mpio_coll_gzip  the same with shuffle + deflate 4 (parallel compression, HDF5 >= 1.10.2)
//
// The collective modes make every rank write in lock step, one chunk per round: that is what HDF5 1.10 asks of a
// filtered dataset, and what relmc's dynamic load balancing (chunks as ranks become free) cannot give. They are
// timed here with no computation between the rounds, so they are an upper bound of what parallel HDF5 could do.
// Each mode prints one line: mode, ranks, rows, seconds, rows/s, and whether the file holds exactly the rows
// (every chunk read back by rank 0 and compared with its fill).
//
// This program links Debian's MPI build of HDF5 (libhdf5-openmpi-dev) and nothing of the engine, which links the
// serial HDF5: the two libraries cannot be in one program.

#include <hdf5.h>
#include <mpi.h>
#include <zlib.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr int row_doubles = 14; // 112 bytes: a model_sample_row of relmc's result file (8 + 4 + 12 x 8, padded)
using row = std::array<double, row_doubles>;

constexpr unsigned gzip_level = 4; // relmc's default deflate level (result_file.hpp)

void check(herr_t rc, const char* what)
{
    if (rc < 0) throw std::runtime_error(std::string("HDF5: ") + what + " failed");
}

hid_t checked(hid_t id, const char* what)
{
    if (id < 0) throw std::runtime_error(std::string("HDF5: ") + what + " failed");
    return id;
}

// Row values of chunk j, row k: a splitmix64 stream mapped to doubles spread over 6 decades, like error columns
// (mantissas incompressible, exponents clustered), so that deflate sees data like relmc's and not zeros.
double fill_value(std::uint64_t j, std::uint64_t k, int c)
{
    std::uint64_t z = (j * 0x9E3779B97F4A7C15ULL) ^ (k * 0xBF58476D1CE4E5B9ULL) ^ (static_cast<std::uint64_t>(c) + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    const double u = static_cast<double>(z >> 11) * 0x1.0p-53;
    return std::pow(10.0, 6.0 * u - 3.0);
}

std::vector<row> chunk_rows(std::uint64_t j, std::uint64_t n)
{
    std::vector<row> rows(n);
    for (std::uint64_t k = 0; k < n; ++k)
        for (int c = 0; c < row_doubles; ++c) rows[k][static_cast<std::size_t>(c)] = fill_value(j, k, c);
    return rows;
}

// The compound type of a row: 14 named doubles, as relmc's tables are compounds of named columns.
hid_t row_type()
{
    const hid_t t = checked(H5Tcreate(H5T_COMPOUND, sizeof(row)), "H5Tcreate");
    for (int c = 0; c < row_doubles; ++c) {
        std::array<char, 8> name{};
        std::snprintf(name.data(), name.size(), "c%d", c);
        check(H5Tinsert(t, name.data(), static_cast<std::size_t>(c) * sizeof(double), H5T_NATIVE_DOUBLE), "H5Tinsert");
    }
    return t;
}

struct setup {
    int rank = 0, ranks = 1;
    std::uint64_t chunks = 0, rows_per_chunk = 0;
    std::string dir;
    std::vector<std::vector<row>> mine; // this rank's chunks j = rank + P q, filled before the clock starts
    [[nodiscard]] std::uint64_t chunk_of(std::size_t q) const { return static_cast<std::uint64_t>(rank) + q * ranks; }
};

hid_t create_table(hid_t file, const setup& s, hid_t type, bool gzip)
{
    const hsize_t dims = s.chunks * s.rows_per_chunk, chunk = s.rows_per_chunk;
    const hid_t space = checked(H5Screate_simple(1, &dims, nullptr), "H5Screate_simple");
    const hid_t dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate");
    check(H5Pset_chunk(dcpl, 1, &chunk), "H5Pset_chunk");
    if (gzip) {
        check(H5Pset_shuffle(dcpl), "H5Pset_shuffle");
        check(H5Pset_deflate(dcpl, gzip_level), "H5Pset_deflate");
    }
    const hid_t ds = checked(H5Dcreate2(file, "rows", type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "H5Dcreate2");
    H5Pclose(dcpl);
    H5Sclose(space);
    return ds;
}

// Writes `count` rows from `data` at row `first` (count 0: an empty selection, a collective call's no-op share).
void write_rows(hid_t ds, hid_t type, hid_t dxpl, std::uint64_t first, std::uint64_t count, const row* data)
{
    const hid_t fspace = checked(H5Dget_space(ds), "H5Dget_space");
    const hsize_t off = first, cnt = count;
    const hsize_t mdim = std::max<hsize_t>(1, count);
    const hid_t mspace = checked(H5Screate_simple(1, &mdim, nullptr), "H5Screate_simple");
    if (count > 0) {
        check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, &off, nullptr, &cnt, nullptr), "H5Sselect_hyperslab");
    } else {
        check(H5Sselect_none(fspace), "H5Sselect_none");
        check(H5Sselect_none(mspace), "H5Sselect_none");
    }
    check(H5Dwrite(ds, type, mspace, fspace, dxpl, data), "H5Dwrite");
    H5Sclose(mspace);
    H5Sclose(fspace);
}

// Rank 0 writes every chunk: its own, then each other rank's as it arrives (tag = chunk index).
void run_writer(const setup& s, const std::string& path, bool gzip)
{
    const std::size_t bytes = s.rows_per_chunk * sizeof(row);
    if (s.rank != 0) {
        for (std::size_t q = 0; q < s.mine.size(); ++q)
            MPI_Send(s.mine[q].data(), static_cast<int>(bytes), MPI_BYTE, 0, static_cast<int>(s.chunk_of(q)),
                     MPI_COMM_WORLD);
        return;
    }
    const hid_t type = row_type();
    const hid_t file = checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "H5Fcreate");
    const hid_t ds = create_table(file, s, type, gzip);
    for (std::size_t q = 0; q < s.mine.size(); ++q)
        write_rows(ds, type, H5P_DEFAULT, s.chunk_of(q) * s.rows_per_chunk, s.rows_per_chunk, s.mine[q].data());
    std::vector<row> buf(s.rows_per_chunk);
    for (std::uint64_t n = s.mine.size(); n < s.chunks; ++n) {
        MPI_Status st;
        MPI_Recv(buf.data(), static_cast<int>(bytes), MPI_BYTE, MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
        write_rows(ds, type, H5P_DEFAULT, static_cast<std::uint64_t>(st.MPI_TAG) * s.rows_per_chunk, s.rows_per_chunk,
                   buf.data());
    }
    H5Dclose(ds);
    H5Fclose(file);
    H5Tclose(type);
}

// HDF5's shuffle filter (bytes regrouped by their position in the element) followed by its deflate filter (zlib's
// compress2 at the dataset's level): the bytes H5Dwrite stores for a chunk of a shuffle + deflate dataset.
std::vector<unsigned char> filtered_chunk(const std::vector<row>& rows)
{
    const std::size_t n = rows.size(), size = sizeof(row);
    const auto* in = reinterpret_cast<const unsigned char*>(rows.data());
    std::vector<unsigned char> shuffled(n * size);
    for (std::size_t e = 0; e < n; ++e)
        for (std::size_t b = 0; b < size; ++b) shuffled[b * n + e] = in[e * size + b];
    uLongf len = compressBound(static_cast<uLong>(shuffled.size()));
    std::vector<unsigned char> out(len);
    if (compress2(out.data(), &len, shuffled.data(), static_cast<uLong>(shuffled.size()), gzip_level) != Z_OK)
        throw std::runtime_error("zlib: compress2 failed");
    out.resize(len);
    return out;
}

// Every rank filters its chunks; rank 0 stores them as they are (H5Dwrite_chunk), its own and each other rank's
// as it arrives (tag = chunk index, any length).
void run_writer_precompressed(const setup& s, const std::string& path)
{
    if (s.rank != 0) {
        for (std::size_t q = 0; q < s.mine.size(); ++q) {
            const std::vector<unsigned char> bytes = filtered_chunk(s.mine[q]);
            MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, static_cast<int>(s.chunk_of(q)),
                     MPI_COMM_WORLD);
        }
        return;
    }
    const hid_t type = row_type();
    const hid_t file = checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "H5Fcreate");
    const hid_t ds = create_table(file, s, type, true);
    const auto store = [&](std::uint64_t j, const std::vector<unsigned char>& bytes) {
        const hsize_t offset = j * s.rows_per_chunk;
        check(H5Dwrite_chunk(ds, H5P_DEFAULT, 0, &offset, bytes.size(), bytes.data()), "H5Dwrite_chunk");
    };
    for (std::size_t q = 0; q < s.mine.size(); ++q) store(s.chunk_of(q), filtered_chunk(s.mine[q]));
    std::vector<unsigned char> buf;
    for (std::uint64_t n = s.mine.size(); n < s.chunks; ++n) {
        MPI_Status st;
        MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
        int len = 0;
        MPI_Get_count(&st, MPI_BYTE, &len);
        buf.resize(static_cast<std::size_t>(len));
        MPI_Recv(buf.data(), len, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        store(static_cast<std::uint64_t>(st.MPI_TAG), buf);
    }
    H5Dclose(ds);
    H5Fclose(file);
    H5Tclose(type);
}

// Whether two files' "rows" datasets store the same bytes in every chunk (H5Dread_chunk: as stored, filtered).
bool same_stored_chunks(const setup& s, const std::string& a, const std::string& b)
{
    const auto chunks_of = [&](const std::string& path) {
        std::vector<std::vector<unsigned char>> out;
        const hid_t file = checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "H5Fopen");
        const hid_t ds = checked(H5Dopen2(file, "rows", H5P_DEFAULT), "H5Dopen2");
        for (std::uint64_t j = 0; j < s.chunks; ++j) {
            const hsize_t offset = j * s.rows_per_chunk;
            hsize_t bytes = 0;
            check(H5Dget_chunk_storage_size(ds, &offset, &bytes), "H5Dget_chunk_storage_size");
            std::vector<unsigned char>& c = out.emplace_back(bytes);
            std::uint32_t filters = 0;
            check(H5Dread_chunk(ds, H5P_DEFAULT, &offset, &filters, c.data()), "H5Dread_chunk");
        }
        H5Dclose(ds);
        H5Fclose(file);
        return out;
    };
    return chunks_of(a) == chunks_of(b);
}

// Every rank writes its own chunks into one file through MPI-IO.
void run_mpio(const setup& s, const std::string& path, bool collective, bool gzip)
{
    const hid_t fapl = checked(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate");
    check(H5Pset_fapl_mpio(fapl, MPI_COMM_WORLD, MPI_INFO_NULL), "H5Pset_fapl_mpio");
    const hid_t type = row_type();
    const hid_t file = checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "H5Fcreate");
    const hid_t ds = create_table(file, s, type, gzip);
    const hid_t dxpl = checked(H5Pcreate(H5P_DATASET_XFER), "H5Pcreate");
    check(H5Pset_dxpl_mpio(dxpl, collective ? H5FD_MPIO_COLLECTIVE : H5FD_MPIO_INDEPENDENT), "H5Pset_dxpl_mpio");
    // Collective: every rank takes part in every round, with an empty selection once its chunks are written.
    const std::uint64_t rounds = collective ? (s.chunks + s.ranks - 1) / s.ranks : s.mine.size();
    for (std::uint64_t q = 0; q < rounds; ++q) {
        const bool has = q < s.mine.size();
        write_rows(ds, type, dxpl, has ? s.chunk_of(q) * s.rows_per_chunk : 0, has ? s.rows_per_chunk : 0,
                   has ? s.mine[q].data() : nullptr);
    }
    H5Pclose(dxpl);
    H5Dclose(ds);
    H5Fclose(file);
    H5Tclose(type);
    H5Pclose(fapl);
}

// Rank 0 reads the file back (serial HDF5) and compares every row with its fill.
bool file_holds_rows(const setup& s, const std::string& path)
{
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0) return false;
    const hid_t type = row_type();
    const hid_t ds = checked(H5Dopen2(file, "rows", H5P_DEFAULT), "H5Dopen2");
    std::vector<row> all(s.chunks * s.rows_per_chunk);
    const bool read = H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, all.data()) >= 0;
    H5Dclose(ds);
    H5Tclose(type);
    H5Fclose(file);
    if (!read) return false;
    for (std::uint64_t j = 0; j < s.chunks; ++j) {
        const std::vector<row> want = chunk_rows(j, s.rows_per_chunk);
        if (std::memcmp(want.data(), all.data() + j * s.rows_per_chunk, want.size() * sizeof(row)) != 0) return false;
    }
    return true;
}

std::uint64_t positive_arg(const char* text, const char* what)
{
    char* end = nullptr;
    const unsigned long long v = std::strtoull(text, &end, 10);
    if (end == text || *end != '\0' || v == 0) throw std::invalid_argument(std::string(what) + " must be > 0");
    return v;
}

} // namespace

int main(int argc, char** argv)
{
    MPI_Init(&argc, &argv);
    setup s;
    MPI_Comm_rank(MPI_COMM_WORLD, &s.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &s.ranks);
    int rc = 0;
    try {
        if (argc < 2 || argc > 4)
            throw std::invalid_argument("usage: mpirun -np P bench_parallel_hdf5 DIR [CHUNKS=128] [CHUNK_ROWS=3328]");
        s.dir = argv[1];
        s.chunks = argc > 2 ? positive_arg(argv[2], "CHUNKS") : 128;
        s.rows_per_chunk = argc > 3 ? positive_arg(argv[3], "CHUNK_ROWS") : 3328; // 256 samples x 13 rows
        for (std::uint64_t j = static_cast<std::uint64_t>(s.rank); j < s.chunks;
             j += static_cast<std::uint64_t>(s.ranks))
            s.mine.push_back(chunk_rows(j, s.rows_per_chunk));
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // failures are reported by check(), once

        enum class path_kind { writer, writer_precompressed, mpio };
        struct mode {
            const char* name;
            path_kind kind;
            bool collective, gzip;
        };
        const std::array<mode, 6> modes{{{"writer", path_kind::writer, false, true},
                                         {"writer_raw", path_kind::writer, false, false},
                                         {"writer_precomp", path_kind::writer_precompressed, false, true},
                                         {"mpio_indep", path_kind::mpio, false, false},
                                         {"mpio_coll", path_kind::mpio, true, false},
                                         {"mpio_coll_gzip", path_kind::mpio, true, true}}};

        const std::string writer_file = s.dir + "/bench_parallel_hdf5_writer.h5";
        if (s.rank == 0) std::printf("mode ranks rows seconds rows_per_s file_ok\n");
        for (const mode& m : modes) {
            const std::string path = s.dir + "/bench_parallel_hdf5_" + m.name + ".h5";
            MPI_Barrier(MPI_COMM_WORLD);
            const double t0 = MPI_Wtime();
            switch (m.kind) {
            case path_kind::writer:
                run_writer(s, path, m.gzip);
                break;
            case path_kind::writer_precompressed:
                run_writer_precompressed(s, path);
                break;
            case path_kind::mpio:
                run_mpio(s, path, m.collective, m.gzip);
                break;
            }
            MPI_Barrier(MPI_COMM_WORLD);
            const double seconds = MPI_Wtime() - t0;
            if (s.rank == 0) {
                const std::uint64_t rows = s.chunks * s.rows_per_chunk;
                bool ok = file_holds_rows(s, path);
                if (m.kind == path_kind::writer_precompressed) ok = ok && same_stored_chunks(s, path, writer_file);
                std::printf("%s %d %llu %.3f %.0f %s\n", m.name, s.ranks, static_cast<unsigned long long>(rows),
                            seconds, static_cast<double>(rows) / seconds, ok ? "yes" : "NO");
                std::fflush(stdout);
                if (path != writer_file) std::remove(path.c_str());
                if (!ok) rc = 1;
            }
        }
        if (s.rank == 0) std::remove(writer_file.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_parallel_hdf5 (rank %d): %s\n", s.rank, e.what());
        MPI_Abort(MPI_COMM_WORLD, 2);
    }
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Finalize();
    return rc;
}
