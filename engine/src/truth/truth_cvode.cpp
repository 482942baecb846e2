// The truth's CVODE back-end (truth_cvode.hpp): SUNDIALS setup, the lane-wise error norm and vector kernels installed
// in CVODE's N_Vector, the right-hand side, weights and root functions, and the integration of one system of lanes.
#include "truth/truth_cvode.hpp"

#include "relmc/engine/study/truth_forces.hpp"

#include "truth/truth_output.hpp"

#include "relmc/kernels/elements/lvlh.hpp"
#include "relmc/kernels/forces/ephemerides.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

// GCC 12 reports -Wmaybe-uninitialized inside avx512fintrin.h for _mm512_sqrt_pd (its _mm512_undefined_pd()
// pass-through operand), a known false positive, wherever Eigen's packet sqrt is inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace relmc {

namespace {

void check(int flag, const char* what)
{
    if (flag < 0)
        throw std::runtime_error(std::string("SUNDIALS setup failed in ") + what + " (flag " + std::to_string(flag) +
                                 ")");
}

// CVODE prints its error messages through this handler; faults are reported as truth_status instead.
void silent_handler(int, const char*, const char*, char*, void*) {}

// Lane-wise error norm: the maximum over lanes of each lane's WRMS norm over its 12 components, installed as the
// N_Vector's WRMS norm so that CVODE's error test, step-size and order selection and its nonlinear convergence test
// all require every lane to meet its own tolerance (the plain WRMS norm over 12 B components would let one lane's
// error be diluted by the B - 1 others).
sunrealtype lane_max_wrms_norm(N_Vector x, N_Vector w)
{
    const std::size_t len = static_cast<std::size_t>(N_VGetLength_Serial(x));
    const std::size_t n = len / nvar;
    const double* X = N_VGetArrayPointer_Serial(x);
    const double* W = N_VGetArrayPointer_Serial(w);
    thread_local std::vector<double> acc;
    acc.assign(n, 0.0);
    double* A = acc.data();
    for (std::size_t j = 0; j < nvar; ++j) {
        const double* xj = X + j * n;
        const double* wj = W + j * n;
        for (std::size_t i = 0; i < n; ++i) {
            const double p = xj[i] * wj[i];
            A[i] += p * p;
        }
    }
    double m = 0.0;
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, A[i]);
    return std::sqrt(m / static_cast<double>(nvar));
}

// The hot N_Vector kernels of CVODE's Adams method (Nordsieck prediction and correction, fixed-point iteration)
// re-implemented as plain loops compiled with this library's flags: the distribution's SUNDIALS build does not
// vectorize them, and with the vectorized right-hand side they took ~85% of the time in callgrind. Same semantics
// as the serial N_Vector (z may alias the inputs elementwise; LinearCombination's z may be X[0]).
double* data_of(N_Vector v) noexcept
{
    return N_VGetArrayPointer_Serial(v);
}
std::size_t length_of(N_Vector v) noexcept
{
    return static_cast<std::size_t>(N_VGetLength_Serial(v));
}

void fast_linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    const std::size_t n = length_of(x);
    const double* X = data_of(x);
    const double* Y = data_of(y);
    double* Z = data_of(z);
    for (std::size_t i = 0; i < n; ++i) Z[i] = a * X[i] + b * Y[i];
}
void fast_scale(sunrealtype c, N_Vector x, N_Vector z)
{
    const std::size_t n = length_of(x);
    const double* X = data_of(x);
    double* Z = data_of(z);
    for (std::size_t i = 0; i < n; ++i) Z[i] = c * X[i];
}
void fast_const(sunrealtype c, N_Vector z)
{
    const std::size_t n = length_of(z);
    double* Z = data_of(z);
    for (std::size_t i = 0; i < n; ++i) Z[i] = c;
}
int fast_scale_add_multi(int nvec, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z)
{
    const std::size_t n = length_of(x);
    const double* X = data_of(x);
    for (int k = 0; k < nvec; ++k) {
        const double* Yk = data_of(Y[k]);
        double* Zk = data_of(Z[k]);
        const double ak = a[k];
        for (std::size_t i = 0; i < n; ++i) Zk[i] = ak * X[i] + Yk[i];
    }
    return 0;
}
int fast_linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z)
{
    const std::size_t n = length_of(z);
    double* Z = data_of(z);
    const double* X0 = data_of(X[0]);
    const double c0 = c[0];
    for (std::size_t i = 0; i < n; ++i) Z[i] = c0 * X0[i];
    for (int k = 1; k < nvec; ++k) {
        const double* Xk = data_of(X[k]);
        const double ck = c[k];
        for (std::size_t i = 0; i < n; ++i) Z[i] += ck * Xk[i];
    }
    return 0;
}

