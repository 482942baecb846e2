#include "relmc/kernels/drift_metrics.hpp"

#include "relmc/kernels/constants.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace relmc {

namespace {

// a - b + 2 pi k with k chosen so that the result is within pi of `near`.
double continuous_difference(double a, double b, double near) noexcept
{
    const double d = a - b;
    return d - two_pi * std::nearbyint((d - near) / two_pi);
}

} // namespace

element_differences element_difference(const elements& chief, const elements& deputy,
                                       const element_differences& previous) noexcept
{
    const double M_C = mean_from_true(chief.f, chief.e);
    const double M_D = mean_from_true(deputy.f, deputy.e);
    return {continuous_difference(deputy.raan, chief.raan, previous.d_raan),
            continuous_difference(M_D + deputy.argp, M_C + chief.argp, previous.d_arglat),
            continuous_difference(M_D, M_C, previous.d_mean_anomaly)};
}

drift_metrics compute_drift_metrics(std::span<const double> t, std::span<const element_differences> diffs,
                                    std::span<const vec3> r_DC_H, double revolution_s) noexcept
{
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    drift_metrics m;
    const std::size_t n = t.size();
    m.revolutions = n == 0 ? 0 : static_cast<int>(std::floor(t[n - 1] / revolution_s + 1e-9));
    struct window {
        double raan = 0, arglat = 0, mean_anomaly = 0, y = 0, max_sep = 0;
        std::size_t count = 0;
    };
    std::vector<window> w(static_cast<std::size_t>(std::max(m.revolutions, 0)));
    for (std::size_t k = 0; k < n; ++k) {
        const auto j = static_cast<std::size_t>(std::floor(t[k] / revolution_s + 1e-12));
        if (j >= w.size()) continue;
        window& x = w[j];
        x.raan += diffs[k].d_raan;
        x.arglat += diffs[k].d_arglat;
        x.mean_anomaly += diffs[k].d_mean_anomaly;
        x.y += r_DC_H[k].y();
        x.max_sep = std::max(x.max_sep, r_DC_H[k].norm());
        ++x.count;
    }
    for (auto& x : w) {
        const double c = x.count ? static_cast<double>(x.count) : nan;
        x.raan /= c, x.arglat /= c, x.mean_anomaly /= c, x.y /= c;
    }
    if (w.empty()) {
        m.d_raan_first = m.d_arglat_first = m.d_mean_anomaly_first = nan;
    } else {
        m.d_raan_first = w.front().raan;
        m.d_arglat_first = w.front().arglat;
        m.d_mean_anomaly_first = w.front().mean_anomaly;
    }
    if (w.size() < 2) {
        m.d_raan_rate = m.d_arglat_rate = m.d_mean_anomaly_rate = m.along_track_rate = m.max_separation_rate = nan;
        return m;
    }
    const double N = static_cast<double>(w.size() - 1); // eq. (35): revolutions between the first and the last
    const window& a = w.front();
    const window& b = w.back();
    m.d_raan_rate = (b.raan - a.raan) / N;
    m.d_arglat_rate = (b.arglat - a.arglat) / N;
    m.d_mean_anomaly_rate = (b.mean_anomaly - a.mean_anomaly) / N;
    m.along_track_rate = (b.y - a.y) / N;
    m.max_separation_rate = (b.max_sep - a.max_sep) / N;
    return m;
}

} // namespace relmc
