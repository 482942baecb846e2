// The spherical-harmonic gravity field (degrees 2..N, orders 0..M) on the chief and the deputy-minus-chief difference,
// written once for every lane type T of force_terms.hpp (double, the 8-lane Eigen pack, the 16-lane simd::vd), for
// forces.cpp and gravity_field.cpp. The equations (normalized Cunningham recursion, the pair recursion of the
// differential, the zonal path) are the header comment of relmc/kernels/forces/gravity_field.hpp; gravity_terms holds
// the rows in the order they are evaluated here. Axes: Earth-fixed F (any axes with Z the spin axis for order 0).
//
// Vector code: the loops run over the rows of g, the same for every lane, so there is no per-lane branch; the only
// per-lane functions are two square roots (vsqrtpd) and four divisions a call; no libm call (checked in the
// disassembly of gravity_field_lanes: vmulpd / vfmadd / vaddpd on zmm registers, no call instruction).
//
// Cost per lane and call (FMA counted as two flops; a call evaluates the chief and the differential together):
//  - inputs (make_gf_inputs): ~46 flops, 2 sqrt, 4 divisions;
//  - a row of a column j >= 1 (V, W, their differences, V_D, W_D): 2 x 16 flops, plus 24 for the six sums: 56;
//    a sectoral row 28 + 24 = 52; a row of column 0 (no W) 16 + 12 = 28 (16 + 4 on the zonal path);
//  - zonal path: a T row 16 + 4, the end 9.
// Rows: (N + 2) + sum_{j=1..M+1} (N + 2 - j). 20 x 20: 22 + 231 = 253 rows, 22 x 28 + 21 x 52 + 210 x 56 + 46 =
// 13.5 kflop; J2..J6 (N = 6, M = 0): 8 + 7 rows, ~355 flop. (Rows of degree n + 1 < 3 carry zero sums and are
// evaluated anyway: 6 of 253 rows.) Measured (docs/gravity-fields.md): 20 x 20 ~150 ns a lane, J2..J6 ~7 ns.
#pragma once

#include "relmc/kernels/forces/gravity_field.hpp"

#include "core/force_terms.hpp"

#include <cmath>
#include <type_traits>

