// The machine's own ceilings, for the roofline of the analytic kernels and the thread scaling of the truth
// (docs/performance-bounds.md): peak FMA throughput and copy / triad bandwidth at cache and memory sizes, each on 1
// and 2 threads in the same run, so that a 2-thread figure can be read against what the machine itself scales by.
//
// bm_fma/<threads>: each thread updates 16 independent 8-lane vectors (64-byte GCC vectors: one AVX-512 FMA each
//   under -march with AVX-512F; two AVX2 FMAs otherwise) by acc = acc * m + a, 16 chains so that the FMA latency is
//   hidden. Counter flops/s = 2 flops per lane and FMA, all threads, per wall-clock second.
// bm_div_latency, bm_div_throughput: 8-lane division (vdivpd), one dependent chain acc = c / acc, and 16 independent
//   chains: nanoseconds per division of one 8-lane vector (counter ns/div, per CPU second of the thread), the cost the
//   Kepler solver's Halley steps and the kernels' 1 / (1 - e cos E) pay.
// bm_copy/<kib>/<threads>, bm_triad/<kib>/<threads>: STREAM's copy c = a and triad a = b + s c (McCalpin, "Memory
//   Bandwidth and Machine Balance in Current High Performance Computers", IEEE TCCA Newsletter 1995) on arrays of
//   <kib> KiB each, per thread, first touched by the thread that uses them. Counter bytes/s = 16 (copy) or 24 (triad)
//   bytes per element and pass, all threads, per wall-clock second (STREAM's convention: no write-allocate traffic).
//   Sizes: 16 KiB (three arrays in L1d), 256 KiB (in L2), 64 MiB (memory).
// Threads: one OpenMP parallel region per benchmark iteration, static work per thread. Two rates each: per wall-clock
// second (flops/s, bytes/s: what 2 threads deliver, scheduling and other processes included) and per CPU second of the
// threads doing the work (flops/cpu_s, bytes/cpu_s: each thread's CPU time over its own loop, barrier waits excluded).
// On a shared machine the second one isolates the hardware: if 2 threads keep the 1-thread rate per CPU second, the
// two CPUs do not share execution units or bandwidth for that work, and any loss in the wall-clock rate is time the
// threads did not run (the operating system's or the hypervisor's scheduling, other processes).
// bm_pair_fma, bm_pair_triad: whether the two CPUs share a core (hyperthreads), measured only while both run. Two
//   threads run short windows of work (2048 FMA steps as bm_fma; one triad pass over a 64 KiB segment of 32 MiB
//   arrays per thread, i.e. from memory), each publishing its window count; a window in which the other thread
//   completed at least one window of its own ran concurrently ("both"), one in which it completed none ran "alone".
//   Counters: the median rate of a window in each class (flops/s or bytes/s of one thread), their ratio both / alone
//   (about 0.5 for hyperthreads of one core sharing its FMA units; 1 for two cores) and the share of windows that ran
//   concurrently. The median makes the rate robust to windows cut by preemption.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <ctime>
#include <string>
#include <vector>

