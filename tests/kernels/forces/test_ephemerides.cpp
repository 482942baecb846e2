// Tests of relmc/kernels/forces/ephemerides.hpp: the series wiring against ERFA's own test values (sign, units, date
// split), the Sun and Moon against Meeus's published worked examples, the Chebyshev table against direct series
// calls over 30 days (maximum error printed), the table's independence of its span (bit-identical nodes), the clamp,
// and the 16-lane path against the scalar call.
#include "relmc/kernels/forces/ephemerides.hpp"

#include <erfa.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>

using namespace relmc;

namespace {

constexpr double au = 149597870700.0;
constexpr double arcsec = std::numbers::pi / 180.0 / 3600.0;

// An epoch holding only a TT date (all sun_moon_series reads), for the reference dates of ERFA and Meeus.
epoch tt_epoch(double tt1, double tt2)
{
    epoch e;
    e.tt1 = tt1;
    e.tt2 = tt2;
    return e;
}

// Ecliptic longitude, latitude [rad] and distance [m] on the mean ecliptic and equinox of date (eraEcm06, IAU 2006)
// of a vector given on N.
struct ecliptic {
    double lon, lat, dist;
};
ecliptic to_ecliptic_of_date(const epoch& e, const vec3& r_N)
{
    const vec3 g = gcrs_to_n(e).transpose() * r_N;
    double m[3][3];
    eraEcm06(e.tt1, e.tt2, m);
    vec3 q;
    for (int i = 0; i < 3; ++i) q[i] = m[i][0] * g[0] + m[i][1] * g[1] + m[i][2] * g[2];
    double lon = std::atan2(q.y(), q.x());
    if (lon < 0) lon += 2.0 * std::numbers::pi;
    return {lon, std::atan2(q.z(), std::hypot(q.x(), q.y())), q.norm()};
}

} // namespace

TEST(ephemerides, series_reproduce_erfa_test_values)
{
    // ERFA t_erfa_c.c, t_epv00: eraEpv00(2400000.5, 53411.52501161) heliocentric Earth position [au] (tolerance
    // 1e-14 au); the Sun is its negative. t_moon98: eraMoon98(2400000.5, 43999.9) [au] (tolerance 1e-11 au).
    // With the identity for GCRS -> N, the series' output in metres must be these times the au.
    const mat3 I = mat3::Identity();
    const sun_moon_position p = sun_moon_series(tt_epoch(2400000.5, 53411.52501161), I, 0.0);
    const vec3 sun_ref = -au * vec3(-0.7757238809297706813, 0.5598052241363340596, 0.2426998466481686993);
    EXPECT_LT((p.sun_N - sun_ref).norm(), 1e-14 * au);
    // The same date as epoch + t: the TT date's second part holds ~1e-11 d (0.6 us) near 5e4 d, in which the Sun
    // moves 2 cm relative to the Earth (30 km/s): tolerance 5 cm.
    const sun_moon_position q = sun_moon_series(tt_epoch(2400000.5, 53411.0), I, 0.52501161 * 86400.0);
    EXPECT_LT((q.sun_N - sun_ref).norm(), 5e-2);
    const sun_moon_position m = sun_moon_series(tt_epoch(2400000.5, 43999.9), I, 0.0);
    const vec3 moon_ref = au * vec3(-0.2601295959971044180e-2, 0.6139750944302742189e-3, 0.2640794528229828909e-3);
    EXPECT_LT((m.moon_N - moon_ref).norm(), 1e-11 * au);
}

