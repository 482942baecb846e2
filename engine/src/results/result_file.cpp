// The relmc result file; see result_file.hpp and docs/hdf5-schema.md.
#include "relmc/engine/results/result_file.hpp"

#include "results/result_file_format.hpp"

#include "relmc/engine/evaluate/sample_status.hpp"
#include "relmc/engine/results/chunk_filter.hpp"
#include "relmc/engine/results/output_file.hpp"
#include "relmc/engine/results/version.hpp"

#include <fmt/core.h>
#include <hdf5_hl.h>
#include <malloc.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <ctime>
#include <exception>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace relmc {

using namespace result_format;

namespace {

// Add the rows of the given chunks of table `ds` to `stats` (what each chunk's worker added when it made them).
// Rows are read chunk by chunk (memory O(chunk)).
template <class Row>
void add_table_rows(hid_t ds, const result_layout& l, const std::vector<bool>& chunks, table_statistics& stats)
{
    const auto types = make_row_types(columns_of<Row>(), sizeof(Row));
    std::vector<Row> rows;
    for (std::uint64_t c = 0; c < l.n_chunks(); ++c) {
        if (!chunks[c]) continue;
        const hsize_t off = l.chunk_first(c);
        const hsize_t cnt = l.chunk_length(c);
        rows.assign(cnt, Row{});
        h5::read_block(ds, types.mem.id(), std::span<const hsize_t>(&off, 1), std::span<const hsize_t>(&cnt, 1),
                       rows.data());
        stats.add_rows(std::span<const Row>(rows));
    }
}

} // namespace

// ---------------------------------------------------------------------------------------------------------
// result_writer

result_writer::result_writer(result_writer&&) noexcept = default;
result_writer& result_writer::operator=(result_writer&& o) noexcept
{
    if (this != &o) {
        try {
            close();
        } catch (...) { // NOLINT(bugprone-empty-catch): nothing sensible to do while being overwritten
        }
        path_ = std::move(o.path_);
        layout_ = std::move(o.layout_);
        options_ = o.options_;
        file_ = std::move(o.file_);
        done_ = std::move(o.done_);
        merged_ = std::move(o.merged_);
        tables_ = std::move(o.tables_);
        active_slot_ = o.active_slot_;
        dirty_ = o.dirty_;
        finalized_ = o.finalized_;
        last_checkpoint_ = o.last_checkpoint_;
        written_ = std::move(o.written_);
        chunks_written_ = o.chunks_written_;
        samples_written_ = o.samples_written_;
        last_checkpoint_bytes_ = o.last_checkpoint_bytes_;
    }
    return *this;
}

result_writer::~result_writer()
{
    try {
        close();
    } catch (...) { // NOLINT(bugprone-empty-catch): a destructor must not throw; the last flushed state stays valid
    }
}

void result_writer::init_state()
{
    done_.assign(layout_.n_chunks(), false);
    written_.assign(layout_.n_chunks(), false);
    merged_.assign(layout_.rules.size() * layout_.models.size() * layout_.time_metrics.size(),
                   time_series_accumulator(layout_.time.size(), layout_.precision_bits, layout_.sweep_points));
    tables_ = result_statistics(layout_.rules.size(), layout_.models.size(), layout_.control_slots > 0,
                                layout_.precision_bits, layout_.groups());
    last_checkpoint_ = std::chrono::steady_clock::now();
}

