// Vector-lane (simd::width) forms of j2_mean_elements.hpp for the batch kernels of the J2 mean-element models
// (koenig_j2, its drag variants, gim_alfriend): the secular advance of mean elements, the first-order Brouwer-Lyddane
// mean -> osculating map of Schaub & Junkins App. F, and the Cartesian state of a set of elements. Private to
// kernels/src. The formulas are those of j2_mean_elements.cpp; what differs is how the angles are carried, so that
// the per-time work needs no libm call:
//  - an orbit's mean anomaly M is kept with the sine and cosine of its eccentric anomaly from the Kepler solver
//    (elements_simd.hpp); cos f = (cos E - e) / (1 - e cos E), sin f = eta sin E / (1 - e cos E), a / r =
//    1 / (1 - e cos E), and the equation of the centre f - M = e sin E + 2 atan2(beta sin E, 1 - beta cos E) (the
//    scalar code takes M = mean_from_true(f), the same quantity to rounding);
//  - the chief's mean anomaly at t is reduced to [-pi, pi] before anything else (the scalar code carries M + 2 pi k,
//    whose rounding grows with t: ulp(M) ~ 1.4e-14 rad at 15 orbits);
//  - Lyddane's recombination rotated by -M and by -Omega: d1, d2 of j2_mean_elements.hpp are (e + de, e dM) turned
//    by M, so M' = M + atan2(e dM, e + de) and e' = |(e + de, e dM)| exactly; likewise Omega' = Omega +
//    atan2(sin(i/2) dOmega, sin(i/2) + cos(i/2) di / 2) and sin(i'/2) = |(.., ..)|. The remainder() that keeps the
//    scalar results in the input's revolution is then not needed (the atan2 is the wrapped difference);
//  - the angles of 2 omega + k f (k = 1, 2, 3) by angle sums from those of omega and f, and cos i', sin i' from
//    sin(i'/2) algebraically;
//  - what the map moves by O(J2), and the deputy's elements by O(separation / a), is taken from the unmoved set: the
//    osculating Kepler solution by two Halley steps from the mean one, the deputy's from the chief's
//    (solve_kepler_near), sin and cos of the moved omega and Omega by angle sums with the small turn (sincos_turned),
//    the small atan2 by its series (atan2_small). Each converges to the same quantity to rounding; a lane outside the
//    fast path's range (small e, where the map turns M by O(1); separations of more than ~10 km; e near 1) takes the
//    general function instead, lane by lane, so that a lane's bits depend on its own inputs only
//    (tests/kernels/models/test_koenig_j2.cpp batch_equals_the_scalar_reference_where_the_fast_paths_fall_back).
//    Measured on bench_analytic bm_koenig_j2/batch/16/1 (e = 0.1, 1 km): CPU time 70.6 -> 52.6 ms with these and the
//    lane sets.
// So the lanes' results equal the scalar functions' to rounding (tests/kernels/models/test_koenig_j2.cpp and
// test_gim_alfriend.cpp compare the models with scalar references built from the functions of j2_mean_elements.hpp,
// koenig_j2.hpp and roe.hpp). Every lane is computed by lane-wise vector operations only: a NaN lane stays in its lane.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/vector_math.hpp"

#include "core/elements_simd.hpp"

#include <cmath>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace relmc::simd {

#if defined(__AVX512F__)
extern "C" v8df _ZGVeN8v_asin(v8df); // glibc libmvec, <= 4 ulp (vector_math.hpp)
[[nodiscard]] inline vd asin(vd x) noexcept
{
    return by_halves(_ZGVeN8v_asin, x);
}
#else
[[nodiscard]] inline vd asin(vd x) noexcept
{
    vd r;
    for (std::size_t i = 0; i < width; ++i) r.v[i] = std::asin(x.v[i]);
    return r;
}
#endif

// mask ? x : y, lane by lane (mask from a vector comparison).
using vmask = decltype(vdf{} < vdf{});
[[nodiscard]] inline vd select(vmask mask, vd x, vd y) noexcept
{
    return vdf(mask ? x.v : y.v);
}

// remainder(x, 2 pi) lane by lane (ties aside: nearest multiple, as std::remainder).
[[nodiscard]] inline vd remainder_two_pi(vd x) noexcept
{
    return x - two_pi * nearbyint(x * (1.0 / two_pi));
}

