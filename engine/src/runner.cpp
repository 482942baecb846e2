#include "relmc/engine/runner.hpp"

#include "relmc/engine/output_file.hpp"
#include "relmc/kernels/models.hpp"

#include <fmt/core.h>
#include <omp.h>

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

// Progress on stderr: a bar redrawn in place on a terminal, a plain line every few seconds otherwise.
class progress_meter {
  public:
    progress_meter(bool enabled, std::uint64_t total, std::uint64_t done)
        : enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0), total_(total), start_done_(done), done_(done),
          start_(clock::now()), last_(start_)
    {
    }

    void advance(std::uint64_t n)
    {
        done_ += n;
        if (!enabled_) return;
        const auto now = clock::now();
        const bool last = done_ >= total_;
        if (!last && now - last_ < (tty_ ? std::chrono::milliseconds(100) : std::chrono::seconds(5))) return;
        last_ = now;
        const double elapsed = std::chrono::duration<double>(now - start_).count();
        const double rate = elapsed > 0 ? static_cast<double>(done_ - start_done_) / elapsed : 0.0;
        const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
        const double frac = total_ ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
        if (tty_) {
            constexpr int width = 30;
            const int filled = static_cast<int>(frac * width);
            fmt::print(stderr, "\r[{}{}] {}/{} samples  {:.0f}/s  ETA {:.0f} s   ", std::string(filled, '#'),
                       std::string(width - filled, '.'), done_, total_, rate, eta);
            if (last) fmt::print(stderr, "\n");
        } else {
            fmt::print(stderr, "relmc: {}/{} samples ({:.0f} %), {:.0f} samples/s, ETA {:.0f} s\n", done_, total_,
                       100.0 * frac, rate, eta);
        }
        std::fflush(stderr);
    }

    void interrupted() const
    {
        if (enabled_ && tty_) fmt::print(stderr, "\n");
    }

  private:
    using clock = std::chrono::steady_clock;
    bool enabled_, tty_;
    std::uint64_t total_, start_done_, done_;
    clock::time_point start_, last_;
};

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

