#include "relmc/kernels/forces.hpp"

#include <cmath>

// GCC 12 reports -Wmaybe-uninitialized inside avx512fintrin.h for _mm512_sqrt_pd (its _mm512_undefined_pd()
// pass-through operand), a known false positive, wherever Eigen's packet sqrt is inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized" // the same operand, reported so once inlined into the per-lane form
#endif

// Each force's formula is in a file of its own; all_forces below sums them in one pass over the geometry.
#include "force_j2.hpp"
#include "force_moon.hpp"
#include "force_two_body.hpp"
#include "force_terms.hpp"

namespace relmc {

namespace {

// All forces; r_M (with rm2, rm3) is the Moon per lane, or nullptr for the call's one Moon position p.r_M.
template <class T>
inline void all_forces(const force_params& p, const T rc[3], const T rh[3], T ac[3], T da[3], const T* r_M = nullptr,
                       const T* rm2 = nullptr, const T* rm3 = nullptr) noexcept
{
    for (int j = 0; j < 3; ++j) {
        ac[j] = T(0.0 * rc[j]);
        da[j] = ac[j];
    }
    if (p.two_body || p.j2) {
        const geometry<T> g = make_geometry<T>(rc, rh);
        if (p.two_body) add_two_body<T>(p, g, rc, rh, ac, da);
        if (p.j2) add_j2<T>(p, g, rc, rh, ac, da);
    }
    if (p.moon) {
        if (r_M != nullptr)
            add_moon<T, T>(p, r_M, *rm2, *rm3, rc, rh, ac, da);
        else
            add_moon<T, double>(p, p.r_M, p.rm2, p.rm3, rc, rh, ac, da);
    }
}

force_params make_params(const constants& c, const force_model& fm, double t) noexcept
{
    force_params p;
    p.mu = c.mu;
    p.k_j2 = -1.5 * c.j2 * c.mu * c.r_e * c.r_e;
    p.two_body = fm.two_body;
    p.j2 = fm.j2;
    p.moon = fm.moon;
    if (fm.moon) {
        const vec3 rm = moon_position(fm.moon_params, c.mu, t);
        for (int j = 0; j < 3; ++j) p.r_M[j] = rm[j];
        p.rm2 = rm.squaredNorm();
        p.rm3 = p.rm2 * std::sqrt(p.rm2);
        p.mu_m = fm.moon_params.mu;
    }
    return p;
}

chief_deputy_accel eval_scalar(const force_params& p, const vec3& r_C, const vec3& rho) noexcept
{
    const double rc[3] = {r_C.x(), r_C.y(), r_C.z()};
    const double rh[3] = {rho.x(), rho.y(), rho.z()};
    double ac[3], da[3];
    all_forces<double>(p, rc, rh, ac, da);
    return {vec3(ac[0], ac[1], ac[2]), vec3(da[0], da[1], da[2])};
}

} // namespace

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

double encke_f(double q) noexcept
{
    const double s = std::sqrt(1.0 + q);
    return encke_f_t<double>(q, (1.0 + q) * s);
}

vec3 accel_two_body(double mu, const vec3& r_N) noexcept
{
    return -mu / (r_N.squaredNorm() * r_N.norm()) * r_N;
}

vec3 accel_j2(const constants& c, const vec3& r_N) noexcept
{
    force_params p = make_params(c, force_model{false, true, false, {}}, 0.0);
    return eval_scalar(p, r_N, vec3::Zero()).a_C_N;
}

// Parameters of a lone third body of gravitational parameter mu_b at r_B_N.
static force_params third_body_params(double mu_b, const vec3& r_B_N) noexcept
{
    force_params p;
    p.moon = true;
    p.mu_m = mu_b;
    for (int j = 0; j < 3; ++j) p.r_M[j] = r_B_N[j];
    p.rm2 = r_B_N.squaredNorm();
    p.rm3 = p.rm2 * std::sqrt(p.rm2);
    return p;
}

vec3 accel_third_body(double mu_b, const vec3& r_B_N, const vec3& r_N) noexcept
{
    return eval_scalar(third_body_params(mu_b, r_B_N), r_N, vec3::Zero()).a_C_N;
}

vec3 daccel_two_body(double mu, const vec3& r_C_N, const vec3& rho_N) noexcept
{
    force_params p;
    p.mu = mu;
    p.two_body = true;
    return eval_scalar(p, r_C_N, rho_N).da_N;
}

vec3 daccel_j2(const constants& c, const vec3& r_C_N, const vec3& rho_N) noexcept
{
    force_params p = make_params(c, force_model{false, true, false, {}}, 0.0);
    return eval_scalar(p, r_C_N, rho_N).da_N;
}

vec3 daccel_third_body(double mu_b, const vec3& r_B_N, const vec3& r_C_N, const vec3& rho_N) noexcept
{
    return eval_scalar(third_body_params(mu_b, r_B_N), r_C_N, rho_N).da_N;
}

vec3 acceleration(const constants& c, const force_model& fm, double t, const vec3& r_N) noexcept
{
    return eval_scalar(make_params(c, fm, t), r_N, vec3::Zero()).a_C_N;
}

vec3 perturbing_acceleration(const constants& c, const force_model& fm, double t, const vec3& r_N) noexcept
{
    force_model perturbations = fm;
    perturbations.two_body = false;
    return acceleration(c, perturbations, t, r_N);
}

chief_deputy_accel accelerations(const constants& c, const force_model& fm, double t, const vec3& r_C_N,
                                 const vec3& rho_N) noexcept
{
    return eval_scalar(make_params(c, fm, t), r_C_N, rho_N);
}

void accelerations_batch(const constants& c, const force_model& fm, double t, soa_cview r_C_N, soa_cview rho_N,
                         soa_view a_C_N, soa_view da_N) noexcept
{
    const force_params p = make_params(c, fm, t);
    const std::size_t n = r_C_N.n;
    std::size_t i = 0;
    for (; i + pack_width <= n; i += pack_width) {
        pack rc[3], rh[3], ac[3], da[3];
        for (std::size_t j = 0; j < 3; ++j) {
            rc[j] = Eigen::Map<const pack>(r_C_N.comp(j) + i);
            rh[j] = Eigen::Map<const pack>(rho_N.comp(j) + i);
        }
        all_forces<pack>(p, rc, rh, ac, da);
        for (std::size_t j = 0; j < 3; ++j) {
            Eigen::Map<pack>(a_C_N.comp(j) + i) = ac[j];
            Eigen::Map<pack>(da_N.comp(j) + i) = da[j];
        }
    }
    for (; i < n; ++i) {
        double rc[3], rh[3], ac[3], da[3];
        for (std::size_t j = 0; j < 3; ++j) {
            rc[j] = r_C_N.at(j, i);
            rh[j] = rho_N.at(j, i);
        }
        all_forces<double>(p, rc, rh, ac, da);
        for (std::size_t j = 0; j < 3; ++j) {
            a_C_N.at(j, i) = ac[j];
            da_N.at(j, i) = da[j];
        }
    }
}

[[gnu::flatten]] void accelerations_block(const constants& c, const force_model& fm,
                                          const double (&t)[force_block_lanes],
                                          const double (&r_N)[6][force_block_lanes],
                                          double (&a_N)[6][force_block_lanes]) noexcept
{
    static_assert(force_block_lanes == simd::width);
    constexpr std::size_t W = simd::width;
    const force_params p = make_params(c, fm, 0.0);
    simd::vd rc[3], rh[3], ac[3], da[3];
    for (std::size_t j = 0; j < 3; ++j) {
        rc[j] = simd::load(r_N[j], W);
        rh[j] = simd::load(r_N[3 + j], W);
    }
    if (fm.moon) {
        // moon_position() for each lane's own time: R (cos u, sin u cos i, sin u sin i), u = phase + rate t.
        const moon_model& mm = fm.moon_params;
        const simd::vd u = simd::vd(mm.phase) + simd::vd(moon_rate(mm, c.mu)) * simd::load(t, W);
        const simd::sincos_result sc = simd::sincos(u);
        const simd::vd rM[3] = {mm.radius * sc.c, mm.radius * (sc.s * std::cos(mm.inclination)),
                                mm.radius * (sc.s * std::sin(mm.inclination))};
        const simd::vd r2 = rM[0] * rM[0] + rM[1] * rM[1] + rM[2] * rM[2], r3 = r2 * simd::sqrt(r2);
        all_forces<simd::vd>(p, rc, rh, ac, da, rM, &r2, &r3);
    } else {
        all_forces<simd::vd>(p, rc, rh, ac, da);
    }
    for (std::size_t j = 0; j < 3; ++j) {
        simd::store(a_N[j], ac[j], W);
        simd::store(a_N[3 + j], da[j], W);
    }
}

} // namespace relmc
