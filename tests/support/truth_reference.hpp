// Extended-precision references for the truth tests: quad-precision two-body (Kepler) propagation of both spacecraft,
// and a long-double fixed-step integration of the chief and the relative state with textbook forces (two-body, J2,
// Moon), independent of relmc's force kernels and integrators.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/types.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <array>
#include <cmath>
#include <vector>

namespace truth_reference {

using namespace relmc;

// ---- extended-precision two-body reference ---------------------------------------------------------------------
//
// Why not double: the test resolves 1e-9 of a 1 m separation, i.e. 1e-9 m on positions of ~7e6 m (1.4e-16 relative),
// below the resolution of a double (ulp(7e6 m) = 9.3e-10 m). Propagating chief and deputy separately in double and
// subtracting would itself be wrong by ~1e-9 m. The propagation is templated on the number type; long double
// (64-bit significand) was tried first, but after 10 orbits its rounding of the ~63 rad phase (ulp 7e-18 rad) leaves
// independent chief and deputy errors of up to ~5e-9 m at e = 0.7 (measured by splitting the interval in two), too
// close to the 1e-9 m under test. GCC's __float128 (113-bit significand, software arithmetic) removes that floor
// (~1e-27 relative); its sqrt, sin and cos are written below from +, -, *, / only.

using quad = __float128;
using std::cos;
using std::sin;
using std::sqrt;
inline quad sqrt(quad x)
{
    if (x <= 0) return 0;
    quad y = std::sqrt(static_cast<double>(x));
    for (int k = 0; k < 3; ++k) y = quad(0.5) * (y + x / y); // Newton, doubling the digits: 53 -> 106 -> 212 bits
    return y;
}
// pi as a sum of three doubles (triple-double split, 159 bits): exact to quad precision.
inline const quad quad_pi =
    quad(3.141592653589793116e+00) + quad(1.224646799147353207e-16) + quad(-2.994769809718339666e-33);
// sin and cos together: reduce to [-pi, pi], Taylor series at x / 2^10 (|y| < 0.0031, 14 terms: < 1e-45), then ten
// double-angle steps (rounding growth ~2^10 ulp ~ 1e-31).
inline void sincos_q(quad x, quad& s, quad& c)
{
    const quad k = static_cast<quad>(static_cast<long long>(static_cast<double>(x / (2 * quad_pi))));
    x -= k * 2 * quad_pi;
    const quad y = x / 1024;
    quad term = y, ss = 0, cc = 0, tc = 1;
    for (int n = 0; n < 14; ++n) {
        ss += term;
        cc += tc;
        term *= -y * y / ((2 * n + 2) * (2 * n + 3));
        tc *= -y * y / ((2 * n + 1) * (2 * n + 2));
    }
    for (int n = 0; n < 10; ++n) {
        const quad s2 = 2 * ss * cc, c2 = 1 - 2 * ss * ss;
        ss = s2;
        cc = c2;
    }
    s = ss;
    c = cc;
}
inline quad sin(quad x)
{
    quad s, c;
    sincos_q(x, s, c);
    return s;
}
inline quad cos(quad x)
{
    quad s, c;
    sincos_q(x, s, c);
    return c;
}

using ref_t = quad; // the reference's number type
using ref3 = std::array<ref_t, 3>;
struct ref_state {
    ref3 r, v;
};
inline ref_t dot(const ref3& a, const ref3& b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Elements -> Cartesian (same formulas as relmc::cartesian_from_elements, in T).
template <class T> inline ref_state cartesian_t(T a, T e, T i, T raan, T argp, T f, T mu)
{
    const T p = a * (1 - e * e);
    const T r = p / (1 + e * cos(f));
    const T vk = sqrt(mu / p);
    const T u = argp + f;
    const T cu = cos(u), su = sin(u), cO = cos(raan), sO = sin(raan), ci = cos(i), si = sin(i);
    const std::array<T, 3> ir{cO * cu - sO * su * ci, sO * cu + cO * su * ci, su * si};
    const std::array<T, 3> it{-cO * su - sO * cu * ci, -sO * su + cO * cu * ci, cu * si};
    const T vr = vk * e * sin(f), vt = vk * (1 + e * cos(f));
    ref_state s;
    for (int j = 0; j < 3; ++j) {
        s.r[j] = r * ir[j];
        s.v[j] = vr * ir[j] + vt * it[j];
    }
    return s;
}

// Two-body propagation by the Lagrange f and g functions with Kepler's equation in the eccentric-anomaly change
// dE (Battin 1999, sec. 4.7; Vallado, Fundamentals, alg. 8), c1 = e cos E0 = 1 - r0/a, c2 = e sin E0 = r0.v0/sqrt(mu
// a):
//   n dt = dE - c1 sin dE + c2 (1 - cos dE),   r = a (1 - c1 cos dE + c2 sin dE),
//   f = 1 - a/r0 (1 - cos dE),   g = ((1 - c1) sin dE + c2 (1 - cos dE)) / n,
//   fdot = -sqrt(mu a) sin dE / (r r0),   gdot = 1 - a/r (1 - cos dE).
// (g is the textbook dt - (dE - sin dE)/n with Kepler's equation substituted, which avoids the cancellation of two
// multi-revolution terms.) Started from the double-precision Kepler solution, refined by Newton in T.
template <class T> inline ref_state kepler_t(const ref_state& s0, T mu, T dt)
{
    const T r0 = sqrt(dot(s0.r, s0.r));
    const T alpha = 2 / r0 - dot(s0.v, s0.v) / mu; // 1/a
    const T a = 1 / alpha;
    const T n = sqrt(mu * alpha * alpha * alpha);
    const T c1 = 1 - r0 / a;
    const T c2 = dot(s0.r, s0.v) / sqrt(mu * a);
    const T M = n * dt;
    const double e = std::hypot(double(c1), double(c2));
    const double E0 = std::atan2(double(c2), double(c1));
    const double M0 = E0 - e * std::sin(E0);
    T dE = solve_kepler(M0 + double(M), e) - E0;
    for (int k = 0; k < 4; ++k) {
        const T F = dE - c1 * sin(dE) + c2 * (1 - cos(dE)) - M;
        const T dF = 1 - c1 * cos(dE) + c2 * sin(dE);
        dE -= F / dF;
    }
    const T s = sin(dE);
    const T sh = sin(dE / 2);
    const T omc = 2 * sh * sh; // 1 - cos dE
    const T r = a * (1 - c1 * cos(dE) + c2 * s);
    const T f = 1 - a / r0 * omc, g = ((1 - c1) * s + c2 * omc) / n;
    const T fd = -sqrt(mu * a) * s / (r * r0), gd = 1 - a / r * omc;
    ref_state out;
    for (int j = 0; j < 3; ++j) {
        out.r[j] = f * s0.r[j] + g * s0.v[j];
        out.v[j] = fd * s0.r[j] + gd * s0.v[j];
    }
    return out;
}
inline ref_state kepler_ref(const ref_state& s0, double mu, double dt)
{
    return kepler_t<ref_t>(s0, mu, dt);
}

inline state6 to_state6(const ref_state& s)
{
    state6 x;
    x << double(s.r[0]), double(s.r[1]), double(s.r[2]), double(s.v[0]), double(s.v[1]), double(s.v[2]);
    return x;
}

// One (chief, deputy) pair of the two-body test: chief elements, and a deputy with the same semi-major axis
// (bounded relative motion) and the other elements offset by ~sep / a.
struct pair_case {
    state6 chief_N;
    state6 rel_N;
    double period;
};
inline pair_case make_pair(double a, double e, double sep, double mu)
{
    using T = ref_t;
    const T i = 0.9, raan = 0.4, argp = 1.3, f = 0.25;
    const T d = T(sep) / T(a);
    const ref_state C = cartesian_t<T>(a, e, i, raan, argp, f, mu);
    const ref_state D = cartesian_t<T>(a, e + 0.4 * d, i + 0.5 * d, raan + 0.3 * d, argp + 0.2 * d, f - 0.6 * d, mu);
    pair_case pc;
    for (int j = 0; j < 3; ++j) {
        pc.chief_N[j] = double(C.r[j]);
        pc.chief_N[j + 3] = double(C.v[j]);
        pc.rel_N[j] = double(D.r[j] - C.r[j]);
        pc.rel_N[j + 3] = double(D.v[j] - C.v[j]);
    }
    pc.period = two_pi * std::sqrt(a * a * a / mu);
    return pc;
}

inline ref_state to_ld(const state6& x, const state6& add = state6::Zero())
{
    ref_state s;
    for (int j = 0; j < 3; ++j) {
        s.r[j] = ref_t(x[j]) + ref_t(add[j]);
        s.v[j] = ref_t(x[j + 3]) + ref_t(add[j + 3]);
    }
    return s;
}

inline std::vector<double> grid(double t_end, int n)
{
    std::vector<double> t(static_cast<std::size_t>(n) + 1);
    for (int k = 0; k <= n; ++k) t[static_cast<std::size_t>(k)] = t_end * k / n;
    return t;
}

// ---- long-double reference integration (two-body, J2, Moon) ----------------------------------------------------
//
// State: chief [r_C, v_C] and relative [rho, rho_dot] on N axes, long double (64-bit significand). The deputy's
// acceleration is the plain difference a(r_C + rho) - a(r_C) of the textbook accelerations (not forces.hpp's
// cancellation-free forms): in long double it loses r / rho of its 1e-19, i.e. <= 1e-12 of the differential for
// rho >= 1 m at 7000 km, far below the 1e-9 under test, while the chief's own phase error enters the relative state
// only as |rho| times it. Method: Gragg-Bulirsch-Stoer, coefficient-free (Hairer, Norsett & Wanner I, sec. II.9):
// the modified midpoint rule with n = 2, 4, .., 2 levels substeps over each macro step, extrapolated to h -> 0 in
// h^2 by Aitken-Neville (order 2 levels). Independent of relmc's tableaus, force kernels and step control.
using ld = long double;
using ld12 = std::array<ld, 12>;

struct reference_forces {
    ld mu = 0, k_j2 = 0; // k_j2 = 3/2 J2 mu R_E^2 (0: no J2)
    bool moon_circular = false;
    ld mu_m = 0, moon_radius = 0, moon_rate = 0, moon_phase = 0, moon_inc = 0;
};
inline reference_forces make_reference_forces(const constants& c, const force_model& fm)
{
    reference_forces f;
    f.mu = c.mu;
    f.k_j2 = fm.j2 ? 1.5L * ld(c.j2) * ld(c.mu) * ld(c.r_e) * ld(c.r_e) : 0.0L;
    f.moon_circular = fm.moon_circular;
    f.mu_m = fm.moon_params.mu;
    f.moon_radius = fm.moon_params.radius;
    f.moon_rate = std::sqrt((ld(c.mu) + ld(fm.moon_params.mu)) / (f.moon_radius * f.moon_radius * f.moon_radius));
    f.moon_phase = fm.moon_params.phase;
    f.moon_inc = fm.moon_params.inclination;
    return f;
}
// Textbook acceleration at r (N axes) at time t: -mu r / r^3, the J2 gradient, the Moon's direct minus indirect term;
// in T = long double or quad.
template <class T> std::array<T, 3> reference_accel(const reference_forces& f, ld t, const T* r)
{
    const T r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2], rn = sqrt(r2), r3 = r2 * rn;
    const T mu = f.mu;
    std::array<T, 3> a{-mu * r[0] / r3, -mu * r[1] / r3, -mu * r[2] / r3};
    if (f.k_j2 != 0) {
        const T w = r[2] * r[2] / r2, k = -T(f.k_j2) / (r3 * r2);
        a[0] += k * r[0] * (1 - 5 * w);
        a[1] += k * r[1] * (1 - 5 * w);
        a[2] += k * r[2] * (3 - 5 * w);
    }
    if (f.moon_circular) {
        const T u = T(f.moon_phase) + T(f.moon_rate) * T(t), R = f.moon_radius;
        const T rm[3] = {R * cos(u), R * sin(u) * cos(T(f.moon_inc)), R * sin(u) * sin(T(f.moon_inc))};
        const T s[3] = {rm[0] - r[0], rm[1] - r[1], rm[2] - r[2]};
        const T s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2], s3 = s2 * sqrt(s2);
        const T m3 = R * R * R, muM = f.mu_m;
        for (int j = 0; j < 3; ++j) a[j] += muM * (s[j] / s3 - rm[j] / m3);
    }
    return a;
}
// dy/dt of the 12-variable state. The deputy's differential acceleration is the plain difference of two textbook
// accelerations: in long double, or with quad_difference in quad (which removes the r / rho loss: needed for 1 m
// separations at 40 000 km apogees, where long double's difference is off by ~4e-12 of the differential per call
// and the run's accumulated rounding reaches 1e-10 of the separation).
inline ld12 reference_rhs(const reference_forces& f, ld t, const ld12& y, bool quad_difference)
{
    const auto ac = reference_accel<ld>(f, t, y.data());
    ld12 d;
    if (quad_difference) {
        const quad rc[3] = {y[0], y[1], y[2]},
                   rd[3] = {quad(y[0]) + quad(y[6]), quad(y[1]) + quad(y[7]), quad(y[2]) + quad(y[8])};
        const auto qc = reference_accel<quad>(f, t, rc), qd = reference_accel<quad>(f, t, rd);
        for (int j = 0; j < 3; ++j) d[9 + j] = ld(qd[j] - qc[j]);
    } else {
        const ld rd[3] = {y[0] + y[6], y[1] + y[7], y[2] + y[8]};
        const auto ad = reference_accel<ld>(f, t, rd);
        for (int j = 0; j < 3; ++j) d[9 + j] = ad[j] - ac[j];
    }
    for (int j = 0; j < 3; ++j) {
        d[j] = y[3 + j];
        d[3 + j] = ac[j];
        d[6 + j] = y[9 + j];
    }
    return d;
}
// One extrapolated macro step of length H from (t, y).
inline ld12 reference_macro_step(const reference_forces& f, ld t, const ld12& y, ld H, int levels, bool qd)
{
    std::vector<ld12> T(static_cast<std::size_t>(levels));
    for (int j = 0; j < levels; ++j) {
        const int n = 2 * (j + 1);
        const ld h = H / n;
        ld12 z0 = y, z1, d = reference_rhs(f, t, y, qd);
        for (int i = 0; i < 12; ++i) z1[i] = z0[i] + h * d[i];
        for (int m = 1; m < n; ++m) {
            d = reference_rhs(f, t + m * h, z1, qd);
            for (int i = 0; i < 12; ++i) {
                const ld z2 = z0[i] + 2 * h * d[i];
                z0[i] = z1[i];
                z1[i] = z2;
            }
        }
        d = reference_rhs(f, t + H, z1, qd);
        ld12 r;
        for (int i = 0; i < 12; ++i) r[i] = 0.5L * (z1[i] + z0[i] + h * d[i]);
        // Aitken-Neville in h^2 over the levels so far (T[k] holds the previous row's column k).
        ld12 prev = T[0];
        T[0] = r;
        for (int k = 1; k <= j; ++k) {
            const ld ratio = ld(n) / ld(2 * (j - k + 1));
            ld12 next;
            for (int i = 0; i < 12; ++i) next[i] = T[k - 1][i] + (T[k - 1][i] - prev[i]) / (ratio * ratio - 1);
            prev = T[k];
            T[k] = next;
        }
    }
    return T[static_cast<std::size_t>(levels - 1)];
}
// The reference at the output times t (t[0] = 0), `per_output` macro steps between consecutive outputs; chief_N and
// rel_N (inertial, N axes) to double at each output.
struct reference_trajectory {
    std::vector<state6> chief_N, rel_N;
};
inline reference_trajectory reference_integrate(const constants& c, const force_model& fm, const state6& chief0_N,
                                                const state6& rel0_N, const std::vector<double>& t, int per_output,
                                                bool quad_difference = false, int levels = 6)
{
    const reference_forces f = make_reference_forces(c, fm);
    ld12 y;
    for (int j = 0; j < 6; ++j) {
        y[j] = chief0_N[j];
        y[6 + j] = rel0_N[j];
    }
    reference_trajectory out;
    ld tc = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        const ld H = (ld(t[k]) - tc) / per_output;
        if (H > 0)
            for (int s = 0; s < per_output; ++s) {
                y = reference_macro_step(f, tc + s * H, y, H, levels, quad_difference);
            }
        tc = t[k];
        state6 a, b;
        for (int j = 0; j < 6; ++j) {
            a[j] = double(y[j]);
            b[j] = double(y[6 + j]);
        }
        out.chief_N.push_back(a);
        out.rel_N.push_back(b);
    }
    return out;
}

} // namespace truth_reference
