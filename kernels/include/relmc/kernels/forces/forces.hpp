// Force models of the numerical truth: inertial accelerations of a spacecraft, and the differential acceleration
// of a deputy relative to its chief computed without catastrophic cancellation.
//
// Frame N: Earth-centred inertial, equator = XY plane, +Z along the Earth's spin axis. Positions [m],
// accelerations [m/s^2], time [s] since the epoch of the study (the Moon's phase is given at t = 0).
//
// Models (each switchable in force_model):
//  - two-body:  a = -mu r / r^3;
//  - J2:        a = -3/2 J2 mu R_E^2 / r^5 [x (1 - 5 z^2/r^2), y (1 - 5 z^2/r^2), z (3 - 5 z^2/r^2)]
//               (gradient of the zonal potential -mu J2 R_E^2 / r^3 P2(z/r));
//  - Moon:      third body on the circular orbit of moon_model, a = mu_M [(r_M - r)/|r_M - r|^3 - r_M/|r_M|^3]
//               (direct minus indirect term: N is centred on the Earth, which the Moon accelerates too).
//
// Differential accelerations. For a deputy at r_D = r_C + rho the difference a(r_D) - a(r_C) is formed by exact
// algebraic rearrangements whose rounding error stays relative to |rho| (so that a 1 m separation keeps its digits
// next to a 7000 km radius; a direct difference would lose r / rho ~ 1e7 of the 1e16):
//  - two-body (Encke / Battin): with q = rho . (2 r_C + rho) / r_C^2 (so r_D^2 = r_C^2 (1 + q)),
//        a(r_D) - a(r_C) = -mu / r_D^3 (rho - F(q) r_C),  F(q) = (1+q)^{3/2} - 1 = q (3 + 3q + q^2) / (1 +
//        (1+q)^{3/2});
//  - J2: a_J2 = P(r) A(r) with P = -3/2 J2 mu R_E^2 / r^5 and A = [x (1 - 5w), y (1 - 5w), z (3 - 5w)], w = z^2/r^2;
//        Delta(P A) = Delta P A(r_D) + P(r_C) Delta A, with
//        Delta P = -P(r_D) G(q),  G(q) = (1+q)^{5/2} - 1 = q (5 + 10q + 10q^2 + 5q^3 + q^4) / (1 + (1+q)^{5/2}),
//        Delta w = (rho_z (2 z_C + rho_z) - w_C r_C^2 q) / r_D^2,
//        Delta A = [rho_x (1 - 5 w_D) - 5 x_C Delta w, rho_y (1 - 5 w_D) - 5 y_C Delta w, rho_z (3 - 5 w_D) - 5 z_C
//        Delta w];
//  - Moon: with s = r_M - r the direct term is mu_M s/|s|^3, the same function as two-body, so the Encke form applies
//        to s_D = s_C - rho; the indirect term cancels exactly. The chief's own third-body acceleration uses Battin's
//        form of the same identity, -mu_M / |s|^3 (r + F(q) r_M) with q = r . (r - 2 r_M) / r_M^2, which avoids the
//        cancellation between the direct and the indirect terms.
// Every quantity that is subtracted is itself O(|rho|) (q, rho, Delta w), so the result carries a relative error of
// a few ulp of the differential (tests/kernels/forces/test_forces.cpp checks 1 m .. 1000 km against a quad-precision
// difference).
//
// Batch forms take structure-of-arrays data (component-major, element (j, i) at j * n + i, see types.hpp) and are
// vectorized over lanes; each lane equals the scalar call to rounding.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/types.hpp"

#include <array>
#include <memory>

