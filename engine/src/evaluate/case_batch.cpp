#include "relmc/engine/evaluate/case_batch.hpp"

#include "parallel/first_failure.hpp"
#include "relmc/engine/evaluate/drag_derivatives.hpp"
#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/evaluate/sample_status.hpp"
#include "relmc/engine/study/truth_integrator.hpp"

#include <fmt/core.h>

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <exception>

namespace relmc {

static_assert(static_cast<int>(case_status::outside_domain) == static_cast<int>(sample_status::outside_domain) &&
              static_cast<int>(case_status::not_finite) == static_cast<int>(sample_status::not_finite) &&
              static_cast<int>(case_status::invalid_input) == static_cast<int>(sample_status::invalid_input));
static_assert(static_cast<int>(case_status::impact) == static_cast<int>(truth_status::impact) &&
              static_cast<int>(case_status::solver_failure) == static_cast<int>(truth_status::solver_failure) &&
              static_cast<int>(case_status::invalid_input) == static_cast<int>(truth_status::invalid_input));

namespace {

int thread_count(int threads) noexcept
{
    return threads > 0 ? threads : omp_get_max_threads();
}

// Lanes a model block: whole vector blocks, its predictions (6 x lanes x m doubles) about 1 MB, within a core's L2.
std::size_t model_block_lanes(std::size_t m) noexcept
{
    const std::size_t L = prediction_block_lanes;
    const std::size_t lanes = (std::size_t{1} << 17) / std::max<std::size_t>(1, 6 * m);
    return std::clamp(lanes / L * L, L, 64 * L);
}

// Runs body(b) for b in [0, blocks) over `threads` threads (dynamic schedule, one block a time), each thread with
// its own state from make_state(); the first exception of any block is rethrown after the loop.
template <class MakeState, class Body> void for_blocks(std::size_t blocks, int threads, MakeState make_state, Body body)
{
    first_failure failure;
    const auto nb = static_cast<std::int64_t>(blocks);
#pragma omp parallel num_threads(thread_count(threads)) default(none) shared(nb, make_state, body, failure)
    {
        auto state = make_state();
#pragma omp for schedule(dynamic, 1)
        for (std::int64_t b = 0; b < nb; ++b) failure.run([&] { body(state, static_cast<std::size_t>(b)); });
    }
    failure.rethrow();
}

// A model's per-lane inputs (a drag model's derivatives) for lanes [i0, i0 + nb) into `in` (needs.size() x nb),
// lane by lane as relmc propagate computes them; false (in empty) when the model reads none under these options.
bool block_lane_inputs(const case_setup& s, std::span<const initial_relative_state> rel0, const propagator_choice& with,
                       std::size_t i0, std::size_t nb, std::vector<double>& in)
{
    const model_entry& model = *with.model;
    const std::size_t n_in = model.needs.size();
    in.clear();
    for (std::size_t q = 0; q < nb && n_in > 0; ++q) {
        const std::size_t i = i0 + q;
        const std::vector<double> v = case_lane_inputs(model, with.options, s.c, s.fm, s.chief(i), rel0[i].osculating,
                                                       rel0[i].rotating, s.spacecraft_of(i), with.truth);
        if (v.empty()) return false; // none under these options (derivatives = zero or given): the same for every lane
        in.resize(n_in * nb, 0.0);
        for (std::size_t r = 0; r < n_in; ++r) in[r * nb + q] = v[r];
    }
    return !in.empty();
}

// A block's states (a model's predictions, the truth's rel_H or rel_w_H) (6 k + j) nb + q -> ((i0 + q) m + k) 6 + j
// of the lane-major output: a transposition of the (6 m) x nb rows into nb lanes of 6 m contiguous values, in tiles
// of 8 lanes (one cache line of each row read) x 64 rows (each lane's 512 bytes written in order), so that every
// write streams. Writing 16 lanes one value each in turn (stride 6 m doubles) was 14 % of relmc.propagate's CPU time
// for yamanaka_ankersen 1e5 x 100 (perf); the truth's lane-by-lane gather of state6 values, 4.6 % of its call
// against 1.4 % for the C++ baseline's plain copy (perf, bench/python/bench_python.py's truth case).
void store_block(std::span<const double> pred, std::size_t i0, std::size_t nb, std::size_t m, std::span<double> to)
{
    constexpr std::size_t lanes = 8, rows = 64;
    const std::size_t r_all = 6 * m;
    for (std::size_t q0 = 0; q0 < nb; q0 += lanes)
        for (std::size_t r0 = 0; r0 < r_all; r0 += rows) {
            const std::size_t q1 = std::min(nb, q0 + lanes), r1 = std::min(r_all, r0 + rows);
            for (std::size_t q = q0; q < q1; ++q) {
                double* const lane = to.data() + (i0 + q) * r_all;
                for (std::size_t r = r0; r < r1; ++r) lane[r] = pred[r * nb + q];
            }
        }
}

// Which lanes of a block's predictions have a state that is not finite (flags[q] != 0): one contiguous pass over the
// rows, the exponent bits of each value (all ones: inf or NaN), so that it vectorizes.
void nonfinite_lanes(std::span<const double> pred, std::size_t nb, std::span<std::uint64_t> flags) noexcept
{
    constexpr std::uint64_t exponent = 0x7ff0000000000000ULL;
    std::fill(flags.begin(), flags.end(), std::uint64_t{0});
    for (std::size_t r = 0; r < pred.size() / nb; ++r) {
        const double* row = pred.data() + r * nb;
        for (std::size_t q = 0; q < nb; ++q)
            flags[q] |= static_cast<std::uint64_t>((std::bit_cast<std::uint64_t>(row[q]) & exponent) == exponent);
    }
}

// Lane q of a block's predictions at output k.
state6 block_state(std::span<const double> pred, std::size_t nb, std::size_t q, std::size_t k) noexcept
{
    state6 x;
    for (std::size_t j = 0; j < 6; ++j) x[static_cast<Eigen::Index>(j)] = pred[(6 * k + j) * nb + q];
    return x;
}

// Lane i's status (the registry's domain, then finiteness), and its inertial differences through the model's declared
// velocity convention (models.hpp), the frame of its chief advanced on the two-body orbit (as relmc propagate converts
// it).
void store_lane_extras(const case_setup& s, const model_entry& model, bool outside, bool finite,
                       std::span<const double> pred, std::size_t nb, std::size_t q, std::size_t i,
                       std::span<const double> t, const case_outputs& out)
{
    const std::size_t m = t.size();
    if (!out.status.empty())
        out.status[i] = outside ? case_status::outside_domain : finite ? case_status::ok : case_status::not_finite;
    if (out.inertial.empty()) return;
    const velocity_frame from = velocity_convention(model) == model_velocity::j2_rolling ? velocity_frame::rotating
                                                                                         : velocity_frame::osculating;
    for (std::size_t k = 0; k < m; ++k) {
        const state6 chief_N = cartesian_from_elements(kepler_advance(s.chief(i), s.c.mu, t[k]), s.c.mu);
        const state6 v = convert_velocity(block_state(pred, nb, q, k), from, velocity_frame::inertial,
                                          model_frame_rate(model, s.c, chief_N));
        for (std::size_t j = 0; j < 6; ++j) out.inertial[(i * m + k) * 6 + j] = v[static_cast<Eigen::Index>(j)];
    }
}

void propagate_model(const case_setup& s, std::span<const initial_relative_state> rel0, output_grid grid,
                     const propagator_choice& with, int threads, const case_outputs& out)
{
    const model_entry& model = *with.model;
    const std::size_t n = rel0.size(), m = grid.m;
    // A grid a lane: each lane is its own block (a lane's bits do not depend on its block, models.hpp).
    const std::size_t B = grid.per_lane() ? 1 : model_block_lanes(m);
    struct buffers {
        std::vector<double> el, r0, pred, in;
        std::vector<std::uint64_t> bad;
    };
    // Lane i outside the model's declared domain (models.hpp outside_domain): once for a chief shared by all.
    const bool shared_outside = s.chiefs.size() == 1 && !outside_domain(model, s.chief(0), s.c, with.options).empty();
    const auto outside = [&](std::size_t i) {
        return s.chiefs.size() == 1 ? shared_outside : !outside_domain(model, s.chief(i), s.c, with.options).empty();
    };
    for_blocks((n + B - 1) / B, threads, [] { return buffers{}; },
               [&](buffers& w, std::size_t b) {
                   const std::size_t i0 = b * B, nb = std::min(B, n - i0);
                   w.el.resize(6 * nb);
                   w.r0.resize(6 * nb);
                   w.pred.resize(6 * nb * m);
                   for (std::size_t q = 0; q < nb; ++q) {
                       set_lane_elements({w.el, nb}, q, s.chief(i0 + q));
                       set_lane6({w.r0, nb}, q, rel0[i0 + q].osculating);
                   }
                   const std::span<const double> t = grid.of(i0);
                   const bool inputs = block_lane_inputs(s, rel0, with, i0, nb, w.in);
                   predict_batch_times(model, s.c, {w.el, nb}, {w.r0, nb}, t, w.pred, with.options,
                                       inputs ? soa_cview{w.in, nb} : soa_cview{});
                   if (!out.rotating.empty()) store_block(w.pred, i0, nb, m, out.rotating);
                   w.bad.resize(nb);
                   nonfinite_lanes({w.pred.data(), 6 * nb * m}, nb, w.bad);
                   for (std::size_t q = 0; q < nb; ++q)
                       store_lane_extras(s, model, outside(i0 + q), w.bad[q] == 0, w.pred, nb, q, i0 + q, t, out);
               });
}

void propagate_truth(const case_setup& s, std::span<const initial_relative_state> rel0, output_grid grid,
                     const propagator_choice& with, int threads, const case_outputs& out)
{
    const std::size_t n = rel0.size(), m = grid.m;
    const std::size_t B = truth_batch_lanes;
    // CVODE's lanes share the steps of their system: one lane a system, so that a lane has its bits alone.
    const truth_mode mode =
        with.truth.integrator == truth_integrator::cvode ? truth_mode::per_sample : truth_mode::batch;
    const bool coefficients = depends_on_spacecraft(s.fm);
    struct worker {
        truth_propagator prop;
        truth_batch_result tr;
        std::vector<double> el, r0, sc;
    };
    for_blocks(
        (n + B - 1) / B, threads,
        [&] {
            return worker{truth_propagator(s.c, s.fm, with.truth), {}, {}, {}, {}};
        },
        [&](worker& w, std::size_t b) {
            const std::size_t i0 = b * B, nb = std::min(B, n - i0);
            w.el.resize(6 * nb);
            w.r0.resize(6 * nb);
            w.sc.assign(coefficients ? spacecraft_rows * nb : 0, 0.0);
            for (std::size_t q = 0; q < nb; ++q) {
                set_lane_elements({w.el, nb}, q, s.chief(i0 + q));
                set_lane6({w.r0, nb}, q, rel0[i0 + q].rotating);
                if (coefficients) {
                    const auto rows = rows_of(s.spacecraft_of(i0 + q));
                    for (std::size_t r = 0; r < spacecraft_rows; ++r) w.sc[r * nb + q] = rows[r];
                }
            }
            const output_grid g = grid.per_lane() ? output_grid{grid.times.subspan(i0 * m, nb * m), m} : grid;
            w.prop.propagate({w.el, nb}, {w.r0, nb}, g, w.tr, mode, coefficients ? soa_cview{w.sc, nb} : soa_cview{});
            // The lane's status is the truth's (a lane stopped early is NaN from there on, set_nan_from).
            if (!out.rotating.empty()) store_block(w.tr.rel_H, i0, nb, m, out.rotating);
            if (!out.inertial.empty()) store_block(w.tr.rel_w_H, i0, nb, m, out.inertial);
            for (std::size_t q = 0; q < nb; ++q) {
                const std::size_t i = i0 + q;
                if (!out.status.empty())
                    out.status[i] = static_cast<case_status>(static_cast<std::uint8_t>(w.tr.status[q]));
                if (!out.t_stop.empty()) out.t_stop[i] = w.tr.t_stop[q];
            }
        });
}

} // namespace

void initialize_cases(const case_setup& s, rule_id rule, std::span<const state6> given, velocity_frame frame,
                      std::span<const rule_params> p, int threads, std::span<initial_relative_state> out,
                      std::span<bool> ok)
{
    const std::size_t n = given.size(), B = 256;
    // One chief and one spacecraft pair for all: the frame's rate once (initialize_deputy's first part).
    const bool shared = s.chiefs.size() == 1 && s.spacecraft.size() <= 1;
    const vec3 omega0 = shared ? initial_frame_rate(s.c, s.fm, s.chief(0), s.spacecraft_of(0)) : vec3::Zero();
    for_blocks((n + B - 1) / B, threads, [] { return 0; },
               [&](int, std::size_t b) {
                   for (std::size_t i = b * B; i < std::min(n, (b + 1) * B); ++i) {
                       const vec3 omega =
                           shared ? omega0 : initial_frame_rate(s.c, s.fm, s.chief(i), s.spacecraft_of(i));
                       out[i] = initialize_deputy_in_frame(rule, s.c, s.chief(i), given[i], frame,
                                                           p[p.size() == 1 ? 0 : i], omega);
                       ok[i] = out[i].osculating.allFinite();
                   }
               });
}

propagator_choice choose_propagator(const std::string& name, const keyed_texts& options, const force_model& fm,
                                    double accuracy, const std::string& integrator, double rtol)
{
    const bool truth = name == "truth";
    const auto model = model_from_name(name);
    if (!model && !truth)
        throw input_error(fmt::format("--model: unknown model '{}' (known: {}, truth)", name, model_names()));
    if (truth && !options.empty()) throw input_error("--option: the truth has no model options");
    truth_integrator ti = depends_on_velocity(fm) ? truth_integrator::dop853 : truth_integrator::rkn86;
    if (!integrator.empty()) {
        const auto x = truth_integrator_from_string(integrator);
        if (!x) throw input_error(fmt::format("--integrator: unknown integrator '{}'", integrator));
        ti = *x;
    }
    (void)check_in_domain("--accuracy", "value", accuracy, domains::accuracy);
    if (rtol > 0.0) (void)check_in_domain("--rtol", "value", rtol, domains::rtol);
    propagator_choice with;
    with.model = truth ? nullptr : *model;
    if (!truth) with.options = model_options_from_texts(options, **model);
    with.truth = truth_options_for(accuracy, ti);
    apply_tolerance_overrides(with.truth, rtol, 0.0);
    return with;
}

void propagate_cases(const case_setup& s, std::span<const initial_relative_state> rel0, output_grid grid,
                     const propagator_choice& with, int threads, const case_outputs& out)
{
    if (with.model != nullptr)
        propagate_model(s, rel0, grid, with, threads, out);
    else
        propagate_truth(s, rel0, grid, with, threads, out);
}

} // namespace relmc
