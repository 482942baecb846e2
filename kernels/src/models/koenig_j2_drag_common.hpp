// What the two drag models (koenig_j2_drag.cpp, koenig_j2_drag_eccentric.cpp) share: their options, the orbital
// factors of the STM entries, and the registry kernel (koenig_j2_drag.hpp). Private to kernels/src.
#pragma once

#include "relmc/kernels/elements/j2_mean_elements.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"
#include "relmc/kernels/models/koenig_j2_drag.hpp"

#include "models/koenig_j2_lanes.hpp"
#include "models/lane_model_driver.hpp"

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
struct factors : koenig_factors {
    double cf, sf, exf, eyf;
};
inline factors factors_of(const constants& c, const elements& chief_mean, double tau) noexcept
{
    factors f{};
    static_cast<koenig_factors&>(f) = koenig_factors_of(c, chief_mean);
    const double wf = chief_mean.argp + f.kappa * f.Q * tau;
    f.cf = std::cos(wf);
    f.sf = std::sin(wf);
    f.exf = f.e * f.cf;
    f.eyf = f.e * f.sf;
    return f;
}

// The drag columns D (6 x k) at tau of the chief with factors f (koenig_factors or its lanes) and apsidal state cf,
// sf (cos, sin of omega + omega_dot tau), exf = e cf, eyf = e sf: T = double (the scalar functions) or simd::vd.
template <class T> struct apsides {
    T cf, sf, exf, eyf;
};

// The scalar form of a drag model's columns: fn (the model's column template at T = double, filling D[6][k]) at the
// chief's mean elements and tau, as a 6 x k matrix.
template <int k, class Fn>
[[nodiscard]] Eigen::Matrix<double, 6, k> scalar_columns(const constants& c, const elements& chief_mean, double tau,
                                                         Fn fn) noexcept
{
    const factors f = factors_of(c, chief_mean, tau);
    double D[6][k];
    fn(f, tau, apsides<double>{f.cf, f.sf, f.exf, f.eyf}, D);
    Eigen::Matrix<double, 6, k> m;
    for (int r = 0; r < 6; ++r)
        for (int q = 0; q < k; ++q) m(r, q) = D[r][q];
    return m;
}

// One lane's epoch: koenig_j2's, the lane's drag derivatives (k of them) and whether the model predicts for it.
struct lane_epoch {
    simd::koenig_lane kl;
    std::array<double, 3> d{};
    bool drag = false; // some derivative is not zero (NaN included)
    bool valid = true; // the chief's mean e is in the model's domain
};

// A block of lane_epochs.
struct block_epoch {
    simd::koenig_block kb;
    simd::vd d[3];
    simd::vmask drag, valid;
};

// The registry kernel of a drag model with k = entry.needs.size() inputs; columns(f, tau, apsides, D) fills the
// 6 x k columns D[r][q] over lanes.
template <std::size_t k, class Columns>
void kernel(const model_batch& in, std::span<const double> t, std::span<double> out, double min_e, Columns columns)
{
    using simd::vd;
    const bool mean_map = in.options[opt_mean_map] != 0.0;
    const auto source = static_cast<drag_derivatives>(in.options[opt_derivatives]);
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    lane_model::batch_blocks(
        in, t, out,
        [&](std::size_t i) {
            lane_epoch le;
            le.kl = simd::koenig_lane_of(in.c, koenig_epoch_of(in.c, lane_elements(in.chief0, i),
                                                               lane_elements(in.chief_inputs[0], i), lane6(in.rel0, i),
                                                               mean_map));
            le.valid = !(le.kl.ep.chief_mean.e < min_e);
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
        [&](const lane_epoch* p) {
            block_epoch b;
            simd::koenig_lane kl[simd::width];
            for (std::size_t l = 0; l < simd::width; ++l) kl[l] = p[l].kl;
            b.kb = simd::koenig_block_of(kl);
            for (std::size_t q = 0; q < k; ++q) b.d[q] = simd::gather(p, [q](const lane_epoch& le) { return le.d[q]; });
            const vd drag = simd::gather(p, [](const lane_epoch& le) { return le.drag ? 1.0 : 0.0; });
            const vd valid = simd::gather(p, [](const lane_epoch& le) { return le.valid ? 1.0 : 0.0; });
            b.drag = drag.v != 0.0;
            b.valid = valid.v != 0.0;
            return b;
        },
        [&](const block_epoch& b, double tk, vd(&s)[6]) {
            const simd::koenig_chief_at ch = simd::koenig_chief_of(b.kb, tk);
            vd roe[6];
            simd::koenig_roe_at(b.kb, ch, tk, roe);
            // d = 0 adds nothing: the lane's prediction is then koenig_j2's, to the bit.
            vd D[6][k];
            columns(b.kb.f, vd(tk), apsides<vd>{ch.mean.cw, ch.mean.sw, ch.exf, ch.eyf}, D);
            for (std::size_t r = 0; r < 6; ++r) {
                vd add = 0.0;
                for (std::size_t q = 0; q < k; ++q) add += D[r][q] * b.d[q];
                roe[r] = simd::select(b.drag, roe[r] + add, roe[r]);
            }
            simd::koenig_state_at(in.c, b.kb, ch, roe, s);
            for (std::size_t j = 0; j < 6; ++j) s[j] = simd::select(b.valid, s[j], vd(nan));
        });
}

inline constexpr const chief_transform* chief_inputs[] = {&mean_j2_transform};

} // namespace relmc::koenig_drag
