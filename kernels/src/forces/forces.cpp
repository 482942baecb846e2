#include "relmc/kernels/forces/forces.hpp"

#include <cmath>

// GCC 12 reports -Wmaybe-uninitialized inside avx512fintrin.h for _mm512_sqrt_pd (its _mm512_undefined_pd()
// pass-through operand), a known false positive, wherever Eigen's packet sqrt is inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized" // the same operand, reported so once inlined into the per-lane form
#endif

// Each force's formula is in a file of its own; all_forces below sums them in one pass over the geometry.
#include "core/force_terms.hpp"
#include "forces/ephemeris_lanes.hpp"
#include "forces/force_drag.hpp"
#include "forces/force_gravity_field.hpp"
#include "forces/force_j2.hpp"
#include "forces/force_srp.hpp"
#include "forces/force_third_body.hpp"
#include "forces/force_two_body.hpp"

#include "relmc/kernels/forces/atmosphere.hpp"
#include "relmc/kernels/forces/ephemerides.hpp"
#include "relmc/kernels/forces/epoch.hpp"
#include "relmc/kernels/forces/gravity_field.hpp"
#include "relmc/kernels/forces/srp.hpp"

namespace relmc {

namespace {

// What each lane's time decides (the bodies' positions, the Earth's rotation), one value a lane: the block form's lanes
// are at their own times, the scalar and batch forms fill every lane from their one time.
template <class T> struct lane_environment {
    T r_mc[3], r_mc2, r_mc3; // [m, m^2, m^3] Hou's circular Moon, |r|^2, |r|^3
    T r_sun[3], r_s2, r_s3;  // [m, m^2, m^3] the Sun (ephemeris), |r|^2, |r|^3
    T e_sun[3];              // [-] the Sun's unit vector (drag's bulge)
    T r_moon[3], r_m2, r_m3; // [m, m^2, m^3] the Moon (ephemeris)
    T cos_theta, sin_theta;  // [-] Earth rotation angle theta(t): r_F = R3(theta) r_N
};

// |r|^2, |r|^3 and r / |r| of a body's position (the third-body and bulge forms take them).
template <class T> inline void body_norms(const T r[3], T& r2, T& r3, T* unit) noexcept
{
    r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    const T rn = vsqrt(r2);
    r3 = r2 * rn;
    if (unit != nullptr)
        for (int j = 0; j < 3; ++j) unit[j] = r[j] / rn;
}

// The velocities and coefficients of each lane (depends_on_velocity / depends_on_spacecraft forces only).
template <class T> struct lane_motion {
    T vc[3];                  // [m/s] chief velocity
    T vh[3];                  // [m/s] relative velocity
    T cd_c, cd_d, cr_c, cr_d; // [m^2/kg] C_D A / m and C_R A / m of chief and deputy
};

// All forces of p on the lanes' chiefs (ac) and their deputy-minus-chief differences (da), N axes.
// The forces beyond two-body, J2 and the circular Moon (all_forces<T, true>).
template <class T>
inline void add_general_forces(const force_model& fm, const lane_environment<T>* env_p, const lane_motion<T>* mo_p,
                               const T rc[3], const T rh[3], T ac[3], T da[3]) noexcept
{
    // The zonal field is axisymmetric about N's Z (the spin axis at the epoch): no rotation.
    if (fm.zonal) add_gravity_field<T>(*fm.zonal_terms, rc, rh, ac, da);
    if (fm.gravity_field) {
        // N -> F: x_F = c x + s y, y_F = -s x + c y, z_F = z; the accelerations back with the transpose.
        const T& c = env_p->cos_theta;
        const T& s = env_p->sin_theta;
        const T rc_F[3] = {c * rc[0] + s * rc[1], c * rc[1] - s * rc[0], rc[2]};
        const T rh_F[3] = {c * rh[0] + s * rh[1], c * rh[1] - s * rh[0], rh[2]};
        T ac_F[3], da_F[3];
        for (int j = 0; j < 3; ++j) ac_F[j] = da_F[j] = T(0.0 * rc[j]);
        add_gravity_field<T>(*fm.field_terms, rc_F, rh_F, ac_F, da_F);
        ac[0] += c * ac_F[0] - s * ac_F[1];
        ac[1] += s * ac_F[0] + c * ac_F[1];
        ac[2] += ac_F[2];
        da[0] += c * da_F[0] - s * da_F[1];
        da[1] += s * da_F[0] + c * da_F[1];
        da[2] += da_F[2];
    }
    if (fm.sun) add_third_body<T>(mu_sun, env_p->r_sun, env_p->r_s2, env_p->r_s3, rc, rh, ac, da);
    if (fm.moon) add_third_body<T>(mu_moon, env_p->r_moon, env_p->r_m2, env_p->r_m3, rc, rh, ac, da);
    if (fm.drag)
        add_drag<T>(*fm.atmosphere, earth_rotation_rate, rc, rh, mo_p->vc, mo_p->vh, mo_p->cd_c, mo_p->cd_d,
                    env_p->e_sun, ac, da);
    if (fm.srp) add_srp<T>(*fm.radiation, rc, rh, env_p->r_sun, mo_p->cr_c, mo_p->cr_d, ac, da);
}

// Whether fm has only the forces of two-body, J2 and the circular Moon: the truth's default and the Hou studies, which
// take all_forces<T, false>, compiled without the others (the general form's code around the J2 path, under
// [[gnu::flatten]], slowed the RKN 8(6)'s J2-only truth by 22 %: bench_truth, measured).
[[nodiscard]] inline bool classic_only(const force_model& fm) noexcept
{
    return !(fm.zonal || fm.gravity_field || fm.drag || fm.srp || fm.sun || fm.moon);
}

template <class T, bool general = true>
inline void all_forces(const force_params& p, const force_model& fm, const lane_environment<T>* env_p,
                       const lane_motion<T>* mo_p, const T rc[3], const T rh[3], T ac[3], T da[3]) noexcept
{
    // env_p and mo_p may be null when fm needs neither (two-body, J2: the truth's default, whose 16-lane call would
    // otherwise zero ~3 kB of unused vectors each time); they are dereferenced only under the switches that need them.

    for (int j = 0; j < 3; ++j) {
        ac[j] = T(0.0 * rc[j]);
        da[j] = ac[j];
    }
    if (p.two_body || p.j2) {
        const geometry<T> g = make_geometry<T>(rc, rh);
        if (p.two_body) add_two_body<T>(p, g, rc, rh, ac, da);
        if (p.j2) add_j2<T>(p, g, rc, rh, ac, da);
    }
    if (p.moon_circular) add_third_body<T>(p.mu_mc, env_p->r_mc, env_p->r_mc2, env_p->r_mc3, rc, rh, ac, da);
    if constexpr (general) add_general_forces<T>(fm, env_p, mo_p, rc, rh, ac, da);
}

// What each lane's time decides, for lanes at the times t (one value a lane, or one shared time broadcast).
template <class T> inline void fill_environment(const force_model& fm, const T& t, lane_environment<T>& env) noexcept
{
    if (fm.gravity_field) {
        const T theta = T(fm.earth_rotation_angle0 + earth_rotation_rate * t);
        if constexpr (std::is_same_v<T, simd::vd>) {
            const simd::sincos_result sc = simd::sincos(theta);
            env.cos_theta = sc.c;
            env.sin_theta = sc.s;
        } else if constexpr (std::is_same_v<T, double>) {
            env.cos_theta = std::cos(theta);
            env.sin_theta = std::sin(theta);
        } else {
            env.cos_theta = theta.cos();
            env.sin_theta = theta.sin();
        }
    }
    if (fm.ephemeris && needs_ephemeris(fm)) {
        sun_moon_at<T>(*fm.ephemeris, t, env.r_sun, env.r_moon);
        body_norms<T>(env.r_sun, env.r_s2, env.r_s3, env.e_sun);
        body_norms<T>(env.r_moon, env.r_m2, env.r_m3, nullptr);
    }
}

force_params make_params(const constants& c, const force_model& fm) noexcept
{
    force_params p;
    p.mu = c.mu;
    p.k_j2 = -1.5 * c.j2 * c.mu * c.r_e * c.r_e;
    p.two_body = fm.two_body;
    p.j2 = fm.j2;
    p.moon_circular = fm.moon_circular;
    p.mu_mc = fm.moon_params.mu;
    return p;
}

// The environment of every lane at one time t.
template <class T> lane_environment<T> environment_at(const constants& c, const force_model& fm, double t) noexcept
{
    lane_environment<T> env{};
    if (fm.moon_circular) {
        const vec3 rm = moon_position(fm.moon_params, c.mu, t);
        for (int j = 0; j < 3; ++j) env.r_mc[j] = T(rm[j]);
        env.r_mc2 = T(rm.squaredNorm());
        env.r_mc3 = T(rm.squaredNorm() * rm.norm());
    }
    // One time for every lane: the scalar environment, broadcast (the same values as the block form's lanes).
    lane_environment<double> one{};
    fill_environment<double>(fm, t, one);
    env.cos_theta = T(one.cos_theta);
    env.sin_theta = T(one.sin_theta);
    for (int j = 0; j < 3; ++j) {
        env.r_sun[j] = T(one.r_sun[j]);
        env.e_sun[j] = T(one.e_sun[j]);
        env.r_moon[j] = T(one.r_moon[j]);
    }
    env.r_s2 = T(one.r_s2), env.r_s3 = T(one.r_s3), env.r_m2 = T(one.r_m2), env.r_m3 = T(one.r_m3);
    return env;
}

chief_deputy_accel eval_scalar(const constants& c, const force_model& fm, double t, const vec3& r_C, const vec3& rho,
                               const pair_inputs& in) noexcept
{
    const force_params p = make_params(c, fm);
    const lane_environment<double> env = environment_at<double>(c, fm, t);
    lane_motion<double> mo{};
    for (int j = 0; j < 3; ++j) {
        mo.vc[j] = in.v_C_N[j];
        mo.vh[j] = in.rho_dot_N[j];
    }
    mo.cd_c = in.spacecraft.cd_area_over_mass_chief;
    mo.cd_d = in.spacecraft.cd_area_over_mass_deputy;
    mo.cr_c = in.spacecraft.cr_area_over_mass_chief;
    mo.cr_d = in.spacecraft.cr_area_over_mass_deputy;
    const double rc[3] = {r_C.x(), r_C.y(), r_C.z()};
    const double rh[3] = {rho.x(), rho.y(), rho.z()};
    double ac[3], da[3];
    all_forces<double>(p, fm, &env, &mo, rc, rh, ac, da);
    return {vec3(ac[0], ac[1], ac[2]), vec3(da[0], da[1], da[2])};
}

// A lone force of fm's kind: fm with every switch off but the one named by `on`.
force_model only(bool force_model::*on) noexcept
{
    force_model fm;
    fm.two_body = false;
    fm.*on = true;
    return fm;
}

// The single-force parameters of a third body mu_b at r_B (the circular-Moon slot, whose position is given).
chief_deputy_accel third_body_scalar(double mu_b, const vec3& r_B, const vec3& r_C, const vec3& rho) noexcept
{
    force_params p;
    p.moon_circular = true;
    p.mu_mc = mu_b;
    force_model fm;
    fm.two_body = false;
    fm.moon_circular = true;
    lane_environment<double> env{};
    for (int j = 0; j < 3; ++j) env.r_mc[j] = r_B[j];
    env.r_mc2 = r_B.squaredNorm();
    env.r_mc3 = env.r_mc2 * r_B.norm();
    const double rc[3] = {r_C.x(), r_C.y(), r_C.z()};
    const double rh[3] = {rho.x(), rho.y(), rho.z()};
    double ac[3], da[3];
    const lane_motion<double> mo{};
    all_forces<double>(p, fm, &env, &mo, rc, rh, ac, da);
    return {vec3(ac[0], ac[1], ac[2]), vec3(da[0], da[1], da[2])};
}

} // namespace

bool needs_ephemeris(const force_model& fm) noexcept
{
    // Drag needs the Sun for the Harris-Priester bulge only.
    const bool bulge = fm.drag && (!fm.atmosphere || fm.atmosphere->kind == atmosphere_kind::harris_priester);
    return fm.sun || fm.moon || fm.srp || bulge;
}

double moon_rate(const moon_model& m, double mu_earth) noexcept
{
    return std::sqrt((mu_earth + m.mu) / (m.radius * m.radius * m.radius));
}

vec3 moon_position(const moon_model& m, double mu_earth, double t) noexcept
{
    const double u = m.phase + moon_rate(m, mu_earth) * t;
    const double cu = std::cos(u), su = std::sin(u);
    return m.radius * vec3(cu, su * std::cos(m.inclination), su * std::sin(m.inclination));
}

vec3 accel_two_body(double mu, const vec3& r_N) noexcept
{
    return -mu / (r_N.squaredNorm() * r_N.norm()) * r_N;
}

vec3 accel_j2(const constants& c, const vec3& r_N) noexcept
{
    return eval_scalar(c, only(&force_model::j2), 0.0, r_N, vec3::Zero(), {}).a_C_N;
}

vec3 accel_third_body(double mu_b, const vec3& r_B_N, const vec3& r_N) noexcept
{
    return third_body_scalar(mu_b, r_B_N, r_N, vec3::Zero()).a_C_N;
}

vec3 daccel_two_body(double mu, const vec3& r_C_N, const vec3& rho_N) noexcept
{
    constants c;
    c.mu = mu;
    return eval_scalar(c, only(&force_model::two_body), 0.0, r_C_N, rho_N, {}).da_N;
}

vec3 daccel_j2(const constants& c, const vec3& r_C_N, const vec3& rho_N) noexcept
{
    return eval_scalar(c, only(&force_model::j2), 0.0, r_C_N, rho_N, {}).da_N;
}

vec3 daccel_third_body(double mu_b, const vec3& r_B_N, const vec3& r_C_N, const vec3& rho_N) noexcept
{
    return third_body_scalar(mu_b, r_B_N, r_C_N, rho_N).da_N;
}

vec3 acceleration(const constants& c, const force_model& fm, double t, const vec3& r_N, const vec3& v_N,
                  const spacecraft_pair& sc) noexcept
{
    pair_inputs in;
    in.v_C_N = v_N;
    in.spacecraft = sc;
    return eval_scalar(c, fm, t, r_N, vec3::Zero(), in).a_C_N;
}

vec3 perturbing_acceleration(const constants& c, const force_model& fm, double t, const vec3& r_N, const vec3& v_N,
                             const spacecraft_pair& sc) noexcept
{
    force_model perturbations = fm;
    perturbations.two_body = false;
    return acceleration(c, perturbations, t, r_N, v_N, sc);
}

chief_deputy_accel accelerations(const constants& c, const force_model& fm, double t, const vec3& r_C_N,
                                 const vec3& rho_N, const pair_inputs& in) noexcept
{
    return eval_scalar(c, fm, t, r_C_N, rho_N, in);
}

void accelerations_batch(const constants& c, const force_model& fm, double t, soa_cview r_C_N, soa_cview rho_N,
                         soa_view a_C_N, soa_view da_N, const batch_inputs& in) noexcept
{
    const force_params p = make_params(c, fm);
    const bool velocity = depends_on_velocity(fm), spacecraft = depends_on_spacecraft(fm);
    const std::size_t n = r_C_N.n;
    const lane_environment<pack> env_pack = environment_at<pack>(c, fm, t);
    const lane_environment<double> env_one = environment_at<double>(c, fm, t);
    // One lane group (an 8-lane pack, or one lane of the tail) at lane i through the same all_forces.
    auto group = [&]<class T>(std::size_t i, const lane_environment<T>& env, auto load, auto store) {
        T rc[3], rh[3], ac[3], da[3];
        lane_motion<T> mo{};
        for (std::size_t j = 0; j < 3; ++j) {
            rc[j] = load(r_C_N.comp(j) + i);
            rh[j] = load(rho_N.comp(j) + i);
            if (velocity) {
                mo.vc[j] = load(in.v_C_N.comp(j) + i);
                mo.vh[j] = load(in.rho_dot_N.comp(j) + i);
            }
        }
        if (spacecraft) {
            mo.cd_c = load(in.spacecraft.comp(0) + i);
            mo.cd_d = load(in.spacecraft.comp(1) + i);
            mo.cr_c = load(in.spacecraft.comp(2) + i);
            mo.cr_d = load(in.spacecraft.comp(3) + i);
        }
        all_forces<T>(p, fm, &env, &mo, rc, rh, ac, da);
        for (std::size_t j = 0; j < 3; ++j) {
            store(a_C_N.comp(j) + i, ac[j]);
            store(da_N.comp(j) + i, da[j]);
        }
    };
    std::size_t i = 0;
    for (; i + pack_width <= n; i += pack_width)
        group.template operator()<pack>(
            i, env_pack, [](const double* x) { return pack(Eigen::Map<const pack>(x)); },
            [](double* x, const pack& v) { Eigen::Map<pack>{x} = v; });
    for (; i < n; ++i)
        group.template operator()<double>(
            i, env_one, [](const double* x) { return *x; }, [](double* x, double v) { *x = v; });
}

namespace {

// The 16-lane block in two forms, each flattened on its own and kept out of line, so that the classic forces' form
// (the default truth's) carries none of the general form's per-lane inputs: their vectors are zero-initialized where
// they are declared (simd::vd's constructor), which cost the J2-only truth ~2 ns a lane (bench_truth, measured).
// The block's positions as vectors, and its results stored back (both forms).
struct block_lanes {
    simd::vd rc[3], rh[3], ac[3], da[3];
    explicit block_lanes(const double (&r_N)[6][force_block_lanes]) noexcept
    {
        for (std::size_t j = 0; j < 3; ++j) {
            rc[j] = simd::load(r_N[j], simd::width);
            rh[j] = simd::load(r_N[3 + j], simd::width);
        }
    }
    void store(double (&a_N)[6][force_block_lanes]) const noexcept
    {
        for (std::size_t j = 0; j < 3; ++j) {
            simd::store(a_N[j], ac[j], simd::width);
            simd::store(a_N[3 + j], da[j], simd::width);
        }
    }
};

[[gnu::flatten, gnu::noinline]] void block_classic(const force_params& p, const constants& c, const force_model& fm,
                                                   const double (&t)[force_block_lanes],
                                                   const double (&r_N)[6][force_block_lanes],
                                                   double (&a_N)[6][force_block_lanes]) noexcept
{
    constexpr std::size_t W = simd::width;
    block_lanes b(r_N);
    if (!fm.moon_circular) {
        all_forces<simd::vd, false>(p, fm, nullptr, nullptr, b.rc, b.rh, b.ac, b.da);
        b.store(a_N);
        return;
    }
    // moon_position() for each lane's own time: R (cos u, sin u cos i, sin u sin i), u = phase + rate t.
    lane_environment<simd::vd> env;
    const moon_model& mm = fm.moon_params;
    const simd::sincos_result sc = simd::sincos(simd::vd(mm.phase) + simd::vd(moon_rate(mm, c.mu)) * simd::load(t, W));
    env.r_mc[0] = mm.radius * sc.c;
    env.r_mc[1] = mm.radius * (sc.s * std::cos(mm.inclination));
    env.r_mc[2] = mm.radius * (sc.s * std::sin(mm.inclination));
    env.r_mc2 = env.r_mc[0] * env.r_mc[0] + env.r_mc[1] * env.r_mc[1] + env.r_mc[2] * env.r_mc[2];
    env.r_mc3 = env.r_mc2 * simd::sqrt(env.r_mc2);
    all_forces<simd::vd, false>(p, fm, &env, nullptr, b.rc, b.rh, b.ac, b.da);
    b.store(a_N);
}

[[gnu::flatten, gnu::noinline]] void block_general(const force_params& p, const constants& c, const force_model& fm,
                                                   const double (&t)[force_block_lanes],
                                                   const double (&r_N)[6][force_block_lanes],
                                                   double (&a_N)[6][force_block_lanes], const force_block_rows* v_N,
                                                   const force_block_rows* spacecraft) noexcept
{
    constexpr std::size_t W = simd::width;
    block_lanes b(r_N);
    lane_motion<simd::vd> mo; // velocities and coefficients: read only by the forces that need them
    if (depends_on_velocity(fm))
        for (std::size_t j = 0; j < 3; ++j) {
            mo.vc[j] = simd::load(v_N[j], W);
            mo.vh[j] = simd::load(v_N[3 + j], W);
        }
    if (depends_on_spacecraft(fm)) {
        mo.cd_c = simd::load(spacecraft[0], W);
        mo.cd_d = simd::load(spacecraft[1], W);
        mo.cr_c = simd::load(spacecraft[2], W);
        mo.cr_d = simd::load(spacecraft[3], W);
    }
    lane_environment<simd::vd> env; // each lane at its own time; e_sun stays zero without an ephemeris
    const simd::vd tl = simd::load(t, W);
    fill_environment<simd::vd>(fm, tl, env);
    if (fm.moon_circular) {
        const moon_model& mm = fm.moon_params;
        const simd::sincos_result sc = simd::sincos(simd::vd(mm.phase) + simd::vd(moon_rate(mm, c.mu)) * tl);
        env.r_mc[0] = mm.radius * sc.c;
        env.r_mc[1] = mm.radius * (sc.s * std::cos(mm.inclination));
        env.r_mc[2] = mm.radius * (sc.s * std::sin(mm.inclination));
        env.r_mc2 = env.r_mc[0] * env.r_mc[0] + env.r_mc[1] * env.r_mc[1] + env.r_mc[2] * env.r_mc[2];
        env.r_mc3 = env.r_mc2 * simd::sqrt(env.r_mc2);
    }
    all_forces<simd::vd, true>(p, fm, &env, &mo, b.rc, b.rh, b.ac, b.da);
    b.store(a_N);
}

} // namespace

void accelerations_block(const constants& c, const force_model& fm, const double (&t)[force_block_lanes],
                         const double (&r_N)[6][force_block_lanes], double (&a_N)[6][force_block_lanes],
                         const force_block_rows* v_N, const force_block_rows* spacecraft) noexcept
{
    static_assert(force_block_lanes == simd::width);
    const force_params p = make_params(c, fm);
    if (classic_only(fm))
        block_classic(p, c, fm, t, r_N, a_N);
    else
        block_general(p, c, fm, t, r_N, a_N, v_N, spacecraft);
}

} // namespace relmc
