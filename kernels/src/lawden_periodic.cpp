#include "relmc/kernels/lawden_periodic.hpp"

#include <cmath>

namespace relmc {

namespace {

// Chief quantities of the scaling at true anomaly f.
struct scaling {
    double r;     //!< [m] chief radius
    double f_dot; //!< [rad/s] eq. (12)
    double g;     //!< [-] r_dot / (r f_dot) = e sin f / (1 + e cos f)
};

inline scaling scaling_at(double mu, double a, double e, double f) noexcept
{
    const double p = a * (1.0 - e) * (1.0 + e);
    const double k = 1.0 + e * std::cos(f);
    scaling s;
    s.r = p / k;
    s.f_dot = std::sqrt(mu / (p * p * p)) * k * k;
    s.g = e * std::sin(f) / k;
    return s;
}

inline state6 to_scaled(const scaling& s, const state6& rel) noexcept
{
    state6 q;
    for (int j = 0; j < 3; ++j) {
        q[j] = rel[j] / s.r;
        q[j + 3] = (rel[j + 3] / s.f_dot - s.g * rel[j]) / s.r;
    }
    return q;
}

inline state6 from_scaled(const scaling& s, const state6& q) noexcept
{
    state6 rel;
    for (int j = 0; j < 3; ++j) {
        rel[j] = s.r * q[j];
        rel[j + 3] = s.f_dot * s.r * (q[j + 3] + s.g * q[j]);
    }
    return rel;
}

inline state6 predict_one(const constants& c, const elements& chief0, const state6& rel0_H, double t) noexcept
{
    const scaling s0 = scaling_at(c.mu, chief0.a, chief0.e, chief0.f);
    const lawden_amplitudes k = lawden_fit(chief0.e, chief0.f, to_scaled(s0, rel0_H));
    const double f = kepler_advance(chief0, c.mu, t).f;
    const scaling s = scaling_at(c.mu, chief0.a, chief0.e, f);
    return from_scaled(s, lawden_periodic_scaled(k, chief0.e, f));
}

} // namespace

double lawden_f_dot(const constants& c, const elements& chief) noexcept
{
    return scaling_at(c.mu, chief.a, chief.e, chief.f).f_dot;
}

state6 lawden_scaled_from_lvlh(const constants& c, const elements& chief, const state6& rel_H) noexcept
{
    return to_scaled(scaling_at(c.mu, chief.a, chief.e, chief.f), rel_H);
}

state6 lvlh_from_lawden_scaled(const constants& c, const elements& chief, const state6& scaled) noexcept
{
    return from_scaled(scaling_at(c.mu, chief.a, chief.e, chief.f), scaled);
}

// With C = alpha cos theta1, S = alpha sin theta1 at f, eq. (7) reads xi = k C and
// eta = -2 S - (e/2)(S cos f + C sin f): a triangular linear system for (C, S).
lawden_amplitudes lawden_fit(double e, double f, const state6& scaled) noexcept
{
    const double cf = std::cos(f), sf = std::sin(f);
    const double C = scaled[0] / (1.0 + e * cf);
    const double S = -(scaled[1] + 0.5 * e * sf * C) / (2.0 + 0.5 * e * cf);
    lawden_amplitudes k;
    k.alpha = std::hypot(C, S);
    k.theta10 = std::atan2(S, C) - f;
    k.beta = std::hypot(scaled[2], scaled[5]);
    k.theta20 = std::atan2(-scaled[5], scaled[2]) - f;
    return k;
}

state6 lawden_periodic_scaled(const lawden_amplitudes& k, double e, double f) noexcept
{
    const double cf = std::cos(f), sf = std::sin(f);
    const double th1 = f + k.theta10, th2 = f + k.theta20;
    const double c1 = std::cos(th1), s1 = std::sin(th1);
    const double c2 = std::cos(th2), s2 = std::sin(th2);
    const double s1f = s1 * cf + c1 * sf; // sin(theta1 + f)
    const double c1f = c1 * cf - s1 * sf; // cos(theta1 + f)
    state6 q;
    q[0] = k.alpha * (1.0 + e * cf) * c1;
    q[1] = k.alpha * (-2.0 * s1 - 0.5 * e * s1f);
    q[2] = k.beta * c2;
    q[3] = k.alpha * (-e * sf * c1 - (1.0 + e * cf) * s1);
    q[4] = k.alpha * (-2.0 * c1 - e * c1f);
    q[5] = -k.beta * s2;
    return q;
}

state6 lawden_periodic_predict(const constants& c, const elements& chief0, const state6& rel0_H, double t) noexcept
{
    return predict_one(c, chief0, rel0_H, t);
}

void lawden_periodic_predict_batch(const constants& c, soa_cview chief0, soa_cview rel0, double t,
                                   soa_view out) noexcept
{
    const std::size_t n = rel0.n;
    for (std::size_t i = 0; i < n; ++i) set_lane6(out, i, predict_one(c, lane_elements(chief0, i), lane6(rel0, i), t));
}

state6 lawden_periodic_rule(const constants& c, const elements& chief, const state6& rel_H,
                            const rule_params&) noexcept
{
    const double e = chief.e;
    const double ec = e * std::cos(chief.f), es = e * std::sin(chief.f);
    const double k = 1.0 + ec;
    const double d = 4.0 + ec;
    const double fd = lawden_f_dot(c, chief);
    const double x = rel_H[0], y = rel_H[1];
    state6 out = rel_H;
    // Eq. (11); the y term of the second line with the sign derived from (9)-(10) (header comment, erratum).
    out[3] = fd * (es / d * x + 2.0 * k / d * y);
    out[4] = fd * (-(8.0 + 6.0 * ec + e * e) / (d * k) * x + es * (2.0 - ec) / (d * k) * y);
    return out;
}

void lawden_periodic_rule_batch(const constants& c, soa_cview chief, soa_view rel, std::span<const double>) noexcept
{
    const std::size_t n = rel.n;
    for (std::size_t i = 0; i < n; ++i)
        set_lane6(rel, i, lawden_periodic_rule(c, lane_elements(chief, i), lane6(rel, i), rule_params{}));
}

} // namespace relmc
