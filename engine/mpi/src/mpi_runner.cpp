#include "relmc/mpi/mpi_runner.hpp"

#include "relmc/engine/evaluate/trajectory_selection.hpp"
#include "relmc/engine/run/chunk_wire.hpp"
#include "relmc/engine/run/progress_meter.hpp"

#include <fmt/core.h>
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

namespace relmc::mpi {

namespace {

// Messages between the compute ranks and the writer (rank 0). Each request gets exactly one answer, grant or none;
// once rank 0 has answered none it grants nothing more (no chunks left, a stop, or a failure).
enum message_tag : int {
    tag_request = 1, //!< compute rank -> 0: a thread wants a chunk
    tag_grant,       //!< 0 -> compute rank: compute chunk j (one word)
    tag_none,        //!< 0 -> compute rank: no more chunks
    tag_result,      //!< compute rank -> 0: a finished chunk (chunk_wire.hpp)
    tag_stop,        //!< compute rank -> 0: this rank got SIGINT / SIGTERM; 0 -> compute rank: the run stops
    tag_error,       //!< compute rank -> 0: a chunk failed (the message text)
    tag_finished,    //!< compute rank -> 0: every thread done, every result sent
    tag_outcome,     //!< 0 -> compute rank: the run is over (exit code of rank 0)
};

void check(int rc, const char* call)
{
    if (rc == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, text, &len);
    throw std::runtime_error(fmt::format("MPI: {} failed: {}", call, std::string(text, static_cast<std::size_t>(len))));
}

// Wakes a rank's message loop as soon as its own compute threads leave it something to do (a request, a result, an
// error, the end of their work), so that the loop can sleep long between MPI polls without delaying them.
class doorbell {
  public:
    void ring()
    {
        {
            const std::lock_guard lock(mutex_);
            rung_ = true;
        }
        ready_.notify_one();
    }
    // Returns when rung (at once if rung since the last wait) or after d.
    void wait(std::chrono::microseconds d)
    {
        std::unique_lock lock(mutex_);
        ready_.wait_for(lock, d, [&] { return rung_; });
        rung_ = false;
    }

  private:
    std::mutex mutex_;
    std::condition_variable ready_;
    bool rung_ = false;
};

// Waits sleep instead of spinning inside MPI: the rank's compute threads need the core. The idle sleep of a rank's
// message loop: 50 us after activity, doubling while nothing happens up to 10 ms, cut short by the rank's doorbell.
// What then waits for an MPI poll is a message from another rank: a grant (hidden by each thread's reserve,
// remote_exchange), a request or result at rank 0 (the requester has its reserve), the end-of-run handshake (at most
// one interval per side). Every wake-up of a loop is a context switch away from the core's compute thread, which costs
// it more than the switch itself on a virtual machine: 64 ranks on 2 cores (the oversubscribed benchmark) would
// spend the cores waking up at shorter intervals.
class idle_backoff {
  public:
    void busy() noexcept { wait_ = min_wait; }
    // Sleeps the current interval (at most `cap`), then doubles it.
    void idle(doorbell* bell = nullptr, std::chrono::microseconds cap = std::chrono::microseconds::max())
    {
        const std::chrono::microseconds d = std::min(wait_, cap);
        if (bell != nullptr)
            bell->wait(d);
        else
            std::this_thread::sleep_for(d);
        wait_ = std::min(2 * wait_, max_wait);
    }

