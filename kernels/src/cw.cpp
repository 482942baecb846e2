#include "relmc/kernels/cw.hpp"

#include <cmath>

namespace relmc {

namespace {

// Eq. (11) and its derivative. The lane arithmetic is shared by the scalar and the batch form; not inlined, so that
// both run the same machine code (identical results whatever the lane's position in a batch, whatever FMA
// contraction the compiler would choose per context).
struct cw_out {
    double x, y, z, vx, vy, vz;
};

[[gnu::noinline]] cw_out cw_eval(double n, double x0, double y0, double z0, double vx0, double vy0, double vz0,
                      double t) noexcept
{
    const double nt = n * t;
    const double s = std::sin(nt);
    const double c = std::cos(nt);
    const double vx_n = vx0 / n;
    const double vy_n = vy0 / n;
    const double vz_n = vz0 / n;
    const double drift = 6.0 * n * x0 + 3.0 * vy0; //!< [m/s] secular along-track rate of eq. (11)
    cw_out o;
    o.x = (4.0 * x0 + 2.0 * vy_n) - (3.0 * x0 + 2.0 * vy_n) * c + vx_n * s;
    o.y = (y0 - 2.0 * vx_n) + 2.0 * vx_n * c + (6.0 * x0 + 4.0 * vy_n) * s - drift * t;
    o.z = z0 * c + vz_n * s;
    o.vx = (3.0 * n * x0 + 2.0 * vy0) * s + vx0 * c;
    o.vy = -2.0 * vx0 * s + (6.0 * n * x0 + 4.0 * vy0) * c - drift;
    o.vz = -z0 * n * s + vz0 * c;
    return o;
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
    const cw_out o = cw_eval(n, rel0_H[0], rel0_H[1], rel0_H[2], rel0_H[3], rel0_H[4], rel0_H[5], t);
    state6 r;
    r << o.x, o.y, o.z, o.vx, o.vy, o.vz;
    return r;
}

state6 cw_predict(const constants& c, const elements& chief0, const state6& rel0_H, double t) noexcept
{
    return cw_propagate(mean_motion(chief0.a, c.mu), rel0_H, t);
}

void cw_predict_batch(const constants& c, soa_cview chief0, soa_cview rel0, double t, soa_view out) noexcept
{
    const std::size_t n = rel0.n;
    const double* a = chief0.comp(0);
    const double *x = rel0.comp(0), *y = rel0.comp(1), *z = rel0.comp(2);
    const double *vx = rel0.comp(3), *vy = rel0.comp(4), *vz = rel0.comp(5);
    double *ox = out.comp(0), *oy = out.comp(1), *oz = out.comp(2);
    double *ovx = out.comp(3), *ovy = out.comp(4), *ovz = out.comp(5);
    for (std::size_t i = 0; i < n; ++i) {
        const cw_out o = cw_eval(mean_motion(a[i], c.mu), x[i], y[i], z[i], vx[i], vy[i], vz[i], t);
        ox[i] = o.x;
        oy[i] = o.y;
        oz[i] = o.z;
        ovx[i] = o.vx;
        ovy[i] = o.vy;
        ovz[i] = o.vz;
    }
}

state6 cw_no_drift_rule(const constants& c, const elements& chief, const state6& rel_H,
                        const rule_params& /*p*/) noexcept
{
    state6 r = rel_H;
    r[4] = -2.0 * mean_motion(chief.a, c.mu) * rel_H[0];
    return r;
}

void cw_no_drift_rule_batch(const constants& c, soa_cview chief, soa_view rel,
                            std::span<const double> /*rho_m*/) noexcept
{
    const std::size_t n = rel.n;
    const double* a = chief.comp(0);
    const double* x = rel.comp(0);
    double* vy = rel.comp(4);
    for (std::size_t i = 0; i < n; ++i) vy[i] = -2.0 * mean_motion(a[i], c.mu) * x[i];
}

} // namespace relmc
