#!/usr/bin/env python3
"""relmc.propagate from Python against the C++ batch path, in the same run (docs/python.md "Speed").

1e5 deputies x 100 times through yamanaka_ankersen, and the same deputies through the two-body + J2 truth (RKN 8(6),
accuracy 1e-9) over one chief orbit: the Python call (validation, initialization, threads, the (N, T, 6) result)
against bench/python/batch_baseline.cpp, the kernels alone on the same inputs and threads (predict_batch_times /
truth_propagator). Warm calls only (the C++ program's second of two, the Python
calls after a first; the Python call both into a new array and, with out=, into one reused array as the C++
program reuses its output's pages); runs alternate (C++, Python, C++, ...) so that a load change hits both; the ratio of the medians is
reported with the load average before and after.

Usage: bench_python.py BASELINE_PROGRAM [--n 100000] [--times 100] [--threads 2] [--repeats 5] [--json OUT]
(PYTHONPATH must hold the built relmc package, e.g. build/python).
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import relmc


def load():
    return os.getloadavg()


def kernel_side():
    """(system CPU seconds, minor page faults) of this process so far: the kernel's share of a call (page faults of
    a fresh array: zeroing its pages, and compaction when no free 2 MB page is at hand)."""
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_stime, r.ru_minflt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("baseline")
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--times", type=int, default=100)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--truth-n", type=int, default=None, help="deputies of the truth run (default: --n)")
    ap.add_argument("--json")
    a = ap.parse_args()
    rng = np.random.default_rng(20261223)
    mu = 3.986004415e14
    chief = {"a_m": 7.0e6, "e": 0.01, "i_deg": 51.6, "raan_deg": 30.0, "argp_deg": 40.0, "f_deg": 50.0}
    period = 2 * np.pi * np.sqrt(chief["a_m"] ** 3 / mu)
    results = {"load_before": load()}
    with tempfile.TemporaryDirectory() as tmp:
        for model, n in (("yamanaka_ankersen", a.n), ("truth", a.truth_n or a.n)):
            d = np.empty((n, 6))
            d[:, :3] = rng.uniform(-1000, 1000, (n, 3))
            d[:, 3:] = rng.normal(0, 0.1, (n, 3))
            t = np.linspace(0.0, period, a.times)
            el = np.array([chief["a_m"], chief["e"], *np.radians([chief[k] for k in
                                                                  ("i_deg", "raan_deg", "argp_deg", "f_deg")])])
            files = [os.path.join(tmp, f) for f in ("chief.f64", "rel.f64", "t.f64")]
            np.tile(el, (n, 1)).tofile(files[0])
            d.tofile(files[1])
            t.tofile(files[2])
            forces = "two_body,j2" if model == "truth" else "two_body"
            cpp, py, cpp_cpu, py_cpu, py_out, py_out_cpu = [], [], [], [], [], []
            py_sys, py_faults, py_out_sys, py_out_faults, cpp_sys = [], [], [], [], []
            buf = np.empty((n, a.times, 6))
            # Warm calls on both sides: a first call in a process pays for its threads and its first large pages
            relmc.propagate(model, chief, d, t, forces=forces, threads=a.threads)
            for _ in range(a.repeats):
                r = subprocess.run([a.baseline, model, *files, str(a.threads), "2"], capture_output=True, text=True,
                                   check=True)
                cpp.append(json.loads(r.stdout)["seconds"][-1])
                cpp_cpu.append(json.loads(r.stdout)["cpu_seconds"][-1])
                cpp_sys.append(json.loads(r.stdout)["sys_seconds"][-1])
                k0, t0, c0 = kernel_side(), time.perf_counter(), time.process_time()
                s, st = relmc.propagate(model, chief, d, t, forces=forces, threads=a.threads)
                py.append(time.perf_counter() - t0)
                py_cpu.append(time.process_time() - c0)
                k1 = kernel_side()
                py_sys.append(k1[0] - k0[0])
                py_faults.append(k1[1] - k0[1])
                assert s.shape == (n, a.times, 6) and (st == 0).all()
                del s
                # the same into one reused array (out=), as the C++ program reuses its output's pages
                k0, t0, c0 = kernel_side(), time.perf_counter(), time.process_time()
                relmc.propagate(model, chief, d, t, forces=forces, threads=a.threads, out=buf)
                py_out.append(time.perf_counter() - t0)
                py_out_cpu.append(time.process_time() - c0)
                k1 = kernel_side()
                py_out_sys.append(k1[0] - k0[0])
                py_out_faults.append(k1[1] - k0[1])
            med = statistics.median
            results[model] = {"n": n, "times": a.times, "threads": a.threads, "cpp_s": cpp, "python_s": py,
                              "cpp_cpu_s": cpp_cpu, "python_cpu_s": py_cpu, "wall_ratio": med(py) / med(cpp),
                              "cpu_ratio": med(py_cpu) / med(cpp_cpu), "python_out_s": py_out,
                              "python_out_cpu_s": py_out_cpu, "out_wall_ratio": med(py_out) / med(cpp),
                              "out_cpu_ratio": med(py_out_cpu) / med(cpp_cpu), "python_sys_s": py_sys,
                              "python_minor_faults": py_faults, "python_out_sys_s": py_out_sys,
                              "python_out_minor_faults": py_out_faults, "cpp_sys_s": cpp_sys}
            print(f"{model:18} n={n} T={a.times} threads={a.threads}: wall C++ {med(cpp):.3f} s, Python {med(py):.3f} s "
                  f"(ratio {results[model]['wall_ratio']:.3f}); CPU C++ {med(cpp_cpu):.3f} s, Python "
                  f"{med(py_cpu):.3f} s (ratio {results[model]['cpu_ratio']:.3f}); with out=: wall {med(py_out):.3f} s "
                  f"(ratio {results[model]['out_wall_ratio']:.3f}), CPU {med(py_out_cpu):.3f} s "
                  f"(ratio {results[model]['out_cpu_ratio']:.3f}); system CPU of C++ {med(cpp_sys):.3f} s; "
                  f"kernel side of Python (system CPU, minor faults): new "
                  f"array {med(py_sys):.3f} s, {med(py_faults):.0f}; out= {med(py_out_sys):.3f} s, "
                  f"{med(py_out_faults):.0f}; medians of {a.repeats}", flush=True)
    results["load_after"] = load()
    print(f"load average before {results['load_before'][0]:.2f}, after {results['load_after'][0]:.2f}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    sys.exit(main())
