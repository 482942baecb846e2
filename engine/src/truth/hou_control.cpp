// Hou sec. 4 loose control inside the truth integration; see hou_control.hpp.
#include "relmc/engine/truth/hou_control.hpp"

#include "relmc/engine/study/study.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/forces/forces.hpp"
#include "relmc/kernels/rules/hou_loose_control.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace relmc {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// Newton refinement of the control point: |f - f_c| below this [rad] (1e-11 rad of true anomaly is ~1e-8 s at
// f_dot ~ 1e-3 rad/s, far below anything eq. (33) resolves), at most this many truth integrations.
constexpr double passage_tolerance = 1e-11;
constexpr int passage_iterations = 8;

// x wrapped into [-pi, pi).
double wrap_pi(double x) noexcept
{
    return x - two_pi * std::floor((x + pi) / two_pi);
}

struct lane_state {
    state6 chief_N = state6::Zero(); //!< [m, m/s] chief inertial state
    state6 rel_N = state6::Zero();   //!< [m, m/s] deputy minus chief, N axes
};

// Truth integrations that start at an absolute time t0 > 0 from a given state. Without the Moon the force model
// does not depend on time and the caller's propagator serves; with it, a propagator whose Moon phase is advanced
// to t0 (kept while t0 repeats, as in the Newton refinement).
class segment_integrator {
  public:
    explicit segment_integrator(truth_propagator& base) : base_(base) {}

    // Integrate from state s at absolute time t0 to the local times tau (>= 0, since t0); result in r (one lane).
    void run(double t0, const lane_state& s, std::span<const double> tau, truth_batch_result& r)
    {
        std::array<double, 6> c0{}, r0{};
        for (std::size_t j = 0; j < 6; ++j) {
            c0[j] = s.chief_N[static_cast<Eigen::Index>(j)];
            r0[j] = s.rel_N[static_cast<Eigen::Index>(j)];
        }
        const soa_cview cv{c0, 1}, rv{r0, 1};
        if (!base_.forces().moon_circular || t0 == 0.0) {
            base_.propagate_inertial(cv, rv, tau, r);
            return;
        }
        if (!shifted_ || shifted_t0_ != t0) {
            force_model fm = base_.forces();
            fm.moon_params.phase += moon_rate(fm.moon_params, base_.constants_used().mu) * t0;
            shifted_ = std::make_unique<truth_propagator>(base_.constants_used(), fm, base_.options());
            shifted_t0_ = t0;
        }
        shifted_->propagate_inertial(cv, rv, tau, r);
    }

  private:
    truth_propagator& base_;
    std::unique_ptr<truth_propagator> shifted_;
    double shifted_t0_ = 0.0;
};

// Copy output q of a one-lane result into output k, lane `lane`, of `out`.
void copy_output(const truth_batch_result& seg, std::size_t q, truth_batch_result& out, std::size_t k, std::size_t lane)
{
    for (auto [src, dst] : {std::pair{&seg.rel_H, &out.rel_H}, std::pair{&seg.rel_w_H, &out.rel_w_H},
                            std::pair{&seg.chief_N, &out.chief_N}, std::pair{&seg.rel_N, &out.rel_N}})
        for (std::size_t j = 0; j < 6; ++j) (*dst)[6 * out.n * k + j * out.n + lane] = (*src)[6 * q + j];
    out.roll[out.n * k + lane] = seg.roll[q];
}

// The control grid of a lane: the study's grid t (R P_s + 1 points) refined to P = settings.points_per_rev points a
// revolution; point k is the study's own time where the grids coincide, k T / P elsewhere.
struct control_grid {
    std::span<const double> t; //!< [s] the study's output times
    double period_s = 0;       //!< [s] the chief's period T
    std::size_t P = 0;         //!< control grid points a revolution
    std::size_t ratio = 0;     //!< P / P_s
    std::size_t m = 0;         //!< control grid points
    std::size_t R = 0;         //!< complete revolutions
    double dt = 0;             //!< [s] T / P

    [[nodiscard]] double at(std::size_t k) const noexcept
    {
        return k % ratio == 0 ? t[k / ratio] : period_s * static_cast<double>(k) / static_cast<double>(P);
    }
};

