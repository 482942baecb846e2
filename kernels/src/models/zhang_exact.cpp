#include "relmc/kernels/models/zhang_exact.hpp"

#include "relmc/kernels/core/vector_math.hpp"

#include "core/elements_simd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace relmc {

namespace {

// Kepler's equation for the long double path (the double path uses simd::solve_kepler of elements_simd.hpp). Newton
// from E = M + e sin M on the reduced M, iterated to a step below 2 ulp (at most 50 steps; Newton's convergence is
// quadratic from this starter for e < 1 once |dE| < 1).
long double solve_kepler_ld(long double M, long double e) noexcept
{
    constexpr long double tau = 2.0L * std::numbers::pi_v<long double>;
    const long double k = std::nearbyint(M / tau);
    const long double Mr = M - k * tau;
    long double E = Mr + e * std::sin(Mr);
    for (int it = 0; it < 50; ++it) {
        const long double d = (E - e * std::sin(E) - Mr) / (1.0L - e * std::cos(E));
        E -= d;
        if (std::abs(d) <= 2.0L * std::numeric_limits<long double>::epsilon() * std::max(1.0L, std::abs(E))) break;
    }
    return E + k * tau;
}

using simd::vd;

// sin and cos together, and Kepler's equation with sin E and cos E of the solution: the vd versions (vector_math.hpp,
// elements_simd.hpp) for the double path, libm's long double functions for the extended path.
struct sincos_ld {
    long double s, c;
};
inline sincos_ld sincos_of(long double x) noexcept
{
    return {std::sin(x), std::cos(x)};
}
inline simd::sincos_result sincos_of(vd x) noexcept
{
    return simd::sincos(x);
}

struct kepler_ld {
    long double E, sE, cE;
};
inline kepler_ld kepler_of(long double M, long double e) noexcept
{
    const long double E = solve_kepler_ld(M, e);
    return {E, std::sin(E), std::cos(E)};
}
inline simd::kepler_solution kepler_of(vd M, const simd::kepler_constants& kc) noexcept
{
    return simd::solve_kepler(M, kc);
}
// The e-only part of the solver, formed once per initial state (the long double solver needs e alone).
struct kepler_constants_ld {
    long double e;
};
inline kepler_constants_ld kepler_constants_of(long double e) noexcept
{
    return {e};
}
inline kepler_ld kepler_of(long double M, const kepler_constants_ld& kc) noexcept
{
    return kepler_of(M, kc.e);
}

// f - M as a function of E (the equation of the centre): small, O(e), and free of the revolution count.
template <class T> inline T centre_of_E(T sE, T cE, T e) noexcept
{
    using std::atan2, std::sqrt;
    const T b = e / (T(1) + sqrt((T(1) - e) * (T(1) + e)));
    return T(2) * atan2(b * sE, T(1) - b * cE) + e * sE;
}

template <class T> struct coeffs {
    T X;              // x0 + R0
    T r0, rdot0;      // (6a), (6b)
    T r_f, wf, wr, e; // vis-viva, omega_f, omega_r, (7a)
    T dwf;            // omega_f - omega_r
    T ecE, esE;       // e cos E0, e sin E0: the two terms of (7a)
    T ecf, esf;       // e cos theta_f0, e sin theta_f0: (6c)
    T s1e;            // sqrt(1 - e^2)
    T om;             // theta_dot0 = sqrt(1 - e^2) (R_f / r0)^2 omega_f
    T v1, v2, v3, v4, v5, v6;
};

// Eqs (6a)-(6c), (7a), (8b). Differences of R0-sized quantities that the formulas need (r0 - R0, R_f - R0, R_f - r0,
// omega_f - omega_r) are formed from the relative state without cancellation; the values are those of the paper's
// expressions, only rounded less.
template <class T> inline coeffs<T> make_coeffs(T mu, T R0, T x0, T y0, T z0, T vx0, T vy0, T vz0) noexcept
{
    using std::sqrt, std::expm1, std::log1p;
    coeffs<T> k;
    k.wr = sqrt(mu / (R0 * R0 * R0));
    k.X = x0 + R0;
    k.r0 = sqrt(k.X * k.X + y0 * y0 + z0 * z0);                                // (6a)
    const T dr = (T(2) * R0 * x0 + x0 * x0 + y0 * y0 + z0 * z0) / (k.r0 + R0); // r0 - R0
    k.rdot0 = (vx0 * k.X + vy0 * y0 + vz0 * z0) / k.r0;                        // (6b)
    // Inertial velocity on the rotating axes, and the deputy's energy relative to the reference orbit's
    // (-mu / (2 R0), speed omega_r R0): vis-viva R_f = -mu / (2 energy).
    const T Vx = vx0 - k.wr * y0;
    const T dVy = vy0 + k.wr * x0; // Vy - omega_r R0
    const T Vz = vz0;
    const T dV2 = Vx * Vx + dVy * (dVy + T(2) * k.wr * R0) + Vz * Vz; // V^2 - mu / R0
    const T d_energy = T(0.5) * dV2 + mu * dr / (k.r0 * R0);
    const T energy_r = -mu / (T(2) * R0);
    const T energy_f = energy_r + d_energy;
    k.r_f = -mu / (T(2) * energy_f);
    const T d_rf = mu * d_energy / (T(2) * energy_r * energy_f); // R_f - R0
    k.wf = sqrt(mu / (k.r_f * k.r_f * k.r_f));
    k.dwf = k.wr * expm1(T(1.5) * log1p(-d_rf / k.r_f)); // omega_r ((R0 / R_f)^(3/2) - 1)
    k.ecE = (d_rf - dr) / k.r_f;                         // (7a), first term: 1 - r0 / R_f
    k.esE = (k.r0 / k.r_f) * (k.rdot0 / (k.wf * k.r_f)); // (7a), second term
    k.e = sqrt(k.ecE * k.ecE + k.esE * k.esE);           // (7a)
    k.s1e = sqrt((T(1) - k.e) * (T(1) + k.e));
    k.ecf = (d_rf - dr) / k.r0 - k.e * k.e * (k.r_f / k.r0); // (6c): (1 - e^2) R_f / r0 - 1
    k.esf = k.s1e * (k.rdot0 / (k.wf * k.r_f));              // (6c)
    const T rr = k.r_f / k.r0;
    k.om = k.s1e * rr * rr * k.wf;
    const T dw = k.wr - k.om;
    const T rd_r = k.rdot0 / k.r0;
    k.v1 = -vy0 - dw * k.X + rd_r * y0; // (8b)
    k.v2 = -k.v1 + T(2) * k.om * k.X;
    k.v3 = vx0 - dw * y0 - rd_r * k.X;
    k.v4 = -k.v3 + T(2) * k.om * y0;
    k.v5 = k.om * z0;
    k.v6 = vz0 - rd_r * z0;
    return k;
}

// The per-lane constants of one initial state: the coefficients and the epoch's eccentric anomaly terms.
template <class T> struct epoch {
    coeffs<T> k;
    T centre0; // (f - M)(E0)
    T E0;
    T N;                                   // numerator of (7b)
    T s1e3;                                // (1 - e^2)^(3/2)
    decltype(kepler_constants_of(T{})) kc; // Kepler's equation for the deputy's e
};

template <class T> inline epoch<T> make_epoch(T mu, T R0, const T (&in)[6]) noexcept
{
    using std::atan2;
    epoch<T> ep;
    ep.k = make_coeffs<T>(mu, R0, in[0], in[1], in[2], in[3], in[4], in[5]);
    const coeffs<T>& k = ep.k;
    ep.E0 = atan2(k.esE, k.ecE);
    const auto sc0 = sincos_of(ep.E0);
    ep.centre0 = centre_of_E(sc0.s, sc0.c, k.e);
    ep.N = k.s1e * (k.r0 / (k.wf * k.r_f));
    ep.s1e3 = k.s1e * k.s1e * k.s1e;
    ep.kc = kepler_constants_of(k.e);
    return ep;
}

// The state at time t.
template <class T> inline void at_time(const epoch<T>& ep, T R0, T t, T (&out)[6]) noexcept
{
    const coeffs<T>& k = ep.k;
    // theta(t) from (7c) = Kepler's equation, E0 from the two terms of (7a):
    //   theta = f(t) - f(0) = [(f - M)(E) - (f - M)(E0)] + omega_f t.
    // The argument theta - omega_r t of the dominant terms of (8a) is formed as
    //   [(f - M)(E) - (f - M)(E0)] + (omega_f - omega_r) t,
    // so that it does not inherit the round-off of two R0-scaled phases of up to omega t.
    const auto ks = kepler_of(ep.E0 - k.esE + k.wf * t, ep.kc);
    const T am = (centre_of_E(ks.sE, ks.cE, k.e) - ep.centre0) + k.dwf * t; // theta - omega_r t
    const T theta = am + k.wr * t;
    const T ap = am + T(2) * k.wr * t; // theta + omega_r t
    const auto sct = sincos_of(theta);
    const T ct = sct.c, st = sct.s;
    // (7b): lambda = N / D, D = 1 + e cos(theta + theta_f0).
    const T D = T(1) + k.ecf * ct - k.esf * st;
    const T lam = ep.N / D;
    // (4b) theta_dot; lambda_dot = -N D_theta theta_dot / D^2.
    const T thd = k.wf * D * D / ep.s1e3;
    const T Dth = -k.ecf * st - k.esf * ct;
    const T lamd = -ep.N * Dth * thd / (D * D);
    // (8a) with omega_r t (erratum 1).
    const auto scp = sincos_of(ap);
    const auto scm = sincos_of(am);
    const T cp = scp.c, sp = scp.s, cm = scm.c, sm = scm.s;
    const T Sx = k.v1 * cp + k.v3 * sp + k.v2 * cm - k.v4 * sm;
    const T Sy = k.v3 * cp - k.v1 * sp + k.v4 * cm + k.v2 * sm;
    const T Sz = k.v5 * ct + k.v6 * st;
    // d/dtheta and d/dt (through omega_r t) of the brackets.
    const T Sx_th = -k.v1 * sp + k.v3 * cp - k.v2 * sm - k.v4 * cm;
    const T Sx_t = k.wr * (-k.v1 * sp + k.v3 * cp + k.v2 * sm + k.v4 * cm);
    const T Sy_th = -k.v3 * sp - k.v1 * cp - k.v4 * sm + k.v2 * cm;
    const T Sy_t = k.wr * (-k.v3 * sp - k.v1 * cp + k.v4 * sm - k.v2 * cm);
    const T Sz_th = -k.v5 * st + k.v6 * ct;
    const T h = T(0.5);
    out[0] = h * lam * Sx - R0;
    out[1] = h * lam * Sy;
    out[2] = lam * Sz;
    out[3] = h * (lamd * Sx + lam * (thd * Sx_th + Sx_t));
    out[4] = h * (lamd * Sy + lam * (thd * Sy_th + Sy_t));
    out[5] = lamd * Sz + lam * thd * Sz_th;
}

// Double path: a block of simd::width lanes at times t[0..nt), the epoch constants once per block. Every double entry
// point runs this one function, so a lane's bits never depend on the call.
[[gnu::noinline]] void zhang_exact_block(const constants& c, const vd (&chief)[6], const vd (&rel)[6], const double* t,
                                         std::size_t nt, const simd::block_out& out) noexcept
{
    const vd R0 = chief[0];
    const epoch<vd> ep = make_epoch<vd>(vd(c.mu), R0, rel);
    for (std::size_t kt = 0; kt < nt; ++kt) {
        vd o[6];
        at_time<vd>(ep, R0, vd(t[kt]), o);
        out.put(kt, o);
    }
}

// Extended path: one lane in long double.
[[gnu::noinline]] void zhang_exact_eval_ld(long double mu, long double R0, const long double (&in)[6], long double t,
                                           long double (&out)[6]) noexcept
{
    at_time<long double>(make_epoch<long double>(mu, R0, in), R0, t, out);
}

inline state6 propagate_ld(double mu, double R0, const state6& rel0, double t) noexcept
{
    long double in[6], out[6];
    for (int j = 0; j < 6; ++j) in[j] = static_cast<long double>(rel0[j]);
    zhang_exact_eval_ld(mu, R0, in, t, out);
    state6 r;
    for (int j = 0; j < 6; ++j) r[j] = static_cast<double>(out[j]);
    return r;
}

} // namespace

