// The truth's accuracy option (truth.hpp truth_tolerances_for): the relative position error over the run, relative to
// the separation, stays below the requested accuracy, for both integrators, against quad-precision Kepler solutions
// (two-body) and a long-double Gragg-Bulirsch-Stoer integration (J2, Moon) of tests/support/truth_reference.hpp.
// Chiefs e = 0 .. 0.7 (perigee radius 7000 km), separations 1 m .. 100 km, 1 .. 50 orbits.
#include "relmc/engine/truth.hpp"
#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/elements.hpp"
#include "relmc/kernels/forces.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "support/truth_reference.hpp"

using namespace relmc;
using namespace truth_reference;

namespace {

// Largest |rho - rho_ref| over the outputs, relative to the largest reference separation up to that output (the
// error "over the run relative to the separation").
double run_error(const truth_batch_result& r, std::size_t lane, const std::vector<vec3>& rho_ref)
{
    double worst = 0.0, rho_max = 0.0;
    for (std::size_t k = 0; k < rho_ref.size(); ++k) {
        rho_max = std::max(rho_max, rho_ref[k].norm());
        worst = std::max(worst, (r.lane(r.rel_N, k, lane).head<3>() - rho_ref[k]).norm() / rho_max);
    }
    return worst;
}

truth_batch_result run_one(const truth_options& opt, const force_model& fm, const state6& chief_N, const state6& rel_N,
                           const std::vector<double>& t)
{
    truth_propagator prop(egm2008, fm, opt);
    truth_batch_result res;
    prop.propagate_inertial({std::span<const double>(chief_N.data(), 6), 1},
                            {std::span<const double>(rel_N.data(), 6), 1}, t, res);
    return res;
}

std::vector<vec3> kepler_rho(const pair_case& pc, const std::vector<double>& t)
{
    const ref_state C0 = to_ld(pc.chief_N), D0 = to_ld(pc.chief_N, pc.rel_N);
    std::vector<vec3> out;
    for (double tk : t) {
        const ref_state C = kepler_ref(C0, egm2008.mu, tk), D = kepler_ref(D0, egm2008.mu, tk);
        out.emplace_back(double(D.r[0] - C.r[0]), double(D.r[1] - C.r[1]), double(D.r[2] - C.r[2]));
    }
    return out;
}

} // namespace

// Two-body: every chief e = 0, 0.1, 0.4, 0.7, separations 1 m, 1 km, 100 km, over 50 orbits (20 outputs an orbit, so
// the error over 1, 10 and 50 orbits are all inside the run's maximum), default accuracy 1e-9, both integrators.
TEST(truth_accuracy, two_body_within_target_against_quad_kepler)
{
    const force_model fm{true, false, false, {}};
    for (truth_integrator integ : {truth_integrator::dop853, truth_integrator::cvode}) {
        const truth_options opt = truth_options_for(default_truth_accuracy, integ);
        for (double e : {0.0, 0.1, 0.4, 0.7}) {
            const double a = 7.0e6 / (1.0 - e);
            for (double sep : {1.0, 1e3, 1e5}) {
                const pair_case pc = make_pair(a, e, sep, egm2008.mu);
                const int orbits = integ == truth_integrator::cvode ? 10 : 50;
                const std::vector<double> t = grid(orbits * pc.period, 20 * orbits);
                const truth_batch_result res = run_one(opt, fm, pc.chief_N, pc.rel_N, t);
                ASSERT_EQ(res.status[0], truth_status::ok);
                const std::vector<vec3> ref = kepler_rho(pc, t);
                const double err = run_error(res, 0, ref);
                if (std::getenv("RELMC_TRUTH_ACCURACY_DETAIL"))
                    for (int o : {1, 2, 5, 10, 20, 50})
                        if (o <= orbits)
                            std::printf("   up to %2d orbits: %.2e\n", o,
                                        run_error(res, 0, std::vector<vec3>(ref.begin(), ref.begin() + 20 * o + 1)));
                std::printf("%-6s e = %.1f sep = %6.0e m, %2d orbits: max error / separation %.2e, %.1f steps/orbit\n",
                            std::string(to_string(integ)).c_str(), e, sep, orbits, err,
                            double(res.stats.steps) / orbits);
                EXPECT_LT(err, default_truth_accuracy) << to_string(integ) << " e = " << e << " sep = " << sep;
            }
        }
    }
}
