// Atmospheric density of the chief and its deputy-minus-chief difference per lane (atmosphere.hpp's models), formed
// from O(rho) quantities only, for force_drag.hpp and atmosphere.cpp. Internal linkage, like force_terms.hpp.
//
// Geometry (r_D = r_C + rho): d = rho . (2 r_C + rho) = r_D^2 - r_C^2, Delta|r| = d / (|r_C| + |r_D|),
// w = z^2 / r^2, Delta w = (rho_z (2 z_C + rho_z) - w_C d) / r_D^2 (forces.hpp's J2 form), and the altitude
// h = |r| - R (1 - f w) has Delta h = Delta|r| + R f Delta w.
// Exponential: Delta rho = rho_C expm1(-Delta h / H).
// Harris-Priester, rho = rho_m (1 - c) + rho_M c with c = u^(n/2), u = (1 + e_b . e_r) / 2:
//     Delta rho = Delta rho_m (1 - c_D) + Delta rho_M c_D + (rho_M,C - rho_m,C) Delta c,
//     Delta rho_m = rho_m,C expm1(-Delta h / H_m,i) (the same for rho_M), when r_C and r_D lie in the same segment i,
//     Delta c = Delta u sum_j u_C^j u_D^(n/2-1-j) for even n <= 10 (polynomial: M&G's n = 2 and 6), else
//     Delta c = c_C expm1((n/2) log1p(Delta u / u_C)), Delta u = e_b . Delta e_r / 2,
//     Delta e_r = rho / |r_D| - r_C Delta|r| / (|r_C| |r_D|).
// Direct differences, where no O(rho) form exists (documented cost): a pair straddling a table node (Delta rho_m =
// rho_m(h_D) - rho_m(h_C), each from its own segment: relative error ~1e-16 H / |Delta h|, 6e-12 at 1 m and
// H = 60 km; a pair is in this case for a fraction |Delta h| / (10..40 km) of the time), and a chief within 1e-12 of
// the bulge's antapex for odd or fractional n (u_C < 1e-12: Delta c = c_D - c_C, where c <= 1e-12 makes the bulge term
// negligible anyway).
// exp(x) is formed as 2^k (1 + expm1(x - k ln 2)) (simd::vd has no exp; the reduction keeps 1 + expm1 to ~1 ulp).
#pragma once

#include "core/lane_ops.hpp"
#include "relmc/kernels/forces/atmosphere.hpp"

#include <cmath>
#include <cstring>

