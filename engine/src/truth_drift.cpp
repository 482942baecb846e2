#include "truth_drift.hpp"

#include <cstddef>
#include <limits>

namespace relmc {

drift_metrics nan_drift() noexcept
{
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    drift_metrics d;
    d.d_raan_first = d.d_raan_rate = d.d_arglat_first = d.d_arglat_rate = nan;
    d.d_mean_anomaly_first = d.d_mean_anomaly_rate = d.along_track_rate = d.max_separation_rate = nan;
    return d;
}

std::vector<drift_metrics> truth_drift(const constants& c, const truth_batch_result& tr,
                                       std::span<const std::vector<double>> lane_t, std::span<const double> periods,
                                       std::span<const bool> valid)
{
    const std::size_t n = tr.n;
    const std::size_t K = tr.m;
    // The differences at output k continue those at k - 1 (3 x n: d_raan, d_arglat, d_mean_anomaly), from 0 at k = 0
    // as element_difference's chain.
    std::vector<double> diffs(3 * n * K);
    const std::vector<double> zero(3 * n, 0.0);
    for (std::size_t k = 0; k < K; ++k) {
        const std::span<const double> previous =
            k == 0 ? std::span<const double>(zero) : std::span<const double>(diffs).subspan(3 * n * (k - 1), 3 * n);
        element_differences_batch(c.mu, tr.block(tr.chief_N, k), tr.block(tr.rel_N, k), soa_cview{previous, n},
                                  soa_view{std::span<double>(diffs).subspan(3 * n * k, 3 * n), n});
    }
    std::vector<drift_metrics> out(n);
    std::vector<element_differences> lane_diffs(K);
    std::vector<vec3> r(K);
    for (std::size_t i = 0; i < n; ++i) {
        if (!valid[i]) {
            out[i] = nan_drift();
            continue;
        }
        for (std::size_t k = 0; k < K; ++k) {
            const double* d = diffs.data() + 3 * n * k;
            lane_diffs[k] = {d[i], d[n + i], d[2 * n + i]};
            r[k] = tr.lane(tr.rel_H, k, i).head<3>();
        }
        out[i] = compute_drift_metrics(lane_t[i], lane_diffs, r, periods[i]);
    }
    return out;
}

} // namespace relmc
