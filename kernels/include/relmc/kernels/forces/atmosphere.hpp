// Atmospheric density models for the truth's drag force (drag.hpp): exponential and Harris-Priester.
//
// Positions on N axes (the frozen CIRS of the epoch, epoch.hpp) [m], densities [kg/m^3].
//
// Altitude: above an oblate reference, h = |r| - R_ref (1 - f (z / |r|)^2), the radius of the ellipsoid (equatorial
// radius R_ref, flattening f) at the geocentric latitude to first order in f. Against the geodetic height (eraGc2gd,
// WGS-84) it is off by < 27 m from 100 to 1000 km at all latitudes (measured 26.4 m:
// tests/kernels/forces/test_atmosphere.cpp; O(f^2) radius term and the normal's tilt), i.e. < 0.06 % in density at a 50
// km scale height. f = 0 gives the sphere of radius R_ref, which is low by up to R_ref f = 21.4 km at the poles (+40 %
// density at 400 km, H = 58.5 km): the sphere costs that much on a polar orbit and nothing on an equatorial one. The
// ellipsoid is symmetric about Z, so h needs no Earth rotation: N's Z is the spin axis.
//
// Exponential (Vallado 2013 sec. 8.6.2, eq. 8-33; defaults from Table 8-4's 400 km band):
//     rho(h) = rho0 exp(-(h - h0) / H).
// Harris-Priester (Montenbruck & Gill 2000, "Satellite Orbits", sec. 3.5.2, eqs. 3.99-3.103), mean solar activity:
//     rho(h) = rho_m(h) + (rho_M(h) - rho_m(h)) cos^n(psi / 2),
//     rho_m(h) = rho_m(h_i) exp(-(h - h_i) / H_m,i), H_m,i = (h_i - h_i+1) / ln(rho_m(h_i+1) / rho_m(h_i)),
//     (the same for rho_M) on h_i <= h < h_i+1, with the antapex (minimum) and apex (maximum) densities of M&G's
//     Table 3.8 at 50 heights from 100 to 1000 km; cos^n(psi / 2) = ((1 + e_r . e_b) / 2)^(n/2), e_r = r / |r|, and
//     the bulge apex e_b the Sun's direction turned by the lag angle (30 deg) in right ascension, about N's Z:
//     e_b = (cos(a + lag) cos d, sin(a + lag) cos d, sin d) for the Sun at right ascension a, declination d. M&G's
//     exponent: n = 2 for low-inclination orbits, n = 6 for polar ones.
//     Outside 100..1000 km the end segments' scale heights are continued (M&G return zero there: continuing keeps
//     the density continuous; above 1000 km it is < 1.8e-14 kg/m^3 either way).
// The table's density is the mean-activity (F10.7 ~ 150) one, a model error of a factor ~2-10 against the actual
// thermosphere (M&G sec. 3.5.2): drag in relmc measures the sensitivity of relative motion to differential drag, not
// a prediction of a particular day's decay.
#pragma once

#include "relmc/kernels/core/types.hpp"

#include <cstddef>

namespace relmc {

enum class atmosphere_kind {
    exponential,     //!< one exponential, exponential_atmosphere
    harris_priester, //!< Montenbruck & Gill Table 3.8 with the diurnal bulge
};

struct exponential_atmosphere {
    double rho0 = 3.725e-12;        //!< [kg/m^3] density at h0 (Vallado 2013 Table 8-4, 400 km band)
    double h0 = 400.0e3;            //!< [m] reference altitude
    double scale_height = 58.515e3; //!< [m] H (Vallado 2013 Table 8-4, 400 km band)
};

struct harris_priester_atmosphere {
    double n = 2.0;                                     //!< [-] exponent of cos(psi / 2), 2 (low i) .. 6 (polar); 1..10
    double lag = 30.0 * 3.14159265358979323846 / 180.0; //!< [rad] lag of the bulge apex behind the Sun in RA
};

struct atmosphere_model {
    atmosphere_kind kind = atmosphere_kind::harris_priester;
    exponential_atmosphere exponential{};
    harris_priester_atmosphere harris_priester{};
    double r_ref = 6378137.0;                //!< [m] equatorial radius of the altitude reference (WGS-84)
    double flattening = 1.0 / 298.257223563; //!< [-] its flattening (WGS-84); 0 for a sphere of radius r_ref
};

// Montenbruck & Gill 2000 Table 3.8, mean solar activity (printed in g/km^3 = 1e-12 kg/m^3; values here in kg/m^3,
// transcription checked against two independent public transcriptions of the table), with the scale heights of
// each segment and the lookup from a 10 km altitude cell to its segment (every node height is a multiple of 10 km).
struct harris_priester_table {
    static constexpr std::size_t n_nodes = 50;
    static constexpr std::size_t n_cells = 90; //!< [-] 10 km cells from 100 to 1000 km
    double h[n_nodes];                         //!< [m] node altitudes
    double rho_min[n_nodes];                   //!< [kg/m^3] antapex density rho_m(h_i)
    double rho_max[n_nodes];                   //!< [kg/m^3] apex density rho_M(h_i)
    double inv_h_min[n_nodes - 1];             //!< [1/m] 1 / H_m,i of segment i = [h_i, h_i+1]
    double inv_h_max[n_nodes - 1];             //!< [1/m] 1 / H_M,i
    unsigned char cell_segment[n_cells];       //!< [-] segment of the cell [100 + 10 c, 110 + 10 c) km
};
[[nodiscard]] const harris_priester_table& harris_priester_mean() noexcept;

// Altitude above the reference of the header [m].
[[nodiscard]] double altitude(const atmosphere_model& m, const vec3& r_N) noexcept;

// Density at r [kg/m^3]; e_sun_N the Sun's unit vector (used by Harris-Priester only).
[[nodiscard]] double density(const atmosphere_model& m, const vec3& r_N, const vec3& e_sun_N) noexcept;

} // namespace relmc
