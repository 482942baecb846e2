// Tests of relmc/kernels/forces/force_registry.hpp: the registry's names, and that each entry's switch turns on the
// force its name says. The reference for "the force its name says" is the single-force function of forces.hpp
// (accel_two_body, accel_j2, accel_third_body at moon_position or at the ephemeris Sun and Moon, and the single-force
// entry points of gravity_field.hpp, drag.hpp, srp.hpp), which tests/kernels/forces/test_forces.cpp,
// test_gravity_field.cpp and test_drag_srp.cpp check against direct textbook formulas in quad precision; here the total
// acceleration with two-body plus the entry's switch (its parameters configured as a study would, truth_forces.hpp),
// minus two-body alone, must equal that function to rounding. A registry entry pointing at the wrong switch (j2's name
// on the Moon's flag, say) fails by orders of magnitude: the J2 and lunar accelerations at LEO differ by ~1e4.
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/forces/drag.hpp"
#include "relmc/kernels/forces/ephemerides.hpp"
#include "relmc/kernels/forces/force_registry.hpp"
#include "relmc/kernels/forces/gravity_field.hpp"
#include "relmc/kernels/forces/srp.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

using namespace relmc;

namespace {

// The acceleration each registered force adds, from its single-force function (independent of the switches).
// The configured parameters (fm) are read only for the objects they hold (terms, atmosphere, ephemeris), not for
// their switches.
vec3 single_force(std::string_view name, const constants& c, const moon_model& moon, const force_model& fm, double t,
                  const vec3& r, const vec3& v, const spacecraft_pair& sc)
{
    if (name == "two_body") return accel_two_body(c.mu, r);
    if (name == "j2") return accel_j2(c, r);
    if (name == "moon_circular") return accel_third_body(moon.mu, moon_position(moon, c.mu, t), r);
    if (name == "zonal") return gravity_field_acceleration(*fm.zonal_terms, r);
    if (name == "gravity_field") {
        const double th = fm.earth_rotation_angle0 + earth_rotation_rate * t;
        mat3 R;
        R << std::cos(th), std::sin(th), 0, -std::sin(th), std::cos(th), 0, 0, 0, 1;
        return R.transpose() * gravity_field_acceleration(*fm.field_terms, R * r);
    }
    if (name == "drag")
        return accel_drag(*fm.atmosphere, r, v, fm.ephemeris->sun(t).normalized(), sc.cd_area_over_mass_chief);
    if (name == "srp") return accel_srp(*fm.radiation, r, fm.ephemeris->sun(t), sc.cr_area_over_mass_chief);
    if (name == "sun") return accel_third_body(mu_sun, fm.ephemeris->sun(t), r);
    if (name == "moon") return accel_third_body(mu_moon, fm.ephemeris->moon(t), r);
    ADD_FAILURE() << "no single-force reference for registered force " << name << ": add one to this test";
    return vec3::Zero();
}

} // namespace

TEST(ForceRegistry, NamesAreUniqueAndFound)
{
    std::set<std::string> seen;
    int required = 0;
    for (const force_id f : force_registry()) {
        EXPECT_TRUE(seen.insert(std::string(f->name)).second) << f->name << " registered twice";
        ASSERT_TRUE(force_from_name(f->name).has_value());
        EXPECT_EQ(*force_from_name(f->name), f);
        EXPECT_FALSE(f->source.empty()) << f->name;
        EXPECT_FALSE(f->validity.empty()) << f->name;
        required += f->required ? 1 : 0;
    }
    EXPECT_EQ(required, 1) << "exactly one force (the central term) is required";
    EXPECT_FALSE(force_from_name("solar_wind").has_value());
    EXPECT_EQ(force_names(), "two_body, j2, moon_circular, zonal, gravity_field, drag, srp, sun, moon");
}

TEST(ForceRegistry, EachSwitchTurnsOnItsForce)
{
    const constants c = egm2008;
    moon_model moon;
    moon.inclination = 0.3;
    moon.phase = 1.1;
    const double t = 5000.0;
    const vec3 r(6.9e6, 1.2e6, 2.3e6);              // LEO, off the equator (J2 has all three components)
    const vec3 v(-1.1e3, 7.0e3, 1.2e3);             // about circular at r: drag's relative wind is mostly along-track
    const spacecraft_pair sc{0.05, 0.0, 0.05, 0.0}; // the chief's coefficients act on acceleration()'s body
    force_settings settings;
    settings.epoch_utc = "2026-03-20T12:00:00Z"; // r is sunlit then (the srp reference would be zero in shadow)
    force_model base;
    base.moon_params = moon;
    switch_off_all_forces(base);
    EXPECT_EQ(enabled_force_names(base, ","), "");
    ASSERT_TRUE(missing_required_force(base).has_value());
    EXPECT_EQ((*missing_required_force(base))->name, "two_body");
    base.two_body = true;
    EXPECT_FALSE(missing_required_force(base).has_value());
    const vec3 a_two_body = acceleration(c, base, t, r, v, sc);
    for (const force_id f : force_registry()) {
        force_model on = base;
        on.*(f->on) = true;
        const force_model fm = configure_forces(on, settings).model;
        const vec3 a = acceleration(c, fm, t, r, v, sc);
        const vec3 added = f->required ? a : vec3(a - a_two_body);
        const vec3 want = single_force(f->name, c, moon, fm, t, r, v, sc);
        // Rounding: the difference of two totals of |a| ~ 8 m/s^2 carries ~2e-15 m/s^2; the forces are >= 1e-7
        // (drag at this 1000 km altitude with C_D A / m = 0.05 m^2/kg: ~1e-9; srp: 2e-7).
        EXPECT_LT((added - want).norm(), 4e-15 + 1e-12 * want.norm()) << f->name;
        EXPECT_GT(want.norm(), 1e-10) << f->name << ": the reference must be large enough to tell forces apart";
    }
}

TEST(ForceRegistry, EnabledNamesFollowTheSwitches)
{
    force_model fm;
    fm.two_body = true;
    fm.j2 = false;
    fm.moon_circular = true;
    EXPECT_EQ(enabled_force_names(fm, " + "), "two_body + moon_circular");
    fm.j2 = true;
    EXPECT_EQ(enabled_force_names(fm, ","), "two_body,j2,moon_circular");
}
