#include "relmc/kernels/elements/roe.hpp"

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/elements/lvlh.hpp"

#include <cmath>

namespace relmc {

state6 roe_from_elements(const elements& chief, const elements& deputy) noexcept
{
    const double u_c = mean_from_true(chief.f, chief.e) + chief.argp;
    const double u_d = mean_from_true(deputy.f, deputy.e) + deputy.argp;
    const double d_raan = std::remainder(deputy.raan - chief.raan, two_pi);
    state6 roe;
    roe[0] = (deputy.a - chief.a) / chief.a;
    roe[1] = std::remainder(u_d - u_c + d_raan * std::cos(chief.i), two_pi);
    roe[2] = deputy.e * std::cos(deputy.argp) - chief.e * std::cos(chief.argp);
    roe[3] = deputy.e * std::sin(deputy.argp) - chief.e * std::sin(chief.argp);
    roe[4] = deputy.i - chief.i;
    roe[5] = d_raan * std::sin(chief.i);
    return roe;
}

elements elements_from_roe(const elements& chief, const state6& roe) noexcept
{
    elements d;
    d.a = chief.a * (1.0 + roe[0]);
    const double ex = chief.e * std::cos(chief.argp) + roe[2];
    const double ey = chief.e * std::sin(chief.argp) + roe[3];
    d.e = std::hypot(ex, ey);
    // argp near the chief's (a circular deputy gets the chief's, which keeps M continuous).
    d.argp = d.e > 0.0 ? chief.argp + std::remainder(std::atan2(ey, ex) - chief.argp, two_pi) : chief.argp;
    d.i = chief.i + roe[4];
    const double d_raan = roe[5] / std::sin(chief.i);
    d.raan = chief.raan + d_raan;
    const double u_d = mean_from_true(chief.f, chief.e) + chief.argp + roe[1] - d_raan * std::cos(chief.i);
    d.f = true_from_mean(u_d - d.argp, d.e);
    return d;
}

state6 roe_from_lvlh(double mu, const elements& chief, const state6& rel_H) noexcept
{
    const state6 rv_c = cartesian_from_elements(chief, mu);
    const state6 rv_d = inertial_from_relative(rv_c, rel_H, lvlh_from_elements(chief, mu), velocity_frame::osculating);
    return roe_from_elements(chief, elements_from_cartesian(rv_d, mu));
}

state6 lvlh_from_roe(double mu, const elements& chief, const state6& roe) noexcept
{
    const state6 rv_c = cartesian_from_elements(chief, mu);
    const state6 rv_d = cartesian_from_elements(elements_from_roe(chief, roe), mu);
    return relative_from_inertial(rv_c, rv_d, lvlh_from_elements(chief, mu), velocity_frame::osculating);
}

namespace {

// d rv_N / d (a, e, i, raan, argp, M) of a two-body orbit, columns in that order.
mat6 cartesian_partials(double mu, const elements& el) noexcept
{
    const double a = el.a, e = el.e;
    const double eta = std::sqrt((1.0 - e) * (1.0 + e));
    const double n = std::sqrt(mu / (a * a * a));
    const double E = eccentric_from_true(el.f, e);
    const double sE = std::sin(E), cE = std::cos(E);
    const double D = 1.0 - e * cE;
    const double dE_de = sE / D; // at fixed M
    // e-partials at fixed M of the perifocal position a (cos E - e, eta sin E) and velocity n a (-sin E, eta cos E) /
    // D.
    const double dX = -a * sE * dE_de - a;
    const double dY = -a * e / eta * sE + a * eta * cE * dE_de;
    const double dD = -cE + e * sE * dE_de; // d D / d e
    const double dXd = -n * a * (cE * dE_de * D - sE * dD) / (D * D);
    const double dYd = n * a * (-e / eta * cE / D + eta * (-sE * dE_de * D - cE * dD) / (D * D));

    const state6 rv = cartesian_from_elements(el, mu);
    const vec3 r = rv.head<3>(), v = rv.tail<3>();
    // Perifocal axes in N: P (perigee), Q (90 deg ahead), from the rotation of the elements.
    const double cO = std::cos(el.raan), sO = std::sin(el.raan), ci = std::cos(el.i), si = std::sin(el.i);
    const double cw = std::cos(el.argp), sw = std::sin(el.argp);
    const vec3 P(cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si);
    const vec3 Q(-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si);
    const vec3 h_hat = P.cross(Q);
    const vec3 node(cO, sO, 0.0);
    const vec3 Z = vec3::UnitZ();
    const double rn = r.norm();

    mat6 J;
    J.col(0) << r / a, -0.5 * v / a;                 // a at fixed M
    J.col(1) << dX * P + dY * Q, dXd * P + dYd * Q;  // e at fixed M
    J.col(2) << node.cross(r), node.cross(v);        // i: turn about the node line
    J.col(3) << Z.cross(r), Z.cross(v);              // raan: turn about Z
    J.col(4) << h_hat.cross(r), h_hat.cross(v);      // argp: turn in the plane
    J.col(5) << v / n, -mu * r / (n * rn * rn * rn); // M: d/dt over n
    return J;
}

} // namespace

mat6 lvlh_from_roe_matrix(double mu, const elements& chief) noexcept
{
    const double e = chief.e, w = chief.argp, ci = std::cos(chief.i), si = std::sin(chief.i);
    // d (a, e, i, raan, argp, M) / d roe.
    mat6 K = mat6::Zero();
    K(0, 0) = chief.a;
    K(1, 2) = std::cos(w);
    K(1, 3) = std::sin(w);
    K(2, 4) = 1.0;
    K(3, 5) = 1.0 / si;
    K(4, 2) = -std::sin(w) / e;
    K(4, 3) = std::cos(w) / e;
    K(5, 1) = 1.0;
    K(5, 2) = -K(4, 2);
    K(5, 3) = -K(4, 3);
    K(5, 5) = -ci / si;
    // d rel_H / d rv_D at rel = 0: positions dcm_HN, velocities dcm_HN minus omega x (osculating rate).
    const lvlh_frame fr = lvlh_from_elements(chief, mu);
    mat3 W;
    W << 0.0, -fr.omega_HN_H.z(), 0.0, fr.omega_HN_H.z(), 0.0, 0.0, 0.0, 0.0, 0.0;
    mat6 L = mat6::Zero();
    L.topLeftCorner<3, 3>() = fr.dcm_HN;
    L.bottomRightCorner<3, 3>() = fr.dcm_HN;
    L.bottomLeftCorner<3, 3>() = -W * fr.dcm_HN;
    return L * cartesian_partials(mu, chief) * K;
}

mat6 roe_from_lvlh_matrix(double mu, const elements& chief) noexcept
{
    return lvlh_from_roe_matrix(mu, chief).inverse();
}

} // namespace relmc
