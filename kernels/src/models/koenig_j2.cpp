#include "relmc/kernels/models/koenig_j2.hpp"

#include "relmc/kernels/elements/j2_mean_elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/elements/roe.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include "models/koenig_j2_lanes.hpp"
#include "models/lane_model_driver.hpp"

#include <cmath>

namespace relmc {

mat6 koenig_j2_stm(const constants& c, const elements& chief_mean, double tau) noexcept
{
    const koenig_factors f = koenig_factors_of(c, chief_mean);
    const double e = chief_mean.e;
    const double wdot = f.kappa * f.Q;
    const double wf = chief_mean.argp + wdot * tau;
    const koenig_stm_entries<double> s =
        koenig_stm_entries_of<double>(f, tau, e * std::cos(chief_mean.argp), e * std::sin(chief_mean.argp),
                                      e * std::cos(wf), e * std::sin(wf), std::cos(wdot * tau), std::sin(wdot * tau));
    mat6 m = mat6::Identity();
    m(1, 0) = s.m10;
    m(1, 2) = s.m12;
    m(1, 3) = s.m13;
    m(1, 4) = s.m14;
    m(2, 0) = s.m20;
    m(2, 2) = s.m22;
    m(2, 3) = s.m23;
    m(2, 4) = s.m24;
    m(3, 0) = s.m30;
    m(3, 2) = s.m32;
    m(3, 3) = s.m33;
    m(3, 4) = s.m34;
    m(5, 0) = s.m50;
    m(5, 2) = s.m52;
    m(5, 3) = s.m53;
    m(5, 4) = s.m54;
    return m;
}

koenig_epoch koenig_epoch_of(const constants& c, const elements& chief0, const elements& chief_mean,
                             const state6& rel0_H, bool mean_map) noexcept
{
    const state6 rv_c = cartesian_from_elements(chief0, c.mu);
    const state6 rv_d =
        inertial_from_relative(rv_c, rel0_H, lvlh_from_elements(chief0, c.mu), velocity_frame::osculating);
    const elements deputy0 = elements_from_cartesian(rv_d, c.mu);
    koenig_epoch ep;
    ep.mean_map = mean_map;
    ep.chief_mean = mean_map ? chief_mean : chief0;
    ep.roe = roe_from_elements(ep.chief_mean, mean_map ? mean_from_osculating(c, deputy0) : deputy0);
    return ep;
}

state6 koenig_state_at(const constants& c, const koenig_epoch& ep, const state6& roe_t, double t) noexcept
{
    const elements chief_mean_t = j2_secular_advance(c, ep.chief_mean, t);
    const elements deputy_mean_t = elements_from_roe(chief_mean_t, roe_t);
    const state6 rv_c =
        cartesian_from_elements(ep.mean_map ? osculating_from_mean(c, chief_mean_t) : chief_mean_t, c.mu);
    const state6 rv_d =
        cartesian_from_elements(ep.mean_map ? osculating_from_mean(c, deputy_mean_t) : deputy_mean_t, c.mu);
    return relative_from_inertial(rv_c, rv_d, lvlh_from_chief(c, two_body_j2(), t, rv_c), velocity_frame::rotating);
}

state6 koenig_roe_of_states(const constants& c, const state6& chief_N, const state6& deputy_N, bool mean_map) noexcept
{
    const elements chief = elements_from_cartesian(chief_N, c.mu);
    const elements deputy = elements_from_cartesian(deputy_N, c.mu);
    return mean_map ? roe_from_elements(mean_from_osculating(c, chief), mean_from_osculating(c, deputy))
                    : roe_from_elements(chief, deputy);
}

namespace {

void koenig_j2_kernel(const model_batch& in, std::span<const double> t, std::span<double> out)
{
    const bool mean_map = in.options[0] != 0.0;
    lane_model::batch_blocks(
        in, t, out,
        [&](std::size_t i) {
            return simd::koenig_lane_of(in.c, koenig_epoch_of(in.c, lane_elements(in.chief0, i),
                                                              lane_elements(in.chief_inputs[0], i), lane6(in.rel0, i),
                                                              mean_map));
        },
        simd::koenig_block_of,
        [&](const simd::koenig_block& b, double tk, simd::vd(&s)[6]) {
            const simd::koenig_chief_at ch = simd::koenig_chief_of(b, tk);
            simd::vd roe[6];
            simd::koenig_roe_at(b, ch, tk, roe);
            simd::koenig_state_at(in.c, b, ch, roe, s);
        });
}

constexpr const chief_transform* koenig_j2_inputs[] = {&mean_j2_transform};

// The STM is that of the mean ROE; mean_map = 0 hands it the osculating elements instead, as a flight code without a
// mean-element map would, so that a study measures what the map is worth (docs/studies.md, [models]).
constexpr model_option koenig_j2_options[] = {
    {"mean_map", "-",
     "1: osculating <-> mean Brouwer-Lyddane maps at epoch and at t (the paper's use); 0: the osculating elements "
     "taken as mean",
     1.0, 0.0, 1.0, true},
};

} // namespace

constexpr model_entry koenig_j2_model{
    "koenig_j2",
    "Koenig, Guffanti & D'Amico, JGCD 40(7) 2017: J2 state transition matrix of the mean quasi-nonsingular ROE, with "
    "the first-order Brouwer-Lyddane mean elements of Schaub & Junkins App. F",
    "any 0 <= e < 1 under J2; linear in the ROE (error grows as separation^2); i away from 0 and from the critical "
    "63.4 / 116.6 deg",
    koenig_j2_inputs,
    koenig_j2_options,
    koenig_j2_kernel};

} // namespace relmc
