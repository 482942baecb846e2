#include "relmc/kernels/forces.hpp"

#include "relmc/kernels/vector_math.hpp"

#include <cmath>

// GCC 12 reports -Wmaybe-uninitialized inside avx512fintrin.h for _mm512_sqrt_pd (its _mm512_undefined_pd()
// pass-through operand), a known false positive, wherever Eigen's packet sqrt is inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized" // the same operand, reported so once inlined into the per-lane form
#endif

namespace relmc {

namespace {

// The formulas are written once, templated on the lane type T: double for the scalar calls, an 8-lane Eigen array
// for the batch loop (Eigen maps +, -, *, / and sqrt to SIMD instructions; plain loops over std::sqrt do not
// vectorize under the default -fmath-errno).
using pack = Eigen::Array<double, 8, 1>;
constexpr std::size_t pack_width = 8;

inline double vsqrt(double x) noexcept
{
    return std::sqrt(x);
}
inline pack vsqrt(const pack& x) noexcept
{
    return x.sqrt();
}
inline simd::vd vsqrt(const simd::vd& x) noexcept
{
    return simd::sqrt(x);
}

// Per-call data shared by all lanes.
struct force_params {
    double mu = 0.0;    //!< [m^3/s^2] central body
    double k_j2 = 0.0;  //!< [m^5/s^2] -3/2 J2 mu R_E^2
    double mu_m = 0.0;  //!< [m^3/s^2] Moon
    double r_M[3] = {}; //!< [m] Moon position at the call's time
    double rm2 = 0.0;   //!< [m^2] |r_M|^2
    double rm3 = 0.0;   //!< [m^3] |r_M|^3
    bool two_body = false;
    bool j2 = false;
    bool moon = false;
};

// Quantities of the chief/deputy geometry that several forces need. Divisions are the slow vector operations (a
// 16-lane division costs several multiplications' throughput): the four reciprocals the forces need, 1/r_C^3, 1/r_D^3
// and the denominators of F(q) and G(q), 1/(1 + s3) = r_C^3 / (r_C^3 + r_D^3), 1/(1 + s5) = r_C^5 / (r_C^5 + r_D^5),
// come from ONE division, 1 / (r_C^3 r_D^3 (r_C^3 + r_D^3) (r_C^5 + r_D^5)), times products of the other factors (a
// few ulp more rounding; r^14 stays far from overflow for any r below 1e20 m).
template <class T> struct geometry {
    T rc2, d, q, rd2, rc3, rd3, irc2, ird2, irc3, ird3;
    T i3p, i5p; // 1 / (1 + s3), 1 / (1 + s5); s3 = (r_D / r_C)^3 = (1+q)^{3/2}, s5 = (r_D / r_C)^5 = (1+q)^{5/2}
};

template <class T> inline geometry<T> make_geometry(const T rc[3], const T rh[3]) noexcept
{
    geometry<T> g;
    g.rc2 = rc[0] * rc[0] + rc[1] * rc[1] + rc[2] * rc[2];
    // d = rho . (2 r_C + rho) = r_D^2 - r_C^2, formed from O(rho) terms only.
    g.d = rh[0] * (2.0 * rc[0] + rh[0]) + rh[1] * (2.0 * rc[1] + rh[1]) + rh[2] * (2.0 * rc[2] + rh[2]);
    g.rd2 = g.rc2 + g.d;
    const T rcn = vsqrt(g.rc2), rdn = vsqrt(g.rd2);
    g.rc3 = g.rc2 * rcn;
    g.rd3 = g.rd2 * rdn;
    const T rc5 = g.rc3 * g.rc2, rd5 = g.rd3 * g.rd2;
    const T cd = g.rc3 * g.rd3, a3 = g.rc3 + g.rd3, a5 = rc5 + rd5;
    const T inv = 1.0 / (cd * (a3 * a5));
    const T icd = (a3 * a5) * inv; // 1 / (r_C^3 r_D^3)
    g.irc3 = g.rd3 * icd;
    g.ird3 = g.rc3 * icd;
    g.i3p = g.rc3 * (cd * a5 * inv);
    g.i5p = rc5 * (cd * a3 * inv);
    g.irc2 = rcn * g.irc3;
    g.ird2 = rdn * g.ird3;
    g.q = g.d * g.irc2;
    return g;
}

// F(q) = (1+q)^{3/2} - 1 given s3 = (1+q)^{3/2} computed independently.
template <class T> inline T encke_f_t(const T& q, const T& s3) noexcept
{
    return T(q * (3.0 + q * (3.0 + q)) / (1.0 + s3));
}

template <class T>
inline void add_two_body(const force_params& p, const geometry<T>& g, const T rc[3], const T rh[3], T ac[3],
                         T da[3]) noexcept
{
    const T kc = -p.mu * g.irc3;
    const T kd = -p.mu * g.ird3;
    const T F = g.q * (3.0 + g.q * (3.0 + g.q)) * g.i3p; // encke_f_t with the geometry's reciprocal
    for (int j = 0; j < 3; ++j) {
        ac[j] += kc * rc[j];
        da[j] += kd * (rh[j] - F * rc[j]);
    }
}

template <class T>
inline void add_j2(const force_params& p, const geometry<T>& g, const T rc[3], const T rh[3], T ac[3], T da[3]) noexcept
{
    const T P_C = p.k_j2 * (g.irc3 * g.irc2);
    const T P_D = p.k_j2 * (g.ird3 * g.ird2);
    const T& q = g.q;
    const T G = q * (5.0 + q * (10.0 + q * (10.0 + q * (5.0 + q)))) * g.i5p; // (1+q)^{5/2} - 1
    const T w_C = rc[2] * rc[2] * g.irc2;
    const T dw = (rh[2] * (2.0 * rc[2] + rh[2]) - w_C * g.d) * g.ird2;
    const T w_D = w_C + dw;
    const T dP = -P_D * G;
    const T c_C = 1.0 - 5.0 * w_C;
    const T c_D = 1.0 - 5.0 * w_D;
    // Chief: P_C A(r_C).
    ac[0] += P_C * rc[0] * c_C;
    ac[1] += P_C * rc[1] * c_C;
    ac[2] += P_C * rc[2] * T(c_C + 2.0);
    // Deputy minus chief: Delta P A(r_D) + P(r_C) Delta A.
    for (int j = 0; j < 2; ++j) {
        const T xD = rc[j] + rh[j];
        da[j] += dP * xD * c_D + P_C * (rh[j] * c_D - 5.0 * rc[j] * dw);
    }
    const T zD = rc[2] + rh[2];
    const T c3_D = c_D + 2.0;
    da[2] += dP * zD * c3_D + P_C * (rh[2] * c3_D - 5.0 * rc[2] * dw);
}

// The Moon at r_M (|r_M|^2 = rm2, |r_M|^3 = rm3): M = double for one Moon position shared by all lanes, M = T for a
// Moon position per lane (lanes at different times, accelerations_block).
template <class T, class M>
inline void add_moon(const force_params& p, const M r_M[3], const M& rm2, const M& rm3, const T rc[3], const T rh[3],
                     T ac[3], T da[3]) noexcept
{
    // Chief, Battin's form: a = -mu_M / |s|^3 (r + F(q) r_M), s = r_M - r, q = r . (r - 2 r_M) / |r_M|^2.
    T s[3];
    for (int j = 0; j < 3; ++j) s[j] = r_M[j] - rc[j];
    const T s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
    const T sn = vsqrt(s2);
    const T s3 = s2 * sn;
    const T qc =
        (rc[0] * (rc[0] - 2.0 * r_M[0]) + rc[1] * (rc[1] - 2.0 * r_M[1]) + rc[2] * (rc[2] - 2.0 * r_M[2])) / rm2;
    const T Fc = encke_f_t<T>(qc, T(s3 / rm3));
    const T kc = -p.mu_m / s3;
    for (int j = 0; j < 3; ++j) ac[j] += kc * (rc[j] + Fc * r_M[j]);
    // Deputy minus chief: Encke form about s_C with offset -rho:
    //   -mu_M / |s_D|^3 (rho + F(q) s_C), q = rho . (rho - 2 s_C) / |s_C|^2.
    const T dq = rh[0] * (rh[0] - 2.0 * s[0]) + rh[1] * (rh[1] - 2.0 * s[1]) + rh[2] * (rh[2] - 2.0 * s[2]);
    const T q = dq / s2;
    const T sd2 = s2 + dq;
    const T sd3 = sd2 * vsqrt(sd2);
    const T F = encke_f_t<T>(q, T(sd3 / s3));
    const T kd = -p.mu_m / sd3;
    for (int j = 0; j < 3; ++j) da[j] += kd * (rh[j] + F * s[j]);
}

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
