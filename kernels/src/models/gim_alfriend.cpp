#include "relmc/kernels/models/gim_alfriend.hpp"

#include "relmc/kernels/elements/j2_mean_elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/elements/roe.hpp"
#include "relmc/kernels/forces/forces.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"

#include "models/koenig_j2_lanes.hpp"
#include "models/lane_model_driver.hpp"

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
};

ga_epoch epoch_of(const constants& c, const elements& chief0, const elements& chief_mean) noexcept
{
    ga_epoch ep;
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

using simd::relative_in_frame;
using simd::vd;

// roe_from_elements (roe.hpp) of two osculating sets over lanes, written in the small differences the map produced
// (chief and deputy share the chief's mean elements at t: the deputy's mean set differs by the ROE r, dO and
// lambda_shift are the maps' changes of the node and of M + omega + Omega), so that no angle of size 2 pi is
// subtracted: the finite differences below divide these by 2e-6.
void roe_of_osculating(const simd::osculating_lanes& chief, const simd::osculating_lanes& dep, const vd (&r)[6],
                       const simd::orbit_lanes& chief_mean, vd (&out)[6]) noexcept
{
    const vd d_raan_mean = r[5] / chief_mean.si;
    const vd d_raan = d_raan_mean + (dep.d_raan - chief.d_raan);
    out[0] = (dep.o.a - chief.o.a) / chief.o.a;
    // u' = M' + omega' = (M + omega + Omega)_mean + lambda_shift - Omega'; the deputy's mean M + omega + Omega is the
    // chief's + dlambda + d_raan (1 - cos i) (roe.hpp).
    out[1] = r[1] - d_raan_mean * chief_mean.ci + (dep.lambda_shift - chief.lambda_shift) -
             (dep.d_raan - chief.d_raan) + d_raan * chief.o.ci;
    out[2] = dep.o.e * dep.o.cw - chief.o.e * chief.o.cw;
    out[3] = dep.o.e * dep.o.sw - chief.o.e * chief.o.sw;
    out[4] = 2.0 * (simd::asin(dep.half_i) - simd::asin(chief.half_i));
    out[5] = d_raan * chief.o.si;
}

// Sigma z: lvlh_from_roe_matrix(mu, chief) z (roe.hpp) for the chief's osculating orbit o with Cartesian state rv and
// frame f, without forming the matrix: z -> classical element differences (K) -> Cartesian (the partials of
// cartesian_partials) -> LVLH, and there in the rotating convention of f's rate (Sigma's osculating convention turned
// by f's roll om_x, lvlh.hpp convert_velocity, in the same step).
void lvlh_of_roe(double mu, const simd::orbit_lanes& o, const vd (&rv)[6], const simd::lvlh_lanes& f, const vd (&z)[6],
                 vd (&out)[6]) noexcept
{
    const vd a = o.a, e = o.e, cw = o.cw, sw = o.sw, ci = o.ci, si = o.si, cO = o.cO, sO = o.sO;
    // d (a, e, i, raan, argp, M) of z (K of roe.cpp).
    const vd ie = 1.0 / e, isi = 1.0 / si;
    const vd da = a * z[0];
    const vd de = cw * z[2] + sw * z[3];
    const vd di = z[4];
    const vd dO = z[5] * isi;
    const vd dw = (-sw * z[2] + cw * z[3]) * ie;
    const vd dM = z[1] - dw - ci * isi * z[5];
    // The partials of the Cartesian state (roe.cpp cartesian_partials).
    const vd eta = sqrt((1.0 - e) * (1.0 + e));
    const vd n = sqrt(mu / (a * a * a));
    const vd sE = o.sE, cE = o.cE;
    const vd D = 1.0 - e * cE;
    const vd iD = 1.0 / D;
    const vd dE_de = sE * iD;
    const vd dX = -a * sE * dE_de - a;
    const vd dY = -a * e / eta * sE + a * eta * cE * dE_de;
    const vd dD = -cE + e * sE * dE_de;
    const vd dXd = -n * a * (cE * dE_de * D - sE * dD) * (iD * iD);
    const vd dYd = n * a * (-e / eta * cE * iD + eta * (-sE * dE_de * D - cE * dD) * (iD * iD));
    const vd P[3] = {cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si};
    const vd Q[3] = {-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si};
    const vd h[3] = {sO * si, -cO * si, ci}; // P x Q
    const vd *r = rv, *v = rv + 3;
    const vd rn2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    const vd k_M = -mu / (n * rn2 * sqrt(rn2));
    const auto cross = [](const vd(&x)[3], const vd* y, std::size_t j) {
        return j == 0 ? x[1] * y[2] - x[2] * y[1] : j == 1 ? x[2] * y[0] - x[0] * y[2] : x[0] * y[1] - x[1] * y[0];
    };
    const vd node[3] = {cO, sO, vd(0.0)};
    vd dr[3], dv[3];
    for (std::size_t j = 0; j < 3; ++j) {
        const vd z_r = j == 0 ? -r[1] : j == 1 ? r[0] : vd(0.0); // Z x r
        const vd z_v = j == 0 ? -v[1] : j == 1 ? v[0] : vd(0.0);
        dr[j] = r[j] / a * da + (dX * P[j] + dY * Q[j]) * de + cross(node, r, j) * di + z_r * dO + cross(h, r, j) * dw +
                v[j] / n * dM;
        dv[j] = -0.5 * v[j] / a * da + (dXd * P[j] + dYd * Q[j]) * de + cross(node, v, j) * di + z_v * dO +
                cross(h, v, j) * dw + k_M * r[j] * dM;
    }
    relative_in_frame(f, dr, dv, out);
}

// A block: the mean dynamics of koenig_j2 (koenig_block, its ROE at epoch the lanes' D(t0)^-1 Sigma(t0)^-1 rel0_H).
struct ga_block {
    simd::koenig_block kb;
};

// The lanes' states at t: rel_H(t) = Sigma(t) D(t) Phi(t) x0 evaluated right to left, D(t) y by central differences
// along y (step h = 1e-6 in the direction y / |y|, the scalar Jacobian's step in each unit direction), then the
// rotating convention with the J2 frame's roll.
// Flattened so that the three maps' dependency chains (chief, deputy +, deputy -) overlap (koenig_j2_lanes.cpp).
[[gnu::flatten]] void ga_predict(const constants& c, const ga_block& b, double t, vd (&out)[6]) noexcept
{
    const simd::koenig_chief_at ch = simd::koenig_chief_of(b.kb, t);
    vd y[6];
    simd::koenig_roe_at(b.kb, ch, t, y);
    const simd::osculating_lanes chief = simd::osculating_from_mean(c, ch.mean, b.kb.chief_i);
    vd ny2 = 0.0;
    for (const vd& x : y) ny2 += x * x;
    const vd ny = simd::sqrt(ny2);
    const simd::lane_set nonzero = simd::lanes_lt(vd(0.0), ny);
    const vd step = simd::choose(nonzero, 1e-6 / ny, vd(0.0));
    constexpr double h = 1e-6;
    vd roe_p[6], roe_m[6];
    for (int sign : {1, -1}) {
        vd r[6];
        for (std::size_t j = 0; j < 6; ++j) r[j] = static_cast<double>(sign) * step * y[j];
        const simd::bl_inclination di = simd::bl_inclination_of(b.kb.i + r[4]);
        const simd::osculating_lanes dep = simd::osculating_from_mean(c, simd::elements_from_roe(ch.mean, di, r), di);
        roe_of_osculating(chief, dep, r, ch.mean, sign > 0 ? roe_p : roe_m);
    }
    vd z[6];
    const vd scale = simd::choose(nonzero, ny / (2.0 * h), vd(0.0));
    for (std::size_t j = 0; j < 6; ++j) z[j] = (roe_p[j] - roe_m[j]) * scale;
    vd rv_c[6];
    simd::cartesian_of(c.mu, chief.o, rv_c);
    const simd::lvlh_lanes f = simd::lvlh_j2_of(c, rv_c);
    lvlh_of_roe(c.mu, chief.o, rv_c, f, z, out);
}

void gim_alfriend_kernel(const model_batch& in, std::span<const double> t, std::span<double> out)
{
    lane_model::batch_blocks(
        in, t, out,
        [&](std::size_t i) {
            const ga_epoch ep = epoch_of(in.c, lane_elements(in.chief0, i), lane_elements(in.chief_inputs[0], i));
            koenig_epoch kep;
            kep.chief_mean = ep.chief_mean;
            kep.roe = ep.to_mean_roe * lane6(in.rel0, i);
            kep.mean_map = true;
            return simd::koenig_lane_of(in.c, kep);
        },
        [](const simd::koenig_lane* p) { return ga_block{simd::koenig_block_of(p)}; },
        [&](const ga_block& b, double tk, vd(&s)[6]) { ga_predict(in.c, b, tk, s); });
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
