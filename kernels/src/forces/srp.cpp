#include "relmc/kernels/forces/srp.hpp"

#include "forces/force_srp.hpp"

namespace relmc {

namespace {

struct srp_out {
    vec3 a_C, da;
};

srp_out srp_scalar(const srp_model& m, const vec3& r_C, const vec3& rho, const vec3& r_sun, double cr_C,
                   double cr_D) noexcept
{
    const double rc[3] = {r_C.x(), r_C.y(), r_C.z()}, rh[3] = {rho.x(), rho.y(), rho.z()};
    const double rs[3] = {r_sun.x(), r_sun.y(), r_sun.z()};
    double ac[3] = {0.0, 0.0, 0.0}, da[3] = {0.0, 0.0, 0.0};
    add_srp<double>(m, rc, rh, rs, cr_C, cr_D, ac, da);
    return {vec3(ac[0], ac[1], ac[2]), vec3(da[0], da[1], da[2])};
}

} // namespace

double shadow_function(const srp_model& m, const vec3& r_N, const vec3& r_sun_N) noexcept
{
    const double r[3] = {r_N.x(), r_N.y(), r_N.z()}, rs[3] = {r_sun_N.x(), r_sun_N.y(), r_sun_N.z()};
    const double s[3] = {rs[0] - r[0], rs[1] - r[1], rs[2] - r[2]};
    const double sn = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    return shadow_lanes<double>(m, r, s, sn, rs);
}

vec3 accel_srp(const srp_model& m, const vec3& r_N, const vec3& r_sun_N, double cr_am) noexcept
{
    return srp_scalar(m, r_N, vec3::Zero(), r_sun_N, cr_am, cr_am).a_C;
}

vec3 daccel_srp(const srp_model& m, const vec3& r_C_N, const vec3& rho_N, const vec3& r_sun_N, double cr_am_C,
                double cr_am_D) noexcept
{
    return srp_scalar(m, r_C_N, rho_N, r_sun_N, cr_am_C, cr_am_D).da;
}

void srp_lanes(const srp_model& m, const srp_lane_inputs& in, double (&a_C)[3][16], double (&da)[3][16]) noexcept
{
    static_assert(simd::width == 16);
    constexpr std::size_t W = 16;
    simd::vd rc[3], rh[3], rs[3], ac[3], d[3];
    for (std::size_t j = 0; j < 3; ++j) {
        rc[j] = simd::load(in.r_C[j], W);
        rh[j] = simd::load(in.rho[j], W);
        rs[j] = simd::load(in.r_sun[j], W);
        ac[j] = simd::vd(0.0);
        d[j] = simd::vd(0.0);
    }
    add_srp<simd::vd>(m, rc, rh, rs, simd::load(in.cr_C, W), simd::load(in.cr_D, W), ac, d);
    for (std::size_t j = 0; j < 3; ++j) {
        simd::store(a_C[j], ac[j], W);
        simd::store(da[j], d[j], W);
    }
}

} // namespace relmc
