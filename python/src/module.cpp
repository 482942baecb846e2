// relmc._core: the engine's single-case batches (case_batch.hpp), study runs (study_run.hpp) and registries for
// Python. Inputs are NumPy arrays taken as they are (float64, C-contiguous: anything else is refused, never copied
// silently); every check and message is the engine's (case_values.hpp). The pure-Python layer (relmc/__init__.py)
// normalizes dictionaries and keywords and documents the API; docs/python.md is the guide.
#include "relmc/engine/evaluate/case_batch.hpp"
#include "relmc/engine/evaluate/case_values.hpp"
#include "relmc/engine/evaluate/sample_status.hpp"
#include "relmc/engine/evaluate/trajectory_selection.hpp"
#include "relmc/engine/results/hdf5_file.hpp"
#include "relmc/engine/results/version.hpp"
#include "relmc/engine/run/runner.hpp"
#include "relmc/engine/run/study_run.hpp"
#include "relmc/engine/study/domains.hpp"
#include "relmc/engine/study/study.hpp"
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/engine/study/truth_integrator.hpp"
#include "relmc/kernels/core/models.hpp"
#include "relmc/kernels/forces/force_registry.hpp"

#include <fmt/core.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sys/mman.h>

#include <array>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;

namespace {

using namespace relmc;

// A float64, C-contiguous array of `ndim` dimensions whose last is `last` (0: any), or a TypeError / ValueError
// naming `name` and what was wrong.
py::array_t<double> f64_array(const py::handle& obj, const char* name, std::initializer_list<py::ssize_t> ndims,
                              py::ssize_t last, const char* shape_text)
{
    if (!py::isinstance<py::array>(obj))
        throw py::type_error(fmt::format("{}: expected a NumPy float64 array of shape {}, got {}", name, shape_text,
                                         std::string(py::str(py::type::of(obj).attr("__name__")))));
    const auto a = py::reinterpret_borrow<py::array>(obj);
    if (!a.dtype().is(py::dtype::of<double>()))
        throw py::type_error(fmt::format("{}: expected dtype float64, got {} (convert with .astype(np.float64))", name,
                                         std::string(py::str(a.dtype()))));
    bool ndim_ok = false;
    for (const py::ssize_t d : ndims) ndim_ok = ndim_ok || a.ndim() == d;
    if (!ndim_ok || (last > 0 && a.shape(a.ndim() - 1) != last)) {
        std::string got;
        for (py::ssize_t d = 0; d < a.ndim(); ++d) got += fmt::format("{}{}", d ? ", " : "", a.shape(d));
        throw py::value_error(
            fmt::format("{}: expected shape {}, got ({}{})", name, shape_text, got, a.ndim() == 1 ? "," : ""));
    }
    if (!(a.flags() & py::array::c_style))
        throw py::value_error(fmt::format("{}: the array is not C-contiguous (a slice or a transpose?); pass "
                                          "np.ascontiguousarray(...)",
                                          name));
    return py::reinterpret_borrow<py::array_t<double>>(a);
}

// The rows of a (rows, len(keys)) array as named values; row r of a one-row array for every r.
keyed_values row_values(const std::vector<std::string>& keys, const double* v, std::size_t row)
{
    keyed_values items;
    for (std::size_t q = 0; q < keys.size(); ++q) items.emplace_back(keys[q], v[row * keys.size() + q]);
    return items;
}

std::string lane_note(std::size_t n, std::size_t i)
{
    return n > 1 ? fmt::format(" (row {})", i) : std::string();
}

// Inputs common to init and propagate, as the Python layer normalized them.
struct case_args {
    std::vector<std::string> chief_keys;
    py::object chief_values = py::none(); //!< (C, len(chief_keys)) float64
    std::string preset = "egm2008";
    std::optional<double> mu, re, j2;
    force_request forces;
    py::object spacecraft = py::none(); //!< None or (S, 4) float64: cd chief, cd deputy, cr chief, cr deputy
};

case_setup make_setup(const case_args& a, std::size_t n)
{
    case_setup s;
    s.c = resolve_constants(a.preset, a.mu, a.re, a.j2);
    s.fm = forces_from_request(a.forces);
    const auto cv = f64_array(a.chief_values, "chief", {2}, static_cast<py::ssize_t>(a.chief_keys.size()),
                              "(N, number of elements)");
    const auto rows = static_cast<std::size_t>(cv.shape(0));
    if (rows != 1 && rows != n)
        throw py::value_error(fmt::format("chief: {} chiefs for {} deputies (give one, or one a deputy)", rows, n));
    for (std::size_t r = 0; r < rows; ++r) {
        try {
            s.chiefs.push_back(chief_from_values(row_values(a.chief_keys, cv.data(), r), s.c));
        } catch (const input_error& e) {
            throw input_error(e.what() + lane_note(rows, r));
        }
    }
    if (!a.spacecraft.is_none()) {
        const auto sc = f64_array(a.spacecraft, "spacecraft", {2}, 4, "(N, 4)");
        const auto srows = static_cast<std::size_t>(sc.shape(0));
        if (srows != 1 && srows != n)
            throw py::value_error(fmt::format("spacecraft: {} rows for {} deputies", srows, n));
        for (std::size_t r = 0; r < srows; ++r) {
            const double* v = sc.data() + 4 * r;
            try {
                s.spacecraft.push_back(spacecraft_from_values({v[0], v[1]}, {v[2], v[3]}));
            } catch (const input_error& e) {
                throw input_error(e.what() + lane_note(srows, r));
            }
        }
    }
    return s;
}

// Deputies (n, 6) in the given convention; the components `rule` solves are not read (any value, NaN included) and
// are zero in the result, as assemble_deputy leaves them. The domains are looked up once and a value's message
// (check_deputy_component) is built only for the first that fails. One check_deputy_component call a value and one
// assemble_deputy a lane took 6 ms a call for 1e5 deputies (this: 1.2 ms), on the thread that runs before any engine
// thread starts.
std::vector<state6> deputies_of(const py::array_t<double>& d, rule_id rule)
{
    const auto n = static_cast<std::size_t>(d.shape(0));
    std::array<const value_domain*, 6> domain{};
    for (std::size_t j = 0; j < 6; ++j)
        domain[j] = rule->solves[j] ? nullptr : &param_domain(static_cast<param_id>(index(param_id::x) + j));
    std::vector<state6> out(n);
    const double* v = d.data();
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < 6; ++j) {
            const double x = v[6 * i + j];
            if (domain[j] == nullptr) {
                out[i][static_cast<Eigen::Index>(j)] = 0.0;
            } else if (domain[j]->contains(x)) {
                out[i][static_cast<Eigen::Index>(j)] = x;
            } else {
                try {
                    out[i][static_cast<Eigen::Index>(j)] = check_deputy_component(j, x);
                } catch (const input_error& e) {
                    throw input_error(e.what() + lane_note(n, i));
                }
            }
        }
    return out;
}

