// A third body's acceleration on the chief (Battin's form) and the deputy-minus-chief difference (Encke form), for
// forces.cpp's all_forces: Hou's circular Moon and the ephemeris Sun and Moon. Registry entries: force_registry.cpp,
// "moon_circular", "sun", "moon".
#pragma once

#include "core/force_terms.hpp"

namespace relmc {
namespace {

// A body of gravitational parameter mu_b at r_M (|r_M|^2 = rm2, |r_M|^3 = rm3), one position a lane.
template <class T>
inline void add_third_body(double mu_b, const T r_M[3], const T& rm2, const T& rm3, const T rc[3], const T rh[3],
                           T ac[3], T da[3]) noexcept
{
    // Chief, Battin's form: a = -mu_M / |s|^3 (r + F(q) r_M), s = r_M - r, q = r . (r - 2 r_M) / |r_M|^2.
    T s[3];
    for (int j = 0; j < 3; ++j) s[j] = r_M[j] - rc[j];
    const T s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
    const T sn = vsqrt(s2);
    const T s3 = s2 * sn;
    const T qc =
        (rc[0] * (rc[0] - 2.0 * r_M[0]) + rc[1] * (rc[1] - 2.0 * r_M[1]) + rc[2] * (rc[2] - 2.0 * r_M[2])) / rm2;
    const T Fc = encke_f_t<T>(qc, T(s3 / rm3));
    const T kc = -mu_b / s3;
    for (int j = 0; j < 3; ++j) ac[j] += kc * (rc[j] + Fc * r_M[j]);
    // Deputy minus chief: Encke form about s_C with offset -rho:
    //   -mu_M / |s_D|^3 (rho + F(q) s_C), q = rho . (rho - 2 s_C) / |s_C|^2.
    const T dq = rh[0] * (rh[0] - 2.0 * s[0]) + rh[1] * (rh[1] - 2.0 * s[1]) + rh[2] * (rh[2] - 2.0 * s[2]);
    const T q = dq / s2;
    const T sd2 = s2 + dq;
    const T sd3 = sd2 * vsqrt(sd2);
    const T F = encke_f_t<T>(q, T(sd3 / s3));
    const T kd = -mu_b / sd3;
    for (int j = 0; j < 3; ++j) da[j] += kd * (rh[j] + F * s[j]);
}

} // namespace
} // namespace relmc
