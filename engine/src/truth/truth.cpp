// The truth's front (truth.hpp truth_propagator): checks of a call's inputs, the dispatch of its lanes to the
// Runge-Kutta-Nystrom methods (truth_nystrom.hpp) or CVODE (truth_cvode.hpp), CVODE's fallback for the lanes a
// method could not finish, and the result type. Tolerances: truth_calibration.cpp.
#include "relmc/engine/truth/truth.hpp"

#include "relmc/engine/study/truth_forces.hpp"

#include "truth/truth_cvode.hpp"
#include "truth/truth_lanes.hpp"
#include "truth/truth_nystrom.hpp"

#include "relmc/kernels/forces/ephemerides.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

// GCC 12 reports -Wmaybe-uninitialized inside avx512fintrin.h for _mm512_sqrt_pd (its _mm512_undefined_pd()
// pass-through operand), a known false positive, wherever Eigen's packet sqrt is inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace relmc {

std::string_view to_string(truth_status s) noexcept
{
    switch (s) {
    case truth_status::ok:
        return "ok";
    case truth_status::impact:
        return "impact";
    case truth_status::solver_failure:
        return "solver_failure";
    case truth_status::invalid_input:
        return "invalid_input";
    }
    return "unknown";
}

void truth_batch_result::resize(std::size_t n_lanes, std::size_t n_times)
{
    n = n_lanes;
    m = n_times;
    t.resize(m);
    for (auto* v : {&rel_H, &rel_w_H, &chief_N, &rel_N}) v->resize(6 * n * m);
    roll.resize(n * m);
    status.assign(n, truth_status::ok);
    t_stop.assign(n, 0.0);
    stats = {};
}

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

} // namespace

void truth_batch_result::set_nan_from(std::size_t lane, std::size_t k0) noexcept
{
    for (std::size_t k = k0; k < m; ++k)
        for (auto* arr : {&rel_H, &rel_w_H, &chief_N, &rel_N})
            for (std::size_t j = 0; j < 6; ++j) (*arr)[6 * n * k + j * n + lane] = nan;
    for (std::size_t k = k0; k < m; ++k) roll[n * k + lane] = nan;
}

// ---- public API ------------------------------------------------------------------------------------------------

namespace {

// Forces that read the spacecraft coefficients need them for every lane; others accept none or any.
void check_spacecraft(const force_model& fm, soa_cview spacecraft, std::size_t n)
{
    if (spacecraft.n == 0 && spacecraft.data.empty()) {
        if (depends_on_spacecraft(fm))
            throw std::invalid_argument("truth: the forces (drag, srp) need each lane's spacecraft coefficients");
        return;
    }
    if (spacecraft.n != n || spacecraft.data.size() != spacecraft_rows * n)
        throw std::invalid_argument("truth: spacecraft coefficients for " + std::to_string(spacecraft.n) +
                                    " lanes, the batch has " + std::to_string(n));
}

// Tolerances calibrated for one integrator are wrong for another (truth_calibration.cpp: the factors differ by 100x to
// 30000x): refuse them.
const truth_options& checked(const truth_options& opt)
{
    auto refuse = [](const char* which, truth_integrator calibrated, truth_integrator runs) {
        throw std::invalid_argument(std::string("truth_options: ") + which + " tolerances are calibrated for " +
                                    std::string(to_string(calibrated)) + ", the integrator is " +
                                    std::string(to_string(runs)) + " (derive them with truth_options_for)");
    };
    if (opt.tol.calibrated_for && *opt.tol.calibrated_for != opt.integrator)
        refuse("the", *opt.tol.calibrated_for, opt.integrator);
    if (opt.integrator != truth_integrator::cvode && opt.cvode_tol.calibrated_for &&
        *opt.cvode_tol.calibrated_for != truth_integrator::cvode)
        refuse("the CVODE fallback's", *opt.cvode_tol.calibrated_for, truth_integrator::cvode);
    return opt;
}

} // namespace

truth_propagator::truth_propagator(const constants& c, const force_model& fm, const truth_options& opt)
    : impl_(std::make_unique<impl>(c, fm, checked(opt)))
{
}
truth_propagator::~truth_propagator() = default;
truth_propagator::truth_propagator(truth_propagator&&) noexcept = default;
truth_propagator& truth_propagator::operator=(truth_propagator&&) noexcept = default;