  private:
    static constexpr std::chrono::microseconds min_wait{50}, max_wait{10000};
    std::chrono::microseconds wait_ = min_wait;
};

// The longest sleep between polls while a message is moving: a large message moves in fragments, each needing a
// poll on both sides (Open MPI's shared-memory transport without single-copy support).
constexpr std::chrono::microseconds sending_poll{1000};

// Completes one request, polling with sleeps of at most sending_poll: a blocking MPI call would spin on the core.
void wait_for(MPI_Request& r)
{
    idle_backoff backoff;
    for (;;) {
        int done = 0;
        check(MPI_Test(&r, &done, MPI_STATUS_IGNORE), "MPI_Test");
        if (done) return;
        backoff.idle(nullptr, sending_poll);
    }
}

int word_count(std::size_t n)
{
    if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        throw std::runtime_error(fmt::format("MPI: a chunk message of {} words is too large for one MPI message", n));
    return static_cast<int>(n);
}

void send_words(std::span<const std::uint64_t> w, int dest, int tag)
{
    MPI_Request r = MPI_REQUEST_NULL;
    check(MPI_Isend(w.data(), word_count(w.size()), MPI_UINT64_T, dest, tag, MPI_COMM_WORLD, &r), "MPI_Isend");
    wait_for(r);
}

void send_word(std::uint64_t v, int dest, int tag)
{
    send_words(std::span<const std::uint64_t>(&v, 1), dest, tag);
}

void send_text(const std::string& s, int dest, int tag)
{
    MPI_Request r = MPI_REQUEST_NULL;
    check(MPI_Isend(s.data(), word_count(s.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD, &r), "MPI_Isend");
    wait_for(r);
}

// A message waiting from `source` (MPI_ANY_SOURCE: any rank), if there is one.
std::optional<MPI_Status> poll(int source)
{
    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
    if (!flag) return std::nullopt;
    return st;
}

std::vector<std::uint64_t> receive_words(const MPI_Status& st)
{
    int n = 0;
    check(MPI_Get_count(&st, MPI_UINT64_T, &n), "MPI_Get_count");
    std::vector<std::uint64_t> w(static_cast<std::size_t>(n));
    MPI_Request r = MPI_REQUEST_NULL;
    check(MPI_Irecv(w.data(), n, MPI_UINT64_T, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, &r), "MPI_Irecv");
    wait_for(r);
    return w;
}

std::string receive_text(const MPI_Status& st)
{
    int n = 0;
    check(MPI_Get_count(&st, MPI_CHAR, &n), "MPI_Get_count");
    std::string s(static_cast<std::size_t>(n), '\0');
    MPI_Request r = MPI_REQUEST_NULL;
    check(MPI_Irecv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, &r), "MPI_Irecv");
    wait_for(r);
    return s;
}

template <class T> void broadcast(T* data, int n, MPI_Datatype type)
{
    MPI_Request r = MPI_REQUEST_NULL;
    check(MPI_Ibcast(data, n, type, 0, MPI_COMM_WORLD, &r), "MPI_Ibcast");
    wait_for(r);
}

// What rank 0 tells the compute ranks before the run: the study (as text: ranks need not see the study file) and
// the chunk size, or that its set-up failed.
struct run_setup {
    bool ok = false;
    std::uint64_t chunk_samples = 0;
    int gzip_level = 0; //!< [-] the result file's deflate level: compute ranks filter their chunks at it
    std::string study_text, study_file;
};

void broadcast_setup(run_setup& s)
{
    std::array<std::uint64_t, 5> head{s.ok ? 1U : 0U, s.chunk_samples, static_cast<std::uint64_t>(s.gzip_level),
                                      s.study_text.size(), s.study_file.size()};
    broadcast(head.data(), static_cast<int>(head.size()), MPI_UINT64_T);
    s.ok = head[0] != 0;
    if (!s.ok) return;
    s.chunk_samples = head[1];
    s.gzip_level = static_cast<int>(head[2]);
    s.study_text.resize(head[3]);
    s.study_file.resize(head[4]);
    broadcast(s.study_text.data(), word_count(s.study_text.size()), MPI_CHAR);
    broadcast(s.study_file.data(), word_count(s.study_file.size()), MPI_CHAR);
}

// Where a rank's compute threads get chunk indices and leave finished chunks. Each implementation rings the
// doorbell whenever it leaves the rank's message loop something to do.
class chunk_exchange {
  public:
    virtual ~chunk_exchange() = default;
    [[nodiscard]] virtual std::optional<std::uint64_t> next() = 0;
    virtual void deliver(chunk_data&& data, chunk_summary&& summary) = 0;
    virtual void fail(std::exception_ptr e) = 0;
    [[nodiscard]] doorbell& bell() noexcept { return bell_; }

