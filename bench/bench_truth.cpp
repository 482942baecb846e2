// Throughput of the numerical truth (relmc/engine/truth/truth.hpp): sample-orbits per second of the default integrator
// (the structure-of-arrays RKN 8(6) of engine/src/truth/truth_nystrom.hpp) beside DOP853 on the same path and the CVODE
// batch and per-sample paths, 1 and 2
// OpenMP threads (propagate_parallel below: one truth_propagator a thread, as the runner), all in one run so that
// the ratios are measured side by side.
//
// Problem: LEO two-body + J2 (egm2008), a Monte Carlo cloud around one nominal chief (a = 6978 km +- 10 km,
// e <= 0.002, i = 51.6 deg +- 0.5 deg, angles spread) with deputies at 100 m .. 10 km; 2 orbits with an output
// every 1/8 orbit. Every integrator runs the tolerances it derives from the default accuracy 1e-9 of the separation
// (truth_options_for), so the ratios are at equal accuracy target; max_rel_err reports what each run achieved.
//
// Force sets (bm_truth_forces): the same measurement for each set of force_sets below (two_body + j2; two_body +
// gravity_field 20 x 20; two_body + gravity_field 20 x 20 + drag + srp + sun + moon), configured as a study configures
// them (configure_forces, epoch 2026-03-20T12:00:00Z), RKN 8(6) and the CVODE batch path on 1 and 2 threads, on a wider
// LEO cloud (make_force_cloud: perigee altitudes 350 .. 700 km, e <= 0.05, deputies at 100 m .. 10 km, C_D A / m
// 0.02 m^2/kg +- 10 % and C_R A / m 0.02 m^2/kg for each spacecraft). Its reference is CVODE at rtol 1e-15 on the
// same forces. bm_force_block: the cost of one right-hand side, accelerations_block (forces.hpp) on 16-lane blocks of
// that cloud's initial states at times spread over the run, in ns a lane and call, for each force set (the cost of a
// force alone is its set's minus two_body's).
//
// Counters: sample_orbits/s (wall clock), sample_orbits/cpu_s (per second of process CPU time), steps per orbit of one
// system (per lane for the Runge-Kutta-Nystrom methods: every lane has its own steps; per batch for CVODE),
// right-hand sides per orbit and system, lanes per system, and max_rel_err: the largest position error over all
// samples and output times, relative to the separation, against a reference run of the same cloud (and forces) with
// CVODE at rtol 1e-15, chief 3e-16 (near the rounding limit), measured once per cloud and force set outside the timed
// loop, so that each rate is reported with the accuracy it was obtained at.
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/forces/force_registry.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <exception>
#include <iterator>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

using namespace relmc;

