// Tests of relmc/kernels/forces/drag.hpp and srp.hpp: accelerations against the textbook formulas written out here, the
// shadow function (full sun, umbra, and the penumbra against a numerical integration over the solar disk), the
// differential forms at 1 m, 100 m and 10 km against a quad-precision direct difference (and the naive double
// difference failing at 1 m), the 16-lane simd::vd path against the scalar calls, and the cost per lane (printed).
//
// Quad references: __float128 with +, -, *, / and own sqrt, exp, log (Newton / Taylor below; no libquadmath). With
// |r| ~ 7e6 m and rho >= 1 m, r_C + rho is exact in quad, and a direct difference keeps ~1e-27 of the differential
// (it loses at most log2(|a| / |Delta a|) ~ 40 bits of 113, the SRP's 1 / 7e-12 at 1 m included).
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/forces/atmosphere.hpp"
#include "relmc/kernels/forces/drag.hpp"
#include "relmc/kernels/forces/epoch.hpp"
#include "relmc/kernels/forces/srp.hpp"

#include "support/quad_vectors.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

using namespace relmc;

namespace {

using namespace quad_vectors;

// ln 2 = 2 atanh(1/3) = 2 sum (1/3)^(2k+1) / (2k+1).
quad qln2()
{
    quad s = 0, p = quad(1) / 3;
    for (int k = 0; k < 40; ++k, p /= 9) s += p / (2 * k + 1);
    return 2 * s;
}
// exp x = 2^k e^r, |r| <= ln2 / 2, Taylor to r^40.
quad qexp(quad x)
{
    static const quad ln2 = qln2();
    const long k = std::lround(static_cast<double>(x / ln2));
    const quad r = x - quad(k) * ln2;
    quad term = 1, s = 1;
    for (int n = 1; n <= 40; ++n) {
        term *= r / n;
        s += term;
    }
    for (long i = 0; i < k; ++i) s *= 2;
    for (long i = 0; i > k; --i) s /= 2;
    return s;
}
// log x by Newton on exp from the double log (each step doubles the digits).
quad qlog(quad x)
{
    quad y = std::log(static_cast<double>(x));
    for (int k = 0; k < 4; ++k) {
        const quad e = qexp(y);
        y += 2 * (x - e) / (x + e);
    }
    return y;
}

// Density written out from the header's formulas (M&G sec. 3.5.2 / Vallado eq. 8-33), in quad.
quad ref_density(const atmosphere_model& m, const q3& r, const vec3& e_sun)
{
    const quad rn = norm(r);
    const quad h = rn - quad(m.r_ref) * (1 - quad(m.flattening) * r[2] * r[2] / (rn * rn));
    if (m.kind == atmosphere_kind::exponential)
        return quad(m.exponential.rho0) * qexp(-(h - quad(m.exponential.h0)) / quad(m.exponential.scale_height));
    const harris_priester_table& t = harris_priester_mean(); // only its node values (the printed table) are read
    std::size_t i = 0;
    while (i + 2 < harris_priester_table::n_nodes && h >= quad(t.h[i + 1])) ++i;
    const quad dh = quad(t.h[i]) - quad(t.h[i + 1]);
    const quad Hm = dh / qlog(quad(t.rho_min[i + 1]) / quad(t.rho_min[i]));
    const quad HM = dh / qlog(quad(t.rho_max[i + 1]) / quad(t.rho_max[i]));
    const quad rho_m = quad(t.rho_min[i]) * qexp((quad(t.h[i]) - h) / Hm);
    const quad rho_M = quad(t.rho_max[i]) * qexp((quad(t.h[i]) - h) / HM);
    const double cl = std::cos(m.harris_priester.lag), sl = std::sin(m.harris_priester.lag);
    const q3 eb = {quad(cl * e_sun.x()) - quad(sl * e_sun.y()), quad(sl * e_sun.x()) + quad(cl * e_sun.y()),
                   quad(e_sun.z())};
    const quad u = (1 + dot(eb, r) / rn) / 2;
    const quad c = u <= 0 ? quad(0) : qexp(quad(0.5 * m.harris_priester.n) * qlog(u));
    return rho_m + (rho_M - rho_m) * c;
}

q3 ref_drag(const atmosphere_model& m, const q3& r, const q3& v, const vec3& e_sun, double b)
{
    const quad w_ = quad(earth_rotation_rate);
    const q3 w = {v[0] + w_ * r[1], v[1] - w_ * r[0], v[2]};
    const quad k = -quad(0.5) * quad(b) * ref_density(m, r, e_sun) * norm(w);
    return {k * w[0], k * w[1], k * w[2]};
}

// Full-sun SRP: P AU^2 cr (r - r_sun) / |r - r_sun|^3.
q3 ref_srp(const srp_model& m, const q3& r, const q3& r_sun, double cr)
{
    const q3 d = sub(r, r_sun);
    const quad dn = norm(d);
    const quad k = quad(m.p_sun) * quad(m.au) * quad(m.au) * quad(cr) / (dn * dn * dn);
    return {k * d[0], k * d[1], k * d[2]};
}

// A circular-orbit chief at altitude h, inclination i, argument of latitude u (N axes), and its velocity.
struct chief_state {
    vec3 r, v;
};
chief_state chief(double h, double inc, double u)
{
    const double rn = 6378137.0 + h, vn = std::sqrt(3.986004415e14 / rn);
    const vec3 p(std::cos(u), std::sin(u) * std::cos(inc), std::sin(u) * std::sin(inc));
    const vec3 q(-std::sin(u), std::cos(u) * std::cos(inc), std::cos(u) * std::sin(inc));
    return {rn * p, vn * q};
}

atmosphere_model hp(double n)
{
    atmosphere_model m;
    m.harris_priester.n = n;
    return m;
}
atmosphere_model expo()
{
    atmosphere_model m;
    m.kind = atmosphere_kind::exponential;
    return m;
}

// Relative directions: radial, along-track, cross-track and random; separations 1 m, 100 m, 10 km; relative velocity
// of the separation times the mean motion (~1e-3 /s) in a random direction.
struct rel_case {
    vec3 rho, dv;
};
std::vector<rel_case> rel_cases(const chief_state& c, std::mt19937_64& rng)
{
    std::normal_distribution<double> nd;
    const vec3 x = c.r.normalized(), z = c.r.cross(c.v).normalized(), y = z.cross(x);
    std::vector<rel_case> out;
    for (double sep : {1.0, 100.0, 1e4})
        for (const vec3& d : {x, y, z, vec3(nd(rng), nd(rng), nd(rng)).normalized()})
            out.push_back({sep * d, 1.1e-3 * sep * vec3(nd(rng), nd(rng), nd(rng)).normalized()});
    return out;
}

} // namespace

