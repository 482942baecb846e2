// Tests of relmc/kernels/lvlh.hpp: frame axes, the two velocity conventions, round trips.
#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/lvlh.hpp"

#include <gtest/gtest.h>

using namespace relmc;

TEST(lvlh, frame_is_orthonormal_and_rate_is_h_over_r2)
{
    const elements chief{1.3156e7, 0.5, 45.0 * deg, 10.0 * deg, 30.0 * deg, 30.0 * deg};
    const state6 rv = cartesian_from_elements(chief, egm2008.mu);
    const lvlh_frame fr = lvlh_from_chief(rv);
    EXPECT_LT((fr.dcm_HN * fr.dcm_HN.transpose() - mat3::Identity()).norm(), 1e-15);
    EXPECT_NEAR(fr.dcm_HN.determinant(), 1.0, 1e-15);
    // x along r, z along h
    EXPECT_LT((fr.dcm_HN.row(0).transpose() - rv.head<3>().normalized()).norm(), 1e-15);
    // f_dot = sqrt(mu / p^3) (1 + e cos f)^2, the two-body rate of the LVLH frame.
    const double p = chief.a * (1 - chief.e * chief.e);
    const double fdot = std::sqrt(egm2008.mu / (p * p * p)) * std::pow(1 + chief.e * std::cos(chief.f), 2);
    EXPECT_NEAR(fr.omega_HN_H.z(), fdot, 1e-15 * fdot);
    EXPECT_EQ(fr.omega_HN_H.x(), 0.0);
}

// The rotating-frame rate must equal the time derivative of the LVLH coordinates: check it against a central
// difference of two-body-propagated chief and deputy.
TEST(lvlh, rotating_velocity_is_derivative_of_coordinates)
{
    const elements chief{7.0e6, 0.1, 50.0 * deg, 0.3, 0.2, 1.0};
    const state6 rvC = cartesian_from_elements(chief, egm2008.mu);
    const lvlh_frame fr = lvlh_from_chief(rvC);
    state6 rel;
    rel << 1000.0, -2000.0, 500.0, 0.3, -1.1, 0.7;
    const state6 rvD = inertial_from_relative(rvC, rel, fr, velocity_frame::rotating);
    const double h = 0.5;
    auto rel_at = [&](double dt) {
        const state6 c = kepler_propagate(rvC, egm2008.mu, dt);
        const state6 d = kepler_propagate(rvD, egm2008.mu, dt);
        return relative_from_inertial(c, d, lvlh_from_chief(c), velocity_frame::rotating);
    };
    const vec3 fd = (rel_at(h).head<3>() - rel_at(-h).head<3>()) / (2 * h);
    // Central difference error ~ h^2 |rho'''| / 6 ~ 1e-6 m/s here, plus 1e-9 m / 1 s round-off.
    EXPECT_LT((fd - rel.tail<3>()).norm(), 1e-5);
}

TEST(lvlh, conventions_round_trip)
{
    const elements chief{1.3156e7, 0.5, 45.0 * deg, 0.0, 30.0 * deg, 30.0 * deg};
    const state6 rvC = cartesian_from_elements(chief, hou2012.mu);
    const lvlh_frame fr = lvlh_from_chief(rvC);
    state6 rel;
    rel << 344.2817, 0.0, 68.8564, 0.9664, -0.4864, 0.1070;
    const state6 w = convert_velocity(rel, velocity_frame::inertial, velocity_frame::rotating, fr.omega_HN_H);
    const state6 back = convert_velocity(w, velocity_frame::rotating, velocity_frame::inertial, fr.omega_HN_H);
    EXPECT_LT((back - rel).norm(), 1e-15);
    const state6 rvD = inertial_from_relative(rvC, rel, fr, velocity_frame::inertial);
    const state6 again = relative_from_inertial(rvC, rvD, fr, velocity_frame::inertial);
    EXPECT_LT((again - rel).head<3>().norm(), 1e-8);
    EXPECT_LT((again - rel).tail<3>().norm(), 1e-11);
    // v_D - v_C on H axes equals the inertial-difference velocity.
    EXPECT_LT((fr.dcm_HN * (rvD - rvC).tail<3>() - rel.tail<3>()).norm(), 1e-11);
}
