// Sixteen-lane double vectors for the batch kernels, with elementary functions from glibc's libmvec.
//
// vd holds 16 doubles: two AVX-512 registers (GCC vector extension, so + - * / compile to pairs of vector instructions
// without intrinsics). Two registers rather than one because the kernels' per-time work is one long dependency chain
// (Kepler: three Halley steps, each a sincos and a division): the pair gives the core two independent chains to
// overlap. Measured against 8 lanes (bench_analytic batch/64/1, CPU time): 1.35x cw, 1.36x zhang_exact, 1.48x
// yamanaka_ankersen, 1.44x lawden_periodic; 32 lanes was slower for cw and within 5 % for the others. The
// transcendental functions call libmvec's vector-ABI entry points (_ZGVeN8v_sin etc., glibc >= 2.35 for atan2, cbrt,
// expm1, log1p; documented accuracy <= 4 ulp) when AVX-512F is enabled, and otherwise fall back to the scalar libm
// function lane by lane. sqrt, +, -, *, / are correctly rounded either way.
//
// Determinism: a kernel evaluates EVERY lane, also a single scalar call, through the same vd code (the scalar forms
// fill a whole vector with copies of their input), so a lane's bits never depend on its position in a batch, on the
// batch length or on the entry point used. Only kernels/ sources include this header.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <span>

namespace relmc::simd {

inline constexpr std::size_t width = prediction_block_lanes; //!< [-] lanes per vector (models.hpp)

using vdf = double __attribute__((vector_size(8 * width)));
using v8df = double __attribute__((vector_size(64))); // one AVX-512 register: libmvec's 'e' variants

struct vd {
    vdf v;

    vd() noexcept : v{} {}
    vd(double s) noexcept : v{} // NOLINT(google-explicit-constructor): broadcast
    {
        for (std::size_t i = 0; i < width; ++i) v[i] = s;
    }
    vd(vdf x) noexcept : v(x) {} // NOLINT(google-explicit-constructor)

    [[nodiscard]] double operator[](std::size_t i) const noexcept { return v[i]; }
    void set(std::size_t i, double s) noexcept { v[i] = s; }

