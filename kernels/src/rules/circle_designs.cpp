#include "relmc/kernels/rules/circle_designs.hpp"

#include <cmath>
#include <limits>

namespace relmc {

// Example 1, 4th equation, with y0 = vx0 = vz0 = 0, z0 = rho, vy0 = w rho, divided by mu / R0 = (w R0)^2 and written
// with u = x0 / R0, s = rho / R0, q = r0 / R0 = sqrt((1 + u)^2 + s^2):
//   G(u) = (1 + u + s)^2 + 1 - 2 / q = 0.
// Cancellation-free: 1 - 1/q = (q^2 - 1) / (q (q + 1)) with q^2 - 1 = 2u + u^2 + s^2, so
//   G(u) = 2 (2u + u^2 + s^2) / (q (q + 1)) + 2 (u + s) + (u + s)^2,
// every term O(s). G'(u) = 2 (1 + u + s) + 2 (1 + u) / q^3. Small s: G ~ 4u + 2s, so u ~ -s/2 starts Newton.
double zhang_circle_x0_scaled(double s) noexcept
{
    const auto newton_step = [s](double u) {
        const double q = std::sqrt((1.0 + u) * (1.0 + u) + s * s);
        const double w = u + s;
        const double G = 2.0 * (2.0 * u + u * u + s * s) / (q * (q + 1.0)) + 2.0 * w + w * w;
        const double dG = 2.0 * (1.0 + w) + 2.0 * (1.0 + u) / (q * q * q);
        return G / dG;
    };
    // Quadratic convergence: once a step is below 1e-9 |u|, two more reach the round-off of G (a stopping test at
    // the ulp level could chatter forever).
    double u = -0.5 * s;
    for (int it = 0; it < 60; ++it) {
        const double du = newton_step(u);
        u -= du;
        if (std::abs(du) <= 1e-9 * std::abs(u)) {
            u -= newton_step(u);
            u -= newton_step(u);
            return u;
        }
    }
    return std::numeric_limits<double>::quiet_NaN();
}

namespace {

[[gnu::noinline]] void zhang_circle_lane(double mu, double R0, double rho, double out[6]) noexcept
{
    const double w = std::sqrt(mu / (R0 * R0 * R0));
    out[0] = zhang_circle_x0_scaled(rho / R0) * R0;
    out[1] = 0.0;
    out[2] = rho;
    out[3] = 0.0;
    out[4] = w * rho;
    out[5] = 0.0;
}

[[gnu::noinline]] void hill_circle_lane(double mu, double R0, double rho, double out[6]) noexcept
{
    const double n = std::sqrt(mu / (R0 * R0 * R0));
    out[0] = 0.5 * rho;
    out[1] = 0.0;
    out[2] = rho;
    out[3] = 0.0;
    out[4] = -n * rho;
    out[5] = 0.0;
}

inline state6 to_state(const double o[6]) noexcept
{
    state6 s;
    for (int j = 0; j < 6; ++j) s[j] = o[j];
    return s;
}

} // namespace

state6 zhang_circle_rule(const constants& c, const elements& chief, const state6& /*rel_H*/,
                         const rule_params& p) noexcept
{
    double o[6];
    zhang_circle_lane(c.mu, chief.a, p[rule_input::rho], o);
    return to_state(o);
}

state6 hill_circle_rule(const constants& c, const elements& chief, const state6& /*rel_H*/,
                        const rule_params& p) noexcept
{
    double o[6];
    hill_circle_lane(c.mu, chief.a, p[rule_input::rho], o);
    return to_state(o);
}

namespace {
constexpr rule_input circle_design_inputs[] = {rule_input::rho};
} // namespace

constexpr rule_entry zhang_circle_init{
    "zhang_circle",
    "Zhang et al. 2002 Example 1: y0 = 0, vx0 = 0, vz0 = 0, vy0 = omega_r z0, z0 = rho, x0 from energy",
    "circular chief; circular sub-satellite track of radius rho in the y-z plane",
    solves_all,
    circle_design_inputs,
    zhang_circle_rule};

constexpr rule_entry hill_circle_init{
    "hill_circle",
    "Zhang et al. 2002 Fig. 3 dashed lines (Hill design): x0 = rho/2, vy0 = -n rho, z0 = rho",
    "circular chief, rho << orbit radius",
    solves_all,
    circle_design_inputs,
    hill_circle_rule};

} // namespace relmc