TEST(drag, matches_the_textbook_formula)
{
    // a = -1/2 C_D A / m rho |v - omega x r| (v - omega x r), M&G eq. 3.97, with rho from density().
    const vec3 es = vec3(0.3, -0.8, 0.2).normalized();
    for (const atmosphere_model& m : {hp(2.0), hp(6.0), expo()}) {
        const chief_state c = chief(420.0e3, 51.6 * deg, 0.7);
        const vec3 w = c.v - vec3(0, 0, earth_rotation_rate).cross(c.r);
        const vec3 ref = -0.5 * 0.012 * density(m, c.r, es) * w.norm() * w;
        EXPECT_LT(rel_err(accel_drag(m, c.r, c.v, es, 0.012), ref), 1e-14);
    }
}

TEST(drag, differential_matches_quad_difference)
{
    // Tolerance 1e-13 of |Delta a| (the header's forms round each O(rho) term to a few ulp; the terms may cancel in
    // part). Pairs straddling a Harris-Priester node use a direct density difference (documented, ~1e-16 H / Delta h:
    // 1e-11 at 1 m), so their tolerance is 1e-10.
    std::mt19937_64 rng(20261223);
    const vec3 es = vec3(0.3, -0.8, 0.2).normalized();
    double worst = 0.0;
    for (const atmosphere_model& m : {hp(2.0), hp(6.0), hp(3.0), expo()})
        for (double h : {255.0e3, 415.0e3, 705.0e3})
            for (double inc : {0.0, 51.6 * deg, 97.5 * deg})
                for (const rel_case& rc : rel_cases(chief(h, inc, 1.3), rng))
                    for (double bD : {0.01, 0.011}) {
                        const chief_state c = chief(h, inc, 1.3);
                        const q3 rC = to_q(c.r), vC = to_q(c.v);
                        const q3 a_D = ref_drag(m, add(rC, to_q(rc.rho)), add(vC, to_q(rc.dv)), es, bD);
                        const vec3 ref = to_d(sub(a_D, ref_drag(m, rC, vC, es, 0.01)));
                        const vec3 got = daccel_drag(m, c.r, rc.rho, c.v, rc.dv, es, 0.01, bD);
                        const double e = rel_err(got, ref);
                        const bool crosses =
                            m.kind == atmosphere_kind::harris_priester &&
                            std::floor(altitude(m, c.r) / 1e4) != std::floor(altitude(m, c.r + rc.rho) / 1e4);
                        if (!crosses) worst = std::max(worst, e);
                        EXPECT_LT(e, crosses ? 1e-10 : 1e-13)
                            << "h " << h << " i " << inc << " rho " << rc.rho.transpose() << " B_D " << bD;
                    }
    std::printf("drag differential: worst relative error %.3g (1 m .. 10 km, no node crossing)\n", worst);
    // A 1 m radial pair straddling the 400 km node (equator, so the altitude is |r| - R): the direct difference of
    // the header, ~1e-16 H / Delta h relative.
    const atmosphere_model m = hp(2.0);
    const vec3 rc(m.r_ref + 400.0e3 + 0.4, 0.0, 0.0), rho(-1.0, 0.0, 0.0), vc(0.0, 7670.0, 0.0), dv(0.0, 1e-3, 0.0);
    const vec3 ref = to_d(sub(ref_drag(m, add(to_q(rc), to_q(rho)), add(to_q(vc), to_q(dv)), es, 0.01),
                              ref_drag(m, to_q(rc), to_q(vc), es, 0.01)));
    const double e = rel_err(daccel_drag(m, rc, rho, vc, dv, es, 0.01, 0.01), ref);
    std::printf("drag differential, 1 m pair across the 400 km node: relative error %.3g\n", e);
    EXPECT_LT(e, 1e-10);
}