// A new (n, m, 6) float64 array for propagate. One of 4 MB or more gets memory of its own, 2 MB aligned and
// madvise(MADV_HUGEPAGE), owned by the array (freed with it), as the C++ batch path's output in
// bench/python/batch_baseline.cpp, and its pages are faulted in by the threads' first writes, as there. NumPy's own
// large arrays start anywhere in a page, so their first and last 2 MB are small pages and the rest huge only where a
// 2 MB boundary falls; faulted in amid the threads' work they fell back to small pages (1250 faults, 0.25 s of system
// time for 480 MB), and touched in one pass first they took 680 faults and 1.04x-1.06x the C++ wall time on the
// truth 1e5 x 100 (bench/python/bench_python.py, idle). With this: 231-244 faults touched first, 402-419 faulted amid
// the work; the truth at 1.02x and 1.01-1.03x, yamanaka_ankersen at 1.07x-1.27x and 1.09x-1.11x (three alternations,
// medians of 7, load 1.3-1.7), so nothing touches them first. Smaller arrays are NumPy's (rounding them up to 2 MB
// would waste memory).
py::array_t<double> new_states_array(std::size_t n, std::size_t m)
{
    const std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(m), 6};
    constexpr std::size_t huge_page = std::size_t{2} << 20;
    const std::size_t bytes = 6 * n * m * sizeof(double);
    if (bytes < 2 * huge_page) return py::array_t<double>(shape);
    const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
    void* const p = std::aligned_alloc(huge_page, rounded);
    if (p == nullptr) throw std::bad_alloc();
    (void)madvise(p, rounded, MADV_HUGEPAGE); // advice only: without it the pages are small, the values the same
    const py::capsule owner(p, [](void* q) { std::free(q); });
    return py::array_t<double>(shape, static_cast<double*>(p), owner);
}