result_writer result_writer::resume(const std::filesystem::path& path, const result_layout& layout,
                                    const writer_options& options)
{
    tune_allocator_once();
    const result_layout stored = read_result_layout(path);
    auto mismatch = [&](const std::string& what, const std::string& file_v, const std::string& now_v) {
        throw result_file_error("cannot resume " + path.string() + ": " + what + " in the file is " + file_v +
                                ", the study gives " + now_v);
    };
    if (stored.rules != layout.rules) mismatch("rules", join(stored.rules, ","), join(layout.rules, ","));
    if (stored.models != layout.models) mismatch("models", join(stored.models, ","), join(layout.models, ","));
    if (stored.n_samples != layout.n_samples)
        mismatch("samples_total", std::to_string(stored.n_samples), std::to_string(layout.n_samples));
    if (stored.chunk_size != layout.chunk_size)
        mismatch("chunk_size", std::to_string(stored.chunk_size), std::to_string(layout.chunk_size));
    if (stored.time.size() != layout.time.size())
        mismatch("number of time points", std::to_string(stored.time.size()), std::to_string(layout.time.size()));
    for (std::size_t k = 0; k < stored.time.size(); ++k)
        if (std::bit_cast<std::uint64_t>(stored.time[k]) != std::bit_cast<std::uint64_t>(layout.time[k]))
            mismatch("time[" + std::to_string(k) + "]", std::to_string(stored.time[k]), std::to_string(layout.time[k]));
    if (stored.time_units != layout.time_units) mismatch("time units", stored.time_units, layout.time_units);
    if (stored.time_metrics != layout.time_metrics) mismatch("time metrics", "different", "different");
    if (stored.n_trajectories() != layout.n_trajectories())
        mismatch("n_trajectories", std::to_string(stored.n_trajectories()), std::to_string(layout.n_trajectories()));
    if (stored.trajectory_samples != layout.trajectory_samples)
        mismatch("/trajectories/sample_index", "different", "different");
    if (stored.control_slots != layout.control_slots || stored.control_revolutions != layout.control_revolutions)
        mismatch("control maneuver slots / revolutions",
                 std::to_string(stored.control_slots) + "/" + std::to_string(stored.control_revolutions),
                 std::to_string(layout.control_slots) + "/" + std::to_string(layout.control_revolutions));
    if (stored.precision_bits != layout.precision_bits)
        mismatch("quantile_precision_bits", std::to_string(stored.precision_bits),
                 std::to_string(layout.precision_bits));
    if (stored.sweep_points != layout.sweep_points)
        mismatch("sweep_points", std::to_string(stored.sweep_points), std::to_string(layout.sweep_points));

    result_writer w;
    w.path_ = path;
    w.layout_ = layout;
    w.options_ = options;
    // Read back and check everything on disk first: a damaged chunk would otherwise be kept as "complete".
    verify_result_file(path);
    w.file_ = h5::open_file(path, true);
    if (h5::read_attribute_string(w.file_.id(), "status") == "complete")
        throw result_already_complete(path.string() + ": the run is already complete; nothing to resume");
    w.init_state();
    w.load_checkpoint();
    // Only chunks both in the checkpoint and marked written count as done.
    h5::dataset prog = h5::open_dataset(w.file_.id(), "/progress/chunk_written");
    std::vector<std::uint8_t> written(layout.n_chunks());
    if (!written.empty()) h5::read_all(prog.id(), H5T_NATIVE_UINT8, written.data());
    for (std::uint64_t c = 0; c < layout.n_chunks(); ++c) {
        if (w.done_[c] && written[c] == 0)
            throw result_file_error("cannot resume " + path.string() + ": checkpoint holds chunk " + std::to_string(c) +
                                    " whose rows are not marked written (file modified?)");
        w.written_[c] = written[c] != 0;
        if (w.written_[c]) {
            ++w.chunks_written_;
            w.samples_written_ += layout.chunk_length(c);
        }
    }
    w.restore_table_statistics();
    return w;
}

std::uint64_t result_writer::samples_done() const noexcept
{
    std::uint64_t n = 0;
    for (std::uint64_t c = 0; c < done_.size(); ++c)
        if (done_[c]) n += layout_.chunk_length(c);
    return n;
}

