// Tests of reproducible sampling: determinism and split-independence of draw_sample, Latin hypercube strata,
// Sobol points against the published sequence and its net properties, Owen scrambling, the normal quantile, and
// sample moments of every method.
#include "relmc/engine/sampling/sampling.hpp"

#include "relmc/kernels/elements/lvlh.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>
#include <set>
#include <string>

using namespace relmc;

namespace {

// A study with one or more distributed parameters; `chief` and `deputy` bodies are substituted.
std::string make_study(std::string_view method, std::uint64_t seed, std::uint64_t samples, std::string_view chief,
                       std::string_view deputy, std::string_view extra_sampling = "")
{
    return fmt::format(R"([study]
name = "s"
seed = {}
samples = {}

[sampling]
method = "{}"
{}

[chief]
{}

[deputy]
{}

[initializations]
rules = ["given", "hill_circle"]

[models]
list = ["cw"]

[time]
orbits = 2
points_per_orbit = 8
)",
                       seed, samples, method, extra_sampling, chief, deputy);
}

constexpr std::string_view chief_dist = R"(a_m = {dist = "uniform", min = 7.0e6, max = 7.2e6}
e = {dist = "normal", mean = 0.01, sd = 0.004, min = 0.0, max = 0.03}
i_deg = 45.0
f_deg = {dist = "uniform", min = 0.0, max = 360.0})";

constexpr std::string_view deputy_dist = R"(x_m = {dist = "uniform", min = -1000.0, max = 1000.0}
y_m = {dist = "normal", mean = 3.0, sd = 2.0}
vz_mps = 0.5
rho_m = {dist = "uniform", min = 10.0, max = 20.0})";

bool same_sample(const sample_values& a, const sample_values& b)
{
    return a.index == b.index && a.sweep_point == b.sweep_point && a.draw == b.draw &&
           std::memcmp(a.value.data(), b.value.data(), sizeof(a.value)) == 0 && a.deputy_H == b.deputy_H &&
           a.chief.a == b.chief.a && a.chief.e == b.chief.e && a.chief.f == b.chief.f &&
           a.rule.values == b.rule.values && a.deputy_given == b.deputy_given;
}

const std::array<std::string_view, 3> methods{"random", "lhs", "sobol"};

} // namespace

// Every per-sample rule input (models.hpp rule_inputs) is carried by a [deputy] parameter of the catalogue with its
// key, its own unit, and is read by at least one registered rule; the rules' needs name only declared inputs.
TEST(sampling, every_rule_input_is_a_deputy_parameter)
{
    for (std::size_t k = 0; k < rule_inputs.size(); ++k) {
        const rule_input_info& q = rule_inputs[k];
        EXPECT_EQ(static_cast<std::size_t>(q.id), k) << q.key; // rule_params indexes by id
        EXPECT_EQ(rule_input_from_key(q.key), q.id) << q.key;
        const param_info& p = info(param_of(q.id));
        EXPECT_EQ(p.section, "deputy") << q.key;
        EXPECT_EQ(p.key, q.key);
        EXPECT_EQ(p.unit, q.unit) << q.key;
        bool read = false;
        for (const rule_id r : rule_registry()) read = read || rule_needs(*r, q.id);
        EXPECT_TRUE(read) << q.key << " is read by no rule";
    }
    EXPECT_EQ(rule_input_from_key("a_m"), std::nullopt);
    EXPECT_EQ(param_from_key("deputy", "rho_m"), param_id::rho);
    EXPECT_EQ(param_from_key("chief", "rho_m"), std::nullopt);
}

TEST(sampling, same_seed_same_samples_and_another_seed_other_samples)
{
    for (auto m : methods) {
        const study s1 = parse_study_text(make_study(m, 123, 64, chief_dist, deputy_dist), "a.toml");
        const study s2 = parse_study_text(make_study(m, 123, 64, chief_dist, deputy_dist), "b.toml");
        const study s3 = parse_study_text(make_study(m, 124, 64, chief_dist, deputy_dist), "c.toml");
        int differ = 0;
        for (std::uint64_t i = 0; i < s1.total_samples; ++i) {
            EXPECT_TRUE(same_sample(draw_sample(s1, i), draw_sample(s2, i))) << m << " " << i;
            differ += draw_sample(s1, i)[param_id::x] != draw_sample(s3, i)[param_id::x];
        }
        EXPECT_EQ(differ, 64) << m; // a 1-in-2^52 coincidence per sample could break this; none expected
    }
}