TEST(ephemerides, sun_and_moon_match_meeus_worked_examples)
{
    // Meeus, Astronomical Algorithms (2nd ed. 1998), example 25.b: the Sun on 1992 October 13.0 TD (JD 2448908.5),
    // geometric longitude from VSOP87 199.907372 deg, latitude +0.644 arcsec, mean ecliptic and equinox of date. The
    // book's distance, 0.99760775 au, comes from its truncated tables; the complete VSOP87 gives 0.99760853 au (117 km
    // more; as quoted by public reimplementations of the example). eraEpv00 is a simplified VSOP2000: tolerance
    // 5 arcsec and 15 km against the complete value (eraEpv00's own error is up to 11.2 km).
    const epoch es = tt_epoch(2448908.5, 0.0);
    const ecliptic s = to_ecliptic_of_date(es, sun_moon_series(es, gcrs_to_n(es), 0.0).sun_N);
    std::printf("Sun vs Meeus 25.b: dlon %.3f arcsec, dlat %.3f arcsec, dr %.1f km (complete VSOP87)\n",
                (s.lon - 199.907372 * std::numbers::pi / 180.0) / arcsec, (s.lat - 0.644 * arcsec) / arcsec,
                (s.dist - 0.99760853 * au) / 1e3);
    EXPECT_NEAR(s.lon, 199.907372 * std::numbers::pi / 180.0, 5.0 * arcsec);
    EXPECT_NEAR(s.lat, 0.644 * arcsec, 5.0 * arcsec);
    EXPECT_NEAR(s.dist, 0.99760853 * au, 15.0e3);
    // Meeus example 47.a: the Moon on 1992 April 12.0 TD (JD 2448724.5), geometric longitude 133.162655 deg,
    // latitude -3.229126 deg, distance 368409.7 km, mean equinox of date. eraMoon98 is Meeus's chapter 47 without the
    // light-time correction of the mean longitude (~0.7 arcsec): tolerance 5 arcsec, 1 km.
    const epoch em = tt_epoch(2448724.5, 0.0);
    const ecliptic l = to_ecliptic_of_date(em, sun_moon_series(em, gcrs_to_n(em), 0.0).moon_N);
    std::printf("Moon vs Meeus 47.a: dlon %.3f arcsec, dlat %.3f arcsec, dr %.3f km\n",
                (l.lon - 133.162655 * std::numbers::pi / 180.0) / arcsec,
                (l.lat + 3.229126 * std::numbers::pi / 180.0) / arcsec, (l.dist - 368409.7e3) / 1e3);
    EXPECT_NEAR(l.lon, 133.162655 * std::numbers::pi / 180.0, 5.0 * arcsec);
    EXPECT_NEAR(l.lat, -3.229126 * std::numbers::pi / 180.0, 5.0 * arcsec);
    EXPECT_NEAR(l.dist, 368409.7e3, 1.0e3);
}

TEST(ephemerides, table_matches_direct_series_over_30_days)
{
    const epoch e = parse_epoch_utc("2026-03-20T12:00:00Z");
    const double span = 30.0 * 86400.0;
    const sun_moon_ephemeris eph(e, 0.0, span);
    const mat3 c = gcrs_to_n(e);
    std::mt19937_64 rng(20261223);
    std::uniform_real_distribution<double> ut(0.0, span);
    double worst_sun = 0.0, worst_moon = 0.0;
    for (int k = 0; k < 4000; ++k) {
        // Random times, plus segment ends and midpoints (the interpolant's largest errors sit near the ends).
        const double t = k < 3000 ? ut(rng) : (k - 3000) * 0.5 * sun_moon_ephemeris::segment_length;
        if (t > span) continue;
        const sun_moon_position p = sun_moon_series(e, c, t);
        worst_sun = std::max(worst_sun, (eph.sun(t) - p.sun_N).norm());
        worst_moon = std::max(worst_moon, (eph.moon(t) - p.moon_N).norm());
    }
    // The truncation of the series: the largest last coefficient over the segments bounds what degree 7 leaves out.
    double last_sun = 0.0, last_moon = 0.0;
    for (std::size_t i = 0; i < eph.segment_count(); ++i)
        for (std::size_t cmp = 0; cmp < 6; ++cmp) {
            const double v =
                std::abs(eph.coefficients()[i * sun_moon_ephemeris::segment_stride + cmp * sun_moon_ephemeris::n_coef +
                                            sun_moon_ephemeris::degree]);
            (cmp < 3 ? last_sun : last_moon) = std::max(cmp < 3 ? last_sun : last_moon, v);
        }
    std::printf("table vs direct ERFA over 30 days: Sun max %.3g m, Moon max %.3g m (series accuracy: km); "
                "largest degree-%zu coefficient: Sun %.2g m, Moon %.2g m\n",
                worst_sun, worst_moon, sun_moon_ephemeris::degree, last_sun, last_moon);
    // Far below the series' own accuracy (eraMoon98 6.1 km RMS, eraEpv00 3.7 km RMS). What is left is the series'
    // evaluation noise, not truncation: eraEpv00's positions scatter by a few mm from one call to the next (its
    // second differences at a 60 s step jitter by 4 mm, ~60 ulp of 1 au), eraMoon98's by < 1 mm; lowering the degree
    // from 9 to 5 left both maxima unchanged (measured). Tolerances: 3 cm (Sun), 3 mm (Moon).
    EXPECT_LT(worst_sun, 3e-2);
    EXPECT_LT(worst_moon, 3e-3);
}

