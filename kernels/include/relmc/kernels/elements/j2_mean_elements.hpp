// First-order mapping between osculating and mean (Brouwer-Lyddane) orbital elements under J2, and the secular J2
// motion of the mean elements.
//
// Source: Schaub & Junkins, "Analytical Mechanics of Space Systems", Appendix F (Brouwer's short-period and
// long-period terms in Lyddane's form, which stays regular at e = 0 and i = 0 by mapping e sin M, e cos M and
// sin(i/2) sin Omega, sin(i/2) cos Omega instead of e, M, i, Omega). Elements a [m], e, i, raan, argp, f [rad] as in
// elements.hpp. With gamma2 = J2/2 (R_E/a)^2, eta = sqrt(1 - e^2), gamma2' = gamma2 / eta^4, a/r = (1 + e cos f)/eta^2:
//   a'  = a + a gamma2 [(3 cos^2 i - 1)((a/r)^3 - eta^-3) + 3 (1 - cos^2 i)(a/r)^3 cos(2 omega + 2 f)]
//   de1 = gamma2'/8 e eta^2 [1 - 11 cos^2 i - 40 cos^4 i / (1 - 5 cos^2 i)] cos 2 omega            (long period)
//   de  = de1 + eta^2/2 {gamma2 [(3 cos^2 i - 1)/eta^6 (e eta + e/(1 + eta) + 3 cos f + 3 e cos^2 f + e^2 cos^3 f)
//                               + 3 (1 - cos^2 i)/eta^6 (e + 3 cos f + 3 e cos^2 f + e^2 cos^3 f) cos(2 omega + 2 f)]
//                        - gamma2' (1 - cos^2 i)(3 cos(2 omega + f) + cos(2 omega + 3 f))}
//   di  = -e de1 / (eta^2 tan i)
//         + gamma2'/2 cos i sin i [3 cos(2 omega + 2 f) + 3 e cos(2 omega + f) + e cos(2 omega + 3 f)]
//   (M + omega + Omega)', e dM, dOmega: the further three expressions of the appendix, written out in
//   j2_mean_elements.cpp; then Lyddane's recombination:
//   d1 = (e + de) sin M + (e dM) cos M,  d2 = (e + de) cos M - (e dM) sin M:  M' = atan2(d1, d2), e' = |(d1, d2)|,
//   d3 = (sin(i/2) + cos(i/2) di/2) sin Omega + sin(i/2) dOmega cos Omega,
//   d4 = (sin(i/2) + cos(i/2) di/2) cos Omega - sin(i/2) dOmega sin Omega:  Omega' = atan2(d3, d4),
//   i' = 2 asin |(d3, d4)|,  omega' = (M + omega + Omega)' - M' - Omega'.
// The (M + omega + Omega)' expression we worked from lacked one short-period term, restored here from Brouwer's theory:
// Brouwer's dl carries -gamma2'/4 eta^3 / e B and dg +gamma2'/4 eta^2 / e B of the same bracket
//   B = 2 (3 cos^2 i - 1)((a eta / r)^2 + a/r + 1) sin f
//       + 3 (1 - cos^2 i)[(-(a eta / r)^2 - a/r + 1) sin(2 omega + f) + ((a eta / r)^2 + a/r + 1/3) sin(2 omega + 3 f)]
// (e dM above is the first), so their sum in l + g + h keeps +gamma2'/4 e eta^2 / (1 + eta) B. Without it the mean
// M + omega of a J2 orbit oscillates by 1.5e-4 rad at e = 0.3 (tests/kernels/elements/test_j2_mean_elements.cpp fails
// on it); with it, by < 3e-6. Mean -> osculating uses gamma2 > 0 with mean elements on the right; osculating -> mean
// the same formulas with gamma2 -> -gamma2 and osculating elements on the right. Each direction is first order: a round
// trip returns the elements to O(J2^2) (tests/kernels/elements/test_j2_mean_elements.cpp measures it), and the mean
// elements of a J2 orbit carry O(J2^2) short-period residuals.
//
// The batch kernels of the J2 mean-element models run these maps over vector lanes (kernels/src/
// j2_mean_elements_simd.hpp: the same formulas with the angles carried as sines and cosines), equal to rounding.
//
// Validity: 0 <= e < 1, away from the critical inclination (1 - 5 cos^2 i = 0, i = 63.43 deg or 116.57 deg: the
// long-period terms are singular there, a property of Brouwer's theory) and from i = 0 (di divides by tan i when
// e != 0). J2 only, first order.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"

namespace relmc {

// Osculating elements of the orbit with mean elements `mean` (true anomaly f in both: the osculating f of the result,
// the mean f = true anomaly of the mean M and mean e in the argument).
[[nodiscard]] elements osculating_from_mean(const constants& c, const elements& mean) noexcept;
// Mean elements of the orbit with osculating elements `osc`.
[[nodiscard]] elements mean_from_osculating(const constants& c, const elements& osc) noexcept;

// First-order secular J2 rates of the mean elements (the classical rates; Hou eqs (14)-(16) of j2_mean_rates.hpp
// evaluated at mean elements, which is what this calls): with kappa = 3/4 J2 n (R_E/p)^2 [rad/s], n = sqrt(mu / a^3),
//   Omega_dot = -2 kappa cos i,  omega_dot = kappa (5 cos^2 i - 1),  M_dot = n + kappa eta (3 cos^2 i - 1).
struct j2_secular_rates {
    double raan_dot = 0.0;         //!< [rad/s]
    double argp_dot = 0.0;         //!< [rad/s]
    double mean_anomaly_dot = 0.0; //!< [rad/s] including the mean motion n
};
[[nodiscard]] j2_secular_rates j2_secular_rates_of(const constants& c, const elements& mean) noexcept;

// Registry chief transform "mean_j2" (models.hpp): the mean elements of mean_from_osculating, lane by lane; a model
// lists it in its chief_inputs to receive the chief's mean elements (koenig_j2, gim_alfriend).
extern const chief_transform mean_j2_transform;

// Mean elements after dt seconds of secular J2 motion (a, e, i fixed; raan, argp, M linear in time; f from M).
[[nodiscard]] elements j2_secular_advance(const constants& c, const elements& mean, double dt) noexcept;

} // namespace relmc
