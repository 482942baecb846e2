// Tests of relmc/kernels/forces/forces.hpp: accelerations against independent direct evaluations, differential
// accelerations against a quad-precision direct difference, the Moon's orbit, batch lanes against the scalar call.
//
// References are evaluated in __float128 (113-bit significand, GCC's software quad; only +, -, *, / are used and
// the square root is refined by Newton steps from the double one). With r ~ 7e6 m and rho = 1 m, r_C + rho is exact in
// quad (it needs ~75 bits), and the direct difference a(r_C + rho) - a(r_C) loses log2(r / rho) ~ 23 bits of the
// 113, leaving ~1e-27 relative: the reference is exact for the purpose. long double (64 bits) would leave only
// ~1e-19 * r / rho ~ 1e-12 at 1 m, the very size of the error being tested.
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/forces/ephemerides.hpp"
#include "relmc/kernels/forces/forces.hpp"
#include "relmc/kernels/forces/srp.hpp"

#include "support/quad_vectors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using namespace relmc;

namespace {

using namespace quad_vectors;

// Direct textbook formulas (not the rearranged forms under test).
q3 ref_two_body(quad mu, const q3& r)
{
    const quad rn = norm(r);
    const quad k = -mu / (rn * rn * rn);
    return {k * r[0], k * r[1], k * r[2]};
}
// a = -grad V, V = -mu/r + mu J2 R^2 / r^3 P2(z/r): a = -3/2 J2 mu R^2 / r^5 [x (1 - 5 z^2/r^2), ..., z (3 - 5
// z^2/r^2)]
q3 ref_j2(const constants& c, const q3& r)
{
    const quad rn = norm(r);
    const quad r2 = rn * rn;
    const quad w = r[2] * r[2] / r2;
    const quad k = quad(-1.5) * quad(c.j2) * quad(c.mu) * quad(c.r_e) * quad(c.r_e) / (r2 * r2 * rn);
    return {k * r[0] * (1 - 5 * w), k * r[1] * (1 - 5 * w), k * r[2] * (3 - 5 * w)};
}
// Third body: direct term minus indirect term.
q3 ref_third(quad mu_b, const q3& r_B, const q3& r)
{
    const q3 s = sub(r_B, r);
    const quad sn = norm(s), bn = norm(r_B);
    const quad ks = mu_b / (sn * sn * sn), kb = mu_b / (bn * bn * bn);
    return {ks * s[0] - kb * r_B[0], ks * s[1] - kb * r_B[1], ks * s[2] - kb * r_B[2]};
}

template <class F> vec3 ref_diff(F&& accel, const vec3& r_C, const vec3& rho)
{
    const q3 rc = to_q(r_C);
    const q3 rd = add(rc, to_q(rho));
    return to_d(sub(accel(rd), accel(rc)));
}

// Chief positions (LEO, high latitude for the J2 z terms, GEO-like) and relative directions (radial, along-track,
// cross-track, and random) for separations 1 m .. 1000 km.
struct geometry_case {
    vec3 r_C;
    vec3 rho;
};
std::vector<geometry_case> cases()
{
    std::vector<geometry_case> out;
    const std::array<vec3, 4> chiefs{vec3(7.0e6, 0.0, 0.0), vec3(3.1e6, -4.2e6, 4.9e6), vec3(1.0e5, 2.0e5, -6.9e6),
                                     vec3(-3.0e7, 2.8e7, 1.0e6)};
    std::mt19937_64 rng(20240611);
    std::normal_distribution<double> nd;
    for (const vec3& rc : chiefs) {
        const vec3 x = rc.normalized();
        const vec3 z = x.cross(vec3(0.3, 0.5, 0.8)).normalized();
        const vec3 y = z.cross(x);
        std::vector<vec3> dirs{x, y, z, -x};
        for (int k = 0; k < 6; ++k) dirs.push_back(vec3(nd(rng), nd(rng), nd(rng)).normalized());
        for (double sep : {1.0, 1e3, 1e5, 1e6})
            for (const vec3& d : dirs) out.push_back({rc, sep * d});
    }
    return out;
}

} // namespace