TEST(drag, naive_difference_fails_at_one_metre)
{
    // Along-track 1 m: |Delta a| / |a| ~ 1e-7, so the double difference keeps only ~1e-9 of it.
    const atmosphere_model m = hp(2.0);
    const vec3 es = vec3(0.3, -0.8, 0.2).normalized();
    const chief_state c = chief(415.0e3, 51.6 * deg, 1.3);
    const vec3 rho = c.v.normalized(), dv(1e-3, -2e-4, 5e-4);
    const vec3 ref = to_d(sub(ref_drag(m, add(to_q(c.r), to_q(rho)), add(to_q(c.v), to_q(dv)), es, 0.01),
                              ref_drag(m, to_q(c.r), to_q(c.v), es, 0.01)));
    const vec3 naive = accel_drag(m, c.r + rho, c.v + dv, es, 0.01) - accel_drag(m, c.r, c.v, es, 0.01);
    const double e_naive = rel_err(naive, ref),
                 e_ours = rel_err(daccel_drag(m, c.r, rho, c.v, dv, es, 0.01, 0.01), ref);
    std::printf("drag at 1 m along-track: naive difference %.3g, differential form %.3g\n", e_naive, e_ours);
    EXPECT_GT(e_naive, 1e3 * 1e-13);
    EXPECT_LT(e_ours, 1e-13);
}