  private:
    doorbell bell_;
};

// The rank's OpenMP threads, each with its own propagator, compute chunks until the exchange has none left. Each
// chunk's HDF5 chunks are filtered here, at the file's deflate level, so that the writer only stores them.
void compute_chunks(const study& st, const result_layout& layout, int gzip_level, int threads, chunk_exchange& ex)
{
    const force_model fm = study_forces(st);
    const truth_options topt = study_truth_options(st);
#pragma omp parallel num_threads(threads) default(none) shared(st, layout, gzip_level, fm, topt, ex)
    {
        try {
            truth_propagator prop(st.consts, fm, topt);
            while (const auto j = ex.next()) {
                chunk_result res = evaluate_chunk(st, layout.chunk_first(*j), layout.chunk_length(*j), prop);
                chunk_summary summary = summarize_chunk(res);
                chunk_data data = to_chunk_data(st, layout, *j, res);
                filter_result_chunks(layout, gzip_level, data);
                ex.deliver(std::move(data), std::move(summary));
            }
        } catch (...) {
            ex.fail(std::current_exception());
        }
    }
}

std::string what(std::exception_ptr e)
{
    try {
        std::rethrow_exception(e);
    } catch (const std::exception& x) {
        return x.what();
    } catch (...) {
        return "unknown error";
    }
}

std::uint64_t table_rows(const result_layout& l, std::uint64_t samples)
{
    const std::uint64_t per_sample =
        1 + l.rules.size() * (l.models.size() + 1) + (l.control_slots > 0 ? l.rules.size() * (1 + l.control_slots) : 0);
    return samples * per_sample;
}

// --- compute ranks ------------------------------------------------------------------------------------------

// A compute rank's exchange: threads queue requests and results; the rank's main thread (run_compute_rank) sends
// them to rank 0 and hands back its grants. Each thread keeps one grant in reserve: its first call asks for two
// chunks, every later one for the one it takes, so that a thread finds its next chunk waiting instead of waiting
// for the round trip to rank 0 (both message loops sleep up to 10 ms between polls, and rank 0 may be writing).
class remote_exchange final : public chunk_exchange {
  public:
    explicit remote_exchange(int threads) : unprimed_(threads) {}

    std::optional<std::uint64_t> next() override
    {
        if (stop_requested().load()) return std::nullopt;
        std::unique_lock lock(mutex_);
        wanted_ += unprimed_ > 0 ? 2 : 1;
        unprimed_ = std::max(0, unprimed_ - 1);
        bell().ring();
        ready_.wait(lock, [&] { return !grants_.empty() || no_more_; });
        if (grants_.empty()) return std::nullopt;
        const std::uint64_t j = grants_.front();
        grants_.pop_front();
        return j;
    }
    void deliver(chunk_data&& data, chunk_summary&& summary) override
    {
        std::vector<std::uint64_t> msg = pack_chunk(data, summary);
        {
            const std::lock_guard lock(mutex_);
            outbox_.push_back(std::move(msg));
        }
        bell().ring();
    }
    void fail(std::exception_ptr e) override
    {
        {
            const std::lock_guard lock(mutex_);
            if (error_.empty()) error_ = what(e);
        }
        bell().ring();
    }

    // Main thread: what the compute threads queued since the last call.
    struct pending {
        int requests = 0;
        std::deque<std::vector<std::uint64_t>> results;
        std::string error;
    };
    pending take()
    {
        const std::lock_guard lock(mutex_);
        pending p{wanted_, std::move(outbox_), std::move(error_)};
        wanted_ = 0;
        outbox_.clear();
        error_.clear();
        return p;
    }
    void grant(std::uint64_t j)
    {
        {
            const std::lock_guard lock(mutex_);
            grants_.push_back(j);
        }
        ready_.notify_one();
    }
    void no_more()
    {
        {
            const std::lock_guard lock(mutex_);
            no_more_ = true;
        }
        ready_.notify_all();
    }

