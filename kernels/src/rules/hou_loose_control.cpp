#include "relmc/kernels/rules/hou_loose_control.hpp"

#include "relmc/kernels/rules/j2_rules.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace relmc {

mat3 hou_velocity_block(const constants& c, const elements& chief_at_control_point) noexcept
{
    return j2_rate_coefficients(c, chief_at_control_point).block<3, 3>(0, 3);
}

hou_maneuver_result hou_maneuver(const constants& c, const elements& chief_at_control_point,
                                 const vec3& drift_rates) noexcept
{
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    const mat3 V = hou_velocity_block(c, chief_at_control_point);
    hou_maneuver_result r;
    const vec3 sv = Eigen::JacobiSVD<mat3>(V).singularValues(); // sorted, largest first
    r.condition = sv[2] > 0 ? sv[0] / sv[2] : std::numeric_limits<double>::infinity();
    r.solvable = std::isfinite(r.condition) && r.condition <= hou_max_condition;
    if (!r.solvable) {
        r.dv_H = vec3::Constant(nan);
        return r;
    }
    r.dv_H = V.fullPivLu().solve(-drift_rates);
    return r;
}

hou_drift hou_drift_estimate(std::span<const double> t, std::span<const element_differences> diffs,
                             double revolution_s) noexcept
{
    // compute_drift_metrics also reduces the relative positions; they are not needed here.
    const std::vector<vec3> r_zero(t.size(), vec3::Zero());
    const drift_metrics m = compute_drift_metrics(t, diffs, r_zero, revolution_s);
    hou_drift d;
    d.revolutions = m.revolutions;
    d.first_average = {m.d_raan_first, m.d_arglat_first, m.d_mean_anomaly_first};
    d.rates = vec3(m.d_raan_rate, m.d_arglat_rate, m.d_mean_anomaly_rate) / revolution_s; // rad/rev -> rad/s
    return d;
}

} // namespace relmc
