#include "relmc/engine/run/result_merge.hpp"

#include "relmc/engine/evaluate/trajectory_selection.hpp"
#include "relmc/engine/results/result_file.hpp"
#include "relmc/engine/results/shard.hpp"
#include "relmc/engine/results/version.hpp"
#include "relmc/engine/run/result_sink.hpp"
#include "relmc/engine/study/study.hpp"

#include <fmt/core.h>

#include <map>
#include <optional>
#include <vector>

namespace relmc {

namespace {

// What decides whether parts belong together.
struct part_identity {
    std::filesystem::path path;
    std::string engine_version, engine_commit, engine_build, study_text;
    result_layout layout;
    shard_spec shard;
};

// The build a file was written by (version.hpp engine_build); files from before it was recorded say so.
std::string recorded_build(hid_t root)
{
    return h5::has_attribute(root, "engine_build") ? h5::read_attribute_string(root, "engine_build")
                                                   : std::string("(not recorded)");
}

part_identity read_identity(const std::filesystem::path& p)
{
    if (!std::filesystem::is_regular_file(p)) throw merge_error(fmt::format("{}: no such file", p.string()));
    part_identity id;
    id.path = p;
    try {
        id.layout = read_result_layout(p); // refuses non-relmc files and other schema versions
        id.study_text = read_study_text(p);
        const std::optional<shard_spec> s = read_shard_attributes(p);
        if (!s) throw merge_error(fmt::format("{}: not a shard part (written without --shard K/N)", p.string()));
        id.shard = *s;
        h5::file f = h5::open_file_unlocked(p);
        id.engine_version = h5::read_attribute_string(f.id(), "engine_version");
        id.engine_commit = h5::read_attribute_string(f.id(), "engine_commit");
        id.engine_build = recorded_build(f.id());
    } catch (const result_file_error& e) {
        throw merge_error(e.what());
    } catch (const h5::error& e) {
        throw merge_error(fmt::format("{}: not a readable relmc result file: {}", p.string(), e.what()));
    }
    return id;
}

// Every part agrees with the first one, and with this program (its build too unless `other_build`).
void check_same_run(const std::vector<part_identity>& parts, bool other_build)
{
    const part_identity& a = parts.front();
    if (!other_build)
        for (const part_identity& b : parts)
            if (b.engine_build != engine_build())
                throw merge_error(fmt::format("{}: written by another build of relmc ({}), this is {}; merge with the "
                                              "build that wrote the parts, or --force-build-mismatch",
                                              b.path.string(), b.engine_build, engine_build()));
    if (a.engine_version != engine_version() || a.engine_commit != engine_commit())
        throw merge_error(fmt::format("{}: written by relmc {} ({}), this is relmc {} ({}); merge with the relmc that "
                                      "wrote the parts",
                                      a.path.string(), a.engine_version, a.engine_commit, engine_version(),
                                      engine_commit()));
    for (const part_identity& b : parts) {
        if (b.engine_version != a.engine_version || b.engine_commit != a.engine_commit)
            throw merge_error(fmt::format("{} and {} come from different relmc versions: {} ({}) and {} ({})",
                                          a.path.string(), b.path.string(), a.engine_version, a.engine_commit,
                                          b.engine_version, b.engine_commit));
        if (b.study_text != a.study_text)
            throw merge_error(fmt::format("{} and {} hold different studies (their /study/text differ)",
                                          a.path.string(), b.path.string()));
        if (!(b.layout == a.layout))
            throw merge_error(fmt::format("{} and {} have different layouts (chunk size, time grid or tables)",
                                          a.path.string(), b.path.string()));
        if (b.shard.count != a.shard.count)
            throw merge_error(fmt::format("{} is shard {} but {} is shard {}: parts of one split have the same N",
                                          a.path.string(), to_string(a.shard), b.path.string(), to_string(b.shard)));
    }
}

// One part per shard index 0..N-1.
std::vector<const part_identity*> order_by_shard(const std::vector<part_identity>& parts)
{
    const std::uint64_t n = parts.front().shard.count;
    std::vector<const part_identity*> by_index(n, nullptr);
    for (const part_identity& p : parts) {
        const part_identity*& slot = by_index[p.shard.index];
        if (slot != nullptr)
            throw merge_error(
                fmt::format("{} and {} are both shard {}", slot->path.string(), p.path.string(), to_string(p.shard)));
        slot = &p;
    }
    std::vector<std::uint64_t> missing;
    for (std::uint64_t k = 0; k < n; ++k)
        if (by_index[k] == nullptr) missing.push_back(k);
    if (!missing.empty()) {
        std::string list;
        for (std::size_t i = 0; i < missing.size() && i < 10; ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
        if (missing.size() > 10) list += ", ...";
        throw merge_error(fmt::format("{} of {} shards missing (K = {}): give every part_K.h5 of the split",
                                      missing.size(), n, list));
    }
    return by_index;
}

// The part's checkpoint holds exactly its shard's chunks, each marked written.
result_checkpoint complete_checkpoint(const part_identity& p, const h5::file& f)
{
    std::optional<result_checkpoint> cp = read_result_checkpoint(f, p.layout);
    const std::uint64_t n_chunks = p.layout.n_chunks();
    std::uint64_t owned = 0, have = 0;
    for (std::uint64_t c = 0; c < n_chunks; ++c) {
        const bool in = cp && cp->chunks[c];
        if (p.shard.owns(c)) {
            ++owned;
            have += in ? 1 : 0;
        } else if (in) {
            throw merge_error(
                fmt::format("{}: holds chunk {}, which is not one of shard {} (j mod N = K): the part was "
                            "resumed with another --shard",
                            p.path.string(), c, to_string(p.shard)));
        }
    }
    if (have != owned)
        throw merge_error(fmt::format("{}: shard {} is incomplete ({} of {} chunks); finish it with relmc run STUDY "
                                      "--shard {} --output {} --resume",
                                      p.path.string(), to_string(p.shard), have, owned, to_string(p.shard),
                                      p.path.string()));
    return cp ? std::move(*cp) : result_checkpoint{}; // no checkpoint: a shard without chunks (N > chunks)
}

} // namespace

std::string other_build(const std::filesystem::path& file)
{
    const h5::file f = h5::open_file_unlocked(file);
    const std::string version = h5::read_attribute_string(f.id(), "engine_version");
    const std::string commit = h5::read_attribute_string(f.id(), "engine_commit");
    const std::string build = recorded_build(f.id());
    if (version == engine_version() && commit == engine_commit() && build == engine_build()) return {};
    return fmt::format("written by relmc {} ({}) built {}; this is relmc {} ({}) built {}", version, commit, build,
                       engine_version(), engine_commit(), engine_build());
}

merge_report merge_result_parts(std::span<const std::filesystem::path> paths, const std::filesystem::path& output,
                                bool force, bool other_build)
{
    if (paths.empty()) throw merge_error("no part files given");
    std::vector<part_identity> parts;
    for (const auto& p : paths) parts.push_back(read_identity(p));
    check_same_run(parts, other_build);
    const std::vector<const part_identity*> by_index = order_by_shard(parts);
    for (const part_identity* p : by_index) {
        try {
            verify_result_file(p->path);
        } catch (const result_file_error& e) {
            throw merge_error(e.what());
        }
        const h5::file f = h5::open_file_unlocked(p->path);
        (void)complete_checkpoint(*p, f);
    }

    // The joined file is the one a one-process run of the study writes: the same layout and metadata.
    const part_identity& first = *by_index.front();
    const study st =
        with_trajectory_selection(parse_study_text(first.study_text, first.path.string() + ":/study/text"));
    const result_layout layout = study_result_layout(st, first.layout.chunk_size);
    if (!(layout == first.layout))
        throw merge_error(
            fmt::format("{}: its layout is not the one its study gives (file modified?)", first.path.string()));
    writer_options wo;
    wo.force = force;
    result_writer out = result_writer::create(output, layout, study_result_metadata(st), wo);
    merge_report rep;
    const std::size_t n_metrics = layout.time_metrics.size();
    for (const part_identity* p : by_index) {
        const h5::file f = h5::open_file_unlocked(p->path);
        result_checkpoint cp = complete_checkpoint(*p, f);
        bool first_chunk = true;
        for (std::uint64_t c = p->shard.index; c < layout.n_chunks(); c += p->shard.count) {
            chunk_data cd = read_result_chunk(f, layout, c);
            if (first_chunk) {
                for (std::size_t r = 0; r < layout.rules.size(); ++r)
                    for (std::size_t m = 0; m < layout.models.size(); ++m)
                        for (std::size_t k = 0; k < n_metrics; ++k)
                            cd.time_stats(r, m, k) =
                                std::move(cp.series[(r * layout.models.size() + m) * n_metrics + k]);
                first_chunk = false;
            }
            out.append(cd);
            ++rep.chunks;
            rep.samples += cd.size();
        }
        ++rep.parts;
    }
    out.finalize();
    out.close();
    return rep;
}

} // namespace relmc