namespace {

// What propagate_parallel leaves in `out`: every lane's trajectories in input order (`all`), or the status, t_stop
// and stats alone (`status_only`), each batch's trajectories left in its thread's buffer, as the runner's
// evaluate_chunk consumes a batch's truth where it ran it and gathers no trajectory across threads.
enum class gather { all, status_only };

// The study path's truth over OpenMP threads, as the runner drives it: samples cut into consecutive batches of
// batch_size lanes (the last may be shorter), each thread owning a truth_propagator and taking batches dynamically;
// out holds all N lanes in input order (trajectories as `what` says), out.stats every thread's work. spacecraft: the
// lanes' coefficients (spacecraft_rows x N, forces.hpp), or empty for forces that read none.
void propagate_parallel(const constants& c, const force_model& fm, const truth_options& opt, soa_cview chief0_el,
                        soa_cview rel0_H, std::span<const double> t, std::size_t batch_size, int n_threads,
                        truth_batch_result& out, truth_mode mode, soa_cview spacecraft = {}, gather what = gather::all)
{
    if (rel0_H.n != chief0_el.n) throw std::invalid_argument("truth: chief and relative batches differ in size");
    if (spacecraft.n != 0 && spacecraft.n != chief0_el.n)
        throw std::invalid_argument("truth: spacecraft coefficients and samples differ in number");
    if (batch_size == 0) throw std::invalid_argument("truth: batch size 0");
    const std::size_t N = chief0_el.n, M = t.size();
    out.resize(N, M);
    std::copy(t.begin(), t.end(), out.t.begin());
    const std::size_t n_batches = (N + batch_size - 1) / batch_size;
    const int threads = n_threads > 0 ? n_threads : omp_get_max_threads();
    const long nb_long = static_cast<long>(n_batches);
    std::exception_ptr error;
    truth_stats total{};

#pragma omp parallel num_threads(threads) default(none)                                                                \
    shared(c, fm, opt, chief0_el, rel0_H, spacecraft, t, batch_size, out, mode, N, M, nb_long, error, total, what)
    {
        truth_stats mine{};
        std::unique_ptr<truth_propagator> prop;
        try {
            prop = std::make_unique<truth_propagator>(c, fm, opt);
        } catch (...) {
#pragma omp critical(relmc_truth_error)
            if (!error) error = std::current_exception();
        }
        truth_batch_result part;
        std::vector<double> el, rel, sc;
#pragma omp for schedule(dynamic, 1)
        for (long b = 0; b < nb_long; ++b) {
            if (!prop) continue;
            // Exceptions must not leave an iteration of a worksharing loop: caught here, rethrown after the region.
            try {
                const std::size_t i0 = static_cast<std::size_t>(b) * batch_size;
                const std::size_t nb = std::min(batch_size, N - i0);
                el.resize(6 * nb);
                rel.resize(6 * nb);
                for (std::size_t j = 0; j < 6; ++j)
                    for (std::size_t i = 0; i < nb; ++i) {
                        el[j * nb + i] = chief0_el.at(j, i0 + i);
                        rel[j * nb + i] = rel0_H.at(j, i0 + i);
                    }
                sc.resize(spacecraft.n != 0 ? spacecraft_rows * nb : 0);
                if (!sc.empty())
                    for (std::size_t j = 0; j < spacecraft_rows; ++j)
                        for (std::size_t i = 0; i < nb; ++i) sc[j * nb + i] = spacecraft.at(j, i0 + i);
                prop->propagate({el, nb}, {rel, nb}, t, part, mode, {sc, sc.empty() ? 0 : nb});
                for (std::size_t k = 0; k < (what == gather::all ? M : 0); ++k)
                    for (std::size_t j = 0; j < 6; ++j)
                        for (std::size_t i = 0; i < nb; ++i) {
                            const std::size_t src = 6 * nb * k + j * nb + i, dst = 6 * N * k + j * N + i0 + i;
                            out.rel_H[dst] = part.rel_H[src];
                            out.rel_w_H[dst] = part.rel_w_H[src];
                            out.chief_N[dst] = part.chief_N[src];
                            out.rel_N[dst] = part.rel_N[src];
                        }
                for (std::size_t i = 0; i < nb; ++i) {
                    out.status[i0 + i] = part.status[i];
                    out.t_stop[i0 + i] = part.t_stop[i];
                }
                mine += part.stats;
            } catch (...) {
#pragma omp critical(relmc_truth_error)
                if (!error) error = std::current_exception();
            }
        }
#pragma omp critical(relmc_truth_stats)
        total += mine;
    }
    if (error) std::rethrow_exception(error);
    out.stats = total;
}

struct cloud {
    std::vector<double> el, rel, t;
    std::vector<double> sc; //!< [m^2/kg] spacecraft_rows x n coefficients (forces.hpp), empty if the cloud has none
    std::size_t n = 0;
    double orbits = 2.0;
};

// A cloud's deputy i: separation 100 m .. 10 km log-spaced by u in [0, 1), its direction and velocity spread by s1,
// s2 in [-1, 1] (LVLH, rotating-frame rates of the order of the chief's mean motion times the separation).
state6 cloud_deputy(const elements& chief, double u, double s1, double s2)
{
    const double sep = 100.0 * std::pow(100.0, u);
    const double nn = mean_motion(chief.a, egm2008.mu);
    state6 r;
    r << 0.5 * sep * s1, sep, 0.5 * sep * s2, 0.5 * nn * sep * s2, -nn * sep * s1, nn * sep * s1;
    return r;
}

cloud make_cloud(std::size_t n)
{
    cloud c;
    c.n = n;
    c.el.resize(6 * n);
    c.rel.resize(6 * n);
    const double a0 = 6.978e6;
    for (std::size_t i = 0; i < n; ++i) {
        const double u = static_cast<double>(i) / static_cast<double>(n);
        const double s1 = std::sin(12.9898 * static_cast<double>(i)), s2 = std::cos(78.233 * static_cast<double>(i));
        const elements ch{a0 + 1.0e4 * s1, 0.001 * (1.0 + s2), (51.6 + 0.5 * s2) * deg, 0.3 * u, 1.0 + s1, two_pi * u};
        set_lane_elements({c.el, n}, i, ch);
        set_lane6({c.rel, n}, i, cloud_deputy(ch, u, s1, s2));
    }
    const double T = two_pi / mean_motion(a0, egm2008.mu);
    const int outputs = static_cast<int>(8 * c.orbits);
    for (int k = 0; k <= outputs; ++k) c.t.push_back(c.orbits * T * k / outputs);
    return c;
}

// The force-set rows' cloud: chiefs of perigee altitude 350 .. 700 km and e 0 .. 0.05 (apogee altitudes up to
// ~1450 km), i = 51.6 deg +- 0.5 deg, node 0 .. 0.3 rad (the Sun of the March equinox epoch near the orbit plane: the
// longest shadows), other angles spread; deputies at 100 m .. 10 km as in make_cloud; C_D A / m 0.02 m^2/kg +- 10 %
// for each spacecraft, C_R A / m 0.02 m^2/kg. Outputs every 1/8 of the period at the cloud's mean semi-major axis.
cloud make_force_cloud(std::size_t n)
{
    cloud c;
    c.n = n;
    c.el.resize(6 * n);
    c.rel.resize(6 * n);
    c.sc.resize(spacecraft_rows * n);
    const double cd = 0.02, cr = 0.02; // [m^2/kg] nominal C_D A / m, C_R A / m
    double a_sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = static_cast<double>(i);
        const double u = x / static_cast<double>(n);
        const double s1 = std::sin(12.9898 * x), s2 = std::cos(78.233 * x), s3 = std::sin(37.719 * x + 0.5);
        const double perigee_altitude = 525e3 + 175e3 * s1, e = 0.025 * (1.0 + s2);
        const double a = (egm2008.r_e + perigee_altitude) / (1.0 - e);
        a_sum += a;
        const elements ch{a, e, (51.6 + 0.5 * s2) * deg, 0.3 * u, 1.0 + s1, two_pi * u};
        set_lane_elements({c.el, n}, i, ch);
        set_lane6({c.rel, n}, i, cloud_deputy(ch, u, s1, s2));
        const spacecraft_pair p{cd * (1.0 + 0.1 * s3), cd * (1.0 + 0.1 * std::cos(19.31 * x)), cr, cr};
        c.sc[0 * n + i] = p.cd_area_over_mass_chief;
        c.sc[1 * n + i] = p.cd_area_over_mass_deputy;
        c.sc[2 * n + i] = p.cr_area_over_mass_chief;
        c.sc[3 * n + i] = p.cr_area_over_mass_deputy;
    }
    const double T = two_pi / mean_motion(a_sum / static_cast<double>(n), egm2008.mu);
    const int outputs = static_cast<int>(8 * c.orbits);
    for (int k = 0; k <= outputs; ++k) c.t.push_back(c.orbits * T * k / outputs);
    return c;
}