namespace relmc {

struct gravity_terms;     // gravity_field.hpp: a spherical-harmonic field truncated for evaluation
class sun_moon_ephemeris; // ephemerides.hpp: Sun and Moon positions on N axes from the epoch on
struct atmosphere_model;  // atmosphere.hpp: the density model of the drag force
struct srp_model;         // atmosphere.hpp: solar radiation pressure constants and shadow model

// Which forces act, and the parameters of those that have any. Two-body is on by default, the perturbations off.
// The first four members keep their order (aggregate initialization in tests and callers).
struct force_model {
    bool two_body = true;       //!< [-] central term -mu r / r^3
    bool j2 = false;            //!< [-] Earth oblateness (constants::j2)
    bool moon_circular = false; //!< [-] lunar third body on Hou's circular orbit (moon_params), direct minus indirect
    moon_model moon_params{};
    bool zonal = false;         //!< [-] zonal harmonics J2 .. Jn of a coefficient file (zonal_terms), inertial axes
    bool gravity_field = false; //!< [-] spherical harmonics to degree and order (field_terms), Earth-fixed axes
    bool drag = false;          //!< [-] atmospheric drag, co-rotating atmosphere (atmosphere), per-lane C_D A / m
    bool srp = false;           //!< [-] solar radiation pressure, cannonball with Earth shadow, per-lane C_R A / m
    bool sun = false;           //!< [-] solar third body from the ephemeris
    bool moon = false;          //!< [-] lunar third body from the ephemeris
    std::shared_ptr<const gravity_terms> zonal_terms; //!< the zonal force's truncation (order 0)
    std::shared_ptr<const gravity_terms> field_terms; //!< the gravity_field force's truncation
    std::shared_ptr<const atmosphere_model> atmosphere;
    std::shared_ptr<const srp_model> radiation;
    //! [-] Sun and Moon positions (sun, moon, and the Sun that drag's bulge and srp need); covers the run
    std::shared_ptr<const sun_moon_ephemeris> ephemeris;
    double earth_rotation_angle0 = 0.0; //!< [rad] Earth rotation angle at t = 0 (epoch.hpp), for gravity_field
    //! [m] with drag on: a chief or deputy below R_E + this altitude has re-entered (the truth stops it, status
    //! impact); without drag the limit is the surface, R_E
    double reentry_altitude = 100e3;
};

// The radius below which the truth stops a lane (truth.hpp, impact): R_E, or R_E + reentry_altitude under drag.
[[nodiscard]] inline double stop_radius(double r_e, const force_model& fm) noexcept
{
    return fm.drag ? r_e + fm.reentry_altitude : r_e;
}

// Per-lane inputs of the forces besides the positions: the velocities (drag depends on them) and each spacecraft's
// surface coefficients. Rows of a coefficient block: the chief's and the deputy's C_D A / m, then their C_R A / m.
inline constexpr std::size_t spacecraft_rows = 4;
struct spacecraft_pair {
    double cd_area_over_mass_chief = 0.0;  //!< [m^2/kg] C_D A / m of the chief (drag)
    double cd_area_over_mass_deputy = 0.0; //!< [m^2/kg] C_D A / m of the deputy
    double cr_area_over_mass_chief = 0.0;  //!< [m^2/kg] C_R A / m of the chief (solar radiation pressure)
    double cr_area_over_mass_deputy = 0.0; //!< [m^2/kg] C_R A / m of the deputy
};
// The pair as the rows of a coefficient block (spacecraft_rows, in the order above).
[[nodiscard]] inline std::array<double, spacecraft_rows> rows_of(const spacecraft_pair& sc) noexcept
{
    return {sc.cd_area_over_mass_chief, sc.cd_area_over_mass_deputy, sc.cr_area_over_mass_chief,
            sc.cr_area_over_mass_deputy};
}
// Whether the accelerations of fm depend on the velocities (drag) or on the spacecraft coefficients (drag, srp): the
// integrators give them these inputs only then.
[[nodiscard]] constexpr bool depends_on_velocity(const force_model& fm) noexcept
{
    return fm.drag;
}
[[nodiscard]] constexpr bool depends_on_spacecraft(const force_model& fm) noexcept
{
    return fm.drag || fm.srp;
}
// Whether fm needs the Sun's position (the sun force, srp's shadow and pressure, drag's diurnal bulge) or the Moon's
// ephemeris position: the ephemeris must then be set.
[[nodiscard]] bool needs_ephemeris(const force_model& fm) noexcept;

// A force model of the switches two-body, J2 and Hou's circular Moon (with its orbit m) alone.
[[nodiscard]] inline force_model classic_forces(bool two_body, bool j2, bool moon_circular,
                                                const moon_model& m = {}) noexcept
{
    force_model fm;
    fm.two_body = two_body;
    fm.j2 = j2;
    fm.moon_circular = moon_circular;
    fm.moon_params = m;
    return fm;
}

// Two-body plus J2: the forces of the J2 models' own frame (the LVLH frame rate they report their predictions in).
[[nodiscard]] inline force_model two_body_j2() noexcept
{
    force_model fm;
    fm.j2 = true;
    return fm;
}

// Angular rate of the Moon's circular orbit, Kepler's third law with mu_earth + mu_moon [rad/s].
[[nodiscard]] double moon_rate(const moon_model& m, double mu_earth) noexcept;
// Moon position in N at time t: phase + rate t along its orbit, the equatorial circle turned by the inclination
// about +X, i.e. R (cos u, sin u cos i, sin u sin i) with u = phase + rate t.
[[nodiscard]] vec3 moon_position(const moon_model& m, double mu_earth, double t) noexcept;

// Single-force accelerations of a body at r (N frame).
[[nodiscard]] vec3 accel_two_body(double mu, const vec3& r_N) noexcept;
[[nodiscard]] vec3 accel_j2(const constants& c, const vec3& r_N) noexcept;
// Third body of parameter mu_b at r_B: direct minus indirect term, Battin's form (no cancellation).
[[nodiscard]] vec3 accel_third_body(double mu_b, const vec3& r_B_N, const vec3& r_N) noexcept;

// Single-force differential accelerations a(r_C + rho) - a(r_C), forms of the header comment.
[[nodiscard]] vec3 daccel_two_body(double mu, const vec3& r_C_N, const vec3& rho_N) noexcept;
[[nodiscard]] vec3 daccel_j2(const constants& c, const vec3& r_C_N, const vec3& rho_N) noexcept;
[[nodiscard]] vec3 daccel_third_body(double mu_b, const vec3& r_B_N, const vec3& r_C_N, const vec3& rho_N) noexcept;

// Velocities and coefficients of one chief / deputy pair: what depends_on_velocity and depends_on_spacecraft forces
// read besides the positions (zero by default: leave them so only for forces that need neither).
struct pair_inputs {
    vec3 v_C_N = vec3::Zero();     //!< [m/s] chief inertial velocity
    vec3 rho_dot_N = vec3::Zero(); //!< [m/s] deputy minus chief inertial velocity
    spacecraft_pair spacecraft{};  //!< [m^2/kg] both spacecraft's coefficients
};

// Total acceleration of a body at r (velocity v, coefficients those of the chief in sc) under fm at time t.
[[nodiscard]] vec3 acceleration(const constants& c, const force_model& fm, double t, const vec3& r_N,
                                const vec3& v_N = vec3::Zero(), const spacecraft_pair& sc = {}) noexcept;

// The perturbing part of acceleration(): every force of fm but the central two-body term (zero for two-body
// alone). Its component normal to the orbit plane rolls the chief's LVLH frame (lvlh.hpp).
[[nodiscard]] vec3 perturbing_acceleration(const constants& c, const force_model& fm, double t, const vec3& r_N,
                                           const vec3& v_N = vec3::Zero(), const spacecraft_pair& sc = {}) noexcept;

struct chief_deputy_accel {
    vec3 a_C_N; //!< [m/s^2] chief's total acceleration
    vec3 da_N;  //!< [m/s^2] deputy's minus chief's total acceleration
};
// Chief acceleration and deputy-minus-chief differential acceleration at time t.
[[nodiscard]] chief_deputy_accel accelerations(const constants& c, const force_model& fm, double t, const vec3& r_C_N,
                                               const vec3& rho_N, const pair_inputs& in = {}) noexcept;

// Batch form of accelerations(): r_C, rho, v_C, rho_dot, a_C, da are 3 x n structure-of-arrays views (x, y, z rows),
// spacecraft a spacecraft_rows x n view (rows of spacecraft_pair's order), all lanes at the same time t. v_C and
// rho_dot are read only if depends_on_velocity(fm), spacecraft only if depends_on_spacecraft(fm) (empty views
// otherwise). Inputs and outputs must not overlap.
struct batch_inputs {
    soa_cview v_C_N{};
    soa_cview rho_dot_N{};
    soa_cview spacecraft{};
};
void accelerations_batch(const constants& c, const force_model& fm, double t, soa_cview r_C_N, soa_cview rho_N,
                         soa_view a_C_N, soa_view da_N, const batch_inputs& in = {}) noexcept;

// The fixed-width form for integrators that keep their lanes in blocks (truth_nystrom.hpp): force_block_lanes lanes,
// lane l at its own time t[l]; r_N rows 0..2 the chief's position r_C, rows 3..5 the relative position rho (each row
// one component over the lanes), a_N rows 0..2 the chief's acceleration, rows 3..5 the differential one; v_N (rows as
// r_N, velocities; read only if depends_on_velocity(fm), may be null otherwise) and spacecraft (spacecraft_rows rows;
// read only if depends_on_spacecraft(fm)). One 16-lane vector expression (vector_math.hpp), so a lane's bits depend
// on its own data only; equal to accelerations() to rounding.
inline constexpr std::size_t force_block_lanes = 16; //!< [-] lanes of accelerations_block
using force_block_rows = double[force_block_lanes];
void accelerations_block(const constants& c, const force_model& fm, const double (&t)[force_block_lanes],
                         const double (&r_N)[6][force_block_lanes], double (&a_N)[6][force_block_lanes],
                         const force_block_rows* v_N = nullptr, const force_block_rows* spacecraft = nullptr) noexcept;

} // namespace relmc