namespace {

// How a block's elements are laid out: rows of a table (the column list, the row struct's size) or doubles, and the
// HDF5 chunk dims of its dataset (as create_skeleton makes them; the first `rank` entries are used).
struct block_format {
    std::span<const column_def> columns;    //!< compound rows; empty: doubles
    std::size_t row_bytes = sizeof(double); //!< [bytes] an element in memory
    std::array<hsize_t, 3> chunk{};         //!< [-] HDF5 chunk dims of the dataset
};

template <class Row> block_format table_format(hsize_t chunk_rows)
{
    return {columns_of<Row>(), sizeof(Row), {chunk_rows, 0, 0}};
}

// Every block of the file a chunk's data occupy: f(dataset path, format, offset, count, the chunk's buffer, rows the
// dataset must have, 0 for fixed-size ones). One list for writing (result_writer::append), filtering
// (filter_result_chunks, in a worker thread: no HDF5 call here) and reading (read_result_chunk), so that
// they cannot disagree. Chunk is chunk_data or const chunk_data.
template <class Chunk, class F> void for_each_chunk_block(const result_layout& l, Chunk& chunk, F&& f)
{
    const hsize_t off = chunk.first_sample();
    const hsize_t cnt = chunk.size();
    const std::array<hsize_t, 1> o1{off}, c1{cnt};
    const hsize_t rows = table_chunk_rows(l);
    f("/samples", table_format<sample_input_row>(rows), o1, c1, chunk.input_rows().data(), off + cnt);
    for (std::size_t r = 0; r < l.rules.size(); ++r) {
        for (std::size_t m = 0; m <= l.models.size(); ++m) {
            const bool truth = m == l.models.size();
            const std::string path = model_group(l, r, truth ? result_writer::npos : m) + "/samples";
            if (truth)
                f(path, table_format<truth_sample_row>(rows), o1, c1, chunk.truth_rows(r).data(), off + cnt);
            else
                f(path, table_format<model_sample_row>(rows), o1, c1, chunk.model_rows(r, m).data(), off + cnt);
        }
    }
    if (l.control_slots > 0) {
        const std::array<hsize_t, 1> mo{off * l.control_slots}, mc{cnt * l.control_slots};
        for (std::size_t r = 0; r < l.rules.size(); ++r) {
            const std::string base = "/control/" + l.rules[r];
            f(base + "/samples", table_format<control_sample_row>(rows), o1, c1, chunk.control_rows(r).data(),
              off + cnt);
            f(base + "/maneuvers", table_format<control_maneuver_row>(rows * l.control_slots), mo, mc,
              chunk.maneuver_rows(r).data(), mo[0] + mc[0]);
            if (chunk.trajectory_count() > 0) {
                const std::array<hsize_t, 3> o3{chunk.trajectory_row(), 0, 0};
                const std::array<hsize_t, 3> c3{chunk.trajectory_count(), l.control_revolutions, 3};
                f(base + "/revolution_averages", block_format{{}, sizeof(double), {1, l.control_revolutions, 3}}, o3,
                  c3, chunk.revolution_averages(r, 0).data(), 0);
            }
        }
    }
    const std::uint64_t nt = chunk.trajectory_count();
    if (nt > 0) {
        const hsize_t T = l.time.size();
        const hsize_t tc = trajectory_chunk_rows(l);
        for (std::size_t r = 0; r < l.rules.size(); ++r) {
            const std::string base = "/trajectories/" + l.rules[r];
            const std::array<hsize_t, 2> o2{chunk.trajectory_row(), 0}, c2{nt, T};
            f(base + "/t", block_format{{}, sizeof(double), {tc, T, 0}}, o2, c2, chunk.trajectory_t(r, 0).data(), 0);
            for (std::size_t s = 0; s <= l.models.size(); ++s) {
                const std::string g = base + "/" + (s == 0 ? std::string(reserved_truth) : l.models[s - 1]);
                const std::array<hsize_t, 3> o3{chunk.trajectory_row(), 0, 0}, c3{nt, T, 3};
                const block_format f3{{}, sizeof(double), {tc, T, 3}};
                f(g + "/r_DC_H", f3, o3, c3, chunk.trajectory_r(r, s, 0).data(), 0);
                f(g + "/v_DC_H", f3, o3, c3, chunk.trajectory_v(r, s, 0).data(), 0);
            }
        }
    }
}

// The HDF5 memory type of a block's elements.
row_types block_types(const block_format& fmt)
{
    if (fmt.columns.empty()) return {h5::copy_type(H5T_NATIVE_DOUBLE), h5::copy_type(H5T_IEEE_F64LE)};
    return make_row_types(fmt.columns, fmt.row_bytes);
}

// [bytes] an element in the file (compound tables are stored packed, hdf5_file.hpp compound_builder).
std::size_t file_element_bytes(const block_format& fmt) noexcept
{
    if (fmt.columns.empty()) return sizeof(double);
    std::size_t n = 0;
    for (const column_def& c : fmt.columns) n += c.type == ck::i32 ? 4 : 8;
    return n;
}

// Elements [first, first + n) of a block in the file's byte layout (little-endian, compound columns packed).
void pack_elements(const block_format& fmt, const void* data, std::size_t first, std::size_t n,
                   std::vector<unsigned char>& out)
{
    static_assert(std::endian::native == std::endian::little, "the file types are little-endian");
    const auto* in = static_cast<const unsigned char*>(data) + first * fmt.row_bytes;
    const std::size_t eb = file_element_bytes(fmt);
    out.resize(n * eb);
    if (fmt.columns.empty()) {
        std::memcpy(out.data(), in, n * eb);
        return;
    }
    for (std::size_t i = 0; i < n; ++i) {
        unsigned char* o = out.data() + i * eb;
        for (const column_def& c : fmt.columns) {
            const std::size_t size = c.type == ck::i32 ? 4 : 8;
            std::memcpy(o, in + i * fmt.row_bytes + c.offset, size);
            o += size;
        }
    }
}

} // namespace

