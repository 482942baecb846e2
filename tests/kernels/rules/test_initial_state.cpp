// The deputy's initial state after its rule in the three velocity conventions (initial_state.hpp): the given rule
// keeps the components in the convention they were given in, the conventions invert each other, and the two-part
// form (initial_frame_rate, then initialize_deputy_in_frame) has the same bits as initialize_deputy.
#include "relmc/kernels/rules/initial_state.hpp"

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/rules/j2_rules.hpp"

#include <gtest/gtest.h>

namespace {

using namespace relmc;

// A LEO chief (Hou et al. 2012 section 4's size and inclination) and a deputy 1 km away.
const elements chief{6878137.0, 0.01, 45.0 * deg, 0.3, 0.5, 0.7};
state6 deputy()
{
    state6 d;
    d << 100.0, -1000.0, 50.0, 0.01, -0.2, 0.05;
    return d;
}

force_model j2_forces()
{
    force_model fm;
    fm.j2 = true;
    return fm;
}

// Each given convention is kept exactly; the rotating and inertial velocities differ by omega x rho.
TEST(initial_state, the_given_rule_keeps_each_convention)
{
    for (const velocity_frame given :
         {velocity_frame::rotating, velocity_frame::inertial, velocity_frame::osculating}) {
        const initial_relative_state s =
            initialize_deputy(&given_init, hou2012, j2_forces(), chief, deputy(), given, {});
        const state6& kept = given == velocity_frame::rotating   ? s.rotating
                             : given == velocity_frame::inertial ? s.inertial
                                                                 : s.osculating;
        EXPECT_TRUE(kept.head<3>() == deputy().head<3>());
        // One conversion to the osculating convention and back: a few ulp of |omega x rho| ~ 1e-3 * 1 km.
        for (int j = 3; j < 6; ++j) EXPECT_NEAR(kept[j], deputy()[j], 1e-14) << j;
        EXPECT_GT((s.rotating.tail<3>() - s.inertial.tail<3>()).norm(), 0.5) << "conventions differ by omega x rho";
    }
}

// The two-part form used for many deputies of one chief gives initialize_deputy's bits, for a rule that solves.
TEST(initial_state, the_frame_rate_once_gives_the_same_bits)
{
    const vec3 omega = initial_frame_rate(hou2012, j2_forces(), chief);
    for (const rule_id rule : {&given_init, &j2_rule1_init}) {
        const initial_relative_state one =
            initialize_deputy(rule, hou2012, j2_forces(), chief, deputy(), velocity_frame::inertial, {});
        const initial_relative_state two =
            initialize_deputy_in_frame(rule, hou2012, chief, deputy(), velocity_frame::inertial, {}, omega);
        EXPECT_TRUE(one.osculating == two.osculating) << rule->name;
        EXPECT_TRUE(one.rotating == two.rotating) << rule->name;
        EXPECT_TRUE(one.inertial == two.inertial) << rule->name;
    }
}

} // namespace
