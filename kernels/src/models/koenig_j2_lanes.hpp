// The J2 mean-element models over vector lanes (koenig_j2, koenig_j2_drag, koenig_j2_drag_eccentric, and the mean
// dynamics of gim_alfriend): the orbital factors and entries of the Koenig et al. (2017) STM written once for the
// scalar functions (T = double: koenig_j2_stm, the drag columns) and the lanes (T = simd::vd), and a block of
// simd::width lanes whose per-lane epoch work (mean elements, mean ROE, rates: the scalar koenig_epoch_of) is done
// once, then every output time in vector code: the STM, the chief's secular mean elements, the deputy's from the
// ROE, both through the mean -> osculating map (j2_mean_elements_simd.hpp), their Cartesian states and the deputy's
// state in the chief's LVLH frame with the frame's true rate under J2 (koenig_j2.hpp's koenig_state_at, to rounding).
// Private to kernels/src.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/vector_math.hpp"
#include "relmc/kernels/elements/j2_mean_elements.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"

#include "elements/j2_mean_elements_simd.hpp"

#include <cmath>

namespace relmc {

// The orbital factors of the STM (koenig_j2.hpp) for mean a, e, i.
struct koenig_factors {
    double n, e, eta, kappa, E, F, G, P, Q, S, T;
};
[[nodiscard]] koenig_factors koenig_factors_of(const constants& c, const elements& chief_mean) noexcept;

// The entries of the STM that are not those of the identity (koenig_j2.hpp), rows dlambda, dex, dey, diy, columns
// da, dex, dey, dix: kt = kappa tau, (exi, eyi) at t0, (exf, eyf) at omega + omega_dot tau, (cw, sw) the cosine and
// sine of omega_dot tau. T = double or simd::vd; K the factors' type there.
template <class T> struct koenig_stm_entries {
    T m10, m12, m13, m14, m20, m22, m23, m24, m30, m32, m33, m34, m50, m52, m53, m54;
};
template <class T, class K>
[[nodiscard]] inline koenig_stm_entries<T> koenig_stm_entries_of(const K& f, T tau, T exi, T eyi, T exf, T eyf, T cw,
                                                                 T sw) noexcept
{
    const T kappa = f.kappa, E = f.E, F = f.F, G = f.G, P = f.P, Q = f.Q, S = f.S;
    const T kt = kappa * tau;
    koenig_stm_entries<T> m;
    m.m10 = -(3.5 * kappa * E * P + 1.5 * f.n) * tau;
    m.m12 = kt * exi * F * G * P;
    m.m13 = kt * eyi * F * G * P;
    m.m14 = -kt * F * S;
    m.m20 = 3.5 * kt * eyf * Q;
    m.m22 = cw - 4.0 * kt * exi * eyf * G * Q;
    m.m23 = -sw - 4.0 * kt * eyi * eyf * G * Q;
    m.m24 = 5.0 * kt * eyf * S;
    m.m30 = -3.5 * kt * exf * Q;
    m.m32 = sw + 4.0 * kt * exi * exf * G * Q;
    m.m33 = cw + 4.0 * kt * eyi * exf * G * Q;
    m.m34 = -5.0 * kt * exf * S;
    m.m50 = 3.5 * kt * S;
    m.m52 = -4.0 * kt * exi * G * S;
    m.m53 = -4.0 * kt * eyi * G * S;
    m.m54 = 2.0 * kt * f.T;
    return m;
}

namespace simd {

// koenig_factors over lanes.
struct koenig_factors_lanes {
    vd n, e, eta, kappa, E, F, G, P, Q, S, T;
};

// Phi roe0 with the entries m.
inline void apply_stm(const koenig_stm_entries<vd>& m, const vd (&r)[6], vd (&out)[6]) noexcept
{
    out[0] = r[0];
    out[1] = r[1] + m.m10 * r[0] + m.m12 * r[2] + m.m13 * r[3] + m.m14 * r[4];
    out[2] = m.m20 * r[0] + m.m22 * r[2] + m.m23 * r[3] + m.m24 * r[4];
    out[3] = m.m30 * r[0] + m.m32 * r[2] + m.m33 * r[3] + m.m34 * r[4];
    out[4] = r[4];
    out[5] = r[5] + m.m50 * r[0] + m.m52 * r[2] + m.m53 * r[3] + m.m54 * r[4];
}

// One lane's epoch as the block packs it: koenig_epoch_of's result and what j2_secular_advance and the STM derive
// from the chief's mean elements (each by the scalar functions, so the epoch has their bits).
struct koenig_lane {
    koenig_epoch ep;
    double M0 = 0.0;        //!< [rad] the chief's mean anomaly at t0 (mean_from_true)
    j2_secular_rates rates; //!< of the chief's mean elements
    koenig_factors f{};
    double cw0 = 1.0, sw0 = 0.0; //!< cos, sin of the chief's mean argument of perigee at t0
};
[[nodiscard]] koenig_lane koenig_lane_of(const constants& c, const koenig_epoch& ep) noexcept;

// The lanes' value of one field of per-lane records p[0 .. width).
template <class R, class F> [[nodiscard]] inline vd gather(const R* p, F field) noexcept
{
    vd r;
    for (std::size_t l = 0; l < width; ++l) r.set(l, field(p[l]));
    return r;
}

// A block of lanes at epoch (koenig_lane's fields over lanes, and the inclination terms of the maps).
struct koenig_block {
    bool mean_map = true;
    vd a, e, i, raan0, argp0, M0, raan_dot, argp_dot, M_dot, cw0, sw0;
    vd roe0[6];
    koenig_factors_lanes f;
    kepler_constants kc;    //!< of the chief's mean e
    bl_inclination chief_i; //!< the chief's mean i
    bl_inclination dep_i;   //!< the deputy's mean i = i + dix (constant: the STM's dix row is the identity's)
};
[[nodiscard]] koenig_block koenig_block_of(const koenig_lane* p) noexcept;

// The chief's mean elements at t (j2_secular_advance, mean anomaly reduced to [-pi, pi]), the STM's apsidal terms.
struct koenig_chief_at {
    orbit_lanes mean;
    vd exf, eyf; //!< e (cos, sin) of the mean argument of perigee at t
    vd cw, sw;   //!< cos, sin of omega_dot tau
};
[[nodiscard]] koenig_chief_at koenig_chief_of(const koenig_block& b, double t) noexcept;

// The mean ROE at t of the lanes' ROE at epoch (the STM).
void koenig_roe_at(const koenig_block& b, const koenig_chief_at& ch, double t, vd (&roe)[6]) noexcept;

// The deputy's mean elements from the chief's (m) and the ROE (roe.hpp elements_from_roe).
[[nodiscard]] inline orbit_lanes elements_from_roe(const orbit_lanes& m, const bl_inclination& dep_i,
                                                   const vd (&roe)[6]) noexcept
{
    orbit_lanes d;
    d.a = m.a * (1.0 + roe[0]);
    const vd ex = m.e * m.cw + roe[2], ey = m.e * m.sw + roe[3];
    d.e = sqrt(ex * ex + ey * ey);
    // argp near the chief's (a circular deputy gets the chief's): the turn from the chief's perigee to the deputy's.
    const lane_set eccentric = lanes_lt(vd(0.0), d.e);
    const vd dw = choose(eccentric, atan2_small(ey * m.cw - ex * m.sw, ex * m.cw + ey * m.sw), vd(0.0));
    const vd ie = 1.0 / d.e;
    d.cw = choose(eccentric, ex * ie, m.cw);
    d.sw = choose(eccentric, ey * ie, m.sw);
    d.argp = m.argp + dw;
    d.ci = dep_i.ci;
    d.si = dep_i.si;
    const vd d_raan = roe[5] / m.si;
    d.raan = m.raan + d_raan;
    const sincos_result sO = sincos_turned(m.cO, m.sO, d_raan, d.raan);
    d.cO = sO.c;
    d.sO = sO.s;
    const vd dM = roe[1] - d_raan * m.ci - dw;
    d.M = m.M + dM;
    // From the chief's E = M + e sin E: x0 = E - d.M = e sin E - dM.
    const kepler_solution ks = solve_kepler_near(d.M, d.e, m.e * m.sE - dM, m.sE, m.cE);
    d.sE = ks.sE;
    d.cE = ks.cE;
    return d;
}

// The LVLH frame of a chief at the inertial state rv (lvlh.hpp): the rows x, y, z of dcm_HN, and its true rate under
// two-body + J2, omega_HN_H = (om_x, 0, om_z) (lvlh_from_chief(c, two_body_j2(), t, rv); om_z alone is the
// osculating two-body rate).
struct lvlh_lanes {
    vd x[3], y[3], z[3];
    vd om_x, om_z;
};
[[nodiscard]] inline lvlh_lanes lvlh_j2_of(const constants& c, const vd (&rv)[6]) noexcept
{
    const vd *r = rv, *v = rv + 3;
    const vd h[3] = {r[1] * v[2] - r[2] * v[1], r[2] * v[0] - r[0] * v[2], r[0] * v[1] - r[1] * v[0]};
    const vd rn = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]), hn = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    const vd irn = 1.0 / rn, ihn = 1.0 / hn;
    lvlh_lanes f;
    for (std::size_t j = 0; j < 3; ++j) {
        f.x[j] = r[j] * irn;
        f.z[j] = h[j] * ihn;
    }
    f.y[0] = f.z[1] * f.x[2] - f.z[2] * f.x[1];
    f.y[1] = f.z[2] * f.x[0] - f.z[0] * f.x[2];
    f.y[2] = f.z[0] * f.x[1] - f.z[1] * f.x[0];
    // J2 acceleration (force_j2.hpp): P (x c, y c, z (c + 2)), c = 1 - 5 z^2 / r^2, P = -3/2 J2 mu R_E^2 / r^5.
    const vd irc2 = irn * irn;
    const vd P = (-1.5 * c.j2 * c.mu * c.r_e * c.r_e) * (irc2 * irc2 * irn);
    const vd cz = 1.0 - 5.0 * (r[2] * r[2] * irc2);
    const vd a_dot_z = P * (cz * (r[0] * f.z[0] + r[1] * f.z[1] + r[2] * f.z[2]) + 2.0 * r[2] * f.z[2]);
    f.om_x = rn * a_dot_z * ihn;
    f.om_z = hn * (irn * irn);
    return f;
}

// The relative state in the frame f of an inertial difference (d, dv) (N axes), velocity in the rotating convention
// of f's rate: rho_H = dcm d, v = dcm dv - omega x rho_H (lvlh.hpp relative_from_inertial).
inline void relative_in_frame(const lvlh_lanes& f, const vd (&d)[3], const vd (&dv)[3], vd (&out)[6]) noexcept
{
    const auto dot = [](const vd(&a)[3], const vd(&b)[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    const vd p[3] = {dot(f.x, d), dot(f.y, d), dot(f.z, d)};
    const vd w[3] = {dot(f.x, dv), dot(f.y, dv), dot(f.z, dv)};
    out[0] = p[0];
    out[1] = p[1];
    out[2] = p[2];
    out[3] = w[0] + f.om_z * p[1];
    out[4] = w[1] - (f.om_z * p[0] - f.om_x * p[2]);
    out[5] = w[2] - f.om_x * p[1];
}

// The state at t of the mean ROE roe (at t) of the block's lanes: koenig_state_at over lanes.
void koenig_state_at(const constants& c, const koenig_block& b, const koenig_chief_at& ch, const vd (&roe)[6],
                     vd (&out)[6]) noexcept;

} // namespace simd
} // namespace relmc