TEST(sampling, a_sample_does_not_depend_on_how_the_run_is_split)
{
    for (auto m : methods) {
        const study st = parse_study_text(make_study(m, 9, 100, chief_dist, deputy_dist), "a.toml");
        std::vector<sample_values> loop(st.total_samples);
        for (std::uint64_t i = 0; i < st.total_samples; ++i) loop[i] = draw_sample(st, i);
        // Backwards, alone, and in chunks of 7 through draw_samples: bit-identical.
        for (std::uint64_t i = st.total_samples; i-- > 0;) EXPECT_TRUE(same_sample(draw_sample(st, i), loop[i]));
        std::vector<sample_values> chunk(7);
        for (std::uint64_t first = 0; first + chunk.size() <= st.total_samples; first += chunk.size()) {
            draw_samples(st, first, chunk);
            for (std::size_t j = 0; j < chunk.size(); ++j) EXPECT_TRUE(same_sample(chunk[j], loop[first + j]));
        }
    }
}

TEST(sampling, sweep_is_a_full_factorial_with_common_random_numbers)
{
    const std::string deputy = R"(x_m = {dist = "uniform", min = -1.0, max = 1.0}
rho_m = {grid = "log", from = 1.0, to = 100.0, count = 3})";
    const study st = parse_study_text(make_study("lhs", 5, 4, "a_m = [7.0e6, 8.0e6]\ne = 0.01", deputy), "a.toml");
    ASSERT_EQ(st.sweep_points, 6U);
    ASSERT_EQ(st.total_samples, 24U);
    const std::vector<double> a{7.0e6, 8.0e6};
    const std::vector<double> rho{1.0, 10.0, 100.0};
    for (std::uint64_t i = 0; i < st.total_samples; ++i) {
        const sample_values s = draw_sample(st, i);
        const std::uint64_t g = i / 4;
        EXPECT_EQ(s.sweep_point, g);
        EXPECT_EQ(s.draw, i % 4);
        // Canonical order a before rho; the last swept parameter varies fastest.
        EXPECT_EQ(s.chief.a, a[g / 3]);
        EXPECT_EQ(s.rule[rule_input::rho], rho[g % 3]);
        EXPECT_EQ(sweep_coordinates(st, g), (std::vector<std::size_t>{g / 3, g % 3}));
        // Draw k is the same at every sweep point.
        EXPECT_EQ(s[param_id::x], draw_sample(st, i % 4)[param_id::x]);
    }
}

TEST(sampling, sample_fields_follow_the_study)
{
    const study st = parse_study_text(
        make_study("random", 1, 8, "hp_m = 500e3\ne = 0.1\nf_deg = {dist = \"uniform\", min = 0, max = 10}",
                   "x_m = 5\nvy_mps = {dist = \"normal\", mean = 0, sd = 1}\nrho_m = 50\nvelocity = \"inertial\""),
        "a.toml");
    for (std::uint64_t i = 0; i < st.total_samples; ++i) {
        const sample_values s = draw_sample(st, i);
        // a from the perigee altitude: r_p = a (1 - e) = R_E + hp.
        EXPECT_EQ(s.chief.a, (st.consts.r_e + 500e3) / (1.0 - 0.1));
        EXPECT_EQ(s[param_id::hp], 500e3);
        EXPECT_EQ(s.chief.e, 0.1);
        EXPECT_GE(s.chief.f, 0.0);
        EXPECT_LE(s.chief.f, 10.0 * deg);
        EXPECT_EQ(s.deputy_H[0], 5.0);
        EXPECT_EQ(s.deputy_H[1], 0.0);
        EXPECT_EQ(s.deputy_given, (std::array<bool, 6>{true, false, false, false, true, false}));
        EXPECT_EQ(s.velocity, velocity_frame::inertial);
        EXPECT_EQ(s.rule[rule_input::rho], 50.0);

        // Inertial difference -> rotating rate (the models' osculating one, and the true rate of a two-body chief):
        // v = w - omega x rho with omega = (0, 0, h / r^2) for a two-body chief (h = sqrt(mu p), r = p / (1 + e cos
        // f)); independent of lvlh.hpp.
        const double p = s.chief.a * (1.0 - s.chief.e * s.chief.e);
        const double r = p / (1.0 + s.chief.e * std::cos(s.chief.f));
        const double w = std::sqrt(st.consts.mu * p) / (r * r);
        const state6 rot =
            initialize_deputy(&given_init, st.consts, force_model{}, s.chief, s.deputy_H, s.velocity, s.rule)
                .osculating;
        // Rounding of a product of O(1e-3 rad/s x 5 m): 1e-15 m/s absolute is a few ulp.
        EXPECT_NEAR(rot[3], s.deputy_H[3] + w * s.deputy_H[1], 1e-15);
        EXPECT_NEAR(rot[4], s.deputy_H[4] - w * s.deputy_H[0], 1e-15);
        EXPECT_EQ(rot[5], s.deputy_H[5]);
        EXPECT_TRUE(rot.head<3>() == s.deputy_H.head<3>());

        // Output times: orbits * points_per_orbit + 1 points ending at orbits periods (rounding: a few ulp).
        const auto t = output_times(st, s);
        ASSERT_EQ(t.size(), 17U);
        EXPECT_EQ(t.front(), 0.0);
        const double period = 2.0 * pi * std::sqrt(std::pow(s.chief.a, 3) / st.consts.mu);
        EXPECT_NEAR(t.back(), 2.0 * period, 1e-14 * period);
    }
}