    vd& operator+=(vd o) noexcept
    {
        v += o.v;
        return *this;
    }
    vd& operator-=(vd o) noexcept
    {
        v -= o.v;
        return *this;
    }
    vd& operator*=(vd o) noexcept
    {
        v *= o.v;
        return *this;
    }
    vd& operator/=(vd o) noexcept
    {
        v /= o.v;
        return *this;
    }
};

[[nodiscard]] inline vd operator+(vd a, vd b) noexcept
{
    return a.v + b.v;
}
[[nodiscard]] inline vd operator-(vd a, vd b) noexcept
{
    return a.v - b.v;
}
[[nodiscard]] inline vd operator*(vd a, vd b) noexcept
{
    return a.v * b.v;
}
[[nodiscard]] inline vd operator/(vd a, vd b) noexcept
{
    return a.v / b.v;
}
[[nodiscard]] inline vd operator-(vd a) noexcept
{
    return -a.v;
}

// The 8-lane halves of a vd (one AVX-512 register each), and back; memcpy compiles to register moves.
using v8di = long long __attribute__((vector_size(64)));
[[nodiscard]] inline v8df half(const vd& x, std::size_t h) noexcept
{
    v8df a;
    std::memcpy(&a, reinterpret_cast<const char*>(&x.v) + 64 * h, 64);
    return a;
}
inline void set_half(vd& x, std::size_t h, v8df a) noexcept
{
    std::memcpy(reinterpret_cast<char*>(&x.v) + 64 * h, &a, 64);
}

// Lane-wise functions that compile to one vector instruction each (vsqrtpd, vrndscalepd, ...): written as lane loops,
// which GCC's SLP vectorizer turns into the vector instruction (checked in the disassembly; kernels build with
// -fno-math-errno). Correctly rounded, so the fallback gives the same bits.
// f applied to every lane of x (and of s): the loop GCC turns into one vector instruction when f is one.
template <class F> [[nodiscard]] inline vd lanewise(vd x, F f) noexcept
{
    vd r;
    for (std::size_t i = 0; i < width; ++i) r.v[i] = f(x.v[i]);
    return r;
}
[[nodiscard]] inline vd sqrt(vd x) noexcept
{
    return lanewise(x, [](double a) { return std::sqrt(a); });
}
[[nodiscard]] inline vd abs(vd x) noexcept
{
    return lanewise(x, [](double a) { return std::fabs(a); });
}
[[nodiscard]] inline vd copysign(vd x, vd s) noexcept
{
    vd r;
    for (std::size_t i = 0; i < width; ++i) r.v[i] = std::copysign(x.v[i], s.v[i]);
    return r;
}
// Round to the nearest integer, ties to even (the default rounding mode), as std::nearbyint.
[[nodiscard]] inline vd nearbyint(vd x) noexcept
{
    return lanewise(x, [](double a) { return std::nearbyint(a); });
}
[[nodiscard]] inline vd max(vd a, vd b) noexcept
{
    return a.v < b.v ? b.v : a.v;
}
[[nodiscard]] inline vd min(vd a, vd b) noexcept
{
    return b.v < a.v ? b.v : a.v;
}

#if defined(__AVX512F__)
// glibc libmvec, x86_64 vector function ABI, 'e' = AVX-512, 8 lanes (nm -D libmvec.so.1), called per half.
extern "C" {
v8df _ZGVeN8vv_atan2(v8df, v8df);
v8df _ZGVeN8v_cbrt(v8df);
v8df _ZGVeN8v_expm1(v8df);
v8df _ZGVeN8v_log1p(v8df);
}
// f applied to each 8-lane half.
template <class F> [[nodiscard]] inline vd by_halves(F f, vd x) noexcept
{
    vd r;
    for (std::size_t h = 0; h < width / 8; ++h) set_half(r, h, f(half(x, h)));
    return r;
}
[[nodiscard]] inline vd cbrt(vd x) noexcept
{
    return by_halves(_ZGVeN8v_cbrt, x);
}
[[nodiscard]] inline vd expm1(vd x) noexcept
{
    return by_halves(_ZGVeN8v_expm1, x);
}
[[nodiscard]] inline vd log1p(vd x) noexcept
{
    return by_halves(_ZGVeN8v_log1p, x);
}
[[nodiscard]] inline vd atan2(vd y, vd x) noexcept
{
    vd r;
    for (std::size_t h = 0; h < width / 8; ++h) set_half(r, h, _ZGVeN8vv_atan2(half(y, h), half(x, h)));
    return r;
}
#else
#define RELMC_SIMD_LANEWISE_1(name)                                                                                    \
    [[nodiscard]] inline vd name(vd x) noexcept                                                                        \
    {                                                                                                                  \
        vd r;                                                                                                          \
        for (std::size_t i = 0; i < width; ++i) r.v[i] = std::name(x.v[i]);                                            \
        return r;                                                                                                      \
    }
RELMC_SIMD_LANEWISE_1(cbrt)
RELMC_SIMD_LANEWISE_1(expm1)
RELMC_SIMD_LANEWISE_1(log1p)
#undef RELMC_SIMD_LANEWISE_1
[[nodiscard]] inline vd atan2(vd y, vd x) noexcept
{
    vd r;
    for (std::size_t i = 0; i < width; ++i) r.v[i] = std::atan2(y.v[i], x.v[i]);
    return r;
}
#endif

// sin and cos of the same argument together. Own code (plain C++ on vd, no intrinsics) rather than libmvec's: the
// kernels need both of each argument, and this one is 1.8x faster than libmvec's _ZGVeN8v_sin + _ZGVeN8v_cos
// (bench_elements: bm_sincos 1.41 G/s vs bm_sincos_libmvec 0.76 G/s; libmvec's vvv sincos variant scatters through
// vectors of pointers).
// Method: x = k pi/2 + r with k = nearbyint(x 2/pi) and r by a three-part Cody-Waite reduction with FMA (pi/2 =
// C1 + C2 + C3 + O(2^-160); x - k C1 is exact for every |x| < 2^52 because both terms are multiples of 2^-52 and the
// difference is < 1, the later two products are exact inside the FMA, so r carries two roundings: <= 1 ulp of r);
// then the Taylor series of sin r to r^17 and cos r to r^18 on |r| <= pi/4 + 1e-15 (truncation < 1e-19, i.e. far
// below 1/2 ulp; the 1/n! are rounded to double) and the quadrant swap / sign from k mod 4. Measured against
// long double sinl/cosl over |x| <= 1e5: <= 1.5 ulp (tests/kernels/core/test_elements.cpp vector_sincos_accuracy).
// Valid for |x| < 2^31 (k fits the integer conversion and the reduction stays exact); NaN in, NaN out.
struct sincos_result {
    vd s; //!< sin x
    vd c; //!< cos x
};

// One 8-lane half (the integer quadrant logic stays on 64-byte vectors, which GCC maps to single AVX-512 instructions;
// on 128-byte vectors it falls back to lane-by-lane code).
inline void sincos8(v8df x, v8df& s_out, v8df& c_out) noexcept
{
    constexpr double two_over_pi = 0.6366197723675814;
    constexpr double c1 = 0x1.921fb54442d18p+0;    // pi/2 rounded to double
    constexpr double c2 = 0x1.1a62633145c07p-54;   // pi/2 - c1 rounded
    constexpr double c3 = -0x1.f1976b7ed8fbcp-110; // pi/2 - c1 - c2 rounded
    v8df k, r;
    for (std::size_t i = 0; i < 8; ++i) {
        k[i] = std::nearbyint(x[i] * two_over_pi);
        double t = std::fma(-k[i], c1, x[i]);
        t = std::fma(-k[i], c2, t);
        r[i] = std::fma(-k[i], c3, t);
    }
    const v8df z = r * r;
    // sin r = r - r z (1/3! - z (1/5! - ...)), cos r = 1 - z (1/2! - z (1/4! - ...)), Horner in z.
    v8df ps = z * (-1.0 / 355687428096000.0) + 1.0 / 1307674368000.0; // -1/17!, 1/15!
    ps = ps * z - 1.0 / 6227020800.0;
    ps = ps * z + 1.0 / 39916800.0;
    ps = ps * z - 1.0 / 362880.0;
    ps = ps * z + 1.0 / 5040.0;
    ps = ps * z - 1.0 / 120.0;
    ps = ps * z + 1.0 / 6.0;
    const v8df sr = r - (r * z) * ps;
    v8df pc = z * (1.0 / 6402373705728000.0) - 1.0 / 20922789888000.0; // 1/18!, 1/16!
    pc = pc * z + 1.0 / 87178291200.0;
    pc = pc * z - 1.0 / 479001600.0;
    pc = pc * z + 1.0 / 3628800.0;
    pc = pc * z - 1.0 / 40320.0;
    pc = pc * z + 1.0 / 720.0;
    pc = pc * z - 1.0 / 24.0;
    pc = pc * z + 0.5;
    const v8df cr = 1.0 - z * pc;
    // Quadrant q = k mod 4: sin x = (s, c, -s, -c)[q], cos x = (c, -s, -c, s)[q].
    const v8di q = __builtin_convertvector(k, v8di);
    const v8di swap = (q & 1) != 0;
    const v8df s_sel = swap ? cr : sr;
    const v8df c_sel = swap ? sr : cr;
    const v8di sign_s = (q & 2) << 62;       // sign bit when q is 2 or 3
    const v8di sign_c = ((q + 1) & 2) << 62; // sign bit when q is 1 or 2
    s_out = reinterpret_cast<v8df>(reinterpret_cast<v8di>(s_sel) ^ sign_s);
    c_out = reinterpret_cast<v8df>(reinterpret_cast<v8di>(c_sel) ^ sign_c);
}

[[nodiscard]] inline sincos_result sincos(vd x) noexcept
{
    sincos_result out;
    for (std::size_t h = 0; h < width / 8; ++h) {
        v8df s, c;
        sincos8(half(x, h), s, c);
        set_half(out.s, h, s);
        set_half(out.c, h, c);
    }
    return out;
}

// ---- moving lanes between structure-of-arrays storage and vectors --------------------------------------------------

// Lanes [0, m) from p[0..m), m <= width; lanes m.. repeat lane 0 (padding with valid data, so that padded lanes
// compute finite values and never raise anything the real lanes would not).
[[nodiscard]] inline vd load(const double* p, std::size_t m) noexcept
{
    vd r;
    if (m == width) {
        for (std::size_t i = 0; i < width; ++i) r.v[i] = p[i];
    } else {
        for (std::size_t i = 0; i < width; ++i) r.v[i] = p[i < m ? i : 0];
    }
    return r;
}

// Lanes [0, m) to p[0..m).
inline void store(double* p, vd x, std::size_t m) noexcept
{
    if (m == width) {
        for (std::size_t i = 0; i < width; ++i) p[i] = x.v[i];
    } else {
        for (std::size_t i = 0; i < m; ++i) p[i] = x.v[i];
    }
}

// ---- blocks of lanes: the batch kernels' common driver ----------------------------------------------------------

// Where a block of up to `width` lanes puts its predicted states: component j at time index k of block lane l goes to
// p[k * time_stride + j * comp_stride + l], for l < m.
struct block_out {
    double* p;
    std::size_t comp_stride;
    std::size_t time_stride;
    std::size_t m;

