#include "relmc/kernels/rules/energy_match.hpp"

#include <cmath>
#include <limits>

namespace relmc {

namespace {

// Chief radius, radial rate and angular momentum from its elements (two-body).
struct chief_kin {
    double r, r_dot, h, n;
};

inline chief_kin chief_kinematics(double mu, const elements& el) noexcept
{
    const double p = el.a * (1.0 - el.e) * (1.0 + el.e);
    chief_kin k;
    k.r = p / (1.0 + el.e * std::cos(el.f));
    k.h = std::sqrt(mu * p);
    k.r_dot = std::sqrt(mu / p) * el.e * std::sin(el.f);
    k.n = std::sqrt(mu / (el.a * el.a * el.a));
    return k;
}

} // namespace

double energy_match_vy(double mu, double r, double r_dot, double h, double n, double x, double y, double z, double vx,
                       double vz) noexcept
{
    const double fd = h / (r * r); // f_dot, rate of H
    const double B = fd * (r + x);
    // Deputy radius and 1/|R_D| - 1/r without cancellation: |R_D|^2 - r^2 = 2 r x + x^2 + y^2 + z^2.
    const double d2 = 2.0 * r * x + x * x + y * y + z * z;
    const double rd = std::sqrt((r + x) * (r + x) + y * y + z * z);
    const double inv_diff = -d2 / ((r + rd) * r * rd);
    // Radial inertial rate of the deputy on H axes: Wx = r_dot + (vx - f_dot y).
    const double dwx = vx - fd * y;
    // D = |W|^2-budget minus B^2, using the chief's vis-viva r_dot^2 + (h/r)^2 = mu (2/r - 1/a):
    //   D = 2 mu (1/|R_D| - 1/r) + (r_dot^2 - Wx^2) - vz^2 + ((h/r)^2 - B^2)
    const double hr = h / r;
    const double xr = x / r;
    const double D = 2.0 * mu * inv_diff - dwx * (2.0 * r_dot + dwx) - vz * vz - hr * hr * xr * (2.0 + xr);
    const double disc = B * B + D;
    if (!(disc >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const double sq = std::sqrt(disc);
    // Roots of vy^2 + 2 B vy - D = 0 in the stable form: big = -B - sign(B) sq, small = -D / big.
    const double big = B >= 0.0 ? -B - sq : -B + sq;
    const double small = big != 0.0 ? -D / big : 0.0;
    const double target = -2.0 * n * x; // cw_no_drift
    return std::abs(small - target) <= std::abs(big - target) ? small : big;
}

namespace {

// One lane. Not inlined, so that the scalar and batch forms run the same machine code (identical results whatever
// the lane's position in a batch, whatever FMA contraction the compiler would choose per context).
[[gnu::noinline]] double energy_match_lane(double mu, const elements& chief, double x, double y, double z, double vx,
                                           double vz) noexcept
{
    const chief_kin k = chief_kinematics(mu, chief);
    return energy_match_vy(mu, k.r, k.r_dot, k.h, k.n, x, y, z, vx, vz);
}

} // namespace

state6 energy_match_rule(const constants& c, const elements& chief, const state6& rel_H,
                         const rule_params& /*p*/) noexcept
{
    state6 out = rel_H;
    out[4] = energy_match_lane(c.mu, chief, rel_H[0], rel_H[1], rel_H[2], rel_H[3], rel_H[5]);
    return out;
}

constexpr rule_entry energy_match_init{
    "energy_match",
    "Zhang et al. 2002 Example 1, 4th equation: deputy semi-major axis equals the chief's",
    "any chief; exact two-body period match (along-track rate solved)",
    solves_vy,
    {},
    energy_match_rule};

} // namespace relmc
