#include "relmc/kernels/gim_alfriend.hpp"

#include "relmc/kernels/forces.hpp"
#include "relmc/kernels/j2_mean_elements.hpp"
#include "relmc/kernels/koenig_j2.hpp"
#include "relmc/kernels/lvlh.hpp"
#include "relmc/kernels/roe.hpp"

#include "lane_model_driver.hpp"

namespace relmc {

mat6 mean_to_osculating_roe_jacobian(const constants& c, const elements& chief_mean) noexcept
{
    const elements chief_osc = osculating_from_mean(c, chief_mean);
    auto osc_roe = [&](const state6& roe_mean) {
        return roe_from_elements(chief_osc, osculating_from_mean(c, elements_from_roe(chief_mean, roe_mean)));
    };
    constexpr double h = 1e-6;
    mat6 d;
    for (int j = 0; j < 6; ++j) {
        state6 step = state6::Zero();
        step[j] = h;
        d.col(j) = (osc_roe(step) - osc_roe(-step)) / (2.0 * h);
    }
    return d;
}

namespace {

// The parts of the STM that depend on the epoch only: the chief's mean elements and D(t0)^-1 Sigma(t0)^-1.
struct ga_epoch {
    elements chief_mean;
    mat6 to_mean_roe; //!< D(t0)^-1 Sigma(t0)^-1
    state6 rel0_H;    //!< the state the prediction propagates (unused by the STM itself)
};

ga_epoch epoch_of(const constants& c, const elements& chief0, const elements& chief_mean,
                  const state6& rel0_H = state6::Zero()) noexcept
{
    ga_epoch ep;
    ep.rel0_H = rel0_H;
    ep.chief_mean = chief_mean;
    ep.to_mean_roe = mean_to_osculating_roe_jacobian(c, ep.chief_mean).inverse() * roe_from_lvlh_matrix(c.mu, chief0);
    return ep;
}

// The STM to t, and the chief's osculating state at t (for the frame rate of the output).
mat6 stm_at(const constants& c, const ga_epoch& ep, double t, state6& rv_chief_t) noexcept
{
    const elements mean_t = j2_secular_advance(c, ep.chief_mean, t);
    const elements osc_t = osculating_from_mean(c, mean_t);
    rv_chief_t = cartesian_from_elements(osc_t, c.mu);
    return lvlh_from_roe_matrix(c.mu, osc_t) * mean_to_osculating_roe_jacobian(c, mean_t) *
           koenig_j2_stm(c, ep.chief_mean, t) * ep.to_mean_roe;
}

state6 predict_at(const constants& c, const ga_epoch& ep, double t) noexcept
{
    state6 rv_c;
    const state6 rel_osc = stm_at(c, ep, t, rv_c) * ep.rel0_H;
    return convert_velocity(rel_osc, velocity_frame::osculating, velocity_frame::rotating,
                            lvlh_from_chief(c, two_body_j2(), t, rv_c).omega_HN_H);
}

void gim_alfriend_kernel(const model_batch& in, std::span<const double> t, std::span<double> out)
{
    lane_model::batch_times(
        in, t, out,
        [&](std::size_t i) {
            return epoch_of(in.c, lane_elements(in.chief0, i), lane_elements(in.chief_inputs[0], i), lane6(in.rel0, i));
        },
        [&](const ga_epoch& ep, double tk) { return predict_at(in.c, ep, tk); });
}

constexpr const chief_transform* gim_alfriend_inputs[] = {&mean_j2_transform};

} // namespace

mat6 gim_alfriend_stm(const constants& c, const elements& chief0, double t) noexcept
{
    state6 rv_c;
    return stm_at(c, epoch_of(c, chief0, mean_from_osculating(c, chief0)), t, rv_c);
}

constexpr model_entry gim_alfriend_model{
    "gim_alfriend",
    "Gim & Alfriend, JGCD 26(6) 2003: J2 state transition matrix Sigma D Phi_mean D^-1 Sigma^-1 (mean STM of Koenig "
    "et al. 2017, D the Jacobian of the Brouwer-Lyddane map of Schaub & Junkins App. F)",
    "0 < e < 1 under J2; linear in the separation (error grows as separation^2); i away from 0 and from the critical "
    "63.4 / 116.6 deg",
    gim_alfriend_inputs,
    {},
    gim_alfriend_kernel};

} // namespace relmc
