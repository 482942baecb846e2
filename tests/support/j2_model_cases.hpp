// Shared cases of the J2 model tests (test_j2_mean_elements, test_koenig_j2, test_gim_alfriend): the chiefs of the
// J2 model assessment study, a bounded formation of a given size, and a model's worst error under J2 truth next to
// the J2-free models'.
#pragma once

#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/elements/roe.hpp"
#include "relmc/kernels/models/cw.hpp"
#include "relmc/kernels/models/yamanaka_ankersen.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace relmc::test {

struct orbit_case {
    const char* name;
    elements el;
};

// LEO chiefs of studies/j2_model_assessment.toml: e from 0.001 to 0.7, perigee at least 400 km up, inclinations away
// from the critical 63.4 deg.
inline const std::vector<orbit_case> j2_chiefs{
    {"e=0.001 i=50", {6.878e6, 0.001, 50.0 * deg, 0.4, 1.0, 0.3}},
    {"e=0.05 i=98", {7.2e6, 0.05, 98.0 * deg, 2.0, 0.5, 2.0}},
    {"e=0.3 i=28.5", {9.8e6, 0.3, 28.5 * deg, -1.0, 2.0, 4.0}},
    {"e=0.7 i=40", {2.26e7, 0.7, 40.0 * deg, 0.5, -2.5, 1.0}},
};

// A formation of size ~rho m about the chief: the LVLH state (osculating convention) of the osculating ROE
// a [0, -0.8, 0.6, -0.3, 0.5, 0.4] rho / |.|; da = 0 keeps the two-body relative motion bounded (an along-track drift
// would make every linear model's error grow with the drifted distance, not with rho).
inline state6 formation(const constants& c, const elements& chief, double rho)
{
    state6 roe;
    roe << 0.0, -0.8, 0.6, -0.3, 0.5, 0.4;
    roe *= rho / (roe.norm() * chief.a);
    return lvlh_from_roe(c.mu, chief, roe);
}

// Worst position error / rho over `orbits` orbits (40 outputs) under the engine's J2 truth of the formation of size
// rho: of the model under test, of yamanaka_ankersen and of cw.
struct j2_truth_errors {
    double model = 0.0;
    double yamanaka_ankersen = 0.0;
    double cw = 0.0;
};
template <class Predict>
j2_truth_errors worst_errors_under_j2_truth(Predict model_predict, const constants& c, const elements& chief,
                                            double rho, double orbits)
{
    force_model fm;
    fm.j2 = true;
    const double n = mean_motion(chief.a, c.mu);
    // The truth takes the rotating-frame rate, the models the osculating convention (models.hpp).
    const lvlh_frame fr = lvlh_from_chief(c, fm, 0.0, cartesian_from_elements(chief, c.mu));
    const state6 rel0 = formation(c, chief, rho);
    const state6 rel_rot = convert_velocity(rel0, velocity_frame::osculating, velocity_frame::rotating, fr.omega_HN_H);
    std::vector<double> t;
    for (int k = 0; k <= 40; ++k) t.push_back(orbits * two_pi / n * k / 40.0);
    const truth_trajectory tr = truth_propagate(c, fm, chief, rel_rot, t);
    EXPECT_EQ(tr.status, truth_status::ok);
    j2_truth_errors e;
    for (std::size_t k = 0; k < t.size(); ++k) {
        auto err = [&](const state6& s) { return (s - tr.rel_H[k]).head<3>().norm() / rho; };
        e.model = std::max(e.model, err(model_predict(c, chief, rel0, t[k])));
        e.yamanaka_ankersen =
            std::max(e.yamanaka_ankersen, err(predict(yamanaka_ankersen_model, c, chief, rel0, t[k])));
        e.cw = std::max(e.cw, err(predict(cw_model, c, chief, rel0, t[k])));
    }
    return e;
}

} // namespace relmc::test
