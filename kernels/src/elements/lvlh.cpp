#include "relmc/kernels/elements/lvlh.hpp"

#include "relmc/kernels/core/vector_math.hpp"

namespace relmc {

lvlh_frame lvlh_from_chief(const state6& rv_C_N, const vec3& a_C_N) noexcept
{
    const vec3 r = rv_C_N.head<3>();
    const vec3 v = rv_C_N.tail<3>();
    const vec3 h = r.cross(v);
    const double rn = r.norm();
    const double hn = h.norm();
    const vec3 x_hat = r / rn;
    const vec3 z_hat = h / hn;
    const vec3 y_hat = z_hat.cross(x_hat);
    lvlh_frame fr;
    fr.dcm_HN.row(0) = x_hat.transpose();
    fr.dcm_HN.row(1) = y_hat.transpose();
    fr.dcm_HN.row(2) = z_hat.transpose();
    fr.omega_HN_H = vec3(rn * a_C_N.dot(z_hat) / hn, 0.0, hn / (rn * rn));
    return fr;
}

lvlh_frame lvlh_from_chief(const constants& c, const force_model& fm, double t, const state6& rv_C_N,
                           const spacecraft_pair& sc) noexcept
{
    return lvlh_from_chief(rv_C_N, perturbing_acceleration(c, fm, t, rv_C_N.head<3>(), rv_C_N.tail<3>(), sc));
}

double roll_rate(const state6& rv_C_N, const vec3& a_C_N) noexcept
{
    const vec3 r = rv_C_N.head<3>();
    const vec3 h = r.cross(vec3(rv_C_N.tail<3>()));
    return r.norm() * a_C_N.dot(h) / h.squaredNorm();
}

lvlh_frame lvlh_from_elements(const elements& chief, double mu) noexcept
{
    return lvlh_from_chief(cartesian_from_elements(chief, mu));
}

vec3 inertial_from_rotating_velocity(const vec3& r_DC_H, const vec3& v_DC_H, const vec3& omega_HN_H) noexcept
{
    return v_DC_H + omega_HN_H.cross(r_DC_H);
}

namespace {

// The angular velocity whose cross product with rho takes a convention's velocity to the inertial difference.
vec3 convention_rate(velocity_frame v, const vec3& omega_HN_H) noexcept
{
    switch (v) {
    case velocity_frame::rotating:
        return omega_HN_H;
    case velocity_frame::osculating:
        return {0.0, 0.0, omega_HN_H.z()};
    case velocity_frame::inertial:
        break;
    }
    return vec3::Zero();
}

} // namespace

state6 convert_velocity(const state6& rel_H, velocity_frame from, velocity_frame to, const vec3& omega_HN_H) noexcept
{
    if (from == to) return rel_H;
    state6 out = rel_H;
    const vec3 r = rel_H.head<3>();
    const vec3 v = rel_H.tail<3>();
    out.tail<3>() =
        inertial_from_rotating_velocity(r, v, convention_rate(from, omega_HN_H) - convention_rate(to, omega_HN_H));
    return out;
}

state6 relative_from_inertial(const state6& rv_C_N, const state6& rv_D_N, const lvlh_frame& frame,
                              velocity_frame velocity) noexcept
{
    const state6 d = rv_D_N - rv_C_N;
    state6 rel;
    rel.head<3>() = frame.dcm_HN * d.head<3>();
    rel.tail<3>() = frame.dcm_HN * d.tail<3>();
    return convert_velocity(rel, velocity_frame::inertial, velocity, frame.omega_HN_H);
}

state6 inertial_from_relative(const state6& rv_C_N, const state6& rel_H, const lvlh_frame& frame,
                              velocity_frame velocity) noexcept
{
    const state6 w = convert_velocity(rel_H, velocity, velocity_frame::inertial, frame.omega_HN_H);
    state6 d;
    d.head<3>() = frame.dcm_HN.transpose() * w.head<3>();
    d.tail<3>() = frame.dcm_HN.transpose() * w.tail<3>();
    return rv_C_N + d;
}

void relative_from_inertial_block(const double (&chief_N)[6][force_block_lanes],
                                  const double (&a_C_N)[3][force_block_lanes],
                                  const double (&rel_N)[6][force_block_lanes], double (&rel_w_H)[6][force_block_lanes],
                                  double (&rel_H)[6][force_block_lanes], double (&omega_x)[force_block_lanes]) noexcept
{
    static_assert(force_block_lanes == simd::width);
    constexpr std::size_t W = simd::width;
    using simd::vd;
    vd r[3], v[3], a[3], d[3], dv[3];
    for (std::size_t j = 0; j < 3; ++j) {
        r[j] = simd::load(chief_N[j], W);
        v[j] = simd::load(chief_N[3 + j], W);
        a[j] = simd::load(a_C_N[j], W);
        d[j] = simd::load(rel_N[j], W);
        dv[j] = simd::load(rel_N[3 + j], W);
    }
    const auto cross = [](const vd(&x)[3], const vd(&y)[3], vd(&z)[3]) {
        z[0] = x[1] * y[2] - x[2] * y[1];
        z[1] = x[2] * y[0] - x[0] * y[2];
        z[2] = x[0] * y[1] - x[1] * y[0];
    };
    const auto dot = [](const vd(&x)[3], const vd(&y)[3]) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
    // The frame of lvlh_from_chief: x along r, z along h = r x v, y = z x x; omega = (r (a . z) / |h|, 0, |h| / r^2).
    vd h[3], e[3][3];
    cross(r, v, h);
    const vd rn = simd::sqrt(dot(r, r)), hn = simd::sqrt(dot(h, h));
    const vd irn = 1.0 / rn, ihn = 1.0 / hn;
    for (std::size_t j = 0; j < 3; ++j) {
        e[0][j] = r[j] * irn;
        e[2][j] = h[j] * ihn;
    }
    cross(e[2], e[0], e[1]);
    const vd om_x = rn * dot(a, e[2]) * ihn, om_z = hn * (irn * irn);
    vd p[3], w[3];
    for (std::size_t i = 0; i < 3; ++i) {
        p[i] = dot(e[i], d);
        w[i] = dot(e[i], dv);
    }
    // Rotating-frame rate: w - omega x rho_H, omega = (om_x, 0, om_z).
    const vd u[3] = {w[0] + om_z * p[1], w[1] - (om_z * p[0] - om_x * p[2]), w[2] - om_x * p[1]};
    for (std::size_t i = 0; i < 3; ++i) {
        simd::store(rel_w_H[i], p[i], W);
        simd::store(rel_w_H[3 + i], w[i], W);
        simd::store(rel_H[i], p[i], W);
        simd::store(rel_H[3 + i], u[i], W);
    }
    simd::store(omega_x, om_x, W);
}

} // namespace relmc
