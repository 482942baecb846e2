// The Moon's third-body acceleration on the chief (Battin's form) and the deputy-minus-chief difference (Encke form),
// for forces.cpp's all_forces. Registry entry: force_registry.cpp, "moon".
#pragma once

#include "force_terms.hpp"

namespace relmc {
namespace {

// The Moon at r_M (|r_M|^2 = rm2, |r_M|^3 = rm3): M = double for one Moon position shared by all lanes, M = T for a
// Moon position per lane (lanes at different times, accelerations_block).
template <class T, class M>
inline void add_moon(const force_params& p, const M r_M[3], const M& rm2, const M& rm3, const T rc[3], const T rh[3],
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
    const T kc = -p.mu_m / s3;
    for (int j = 0; j < 3; ++j) ac[j] += kc * (rc[j] + Fc * r_M[j]);
    // Deputy minus chief: Encke form about s_C with offset -rho:
    //   -mu_M / |s_D|^3 (rho + F(q) s_C), q = rho . (rho - 2 s_C) / |s_C|^2.
    const T dq = rh[0] * (rh[0] - 2.0 * s[0]) + rh[1] * (rh[1] - 2.0 * s[1]) + rh[2] * (rh[2] - 2.0 * s[2]);
    const T q = dq / s2;
    const T sd2 = s2 + dq;
    const T sd3 = sd2 * vsqrt(sd2);
    const T F = encke_f_t<T>(q, T(sd3 / s3));
    const T kd = -p.mu_m / sd3;
    for (int j = 0; j < 3; ++j) da[j] += kd * (rh[j] + F * s[j]);
}

} // namespace
} // namespace relmc