void filter_result_chunks(const result_layout& layout, int gzip_level, chunk_data& chunk)
{
    // The HDF5 chunks to filter, listed first, then filtered as OpenMP tasks: in a run's parallel region a thread
    // with no chunk left to evaluate takes a share (the default study's trajectories are in one chunk, whose deflate
    // took 0.24 s of one thread's wall time while the other waited). 32 tasks: libgomp runs a taskloop of more than 64
    // tasks a thread undeferred, all on the calling thread.
    struct job {
        block_format fmt;
        const void* data;
        std::size_t first, count; //!< [-] elements of the block
        stored_chunk* out;
    };
    std::vector<std::vector<stored_chunk>> blocks;
    std::vector<job> jobs;
    for_each_chunk_block(layout, std::as_const(chunk),
                         [&](const std::string&, const block_format& fmt, std::span<const hsize_t> off,
                             std::span<const hsize_t> cnt, const void* data, hsize_t) {
                             std::vector<stored_chunk>& out = blocks.emplace_back();
                             // Whole HDF5 chunks only: along dimension 0 a multiple of the chunk rows, the others
                             // complete. The rest (a short last chunk) is written through HDF5's own filters.
                             const hsize_t rows = fmt.chunk[0];
                             if (rows == 0 || off[0] % rows != 0 || cnt[0] % rows != 0) return;
                             hsize_t per_row = 1; // elements per index of dimension 0
                             for (std::size_t d = 1; d < off.size(); ++d) {
                                 if (off[d] != 0 || cnt[d] != fmt.chunk[d]) return;
                                 per_row *= cnt[d];
                             }
                             out.resize(cnt[0] / rows);
                             for (hsize_t k = 0; k < cnt[0] / rows; ++k) {
                                 out[k].offset.assign(off.begin(), off.end());
                                 out[k].offset[0] += k * rows;
                                 jobs.push_back({fmt, data, k * rows * per_row, rows * per_row, nullptr});
                             }
                         });
    std::size_t n = 0; // the jobs' outputs, now that `blocks` no longer grows
    for (auto& b : blocks)
        for (stored_chunk& c : b) jobs[n++].out = &c;
    first_failure failure;
    const auto n_jobs = static_cast<std::int64_t>(jobs.size());
#pragma omp taskloop num_tasks(32) default(none) shared(jobs, n_jobs, gzip_level, failure)
    for (std::int64_t q = 0; q < n_jobs; ++q)
        failure.run([&] {
            const job& jb = jobs[static_cast<std::size_t>(q)];
            std::vector<unsigned char> raw;
            pack_elements(jb.fmt, jb.data, jb.first, jb.count, raw);
            jb.out->bytes = filter_chunk(raw, file_element_bytes(jb.fmt), gzip_level);
        });
    failure.rethrow();
    chunk.set_stored_chunks(std::move(blocks));
}