// The control grid of the arguments of propagate_with_control, which it checks (std::invalid_argument).
control_grid checked_control_grid(const hou_control_settings& settings, std::span<const double> t, double period_s,
                                  std::uint64_t points_per_rev, const truth_batch_result& out, std::size_t lane)
{
    const std::size_t Ps = points_per_rev;         // study grid points per revolution
    const std::size_t P = settings.points_per_rev; // control grid points per revolution
    if (Ps == 0 || t.size() < 2 || (t.size() - 1) % Ps != 0)
        throw std::invalid_argument("propagate_with_control: the grid must hold R * points_per_rev + 1 points");
    if (P < 8 || P % Ps != 0)
        throw std::invalid_argument("propagate_with_control: settings.points_per_rev must be >= 8 and a multiple of "
                                    "the grid's points per revolution");
    control_grid g;
    g.t = t;
    g.period_s = period_s;
    g.P = P;
    g.ratio = P / Ps;
    g.m = (t.size() - 1) * g.ratio + 1;
    if (settings.every_revs < 3)
        throw std::invalid_argument("propagate_with_control: every_revs must be >= 3 (two complete revolutions "
                                    "between maneuvers for eq. (35))");
    if (out.m != t.size() || lane >= out.n)
        throw std::invalid_argument("propagate_with_control: `out` has the wrong shape");
    g.R = (g.m - 1) / P;
    g.dt = period_s / static_cast<double>(P);
    return g;
}

// The inertial chief and relative state of a chief's elements and a deputy's LVLH state (truth_initial_states).
lane_state initial_lane_state(const truth_propagator& prop, const elements& chief0, const state6& rel0_H)
{
    std::array<double, 6> el{}, rel{};
    set_lane_elements(soa_view{el, 1}, 0, chief0);
    set_lane6(soa_view{rel, 1}, 0, rel0_H);
    std::vector<double> c0, r0;
    truth_initial_states(prop.constants_used(), prop.forces(), soa_cview{el, 1}, soa_cview{rel, 1}, c0, r0);
    return {lane6(soa_cview{c0, 1}, 0), lane6(soa_cview{r0, 1}, 0)};
}

// The control point of a segment: the chief's passage through f_c (or the end of the grid), the last grid point at or
// before it and the state there.
struct control_point {
    double t = 0;         //!< [s] absolute time
    std::size_t k = 0;    //!< last grid point at or before t
    lane_state state;     //!< at t
    double chief_f = nan; //!< [rad] the chief's true anomaly reached there
};

// A drift estimate over complete revolution windows (eq. (35)).
struct window_drift {
    vec3 rates = vec3::Constant(nan); //!< [rad/s]
    int revolutions = 0;              //!< N of eq. (35)
    std::size_t first_window = 0;     //!< first revolution window of the estimate
};

// One lane under the loop of Hou sec. 4: segments of truth between maneuvers, each ending at the chief's passage
// through f_c after j K revolutions, where the drift estimated over the segment's complete revolutions sets the
// impulse of eq. (33). Each phase of a segment is a member function; the lane's running state is held here.
class controlled_lane {
  public:
    controlled_lane(truth_propagator& prop, const hou_control_settings& settings, const control_grid& grid,
                    truth_batch_result& out, std::size_t lane, control_record& rec)
        : c_(prop.constants_used()), settings_(settings), g_(grid), integ_(prop), out_(out), lane_(lane), rec_(rec),
          diffs_(grid.m, element_differences{nan, nan, nan}), t_stop_(grid.t.back())
    {
    }

    void run(lane_state s)
    {
        const std::size_t K = settings_.every_revs, P = g_.P, m = g_.m;
        for (std::size_t j = 1;; ++j) {
            const bool has_maneuver = j * K <= g_.R;
            const std::size_t k_target = has_maneuver ? j * K * P : m - 1; // grid point j K T
            // The passage through f_c follows j K T within one anomalistic period (T to O(J2)): search P + P/4
            // points, continuing past the end of the grid for a maneuver due at the end.
            const std::size_t k_hi = has_maneuver ? k_target + P + P / 4 + 1 : m - 1;
            if (!integrate_segment(s, k_hi)) break;
            const std::vector<elements> chief_el = record_element_differences();
            control_point cp{g_.t.back(), m - 1, {}, nan};
            if (has_maneuver) {
                const std::optional<control_point> found = find_passage(j, k_target, chief_el);
                if (!found) break;
                cp = *found;
            }
            const window_drift d = drift_until(cp.k);
            rec_.final_drift_rates = d.rates;
            rec_.final_revolutions = d.revolutions;
            if (!has_maneuver) break;
            rec_.maneuvers.push_back(maneuver_at(j, d, cp));
            if (cp.t >= g_.t.back()) break; // the maneuver due at the end: nothing left to integrate
            s = cp.state;
            t_s_ = cp.t;
            k_lo_ = cp.k + 1;
            prev_ = diffs_[cp.k];
        }
        finish();
    }

