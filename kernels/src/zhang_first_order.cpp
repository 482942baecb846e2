#include "relmc/kernels/zhang_first_order.hpp"

#include <cmath>

namespace relmc {

namespace {

// One lane of eq. (10). Not inlined, so that the scalar and batch forms run the same machine code (identical
// results whatever the lane's position in a batch, whatever FMA contraction the compiler would choose per context).
[[gnu::noinline]] void first_order_eval(double mu, double R0, const double in[6], double t, double out[6]) noexcept
{
    const double x0 = in[0], y0 = in[1], z0 = in[2], vx0 = in[3], vy0 = in[4], vz0 = in[5];
    const double w = std::sqrt(mu / (R0 * R0 * R0));
    const double X = x0 + R0;
    const double r0 = std::sqrt(X * X + y0 * y0 + z0 * z0);  // (6a)
    const double rdot0 = (vx0 * X + vy0 * y0 + vz0 * z0) / r0; // (6b)
    // R0 / r0 - 1 = (R0 - r0) / r0 without cancellation: R0 - r0 = -(r0^2 - R0^2) / (r0 + R0).
    const double q = -(2.0 * R0 * x0 + x0 * x0 + y0 * y0 + z0 * z0) / ((r0 + R0) * r0);
    const double s = std::sin(w * t), c = std::cos(w * t);
    const double ax = vy0 / (2.0 * w) + 1.5 * (rdot0 / (w * R0)) * y0; // (10a) braces
    const double by = 2.0 * vx0 / w + 3.0 * q * y0;                     // (10b) braces
    out[0] = x0 + ax - ax * c + (vx0 / w) * s;                           // (10a)
    out[1] = y0 - by + by * c + (vy0 / w) * s;                           // (10b)
    out[2] = z0 * c + (vz0 / w) * s;                                     // (10c)
    out[3] = w * ax * s + vx0 * c;
    out[4] = -w * by * s + vy0 * c;
    out[5] = -w * z0 * s + vz0 * c;
}

} // namespace

state6 zhang_first_order_propagate(double mu, double r0_ref, const state6& rel0_H, double t) noexcept
{
    double in[6], out[6];
    for (int j = 0; j < 6; ++j) in[j] = rel0_H[j];
    first_order_eval(mu, r0_ref, in, t, out);
    state6 r;
    for (int j = 0; j < 6; ++j) r[j] = out[j];
    return r;
}

state6 zhang_first_order_predict(const constants& c, const elements& chief0, const state6& rel0_H, double t) noexcept
{
    return zhang_first_order_propagate(c.mu, chief0.a, rel0_H, t);
}

void zhang_first_order_predict_batch(const constants& c, soa_cview chief0, soa_cview rel0, double t,
                                     soa_view out) noexcept
{
    const std::size_t n = rel0.n;
    const double* a = chief0.comp(0);
    for (std::size_t i = 0; i < n; ++i) {
        double in[6], o[6];
        for (std::size_t j = 0; j < 6; ++j) in[j] = rel0.at(j, i);
        first_order_eval(c.mu, a[i], in, t, o);
        for (std::size_t j = 0; j < 6; ++j) out.at(j, i) = o[j];
    }
}

} // namespace relmc
