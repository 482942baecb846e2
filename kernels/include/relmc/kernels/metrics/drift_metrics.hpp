// Formation drift under truth, per sample: revolution averages of the element differences between deputy and
// chief and their drift rates per revolution (Hou et al. 2012 eqs (34)-(35)), along-track drift and the growth
// of the maximum separation per revolution.
//
// Input: a time grid t_k [s] starting at 0 with chief and deputy osculating elements and the relative position
// (LVLH) at each time; the revolution length T [s] (the chief's two-body period at epoch). Revolution j holds the
// grid points with j T <= t_k < (j + 1) T. A revolution average of a quantity q is the time average over that
// window, taken as the mean of the grid points inside it (eq. (34); on a uniform grid this is the trapezoidal
// rule of a periodic integrand). Revolution j is complete when the grid reaches (j + 1) T. The rate per revolution is
// eq. (35): (average over the last complete revolution - average over the first) / (number of revolutions between
// them). Angles in rad, rates in rad per revolution, lengths in m. With fewer than two complete revolutions every rate
// is NaN.
#pragma once

#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/types.hpp"

#include <cstdint>
#include <span>

namespace relmc {

struct drift_metrics {
    double d_raan_first = 0;         //!< [rad] revolution-averaged Omega_D - Omega_C, first revolution
    double d_raan_rate = 0;          //!< [rad/rev] its drift rate, eq. (35)
    double d_arglat_first = 0;       //!< [rad] revolution-averaged (M + omega)_D - (M + omega)_C, first revolution
    double d_arglat_rate = 0;        //!< [rad/rev] its drift rate
    double d_mean_anomaly_first = 0; //!< [rad] revolution-averaged M_D - M_C, first revolution
    double d_mean_anomaly_rate = 0;  //!< [rad/rev] its drift rate
    double along_track_rate = 0;     //!< [m/rev] drift of the revolution-averaged along-track coordinate y
    double max_separation_rate = 0;  //!< [m/rev] growth of the per-revolution maximum of |rho|
    int revolutions = 0;             //!< [-] complete revolutions on the grid
};

// Element differences deputy - chief at one time, continuous along a time series (see drift_series).
struct element_differences {
    double d_raan;         //!< [rad]
    double d_arglat;       //!< [rad] (M + omega)_D - (M + omega)_C
    double d_mean_anomaly; //!< [rad]
};

// Differences wrapped to (-pi, pi] relative to `previous` (so that a series stays continuous over many turns).
[[nodiscard]] element_differences element_difference(const elements& chief, const elements& deputy,
                                                     const element_differences& previous) noexcept;

// The element differences of n lanes at one time from their inertial states (chief_N and rel_N 6 x n, the deputy
// is chief + rel, [m, m/s]), each continuous relative to `previous` (3 x n rows d_raan, d_arglat, d_mean_anomaly),
// into out (3 x n; may be the same storage as previous). The same quantities as element_difference of
// elements_from_cartesian, in vector lanes (vector_math.hpp: atan2 from libmvec, <= 4 ulp): the angles agree with
// the scalar form to a few ulp of 2 pi (tests/kernels/metrics/test_metrics.cpp), and a lane's bits do not depend on its
// batch.
void element_differences_batch(double mu, soa_cview chief_N, soa_cview rel_N, soa_cview previous,
                               soa_view out) noexcept;

// Drift metrics from the series. t, diffs, r_DC_H all have one entry per grid point; only the entries of the points
// drift_points_used marks are read (the others may hold anything).
[[nodiscard]] drift_metrics compute_drift_metrics(std::span<const double> t, std::span<const element_differences> diffs,
                                                  std::span<const vec3> r_DC_H, double revolution_s) noexcept;

// Marks (used[k] = 1; other entries untouched) the grid points whose diffs and r_DC_H compute_drift_metrics reads:
// those in the first and in the last complete revolution, the two averages of eq. (35). used has t.size() entries.
void drift_points_used(std::span<const double> t, double revolution_s, std::span<std::uint8_t> used) noexcept;

} // namespace relmc