py::tuple propagate(const std::string& model_name, const case_args& a, const py::object& deputies_obj,
                    const py::object& times_obj, const std::string& velocity, const std::string& output_velocity,
                    const keyed_texts& options, int threads, double accuracy,
                    const std::optional<std::string>& integrator, double rtol, const py::object& out_obj)
{
    const auto deputies = f64_array(deputies_obj, "deputies", {2}, 6, "(N, 6)");
    const auto n = static_cast<std::size_t>(deputies.shape(0));
    const auto times = f64_array(times_obj, "times", {1, 2}, 0, "(T,) or (N, T)");
    const bool per_lane = times.ndim() == 2;
    if (per_lane && static_cast<std::size_t>(times.shape(0)) != n)
        throw py::value_error(fmt::format("times: {} rows for {} deputies", times.shape(0), n));
    const auto m = static_cast<std::size_t>(times.shape(times.ndim() - 1));
    if (m == 0) throw input_error("--t_s: the list is empty"); // relmc propagate's message for no time
    const std::span<const double> t(times.data(), per_lane ? n * m : m);
    for (std::size_t r = 0; r < (per_lane ? n : 1); ++r) {
        try {
            check_times(t.subspan(r * m, m));
        } catch (const input_error& e) {
            throw input_error(e.what() + lane_note(per_lane ? n : 1, r));
        }
    }
    const velocity_frame frame = velocity_frame_from_name(velocity);
    const bool inertial = velocity_frame_from_name(output_velocity) == velocity_frame::inertial;
    const case_setup s = make_setup(a, n);
    const propagator_choice with =
        choose_propagator(model_name, options, s.fm, accuracy, integrator.value_or(std::string()), rtol);
    const std::vector<state6> given = deputies_of(deputies, &given_init);
    py::array_t<double> states;
    if (out_obj.is_none()) {
        states = new_states_array(n, m);
    } else {
        states = f64_array(out_obj, "out", {3}, 6, "(N, T, 6)");
        if (static_cast<std::size_t>(states.shape(0)) != n || static_cast<std::size_t>(states.shape(1)) != m)
            throw py::value_error(fmt::format("out: expected shape ({}, {}, 6), got ({}, {}, 6)", n, m, states.shape(0),
                                              states.shape(1)));
        if (!states.writeable()) throw py::value_error("out: the array is read-only");
    }
    py::array_t<std::uint8_t> status(static_cast<py::ssize_t>(n));
    const std::span<double> out(states.mutable_data(), n * m * 6);
    std::uint8_t* const status_out = status.mutable_data();
    {
        const py::gil_scoped_release release;
        // Default-initialized (initialize_cases writes every lane): a std::vector's value-initialization zeroed
        // these 14 MB for 1e5 deputies first (memset and its page faults: 2.6 % of the call's CPU samples, perf).
        const std::unique_ptr<initial_relative_state[]> rel0(new initial_relative_state[n]);
        const std::unique_ptr<bool[]> ok(new bool[n]);
        const rule_params none{};
        initialize_cases(s, &given_init, given, frame, {&none, 1}, threads, {rel0.get(), n}, {ok.get(), n});
        std::vector<case_status> st(n);
        propagate_cases(s, {rel0.get(), n}, {t, m}, with, threads,
                        {inertial ? std::span<double>() : out, inertial ? out : std::span<double>(), st, {}});
        for (std::size_t i = 0; i < n; ++i) status_out[i] = static_cast<std::uint8_t>(st[i]);
    }
    return py::make_tuple(states, status);
}