// CVODE makes its work vectors by cloning y. The serial N_Vector's clone uses malloc (16-byte alignment); this one
// aligns the data to 64 bytes, a cache line and one AVX-512 register, so that the component blocks of the
// structure-of-arrays state start on cache lines and the loops above do no split loads. N_VDestroy_Serial frees
// the data with free(), which is valid for aligned_alloc memory.
N_Vector aligned_clone(N_Vector w)
{
    N_Vector v = N_VCloneEmpty_Serial(w);
    if (v == nullptr) return nullptr;
    const std::size_t n = length_of(w);
    const std::size_t bytes = ((n * sizeof(double) + 63) / 64) * 64;
    auto* data = static_cast<double*>(std::aligned_alloc(64, bytes == 0 ? 64 : bytes));
    if (data == nullptr) {
        N_VDestroy_Serial(v);
        return nullptr;
    }
    NV_OWN_DATA_S(v) = SUNTRUE;
    NV_DATA_S(v) = data;
    return v;
}

} // namespace

truth_propagator::impl::impl(const constants& c_, const force_model& fm_, const truth_options& o)
    : c(c_), fm(fm_), opt(o), cvode_tol(o.integrator == truth_integrator::cvode ? o.tol : o.cvode_tol), events(fm_)
{
    SUNContext raw = nullptr;
    check(SUNContext_Create(nullptr, &raw), "SUNContext_Create");
    ctx.reset(raw);
}

int truth_propagator::impl::rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud)
{
    auto* P = static_cast<impl*>(ud);
    const std::size_t n = P->nb;
    const double* Y = N_VGetArrayPointer(y);
    double* D = N_VGetArrayPointer(ydot);
    std::memcpy(D, Y + 3 * n, 3 * n * sizeof(double));         // r_C' = v_C
    std::memcpy(D + 6 * n, Y + 9 * n, 3 * n * sizeof(double)); // rho' = rho_dot
    batch_inputs in;
    if (depends_on_velocity(P->fm)) {
        in.v_C_N = {std::span<const double>(Y + 3 * n, 3 * n), n};
        in.rho_dot_N = {std::span<const double>(Y + 9 * n, 3 * n), n};
    }
    if (depends_on_spacecraft(P->fm)) in.spacecraft = {P->system_spacecraft, n};
    accelerations_batch(P->c, P->fm, t, {std::span<const double>(Y, 3 * n), n},
                        {std::span<const double>(Y + 6 * n, 3 * n), n}, {std::span<double>(D + 3 * n, 3 * n), n},
                        {std::span<double>(D + 9 * n, 3 * n), n}, in);
    if (P->any_frozen)
        for (std::size_t i = 0; i < n; ++i)
            if (P->frozen[i])
                for (std::size_t j = 0; j < nvar; ++j) D[j * n + i] = 0.0;
    return 0;
}

int truth_propagator::impl::ewt(N_Vector y, N_Vector w, void* ud)
{
    auto* P = static_cast<impl*>(ud);
    const std::size_t n = P->nb;
    const double* __restrict Y = N_VGetArrayPointer(y);
    double* __restrict W = N_VGetArrayPointer(w);
    const truth_tolerances& tol = P->cvode_tol;
    P->ewt_scratch.resize(4 * n);
    double* __restrict S = P->ewt_scratch.data();
    // Plain loops: every lane takes the same operations whatever the buffers' alignment.
    for (std::size_t v = 0; v < 4; ++v) {
        const double* x = Y + 3 * v * n;
        for (std::size_t i = 0; i < n; ++i)
            S[v * n + i] = std::sqrt(x[i] * x[i] + x[n + i] * x[n + i] + x[2 * n + i] * x[2 * n + i]);
    }
    // Four weights per lane (chief position, chief velocity, relative position, relative velocity), each in its
    // own row of the scratch, then copied to the lane's three components: loops the compiler vectorizes.
    P->ewt_weights.resize(4 * n);
    double* __restrict V = P->ewt_weights.data();
    for (std::size_t i = 0; i < n; ++i) {
        const double rc = S[i], vc = S[n + i], rh = S[2 * n + i], vh = S[3 * n + i];
        const double f = P->lane_contact[i], rtol_c = P->lane_rtol_c[i] / f, rtol = P->lane_rtol[i] / f;
        V[i] = 1.0 / (rtol_c * rc + tol.atol_pos);
        V[n + i] = 1.0 / (rtol_c * vc + tol.atol_vel);
        V[2 * n + i] = 1.0 / (rtol * rh + tol.atol_pos);
        V[3 * n + i] = 1.0 / (rtol * (vh + vc / rc * rh) + tol.atol_vel);
    }
    for (std::size_t v = 0; v < 4; ++v)
        for (std::size_t j = 0; j < 3; ++j) std::copy(V + v * n, V + (v + 1) * n, W + (3 * v + j) * n);
    return 0;
}

