// Valid ranges of user-given numbers; see domains.hpp.
#include "relmc/engine/study/domains.hpp"

#include "relmc/engine/study/truth_forces.hpp"

#include <fmt/format.h>

#include <array>

namespace relmc {

std::string value_domain::interval() const
{
    std::string u;
    if (!unit.empty()) u.append(1, ' ').append(unit);
    const double l = bounded_below() ? lo : -limit;
    const double h = bounded_above() ? hi : limit;
    const bool lo_o = bounded_below() ? lo_open : false;
    const bool hi_o = bounded_above() ? hi_open : false;
    return fmt::format("{}{:g}, {:g}{}{}", lo_o ? "(" : "[", std::max(l, -limit), std::min(h, limit), hi_o ? ")" : "]",
                       u);
}

std::string value_domain::reason() const
{
    return fmt::format("{} must be in {}", what, interval());
}

const value_domain& param_domain(param_id id) noexcept
{
    return info(id).domain;
}

std::span<const bound_row> bound_table() noexcept
{
    static constexpr std::array<bound_row, 8> rows{{
        {"[constants] mu_m3ps2", "--mu", &domains::mu},
        {"[constants] re_m", "--re", &domains::r_e},
        {"[constants] j2", "--j2", &domains::j2},
        {"[truth] accuracy", "--accuracy", &domains::accuracy},
        {"[truth] rtol", "--rtol", &domains::rtol},
        {"[truth] atol_m", "", &domains::atol_m},
        {"[time] t_s", "--t_s", &domains::time_s},
        {"[control] control_f_deg", "", &domains::control_f_deg},
    }};
    return rows;
}

namespace {

// The command-line flag that takes a study parameter, as docs/studies.md names it.
std::string cli_of(const param_info& pi)
{
    // A rule's per-sample input (models.hpp rule_inputs) is a --param of relmc init.
    if (pi.section == "deputy" && rule_input_from_key(pi.key)) return fmt::format("--param {}", pi.key);
    switch (pi.id) {
    case param_id::hp:
        return "";
    case param_id::cd_chief:
    case param_id::cd_deputy:
        return "--cd_area_over_mass";
    case param_id::cr_chief:
    case param_id::cr_deputy:
        return "--cr_area_over_mass";
    default:
        return fmt::format("--{} {}", pi.section, pi.key);
    }
}

std::string row(std::string_view key, std::string_view cli, const value_domain& d)
{
    return fmt::format("| {} | {} | {} | `{}` |\n", key.empty() ? "-" : fmt::format("`{}`", key),
                       cli.empty() ? "-" : fmt::format("`{}`", cli), d.what, d.interval());
}

} // namespace

std::string bounds_markdown()
{
    std::string s = "| study key | flag | value | must lie in |\n|---|---|---|---|\n";
    for (const param_info& param : param_catalogue())
        s += row(fmt::format("[{}] {}", param.section, param.key), cli_of(param), param_domain(param.id));
    for (const bound_row& r : bound_table()) s += row(r.study_key, r.cli, *r.domain);
    for (const force_parameter& q : force_parameters)
        s += row(fmt::format("[truth] {}", q.key), fmt::format("--{}", q.key), q.domain);
    s += "\nEvery value is a finite number (NaN, inf and numbers that overflow are refused); a subnormal number "
         "counts as zero. ";
    s += fmt::format("Counts and sizes: `[time] orbits` <= {}; output times (`t_s`, or `orbits` x "
                     "`points_per_orbit`) <= {}; a grid's `count` in [2, {}]; `[output] trajectories` x the sweep "
                     "points <= {}; `[study] name` at most {} characters; a study file at most {} bytes. The last "
                     "output time of an `orbits` grid, `orbits` x the chief's "
                     "period 2 pi sqrt(a^3 / mu) at the largest `a_m`, must lie in the output time's range.\n",
                     max_orbits, max_time_points, max_grid_count, max_trajectories, max_name_length, max_study_bytes);
    return s;
}

} // namespace relmc