py::dict init(const std::string& rule_name, const case_args& a, const py::object& deputies_obj,
              const std::string& velocity, const std::vector<std::string>& param_keys, const py::object& param_values,
              int threads)
{
    const auto rule = rule_from_name(rule_name);
    if (!rule) throw input_error(fmt::format("--rule: unknown rule '{}' (known: {})", rule_name, rule_names()));
    const auto deputies = f64_array(deputies_obj, "deputies", {2}, 6, "(N, 6)");
    const auto n = static_cast<std::size_t>(deputies.shape(0));
    const velocity_frame frame = velocity_frame_from_name(velocity);
    const case_setup s = make_setup(a, n);
    const auto pv = f64_array(param_values, "params", {2}, static_cast<py::ssize_t>(param_keys.size()),
                              "(N, number of parameters)");
    const auto prow = static_cast<std::size_t>(pv.shape(0));
    if (prow != 1 && prow != n) throw py::value_error(fmt::format("params: {} rows for {} deputies", prow, n));
    std::vector<rule_params> params;
    for (std::size_t r = 0; r < prow; ++r) {
        try {
            params.push_back(rule_params_from_values(row_values(param_keys, pv.data(), r), *rule));
        } catch (const input_error& e) {
            throw input_error(e.what() + lane_note(prow, r));
        }
    }
    const std::vector<state6> given = deputies_of(deputies, *rule);
    py::array_t<double> rotating({static_cast<py::ssize_t>(n), py::ssize_t{6}});
    py::array_t<double> inertial({static_cast<py::ssize_t>(n), py::ssize_t{6}});
    py::array_t<bool> valid(static_cast<py::ssize_t>(n));
    double* const rot = rotating.mutable_data();
    double* const ine = inertial.mutable_data();
    bool* const ok = valid.mutable_data();
    {
        const py::gil_scoped_release release;
        std::vector<initial_relative_state> rel0(n);
        initialize_cases(s, *rule, given, frame, params, threads, rel0, {ok, n});
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < 6; ++j) {
                rot[6 * i + j] = ok[i] ? rel0[i].rotating[static_cast<Eigen::Index>(j)] : std::nan("");
                ine[6 * i + j] = ok[i] ? rel0[i].inertial[static_cast<Eigen::Index>(j)] : std::nan("");
            }
    }
    py::dict out;
    out["rotating"] = rotating;
    out["inertial"] = inertial;
    out["valid"] = valid;
    return out;
}

// Forwards chunks to the result file's sink and reports each written chunk to a Python callable
// callback(samples_done, samples_total) under the GIL; an exception from it stops the run after the chunks in
// progress (as Ctrl-C does) and is raised when the run has ended.
class progress_sink : public chunk_sink {
  public:
    progress_sink(chunk_sink& inner, py::object callback, const study& st, std::uint64_t chunk_samples,
                  std::optional<py::error_already_set>& error)
        : error_(error), inner_(inner), callback_(std::move(callback)), total_(st.total_samples), chunk_(chunk_samples)
    {
    }
    ~progress_sink() override
    {
        const py::gil_scoped_acquire gil;
        callback_ = py::object();
    }
    progress_sink(const progress_sink&) = delete;
    progress_sink& operator=(const progress_sink&) = delete;

    std::vector<bool> completed_chunks(std::uint64_t n_chunks) override
    {
        std::vector<bool> done = inner_.completed_chunks(n_chunks);
        for (std::size_t j = 0; j < done.size(); ++j)
            if (done[j]) done_ += std::min<std::uint64_t>(chunk_, total_ - j * chunk_);
        report();
        return done;
    }
    void prepare_chunk(std::uint64_t j, chunk_result& c) override { inner_.prepare_chunk(j, c); }
    void write_chunk(std::uint64_t j, chunk_result& c) override
    {
        inner_.write_chunk(j, c);
        done_ += c.count;
        report();
    }
    void finish(bool complete) override { inner_.finish(complete); }
    [[nodiscard]] result_statistics statistics() const override { return inner_.statistics(); }

  private:
    void report()
    {
        if (error_) return;
        const py::gil_scoped_acquire gil;
        if (callback_.is_none()) return;
        try {
            callback_(done_, total_);
        } catch (py::error_already_set& e) {
            error_ = std::move(e);
            stop_requested() = true;
        }
    }
    std::optional<py::error_already_set>& error_;
    chunk_sink& inner_;
    py::object callback_;
    std::uint64_t total_, chunk_, done_ = 0;
};

// SIGINT / SIGTERM as in relmc run (runner.hpp) while a study runs, Python's handlers again afterwards.
class stop_handlers {
  public:
    stop_handlers()
    {
        sigaction(SIGINT, nullptr, &int_);
        sigaction(SIGTERM, nullptr, &term_);
        stop_requested() = false;
        install_stop_handlers();
    }
    ~stop_handlers()
    {
        sigaction(SIGINT, &int_, nullptr);
        sigaction(SIGTERM, &term_, nullptr);
    }
    stop_handlers(const stop_handlers&) = delete;
    stop_handlers& operator=(const stop_handlers&) = delete;

  private:
    struct sigaction int_ {
    }, term_{};
};