// The force sets of the bm_truth_forces and bm_force_block rows, by the registry's names (force_registry.hpp), each
// configured as a study configures it: gravity_field at degree and order 20 of the shipped GGM03S, the other forces'
// options at their defaults (Harris-Priester density, conical shadow), epoch force_epoch.
struct force_set {
    std::string_view forces; //!< registry names, comma separated
    bool truth_rows;         //!< propagated by bm_truth_forces (every set has a bm_force_block row)
};
constexpr force_set force_sets[] = {
    {"two_body,j2", true},                              // today's default
    {"two_body,gravity_field", true},                   // 20 x 20 field
    {"two_body,gravity_field,drag,srp,sun,moon", true}, // the full set
    {"two_body", false},                                // the others: one force each over two_body alone
    {"two_body,drag", false},
    {"two_body,srp", false},
    {"two_body,sun", false},
    {"two_body,moon", false},
    {"two_body,sun,moon", false},
};
constexpr std::string_view force_epoch = "2026-03-20T12:00:00Z";
constexpr double field_degree = 20.0, field_order = 20.0;

configured_forces configure_force_set(const force_set& s)
{
    force_model switches;
    switch_off_all_forces(switches);
    for (std::size_t b = 0; b < s.forces.size();) {
        const std::size_t e = std::min(s.forces.find(',', b), s.forces.size());
        const auto id = force_from_name(s.forces.substr(b, e - b));
        if (!id) throw std::invalid_argument("bench_truth: no force named " + std::string(s.forces.substr(b, e - b)));
        switches.*((*id)->on) = true;
        b = e + 1;
    }
    force_settings settings;
    settings.epoch_utc = std::string(force_epoch);
    if (switches.gravity_field) settings.options["gravity_field"] = {{"degree", field_degree}, {"order", field_order}};
    return configure_forces(switches, settings);
}

