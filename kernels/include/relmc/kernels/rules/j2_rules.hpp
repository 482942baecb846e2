// Hou's J2 initialization rules (Hou, Zhao & Liu 2012, eqs (19)-(22), (28)-(32), appendix (A.1)-(A.16)).
//
// The linearized rate differences of the deputy relative to the chief are
//   Delta Omega_dot       = A . s,   Delta (M + omega)_dot = B . s,   Delta M_dot = C . s,
// s = [x, y, z, wx, wy, wz] the deputy's LVLH position [m] and INERTIAL-DIFFERENCE velocity [m/s]
// (w = dcm_HN (v_D - v_C), the convention of Hou eqs (23)-(33), docs/conventions.md section 3). The rows are built as
// the chain rule of eqs (21)-(22): the partial derivatives of the rates (14), (18) and (16)+(17) with respect to (a, e,
// i, a/r, sin phi) (j2_mean_rates.hpp) times the linear map (23)-(27) (j2_linear_map.hpp). Units SI: rad/s per m for
// the position columns, rad/s per (m/s) for the velocity columns.
//
// Rules (unknown velocity components solved, the other components given):
//   rule 1   (eq. 28): A . s = 0, B . s = 0 for (wx, wy);
//   rule 2   (eq. 31): A . s = 0, B . s = 0, C . s = 0 for (wx, wy, wz);
//   *_nl     (eqs 29-30, 32): the linear solution, then the exact rate differences Delta_nl of eq. (29)
//            (deputy's osculating elements computed exactly from its Cartesian state, rates (14), (18),
//            (16)+(17) of deputy minus chief) added to the linear equations and solved again. Since A . s = 0
//            (etc.) holds at the linear solution, solving  A . s' + Delta_nl(s) = 0  is one chord-Newton step
//            s' = s - J^-1 Delta_nl(s) on the exact condition Delta_nl = 0 (J = the solved columns). One step
//            is what the paper does (and reproduces its numbers); j2_solve takes any number of steps
//            (see tests/kernels/rules/test_j2_rules.cpp for what iterating changes).
//
// The uniform rule functions (models.hpp) take and return the osculating frame rate (lvlh.hpp): they convert with
// the chief's two-body LVLH angular velocity omega_HN_H = (0, 0, f_dot), whose cross product with rho has no z
// component, so the z velocity is the same in both conventions.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include <span>

namespace relmc {

using mat36 = Eigen::Matrix<double, 3, 6>;

// Rows [A; B; C] of eqs (28), (31) for the chief `chief` (osculating elements), SI, inertial-difference velocity.
[[nodiscard]] mat36 j2_rate_coefficients(const constants& c, const elements& chief) noexcept;

// Exact rate differences of eq. (29) (and Delta M_dot for eq. (32)), deputy minus chief [rad/s]:
// (Delta Omega_dot, Delta (M + omega)_dot, Delta M_dot). rel_w_H uses the inertial-difference velocity.
[[nodiscard]] vec3 j2_rate_differences(const constants& c, const elements& chief, const state6& rel_w_H) noexcept;

enum class j2_rule_kind { rule1, rule2 };

// Solve rule 1 (wx, wy) or rule 2 (wx, wy, wz) for rel_w_H (inertial-difference velocity in and out) and apply
// `nonlinear_steps` compensation steps (0: eq. (28) / (31); 1: eq. (30) / (32)).
[[nodiscard]] state6 j2_solve(const constants& c, const elements& chief, const state6& rel_w_H, j2_rule_kind kind,
                              int nonlinear_steps) noexcept;

// Number of compensation steps of the *_nl rules (one, as in the paper).
inline constexpr int j2_nl_steps = 1;

// Uniform rules (rotating-frame rate in and out; see models.hpp).
[[nodiscard]] state6 j2_rule1_rule(const constants& c, const elements& chief, const state6& rel_H,
                                   const rule_params& p) noexcept;
[[nodiscard]] state6 j2_rule1_nl_rule(const constants& c, const elements& chief, const state6& rel_H,
                                      const rule_params& p) noexcept;
[[nodiscard]] state6 j2_rule2_rule(const constants& c, const elements& chief, const state6& rel_H,
                                   const rule_params& p) noexcept;
[[nodiscard]] state6 j2_rule2_nl_rule(const constants& c, const elements& chief, const state6& rel_H,
                                      const rule_params& p) noexcept;

extern const rule_entry j2_rule1_init;    //!< registry entry of the rule `j2_rule1` (models.hpp)
extern const rule_entry j2_rule1_nl_init; //!< registry entry of the rule `j2_rule1_nl` (models.hpp)
extern const rule_entry j2_rule2_init;    //!< registry entry of the rule `j2_rule2` (models.hpp)
extern const rule_entry j2_rule2_nl_init; //!< registry entry of the rule `j2_rule2_nl` (models.hpp)

} // namespace relmc
