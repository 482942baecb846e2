#include "relmc/kernels/core/elements.hpp"

#include "relmc/kernels/core/constants.hpp"

#include "core/elements_simd.hpp"

#include <algorithm>
#include <cmath>

namespace relmc {

elements lane_elements(const soa_cview& v, std::size_t i) noexcept
{
    return {v.at(0, i), v.at(1, i), v.at(2, i), v.at(3, i), v.at(4, i), v.at(5, i)};
}

void set_lane_elements(const soa_view& v, std::size_t i, const elements& el) noexcept
{
    v.at(0, i) = el.a;
    v.at(1, i) = el.e;
    v.at(2, i) = el.i;
    v.at(3, i) = el.raan;
    v.at(4, i) = el.argp;
    v.at(5, i) = el.f;
}

// beta = e / (1 + sqrt(1 - e^2)) turns the half-angle tangent relation between f and E into an atan2 of a
// continuous function, so that both conversions stay in the revolution of their argument.
static double half_angle_beta(double e) noexcept
{
    return e / (1.0 + std::sqrt((1.0 - e) * (1.0 + e)));
}

double eccentric_from_true(double f, double e) noexcept
{
    const double b = half_angle_beta(e);
    return f - 2.0 * std::atan2(b * std::sin(f), 1.0 + b * std::cos(f));
}

double true_from_eccentric(double E, double e) noexcept
{
    const double b = half_angle_beta(e);
    return E + 2.0 * std::atan2(b * std::sin(E), 1.0 - b * std::cos(E));
}

double mean_from_eccentric(double E, double e) noexcept
{
    return E - e * std::sin(E);
}

double mean_from_true(double f, double e) noexcept
{
    return mean_from_eccentric(eccentric_from_true(f, e), e);
}

double true_from_mean(double M, double e) noexcept
{
    return true_from_eccentric(solve_kepler(M, e), e);
}

// Kepler solver: one block function of vector lanes (elements_simd.hpp) for scalar and batch calls alike (a scalar call
// fills a whole vector with its argument; not inlined, so both run the same machine code), so that a lane's result
// never depends on how it is called.
namespace {
[[gnu::noinline]] simd::vd kepler_block(const simd::vd& M, const simd::vd& e) noexcept
{
    return simd::solve_kepler(M, e).E;
}
} // namespace

double solve_kepler(double M, double e) noexcept
{
    return kepler_block(M, e)[0];
}

void solve_kepler_batch(std::span<const double> M, std::span<const double> e, std::span<double> E) noexcept
{
    const std::size_t n = M.size();
    for (std::size_t i0 = 0; i0 < n; i0 += simd::width) {
        const std::size_t m = std::min(simd::width, n - i0);
        simd::store(E.data() + i0, kepler_block(simd::load(M.data() + i0, m), simd::load(e.data() + i0, m)), m);
    }
}

double mean_motion(double a, double mu) noexcept
{
    return std::sqrt(mu / (a * a * a));
}

state6 cartesian_from_elements(const elements& el, double mu) noexcept
{
    const double p = el.a * (1.0 - el.e * el.e);
    const double r = p / (1.0 + el.e * std::cos(el.f));
    const double vk = std::sqrt(mu / p);
    const double u = el.argp + el.f;
    const double cu = std::cos(u), su = std::sin(u);
    const double cO = std::cos(el.raan), sO = std::sin(el.raan);
    const double ci = std::cos(el.i), si = std::sin(el.i);
    // Radial and transverse unit vectors in N.
    const vec3 ir{cO * cu - sO * su * ci, sO * cu + cO * su * ci, su * si};
    const vec3 it{-cO * su - sO * cu * ci, -sO * su + cO * cu * ci, cu * si};
    const double vr = vk * el.e * std::sin(el.f);
    const double vt = vk * (1.0 + el.e * std::cos(el.f));
    state6 s;
    s.head<3>() = r * ir;
    s.tail<3>() = vr * ir + vt * it;
    return s;
}

elements elements_from_cartesian(const state6& rv_N, double mu) noexcept
{
    const vec3 r = rv_N.head<3>();
    const vec3 v = rv_N.tail<3>();
    const vec3 h = r.cross(v);
    const double rn = r.norm();
    const double hn = h.norm();
    const vec3 ecc = v.cross(h) / mu - r / rn;
    elements el;
    el.e = ecc.norm();
    el.a = 1.0 / (2.0 / rn - v.squaredNorm() / mu);
    el.i = std::atan2(std::hypot(h.x(), h.y()), h.z());
    // Node line; for an equatorial orbit the X axis stands in for it (raan = 0).
    const vec3 node = vec3::UnitZ().cross(h);
    const double node_n = node.norm();
    const bool equatorial = node_n <= 1e-14 * hn;
    const vec3 n_hat = equatorial ? vec3::UnitX() : vec3(node / node_n);
    el.raan = equatorial ? 0.0 : std::atan2(node.y(), node.x());
    const vec3 h_hat = h / hn;
    const vec3 m_hat = h_hat.cross(n_hat); // in-plane, 90 deg ahead of the node
    // Argument of latitude of the position, and of the perigee (zero for a circular orbit).
    const double u = std::atan2(r.dot(m_hat), r.dot(n_hat));
    const bool circular = el.e <= 1e-14;
    el.argp = circular ? 0.0 : std::atan2(ecc.dot(m_hat), ecc.dot(n_hat));
    double f = u - el.argp;
    f = std::remainder(f, two_pi);
    if (f < 0.0) f += two_pi;
    el.f = f;
    if (el.raan < 0.0) el.raan += two_pi;
    if (el.argp < 0.0) el.argp += two_pi;
    return el;
}

elements kepler_advance(const elements& el, double mu, double dt) noexcept
{
    const double M0 = mean_from_true(el.f, el.e);
    const double M = M0 + mean_motion(el.a, mu) * dt;
    elements out = el;
    out.f = true_from_eccentric(solve_kepler(M, el.e), el.e);
    return out;
}

state6 kepler_propagate(const state6& rv_N, double mu, double dt) noexcept
{
    return cartesian_from_elements(kepler_advance(elements_from_cartesian(rv_N, mu), mu, dt), mu);
}

} // namespace relmc
