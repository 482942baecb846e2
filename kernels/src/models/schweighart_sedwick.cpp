#include "relmc/kernels/models/schweighart_sedwick.hpp"

#include "relmc/kernels/core/vector_math.hpp"

#include <cmath>

namespace relmc {

namespace {

using simd::vd;

// Lane-wise a where mask, else b.
[[nodiscard]] vd select(vd mask_positive, vd a, vd b) noexcept
{
    return mask_positive.v > 0.0 ? a.v : b.v;
}

struct coefficients_v {
    vd r_ref, n, s, c, w, q, l, sin_phi, cos_phi;
};

// The header's coefficients for a block of lanes.
coefficients_v coefficients(const constants& k, const vd (&chief)[6], const vd (&rel)[6]) noexcept
{
    const vd a = chief[0], e = chief[1];
    const simd::sincos_result inc = simd::sincos(chief[2]);
    const vd u = chief[4] + chief[5];
    const simd::sincos_result su = simd::sincos(u);
    const simd::sincos_result sf = simd::sincos(chief[5]);
    const double j2r2 = k.j2 * k.r_e * k.r_e; // [m^2]
    coefficients_v o;
    // Reference orbit: the chief's osculating semi-major axis (docs/schweighart-sedwick.md says why).
    o.r_ref = a;
    o.n = simd::sqrt(k.mu / (o.r_ref * o.r_ref * o.r_ref));
    const vd kj = j2r2 / (o.r_ref * o.r_ref); // [-] J2 (R_E / r_ref)^2
    o.s = 0.375 * kj * (1.0 + 3.0 * (inc.c * inc.c - inc.s * inc.s));
    o.c = simd::sqrt(1.0 + o.s);
    o.w = o.n * simd::sqrt(1.0 - o.s); // n sqrt(2 - c^2)
    const vd nc = o.n * o.c;

    // The deputy's orbit normal in the chief's LVLH axes, from the inertial state (osculating frame rate:
    // v_D = v_C + rel velocity + theta_dot z x rho).
    const vd p = a * (1.0 - e * e);
    const vd r0 = p / (1.0 + e * sf.c);
    const vd h = simd::sqrt(k.mu * p);
    const vd theta_dot = h / (r0 * r0);
    const vd r_dot = k.mu / h * e * sf.s;
    const vd x = rel[0], y = rel[1], z = rel[2];
    const vd vx = r_dot + rel[3] - theta_dot * y;
    const vd vy = r0 * theta_dot + rel[4] + theta_dot * x;
    const vd vz = rel[5];
    const vd hx = y * vz - z * vy;
    const vd hy = z * vx - (r0 + x) * vz;
    const vd hz = (r0 + x) * vy - y * vx;
    const vd hp = simd::sqrt(hx * hx + hy * hy);
    const vd hn = simd::sqrt(hx * hx + hy * hy + hz * hz);
    const vd sin_big_phi = hp / hn, cos_big_phi = hz / hn;
    // Unit in-plane direction of h2's tilt (any unit vector when the planes coincide: then l = 0 and q is the
    // coplanar k, and z stays the homogeneous solution).
    const vd inv_hp = 1.0 / simd::max(hp, 1e-300);
    const vd ehx = select(hp, hx * inv_hp, 1.0), ehy = select(hp, hy * inv_hp, 0.0);
    // Earth's pole in LVLH: (sin i sin u, sin i cos u, cos i).
    const vd px = inc.s * su.s, py = inc.s * su.c, pz = inc.c;
    const vd cos_i2 = (px * hx + py * hy + pz * hz) / hn;
    const vd pe = px * ehx + py * ehy;
    // D = (cos i1 - cos i2) / sin Phi, without the division (1 - cos Phi = sin^2 Phi / (1 + cos Phi)).
    const vd d = pz * sin_big_phi / (1.0 + cos_big_phi) - pe;
    const vd big_k = -1.5 * o.n * kj; // Omega_dot_j = big_k cos i_j
    // dPhi/dt = -(Omega_dot_1 - Omega_dot_2) (pole . d_hat), d_hat = (-ehy, ehx, 0).
    const vd phi_dot = -big_k * d * sin_big_phi * (py * ehx - px * ehy);
    o.l = o.r_ref * phi_dot;
    // Rate of d_hat about h1: -(Omega_dot_1 - Omega_dot_2) cos Phi (pole . (h1 x d_hat)) / sin Phi
    // + Omega_dot_2 cos i1, with h1 x d_hat = -(ehx, ehy, 0).
    const vd omega_d = big_k * (d * cos_big_phi * pe + cos_i2 * inc.c);
    o.q = nc - omega_d;
    // The chief's angle from d_hat at epoch: sin = -d_hat_y, cos = d_hat_x.
    o.sin_phi = -ehx;
    o.cos_phi = -ehy;
    return o;
}

void ss_block(const constants& k, const vd (&chief)[6], const vd (&rel)[6], const double* t, std::size_t nt,
              const simd::block_out& out) noexcept
{
    const coefficients_v co = coefficients(k, chief, rel);
    const vd x0 = rel[0], y0 = rel[1], z0 = rel[2], vx0 = rel[3], vy0 = rel[4], vz0 = rel[5];
    const vd nc2 = 2.0 * co.n * co.c;
    const vd big_c = vy0 + nc2 * x0;           // [m/s] integral of the y equation
    const vd xp = nc2 * big_c / (co.w * co.w); // [m] centre of the radial oscillation
    const vd drift = big_c - nc2 * xp;         // [m/s] secular along-track rate
    const vd dx = x0 - xp;
    const vd vx_w = vx0 / co.w;
    const vd y_s = -nc2 / co.w;
    const vd bzq = vz0 - co.l * co.sin_phi; // [m/s] q times the sin q t coefficient of z
    const vd bz = bzq / co.q;
    for (std::size_t j = 0; j < nt; ++j) {
        const simd::sincos_result sw = simd::sincos(co.w * t[j]);
        const simd::sincos_result sq = simd::sincos(co.q * t[j]);
        const vd x = xp + dx * sw.c + vx_w * sw.s;
        const vd sin_f = sq.s * co.cos_phi + sq.c * co.sin_phi; // sin(q t + phi)
        const vd cos_f = sq.c * co.cos_phi - sq.s * co.sin_phi;
        const vd lt = co.l * t[j];
        const vd o[6] = {
            x,
            y0 + drift * t[j] + y_s * (dx * sw.s + vx_w * (1.0 - sw.c)),
            z0 * sq.c + bz * sq.s + lt * sin_f,
            vx0 * sw.c - dx * co.w * sw.s,
            big_c - nc2 * x,
            -z0 * co.q * sq.s + bzq * sq.c + co.l * sin_f + lt * co.q * cos_f,
        };
        out.put(j, o);
    }
}

} // namespace

schweighart_sedwick_coefficients schweighart_sedwick_coefficients_of(const constants& c, const elements& chief0,
                                                                     const state6& rel0_H) noexcept
{
    const vd chief[6] = {chief0.a, chief0.e, chief0.i, chief0.raan, chief0.argp, chief0.f};
    const vd rel[6] = {rel0_H[0], rel0_H[1], rel0_H[2], rel0_H[3], rel0_H[4], rel0_H[5]};
    const coefficients_v o = coefficients(c, chief, rel);
    return {o.r_ref[0], o.n[0], o.s[0], o.c[0], o.q[0], o.l[0], std::atan2(o.sin_phi[0], o.cos_phi[0])};
}

constexpr model_entry schweighart_sedwick_model{
    "schweighart_sedwick",
    "Schweighart & Sedwick, JGCD 25(6) 2002: linearized J2 equations about a circular reference orbit (in-plane "
    "c, n c terms) with the cross-track solution for the differential nodal precession",
    "near-circular chief (r_ref = a, i_ref = i), separation << orbit radius, first order in J2; from osculating "
    "states the along-track J2 drift is not captured (docs/schweighart-sedwick.md)",
    {},
    {},
    simd::model_kernel_of<ss_block>};

} // namespace relmc
