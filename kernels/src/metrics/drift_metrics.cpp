#include "relmc/kernels/metrics/drift_metrics.hpp"

#include "core/elements_simd.hpp"
#include "core/lane_ops.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/vector_math.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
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

// The three angles of one spacecraft the differences are made of, in vector lanes: raan, the mean argument of
// latitude M + argp and the mean anomaly M, each in some revolution (the differences are wrapped afterwards).
// Same geometry as elements_from_cartesian: the node line from h (the X axis for an equatorial orbit), argp = 0 for
// a circular one; M from f through the half-angle form of elements_simd.hpp.
struct mean_angles {
    simd::vd raan, arglat, mean_anomaly;
};

mean_angles mean_angles_of(const simd::vd (&rv)[6], double mu) noexcept
{
    using simd::vd;
    const vd rx = rv[0], ry = rv[1], rz = rv[2], vx = rv[3], vy = rv[4], vz = rv[5];
    const vd hx = ry * vz - rz * vy, hy = rz * vx - rx * vz, hz = rx * vy - ry * vx;
    const vd rn = simd::sqrt(rx * rx + ry * ry + rz * rz);
    const vd hn = simd::sqrt(hx * hx + hy * hy + hz * hz);
    // Eccentricity vector (v x h) / mu - r / |r|.
    const vd ex = (vy * hz - vz * hy) / mu - rx / rn;
    const vd ey = (vz * hx - vx * hz) / mu - ry / rn;
    const vd ez = (vx * hy - vy * hx) / mu - rz / rn;
    const vd e = simd::sqrt(ex * ex + ey * ey + ez * ez);
    // Node line z x h = (-h_y, h_x, 0); n_hat its unit vector, X for an equatorial orbit.
    const vd node_n = simd::sqrt(hx * hx + hy * hy);
    const vd equatorial_limit = 1e-14 * hn;
    const vd safe_node = where_lt(equatorial_limit, node_n, node_n, vd(1.0));
    const vd nx = where_lt(equatorial_limit, node_n, -hy / safe_node, vd(1.0));
    const vd ny = where_lt(equatorial_limit, node_n, hx / safe_node, vd(0.0));
    mean_angles out;
    out.raan = where_lt(equatorial_limit, node_n, simd::atan2(hx, -hy), vd(0.0));
    // m_hat = h_hat x n_hat (n_hat has no z component).
    const vd mx = -(hz / hn) * ny, my = (hz / hn) * nx, mz = (hx * ny - hy * nx) / hn;
    const vd u = simd::atan2(rx * mx + ry * my + rz * mz, rx * nx + ry * ny);
    const vd argp = where_lt(vd(1e-14), e, simd::atan2(ex * mx + ey * my + ez * mz, ex * nx + ey * ny), vd(0.0));
    const vd f = u - argp;
    const simd::sincos_result sf = simd::sincos(f);
    const vd E = simd::eccentric_from_true(f, sf.s, sf.c, e);
    // sin E = sqrt(1 - e^2) sin f / (1 + e cos f).
    const vd sin_E = simd::sqrt((1.0 - e) * (1.0 + e)) * sf.s / (1.0 + e * sf.c);
    out.mean_anomaly = E - e * sin_E;
    out.arglat = out.mean_anomaly + argp;
    return out;
}

// Revolution of grid time t, the window it belongs to, and the complete revolutions of a grid ending at t_last
// (drift_metrics.hpp).
std::size_t revolution_of(double t, double revolution_s) noexcept
{
    return static_cast<std::size_t>(std::floor(t / revolution_s + 1e-12));
}

int complete_revolutions(double t_last, double revolution_s) noexcept
{
    return static_cast<int>(std::floor(t_last / revolution_s + 1e-9));
}

// continuous_difference in vector lanes.
simd::vd continuous_difference(simd::vd a, simd::vd b, simd::vd near) noexcept
{
    const simd::vd d = a - b;
    return d - two_pi * simd::nearbyint((d - near) * (1.0 / two_pi));
}

} // namespace

void element_differences_batch(double mu, soa_cview chief_N, soa_cview rel_N, soa_cview previous, soa_view out) noexcept
{
    using simd::vd;
    const std::size_t n = chief_N.n;
    for (std::size_t i0 = 0; i0 < n; i0 += simd::width) {
        const std::size_t m = std::min(simd::width, n - i0);
        vd chief[6], deputy[6];
        for (std::size_t j = 0; j < 6; ++j) {
            chief[j] = simd::load(chief_N.comp(j) + i0, m);
            deputy[j] = chief[j] + simd::load(rel_N.comp(j) + i0, m);
        }
        const mean_angles C = mean_angles_of(chief, mu);
        const mean_angles D = mean_angles_of(deputy, mu);
        const vd prev_raan = simd::load(previous.comp(0) + i0, m);
        const vd prev_arglat = simd::load(previous.comp(1) + i0, m);
        const vd prev_mean = simd::load(previous.comp(2) + i0, m);
        simd::store(out.comp(0) + i0, continuous_difference(D.raan, C.raan, prev_raan), m);
        simd::store(out.comp(1) + i0, continuous_difference(D.arglat, C.arglat, prev_arglat), m);
        simd::store(out.comp(2) + i0, continuous_difference(D.mean_anomaly, C.mean_anomaly, prev_mean), m);
    }
}

element_differences element_difference(const elements& chief, const elements& deputy,
                                       const element_differences& previous) noexcept
{
    const double M_C = mean_from_true(chief.f, chief.e);
    const double M_D = mean_from_true(deputy.f, deputy.e);
    return {continuous_difference(deputy.raan, chief.raan, previous.d_raan),
            continuous_difference(M_D + deputy.argp, M_C + chief.argp, previous.d_arglat),
            continuous_difference(M_D, M_C, previous.d_mean_anomaly)};
}

void drift_points_used(std::span<const double> t, double revolution_s, std::span<std::uint8_t> used) noexcept
{
    const std::size_t n = t.size();
    if (n == 0) return;
    const int revolutions = complete_revolutions(t[n - 1], revolution_s);
    if (revolutions <= 0) return;
    const auto last = static_cast<std::size_t>(revolutions - 1);
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t j = revolution_of(t[k], revolution_s);
        if (j == 0 || j == last) used[k] = 1;
    }
}

drift_metrics compute_drift_metrics(std::span<const double> t, std::span<const element_differences> diffs,
                                    std::span<const vec3> r_DC_H, double revolution_s) noexcept
{
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    drift_metrics m;
    const std::size_t n = t.size();
    m.revolutions = n == 0 ? 0 : complete_revolutions(t[n - 1], revolution_s);
    struct window {
        double raan = 0, arglat = 0, mean_anomaly = 0, y = 0, max_sep = 0;
        std::size_t count = 0;
    };
    std::vector<window> w(static_cast<std::size_t>(std::max(m.revolutions, 0)));
    // Only the first and the last window enter the metrics (eq. (35)); the others stay empty (drift_points_used).
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t j = revolution_of(t[k], revolution_s);
        if (j >= w.size() || (j != 0 && j + 1 != w.size())) continue;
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