TEST(ephemerides, node_values_do_not_depend_on_the_span)
{
    // Segments are anchored at t = 0: a table for [10 d, 12 d] and one for [-1 d, 30 d] give the same bits.
    const epoch e = parse_epoch_utc("2026-03-20T12:00:00Z");
    const sun_moon_ephemeris big(e, -86400.0, 30.0 * 86400.0), small(e, 10.0 * 86400.0, 12.0 * 86400.0);
    EXPECT_LE(big.t_begin(), -86400.0);
    EXPECT_LE(small.t_begin(), 10.0 * 86400.0);
    EXPECT_GE(small.t_end(), 12.0 * 86400.0);
    for (double t = 10.0 * 86400.0; t <= 12.0 * 86400.0; t += 1234.5) {
        const vec3 a = big.moon(t), b = small.moon(t), c = big.sun(t), d = small.sun(t);
        EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * 3), 0) << t;
        EXPECT_EQ(std::memcmp(c.data(), d.data(), sizeof(double) * 3), 0) << t;
    }
    EXPECT_THROW(sun_moon_ephemeris(e, 10.0, 5.0), std::invalid_argument);
}

TEST(ephemerides, outside_the_span_is_clamped)
{
    const epoch e = parse_epoch_utc("2026-03-20T12:00:00Z");
    const sun_moon_ephemeris eph(e, 0.0, 86400.0);
    EXPECT_EQ(eph.moon(-5000.0), eph.moon(eph.t_begin()));
    EXPECT_EQ(eph.moon(1e9), eph.moon(eph.t_end()));
    EXPECT_EQ(eph.sun(1e9), eph.sun(eph.t_end()));
}

TEST(ephemerides, lanes_equal_scalar_calls)
{
    const epoch e = parse_epoch_utc("2026-03-20T12:00:00Z");
    const sun_moon_ephemeris eph(e, 0.0, 5.0 * 86400.0);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> ut(0.0, 5.0 * 86400.0);
    double t[16];
    double rs[3][16], rm[3][16];
    // Case 1: lanes in different segments (gather path), one lane outside the table (clamped).
    for (double& x : t) x = ut(rng);
    t[15] = 1e8;
    sun_moon_lanes(eph, t, rs, rm);
    for (int l = 0; l < 16; ++l) {
        const vec3 s = eph.sun(t[l]), m = eph.moon(t[l]);
        for (int j = 0; j < 3; ++j) {
            EXPECT_NEAR(rs[j][l], s[j], 1e-15 * s.norm()) << "lane " << l;
            EXPECT_NEAR(rm[j][l], m[j], 1e-15 * m.norm()) << "lane " << l;
        }
    }
    // Case 2: a lane's bits are its own: all lanes in one segment (broadcast path) versus the same lane 0 among
    // lanes of other segments (gather path).
    double t1[16], t2[16], rs1[3][16], rm1[3][16], rs2[3][16], rm2[3][16];
    for (int l = 0; l < 16; ++l) {
        t1[l] = 7200.0 + 10.0 * l;
        t2[l] = l == 0 ? t1[0] : 86400.0 * 0.3 * l;
    }
    sun_moon_lanes(eph, t1, rs1, rm1);
    sun_moon_lanes(eph, t2, rs2, rm2);
    for (int j = 0; j < 3; ++j) {
        EXPECT_EQ(rs1[j][0], rs2[j][0]);
        EXPECT_EQ(rm1[j][0], rm2[j][0]);
    }
    // Cost per lane (printed for the report): one segment for all lanes, and lanes spread over several segments.
    const int reps = 20000;
    double sink = 0.0;
    for (double* tt : {t1, t2}) {
        const auto c0 = std::chrono::steady_clock::now();
        for (int k = 0; k < reps; ++k) {
            tt[1 + k % 15] += 1e-6;
            sun_moon_lanes(eph, *reinterpret_cast<const double(*)[16]>(tt), rs1, rm1);
            sink += rm1[0][5];
        }
        const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - c0).count();
        std::printf("Sun + Moon lanes (%s): %.1f ns per lane\n", tt == t1 ? "one segment" : "several segments",
                    ns / (16.0 * reps));
    }
    EXPECT_TRUE(std::isfinite(sink));
}