// A set of lanes as the bits of an integer (lane l: bit l), for the per-time tests of the fast paths below: on
// AVX-512 a comparison is one instruction a half into a mask register and a choice one blend, where the same on the
// 16-lane vector masks (vmask) compiles to lane-by-lane scalar code (measured in the profile of bench_analytic
// bm_koenig_j2: a third of osculating_from_mean's time in the extraction of the masks).
using lane_set = unsigned;
inline constexpr lane_set all_lanes = (lane_set{1} << width) - 1;
static_assert(width <= 8 * sizeof(lane_set));

enum class lane_compare { le, lt };

// The lanes where a <= b (le) or a < b (lt), neither NaN, as mask bits (on AVX-512 the compare's own mask).
template <lane_compare C> [[nodiscard]] inline lane_set lanes_where(vd a, vd b) noexcept
{
    lane_set k = 0;
#if defined(__AVX512F__)
    constexpr int op = C == lane_compare::le ? _CMP_LE_OQ : _CMP_LT_OQ;
    for (std::size_t h = 0; h < width / 8; ++h)
        k |= static_cast<lane_set>(_mm512_cmp_pd_mask(half(a, h), half(b, h), op)) << (8 * h);
#else
    for (std::size_t l = 0; l < width; ++l)
        k |= ((C == lane_compare::le ? a.v[l] <= b.v[l] : a.v[l] < b.v[l]) ? lane_set{1} : lane_set{0}) << l;
#endif
    return k;
}

// a <= b and a < b.
[[nodiscard]] inline lane_set lanes_le(vd a, vd b) noexcept
{
    return lanes_where<lane_compare::le>(a, b);
}
[[nodiscard]] inline lane_set lanes_lt(vd a, vd b) noexcept
{
    return lanes_where<lane_compare::lt>(a, b);
}

// x in the lanes of k, y in the others.
[[nodiscard]] inline vd choose(lane_set k, vd x, vd y) noexcept
{
    vd r;
#if defined(__AVX512F__)
    for (std::size_t h = 0; h < width / 8; ++h)
        set_half(r, h, _mm512_mask_blend_pd(static_cast<__mmask8>(k >> (8 * h)), half(y, h), half(x, h)));
#else
    for (std::size_t l = 0; l < width; ++l) r.v[l] = (k >> l) & 1 ? x.v[l] : y.v[l];
#endif
    return r;
}

// sin d and cos d - 1 for |d| <= 0.1: Taylor series to d^11 and d^10, truncation < d^13/13! = 1.6e-23 and d^12/12!
// = 2.1e-21, far below an ulp of d and of 1 (the coefficients 1/n! rounded to double).
struct small_rotation {
    vd s, cm1;
};
[[nodiscard]] inline small_rotation small_rotation_of(vd d) noexcept
{
    const vd z = d * d;
    small_rotation r;
    r.s =
        d +
        d * z * (-1.0 / 6.0 + z * (1.0 / 120.0 + z * (-1.0 / 5040.0 + z * (1.0 / 362880.0 + z * (-1.0 / 39916800.0)))));
    r.cm1 = z * (-0.5 + z * (1.0 / 24.0 + z * (-1.0 / 720.0 + z * (1.0 / 40320.0 + z * (-1.0 / 3628800.0)))));
    return r;
}

// sin and cos of a + d from c = cos a, s = sin a, for small d (small_rotation_of); a lane with |d| > 0.1 (or NaN)
// takes sincos(a_plus_d) instead (a lane's bits depend on its own inputs only).
[[nodiscard]] inline sincos_result sincos_turned(vd c, vd s, vd d, vd a_plus_d) noexcept
{
    const small_rotation r = small_rotation_of(d);
    sincos_result out;
    out.s = s + (s * r.cm1 + c * r.s);
    out.c = c + (c * r.cm1 - s * r.s);
    const lane_set ok = lanes_le(abs(d), vd(0.1));
    if (ok != all_lanes) {
        const sincos_result full = sincos(a_plus_d);
        out.s = choose(ok, out.s, full.s);
        out.c = choose(ok, out.c, full.c);
    }
    return out;
}

// atan2(y, x) for x > 0 and |y| <= 0.1 x: the series of atan(r), r = y / x, to r^15 (truncation < r^17 / 17 = 6e-19
// relative to r, far below an ulp); any other lane (or NaN) takes atan2 (a lane's bits depend on its own inputs
// only). For the angles the maps turn by, O(J2) or O(separation / a) when e is not small.
[[nodiscard]] inline vd atan2_small(vd y, vd x) noexcept
{
    const vd r = y / x;
    const vd z = r * r;
    vd out =
        r + r * z *
                (-1.0 / 3.0 +
                 z * (1.0 / 5.0 +
                      z * (-1.0 / 7.0 + z * (1.0 / 9.0 + z * (-1.0 / 11.0 + z * (1.0 / 13.0 + z * (-1.0 / 15.0)))))));
    const lane_set ok = lanes_lt(vd(0.0), x) & lanes_le(abs(y), 0.1 * x);
    if (ok != all_lanes) out = choose(ok, out, atan2(y, x));
    return out;
}

