// Sun and Moon positions for the truth's third-body and radiation forces: geocentric, on the axes of N (the frozen
// CIRS of the epoch, epoch.hpp), metres, at t seconds (TT) after the epoch, from ERFA's series and interpolated.
//
// Sources (ERFA 2.0.0, the BSD derivative of IAU SOFA):
//  - Sun: r_sun = -(Earth's heliocentric position), eraEpv00 (a simplified VSOP2000, BCRS axes; against DE405 over
//    1900-2100: 3.7 km RMS, 11.2 km max, eraEpv00's note 4). Geometric position: light time (499 s) and aberration
//    are neglected; the apparent Sun is ~20.5 arcsec (the aberration constant) from the geometric one, a 1e-4 rad
//    error in the radiation-pressure direction (< 1e-11 m/s^2 at A/m = 0.02 m^2/kg) and none in the tidal term,
//    which the geometric position gives correctly.
//  - Moon: eraMoon98 (Meeus 1998 ch. 47 in full, GCRS axes; against ELP/MPP02 over 1950-2100: 2.9 arcsec RMS,
//    18.3 arcsec worst in direction, 6.1 km RMS, 31.7 km worst in position, eraMoon98's note 3).
//  Both series take TT for TDB (|TDB - TT| < 1.7 ms). GCRS -> N is gcrs_to_n(epoch), frozen over the run.
//
// Interpolation: a table of Chebyshev segments of fixed length segment_length anchored at t = 0: segment k covers
// [k L, (k+1) L] (k any integer, negative before the epoch) and is the degree-`degree` Chebyshev interpolant of
// the ERFA position at the segment's own Chebyshev-Gauss points k L + L (1 + cos(pi (j + 1/2) / (degree + 1))) / 2.
// A segment's coefficients depend on k and the epoch only, so a time's position is the same whatever span a table
// was built for, and a lane's result never depends on its batch or thread. L = 12 h, degree 7: against direct ERFA
// calls over 30 days from 2026-03-20 (4000 times, tests/kernels/forces/test_ephemerides.cpp prints it) the table is
// within 0.43 mm (Moon) and 8.8 mm (Sun), > 1e5 below the series' own accuracy (km); both figures are the series'
// evaluation noise (eraEpv00's positions jitter by mm from call to call), unchanged from degree 5 to 9, not truncation.
// Adjacent segments differ at their common end by the same amount. A table costs 16 eraEpv00 + eraMoon98 calls a day.
//
// Per-lane evaluation (ephemeris_lanes.hpp, 16 lanes, Sun and Moon together): ~8 ns a lane when the lanes share a
// segment (coefficients broadcast), ~30 ns when they spread over several (per-lane gather); measured on 2 loaded cores.
//
// A table built for [t0, t1] covers the whole segments from floor(t0 / L) to floor(t1 / L) (t_begin() <= t0,
// t_end() >= t1). Times outside [t_begin(), t_end()] are clamped to it (the body stays where it was at the table's
// end): the caller guarantees coverage, the clamp only keeps a stray lane from reading outside the table.
#pragma once

#include "relmc/kernels/core/types.hpp"
#include "relmc/kernels/forces/epoch.hpp"

#include <cstddef>
#include <vector>

namespace relmc {

// Gravitational parameters of JPL's DE430 (Folkner et al. 2014, IPN Progress Report 42-196, Table 8; the values
// of the Sun and Moon SPICE kernels' BODY10_GM and BODY301_GM), TDB-compatible.
inline constexpr double mu_sun = 1.32712440041939400e20;    //!< [m^3/s^2] Sun, DE430
inline constexpr double mu_moon = 4.902800066e12;           //!< [m^3/s^2] Moon, DE430
inline constexpr double astronomical_unit = 149597870700.0; //!< [m] IAU 2012 Resolution B2 (ERFA_DAU)

// Geocentric Sun and Moon on N axes [m] straight from the series (no interpolation): the values the table's nodes
// are made of. t [s] since the epoch.
struct sun_moon_position {
    vec3 sun_N;  //!< [m] geocentric Sun, N axes
    vec3 moon_N; //!< [m] geocentric Moon, N axes
};
[[nodiscard]] sun_moon_position sun_moon_series(const epoch& e, const mat3& gcrs_to_n, double t) noexcept;

class sun_moon_ephemeris {
  public:
    static constexpr double segment_length = 43200.0;         //!< [s] L, length of one Chebyshev segment (12 h)
    static constexpr std::size_t degree = 7;                  //!< [-] polynomial degree of a segment
    static constexpr std::size_t n_coef = degree + 1;         //!< [-] coefficients per component and segment
    static constexpr std::size_t segment_stride = 6 * n_coef; //!< [-] doubles a segment: Sun x, y, z, Moon x, y, z

    // A table covering at least [t0, t1] [s] since the epoch (t0 <= t1; t0 may be 0 or negative). Throws
    // std::invalid_argument for t0 > t1 or a span over 200 years.
    sun_moon_ephemeris(const epoch& e, double t0, double t1);

    [[nodiscard]] vec3 sun(double t) const noexcept;  //!< [m] geocentric Sun on N at t [s] (interpolated)
    [[nodiscard]] vec3 moon(double t) const noexcept; //!< [m] geocentric Moon on N at t [s] (interpolated)

    [[nodiscard]] double t_begin() const noexcept { return static_cast<double>(k0_) * segment_length; }        //!< [s]
    [[nodiscard]] double t_end() const noexcept { return static_cast<double>(k0_ + n_seg_) * segment_length; } //!< [s]
    [[nodiscard]] const epoch& epoch_of() const noexcept { return epoch_; }

    // The table as the lane templates (kernels/src/forces/ephemeris_lanes.hpp) read it: segment i (0 <= i <
    // segment_count()) covers [(first_segment() + i) L, (first_segment() + i + 1) L], its coefficients at
    // coefficients() + i * segment_stride, component c (0..2 Sun, 3..5 Moon) at c * n_coef, Chebyshev order 0 first
    // (order 0 already halved: p(tau) = sum_k c_k T_k(tau), tau = 2 (t - k L) / L - 1).
    [[nodiscard]] long first_segment() const noexcept { return k0_; }
    [[nodiscard]] std::size_t segment_count() const noexcept { return n_seg_; }
    [[nodiscard]] const double* coefficients() const noexcept { return c_.data(); }

  private:
    epoch epoch_;
    long k0_ = 0;
    std::size_t n_seg_ = 0;
    std::vector<double> c_;
};

// Sun and Moon of 16 lanes at their own times through the simd::vd lane template (what the truth's 16-lane block
// calls), for tests: r_sun[j][l], r_moon[j][l] component j of lane l [m], N axes.
void sun_moon_lanes(const sun_moon_ephemeris& eph, const double (&t)[16], double (&r_sun)[3][16],
                    double (&r_moon)[3][16]) noexcept;

} // namespace relmc
