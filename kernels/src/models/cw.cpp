#include "relmc/kernels/models/cw.hpp"

#include "relmc/kernels/core/vector_math.hpp"

#include <cmath>

namespace relmc {

namespace {

using simd::vd;

// Eq. (11) and its derivative for a block of simd::width lanes of mean motion n, at times t[0..nt): the coefficients of
// the constant, cos nt, sin nt and t terms are formed once per block, then each time costs one sincos and a few FMAs.
// Every entry point (scalar, batch, multi-time) runs this one function, so a lane's bits never depend on the call.
[[gnu::noinline]] void cw_block_n(const vd& n, const vd (&rel)[6], const double* t, std::size_t nt,
                                  const simd::block_out& out) noexcept
{
    const vd x0 = rel[0], y0 = rel[1], z0 = rel[2], vx0 = rel[3], vy0 = rel[4], vz0 = rel[5];
    const vd vx_n = vx0 / n;
    const vd vy_n = vy0 / n;
    const vd vz_n = vz0 / n;
    const vd drift = 6.0 * n * x0 + 3.0 * vy0; // [m/s] secular along-track rate of eq. (11)
    const vd x_0 = 4.0 * x0 + 2.0 * vy_n, x_c = -(3.0 * x0 + 2.0 * vy_n);
    const vd y_0 = y0 - 2.0 * vx_n, y_c = 2.0 * vx_n, y_s = 6.0 * x0 + 4.0 * vy_n;
    const vd vx_s = 3.0 * n * x0 + 2.0 * vy0;
    const vd vy_s = -2.0 * vx0, vy_c = 6.0 * n * x0 + 4.0 * vy0;
    const vd vz_s = -z0 * n;
    for (std::size_t k = 0; k < nt; ++k) {
        const simd::sincos_result sc = simd::sincos(n * t[k]);
        const vd s = sc.s, c = sc.c;
        const vd o[6] = {
            x_0 + x_c * c + vx_n * s,    y_0 + y_c * c + y_s * s - drift * t[k],
            z0 * c + vz_n * s,           vx_s * s + vx0 * c,
            vy_s * s + vy_c * c - drift, vz_s * s + vz0 * c,
        };
        out.put(k, o);
    }
}

// Block function of the uniform model signature: n = sqrt(mu / a^3) per lane (correctly rounded operations only, so
// it equals mean_motion(a, mu) bit for bit).
void cw_block(const constants& c, const vd (&chief)[6], const vd (&rel)[6], const double* t, std::size_t nt,
              const simd::block_out& out) noexcept
{
    const vd a = chief[0];
    cw_block_n(simd::sqrt(c.mu / (a * a * a)), rel, t, nt, out);
}

} // namespace

mat6 cw_stm(double n, double t) noexcept
{
    const double nt = n * t;
    const double s = std::sin(nt);
    const double c = std::cos(nt);
    mat6 m = mat6::Zero();
    // x
    m(0, 0) = 4.0 - 3.0 * c;
    m(0, 3) = s / n;
    m(0, 4) = 2.0 * (1.0 - c) / n;
    // y
    m(1, 0) = 6.0 * (s - nt);
    m(1, 1) = 1.0;
    m(1, 3) = -2.0 * (1.0 - c) / n;
    m(1, 4) = (4.0 * s - 3.0 * nt) / n;
    // z
    m(2, 2) = c;
    m(2, 5) = s / n;
    // vx
    m(3, 0) = 3.0 * n * s;
    m(3, 3) = c;
    m(3, 4) = 2.0 * s;
    // vy
    m(4, 0) = 6.0 * n * (c - 1.0);
    m(4, 3) = -2.0 * s;
    m(4, 4) = 4.0 * c - 3.0;
    // vz
    m(5, 2) = -n * s;
    m(5, 5) = c;
    return m;
}

state6 cw_propagate(double n, const state6& rel0_H, double t) noexcept
{
    const vd rel[6] = {rel0_H[0], rel0_H[1], rel0_H[2], rel0_H[3], rel0_H[4], rel0_H[5]};
    double o[6];
    cw_block_n(n, rel, &t, 1, simd::block_out{o, 1, 6, 1});
    state6 r;
    r << o[0], o[1], o[2], o[3], o[4], o[5];
    return r;
}

constexpr model_entry cw_model{"cw",
                               "Hill / Clohessy-Wiltshire closed form, Zhang et al. 2002 eq. (11)",
                               "circular chief (uses the chief's mean motion), separation << orbit radius",
                               {},
                               {},
                               simd::model_kernel_of<cw_block>};

state6 cw_no_drift_rule(const constants& c, const elements& chief, const state6& rel_H,
                        const rule_params& /*p*/) noexcept
{
    state6 r = rel_H;
    r[4] = -2.0 * mean_motion(chief.a, c.mu) * rel_H[0];
    return r;
}

constexpr rule_entry cw_no_drift_init{"cw_no_drift",
                                      "Zhang et al. 2002 sec. 3, text after eq. (11): y-rate = -2 n x",
                                      "circular chief; linear (no along-track drift to first order)",
                                      solves_vy,
                                      {},
                                      cw_no_drift_rule};

} // namespace relmc
