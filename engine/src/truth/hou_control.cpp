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
    const constants& c = prop.constants_used();
    const std::size_t Ps = points_per_rev;         // study grid points per revolution
    const std::size_t P = settings.points_per_rev; // control grid points per revolution
    if (Ps == 0 || t.size() < 2 || (t.size() - 1) % Ps != 0)
        throw std::invalid_argument("propagate_with_control: the grid must hold R * points_per_rev + 1 points");
    if (P < 8 || P % Ps != 0)
        throw std::invalid_argument("propagate_with_control: settings.points_per_rev must be >= 8 and a multiple of "
                                    "the grid's points per revolution");
    const std::size_t ratio = P / Ps;
    const std::size_t m = (t.size() - 1) * ratio + 1; // control grid points
    if (settings.every_revs < 3)
        throw std::invalid_argument("propagate_with_control: every_revs must be >= 3 (two complete revolutions "
                                    "between maneuvers for eq. (35))");
    if (out.m != t.size() || lane >= out.n)
        throw std::invalid_argument("propagate_with_control: `out` has the wrong shape");
    const std::size_t R = (m - 1) / P;
    // Control grid point k: the study's own time where the grids coincide, k T / P elsewhere.
    auto tg = [&](std::size_t k) {
        return k % ratio == 0 ? t[k / ratio] : period_s * static_cast<double>(k) / static_cast<double>(P);
    };
    const std::size_t K = settings.every_revs;
    const double f_c = settings.f_control;

    rec = control_record{};
    rec.revolution_averages.assign(R, vec3::Constant(nan));
    out.t.assign(t.begin(), t.end());

    lane_state s;
    {
        std::array<double, 6> el{}, rel{};
        set_lane_elements(soa_view{el, 1}, 0, chief0);
        set_lane6(soa_view{rel, 1}, 0, rel0_H);
        std::vector<double> c0, r0;
        truth_initial_states(c, prop.forces(), soa_cview{el, 1}, soa_cview{rel, 1}, c0, r0);
        s.chief_N = lane6(soa_cview{c0, 1}, 0);
        s.rel_N = lane6(soa_cview{r0, 1}, 0);
    }

    std::vector<element_differences> diffs(m, element_differences{nan, nan, nan});
    element_differences prev{0.0, 0.0, 0.0};
    segment_integrator integ(prop);
    truth_batch_result seg, step;
    std::vector<double> tau;
    std::vector<double> local_t;
    double t_s = 0.0;     // absolute start of the segment
    std::size_t k_lo = 0; // first grid point of the segment
    truth_status status = truth_status::ok;
    double t_stop = t.back();

    auto fail = [&](truth_status st, double at, std::size_t from_k) {
        status = st;
        t_stop = at;
        out.set_nan_from(lane, (from_k + ratio - 1) / ratio);
        std::fill(diffs.begin() + static_cast<std::ptrdiff_t>(std::min(from_k, m)), diffs.end(),
                  element_differences{nan, nan, nan});
    };

    const double dt_grid = period_s / static_cast<double>(P);
    std::vector<double> ts; // absolute output times of a segment: grid points, then (past the end) extra points
    for (std::size_t j = 1;; ++j) {
        const bool has_maneuver = j * K <= R;
        const std::size_t k_target = has_maneuver ? j * K * P : m - 1; // grid point j K T
        // The passage through f_c follows j K T within one anomalistic period (T to O(J2)): search P + P/4 points,
        // continuing past the end of the grid for a maneuver due at the end.
        const std::size_t k_hi = has_maneuver ? k_target + P + P / 4 + 1 : m - 1;
        ts.clear();
        for (std::size_t k = k_lo; k <= k_hi; ++k)
            ts.push_back(k < m ? tg(k) : t.back() + static_cast<double>(k - (m - 1)) * dt_grid);
        tau.resize(ts.size());
        for (std::size_t q = 0; q < ts.size(); ++q) tau[q] = std::max(0.0, ts[q] - t_s);
        integ.run(t_s, s, tau, seg);
        out.stats += seg.stats;
        const std::size_t n_grid = std::min(k_hi, m - 1) + 1 - k_lo; // segment outputs on the grid
        for (std::size_t q = 0; q < n_grid; ++q)
            if ((k_lo + q) % ratio == 0) copy_output(seg, q, out, (k_lo + q) / ratio, lane);
        if (seg.status[0] != truth_status::ok) {
            const double at = t_s + seg.t_stop[0];
            if (at <= t.back()) {
                std::size_t k_bad = k_lo;
                while (k_bad < m && tg(k_bad) < at) ++k_bad;
                fail(seg.status[0], at, k_bad);
            }
            break; // (a failure past the end of the grid only loses the maneuver due there)
        }
        std::vector<elements> chief_el(ts.size());
        for (std::size_t q = 0; q < ts.size(); ++q) {
            const state6 ch = seg.lane(seg.chief_N, q, 0);
            chief_el[q] = elements_from_cartesian(ch, c.mu);
            const elements dep = elements_from_cartesian(ch + seg.lane(seg.rel_N, q, 0), c.mu);
            const element_differences d = element_difference(chief_el[q], dep, prev);
            prev = d;
            if (q < n_grid) diffs[k_lo + q] = d;
        }

        // Control point: the first output interval after j K T over which the chief's f passes f_c.
        double t_c = t.back();
        std::size_t k_c = m - 1; // last grid point at or before t_c
        lane_state s_c;
        double f_at_c = nan;
        if (has_maneuver) {
            std::optional<std::size_t> bracket; // output index q of the interval's left end
            for (std::size_t q = std::max(k_target, k_lo) - k_lo + 1; q < ts.size(); ++q) {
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
                                         std::to_string(j * K));
            const std::size_t qb = *bracket;
            const lane_state sb{seg.lane(seg.chief_N, qb, 0), seg.lane(seg.rel_N, qb, 0)};
            const elements& eb = chief_el[qb];
            // Kepler's prediction of the passage, then Newton on the integrated f(t).
            double dM = mean_from_true(f_c, eb.e) - mean_from_true(eb.f, eb.e);
            dM -= two_pi * std::floor(dM / two_pi);
            double dt = dM / mean_motion(eb.a, c.mu);
            bool ok = true;
            for (int it = 0; it < passage_iterations; ++it) {
                const double tt = std::max(0.0, dt);
                integ.run(ts[qb], sb, std::span<const double>(&tt, 1), step);
                out.stats += step.stats;
                if (step.status[0] != truth_status::ok) {
                    const double at = ts[qb] + step.t_stop[0];
                    if (at <= t.back()) fail(step.status[0], at, k_lo + qb + 1);
                    ok = false;
                    break;
                }
                s_c = {step.lane(step.chief_N, 0, 0), step.lane(step.rel_N, 0, 0)};
                f_at_c = elements_from_cartesian(s_c.chief_N, c.mu).f;
                const double err = wrap_pi(f_c - f_at_c);
                if (std::abs(err) < passage_tolerance) break;
                const vec3 r = s_c.chief_N.head<3>();
                const double f_dot = r.cross(vec3(s_c.chief_N.tail<3>())).norm() / r.squaredNorm();
                dt = tt + err / f_dot;
            }
            if (!ok) break;
            t_c = ts[qb] + std::max(0.0, dt);
            k_c = std::min(k_lo + qb, m - 1);
            while (k_c + 1 < m && tg(k_c + 1) <= t_c) ++k_c;
        }

        // Drift estimate over the complete revolution windows inside [t_s, min(t_c, end of grid)].
        const std::size_t w0 = (k_lo + P - 1) / P;
        const std::size_t w_end = k_c / P; // windows w < w_end end at or before grid point k_c
        vec3 rates = vec3::Constant(nan);
        int revolutions = 0;
        if (w_end >= w0 + 2) {
            const std::size_t first = w0 * P, count = (w_end - w0) * P + 1; // up to the point closing the last window
            local_t.resize(count);
            for (std::size_t q = 0; q < count; ++q) local_t[q] = static_cast<double>(q) * dt_grid;
            const hou_drift d = hou_drift_estimate(
                local_t, std::span<const element_differences>(diffs).subspan(first, count), period_s);
            rates = d.rates;
            revolutions = d.revolutions - 1;
        }
        rec.final_drift_rates = rates;
        rec.final_revolutions = revolutions;
        if (!has_maneuver) break;

        control_maneuver mv;
        mv.index = static_cast<int>(j - 1);
        mv.t = t_c;
        mv.revolution = t_c / period_s;
        mv.chief_f = f_at_c;
        mv.drift_rates = rates;
        mv.revolutions = revolutions;
        mv.first_window = static_cast<int>(w0);
        const hou_maneuver_result hm = hou_maneuver(c, elements_from_cartesian(s_c.chief_N, c.mu), rates);
        mv.condition = hm.condition;
        if (!hm.solvable || !hm.dv_H.allFinite()) {
            mv.status = maneuver_status::singular;
            mv.dv_H = vec3::Constant(nan);
            mv.dv = nan;
        } else {
            mv.dv_H = hm.dv_H;
            mv.dv = hm.dv_H.norm();
            mv.status = settings.apply ? maneuver_status::applied : maneuver_status::recorded_only;
            if (settings.apply) {
                const mat3 dcm_HN = lvlh_from_chief(s_c.chief_N).dcm_HN;
                s_c.rel_N.tail<3>() += dcm_HN.transpose() * hm.dv_H;
                rec.dv_total += mv.dv;
            }
        }
        rec.maneuvers.push_back(mv);
        if (t_c >= t.back()) break; // the maneuver due at the end: nothing left to integrate
        s = s_c;
        t_s = t_c;
        k_lo = k_c + 1;
        prev = diffs[k_c];
    }

    for (std::size_t w = 0; w < R; ++w) {
        vec3 sum = vec3::Zero();
        for (std::size_t k = w * P; k < (w + 1) * P; ++k)
            sum += vec3(diffs[k].d_raan, diffs[k].d_arglat, diffs[k].d_mean_anomaly);
        rec.revolution_averages[w] = sum / static_cast<double>(P);
    }
    rec.status = status;
    out.status[lane] = status;
    out.t_stop[lane] = t_stop;
}

} // namespace relmc
