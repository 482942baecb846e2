// Vector-lane (simd::width) forms of the anomaly conversions and the Kepler solver of elements.hpp, for the batch
// kernels (private to kernels/src). Angles in radians, 0 <= e < 1 per lane. solve_kepler / solve_kepler_batch of
// elements.hpp run this code, so every Kepler solution in relmc, scalar or batch, has the same bits for the same (M,
// e).
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/vector_math.hpp"

namespace relmc::simd {

// beta = e / (1 + sqrt(1 - e^2)): the half-angle tangent relation between f and E as an atan2 of a continuous
// function, so that the conversions stay in the revolution of their argument (elements.cpp).
[[nodiscard]] inline vd half_angle_beta(vd e) noexcept
{
    return e / (1.0 + sqrt((1.0 - e) * (1.0 + e)));
}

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
// for every 0 <= e <= 0.9999 (tests/kernels/core/test_elements.cpp sweeps M and e). A fixed count keeps the code
// branch-free. Only the first two steps evaluate sin and cos; the third step and the result take them from the previous
// iterate by the angle sum with its step d (measured over the test sweep: |d| <= 5.1e-9 after two steps, 1.6e-15 after
// three, so sin d = d and cos d = 1 - d^2/2 hold to far below an ulp). The parts of the solver that depend on e only:
// formed once per block when one e is solved for many M.
struct kepler_constants {
    vd e;
    vd alpha;   //!< (1 - e) / (4 e + 1/2)
    vd alpha3;  //!< alpha^3
    vd half_id; //!< 1 / (2 (4 e + 1/2))
    vd c5;      //!< 0.078 / (1 + e)
};

[[nodiscard]] inline kepler_constants kepler_constants_of(vd e) noexcept
{
    kepler_constants k;
    k.e = e;
    const vd d = 4.0 * e + 0.5;
    k.alpha = (1.0 - e) / d;
    k.alpha3 = k.alpha * k.alpha * k.alpha;
    k.half_id = 0.5 / d;
    k.c5 = 0.078 / (1.0 + e);
    return k;
}

[[nodiscard]] inline kepler_solution solve_kepler(vd M, const kepler_constants& kc) noexcept
{
    const vd e = kc.e;
    const vd k = nearbyint(M * (1.0 / two_pi));
    const vd Mr = M - k * two_pi;
    const vd beta = Mr * kc.half_id;
    const vd z = cbrt(beta + copysign(sqrt(beta * beta + kc.alpha3), beta));
    vd s = z - kc.alpha / z;
    s -= kc.c5 * s * s * s * s * s;
    vd E = Mr + e * s * (3.0 - 4.0 * s * s);
    vd sE, cE, dE;
    // One Halley step from E with sin E, cos E; returns the step.
    auto halley = [&](vd sin_E, vd cos_E) {
        const vd es = e * sin_E;
        const vd ec = e * cos_E;
        const vd f0 = E - es - Mr;
        const vd f1 = 1.0 - ec;
        return -2.0 * f0 * f1 / (2.0 * f1 * f1 - f0 * es);
    };
    // sin and cos of E + d from those of E, for |d| < 1e-8.
    auto advance = [&](vd d) {
        const vd cd = 1.0 - 0.5 * d * d;
        const vd s_new = sE * cd + cE * d;
        cE = cE * cd - sE * d;
        sE = s_new;
    };
    for (int step = 0; step < 2; ++step) {
        const sincos_result sc = sincos(E);
        sE = sc.s;
        cE = sc.c;
        dE = halley(sE, cE);
        E += dE;
    }
    advance(dE);
    dE = halley(sE, cE);
    E += dE;
    advance(dE);
    kepler_solution out;
    out.E = E + k * two_pi;
    out.sE = sE;
    out.cE = cE;
    return out;
}

[[nodiscard]] inline kepler_solution solve_kepler(vd M, vd e) noexcept
{
    return solve_kepler(M, kepler_constants_of(e));
}

} // namespace relmc::simd