int truth_propagator::impl::roots(sunrealtype t, N_Vector y, sunrealtype* g, void* ud)
{
    auto* P = static_cast<impl*>(ud);
    const std::size_t n = P->nb;
    const double* Y = N_VGetArrayPointer(y);
    if (P->opt.detect_impact) {
        const double r_stop = stop_radius(P->c.r_e, P->fm), ire2 = 1.0 / (r_stop * r_stop);
        for (std::size_t i = 0; i < n; ++i) {
            double rc2 = 0.0, rd2 = 0.0;
            for (std::size_t j = 0; j < 3; ++j) {
                const double a = Y[j * n + i], b = Y[(j + 6) * n + i];
                rc2 += a * a;
                rd2 += (a + b) * (a + b);
            }
            g[i] = P->frozen[i] ? 1.0 : std::min(rc2, rd2) * ire2 - 1.0;
        }
    }
    if (P->events.count() > 0) {
        const vec3 r_sun = P->fm.ephemeris->sun(t);
        double* ge = g + P->n_impact_roots(n);
        for (std::size_t i = 0; i < n; ++i) {
            double gi[max_shadow_events];
            const vec3 r_C(Y[i], Y[n + i], Y[2 * n + i]), rho(Y[6 * n + i], Y[7 * n + i], Y[8 * n + i]);
            P->events.values(r_C, rho, r_sun, gi);
            for (std::size_t k = 0; k < P->events.count(); ++k)
                ge[k * n + i] = P->frozen[i] || P->crossing ? 1.0 : gi[k];
            // Where CVODE's steps end (it calls this after each): the lane's tolerances for the next step.
            const double f = contact_tolerance_factor(truth_integrator::cvode);
            P->lane_contact[i] =
                P->events.near_contact(gi) ? floored_tolerance_factor(f, P->lane_rtol[i], P->lane_rtol_c[i]) : 1.0;
        }
    }
    return 0;
}