TEST(srp, matches_the_textbook_formula_and_shadow_limits)
{
    const srp_model m;
    const vec3 r_sun = astronomical_unit * vec3(0.93, 0.33, 0.14);
    const vec3 lit = 7.0e6 * r_sun.normalized();   // sunward side
    const vec3 dark = -7.0e6 * r_sun.normalized(); // on the shadow axis
    EXPECT_EQ(shadow_function(m, lit, r_sun), 1.0);
    EXPECT_EQ(shadow_function(m, dark, r_sun), 0.0);
    srp_model cyl = m;
    cyl.shadow = shadow_model::cylindrical;
    EXPECT_EQ(shadow_function(cyl, lit, r_sun), 1.0);
    EXPECT_EQ(shadow_function(cyl, dark, r_sun), 0.0);
    // a = nu P (AU / |r - r_sun|)^2 C_R A / m e, e the unit vector from the Sun to the spacecraft (M&G eq. 3.75).
    const vec3 d = lit - r_sun;
    const double au_over = astronomical_unit / d.norm();
    const vec3 ref = 4.56e-6 * au_over * au_over * 0.02 * d.normalized();
    EXPECT_LT(rel_err(accel_srp(m, lit, r_sun, 0.02), ref), 1e-14);
    EXPECT_EQ(accel_srp(m, dark, r_sun, 0.02).norm(), 0.0);
}

TEST(srp, penumbra_matches_numerical_disk_integration)
{
    // Spacecraft on a circle through the shadow's edge; where 0 < nu < 1 the conical function must equal the lit
    // fraction of the solar disk, counted on a 1200 x 1200 grid over the disk (point lit if its direction is more
    // than b from the Earth's centre). Grid error ~1e-3 at the edge, the flat-disk approximation ~a^2 ~ 2e-5.
    const srp_model m;
    const vec3 r_sun = astronomical_unit * vec3(1.0, 0.0, 0.0);
    int n_pen = 0;
    for (double th = 180.0 - 80.0; th < 180.0 - 60.0; th += 0.01) {
        const vec3 r = 7.0e6 * vec3(std::cos(th * deg), std::sin(th * deg), 0.0);
        const double nu = shadow_function(m, r, r_sun);
        if (nu <= 0.0 || nu >= 1.0) continue;
        if (++n_pen % 4 != 1) continue; // a few points of the penumbra suffice
        const vec3 ds = (r_sun - r).normalized(), ec = -r.normalized();
        const double a = std::asin(m.r_sun / (r_sun - r).norm()), cos_b = std::cos(std::asin(m.r_earth / r.norm()));
        const vec3 e1 = ds.cross(vec3::UnitZ()).normalized(), e2 = ds.cross(e1);
        const int N = 1200;
        long lit = 0, all = 0;
        for (int i = 0; i < N; ++i)
            for (int j = 0; j < N; ++j) {
                const double x = (2.0 * i + 1.0) / N - 1.0, y = (2.0 * j + 1.0) / N - 1.0;
                if (x * x + y * y > 1.0) continue;
                ++all;
                const vec3 p = (ds + a * (x * e1 + y * e2)).normalized();
                if (p.dot(ec) < cos_b) ++lit;
            }
        EXPECT_NEAR(nu, double(lit) / double(all), 2e-3) << "theta " << th;
    }
    EXPECT_GT(n_pen, 8);
    // Cylindrical has no penumbra.
    srp_model cyl = m;
    cyl.shadow = shadow_model::cylindrical;
    for (double th = 100.0; th < 180.0; th += 0.5) {
        const double nu = shadow_function(cyl, 7.0e6 * vec3(std::cos(th * deg), std::sin(th * deg), 0.0), r_sun);
        EXPECT_TRUE(nu == 0.0 || nu == 1.0);
    }
}

