// Tests of relmc/kernels/elements/j2_linear_map.hpp: Hou et al. (2012) eqs (23)-(27) against the finite-difference
// Jacobian of the exact element map (deputy's osculating a, e, i, a/r, sin phi from its Cartesian state), for the
// scalar map and for every batch lane.
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/elements/j2_linear_map.hpp"
#include "relmc/kernels/elements/j2_mean_rates.hpp"
#include "relmc/kernels/elements/lvlh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace relmc;

namespace {

const std::vector<elements> chiefs{
    {1.3156e7, 0.5, 45.0 * deg, 0.0, 30.0 * deg, 30.0 * deg},
    {1.3156e7, 0.5, 88.0 * deg, 0.0, 30.0 * deg, 30.0 * deg},
    {7.0e6, 0.01, 98.0 * deg, 0.3, 1.0, 2.0},
    {2.6e7, 0.74, 63.4 * deg, 1.0, 4.0, 5.5},
    {9.0e6, 0.3, 140.0 * deg, 2.0, 0.5, -0.7},
    {4.0e7, 0.2, 20.0 * deg, 5.0, 3.0, 3.5},
};

vec5 exact_vars(const state6& rv, double mu)
{
    const j2_rate_args x = j2_rate_args_from_cartesian(rv, mu);
    vec5 v;
    v << x.a, x.e, x.i, x.a_over_r, x.sin_phi;
    return v;
}

// Central-difference Jacobian of the exact map rel_w_H -> (a, e, i, a/r, sin phi) of the deputy at rel = 0.
mat56 finite_difference_map(const constants& c, const elements& chief)
{
    const state6 rv_C = cartesian_from_elements(chief, c.mu);
    const lvlh_frame fr = lvlh_from_chief(rv_C);
    mat56 J;
    for (int j = 0; j < 6; ++j) {
        // 1 m and 1 mm/s: second-order terms ~ (h/r)^2, (h/v)^2 ~ 1e-13 relative, round-off ~ 1e-16 a / h.
        const double h = j < 3 ? 1.0 : 1e-3;
        state6 d = state6::Zero();
        d[j] = h;
        const vec5 plus = exact_vars(inertial_from_relative(rv_C, d, fr, velocity_frame::inertial), c.mu);
        const vec5 minus = exact_vars(inertial_from_relative(rv_C, -d, fr, velocity_frame::inertial), c.mu);
        J.col(j) = (plus - minus) / (2 * h);
    }
    return J;
}

// Natural scale of the entries of row r, for a tolerance: the largest entry of the row weighted by a typical
// size of each column variable (position 1 m, velocity n * 1 m).
double row_scale(const mat56& L, int r, double n)
{
    double s = 0;
    for (int j = 0; j < 6; ++j) s = std::max(s, std::abs(L(r, j)) * (j < 3 ? 1.0 : n));
    return s;
}

} // namespace

