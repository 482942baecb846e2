// What the two drag models (koenig_j2_drag.cpp, koenig_j2_drag_eccentric.cpp) share: their options, the orbital
// factors of the STM entries, and the registry kernel (koenig_j2_drag.hpp). Private to kernels/src.
#pragma once

#include "relmc/kernels/j2_mean_elements.hpp"
#include "relmc/kernels/koenig_j2.hpp"
#include "relmc/kernels/koenig_j2_drag.hpp"

#include "lane_model_driver.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace relmc::koenig_drag {

// Option indices (both models: mean_map first, as in koenig_j2, then derivatives, then the given values).
inline constexpr std::size_t opt_mean_map = 0;
inline constexpr std::size_t opt_derivatives = 1;
inline constexpr std::size_t opt_given = 2;

inline constexpr model_option mean_map_option{
    "mean_map",
    "-",
    "1: osculating <-> mean Brouwer-Lyddane maps at epoch and at t (the paper's use); 0: the osculating elements "
    "taken as mean",
    1.0,
    0.0,
    1.0,
    true};
inline constexpr model_option derivatives_option{
    "derivatives",
    "-",
    "where the drag derivatives come from: zero (drag-blind: koenig_j2), gauss (the truth's density model and "
    "C_D A / m at t0, Gauss's equations averaged over an orbit), fit (least squares to the truth's mean ROE over "
    "the first orbit: an ideal navigation filter), given (the options da_dot ..)",
    static_cast<double>(drag_derivatives::gauss),
    0.0,
    static_cast<double>(drag_derivatives_names.size() - 1),
    true,
    drag_derivatives_names};
// Range of the given derivatives: |da_dot| of a 100 % C_D A / m difference at 200 km is ~1e-8 / s.
inline constexpr double given_limit = 1e-5;
inline constexpr model_option da_dot_option{
    "da_dot", "1/s", "derivatives = given: d(delta a)/dt of differential drag", 0.0, -given_limit, given_limit, false};
inline constexpr model_option dex_dot_option{
    "dex_dot",
    "1/s",
    "derivatives = given: d(delta e)/dt of differential drag along the chief's mean eccentricity vector",
    0.0,
    -given_limit,
    given_limit,
    false};
inline constexpr model_option dey_dot_option{
    "dey_dot", "1/s",        "derivatives = given: d(delta e)/dt of differential drag normal to it (90 deg ahead)",
    0.0,       -given_limit, given_limit,
    false};

// The orbital factors of koenig_j2.hpp for a chief's mean elements, and the apsidal state at tau.
struct factors {
    double n, e, eta, kappa, E, F, G, P, Q, S, cf, sf, exf, eyf;
};
inline factors factors_of(const constants& c, const elements& chief_mean, double tau) noexcept
{
    factors f{};
    const double a = chief_mean.a, e = chief_mean.e, i = chief_mean.i;
    const double eta2 = (1.0 - e) * (1.0 + e);
    f.n = std::sqrt(c.mu / (a * a * a));
    f.e = e;
    f.eta = std::sqrt(eta2);
    const double ra = c.r_e / a;
    f.kappa = 0.75 * c.j2 * ra * ra * f.n / (eta2 * eta2);
    f.E = 1.0 + f.eta;
    f.F = 4.0 + 3.0 * f.eta;
    f.G = 1.0 / eta2;
    const double ci = std::cos(i), si = std::sin(i);
    f.P = 3.0 * ci * ci - 1.0;
    f.Q = 5.0 * ci * ci - 1.0;
    f.S = 2.0 * si * ci;
    const double wf = chief_mean.argp + f.kappa * f.Q * tau;
    f.cf = std::cos(wf);
    f.sf = std::sin(wf);
    f.exf = e * f.cf;
    f.eyf = e * f.sf;
    return f;
}

// One lane's epoch: koenig_j2's, the lane's drag derivatives (k of them) and whether the model predicts for it.
struct lane_epoch {
    koenig_epoch ep;
    std::array<double, 3> d{};
    bool drag = false; // some derivative is not zero (NaN included)
    bool valid = true; // the chief's mean e is in the model's domain
};

// The registry kernel of a drag model with k = entry.needs.size() inputs; Columns(c, chief_mean, tau) -> 6 x k.
template <std::size_t k, class Columns>
void kernel(const model_batch& in, std::span<const double> t, std::span<double> out, double min_e, Columns columns)
{
    const bool mean_map = in.options[opt_mean_map] != 0.0;
    const auto source = static_cast<drag_derivatives>(in.options[opt_derivatives]);
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    lane_model::batch_times(
        in, t, out,
        [&](std::size_t i) {
            lane_epoch le;
            le.ep = koenig_epoch_of(in.c, lane_elements(in.chief0, i), lane_elements(in.chief_inputs[0], i),
                                    lane6(in.rel0, i), mean_map);
            le.valid = !(le.ep.chief_mean.e < min_e);
            for (std::size_t q = 0; q < k; ++q) {
                switch (source) {
                case drag_derivatives::zero:
                    le.d[q] = 0.0;
                    break;
                case drag_derivatives::given:
                    le.d[q] = in.options[opt_given + q];
                    break;
                case drag_derivatives::gauss:
                case drag_derivatives::fit:
                    le.d[q] = in.lane_inputs.data.empty() ? nan : in.lane_inputs.at(q, i);
                    break;
                }
                le.drag = le.drag || le.d[q] != 0.0;
            }
            return le;
        },
        [&](const lane_epoch& le, double tk) -> state6 {
            if (!le.valid) return state6::Constant(nan);
            state6 roe_t = koenig_j2_stm(in.c, le.ep.chief_mean, tk) * le.ep.roe;
            // d = 0 adds nothing: the prediction is then koenig_j2's, to the bit.
            if (le.drag) {
                const Eigen::Matrix<double, 6, k> D = columns(in.c, le.ep.chief_mean, tk);
                for (std::size_t q = 0; q < k; ++q) roe_t += D.col(static_cast<Eigen::Index>(q)) * le.d[q];
            }
            return koenig_state_at(in.c, le.ep, roe_t, tk);
        });
}

inline constexpr const chief_transform* chief_inputs[] = {&mean_j2_transform};

} // namespace relmc::koenig_drag
