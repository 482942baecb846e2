// Spherical-harmonic gravity field of the central body for the numerical truth: the coefficient set read from a text
// file (parse_gravity_field), a truncation to degree N and order M prepared for evaluation (make_gravity_terms), and
// the perturbing acceleration of the degrees 2..N on a body and on a deputy relative to its chief.
//
// Frame F: Earth-fixed (the frame of the coefficients), origin at the geocentre. Positions [m], accelerations
// [m/s^2]. The terms EXCLUDE degrees 0 and 1: the central term -mu r / r^3 is the separate two-body force, with the
// study's mu; the field terms use the FILE's mu and r_ref (for GGM03S the same GM as EGM2008, 3.986004415e14).
//
// Potential (Montenbruck & Gill 2000, Satellite Orbits, sec. 3.2.1 and 3.2.3 for the normalization):
//     U = GM/r sum_{n=2..N} sum_{m=0..min(n,M)} (R/r)^n Pbar_nm(sin phi) (Cbar_nm cos m lam + Sbar_nm sin m lam),
// Pbar_nm = N_nm P_nm, P_nm without the Condon-Shortley phase, N_nm = sqrt((2 - delta_m0) (2n+1) (n-m)! / (n+m)!), so
// that Cbar = C / N_nm; J_n = -sqrt(2n+1) Cbar_n0. The acceleration is a = grad U.
//
// Evaluation: Cunningham's Cartesian functions (Montenbruck & Gill sec. 3.2.4-3.2.5), fully normalized,
//     Vbar_nm + i Wbar_nm = N_nm (R/r)^{n+1} P_nm(sin phi) (cos m lambda + i sin m lambda)
//     (= N_nm (V_nm + i W_nm) of M&G sec. 3.2.4),
// with X = x R/r^2, Y = y R/r^2, Z = z R/r^2, Q = R^2/r^2 (all bounded by 1 for r >= R):
//     Vbar_00 = R/r,  Wbar_00 = 0,
//     sectoral (M&G sec. 3.2.4's recursion times N_mm / N_{m-1,m-1}):
//         Vbar_mm = s_m (X Vbar_{m-1,m-1} - Y Wbar_{m-1,m-1}),  Wbar_mm = s_m (X Wbar_{m-1,m-1} + Y Vbar_{m-1,m-1}),
//         s_1 = sqrt(3), s_m = sqrt((2m+1) / (2m)) for m >= 2;
//     along a column (M&G's recursion times the ratios of N: the fully normalized forward column recursion of
//     Holmes & Featherstone 2002, J. Geodesy 76, 279-299):
//         Vbar_nm = alpha_nm Z Vbar_{n-1,m} - beta_nm Q Vbar_{n-2,m}  (the same for Wbar),
//         alpha_nm = sqrt((2n-1)(2n+1) / ((n-m)(n+m))),
//         beta_nm  = sqrt((2n+1)(n+m-1)(n-m-1) / ((2n-3)(n+m)(n-m)))   (beta_{m+1,m} multiplies Vbar_{m-1,m} = 0).
// Every Vbar, Wbar is (R/r)^{n+1} times a fully normalized Legendre function times cos / sin, O(sqrt(2n+1)), so no
// scaling is needed for N <= 180 at r >= R_E (Vbar_mm ~ (cos phi)^m may underflow to zero near the poles, where its
// true value is below 1e-300 too). Acceleration (M&G sec. 3.2.5), with the unnormalized factors turned into ratios of
// N (coefficient (n, m) meets Vbar_{n+1,j}, j = m-1, m, m+1):
//     a_x = GM/R^2 sum [ -a_nm (Cbar_nm Vbar_{n+1,m+1} + Sbar_nm Wbar_{n+1,m+1})
//                        + b_nm (Cbar_nm Vbar_{n+1,m-1} + Sbar_nm Wbar_{n+1,m-1}) ],
//     a_y = GM/R^2 sum [ -a_nm (Cbar_nm Wbar_{n+1,m+1} - Sbar_nm Vbar_{n+1,m+1})
//                        + b_nm (-Cbar_nm Wbar_{n+1,m-1} + Sbar_nm Vbar_{n+1,m-1}) ],
//     a_z = GM/R^2 sum [ -c_nm (Cbar_nm Vbar_{n+1,m} + Sbar_nm Wbar_{n+1,m}) ],
//     a_n0 = sqrt((n+1)(n+2)(2n+1) / (2 (2n+3))),      a_nm = 1/2 sqrt((n+m+1)(n+m+2)(2n+1) / (2n+3))  (m >= 1),
//     b_n1 = sqrt((n+1) n (2n+1) / (2 (2n+3))),         b_nm = 1/2 sqrt((n-m+2)(n-m+1)(2n+1) / (2n+3))  (m >= 2),
//     c_nm = sqrt((n+m+1)(n-m+1)(2n+1) / (2n+3)).
// make_gravity_terms folds GM/R^2, a, b, c and the coefficients into six numbers per (n+1, j) (gravity_term_row), so
// the kernel sums a_x += p0 Vbar + p1 Wbar, a_y += p2 Vbar + p3 Wbar, a_z += p4 Vbar + p5 Wbar in recursion order.
//
// Differential acceleration a(r_C + rho) - a(r_C) without cancellation: the recursion runs on pairs (value at the
// chief, difference deputy - chief). Each step is bilinear, so Delta(u v) = Delta u v_D + u_C Delta v with
// v_D = v_C + Delta v; the inputs' differences are formed from O(rho) terms only, with d = rho . (2 r_C + rho)
// (= r_D^2 - r_C^2):
//     Delta X = R (rho_x r_C^2 - x_C d) / (r_C^2 r_D^2)   (Y, Z alike),   Delta Q = -R^2 d / (r_C^2 r_D^2),
//     Delta Vbar_00 = -R d / (r_C r_D (r_C + r_D)),
// and the sums are linear: Delta a = the same sums over Delta Vbar, Delta Wbar. No quantity that is subtracted is
// larger than O(rho) times the gradient, so the differential's rounding error stays relative to itself (measured in
// tests/kernels/forces/test_gravity_field.cpp; docs/gravity-fields.md lists the figures). A direct difference a(r_D) -
// a(r_C) would lose r / rho ~ 1e7 of the 1e16.
//
// Zonal fast path (M = 0): only Vbar_n0 and Vbar_n1 = X T_n, Wbar_n1 = Y T_n are needed, where T_1 = sqrt(3) Vbar_00
// and T_n follows the column recursion of m = 1; so a_x = X S, a_y = Y S with S = GM/R^2 sum -a_n0 Cbar_n0 T_{n+1},
// a_z = GM/R^2 sum -c_n0 Cbar_n0 Vbar_{n+1,0}: two columns, no S_nm, no sectoral recursion. It is axisymmetric, so it
// may be evaluated on any axes whose Z is the spin axis (the zonal force on inertial axes).
//
// File format (docs/gravity-fields.md; produced mechanically from the published files by
// scripts/convert_gravity_field.py): UTF-8/ASCII text, one record a line, tokens separated by blanks or tabs; blank
// lines and lines whose first non-blank character is '#' are comments (provenance). First the header, one keyword and
// one value a line, each keyword at most once, in any order:
//     name <token>                      required, e.g. GGM03S
//     mu_m3ps2 <number>                 required, > 0, the field's GM [m^3/s^2]
//     r_ref_m <number>                  required, > 0, the reference radius R [m]
//     max_degree <integer>              required, 2 <= N <= max_file_degree
//     normalization fully_normalized    required; the only normalization accepted
//     tide_system <token>               optional (e.g. zero_tide, tide_free); "unknown" when absent
// then the coefficient lines, which start at the first line whose first token is not a keyword:
//     n m Cbar_nm Sbar_nm [further columns, e.g. sigmas, ignored]
// sorted by n, then m (0 <= m <= n <= max_degree, each (n, m) once), every (n, m) with 2 <= n <= max_degree present;
// lines with n = 0 or 1 are optional and not used (the terms exclude them); Sbar_n0 must be 0. Numbers are decimal
// literals as strtod reads them (1.5, +2e-3, -4.84E-04; no Fortran D exponents, no hex), finite.
#pragma once

