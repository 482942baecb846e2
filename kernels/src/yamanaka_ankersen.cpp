#include "relmc/kernels/yamanaka_ankersen.hpp"

#include <cmath>

namespace relmc {

namespace {

// One lane. Not inlined, so that the scalar and batch forms run the same machine code (identical results whatever
// the lane's position in a batch, whatever FMA contraction the compiler would choose per context).
[[gnu::noinline]] void ya_eval(double mu, double a, double e, double f0, const double in[6], double t,
                               double out[6]) noexcept
{
    const double x = in[0], y = in[1], z = in[2], vx = in[3], vy = in[4], vz = in[5];
    const double one_e2 = (1.0 - e) * (1.0 + e);
    const double p = a * one_e2;
    const double k2 = std::sqrt(mu / (p * p * p)); // f_dot = k2 rho^2
    const double n = std::sqrt(mu / (a * a * a));

    // Scaled initial state in YA's in-plane variables X = y (along-track), Z = -x (radial inward).
    const double c0 = std::cos(f0), s0 = std::sin(f0);
    const double r0 = 1.0 + e * c0;
    const double ik0 = 1.0 / (k2 * r0);
    const double Xt = r0 * y;
    const double Zt = -r0 * x;
    const double Xp = -e * s0 * y + vy * ik0;
    const double Zp = e * s0 * x - vx * ik0;

    // Pseudo-initial values K = Phi^-1(f0) [X~, Z~, X~', Z~'] (YA's closed-form inverse).
    const double ss0 = r0 * s0, cc0 = r0 * c0;
    const double ir0 = 1.0 / r0;
    const double inv = 1.0 / one_e2;
    const double K0 = inv * (one_e2 * Xt + 3.0 * e * ss0 * (ir0 + ir0 * ir0) * Zt - e * ss0 * (1.0 + ir0) * Xp +
                             (2.0 - e * cc0) * Zp);
    const double K1 = inv * (-3.0 * ss0 * (ir0 + e * e * ir0 * ir0) * Zt + ss0 * (1.0 + ir0) * Xp +
                             (cc0 - 2.0 * e) * Zp);
    const double K2 = inv * (-3.0 * (cc0 * ir0 + e) * Zt + (cc0 * (1.0 + ir0) + e) * Xp - ss0 * Zp);
    const double K3 = inv * ((3.0 * r0 + e * e - 1.0) * Zt - r0 * r0 * Xp + e * ss0 * Zp);

    // Chief's true anomaly at t (Kepler) and Phi(f).
    const double M = mean_from_true(f0, e) + n * t;
    const double f = true_from_eccentric(solve_kepler(M, e), e);
    const double cf = std::cos(f), sf = std::sin(f);
    const double r = 1.0 + e * cf;
    const double ir = 1.0 / r;
    const double s = r * sf, c = r * cf;
    const double sp = cf + e * (cf * cf - sf * sf);
    const double cp = -(sf + 2.0 * e * sf * cf);
    const double J = k2 * t;
    const double X1 = K0 - c * (1.0 + ir) * K1 + s * (1.0 + ir) * K2 + 3.0 * r * r * J * K3;
    const double Z1 = s * K1 + c * K2 + (2.0 - 3.0 * e * s * J) * K3;
    const double X1p = 2.0 * s * K1 + (2.0 * c - e) * K2 + 3.0 * (1.0 - 2.0 * e * s * J) * K3;
    const double Z1p = sp * K1 + cp * K2 - 3.0 * e * (sp * J + s * ir * ir) * K3;

    // Back to physical variables: q = q~ / rho, q_dot = k2 (rho q~' + e sin f q~).
    const double esf = e * sf;
    out[1] = X1 * ir;
    out[0] = -Z1 * ir;
    out[4] = k2 * (r * X1p + esf * X1);
    out[3] = -k2 * (r * Z1p + esf * Z1);

    // Out of plane: z~'' + z~ = 0 in f.
    const double W = r0 * z;
    const double Wp = -e * s0 * z + vz * ik0;
    const double dc = cf * c0 + sf * s0; // cos(f - f0)
    const double ds = sf * c0 - cf * s0; // sin(f - f0)
    const double W1 = W * dc + Wp * ds;
    const double W1p = -W * ds + Wp * dc;
    out[2] = W1 * ir;
    out[5] = k2 * (r * W1p + esf * W1);
}

} // namespace

state6 yamanaka_ankersen_propagate(double mu, double a, double e, double f0, const state6& rel0_H, double t) noexcept
{
    double in[6], out[6];
    for (int j = 0; j < 6; ++j) in[j] = rel0_H[j];
    ya_eval(mu, a, e, f0, in, t, out);
    state6 r;
    for (int j = 0; j < 6; ++j) r[j] = out[j];
    return r;
}

mat6 yamanaka_ankersen_stm(double mu, double a, double e, double f0, double t) noexcept
{
    // The propagation is linear in rel0: column j is the image of the j-th unit state.
    mat6 m;
    for (int j = 0; j < 6; ++j) {
        double in[6] = {0, 0, 0, 0, 0, 0}, out[6];
        in[j] = 1.0;
        ya_eval(mu, a, e, f0, in, t, out);
        for (int i = 0; i < 6; ++i) m(i, j) = out[i];
    }
    return m;
}

state6 yamanaka_ankersen_predict(const constants& c, const elements& chief0, const state6& rel0_H, double t) noexcept
{
    return yamanaka_ankersen_propagate(c.mu, chief0.a, chief0.e, chief0.f, rel0_H, t);
}

void yamanaka_ankersen_predict_batch(const constants& c, soa_cview chief0, soa_cview rel0, double t,
                                     soa_view out) noexcept
{
    const std::size_t n = rel0.n;
    const double* a = chief0.comp(0);
    const double* e = chief0.comp(1);
    const double* f = chief0.comp(5);
    for (std::size_t i = 0; i < n; ++i) {
        double in[6], o[6];
        for (std::size_t j = 0; j < 6; ++j) in[j] = rel0.at(j, i);
        ya_eval(c.mu, a[i], e[i], f[i], in, t, o);
        for (std::size_t j = 0; j < 6; ++j) out.at(j, i) = o[j];
    }
}

} // namespace relmc