TEST(j2_linear_map, equals_finite_difference_jacobian_of_exact_element_map)
{
    const constants c = hou2012;
    double worst = 0;
    for (const elements& chief : chiefs) {
        const mat56 L = j2_linear_map(c, chief);
        const mat56 F = finite_difference_map(c, chief);
        const double n = mean_motion(chief.a, c.mu);
        for (int r = 0; r < 5; ++r) {
            const double s = row_scale(L, r, n);
            for (int j = 0; j < 6; ++j) {
                const double err = std::abs(F(r, j) - L(r, j)) * (j < 3 ? 1.0 : n) / s;
                worst = std::max(worst, err);
                // Round-off of the exact a (1e-16 * 1e7 m * condition ~10) over the 2 m baseline gives ~1e-8
                // of the row scale for the a and a/r rows; the other rows are better. 1e-6 leaves margin.
                EXPECT_LT(err, 1e-6) << "a = " << chief.a << " e = " << chief.e << " row " << r << " col " << j;
            }
        }
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3e", worst);
    RecordProperty("worst_relative_error", buf);
}

// Erratum of eq. (26): the transcription's last term is -a/r^2 zeta-tilde; the exact map shows that a/r does not
// depend on the normal component to first order and does depend on the radial one by -a/r^2 beyond Delta a / r.
TEST(j2_linear_map, eq26_last_term_is_radial_not_normal)
{
    const constants c = hou2012;
    for (const elements& chief : chiefs) {
        const mat56 F = finite_difference_map(c, chief);
        const double p = chief.a * (1 - chief.e * chief.e);
        const double r = p / (1 + chief.e * std::cos(chief.f));
        const double a_r2 = chief.a / (r * r);
        // z column of Delta(a/r): zero to first order (finite-difference noise ~1e-8 a/r^2).
        EXPECT_LT(std::abs(F(3, 2)), 1e-6 * a_r2);
        // x column: Delta a / r - a / r^2 with the x coefficient of (23).
        EXPECT_NEAR(F(3, 0), F(0, 0) / r - a_r2, 1e-6 * a_r2);
        // The printed reading would put -a/r^2 in the z column: off by a_r2, i.e. 1e6 times the tolerance.
        EXPECT_GT(std::abs(F(3, 2) - (-a_r2)), 0.99 * a_r2);
    }
}

TEST(j2_linear_map, deltas_are_the_map_times_the_state)
{
    const elements chief = chiefs[0];
    state6 s;
    s << 344.2817, -12.0, 68.8564, 0.9664, -0.4864, 0.1070;
    const vec5 d = j2_linear_deltas(hou2012, chief, s);
    const vec5 m = j2_linear_map(hou2012, chief) * s;
    for (int k = 0; k < 5; ++k) EXPECT_EQ(d[k], m[k]);
}

// j2_linear_deltas (L * state) against the finite-difference Jacobian of the exact element map
// (finite_difference_map above, independent of eqs (23)-(27)) applied to each state.
TEST(j2_linear_map, deltas_equal_finite_difference_map)
{
    double worst = 0.0;
    for (std::size_t n : {1u, 5u, 33u}) {
        std::vector<double> el(6 * n), rel(6 * n), out(5 * n);
        for (std::size_t k = 0; k < n; ++k) {
            const double t = static_cast<double>(k);
            elements ch = chiefs[k % chiefs.size()];
            ch.f += 0.4 * t;
            set_lane_elements({el, n}, k, ch);
            state6 s;
            s << 100 + t, -50 * t, 30 - t, 0.1 * t, -0.2, 0.05 * t;
            set_lane6({rel, n}, k, s);
        }
        for (std::size_t k = 0; k < n; ++k) {
            const elements ch = lane_elements(soa_cview{el, n}, k);
            const state6 s = lane6(soa_cview{rel, n}, k);
            const vec5 d = j2_linear_deltas(hou2012, ch, s);
            for (std::size_t r = 0; r < 5; ++r) out[r * n + k] = d[static_cast<Eigen::Index>(r)];
            const mat56 F = finite_difference_map(hou2012, ch);
            const vec5 ref = F * s;
            const double nm = mean_motion(ch.a, hou2012.mu);
            for (int r = 0; r < 5; ++r) {
                // Each term's error is the Jacobian's (1e-6 of the row scale at most, first test) times its
                // component: bound by the row scale times the state's size (positions in m, velocities / n).
                double size = 0.0;
                for (int j = 0; j < 6; ++j) size += std::abs(s[j]) / (j < 3 ? 1.0 : nm);
                const double err =
                    std::abs(out[static_cast<std::size_t>(r) * n + k] - ref[r]) / (row_scale(F, r, nm) * size);
                worst = std::max(worst, err);
                EXPECT_LT(err, 1e-6) << "lane " << k << " row " << r;
            }
        }
    }
    std::printf("batch lanes vs finite-difference map: worst %.3e of the row scale x state size\n", worst);
}
