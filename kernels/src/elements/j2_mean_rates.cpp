#include "relmc/kernels/elements/j2_mean_rates.hpp"

#include <cmath>

namespace relmc {

j2_rate_args j2_rate_args_from_elements(const elements& el) noexcept
{
    j2_rate_args x;
    x.a = el.a;
    x.e = el.e;
    x.i = el.i;
    x.a_over_r = (1.0 + el.e * std::cos(el.f)) / ((1.0 - el.e) * (1.0 + el.e));
    x.sin_phi = std::sin(el.i) * std::sin(el.argp + el.f);
    return x;
}

j2_rate_args j2_rate_args_from_cartesian(const state6& rv_N, double mu) noexcept
{
    const elements el = elements_from_cartesian(rv_N, mu);
    const double rn = rv_N.head<3>().norm();
    return {el.a, el.e, el.i, el.a / rn, rv_N[2] / rn};
}

namespace {

// K = 3/2 J2 n (R_E / a)^2 [rad/s]: the paper's 3/2 J2 a^-7/2 in SI.
struct rate_terms {
    double n;  //!< [rad/s] mean motion of the given a
    double k;  //!< [rad/s] 3/2 J2 n (R_E/a)^2
    double q2; //!< [-] (1 - e^2)^-1
    double si; //!< [-] sin i
    double ci; //!< [-] cos i
};

rate_terms terms(const constants& c, double a, double e, double i) noexcept
{
    rate_terms t;
    t.n = std::sqrt(c.mu / (a * a * a));
    const double ra = c.r_e / a;
    t.k = 1.5 * c.j2 * t.n * ra * ra;
    t.q2 = 1.0 / ((1.0 - e) * (1.0 + e));
    t.si = std::sin(i);
    t.ci = std::cos(i);
    return t;
}

} // namespace

j2_rates j2_mean_rates(const constants& c, const j2_rate_args& x) noexcept
{
    const rate_terms t = terms(c, x.a, x.e, x.i);
    const double q3 = x.a_over_r * x.a_over_r * x.a_over_r;
    j2_rates r;
    r.raan_dot = -t.k * t.q2 * t.q2 * t.ci;
    r.argp_dot = t.k * t.q2 * t.q2 * (2.0 - 2.5 * t.si * t.si);
    r.mean_anomaly_dot = t.n + t.k * q3 * (1.0 - 3.0 * x.sin_phi * x.sin_phi);
    r.argp_mean_dot = r.mean_anomaly_dot + r.argp_dot;
    return r;
}

j2_rates j2_mean_rates(const constants& c, const elements& el) noexcept
{
    return j2_mean_rates(c, j2_rate_args_from_elements(el));
}

double j2_mean_anomaly_rate_eq16(const constants& c, double a_bar, double e_bar, double i_bar) noexcept
{
    const rate_terms t = terms(c, a_bar, e_bar, i_bar);
    return t.n + t.k * t.q2 * std::sqrt(t.q2) * (1.0 - 1.5 * t.si * t.si);
}

double j2_short_period_a(const constants& c, double a_bar, double e_bar, double i_bar, double f_bar,
                         double argp_bar) noexcept
{
    const double q2 = 1.0 / ((1.0 - e_bar) * (1.0 + e_bar));
    const double aor = (1.0 + e_bar * std::cos(f_bar)) * q2;
    const double aor3 = aor * aor * aor;
    const double s2 = std::sin(i_bar) * std::sin(i_bar);
    const double ra = c.r_e / a_bar;
    return 1.5 * c.j2 * ra * c.r_e *
           ((2.0 / 3.0) * (1.0 - 1.5 * s2) * (aor3 - q2 * std::sqrt(q2)) +
            s2 * aor3 * std::cos(2.0 * (f_bar + argp_bar)));
}

// Derivatives of the rate functions (see the header comment for the variables):
//   d n / d a = -3/2 n / a,  d K / d a = -7/2 K / a,  d (1 - e^2)^-2 / d e = 4 e (1 - e^2)^-3.
mat35 j2_rate_partials(const constants& c, const j2_rate_args& x) noexcept
{
    const rate_terms t = terms(c, x.a, x.e, x.i);
    const double q4 = t.q2 * t.q2;
    const double de_q4 = 4.0 * x.e * q4 * t.q2;
    const double s = x.sin_phi;
    const double aor = x.a_over_r;
    const double lat = 1.0 - 3.0 * s * s;
    const double w = 2.0 - 2.5 * t.si * t.si;

    const double raan_dot = -t.k * q4 * t.ci;
    const double argp_dot = t.k * q4 * w;
    const double m_j2 = t.k * aor * aor * aor * lat;

    mat35 p = mat35::Zero();
    // Omega_dot (14)
    p(0, 0) = -3.5 * raan_dot / x.a;
    p(0, 1) = -t.k * de_q4 * t.ci;
    p(0, 2) = t.k * q4 * t.si;
    // M_dot (16)+(17)
    p(2, 0) = -1.5 * t.n / x.a - 3.5 * m_j2 / x.a;
    p(2, 3) = 3.0 * t.k * aor * aor * lat;
    p(2, 4) = -6.0 * t.k * aor * aor * aor * s;
    // (M + omega)_dot (18) = M_dot + omega_dot (15)
    p(1, 0) = p(2, 0) - 3.5 * argp_dot / x.a;
    p(1, 1) = t.k * de_q4 * w;
    p(1, 2) = -5.0 * t.k * q4 * t.si * t.ci;
    p(1, 3) = p(2, 3);
    p(1, 4) = p(2, 4);
    return p;
}

} // namespace relmc