// Tolerance of the differential accelerations: the rearranged forms round each O(rho) term to a few ulp, so the
// error is a small multiple of 1e-16 of the differential itself; 1e-13 leaves room for the partial cancellations
// of the J2 sum. A direct double difference misses it by r/rho ~ 1e7 at 1 m (checked below), so the test can fail.
constexpr double diff_tol = 1e-13;

TEST(forces, two_body_differential_matches_quad_difference)
{
    const double mu = egm2008.mu;
    double worst = 0.0;
    for (const auto& [rc, rho] : cases()) {
        const vec3 ref = ref_diff([&](const q3& r) { return ref_two_body(mu, r); }, rc, rho);
        const double e = rel_err(daccel_two_body(mu, rc, rho), ref);
        worst = std::max(worst, e);
        EXPECT_LT(e, diff_tol) << "r_C = " << rc.transpose() << " rho = " << rho.transpose();
    }
    std::printf("two-body differential: worst relative error %.3g\n", worst);
}

TEST(forces, naive_difference_loses_digits_at_one_metre)
{
    // The reason for the Encke form: the double-precision direct difference at 1 m is wrong by ~1e-9 relative.
    const vec3 rc(7.0e6, 0.0, 0.0), rho(0.6, 0.8, 0.0);
    const vec3 ref = ref_diff([&](const q3& r) { return ref_two_body(egm2008.mu, r); }, rc, rho);
    const vec3 naive = accel_two_body(egm2008.mu, rc + rho) - accel_two_body(egm2008.mu, rc);
    EXPECT_GT(rel_err(naive, ref), 1e3 * diff_tol);
    EXPECT_LT(rel_err(daccel_two_body(egm2008.mu, rc, rho), ref), diff_tol);
}

TEST(forces, j2_differential_matches_quad_difference)
{
    double worst = 0.0;
    for (const auto& [rc, rho] : cases()) {
        const vec3 ref = ref_diff([&](const q3& r) { return ref_j2(egm2008, r); }, rc, rho);
        const double e = rel_err(daccel_j2(egm2008, rc, rho), ref);
        worst = std::max(worst, e);
        EXPECT_LT(e, diff_tol) << "r_C = " << rc.transpose() << " rho = " << rho.transpose();
    }
    std::printf("J2 differential: worst relative error %.3g\n", worst);
}

TEST(forces, moon_differential_matches_quad_difference)
{
    moon_model m;
    m.inclination = 0.3;
    m.phase = 1.1;
    const vec3 rM = moon_position(m, egm2008.mu, 86400.0 * 3.3);
    double worst = 0.0;
    for (const auto& [rc, rho] : cases()) {
        const vec3 ref = ref_diff([&](const q3& r) { return ref_third(m.mu, to_q(rM), r); }, rc, rho);
        const double e = rel_err(daccel_third_body(m.mu, rM, rc, rho), ref);
        worst = std::max(worst, e);
        EXPECT_LT(e, diff_tol) << "r_C = " << rc.transpose() << " rho = " << rho.transpose();
    }
    std::printf("Moon differential: worst relative error %.3g\n", worst);
}

TEST(forces, absolute_accelerations_match_direct_formulas)
{
    // Two-body and J2 against the textbook forms; the Moon against direct minus indirect term (in quad, where the
    // two-digit cancellation between the terms is harmless). Battin's form loses nothing, so 1e-14.
    moon_model m;
    m.inclination = 5.1 * deg;
    const vec3 rM = moon_position(m, egm2008.mu, 1.0e5);
    for (const auto& gc : cases()) {
        const vec3 r = gc.r_C + gc.rho;
        EXPECT_LT(rel_err(accel_two_body(egm2008.mu, r), to_d(ref_two_body(egm2008.mu, to_q(r)))), 1e-14);
        EXPECT_LT(rel_err(accel_j2(egm2008, r), to_d(ref_j2(egm2008, to_q(r)))), 1e-14);
        EXPECT_LT(rel_err(accel_third_body(m.mu, rM, r), to_d(ref_third(m.mu, to_q(rM), to_q(r)))), 1e-14);
    }
}

