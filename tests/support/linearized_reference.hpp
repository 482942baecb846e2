// An independent reference for the linear relative-motion kernels (Yamanaka-Ankersen, Lawden periodic): the
// linearized equations of relative motion about a two-body chief, integrated numerically.
//
// Equations (LVLH: x radial, y along-track, z normal; rotating-frame rate of the two-body frame, SI), with the
// chief's radius r, true anomaly f and their rates, e.g. Alfriend et al., "Spacecraft Formation Flying" (2010),
// eq. (4.39) linearized:
//   x'' = 2 f_dot y' + f_ddot y + f_dot^2 x + 2 mu / r^3 x
//   y'' = -2 f_dot x' - f_ddot x + f_dot^2 y - mu / r^3 y
//   z'' = -mu / r^3 z
// r = p / (1 + e cos f), f_dot = sqrt(mu / p^3) (1 + e cos f)^2, r_dot = sqrt(mu / p) e sin f,
// f_ddot = -2 r_dot f_dot / r. The true anomaly is the independent variable (d/df = (d/dt) / f_dot, time carried
// along as a seventh variable), which keeps the step uniform in difficulty for eccentric chiefs. Fixed-step classic
// Runge-Kutta 4 with one Richardson extrapolation, (16 y(h/2) - y(h)) / 15, which removes the h^4 term of the
// global error (h the step in f). At e = 0.8 over 3.5 orbits, 8000 steps per revolution leave ~3e-10 of the motion,
// 16000 agree with Yamanaka-Ankersen to 1.8e-11 (tests/kernels/models/test_yamanaka_ankersen.cpp); over one revolution
// 8000 steps reach ~1e-12 up to e = 0.8 (tests/kernels/models/test_lawden_periodic.cpp).
//
// The end anomaly for a time t comes from Kepler's equation solved here by Newton's method (independent of
// relmc/kernels/core/elements.hpp).
#pragma once

#include "relmc/kernels/core/types.hpp"

#include <Eigen/Dense>

#include <cmath>

namespace relmc::test {

using vec7 = Eigen::Matrix<double, 7, 1>;

// d/df of [t, x, y, z, x_dot, y_dot, z_dot].
inline vec7 linearized_rhs(double mu, double p, double e, double f, const vec7& s)
{
    const double k = 1.0 + e * std::cos(f);
    const double r = p / k;
    const double f_dot = std::sqrt(mu / (p * p * p)) * k * k;
    const double r_dot = std::sqrt(mu / p) * e * std::sin(f);
    const double f_ddot = -2.0 * r_dot * f_dot / r;
    const double m = mu / (r * r * r);
    vec7 d;
    d[0] = 1.0;
    d[1] = s[4];
    d[2] = s[5];
    d[3] = s[6];
    d[4] = 2.0 * f_dot * s[5] + f_ddot * s[2] + f_dot * f_dot * s[1] + 2.0 * m * s[1];
    d[5] = -2.0 * f_dot * s[4] - f_ddot * s[1] + f_dot * f_dot * s[2] - m * s[2];
    d[6] = -m * s[3];
    return d / f_dot;
}

// RK4 alone: the relative state after the chief's true anomaly moves from f0 by df >= 0, in n equal steps.
// Returns [t - t0, x, y, z, x_dot, y_dot, z_dot].
inline vec7 integrate_linearized_rk4(double mu, double a, double e, double f0, const state6& rel0, double df, int n)
{
    const double p = a * (1.0 - e * e);
    const double h = df / n;
    vec7 s;
    s[0] = 0.0;
    s.tail<6>() = rel0;
    double f = f0;
    for (int i = 0; i < n; ++i) {
        const vec7 k1 = linearized_rhs(mu, p, e, f, s);
        const vec7 k2 = linearized_rhs(mu, p, e, f + 0.5 * h, s + 0.5 * h * k1);
        const vec7 k3 = linearized_rhs(mu, p, e, f + 0.5 * h, s + 0.5 * h * k2);
        const vec7 k4 = linearized_rhs(mu, p, e, f + h, s + h * k3);
        s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        f = f0 + (i + 1) * h;
    }
    return s;
}

// RK4 with n steps (at most 2 pi / steps_per_rev each) and with 2 n, extrapolated.
inline vec7 integrate_linearized(double mu, double a, double e, double f0, const state6& rel0, double df,
                                 int steps_per_rev = 8000)
{
    const int n = std::max(1, static_cast<int>(std::ceil(df / (2.0 * M_PI) * steps_per_rev)));
    const vec7 coarse = integrate_linearized_rk4(mu, a, e, f0, rel0, df, n);
    const vec7 fine = integrate_linearized_rk4(mu, a, e, f0, rel0, df, 2 * n);
    return (16.0 * fine - coarse) / 15.0;
}

// Unwrapped true anomaly reached t seconds after f0 on an orbit of semi-major axis a, eccentricity e (e < 1).
inline double true_anomaly_after(double mu, double a, double e, double f0, double t)
{
    const double s = std::sqrt((1.0 - e) / (1.0 + e));
    const double E0 = 2.0 * std::atan(s * std::tan(0.5 * f0)); // in (-pi, pi)
    const double M = E0 - e * std::sin(E0) + std::sqrt(mu / (a * a * a)) * t;
    double E = M;
    for (int it = 0; it < 50; ++it) {
        const double dE = (E - e * std::sin(E) - M) / (1.0 - e * std::cos(E));
        E -= dE;
        if (std::abs(dE) < 1e-15 * std::max(1.0, std::abs(E))) break;
    }
    // f and E lie in the same interval (2 pi j - pi, 2 pi j + pi].
    const double j = std::floor((E + M_PI) / (2.0 * M_PI));
    const double Ew = E - 2.0 * M_PI * j;
    const double f = 2.0 * std::atan(std::tan(0.5 * Ew) / s) + 2.0 * M_PI * j;
    // Unwrapped relative to f0 (f0 itself may be given outside (-pi, pi]).
    const double f0w = 2.0 * std::atan(std::tan(0.5 * f0));
    return f - f0w + f0;
}

// The reference relative state t seconds after epoch (t >= 0) for a chief (a, e, true anomaly f0 at epoch).
inline state6 linearized_reference(double mu, double a, double e, double f0, const state6& rel0, double t,
                                   int steps_per_rev = 8000)
{
    const double df = true_anomaly_after(mu, a, e, f0, t) - f0;
    return integrate_linearized(mu, a, e, f0, rel0, df, steps_per_rev).tail<6>();
}

} // namespace relmc::test
