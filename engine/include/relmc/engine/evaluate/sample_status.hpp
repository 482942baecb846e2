// Status of one sample under one rule (codes 0-4: the truth table's, and every model table's unless below), and under
// one model of that rule (5-6: that model's table only): the `status` column of the result file's per-sample tables.
// Only `ok` rows enter a statistic (summary tables, error_vs_time, the printed tables).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace relmc {

enum class sample_status : std::int32_t {
    ok = 0,             //!< valid: bound deputy, truth integrated to the last output time
    impact = 1,         //!< truth: the chief or the deputy reached the Earth's surface (t_stop)
    solver_failure = 2, //!< truth: the integrator failed (t_stop)
    invalid_input = 3,  //!< truth: initial conditions not finite, or not an elliptic chief orbit
    //! The rule's initialized deputy is not on a bound two-body orbit at t = 0 (specific energy
    //! |v_D|^2 / 2 - mu / |r_D| >= 0): an escape, not a formation (the J2 rules return such velocities near
    //! e sin f = 0). The deputy is still integrated and its rows are kept; its status says unbound whatever the
    //! truth did.
    unbound = 4,
    //! Model tables only, the sample's truth valid: the chief is outside the model's declared domain
    //! (models.hpp outside_domain: koenig_j2 and the J2 mean-element models near the critical inclination,
    //! koenig_j2_drag_eccentric below mean e = 0.05). Its error columns are kept for inspection.
    outside_domain = 5,
    //! Model tables only, the sample's truth valid and inside the model's declared domain: the model's prediction is
    //! not finite at some grid point (a limit the model does not declare).
    not_finite = 6,
};

inline constexpr std::array<std::string_view, 7> sample_status_names{
    "ok", "impact", "solver_failure", "invalid_input", "unbound", "outside_domain", "not_finite"};

// Name of a status code of the tables; -1 is a row not computed yet.
[[nodiscard]] constexpr std::string_view sample_status_name(std::int32_t code) noexcept
{
    if (code == -1) return "not_computed";
    if (code < 0 || static_cast<std::size_t>(code) >= sample_status_names.size()) return "unknown";
    return sample_status_names[static_cast<std::size_t>(code)];
}

} // namespace relmc