TEST(srp, differential_matches_quad_difference)
{
    // Full sun: Delta a is the Encke form's, ~|rho| / AU ~ 7e-12 of |a| at 1 m; tolerance 1e-13 as for drag.
    // Different C_R A / m: dominated by the (cr_D - cr_C) term. In the umbra both are exactly zero.
    const srp_model m;
    const vec3 r_sun = astronomical_unit * vec3(0.93, 0.33, 0.14);
    std::mt19937_64 rng(5);
    double worst = 0.0;
    for (double inc : {0.0, 51.6 * deg, 97.5 * deg})
        for (double u : {0.2, 1.1, 2.9}) {
            const chief_state c = chief(500.0e3, inc, u);
            if (shadow_function(m, c.r, r_sun) != 1.0) continue;
            for (const rel_case& rc : rel_cases(c, rng))
                for (double crD : {0.02, 0.021}) {
                    if (shadow_function(m, c.r + rc.rho, r_sun) != 1.0) continue;
                    const q3 rs = to_q(r_sun);
                    const vec3 ref =
                        to_d(sub(ref_srp(m, add(to_q(c.r), to_q(rc.rho)), rs, crD), ref_srp(m, to_q(c.r), rs, 0.02)));
                    const double e = rel_err(daccel_srp(m, c.r, rc.rho, r_sun, 0.02, crD), ref);
                    worst = std::max(worst, e);
                    EXPECT_LT(e, 1e-13) << rc.rho.transpose() << " cr_D " << crD;
                }
        }
    std::printf("SRP differential (full sun): worst relative error %.3g\n", worst);
    // The naive difference at 1 m keeps ~1e-16 / 7e-12 ~ 1e-5 of it.
    const chief_state c = chief(500.0e3, 0.0, 0.2);
    const vec3 rho = c.v.normalized();
    const vec3 ref =
        to_d(sub(ref_srp(m, add(to_q(c.r), to_q(rho)), to_q(r_sun), 0.02), ref_srp(m, to_q(c.r), to_q(r_sun), 0.02)));
    const vec3 naive = accel_srp(m, c.r + rho, r_sun, 0.02) - accel_srp(m, c.r, r_sun, 0.02);
    std::printf("SRP at 1 m: naive difference %.3g, differential form %.3g\n", rel_err(naive, ref),
                rel_err(daccel_srp(m, c.r, rho, r_sun, 0.02, 0.02), ref));
    EXPECT_GT(rel_err(naive, ref), 1e3 * 1e-13);
    // Umbra: exactly zero.
    const vec3 dark = -7.0e6 * r_sun.normalized();
    EXPECT_EQ(daccel_srp(m, dark, vec3(1.0, 2.0, 3.0), r_sun, 0.02, 0.03).norm(), 0.0);
}