truth_propagator::impl::solver& truth_propagator::impl::get_solver(std::size_t n)
{
    for (std::size_t k = 0; k < cache.size(); ++k)
        if (cache[k]->n == n) {
            std::rotate(cache.begin() + static_cast<long>(k), cache.begin() + static_cast<long>(k) + 1, cache.end());
            return *cache.back();
        }
    constexpr std::size_t max_cached = 3;
    if (cache.size() >= max_cached) cache.erase(cache.begin());
    auto s = std::make_unique<solver>();
    s->n = n;
    {
        // y itself through the aligned clone of an empty template of the right length.
        nvector_ptr tmpl(N_VNewEmpty_Serial(static_cast<sunindextype>(nvar * n), ctx.get()));
        if (!tmpl) throw std::runtime_error("N_VNewEmpty_Serial failed");
        s->y.reset(aligned_clone(tmpl.get()));
    }
    if (!s->y) throw std::runtime_error("N_VNew_Serial failed");
    N_VConst(0.0, s->y.get());
    check(N_VEnableFusedOps_Serial(s->y.get(), SUNTRUE), "N_VEnableFusedOps_Serial");
    // The fused WRMS-norm array op would bypass the lane-wise norm: off, so CVODE calls nvwrmsnorm per vector.
    check(N_VEnableWrmsNormVectorArray_Serial(s->y.get(), SUNFALSE), "N_VEnableWrmsNormVectorArray_Serial");
    check(N_VEnableWrmsNormMaskVectorArray_Serial(s->y.get(), SUNFALSE), "N_VEnableWrmsNormMaskVectorArray");
    // Clones made by CVODE copy this operations table.
    s->y->ops->nvwrmsnorm = &lane_max_wrms_norm;
    s->y->ops->nvlinearsum = &fast_linear_sum;
    s->y->ops->nvscale = &fast_scale;
    s->y->ops->nvconst = &fast_const;
    s->y->ops->nvclone = &aligned_clone;
    s->y->ops->nvscaleaddmulti = &fast_scale_add_multi;
    s->y->ops->nvlinearcombination = &fast_linear_combination;
    s->mem.reset(CVodeCreate(CV_ADAMS, ctx.get()));
    if (!s->mem) throw std::runtime_error("CVodeCreate failed");
    void* m = s->mem.get();
    // CVodeInit evaluates nothing; the state is set by CVodeReInit before every integration.
    check(CVodeInit(m, &impl::rhs, 0.0, s->y.get()), "CVodeInit");
    check(CVodeSetUserData(m, this), "CVodeSetUserData");
    check(CVodeWFtolerances(m, &impl::ewt), "CVodeWFtolerances");
    s->nls.reset(SUNNonlinSol_FixedPoint(s->y.get(), 0, ctx.get()));
    if (!s->nls) throw std::runtime_error("SUNNonlinSol_FixedPoint failed");
    check(CVodeSetNonlinearSolver(m, s->nls.get()), "CVodeSetNonlinearSolver");
    check(CVodeSetMaxOrd(m, std::clamp(opt.max_order, 1, 12)), "CVodeSetMaxOrd");
    check(CVodeSetMaxNumSteps(m, opt.max_steps), "CVodeSetMaxNumSteps");
    check(CVodeSetErrHandlerFn(m, &silent_handler, nullptr), "CVodeSetErrHandlerFn");
    check(CVodeSetMaxHnilWarns(m, -1), "CVodeSetMaxHnilWarns");
    if (n_roots(n) > 0) {
        // Impacts: decreasing crossings only; shadow contacts: both ways (entry and exit).
        check(CVodeRootInit(m, static_cast<int>(n_roots(n)), &impl::roots), "CVodeRootInit");
        std::vector<int> dir(n_roots(n), 0);
        std::fill(dir.begin(), dir.begin() + static_cast<long>(n_impact_roots(n)), -1);
        check(CVodeSetRootDirection(m, dir.data()), "CVodeSetRootDirection");
        check(CVodeSetNoInactiveRootWarn(m), "CVodeSetNoInactiveRootWarn");
        s->rootsfound.resize(n_roots(n));
    }
    if (events.count() > 0) s->y_step_start.reset(N_VClone(s->y.get()));
    cache.push_back(std::move(s));
    return *cache.back();
}

void truth_propagator::impl::write_output(const double* Y, std::span<const std::size_t> lanes, double tk, std::size_t k,
                                          truth_batch_result& out) const
{
    const std::size_t n = nb;
    truth_output_writer writer(c, fm, out, call_spacecraft);
    for (std::size_t i = 0; i < n; ++i) {
        state6 rvC, rel;
        for (std::size_t j = 0; j < 6; ++j) {
            rvC[static_cast<Eigen::Index>(j)] = Y[j * n + i];
            rel[static_cast<Eigen::Index>(j)] = Y[(j + 6) * n + i];
        }
        writer.add(tk, rvC, rel, k, lanes[i]);
    }
    writer.flush();
}

truth_propagator::impl::solver& truth_propagator::impl::load_system(std::span<const std::size_t> lanes,
                                                                    const std::vector<double>& y0,
                                                                    std::span<const double> t, truth_batch_result& out)
{
    const std::size_t n = lanes.size(), N = out.n;
    solver& s = get_solver(n);
    nb = n;
    frozen.assign(n, 0);
    any_frozen = false;
    double* Y = N_VGetArrayPointer(s.y.get());
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < nvar; ++j) Y[j * n + i] = y0[j * N + lanes[i]];
    system_spacecraft.assign(call_spacecraft.empty() ? 0 : spacecraft_rows * n, 0.0);
    if (!call_spacecraft.empty())
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t r = 0; r < spacecraft_rows; ++r)
                system_spacecraft[r * n + i] = call_spacecraft[r * N + lanes[i]];
    lane_rtol.resize(n);
    lane_rtol_c.resize(n);
    lane_contact.assign(n, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
        state6 rvC;
        for (std::size_t j = 0; j < 6; ++j) rvC[static_cast<Eigen::Index>(j)] = Y[j * n + i];
        const lane_tolerances lt = lane_tolerances_for(cvode_tol, rvC, t.back(), c.mu);
        lane_rtol[i] = lt.rtol;
        lane_rtol_c[i] = lt.rtol_chief;
    }
    // A lane that starts below the surface is an impact at t = 0.
    if (opt.detect_impact) {
        std::vector<double> g(n_roots(n));
        roots(0.0, s.y.get(), g.data(), this);
        for (std::size_t i = 0; i < n; ++i)
            if (g[i] < 0.0) {
                frozen[i] = 1;
                any_frozen = true;
                out.status[lanes[i]] = truth_status::impact;
                out.t_stop[lanes[i]] = 0.0;
            }
    }
    return s;
}

