#include "relmc/kernels/metrics/error_metrics.hpp"

#include <cmath>
#include <limits>

namespace relmc {

error_summary summarize_errors(std::span<const double> err) noexcept
{
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    if (err.empty()) return {nan, nan, nan};
    error_summary s{0.0, 0.0, err.back()};
    double sum_sq = 0.0;
    bool bad = false;
    for (double e : err) {
        bad = bad || !std::isfinite(e);
        s.max = e > s.max ? e : s.max; // std::fmax is a libm call; a NaN e makes the result NaN below anyway
        sum_sq += e * e;
    }
    if (bad) return {nan, nan, nan};
    s.rms = std::sqrt(sum_sq / static_cast<double>(err.size()));
    return s;
}

error_summary normalized(const error_summary& s, double scale) noexcept
{
    if (scale == 0.0) {
        constexpr double nan = std::numeric_limits<double>::quiet_NaN();
        return {nan, nan, nan};
    }
    return {s.max / scale, s.rms / scale, s.final / scale};
}

} // namespace relmc
