// Lane-generic helpers for the kernels written once for T = double (scalar calls), the 8-lane Eigen pack
// (accelerations_batch) and simd::vd (the 16-lane block): lane access, per-lane select, min / max and the elementary
// functions the drag, radiation-pressure and ephemeris lanes need (force_drag.hpp, force_srp.hpp,
// ephemeris_lanes.hpp). Private to kernels/src; internal linkage like force_terms.hpp, whose pack and vsqrt it reuses.
//
// simd::vd takes expm1, log1p and atan2 from libmvec (vector_math.hpp); the pack and double forms call the scalar
// libm function lane by lane (<= 1 ulp apart from libmvec's <= 4 ulp), so lanes of different types agree to rounding.
#pragma once

#include "core/force_terms.hpp"
#include "relmc/kernels/core/vector_math.hpp"

#include <cmath>
#include <cstddef>

namespace relmc {
namespace {

template <class T> struct lane_count;
template <> struct lane_count<double> {
    static constexpr std::size_t value = 1;
};
template <> struct lane_count<pack> {
    static constexpr std::size_t value = pack_width;
};
template <> struct lane_count<simd::vd> {
    static constexpr std::size_t value = simd::width;
};
template <class T> inline constexpr std::size_t lane_count_v = lane_count<T>::value;

inline double lane_get(const double& x, std::size_t) noexcept
{
    return x;
}
inline double lane_get(const pack& x, std::size_t i) noexcept
{
    return x[static_cast<Eigen::Index>(i)];
}
inline double lane_get(const simd::vd& x, std::size_t i) noexcept
{
    return x[i];
}
inline void lane_put(double& x, std::size_t, double v) noexcept
{
    x = v;
}
inline void lane_put(pack& x, std::size_t i, double v) noexcept
{
    x[static_cast<Eigen::Index>(i)] = v;
}
inline void lane_put(simd::vd& x, std::size_t i, double v) noexcept
{
    x.set(i, v);
}

// The lanes of T from p[0 .. lane count) (a gather goes through a plain array, then one vector load).
template <class T> inline T lane_load(const double* p) noexcept;
template <> inline double lane_load<double>(const double* p) noexcept
{
    return p[0];
}
template <> inline pack lane_load<pack>(const double* p) noexcept
{
    return Eigen::Map<const pack>(p);
}
template <> inline simd::vd lane_load<simd::vd>(const double* p) noexcept
{
    return simd::load(p, simd::width);
}

// a < b ? x : y, lane by lane.
inline double where_lt(double a, double b, double x, double y) noexcept
{
    return a < b ? x : y;
}
inline pack where_lt(const pack& a, const pack& b, const pack& x, const pack& y) noexcept
{
    return (a < b).select(x, y);
}
inline simd::vd where_lt(const simd::vd& a, const simd::vd& b, const simd::vd& x, const simd::vd& y) noexcept
{
    return simd::vd(a.v < b.v ? x.v : y.v);
}

template <class T> inline T lane_min(const T& a, const T& b) noexcept
{
    return where_lt(b, a, b, a);
}
template <class T> inline T lane_max(const T& a, const T& b) noexcept
{
    return where_lt(a, b, b, a);
}

// f applied lane by lane (the double and pack forms of the libm functions).
template <class F> inline pack pack_map(const pack& x, F f) noexcept
{
    pack r;
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(pack_width); ++i) r[i] = f(x[i]);
    return r;
}

inline double lexpm1(double x) noexcept
{
    return std::expm1(x);
}
inline pack lexpm1(const pack& x) noexcept
{
    return pack_map(x, [](double a) { return std::expm1(a); });
}
inline simd::vd lexpm1(const simd::vd& x) noexcept
{
    return simd::expm1(x);
}
inline double llog1p(double x) noexcept
{
    return std::log1p(x);
}
inline pack llog1p(const pack& x) noexcept
{
    return pack_map(x, [](double a) { return std::log1p(a); });
}
inline simd::vd llog1p(const simd::vd& x) noexcept
{
    return simd::log1p(x);
}
inline double latan2(double y, double x) noexcept
{
    return std::atan2(y, x);
}
inline pack latan2(const pack& y, const pack& x) noexcept
{
    pack r;
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(pack_width); ++i) r[i] = std::atan2(y[i], x[i]);
    return r;
}
inline simd::vd latan2(const simd::vd& y, const simd::vd& x) noexcept
{
    return simd::atan2(y, x);
}

} // namespace
} // namespace relmc