  private:
    // A truth failure at absolute time `at`: the lane's status, and NaN from grid point from_k on.
    void fail(truth_status st, double at, std::size_t from_k)
    {
        status_ = st;
        t_stop_ = at;
        out_.set_nan_from(lane_, (from_k + g_.ratio - 1) / g_.ratio);
        std::fill(diffs_.begin() + static_cast<std::ptrdiff_t>(std::min(from_k, g_.m)), diffs_.end(),
                  element_differences{nan, nan, nan});
    }

    // The truth from s at t_s_ over grid points k_lo_ .. k_hi (those past the grid's end spaced dt apart), its study
    // grid points copied to the lane; false when the truth stopped (a stop inside the grid recorded by fail).
    bool integrate_segment(const lane_state& s, std::size_t k_hi)
    {
        const std::size_t m = g_.m;
        ts_.clear();
        for (std::size_t k = k_lo_; k <= k_hi; ++k)
            ts_.push_back(k < m ? g_.at(k) : g_.t.back() + static_cast<double>(k - (m - 1)) * g_.dt);
        tau_.resize(ts_.size());
        for (std::size_t q = 0; q < ts_.size(); ++q) tau_[q] = std::max(0.0, ts_[q] - t_s_);
        integ_.run(t_s_, s, tau_, seg_);
        out_.stats += seg_.stats;
        n_grid_ = std::min(k_hi, m - 1) + 1 - k_lo_;
        for (std::size_t q = 0; q < n_grid_; ++q)
            if ((k_lo_ + q) % g_.ratio == 0) copy_output(seg_, q, out_, (k_lo_ + q) / g_.ratio, lane_);
        if (seg_.status[0] == truth_status::ok) return true;
        const double at = t_s_ + seg_.t_stop[0];
        if (at <= g_.t.back()) {
            std::size_t k_bad = k_lo_;
            while (k_bad < m && g_.at(k_bad) < at) ++k_bad;
            fail(seg_.status[0], at, k_bad);
        }
        return false; // (a failure past the end of the grid only loses the maneuver due there)
    }

    // The chief's elements at each output of the segment, and the element differences at its grid points.
    std::vector<elements> record_element_differences()
    {
        std::vector<elements> chief_el(ts_.size());
        for (std::size_t q = 0; q < ts_.size(); ++q) {
            const state6 ch = seg_.lane(seg_.chief_N, q, 0);
            chief_el[q] = elements_from_cartesian(ch, c_.mu);
            const elements dep = elements_from_cartesian(ch + seg_.lane(seg_.rel_N, q, 0), c_.mu);
            const element_differences d = element_difference(chief_el[q], dep, prev_);
            prev_ = d;
            if (q < n_grid_) diffs_[k_lo_ + q] = d;
        }
        return chief_el;
    }

