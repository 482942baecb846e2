// The batch path of a J2 mean-element model (koenig_j2, its drag variants, gim_alfriend: vector lanes, e.g.
// kernels/src/models/koenig_j2_lanes.hpp) against a scalar reference built from the public scalar functions, over a
// spread of chiefs (e 0 .. 0.7, i 10 .. 140 deg away from the critical inclinations, all angles) and times (0 .. 15
// orbits), in one batch that also holds invalid lanes (a NaN relative state, a chief with e = 1.5): the valid lanes
// within a stated distance of the reference, every invalid lane NaN, and every valid lane the bits it has alone (an
// invalid neighbour changes nothing).
//
// Distances are in rounding units of the quantities the model subtracts: the relative position is the difference of
// two inertial positions of size a, so its rounding is ~eps a (eps = 2^-52) per operation; the velocity's is ~eps v
// with v = sqrt(mu / a). The scalar code also carries the mean anomaly unreduced, M0 + n t, whose rounding ulp(M)
// ~ eps |n t| moves both spacecraft along-track, so the distances are taken relative to 1 + n t / (2 pi) (one plus
// the orbits elapsed): the check reports the worst of |dr| / (eps a (1 + n t / 2 pi)) and the same of |dv| / (eps v)
// (printed) and fails above the caller's bounds.
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/core/types.hpp"

#include "support/model_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

namespace relmc::test {

struct batch_case {
    elements chief;
    state6 rel0;
    bool valid;
};

// The spread: for each e in es and each inclination, a chief with random angles and a random relative state of
// rel_scale m; every fifth lane an invalid one.
inline std::vector<batch_case> j2_batch_cases(const constants& c, const std::vector<double>& es, double rel_scale,
                                              std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<batch_case> cases;
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    for (double e : es)
        for (double i_deg : {10.0, 51.6, 98.0, 140.0}) {
            const double a = (6.878e6 + 2e5 * u(rng)) / (1.0 - e);
            const elements ch{a, e, i_deg * deg, two_pi * u(rng), two_pi * u(rng), two_pi * u(rng)};
            cases.push_back({ch, random_rel(rng, mean_motion(a, c.mu), rel_scale), true});
            if (cases.size() % 5 == 4) {
                batch_case bad = cases.back();
                if (cases.size() % 10 == 4) {
                    bad.rel0[1] = nan;
                } else {
                    bad.chief.e = 1.5;
                }
                bad.valid = false;
                cases.push_back(bad);
            }
        }
    return cases;
}

struct batch_distance {
    double position = 0.0; //!< [eps a (1 + n t / 2 pi)] worst |dr|
    double velocity = 0.0; //!< [eps v (1 + n t / 2 pi)] worst |dv|
    double relative = 0.0; //!< [-] worst |dr| / |r_ref| and |dv| / |v_ref|
};

// The bounds of expect_batch_near_reference: on the distances in rounding units, and (if > 0) on the distances
// relative to the reference state's position and velocity norms instead.
struct batch_bounds {
    double position = 0.0;
    double velocity = 0.0;
    double relative = 0.0;
};

// The model m (options opt, lane inputs inputs: needs.size() x n or empty) on the cases at times t in one batch,
// against reference(case, t) for the valid lanes.
template <class Reference>
batch_distance expect_batch_near_reference(const model_entry& m, const constants& c,
                                           const std::vector<batch_case>& cases, const std::vector<double>& t,
                                           Reference reference, const batch_bounds& bound,
                                           const std::vector<double>& opt = {})
{
    const std::size_t n = cases.size();
    std::vector<double> chief(6 * n), rel(6 * n), out(6 * n * t.size());
    for (std::size_t i = 0; i < n; ++i) {
        set_lane_elements({chief, n}, i, cases[i].chief);
        set_lane6({rel, n}, i, cases[i].rel0);
    }
    predict_batch_times(m, c, soa_cview{chief, n}, soa_cview{rel, n}, t, out, opt);
    constexpr double eps = std::numeric_limits<double>::epsilon();
    batch_distance worst;
    for (std::size_t i = 0; i < n; ++i) {
        const batch_case& bc = cases[i];
        for (std::size_t k = 0; k < t.size(); ++k) {
            state6 s;
            for (int j = 0; j < 6; ++j) s[j] = out[(6 * k + static_cast<std::size_t>(j)) * n + i];
            if (!bc.valid) {
                EXPECT_TRUE(s.array().isNaN().all()) << m.name << " invalid lane " << i << ": " << s.transpose();
                continue;
            }
            const state6 alone = predict(m, c, bc.chief, bc.rel0, t[k], opt);
            for (int j = 0; j < 6; ++j)
                EXPECT_EQ(bits_of(s[j]), bits_of(alone[j]))
                    << m.name << " lane " << i << " t " << t[k] << " comp " << j;
            const state6 ref = reference(bc, t[k]);
            const double a = bc.chief.a, v = std::sqrt(c.mu / a);
            const double orbits = 1.0 + mean_motion(a, c.mu) * t[k] / two_pi;
            const double dr = (s - ref).head<3>().norm() / (eps * a * orbits);
            const double dv = (s - ref).tail<3>().norm() / (eps * v * orbits);
            const double relative = std::max((s - ref).head<3>().norm() / ref.head<3>().norm(),
                                             (s - ref).tail<3>().norm() / ref.tail<3>().norm());
            const bool ok =
                bound.relative > 0.0 ? relative <= bound.relative : dr <= bound.position && dv <= bound.velocity;
            EXPECT_TRUE(ok) << m.name << " lane " << i << " e " << bc.chief.e << " i " << bc.chief.i / deg << " t "
                            << t[k] << ": " << dr << " eps a, " << dv << " eps v, relative " << relative << "\nbatch "
                            << s.transpose() << "\nref   " << ref.transpose();
            worst.position = std::max(worst.position, dr);
            worst.velocity = std::max(worst.velocity, dv);
            worst.relative = std::max(worst.relative, relative);
        }
    }
    std::printf("%s: batch vs scalar reference, worst |dr| %.3g eps a, |dv| %.3g eps v (per orbit elapsed), relative "
                "%.3g, over %zu lanes x %zu times\n",
                std::string(m.name).c_str(), worst.position, worst.velocity, worst.relative, n, t.size());
    return worst;
}

} // namespace relmc::test