// The /samples table records the drawn deputy in both conventions through initialize_deputy(given): an
// inertial-convention sample keeps its drawn state as the inertial one, and the rotating state it gives maps back to
// the drawn inertial one when read as a rotating-convention input (to rounding: a few ulp of |omega x rho|).
TEST(sampling, drawn_state_conventions_invert)
{
    const study st = parse_study_text(make_study("random", 3, 8, chief_dist, deputy_dist), "a.toml");
    force_model fm;
    fm.j2 = true;
    for (std::uint64_t i = 0; i < st.total_samples; ++i) {
        const sample_values s = draw_sample(st, i);
        const initial_relative_state w =
            initialize_deputy(&given_init, st.consts, fm, s.chief, s.deputy_H, velocity_frame::inertial, s.rule);
        EXPECT_TRUE(w.inertial == s.deputy_H);
        const initial_relative_state back =
            initialize_deputy(&given_init, st.consts, fm, s.chief, w.rotating, velocity_frame::rotating, s.rule);
        EXPECT_TRUE(back.inertial.head<3>() == s.deputy_H.head<3>());
        const double scale = 1e-3 * s.deputy_H.head<3>().norm(); // [m/s] |omega x rho| with n ~ 1e-3 rad/s
        for (int j = 3; j < 6; ++j) EXPECT_NEAR(back.inertial[j], s.deputy_H[j], 1e-14 * scale + 1e-17) << j;
        EXPECT_GT((w.rotating.tail<3>() - s.deputy_H.tail<3>()).norm(), 1e-2 * scale) << "conventions differ";
        const double period = chief_period(s, st.consts);
        EXPECT_NEAR(period, output_times(st, s).back() / static_cast<double>(st.time.orbits), 1e-15 * period);
    }
}

TEST(sampling, keyed_permutation_is_a_bijection)
{
    for (std::uint64_t n : {1ULL, 2ULL, 3ULL, 5ULL, 64ULL, 1000ULL, 4097ULL}) {
        std::vector<std::uint64_t> img(n);
        for (std::uint64_t k = 0; k < n; ++k) img[k] = keyed_permutation(k, n, 77, 3);
        std::vector<std::uint64_t> sorted = img;
        std::sort(sorted.begin(), sorted.end());
        for (std::uint64_t k = 0; k < n; ++k) ASSERT_EQ(sorted[k], k) << "n = " << n;
        if (n >= 64) {
            // Not the identity, and another key gives another permutation.
            std::uint64_t fixed = 0, same = 0;
            for (std::uint64_t k = 0; k < n; ++k) {
                fixed += img[k] == k;
                same += keyed_permutation(k, n, 78, 3) == img[k];
            }
            // A random permutation has 1 fixed point on average (Poisson); 10 would be a 1e-7 event.
            EXPECT_LT(fixed, 10U) << n;
            EXPECT_LT(same, 10U) << n;
        }
    }
}

