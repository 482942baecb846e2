// truth_drift (engine/src/truth/truth_drift.hpp): the drift metrics of a truth batch, with the chain of element
// differences evaluated at a stride between the outputs the metrics read, must equal those of the chain evaluated at
// every output (element_differences_batch output by output, then compute_drift_metrics of the whole series), bit for
// bit. Reference states: two-body Kepler orbits (kepler_advance), which need no integrator; each lane's deputy has its
// own semi-major axis so that M_D - M_C turns at a chosen rate.
#include "truth/truth_drift.hpp"

#include "relmc/kernels/core/elements.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

using namespace relmc;

namespace {

constexpr double chief_a = 7.0e6; //!< [m]

// n lanes over `revolutions` chief periods at 64 outputs each; lane i's deputy has mean motion ratio[i] times the
// chief's, both with eccentricity e.
struct batch {
    truth_batch_result tr;
    std::vector<std::vector<double>> lane_t;
    std::vector<double> periods;
};

batch make_batch(const constants& c, const std::vector<double>& ratio, double e, int revolutions)
{
    batch b;
    const std::size_t n = ratio.size();
    const std::size_t K = 64 * static_cast<std::size_t>(revolutions) + 1;
    const double T = two_pi / mean_motion(chief_a, c.mu);
    b.tr.resize(n, K);
    b.lane_t.assign(n, std::vector<double>(K));
    b.periods.assign(n, T);
    for (std::size_t i = 0; i < n; ++i) {
        const elements chief0{chief_a, e, 0.9, 0.3, 0.5 + 0.1 * static_cast<double>(i), 0.2};
        elements deputy0 = chief0;
        deputy0.a = chief_a * std::pow(ratio[i], -2.0 / 3.0);
        deputy0.raan += 1e-4;
        deputy0.i += 2e-4;
        for (std::size_t k = 0; k < K; ++k) {
            const double t = T * static_cast<double>(k) / 64.0;
            b.lane_t[i][k] = t;
            const state6 rc = cartesian_from_elements(kepler_advance(chief0, c.mu, t), c.mu);
            const state6 rd = cartesian_from_elements(kepler_advance(deputy0, c.mu, t), c.mu);
            for (std::size_t j = 0; j < 6; ++j) {
                b.tr.chief_N[6 * n * k + j * n + i] = rc[static_cast<int>(j)];
                b.tr.rel_N[6 * n * k + j * n + i] = rd[static_cast<int>(j)] - rc[static_cast<int>(j)];
                // The metrics' along-track and separation terms read rel_H; any smooth series does.
                b.tr.rel_H[6 * n * k + j * n + i] = (rd[static_cast<int>(j)] - rc[static_cast<int>(j)]) * 0.5;
            }
        }
    }
    return b;
}

// The every-output chain.
std::vector<drift_metrics> reference(const constants& c, const batch& b)
{
    const std::size_t n = b.tr.n, K = b.tr.m;
    std::vector<double> d(3 * n, 0.0);
    std::vector<std::vector<element_differences>> diffs(n, std::vector<element_differences>(K));
    for (std::size_t k = 0; k < K; ++k) {
        element_differences_batch(c.mu, b.tr.block(b.tr.chief_N, k), b.tr.block(b.tr.rel_N, k), soa_cview{d, n},
                                  soa_view{d, n});
        for (std::size_t i = 0; i < n; ++i) diffs[i][k] = {d[i], d[n + i], d[2 * n + i]};
    }
    std::vector<drift_metrics> out(n);
    for (std::size_t i = 0; i < n; ++i) {
        std::vector<vec3> r(K);
        for (std::size_t k = 0; k < K; ++k) r[k] = b.tr.lane(b.tr.rel_H, k, i).head<3>();
        out[i] = compute_drift_metrics(b.lane_t[i], diffs[i], r, b.periods[i]);
    }
    return out;
}

void expect_same_bits(const drift_metrics& a, const drift_metrics& b, std::size_t lane)
{
    const double x[] = {a.d_raan_first,         a.d_raan_rate,         a.d_arglat_first,   a.d_arglat_rate,
                        a.d_mean_anomaly_first, a.d_mean_anomaly_rate, a.along_track_rate, a.max_separation_rate};
    const double y[] = {b.d_raan_first,         b.d_raan_rate,         b.d_arglat_first,   b.d_arglat_rate,
                        b.d_mean_anomaly_first, b.d_mean_anomaly_rate, b.along_track_rate, b.max_separation_rate};
    for (std::size_t j = 0; j < 8; ++j)
        EXPECT_EQ(std::memcmp(&x[j], &y[j], sizeof(double)), 0)
            << "lane " << lane << " metric " << j << ": " << x[j] << " vs " << y[j];
    EXPECT_EQ(a.revolutions, b.revolutions);
}

void check(const constants& c, const batch& b)
{
    std::unique_ptr<bool[]> valid(new bool[b.tr.n]);
    for (std::size_t i = 0; i < b.tr.n; ++i) valid[i] = true;
    const std::vector<drift_metrics> got =
        truth_drift(c, b.tr, b.lane_t, b.periods, std::span<const bool>(valid.get(), b.tr.n));
    const std::vector<drift_metrics> want = reference(c, b);
    for (std::size_t i = 0; i < b.tr.n; ++i) expect_same_bits(got[i], want[i], i);
}

} // namespace

// A slowly drifting formation (the studies' case: the stride is never refined) and two deputies whose M_D - M_C
// turns fast: by 0.6 rad short of a whole turn per stride of 16 outputs (ratio 4.618: 3.618 turns per revolution,
// 0.36 rad per output), which a stride without the step test would alias by a turn, and by 1.2 turns per revolution.
// Wrong strides move d_mean_anomaly_rate and d_arglat_rate by multiples of 2 pi / 5.
TEST(TruthDrift, EqualsEveryOutputChainElliptic)
{
    const constants c = egm2008;
    check(c, make_batch(c, {1.0 + 1e-6, 4.618, 2.2}, 0.1, 6));
}

// Near-circular orbits (e = 1e-3 < bridge_min_e): every output is evaluated. The deputy of ratio 4.968 (3.968 turns
// per revolution, 0.05 rad short of a whole turn per stride) wraps by less than the step test's pi/8, so only that
// rule keeps it (no lane of this batch turns fast enough for the step test, which refines the whole batch).
TEST(TruthDrift, EqualsEveryOutputChainNearCircular)
{
    const constants c = egm2008;
    check(c, make_batch(c, {1.0 + 1e-6, 4.968}, 1e-3, 6));
}

// A batch of one revolution (no rates) and of an odd lane count (not a multiple of the vector width).
TEST(TruthDrift, ShortAndOddBatches)
{
    const constants c = egm2008;
    check(c, make_batch(c, {1.0 + 1e-6}, 0.1, 1));
    check(c,
          make_batch(
              c, {1.0 + 1e-6, 1.01, 0.99, 1.001, 1.0, 1.02, 0.98, 1.03, 0.97, 1.1, 0.9, 1.2, 0.8, 1.3, 0.7, 1.4, 0.6},
              0.1, 3));
}
