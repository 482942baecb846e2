// Tests of relmc/kernels/forces/epoch.hpp: parsing UTC text (accepted forms, leap seconds, errors naming the bad part),
// the Earth rotation angle against ERFA's own test value and the IERS 2010 definition, the Earth-fixed rotation against
// ERFA's full GCRS -> ITRS matrix, and the size of what the frozen CIRS neglects (printed, bounded).
#include "relmc/kernels/forces/epoch.hpp"

#include <erfa.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

using namespace relmc;

namespace {

// The message of the std::invalid_argument that parse_epoch_utc throws for `text` ("" if none).
std::string error_of(const std::string& text)
{
    try {
        (void)parse_epoch_utc(text);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

double jd(double a, double b)
{
    return a + b;
}

} // namespace

TEST(epoch, accepts_the_three_forms_and_normalizes_the_text)
{
    // 2026-03-20 12:00 UTC is JD 2451545.0 + 9575 (J2000.0 is 2000-01-01 12:00; 26 years with 7 leap days, then 78
    // days to March 20).
    const epoch a = parse_epoch_utc("2026-03-20T12:00:00Z");
    EXPECT_EQ(a.utc_iso, "2026-03-20T12:00:00.000Z");
    EXPECT_DOUBLE_EQ(jd(a.utc1, a.utc2), 2461120.0);
    const epoch b = parse_epoch_utc("2026-03-20T12:00:00.250");
    EXPECT_EQ(b.utc_iso, "2026-03-20T12:00:00.250Z");
    EXPECT_NEAR((jd(b.utc1, b.utc2) - 2461120.0) * 86400.0, 0.25, 1e-5);
    const epoch c = parse_epoch_utc("2026-03-20 12:00:00");
    EXPECT_EQ(c.utc_iso, a.utc_iso);
    // TT - UTC = 32.184 s + (TAI - UTC = 37 s since 2017-01-01, IERS Bulletin C).
    EXPECT_NEAR(((a.tt1 - a.utc1) + (a.tt2 - a.utc2)) * 86400.0, 69.184, 1e-5);
    // After 2026 ERFA 2.0.0 calls the year "dubious" (no leap second announced yet): accepted, 37 s kept.
    const epoch late = parse_epoch_utc("2030-06-01T00:00:00");
    EXPECT_NEAR(((late.tt1 - late.utc1) + (late.tt2 - late.utc2)) * 86400.0, 69.184, 1e-5);
    // UT1 = UTC (header).
    EXPECT_EQ(a.ut11, a.utc1);
    EXPECT_EQ(a.ut12, a.utc2);
}

TEST(epoch, leap_second_is_handled_by_erfa)
{
    // 2016-12-31 had a leap second (TAI - UTC 36 -> 37 s): 23:59:60 exists and TT runs on through it.
    const epoch ls = parse_epoch_utc("2016-12-31T23:59:60");
    const epoch before = parse_epoch_utc("2016-12-31T23:59:59");
    const epoch after = parse_epoch_utc("2017-01-01T00:00:00");
    EXPECT_EQ(ls.utc_iso, "2016-12-31T23:59:60.000Z");
    const auto tt = [](const epoch& e) { return (e.tt1 - 2457754.5) + e.tt2; };
    EXPECT_NEAR((tt(ls) - tt(before)) * 86400.0, 1.0, 1e-5);
    EXPECT_NEAR((tt(after) - tt(ls)) * 86400.0, 1.0, 1e-5);
    // No leap second at the end of 2025-12-31.
    EXPECT_NE(error_of("2025-12-31T23:59:60").find("past the end of this UTC day"), std::string::npos);
}

TEST(epoch, errors_name_the_bad_part)
{
    const struct {
        const char* text;
        const char* expected;
    } cases[] = {
        {"2026-13-01T00:00:00", "bad month 13"},
        {"2026-02-30T00:00:00", "bad day 30 for month 2 of 2026"},
        {"2026-03-20T24:00:00", "bad hour 24"},
        {"2026-03-20T12:60:00", "bad minute 60"},
        {"2026-03-20T12:00:61", "past the end of this UTC day"},
        {"2026-3-20T12:00:00", "bad month '3-'"},
        {"2026-03-20X12:00:00", "'T' or ' ' between date and time"},
        {"2026-03-20T12:00", "expected ':' after the minute"},
        {"2026-03-20T12:00:00.", "no digits after the decimal point"},
        {"2026-03-20T12:00:00+01:00", "unexpected text '+01:00'"},
        {"1950-01-01T00:00:00", "year 1950 outside 1960..2100"},
        {"", "text ends before the year"},
    };
    for (const auto& c : cases) {
        const std::string msg = error_of(c.text);
        EXPECT_NE(msg.find(c.expected), std::string::npos) << c.text << " -> '" << msg << "'";
        EXPECT_NE(msg.find(std::string("\"") + c.text + "\""), std::string::npos) << "message quotes the input";
    }
}

TEST(epoch, earth_rotation_angle_matches_erfa_test_and_iers_definition)
{
    // ERFA's t_erfa_c.c, t_era00: eraEra00(2400000.5, 54388.0) = 0.4022837240028158102 (tolerance 1e-12).
    // MJD 54388.0 is 2007-10-15 0h; with UT1 = UTC the parsed epoch is that UT1 date.
    const epoch e = parse_epoch_utc("2007-10-15T00:00:00Z");
    ASSERT_DOUBLE_EQ(jd(e.ut11, e.ut12) - 2400000.5, 54388.0);
    EXPECT_NEAR(earth_rotation_angle(e), 0.4022837240028158102, 1e-12);
    // IERS Conventions 2010 eq. 5.15 at J2000.0 UT1: ERA = 2 pi 0.7790572732640.
    const epoch j2000 = parse_epoch_utc("2000-01-01T12:00:00");
    EXPECT_NEAR(earth_rotation_angle(j2000), 2.0 * std::numbers::pi * 0.7790572732640, 1e-12);
    // The rate: 2 pi 1.00273781191135448 / 86400 = 7.292115146706979e-5 rad/s (the IERS nominal 7.292115e-5).
    EXPECT_NEAR(earth_rotation_rate, 7.292115146706979e-5, 1e-19);
    // Linear in UT1: eraEra00 one day and 0.3 day later equals the rate times the elapsed time (mod 2 pi).
    for (double days : {0.3, 1.0, 10.0}) {
        const double direct = eraEra00(e.ut11, e.ut12 + days);
        const double lin = std::remainder(earth_rotation_angle_at(e, days * 86400.0) - direct, 2.0 * std::numbers::pi);
        EXPECT_NEAR(lin, 0.0, 1e-11) << days << " days";
    }
}

TEST(epoch, earth_fixed_rotation_matches_erfa_gcrs_to_itrs_without_polar_motion)
{
    // F <- GCRS = R3(ERA) C(epoch) at t = 0 equals ERFA's eraC2t06a with x_p = y_p = 0 (which keeps only the TIO
    // locator s' ~ 1e-11 rad of polar motion's matrix).
    const epoch e = parse_epoch_utc("2026-03-20T12:00:00Z");
    double m[3][3];
    eraC2t06a(e.tt1, e.tt2, e.ut11, e.ut12, 0.0, 0.0, m);
    const mat3 ours = n_to_earth_fixed(e, 0.0) * gcrs_to_n(e);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(ours(i, j), m[i][j], 1e-10) << i << "," << j;
}

TEST(epoch, frozen_cirs_drift_is_small_over_a_day)
{
    // The angle by which the true CIRS turns away from the frozen one (N) after one day and after 30 days; the header
    // quotes these figures.
    const epoch e = parse_epoch_utc("2026-03-20T12:00:00Z");
    const auto angle_after = [&](double days) {
        double c0[3][3], c1[3][3];
        eraC2i06a(e.tt1, e.tt2, c0);
        eraC2i06a(e.tt1, e.tt2 + days, c1);
        mat3 a, b;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                a(i, j) = c0[i][j];
                b(i, j) = c1[i][j];
            }
        const mat3 d = b * a.transpose();
        return std::acos(std::min(1.0, 0.5 * (d.trace() - 1.0))) / (std::numbers::pi / 180.0 / 3600.0);
    };
    const double day = angle_after(1.0), month = angle_after(30.0);
    std::printf("frozen CIRS: true CIRS turned by %.3f arcsec after 1 day, %.3f arcsec after 30 days\n", day, month);
    EXPECT_LT(day, 0.2);
    EXPECT_LT(month, 5.0);
}