    void put(std::size_t k, const vd (&s)[6]) const noexcept
    {
        for (std::size_t j = 0; j < 6; ++j) store(p + k * time_stride + j * comp_stride, s[j], m);
    }
};

// A model's block function: the lanes' chief elements (a, e, i, raan, argp, f) and relative states at epoch, the
// states at times t[0..nt) into out.
using block_fn = void (*)(const constants& c, const vd (&chief)[6], const vd (&rel)[6], const double* t, std::size_t nt,
                          const block_out& out);

// Lanes [i0, i0 + m) of the chief and relative batches into one block (padded past m, see load).
inline void load_block(soa_cview chief0, soa_cview rel0, std::size_t i0, std::size_t m, vd (&chief)[6],
                       vd (&rel)[6]) noexcept
{
    for (std::size_t j = 0; j < 6; ++j) {
        chief[j] = load(chief0.comp(j) + i0, m);
        rel[j] = load(rel0.comp(j) + i0, m);
    }
}

// Batch driver: lanes in blocks of `width`, the last block padded (load) and cut (store), every block through F.
// out as block_out with comp_stride and time_stride; may alias rel0 for nt = 1 (a block reads all its lanes first).
template <block_fn F>
inline void run_blocks(const constants& c, soa_cview chief0, soa_cview rel0, const double* t, std::size_t nt,
                       double* out, std::size_t comp_stride, std::size_t time_stride) noexcept
{
    const std::size_t n = rel0.n;
    for (std::size_t i0 = 0; i0 < n; i0 += width) {
        const std::size_t m = std::min(width, n - i0);
        vd chief[6], rel[6];
        load_block(chief0, rel0, i0, m, chief, rel);
        F(c, chief, rel, t, nt, block_out{out + i0, comp_stride, time_stride, m});
    }
}

// Many times for n lanes: out holds t.size() consecutive 6 x n blocks.
template <block_fn F>
inline void run_batch_times(const constants& c, soa_cview chief0, soa_cview rel0, std::span<const double> t,
                            std::span<double> out) noexcept
{
    run_blocks<F>(c, chief0, rel0, t.data(), t.size(), out.data(), rel0.n, 6 * rel0.n);
}

// Scalar call: every lane of the block a copy of the one input, lane 0 kept.
template <block_fn F>
inline state6 run_scalar(const constants& c, const elements& chief0, const state6& rel0, double t) noexcept
{
    const vd chief[6] = {chief0.a, chief0.e, chief0.i, chief0.raan, chief0.argp, chief0.f};
    const vd rel[6] = {rel0[0], rel0[1], rel0[2], rel0[3], rel0[4], rel0[5]};
    double o[6];
    F(c, chief, rel, &t, 1, block_out{o, 1, 6, 1});
    state6 r;
    for (int j = 0; j < 6; ++j) r[j] = o[j];
    return r;
}

// The registry kernel (models.hpp) of a block function that reads the osculating chief and the relative state only.
template <block_fn F>
void model_kernel_of(const model_batch& in, std::span<const double> t, std::span<double> out) noexcept
{
    run_batch_times<F>(in.c, in.chief0, in.rel0, t, out);
}

} // namespace relmc::simd
