#include "relmc/engine/evaluate/trajectory_selection.hpp"

#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/elements/lvlh.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace relmc {

bool valid_at_start(const study& st, rule_id rule, const sample_values& s)
{
    const constants& c = st.consts;
    const force_model& fm = st.truth.forces;
    const spacecraft_pair sc = spacecraft_of(s);
    const initial_relative_state init = initialize_deputy(rule, c, fm, s.chief, s.deputy_H, s.velocity, s.rule, sc);
    // What the truth integrates (truth_propagator::propagate): a non-finite state there is invalid_input.
    std::vector<double> el(6), rel(6), chief_N, rel_N;
    set_lane_elements({el, 1}, 0, s.chief);
    set_lane6({rel, 1}, 0, init.rotating);
    const std::array<double, spacecraft_rows> sc_rows = rows_of(sc);
    truth_initial_states(c, fm, {el, 1}, {rel, 1}, chief_N, rel_N,
                         depends_on_spacecraft(fm) ? soa_cview{sc_rows, 1} : soa_cview{});
    const auto finite = [](const std::vector<double>& v) {
        return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    if (!finite(chief_N) || !finite(rel_N)) return false;
    // evaluate_chunk's unbound test, on the same inertial state.
    const lvlh_frame frame0 = lvlh_from_elements(s.chief, c.mu);
    const state6 chief0_N = cartesian_from_elements(s.chief, c.mu);
    return bound_orbit(inertial_from_relative(chief0_N, init.inertial, frame0, velocity_frame::inertial), c.mu);
}

std::vector<std::uint64_t> select_trajectory_samples(const study& st)
{
    const std::uint64_t K = std::min(st.output.per_sweep_point, st.samples);
    std::vector<std::uint64_t> kept;
    if (K == 0) return kept;
    const bool all = st.output.trajectories_of == trajectory_choice::all;
    const std::uint64_t scanned = std::min(st.samples, trajectory_scan_factor * K);
    for (std::uint64_t g = 0; g < st.sweep_points; ++g) {
        std::uint64_t n = 0;
        for (std::uint64_t k = 0; k < scanned && n < K; ++k) {
            const std::uint64_t i = g * st.samples + k;
            if (!all) {
                const sample_values s = draw_sample(st, i);
                if (!std::all_of(st.rules.begin(), st.rules.end(), [&](rule_id r) { return valid_at_start(st, r, s); }))
                    continue;
            }
            kept.push_back(i);
            ++n;
        }
    }
    return kept;
}

study with_trajectory_selection(study st)
{
    if (!st.output.selection) st.output.selection = select_trajectory_samples(st);
    return st;
}

std::vector<std::uint8_t> trajectory_flags(const study& st, std::uint64_t first, std::uint64_t count)
{
    std::vector<std::uint8_t> keep(count, 0);
    const std::vector<std::uint64_t>& kept = st.output.trajectory_samples();
    for (auto it = std::lower_bound(kept.begin(), kept.end(), first); it != kept.end() && *it < first + count; ++it)
        keep[*it - first] = 1;
    return keep;
}

std::vector<std::uint64_t> kept_per_sweep_point(const std::vector<std::uint64_t>& kept, std::uint64_t sweep_points,
                                                std::uint64_t samples_per_point)
{
    std::vector<std::uint64_t> n(sweep_points, 0);
    for (const std::uint64_t i : kept)
        if (samples_per_point > 0 && i / samples_per_point < sweep_points) ++n[i / samples_per_point];
    return n;
}

} // namespace relmc
