// The J2 zonal harmonic on the chief and the deputy-minus-chief difference, formed from O(rho) terms only, for
// forces.cpp's all_forces. Registry entry: force_registry.cpp, "j2".
#pragma once

#include "core/force_terms.hpp"

namespace relmc {
namespace {

template <class T>
inline void add_j2(const force_params& p, const geometry<T>& g, const T rc[3], const T rh[3], T ac[3], T da[3]) noexcept
{
    const T P_C = p.k_j2 * (g.irc3 * g.irc2);
    const T P_D = p.k_j2 * (g.ird3 * g.ird2);
    const T& q = g.q;
    const T G = q * (5.0 + q * (10.0 + q * (10.0 + q * (5.0 + q)))) * g.i5p; // (1+q)^{5/2} - 1
    const T w_C = rc[2] * rc[2] * g.irc2;
    const T dw = (rh[2] * (2.0 * rc[2] + rh[2]) - w_C * g.d) * g.ird2;
    const T w_D = w_C + dw;
    const T dP = -P_D * G;
    const T c_C = 1.0 - 5.0 * w_C;
    const T c_D = 1.0 - 5.0 * w_D;
    // Chief: P_C A(r_C).
    ac[0] += P_C * rc[0] * c_C;
    ac[1] += P_C * rc[1] * c_C;
    ac[2] += P_C * rc[2] * T(c_C + 2.0);
    // Deputy minus chief: Delta P A(r_D) + P(r_C) Delta A.
    for (int j = 0; j < 2; ++j) {
        const T xD = rc[j] + rh[j];
        da[j] += dP * xD * c_D + P_C * (rh[j] * c_D - 5.0 * rc[j] * dw);
    }
    const T zD = rc[2] + rh[2];
    const T c3_D = c_D + 2.0;
    da[2] += dP * zD * c3_D + P_C * (rh[2] * c3_D - 5.0 * rc[2] * dw);
}

} // namespace
} // namespace relmc