TEST(forces, j2_is_minus_gradient_of_zonal_potential)
{
    // Independent check of the J2 formula's factors and signs: V_J2 = mu J2 R^2 / r^3 P2(z / r),
    // P2(s) = (3 s^2 - 1) / 2, a_J2 = -grad V_J2 by central differences in quad (step 1 m: truncation
    // h^2/6 V''' ~ 1e-14 relative of a_J2, rounding 1e-34 * V / h negligible).
    auto V = [](const q3& r) {
        const quad rn = norm(r);
        const quad s = r[2] / rn;
        return quad(egm2008.mu) * quad(egm2008.j2) * quad(egm2008.r_e) * quad(egm2008.r_e) / (rn * rn * rn) *
               (3 * s * s - 1) / 2;
    };
    for (const vec3& r : {vec3(7.0e6, 0.0, 0.0), vec3(3.1e6, -4.2e6, 4.9e6), vec3(1.0e5, 2.0e5, -6.9e6)}) {
        q3 g{};
        const quad h = 1.0;
        for (int j = 0; j < 3; ++j) {
            q3 rp = to_q(r), rm = to_q(r);
            rp[j] += h;
            rm[j] -= h;
            g[j] = -(V(rp) - V(rm)) / (2 * h);
        }
        EXPECT_LT(rel_err(accel_j2(egm2008, r), to_d(g)), 1e-12) << r.transpose();
    }
}

TEST(forces, moon_orbit_is_circular_kepler_orbit)
{
    moon_model m;
    m.inclination = 0.4;
    m.phase = 0.0;
    const double n = moon_rate(m, egm2008.mu);
    // Kepler's third law with mu_earth + mu_moon (docs/conventions.md section 4): n^2 R^3 = mu + mu_M; period ~ 27.3
    // days.
    EXPECT_NEAR(n * n * std::pow(m.radius, 3) / (egm2008.mu + m.mu), 1.0, 1e-15);
    EXPECT_NEAR(two_pi / n / 86400.0, 27.3, 0.1);
    // On +X at t = 0 (phase 0); a quarter period later at (0, R cos i, R sin i): the plane is turned about +X.
    EXPECT_LT((moon_position(m, egm2008.mu, 0.0) - vec3(m.radius, 0, 0)).norm(), 1e-6);
    const vec3 quarter = moon_position(m, egm2008.mu, 0.25 * two_pi / n);
    EXPECT_LT((quarter - m.radius * vec3(0, std::cos(0.4), std::sin(0.4))).norm(), 1e-6 * m.radius);
    // The finite-difference acceleration of the position is the relative two-body acceleration of the Earth-Moon
    // pair, -(mu + mu_M) r / R^3 (central differences, step 100 s: truncation (n h)^2 / 12 ~ 6e-9 relative).
    const double t = 1.7e6, h = 100.0;
    const vec3 acc = (moon_position(m, egm2008.mu, t + h) - 2.0 * moon_position(m, egm2008.mu, t) +
                      moon_position(m, egm2008.mu, t - h)) /
                     (h * h);
    const vec3 r = moon_position(m, egm2008.mu, t);
    const vec3 kepler = -(egm2008.mu + m.mu) / std::pow(m.radius, 3) * r;
    EXPECT_LT((acc - kepler).norm() / kepler.norm(), 1e-7);
    // A phase shifts the start: phase = pi/2 at t = 0 is the quarter-period position of phase 0.
    m.phase = 0.5 * pi;
    EXPECT_LT((moon_position(m, egm2008.mu, 0.0) - quarter).norm(), 1e-6 * m.radius);
}

