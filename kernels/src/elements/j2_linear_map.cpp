#include "relmc/kernels/elements/j2_linear_map.hpp"

#include <cmath>

namespace relmc {

mat56 j2_linear_map(const constants& c, const elements& chief) noexcept
{
    const double a = chief.a;
    const double e = chief.e;
    const double eta2 = (1.0 - e) * (1.0 + e);
    const double eta = std::sqrt(eta2);
    const double p = a * eta2;
    const double cf = std::cos(chief.f);
    const double sf = std::sin(chief.f);
    const double k = 1.0 + e * cf;
    const double r = p / k;
    const double n = std::sqrt(c.mu / (a * a * a));
    const double u = chief.argp + chief.f;
    const double cu = std::cos(u);
    const double su = std::sin(u);

    mat56 L = mat56::Zero();
    // (23)
    L(0, 0) = 2.0 * a * a / (r * r);
    L(0, 3) = 2.0 * e * sf / (n * eta);
    L(0, 4) = 2.0 * k / (n * eta);
    // (24)
    L(1, 0) = (cf + e) / r;
    L(1, 1) = sf / a;
    L(1, 3) = eta * sf / (n * a);
    L(1, 4) = eta * (2.0 * cf + e + e * cf * cf) / (k * n * a);
    // (25)
    L(2, 2) = (su + e * std::sin(chief.argp)) / p;
    L(2, 5) = std::sqrt(p / c.mu) * cu / k;
    // (26), radial x in the last term (erratum: printed as zeta)
    L.row(3) = L.row(0) / r;
    L(3, 0) -= a / (r * r);
    // (27)
    L(4, 1) = std::sin(chief.i) * cu / r;
    L(4, 2) = std::cos(chief.i) / r;
    return L;
}

vec5 j2_linear_deltas(const constants& c, const elements& chief, const state6& rel_w_H) noexcept
{
    return j2_linear_map(c, chief) * rel_w_H;
}

} // namespace relmc