const constants& truth_propagator::constants_used() const noexcept
{
    return impl_->c;
}
const force_model& truth_propagator::forces() const noexcept
{
    return impl_->fm;
}
const truth_options& truth_propagator::options() const noexcept
{
    return impl_->opt;
}

static void check_times(std::span<const double> t)
{
    if (t.empty()) throw std::invalid_argument("truth: empty output time grid");
    if (!std::isfinite(t[0]) || t[0] < 0.0)
        throw std::invalid_argument("truth: first output time " + std::to_string(t[0]) +
                                    " s is negative or not finite");
    for (std::size_t k = 1; k < t.size(); ++k)
        if (!std::isfinite(t[k]) || t[k] < t[k - 1])
            throw std::invalid_argument("truth: output time t[" + std::to_string(k) + "] = " + std::to_string(t[k]) +
                                        " s is not finite or decreases");
}

void truth_propagator::propagate_inertial(soa_cview chief0_N, soa_cview rel0_N, std::span<const double> t,
                                          truth_batch_result& out, truth_mode mode, soa_cview spacecraft)
{
    propagate_inertial(chief0_N, rel0_N, output_grid::shared(t), out, mode, spacecraft);
}

// CVODE's batch is one system with one step sequence: lanes with grids of their own are integrated on the union of
// the grids (into `scratch`) and each lane's outputs picked from it.
void truth_propagator::run_cvode_on_union(std::span<const std::size_t> lanes, const std::vector<double>& y0,
                                          output_grid grid, truth_batch_result& out)
{
    std::vector<double> u(grid.times.begin(), grid.times.end());
    std::sort(u.begin(), u.end());
    u.erase(std::unique(u.begin(), u.end()), u.end());
    truth_batch_result scratch;
    scratch.resize(out.n, u.size());
    std::copy(u.begin(), u.end(), scratch.t.begin());
    impl_->run(lanes, y0, u, scratch);
    out.stats += scratch.stats;
    for (const std::size_t g : lanes) {
        const std::span<const double> tg = grid.of(g);
        // The lane's run ends at its own last time: an impact or failure after it is outside its run.
        const bool done = scratch.status[g] == truth_status::ok || scratch.t_stop[g] > tg.back();
        out.status[g] = done ? truth_status::ok : scratch.status[g];
        out.t_stop[g] = done ? tg.back() : scratch.t_stop[g];
        for (std::size_t k = 0; k < grid.m; ++k) {
            const auto ku = static_cast<std::size_t>(std::lower_bound(u.begin(), u.end(), tg[k]) - u.begin());
            for (auto arr : {&truth_batch_result::rel_H, &truth_batch_result::rel_w_H, &truth_batch_result::chief_N,
                             &truth_batch_result::rel_N})
                for (std::size_t j = 0; j < 6; ++j)
                    (out.*arr)[6 * out.n * k + j * out.n + g] = (scratch.*arr)[6 * out.n * ku + j * out.n + g];
            out.roll[out.n * k + g] = scratch.roll[out.n * ku + g];
        }
    }
}

