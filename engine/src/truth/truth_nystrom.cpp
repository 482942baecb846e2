// Embedded Runge-Kutta-Nystrom methods on structure-of-arrays chunks with per-lane step control; see truth_nystrom.hpp.
// The chunk runner: slots take lanes, step them (nystrom_step.hpp), write their outputs (nystrom_dense_output.hpp),
// search impacts and shadow contacts, and hand a finished slot the next lane.
#include "truth/truth_nystrom.hpp"

#include "truth/nystrom_dense_output.hpp"
#include "truth/nystrom_dop853.hpp"
#include "truth/nystrom_rkn86.hpp"
#include "truth/nystrom_step.hpp"
#include "truth/shadow_events.hpp"
#include "truth/truth_lanes.hpp"

#include "truth/truth_output.hpp"

#include "relmc/kernels/forces/ephemerides.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

namespace relmc {

namespace {

enum class slot_mode : std::uint8_t { idle, init, step, root };

struct slot {
    slot_mode mode = slot_mode::idle;
    std::size_t lane = 0;      // index into out's lanes
    std::size_t k = 0;         // next output index
    double h_next = 0.0;       // [s] step the controller proposes
    bool rejected = false;     // last attempt was rejected
    bool clipped = false;      // the current attempt was shortened to reach t[k]
    bool has_prev = false;     // an accepted step lies behind (dense output possible)
    std::span<const double> t; // [s] the lane's output times
    long steps_since_output = 0;
    // Root search on the step length from the step start: g(lo) > 0 >= g(hi).
    double lo = 0.0, g_lo = 0.0, hi = 0.0, g_hi = 0.0;
    int side = 0; // Illinois: which end was kept last (-1 lo, +1 hi)
    int root_iter = 0;
    // Shadow events (shadow_events.hpp): each function's side at the step start (g >= 0); a contact found inside an
    // attempt is passed in two steps, one that lands contact_margin / 2 before it and one across it to
    // contact_margin / 2 after it (the force of each step's start on the side of the step).
    bool lit[max_shadow_events] = {};
    event_phase phase = event_phase::none;
    bool at_event = false;      // the current attempt ends on t_event
    unsigned event_targets = 0; // bit k: function k changes side at t_root
    double t_root = 0.0;        // [s] the contact
    double t_event = 0.0;       // [s] end of the phase's step
    double h_resume = 0.0;      // [s] the step the controller wanted before the contact
    bool near_contact = false;  // the step starts near a contact (shadow_events::near_contact)
};

state6 lane_state(const double (&x)[nvar][W], std::size_t l, std::size_t offset) noexcept
{
    state6 s;
    for (std::size_t j = 0; j < 6; ++j) s[static_cast<Eigen::Index>(j)] = x[offset + j][l];
    return s;
}

template <const nystrom_method& M> class chunk_runner {
  public:
    chunk_runner(const constants& c, const force_model& fm, const truth_options& opt,
                 std::span<const std::size_t> lanes, const std::vector<double>& y0, std::span<const double> spacecraft,
                 output_grid grid, truth_batch_result& out, std::vector<std::size_t>& failed)
        : c_(c), fm_(fm), opt_(opt), lanes_(lanes), y0_(y0), spacecraft_(spacecraft), grid_(grid), out_(out),
          failed_(failed), writer_(c, fm, out, spacecraft)
    {
    }

    void run()
    {
        ch_ = {};
        for (std::size_t l = 0; l < W; ++l) fill(l);
        // Slots left empty from the start carry slot 0's state (finite values, nothing raised).
        for (std::size_t l = 1; l < W; ++l)
            if (slots_[l].mode == slot_mode::idle)
                for (std::size_t r = 0; r < nvar; ++r) ch_.y[r][l] = ch_.y[r][0];
        for (std::size_t l = 0; l < W; ++l)
            if (slots_[l].mode == slot_mode::idle) {
                ch_.rtol[l] = ch_.rtol[0];
                ch_.rtol_c[l] = ch_.rtol_c[0];
            }
        while (std::any_of(slots_, slots_ + W, [](const slot& s) { return s.mode != slot_mode::idle; })) {
            if (std::any_of(slots_, slots_ + W, [](const slot& s) { return s.mode == slot_mode::init; })) {
                // F at the start of the new lanes only: the others keep theirs (a lane's bits never depend on when
                // its chunk-mates start).
                double x[npos][W], v[npos][W], F0[npos][W];
                positions_of(ch_.y, x);
                velocities_of(ch_.y, v);
                accelerations(c_, fm_, ch_.t, x, v, ch_.sc, F0);
                for (std::size_t p = 0; p < npos; ++p)
                    for (std::size_t l = 0; l < W; ++l)
                        if (slots_[l].mode == slot_mode::init) ch_.F[0][p][l] = F0[p][l];
                out_.stats.rhs_evals +=
                    std::count_if(slots_, slots_ + W, [](const slot& s) { return s.mode == slot_mode::init; });
                for (std::size_t l = 0; l < W; ++l)
                    if (slots_[l].mode == slot_mode::init) slots_[l].mode = slot_mode::step;
            }
            for (std::size_t l = 0; l < W; ++l) choose_step(l);
            attempt<M>(c_, fm_, opt_.tol, ch_);
            out_.stats.rhs_evals +=
                (M.m + 1) * std::count_if(slots_, slots_ + W, [](const slot& s) { return s.mode != slot_mode::idle; });
            bool any_accept = false;
            dense_ready_ = false;
            for (std::size_t l = 0; l < W; ++l) {
                accept_[l] = 0;
                if (slots_[l].mode == slot_mode::step) {
                    any_accept |= after_step(l);
                } else if (slots_[l].mode == slot_mode::root) {
                    any_accept |= after_root_trial(l);
                }
            }
            if (any_accept) commit();
            for (std::size_t l = 0; l < W; ++l)
                if (finished_[l]) {
                    finished_[l] = false;
                    fill(l);
                }
        }
        writer_.flush();
    }

  private:
    const constants& c_;
    const force_model& fm_;
    const truth_options& opt_;
    std::span<const std::size_t> lanes_;
    const std::vector<double>& y0_;
    std::span<const double> spacecraft_; // spacecraft_rows x out_.n, or empty
    output_grid grid_;
    truth_batch_result& out_;
    std::vector<std::size_t>& failed_;
    truth_output_writer writer_; // flushed at the end of run(), before any failed lane is re-run
    std::size_t next_ = 0;       // next lane of lanes_ to load
    chunk<M> ch_{};
    slot slots_[W];
    std::uint64_t accept_[W] = {}; // all bits set in a slot whose attempt was accepted, else 0
    bool finished_[W] = {};
    dense_output dense_{};     // the Newton tables of the current attempt (made for all slots when one needs them)
    bool dense_ready_ = false; // dense_ is that of the current attempt
    shadow_events events_{fm_};
    static constexpr truth_integrator method_id =
        &M == &rkn86_method ? truth_integrator::rkn86 : truth_integrator::dop853;
    // Forces the RKN 8(6)'s calibration (truth_calibration.cpp, on two-body, J2 and the Moon) does not cover, where its
    // 8th-order solution's error is no longer far below its 6th-order estimate, divide its tolerances by a factor
    // (floored at the rounding limits, floored_tolerance_factor), measured against DOP853 and CVODE at accuracy 1e-12
    // (tests/engine/study/test_truth_forces.cpp, error / separation at accuracy 1e-9):
    //  - velocity-dependent forces (drag), which reach it through stage velocities of order S at stage S
    //    (nystrom_method.hpp): 1000 (1 day at 500 km, exponential atmosphere, 1 km: 5.8e-9 without, 1.1e-9 with 30,
    //    2.3e-10 with 300);
    //  - the gravity field (degree 20: short-period terms at 1/20 of an orbit): 30 (one orbit at 350 km: 8.3e-9
    //    without).
    double force_factor_ = method_id != truth_integrator::rkn86
                               ? 1.0
                               : (depends_on_velocity(fm_) ? 1000.0 : 1.0) * (fm_.gravity_field ? 30.0 : 1.0);

    static constexpr double eps = std::numeric_limits<double>::epsilon();

    [[nodiscard]] bool at_time(double tk, double tc) const noexcept
    {
        return tk - tc <= 4.0 * eps * std::max(std::abs(tk), std::abs(tc));
    }

    // Load the next lane of the call into slot l, or leave it idle (its last state stays: finite, harmless).
    void fill(std::size_t l)
    {
        slot& s = slots_[l];
        s = slot{};
        while (next_ < lanes_.size()) {
            s = slot{};
            const std::size_t g = lanes_[next_++];
            const std::size_t N = out_.n;
            for (std::size_t r = 0; r < nvar; ++r) ch_.y[r][l] = y0_[r * N + g];
            for (std::size_t r = 0; r < spacecraft_rows; ++r)
                ch_.sc[r][l] = spacecraft_.empty() ? 0.0 : spacecraft_[r * N + g];
            ch_.t[l] = 0.0;
            s.lane = g;
            s.t = grid_.of(g);
            out_.stats.systems += 1;
            // A lane that starts below the surface is an impact at t = 0 (outputs at t = 0 kept).
            const state6 rvC = lane_state(ch_.y, l, 0), rel = lane_state(ch_.y, l, 6);
            if (opt_.detect_impact && std::min(rvC.head<3>().squaredNorm(), (rvC + rel).head<3>().squaredNorm()) <
                                          stop_radius(c_.r_e, fm_) * stop_radius(c_.r_e, fm_)) {
                out_.status[g] = truth_status::impact;
                out_.t_stop[g] = 0.0;
                std::size_t k = 0;
                for (; k < s.t.size() && at_time(s.t[k], 0.0); ++k) writer_.add(s.t[k], rvC, rel, k, g);
                out_.set_nan_from(g, k);
                continue;
            }
            s.mode = slot_mode::init;
            if (events_.count() > 0) {
                double g_start[max_shadow_events]; // the event functions at t = 0
                events_.values(rvC.head<3>(), rel.head<3>(), fm_.ephemeris->sun(0.0), g_start);
                for (std::size_t k = 0; k < events_.count(); ++k) s.lit[k] = g_start[k] >= 0.0;
                s.near_contact = events_.near_contact(g_start);
            }
            const lane_tolerances lt = lane_tolerances_for(opt_.tol, rvC, s.t.back(), c_.mu);
            ch_.rtol[l] = lt.rtol;
            ch_.rtol_c[l] = lt.rtol_chief;
            // First step: 1/50 rad of the chief's angular motion at its current radius and speed (the controller
            // corrects it within a few steps).
            s.h_next = 0.02 * rvC.head<3>().norm() / rvC.tail<3>().norm();
            write_start_outputs(l);
            if (s.k == s.t.size()) {
                // Every output at t = 0: done at once, the slot takes the next lane.
                out_.t_stop[g] = s.t.back();
                continue;
            }
            return;
        }
        // Nothing left: idle slot with a finite state and zero step.
        s.mode = slot_mode::idle;
    }

    [[nodiscard]] bool near(double a, double b) const noexcept
    {
        return std::abs(a - b) <= 4.0 * eps * std::max(std::abs(a), std::abs(b));
    }

    // Outputs at the slot's start time, from its state.
    void write_start_outputs(std::size_t l)
    {
        slot& s = slots_[l];
        while (s.k < s.t.size() && at_time(s.t[s.k], ch_.t[l])) {
            writer_.add(s.t[s.k], lane_state(ch_.y, l, 0), lane_state(ch_.y, l, 6), s.k, s.lane);
            ++s.k;
        }
    }

    // Outputs up to t2, the end of the slot's accepted step (state y_new): at t2 the state itself, inside the step the
    // Hermite interpolant through the previous step's start, this step's start and t2. Without a previous step the
    // step was clipped at the next output, so every output it reaches is at t2.
    void write_outputs_through(std::size_t l, double t2)
    {
        slot& s = slots_[l];
        const double t1 = ch_.t[l];
        for (; s.k < s.t.size() && at_time(s.t[s.k], t2); ++s.k) {
            const double tk = s.t[s.k];
            state6 chief = lane_state(ch_.yn, l, 0), rel = lane_state(ch_.yn, l, 6);
            const double h_prev = t1 - ch_.t_prev[l], h = ch_.h[l];
            if (s.has_prev && !near(tk, t2) && std::min(h_prev, h) < 1e-3 * std::max(h_prev, h)) {
                // Next to a shadow contact's tiny step the three-point interpolant's divided differences over it
                // would amplify rounding by its length^-3: the quintic Hermite of this step alone, O(h^6) (its
                // error ~ (n h)^6 / 46080 relative, 4e-11 for 100 s steps in LEO).
                attempt_positions(l, tk - t1, chief, rel);
            } else if (s.has_prev && !near(tk, t2)) {
                if (!dense_ready_) {
                    make_dense_output(ch_, dense_);
                    dense_ready_ = true;
                }
                for (Eigen::Index j = 0; j < 3; ++j) {
                    const auto [xc, vc] = dense_eval(dense_, ch_.h, static_cast<std::size_t>(j), l, tk - t1);
                    const auto [xr, vr] = dense_eval(dense_, ch_.h, static_cast<std::size_t>(j) + 3, l, tk - t1);
                    chief[j] = xc;
                    chief[j + 3] = vc;
                    rel[j] = xr;
                    rel[j + 3] = vr;
                }
            }
            writer_.add(tk, chief, rel, s.k, s.lane);
            s.steps_since_output = 0;
        }
    }

    void finish_ok(std::size_t l)
    {
        slot& s = slots_[l];
        out_.t_stop[s.lane] = s.t.back();
        s.mode = slot_mode::idle;
        finished_[l] = true;
    }

    void fail(std::size_t l)
    {
        slot& s = slots_[l];
        failed_.push_back(s.lane);
        s.mode = slot_mode::idle;
        finished_[l] = true;
    }

    void choose_step(std::size_t l) noexcept
    {
        slot& s = slots_[l];
        const double f = s.near_contact ? std::max(contact_tolerance_factor(method_id), force_factor_) : force_factor_;
        ch_.err_scale[l] = s.mode == slot_mode::step ? floored_tolerance_factor(f, ch_.rtol[l], ch_.rtol_c[l]) : 1.0;
        if (s.mode == slot_mode::step) {
            // The first step ends at the next output (no interpolant yet), later ones only at the last.
            const double to_out = (s.has_prev ? s.t.back() : s.t[s.k]) - ch_.t[l];
            s.clipped = s.h_next >= to_out;
            ch_.h[l] = s.clipped ? to_out : s.h_next;
            // A contact found inside an earlier attempt: end on it (the outputs' clip when that is earlier).
            const double to_event = s.t_event - ch_.t[l];
            // (The step across a contact is always taken whole: any shorter one would end inside its window.)
            s.at_event = s.phase == event_phase::cross || (s.phase == event_phase::land && to_event <= ch_.h[l]);
            if (s.at_event) {
                s.clipped = false;
                ch_.h[l] = to_event;
            }

        } else if (s.mode == slot_mode::root) {
            // Regula falsi on the step length, Illinois-weighted; the bracket's upper end once it is tight enough.
            const double width = s.hi - s.lo;
            double h = s.lo + width * s.g_lo / (s.g_lo - s.g_hi);
            if (!(h > s.lo && h < s.hi)) h = 0.5 * (s.lo + s.hi);
            if (width <= 8.0 * eps * (std::abs(ch_.t[l]) + s.hi) || s.root_iter >= 60) h = s.hi;
            ch_.h[l] = h;
        } else {
            ch_.h[l] = 0.0;
        }
    }

    // Controller after a normal attempt. Returns true if the step is accepted (commit() then moves y_new in).
    bool after_step(std::size_t l)
    {
        slot& s = slots_[l];
        const double err = ch_.err[l], h = ch_.h[l];
        if (!std::isfinite(ch_.fin[l])) {
            // A non-finite attempt: shrink like a rejection, give up below rounding.
            out_.stats.err_fails += 1;
            s.h_next = h / 6.0;
            s.rejected = true;
            if (s.h_next <= 4.0 * eps * std::abs(ch_.t[l])) fail(l);
            return false;
        }
        const double q = ch_.q[l];
        // The step across a shadow contact is accepted whatever its estimate: it errs by at most the force's jump
        // times contact_margin (< 1e-14 m/s), which an estimate built for smooth forces overstates.
        if (err <= 1.0 || (s.at_event && s.phase == event_phase::cross)) {
            if (opt_.detect_impact && ch_.g[l] < 0.0) {
                s.mode = slot_mode::root;
                s.lo = 0.0;
                s.g_lo = impact_function_start(l);
                s.hi = h;
                s.g_hi = ch_.g[l];
                s.side = 0;
                s.root_iter = 0;
                return false;
            }
            double fac = std::clamp(0.9 * q, 1.0 / 3.0, 6.0);
            if (s.rejected) fac = std::min(fac, 1.0);
            if (events_.count() > 0 && !update_shadow_sides(l, h * fac)) return false;
            // After a clipped step, resume the step the controller wanted before the clip (or the contact).
            if (s.at_event && s.phase == event_phase::cross)
                s.h_next = std::max(h * fac, s.h_resume);
            else if (!s.at_event)
                s.h_next = s.clipped ? std::max(h * fac, s.h_next) : h * fac;
            s.rejected = false;
            accept_[l] = all_lanes_set;
            ch_.t_new[l] = s.at_event ? s.t_event : s.clipped ? (s.has_prev ? s.t.back() : s.t[s.k]) : ch_.t[l] + h;
            if (s.at_event) {
                if (s.phase == event_phase::land) {
                    s.phase = event_phase::cross;
                    s.t_event = s.t_root + 0.5 * contact_margin(s.t_root);
                } else {
                    s.phase = event_phase::none;
                }
            }
            out_.stats.steps += 1;
            out_.stats.lane_steps += 1;
            ++s.steps_since_output;
            write_outputs_through(l, ch_.t_new[l]);
            s.has_prev = true;
            if (s.k == s.t.size()) {
                finish_ok(l);
            } else if (s.steps_since_output > opt_.max_steps) {
                fail(l);
            }
            return true;
        }
        out_.stats.err_fails += 1;
        s.h_next = h * std::max(0.9 * q, 1.0 / 3.0);
        s.rejected = true;
        if (s.h_next <= 4.0 * eps * std::abs(ch_.t[l])) fail(l);
        return false;
    }

    // Slot l's chief and relative states at tau in [0, h] of its attempt: the quintic Hermite interpolant through the
    // step's ends (positions, velocities, accelerations), O(h^6), and its derivative; no force evaluations.
    void attempt_positions(std::size_t l, double tau, state6& chief, state6& rel) const noexcept
    {
        const double h = ch_.h[l], u = tau / h, u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
        const double w[6] = {1.0 - 10.0 * u3 + 15.0 * u4 - 6.0 * u5,        (u - 6.0 * u3 + 8.0 * u4 - 3.0 * u5) * h,
                             0.5 * (u2 - 3.0 * u3 + 3.0 * u4 - u5) * h * h, 10.0 * u3 - 15.0 * u4 + 6.0 * u5,
                             (-4.0 * u3 + 7.0 * u4 - 3.0 * u5) * h,         0.5 * (u3 - 2.0 * u4 + u5) * h * h};
        const double dw[6] = {(-30.0 * u2 + 60.0 * u3 - 30.0 * u4) / h,
                              1.0 - 18.0 * u2 + 32.0 * u3 - 15.0 * u4,
                              0.5 * (2.0 * u - 9.0 * u2 + 12.0 * u3 - 5.0 * u4) * h,
                              (30.0 * u2 - 60.0 * u3 + 30.0 * u4) / h,
                              -12.0 * u2 + 28.0 * u3 - 15.0 * u4,
                              0.5 * (3.0 * u2 - 8.0 * u3 + 5.0 * u4) * h};
        for (std::size_t b = 0; b < 2; ++b)
            for (std::size_t j = 0; j < 3; ++j) {
                const std::size_t r = 6 * b + j, p = 3 * b + j;
                const double f[6] = {ch_.y[r][l],  ch_.y[r + 3][l],  ch_.F[0][p][l],
                                     ch_.yn[r][l], ch_.yn[r + 3][l], ch_.F[chunk<M>::n_new][p][l]};
                double x = 0.0, v = 0.0;
                for (std::size_t i = 0; i < 6; ++i) {
                    x += w[i] * f[i];
                    v += dw[i] * f[i];
                }
                state6& out = b == 0 ? chief : rel;
                out[static_cast<Eigen::Index>(j)] = x;
                out[static_cast<Eigen::Index>(j) + 3] = v;
            }
    }

    // The shadow event functions of slot l at tau in [0, h] of its attempt.
    void event_values(std::size_t l, double tau, double (&g)[max_shadow_events]) const noexcept
    {
        state6 chief, rel;
        attempt_positions(l, tau, chief, rel);
        events_.values(chief.head<3>(), rel.head<3>(), fm_.ephemeris->sun(ch_.t[l] + tau), g);
    }

    // Event location after an attempt of slot l that passed the error test (h_wanted: the step the controller would
    // take next). A function whose side differs at the attempt's end has a contact inside the step: its root is found
    // on the interpolant (Illinois), and the attempt is retried to end contact_margin / 2 before the earliest contact
    // (returns false; the step across it follows, after which the targeted functions change side). Otherwise the
    // step is accepted (returns true) and the sides are those at its end.
    bool update_shadow_sides(std::size_t l, double h_wanted)
    {
        slot& s = slots_[l];
        const double h = ch_.h[l], t = ch_.t[l];
        const bool crossing_step = s.at_event && s.phase == event_phase::cross;
        const unsigned skip = crossing_step ? s.event_targets : 0U;
        double g_end[max_shadow_events];
        event_values(l, h, g_end);
        const double tol = 1e-9 + 16.0 * eps * (std::abs(t) + h); // [s] contacts closer than this coincide
        double tau_first = h;
        double tau_k[max_shadow_events];
        unsigned crossing = 0;
        for (std::size_t k = 0; k < events_.count(); ++k) {
            tau_k[k] = h;
            if ((skip >> k & 1U) != 0 || (g_end[k] >= 0.0) == s.lit[k]) continue;
            crossing |= 1U << k;
            double g[max_shadow_events];
            event_values(l, 0.0, g);
            double lo = 0.0, hi = h, g_lo = g[k], g_hi = g_end[k];
            if ((g_lo >= 0.0) != s.lit[k]) { // already across at the step's start (within rounding of a contact)
                tau_k[k] = tau_first = 0.0;
                continue;
            }
            int kept = 0; // Illinois: -1 lo kept twice, +1 hi kept twice
            for (int it = 0; it < 100 && hi - lo > tol; ++it) {
                double tau = lo + (hi - lo) * g_lo / (g_lo - g_hi);
                if (!(tau > lo && tau < hi)) tau = 0.5 * (lo + hi);
                event_values(l, tau, g);
                if ((g[k] >= 0.0) == s.lit[k]) {
                    lo = tau;
                    g_lo = g[k];
                    if (kept == -1) g_hi *= 0.5;
                    kept = -1;
                } else {
                    hi = tau;
                    g_hi = g[k];
                    if (kept == 1) g_lo *= 0.5;
                    kept = 1;
                }
            }
            tau_k[k] = 0.5 * (lo + hi);
            tau_first = std::min(tau_first, tau_k[k]);
        }
        if (crossing == 0) {
            for (std::size_t k = 0; k < events_.count(); ++k)
                s.lit[k] = (skip >> k & 1U) != 0 ? !s.lit[k] : g_end[k] >= 0.0;
            s.near_contact = events_.near_contact(g_end);
            return true;
        }
        unsigned targets = crossing_step ? s.event_targets : 0U;
        for (std::size_t k = 0; k < events_.count(); ++k)
            if ((crossing >> k & 1U) != 0 && tau_k[k] <= tau_first + tol) targets |= 1U << k;
        if (s.phase == event_phase::none) s.h_resume = std::max(h_wanted, h);
        const double margin = contact_margin(t + tau_first);
        if (tau_first > 0.5 * margin + tol) {
            s.phase = event_phase::land;
            s.t_root = t + tau_first;
            s.t_event = s.t_root - 0.5 * margin;
        } else { // the contact is within the window of the step's start: across it at once
            s.phase = event_phase::cross;
            s.t_root = crossing_step ? std::min(s.t_root, t + tau_first) : t + tau_first;
            s.t_event = s.t_root + 0.5 * margin;
        }
        s.event_targets = targets;
        out_.stats.restarts += 1; // an attempt retried to end on a contact
        return false;
    }

    [[nodiscard]] double impact_function_start(std::size_t l) const noexcept
    {
        double rc2 = 0.0, rd2 = 0.0;
        for (std::size_t j = 0; j < 3; ++j) {
            const double a = ch_.y[j][l], b = a + ch_.y[6 + j][l];
            rc2 += a * a;
            rd2 += b * b;
        }
        const double r_stop = stop_radius(c_.r_e, fm_);
        return std::min(rc2, rd2) / (r_stop * r_stop) - 1.0;
    }

    // Root search after one trial step of length h from the step start.
    bool after_root_trial(std::size_t l)
    {
        slot& s = slots_[l];
        const double h = ch_.h[l], g = ch_.g[l];
        ++s.root_iter;
        if (!std::isfinite(ch_.fin[l])) {
            fail(l);
            return false;
        }
        if (h == s.hi) {
            // The bracket's upper end: the lane stops here (|r| = R_E to the bracket width).
            accept_[l] = all_lanes_set;
            ch_.t_new[l] = ch_.t[l] + h;
            out_.stats.steps += 1;
            out_.stats.lane_steps += 1;
            const std::size_t g_lane = s.lane;
            out_.status[g_lane] = truth_status::impact;
            out_.t_stop[g_lane] = ch_.t_new[l];
            write_outputs_through(l, ch_.t_new[l]);
            out_.set_nan_from(g_lane, s.k);
            s.mode = slot_mode::idle;
            finished_[l] = true;
            return true;
        }
        if (g <= 0.0) {
            s.hi = h;
            s.g_hi = g;
            if (s.side == 1) s.g_lo *= 0.5;
            s.side = 1;
        } else {
            s.lo = h;
            s.g_lo = g;
            if (s.side == -1) s.g_hi *= 0.5;
            s.side = -1;
        }
        return false;
    }

    // In the slots whose attempt was accepted: the step's start becomes the previous point (dense output), y_new and
    // F(t + h, y_new) the current one.
    void commit() noexcept
    {
        // Bitwise selects on the lane mask, whole vectors at a time (a loop of data-dependent branches otherwise).
        lanes_u accepted;
        std::memcpy(&accepted, accept_, sizeof accepted);
        const auto move = [&](double(&dst)[W], const double(&src)[W]) {
            lanes_u d, s;
            std::memcpy(&d, dst, sizeof d);
            std::memcpy(&s, src, sizeof s);
            d = (s & accepted) | (d & ~accepted);
            std::memcpy(dst, &d, sizeof d);
        };
        move(ch_.t_prev, ch_.t);
        move(ch_.t, ch_.t_new);
        for (std::size_t r = 0; r < nvar; ++r) {
            move(ch_.y_prev[r], ch_.y[r]);
            move(ch_.y[r], ch_.yn[r]);
        }
        for (std::size_t p = 0; p < npos; ++p) {
            move(ch_.F_prev[p], ch_.F[0][p]);
            move(ch_.F[0][p], ch_.F[chunk<M>::n_new][p]);
        }
    }
};

} // namespace

void nystrom_integrate(truth_integrator method, const constants& c, const force_model& fm, const truth_options& opt,
                       std::span<const std::size_t> lanes, const std::vector<double>& y0,
                       std::span<const double> spacecraft, output_grid grid, truth_batch_result& out,
                       std::vector<std::size_t>& failed)
{
    switch (method) {
    case truth_integrator::rkn86:
        std::make_unique<chunk_runner<rkn86_method>>(c, fm, opt, lanes, y0, spacecraft, grid, out, failed)->run();
        return;
    case truth_integrator::dop853:
        std::make_unique<chunk_runner<dop853_method>>(c, fm, opt, lanes, y0, spacecraft, grid, out, failed)->run();
        return;
    case truth_integrator::cvode:
        break;
    }
    throw std::logic_error("nystrom_integrate: not a Runge-Kutta-Nystrom method");
}

} // namespace relmc