// Kepler's equation M = E - e sin E (solve_kepler of elements_simd.hpp, the same root) started from a nearby angle E0
// = M + x0 whose sine and cosine are known (sE0, cE0): the osculating orbit from its mean one (E0 the mean orbit's
// eccentric anomaly, E - E0 = O(J2)) or the deputy's mean orbit from the chief's (E - E0 = O(separation / a)). Two
// Halley steps on x = E - M, carrying sin E, cos E by the angle sum with each step d: the first by small_rotation_of
// (|d| <= 0.1), the second by sin d = d, cos d = 1 - d^2/2 (exact to rounding for |d| <= 1e-7): no libm call and no
// cube root. Halley's error after a step is ~ K d^3 with K = O(1) for moderate e (O(1 / (1 - e)) near perigee), so a
// second step |d| <= 1e-7 leaves ~ K 1e-21, far below an ulp. A lane whose steps exceed those ranges (a start too far:
// separations of more than ~10 km, e near 1, e below ~J2 where the map turns M by O(1); a NaN lane) takes
// solve_kepler's root instead, lane by lane: a lane's bits depend on its own inputs only, not on its neighbours.
[[nodiscard]] inline kepler_solution solve_kepler_near(vd M, vd e, vd x0, vd sE0, vd cE0) noexcept
{
    vd x = x0, sE = sE0, cE = cE0;
    const auto halley = [&]() {
        const vd es = e * sE;
        const vd f0 = x - es;
        const vd f1 = 1.0 - e * cE;
        return -2.0 * f0 * f1 / (2.0 * f1 * f1 - f0 * es);
    };
    const auto turn = [&](vd s, vd cm1) {
        const vd s_new = sE + (sE * cm1 + cE * s);
        cE = cE + (cE * cm1 - sE * s);
        sE = s_new;
    };
    const vd d1 = halley();
    x += d1;
    const small_rotation r1 = small_rotation_of(d1);
    turn(r1.s, r1.cm1);
    const vd d2 = halley();
    x += d2;
    turn(d2, -0.5 * d2 * d2);
    kepler_solution out;
    out.E = M + x;
    out.sE = sE;
    out.cE = cE;
    const lane_set ok = lanes_le(abs(d1), vd(0.1)) & lanes_le(abs(d2), vd(1e-7));
    if (ok != all_lanes) {
        const kepler_solution full = solve_kepler(M, e);
        out.E = choose(ok, out.E, full.E);
        out.sE = choose(ok, out.sE, full.sE);
        out.cE = choose(ok, out.cE, full.cE);
    }
    return out;
}

// An orbit's elements as the conversions need them: a [m], e, the node, argument of perigee and mean anomaly [rad]
// with their sines and cosines, and the sine and cosine of the eccentric anomaly (Kepler's equation at M, e).
struct orbit_lanes {
    vd a, e;
    vd ci, si; //!< cos i, sin i
    vd raan, cO, sO;
    vd argp, cw, sw;
    vd M;      //!< [rad] mean anomaly (the revolution is that of the caller's M)
    vd sE, cE; //!< sin E, cos E of Kepler's equation at M, e
};

// The anomalies of an orbit: cos f, sin f, a / r, and the equation of the centre f - M.
struct anomalies {
    vd cf, sf, aor, f_minus_M;
};
[[nodiscard]] inline anomalies anomalies_of(vd e, vd sE, vd cE) noexcept
{
    const vd eta = sqrt((1.0 - e) * (1.0 + e));
    anomalies an;
    an.aor = 1.0 / (1.0 - e * cE);
    an.cf = (cE - e) * an.aor;
    an.sf = eta * sE * an.aor;
    const vd beta = e / (1.0 + eta);
    an.f_minus_M = e * sE + 2.0 * atan2_small(beta * sE, 1.0 - beta * cE); // the series for e <~ 0.18
    return an;
}

