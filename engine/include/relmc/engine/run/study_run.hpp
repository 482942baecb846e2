// A study run into its result file, as `relmc run` does it and the Python module's relmc.run: the output's checks,
// the run estimate and its refusal, the output lock, what a resume may continue, the sink (new, overwritten or
// resumed) and its end. The command's MPI writer runs its own loop between prepare_study_output and the sink's end;
// one process calls run_study_to_file.
#pragma once

#include "relmc/engine/evaluate/case_values.hpp"
#include "relmc/engine/results/output_file.hpp"
#include "relmc/engine/results/shard.hpp"
#include "relmc/engine/run/result_sink.hpp"
#include "relmc/engine/run/runner.hpp"
#include "relmc/engine/study/study.hpp"

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

namespace relmc {

struct study_output_request {
    std::filesystem::path out; //!< the result file
    std::string study_label;   //!< the study as the user named it, for messages (its path)
    bool force = false;        //!< overwrite an existing file (--force)
    bool resume = false;       //!< finish an interrupted run of the same study (--resume)
    bool other_build = false;  //!< resume a file another build wrote (--force-build-mismatch)
    shard_spec shard;          //!< the chunks to compute (--shard K/N)
    //! called with the run's estimate (run_estimate.hpp describe()) before anything is written; may be empty
    std::function<void(const std::string&)> on_estimate;
};

// What a run writes into: the output's lock (held until the run ends) and its sink; or nothing to do (a resumed file
// whose run is already complete: `complete` holds the message, sink is null).
struct study_output {
    output_lock lock;
    std::unique_ptr<result_sink> sink;
    std::string complete;
};

// The checks, estimate, lock and sink before the first chunk; input_error (one line naming the file or the flag)
// for what the user can fix: --force with --resume, an unwritable path, a run its estimate refuses, an existing file
// without --force or --resume, and for a resume a file that is no relmc result file, is damaged, is another shard's
// part, or was written by another build.
[[nodiscard]] study_output prepare_study_output(const study& st, const run_options& ro, const study_output_request& r);

// One process: prepare_study_output, run_study (through `sink_wrapper`'s sink if given: one that forwards to the
// result sink, e.g. to report progress), the sink's end, the lock's release. An already complete file runs nothing:
// the report has samples_done == samples_total and `complete` its message.
struct study_file_report {
    run_report report;
    std::string complete; //!< non-empty when the file was already complete (nothing ran)
};
[[nodiscard]] study_file_report
run_study_to_file(const study& st, const run_options& ro, const study_output_request& r,
                  const std::function<std::unique_ptr<chunk_sink>(chunk_sink&)>& sink_wrapper = {});

} // namespace relmc
