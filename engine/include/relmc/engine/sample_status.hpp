// Status of one sample under one rule: the `status` column of the result file's per-sample tables. Only `ok`
// samples enter a statistic (summary tables, error_vs_time, the printed tables).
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
};

inline constexpr std::array<std::string_view, 5> sample_status_names{"ok", "impact", "solver_failure", "invalid_input",
                                                                     "unbound"};

// Name of a status code of the tables; -1 is a row not computed yet.
[[nodiscard]] constexpr std::string_view sample_status_name(std::int32_t code) noexcept
{
    if (code == -1) return "not_computed";
    if (code < 0 || static_cast<std::size_t>(code) >= sample_status_names.size()) return "unknown";
    return sample_status_names[static_cast<std::size_t>(code)];
}

} // namespace relmc