py::dict run(const std::string& study_text, const std::string& study_label, bool from_file,
             const std::optional<std::string>& output, int threads, bool force, bool resume, const py::object& callback,
             bool meter)
{
    const study st = with_trajectory_selection(from_file ? parse_study_file(study_label)
                                                         : parse_study_text(study_text, study_label));
    run_options ro;
    ro.threads = threads;
    ro.progress = meter;
    ro.chunk_samples = study_chunk_samples(st);
    study_output_request r;
    r.out = output ? std::filesystem::path(*output) : std::filesystem::path(st.output.path);
    r.study_label = study_label;
    r.force = force;
    r.resume = resume;
    const std::uint64_t C = rounded_chunk_samples(ro.chunk_samples);
    std::optional<py::error_already_set> callback_error;
    study_file_report rep;
    {
        const stop_handlers handlers;
        const py::gil_scoped_release release;
        rep = run_study_to_file(st, ro, r, [&](chunk_sink& inner) {
            const py::gil_scoped_acquire gil;
            return std::unique_ptr<chunk_sink>(std::make_unique<progress_sink>(inner, callback, st, C, callback_error));
        });
    }
    py::dict out;
    out["path"] = r.out.string();
    out["samples_total"] = rep.report.samples_total;
    out["samples_done"] = rep.report.samples_done;
    out["samples_this_run"] = rep.report.samples_this_run;
    out["interrupted"] = rep.report.interrupted;
    out["seconds"] = rep.report.seconds;
    out["threads"] = rep.report.threads;
    out["already_complete"] = !rep.complete.empty();
    out["summary"] = rep.complete.empty() ? summary_table(st, rep.report) : rep.complete;
    if (callback_error) throw std::move(*callback_error);
    return out;
}

py::list option_list(const model_entry& m)
{
    py::list l;
    for (const model_option& o : m.options) {
        py::dict d;
        d["name"] = std::string(o.name);
        d["unit"] = std::string(o.unit);
        d["meaning"] = std::string(o.meaning);
        d["default"] = o.default_value;
        d["min"] = o.min;
        d["max"] = o.max;
        d["whole"] = o.whole;
        d["domain"] = option_domain(o);
        l.append(d);
    }
    return l;
}

py::list models()
{
    py::list l;
    for (const model_id x : model_registry()) {
        py::dict d;
        d["name"] = std::string(x->name);
        d["source"] = std::string(x->source);
        d["validity"] = std::string(x->validity);
        py::list inputs;
        for (const chief_transform* t : x->chief_inputs) inputs.append(std::string(t->name));
        d["chief_inputs"] = inputs;
        d["options"] = option_list(*x);
        // models.hpp model_velocity: what the rotating velocity a model returns is the rate of
        d["velocity"] = velocity_convention(*x) == model_velocity::j2_rolling
                            ? "rotating: the rate of the chief's frame under two-body + J2, with its roll"
                            : "rotating: the rate of the chief's osculating two-body frame";
        l.append(d);
    }
    return l;
}

py::list rules()
{
    static constexpr std::array<const char*, 6> comp{"x", "y", "z", "vx", "vy", "vz"};
    py::list l;
    for (const rule_id x : rule_registry()) {
        py::dict d;
        d["name"] = std::string(x->name);
        d["source"] = std::string(x->source);
        d["validity"] = std::string(x->validity);
        py::list solves, needs;
        for (std::size_t j = 0; j < 6; ++j)
            if (x->solves[j]) solves.append(comp[j]);
        for (const rule_input q : x->needs) needs.append(std::string(input_info(q).key));
        d["solves"] = solves;
        d["needs"] = needs;
        // models.hpp: rules work in the osculating convention; relmc.init converts from and to both others
        d["velocity"] = "given: rotating or inertial (velocity=); returns both";
        l.append(d);
    }
    return l;
}

py::list forces()
{
    py::list l;
    for (const force_id x : force_registry()) {
        py::dict d;
        d["name"] = std::string(x->name);
        d["source"] = std::string(x->source);
        d["validity"] = std::string(x->validity);
        d["required"] = x->required;
        py::list opts;
        for (const force_option* o : options_of_force(x->name)) {
            py::dict od;
            od["name"] = std::string(o->name);
            od["unit"] = std::string(o->unit);
            od["default"] = std::string(o->default_text);
            od["domain"] = force_option_domain(*o);
            od["meaning"] = std::string(o->meaning);
            opts.append(od);
        }
        d["options"] = opts;
        l.append(d);
    }
    return l;
}

} // namespace

