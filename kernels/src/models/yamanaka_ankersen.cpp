#include "relmc/kernels/models/yamanaka_ankersen.hpp"

#include "relmc/kernels/core/vector_math.hpp"

#include "core/elements_simd.hpp"

#include <cmath>

namespace relmc {

namespace {

using simd::vd;

// A block of simd::width lanes at times t[0..nt). Per block: the scaled initial state, the pseudo-initial values K
// (YA's closed-form inverse) and the epoch's mean anomaly. Per time: Kepler's equation, cos f and sin f from E (cos f =
// (cos E - e) / (1 - e cos E), sin f = sqrt(1 - e^2) sin E / (1 - e cos E): no atan2 and no second sincos), then Phi(f)
// K. Every entry point runs this one function, so a lane's bits never depend on the call.
[[gnu::noinline]] void ya_block(const constants& cst, const vd (&chief)[6], const vd (&rel)[6], const double* t,
                                std::size_t nt, const simd::block_out& out) noexcept
{
    const vd a = chief[0], e = chief[1], f0 = chief[5];
    const vd x = rel[0], y = rel[1], z = rel[2], vx = rel[3], vy = rel[4], vz = rel[5];
    const vd one_e2 = (1.0 - e) * (1.0 + e);
    const vd p = a * one_e2;
    const vd k2 = simd::sqrt(cst.mu / (p * p * p)); // f_dot = k2 rho^2
    const vd n = simd::sqrt(cst.mu / (a * a * a));
    const vd s1e = simd::sqrt(one_e2);

    // Scaled initial state in YA's in-plane variables X = y (along-track), Z = -x (radial inward).
    const simd::sincos_result sc0 = simd::sincos(f0);
    const vd c0 = sc0.c, s0 = sc0.s;
    const vd r0 = 1.0 + e * c0;
    const vd ik0 = 1.0 / (k2 * r0);
    const vd Xt = r0 * y;
    const vd Zt = -r0 * x;
    const vd Xp = -e * s0 * y + vy * ik0;
    const vd Zp = e * s0 * x - vx * ik0;

    // Pseudo-initial values K = Phi^-1(f0) [X~, Z~, X~', Z~'] (YA's closed-form inverse).
    const vd ss0 = r0 * s0, cc0 = r0 * c0;
    const vd ir0 = 1.0 / r0;
    const vd inv = 1.0 / one_e2;
    const vd K0 = inv * (one_e2 * Xt + 3.0 * e * ss0 * (ir0 + ir0 * ir0) * Zt - e * ss0 * (1.0 + ir0) * Xp +
                         (2.0 - e * cc0) * Zp);
    const vd K1 = inv * (-3.0 * ss0 * (ir0 + e * e * ir0 * ir0) * Zt + ss0 * (1.0 + ir0) * Xp + (cc0 - 2.0 * e) * Zp);
    const vd K2 = inv * (-3.0 * (cc0 * ir0 + e) * Zt + (cc0 * (1.0 + ir0) + e) * Xp - ss0 * Zp);
    const vd K3 = inv * ((3.0 * r0 + e * e - 1.0) * Zt - r0 * r0 * Xp + e * ss0 * Zp);

    // Out of plane: z~'' + z~ = 0 in f.
    const vd W = r0 * z;
    const vd Wp = -e * s0 * z + vz * ik0;

    // Mean anomaly at epoch.
    const vd E0 = simd::eccentric_from_true(f0, s0, c0, e);
    const vd M0 = E0 - e * simd::sincos(E0).s;
    const simd::kepler_constants kc = simd::kepler_constants_of(e);

    for (std::size_t kt = 0; kt < nt; ++kt) {
        // Chief's true anomaly at t (Kepler) and Phi(f).
        const simd::kepler_solution ks = simd::solve_kepler(M0 + n * t[kt], kc);
        const vd iden = 1.0 / (1.0 - e * ks.cE);
        const vd cf = (ks.cE - e) * iden, sf = s1e * ks.sE * iden;
        const vd r = 1.0 + e * cf;
        const vd ir = 1.0 / r;
        const vd s = r * sf, c = r * cf;
        const vd sp = cf + e * (cf * cf - sf * sf);
        const vd cp = -(sf + 2.0 * e * sf * cf);
        const vd J = k2 * t[kt];
        const vd X1 = K0 - c * (1.0 + ir) * K1 + s * (1.0 + ir) * K2 + 3.0 * r * r * J * K3;
        const vd Z1 = s * K1 + c * K2 + (2.0 - 3.0 * e * s * J) * K3;
        const vd X1p = 2.0 * s * K1 + (2.0 * c - e) * K2 + 3.0 * (1.0 - 2.0 * e * s * J) * K3;
        const vd Z1p = sp * K1 + cp * K2 - 3.0 * e * (sp * J + s * ir * ir) * K3;

        // Back to physical variables: q = q~ / rho, q_dot = k2 (rho q~' + e sin f q~).
        const vd esf = e * sf;
        const vd dc = cf * c0 + sf * s0; // cos(f - f0)
        const vd ds = sf * c0 - cf * s0; // sin(f - f0)
        const vd W1 = W * dc + Wp * ds;
        const vd W1p = -W * ds + Wp * dc;
        const vd o[6] = {
            -Z1 * ir,
            X1 * ir,
            W1 * ir,
            -k2 * (r * Z1p + esf * Z1),
            k2 * (r * X1p + esf * X1),
            k2 * (r * W1p + esf * W1),
        };
        out.put(kt, o);
    }
}

} // namespace

state6 yamanaka_ankersen_propagate(double mu, double a, double e, double f0, const state6& rel0_H, double t) noexcept
{
    elements chief;
    chief.a = a;
    chief.e = e;
    chief.f = f0;
    return simd::run_scalar<ya_block>(constants{mu, 0.0, 0.0}, chief, rel0_H, t);
}

mat6 yamanaka_ankersen_stm(double mu, double a, double e, double f0, double t) noexcept
{
    // The propagation is linear in rel0: column j is the image of the j-th unit state.
    mat6 m;
    for (int j = 0; j < 6; ++j) {
        state6 in = state6::Zero();
        in[j] = 1.0;
        m.col(j) = yamanaka_ankersen_propagate(mu, a, e, f0, in, t);
    }
    return m;
}

constexpr model_entry yamanaka_ankersen_model{
    "yamanaka_ankersen",
    "Yamanaka & Ankersen, JGCD 25(1) 2002: state transition matrix of the Tschauner-Hempel equations",
    "any 0 <= e < 1, linearized two-body relative motion (error grows as separation^2)",
    {},
    {},
    simd::model_kernel_of<ya_block>};

} // namespace relmc
