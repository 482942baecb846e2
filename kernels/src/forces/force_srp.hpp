// Solar radiation pressure (cannonball, Earth shadow) on the chief and the deputy-minus-chief difference, for
// forces.cpp's all_forces; the model, its sources and the differential form are stated in srp.hpp.
#pragma once

#include "core/force_terms.hpp"
#include "core/lane_ops.hpp"
#include "relmc/kernels/forces/srp.hpp"

#include <numbers>

namespace relmc {
namespace {

// acos and asin from atan2 and sqrt (the only vector transcendental at hand), arguments clamped to [-1, 1].
template <class T> inline T lacos(const T& z) noexcept
{
    const T zc = lane_min(lane_max(z, T(-1.0 + 0.0 * z)), T(1.0 + 0.0 * z));
    return latan2(vsqrt(T(lane_max(T(1.0 - zc * zc), T(0.0 * z)))), zc);
}
template <class T> inline T lasin(const T& z) noexcept
{
    const T zc = lane_min(lane_max(z, T(-1.0 + 0.0 * z)), T(1.0 + 0.0 * z));
    return latan2(zc, vsqrt(T(lane_max(T(1.0 - zc * zc), T(0.0 * z)))));
}

// Shadow function at r (geocentric) with s = r_sun - r, |s| = sn, the Sun at r_sun.
template <class T>
inline T shadow_lanes(const srp_model& m, const T r[3], const T s[3], const T& sn, const T r_sun[3]) noexcept
{
    const T zero = T(0.0 * sn), one = T(1.0 + 0.0 * sn);
    if (m.shadow == shadow_model::none) return one;
    const T r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    if (m.shadow == shadow_model::cylindrical) {
        const T rs2 = r_sun[0] * r_sun[0] + r_sun[1] * r_sun[1] + r_sun[2] * r_sun[2];
        const T proj = (r[0] * r_sun[0] + r[1] * r_sun[1] + r[2] * r_sun[2]) / vsqrt(rs2);
        const T perp2 = r2 - proj * proj;
        const double re2 = m.r_earth * m.r_earth;
        return where_lt(proj, zero, where_lt(perp2, T(re2 + 0.0 * sn), zero, one), one);
    }
    // Fast path, exact: on the sunward side (r . s > 0) the separation c exceeds 90 deg >= a + b whenever
    // |r| > R_E / cos a (~70 m above the surface; 1.0001 R_E^2 is taken), so nu = 1 there, as the full formula gives.
    {
        const T rs = r[0] * s[0] + r[1] * s[1] + r[2] * s[2];
        const double re2 = 1.0001 * m.r_earth * m.r_earth;
        bool all_lit = true;
        for (std::size_t l = 0; l < lane_count_v<T>; ++l)
            all_lit = all_lit && lane_get(rs, l) > 0.0 && lane_get(r2, l) > re2;
        if (all_lit) return one;
    }
    const T rn = vsqrt(r2);
    const T a = lasin(T(m.r_sun / sn));
    const T b = lasin(T(m.r_earth / rn));
    // c: angle between -r (towards the Earth's centre) and s (towards the Sun), from |r x s| and -r . s.
    const T cx = r[1] * s[2] - r[2] * s[1], cy = r[2] * s[0] - r[0] * s[2], cz = r[0] * s[1] - r[1] * s[0];
    const T c = latan2(vsqrt(T(cx * cx + cy * cy + cz * cz)), T(-(r[0] * s[0] + r[1] * s[1] + r[2] * s[2])));
    const T cs = lane_max(c, T(1e-300 + 0.0 * c));
    const T x = (c * c + a * a - b * b) / (2.0 * cs);
    const T y = vsqrt(T(lane_max(T(a * a - x * x), zero)));
    const T A = a * a * lacos(T(x / a)) + b * b * lacos(T((c - x) / b)) - c * y;
    T nu = 1.0 - A / (std::numbers::pi * a * a);
    nu = where_lt(c, T(a - b), T(1.0 - (b * b) / (a * a)), nu);
    nu = where_lt(c, T(b - a), zero, nu);
    nu = where_lt(c, T(a + b), nu, one);
    return nu;
}

// cr_C, cr_D [m^2/kg] C_R A / m of chief and deputy; r_sun [m] the geocentric Sun on N per lane.
template <class T>
inline void add_srp(const srp_model& m, const T rc[3], const T rh[3], const T r_sun[3], const T& cr_C, const T& cr_D,
                    T ac[3], T da[3]) noexcept
{
    const double K = m.p_sun * m.au * m.au;
    T s[3], sd[3], rd[3];
    for (int j = 0; j < 3; ++j) {
        s[j] = r_sun[j] - rc[j];
        sd[j] = s[j] - rh[j];
        rd[j] = rc[j] + rh[j];
    }
    const T s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
    const T sn = vsqrt(s2);
    const T s3 = s2 * sn;
    const T dq = rh[0] * (rh[0] - 2.0 * s[0]) + rh[1] * (rh[1] - 2.0 * s[1]) + rh[2] * (rh[2] - 2.0 * s[2]);
    const T sd2 = s2 + dq;
    const T sdn = vsqrt(sd2);
    const T sd3 = sd2 * sdn;
    const T F = encke_f_t<T>(T(dq / s2), T(sd3 / s3));
    const T nu_C = shadow_lanes<T>(m, rc, s, sn, r_sun);
    const T nu_D = shadow_lanes<T>(m, rd, sd, sdn, r_sun);
    const T kC = -K * nu_C * cr_C / s3;
    const T kD = -K * ((cr_D - cr_C) * nu_D + cr_C * (nu_D - nu_C)) / sd3;
    const T kF = K * nu_C * cr_C / sd3; // times (rho + F s_C): -K nu_C cr_C Delta f
    for (int j = 0; j < 3; ++j) {
        ac[j] += kC * s[j];
        da[j] += kD * sd[j] + kF * (rh[j] + F * s[j]);
    }
}

} // namespace
} // namespace relmc