PYBIND11_MODULE(_core, m)
{
    m.doc() = "relmc's engine for Python (the documented API is the relmc package; see help(relmc))";
    m.attr("__version__") = std::string(engine_version());
    m.attr("__commit__") = std::string(engine_commit());
    // The result file's status codes by name (sample_status.hpp), which propagate's status shares (case_batch.hpp).
    py::list status_names;
    for (const std::string_view x : sample_status_names) status_names.append(std::string(x));
    m.attr("_status_names") = status_names;
    // The force parameters' keys (truth_forces.hpp force_parameters), each a keyword of relmc.propagate and
    // relmc.init and an attribute of _CaseArgs: tests/py/test_relmc_module.py checks the Python layer against them.
    py::list parameter_keys;
    for (const auto& x : force_parameters) parameter_keys.append(std::string(x.key));
    m.attr("_force_parameter_keys") = parameter_keys;
    static py::exception<input_error> input_exc(m, "InputError", PyExc_ValueError);
    static py::exception<prediction_error> prediction_exc(m, "PredictionError", PyExc_RuntimeError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const input_error& e) {
            PyErr_SetString(input_exc.ptr(), e.what());
        } catch (const study_error& e) {
            PyErr_SetString(input_exc.ptr(), e.what());
        } catch (const prediction_error& e) {
            PyErr_SetString(prediction_exc.ptr(), e.what());
        }
    });
    py::class_<case_args> case_args_class(m, "_CaseArgs");
    case_args_class.def(py::init<>())
        .def_readwrite("chief_keys", &case_args::chief_keys)
        .def_readwrite("chief_values", &case_args::chief_values)
        .def_readwrite("preset", &case_args::preset)
        .def_readwrite("mu", &case_args::mu)
        .def_readwrite("re", &case_args::re)
        .def_readwrite("j2", &case_args::j2)
        .def_property(
            "forces", [](const case_args& a) { return a.forces.names; },
            [](case_args& a, std::vector<std::string> v) { a.forces.names = std::move(v); })
        .def_property(
            "force_options", [](const case_args& a) { return a.forces.options; },
            [](case_args& a, std::vector<std::string> v) { a.forces.options = std::move(v); })
        .def_property(
            "epoch", [](const case_args& a) { return a.forces.epoch; },
            [](case_args& a, std::string v) { a.forces.epoch = std::move(v); })
        .def_readwrite("spacecraft", &case_args::spacecraft);
    for (std::size_t k = 0; k < force_parameters.size(); ++k) // the force parameters by key (truth_forces.hpp)
        case_args_class.def_property(
            force_parameters[k].key.data(), [k](const case_args& a) { return a.forces.parameters[k]; },
            [k](case_args& a, double v) { a.forces.parameters[k] = v; });
    m.def("propagate", &propagate, py::arg("model"), py::arg("case"), py::arg("deputies"), py::arg("times"),
          py::arg("velocity"), py::arg("output_velocity"), py::arg("options"), py::arg("threads"), py::arg("accuracy"),
          py::arg("integrator"), py::arg("rtol"), py::arg("out"));
    m.def("init", &init, py::arg("rule"), py::arg("case"), py::arg("deputies"), py::arg("velocity"),
          py::arg("param_keys"), py::arg("param_values"), py::arg("threads"));
    m.def("run", &run, py::arg("study_text"), py::arg("study_label"), py::arg("from_file"), py::arg("output"),
          py::arg("threads"), py::arg("force"), py::arg("resume"), py::arg("callback"), py::arg("meter"));
    // relmc run --threads' rule (case_values.hpp threads_violation), for relmc/__init__.py _threads: the count, or
    // InputError with the command's message.
    m.attr("_max_threads") = max_threads;
    m.def("_threads", [](const std::string& text) {
        if (const std::string why = threads_violation(text); !why.empty()) throw input_error("--threads: " + why);
        return std::stoi(text);
    });
    m.def("models", &models);
    m.def("rules", &rules);
    m.def("forces", &forces);
    // For relmc.open (relmc/_results.py): one open and close of a result file through the engine's journaling
    // driver finishes a commit that a killed writer left complete but not yet applied (hdf5_journal.hpp), which
    // h5py, reading without the driver, would see half made. Without HDF5's file lock, so that a file a live run
    // is writing opens too (the driver leaves a live writer's journal alone); a pending commit in a file without
    // write access is an error naming the file.
    m.def("_finish_checkpoint", [](const std::string& path) {
        h5::file f = h5::open_file_unlocked(path);
        h5::close(f);
    });
}
