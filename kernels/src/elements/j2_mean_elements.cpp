#include "relmc/kernels/elements/j2_mean_elements.hpp"

#include "relmc/kernels/elements/j2_mean_rates.hpp"

#include <algorithm>
#include <cmath>

namespace relmc {

namespace {

// Schaub & Junkins Appendix F with the given gamma2 (> 0: mean -> osculating, < 0: osculating -> mean); the elements
// on the right-hand side are those of the starting set.
elements brouwer_lyddane_map(const elements& el, double gamma2) noexcept
{
    const double a = el.a, e = el.e, i = el.i, raan = el.raan, w = el.argp, f = el.f;
    const double eta2 = (1.0 - e) * (1.0 + e);
    const double eta = std::sqrt(eta2);
    const double eta3 = eta2 * eta;
    const double eta6 = eta3 * eta3;
    const double g2p = gamma2 / (eta2 * eta2); // gamma2'
    const double ci = std::cos(i), si = std::sin(i);
    const double c2 = ci * ci, c4 = c2 * c2, c6 = c4 * c2;
    const double s2 = 1.0 - c2;
    const double crit = 1.0 - 5.0 * c2; // vanishes at the critical inclination
    const double cf = std::cos(f), sf = std::sin(f);
    const double aor = (1.0 + e * cf) / eta2; // a / r
    const double aor3 = aor * aor * aor;
    const double aeor2 = aor * aor * eta2; // (a eta / r)^2
    const double M = mean_from_true(f, e);
    const double center = f - M + e * sf; // f - M + e sin f
    const double c2w = std::cos(2.0 * w), s2w = std::sin(2.0 * w);
    const double cw1 = std::cos(2.0 * w + f), sw1 = std::sin(2.0 * w + f);
    const double cw2 = std::cos(2.0 * w + 2.0 * f), sw2 = std::sin(2.0 * w + 2.0 * f);
    const double cw3 = std::cos(2.0 * w + 3.0 * f), sw3 = std::sin(2.0 * w + 3.0 * f);

    const double a_new = a + a * gamma2 * ((3.0 * c2 - 1.0) * (aor3 - 1.0 / eta3) + 3.0 * s2 * aor3 * cw2);

    const double lp = 1.0 - 11.0 * c2 - 40.0 * c4 / crit; // long-period factor
    const double de1 = g2p / 8.0 * e * eta2 * lp * c2w;
    const double cubic = 3.0 * cf + 3.0 * e * cf * cf + e * e * cf * cf * cf;
    const double de = de1 + eta2 / 2.0 *
                                (gamma2 * ((3.0 * c2 - 1.0) / eta6 * (e * eta + e / (1.0 + eta) + cubic) +
                                           3.0 * s2 / eta6 * (e + cubic) * cw2) -
                                 g2p * s2 * (3.0 * cw1 + cw3));
    // e de1 / tan i written with cos i / sin i; de1 carries the factor e, so the term vanishes with e.
    const double di = -e * de1 / eta2 * ci / si + g2p / 2.0 * ci * si * (3.0 * cw2 + 3.0 * e * cw1 + e * cw3);

    const double sp_arg = 3.0 * sw2 + 3.0 * e * sw1 + e * sw3;
    const double node_lp = 11.0 + 80.0 * c2 / crit + 200.0 * c4 / (crit * crit);
    // Brouwer's short-period bracket of the mean anomaly (e dM carries -gamma2'/4 eta^3 of it; the argument of perigee
    // +gamma2'/4 eta^2 / e of it, so their sum in M + omega keeps gamma2'/4 e eta^2 / (1 + eta) of it).
    const double mean_anomaly_sp = 2.0 * (3.0 * c2 - 1.0) * (aeor2 + aor + 1.0) * sf +
                                   3.0 * s2 * ((-aeor2 - aor + 1.0) * sw1 + (aeor2 + aor + 1.0 / 3.0) * sw3);
    const double lambda_shift = g2p / 4.0 * e * eta2 / (1.0 + eta) * mean_anomaly_sp + g2p / 8.0 * eta3 * lp * s2w -
                                g2p / 16.0 *
                                    (2.0 + e * e - 11.0 * (2.0 + 3.0 * e * e) * c2 -
                                     40.0 * (2.0 + 5.0 * e * e) * c4 / crit - 400.0 * e * e * c6 / (crit * crit)) *
                                    s2w +
                                g2p / 4.0 * (-6.0 * crit * center + (3.0 - 5.0 * c2) * sp_arg) -
                                g2p / 8.0 * e * e * ci * node_lp * s2w - g2p / 2.0 * ci * (6.0 * center - sp_arg);
    const double e_dM = g2p / 8.0 * e * eta3 * lp * s2w - g2p / 4.0 * eta3 * mean_anomaly_sp;
    const double draan = -g2p / 8.0 * e * e * ci * node_lp * s2w - g2p / 2.0 * ci * (6.0 * center - sp_arg);

    // Lyddane's recombination: regular at e = 0 and i = 0.
    const double sM = std::sin(M), cM = std::cos(M);
    const double d1 = (e + de) * sM + e_dM * cM;
    const double d2 = (e + de) * cM - e_dM * sM;
    const double M_new = std::atan2(d1, d2);
    const double e_new = std::hypot(d1, d2);
    const double sh = std::sin(i / 2.0), ch = std::cos(i / 2.0);
    const double sO = std::sin(raan), cO = std::cos(raan);
    const double d3 = (sh + ch * di / 2.0) * sO + sh * draan * cO;
    const double d4 = (sh + ch * di / 2.0) * cO - sh * draan * sO;
    const double raan_new = std::atan2(d3, d4);
    const double i_new = 2.0 * std::asin(std::min(1.0, std::hypot(d3, d4)));
    const double lambda_new = M + w + raan + lambda_shift;

    elements out;
    out.a = a_new;
    out.e = e_new;
    out.i = i_new;
    // Keep raan and M in the revolution of the input (atan2 returns (-pi, pi]): the map changes them by O(J2).
    out.raan = raan + std::remainder(raan_new - raan, two_pi);
    const double M_cont = M + std::remainder(M_new - M, two_pi);
    out.argp = lambda_new - M_cont - out.raan;
    // M (from mean_from_true) is in f's revolution and true_from_mean keeps M's: f stays continuous with the input's.
    out.f = true_from_mean(M_cont, e_new);
    return out;
}

} // namespace

elements osculating_from_mean(const constants& c, const elements& mean) noexcept
{
    const double ra = c.r_e / mean.a;
    return brouwer_lyddane_map(mean, 0.5 * c.j2 * ra * ra);
}

elements mean_from_osculating(const constants& c, const elements& osc) noexcept
{
    const double ra = c.r_e / osc.a;
    return brouwer_lyddane_map(osc, -0.5 * c.j2 * ra * ra);
}

j2_secular_rates j2_secular_rates_of(const constants& c, const elements& mean) noexcept
{
    const j2_rates r = j2_mean_rates(c, j2_rate_args{mean.a, mean.e, mean.i, 0.0, 0.0});
    j2_secular_rates s;
    s.raan_dot = r.raan_dot;
    s.argp_dot = r.argp_dot;
    s.mean_anomaly_dot = j2_mean_anomaly_rate_eq16(c, mean.a, mean.e, mean.i);
    return s;
}

elements j2_secular_advance(const constants& c, const elements& mean, double dt) noexcept
{
    const j2_secular_rates r = j2_secular_rates_of(c, mean);
    elements out = mean;
    out.raan += r.raan_dot * dt;
    out.argp += r.argp_dot * dt;
    out.f = true_from_mean(mean_from_true(mean.f, mean.e) + r.mean_anomaly_dot * dt, mean.e);
    return out;
}

namespace {

void mean_j2_kernel(const constants& c, soa_cview osculating, soa_view out) noexcept
{
    for (std::size_t i = 0; i < osculating.n; ++i)
        set_lane_elements(out, i, mean_from_osculating(c, lane_elements(osculating, i)));
}

} // namespace

constexpr chief_transform mean_j2_transform{
    "mean_j2",
    "first-order Brouwer-Lyddane mean elements (Schaub & Junkins App. F, j2_mean_elements.hpp): mean a, e, i, raan, "
    "argp and the true anomaly of the mean anomaly",
    mean_j2_kernel};

} // namespace relmc
