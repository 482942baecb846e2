#include "relmc/engine/run/runner.hpp"

#include "relmc/engine/results/output_file.hpp"
#include "relmc/engine/run/progress_meter.hpp"
#include "relmc/kernels/core/models.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace relmc {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int)
{
    if (g_stop.exchange(true)) {
        discard_partial_output(); // a file still under construction never appears under the output's name
        std::_Exit(130);
    }
}

std::string fmt_g(double v)
{
    return std::isfinite(v) ? fmt::format("{:.3g}", v) : std::string("-");
}

std::string fmt_g4(double v)
{
    return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("-");
}

} // namespace

std::atomic<bool>& stop_requested() noexcept
{
    return g_stop;
}

void install_stop_handlers()
{
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
}

std::uint64_t study_chunk_samples(const study& st) noexcept
{
    return st.control.enabled ? truth_batch_lanes : run_options{}.chunk_samples;
}

std::uint64_t rounded_chunk_samples(std::uint64_t requested) noexcept
{
    const std::uint64_t L = truth_batch_lanes;
    return std::max<std::uint64_t>(L, (requested + L - 1) / L * L);
}

run_plan plan_run(const study& st, const run_options& opt, chunk_sink& sink)
{
    const std::uint64_t N = st.total_samples;
    run_plan plan;
    plan.chunk_samples = rounded_chunk_samples(opt.chunk_samples);
    const std::uint64_t C = plan.chunk_samples;
    const std::uint64_t n_chunks = (N + C - 1) / C;

    run_report& rep = plan.report;
    rep.samples_total = N;
    rep.chunks_total = n_chunks;
    // Every statistic is merged by the sink (the result file), which owns them and, resumed, restores them from
    // the file: the report takes them from it at the end (finish_run).
    std::vector<bool> done = sink.completed_chunks(n_chunks);
    done.resize(n_chunks, false);
    for (std::uint64_t j = 0; j < n_chunks; ++j) {
        if (!opt.shard.owns(j)) continue;
        const std::uint64_t count = std::min(C, N - j * C);
        plan.shard_samples += count;
        if (done[j])
            rep.samples_done += count;
        else
            plan.todo.push_back(j);
    }
    rep.threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
    return plan;
}

std::uint64_t chunk_first_sample(const run_plan& plan, std::uint64_t chunk) noexcept
{
    return chunk * plan.chunk_samples;
}

std::uint64_t chunk_sample_count(const run_plan& plan, std::uint64_t chunk) noexcept
{
    return std::min(plan.chunk_samples, plan.report.samples_total - chunk_first_sample(plan, chunk));
}

chunk_summary summarize_chunk(const chunk_result& res)
{
    return {res.count, res.work};
}

void add_chunk(run_report& rep, const chunk_summary& s)
{
    rep.samples_done += s.count;
    rep.samples_this_run += s.count;
    rep.work += s.work;
}