  private:
    std::mutex mutex_;
    std::condition_variable ready_;
    int unprimed_; //!< threads that have not asked yet (each asks for its reserve once)
    int wanted_ = 0;
    std::deque<std::uint64_t> grants_;
    bool no_more_ = false;
    std::deque<std::vector<std::uint64_t>> outbox_;
    std::string error_;
};

struct sending {
    std::vector<std::uint64_t> words;
    MPI_Request request = MPI_REQUEST_NULL;
};

} // namespace

bool launched_by_mpi() noexcept
{
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"})
        if (std::getenv(v) != nullptr) return true;
    return false;
}

std::string library_description()
{
    char text[MPI_MAX_LIBRARY_VERSION_STRING];
    int len = 0;
    MPI_Get_library_version(text, &len);
    std::string s(text, static_cast<std::size_t>(len));
    if (const auto nl = s.find_first_of("\r\n"); nl != std::string::npos) s.resize(nl);
    if (const auto comma = s.find(','); comma != std::string::npos) s.resize(comma);
    return fmt::format("MPI {}.{} ({})", MPI_VERSION, MPI_SUBVERSION, s);
}

session::session()
{
    if (!launched_by_mpi()) return;
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    initialized_ = true;
    // Errors come back as codes (and become exceptions, check()), not as an abort of the whole job.
    check(MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
    if (provided < MPI_THREAD_FUNNELED)
        throw std::runtime_error("MPI: the library does not support MPI_THREAD_FUNNELED (one thread calling MPI while "
                                 "others compute), which relmc needs");
    check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

session::~session()
{
    if (initialized_) MPI_Finalize();
}

setup_guard::~setup_guard()
{
    if (released_ || !session_.parallel()) return;
    run_setup failed; // ok = false: the compute ranks end (rank 0 reports what went wrong)
    try {
        broadcast_setup(failed);
    } catch (...) { // NOLINT(bugprone-empty-catch): the set-up error is the one to report
    }
}

int run_compute_rank(const session& s, int threads)
{
    (void)s;
    run_setup setup;
    broadcast_setup(setup);
    if (!setup.ok) return 0; // rank 0 reports its set-up error and sets the job's exit code
    const study st = with_trajectory_selection(parse_study_text(setup.study_text, setup.study_file));
    const result_layout layout = study_result_layout(st, setup.chunk_samples);
    const int n_threads = threads > 0 ? threads : omp_get_max_threads();
    remote_exchange ex(n_threads);
    std::atomic<bool> computing{true};
    std::thread compute([&] {
        compute_chunks(st, layout, setup.gzip_level, n_threads, ex);
        computing = false;
        ex.bell().ring();
    });
    std::deque<sending> in_flight;
    bool stop_sent = false, finished_sent = false;
    std::optional<std::uint64_t> outcome;
    idle_backoff backoff;
    try {
        while (!outcome) {
            bool busy = false;
            const bool all_computed = !computing.load(); // read before the queue is drained: nothing comes after it
            remote_exchange::pending p = ex.take();
            for (int i = 0; i < p.requests; ++i) send_word(0, 0, tag_request);
            for (auto& words : p.results) {
                sending& out = in_flight.emplace_back();
                out.words = std::move(words);
                check(MPI_Isend(out.words.data(), word_count(out.words.size()), MPI_UINT64_T, 0, tag_result,
                                MPI_COMM_WORLD, &out.request),
                      "MPI_Isend");
            }
            if (!p.error.empty()) send_text(p.error, 0, tag_error);
            if (stop_requested().load() && !stop_sent) {
                send_word(0, 0, tag_stop);
                stop_sent = true;
            }
            busy = p.requests > 0 || !p.results.empty();
            while (!in_flight.empty()) {
                int done = 0;
                check(MPI_Test(&in_flight.front().request, &done, MPI_STATUS_IGNORE), "MPI_Test");
                if (!done) break;
                in_flight.pop_front();
            }
            while (const auto st0 = poll(0)) {
                busy = true;
                const std::vector<std::uint64_t> w = receive_words(*st0);
                if (st0->MPI_TAG == tag_grant && !w.empty())
                    ex.grant(w[0]);
                else if (st0->MPI_TAG == tag_none)
                    ex.no_more();
                else if (st0->MPI_TAG == tag_stop)
                    stop_requested() = true; // the run stops: the reserved grants are not started
                else if (st0->MPI_TAG == tag_outcome && !w.empty())
                    outcome = w[0];
            }
            if (all_computed && p.results.empty() && in_flight.empty() && !finished_sent) {
                send_word(0, 0, tag_finished);
                finished_sent = true;
            }
            // While a result is being sent, poll at least every sending_poll: each poll moves its fragments on.
            if (busy)
                backoff.busy();
            else
                backoff.idle(&ex.bell(), in_flight.empty() ? std::chrono::microseconds::max() : sending_poll);
        }
    } catch (...) {
        ex.no_more();
        compute.join();
        throw;
    }
    compute.join();
    // The job's exit code is rank 0's (an interruption, a failure); a compute rank that reached the end in order
    // exits 0 so that the launcher does not end rank 0 before it has reported.
    return 0;
}

// --- the writer rank ----------------------------------------------------------------------------------------

namespace {

// Rank 0's exchange: its own threads take chunks from the plan's queue directly and leave them for the writer.
class local_exchange final : public chunk_exchange {
  public:
    explicit local_exchange(const std::vector<std::uint64_t>& todo) : todo_(todo.begin(), todo.end()) {}

    std::optional<std::uint64_t> next() override
    {
        if (stop_requested().load()) return std::nullopt;
        return grant();
    }
    void deliver(chunk_data&& data, chunk_summary&& summary) override
    {
        {
            const std::lock_guard lock(mutex_);
            done_.push_back(wire_chunk{std::move(data), std::move(summary)});
        }
        bell().ring();
    }
    void fail(std::exception_ptr e) override
    {
        {
            const std::lock_guard lock(mutex_);
            if (!failure_) failure_ = e;
            granting_ = false;
        }
        bell().ring();
    }

    // A chunk for any rank; none once stopped or failed.
    std::optional<std::uint64_t> grant()
    {
        const std::lock_guard lock(mutex_);
        if (!granting_ || todo_.empty()) return std::nullopt;
        const std::uint64_t j = todo_.front();
        todo_.pop_front();
        return j;
    }
    void stop_granting()
    {
        const std::lock_guard lock(mutex_);
        granting_ = false;
    }
    std::deque<wire_chunk> take_done()
    {
        const std::lock_guard lock(mutex_);
        std::deque<wire_chunk> d = std::move(done_);
        done_.clear();
        return d;
    }
    std::exception_ptr failure()
    {
        const std::lock_guard lock(mutex_);
        return failure_;
    }

  private:
    std::mutex mutex_;
    std::deque<std::uint64_t> todo_;
    bool granting_ = true;
    std::deque<wire_chunk> done_;
    std::exception_ptr failure_;
};

// Rank 0's loop: the chunks of its own threads and the compute ranks' messages (requests, results, stops, errors,
// ends) until every rank has finished; each chunk is appended to the sink in the order it arrives.
class writer_loop {
  public:
    writer_loop(const session& s, result_sink& sink, run_report& rep, local_exchange& ex, progress_meter& meter,
                writer_stats& stats, const std::atomic<bool>& computing)
        : s_(s), sink_(sink), layout_(sink.writer().layout()), rep_(rep), ex_(ex), meter_(meter), stats_(stats),
          computing_(computing)
    {
    }

    void run()
    {
        for (;;) {
            bool busy = false;
            if (stop_requested().load() && !stop_told_) {
                // Chunks in progress finish; the compute ranks' reserved grants (remote_exchange) must not start.
                ex_.stop_granting();
                for (int r = 1; r < s_.size(); ++r) send_word(0, r, tag_stop);
                stop_told_ = true;
            }
            const bool all_computed = !computing_.load();
            for (const wire_chunk& c : ex_.take_done()) {
                append(c, false);
                busy = true;
            }
            while (const auto st0 = poll(MPI_ANY_SOURCE)) {
                busy = true;
                handle(*st0);
            }
            if (all_computed && finished_ == s_.size() - 1) {
                for (const wire_chunk& c : ex_.take_done()) append(c, false);
                break;
            }
            if (busy)
                backoff_.busy();
            else
                backoff_.idle(&ex_.bell());
        }
    }

  private:
    // One chunk into the sink and the report (after a failure, results are drained but not written).
    void append(const wire_chunk& c, bool remote)
    {
        if (ex_.failure()) return;
        const auto w0 = std::chrono::steady_clock::now();
        try {
            sink_.write_converted(c.data);
            add_chunk(rep_, c.summary);
        } catch (...) {
            ex_.fail(std::current_exception());
            return;
        }
        stats_.write_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        ++stats_.chunks;
        stats_.remote_chunks += remote ? 1 : 0;
        stats_.rows += table_rows(layout_, c.data.size());
        meter_.advance(c.summary.count);
    }

    // One message of a compute rank.
    void handle(const MPI_Status& st0)
    {
        const int from = st0.MPI_SOURCE;
        switch (st0.MPI_TAG) {
        case tag_request: {
            (void)receive_words(st0);
            if (const auto j = ex_.grant())
                send_word(*j, from, tag_grant);
            else
                send_word(0, from, tag_none);
            break;
        }
        case tag_result: {
            const std::vector<std::uint64_t> w = receive_words(st0);
            if (ex_.failure()) break;
            const auto w0 = std::chrono::steady_clock::now();
            wire_chunk c = unpack_chunk(w, layout_);
            stats_.write_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
            append(c, true);
            break;
        }
        case tag_stop:
            (void)receive_words(st0);
            stop_requested() = true;
            ex_.stop_granting();
            break;
        case tag_error: {
            const std::string why = receive_text(st0);
            ex_.fail(std::make_exception_ptr(std::runtime_error(fmt::format("MPI rank {}: {}", from, why))));
            break;
        }
        case tag_finished:
            (void)receive_words(st0);
            ++finished_;
            break;
        default:
            (void)receive_words(st0);
            break;
        }
    }

    const session& s_;
    result_sink& sink_;
    const result_layout& layout_;
    run_report& rep_;
    local_exchange& ex_;
    progress_meter& meter_;
    writer_stats& stats_;
    const std::atomic<bool>& computing_;
    int finished_ = 0;       //!< compute ranks that reported the end
    bool stop_told_ = false; //!< the compute ranks were told to stop
    idle_backoff backoff_;
};

// The run's end on rank 0: the file closed (what is complete kept) and the outcome told to every compute rank (1 a
// failure, rethrown here; 130 an interruption; 0).
void finish_writer_run(const session& s, run_plan& plan, result_sink& sink, local_exchange& ex, progress_meter& meter,
                       std::chrono::steady_clock::time_point t0)
{
    auto tell_outcome = [&](std::uint64_t code) {
        for (int r = 1; r < s.size(); ++r) send_word(code, r, tag_outcome);
    };
    if (const std::exception_ptr failure = ex.failure()) {
        // Keep what is complete: close the file (checkpoint, flush, close) before reporting the failure.
        try {
            sink.finish(false);
        } catch (...) { // NOLINT(bugprone-empty-catch): the first failure is the one to report
        }
        tell_outcome(1);
        std::rethrow_exception(failure);
    }
    try {
        finish_run(plan, sink, t0);
    } catch (...) {
        tell_outcome(1);
        throw;
    }
    if (plan.report.interrupted) meter.interrupted();
    tell_outcome(plan.report.interrupted ? 130 : 0);
}

} // namespace

run_report run_writer_rank(const session& s, setup_guard& guard, const study& st, const run_options& opt,
                           result_sink& sink, writer_stats& stats)
{
    const auto t0 = std::chrono::steady_clock::now();
    run_plan plan = plan_run(st, opt, sink);
    run_report& rep = plan.report;
    {
        run_setup setup{true, plan.chunk_samples, sink.writer().gzip_level(), st.text, st.file};
        broadcast_setup(setup);
        guard.release();
    }
    const result_layout& layout = sink.writer().layout();
    progress_meter meter(opt.progress, plan.shard_samples, rep.samples_done);
    stats.ranks = s.size();
    local_exchange ex(plan.todo);
    std::atomic<bool> computing{true};
    std::thread compute([&] {
        compute_chunks(st, layout, sink.writer().gzip_level(), rep.threads, ex);
        computing = false;
        ex.bell().ring();
    });
    try {
        writer_loop(s, sink, rep, ex, meter, stats, computing).run();
    } catch (...) {
        ex.fail(std::current_exception());
        compute.join();
        try {
            sink.finish(false);
        } catch (...) { // NOLINT(bugprone-empty-catch): the first failure is the one to report
        }
        throw; // MPI itself failed: the compute ranks cannot be told; the launcher ends them
    }
    compute.join();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    finish_writer_run(s, plan, sink, ex, meter, t0);
    return rep;
}

} // namespace relmc::mpi