// A shadow contact (shadow_events.hpp) is passed as the Runge-Kutta-Nystrom methods pass it: CVODE finds it as a root
// of the step that crossed it; that step is undone (the state at its start is the Nordsieck polynomial's value there,
// exact for Adams methods: Hindmarsh et al., ACM TOMS 31, 2005, sec. 2.1, and CVODE's l polynomial with
// Lambda(-1) = 0), and the integration restarts there with a stop time contact_margin / 2 before the contact (phase
// land), restarts and steps across to contact_margin / 2 after it (phase cross), and restarts again: no step and no
// Adams history reaches across the contact.
struct truth_propagator::impl::pass {
    // How the steps towards an output time ended.
    enum class end : unsigned char {
        reached, //!< the state is at the output time
        undone,  //!< a step across a shadow contact was undone: the outputs from k on are redone
        failed,  //!< CVODE failed at t_failed
    };

    impl& in;
    solver& s;
    std::span<const std::size_t> lanes;
    std::span<const double> t;
    truth_batch_result& out;
    void* m = s.mem.get();
    double t_end = t.back();
    double tcur = 0.0;     //!< [s] the state's time
    double t_reinit = 0.0; //!< [s] the last (re)initialization
    bool started = false;
    long steps_before = 0, rhs_before = 0, fails_before = 0; //!< CVODE's counters at the last collect
    event_phase phase = event_phase::none;
    double t_contact = 0.0; //!< [s] the contact being passed
    double t_failed = 0.0;  //!< [s] where CVODE failed

    // CVODE's counters since the last collect, into out.stats.
    void collect()
    {
        long ns = 0, nf = 0, ne = 0;
        CVodeGetNumSteps(m, &ns);
        CVodeGetNumRhsEvals(m, &nf);
        CVodeGetNumErrTestFails(m, &ne);
        out.stats.steps += ns - steps_before;
        out.stats.lane_steps += (ns - steps_before) * static_cast<long>(lanes.size());
        out.stats.rhs_evals += nf - rhs_before;
        out.stats.err_fails += ne - fails_before;
        steps_before = ns;
        rhs_before = nf;
        fails_before = ne;
    }

    void restart(double t0, double t_stop)
    {
        t_reinit = t0;
        if (started) collect(); // CVodeReInit zeroes CVODE's counters (a cached instance's are the last run's)
        started = true;
        check(CVodeReInit(m, t0, s.y.get()), "CVodeReInit");
        steps_before = rhs_before = fails_before = 0;
        if (t_stop > t0) check(CVodeSetStopTime(m, t_stop), "CVodeSetStopTime");
        in.crossing = phase == event_phase::cross; // from this restart to the next (every phase change restarts)
    }

    // CVODE cannot start a step for a vanishing interval: an output within rounding of the current time (t = 0,
    // repeated times, an impact just before tk) is the current state.
    [[nodiscard]] bool ahead_of_state(double tk) const noexcept
    {
        constexpr double eps = std::numeric_limits<double>::epsilon();
        return tk - tcur > 4.0 * eps * std::max(std::abs(tk), std::abs(tcur));
    }

    // The lanes whose impact root was found at tret frozen and flagged; whether there was one.
    bool freeze_impacts(double tret)
    {
        bool impact = false;
        for (std::size_t i = 0; i < in.n_impact_roots(lanes.size()); ++i)
            if (s.rootsfound[i] != 0 && !in.frozen[i]) {
                in.frozen[i] = 1;
                in.any_frozen = true;
                impact = true;
                out.status[lanes[i]] = truth_status::impact;
                out.t_stop[lanes[i]] = tret;
            }
        return impact;
    }