// "two_body + gravity_field 20x20 + drag": the configured forces, a field with its degree and order.
std::string force_set_label(const configured_forces& cf)
{
    std::string label;
    for (const force_record& r : cf.records) {
        (label += label.empty() ? "" : " + ") += r.name;
        std::string degree, order;
        for (std::size_t k = 0; k < r.parameter_names.size(); ++k) {
            if (r.parameter_names[k] == "degree") degree = r.parameter_values[k];
            if (r.parameter_names[k] == "order") order = r.parameter_values[k];
        }
        if (!degree.empty() && !order.empty()) label += " " + degree + "x" + order;
    }
    return label;
}

// Largest |rho - rho_ref| / |rho_ref| over samples and output times.
double max_relative_error(const truth_batch_result& x, const truth_batch_result& ref)
{
    double worst = 0.0;
    for (std::size_t k = 1; k < ref.m; ++k)
        for (std::size_t i = 0; i < ref.n; ++i) {
            const state6 a = ref.lane(ref.rel_N, k, i), b = x.lane(x.rel_N, k, i);
            worst = std::max(worst, (a - b).head<3>().norm() / a.head<3>().norm());
        }
    return worst;
}

// The reference of a cloud under a force set (key: the set's index, -1 for bm_truth's two-body + J2), computed once.
const truth_batch_result& reference_run(const cloud& c, const force_model& fm, int key)
{
    static std::map<std::pair<int, std::size_t>, truth_batch_result> refs;
    truth_batch_result& ref = refs[{key, c.n}];
    if (ref.n != c.n) {
        // CVODE's options (and its floors, 1e-15 / 1e-16: tolerances of the other integrators would floor the
        // reference at theirs) with the tolerances near the rounding limit.
        truth_options tight = truth_options_for(default_truth_accuracy, truth_integrator::cvode);
        tight.tol.rtol = 1e-15;
        tight.tol.rtol_chief = 3e-16;
        propagate_parallel(egm2008, fm, tight, {c.el, c.n}, {c.rel, c.n}, c.t, 64, 0, ref, truth_mode::batch,
                           {c.sc, c.sc.empty() ? 0 : c.n});
    }
    return ref;
}