zhang_exact_coefficients zhang_exact_coefficients_of(double mu, double r0_ref, const state6& rel0_H) noexcept
{
    // The double path's coefficients are the vd ones (lane 0 of a broadcast), as used by the prediction.
    const coeffs<vd> k = make_coeffs<vd>(mu, r0_ref, rel0_H[0], rel0_H[1], rel0_H[2], rel0_H[3], rel0_H[4], rel0_H[5]);
    zhang_exact_coefficients z;
    z.r0 = k.r0[0];
    z.rdot0 = k.rdot0[0];
    z.r_f = k.r_f[0];
    z.omega_f = k.wf[0];
    z.omega_r = k.wr[0];
    z.e = k.e[0];
    z.e_cos_f0 = k.ecf[0];
    z.e_sin_f0 = k.esf[0];
    z.theta_dot0 = k.om[0];
    z.v = {k.v1[0], k.v2[0], k.v3[0], k.v4[0], k.v5[0], k.v6[0]};
    return z;
}

constexpr model_entry zhang_exact_model{
    "zhang_exact",
    "Zhang et al. 2002 Theorem 1 / Corollary 1, eqs (6)-(8), with omega_r t in (8a) (erratum 1)",
    "circular chief (R0 = a, omega_r = mean motion); exact two-body motion of the deputy at any separation",
    {},
    {},
    simd::model_kernel_of<zhang_exact_block>};

state6 zhang_exact_predict_extended(const constants& c, const elements& chief0, const state6& rel0_H, double t) noexcept
{
    return propagate_ld(c.mu, chief0.a, rel0_H, t);
}

} // namespace relmc
