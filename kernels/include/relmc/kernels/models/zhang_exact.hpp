// Exact two-body relative motion about a circular reference orbit by geometric mapping: Zhang, Xu & Zhang (2002)
// Theorem 1 / Corollary 1, in the paper's own formulation, eqs (6a)-(6c), (7a)-(7c), (8a)-(8b) with the v1..v6
// coefficients, and erratum 1 of docs/conventions.md: the trigonometric arguments of (8a) are theta +- omega_r t (the
// paper prints omega_f t; the product-to-sum expansion of the deputy's position on the rotating axes gives omega_r t).
//
// State [x, y, z, vx, vy, vz] in the LVLH frame of the circular reference orbit (x radial outward, y along-track,
// z orbit normal), velocity the rotating-frame rate; m, m/s, s. Reference orbit: radius R0, rate
// omega_r = sqrt(mu / R0^3). Deputy: R_f = its semi-major axis from vis-viva with its inertial velocity
// (vx - omega_r y, vy + omega_r (x + R0), vz) [rotating components], omega_f = sqrt(mu / R_f^3), e from (7a);
// theta(t) = its true-anomaly advance since t = 0, from (7c), which is Kepler's equation
// (E - e sin E = E0 - e sin E0 + omega_f t, with e cos E0 = 1 - r0 / R_f and e sin E0 = r0 rdot0 / (omega_f R_f^2),
// the two terms of (7a)). Velocities are the analytic time derivative of (8a) (theta_dot from (4b), lambda_dot from
// (7b) and (4d)).
//
// Valid for any deputy on an elliptic orbit (0 <= e < 1) at any separation; a hyperbolic deputy gives NaN.
// Accuracy: (8a) forms x as an R0-sized term minus R0, so the double version carries an absolute round-off of a few
// eps R0 (~1e-9 m for R0 = 7000 km; tests/kernels/models/test_zhang_exact.cpp measures <= 1.75 (1e-9 rho + eps R0) up
// to 10 orbits: the phase theta - omega_r t and the differences r0 - R0, R_f - R0 are formed without R0-scaled
// cancellation, so this floor does not grow with t). The _extended forms run the same formulas in long double (64-bit
// mantissa): measured
// <= 5e-19 R0 (1 + omega_r t), at the round-off of the long double reference; use them where 1e-9 of a
// metre-level separation matters (e.g. verifying truth).
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include <array>
#include <span>

namespace relmc {

// The constants of Corollary 1 for one initial state: eqs (6a)-(6c), (7a), (8b).
struct zhang_exact_coefficients {
    double r0 = 0;             //!< [m] deputy radius at t = 0, (6a)
    double rdot0 = 0;          //!< [m/s] deputy radial rate at t = 0, (6b)
    double r_f = 0;            //!< [m] deputy semi-major axis (vis-viva)
    double omega_f = 0;        //!< [rad/s] deputy mean motion sqrt(mu / R_f^3)
    double omega_r = 0;        //!< [rad/s] reference-orbit rate sqrt(mu / R0^3)
    double e = 0;              //!< [-] deputy eccentricity, (7a)
    double e_cos_f0 = 0;       //!< [-] e cos theta_f0, (6c)
    double e_sin_f0 = 0;       //!< [-] e sin theta_f0, (6c)
    double theta_dot0 = 0;     //!< [rad/s] sqrt(1 - e^2) (R_f / r0)^2 omega_f, the deputy's angular rate at t = 0
    std::array<double, 6> v{}; //!< [m/s] v1..v6 of (8b)
};

[[nodiscard]] zhang_exact_coefficients zhang_exact_coefficients_of(double mu, double r0_ref,
                                                                   const state6& rel0_H) noexcept;

// Registry entry of the model `zhang_exact` (models.hpp): R0 = chief0.a; the chief is taken as circular (chief0.e and
// the angles do not enter: about a circular reference the relative motion does not depend on the orbit's orientation or
// phase).
extern const model_entry zhang_exact_model;

// The model's map evaluated in long double (see the accuracy note above), rounded to double: the precision reference
// of tests/kernels/models/test_zhang_exact.cpp and tests/engine/truth/test_truth_vs_zhang.cpp.
[[nodiscard]] state6 zhang_exact_predict_extended(const constants& c, const elements& chief0, const state6& rel0_H,
                                                  double t) noexcept;

} // namespace relmc
