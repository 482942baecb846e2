#include "truth/truth_drift.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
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

namespace {

// The chain of differences is evaluated at every bridge_stride-th output between the outputs the metrics read (a
// quarter revolution at the studies' 64 points per orbit) instead of at every output: an evaluated difference is
// d - 2 pi k with k chosen to stay within pi of the previous evaluated one (element_differences_batch), so it has
// the bits of the every-output chain as long as that chain picks the same k, i.e. as long as no difference turns by
// about pi within the stride. A stretch over which any lane's difference moved by more than bridge_max_step [rad]
// between its two ends is evaluated again at every output. Batches with a near-circular orbit are always evaluated
// at every output: the perigee, hence M, is ill-conditioned there (d omega = |d e| / e, and J2's short-period terms
// alone move e by ~1e-3 within a revolution), so M_D - M_C can wind by whole turns within a stride, which the step
// test cannot see (measured: with the stride on the circular half of bench/studies/truth_dominated.toml, 72 of
// 512 d_mean_anomaly_rate per rule moved by whole multiples of 2 pi / 49; with this rule none did).
// tests/engine/truth/test_truth_drift.cpp: the metrics equal those of the every-output chain.
constexpr std::size_t bridge_stride = 16;
constexpr double bridge_max_step = pi / 8;
constexpr double bridge_min_e = 1e-2; //!< [-] below this (chief or deputy, first or last output): every output

// Whether any valid lane's chief or deputy has an eccentricity below bridge_min_e at output k.
bool near_circular(const constants& c, const truth_batch_result& tr, std::span<const bool> valid, std::size_t k)
{
    for (std::size_t i = 0; i < tr.n; ++i) {
        if (!valid[i]) continue;
        const state6 chief = tr.lane(tr.chief_N, k, i);
        const state6 deputy = chief + tr.lane(tr.rel_N, k, i);
        if (!(elements_from_cartesian(chief, c.mu).e >= bridge_min_e) ||
            !(elements_from_cartesian(deputy, c.mu).e >= bridge_min_e))
            return true;
    }
    return false;
}

} // namespace

std::vector<drift_metrics> truth_drift(const constants& c, const truth_batch_result& tr,
                                       std::span<const std::vector<double>> lane_t, std::span<const double> periods,
                                       std::span<const bool> valid)
{
    const std::size_t n = tr.n;
    const std::size_t K = tr.m;
    std::vector<drift_metrics> out(n);
    if (K == 0) {
        for (std::size_t i = 0; i < n; ++i)
            out[i] = valid[i] ? compute_drift_metrics(lane_t[i], {}, {}, periods[i]) : nan_drift();
        return out;
    }
    // The outputs any valid lane's metrics read (drift_points_used), and where their differences are kept.
    std::vector<std::uint8_t> used(K, 0);
    for (std::size_t i = 0; i < n; ++i)
        if (valid[i]) drift_points_used(lane_t[i], periods[i], used);
    std::vector<std::size_t> slot(K, 0);
    std::size_t n_used = 0;
    for (std::size_t k = 0; k < K; ++k)
        if (used[k] != 0) slot[k] = n_used++;
    std::vector<double> kept(3 * n * n_used);
    // The differences at the last evaluated output (3 x n: d_raan, d_arglat, d_mean_anomaly), from 0 before output 0
    // as element_difference's chain, and those at the next one.
    std::vector<double> last(3 * n, 0.0), next(3 * n);
    const auto evaluate = [&](std::size_t k, std::vector<double>& into) {
        element_differences_batch(c.mu, tr.block(tr.chief_N, k), tr.block(tr.rel_N, k), soa_cview{last, n},
                                  soa_view{into, n});
    };
    const auto keep = [&](std::size_t k) {
        if (used[k] != 0)
            std::copy(last.begin(), last.end(), kept.begin() + static_cast<std::ptrdiff_t>(3 * n * slot[k]));
    };
    evaluate(0, last);
    keep(0);
    const std::size_t stride = near_circular(c, tr, valid, 0) || near_circular(c, tr, valid, K - 1) ? 1 : bridge_stride;
    for (std::size_t k = 0; k + 1 < K;) {
        std::size_t q = std::min(k + stride, K - 1);
        for (std::size_t j = k + 1; j < q; ++j) {
            if (used[j] != 0) {
                q = j;
                break;
            }
        }
        evaluate(q, next);
        bool smooth = true;
        for (std::size_t r = 0; r < 3 * n && q > k + 1; ++r)
            smooth = smooth && !(std::fabs(next[r] - last[r]) > bridge_max_step);
        if (smooth) {
            last.swap(next);
        } else {
            for (std::size_t j = k + 1; j <= q; ++j) evaluate(j, last); // out may alias previous
        }
        keep(q);
        k = q;
    }
    std::vector<element_differences> lane_diffs(K);
    std::vector<vec3> r(K);
    for (std::size_t i = 0; i < n; ++i) {
        if (!valid[i]) {
            out[i] = nan_drift();
            continue;
        }
        for (std::size_t k = 0; k < K; ++k) {
            if (used[k] == 0) continue;
            const double* d = kept.data() + 3 * n * slot[k];
            lane_diffs[k] = {d[i], d[n + i], d[2 * n + i]};
            r[k] = tr.lane(tr.rel_H, k, i).head<3>();
        }
        out[i] = compute_drift_metrics(lane_t[i], lane_diffs, r, periods[i]);
    }
    return out;
}

} // namespace relmc