// The parts of the Brouwer-Lyddane map that depend on the inclination only, formed once per lane.
struct bl_inclination {
    vd ci, si, c2, c4, c6, s2;
    vd crit;    //!< 1 - 5 cos^2 i
    vd lp;      //!< 1 - 11 cos^2 i - 40 cos^4 i / crit
    vd node_lp; //!< 11 + 80 cos^2 i / crit + 200 cos^4 i / crit^2
    vd s2w_a,
        s2w_b; //!< 2 + e^2 - 11 (2 + 3 e^2) c2 - 40 (2 + 5 e^2) c4 / crit - 400 e^2 c6 / crit^2 = s2w_a + e^2 s2w_b
    vd cot;    //!< cos i / sin i
    vd sh, ch; //!< sin(i/2), cos(i/2)
};
[[nodiscard]] inline bl_inclination bl_inclination_of(vd i) noexcept
{
    bl_inclination b;
    const sincos_result sc = sincos(i);
    const sincos_result sch = sincos(0.5 * i);
    b.ci = sc.c;
    b.si = sc.s;
    b.sh = sch.s;
    b.ch = sch.c;
    b.c2 = b.ci * b.ci;
    b.c4 = b.c2 * b.c2;
    b.c6 = b.c4 * b.c2;
    b.s2 = 1.0 - b.c2;
    b.crit = 1.0 - 5.0 * b.c2;
    const vd icrit = 1.0 / b.crit;
    b.lp = 1.0 - 11.0 * b.c2 - 40.0 * b.c4 * icrit;
    b.node_lp = 11.0 + 80.0 * b.c2 * icrit + 200.0 * b.c4 * (icrit * icrit);
    b.s2w_a = 2.0 - 22.0 * b.c2 - 80.0 * b.c4 * icrit;
    b.s2w_b = 1.0 - 33.0 * b.c2 - 200.0 * b.c4 * icrit - 400.0 * b.c6 * (icrit * icrit);
    b.cot = b.ci / b.si;
    return b;
}

// The osculating elements of mean elements m (mean -> osculating, gamma2 = J2/2 (R_E/a)^2 > 0): orbit_lanes, plus the
// angle differences the ROE of two such sets need.
struct osculating_lanes {
    orbit_lanes o;
    vd d_raan;       //!< [rad] Omega' - Omega (small: O(J2))
    vd lambda_shift; //!< [rad] (M + omega + Omega)' - (M + omega + Omega)
    vd half_i;       //!< sin(i'/2)
};

