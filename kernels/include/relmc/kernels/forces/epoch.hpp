// The epoch of a truth run: UTC text -> Julian dates in UTC, TT and UT1, the Earth rotation angle at the epoch and
// its rate, and the frozen rotation from the GCRS to the truth's inertial frame N.
//
// Frames (IERS Conventions 2010, chapter 5, the CIO-based transformation GCRS -> CIRS -> TIRS -> ITRS):
//  - N, the truth's inertial frame: the CIRS (Celestial Intermediate Reference System) AT THE EPOCH, frozen:
//        r_N = C(t_epoch) r_GCRS,  C = eraC2i06a (IAU 2006/2000A precession-nutation, GCRS -> CIRS),
//    so +Z is the CIP (the Earth's spin axis) at the epoch and XY its equator; X is the CIO at the epoch.
//  - F, Earth-fixed: r_F = R3(theta(t)) r_N with the Earth rotation angle
//        theta(t) = ERA(UT1 at the epoch) + earth_rotation_rate t,
//    t [s] elapsed since the epoch. ERA is linear in UT1 (IERS 2010 eq. 5.15: ERA = 2 pi (0.7790572732640 +
//    1.00273781191135448 D_UT1)), so this is exact for a UT1 clock; t counts SI (TT) seconds.
// What each simplification costs (sizes measured or derived in tests/kernels/forces/test_epoch.cpp where stated):
//  - N frozen: the true CIRS pole moves by precession-nutation, measured 0.06 arcsec over one day (15 LEO orbits)
//    from the epoch 2026-03-20 (tests/kernels/forces/test_epoch.cpp prints it; 1.5 arcsec over 30 days): a 3e-7 rad
//    tilt of the J2 axis, i.e. a ~3e-9 m/s^2 error in the J2 acceleration at LEO after a day, zero at the epoch.
//  - UT1 = UTC: |UT1 - UTC| < 0.9 s by definition of UTC, i.e. theta off by up to 6.6e-5 rad (13.5 arcsec, 420 m at
//    a 7000 km radius) in the Earth-fixed longitude: a phase error of the tesseral field and the atmosphere's bulge,
//    a few 1e-9 m/s^2 from C22 at LEO; the J2 and zonal terms and the co-rotation speed are unaffected.
//  - t in TT seconds for a UT1 clock: UT1 runs slow by the excess length of day (~1 ms/day), theta drifts ~7e-8 rad
//    a day (0.5 m at the equator): negligible next to UT1 = UTC.
//  - polar motion neglected (x_p, y_p < 0.5 arcsec, F's pole off the CIP by < 2.4e-6 rad, ~15 m at the surface):
//    ~1e-8 m/s^2 of mis-pointed J2 at LEO.
//  - TT is used for TDB in the ephemerides (|TDB - TT| < 1.7 ms: the Moon moves 2 m in that time).
// Leap seconds: ERFA's table (eraDat, in eraDtf2d and eraUtctai); ERFA 2.0.0 flags years after 2026 as "dubious"
// (no leap second announced yet), which parse_epoch_utc accepts.
#pragma once

#include "relmc/kernels/core/types.hpp"

#include <string>
#include <string_view>

namespace relmc {

// Angular rate of the Earth rotation angle: 2 pi 1.00273781191135448 rad per UT1 day (IERS 2010 eq. 5.15).
inline constexpr double earth_rotation_rate = 2.0 * 3.14159265358979323846 * 1.00273781191135448 / 86400.0; //!< [rad/s]

// An instant as UTC text and as two-part Julian dates (ERFA's convention: jd1 + jd2, jd1 the Julian date of the
// day's 0h, jd2 the fraction of the day; UTC as ERFA's quasi-JD, continuous through a leap second's day).
struct epoch {
    std::string utc_iso; //!< [-] "YYYY-MM-DDTHH:MM:SS.sssZ" (normalized, millisecond text of the parsed value)
    double utc1 = 0.0;   //!< [d] UTC Julian date, part 1
    double utc2 = 0.0;   //!< [d] UTC Julian date, part 2
    double tt1 = 0.0;    //!< [d] TT Julian date, part 1
    double tt2 = 0.0;    //!< [d] TT Julian date, part 2
    double ut11 = 0.0;   //!< [d] UT1 Julian date, part 1 (UT1 = UTC, see the header)
    double ut12 = 0.0;   //!< [d] UT1 Julian date, part 2
};

// Parses "YYYY-MM-DDTHH:MM:SS[.fff...][Z]" (also ' ' for 'T'; the time scale is UTC, the Z optional). Throws
// std::invalid_argument naming the bad part (the text, the field, the value) for malformed text, for a date or time
// ERFA's eraDtf2d rejects (month 13, February 30, hour 24, second 60 on a day without a leap second), and for years
// outside 1960..2100 (where UTC has no leap-second table, or eraEpv00 leaves its range).
[[nodiscard]] epoch parse_epoch_utc(std::string_view iso);

// Earth rotation angle at the epoch, t = 0, in [0, 2 pi) (eraEra00 of the UT1 dates) [rad].
[[nodiscard]] double earth_rotation_angle(const epoch& e) noexcept;

// theta(t) = earth_rotation_angle(e) + earth_rotation_rate t, not reduced to [0, 2 pi) [rad]; t [s] since the epoch.
[[nodiscard]] double earth_rotation_angle_at(const epoch& e, double t) noexcept;

// The frozen rotation N <- GCRS at the epoch: r_N = gcrs_to_n(e) r_GCRS (eraC2i06a at the epoch's TT) [-].
[[nodiscard]] mat3 gcrs_to_n(const epoch& e) noexcept;

// The rotation F <- N at t [s] since the epoch: R3(theta(t)), r_F = n_to_earth_fixed(e, t) r_N [-].
[[nodiscard]] mat3 n_to_earth_fixed(const epoch& e, double t) noexcept;

// The TT date of t [s] since the epoch as two parts (tt1 kept, tt2 + t / 86400) [d].
struct jd2 {
    double jd1; //!< [d] part 1
    double jd2; //!< [d] part 2
};
[[nodiscard]] jd2 tt_at(const epoch& e, double t) noexcept;

} // namespace relmc