namespace {

using v8df = double __attribute__((vector_size(64)));
using wall_clock = std::chrono::steady_clock;

constexpr int fma_chains = 16;
constexpr long fma_steps = 1 << 20; // per thread and benchmark iteration

double thread_cpu_s() noexcept
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Both rates of the work done, per_iteration units each benchmark iteration: per wall-clock second since t0 and per
// CPU second summed over the working threads (cpu_s).
void set_rates(benchmark::State& state, wall_clock::time_point t0, double per_iteration, double cpu_s,
               const std::string& unit)
{
    const double wall = std::chrono::duration<double>(wall_clock::now() - t0).count();
    const double work = static_cast<double>(state.iterations()) * per_iteration;
    state.counters[unit + "/s"] = benchmark::Counter(work / wall);
    state.counters[unit + "/cpu_s"] = benchmark::Counter(work / cpu_s);
}

// acc = acc * m + a on the 16 chains, steps times.
[[gnu::always_inline]] inline void fma_steps_on(v8df (&acc)[fma_chains], v8df m, v8df a, long steps) noexcept
{
    for (long s = 0; s < steps; ++s) {
        for (int j = 0; j < fma_chains; ++j) acc[j] = acc[j] * m + a;
        // Keep m and a in registers but opaque, so that the loop is not folded.
        __asm__ volatile("" : "+v"(m), "+v"(a));
    }
}

void bm_fma(benchmark::State& state)
{
    const int threads = static_cast<int>(state.range(0));
    double cpu_s = 0.0;
    const auto t0 = wall_clock::now();
    for (auto _ : state) {
        double sink = 0.0;
#pragma omp parallel num_threads(threads) default(none) reduction(+ : sink, cpu_s)
        {
            const double c0 = thread_cpu_s();
            v8df acc[fma_chains];
            for (int j = 0; j < fma_chains; ++j)
                for (int i = 0; i < 8; ++i) acc[j][i] = 1.0 + 1e-3 * (j + i + omp_get_thread_num());
            v8df m, a;
            for (int i = 0; i < 8; ++i) {
                m[i] = 0.999999;
                a[i] = 1e-7;
            }
            fma_steps_on(acc, m, a, fma_steps);
            v8df t = acc[0];
            for (int j = 1; j < fma_chains; ++j) t += acc[j];
            for (int i = 0; i < 8; ++i) sink += t[i];
            cpu_s += thread_cpu_s() - c0;
        }
        benchmark::DoNotOptimize(sink);
    }
    set_rates(state, t0, 2.0 * 8.0 * fma_chains * static_cast<double>(fma_steps) * threads, cpu_s, "flops");
}

// Passes over the arrays per benchmark iteration: about 64 MiB of traffic per thread.
long passes_for(std::size_t kib)
{
    return std::max(1L, static_cast<long>((64u << 10) / kib));
}

template <bool triad> void bm_stream(benchmark::State& state)
{
    const auto kib = static_cast<std::size_t>(state.range(0));
    const int threads = static_cast<int>(state.range(1));
    const std::size_t n = kib * 1024 / sizeof(double);
    const long passes = passes_for(kib);
    std::vector<std::vector<double>> a(static_cast<std::size_t>(threads)), b(a.size()), c(a.size());
#pragma omp parallel num_threads(threads) default(none) shared(a, b, c, n)
    {
        const auto t = static_cast<std::size_t>(omp_get_thread_num());
        a[t].assign(n, 1.0);
        b[t].assign(n, 2.0);
        c[t].assign(n, 0.5);
    }
    double cpu_s = 0.0;
    const auto t0 = wall_clock::now();
    for (auto _ : state) {
#pragma omp parallel num_threads(threads) default(none) shared(a, b, c, n, passes) reduction(+ : cpu_s)
        {
            const double c0 = thread_cpu_s();
            const auto t = static_cast<std::size_t>(omp_get_thread_num());
            double* __restrict pa = a[t].data();
            const double* __restrict pb = b[t].data();
            double* __restrict pc = c[t].data();
            for (long p = 0; p < passes; ++p) {
                if constexpr (triad) {
                    const double s = 0.5 + 1e-9 * static_cast<double>(p);
                    for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
                } else {
                    for (std::size_t i = 0; i < n; ++i) pc[i] = pa[i];
                }
                benchmark::ClobberMemory();
            }
            cpu_s += thread_cpu_s() - c0;
        }
    }
    const double bytes_per_element = triad ? 24.0 : 16.0;
    set_rates(state, t0, bytes_per_element * static_cast<double>(n) * static_cast<double>(passes) * threads, cpu_s,
              "bytes");
}

void bm_copy(benchmark::State& state)
{
    bm_stream<false>(state);
}
void bm_triad(benchmark::State& state)
{
    bm_stream<true>(state);
}

template <int chains> void div_chains(benchmark::State& state)
{
    double cpu_s = 0.0;
    constexpr long steps = 1 << 16;
    double sink = 0.0;
    for (auto _ : state) {
        const double c0 = thread_cpu_s();
        v8df acc[chains];
        for (int j = 0; j < chains; ++j)
            for (int i = 0; i < 8; ++i) acc[j][i] = 1.5 + 1e-3 * (j + i);
        v8df c;
        for (int i = 0; i < 8; ++i) c[i] = 2.25; // 2.25 / acc maps 1.5 to 1.5: acc stays near 1.5
        for (long s = 0; s < steps; ++s) {
            for (int j = 0; j < chains; ++j) acc[j] = c / acc[j];
            __asm__ volatile("" : "+v"(c));
        }
        cpu_s += thread_cpu_s() - c0;
        for (int j = 0; j < chains; ++j) sink += acc[j][0];
    }
    benchmark::DoNotOptimize(sink);
    state.counters["ns/div"] =
        benchmark::Counter(1e9 * cpu_s / (static_cast<double>(state.iterations()) * steps * chains));
}

void bm_div_latency(benchmark::State& state)
{
    div_chains<1>(state);
}
void bm_div_throughput(benchmark::State& state)
{
    div_chains<16>(state);
}

struct alignas(64) window_count {
    std::atomic<long> n{0};
};

double median(std::vector<double> v)
{
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// The two-thread window protocol of bm_pair_*: work(thread, window) does one window of per_window units; the rates of
// the windows that ran concurrently with the other thread and of those that ran alone.
template <class Work> void pair_windows(benchmark::State& state, long windows, double per_window, Work work)
{
    std::vector<double> both, alone;
    for (auto _ : state) {
        window_count count[2];
        std::vector<double> rate[2], other_done[2];
#pragma omp parallel num_threads(2) default(none) shared(count, rate, other_done, windows, per_window, work)
        {
            const int me = omp_get_thread_num();
            auto& r = rate[me];
            auto& od = other_done[me];
            r.reserve(static_cast<std::size_t>(windows));
            od.reserve(static_cast<std::size_t>(windows));
            for (long w = 0; w < windows; ++w) {
                const long o0 = count[1 - me].n.load(std::memory_order_relaxed);
                const auto t0 = wall_clock::now();
                work(me, w);
                const auto t1 = wall_clock::now();
                const long o1 = count[1 - me].n.load(std::memory_order_relaxed);
                count[me].n.store(w + 1, std::memory_order_relaxed);
                // Windows while the other thread had already finished tell nothing about sharing: skipped.
                if (o1 >= windows) continue;
                r.push_back(per_window / std::chrono::duration<double>(t1 - t0).count());
                od.push_back(static_cast<double>(o1 - o0));
            }
        }
        for (int me = 0; me < 2; ++me)
            for (std::size_t w = 0; w < rate[me].size(); ++w)
                (other_done[me][w] >= 1.0 ? both : alone).push_back(rate[me][w]);
    }
    const double mb = median(both), ma = median(alone);
    state.counters["both"] = benchmark::Counter(mb);
    state.counters["alone"] = benchmark::Counter(ma);
    state.counters["both/alone"] = benchmark::Counter(ma > 0.0 ? mb / ma : 0.0);
    state.counters["share_both"] = benchmark::Counter(
        static_cast<double>(both.size()) / static_cast<double>(std::max<std::size_t>(1, both.size() + alone.size())));
}

void bm_pair_fma(benchmark::State& state)
{
    constexpr long steps = 2048;
    double sink = 0.0;
    pair_windows(state, 20000, 2.0 * 8.0 * fma_chains * steps, [&sink](int me, long) {
        v8df acc[fma_chains];
        for (int j = 0; j < fma_chains; ++j)
            for (int i = 0; i < 8; ++i) acc[j][i] = 1.0 + 1e-3 * (j + i + me);
        v8df m, a;
        for (int i = 0; i < 8; ++i) {
            m[i] = 0.999999;
            a[i] = 1e-7;
        }
        fma_steps_on(acc, m, a, steps);
        double t = 0.0;
        for (int j = 0; j < fma_chains; ++j) t += acc[j][0];
        if (t == 0.0) sink += t; // never true; keeps the chains alive
    });
    benchmark::DoNotOptimize(sink);
}

void bm_pair_triad(benchmark::State& state)
{
    constexpr std::size_t n = (32u << 20) / sizeof(double), segment = (64u << 10) / sizeof(double);
    std::vector<double> a[2], b[2], c[2];
#pragma omp parallel num_threads(2) default(none) shared(a, b, c, n)
    {
        const int t = omp_get_thread_num();
        a[t].assign(n, 1.0);
        b[t].assign(n, 2.0);
        c[t].assign(n, 0.5);
    }
    pair_windows(state, 8 * static_cast<long>(n / segment), 24.0 * segment, [&a, &b, &c](int me, long w) {
        const std::size_t i0 = (static_cast<std::size_t>(w) * segment) % n;
        double* __restrict pa = a[me].data() + i0;
        const double* __restrict pb = b[me].data() + i0;
        const double* __restrict pc = c[me].data() + i0;
        for (std::size_t i = 0; i < segment; ++i) pa[i] = pb[i] + 0.5 * pc[i];
        benchmark::ClobberMemory();
    });
}

BENCHMARK(bm_div_latency)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_div_throughput)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_pair_fma)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bm_pair_triad)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bm_fma)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bm_copy)->ArgsProduct({{16, 256, 65536}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bm_triad)->ArgsProduct({{16, 256, 65536}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