// The timed loop and the counters of the header comment, shared by bm_truth and bm_truth_forces.
void time_truth(benchmark::State& state, const cloud& c, const force_model& fm, truth_integrator integrator,
                std::size_t batch, int threads, truth_mode mode, const truth_batch_result& ref)
{
    const std::size_t n = c.n;
    const truth_options opt = truth_options_for(default_truth_accuracy, integrator);
    const soa_cview sc{c.sc, c.sc.empty() ? 0 : n};
    truth_batch_result out;
    long steps = 0, systems = 0, rhs = 0;
    // Timed without the gather of every lane's trajectories into one array (gather::status_only), as the runner
    // uses the truth: that gather's writes to an array the other thread wrote in the previous call (the dynamic
    // schedule gives a batch to either thread) cost 2 threads 15-20 % of their rate (docs/performance-bounds.md
    // "Truth thread scaling"). The accuracy is that of one more call, untimed, that gathers them: a lane's bits do
    // not depend on its batch or thread (truth_nystrom.hpp).
    const std::clock_t cpu0 = std::clock();
    for (auto _ : state) {
        propagate_parallel(egm2008, fm, opt, {c.el, n}, {c.rel, n}, c.t, batch, threads, out, mode, sc,
                           gather::status_only);
        benchmark::DoNotOptimize(out.status.data());
        steps += out.stats.steps;
        systems += out.stats.systems;
        rhs += out.stats.rhs_evals;
    }
    const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    propagate_parallel(egm2008, fm, opt, {c.el, n}, {c.rel, n}, c.t, batch, threads, out, mode, sc);
    for (std::size_t i = 0; i < n; ++i)
        if (out.status[i] != truth_status::ok) state.SkipWithError("a sample failed");
    state.counters["sample_orbits/s"] = benchmark::Counter(
        static_cast<double>(n) * c.orbits * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    // The same work per second of the process's CPU time (all threads): comparable on a loaded machine, where the
    // wall-clock rate is not; its ratio to the wall rate is the parallel speed-up actually obtained.
    state.counters["sample_orbits/cpu_s"] =
        static_cast<double>(n) * c.orbits * static_cast<double>(state.iterations()) / std::max(cpu_s, 1e-9);
    state.counters["steps/orbit"] = static_cast<double>(steps) / static_cast<double>(systems) / c.orbits;
    state.counters["rhs/orbit"] = static_cast<double>(rhs) / static_cast<double>(systems) / c.orbits;
    state.counters["lanes/system"] =
        static_cast<double>(n) * static_cast<double>(state.iterations()) / static_cast<double>(systems);
    state.counters["threads"] = threads;
    state.counters["max_rel_err"] = max_relative_error(out, ref);
}

// args: batch size, threads, mode (0 batch, 1 per-sample), samples, integrator (truth_integrator: 0 rkn86, 1 dop853,
// 2 cvode)
void bm_truth(benchmark::State& state)
{
    const auto batch = static_cast<std::size_t>(state.range(0));
    const int threads = static_cast<int>(state.range(1));
    const truth_mode mode = state.range(2) == 0 ? truth_mode::batch : truth_mode::per_sample;
    const auto n = static_cast<std::size_t>(state.range(3));
    const auto integrator = static_cast<truth_integrator>(state.range(4));
    state.SetLabel(std::string(to_string(integrator)) + (mode == truth_mode::batch ? " batch" : " per-sample"));
    const cloud c = make_cloud(n);
    const force_model fm = classic_forces(true, true, false);
    time_truth(state, c, fm, integrator, batch, threads, mode, reference_run(c, fm, -1));
}

// args: force set (index in force_sets), batch size, threads, samples, integrator (truth_integrator); batch path.
// Label: "<integrator> batch; forces <the configured forces>" (scripts/bench_report.py reads the forces from it).
void bm_truth_forces(benchmark::State& state)
{
    const auto set = static_cast<std::size_t>(state.range(0));
    const auto batch = static_cast<std::size_t>(state.range(1));
    const int threads = static_cast<int>(state.range(2));
    const auto n = static_cast<std::size_t>(state.range(3));
    const auto integrator = static_cast<truth_integrator>(state.range(4));
    const configured_forces cf = configure_force_set(force_sets[set]);
    state.SetLabel(std::string(to_string(integrator)) + " batch; forces " + force_set_label(cf));
    const cloud c = make_force_cloud(n);
    time_truth(state, c, cf.model, integrator, batch, threads, truth_mode::batch,
               reference_run(c, cf.model, static_cast<int>(set)));
}

// One right-hand side: accelerations_block on every 16-lane block of the force cloud's initial states (chief and
// relative positions and velocities, coefficients), lane i at time t_end i / n, so that the Sun and Moon table
// lookups and the Earth rotation spread over the run and the blocks mix lit and shadowed lanes. arg: force set.
// Counter ns/lane: process CPU time of one call per lane (a rate counter of a benchmark without UseRealTime is per CPU
// second: robust on a loaded machine).
void bm_force_block(benchmark::State& state)
{
    constexpr std::size_t L = force_block_lanes, n = 512;
    const configured_forces cf = configure_force_set(force_sets[static_cast<std::size_t>(state.range(0))]);
    state.SetLabel("forces " + force_set_label(cf));
    const cloud c = make_force_cloud(n);
    std::vector<double> chief0_N, rel0_N;
    truth_initial_states(egm2008, cf.model, {c.el, n}, {c.rel, n}, chief0_N, rel0_N, {c.sc, n});
    struct block {
        double t[L];                   // [s] each lane's time
        double r[6][L];                // [m] r_C, rho
        double v[6][L];                // [m/s] v_C, rho_dot
        double sc[spacecraft_rows][L]; // [m^2/kg] rows of spacecraft_pair
        double a[6][L];                // [m/s^2] a_C, Delta a
    };
    std::vector<block> blocks(n / L);
    for (std::size_t i = 0; i < n; ++i) {
        block& b = blocks[i / L];
        const std::size_t l = i % L;
        b.t[l] = c.t.back() * static_cast<double>(i) / static_cast<double>(n);
        for (std::size_t j = 0; j < 3; ++j) {
            b.r[j][l] = chief0_N[j * n + i];
            b.r[3 + j][l] = rel0_N[j * n + i];
            b.v[j][l] = chief0_N[(3 + j) * n + i];
            b.v[3 + j][l] = rel0_N[(3 + j) * n + i];
        }
        for (std::size_t j = 0; j < spacecraft_rows; ++j) b.sc[j][l] = c.sc[j * n + i];
    }
    for (auto _ : state) {
        for (block& b : blocks) {
            accelerations_block(egm2008, cf.model, b.t, b.r, b.a, b.v, b.sc);
            benchmark::DoNotOptimize(b.a);
        }
        benchmark::ClobberMemory();
    }
    // kIsRate | kInvert gives CPU seconds per counted unit: counting lanes in units of 1e-9 gives ns per lane.
    const double lanes = static_cast<double>(n) * static_cast<double>(state.iterations());
    state.counters["ns/lane"] =
        benchmark::Counter(1e-9 * lanes, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// bm_truth_forces rows: each force set with truth_rows, the RKN 8(6) and the CVODE batch path, batches of 64 lanes
// (the study path's), 512 samples, 1 and 2 threads.
void force_set_rows(benchmark::internal::Benchmark* b)
{
    for (std::size_t s = 0; s < std::size(force_sets); ++s) {
        if (!force_sets[s].truth_rows) continue;
        for (const truth_integrator i : {truth_integrator::rkn86, truth_integrator::cvode})
            for (const long threads : {1, 2}) b->Args({static_cast<long>(s), 64, threads, 512, static_cast<long>(i)});
    }
}

} // namespace

// CVODE (the reference integrator): per-sample path (B = 1) and batch path.
BENCHMARK(bm_truth)
    ->Args({1, 1, 1, 64, 2})
    ->Args({1, 2, 1, 64, 2})
    ->Args({64, 1, 0, 512, 2})
    ->Args({64, 2, 0, 512, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
// DOP853 on the same structure-of-arrays path: batches of 64 lanes (the study path's) and 16, 1 and 2 threads.
BENCHMARK(bm_truth)
    ->Args({64, 1, 0, 512, 1})
    ->Args({64, 2, 0, 512, 1})
    ->Args({16, 1, 0, 512, 1})
    ->Args({16, 2, 0, 512, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
// RKN 8(6) (the default): batches of 64 lanes (the study path's), 256, and 16 (one integrator chunk: a finer split of
// the 512 samples over the threads; a lane's bits do not depend on its batch) on 1 and 2 threads; and 4096 samples
// in batches of 64, a call 8 times longer (~20 ms against ~2.4 ms on one thread), whose 2-thread scaling shows what
// the threads' start and end of a short parallel region cost (docs/performance-bounds.md "Truth thread scaling").
BENCHMARK(bm_truth)
    ->Args({64, 1, 0, 512, 0})
    ->Args({64, 2, 0, 512, 0})
    ->Args({256, 2, 0, 1024, 0})
    ->Args({16, 1, 0, 512, 0})
    ->Args({16, 2, 0, 512, 0})
    ->Args({64, 1, 0, 4096, 0})
    ->Args({64, 2, 0, 4096, 0})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Each force set: RKN 8(6) and CVODE batch (force_set_rows), and one right-hand side per lane (bm_force_block).
BENCHMARK(bm_truth_forces)->Apply(force_set_rows)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(bm_force_block)->DenseRange(0, static_cast<int>(std::size(force_sets)) - 1)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
