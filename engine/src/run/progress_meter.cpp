#include "relmc/engine/run/progress_meter.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <string>
#include <unistd.h>

namespace relmc {

progress_meter::progress_meter(bool enabled, std::uint64_t total, std::uint64_t done)
    : enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0), total_(total), start_done_(done), done_(done),
      start_(clock::now()), last_(start_)
{
}

void progress_meter::advance(std::uint64_t n)
{
    done_ += n;
    if (!enabled_) return;
    const auto now = clock::now();
    const bool last = done_ >= total_;
    if (!last && now - last_ < (tty_ ? std::chrono::milliseconds(100) : std::chrono::seconds(5))) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done_ - start_done_) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    const double frac = total_ ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
    if (tty_) {
        constexpr int width = 30;
        const int filled = static_cast<int>(frac * width);
        fmt::print(stderr, "\r[{}{}] {}/{} samples  {:.0f}/s  ETA {:.0f} s   ", std::string(filled, '#'),
                   std::string(width - filled, '.'), done_, total_, rate, eta);
        if (last) fmt::print(stderr, "\n");
    } else {
        fmt::print(stderr, "relmc: {}/{} samples ({:.0f} %), {:.0f} samples/s, ETA {:.0f} s\n", done_, total_,
                   100.0 * frac, rate, eta);
    }
    std::fflush(stderr);
}

void progress_meter::interrupted() const
{
    if (enabled_ && tty_) fmt::print(stderr, "\n");
}

} // namespace relmc
