#include "relmc/kernels/rules/j2_rules.hpp"

#include "relmc/kernels/elements/j2_linear_map.hpp"
#include "relmc/kernels/elements/j2_mean_rates.hpp"
#include "relmc/kernels/elements/lvlh.hpp"

namespace relmc {

mat36 j2_rate_coefficients(const constants& c, const elements& chief) noexcept
{
    return j2_rate_partials(c, j2_rate_args_from_elements(chief)) * j2_linear_map(c, chief);
}

namespace {

vec3 rate_vector(const j2_rates& r) noexcept
{
    return {r.raan_dot, r.argp_mean_dot, r.mean_anomaly_dot};
}

vec3 differences(const constants& c, const state6& rv_C_N, const lvlh_frame& frame, const vec3& chief_rates,
                 const state6& rel_w_H) noexcept
{
    const state6 rv_D_N = inertial_from_relative(rv_C_N, rel_w_H, frame, velocity_frame::inertial);
    return rate_vector(j2_mean_rates(c, j2_rate_args_from_cartesian(rv_D_N, c.mu))) - chief_rates;
}

// Solve the first m rows of [A; B; C] for the first m velocity components given the rest of rel_w_H, plus
// `steps` chord-Newton steps on the exact differences.
template <int m> state6 solve(const constants& c, const elements& chief, const state6& rel_w_H, int steps) noexcept
{
    const mat36 J = j2_rate_coefficients(c, chief);
    const Eigen::Matrix<double, m, m> Jv = J.template block<m, m>(0, 3);
    const auto lu = Jv.partialPivLu();
    state6 s = rel_w_H;
    s.template segment<m>(3).setZero();
    const Eigen::Matrix<double, m, 1> rhs = -(J.template topRows<m>() * s);
    s.template segment<m>(3) = lu.solve(rhs);
    if (steps <= 0) return s;
    const state6 rv_C_N = cartesian_from_elements(chief, c.mu);
    const lvlh_frame frame = lvlh_from_chief(rv_C_N);
    const vec3 chief_rates = rate_vector(j2_mean_rates(c, chief));
    for (int k = 0; k < steps; ++k) {
        const vec3 d = differences(c, rv_C_N, frame, chief_rates, s);
        const Eigen::Matrix<double, m, 1> dm = d.template head<m>();
        s.template segment<m>(3) -= lu.solve(dm);
    }
    return s;
}

state6 rule(const constants& c, const elements& chief, const state6& rel_H, j2_rule_kind kind, int steps) noexcept
{
    const vec3 omega = lvlh_from_elements(chief, c.mu).omega_HN_H;
    const state6 w = convert_velocity(rel_H, velocity_frame::rotating, velocity_frame::inertial, omega);
    const state6 s = j2_solve(c, chief, w, kind, steps);
    state6 out = convert_velocity(s, velocity_frame::inertial, velocity_frame::rotating, omega);
    // Only the solved components change; keep the given ones bit for bit.
    out.head<3>() = rel_H.head<3>();
    if (kind == j2_rule_kind::rule1) out[5] = rel_H[5];
    return out;
}

} // namespace

vec3 j2_rate_differences(const constants& c, const elements& chief, const state6& rel_w_H) noexcept
{
    const state6 rv_C_N = cartesian_from_elements(chief, c.mu);
    return differences(c, rv_C_N, lvlh_from_chief(rv_C_N), rate_vector(j2_mean_rates(c, chief)), rel_w_H);
}

state6 j2_solve(const constants& c, const elements& chief, const state6& rel_w_H, j2_rule_kind kind,
                int nonlinear_steps) noexcept
{
    return kind == j2_rule_kind::rule1 ? solve<2>(c, chief, rel_w_H, nonlinear_steps)
                                       : solve<3>(c, chief, rel_w_H, nonlinear_steps);
}

state6 j2_rule1_rule(const constants& c, const elements& chief, const state6& rel_H, const rule_params&) noexcept
{
    return rule(c, chief, rel_H, j2_rule_kind::rule1, 0);
}

state6 j2_rule1_nl_rule(const constants& c, const elements& chief, const state6& rel_H, const rule_params&) noexcept
{
    return rule(c, chief, rel_H, j2_rule_kind::rule1, j2_nl_steps);
}

state6 j2_rule2_rule(const constants& c, const elements& chief, const state6& rel_H, const rule_params&) noexcept
{
    return rule(c, chief, rel_H, j2_rule_kind::rule2, 0);
}

state6 j2_rule2_nl_rule(const constants& c, const elements& chief, const state6& rel_H, const rule_params&) noexcept
{
    return rule(c, chief, rel_H, j2_rule_kind::rule2, j2_nl_steps);
}

constexpr rule_entry j2_rule1_init{
    "j2_rule1",
    "Hou et al. 2012 eq. (28): Delta Omega_dot = 0, Delta(M + omega)_dot = 0, linearized",
    "0 < e < 1 with J2, sin f != 0 (at e sin f = 0 the radial velocity drops out: no solution, NaN); x-, y-velocities "
    "solved (inertial-difference convention)",
    solves_vx_vy,
    {},
    j2_rule1_rule};

constexpr rule_entry j2_rule1_nl_init{"j2_rule1_nl",
                                      "Hou et al. 2012 eqs (29)-(30): eq. (28) with nonlinear compensation",
                                      "as j2_rule1",
                                      solves_vx_vy,
                                      {},
                                      j2_rule1_nl_rule};

constexpr rule_entry j2_rule2_init{
    "j2_rule2",
    "Hou et al. 2012 eq. (31): eq. (28) plus Delta M_dot = 0",
    "0 < e < 1 with J2, sin f != 0 (singular at e sin f = 0, NaN); all three velocities solved",
    solves_v,
    {},
    j2_rule2_rule};

constexpr rule_entry j2_rule2_nl_init{
    "j2_rule2_nl",   "Hou et al. 2012 eq. (32): eq. (31) with nonlinear compensation", "as j2_rule2", solves_v, {},
    j2_rule2_nl_rule};

} // namespace relmc