#include "relmc/kernels/core/types.hpp"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace relmc {

inline constexpr int max_file_degree = 2190; //!< [-] the parser's sanity limit on max_degree (EGM2008's degree)

// Coefficient set of a gravity field, fully normalized, degrees 0..max_degree (index n (n+1) / 2 + m).
struct gravity_field {
    std::string name;                   //!< [-] model name of the file, e.g. "GGM03S"
    std::string tide_system{"unknown"}; //!< [-] as the file states it
    double mu = 0.0;                    //!< [m^3/s^2] GM the coefficients refer to
    double r_ref = 0.0;                 //!< [m] reference radius R
    int max_degree = 0;                 //!< [-] highest degree N in the file
    std::vector<double> c;              //!< [-] Cbar_nm at index(n, m); zero where the file has no line (n < 2)
    std::vector<double> s;              //!< [-] Sbar_nm at index(n, m)

    [[nodiscard]] static constexpr std::size_t index(int n, int m) noexcept
    {
        return static_cast<std::size_t>(n) * static_cast<std::size_t>(n + 1) / 2 + static_cast<std::size_t>(m);
    }
    [[nodiscard]] double c_nm(int n, int m) const noexcept { return c[index(n, m)]; }
    [[nodiscard]] double s_nm(int n, int m) const noexcept { return s[index(n, m)]; }
};