[[nodiscard]] inline osculating_lanes osculating_from_mean(const constants& c, const orbit_lanes& m,
                                                           const bl_inclination& b) noexcept
{
    const vd a = m.a, e = m.e;
    const vd ra = c.r_e / a;
    const vd gamma2 = 0.5 * c.j2 * (ra * ra);
    const vd eta2 = (1.0 - e) * (1.0 + e);
    const vd eta = sqrt(eta2);
    const vd eta3 = eta2 * eta;
    const vd ieta3 = 1.0 / eta3;
    const vd ieta6 = ieta3 * ieta3;
    const vd g2p = gamma2 / (eta2 * eta2);
    const anomalies an = anomalies_of(e, m.sE, m.cE);
    const vd cf = an.cf, sf = an.sf, aor = an.aor;
    const vd aor3 = aor * aor * aor;
    const vd aeor2 = aor * aor * eta2;
    const vd center = an.f_minus_M + e * sf;
    // Angles of 2 omega and 2 omega + k f.
    const vd c2w = m.cw * m.cw - m.sw * m.sw, s2w = 2.0 * m.sw * m.cw;
    const vd c2f = cf * cf - sf * sf, s2f = 2.0 * sf * cf;
    const vd cw1 = c2w * cf - s2w * sf, sw1 = s2w * cf + c2w * sf;
    const vd cw2 = c2w * c2f - s2w * s2f, sw2 = s2w * c2f + c2w * s2f;
    const vd cw3 = cw2 * cf - sw2 * sf, sw3 = sw2 * cf + cw2 * sf;
    const vd p3 = 3.0 * b.c2 - 1.0;

    const vd a_new = a + a * gamma2 * (p3 * (aor3 - ieta3) + 3.0 * b.s2 * aor3 * cw2);

    const vd de1 = g2p / 8.0 * e * eta2 * b.lp * c2w;
    const vd cubic = 3.0 * cf + 3.0 * e * cf * cf + e * e * cf * cf * cf;
    const vd de =
        de1 +
        eta2 / 2.0 *
            (gamma2 * (p3 * ieta6 * (e * eta + e / (1.0 + eta) + cubic) + 3.0 * b.s2 * ieta6 * (e + cubic) * cw2) -
             g2p * b.s2 * (3.0 * cw1 + cw3));
    const vd di = -e * de1 / eta2 * b.cot + g2p / 2.0 * b.ci * b.si * (3.0 * cw2 + 3.0 * e * cw1 + e * cw3);

    const vd sp_arg = 3.0 * sw2 + 3.0 * e * sw1 + e * sw3;
    const vd mean_anomaly_sp = 2.0 * p3 * (aeor2 + aor + 1.0) * sf +
                               3.0 * b.s2 * ((-aeor2 - aor + 1.0) * sw1 + (aeor2 + aor + 1.0 / 3.0) * sw3);
    const vd node_terms = -g2p / 8.0 * e * e * b.ci * b.node_lp * s2w - g2p / 2.0 * b.ci * (6.0 * center - sp_arg);
    const vd lambda_shift = g2p / 4.0 * e * eta2 / (1.0 + eta) * mean_anomaly_sp + g2p / 8.0 * eta3 * b.lp * s2w -
                            g2p / 16.0 * (b.s2w_a + e * e * b.s2w_b) * s2w +
                            g2p / 4.0 * (-6.0 * b.crit * center + (3.0 - 5.0 * b.c2) * sp_arg) + node_terms;
    const vd e_dM = g2p / 8.0 * e * eta3 * b.lp * s2w - g2p / 4.0 * eta3 * mean_anomaly_sp;
    const vd draan = node_terms;

    // Lyddane's recombination, rotated by -M and by -Omega (header).
    const vd x_e = e + de;
    const vd dM = atan2_small(e_dM, x_e);
    const vd x_i = b.sh + b.ch * di / 2.0;
    const vd y_i = b.sh * draan;
    const vd dO = atan2_small(y_i, x_i);
    const vd rho = min(vd(1.0), sqrt(x_i * x_i + y_i * y_i));
    const vd irho = 1.0 / sqrt(x_i * x_i + y_i * y_i);
    const vd cdO = x_i * irho, sdO = y_i * irho;

    osculating_lanes out;
    orbit_lanes& o = out.o;
    o.a = a_new;
    o.e = sqrt(x_e * x_e + e_dM * e_dM);
    o.ci = 1.0 - 2.0 * rho * rho;
    o.si = 2.0 * rho * sqrt((1.0 - rho) * (1.0 + rho));
    o.raan = m.raan + dO;
    o.cO = m.cO * cdO - m.sO * sdO;
    o.sO = m.sO * cdO + m.cO * sdO;
    const vd d_argp = lambda_shift - dM - dO;
    o.argp = m.argp + d_argp;
    const sincos_result scw = sincos_turned(m.cw, m.sw, d_argp, o.argp);
    o.cw = scw.c;
    o.sw = scw.s;
    o.M = m.M + dM;
    // From the mean orbit's E = M + e sin E: x0 = E - o.M = e sin E - dM.
    const kepler_solution ks = solve_kepler_near(o.M, o.e, e * m.sE - dM, m.sE, m.cE);
    o.sE = ks.sE;
    o.cE = ks.cE;
    out.d_raan = dO;
    out.lambda_shift = lambda_shift;
    out.half_i = rho;
    return out;
}

// Cartesian state [r_N, v_N] [m, m/s] of an orbit (elements.hpp cartesian_from_elements).
inline void cartesian_of(double mu, const orbit_lanes& o, vd (&rv)[6]) noexcept
{
    const vd e = o.e;
    const vd eta2 = (1.0 - e) * (1.0 + e);
    const vd iden = 1.0 / (1.0 - e * o.cE);
    const vd cf = (o.cE - e) * iden, sf = sqrt(eta2) * o.sE * iden;
    const vd p = o.a * eta2;
    const vd r = o.a * (1.0 - e * o.cE);
    const vd vk = sqrt(mu / p);
    const vd cu = o.cw * cf - o.sw * sf, su = o.sw * cf + o.cw * sf;
    const vd ir[3] = {o.cO * cu - o.sO * su * o.ci, o.sO * cu + o.cO * su * o.ci, su * o.si};
    const vd it[3] = {-o.cO * su - o.sO * cu * o.ci, -o.sO * su + o.cO * cu * o.ci, cu * o.si};
    const vd vr = vk * e * sf;
    const vd vt = vk * (1.0 + e * cf);
    for (std::size_t j = 0; j < 3; ++j) {
        rv[j] = r * ir[j];
        rv[3 + j] = vr * ir[j] + vt * it[j];
    }
}

} // namespace relmc::simd