namespace relmc {
namespace {

inline double lexp(double x) noexcept
{
    return std::exp(x);
}
inline pack lexp(const pack& x) noexcept
{
    return pack_map(x, [](double a) { return std::exp(a); });
}
// exp for simd::vd: x = k ln 2 + r, |r| <= ln 2 / 2, exp x = 2^k (1 + expm1 r) (ln 2 split in two parts, k ln2_hi
// exact for |k| < 2^20). Valid for -700 < x < 700 (every use here: x <= 0 and > -700 for any altitude above 0).
inline simd::vd lexp(const simd::vd& x) noexcept
{
    constexpr double inv_ln2 = 1.4426950408889634;
    constexpr double ln2_hi = 0x1.62e42fee00000p-1; // 33 significant bits
    constexpr double ln2_lo = 0x1.a39ef35793c76p-33;
    const simd::vd xc = simd::min(simd::max(x, simd::vd(-700.0)), simd::vd(700.0));
    const simd::vd k = simd::nearbyint(xc * inv_ln2);
    const simd::vd r = (xc - k * ln2_hi) - k * ln2_lo;
    const simd::vd e = 1.0 + simd::expm1(r);
    using v16di = long long __attribute__((vector_size(8 * simd::width)));
    const v16di bits = (__builtin_convertvector(k.v, v16di) + 1023) << 52; // 2^k, |k| < 1022
    simd::vd p2;
    std::memcpy(&p2.v, &bits, sizeof bits);
    return e * p2;
}

template <class T> struct density_pair {
    T rho_C; //!< [kg/m^3] density at the chief
    T d_rho; //!< [kg/m^3] density at the deputy minus density at the chief
};

// Segment of an altitude in the Harris-Priester table (end segments continued outside 100..1000 km).
inline std::size_t hp_segment_of(const harris_priester_table& tb, double h) noexcept
{
    const double cell = std::floor((h - 100.0e3) * 1.0e-4);
    if (!(cell >= 0.0)) return 0; // also NaN
    if (cell >= static_cast<double>(harris_priester_table::n_cells)) return harris_priester_table::n_nodes - 2;
    return tb.cell_segment[static_cast<std::size_t>(cell)];
}

template <class T>
inline density_pair<T> density_lanes(const atmosphere_model& m, const T rc[3], const T rh[3], const T e_sun[3]) noexcept
{
    constexpr std::size_t W = lane_count_v<T>;
    const T rc2 = rc[0] * rc[0] + rc[1] * rc[1] + rc[2] * rc[2];
    const T d = rh[0] * (2.0 * rc[0] + rh[0]) + rh[1] * (2.0 * rc[1] + rh[1]) + rh[2] * (2.0 * rc[2] + rh[2]);
    const T rd2 = rc2 + d;
    const T rcn = vsqrt(rc2), rdn = vsqrt(rd2);
    const T dr = d / (rcn + rdn);
    const T w_C = rc[2] * rc[2] / rc2;
    const T dw = (rh[2] * (2.0 * rc[2] + rh[2]) - w_C * d) / rd2;
    const double Rf = m.r_ref * m.flattening;
    const T h_C = rcn - (m.r_ref - Rf * w_C);
    const T dh = dr + Rf * dw;

    density_pair<T> out{h_C, h_C};
    if (m.kind == atmosphere_kind::exponential) {
        const exponential_atmosphere& ex = m.exponential;
        const double ih = 1.0 / ex.scale_height;
        out.rho_C = ex.rho0 * lexp(T((ex.h0 - h_C) * ih));
        out.d_rho = out.rho_C * lexpm1(T(-dh * ih));
        return out;
    }

    const harris_priester_table& tb = harris_priester_mean();
    const harris_priester_atmosphere& hp = m.harris_priester;
    // Per-lane segment data of the chief (and, only if some pair straddles a node, of the deputy), gathered into
    // arrays, then loaded.
    alignas(64) double g[11][W];
    std::size_t seg_D[W];
    bool any_cross = false;
    for (std::size_t l = 0; l < W; ++l) {
        const double hc = lane_get(h_C, l);
        const std::size_t sc = hp_segment_of(tb, hc), sd = hp_segment_of(tb, hc + lane_get(dh, l));
        g[0][l] = tb.h[sc];
        g[1][l] = tb.rho_min[sc];
        g[2][l] = tb.rho_max[sc];
        g[3][l] = tb.inv_h_min[sc];
        g[4][l] = tb.inv_h_max[sc];
        g[10][l] = sc == sd ? 0.0 : 1.0;
        seg_D[l] = sd;
        any_cross = any_cross || sc != sd;
    }
    const T h0C = lane_load<T>(g[0]), rmC = lane_load<T>(g[1]), rMC = lane_load<T>(g[2]);
    const T imC = lane_load<T>(g[3]), iMC = lane_load<T>(g[4]);
    const T x_C = h_C - h0C;
    const T rho_m_C = rmC * lexp(T(-x_C * imC));
    const T rho_M_C = rMC * lexp(T(-x_C * iMC));
    T d_rho_m = rho_m_C * lexpm1(T(-dh * imC));
    T d_rho_M = rho_M_C * lexpm1(T(-dh * iMC));
    if (any_cross) {
        for (std::size_t l = 0; l < W; ++l) {
            const std::size_t sd = seg_D[l];
            g[5][l] = tb.h[sd];
            g[6][l] = tb.rho_min[sd];
            g[7][l] = tb.rho_max[sd];
            g[8][l] = tb.inv_h_min[sd];
            g[9][l] = tb.inv_h_max[sd];
        }
        const T h0D = lane_load<T>(g[5]), rmD = lane_load<T>(g[6]), rMD = lane_load<T>(g[7]);
        const T imD = lane_load<T>(g[8]), iMD = lane_load<T>(g[9]), cross = lane_load<T>(g[10]);
        const T x_D = (h_C + dh) - h0D;
        const T cm = rmD * lexp(T(-x_D * imD)) - rho_m_C;
        const T cM = rMD * lexp(T(-x_D * iMD)) - rho_M_C;
        d_rho_m = where_lt(cross, T(0.5), d_rho_m, cm);
        d_rho_M = where_lt(cross, T(0.5), d_rho_M, cM);
    }

    // Bulge: e_b = R3(-lag) e_sun, u = (1 + e_b . e_r) / 2, c = u^(n/2).
    const double cl = std::cos(hp.lag), sl = std::sin(hp.lag);
    const T eb[3] = {cl * e_sun[0] - sl * e_sun[1], sl * e_sun[0] + cl * e_sun[1], e_sun[2]};
    const T irc = 1.0 / rcn, ird = 1.0 / rdn;
    const T cos_C = (eb[0] * rc[0] + eb[1] * rc[1] + eb[2] * rc[2]) * irc;
    const T irr = dr * (irc * ird);
    const T d_cos =
        (eb[0] * rh[0] + eb[1] * rh[1] + eb[2] * rh[2]) * ird - (eb[0] * rc[0] + eb[1] * rc[1] + eb[2] * rc[2]) * irr;
    const double half_n = 0.5 * hp.n;
    const T u_C = lane_max(T(0.5 + 0.5 * cos_C), T(0.0 * cos_C));
    const T du = 0.5 * d_cos;
    const T u_D = lane_max(T(u_C + du), T(0.0 * cos_C));
    T c_C, dc;
    const int k = static_cast<int>(hp.n / 2.0);
    if (hp.n == 2.0 * k && k >= 1 && k <= 5) {
        // Even n = 2k (M&G's 2 and 6): c = u^k, Delta c = Delta u sum_j u_C^j u_D^(k-1-j), no transcendental.
        T s = T(1.0 + 0.0 * u_C);
        c_C = u_C;
        for (int j = 1; j < k; ++j) {
            s = s * u_D + c_C;
            c_C = c_C * u_C;
        }
        dc = du * s;
    } else {
        const T tiny = T(1e-12 + 0.0 * cos_C);
        const T u_Cs = lane_max(u_C, tiny);
        c_C = where_lt(u_C, tiny, T(0.0 * u_C), lexp(T(half_n * llog1p(T(u_Cs - 1.0)))));
        dc = c_C * lexpm1(T(half_n * llog1p(lane_max(T(du / u_Cs), T(-1.0 + 0.0 * du)))));
        bool any_antapex = false;
        for (std::size_t l = 0; l < W; ++l) any_antapex = any_antapex || lane_get(u_C, l) < 1e-12;
        if (any_antapex) { // the direct difference, only in lanes with u_C < 1e-12 (others keep their bits)
            const T c_D_direct = lexp(T(half_n * llog1p(T(lane_max(u_D, tiny) - 1.0))));
            dc = where_lt(u_C, tiny, T(where_lt(u_D, tiny, T(0.0 * u_C), c_D_direct) - c_C), dc);
        }
    }
    const T c_D = c_C + dc;
    out.rho_C = rho_m_C + (rho_M_C - rho_m_C) * c_C;
    out.d_rho = d_rho_m * (1.0 - c_D) + d_rho_M * c_D + (rho_M_C - rho_m_C) * dc;
    return out;
}

} // namespace
} // namespace relmc
