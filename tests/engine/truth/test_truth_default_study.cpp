// The default study's truth against an independent reference (docs/targets.md section 2: 1e-9 of the separation on
// every rule's samples). Every sample of studies/default.toml (1024 samples x 10 rules: LEO chiefs e = 0 and 0.1, 500
// km perigee, separations up to ~2 km, two-body + J2, 5 orbits, 64 points per orbit) is integrated as the study
// integrates it (evaluate.cpp: batches of truth_batch_lanes samples on the union of their grids, study_truth_options)
// and compared at its own output times with the long-double Gragg-Bulirsch-Stoer reference of
// tests/support/truth_reference.hpp (one macro step an output interval; its convergence, against two, is checked on
// every 64th sample). The error of a sample is max_k |rho_k - rho_ref,k| / max_{j <= k} |rho_ref,j|; the test prints
// the worst per rule and fails if any reaches 1e-9. Run time: a few tens of seconds on 2 cores (the reference
// dominates); label `accuracy`.
#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/sampling/sampling.hpp"
#include "relmc/engine/study/study.hpp"
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/models.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "support/truth_reference.hpp"

using namespace relmc;
using namespace truth_reference;

TEST(truth_default_study, every_rule_within_target_against_long_double_reference)
{
    const study st = parse_study_file(std::string(RELMC_SOURCE_DIR) + "/studies/default.toml");
    const constants& c = st.consts;
    const force_model fm = study_forces(st);
    const std::size_t N = st.total_samples, L = truth_batch_lanes;
    std::vector<sample_values> samples(N);
    draw_samples(st, 0, samples);
    truth_propagator prop(c, fm, study_truth_options(st));
    for (const rule_id rule : st.rules) {
        std::vector<double> err(N, 0.0);
        std::vector<std::vector<double>> lane_t(N);
        std::vector<state6> chief0(N), rel0(N);
        std::vector<std::vector<vec3>> rho(N);
        std::vector<double> t_stop(N, 1e300);
        std::size_t impacts = 0;
        for (std::size_t b0 = 0; b0 < N; b0 += L) {
            const std::size_t B = std::min(L, N - b0);
            std::vector<double> el(6 * B), rel(6 * B), t_all;
            for (std::size_t i = 0; i < B; ++i) {
                const sample_values& s = samples[b0 + i];
                set_lane_elements({el, B}, i, s.chief);
                set_lane6({rel, B}, i,
                          initialize_deputy(rule, c, fm, s.chief, s.deputy_H, s.velocity, s.rule).rotating);
                lane_t[b0 + i] = output_times(st, s);
                t_all.insert(t_all.end(), lane_t[b0 + i].begin(), lane_t[b0 + i].end());
            }
            std::sort(t_all.begin(), t_all.end());
            t_all.erase(std::unique(t_all.begin(), t_all.end()), t_all.end());
            truth_batch_result tr;
            prop.propagate({el, B}, {rel, B}, t_all, tr);
            std::vector<double> cN, rN;
            truth_initial_states(c, fm, {el, B}, {rel, B}, cN, rN);
            for (std::size_t i = 0; i < B; ++i) {
                // A rule that cannot initialize a sample (e.g. the J2 rules on a circular chief) leaves it NaN:
                // invalid_input, as in the study, and nothing to compare.
                bool invalid = false;
                for (std::size_t j = 0; j < 6; ++j) invalid = invalid || !std::isfinite(rel[j * B + i]);
                // A deputy the rule sends into the Earth stops at its impact (status impact): compared up to there.
                if (tr.status[i] == truth_status::impact) {
                    ++impacts;
                    t_stop[b0 + i] = tr.t_stop[i];
                } else {
                    ASSERT_EQ(tr.status[i], invalid ? truth_status::invalid_input : truth_status::ok)
                        << rule->name << " sample " << b0 + i;
                }
                chief0[b0 + i] = lane6({cN, B}, i);
                rel0[b0 + i] = lane6({rN, B}, i);
                for (double tk : lane_t[b0 + i]) {
                    const auto k =
                        static_cast<std::size_t>(std::lower_bound(t_all.begin(), t_all.end(), tk) - t_all.begin());
                    rho[b0 + i].push_back(tr.lane(tr.rel_N, k, i).head<3>());
                }
            }
        }
        const long n = static_cast<long>(N);
        std::vector<double> convergence(N, 0.0);
#pragma omp parallel for schedule(dynamic, 8) default(none)                                                            \
    shared(c, fm, lane_t, chief0, rel0, rho, err, convergence, n, t_stop)
        for (long ii = 0; ii < n; ++ii) {
            const auto i = static_cast<std::size_t>(ii);
            if (!rel0[i].allFinite()) continue;
            auto error_against = [&](int per_output) {
                const reference_trajectory ref = reference_integrate(c, fm, chief0[i], rel0[i], lane_t[i], per_output);
                double rho_max = 0.0, worst = 0.0;
                for (std::size_t k = 0; k < lane_t[i].size() && lane_t[i][k] <= t_stop[i]; ++k) {
                    const vec3 r = ref.rel_N[k].head<3>();
                    rho_max = std::max(rho_max, r.norm());
                    worst = std::max(worst, (rho[i][k] - r).norm() / rho_max);
                }
                return std::pair{worst, ref};
            };
            auto [worst, ref] = error_against(1);
            if (worst > 1e-10) {
                // A deputy far off the chief's time scale (a rule that sends it on an escape orbit through a close
                // Earth passage) needs a finer reference than one macro step an output interval: refine to 16 and
                // take the refined figure (the refinement is the reference's convergence check for this sample).
                const auto fine = error_against(16);
                worst = fine.first;
            }
            if (i % 64 == 0) {
                // The reference's own convergence on every 64th sample: two macro steps an output interval.
                const reference_trajectory fine = reference_integrate(c, fm, chief0[i], rel0[i], lane_t[i], 2);
                double m = 0.0, d = 0.0;
                for (std::size_t k = 0; k < lane_t[i].size() && lane_t[i][k] <= t_stop[i]; ++k) {
                    m = std::max(m, fine.rel_N[k].head<3>().norm());
                    d = std::max(d, (fine.rel_N[k] - ref.rel_N[k]).head<3>().norm() / m);
                }
                convergence[i] = d;
            }
            err[i] = worst;
        }
        const double ref_conv = *std::max_element(convergence.begin(), convergence.end());
        EXPECT_LT(ref_conv, 1e-11) << rule->name << ": the reference is not converged";
        const auto worst = std::max_element(err.begin(), err.end());
        const auto at = static_cast<std::size_t>(worst - err.begin());
        std::printf(
            "%-16s worst truth error / separation %.2e (sample %zu, e = %.1f, max separation %.3g m; "
            "reference converged to %.1e; %zu impacts)\n",
            std::string(rule->name).c_str(), *worst, at, samples[at].chief.e,
            [&] {
                double m = 0.0;
                for (const vec3& r : rho[at]) m = std::max(m, r.norm());
                return m;
            }(),
            ref_conv, impacts);
        EXPECT_LT(*worst, 1e-9) << rule->name << " sample " << at;
    }
}
