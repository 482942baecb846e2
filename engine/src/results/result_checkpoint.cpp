// The result writer's checkpoint (result_file.hpp): the merged statistics of every chunk written so far, stored in
// one of two alternating /checkpoint slots with a checksum, so that a run killed at any instant resumes from the last
// complete one; and its reading back on resume.
#include "relmc/engine/results/result_file.hpp"

#include "results/result_file_format.hpp"

#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace relmc {

using namespace result_format;

void result_writer::write_checkpoint_slot(int slot)
{
    std::vector<std::uint64_t> w;
    w.push_back(state_magic);
    w.push_back(state_format);
    w.push_back(layout_fingerprint(layout_));
    w.push_back(done_.size());
    const std::size_t nwords = (done_.size() + 63) / 64;
    w.push_back(nwords);
    const std::size_t base = w.size();
    w.resize(base + nwords, 0);
    for (std::size_t c = 0; c < done_.size(); ++c)
        if (done_[c]) w[base + c / 64] |= std::uint64_t{1} << (c % 64);
    w.push_back(merged_.size());
    // Pass 1 serializes every series on the run's threads: their lengths give the state's (the checksum is seeded
    // with it), and their words are kept up to checkpoint_kept_words in all, for pass 2 to write (this is the serial
    // end of a run). A series beyond that is serialized again by pass 2, so that a state larger than the budget never
    // exists twice in memory (it is as large as the merged error-vs-time statistics).
    const int threads = std::max(1, options_.threads);
    std::uint64_t n = w.size();
    const auto n_series = static_cast<std::int64_t>(merged_.size());
    std::vector<std::vector<std::uint64_t>> kept(merged_.size());
    std::size_t kept_words = 0;
#pragma omp parallel num_threads(threads) default(none) shared(n_series, kept, kept_words) reduction(+ : n)
    {
        std::vector<std::uint64_t> series;
#pragma omp for schedule(dynamic, 1)
        for (std::int64_t i = 0; i < n_series; ++i) {
            series.clear();
            merged_[static_cast<std::size_t>(i)].serialize(series);
            n += series.size();
            bool keep = false;
#pragma omp critical(relmc_checkpoint_kept)
            if (kept_words + series.size() <= checkpoint_kept_words) {
                kept_words += series.size();
                keep = true;
            }
            if (keep) kept[static_cast<std::size_t>(i)] = std::exchange(series, {});
        }
    }
    last_checkpoint_bytes_ = (n + 1) * sizeof(std::uint64_t);
    require_space(0);
    h5::dataset ds = h5::open_dataset(file_.id(), "/checkpoint/state_" + std::to_string(slot));
    const hsize_t total = n + 1;
    h5::set_extent(ds.id(), std::span<const hsize_t>(&total, 1));
    word_hasher hash(n);
    hsize_t offset = 0;
    // Whole HDF5 chunks of the state are filtered on options_.threads threads (the run's: this is the serial end of
    // a run) and stored as they are; the short last one goes through HDF5's filters. The same stored bytes.
    std::vector<std::vector<unsigned char>> stored;
    auto write_out = [&](bool last) {
        const std::size_t full = w.size() / checkpoint_chunk_words;
        if (!last && full < checkpoint_batch_chunks) return;
        stored.assign(full, {});
        for_each_parallel(full, threads, [&](std::size_t i) {
            const auto words =
                std::span<const std::uint64_t>(w).subspan(i * checkpoint_chunk_words, checkpoint_chunk_words);
            stored[i] = filter_chunk(bytes_of(words), sizeof(std::uint64_t), checkpoint_gzip_level);
        });
        for (std::size_t i = 0; i < full; ++i) {
            const std::array<hsize_t, 1> at{offset + i * checkpoint_chunk_words};
            h5::write_raw_chunk(ds.id(), at, stored[i]);
        }
        offset += full * checkpoint_chunk_words;
        w.erase(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(full * checkpoint_chunk_words));
        if (last && !w.empty()) {
            const hsize_t cnt = w.size();
            h5::write_block(ds.id(), H5T_NATIVE_UINT64, std::span<const hsize_t>(&offset, 1),
                            std::span<const hsize_t>(&cnt, 1), w.data());
            offset += cnt;
            w.clear();
        }
    };
    hash.add(w.data(), w.size());
    for (std::size_t i = 0; i < merged_.size(); ++i) {
        write_out(false);
        const std::size_t at = w.size();
        if (kept[i].empty()) {
            merged_[i].serialize(w);
        } else {
            w.insert(w.end(), kept[i].begin(), kept[i].end());
            kept[i] = {};
        }
        hash.add(w.data() + at, w.size() - at);
    }
    w.push_back(hash.value());
    write_out(true);
}

void result_writer::checkpoint()
{
    if (!file_.valid()) throw std::logic_error("result_writer::checkpoint: file is closed");
    const int slot = active_slot_ == 0 ? 1 : 0;
    write_checkpoint_slot(slot);
    h5::flush(file_);
    active_slot_ = slot;
    dirty_ = false;
    last_checkpoint_ = std::chrono::steady_clock::now();
}

std::optional<result_checkpoint> read_result_checkpoint(const h5::file& file, const result_layout& layout)
{
    const std::uint64_t fp = layout_fingerprint(layout);
    const std::uint64_t n_chunks = layout.n_chunks();
    const std::size_t n_series = layout.rules.size() * layout.models.size() * layout.time_metrics.size();
    std::optional<result_checkpoint> best;
    std::size_t best_count = 0;
    for (int slot = 0; slot < 2; ++slot) {
        std::vector<std::uint64_t> w;
        try {
            h5::dataset ds = h5::open_dataset(file.id(), "/checkpoint/state_" + std::to_string(slot));
            w = read_u64_dataset(ds.id());
        } catch (const h5::error&) { // unreadable slot (interrupted write): ignore it
            continue;
        }
        if (w.size() < 7 || w[0] != state_magic || w[1] != state_format || w[2] != fp || w[3] != n_chunks) continue;
        if (word_checksum(w.data(), w.size() - 1) != w.back()) continue;
        try {
            std::span<const std::uint64_t> in(w.data() + 4, w.size() - 5);
            const std::uint64_t nwords = in.front();
            in = in.subspan(1);
            if (nwords != (n_chunks + 63) / 64 || in.size() < nwords + 1) continue;
            result_checkpoint cp;
            cp.slot = slot;
            cp.chunks.resize(n_chunks);
            std::size_t count = 0;
            for (std::size_t c = 0; c < n_chunks; ++c) {
                cp.chunks[c] = ((in[c / 64] >> (c % 64)) & 1U) != 0;
                count += cp.chunks[c] ? 1 : 0;
            }
            in = in.subspan(nwords);
            const std::uint64_t nseries = in.front();
            in = in.subspan(1);
            if (nseries != n_series) continue;
            for (std::uint64_t i = 0; i < nseries; ++i) cp.series.push_back(time_series_accumulator::deserialize(in));
            if (!in.empty()) continue;
            if (!best || count > best_count) {
                best_count = count;
                best = std::move(cp);
            }
        } catch (const std::invalid_argument&) {
            continue;
        }
    }
    return best;
}

void result_writer::load_checkpoint()
{
    std::optional<result_checkpoint> cp = read_result_checkpoint(file_, layout_);
    if (!cp) return;
    done_ = std::move(cp->chunks);
    merged_ = std::move(cp->series);
    active_slot_ = cp->slot;
}

} // namespace relmc
