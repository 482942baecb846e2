// First-order J2 mean rates of the node, the argument of perigee and the mean anomaly, evaluated with osculating
// elements (Hou, Zhao & Liu 2012, eqs (13)-(18)).
//
// The paper works in units R_E = 1, mu = 1; these functions take SI (constants: mu [m^3/s^2], r_e [m], j2 [-])
// at the boundary and return rates in rad/s. With n = sqrt(mu / a^3) and K = 3/2 J2 n (R_E / a)^2
// (= 3/2 J2 a^-7/2 in the paper's units):
//   (14) Omega_dot       = -K (1 - e^2)^-2 cos i
//   (15) omega_dot       =  K (1 - e^2)^-2 (2 - 5/2 sin^2 i)
//   (16) M_dot           =  n_bar + K (1 - e^2)^-3/2 (1 - 3/2 sin^2 i),  n_bar = a_bar^-3/2, a_bar = a - a_s
//   (17) a_s             =  3/2 J2 R_E^2 / a { 2/3 (1 - 3/2 sin^2 i) [(a/r)^3 - (1 - e^2)^-3/2]
//                                             + sin^2 i (a/r)^3 cos 2(f + omega) }
//   (16)+(17)            :  M_dot = n + K (a/r)^3 (1 - 3 sin^2 phi) + O(J2^2),  sin phi = sin i sin u
//   (18) (M + omega)_dot =  n + K (a/r)^3 (1 - 3 sin^2 phi) + K (1 - e^2)^-2 (2 - 5/2 sin^2 i)
// Derivation of (16)+(17): n_bar ~ a^-3/2 (1 + 3/2 a_s / a); the constant part of a_s cancels the
// (1 - e^2)^-3/2 term of (16), and (1 - 3/2 sin^2 i) + 3/2 sin^2 i cos 2u = 1 - 3 sin^2 i sin^2 u.
// This is the form that Hou's C coefficients (A.11)-(A.16) differentiate, and `mean_anomaly_dot` below.
//
// Hou's rules (eqs (19)-(22)) treat the rates as functions of the five variables x = (a, e, i, a/r, sin phi),
// with a/r and sin phi independent of (a, e, i); j2_rate_partials gives their derivatives in that sense.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/types.hpp"

namespace relmc {

// The five variables of Hou eqs (21)-(22).
struct j2_rate_args {
    double a = 0.0;        //!< [m] semi-major axis
    double e = 0.0;        //!< [-] eccentricity
    double i = 0.0;        //!< [rad] inclination
    double a_over_r = 0.0; //!< [-] a / r = (1 + e cos f) / (1 - e^2)
    double sin_phi = 0.0;  //!< [-] sin i sin(omega + f), sine of the latitude of the satellite
};

// (a, e, i, a/r, sin phi) of an osculating orbit.
[[nodiscard]] j2_rate_args j2_rate_args_from_elements(const elements& el) noexcept;
// The same from an inertial Cartesian state [m, m/s] (a/r = a/|r|, sin phi = Z/|r|), osculating two-body elements.
[[nodiscard]] j2_rate_args j2_rate_args_from_cartesian(const state6& rv_N, double mu) noexcept;

struct j2_rates {
    double raan_dot = 0.0;         //!< [rad/s] eq. (14)
    double argp_dot = 0.0;         //!< [rad/s] eq. (15)
    double mean_anomaly_dot = 0.0; //!< [rad/s] eq. (16) with a_s of eq. (17) substituted (see header comment)
    double argp_mean_dot = 0.0;    //!< [rad/s] eq. (18): mean_anomaly_dot + argp_dot
};

// Rates of eqs (14), (15), (16)+(17), (18) at the given variables (osculating values stand in for the mean ones).
[[nodiscard]] j2_rates j2_mean_rates(const constants& c, const j2_rate_args& x) noexcept;
[[nodiscard]] j2_rates j2_mean_rates(const constants& c, const elements& el) noexcept;

// Eq. (16) as printed, at mean elements: a_bar^-3/2 term plus the secular J2 term [rad/s].
[[nodiscard]] double j2_mean_anomaly_rate_eq16(const constants& c, double a_bar, double e_bar, double i_bar) noexcept;

// Eq. (17): short-period part a_s of the semi-major axis [m] at mean elements (f_bar, omega_bar in rad).
[[nodiscard]] double j2_short_period_a(const constants& c, double a_bar, double e_bar, double i_bar, double f_bar,
                                       double argp_bar) noexcept;

// Partial derivatives of (raan_dot, argp_mean_dot, mean_anomaly_dot) (rows) with respect to
// (a [m], e, i [rad], a/r, sin phi) (columns), in rad/s per unit of each variable.
using mat35 = Eigen::Matrix<double, 3, 5>;
[[nodiscard]] mat35 j2_rate_partials(const constants& c, const j2_rate_args& x) noexcept;

} // namespace relmc