    // The control point of maneuver j: the first output interval after grid point k_target over which the chief's f
    // passes f_c, then Kepler's prediction of the passage refined by Newton on the integrated f(t). Nothing when the
    // truth stopped on the way (recorded by fail).
    std::optional<control_point> find_passage(std::size_t j, std::size_t k_target,
                                              const std::vector<elements>& chief_el)
    {
        const double f_c = settings_.f_control;
        std::optional<std::size_t> bracket; // output index q of the interval's left end
        for (std::size_t q = std::max(k_target, k_lo_) - k_lo_ + 1; q < ts_.size(); ++q) {
            const double a = wrap_pi(chief_el[q - 1].f - f_c);
            const double b = wrap_pi(chief_el[q].f - f_c);
            if (a < 0.0 && b >= 0.0 && b - a < pi) {
                bracket = q - 1;
                break;
            }
        }
        if (!bracket)
            throw std::runtime_error("propagate_with_control: no passage of the chief through the control "
                                     "true anomaly within 1.25 revolutions after revolution " +
                                     std::to_string(j * settings_.every_revs));
        const std::size_t qb = *bracket;
        const lane_state sb{seg_.lane(seg_.chief_N, qb, 0), seg_.lane(seg_.rel_N, qb, 0)};
        const elements& eb = chief_el[qb];
        double dM = mean_from_true(f_c, eb.e) - mean_from_true(eb.f, eb.e);
        dM -= two_pi * std::floor(dM / two_pi);
        double dt = dM / mean_motion(eb.a, c_.mu);
        control_point cp;
        for (int it = 0; it < passage_iterations; ++it) {
            const double tt = std::max(0.0, dt);
            integ_.run(ts_[qb], sb, std::span<const double>(&tt, 1), step_);
            out_.stats += step_.stats;
            if (step_.status[0] != truth_status::ok) {
                const double at = ts_[qb] + step_.t_stop[0];
                if (at <= g_.t.back()) fail(step_.status[0], at, k_lo_ + qb + 1);
                return std::nullopt;
            }
            cp.state = {step_.lane(step_.chief_N, 0, 0), step_.lane(step_.rel_N, 0, 0)};
            cp.chief_f = elements_from_cartesian(cp.state.chief_N, c_.mu).f;
            const double err = wrap_pi(f_c - cp.chief_f);
            if (std::abs(err) < passage_tolerance) break;
            const vec3 r = cp.state.chief_N.head<3>();
            const double f_dot = r.cross(vec3(cp.state.chief_N.tail<3>())).norm() / r.squaredNorm();
            dt = tt + err / f_dot;
        }
        cp.t = ts_[qb] + std::max(0.0, dt);
        cp.k = std::min(k_lo_ + qb, g_.m - 1);
        while (cp.k + 1 < g_.m && g_.at(cp.k + 1) <= cp.t) ++cp.k;
        return cp;
    }

    // The drift estimate over the complete revolution windows inside [t_s_, min(t_c, end of grid)], k_c the last grid
    // point at or before t_c.
    window_drift drift_until(std::size_t k_c)
    {
        const std::size_t P = g_.P;
        window_drift d;
        d.first_window = (k_lo_ + P - 1) / P;
        const std::size_t w_end = k_c / P; // windows w < w_end end at or before grid point k_c
        if (w_end >= d.first_window + 2) {
            // up to the point closing the last window
            const std::size_t first = d.first_window * P, count = (w_end - d.first_window) * P + 1;
            local_t_.resize(count);
            for (std::size_t q = 0; q < count; ++q) local_t_[q] = static_cast<double>(q) * g_.dt;
            const hou_drift h = hou_drift_estimate(
                local_t_, std::span<const element_differences>(diffs_).subspan(first, count), g_.period_s);
            d.rates = h.rates;
            d.revolutions = h.revolutions - 1;
        }
        return d;
    }

    // Maneuver j at the control point from the drift estimate (eq. (33)); applied to cp.state when the settings say so.
    control_maneuver maneuver_at(std::size_t j, const window_drift& d, control_point& cp)
    {
        control_maneuver mv;
        mv.index = static_cast<int>(j - 1);
        mv.t = cp.t;
        mv.revolution = cp.t / g_.period_s;
        mv.chief_f = cp.chief_f;
        mv.drift_rates = d.rates;
        mv.revolutions = d.revolutions;
        mv.first_window = static_cast<int>(d.first_window);
        const hou_maneuver_result hm = hou_maneuver(c_, elements_from_cartesian(cp.state.chief_N, c_.mu), d.rates);
        mv.condition = hm.condition;
        if (!hm.solvable || !hm.dv_H.allFinite()) {
            mv.status = maneuver_status::singular;
            mv.dv_H = vec3::Constant(nan);
            mv.dv = nan;
            return mv;
        }
        mv.dv_H = hm.dv_H;
        mv.dv = hm.dv_H.norm();
        mv.status = settings_.apply ? maneuver_status::applied : maneuver_status::recorded_only;
        if (settings_.apply) {
            const mat3 dcm_HN = lvlh_from_chief(cp.state.chief_N).dcm_HN;
            cp.state.rel_N.tail<3>() += dcm_HN.transpose() * hm.dv_H;
            rec_.dv_total += mv.dv;
        }
        return mv;
    }