void result_writer::write_rows(const chunk_data& chunk)
{
    const hid_t root = file_.id();
    const auto& stored = chunk.stored_chunks();
    std::size_t block = 0;
    for_each_chunk_block(layout_, chunk,
                         [&](const std::string& path, const block_format& fmt, std::span<const hsize_t> off,
                             std::span<const hsize_t> cnt, const void* data, hsize_t rows) {
                             h5::dataset ds = h5::open_dataset(root, path);
                             if (rows > 0) h5::ensure_extent0(ds.id(), rows);
                             const std::size_t b = block++;
                             if (b < stored.size() && !stored[b].empty()) {
                                 for (const stored_chunk& c : stored[b])
                                     h5::write_raw_chunk(ds.id(), c.offset, c.bytes);
                                 return;
                             }
                             h5::write_block(ds.id(), block_types(fmt).mem.id(), off, cnt, data);
                         });
}

chunk_data read_result_chunk(const h5::file& file, const result_layout& layout, std::uint64_t chunk_index)
{
    chunk_data chunk(layout, chunk_index);
    for_each_chunk_block(layout, chunk,
                         [&](const std::string& path, const block_format& fmt, std::span<const hsize_t> off,
                             std::span<const hsize_t> cnt, void* data, hsize_t) {
                             h5::dataset ds = h5::open_dataset(file.id(), path);
                             h5::read_block(ds.id(), block_types(fmt).mem.id(), off, cnt, data);
                         });
    chunk.summarize_rows();
    return chunk;
}

void result_writer::append(const chunk_data& chunk)
{
    if (!file_.valid()) throw std::logic_error("result_writer::append: file is closed");
    if (finalized_) throw std::logic_error("result_writer::append: file is finalized");
    const std::uint64_t c = chunk.index();
    if (c >= done_.size() || chunk.first_sample() != layout_.chunk_first(c) || chunk.size() != layout_.chunk_length(c))
        throw std::invalid_argument("result_writer::append: chunk " + std::to_string(c) + " does not fit the layout");
    if (done_[c]) throw std::logic_error("result_writer::append: chunk " + std::to_string(c) + " is already complete");
    for (std::size_t i = 0; i < chunk.size(); ++i)
        if (chunk.input_rows()[i].sample_index != chunk.first_sample() + i)
            throw std::invalid_argument("result_writer::append: input row " + std::to_string(i) + " of chunk " +
                                        std::to_string(c) + " has a wrong sample_index");
    for (std::size_t r = 0; r < layout_.rules.size(); ++r) {
        for (std::size_t i = 0; i < chunk.size(); ++i) {
            if (chunk.truth_rows(r)[i].sample_index != chunk.first_sample() + i)
                throw std::invalid_argument("result_writer::append: truth row " + std::to_string(i) + " of chunk " +
                                            std::to_string(c) + " has sample_index " +
                                            std::to_string(chunk.truth_rows(r)[i].sample_index));
            for (std::size_t m = 0; m < layout_.models.size(); ++m)
                if (chunk.model_rows(r, m)[i].sample_index != chunk.first_sample() + i)
                    throw std::invalid_argument("result_writer::append: model row " + std::to_string(i) + " of chunk " +
                                                std::to_string(c) + " has a wrong sample_index");
        }
    }
    // 0. room on the disk for the rows, the flushes and the next checkpoint; otherwise stop before writing, so
    //    that the file stays at its last flushed, resumable state.
    require_space(chunk_bytes(layout_, chunk.size(), chunk.trajectory_count()));
    // 1. rows, then flush: the chunk's data are on disk before it is marked.
    write_rows(chunk);
    h5::flush(file_);
    // 2. mark the chunk and update the progress attributes, flush.
    {
        h5::dataset prog = h5::open_dataset(file_.id(), "/progress/chunk_written");
        const std::uint8_t one = 1;
        const hsize_t off = c;
        const hsize_t cnt = 1;
        h5::write_block(prog.id(), H5T_NATIVE_UINT8, std::span<const hsize_t>(&off, 1),
                        std::span<const hsize_t>(&cnt, 1), &one);
        // Counted in memory (written_ mirrors /progress/chunk_written): O(1) per chunk, not O(chunks).
        if (!written_[c]) {
            written_[c] = true;
            ++chunks_written_;
            samples_written_ += layout_.chunk_length(c);
        }
        h5::write_attribute_u64(file_.id(), "chunks_done", chunks_written_);
        h5::write_attribute_u64(file_.id(), "samples_done", samples_written_);
    }
    h5::flush(file_);
    // 3. merge the statistics; checkpoint when due.
    for (std::size_t p = 0; p < merged_.size(); ++p) {
        const std::size_t k = p % layout_.time_metrics.size();
        const std::size_t rm = p / layout_.time_metrics.size();
        const time_series_accumulator& part =
            chunk.time_stats(rm / layout_.models.size(), rm % layout_.models.size(), k);
        if (part.size() > 0) merged_[p].merge(part); // size 0: the chunk never touched this series
    }
    if (chunk.summarized())
        tables_.merge(chunk.statistics());
    else
        tables_.merge(chunk.rows_statistics());
    done_[c] = true;
    dirty_ = true;
    const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint_).count();
    if (since >= options_.checkpoint_interval_s) checkpoint();
}

