// Schweighart & Sedwick 2002 (JGCD 25(6), "High-fidelity linearized J2 model for satellite formation flight"): the
// linearized relative motion about a circular reference orbit under J2, in closed form, with the paper's
// cross-track solution for the differential nodal precession of the two orbit planes.
//
// State [x, y, z, vx, vy, vz] in the chief's LVLH frame (x radial, y along-track, z orbit normal; lvlh.hpp's
// osculating convention on input and output), m, m/s, s. Equations (SS 2002 eqs (14)-(16) for two satellites, the
// in-plane J2 forcing of the reference common to both and cancelled in the difference; sec. "cross-track"):
//     x'' - 2 (n c) y' - (5 c^2 - 2) n^2 x = 0
//     y'' + 2 (n c) x' = 0
//     z'' + q^2 z = 2 l q cos(q t + phi)
// with n = sqrt(mu / r_ref^3), s = 3 J2 R_E^2 / (8 r_ref^2) (1 + 3 cos 2 i_ref), c = sqrt(1 + s) (the SS frame turns
// at n c). The closed form (derived in docs/schweighart-sedwick.md, checked against a numerical integration of these
// equations in tests/kernels/models/test_schweighart_sedwick.cpp): with w = n sqrt(2 - c^2) = n sqrt(1 - s), C = vy0 +
// 2 n c x0 (the integral of the y equation) and x_p = 2 n c C / w^2,
//     x(t) = x_p + (x0 - x_p) cos w t + (vx0 / w) sin w t,
//     y(t) = y0 + (C - 2 n c x_p) t - (2 n c / w) [(x0 - x_p) sin w t + (vx0 / w)(1 - cos w t)],
//     vy(t) = C - 2 n c x(t),
//     z(t) = z0 cos q t + ((vz0 - l sin phi) / q) sin q t + l t sin(q t + phi).
// Cross-track coefficients (SS's q, l, phi, computed from the two orbit planes without SS's cot/arccos forms, which
// are singular when the planes differ in inclination only): the deputy's orbit normal h2 from its inertial state,
// the planes' angle Phi and their line of intersection d = h1 x h2; each plane precesses at
// Omega_dot_j = -3/2 n J2 (R_E / r_ref)^2 cos i_j. Then l = r_ref dPhi/dt, q = n c - (rate of d within the chief's
// plane), phi = the chief's angle from d at epoch. In the coplanar limit q = k = n c + 3/2 n J2 (R_E/r_ref)^2 cos^2 i
// (SS's k). At J2 = 0 the model is cw to rounding (c = 1, w = q = n, l = 0).
//
// Reference orbit from the osculating chief (docs/schweighart-sedwick.md): r_ref = a and i_ref = i of the chief's
// osculating elements (the chief taken as circular, as cw and zhang_exact do); the chief's e enters only the deputy's
// inertial state for the cross-track planes. Valid for near-circular chiefs. Measured against J2 truth from osculating
// initial states (tests): the cross-track error is 1.5x below cw's, the along-track error of cw's size (the
// osculating J2 short-period terms, which differ between chief and deputy, set the true drift and are not modelled).
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

namespace relmc {

// The coefficients of the equations in the header comment for one chief and relative state at epoch.
struct schweighart_sedwick_coefficients {
    double r_ref; //!< [m] reference orbit radius
    double n;     //!< [rad/s] sqrt(mu / r_ref^3)
    double s;     //!< [-] 3 J2 R_E^2 / (8 r_ref^2) (1 + 3 cos 2 i_ref)
    double c;     //!< [-] sqrt(1 + s)
    double q;     //!< [rad/s] cross-track frequency
    double l;     //!< [m/s] rate of the cross-track amplitude r_ref Phi
    double phi;   //!< [rad] phase of the cross-track forcing
};
[[nodiscard]] schweighart_sedwick_coefficients
schweighart_sedwick_coefficients_of(const constants& c, const elements& chief0, const state6& rel0_H) noexcept;

// Registry entry of the model `schweighart_sedwick` (models.hpp).
extern const model_entry schweighart_sedwick_model;

} // namespace relmc
