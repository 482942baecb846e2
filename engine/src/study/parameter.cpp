// Catalogue of sampleable parameters, quantile functions and the standard normal CDF / inverse CDF.
#include "relmc/engine/study/parameter.hpp"

#include "relmc/kernels/core/constants.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace relmc {

namespace {

constexpr const auto& params = detail::param_rows;

} // namespace

std::span<const param_info> param_catalogue() noexcept
{
    return params;
}

std::optional<param_id> param_from_key(std::string_view section, std::string_view key) noexcept
{
    for (const param_info& p : params)
        if (p.section == section && p.key == key) return p.id;
    return std::nullopt;
}

param_id param_of(rule_input q)
{
    // Looked up once (sampling asks for every input of every sample).
    static const std::array<param_id, rule_inputs.size()> carriers = [] {
        std::array<param_id, rule_inputs.size()> t{};
        for (std::size_t k = 0; k < rule_inputs.size(); ++k) {
            const auto id = param_from_key("deputy", rule_inputs[k].key);
            if (!id)
                throw std::logic_error("no [deputy] parameter carries the rule input " +
                                       std::string(rule_inputs[k].key));
            t[k] = *id;
        }
        return t;
    }();
    return carriers[static_cast<std::size_t>(q)];
}
const param_info& info(param_id id) noexcept
{
    return params[index(id)];
}

double normal_cdf(double x) noexcept
{
    return 0.5 * std::erfc(-x * std::numbers::sqrt2 * 0.5);
}

double normal_quantile(double u) noexcept
{
    if (!(u > 0.0)) return -std::numeric_limits<double>::infinity();
    if (!(u < 1.0)) return std::numeric_limits<double>::infinity();
    if (u == 0.5) return 0.0;
    // Work in the lower tail, where Phi is computed without cancellation; 1 - u is exact for u >= 0.5 (Sterbenz).
    const bool upper = u > 0.5;
    const double p = upper ? 1.0 - u : u;
    // Abramowitz & Stegun 26.2.23: |error| < 4.5e-4 in x for 0 < p <= 0.5.
    const double t = std::sqrt(-2.0 * std::log(p));
    double x =
        -(t - (2.515517 + t * (0.802853 + t * 0.010328)) / (1.0 + t * (1.432788 + t * (0.189269 + t * 0.001308))));
    // Halley steps on f(x) = Phi(x) - p (third-order convergence: 4.5e-4 -> ~1e-10 -> below rounding).
    constexpr double inv_sqrt_2pi = 0.3989422804014327;
    for (int it = 0; it < 3; ++it) {
        const double pdf = inv_sqrt_2pi * std::exp(-0.5 * x * x);
        if (!(pdf > 0.0)) break;
        const double r = (normal_cdf(x) - p) / pdf; // Newton step
        x -= r / (1.0 + 0.5 * x * r);
    }
    return upper ? -x : x;
}

double parameter::quantile(double u) const noexcept
{
    switch (kind) {
    case param_kind::uniform:
        return std::clamp(lo + u * (hi - lo), lo, hi);
    case param_kind::normal: {
        if (std::isinf(lo) && std::isinf(hi)) return mean + sd * normal_quantile(u);
        const double plo = std::isinf(lo) ? 0.0 : normal_cdf((lo - mean) / sd);
        const double phi = std::isinf(hi) ? 1.0 : normal_cdf((hi - mean) / sd);
        const double v = mean + sd * normal_quantile(plo + u * (phi - plo));
        return std::clamp(v, lo, hi);
    }
    default:
        return values.empty() ? 0.0 : values.front();
    }
}

double parameter::min_value() const noexcept
{
    if (random()) return lo; // -inf for an untruncated normal
    return values.empty() ? 0.0 : *std::min_element(values.begin(), values.end());
}

double parameter::max_value() const noexcept
{
    if (random()) return hi; // +inf for an untruncated normal
    return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

} // namespace relmc
