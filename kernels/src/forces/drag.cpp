#include "relmc/kernels/forces/drag.hpp"

#include "forces/force_drag.hpp"
#include "relmc/kernels/forces/epoch.hpp"

namespace relmc {

namespace {

struct drag_out {
    vec3 a_C, da;
};

drag_out drag_scalar(const atmosphere_model& m, const vec3& r_C, const vec3& rho, const vec3& v_C, const vec3& dv,
                     const vec3& e_sun, double b_C, double b_D) noexcept
{
    const double rc[3] = {r_C.x(), r_C.y(), r_C.z()}, rh[3] = {rho.x(), rho.y(), rho.z()};
    const double vc[3] = {v_C.x(), v_C.y(), v_C.z()}, vh[3] = {dv.x(), dv.y(), dv.z()};
    const double es[3] = {e_sun.x(), e_sun.y(), e_sun.z()};
    double ac[3] = {0.0, 0.0, 0.0}, da[3] = {0.0, 0.0, 0.0};
    add_drag<double>(m, earth_rotation_rate, rc, rh, vc, vh, b_C, b_D, es, ac, da);
    return {vec3(ac[0], ac[1], ac[2]), vec3(da[0], da[1], da[2])};
}

} // namespace

vec3 accel_drag(const atmosphere_model& m, const vec3& r_N, const vec3& v_N, const vec3& e_sun_N, double b) noexcept
{
    return drag_scalar(m, r_N, vec3::Zero(), v_N, vec3::Zero(), e_sun_N, b, b).a_C;
}

vec3 daccel_drag(const atmosphere_model& m, const vec3& r_C_N, const vec3& rho_N, const vec3& v_C_N, const vec3& dv_N,
                 const vec3& e_sun_N, double b_C, double b_D) noexcept
{
    return drag_scalar(m, r_C_N, rho_N, v_C_N, dv_N, e_sun_N, b_C, b_D).da;
}

void drag_lanes(const atmosphere_model& m, const drag_lane_inputs& in, double (&a_C)[3][16],
                double (&da)[3][16]) noexcept
{
    static_assert(simd::width == 16);
    constexpr std::size_t W = 16;
    simd::vd rc[3], rh[3], vc[3], vh[3], es[3], ac[3], d[3];
    for (std::size_t j = 0; j < 3; ++j) {
        rc[j] = simd::load(in.r_C[j], W);
        rh[j] = simd::load(in.rho[j], W);
        vc[j] = simd::load(in.v_C[j], W);
        vh[j] = simd::load(in.dv[j], W);
        es[j] = simd::load(in.e_sun[j], W);
        ac[j] = simd::vd(0.0);
        d[j] = simd::vd(0.0);
    }
    const simd::vd bC = simd::load(in.b_C, W), bD = simd::load(in.b_D, W);
    add_drag<simd::vd>(m, earth_rotation_rate, rc, rh, vc, vh, bC, bD, es, ac, d);
    for (std::size_t j = 0; j < 3; ++j) {
        simd::store(a_C[j], ac[j], W);
        simd::store(da[j], d[j], W);
    }
}

} // namespace relmc
