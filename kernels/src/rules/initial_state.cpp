// A deputy's initial state after its rule in the three velocity conventions; see initial_state.hpp.
#include "relmc/kernels/rules/initial_state.hpp"

namespace relmc {

vec3 initial_frame_rate(const constants& c, const force_model& fm, const elements& chief, const spacecraft_pair& sc)
{
    return lvlh_from_chief(c, fm, 0.0, cartesian_from_elements(chief, c.mu), sc).omega_HN_H;
}

initial_relative_state initialize_deputy(rule_id rule, const constants& c, const force_model& fm, const elements& chief,
                                         const state6& deputy_H, velocity_frame given, const rule_params& p,
                                         const spacecraft_pair& sc)
{
    return initialize_deputy_in_frame(rule, c, chief, deputy_H, given, p, initial_frame_rate(c, fm, chief, sc));
}

initial_relative_state initialize_deputy_in_frame(rule_id rule, const constants& c, const elements& chief,
                                                  const state6& deputy_H, velocity_frame given, const rule_params& p,
                                                  const vec3& omega)
{
    initial_relative_state s;
    s.osculating = initialize(*rule, c, chief, convert_velocity(deputy_H, given, velocity_frame::osculating, omega), p);
    s.rotating = convert_velocity(s.osculating, velocity_frame::osculating, velocity_frame::rotating, omega);
    s.inertial = convert_velocity(s.osculating, velocity_frame::osculating, velocity_frame::inertial, omega);
    return s;
}

} // namespace relmc