TEST(forces, totals_are_sums_of_switched_forces)
{
    force_model fm;
    fm.two_body = true;
    fm.j2 = true;
    fm.moon_circular = true;
    fm.moon_params.phase = 0.7;
    const double t = 5000.0;
    const vec3 rM = moon_position(fm.moon_params, egm2008.mu, t);
    const vec3 rc(3.1e6, -4.2e6, 4.9e6), rho(120.0, -40.0, 75.0);
    const auto both = accelerations(egm2008, fm, t, rc, rho);
    const vec3 a = accel_two_body(egm2008.mu, rc) + accel_j2(egm2008, rc) + accel_third_body(fm.moon_params.mu, rM, rc);
    const vec3 da = daccel_two_body(egm2008.mu, rc, rho) + daccel_j2(egm2008, rc, rho) +
                    daccel_third_body(fm.moon_params.mu, rM, rc, rho);
    EXPECT_LT((both.a_C_N - a).norm(), 1e-15 * a.norm());
    EXPECT_LT((both.da_N - da).norm(), 1e-15 * da.norm());
    EXPECT_LT((acceleration(egm2008, fm, t, rc) - a).norm(), 1e-15 * a.norm());
    // Switched off means absent.
    force_model none = classic_forces(false, false, false);
    EXPECT_EQ(accelerations(egm2008, none, t, rc, rho).a_C_N.norm(), 0.0);
    force_model j2only = classic_forces(false, true, false);
    EXPECT_LT((accelerations(egm2008, j2only, t, rc, rho).da_N - daccel_j2(egm2008, rc, rho)).norm(),
              1e-15 * da.norm());
}

TEST(forces, batch_lanes_equal_scalar_call)
{
    force_model fm;
    fm.j2 = true;
    fm.moon_circular = true;
    fm.moon_params.inclination = 0.2;
    const double t = 12345.0;
    const auto cs = cases();
    for (std::size_t n : {1, 2, 5, 8, 33}) {
        std::vector<double> rc(3 * n), rh(3 * n), ac(3 * n), da(3 * n);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < 3; ++j) {
                rc[j * n + i] = cs[(7 * i) % cs.size()].r_C[static_cast<Eigen::Index>(j)];
                rh[j * n + i] = cs[(7 * i) % cs.size()].rho[static_cast<Eigen::Index>(j)];
            }
        accelerations_batch(egm2008, fm, t, {rc, n}, {rh, n}, {ac, n}, {da, n});
        for (std::size_t i = 0; i < n; ++i) {
            const vec3 r(rc[i], rc[n + i], rc[2 * n + i]), p(rh[i], rh[n + i], rh[2 * n + i]);
            const auto s = accelerations(egm2008, fm, t, r, p);
            const vec3 a(ac[i], ac[n + i], ac[2 * n + i]), d(da[i], da[n + i], da[2 * n + i]);
            // Same formulas; only FMA contraction may differ between the SIMD and scalar code: a few ulp.
            EXPECT_LT((a - s.a_C_N).norm(), 1e-15 * s.a_C_N.norm()) << "n = " << n << " lane " << i;
            EXPECT_LT((d - s.da_N).norm(), 1e-14 * s.da_N.norm()) << "n = " << n << " lane " << i;
        }
    }
}

