// The registry of the truth's forces (force_registry.hpp), one entry a force, in listing order.
#include "relmc/kernels/forces/force_registry.hpp"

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
    "the Moon's orbit as a circle: no eccentricity (0.055) or nodal regression; its inclination and phase are [truth] "
    "parameters",
    &force_model::moon_circular, false};

constexpr force_entry zonal_force{
    "zonal",
    "zonal harmonics J2 .. Jn of a coefficient file (normalized Cunningham recursion, m = 0; the differential by the "
    "pair recursion without cancellation: gravity_field.hpp), on N axes",
    "the field's zonal part only (axisymmetric about the spin axis at the epoch; no tesseral terms, no Earth "
    "rotation); [truth.zonal] file, degree",
    &force_model::zonal, false};

constexpr force_entry gravity_field_force{
    "gravity_field",
    "spherical-harmonic field to degree and order N x M of a coefficient file (normalized Cunningham recursion, "
    "Earth-fixed axes, the differential by the pair recursion: gravity_field.hpp), Earth rotation angle from ERFA",
    "static field (no tides, no time-variable terms); Earth-fixed = R3(ERA) N with UT1 = UTC and no polar motion "
    "(epoch.hpp); [truth.gravity_field] file, degree, order; needs [truth] epoch",
    &force_model::gravity_field, false};

constexpr force_entry drag_force{
    "drag",
    "atmospheric drag -1/2 B rho |w| w, w = v - omega_E x r (co-rotating atmosphere), B = C_D A / m of each "
    "spacecraft; Harris-Priester (with the diurnal bulge) or exponential density; the differential without "
    "cancellation (drag.hpp)",
    "mean solar activity Harris-Priester table 100 .. 1000 km (or one exponential); no winds; cannonball "
    "coefficients per sample ([chief] / [deputy] cd_area_over_mass); [truth.drag]; needs [truth] epoch for the bulge",
    &force_model::drag, false};

constexpr force_entry srp_force{
    "srp",
    "solar radiation pressure, cannonball nu P_sun (AU / |r - r_sun|)^2 C_R A / m, with the Earth's shadow nu "
    "(conical with penumbra, cylindrical, or none: srp.hpp); the differential without cancellation",
    "cannonball coefficients per sample ([chief] / [deputy] cr_area_over_mass); no Earth albedo or infrared; "
    "[truth.srp] shadow, p_sun_npm2; needs [truth] epoch",
    &force_model::srp, false};

constexpr force_entry sun_force{
    "sun",
    "solar third body at ERFA's eraEpv00 position (Chebyshev table, ephemerides.hpp), direct minus indirect term "
    "in Battin's form",
    "geometric Sun (no light time or aberration), eraEpv00 within 11 km of DE405 1900-2100; needs [truth] epoch",
    &force_model::sun, false};

constexpr force_entry moon_force{
    "moon",
    "lunar third body at ERFA's eraMoon98 position (Chebyshev table, ephemerides.hpp), direct minus indirect term "
    "in Battin's form",
    "eraMoon98 (Meeus 1998 ch. 47) within 32 km of ELP/MPP02 1950-2100; needs [truth] epoch (Hou's circle: "
    "moon_circular)",
    &force_model::moon, false};

// One entry a line, so that adding one is a one-line change.
// clang-format off
constexpr force_id forces[] = {
    &two_body_force,
    &j2_force,
    &moon_circular_force,
    &zonal_force,
    &gravity_field_force,
    &drag_force,
    &srp_force,
    &sun_force,
    &moon_force,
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

std::vector<std::string> default_force_names()
{
    std::vector<std::string> names;
    for (const force_id f : enabled_forces(force_model{})) names.emplace_back(f->name);
    return names;
}

} // namespace relmc
