// Quad-precision (__float128, GCC's software quad: 113-bit significand) vectors for the force tests' references:
// the type, a square root good to the last bit, conversions from and to vec3, and the few vector operations the
// direct-difference references need. Only +, -, *, / of libquadmath-free GCC quad are used, so the tests need no
// libquadmath.
#pragma once

#include "relmc/kernels/core/types.hpp"

#include <array>
#include <cmath>

namespace quad_vectors {

using quad = __float128;
using q3 = std::array<quad, 3>;

// sqrt for any positive x: scaled by exact powers of two into double range, seeded by the double sqrt, three
// Newton steps (quadratic convergence from 53 to > 113 bits).
inline quad qsqrt(quad x)
{
    if (x <= 0) return 0;
    quad scale = 1;
    static const quad two500 = [] {
        quad p = 1;
        for (int i = 0; i < 500; ++i) p *= 2;
        return p;
    }();
    while (x < quad(1e-280)) {
        x *= two500 * two500;
        scale /= two500;
    }
    while (x > quad(1e280)) {
        x /= two500 * two500;
        scale *= two500;
    }
    quad y = std::sqrt(static_cast<double>(x));
    for (int k = 0; k < 3; ++k) y = 0.5 * (y + x / y);
    return y * scale;
}

inline q3 to_q(const relmc::vec3& v)
{
    return {v.x(), v.y(), v.z()};
}
inline relmc::vec3 to_d(const q3& a)
{
    return {double(a[0]), double(a[1]), double(a[2])};
}
inline q3 add(const q3& a, const q3& b)
{
    return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
inline q3 sub(const q3& a, const q3& b)
{
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline quad dot(const q3& a, const q3& b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline quad norm(const q3& a)
{
    return qsqrt(dot(a, a));
}
// |got - ref| / |ref| in double.
inline double rel_err(const relmc::vec3& got, const relmc::vec3& ref)
{
    return (got - ref).norm() / ref.norm();
}

} // namespace quad_vectors