// accelerations_block (the Runge-Kutta-Nystrom methods' chunk form): each of the 16 lanes, at its own time, equals the
// scalar call to a few ulp (same formulas; FMA contraction and the vector sincos of the Moon's phase, <= 1.5 ulp, may
// differ), and a lane's bits do not depend on its slot or on the other lanes (the lanes reversed give the same bits).
TEST(forces, block_lanes_equal_scalar_call_and_ignore_their_neighbours)
{
    force_model fm;
    fm.j2 = true;
    fm.moon_circular = true;
    fm.moon_params.inclination = 0.2;
    const auto cs = cases();
    constexpr std::size_t W = force_block_lanes;
    double t[W], x[6][W], a[6][W], tr[W], xr[6][W], ar[6][W];
    for (std::size_t l = 0; l < W; ++l) {
        t[l] = 1000.0 * static_cast<double>(l * l);
        tr[W - 1 - l] = t[l];
        for (std::size_t j = 0; j < 3; ++j) {
            x[j][l] = xr[j][W - 1 - l] = cs[(5 * l) % cs.size()].r_C[static_cast<Eigen::Index>(j)];
            x[3 + j][l] = xr[3 + j][W - 1 - l] = cs[(5 * l) % cs.size()].rho[static_cast<Eigen::Index>(j)];
        }
    }
    accelerations_block(egm2008, fm, t, x, a);
    accelerations_block(egm2008, fm, tr, xr, ar);
    for (std::size_t l = 0; l < W; ++l) {
        const vec3 r(x[0][l], x[1][l], x[2][l]), p(x[3][l], x[4][l], x[5][l]);
        const auto s = accelerations(egm2008, fm, t[l], r, p);
        const vec3 ac(a[0][l], a[1][l], a[2][l]), da(a[3][l], a[4][l], a[5][l]);
        EXPECT_LT((ac - s.a_C_N).norm(), 1e-15 * s.a_C_N.norm()) << "lane " << l;
        EXPECT_LT((da - s.da_N).norm(), 1e-14 * s.da_N.norm()) << "lane " << l;
        for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(a[j][l], ar[j][W - 1 - l]) << "lane " << l << " row " << j;
    }
}

