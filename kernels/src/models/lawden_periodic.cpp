#include "relmc/kernels/models/lawden_periodic.hpp"

#include "relmc/kernels/core/vector_math.hpp"

#include "core/elements_simd.hpp"

#include <cmath>

namespace relmc {

namespace {

// Chief quantities of the scaling at true anomaly f.
struct scaling {
    double r;     //!< [m] chief radius
    double f_dot; //!< [rad/s] eq. (12)
    double g;     //!< [-] r_dot / (r f_dot) = e sin f / (1 + e cos f)
};

inline scaling scaling_at(double mu, double a, double e, double f) noexcept
{
    const double p = a * (1.0 - e) * (1.0 + e);
    const double k = 1.0 + e * std::cos(f);
    scaling s;
    s.r = p / k;
    s.f_dot = std::sqrt(mu / (p * p * p)) * k * k;
    s.g = e * std::sin(f) / k;
    return s;
}

inline state6 to_scaled(const scaling& s, const state6& rel) noexcept
{
    state6 q;
    for (int j = 0; j < 3; ++j) {
        q[j] = rel[j] / s.r;
        q[j + 3] = (rel[j + 3] / s.f_dot - s.g * rel[j]) / s.r;
    }
    return q;
}

inline state6 from_scaled(const scaling& s, const state6& q) noexcept
{
    state6 rel;
    for (int j = 0; j < 3; ++j) {
        rel[j] = s.r * q[j];
        rel[j + 3] = s.f_dot * s.r * (q[j + 3] + s.g * q[j]);
    }
    return rel;
}

using simd::vd;

// The prediction model for a block of simd::width lanes at times t[0..nt). The fit of lawden_fit is kept in Cartesian
// form, (C, S) = alpha (cos theta1, sin theta1) and (Cz, Sz) = beta (cos theta2, sin theta2) at f0, and carried to f by
// the rotation through f - f0 (theta1(f) = theta1(f0) + f - f0): no atan2, hypot or further sincos per time. cos f and
// sin f come from Kepler's E as in yamanaka_ankersen.cpp. Every entry point runs this one function, so a lane's bits
// never depend on the call.
[[gnu::noinline]] void lawden_block(const constants& cst, const vd (&chief)[6], const vd (&rel)[6], const double* t,
                                    std::size_t nt, const simd::block_out& out) noexcept
{
    const vd a = chief[0], e = chief[1], f0 = chief[5];
    const vd one_e2 = (1.0 - e) * (1.0 + e);
    const vd p = a * one_e2;
    const vd k2 = simd::sqrt(cst.mu / (p * p * p)); // f_dot = k2 (1 + e cos f)^2
    const vd n = simd::sqrt(cst.mu / (a * a * a));
    const vd s1e = simd::sqrt(one_e2);

    // Scaled state at the epoch (to_scaled) and the fit (lawden_fit).
    const simd::sincos_result sc0 = simd::sincos(f0);
    const vd c0 = sc0.c, s0 = sc0.s;
    const vd k0 = 1.0 + e * c0;
    const vd r0 = p / k0;
    const vd fd0 = k2 * k0 * k0;
    const vd g0 = e * s0 / k0;
    const vd xi = rel[0] / r0, eta = rel[1] / r0, zeta = rel[2] / r0;
    const vd zeta_p = (rel[5] / fd0 - g0 * rel[2]) / r0;
    const vd C = xi / k0;
    const vd S = -(eta + 0.5 * e * s0 * C) / (2.0 + 0.5 * e * c0);

    const vd E0 = simd::eccentric_from_true(f0, s0, c0, e);
    const vd M0 = E0 - e * simd::sincos(E0).s;
    const simd::kepler_constants kc = simd::kepler_constants_of(e);

    for (std::size_t kt = 0; kt < nt; ++kt) {
        const simd::kepler_solution ks = simd::solve_kepler(M0 + n * t[kt], kc);
        const vd iden = 1.0 / (1.0 - e * ks.cE);
        const vd cf = (ks.cE - e) * iden, sf = s1e * ks.sE * iden;
        const vd dc = cf * c0 + sf * s0;        // cos(f - f0)
        const vd ds = sf * c0 - cf * s0;        // sin(f - f0)
        const vd A = C * dc - S * ds;           // alpha cos theta1(f)
        const vd B = S * dc + C * ds;           // alpha sin theta1(f)
        const vd Cz = zeta * dc + zeta_p * ds;  // beta cos theta2(f), theta2(f0) = atan2(-zeta', zeta)
        const vd Sz = -zeta_p * dc + zeta * ds; // beta sin theta2(f)
        const vd k = 1.0 + e * cf;
        // Eqs (7)-(8) and their f-derivatives (lawden_periodic_scaled).
        const vd q0 = k * A;
        const vd q1 = -2.0 * B - 0.5 * e * (B * cf + A * sf);
        const vd q2 = Cz;
        const vd q3 = -e * sf * A - k * B;
        const vd q4 = -2.0 * A - e * (A * cf - B * sf);
        const vd q5 = -Sz;
        // Back to LVLH (from_scaled).
        const vd r = p / k;
        const vd fr = k2 * k * k * r;
        const vd g = e * sf / k;
        const vd o[6] = {r * q0, r * q1, r * q2, fr * (q3 + g * q0), fr * (q4 + g * q1), fr * (q5 + g * q2)};
        out.put(kt, o);
    }
}

} // namespace

double lawden_f_dot(const constants& c, const elements& chief) noexcept
{
    return scaling_at(c.mu, chief.a, chief.e, chief.f).f_dot;
}

state6 lawden_scaled_from_lvlh(const constants& c, const elements& chief, const state6& rel_H) noexcept
{
    return to_scaled(scaling_at(c.mu, chief.a, chief.e, chief.f), rel_H);
}

state6 lvlh_from_lawden_scaled(const constants& c, const elements& chief, const state6& scaled) noexcept
{
    return from_scaled(scaling_at(c.mu, chief.a, chief.e, chief.f), scaled);
}

// With C = alpha cos theta1, S = alpha sin theta1 at f, eq. (7) reads xi = k C and
// eta = -2 S - (e/2)(S cos f + C sin f): a triangular linear system for (C, S).
lawden_amplitudes lawden_fit(double e, double f, const state6& scaled) noexcept
{
    const double cf = std::cos(f), sf = std::sin(f);
    const double C = scaled[0] / (1.0 + e * cf);
    const double S = -(scaled[1] + 0.5 * e * sf * C) / (2.0 + 0.5 * e * cf);
    lawden_amplitudes k;
    k.alpha = std::hypot(C, S);
    k.theta10 = std::atan2(S, C) - f;
    k.beta = std::hypot(scaled[2], scaled[5]);
    k.theta20 = std::atan2(-scaled[5], scaled[2]) - f;
    return k;
}

state6 lawden_periodic_scaled(const lawden_amplitudes& k, double e, double f) noexcept
{
    const double cf = std::cos(f), sf = std::sin(f);
    const double th1 = f + k.theta10, th2 = f + k.theta20;
    const double c1 = std::cos(th1), s1 = std::sin(th1);
    const double c2 = std::cos(th2), s2 = std::sin(th2);
    const double s1f = s1 * cf + c1 * sf; // sin(theta1 + f)
    const double c1f = c1 * cf - s1 * sf; // cos(theta1 + f)
    state6 q;
    q[0] = k.alpha * (1.0 + e * cf) * c1;
    q[1] = k.alpha * (-2.0 * s1 - 0.5 * e * s1f);
    q[2] = k.beta * c2;
    q[3] = k.alpha * (-e * sf * c1 - (1.0 + e * cf) * s1);
    q[4] = k.alpha * (-2.0 * c1 - e * c1f);
    q[5] = -k.beta * s2;
    return q;
}

constexpr model_entry lawden_periodic_model{
    "lawden_periodic",
    "Hou et al. 2012 eqs (7)-(12): periodic solution of Lawden's equation fitted to the initial positions",
    "any 0 <= e < 1; exact for linearized two-body motion of states on the periodic solution",
    {},
    {},
    simd::model_kernel_of<lawden_block>};

state6 lawden_periodic_rule(const constants& c, const elements& chief, const state6& rel_H, const rule_params&) noexcept
{
    const double e = chief.e;
    const double ec = e * std::cos(chief.f), es = e * std::sin(chief.f);
    const double k = 1.0 + ec;
    const double d = 4.0 + ec;
    const double fd = lawden_f_dot(c, chief);
    const double x = rel_H[0], y = rel_H[1];
    state6 out = rel_H;
    // Eq. (11); the y term of the second line with the sign derived from (9)-(10) (header comment, erratum).
    out[3] = fd * (es / d * x + 2.0 * k / d * y);
    out[4] = fd * (-(8.0 + 6.0 * ec + e * e) / (d * k) * x + es * (2.0 - ec) / (d * k) * y);
    return out;
}

constexpr rule_entry lawden_periodic_init{"lawden_periodic",
                                          "Hou et al. 2012 eq. (11) (eta-bar sign corrected, erratum 2)",
                                          "any 0 <= e < 1; Delta a = O(rho^2) under two-body motion",
                                          solves_vx_vy,
                                          {},
                                          lawden_periodic_rule};

} // namespace relmc
