// The truth's initial inertial states from chief elements and LVLH deputy states (truth.hpp truth_initial_states).
// Apart from the integrators: pure frame maths, also what the study parser's trajectory selection asks of the truth
// (trajectory_selection.hpp) without linking an integrator.
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"

#include "truth/truth_lanes.hpp"

#include <cmath>
#include <limits>

namespace relmc {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

} // namespace

spacecraft_pair spacecraft_of(soa_cview spacecraft, std::size_t i) noexcept
{
    if (spacecraft.n == 0) return {};
    return {spacecraft.at(0, i), spacecraft.at(1, i), spacecraft.at(2, i), spacecraft.at(3, i)};
}

void truth_initial_states(const constants& c, const force_model& fm, soa_cview chief0_el, soa_cview rel0_H,
                          std::vector<double>& chief0_N, std::vector<double>& rel0_N, soa_cview spacecraft)
{
    const std::size_t n = chief0_el.n;
    chief0_N.assign(6 * n, nan);
    rel0_N.assign(6 * n, nan);
    const soa_view cN{chief0_N, n}, rN{rel0_N, n};
    for (std::size_t i = 0; i < n; ++i) {
        const elements el = lane_elements(chief0_el, i);
        if (!finite6(chief0_el, i) || !finite6(rel0_H, i) || !(el.a > 0.0) || !(el.e >= 0.0 && el.e < 1.0)) continue;
        const state6 rvC = cartesian_from_elements(el, c.mu);
        // The true rate at epoch, the one the output at t = 0 uses (lvlh.hpp): the engine converts a rule's result to
        // this convention with the same frame, so the rule's inertial velocity is what is integrated.
        const lvlh_frame fr = lvlh_from_chief(c, fm, 0.0, rvC, spacecraft_of(spacecraft, i));
        const state6 w =
            convert_velocity(lane6(rel0_H, i), velocity_frame::rotating, velocity_frame::inertial, fr.omega_HN_H);
        state6 rel;
        rel.head<3>() = fr.dcm_HN.transpose() * w.head<3>();
        rel.tail<3>() = fr.dcm_HN.transpose() * w.tail<3>();
        set_lane6(cN, i, rvC);
        set_lane6(rN, i, rel);
    }
}

} // namespace relmc
