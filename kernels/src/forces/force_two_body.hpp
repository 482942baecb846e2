// The central body's point-mass attraction on the chief and the deputy-minus-chief difference in Encke form (no
// cancellation at small separations), for forces.cpp's all_forces. Registry entry: force_registry.cpp, "two_body".
#pragma once

#include "core/force_terms.hpp"

namespace relmc {
namespace {

template <class T>
inline void add_two_body(const force_params& p, const geometry<T>& g, const T rc[3], const T rh[3], T ac[3],
                         T da[3]) noexcept
{
    const T kc = -p.mu * g.irc3;
    const T kd = -p.mu * g.ird3;
    const T F = g.q * (3.0 + g.q * (3.0 + g.q)) * g.i3p; // encke_f_t with the geometry's reciprocal
    for (int j = 0; j < 3; ++j) {
        ac[j] += kc * rc[j];
        da[j] += kd * (rh[j] - F * rc[j]);
    }
}

} // namespace
} // namespace relmc