void truth_propagator::propagate_inertial(soa_cview chief0_N, soa_cview rel0_N, output_grid grid,
                                          truth_batch_result& out, truth_mode mode, soa_cview spacecraft)
{
    if (rel0_N.n != chief0_N.n) throw std::invalid_argument("truth: chief and relative batches differ in size");
    const std::size_t N = chief0_N.n;
    check_spacecraft(impl_->fm, spacecraft, N);
    impl_->call_spacecraft.assign(spacecraft.data.begin(), spacecraft.data.end());
    if (needs_ephemeris(impl_->fm)) {
        if (!impl_->fm.ephemeris)
            throw std::invalid_argument(
                "truth: the forces need the Sun's or the Moon's position: no ephemeris (epoch)");
        // The table covers every output time (its values at a time do not depend on its span: ephemerides.hpp).
        const double t_max = grid.times.empty() ? 0.0 : *std::max_element(grid.times.begin(), grid.times.end());
        cover_ephemeris(impl_->fm, t_max);
    }
    if (grid.per_lane() && grid.times.size() != N * grid.m)
        throw std::invalid_argument("truth: a grid a lane needs " + std::to_string(N) + " x " + std::to_string(grid.m) +
                                    " times, got " + std::to_string(grid.times.size()));
    if (grid.per_lane())
        for (std::size_t i = 0; i < N; ++i) check_times(grid.of(i));
    else
        check_times(grid.times);
    out.resize(N, grid.m);
    out.t.assign(grid.times.begin(), grid.times.end());
    std::vector<double> y0(nvar * N);
    std::vector<std::size_t> valid;
    valid.reserve(N);
    for (std::size_t i = 0; i < N; ++i) {
        for (std::size_t j = 0; j < 6; ++j) {
            y0[j * N + i] = chief0_N.at(j, i);
            y0[(j + 6) * N + i] = rel0_N.at(j, i);
        }
        if (finite6(chief0_N, i) && finite6(rel0_N, i)) {
            valid.push_back(i);
        } else {
            out.status[i] = truth_status::invalid_input;
            out.set_nan_from(i, 0);
        }
    }
    if (impl_->opt.integrator == truth_integrator::cvode) {
        if (mode == truth_mode::batch && grid.per_lane()) {
            run_cvode_on_union(valid, y0, grid, out);
        } else if (mode == truth_mode::batch) {
            impl_->run(valid, y0, grid.times, out);
        } else {
            for (std::size_t g : valid) impl_->run(std::span<const std::size_t>(&g, 1), y0, grid.of(g), out);
        }
        return;
    }
    // Runge-Kutta-Nystrom: a lane's bits do not depend on its batch (truth_nystrom.hpp), so per_sample mode only
    // changes the work.
    const truth_integrator method = impl_->opt.integrator;
    std::vector<std::size_t> failed;
    if (mode == truth_mode::batch) {
        nystrom_integrate(method, impl_->c, impl_->fm, impl_->opt, valid, y0, impl_->call_spacecraft, grid, out,
                          failed);
    } else {
        for (std::size_t g : valid)
            nystrom_integrate(method, impl_->c, impl_->fm, impl_->opt, std::span<const std::size_t>(&g, 1), y0,
                              impl_->call_spacecraft, grid, out, failed);
    }
    // Lanes the method could not finish: CVODE alone (which flags solver_failure if it cannot either).
    for (std::size_t g : failed) {
        out.status[g] = truth_status::ok;
        out.t_stop[g] = 0.0;
        impl_->run(std::span<const std::size_t>(&g, 1), y0, grid.of(g), out);
    }
}

void truth_propagator::propagate(soa_cview chief0_el, soa_cview rel0_H, std::span<const double> t,
                                 truth_batch_result& out, truth_mode mode, soa_cview spacecraft)
{
    propagate(chief0_el, rel0_H, output_grid::shared(t), out, mode, spacecraft);
}

void truth_propagator::propagate(soa_cview chief0_el, soa_cview rel0_H, output_grid grid, truth_batch_result& out,
                                 truth_mode mode, soa_cview spacecraft)
{
    if (rel0_H.n != chief0_el.n) throw std::invalid_argument("truth: chief and relative batches differ in size");
    check_spacecraft(impl_->fm, spacecraft, chief0_el.n);
    std::vector<double> cN, rN;
    truth_initial_states(impl_->c, impl_->fm, chief0_el, rel0_H, cN, rN, spacecraft);
    propagate_inertial({cN, chief0_el.n}, {rN, chief0_el.n}, grid, out, mode, spacecraft);
}

truth_trajectory truth_propagate(const constants& c, const force_model& fm, const elements& chief0,
                                 const state6& rel0_H, std::span<const double> t, const truth_options& opt,
                                 const spacecraft_pair& sc)
{
    std::vector<double> el(6), rel(6);
    set_lane_elements({el, 1}, 0, chief0);
    set_lane6({rel, 1}, 0, rel0_H);
    truth_propagator prop(c, fm, opt);
    truth_batch_result r;
    const auto sc_rows = rows_of(sc);
    prop.propagate({el, 1}, {rel, 1}, t, r, truth_mode::per_sample,
                   depends_on_spacecraft(fm) ? soa_cview{sc_rows, 1} : soa_cview{});
    truth_trajectory out;
    out.status = r.status[0];
    out.t_stop = r.t_stop[0];
    out.t = r.t;
    out.stats = r.stats;
    for (std::size_t k = 0; k < r.m; ++k) {
        out.rel_H.push_back(r.lane(r.rel_H, k, 0));
        out.rel_w_H.push_back(r.lane(r.rel_w_H, k, 0));
        out.chief_N.push_back(r.lane(r.chief_N, k, 0));
        out.rel_N.push_back(r.lane(r.rel_N, k, 0));
        out.deputy_N.push_back(out.chief_N.back() + out.rel_N.back());
    }
    return out;
}

} // namespace relmc
