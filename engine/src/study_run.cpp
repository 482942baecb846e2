#include "relmc/engine/study_run.hpp"

#include "relmc/engine/result_file.hpp"
#include "relmc/engine/run_estimate.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <system_error>

namespace relmc {

study_output prepare_study_output(const study& st, const run_options& ro, const study_output_request& r,
                                  const std::function<void()>& check_locked)
{
    if (r.force && r.resume) throw run_input_error("--force and --resume exclude each other");
    study_output o;
    std::uint64_t existing_bytes = 0;
    try {
        check_output_path(r.out, r.resume);
        const run_estimate est = estimate_run(st, ro.threads, ro.chunk_samples, r.out);
        std::error_code ec;
        if (r.resume) existing_bytes = std::filesystem::file_size(r.out, ec);
        if (r.on_estimate) r.on_estimate(describe(est));
        if (const std::string why = refusal(est, st, existing_bytes); !why.empty())
            throw run_input_error(fmt::format("{}: {}", r.study_label, why));
        // The lock first: nothing below touches an existing file without it.
        o.lock = output_lock::acquire(r.out);
        if (!r.resume && !r.force && std::filesystem::exists(r.out))
            throw run_input_error(
                fmt::format("{}: exists; use --force to overwrite it or --resume to finish it", r.out.string()));
        if (check_locked) check_locked();
    } catch (const output_error& e) {
        throw run_input_error(e.what());
    }
    try {
        o.sink = std::make_unique<result_sink>(st, r.out, ro.chunk_samples, r.force, r.resume,
                                               ro.threads > 0 ? ro.threads : omp_get_max_threads());
    } catch (const result_already_complete& e) {
        o.complete = e.what();
    } catch (const result_file_error& e) {
        throw run_input_error(e.what());
    } catch (const output_error& e) {
        throw run_input_error(e.what());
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
