// What the force formulas (force_two_body.hpp, force_j2.hpp, force_third_body.hpp, ...) share, private to
// kernels/src/forces/forces.cpp, which sums them (all_forces): the lane types they are written for, the per-call
// parameters and the chief / deputy geometry that two-body and J2 both need, formed once a call.
//
// These headers are included by forces.cpp alone, and their contents have internal linkage (an unnamed namespace), as
// when they were one file: with external linkage GCC inlined the 8-lane Eigen path (accelerations_batch, CVODE's)
// differently, its FMA contractions changed the last bits of the accelerations, and the CVODE batch took 379.5
// steps an orbit on bench_truth's cloud instead of 358.6 (measured). The Runge-Kutta-Nystrom 16-lane block was
// unaffected.
#pragma once

#include "relmc/kernels/core/vector_math.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstddef>

namespace relmc {
namespace {

// The formulas are written once, templated on the lane type T: double for the scalar calls, an 8-lane Eigen array
// for the batch loop (Eigen maps +, -, *, / and sqrt to SIMD instructions; plain loops over std::sqrt do not
// vectorize under the default -fmath-errno).
using pack = Eigen::Array<double, 8, 1>;
constexpr std::size_t pack_width = 8;

inline double vsqrt(double x) noexcept
{
    return std::sqrt(x);
}
inline pack vsqrt(const pack& x) noexcept
{
    return x.sqrt();
}
inline simd::vd vsqrt(const simd::vd& x) noexcept
{
    return simd::sqrt(x);
}

// Per-call data shared by all lanes.
struct force_params {
    double mu = 0.0;    //!< [m^3/s^2] central body
    double k_j2 = 0.0;  //!< [m^5/s^2] -3/2 J2 mu R_E^2
    double mu_mc = 0.0; //!< [m^3/s^2] Hou's circular Moon
    bool two_body = false;
    bool j2 = false;
    bool moon_circular = false;
};

// Quantities of the chief/deputy geometry that several forces need. Divisions are the slow vector operations (a
// 16-lane division costs several multiplications' throughput): the four reciprocals the forces need, 1/r_C^3, 1/r_D^3
// and the denominators of F(q) and G(q), 1/(1 + s3) = r_C^3 / (r_C^3 + r_D^3), 1/(1 + s5) = r_C^5 / (r_C^5 + r_D^5),
// come from ONE division, 1 / (r_C^3 r_D^3 (r_C^3 + r_D^3) (r_C^5 + r_D^5)), times products of the other factors (a
// few ulp more rounding; r^14 stays far from overflow for any r below 1e20 m).
template <class T> struct geometry {
    T rc2, d, q, rd2, rc3, rd3, irc2, ird2, irc3, ird3;
    T i3p, i5p; // 1 / (1 + s3), 1 / (1 + s5); s3 = (r_D / r_C)^3 = (1+q)^{3/2}, s5 = (r_D / r_C)^5 = (1+q)^{5/2}
};

template <class T> inline geometry<T> make_geometry(const T rc[3], const T rh[3]) noexcept
{
    geometry<T> g;
    g.rc2 = rc[0] * rc[0] + rc[1] * rc[1] + rc[2] * rc[2];
    // d = rho . (2 r_C + rho) = r_D^2 - r_C^2, formed from O(rho) terms only.
    g.d = rh[0] * (2.0 * rc[0] + rh[0]) + rh[1] * (2.0 * rc[1] + rh[1]) + rh[2] * (2.0 * rc[2] + rh[2]);
    g.rd2 = g.rc2 + g.d;
    const T rcn = vsqrt(g.rc2), rdn = vsqrt(g.rd2);
    g.rc3 = g.rc2 * rcn;
    g.rd3 = g.rd2 * rdn;
    const T rc5 = g.rc3 * g.rc2, rd5 = g.rd3 * g.rd2;
    const T cd = g.rc3 * g.rd3, a3 = g.rc3 + g.rd3, a5 = rc5 + rd5;
    const T inv = 1.0 / (cd * (a3 * a5));
    const T icd = (a3 * a5) * inv; // 1 / (r_C^3 r_D^3)
    g.irc3 = g.rd3 * icd;
    g.ird3 = g.rc3 * icd;
    g.i3p = g.rc3 * (cd * a5 * inv);
    g.i5p = rc5 * (cd * a3 * inv);
    g.irc2 = rcn * g.irc3;
    g.ird2 = rdn * g.ird3;
    g.q = g.d * g.irc2;
    return g;
}

// F(q) = (1+q)^{3/2} - 1 given s3 = (1+q)^{3/2} computed independently.
template <class T> inline T encke_f_t(const T& q, const T& s3) noexcept
{
    return T(q * (3.0 + q * (3.0 + q)) / (1.0 + s3));
}

} // namespace
} // namespace relmc
