#include "relmc/kernels/models/koenig_j2_drag_eccentric.hpp"

#include "models/koenig_j2_drag_common.hpp"

namespace relmc {

namespace {

// The column of koenig_j2_drag_eccentric.hpp for T = double or simd::vd (K the factors of that lane type).
template <class T, class K> void column1(const K& f, T tau, const koenig_drag::apsides<T>& ap, T (&C)[6][1]) noexcept
{
    const T kt2 = f.kappa * tau * tau;
    const T e1 = f.e * (1.0 - f.e);
    const T W = 1.75 - 2.0 * e1 * f.G;
    C[0][0] = tau;
    C[1][0] = -0.75 * f.n * tau * tau - kt2 * f.P * (1.75 * f.E - 0.5 * e1 * f.F * f.G);
    C[2][0] = (1.0 - f.e) * ap.cf * tau + kt2 * ap.eyf * f.Q * W;
    C[3][0] = (1.0 - f.e) * ap.sf * tau - kt2 * ap.exf * f.Q * W;
    C[4][0] = T(0.0);
    C[5][0] = kt2 * f.S * W;
}

} // namespace

state6 koenig_j2_drag_eccentric_column(const constants& c, const elements& chief_mean, double tau) noexcept
{
    return koenig_drag::scalar_columns<1>(c, chief_mean, tau, column1<double, koenig_drag::factors>);
}

mat7 koenig_j2_drag_eccentric_stm(const constants& c, const elements& chief_mean, double tau) noexcept
{
    mat7 m = mat7::Identity();
    m.topLeftCorner<6, 6>() = koenig_j2_stm(c, chief_mean, tau);
    m.topRightCorner<6, 1>() = koenig_j2_drag_eccentric_column(c, chief_mean, tau);
    return m;
}

namespace {

void eccentric_kernel(const model_batch& in, std::span<const double> t, std::span<double> out)
{
    koenig_drag::kernel<1>(in, t, out, koenig_eccentric_min_e, column1<simd::vd, simd::koenig_factors_lanes>);
}

constexpr model_option eccentric_options[] = {koenig_drag::mean_map_option, koenig_drag::derivatives_option,
                                              koenig_drag::da_dot_option};
constexpr model_input eccentric_needs[] = {model_input::da_dot};

} // namespace

constexpr model_entry koenig_j2_drag_eccentric_model{
    "koenig_j2_drag_eccentric",
    "Koenig, Guffanti & D'Amico, JGCD 40(7) 2017, sec. VII, App. C: J2 + differential-drag STM of the mean "
    "quasi-nonsingular ROE augmented with the drag derivative of da (7 x 7, density-model-free), the relative "
    "eccentricity decaying by the circularization constraint d(de)/dt = (1 - e) d(da)/dt; koenig_j2's mean elements "
    "and maps",
    "chief mean e >= 0.05 (below it the lane's predictions are NaN: use koenig_j2_drag), under J2 and differential "
    "drag acting mostly at perigee, derivatives constant over the horizon; otherwise as koenig_j2_drag",
    koenig_drag::chief_inputs,
    eccentric_options,
    eccentric_kernel,
    eccentric_needs};

} // namespace relmc