TEST(sampling, latin_hypercube_puts_one_draw_in_each_stratum)
{
    for (std::uint64_t n : {1ULL, 7ULL, 1000ULL, 1024ULL}) {
        const study st = parse_study_text(make_study("lhs", 31, n, chief_dist, deputy_dist), "a.toml");
        ASSERT_EQ(st.random.size(), 6U);
        for (param_id id : st.random) {
            std::vector<int> hits(n, 0);
            for (std::uint64_t k = 0; k < n; ++k) {
                const double u = unit_draw(st, k, id);
                ASSERT_GT(u, 0.0);
                ASSERT_LT(u, 1.0);
                hits[static_cast<std::size_t>(std::floor(u * static_cast<double>(n)))]++;
            }
            EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; }))
                << "n = " << n << " parameter " << info(id).key;
        }
    }
}

// Published first points of the Sobol sequence with Joe-Kuo direction numbers, Gray-code order, point 0 = origin:
// the output of Joe & Kuo's sobol.cc (https://web.maths.unsw.edu.au/~fkuo/sobol/) and of
// scipy.stats.qmc.Sobol(d, scramble=False) (scipy documentation example, 2 dimensions); dimension 3 checked by hand
// from m = (1, 3), a = 1: V = 0.5, 0.75, 0.375.
TEST(sampling, sobol_first_points_match_the_published_sequence)
{
    const double expected[8][3] = {{0.0, 0.0, 0.0},       {0.5, 0.5, 0.5},       {0.75, 0.25, 0.25},
                                   {0.25, 0.75, 0.75},    {0.375, 0.375, 0.625}, {0.875, 0.875, 0.125},
                                   {0.625, 0.125, 0.875}, {0.125, 0.625, 0.375}};
    for (unsigned k = 0; k < 8; ++k)
        for (unsigned d = 0; d < 3; ++d)
            EXPECT_EQ(static_cast<double>(sobol_u32(k, d)) * 0x1p-32, expected[k][d]) << k << " " << d;
}

TEST(sampling, sobol_direction_numbers_and_recursion)
{
    for (unsigned d = 0; d < sobol_max_dims; ++d) {
        const auto& V = sobol_directions(d);
        // m_b = V_b 2^b / 2^32 is odd and < 2^b for every b (Sobol 1967; Bratley & Fox 1988).
        for (unsigned b = 0; b < 32; ++b) {
            const std::uint32_t m = V[b] >> (31 - b);
            EXPECT_EQ(m & 1U, 1U) << d << " " << b;
            EXPECT_EQ(static_cast<std::uint64_t>(m) << (31 - b), V[b]) << d << " " << b;
        }
        // The closed form (XOR over the bits of gray(k)) equals the Antonov-Saleev recursion
        // x_{k+1} = x_k ^ V_{c}, c = index of the lowest zero bit of k.
        std::uint32_t x = 0;
        for (std::uint64_t k = 0; k < (1U << 14); ++k) {
            ASSERT_EQ(sobol_u32(k, d), x) << d << " " << k;
            x ^= V[static_cast<unsigned>(std::countr_one(k))];
        }
    }
}

namespace {

// Every elementary interval of length 2^-m of [0, 1) holds exactly one of the 2^m values.
bool one_per_cell(const std::vector<std::uint32_t>& x, unsigned m)
{
    std::vector<int> hits(std::size_t{1} << m, 0);
    for (auto v : x) hits[v >> (32 - m)]++;
    return std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; });
}

// (0, m, 2)-net in base 2: every box 2^-b1 x 2^-b2 with b1 + b2 = m holds exactly one point.
bool is_0m2_net(const std::vector<std::uint32_t>& x, const std::vector<std::uint32_t>& y, unsigned m)
{
    for (unsigned b1 = 0; b1 <= m; ++b1) {
        const unsigned b2 = m - b1;
        std::vector<int> hits(std::size_t{1} << m, 0);
        for (std::size_t k = 0; k < x.size(); ++k) {
            const std::uint64_t cx = b1 == 0 ? 0 : x[k] >> (32 - b1);
            const std::uint64_t cy = b2 == 0 ? 0 : y[k] >> (32 - b2);
            hits[(cx << b2) | cy]++;
        }
        if (!std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) return false;
    }
    return true;
}

} // namespace

