#include "relmc/kernels/models/koenig_j2_drag.hpp"

#include "relmc/kernels/models/koenig_j2_drag_eccentric.hpp"

#include "models/koenig_j2_drag_common.hpp"

namespace relmc {

namespace {

// The columns of koenig_j2_drag.hpp for T = double or simd::vd (K the factors of that lane type).
template <class T, class K> void columns3(const K& f, T tau, const koenig_drag::apsides<T>& ap, T (&D)[6][3]) noexcept
{
    const T kt2 = f.kappa * tau * tau;
    for (auto& row : D)
        for (T& x : row) x = T(0.0);
    // da_dot
    D[0][0] = tau;
    D[1][0] = -(0.75 * f.n * tau * tau + 1.75 * kt2 * f.E * f.P);
    D[2][0] = 1.75 * kt2 * ap.eyf * f.Q;
    D[3][0] = -1.75 * kt2 * ap.exf * f.Q;
    D[5][0] = 1.75 * kt2 * f.S;
    // dex_dot' (along the chief's eccentricity vector)
    D[1][1] = 0.5 * kt2 * f.e * f.F * f.G * f.P;
    D[2][1] = ap.cf * tau - 2.0 * kt2 * f.e * ap.eyf * f.G * f.Q;
    D[3][1] = ap.sf * tau + 2.0 * kt2 * f.e * ap.exf * f.G * f.Q;
    D[5][1] = -2.0 * kt2 * f.e * f.G * f.S;
    // dey_dot' (normal to it)
    D[2][2] = -ap.sf * tau;
    D[3][2] = ap.cf * tau;
}

} // namespace

drag_columns3 koenig_j2_drag_columns(const constants& c, const elements& chief_mean, double tau) noexcept
{
    return koenig_drag::scalar_columns<3>(c, chief_mean, tau, columns3<double, koenig_drag::factors>);
}

mat9 koenig_j2_drag_stm(const constants& c, const elements& chief_mean, double tau) noexcept
{
    mat9 m = mat9::Identity();
    m.topLeftCorner<6, 6>() = koenig_j2_stm(c, chief_mean, tau);
    m.topRightCorner<6, 3>() = koenig_j2_drag_columns(c, chief_mean, tau);
    return m;
}

namespace {

void drag_kernel(const model_batch& in, std::span<const double> t, std::span<double> out)
{
    koenig_drag::kernel<3>(in, t, out, 0.0, columns3<simd::vd, simd::koenig_factors_lanes>);
}

void drag_sensitivity(const constants& c, const elements& chief_mean, double tau, double* out) noexcept
{
    const drag_columns3 D = koenig_j2_drag_columns(c, chief_mean, tau);
    for (int q = 0; q < 3; ++q)
        for (int r = 0; r < 6; ++r) out[6 * q + r] = D(r, q);
}

void eccentric_sensitivity(const constants& c, const elements& chief_mean, double tau, double* out) noexcept
{
    const state6 C = koenig_j2_drag_eccentric_column(c, chief_mean, tau);
    for (int r = 0; r < 6; ++r) out[r] = C[r];
}

constexpr model_option drag_options[] = {koenig_drag::mean_map_option, koenig_drag::derivatives_option,
                                         koenig_drag::da_dot_option, koenig_drag::dex_dot_option,
                                         koenig_drag::dey_dot_option};
constexpr model_input drag_needs[] = {model_input::da_dot, model_input::dex_dot, model_input::dey_dot};

} // namespace

constexpr model_entry koenig_j2_drag_model{
    "koenig_j2_drag",
    "Koenig, Guffanti & D'Amico, JGCD 40(7) 2017, sec. VIII, App. D: J2 + differential-drag STM of the mean "
    "quasi-nonsingular ROE augmented with the drag derivatives of da, dex, dey (9 x 9, density-model-free), the "
    "mean elements and maps of koenig_j2",
    "any 0 <= e < 1 under J2 and differential drag with derivatives constant over the horizon (the chief's own decay "
    "not modelled); koenig_j2's domain otherwise (linear in the ROE; i away from 0 and the critical 63.4 / 116.6 deg); "
    "derivatives = gauss or fit come from the engine (a study's truth; relmc propagate's --forces and "
    "--cd_area_over_mass), NaN for a caller that gives none",
    koenig_drag::chief_inputs,
    drag_options,
    drag_kernel,
    drag_needs};

namespace {

constexpr koenig_drag_model drag_models[] = {
    {&koenig_j2_drag_model, 3, drag_sensitivity, 0.0},
    {&koenig_j2_drag_eccentric_model, 1, eccentric_sensitivity, koenig_eccentric_min_e},
};

} // namespace

const koenig_drag_model* koenig_drag_model_of(const model_entry& m) noexcept
{
    for (const koenig_drag_model& x : drag_models)
        if (x.entry == &m) return &x;
    return nullptr;
}

drag_derivatives koenig_drag_source(const model_entry& m, std::span<const double> options) noexcept
{
    const double v =
        options.empty() ? m.options[koenig_drag::opt_derivatives].default_value : options[koenig_drag::opt_derivatives];
    return static_cast<drag_derivatives>(v);
}

} // namespace relmc
