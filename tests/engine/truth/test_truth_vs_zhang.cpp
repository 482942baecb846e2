// Two-body truth (engine/include/relmc/engine/truth/truth.hpp) against Zhang's exact solution
// (kernels/include/relmc/kernels/models/zhang_exact.hpp), circular chief: docs/targets.md section 2, "two-body truth
// equals zhang_exact ... to <= 1e-9 of the separation after 10 orbits".
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/models/zhang_exact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace relmc;

TEST(truth_vs_zhang_exact, two_body_truth_equals_zhang_exact_after_ten_orbits)
{
    const elements chief{7.0e6, 0.0, 51.6 * deg, 0.3, 0.0, 1.1};
    const double T = two_pi / mean_motion(chief.a, egm2008.mu);
    std::vector<double> t;
    for (int k = 0; k <= 40; ++k) t.push_back(10.0 * T * k / 40.0);
    force_model two_body; // two-body only
    for (double rho : {1.0, 1.0e3, 1.0e5}) {
        // A deputy on a bounded-ish orbit (near the CW no-drift condition) and one that drifts.
        for (double vy_factor : {-2.0, -1.5}) {
            const double n = mean_motion(chief.a, egm2008.mu);
            state6 rel0;
            rel0 << 0.6 * rho, -0.3 * rho, 0.7 * rho, 0.2 * n * rho, vy_factor * n * 0.6 * rho, 0.1 * n * rho;
            const truth_trajectory tr = truth_propagate(egm2008, two_body, chief, rel0, t);
            ASSERT_EQ(tr.status, truth_status::ok);
            double worst = 0.0, scale = 0.0;
            for (std::size_t k = 0; k < t.size(); ++k) {
                // Long-double form of eqs (6)-(8): the double form cannot resolve 1e-9 of a 1 m separation,
                // because (8a) forms x as an R0-sized term minus R0 (see zhang_exact.hpp).
                const state6 z = zhang_exact_predict_extended(egm2008, chief, rel0, t[k]);
                worst = std::max(worst, (tr.rel_H[k].head<3>() - z.head<3>()).norm());
                scale = std::max(scale, z.head<3>().norm());
            }
            // 1e-9 of the largest separation reached: the requirement of docs/targets.md section 2; truth's default
            // tolerances keep the relative state to ~1e-10 (test_truth) and the long-double reference to ~5e-10 of rho.
            EXPECT_LT(worst, 1e-9 * scale) << "rho " << rho << " vy factor " << vy_factor << ": " << worst / scale;
            RecordProperty("rel_err_rho_" + std::to_string(static_cast<long>(rho)), std::to_string(worst / scale));
        }
    }
}