TEST(sampling, sobol_and_owen_scrambled_sobol_keep_the_net_properties)
{
    constexpr unsigned m = 10;
    std::vector<std::vector<std::uint32_t>> plain(sobol_max_dims), owen(sobol_max_dims);
    for (unsigned d = 0; d < sobol_max_dims; ++d)
        for (std::uint64_t k = 0; k < (1U << m); ++k) {
            plain[d].push_back(sobol_u32(k, d));
            owen[d].push_back(owen_scramble(plain[d].back(), 1000 + d));
        }
    for (unsigned d = 0; d < sobol_max_dims; ++d) {
        EXPECT_TRUE(one_per_cell(plain[d], m)) << d; // each coordinate of a Sobol sequence is a (0, 1)-sequence
        EXPECT_TRUE(one_per_cell(owen[d], m)) << d;  // Owen scrambling maps elementary intervals onto such
    }
    // The first two dimensions form a (0, 2)-sequence (Sobol 1967): every 2^m-point prefix is a (0, m, 2)-net.
    EXPECT_TRUE(is_0m2_net(plain[0], plain[1], m));
    EXPECT_TRUE(is_0m2_net(owen[0], owen[1], m));

    // Owen scrambling is not a digital shift: x ^ scramble(x) varies from point to point, and depends on the key.
    std::set<std::uint32_t> shifts;
    int same = 0;
    for (std::uint64_t k = 0; k < (1U << m); ++k) {
        shifts.insert(plain[0][k] ^ owen[0][k]);
        same += owen_scramble(plain[0][k], 1000) == owen_scramble(plain[0][k], 2000);
    }
    EXPECT_GT(shifts.size(), 100U);
    EXPECT_LT(same, 5); // two independent scramblings agree on all 32 digits with probability ~ 2^-32 per point
}

TEST(sampling, sobol_unit_draws_through_a_study)
{
    const study plain = parse_study_text(make_study("sobol", 5, 64, chief_dist, deputy_dist, "scramble = false"), "a");
    const study owen1 = parse_study_text(make_study("sobol", 5, 64, chief_dist, deputy_dist), "b");
    const study owen2 = parse_study_text(make_study("sobol", 6, 64, chief_dist, deputy_dist), "c");
    for (std::uint64_t k = 0; k < 64; ++k) {
        for (std::size_t d = 0; d < plain.random.size(); ++d) {
            const param_id id = plain.random[d];
            // Unscrambled: the centre of the finest cell of coordinate d of point k.
            EXPECT_EQ(unit_draw(plain, k, id),
                      (static_cast<double>(sobol_u32(k, static_cast<unsigned>(d))) + 0.5) * 0x1p-32);
            const double u = unit_draw(owen1, k, id);
            EXPECT_GT(u, 0.0);
            EXPECT_LT(u, 1.0);
        }
    }
    // Scrambled draws keep one point per 1/64 cell for 64 points in every dimension, and the seed matters.
    for (param_id id : owen1.random) {
        std::vector<int> hits(64, 0);
        int same = 0;
        for (std::uint64_t k = 0; k < 64; ++k) {
            hits[static_cast<std::size_t>(unit_draw(owen1, k, id) * 64.0)]++;
            same += unit_draw(owen1, k, id) == unit_draw(owen2, k, id);
        }
        EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) << info(id).key;
        EXPECT_EQ(same, 0);
    }
}

// Phi(x) from std::erfc is accurate to a few ulp; the inverse must reproduce u to that accuracy over the whole
// range, tails included. Reference value: Phi^-1(0.975) = 1.959963984540054 (standard normal tables, 16 digits).
TEST(sampling, normal_quantile_inverts_the_cdf)
{
    EXPECT_EQ(normal_quantile(0.5), 0.0);
    EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 2e-15);
    EXPECT_NEAR(normal_quantile(0.025), -1.959963984540054, 2e-15);
    // Conditioning: d ln Phi / dx ~ max(1, |x|) in the lower tail, so one ulp of x (|x| eps) moves Phi by a relative
    // |x|^2 eps; add the few-ulp error of std::erfc itself. Bound: 4 eps (1 + x^2), i.e. 1e-15 near the centre and
    // 1.2e-12 at u = 1e-300 (x = -37.0). The measured worst ratio is printed.
    double worst = 0.0;
    constexpr double eps = std::numeric_limits<double>::epsilon();
    for (double lg = -300.0; lg <= std::log10(0.5); lg += 0.01) {
        const double u = std::pow(10.0, lg);
        const double x = normal_quantile(u);
        const double rel = std::fabs(normal_cdf(x) - u) / u;
        worst = std::max(worst, rel / (eps * (1.0 + x * x)));
        EXPECT_LE(rel, 4.0 * eps * (1.0 + x * x)) << u;
        // Symmetry: for v = 1 - u >= 0.5, 1 - v is exact and Phi^-1(v) = -Phi^-1(1 - v) bit for bit.
        const double v = 1.0 - u;
        EXPECT_EQ(normal_quantile(v), -normal_quantile(1.0 - v)) << u;
    }
    std::printf("normal_quantile: worst |Phi(x) - u| / u in units of eps (1 + x^2): %.3f\n", worst);
    for (double u = 0.5; u < 1.0; u += 0.001) EXPECT_NEAR(normal_cdf(normal_quantile(u)), u, 4e-16) << u;
}

