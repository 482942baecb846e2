// Classical orbital elements <-> Cartesian state, anomaly conversions and the Kepler solver.
//
// Cartesian states are [x, y, z, vx, vy, vz] in the inertial frame N of the central body, m and m/s.
// Angles in radians. Elliptic orbits only: 0 <= e < 1.
#pragma once

#include "relmc/kernels/core/types.hpp"

namespace relmc {

struct elements {
    double a = 0.0;    //!< [m] semi-major axis
    double e = 0.0;    //!< [-] eccentricity, 0 <= e < 1
    double i = 0.0;    //!< [rad] inclination
    double raan = 0.0; //!< [rad] right ascension of the ascending node
    double argp = 0.0; //!< [rad] argument of perigee
    double f = 0.0;    //!< [rad] true anomaly
};

// Number of components of an elements record in structure-of-arrays form (a, e, i, raan, argp, f).
inline constexpr std::size_t elements_components = 6;

// Lane i of a 6-component SoA view as elements, and back.
[[nodiscard]] elements lane_elements(const soa_cview& v, std::size_t i) noexcept;
void set_lane_elements(const soa_view& v, std::size_t i, const elements& el) noexcept;

// Anomaly conversions, valid for 0 <= e < 1. Results are in the same revolution as the input
// (true and eccentric anomalies within pi of each other).
[[nodiscard]] double eccentric_from_true(double f, double e) noexcept;
[[nodiscard]] double true_from_eccentric(double E, double e) noexcept;
[[nodiscard]] double mean_from_eccentric(double E, double e) noexcept;
[[nodiscard]] double mean_from_true(double f, double e) noexcept;
[[nodiscard]] double true_from_mean(double M, double e) noexcept;

// Kepler's equation M = E - e sin E solved for E. Any real M (not reduced: the result keeps M's revolution),
// 0 <= e < 1; machine precision (|E - e sin E - M| <= 4 ulp of max(|M|, 1)). Branch-free iteration count,
// so the batch form vectorizes.
[[nodiscard]] double solve_kepler(double M, double e) noexcept;
void solve_kepler_batch(std::span<const double> M, std::span<const double> e, std::span<double> E) noexcept;

// Elements -> inertial Cartesian state.
[[nodiscard]] state6 cartesian_from_elements(const elements& el, double mu) noexcept;
// Inertial Cartesian state -> elements. Circular or equatorial orbits get the conventional zero for the
// undefined angle (argp = 0 for e = 0, raan = 0 for i = 0) so that f carries the position.
[[nodiscard]] elements elements_from_cartesian(const state6& rv_N, double mu) noexcept;

// Mean motion sqrt(mu / a^3) [rad/s].
[[nodiscard]] double mean_motion(double a, double mu) noexcept;

// Two-body propagation of an inertial state by dt seconds along its Kepler orbit (elements route).
[[nodiscard]] state6 kepler_propagate(const state6& rv_N, double mu, double dt) noexcept;
// Elements after dt seconds of two-body motion (only f changes; keeps f continuous, not reduced to 2 pi).
[[nodiscard]] elements kepler_advance(const elements& el, double mu, double dt) noexcept;

} // namespace relmc