run_report run_study(const study& st, const run_options& opt, chunk_sink& sink)
{
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t N = st.total_samples;
    const std::uint64_t L = truth_batch_lanes;
    const std::uint64_t C = std::max<std::uint64_t>(L, (opt.chunk_samples + L - 1) / L * L);
    const std::uint64_t n_chunks = (N + C - 1) / C;

    run_report rep;
    rep.samples_total = N;
    rep.chunks_total = n_chunks;
    rep.model_stats = empty_model_statistics(st);
    // The error-vs-time statistics are merged by the sink (the result file), which owns them: the report keeps
    // the per-sample ones only, so that no second copy of T accumulators per (rule, model) exists.
    for (auto& per_rule : rep.model_stats)
        for (auto& m : per_rule) m.position_vs_time = time_series_accumulator();
    rep.drift_stats = empty_drift_statistics(st);
    sink.previous_statistics(rep.model_stats, rep.drift_stats);
    if (st.control.enabled) {
        rep.control_dv.assign(st.rules.size(), scalar_accumulator(statistics_precision_bits));
        sink.previous_control_statistics(rep.control_dv);
    }

    std::vector<bool> done = sink.completed_chunks(n_chunks);
    done.resize(n_chunks, false);
    std::vector<std::uint64_t> todo;
    std::uint64_t already = 0;
    for (std::uint64_t j = 0; j < n_chunks; ++j) {
        if (done[j])
            already += std::min(C, N - j * C);
        else
            todo.push_back(j);
    }
    rep.samples_done = already;

    const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
    rep.threads = threads;
    progress_meter meter(opt.progress, N, already);
    const force_model fm = study_forces(st);
    const truth_options topt = study_truth_options(st);
    const auto n_todo = static_cast<std::int64_t>(todo.size());
    std::exception_ptr failure;      // written under the critical section only
    std::atomic<bool> failed{false}; // read by every thread before it starts a chunk
    std::atomic<bool>& stop = g_stop;

#pragma omp parallel num_threads(threads) default(none)                                                                \
    shared(st, fm, topt, todo, n_todo, C, N, sink, rep, meter, failure, failed, stop)
    {
        truth_propagator prop(st.consts, fm, topt);
#pragma omp for schedule(dynamic, 1)
        for (std::int64_t q = 0; q < n_todo; ++q) {
            if (stop.load() || failed.load()) continue;
            const std::uint64_t j = todo[static_cast<std::size_t>(q)];
            const std::uint64_t first = j * C;
            const std::uint64_t count = std::min(C, N - first);
            try {
                chunk_result res = evaluate_chunk(st, first, count, prop);
                sink.prepare_chunk(j, res);
#pragma omp critical(relmc_run_output)
                {
                    try {
                        sink.write_chunk(j, res);
                        merge_into(rep.model_stats, res.model_stats);
                        merge_into(rep.drift_stats, res.drift_stats);
                        for (std::size_t r = 0; r < res.control.size(); ++r)
                            for (const control_record& cr : res.control[r])
                                if (cr.status == truth_status::ok) rep.control_dv[r].add(cr.dv_total);
                        rep.samples_done += count;
                        rep.samples_this_run += count;
                        rep.work += res.work;
                        meter.advance(count);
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
            sink.finish(rep.model_stats, rep.drift_stats, false);
        } catch (...) { // NOLINT(bugprone-empty-catch): the first failure is the one to report
        }
        std::rethrow_exception(failure);
    }
    rep.interrupted = rep.samples_done < N;
    if (rep.interrupted) meter.interrupted();
    sink.finish(rep.model_stats, rep.drift_stats, !rep.interrupted);
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rep;
}

std::string summary_table(const study& st, const run_report& rep)
{
    std::string s;
    s += fmt::format("Study {}: {} of {} samples, {} rules x {} models, {:.2f} s on {} threads\n", st.name,
                     rep.samples_done, rep.samples_total, st.rules.size(), st.models.size(), rep.seconds, rep.threads);
    s += "\nMaximum position error over the time grid, model vs truth [m] (median / p90 / max over the valid samples;\n"
         "invalid: status != 0 in the file: the truth hit the Earth or failed, no solution, or an unbound deputy)\n";
    s += fmt::format("  {:<16} {:<18} {:>8} {:>10} {:>10} {:>10} {:>12}\n", "rule", "model", "valid", "median", "p90",
                     "max", "median norm.");
    for (std::size_t r = 0; r < st.rules.size(); ++r)
        for (std::size_t m = 0; m < st.models.size(); ++m) {
            const auto& a = rep.model_stats[r][m].position[0];
            const auto& n = rep.model_stats[r][m].position[3];
            s += fmt::format("  {:<16} {:<18} {:>8} {:>10} {:>10} {:>10} {:>12}\n", st.rules[r]->name,
                             st.models[m]->name, a.count(), fmt_g(a.quantile(0.5)), fmt_g(a.quantile(0.9)),
                             fmt_g(a.max()), fmt_g(n.quantile(0.5)));
        }
    s += "\nFormation drift under truth: rates per revolution (median over the valid samples; columns d_raan_rate,\n"
         "d_arglat_rate, d_mean_anomaly_rate, along_track_rate, max_separation_rate of the truth table)\n";
    s += fmt::format("  {:<16} {:>17} {:>17} {:>17} {:>17} {:>17}\n", "rule", "dOmega [rad/rev]", "d(M+w) [rad/rev]",
                     "dM [rad/rev]", "along [m/rev]", "max sep [m/rev]");
    for (std::size_t r = 0; r < st.rules.size(); ++r) {
        const auto& d = rep.drift_stats[r].rates;
        s += fmt::format("  {:<16} {:>17} {:>17} {:>17} {:>17} {:>17}\n", st.rules[r]->name,
                         fmt_g(d[0].quantile(0.5)), fmt_g(d[1].quantile(0.5)), fmt_g(d[2].quantile(0.5)),
                         fmt_g(d[3].quantile(0.5)), fmt_g(d[4].quantile(0.5)));
    }
    if (st.control.enabled && !rep.control_dv.empty()) {
        s += fmt::format("\nHou sec. 4 loose control: one maneuver every {} revolutions{} (total delta-v per sample "
                         "[m/s], samples with truth status ok; paper: 0.0944 m/s for its 5000-revolution case)\n",
                         st.control.every_revs, st.control.apply ? "" : ", NOT applied (maneuvers only recorded)");
        s += fmt::format("  {:<16} {:>8} {:>12} {:>12} {:>12} {:>12}\n", "rule", "samples", "mean", "min", "median",
                         "max");
        for (std::size_t r = 0; r < st.rules.size(); ++r) {
            const auto& a = rep.control_dv[r];
            s += fmt::format("  {:<16} {:>8} {:>12} {:>12} {:>12} {:>12}\n", st.rules[r]->name, a.count(),
                             fmt_g4(a.mean()), fmt_g4(a.min()), fmt_g4(a.quantile(0.5)), fmt_g4(a.max()));
        }
    }
    return s;
}

} // namespace relmc
