// The lanes of koenig_j2_lanes.hpp. Every function here is compiled once, in this file: koenig_j2 and the drag models
// call the same machine code, so a drag model with zero derivatives gives koenig_j2's bits (inlined into each
// model's file, GCC contracts a * b + c into FMAs differently and the last bits differ: measured).
#include "models/koenig_j2_lanes.hpp"

#include <cmath>

namespace relmc {

koenig_factors koenig_factors_of(const constants& c, const elements& chief_mean) noexcept
{
    koenig_factors f{};
    const double a = chief_mean.a, e = chief_mean.e, i = chief_mean.i;
    const double eta2 = (1.0 - e) * (1.0 + e);
    f.e = e;
    f.eta = std::sqrt(eta2);
    f.n = std::sqrt(c.mu / (a * a * a));
    const double ra = c.r_e / a;
    f.kappa = 0.75 * c.j2 * ra * ra * f.n / (eta2 * eta2);
    f.E = 1.0 + f.eta;
    f.F = 4.0 + 3.0 * f.eta;
    f.G = 1.0 / eta2;
    const double ci = std::cos(i), si = std::sin(i);
    f.P = 3.0 * ci * ci - 1.0;
    f.Q = 5.0 * ci * ci - 1.0;
    f.S = 2.0 * si * ci;
    f.T = si * si;
    return f;
}

namespace simd {

koenig_lane koenig_lane_of(const constants& c, const koenig_epoch& ep) noexcept
{
    koenig_lane l;
    l.ep = ep;
    l.M0 = mean_from_true(ep.chief_mean.f, ep.chief_mean.e);
    l.rates = j2_secular_rates_of(c, ep.chief_mean);
    l.f = koenig_factors_of(c, ep.chief_mean);
    l.cw0 = std::cos(ep.chief_mean.argp);
    l.sw0 = std::sin(ep.chief_mean.argp);
    return l;
}

koenig_block koenig_block_of(const koenig_lane* p) noexcept
{
    koenig_block b;
    b.mean_map = p[0].ep.mean_map;
    b.a = gather(p, [](const koenig_lane& l) { return l.ep.chief_mean.a; });
    b.e = gather(p, [](const koenig_lane& l) { return l.ep.chief_mean.e; });
    b.i = gather(p, [](const koenig_lane& l) { return l.ep.chief_mean.i; });
    b.raan0 = gather(p, [](const koenig_lane& l) { return l.ep.chief_mean.raan; });
    b.argp0 = gather(p, [](const koenig_lane& l) { return l.ep.chief_mean.argp; });
    b.M0 = gather(p, [](const koenig_lane& l) { return l.M0; });
    b.raan_dot = gather(p, [](const koenig_lane& l) { return l.rates.raan_dot; });
    b.argp_dot = gather(p, [](const koenig_lane& l) { return l.rates.argp_dot; });
    b.M_dot = gather(p, [](const koenig_lane& l) { return l.rates.mean_anomaly_dot; });
    b.cw0 = gather(p, [](const koenig_lane& l) { return l.cw0; });
    b.sw0 = gather(p, [](const koenig_lane& l) { return l.sw0; });
    for (std::size_t j = 0; j < 6; ++j)
        b.roe0[j] = gather(p, [j](const koenig_lane& l) { return l.ep.roe[static_cast<Eigen::Index>(j)]; });
    b.f.n = gather(p, [](const koenig_lane& l) { return l.f.n; });
    b.f.e = gather(p, [](const koenig_lane& l) { return l.f.e; });
    b.f.eta = gather(p, [](const koenig_lane& l) { return l.f.eta; });
    b.f.kappa = gather(p, [](const koenig_lane& l) { return l.f.kappa; });
    b.f.E = gather(p, [](const koenig_lane& l) { return l.f.E; });
    b.f.F = gather(p, [](const koenig_lane& l) { return l.f.F; });
    b.f.G = gather(p, [](const koenig_lane& l) { return l.f.G; });
    b.f.P = gather(p, [](const koenig_lane& l) { return l.f.P; });
    b.f.Q = gather(p, [](const koenig_lane& l) { return l.f.Q; });
    b.f.S = gather(p, [](const koenig_lane& l) { return l.f.S; });
    b.f.T = gather(p, [](const koenig_lane& l) { return l.f.T; });
    b.kc = kepler_constants_of(b.e);
    b.chief_i = bl_inclination_of(b.i);
    b.dep_i = bl_inclination_of(b.i + b.roe0[4]);
    return b;
}

koenig_chief_at koenig_chief_of(const koenig_block& b, double t) noexcept
{
    koenig_chief_at ch;
    orbit_lanes& m = ch.mean;
    m.a = b.a;
    m.e = b.e;
    m.ci = b.chief_i.ci;
    m.si = b.chief_i.si;
    m.raan = b.raan0 + b.raan_dot * t;
    m.argp = b.argp0 + b.argp_dot * t;
    m.M = remainder_two_pi(b.M0 + b.M_dot * t);
    const kepler_solution ks = solve_kepler(m.M, b.kc);
    m.sE = ks.sE;
    m.cE = ks.cE;
    const sincos_result sw = sincos(m.argp), sO = sincos(m.raan);
    m.cw = sw.c;
    m.sw = sw.s;
    m.cO = sO.c;
    m.sO = sO.s;
    ch.exf = b.e * m.cw;
    ch.eyf = b.e * m.sw;
    // omega_dot tau = argp(t) - argp(t0): its angle by the difference formula.
    ch.cw = m.cw * b.cw0 + m.sw * b.sw0;
    ch.sw = m.sw * b.cw0 - m.cw * b.sw0;
    return ch;
}

void koenig_roe_at(const koenig_block& b, const koenig_chief_at& ch, double t, vd (&roe)[6]) noexcept
{
    const koenig_stm_entries<vd> m =
        koenig_stm_entries_of<vd>(b.f, vd(t), b.e * b.cw0, b.e * b.sw0, ch.exf, ch.eyf, ch.cw, ch.sw);
    apply_stm(m, b.roe0, roe);
}

namespace {

// The deputy's state relative to the chief (inertial states rv_c, rv_d) in the chief's LVLH frame, with the frame's
// true rate under two-body + J2 (lvlh.hpp lvlh_from_chief(c, two_body_j2(), t, rv_c), `rotating`).
void relative_in_j2_frame(const constants& c, const vd (&rv_c)[6], const vd (&rv_d)[6], vd (&out)[6]) noexcept
{
    const lvlh_lanes f = lvlh_j2_of(c, rv_c);
    vd d[3], dv[3];
    for (std::size_t j = 0; j < 3; ++j) {
        d[j] = rv_d[j] - rv_c[j];
        dv[j] = rv_d[3 + j] - rv_c[3 + j];
    }
    relative_in_frame(f, d, dv, out);
}

} // namespace

// Flattened: the chief's and the deputy's maps (two independent dependency chains, each latency-bound: Kepler's
// Halley steps, divisions) inlined side by side so that the core overlaps them (bench_analytic bm_koenig_j2/batch:
// CPU time 52.6 -> 44.0 ms).
[[gnu::flatten]] void koenig_state_at(const constants& c, const koenig_block& b, const koenig_chief_at& ch,
                                      const vd (&roe)[6], vd (&out)[6]) noexcept
{
    const orbit_lanes dep = elements_from_roe(ch.mean, b.dep_i, roe);
    vd rv_c[6], rv_d[6];
    if (b.mean_map) {
        cartesian_of(c.mu, osculating_from_mean(c, ch.mean, b.chief_i).o, rv_c);
        cartesian_of(c.mu, osculating_from_mean(c, dep, b.dep_i).o, rv_d);
    } else {
        cartesian_of(c.mu, ch.mean, rv_c);
        cartesian_of(c.mu, dep, rv_d);
    }
    relative_in_j2_frame(c, rv_c, rv_d, out);
}

} // namespace simd
} // namespace relmc
