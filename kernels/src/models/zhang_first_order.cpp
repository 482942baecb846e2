#include "relmc/kernels/models/zhang_first_order.hpp"

#include "relmc/kernels/core/vector_math.hpp"

#include <cmath>

namespace relmc {

namespace {

using simd::vd;

// Eq. (10) for a block of simd::width lanes at times t[0..nt): the per-lane coefficients once, then one sincos and a
// few FMAs per time. Every entry point runs this one function, so a lane's bits never depend on the call.
[[gnu::noinline]] void first_order_block(const constants& c, const vd (&chief)[6], const vd (&rel)[6], const double* t,
                                         std::size_t nt, const simd::block_out& out) noexcept
{
    const vd R0 = chief[0];
    const vd x0 = rel[0], y0 = rel[1], z0 = rel[2], vx0 = rel[3], vy0 = rel[4], vz0 = rel[5];
    const vd w = simd::sqrt(c.mu / (R0 * R0 * R0));
    const vd X = x0 + R0;
    const vd r0 = simd::sqrt(X * X + y0 * y0 + z0 * z0);   // (6a)
    const vd rdot0 = (vx0 * X + vy0 * y0 + vz0 * z0) / r0; // (6b)
    // R0 / r0 - 1 = (R0 - r0) / r0 without cancellation: R0 - r0 = -(r0^2 - R0^2) / (r0 + R0).
    const vd q = -(2.0 * R0 * x0 + x0 * x0 + y0 * y0 + z0 * z0) / ((r0 + R0) * r0);
    const vd ax = vy0 / (2.0 * w) + 1.5 * (rdot0 / (w * R0)) * y0; // (10a) braces
    const vd by = 2.0 * vx0 / w + 3.0 * q * y0;                    // (10b) braces
    const vd x_0 = x0 + ax, y_0 = y0 - by;
    const vd vx_w = vx0 / w, vy_w = vy0 / w, vz_w = vz0 / w;
    const vd w_ax = w * ax, w_by = -w * by, w_z0 = -w * z0;
    for (std::size_t k = 0; k < nt; ++k) {
        const simd::sincos_result sc = simd::sincos(w * t[k]);
        const vd s = sc.s, cs = sc.c;
        const vd o[6] = {
            x_0 - ax * cs + vx_w * s, // (10a)
            y_0 + by * cs + vy_w * s, // (10b)
            z0 * cs + vz_w * s,       // (10c)
            w_ax * s + vx0 * cs,      w_by * s + vy0 * cs, w_z0 * s + vz0 * cs,
        };
        out.put(k, o);
    }
}

} // namespace

state6 zhang_first_order_propagate(double mu, double r0_ref, const state6& rel0_H, double t) noexcept
{
    elements ref;
    ref.a = r0_ref;
    return simd::run_scalar<first_order_block>(constants{mu, 0.0, 0.0}, ref, rel0_H, t);
}

constexpr model_entry zhang_first_order_model{
    "zhang_first_order",
    "Zhang et al. 2002 Theorem 2, eq. (10): e^2 and Delta_i^2 neglected, omega_f = omega_r",
    "circular chief, deputy with the chief's period (energy matched), small deputy eccentricity",
    {},
    {},
    simd::model_kernel_of<first_order_block>};

} // namespace relmc
