// Eight-lane forms of the anomaly conversions and the Kepler solver of elements.hpp, for the batch kernels (private to
// kernels/src). Angles in radians, 0 <= e < 1 per lane. solve_kepler / solve_kepler_batch of elements.hpp run this
// code, so every Kepler solution in relmc, scalar or batch, has the same bits for the same (M, e).
#pragma once

#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/vector_math.hpp"

namespace relmc::simd {

// beta = e / (1 + sqrt(1 - e^2)): the half-angle tangent relation between f and E as an atan2 of a continuous
// function, so that the conversions stay in the revolution of their argument (elements.cpp).
[[nodiscard]] inline vd half_angle_beta(vd e) noexcept { return e / (1.0 + sqrt((1.0 - e) * (1.0 + e))); }

// E from f, given sin f and cos f.
[[nodiscard]] inline vd eccentric_from_true(vd f, vd sf, vd cf, vd e) noexcept
{
    const vd b = half_angle_beta(e);
    return f - 2.0 * atan2(b * sf, 1.0 + b * cf);
}

// Solution of Kepler's equation with sin E and cos E of the solution.
struct kepler_solution {
    vd E;  //!< [rad] eccentric anomaly, in the revolution of M
    vd sE; //!< [-] sin E
    vd cE; //!< [-] cos E
};

// Kepler's equation M = E - e sin E for any real M (the result keeps M's revolution). M is reduced to [-pi, pi];
// Mikkola's cubic starter (Celest. Mech. 40, 1987) is refined by three Halley steps, which reach machine precision
// for every 0 <= e <= 0.9999 (tests/test_elements.cpp sweeps M and e). A fixed count keeps the code branch-free.
// sin E and cos E of the result come from the last iterate's by the angle sum with the last step d
// (|d| < 1e-14 after two Halley steps: sin d = d and cos d = 1 - d^2/2 to far below an ulp).
[[nodiscard]] inline kepler_solution solve_kepler(vd M, vd e) noexcept
{
    const vd k = nearbyint(M * (1.0 / two_pi));
    const vd Mr = M - k * two_pi;
    const vd d = 4.0 * e + 0.5;
    const vd alpha = (1.0 - e) / d;
    const vd beta = Mr / (2.0 * d);
    const vd z = cbrt(beta + copysign(sqrt(beta * beta + alpha * alpha * alpha), beta));
    vd s = z - alpha / z;
    s -= 0.078 * s * s * s * s * s / (1.0 + e);
    vd E = Mr + e * s * (3.0 - 4.0 * s * s);
    constexpr int halley_steps = 3;
    kepler_solution out;
    for (int step = 0; step < halley_steps; ++step) {
        const sincos_result sc = sincos(E);
        const vd es = e * sc.s;
        const vd ec = e * sc.c;
        const vd f0 = E - es - Mr;
        const vd f1 = 1.0 - ec;
        const vd dE = -2.0 * f0 * f1 / (2.0 * f1 * f1 - f0 * es);
        E += dE;
        if (step == halley_steps - 1) {
            const vd cd = 1.0 - 0.5 * dE * dE;
            out.sE = sc.s * cd + sc.c * dE;
            out.cE = sc.c * cd - sc.s * dE;
        }
    }
    out.E = E + k * two_pi;
    return out;
}

} // namespace relmc::simd