namespace {

struct moments {
    double mean = 0.0;
    double var = 0.0;
};

moments sample_moments(const study& st, param_id id)
{
    std::vector<double> v(st.total_samples);
    for (std::uint64_t i = 0; i < st.total_samples; ++i) v[i] = draw_sample(st, i)[id];
    moments m;
    m.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    for (double x : v) m.var += (x - m.mean) * (x - m.mean);
    m.var /= static_cast<double>(v.size() - 1);
    return m;
}

} // namespace

// Sample mean and variance within k = 5 standard errors of the exact moments, for every method (the bound is that
// of independent draws; LHS and Sobol are much closer, which the bound allows). With fixed seeds the test is
// deterministic; a 5-sigma bound would be crossed by chance with probability ~6e-7 per check.
TEST(sampling, moments_of_uniform_normal_and_truncated_normal_draws)
{
    constexpr double k = 5.0;
    constexpr std::uint64_t n = 8192;
    for (auto method : methods) {
        const study st = parse_study_text(make_study(method, 2024, n, chief_dist, deputy_dist), "m.toml");
        const double N = static_cast<double>(n);
        { // x ~ U(-1000, 1000): mean 0, variance w^2 / 12, fourth central moment w^4 / 80.
            const double w = 2000.0;
            const moments m = sample_moments(st, param_id::x);
            const double var = w * w / 12.0;
            EXPECT_NEAR(m.mean, 0.0, k * std::sqrt(var / N)) << method;
            EXPECT_NEAR(m.var, var, k * std::sqrt((std::pow(w, 4) / 80.0 - var * var) / N)) << method;
        }
        { // y ~ N(3, 2^2): standard error of the mean sd / sqrt(N), of the variance sd^2 sqrt(2 / N).
            const moments m = sample_moments(st, param_id::y);
            EXPECT_NEAR(m.mean, 3.0, k * 2.0 / std::sqrt(N)) << method;
            EXPECT_NEAR(m.var, 4.0, k * 4.0 * std::sqrt(2.0 / N)) << method;
        }
        { // e ~ N(0.01, 0.004^2) truncated to [0, 0.03] (alpha = -2.5, beta = 5): mean mu + sd (phi(a) - phi(b)) / Z,
            // variance sd^2 [1 + (a phi(a) - b phi(b)) / Z - ((phi(a) - phi(b)) / Z)^2], Z = Phi(b) - Phi(a).
            const double mu = 0.01, sd = 0.004, a = -2.5, b = 5.0;
            auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * pi); };
            const double Z = normal_cdf(b) - normal_cdf(a);
            const double r = (phi(a) - phi(b)) / Z;
            const double mean = mu + sd * r;
            const double var = sd * sd * (1.0 + (a * phi(a) - b * phi(b)) / Z - r * r);
            const moments m = sample_moments(st, param_id::e);
            EXPECT_NEAR(m.mean, mean, k * std::sqrt(var / N)) << method;
            // Variance tolerance from the normal-theory standard error sqrt(2 / N) var: conservative here, since the
            // truncation lowers the kurtosis below 3 and with it the true standard error sqrt((mu4 - var^2) / N).
            EXPECT_NEAR(m.var, var, k * var * std::sqrt(2.0 / N)) << method;
            for (std::uint64_t i = 0; i < st.total_samples; ++i) {
                const double e = draw_sample(st, i).chief.e;
                ASSERT_GE(e, 0.0);
                ASSERT_LE(e, 0.03);
            }
        }
    }
}
