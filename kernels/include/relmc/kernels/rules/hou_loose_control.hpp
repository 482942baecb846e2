// Hou, Zhao & Liu (2012) section 4, the loose control strategy: the impulsive maneuver of eq. (33) that cancels
// the measured long-term drift rates of the element differences, and the drift estimate of eqs (34)-(35).
//
// Maneuver, eq. (33). With [A; B; C] = j2_rate_coefficients(c, chief) (j2_rules.hpp; columns [x, y, z, wx, wy, wz],
// w the inertial-difference velocity on LVLH axes), the paper's coefficients A3, A4, A6 (its ordering is
// [xi, eta, xi_dot, eta_dot, zeta, zeta_dot]) are columns 3, 4, 5 of our matrix, i.e. the velocity block
//   V = [A; B; C](:, 3:5).
// The impulse dv [m/s] on LVLH axes solves   V dv + Delta = 0,   Delta = (Delta_1, Delta_2, Delta_3) [rad/s] the
// long-term drift rates of Delta Omega, Delta (omega + M) and Delta M at the control point. dv is a velocity
// change at fixed position, so it is the same in the inertial-difference and the rotating-frame conventions
// (their difference omega_HN x rho depends on position only).
//
// Singular geometry. A radial impulse wx at fixed position changes neither i, Omega nor the argument of latitude,
// only a (through v . dv = r_dot wx, r_dot proportional to e sin f) and e (through e sin E); the rates depend on e
// through e^2 only, so the wx column of V is proportional to e sin f (measured: f = 90 deg gives 2.00 times the
// f = 30 deg column). It vanishes at perigee and apogee (e sin f = 0) and for every f when e = 0: V has rank 2,
// eq. (33) has no solution for a general Delta, and hou_maneuver returns NaN components with solvable = false
// (Hou applies the control where the system is solvable). Even away from it V is poorly conditioned, because the
// rows of Delta (omega + M)_dot and Delta M_dot differ only by Delta omega_dot, an O(J2) quantity: condition
// 7.15e4 at the Hou sec. 4 point (f = 30 deg), so Delta_2 - Delta_3 must be measured accurately.
//
// Drift estimate, eqs (34)-(35). The revolution average of each element difference is the mean of the samples in
// each revolution window [j T, (j + 1) T) (relmc's convention, compute_drift_metrics in drift_metrics.hpp, which
// this reuses); Delta_i = (average over the last complete revolution - average over the first) / (N T),
// N the number of revolutions between them. Rates in rad/s (drift_metrics reports rad/rev).
//
// Scalar forms only: one maneuver per sample at a handful of control points is rare enough that a batch form over
// structure-of-arrays data would not pay for itself. Units SI throughout.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/types.hpp"
#include "relmc/kernels/metrics/drift_metrics.hpp"

#include <span>

namespace relmc {

struct hou_maneuver_result {
    vec3 dv_H = vec3::Zero(); //!< [m/s] impulse on LVLH axes (x radial, y along-track, z normal); NaN if singular
    double condition = 0;     //!< [-] 2-norm condition number of the 3x3 velocity block V (sigma_max / sigma_min)
    bool solvable = false;    //!< [-] false when V is numerically singular (condition > hou_max_condition)
};

// Largest condition number of V accepted as solvable: beyond it the impulse would be dominated by round-off
// of the coefficients (relative precision ~1e-16 times the condition number exceeds 1e-6).
inline constexpr double hou_max_condition = 1e10;

// The 3x3 velocity block V of eq. (33) [rad/s per m/s] at the chief's osculating elements.
[[nodiscard]] mat3 hou_velocity_block(const constants& c, const elements& chief_at_control_point) noexcept;

// Eq. (33): the impulse that cancels the drift rates `drift_rates` = (Delta_1, Delta_2, Delta_3) [rad/s].
[[nodiscard]] hou_maneuver_result hou_maneuver(const constants& c, const elements& chief_at_control_point,
                                               const vec3& drift_rates) noexcept;

struct hou_drift {
    vec3 first_average = vec3::Zero(); //!< [rad] eq. (34) averages over the first revolution (Omega, M+omega, M)
    vec3 rates = vec3::Zero();         //!< [rad/s] eq. (35) Delta_1..3; NaN with fewer than 2 complete revolutions
    int revolutions = 0;               //!< [-] complete revolutions on the grid
};

// Eqs (34)-(35) from a series: t [s] starting at 0 (one entry per sample), diffs the element differences deputy -
// chief at those times (continuous, see element_difference in drift_metrics.hpp), revolution_s = T [s].
[[nodiscard]] hou_drift hou_drift_estimate(std::span<const double> t, std::span<const element_differences> diffs,
                                           double revolution_s) noexcept;

} // namespace relmc
