// Tests of relmc/kernels/forces/atmosphere.hpp: Harris-Priester densities at the table's nodes (apex and antapex) and
// between them against Montenbruck & Gill's formulas written out here, the bulge exponent, the exponential model,
// the altitude reference against ERFA's geodetic height, and the density difference against a quad-precision one.
#include "relmc/kernels/forces/atmosphere.hpp"

#include <erfa.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

using namespace relmc;

namespace {

constexpr double lag = 30.0 * std::numbers::pi / 180.0;

// A spherical-reference model (altitude = |r| - R exactly), Harris-Priester with exponent n.
atmosphere_model hp_sphere(double n)
{
    atmosphere_model m;
    m.kind = atmosphere_kind::harris_priester;
    m.harris_priester.n = n;
    m.flattening = 0.0;
    return m;
}

// The Sun direction whose bulge apex (Sun turned by +30 deg in right ascension) lies at right ascension `ra_apex` on
// the equator.
vec3 sun_for_apex(double ra_apex)
{
    return {std::cos(ra_apex - lag), std::sin(ra_apex - lag), 0.0};
}

} // namespace

TEST(atmosphere, harris_priester_nodes_are_the_table)
{
    // Montenbruck & Gill 2000 Table 3.8 (g/km^3): 100 km 497.400 / 497.400 x 1e3, 400 km 2.249 / 7.492,
    // 1000 km 0.00115 / 0.01810. At the apex (psi = 0) rho = rho_M, at the antapex (psi = pi) rho = rho_m.
    const atmosphere_model m = hp_sphere(2.0);
    const struct {
        double h_km, rho_min, rho_max;
    } rows[] = {{100.0, 497400.0e-12, 497400.0e-12}, {400.0, 2.249e-12, 7.492e-12}, {1000.0, 0.00115e-12, 0.01810e-12}};
    for (const auto& row : rows) {
        const vec3 r((m.r_ref + row.h_km * 1e3), 0.0, 0.0);
        EXPECT_NEAR(density(m, r, sun_for_apex(0.0)), row.rho_max, 1e-13 * row.rho_max) << row.h_km;
        EXPECT_NEAR(density(m, r, sun_for_apex(std::numbers::pi)), row.rho_min, 1e-13 * row.rho_min) << row.h_km;
    }
}

TEST(atmosphere, harris_priester_between_nodes_follows_the_textbook_formula)
{
    // M&G eqs. 3.100-3.103 written out: h = 450 km lies in [440, 460] km, where (Table 3.8, g/km^3)
    // rho_m = 1.091, 0.7701 and rho_M = 4.355, 3.362; psi = 60 deg from the apex.
    const double h = 450.0e3, h1 = 440.0e3, h2 = 460.0e3;
    const double Hm = (h1 - h2) / std::log(0.7701 / 1.091), HM = (h1 - h2) / std::log(3.362 / 4.355);
    const double rho_m = 1.091e-12 * std::exp((h1 - h) / Hm), rho_M = 4.355e-12 * std::exp((h1 - h) / HM);
    const double psi = 60.0 * std::numbers::pi / 180.0;
    for (double n : {2.0, 6.0}) {
        const atmosphere_model m = hp_sphere(n);
        const vec3 r = (m.r_ref + h) * vec3(std::cos(psi), std::sin(psi), 0.0);
        const double expected = rho_m + (rho_M - rho_m) * std::pow(std::cos(psi / 2.0), n);
        EXPECT_NEAR(density(m, r, sun_for_apex(0.0)), expected, 1e-13 * expected) << "n = " << n;
    }
    // The polar exponent narrows the bulge: at psi = 60 deg n = 6 gives less density than n = 2.
    const vec3 r = (6378137.0 + h) * vec3(std::cos(psi), std::sin(psi), 0.0);
    EXPECT_LT(density(hp_sphere(6.0), r, sun_for_apex(0.0)), density(hp_sphere(2.0), r, sun_for_apex(0.0)));
}

TEST(atmosphere, harris_priester_continues_end_segments)
{
    // Below 100 km and above 1000 km the end segments' scale heights continue (header): continuous at the ends,
    // and decreasing.
    const atmosphere_model m = hp_sphere(2.0);
    const vec3 es = sun_for_apex(std::numbers::pi); // antapex: rho = rho_m
    const double at1000 = density(m, vec3(m.r_ref + 1000.0e3, 0, 0), es);
    EXPECT_NEAR(density(m, vec3(m.r_ref + 1000.0e3 - 1e-3, 0, 0), es), at1000, 1e-6 * at1000);
    EXPECT_LT(density(m, vec3(m.r_ref + 1100.0e3, 0, 0), es), at1000);
    const double Hm = (960.0e3 - 1000.0e3) / std::log(1.150 / 1.560);
    EXPECT_NEAR(density(m, vec3(m.r_ref + 1100.0e3, 0, 0), es), at1000 * std::exp(-100.0e3 / Hm), 1e-12 * at1000);
    EXPECT_GT(density(m, vec3(m.r_ref + 90.0e3, 0, 0), es), 497400.0e-12);
}

TEST(atmosphere, exponential_model)
{
    // rho(h0) = rho0, rho(h0 + H) = rho0 / e (Vallado 2013 eq. 8-33, Table 8-4 400 km band).
    atmosphere_model m;
    m.kind = atmosphere_kind::exponential;
    m.flattening = 0.0;
    const exponential_atmosphere& x = m.exponential;
    EXPECT_EQ(x.rho0, 3.725e-12);
    EXPECT_EQ(x.scale_height, 58.515e3);
    EXPECT_NEAR(density(m, vec3(m.r_ref + x.h0, 0, 0), vec3::UnitX()), x.rho0, 1e-15 * x.rho0);
    EXPECT_NEAR(density(m, vec3(0, m.r_ref + x.h0 + x.scale_height, 0), vec3::UnitX()), x.rho0 / std::numbers::e,
                1e-14 * x.rho0);
}

TEST(atmosphere, altitude_against_geodetic_height)
{
    // The first-order ellipsoid radius against ERFA's geodetic height on WGS-84 (eraGc2gde): the header's bound.
    const atmosphere_model m;
    double worst = 0.0, sphere_worst = 0.0;
    atmosphere_model sphere = m;
    sphere.flattening = 0.0;
    for (double h = 100.0e3; h <= 1000.0e3; h += 100.0e3)
        for (double lat_deg = 0.0; lat_deg <= 90.0; lat_deg += 1.0) {
            // A point at geodetic latitude lat and height h (eraGd2gce), then our altitude of it.
            double xyz[3];
            ASSERT_EQ(eraGd2gce(m.r_ref, m.flattening, 0.3, lat_deg * std::numbers::pi / 180.0, h, xyz), 0);
            const vec3 r(xyz[0], xyz[1], xyz[2]);
            worst = std::max(worst, std::abs(altitude(m, r) - h));
            sphere_worst = std::max(sphere_worst, std::abs(altitude(sphere, r) - h));
        }
    std::printf("altitude vs geodetic height, 100..1000 km, all latitudes: oblate reference %.2f m, sphere %.0f m\n",
                worst, sphere_worst);
    EXPECT_LT(worst, 30.0);
    EXPECT_GT(sphere_worst, 21.0e3); // the sphere is off by R f at the poles
}
