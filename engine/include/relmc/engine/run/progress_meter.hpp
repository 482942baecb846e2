// Progress of a run on stderr: a bar redrawn in place on a terminal, a plain line every few seconds otherwise.
// Used by the run loops of one process (runner.cpp) and of the MPI writer rank (engine/mpi).
#pragma once

#include <chrono>
#include <cstdint>

namespace relmc {

class progress_meter {
  public:
    // total: samples of the run; done: samples already complete before it starts (a resumed run).
    progress_meter(bool enabled, std::uint64_t total, std::uint64_t done);

    // n more samples complete; redraws when due (and always at the last one).
    void advance(std::uint64_t n);
    // Ends the bar's line after an interruption (terminal only).
    void interrupted() const;

  private:
    using clock = std::chrono::steady_clock;
    bool enabled_, tty_;
    std::uint64_t total_, start_done_, done_;
    clock::time_point start_, last_;
};

} // namespace relmc