// The same with every force on (two-body, both Moons, gravity field 20 x 20 or zonal J2 .. J6, drag, srp with the
// conical shadow, Sun; configured by configure_forces at an epoch), each lane with its own velocities and spacecraft
// coefficients and at its own time: lanes in full sun, in the umbra and across the penumbra (the chief placed by
// bisection on the shadow function), separations 1 m .. 10 km. Tolerances as above, a few ulp of the total; the
// differential's is 1e-13 of its norm, and 1e-9 of the radiation-pressure acceleration in the penumbra, where the
// direct difference nu_D - nu_C of two shadow functions (srp.hpp) is rounded differently by the vector and scalar
// atan2 (~1e-16 of nu, i.e. up to ~1e-11 of a 1 m pair's difference of ~1e-5).
namespace {

// Every lane of one block with the forces fm against the scalar call, and the block with its lanes reversed.
void block_lanes_check(const force_model& fm)
{
    constexpr std::size_t W = force_block_lanes;
    double t[W], x[6][W], v[6][W], sc[spacecraft_rows][W], a[6][W];
    double tr[W], xr[6][W], vr[6][W], scr[spacecraft_rows][W], ar[6][W];
    std::mt19937_64 rng(20261223);
    std::normal_distribution<double> nd;
    const double R = egm2008.r_e + 450e3;
    for (std::size_t l = 0; l < W; ++l) {
        t[l] = 3000.0 * static_cast<double>(l * l);
        // Chief on the great circle through the anti-Sun direction and the pole of the Sun's hour circle: angle phi
        // from the anti-Sun point. Lanes 0..5 across the penumbra (offsets of -30 .. +45 km along the circle from the
        // half-shadow point), 6..9 in the umbra, the rest in full sun.
        const vec3 e_s = fm.ephemeris->sun(t[l]).normalized();
        const vec3 q = e_s.cross(vec3(0.0, 0.0, 1.0)).normalized();
        auto chief_at = [&](double phi) { return vec3(R * (-std::cos(phi) * e_s + std::sin(phi) * q)); };
        double lo = 0.0, hi = 0.5 * std::numbers::pi; // nu(lo) = 0, nu(hi) = 1: bisection for nu = 1/2
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            (shadow_function(*fm.radiation, chief_at(mid), fm.ephemeris->sun(t[l])) < 0.5 ? lo : hi) = mid;
        }
        const double phi = l < 6 ? lo + (-30e3 + 15e3 * double(l)) / R : l < 10 ? 0.1 * double(l - 6) : 1.0 + double(l);
        const vec3 rc = chief_at(phi);
        const double sep = std::pow(10.0, double(l % 5));
        const vec3 rho = sep * vec3(nd(rng), nd(rng), nd(rng)).normalized();
        const vec3 vc = std::sqrt(egm2008.mu / R) * vec3(e_s.cross(q)).normalized().cross(rc.normalized());
        const vec3 vh = 1e-3 * sep * vec3(nd(rng), nd(rng), nd(rng)).normalized();
        const double coef[spacecraft_rows] = {0.02 + 0.001 * double(l), 0.025, 0.015, 0.01 + 0.002 * double(l)};
        tr[W - 1 - l] = t[l];
        for (std::size_t j = 0; j < 3; ++j) {
            const auto J = static_cast<Eigen::Index>(j);
            x[j][l] = xr[j][W - 1 - l] = rc[J];
            x[3 + j][l] = xr[3 + j][W - 1 - l] = rho[J];
            v[j][l] = vr[j][W - 1 - l] = vc[J];
            v[3 + j][l] = vr[3 + j][W - 1 - l] = vh[J];
        }
        for (std::size_t r = 0; r < spacecraft_rows; ++r) sc[r][l] = scr[r][W - 1 - l] = coef[r];
    }
    accelerations_block(egm2008, fm, t, x, a, v, sc);
    accelerations_block(egm2008, fm, tr, xr, ar, vr, scr);
    int in_penumbra = 0;
    for (std::size_t l = 0; l < W; ++l) {
        const vec3 r(x[0][l], x[1][l], x[2][l]), p(x[3][l], x[4][l], x[5][l]);
        pair_inputs in;
        in.v_C_N = vec3(v[0][l], v[1][l], v[2][l]);
        in.rho_dot_N = vec3(v[3][l], v[4][l], v[5][l]);
        in.spacecraft = {sc[0][l], sc[1][l], sc[2][l], sc[3][l]};
        const auto s = accelerations(egm2008, fm, t[l], r, p, in);
        const vec3 ac(a[0][l], a[1][l], a[2][l]), da(a[3][l], a[4][l], a[5][l]);
        const double nu = shadow_function(*fm.radiation, r, fm.ephemeris->sun(t[l]));
        const bool penumbra = nu > 0.0 && nu < 1.0;
        in_penumbra += penumbra ? 1 : 0;
        const double srp_scale = fm.radiation->p_sun * std::max(sc[2][l], sc[3][l]);
        EXPECT_LT((ac - s.a_C_N).norm(), 1e-15 * s.a_C_N.norm()) << "lane " << l << " nu = " << nu;
        EXPECT_LT((da - s.da_N).norm(), 1e-13 * s.da_N.norm() + (penumbra ? 1e-9 * srp_scale : 0.0))
            << "lane " << l << " nu = " << nu;
        for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(a[j][l], ar[j][W - 1 - l]) << "lane " << l << " row " << j;
    }
    EXPECT_GE(in_penumbra, 3) << "the penumbra lanes must be in the penumbra";
}

} // namespace

TEST(forces, block_lanes_with_every_force_equal_scalar_call_and_ignore_their_neighbours)
{
    // The gravity field includes J2 and the zonal terms (configure_forces refuses them with it): once with the
    // field, once with the zonal terms and J2 from them.
    for (const bool field : {true, false}) {
        force_model sw;
        sw.moon_circular = true;
        sw.moon_params.inclination = 0.2;
        sw.gravity_field = field;
        sw.zonal = !field;
        sw.drag = sw.srp = sw.sun = sw.moon = true;
        force_settings settings;
        settings.epoch_utc = "2026-03-20T12:00:00Z";
        SCOPED_TRACE(field ? "gravity_field" : "zonal");
        block_lanes_check(configure_forces(sw, settings, 2.0 * 86400.0).model);
    }
}