TEST(drag_srp, lanes_equal_scalar_calls)
{
    // 16 different lanes through the simd::vd path against the scalar entry points (libmvec's expm1 / log1p /
    // atan2 differ from libm's by a few ulp): 1e-13 relative.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    drag_lane_inputs di{};
    srp_lane_inputs si{};
    const vec3 r_sun = astronomical_unit * vec3(0.93, 0.33, 0.14);
    std::vector<chief_state> cs;
    std::vector<vec3> rhos, dvs, ess;
    for (int l = 0; l < 16; ++l) {
        const chief_state c = chief(150.0e3 + 900.0e3 * U(rng), 3.0 * U(rng), 6.28 * U(rng));
        const vec3 rho = std::pow(10.0, 4.0 * U(rng)) * vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5).normalized();
        const vec3 dv = 1e-3 * rho.norm() * vec3(U(rng), U(rng), U(rng));
        const vec3 es = vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5).normalized();
        cs.push_back(c);
        rhos.push_back(rho);
        dvs.push_back(dv);
        ess.push_back(es);
        for (int j = 0; j < 3; ++j) {
            di.r_C[j][l] = c.r[j];
            di.rho[j][l] = rho[j];
            di.v_C[j][l] = c.v[j];
            di.dv[j][l] = dv[j];
            di.e_sun[j][l] = es[j];
            si.r_C[j][l] = c.r[j];
            si.rho[j][l] = rho[j];
            si.r_sun[j][l] = r_sun[j];
        }
        di.b_C[l] = 0.01;
        di.b_D[l] = 0.01 * (1.0 + 0.1 * U(rng));
        si.cr_C[l] = 0.02;
        si.cr_D[l] = 0.02 * (1.0 + 0.1 * U(rng));
    }
    // Lane 3 at the bulge's antapex (the odd-n direct difference), lane 5 a pair across the 400 km node.
    {
        const double cl = std::cos(30.0 * deg), sl = std::sin(30.0 * deg);
        const vec3 e = ess[3] = vec3(-cs[3].r.x(), -cs[3].r.y(), -cs[3].r.z()).normalized();
        // e_b = R3(-lag) e_sun must point away from r: e_sun = R3(lag) (-e_r).
        ess[3] = vec3(cl * e.x() + sl * e.y(), -sl * e.x() + cl * e.y(), e.z());
        for (int j = 0; j < 3; ++j) di.e_sun[j][3] = ess[3][j];
        cs[5].r = vec3(6378137.0 + 400.0e3 + 0.4, 0.0, 0.0);
        cs[5].v = vec3(0.0, 7670.0, 0.0);
        rhos[5] = vec3(-1.0, 0.0, 0.0);
        for (int j = 0; j < 3; ++j) {
            di.r_C[j][5] = cs[5].r[j];
            di.v_C[j][5] = cs[5].v[j];
            di.rho[j][5] = rhos[5][j];
            si.r_C[j][5] = cs[5].r[j];
            si.rho[j][5] = rhos[5][j];
        }
    }
    for (const atmosphere_model& m : {hp(2.0), hp(6.0), hp(3.0), expo()}) {
        double a[3][16], d[3][16];
        drag_lanes(m, di, a, d);
        for (int l = 0; l < 16; ++l) {
            const vec3 a_s = accel_drag(m, cs[l].r, cs[l].v, ess[l], di.b_C[l]);
            const vec3 d_s = daccel_drag(m, cs[l].r, rhos[l], cs[l].v, dvs[l], ess[l], di.b_C[l], di.b_D[l]);
            EXPECT_LT(rel_err(vec3(a[0][l], a[1][l], a[2][l]), a_s), 1e-13) << "lane " << l;
            EXPECT_LT(rel_err(vec3(d[0][l], d[1][l], d[2][l]), d_s), 1e-13) << "lane " << l;
        }
    }
    const srp_model m;
    double a[3][16], d[3][16];
    srp_lanes(m, si, a, d);
    for (int l = 0; l < 16; ++l) {
        const vec3 a_s = accel_srp(m, cs[l].r, r_sun, si.cr_C[l]);
        const vec3 d_s = daccel_srp(m, cs[l].r, rhos[l], r_sun, si.cr_C[l], si.cr_D[l]);
        if (a_s.norm() == 0.0) {
            EXPECT_EQ(vec3(a[0][l], a[1][l], a[2][l]).norm(), 0.0);
            continue;
        }
        EXPECT_LT(rel_err(vec3(a[0][l], a[1][l], a[2][l]), a_s), 1e-13) << "lane " << l;
        EXPECT_LT(rel_err(vec3(d[0][l], d[1][l], d[2][l]), d_s), 1e-13) << "lane " << l;
    }

    // Cost per lane of the 16-lane path (loads and stores included), printed for the report.
    const int reps = 20000;
    double sink = 0.0;
    for (const atmosphere_model& mm : {hp(2.0), expo()}) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < reps; ++k) {
            di.rho[0][k % 16] += 1e-9;
            drag_lanes(mm, di, a, d);
            sink += d[0][3];
        }
        const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
        std::printf("drag (%s): %.1f ns per lane\n",
                    mm.kind == atmosphere_kind::exponential ? "exponential" : "Harris-Priester", ns / (16.0 * reps));
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < reps; ++k) {
        si.rho[0][k % 16] += 1e-9;
        srp_lanes(m, si, a, d);
        sink += d[0][3];
    }
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    std::printf("SRP (conical shadow, lanes on both sides of the Earth): %.1f ns per lane\n", ns / (16.0 * reps));
    // All lanes on the sunward side: the shadow's exact fast path (nu = 1 without the cone geometry).
    for (int l = 0; l < 16; ++l)
        for (int j = 0; j < 3; ++j) si.r_C[j][l] = 7.0e6 * r_sun.normalized()[j] + 1e5 * l * (j == 2);
    const auto t1 = std::chrono::steady_clock::now();
    for (int k = 0; k < reps; ++k) {
        si.rho[0][k % 16] += 1e-9;
        srp_lanes(m, si, a, d);
        sink += d[0][3];
    }
    const double ns1 = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t1).count();
    std::printf("SRP (conical shadow, all lanes sunward): %.1f ns per lane\n", ns1 / (16.0 * reps));
    EXPECT_TRUE(std::isfinite(sink));
}
