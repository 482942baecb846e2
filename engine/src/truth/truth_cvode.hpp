// The truth's CVODE back-end (truth.hpp truth_propagator): the problem data CVODE's callbacks see, the solver
// instances cached per system size, and the integration of a set of lanes as one system with its impacts and shadow
// contacts. Private to engine/src/truth: truth.cpp dispatches to it, truth_cvode.cpp implements it.
#pragma once

#include "relmc/engine/truth/truth.hpp"

#include "truth/shadow_events.hpp"
#include "truth/truth_lanes.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <memory>
#include <span>
#include <type_traits>
#include <vector>

namespace relmc {

// ---- RAII wrappers of the SUNDIALS C handles ------------------------------------------------------------------

struct context_deleter {
    void operator()(SUNContext c) const noexcept { SUNContext_Free(&c); }
};
struct nvector_deleter {
    void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct cvode_deleter {
    void operator()(void* m) const noexcept { CVodeFree(&m); }
};
struct nls_deleter {
    void operator()(SUNNonlinearSolver s) const noexcept { SUNNonlinSolFree(s); }
};
using context_ptr = std::unique_ptr<std::remove_pointer_t<SUNContext>, context_deleter>;
using nvector_ptr = std::unique_ptr<std::remove_pointer_t<N_Vector>, nvector_deleter>;
using cvode_ptr = std::unique_ptr<void, cvode_deleter>;
using nls_ptr = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, nls_deleter>;

// Problem data seen by the CVODE callbacks (user_data), and the solver instances.
struct truth_propagator::impl {
    constants c;
    force_model fm;
    truth_options opt;
    truth_tolerances
        cvode_tol; // the active integrator's tolerances, or the fallback's under a Runge-Kutta-Nystrom method
    context_ptr ctx;
    shadow_events events; // the srp shadow's contacts, root functions after the impact ones

    // Current system.
    std::size_t nb = 0;                // lanes in the system being integrated
    std::vector<unsigned char> frozen; // per lane: derivatives are zero (impacted)
    bool any_frozen = false;
    // The steps across a shadow contact (the pass's cross phase) run with the shadow roots held constant: CVODE
    // would find the contact being crossed again, and when that contact lies within the first steps after a
    // restart it refused the next call (CV_ILL_INPUT, a root "at and very near" t: the bm_truth_forces cloud's lane
    // 17 under srp, a contact 0.82 s after the start). Any root found there was passed over already.
    bool crossing = false;

    struct solver {
        std::size_t n = 0;
        nvector_ptr y;
        cvode_ptr mem;
        nls_ptr nls;
        std::vector<int> rootsfound;
        nvector_ptr y_step_start; // the state at the start of the step that crossed a shadow contact
    };
    std::vector<std::unique_ptr<solver>> cache; // most recently used last
    std::vector<double> ewt_scratch;            // per-lane norms in the weight function
    std::vector<double> ewt_weights;            // per-lane weights in the weight function
    std::vector<double> lane_rtol, lane_rtol_c; // per-lane tolerances of the current system (lane_tolerances_for)
    std::vector<double> lane_contact;           // per lane: contact_tolerance_factor near a shadow contact, else 1
    std::vector<double> call_spacecraft;        // the call's lanes' coefficients, spacecraft_rows x N (or empty)
    std::vector<double> system_spacecraft;      // the current system's, spacecraft_rows x nb (or empty)

    impl(const constants& c_, const force_model& fm_, const truth_options& o);

    // ---- callbacks -----------------------------------------------------------------------------------------

    static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud);

    static int ewt(N_Vector y, N_Vector w, void* ud);

    // Root functions: lane i's impact function at g[i] (with impact detection; n_impact_roots() of them), then its
    // shadow event function k (shadow_events.hpp) at g[n_impact_roots() + k n + i]. A frozen lane's are constant, and
    // so are the shadow functions while crossing.
    [[nodiscard]] std::size_t n_impact_roots(std::size_t n) const noexcept { return opt.detect_impact ? n : 0; }
    [[nodiscard]] std::size_t n_roots(std::size_t n) const noexcept { return n_impact_roots(n) + events.count() * n; }
    static int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* ud);

    // ---- solver instances ----------------------------------------------------------------------------------

    solver& get_solver(std::size_t n);

    // ---- integration ---------------------------------------------------------------------------------------

    // Write output k for the lanes of the current system (state Y, 12 x nb) into out.
    void write_output(const double* Y, std::span<const std::size_t> lanes, double tk, std::size_t k,
                      truth_batch_result& out) const;

    // Load the lanes `lanes` of the call (initial states y0: 12 x N SoA over all N lanes of out) as the current system
    // into the solver of its size: its state, spacecraft coefficients and per-lane tolerances (to t.back()); a lane
    // that starts below the surface is flagged an impact at t = 0 and frozen.
    solver& load_system(std::span<const std::size_t> lanes, const std::vector<double>& y0, std::span<const double> t,
                        truth_batch_result& out);

    // Integrate the lanes `lanes` of the call (initial states y0: 12 x N SoA over all N lanes of out) as one system.
    // If CVODE fails, each lane of a system of several is run again alone; a lane that fails alone is flagged
    // solver_failure, its outputs NaN from the failed one on.
    void run(std::span<const std::size_t> lanes, const std::vector<double>& y0, std::span<const double> t,
             truth_batch_result& out);

    // One pass of CVODE over the output times of the current system (run): its counters, restarts and the passage
    // of shadow contacts (truth_cvode.cpp).
    struct pass;
};

} // namespace relmc