    // The eq. (34) averages of every revolution window, and the lane's status.
    void finish()
    {
        const std::size_t P = g_.P;
        for (std::size_t w = 0; w < g_.R; ++w) {
            vec3 sum = vec3::Zero();
            for (std::size_t k = w * P; k < (w + 1) * P; ++k)
                sum += vec3(diffs_[k].d_raan, diffs_[k].d_arglat, diffs_[k].d_mean_anomaly);
            rec_.revolution_averages[w] = sum / static_cast<double>(P);
        }
        rec_.status = status_;
        out_.status[lane_] = status_;
        out_.t_stop[lane_] = t_stop_;
    }

    const constants& c_;
    const hou_control_settings& settings_;
    const control_grid& g_;
    segment_integrator integ_;
    truth_batch_result& out_;
    std::size_t lane_;
    control_record& rec_;
    std::vector<element_differences> diffs_;  //!< at every control grid point (NaN where the truth failed)
    element_differences prev_{0.0, 0.0, 0.0}; //!< the last difference (element_difference unwraps against it)
    truth_batch_result seg_, step_;           //!< a segment's outputs; one Newton step's
    std::vector<double> ts_;                  //!< [s] absolute output times of a segment (grid points, then beyond)
    std::vector<double> tau_, local_t_;       //!< [s] ts_ from the segment's start; a drift window's local times
    double t_s_ = 0.0;                        //!< [s] absolute start of the segment
    std::size_t k_lo_ = 0;                    //!< first grid point of the segment
    std::size_t n_grid_ = 0;                  //!< outputs of the segment on the grid
    truth_status status_ = truth_status::ok;
    double t_stop_; //!< [s]
};

} // namespace

hou_control_settings study_control_settings(const study& st, double chief_f0) noexcept
{
    hou_control_settings s;
    s.every_revs = st.control.every_revs;
    s.apply = st.control.apply;
    s.f_control = st.control.f_given ? st.control.f_control : chief_f0;
    s.points_per_rev = st.control.points_per_orbit;
    return s;
}

void propagate_with_control_batch(const study& st, truth_propagator& prop, soa_cview chief0_el, soa_cview rel0_H,
                                  std::span<const double> t, std::span<const bool> keep, truth_batch_result& out,
                                  std::span<control_record> records)
{
    const std::size_t B = chief0_el.n;
    if (rel0_H.n != B || records.size() != B || keep.size() != B)
        throw std::invalid_argument("propagate_with_control_batch: inconsistent lane counts");
    out.resize(B, t.size());
    out.stats = {};
    for (std::size_t i = 0; i < B; ++i) {
        elements ch;
        ch.a = chief0_el.at(0, i);
        ch.e = chief0_el.at(1, i);
        ch.i = chief0_el.at(2, i);
        ch.raan = chief0_el.at(3, i);
        ch.argp = chief0_el.at(4, i);
        ch.f = chief0_el.at(5, i);
        const double period = two_pi / mean_motion(ch.a, st.consts.mu);
        propagate_with_control(prop, study_control_settings(st, ch.f), ch, lane6(rel0_H, i), t, period,
                               st.time.points_per_orbit, out, i, records[i]);
        if (!keep[i]) std::vector<vec3>().swap(records[i].revolution_averages);
    }
}

void propagate_with_control(truth_propagator& prop, const hou_control_settings& settings, const elements& chief0,
                            const state6& rel0_H, std::span<const double> t, double period_s,
                            std::uint64_t points_per_rev, truth_batch_result& out, std::size_t lane,
                            control_record& rec)
{
    const control_grid grid = checked_control_grid(settings, t, period_s, points_per_rev, out, lane);
    rec = control_record{};
    rec.revolution_averages.assign(grid.R, vec3::Constant(nan));
    out.t.assign(t.begin(), t.end());
    controlled_lane(prop, settings, grid, out, lane, rec).run(initial_lane_state(prop, chief0, rel0_H));
}

} // namespace relmc
