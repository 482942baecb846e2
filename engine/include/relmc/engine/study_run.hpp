// A study run into its result file, as `relmc run` does it and the Python module's relmc.run: the output's checks,
// the run estimate and its refusal, the output lock, the sink (new, overwritten or resumed) and its end. The MPI
// writer of engine/mpi runs its own loop between prepare_study_output and the sink's end; one process calls
// run_study_to_file.
#pragma once

#include "relmc/engine/output_file.hpp"
#include "relmc/engine/result_sink.hpp"
#include "relmc/engine/runner.hpp"
#include "relmc/engine/study.hpp"

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

namespace relmc {

// Bad input of a run that the user can fix (an existing file without force or resume, an unwritable path, a run
// refused by its estimate, a resume of another study); the CLI prints what() and exits with code 2.
class run_input_error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct study_output_request {
    std::filesystem::path out; //!< the result file
    std::string study_label;   //!< the study as the user named it, for messages (its path)
    bool force = false;        //!< overwrite an existing file
    bool resume = false;       //!< finish an interrupted run of the same study
    //! called with the run's estimate (run_estimate.hpp describe()) before anything is written; may be empty
    std::function<void(const std::string&)> on_estimate;
};

// What a run writes into: the output's lock (held until the run ends) and its sink; or nothing to do (a resumed file
// whose run is already complete: `complete` holds the message).
struct study_output {
    output_lock lock;
    std::unique_ptr<result_sink> sink;
    std::string complete;
};

// The checks, estimate, lock and sink before the first chunk (run_input_error for what the user can fix).
// `check_locked` runs under the lock before the sink opens the file (the CLI checks a resumed shard's attributes).
[[nodiscard]] study_output prepare_study_output(const study& st, const run_options& ro, const study_output_request& r,
                                                const std::function<void()>& check_locked = {});

// One process: prepare_study_output, run_study (chunks in `sink_wrapper`'s order if given: a sink that forwards to the
// result sink, e.g. to report progress), the sink's end, the lock's release. An already complete file gives a report
// with samples_done == samples_total and nothing run, and `complete` its message.
struct study_file_report {
    run_report report;
    std::string complete; //!< non-empty when the file was already complete (nothing ran)
};
[[nodiscard]] study_file_report
run_study_to_file(const study& st, const run_options& ro, const study_output_request& r,
                  const std::function<std::unique_ptr<chunk_sink>(chunk_sink&)>& sink_wrapper = {});

} // namespace relmc
