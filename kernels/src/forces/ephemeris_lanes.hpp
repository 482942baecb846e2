// Sun and Moon positions per lane from a sun_moon_ephemeris table (ephemerides.hpp), for the truth's force lanes:
// each lane at its own time, segment looked up per lane, Chebyshev series by Clenshaw's recurrence.
//
// Determinism: a lane's coefficients are those of its own segment, read either by broadcast (every lane in the same
// segment, the common case) or by a per-lane gather; both give the same numbers, and the arithmetic after is the
// same, so a lane's bits depend on its own time only. Lanes outside [t_begin, t_end] are clamped to it.
#pragma once

#include "core/lane_ops.hpp"
#include "relmc/kernels/forces/ephemerides.hpp"

#include <cmath>
#include <cstddef>

namespace relmc {
namespace {

template <class T> inline void sun_moon_at(const sun_moon_ephemeris& eph, const T& t, T r_sun[3], T r_moon[3]) noexcept
{
    constexpr std::size_t W = lane_count_v<T>;
    constexpr std::size_t N = sun_moon_ephemeris::n_coef;
    constexpr std::size_t S = sun_moon_ephemeris::segment_stride;
    constexpr double L = sun_moon_ephemeris::segment_length;
    const double tb = eph.t_begin(), te = eph.t_end();
    const long k0 = eph.first_segment();
    const std::size_t last = eph.segment_count() - 1;
    const double* coef = eph.coefficients();

    std::size_t seg[W];
    alignas(64) double tcl[W], st[W];
    bool same = true;
    for (std::size_t l = 0; l < W; ++l) {
        double tl = lane_get(t, l);
        tl = tl < tb ? tb : (tl > te ? te : tl);
        if (std::isnan(tl)) tl = tb; // a NaN time reads segment 0 (its result is NaN-free but meaningless)
        const long k = static_cast<long>(std::floor(tl / L)) - k0;
        const std::size_t i = k < 0 ? 0 : (static_cast<std::size_t>(k) > last ? last : static_cast<std::size_t>(k));
        seg[l] = i;
        same = same && i == seg[0];
        tcl[l] = tl;
        st[l] = static_cast<double>(k0 + static_cast<long>(i)) * L;
    }
    const T tau = (lane_load<T>(tcl) - lane_load<T>(st)) * (2.0 / L) - 1.0;
    const T tau2 = 2.0 * tau;
    for (std::size_t c = 0; c < 6; ++c) {
        T cf[N];
        if (same) {
            const double* p = coef + seg[0] * S + c * N;
            for (std::size_t n = 0; n < N; ++n) cf[n] = T(p[n]);
        } else {
            alignas(64) double g[N][W];
            for (std::size_t l = 0; l < W; ++l) {
                const double* p = coef + seg[l] * S + c * N;
                for (std::size_t n = 0; n < N; ++n) g[n][l] = p[n];
            }
            for (std::size_t n = 0; n < N; ++n) cf[n] = lane_load<T>(g[n]);
        }
        // Clenshaw: b_k = c_k + 2 tau b_{k+1} - b_{k+2}, p = c_0 + tau b_1 - b_2.
        T b1 = cf[N - 1], b2 = T(0.0 * tau);
        for (std::size_t n = N - 2; n >= 1; --n) {
            const T b0 = cf[n] + tau2 * b1 - b2;
            b2 = b1;
            b1 = b0;
        }
        const T p = cf[0] + tau * b1 - b2;
        if (c < 3)
            r_sun[c] = p;
        else
            r_moon[c - 3] = p;
    }
}

} // namespace
} // namespace relmc