    // Undo the step that crossed the contact found at tret: back to its start, then land before the contact, or
    // across it at once if the step started within its window; k back to the first output after the start.
    void undo_contact_step(double tret, std::size_t& k)
    {
        sunrealtype tn = 0.0, h_last = 0.0;
        check(CVodeGetCurrentTime(m, &tn), "CVodeGetCurrentTime");
        check(CVodeGetLastStep(m, &h_last), "CVodeGetLastStep");
        const double t_start = std::max(tn - h_last, t_reinit);
        check(CVodeGetDky(m, t_start, 0, s.y_step_start.get()), "CVodeGetDky");
        N_VScale(1.0, s.y_step_start.get(), s.y.get());
        t_contact = tret;
        tcur = t_start;
        const double t_land = t_contact - 0.5 * contact_margin(t_contact);
        phase = t_land > tcur ? event_phase::land : event_phase::cross;
        restart(tcur,
                std::min(phase == event_phase::land ? t_land : t_contact + 0.5 * contact_margin(t_contact), t_end));
        out.stats.restarts += 1;
        while (k > 0 && t[k - 1] > tcur) --k;
    }

    // CVODE's steps from the state to output time k.
    end advance_to(std::size_t& k)
    {
        const double tk = t[k];
        while (ahead_of_state(tk)) {
            sunrealtype tret = tcur;
            const int flag = CVode(m, tk, s.y.get(), &tret, CV_NORMAL);
            if (flag == CV_ROOT_RETURN) {
                check(CVodeGetRootInfo(m, s.rootsfound.data()), "CVodeGetRootInfo");
                const bool impact = freeze_impacts(tret);
                collect();
                if (!impact && phase == event_phase::cross) continue; // the contact being crossed
                if (!impact) {
                    undo_contact_step(tret, k);
                    return end::undone;
                }
                tcur = tret;
                phase = event_phase::none;
                restart(tcur, t_end);
                out.stats.restarts += 1;
                continue;
            }
            if (flag == CV_TSTOP_RETURN && phase != event_phase::none && tret < t_end) { // a phase's end
                tcur = tret;
                const bool landed = phase == event_phase::land;
                phase = landed ? event_phase::cross : event_phase::none;
                restart(tcur, landed ? std::min(t_contact + 0.5 * contact_margin(t_contact), t_end) : t_end);
                out.stats.restarts += 1;
                if (ahead_of_state(tk)) continue;
                return end::reached;
            }
            if (flag < 0) {
                t_failed = tret;
                return end::failed;
            }
            tcur = tret; // CV_SUCCESS: tret == tk; CV_TSTOP_RETURN: tret == t_end == tk
            return end::reached;
        }
        return end::reached;
    }
};

void truth_propagator::impl::run(std::span<const std::size_t> lanes, const std::vector<double>& y0,
                                 std::span<const double> t, truth_batch_result& out)
{
    const std::size_t n = lanes.size();
    if (n == 0) return;
    solver& s = load_system(lanes, y0, t, out);
    const double* Y = N_VGetArrayPointer(s.y.get());
    pass p{*this, s, lanes, t, out};
    p.restart(0.0, p.t_end);
    out.stats.systems += 1;
    for (std::size_t k = 0; k < t.size();) {
        const pass::end e = p.advance_to(k);
        if (e == pass::end::undone) continue;
        if (e == pass::end::failed) {
            p.collect();
            if (n > 1) {
                // Which lane failed is unknown: every lane gets its own run.
                const std::vector<std::size_t> all(lanes.begin(), lanes.end());
                for (std::size_t g : all) {
                    out.status[g] = truth_status::ok;
                    run(std::span<const std::size_t>(&g, 1), y0, t, out);
                }
                return;
            }
            const std::size_t g = lanes[0];
            if (out.status[g] == truth_status::ok) {
                out.status[g] = truth_status::solver_failure;
                out.t_stop[g] = p.t_failed;
            }
            out.set_nan_from(g, k);
            return;
        }
        write_output(Y, lanes, t[k], k, out);
        ++k;
    }
    p.collect();
    for (std::size_t i = 0; i < n; ++i)
        if (out.status[lanes[i]] == truth_status::ok) out.t_stop[lanes[i]] = p.t_end;
}

} // namespace relmc
