// Tests of relmc/kernels/force_registry.hpp: the registry's names, and that each entry's switch turns on the force
// its name says. The reference for "the force its name says" is the single-force function of forces.hpp
// (accel_two_body, accel_j2, accel_third_body at moon_position), which tests/test_forces.cpp checks against direct
// textbook formulas in quad precision; here the total acceleration with two-body plus the entry's switch, minus
// two-body alone, must equal that function to rounding. A registry entry pointing at the wrong switch (j2's name on
// the Moon's flag, say) fails by orders of magnitude: the J2 and lunar accelerations at LEO differ by ~1e4.
#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/force_registry.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

using namespace relmc;

namespace {

// The acceleration each registered force adds, from its single-force function (independent of the switches).
vec3 single_force(std::string_view name, const constants& c, const moon_model& moon, double t, const vec3& r)
{
    if (name == "two_body") return accel_two_body(c.mu, r);
    if (name == "j2") return accel_j2(c, r);
    if (name == "moon_circular") return accel_third_body(moon.mu, moon_position(moon, c.mu, t), r);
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
    EXPECT_FALSE(force_from_name("drag").has_value());
    EXPECT_EQ(force_names(), "two_body, j2, moon_circular");
}

TEST(ForceRegistry, EachSwitchTurnsOnItsForce)
{
    const constants c = egm2008;
    moon_model moon;
    moon.inclination = 0.3;
    moon.phase = 1.1;
    const double t = 5000.0;
    const vec3 r(6.9e6, 1.2e6, 2.3e6); // LEO, off the equator (J2 has all three components)
    force_model base;
    base.moon_params = moon;
    switch_off_all_forces(base);
    EXPECT_EQ(enabled_force_names(base, ","), "");
    ASSERT_TRUE(missing_required_force(base).has_value());
    EXPECT_EQ((*missing_required_force(base))->name, "two_body");
    base.two_body = true;
    EXPECT_FALSE(missing_required_force(base).has_value());
    const vec3 a_two_body = acceleration(c, base, t, r);
    for (const force_id f : force_registry()) {
        force_model fm = base;
        fm.*(f->on) = true;
        const vec3 added = f->required ? acceleration(c, fm, t, r) : vec3(acceleration(c, fm, t, r) - a_two_body);
        const vec3 want = single_force(f->name, c, moon, t, r);
        // Rounding: the difference of two totals of |a| ~ 8 m/s^2 carries ~1e-15 m/s^2; the forces are >= 1e-6.
        EXPECT_LT((added - want).norm(), 1e-14 + 1e-12 * want.norm()) << f->name;
        EXPECT_GT(want.norm(), 1e-7) << f->name << ": the reference must be large enough to tell forces apart";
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
