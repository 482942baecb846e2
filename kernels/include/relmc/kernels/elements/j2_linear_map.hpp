// Linear map from a deputy's LVLH relative state to the differences of the variables of Hou's J2 rates
// (Hou, Zhao & Liu 2012, eqs (23)-(27)):  d = L(chief) * rel_w_H,  d = (Delta a, Delta e, Delta i, Delta(a/r),
// Delta sin(phi)), deputy minus chief, first order in the separation.
//
// rel_w_H = [x, y, z, wx, wy, wz]: position in the chief's LVLH frame H (x radial, y along-track, z orbit normal)
// [m] and the INERTIAL-DIFFERENCE velocity w = dcm_HN (v_D - v_C) [m/s] (Hou's convention, docs/conventions.md section
// 3), not the rotating-frame rate. SI throughout; mu from the constants (the paper's mu = 1 factors are restored: n =
// sqrt(mu/a^3), and the z-rate term of (25) is sqrt(p/mu) cos u / (1 + e cos f)).
//
// With p = a(1 - e^2), k = 1 + e cos f, r = p/k, u = omega + f:
//   (23) Delta a      = 2 a^2/r^2 x + 2/(n sqrt(1-e^2)) [e sin f wx + k wy]
//   (24) Delta e      = (cos f + e)/r x + sin f/a y + sqrt(1-e^2)/(n a) [sin f wx + (2 cos f + e + e cos^2 f)/k wy]
//   (25) Delta i      = (sin u + e sin omega)/p z + sqrt(p/mu) cos u/k wz
//   (26) Delta(a/r)   = Delta a / r - a/r^2 x
//   (27) Delta sin phi = sin i cos u/r y + cos i/r z
// Erratum in (26): the transcription prints zeta-tilde (the normal component) in the last term; a/r changes
// with the radius r, whose first-order change is the radial component x. The finite-difference Jacobian of the
// exact element map (tests/kernels/elements/test_j2_linear_map.cpp) confirms x: the z column of Delta(a/r) is zero to
// first order.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/types.hpp"

namespace relmc {

using mat56 = Eigen::Matrix<double, 5, 6>;
using vec5 = Eigen::Matrix<double, 5, 1>;

// L of eqs (23)-(27) for a chief with osculating elements `chief`; rows (a [m], e, i [rad], a/r, sin phi),
// columns (x, y, z [m], wx, wy, wz [m/s]).
[[nodiscard]] mat56 j2_linear_map(const constants& c, const elements& chief) noexcept;

// L * rel_w_H (inertial-difference velocity).
[[nodiscard]] vec5 j2_linear_deltas(const constants& c, const elements& chief, const state6& rel_w_H) noexcept;

} // namespace relmc