void finish_run(run_plan& plan, chunk_sink& sink, std::chrono::steady_clock::time_point t0)
{
    run_report& rep = plan.report;
    rep.interrupted = rep.samples_done < plan.shard_samples;
    // A shard's part file stays unfinalized: `relmc merge` finalizes the joined file.
    sink.finish(!rep.interrupted && plan.shard_samples == rep.samples_total);
    rep.statistics = sink.statistics();
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

run_report run_study(const study& st, const run_options& opt, chunk_sink& sink)
{
    const auto t0 = std::chrono::steady_clock::now();
    run_plan plan = plan_run(st, opt, sink);
    run_report& rep = plan.report;
    const int threads = rep.threads;
    progress_meter meter(opt.progress, plan.shard_samples, rep.samples_done);
    const force_model fm = study_forces(st);
    const truth_options topt = study_truth_options(st);
    const std::vector<std::uint64_t>& todo = plan.todo;
    const auto n_todo = static_cast<std::int64_t>(todo.size());
    std::exception_ptr failure;      // written under the critical section only
    std::atomic<bool> failed{false}; // read by every thread before it starts a chunk
    std::atomic<bool>& stop = g_stop;

#pragma omp parallel num_threads(threads) default(none)                                                                \
    shared(st, fm, topt, todo, n_todo, plan, sink, rep, meter, failure, failed, stop)
    {
        truth_propagator prop(st.consts, fm, topt);
#pragma omp for schedule(dynamic, 1)
        for (std::int64_t q = 0; q < n_todo; ++q) {
            if (stop.load() || failed.load()) continue;
            const std::uint64_t j = todo[static_cast<std::size_t>(q)];
            try {
                chunk_result res = evaluate_chunk(st, chunk_first_sample(plan, j), chunk_sample_count(plan, j), prop);
                const chunk_summary summary = summarize_chunk(res);
                sink.prepare_chunk(j, res);
#pragma omp critical(relmc_run_output)
                {
                    try {
                        sink.write_chunk(j, res);
                        add_chunk(rep, summary);
                        meter.advance(summary.count);
                    } catch (...) {
                        if (!failure) failure = std::current_exception();
                        failed = true;
                    }
                }
            } catch (...) {
#pragma omp critical(relmc_run_output)
                {
                    if (!failure) failure = std::current_exception();
                    failed = true;
                }
            }
        }
    }
    if (failure) {
        // Keep what is complete: close the sink (checkpoint, flush, close) before reporting the failure.
        try {
            sink.finish(false);
        } catch (...) { // NOLINT(bugprone-empty-catch): the first failure is the one to report
        }
        std::rethrow_exception(failure);
    }
    finish_run(plan, sink, t0);
    if (rep.interrupted) meter.interrupted();
    return rep;
}

std::string summary_table(const study& st, const run_report& rep)
{
    std::string s;
    s += fmt::format("Study {}: {} of {} samples, {} rules x {} models, {:.2f} s on {} threads\n", st.name,
                     rep.samples_done, rep.samples_total, st.rules.size(), st.models.size(), rep.seconds, rep.threads);
    for (std::size_t m = 0; m < st.models.size(); ++m)
        if (!st.models[m]->options.empty())
            s += fmt::format("Model {}\n", model_with_options(*st.models[m], st.options_of(m)));
    s += "\nMaximum position error over the time grid, model vs truth [m] (median / p90 / max over the valid samples;\n"
         "invalid: status != 0 in the file: the truth hit the Earth or failed, no solution, an unbound deputy, or the\n"
         "chief outside the model's domain)\n";
    s += fmt::format("  {:<16} {:<18} {:>8} {:>10} {:>10} {:>10} {:>12}\n", "rule", "model", "valid", "median", "p90",
                     "max", "median norm.");
    const result_statistics& stats = rep.statistics;
    if (stats.truth.size() != st.rules.size()) return s; // a sink without statistics
    for (std::size_t r = 0; r < st.rules.size(); ++r)
        for (std::size_t m = 0; m < st.models.size(); ++m) {
            const auto& a = stats.of_model(r, m)[model_column::pos_err_max];
            const auto& n = stats.of_model(r, m)[model_column::pos_err_norm_max];
            s += fmt::format("  {:<16} {:<18} {:>8} {:>10} {:>10} {:>10} {:>12}\n", st.rules[r]->name,
                             st.models[m]->name, a.count(), fmt_g(a.quantile(0.5)), fmt_g(a.quantile(0.9)),
                             fmt_g(a.max()), fmt_g(n.quantile(0.5)));
        }
    constexpr std::array drift_columns{truth_column::d_raan_rate, truth_column::d_arglat_rate,
                                       truth_column::d_mean_anomaly_rate, truth_column::along_track_rate,
                                       truth_column::max_separation_rate};
    std::string names; // the first on the heading's first line
    for (std::size_t i = 0; i < drift_columns.size(); ++i)
        names += std::string(i == 0 ? "" : i == 1 ? ",\n" : ", ") + column(drift_columns[i]).name;
    s += fmt::format("\nFormation drift under truth: rates per revolution (median over the valid samples; columns {} "
                     "of the truth table)\n",
                     names);
    s += fmt::format("  {:<16} {:>17} {:>17} {:>17} {:>17} {:>17}\n", "rule", "dOmega [rad/rev]", "d(M+w) [rad/rev]",
                     "dM [rad/rev]", "along [m/rev]", "max sep [m/rev]");
    for (std::size_t r = 0; r < st.rules.size(); ++r) {
        s += fmt::format("  {:<16}", st.rules[r]->name);
        for (truth_column c : drift_columns) s += fmt::format(" {:>17}", fmt_g(stats.truth[r][c].quantile(0.5)));
        s += "\n";
    }
    if (st.control.enabled && stats.control.size() == st.rules.size()) {
        s += fmt::format("\nHou sec. 4 loose control: one maneuver every {} revolutions{} (total delta-v per sample "
                         "[m/s], samples with truth status ok; paper: 0.0944 m/s for its 5000-revolution case)\n",
                         st.control.every_revs, st.control.apply ? "" : ", NOT applied (maneuvers only recorded)");
        s += fmt::format("  {:<16} {:>8} {:>12} {:>12} {:>12} {:>12}\n", "rule", "samples", "mean", "min", "median",
                         "max");
        for (std::size_t r = 0; r < st.rules.size(); ++r) {
            const auto& a = stats.control[r][control_column::dv_total];
            s += fmt::format("  {:<16} {:>8} {:>12} {:>12} {:>12} {:>12}\n", st.rules[r]->name, a.count(),
                             fmt_g4(a.mean()), fmt_g4(a.min()), fmt_g4(a.quantile(0.5)), fmt_g4(a.max()));
        }
    }
    return s;
}

} // namespace relmc
