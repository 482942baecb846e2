// The registry of the truth's forces (force_registry.hpp), one entry a force, in listing order.
#include "relmc/kernels/force_registry.hpp"

#include <algorithm>

namespace relmc {

namespace {

constexpr force_entry two_body_force{
    "two_body", "central term a = -mu r / r^3; differential form Encke / Battin, F(q) = (1 + q)^{3/2} - 1 (forces.hpp)",
    "always on: the term the other forces perturb", &force_model::two_body, true};

constexpr force_entry j2_force{
    "j2",
    "Earth oblateness, gradient of -mu J2 R_E^2 / r^3 P2(z / r); differential form Delta(P A) without cancellation "
    "(forces.hpp)",
    "zonal J2 only (no J3.., no tesseral terms); constants' j2, re_m, mu_m3ps2", &force_model::j2, false};

constexpr force_entry moon_circular_force{
    "moon_circular",
    "lunar third body on Hou's circular orbit (moon_model: radius, inclination, phase at t = 0), direct minus indirect "
    "term in Battin's form (forces.hpp)",
    "the Moon's orbit as a circle: no eccentricity (0.055) or nodal regression; moon_inclination_deg, "
    "moon_phase_deg",
    &force_model::moon_circular, false};

// One entry a line, so that adding one is a one-line change.
// clang-format off
constexpr force_id forces[] = {
    &two_body_force,
    &j2_force,
    &moon_circular_force,
};
// clang-format on

} // namespace

std::span<const force_id> force_registry() noexcept
{
    return forces;
}

std::optional<force_id> force_from_name(std::string_view name) noexcept
{
    const auto it = std::find_if(std::begin(forces), std::end(forces), [&](force_id f) { return f->name == name; });
    if (it == std::end(forces)) return std::nullopt;
    return *it;
}

std::string force_names()
{
    std::string s;
    for (const force_id f : forces) (s += s.empty() ? "" : ", ") += f->name;
    return s;
}

void switch_off_all_forces(force_model& fm) noexcept
{
    for (const force_id f : forces) fm.*(f->on) = false;
}

std::optional<force_id> missing_required_force(const force_model& fm) noexcept
{
    const auto it =
        std::find_if(std::begin(forces), std::end(forces), [&](force_id f) { return f->required && !(fm.*(f->on)); });
    if (it == std::end(forces)) return std::nullopt;
    return *it;
}

std::vector<force_id> enabled_forces(const force_model& fm)
{
    std::vector<force_id> on;
    for (const force_id f : forces)
        if (fm.*(f->on)) on.push_back(f);
    return on;
}

std::string enabled_force_names(const force_model& fm, std::string_view separator)
{
    std::string s;
    for (const force_id f : enabled_forces(fm)) (s += s.empty() ? "" : separator) += f->name;
    return s;
}

} // namespace relmc
