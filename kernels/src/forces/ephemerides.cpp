#include "relmc/kernels/forces/ephemerides.hpp"

#include "forces/ephemeris_lanes.hpp"

#include <erfa.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace relmc {

sun_moon_position sun_moon_series(const epoch& e, const mat3& c_ng, double t) noexcept
{
    const jd2 tt = tt_at(e, t);
    double pvh[2][3], pvb[2][3], pvm[2][3];
    eraEpv00(tt.jd1, tt.jd2, pvh, pvb); // status +1 (outside 1900-2100) excluded by parse_epoch_utc's year range
    eraMoon98(tt.jd1, tt.jd2, pvm);
    const vec3 sun_g(-pvh[0][0], -pvh[0][1], -pvh[0][2]);
    const vec3 moon_g(pvm[0][0], pvm[0][1], pvm[0][2]);
    return {astronomical_unit * (c_ng * sun_g), astronomical_unit * (c_ng * moon_g)};
}

sun_moon_ephemeris::sun_moon_ephemeris(const epoch& e, double t0, double t1) : epoch_(e)
{
    if (!(t0 <= t1))
        throw std::invalid_argument("sun_moon_ephemeris: span [" + std::to_string(t0) + ", " + std::to_string(t1) +
                                    "] s is empty or not a number");
    if (t1 - t0 > 200.0 * 365.25 * 86400.0)
        throw std::invalid_argument("sun_moon_ephemeris: span of " + std::to_string(t1 - t0) + " s over 200 years");
    k0_ = static_cast<long>(std::floor(t0 / segment_length));
    const long k1 = static_cast<long>(std::floor(t1 / segment_length));
    n_seg_ = static_cast<std::size_t>(k1 - k0_ + 1);
    c_.assign(n_seg_ * segment_stride, 0.0);
    const mat3 c_ng = gcrs_to_n(e);
    constexpr std::size_t N = n_coef;
    // Chebyshev-Gauss points x_j = cos(pi (j + 1/2) / N) and the interpolant's coefficients
    // c_n = (2 / N) sum_j f(x_j) cos(n pi (j + 1/2) / N), c_0 halved (exact for polynomials of degree < N).
    double x[N], cosnj[N][N];
    for (std::size_t j = 0; j < N; ++j) {
        const double a = std::numbers::pi * (static_cast<double>(j) + 0.5) / static_cast<double>(N);
        x[j] = std::cos(a);
        for (std::size_t n = 0; n < N; ++n) cosnj[n][j] = std::cos(static_cast<double>(n) * a);
    }
    for (std::size_t i = 0; i < n_seg_; ++i) {
        const double start = static_cast<double>(k0_ + static_cast<long>(i)) * segment_length;
        double f[6][N];
        for (std::size_t j = 0; j < N; ++j) {
            const sun_moon_position p = sun_moon_series(e, c_ng, start + 0.5 * segment_length * (1.0 + x[j]));
            for (int k = 0; k < 3; ++k) {
                f[k][j] = p.sun_N[k];
                f[3 + k][j] = p.moon_N[k];
            }
        }
        double* seg = c_.data() + i * segment_stride;
        for (std::size_t c = 0; c < 6; ++c)
            for (std::size_t n = 0; n < N; ++n) {
                double s = 0.0;
                for (std::size_t j = 0; j < N; ++j) s += f[c][j] * cosnj[n][j];
                seg[c * N + n] = (n == 0 ? 1.0 : 2.0) * s / static_cast<double>(N);
            }
    }
}

vec3 sun_moon_ephemeris::sun(double t) const noexcept
{
    double rs[3], rm[3];
    sun_moon_at<double>(*this, t, rs, rm);
    return {rs[0], rs[1], rs[2]};
}

vec3 sun_moon_ephemeris::moon(double t) const noexcept
{
    double rs[3], rm[3];
    sun_moon_at<double>(*this, t, rs, rm);
    return {rm[0], rm[1], rm[2]};
}

void sun_moon_lanes(const sun_moon_ephemeris& eph, const double (&t)[16], double (&r_sun)[3][16],
                    double (&r_moon)[3][16]) noexcept
{
    static_assert(simd::width == 16);
    simd::vd rs[3], rm[3];
    sun_moon_at<simd::vd>(eph, simd::load(t, 16), rs, rm);
    for (int j = 0; j < 3; ++j) {
        simd::store(r_sun[j], rs[j], 16);
        simd::store(r_moon[j], rm[j], 16);
    }
}

} // namespace relmc
