#include "relmc/engine/run/chunk_wire.hpp"

#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace relmc {

namespace {

constexpr std::uint64_t wire_magic = 0x72656c6d63636b31ULL; // "relmcck1"

// Every array of a chunk_data, in message order, handed to `f` as a span (const when packing, mutable when
// unpacking): one list, so that pack and unpack cannot disagree on the order.
template <class Chunk, class F> void for_each_array(Chunk& cd, std::size_t rules, std::size_t models, F&& f)
{
    f(cd.input_rows());
    for (std::size_t r = 0; r < rules; ++r) {
        f(cd.truth_rows(r));
        for (std::size_t m = 0; m < models; ++m) f(cd.model_rows(r, m));
        f(cd.control_rows(r));
        f(cd.maneuver_rows(r));
        for (std::size_t j = 0; j < cd.trajectory_count(); ++j) {
            f(cd.trajectory_t(r, j));
            for (std::size_t s = 0; s <= models; ++s) {
                f(cd.trajectory_r(r, s, j));
                f(cd.trajectory_v(r, s, j));
            }
            f(cd.revolution_averages(r, j));
        }
    }
}

template <class T> void put_array(std::vector<std::uint64_t>& out, std::span<const T> a)
{
    static_assert(std::is_trivially_copyable_v<T> && sizeof(T) % sizeof(std::uint64_t) == 0);
    out.push_back(a.size());
    const std::size_t at = out.size();
    out.resize(at + a.size_bytes() / sizeof(std::uint64_t));
    if (!a.empty()) std::memcpy(out.data() + at, a.data(), a.size_bytes());
}

std::uint64_t take(std::span<const std::uint64_t>& in, const char* what)
{
    if (in.empty()) throw std::invalid_argument(std::string("chunk message ends before its ") + what);
    const std::uint64_t v = in.front();
    in = in.subspan(1);
    return v;
}

template <class T> void take_array(std::span<const std::uint64_t>& in, std::span<T> a)
{
    const std::uint64_t n = take(in, "array length");
    const std::size_t words = a.size_bytes() / sizeof(std::uint64_t);
    if (n != a.size() || in.size() < words)
        throw std::invalid_argument("chunk message: array of " + std::to_string(n) + " elements where the layout has " +
                                    std::to_string(a.size()));
    if (!a.empty()) std::memcpy(static_cast<void*>(a.data()), in.data(), a.size_bytes()); // trivially copyable
    in = in.subspan(words);
}

// The chunk's filtered HDF5 chunks (chunk_data::stored_chunks: per block, its stored chunks): the block count, then
// per block its chunk count, then per chunk its offset (rank, coordinates) and its bytes (length, then the bytes
// padded to whole words).
void put_stored(std::vector<std::uint64_t>& out, const std::vector<std::vector<stored_chunk>>& blocks)
{
    out.push_back(blocks.size());
    for (const std::vector<stored_chunk>& block : blocks) {
        out.push_back(block.size());
        for (const stored_chunk& c : block) {
            out.push_back(c.offset.size());
            out.insert(out.end(), c.offset.begin(), c.offset.end());
            out.push_back(c.bytes.size());
            const std::size_t at = out.size();
            out.resize(at + (c.bytes.size() + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t), 0);
            if (!c.bytes.empty()) std::memcpy(out.data() + at, c.bytes.data(), c.bytes.size());
        }
    }
}

std::vector<std::vector<stored_chunk>> take_stored(std::span<const std::uint64_t>& in)
{
    // Bounds: a count can never exceed the words left, so that a corrupt length fails here, not in an allocation.
    auto count = [&](const char* what) {
        const std::uint64_t n = take(in, what);
        if (n > in.size()) throw std::invalid_argument(std::string("chunk message: ") + what + " beyond its end");
        return static_cast<std::size_t>(n);
    };
    std::vector<std::vector<stored_chunk>> blocks(count("stored block count"));
    for (std::vector<stored_chunk>& block : blocks) {
        block.resize(count("stored chunk count"));
        for (stored_chunk& c : block) {
            c.offset.resize(count("stored chunk rank"));
            for (hsize_t& o : c.offset) o = take(in, "stored chunk offset");
            const std::uint64_t bytes = take(in, "stored chunk length");
            const std::size_t words = (bytes + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
            if (words > in.size()) throw std::invalid_argument("chunk message: stored chunk beyond its end");
            c.bytes.resize(bytes);
            if (bytes > 0) std::memcpy(c.bytes.data(), in.data(), bytes);
            in = in.subspan(words);
        }
    }
    return blocks;
}

} // namespace

std::vector<std::uint64_t> pack_chunk(const chunk_data& cd, const chunk_summary& s)
{
    // The rows' statistics as the compute rank made them (chunk_data::summarize_rows), or made now.
    const result_statistics stats = cd.summarized() ? cd.statistics() : cd.rows_statistics();
    // Both sides know the layout; its counts travel so that the writer can check them.
    const std::size_t rules = stats.truth.size();
    const std::size_t models = stats.n_models;
    std::vector<std::uint64_t> out{wire_magic, cd.index(), cd.size(), rules, stats.control.size(), models};
    out.push_back(cd.trajectory_count());
    for_each_array(cd, rules, models, [&](auto a) { put_array(out, std::span(a.data(), a.size())); });
    for (std::size_t r = 0; r < rules; ++r)
        for (std::size_t m = 0; m < models; ++m) cd.time_stats(r, m, 0).serialize(out);
    stats.serialize(out);
    put_stored(out, cd.stored_chunks());
    const truth_stats& w = s.work;
    for (long v : {w.steps, w.rhs_evals, w.err_fails, w.restarts, w.systems, w.lane_steps})
        out.push_back(static_cast<std::uint64_t>(v));
    return out;
}

wire_chunk unpack_chunk(std::span<const std::uint64_t> in, const result_layout& l)
{
    if (take(in, "magic") != wire_magic) throw std::invalid_argument("chunk message: wrong magic word");
    const std::uint64_t index = take(in, "chunk index");
    if (index >= l.n_chunks())
        throw std::invalid_argument("chunk message: chunk " + std::to_string(index) + " of " +
                                    std::to_string(l.n_chunks()));
    wire_chunk w{chunk_data(l, index), {}};
    chunk_data& cd = w.data;
    const std::uint64_t size = take(in, "chunk size");
    const std::uint64_t rules = take(in, "rule count");
    const std::uint64_t n_dv = take(in, "control rule count");
    const std::uint64_t models = take(in, "model count");
    const std::uint64_t n_traj = take(in, "trajectory count");
    if (size != cd.size() || rules != l.rules.size() || models != l.models.size() || n_traj != cd.trajectory_count() ||
        (n_dv != 0 && n_dv != rules) || (n_dv != 0) != (l.control_slots > 0))
        throw std::invalid_argument("chunk message: chunk " + std::to_string(index) +
                                    " does not fit the layout (samples, rules, models or trajectories)");
    for_each_array(cd, rules, models, [&](auto a) { take_array(in, a); });
    for (std::size_t r = 0; r < rules; ++r)
        for (std::size_t m = 0; m < models; ++m) cd.time_stats(r, m, 0) = time_series_accumulator::deserialize(in);
    cd.set_statistics(result_statistics::deserialize(in, rules, models, n_dv != 0, l.precision_bits, l.groups()));
    cd.set_stored_chunks(take_stored(in));
    chunk_summary& s = w.summary;
    s.count = size;
    truth_stats& wk = s.work;
    for (long* v : {&wk.steps, &wk.rhs_evals, &wk.err_fails, &wk.restarts, &wk.systems, &wk.lane_steps})
        *v = static_cast<long>(take(in, "integrator work"));
    if (!in.empty()) throw std::invalid_argument("chunk message: " + std::to_string(in.size()) + " words too many");
    return w;
}

} // namespace relmc
