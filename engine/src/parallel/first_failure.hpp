// Work spread over OpenMP threads or tasks, with the first exception any part threw kept and rethrown once the work
// has ended (an exception must not leave a parallel region or a task). Private to engine/src: the result writer's
// deflate and finalize tasks (engine/src/results) and the single-case batches (engine/src/evaluate/case_batch.cpp).
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>

namespace relmc {

// The first exception of work spread over OpenMP threads or tasks, kept by run() (an exception must not leave a
// parallel region or a task) and rethrown by rethrow() once the work has ended.
class first_failure {
  public:
    template <class F> void run(F&& f) noexcept
    {
        try {
            f();
        } catch (...) {
#pragma omp critical(relmc_first_failure)
            if (!failure_) failure_ = std::current_exception();
        }
    }
    void rethrow() const
    {
        if (failure_) std::rethrow_exception(failure_);
    }

  private:
    std::exception_ptr failure_;
};

// f(i) for i in [0, n) on `threads` OpenMP threads (dynamic schedule); the first exception thrown is rethrown.
template <class F> inline void for_each_parallel(std::size_t n, int threads, F&& f)
{
    first_failure failure;
    const auto count = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, threads)) default(none) shared(f, count, failure)
    for (std::int64_t i = 0; i < count; ++i) failure.run([&] { f(static_cast<std::size_t>(i)); });
    failure.rethrow();
}

} // namespace relmc
