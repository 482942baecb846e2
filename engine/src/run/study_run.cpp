#include "relmc/engine/run/study_run.hpp"

#include "relmc/engine/results/hdf5_file.hpp"
#include "relmc/engine/results/result_file.hpp"
#include "relmc/engine/run/result_merge.hpp"
#include "relmc/engine/run/run_estimate.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <array>
#include <fstream>
#include <optional>
#include <string_view>
#include <system_error>

namespace relmc {

namespace {

// What a resume may continue: a relmc result file, of the same shard (a part records its shard when it is created)
// and written by this build (version.hpp engine_build) unless other_build. Reads the file: call it holding the
// output's lock, since a run still writing the file may be applying a checkpoint (hdf5_journal.hpp).
void check_resumable(const study_output_request& r)
{
    if (!r.resume) return;
    const std::filesystem::path& out = r.out;
    // HDF5's signature first, read by hand: the repair below opens the file for writing, which must never touch a
    // file that is not HDF5 at all (an empty file, a text file).
    std::array<char, 8> sig{};
    std::ifstream in(out, std::ios::binary);
    if (!in.read(sig.data(), sig.size()) || std::string_view(sig.data(), sig.size()) != "\211HDF\r\n\032\n")
        throw input_error(fmt::format("{}: cannot be resumed: not a relmc result file (no HDF5 signature); start it "
                                      "again with --force",
                                      out.string()));
    std::optional<shard_spec> stored;
    std::string build;
    try {
        stored = read_shard_attributes(out);
        build = other_build(out);
    } catch (const h5::error& e) {
        throw input_error(fmt::format("{}: cannot be resumed: not a readable relmc result file ({}); start it again "
                                      "with --force",
                                      out.string(), e.what()));
    }
    if (stored && *stored != r.shard)
        throw input_error(fmt::format("{}: is the part of shard {}; resume it with --shard {}", out.string(),
                                      to_string(*stored), to_string(*stored)));
    if (!stored && !r.shard.whole())
        throw input_error(fmt::format("{}: was written without --shard (the whole study); resume it without --shard {}",
                                      out.string(), to_string(r.shard)));
    if (!build.empty() && !r.other_build)
        throw input_error(fmt::format("{}: cannot be resumed by this build: {} (results are bit-identical only within "
                                      "one build; --force-build-mismatch resumes anyway)",
                                      out.string(), build));
}

} // namespace

study_output prepare_study_output(const study& st, const run_options& ro, const study_output_request& r)
{
    if (r.force && r.resume) throw input_error("--force and --resume exclude each other");
    study_output o;
    std::uint64_t existing_bytes = 0;
    try {
        check_output_path(r.out, r.resume);
        const run_estimate est = estimate_run(st, ro.threads, ro.chunk_samples, r.out);
        std::error_code ec;
        if (r.resume) existing_bytes = std::filesystem::file_size(r.out, ec);
        if (r.on_estimate) r.on_estimate(describe(est));
        if (const std::string why = refusal(est, st, existing_bytes); !why.empty())
            throw input_error(fmt::format("{}: {}", r.study_label, why));
        // The lock first: nothing below touches an existing file without it.
        o.lock = output_lock::acquire(r.out);
        if (!r.resume && !r.force && std::filesystem::exists(r.out))
            throw input_error(
                fmt::format("{}: exists; use --force to overwrite it or --resume to finish it", r.out.string()));
        check_resumable(r);
    } catch (const output_error& e) {
        throw input_error(e.what());
    }
    try {
        o.sink = std::make_unique<result_sink>(st, r.out, ro.chunk_samples, r.force, r.resume,
                                               ro.threads > 0 ? ro.threads : omp_get_max_threads(), r.shard);
    } catch (const result_already_complete& e) {
        o.complete = e.what();
    } catch (const result_file_error& e) {
        throw input_error(e.what());
    } catch (const output_error& e) {
        throw input_error(e.what());
    } catch (const h5::error& e) {
        if (!r.resume) throw;
        throw input_error(fmt::format("{}: damaged, cannot be resumed ({}); relmc info --verify names the damage, "
                                      "--force starts the run again",
                                      r.out.string(), e.what()));
    }
    return o;
}

study_file_report run_study_to_file(const study& st, const run_options& ro, const study_output_request& r,
                                    const std::function<std::unique_ptr<chunk_sink>(chunk_sink&)>& sink_wrapper)
{
    study_output o = prepare_study_output(st, ro, r);
    study_file_report rep;
    if (!o.complete.empty()) {
        rep.complete = o.complete;
        rep.report.samples_total = rep.report.samples_done = st.total_samples;
        return rep;
    }
    if (sink_wrapper) {
        const std::unique_ptr<chunk_sink> wrapped = sink_wrapper(*o.sink);
        rep.report = run_study(st, ro, *wrapped);
    } else {
        rep.report = run_study(st, ro, *o.sink);
    }
    o.sink.reset();
    o.lock.release();
    return rep;
}

} // namespace relmc