// Parse the text of a coefficient file (format above). source_name labels error messages. Throws
// std::invalid_argument "<source_name>:<line>: <what> ('<token>')" on malformed input: a missing or repeated header
// value, an unknown normalization, a non-number or non-finite number, m > n, n > max_degree, (n, m) out of order or
// repeated, a short line, a nonzero Sbar_n0, a missing (n, m) (reported at the line after which it should have come).
[[nodiscard]] gravity_field parse_gravity_field(std::string_view text, std::string_view source_name);

// One element (k, j) of the recursion (Vbar_kj, Wbar_kj), in evaluation order: its recursion factors and what it adds
// to the acceleration (GM/R^2 and the N ratios folded in, see the header comment).
struct gravity_term_row {
    double alpha = 0.0; //!< [-] alpha_kj of the column recursion; s_k on a sectoral row (k = j)
    double beta = 0.0;  //!< [-] beta_kj; 0 on the sectoral row and the row after it
    double p[6] = {};   //!< [m/s^2] a_x += p0 V + p1 W, a_y += p2 V + p3 W, a_z += p4 V + p5 W
};

// A truncation to degree N, order M, prepared for the kernel (kernels/src/forces/force_gravity_field.hpp). Rows, for M
// >= 1: column j = 0 (k = 0..N+1), then columns j = 1..M+1 (k = j..N+1), each starting with its sectoral row. For M = 0
// (zonal path): column 0 (k = 0..N+1: p4 = the a_z factor) and the T column (k = 1..N+1: p0 = the factor of S).
struct gravity_terms {
    int degree = 0;                     //!< [-] N
    int order = 0;                      //!< [-] M <= N; 0 selects the zonal path
    double mu = 0.0;                    //!< [m^3/s^2] the field's GM
    double r_ref = 0.0;                 //!< [m] the field's R
    std::vector<gravity_term_row> rows; //!< [-] evaluation order above
};

// The terms of degrees 2..degree and orders 0..order of the field. Throws std::invalid_argument unless
// 2 <= degree <= field.max_degree and 0 <= order <= degree. Cost O(N M): ~70 us for 20 x 20, ~8 ms for 180 x 180.
[[nodiscard]] gravity_terms make_gravity_terms(const gravity_field& field, int degree, int order);

// Perturbing acceleration of the terms (degrees >= 2) at r_F, Earth-fixed axes (or any axes with Z the spin axis for
// order 0).
[[nodiscard]] vec3 gravity_field_acceleration(const gravity_terms& g, const vec3& r_F) noexcept;
// a(r_C + rho) - a(r_C) of the terms, by the pair recursion of the header comment.
[[nodiscard]] vec3 gravity_field_daccel(const gravity_terms& g, const vec3& r_C_F, const vec3& rho_F) noexcept;

// The lane kernels' results for tests: gravity_field_lanes_width lanes at once through the 16-lane vector path
// (simd::vd) of add_gravity_field, and the same through the 8-lane Eigen path (two packs); rows 0..2 x, y, z, one
// component over the lanes. a_C the chief's field acceleration, da the differential.
inline constexpr std::size_t gravity_field_lanes_width = 16; //!< [-] lanes of the test entry points
void gravity_field_lanes(const gravity_terms& g, const double (&r_C_F)[3][gravity_field_lanes_width],
                         const double (&rho_F)[3][gravity_field_lanes_width],
                         double (&a_C_F)[3][gravity_field_lanes_width],
                         double (&da_F)[3][gravity_field_lanes_width]) noexcept;
void gravity_field_lanes_pack(const gravity_terms& g, const double (&r_C_F)[3][gravity_field_lanes_width],
                              const double (&rho_F)[3][gravity_field_lanes_width],
                              double (&a_C_F)[3][gravity_field_lanes_width],
                              double (&da_F)[3][gravity_field_lanes_width]) noexcept;

} // namespace relmc