namespace relmc {
namespace {

// The fourth lane type: one 8-lane half of a simd::vd (add_gravity_field).
inline simd::v8df vsqrt(simd::v8df x) noexcept
{
    for (int i = 0; i < 8; ++i) x[i] = std::sqrt(x[i]); // one vsqrtpd (vector_math.hpp's lanewise)
    return x;
}

// The recursion's inputs at the chief and their deputy - chief differences, formed from O(rho) terms only
// (gravity_field.hpp): X = x R/r^2, Y, Z alike, Q = R^2/r^2, V00 = R/r.
template <class T> struct gf_inputs {
    T X, Y, Z, Q, V00;
    T dX, dY, dZ, dQ, dV00;
};

template <class T> inline gf_inputs<T> make_gf_inputs(double R, const T rc[3], const T rh[3]) noexcept
{
    gf_inputs<T> in{};
    const T rc2 = rc[0] * rc[0] + rc[1] * rc[1] + rc[2] * rc[2];
    // d = rho . (2 r_C + rho) = r_D^2 - r_C^2.
    const T d = rh[0] * (2.0 * rc[0] + rh[0]) + rh[1] * (2.0 * rc[1] + rh[1]) + rh[2] * (2.0 * rc[2] + rh[2]);
    const T rd2 = rc2 + d;
    const T rcn = vsqrt(rc2), rdn = vsqrt(rd2);
    const T irc2 = 1.0 / rc2;
    const T icd2 = irc2 / rd2; // 1 / (r_C^2 r_D^2)
    const T Rirc2 = R * irc2, Ricd2 = R * icd2;
    in.X = rc[0] * Rirc2;
    in.Y = rc[1] * Rirc2;
    in.Z = rc[2] * Rirc2;
    in.dX = (rh[0] * rc2 - rc[0] * d) * Ricd2;
    in.dY = (rh[1] * rc2 - rc[1] * d) * Ricd2;
    in.dZ = (rh[2] * rc2 - rc[2] * d) * Ricd2;
    in.Q = R * Rirc2;
    in.dQ = -(R * d) * Ricd2;
    in.V00 = R / rcn;
    in.dV00 = -(R * d) / (rcn * rdn * (rcn + rdn)); // R (1/r_D - 1/r_C)
    return in;
}

// One column step: (v, dv) from the two previous elements (v1, dv1, v1D = v1 + dv1) and (v2, dv2, v2D); alpha Z and
// beta Q applied as Delta(Z v) = dZ v_D + Z dv (gravity_field.hpp).
template <class T>
inline void gf_column_step(const gravity_term_row& r, const gf_inputs<T>& in, const T& v1, const T& dv1, const T& v1D,
                           const T& v2, const T& dv2, const T& v2D, T& v, T& dv) noexcept
{
    v = T(r.alpha * (in.Z * v1) - r.beta * (in.Q * v2));
    dv = T(r.alpha * (in.dZ * v1D + in.Z * dv1) - r.beta * (in.dQ * v2D + in.Q * dv2));
}

// The kernel on one lane type; add_gravity_field below routes simd::vd through it by 8-lane halves.
template <class T>
inline void add_gravity_field_lanes(const gravity_terms& g, const T rc[3], const T rh[3], T ac[3], T da[3]) noexcept
{
    const gf_inputs<T> in = make_gf_inputs<T>(g.r_ref, rc, rh);
    const gravity_term_row* row = g.rows.data();
    const int N1 = g.degree + 1; // the acceleration of degree n reads Vbar_{n+1, .}
    const T zero = T(0.0 * rc[0]);
    T a0 = zero, a1 = zero, a2 = zero; // chief
    T e0 = zero, e1 = zero, e2 = zero; // deputy - chief

    // Column 0 (Vbar_k0, k = 0..N+1; Wbar_k0 = 0), shared by both paths: the z sum, and for M >= 1 the x, y sums of
    // the b terms of order 1.
    {
        T v1 = in.V00, dv1 = in.dV00, v1D = T(v1 + dv1);
        T v2 = zero, dv2 = zero, v2D = zero;
        const bool xy = g.order > 0;
        auto acc = [&](const gravity_term_row& r, const T& v, const T& dv) {
            a2 += r.p[4] * v;
            e2 += r.p[4] * dv;
            if (xy) { // per call, not per lane
                a0 += r.p[0] * v;
                a1 += r.p[2] * v;
                e0 += r.p[0] * dv;
                e1 += r.p[2] * dv;
            }
        };
        acc(*row++, v1, dv1);
        for (int k = 1; k <= N1; ++k, ++row) {
            T v, dv;
            gf_column_step<T>(*row, in, v1, dv1, v1D, v2, dv2, v2D, v, dv);
            acc(*row, v, dv);
            v2 = v1, dv2 = dv1, v2D = v1D;
            v1 = v, dv1 = dv, v1D = T(v + dv);
        }
    }

    if (g.order == 0) {
        // Zonal path: T_k (k = 1..N+1), Vbar_k1 = X T_k, Wbar_k1 = Y T_k; S = sum p0 T_k.
        T t1 = T(row->alpha * in.V00), dt1 = T(row->alpha * in.dV00), t1D = T(t1 + dt1);
        T sT = T(row->p[0] * t1), dsT = T(row->p[0] * dt1);
        ++row;
        T t2 = zero, dt2 = zero, t2D = zero;
        for (int k = 2; k <= N1; ++k, ++row) {
            T t, dt;
            gf_column_step<T>(*row, in, t1, dt1, t1D, t2, dt2, t2D, t, dt);
            sT += row->p[0] * t;
            dsT += row->p[0] * dt;
            t2 = t1, dt2 = dt1, t2D = t1D;
            t1 = t, dt1 = dt, t1D = T(t + dt);
        }
        const T sTD = T(sT + dsT);
        a0 += in.X * sT;
        a1 += in.Y * sT;
        e0 += in.dX * sTD + in.X * dsT;
        e1 += in.dY * sTD + in.Y * dsT;
    } else {
        // Columns j = 1..M+1: the sectoral element from the previous one, then down the column.
        T sv = in.V00, sw = zero, dsv = in.dV00, dsw = zero;
        auto acc = [&](const gravity_term_row& r, const T& v, const T& w, const T& dv, const T& dw) {
            a0 += r.p[0] * v + r.p[1] * w;
            a1 += r.p[2] * v + r.p[3] * w;
            a2 += r.p[4] * v + r.p[5] * w;
            e0 += r.p[0] * dv + r.p[1] * dw;
            e1 += r.p[2] * dv + r.p[3] * dw;
            e2 += r.p[4] * dv + r.p[5] * dw;
        };
        for (int j = 1; j <= g.order + 1; ++j) {
            const double s = row->alpha;
            const T svD = T(sv + dsv), swD = T(sw + dsw);
            const T nv = T(s * (in.X * sv - in.Y * sw));
            const T nw = T(s * (in.X * sw + in.Y * sv));
            const T ndv = T(s * ((in.dX * svD + in.X * dsv) - (in.dY * swD + in.Y * dsw)));
            const T ndw = T(s * ((in.dX * swD + in.X * dsw) + (in.dY * svD + in.Y * dsv)));
            sv = nv, sw = nw, dsv = ndv, dsw = ndw;
            acc(*row++, sv, sw, dsv, dsw);
            T v1 = sv, w1 = sw, dv1 = dsv, dw1 = dsw, v1D = T(sv + dsv), w1D = T(sw + dsw);
            T v2 = zero, w2 = zero, dv2 = zero, dw2 = zero, v2D = zero, w2D = zero;
            for (int k = j + 1; k <= N1; ++k, ++row) {
                T v, w, dv, dw;
                gf_column_step<T>(*row, in, v1, dv1, v1D, v2, dv2, v2D, v, dv);
                gf_column_step<T>(*row, in, w1, dw1, w1D, w2, dw2, w2D, w, dw);
                acc(*row, v, w, dv, dw);
                v2 = v1, dv2 = dv1, v2D = v1D, w2 = w1, dw2 = dw1, w2D = w1D;
                v1 = v, dv1 = dv, v1D = T(v + dv), w1 = w, dw1 = dw, w1D = T(w + dw);
            }
        }
    }
    ac[0] += a0;
    ac[1] += a1;
    ac[2] += a2;
    da[0] += e0;
    da[1] += e1;
    da[2] += e2;
}

// The entry point. simd::vd (16 lanes, two AVX-512 registers a value) runs as two 8-lane halves (simd::v8df, one
// register): the recursion keeps ~22 values live, which as 16-lane values spill (measured 20 x 20: 16 lanes at once
// 319 ns a lane, by halves ~180 ns, the Eigen pack's speed); the halves are independent lanes, so a lane's bits are
// the same either way.
template <class T>
inline void add_gravity_field(const gravity_terms& g, const T rc[3], const T rh[3], T ac[3], T da[3]) noexcept
{
    if constexpr (std::is_same_v<T, simd::vd>) {
        for (std::size_t h = 0; h < simd::width / 8; ++h) {
            simd::v8df rc8[3], rh8[3], ac8[3], da8[3];
            for (int j = 0; j < 3; ++j) {
                rc8[j] = simd::half(rc[j], h);
                rh8[j] = simd::half(rh[j], h);
                ac8[j] = simd::half(ac[j], h);
                da8[j] = simd::half(da[j], h);
            }
            add_gravity_field_lanes<simd::v8df>(g, rc8, rh8, ac8, da8);
            for (int j = 0; j < 3; ++j) {
                simd::set_half(ac[j], h, ac8[j]);
                simd::set_half(da[j], h, da8[j]);
            }
        }
    } else {
        add_gravity_field_lanes<T>(g, rc, rh, ac, da);
    }
}

} // namespace
} // namespace relmc