const time_series_accumulator& result_writer::merged_time_stats(std::size_t r, std::size_t m, std::size_t k) const
{
    return merged_.at((r * layout_.models.size() + m) * layout_.time_metrics.size() + k);
}

void result_writer::restore_table_statistics()
{
    const hid_t root = file_.id();
    for (std::size_t r = 0; r < layout_.rules.size(); ++r) {
        for (std::size_t m = 0; m < layout_.models.size(); ++m) {
            h5::dataset ds = h5::open_dataset(root, model_group(layout_, r, m) + "/samples");
            add_table_rows<model_sample_row>(ds.id(), layout_, done_, tables_.of_model(r, m));
        }
        h5::dataset ds = h5::open_dataset(root, model_group(layout_, r, npos) + "/samples");
        add_table_rows<truth_sample_row>(ds.id(), layout_, done_, tables_.truth[r]);
        if (layout_.control_slots > 0) {
            h5::dataset cs = h5::open_dataset(root, "/control/" + layout_.rules[r] + "/samples");
            add_table_rows<control_sample_row>(cs.id(), layout_, done_, tables_.control[r]);
        }
    }
}

void result_writer::close()
{
    if (!file_.valid()) return;
    // The handle is closed whatever happens before (a failed flush must not leave HDF5 an open file to flush
    // again from its exit handler); the first error is reported.
    std::exception_ptr failure;
    try {
        if (dirty_ && !finalized_) checkpoint();
        h5::flush(file_);
    } catch (...) {
        failure = std::current_exception();
    }
    try {
        h5::close(file_);
    } catch (...) {
        if (!failure) failure = std::current_exception();
    }
    release_reserved_blocks(path_);
    if (failure) std::rethrow_exception(failure);
}

void result_writer::require_space(std::uint64_t bytes)
{
    // Margin: the flushes rewrite metadata (B-tree nodes, attributes) and a checkpoint is as large as the last.
    constexpr std::uint64_t metadata_margin = std::uint64_t{4} << 20;
    const std::uint64_t need = bytes + 2 * last_checkpoint_bytes_ + metadata_margin;
    // Held, not only checked: the blocks are this file's before HDF5 writes into them (output_file.hpp).
    const int fd = h5::posix_descriptor(file_);
    const block_reservation r = fd >= 0 ? reserve_blocks(fd, need) : block_reservation::unsupported;
    if (r == block_reservation::reserved) return;
    const std::uint64_t have = available_bytes(path_);
    if (r == block_reservation::no_space || have < need)
        throw disk_space_error(fmt::format("{}: disk nearly full ({:.1f} MB free, the next chunk needs about {:.1f} "
                                           "MB); the file holds every completed chunk: free space, then finish "
                                           "with --resume",
                                           path_.string(), static_cast<double>(have) / 1e6,
                                           static_cast<double>(need) / 1e6));
}

} // namespace relmc
