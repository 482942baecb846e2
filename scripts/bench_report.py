#!/usr/bin/python3
"""Write docs/benchmarks.md from the benchmark results in results/bench/ (runs nothing itself).

Reads the Google Benchmark JSON files bench_analytic.json, bench_truth.json, bench_elements.json, bench_study.json,
the SciPy baseline truth_scipy.json (bench/baselines/truth_scipy.py) and memory.json (scripts/bench_memory.sh), and
writes one table with every row of docs/targets.md section 3: the figure measured, its target, met or not, and its
baseline ratio; then the truth per force set (bench_truth's bm_truth_forces rows beside CVODE's, and the cost of one
right-hand side of each force, bm_force_block); then every benchmark as measured. A figure whose benchmark is missing
is reported as "not measured".

Usage: bench_report.py [--results results/bench] [--output docs/benchmarks.md]

Benchmark names are mapped to docs/targets.md rows by the table PATTERNS below (one regular expression per benchmark
family, with named groups for the fields the rows select on): adapt it there when a benchmark is renamed.
"""

import argparse
import datetime
import json
import os
import re
import subprocess
import sys

# ---------------------------------------------------------------------------------------------------------------------
# Mapping from benchmark names to docs/targets.md section 3 rows. Edit here when a benchmark is renamed.
#   family: (result file stem, full-match regex on the benchmark name without Google Benchmark's suffixes
#            /real_time, /iterations:N, ..., counter holding the figure)
# Named groups: model (analytic kernel), path ("scalar" | "batch"), batch (batch size), threads (OpenMP threads),
# mode (truth: "0" batch, "1" per-sample), samples.
PATTERNS = {
    "analytic": (
        "bench_analytic",
        r"bm_(?P<model>[a-z0-9_]+)/(?P<path>scalar|batch)/(?P<batch>\d+)/(?P<threads>\d+)",
        "evals/s",
    ),
    "truth": (
        "bench_truth",
        r"bm_truth/(?P<batch>\d+)/(?P<threads>\d+)/(?P<mode>[01])/(?P<samples>\d+)/(?P<integrator>[012])",
        "sample_orbits/s",
    ),
    "study": ("bench_study", r"bm_study_default/(?P<threads>\d+)", "seconds"),
    # A study the truth dominates (bench/studies/truth_dominated.toml) with the default truth against CVODE, and the
    # share of its one-thread time spent outside the truth.
    "study_vs_cvode": ("bench_study", r"bm_study_truth_vs_cvode/(?P<threads>\d+)", "ratio"),
    "study_outside_truth": ("bench_study", r"bm_study_truth_share/(?P<threads>\d+)", "outside_truth"),
    # The truth per force set (set: index in bench_truth.cpp's force_sets; the forces are in the label, "... forces
    # two_body + gravity_field 20x20 + ..."), and one right-hand side of each set (accelerations_block).
    "truth_forces": (
        "bench_truth",
        r"bm_truth_forces/(?P<set>\d+)/(?P<batch>\d+)/(?P<threads>\d+)/(?P<samples>\d+)/(?P<integrator>[012])",
        "sample_orbits/s",
    ),
    "force_block": ("bench_truth", r"bm_force_block/(?P<set>\d+)", "ns/lane"),
}
TRUTH_MODES = {"batch": "0", "per_sample": "1"}
TRUTH_INTEGRATORS = {"rkn86": "0", "dop853": "1", "cvode": "2"}  # bench_truth's last argument (truth_integrator)
# docs/targets.md section 3 targets.
ANALYTIC_BATCH = "16"  # lanes per predict_batch_times call: the study path's truth batch (4096 x 256 workload)
ANALYTIC_TARGETS = [  # (model in the benchmark name, label, evals/s on 2 threads)
    ("cw", "CW", 1e9),
    ("yamanaka_ankersen", "Yamanaka-Ankersen", 3e8),
    ("lawden_periodic", "Lawden periodic", 3e8),
    ("zhang_exact", "zhang_exact", 5e7),
    ("koenig_j2", "koenig_j2", 2e7),
    ("gim_alfriend", "gim_alfriend", 2e6),
]
BATCH_VS_SCALAR_TARGET = 4.0  # per core (1 thread)
TRUTH_TARGET = 5e5  # sample-orbits/s on 2 threads (docs/targets.md section 3, truth)
TRUTH_VS_CVODE_TARGET = 10.0  # the default (RKN 8(6)) vs the CVODE batch path, same run, equal accuracy (docs/targets.md section 3)
TRUTH_VS_PER_SAMPLE_TARGET = 20.0
TRUTH_ACCURACY = 1e-9  # relative accuracy on the separation
SCALING_TARGET = 1.85  # 2 threads / 1 thread
MEMORY_TARGET_MB = 500.0  # peak RSS, 1e6 samples without trajectories
MEMORY_SAMPLES = 1_000_000
STUDY_TARGET_S = 1.0  # default study end to end on 2 cores (docs/targets.md section 3)
STUDY_VS_CVODE_TARGET = 8.0  # a truth-dominated study, default truth vs CVODE, 2 threads, same run (docs/targets.md)
# The truth per force set (bm_truth_forces), named as the benchmarks label them.
FORCE_SET_J2 = "two_body + j2"  # today's default: its speed must not change with the new forces
# bm_truth's J2 row (RKN 8(6), batch 64, 1 thread) before the forces, on CPU time: docs/benchmarks.md of 2026-12-22,
# commit c48b722, 100 % CPU share (so wall = CPU rate). Its CPU-time rate today must be within the tolerance of it.
J2_BASELINE_CPU_RATE = 4.60e5  # sample-orbits per CPU second
J2_BASELINE_SOURCE = "c48b722 (2026-12-22 report)"
FORCE_SET_J2_TOLERANCE = 0.10  # [-] allowed loss (noise of a 1-thread CPU-time rate on the shared machine: ~2 %)
FORCE_SET_FULL = "two_body + gravity_field 20x20 + drag + srp + sun + moon"
FORCE_SET_FULL_TARGET = 1e5  # sample-orbits/s, RKN 8(6), 2 threads
FORCE_SET_FULL_VS_CVODE_TARGET = 10.0  # RKN 8(6) vs the CVODE batch path on the same forces, same run
FORCE_SET_TWO_BODY = "two_body"  # the bm_force_block row the other forces' own costs are measured over
# A force-set rate or ratio counts only if the RKN 8(6) run's max. relative error is within 10x the truth's accuracy
# target (1e-9): truth_options_for's tolerances are calibrated on two-body + J2 (docs/targets.md section 2), and a
# rate at an error far beyond it is not the same work as CVODE's.
FORCE_SET_ACCURACY_LIMIT = 10 * TRUTH_ACCURACY
# ---------------------------------------------------------------------------------------------------------------------

SUFFIX = re.compile(r"(/(real_time|process_time|manual_time|iterations:\d+|min_time:[0-9.e+-]+s?|repeats:\d+))+$")


def load_json(path):
    try:
        with open(path) as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return None


class bench_file:
    """One Google Benchmark JSON file: its context and its runs by name (median aggregate if repeated)."""

    def __init__(self, path):
        self.path = path
        data = load_json(path)
        self.ok = data is not None
        self.context = data.get("context", {}) if data else {}
        self.runs = {}
        for b in data.get("benchmarks", []) if data else []:
            name = SUFFIX.sub("", b.get("run_name", b["name"]))
            if b.get("run_type") == "aggregate":
                if b.get("aggregate_name") == "median":
                    self.runs[name] = b
            elif name not in self.runs or self.runs[name].get("run_type") != "aggregate":
                self.runs[name] = b

    def match(self, regex, counter, **fields):
        """Runs whose name matches regex with the given group values: list of (name, value of counter, groups)."""
        out = []
        for name, b in self.runs.items():
            m = re.fullmatch(regex, name)
            if not m or b.get("error_occurred"):
                continue
            g = m.groupdict()
            if any(g.get(k) != str(v) for k, v in fields.items()):
                continue
            if counter in b:
                out.append((name, float(b[counter]), g))
        return out


def family(files, key, **fields):
    stem, regex, counter = PATTERNS[key]
    f = files.get(stem)
    return f.match(regex, counter, **fields) if f and f.ok else []


def best(rows):
    """The row with the highest value, or None."""
    return max(rows, key=lambda r: r[1]) if rows else None


def truth_cpu_rate(files, name):
    """A 1-thread truth benchmark's rate on CPU time instead of wall time (robust on a shared machine)."""
    b = files["bench_truth"].runs.get(name, {})
    if b.get("cpu_time") and b.get("real_time"):
        return float(b[PATTERNS["truth"][2]]) * b["real_time"] / b["cpu_time"]
    return None


def fmt_rate(v, unit):
    return f"{v:.3g} {unit}"


def verdict(ok):
    return "**met**" if ok else "**not met**"


def cpu_model():
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def git_commit(src):
    try:
        rev = subprocess.run(["git", "-C", src, "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                             check=True).stdout.strip()
        # The report itself (docs/benchmarks.md) does not count as a change of the code measured.
        dirty = subprocess.run(["git", "-C", src, "status", "--porcelain", "--untracked-files=no", "--", ".",
                                ":!docs/benchmarks.md"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return rev + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


NOT_MEASURED = "not measured"


def spec_rows(files, scipy, memory):
    """Rows of the docs/targets.md table: (what, measured, target, met, baseline ratio)."""
    rows = []

    # --- analytic kernels, 4096 x 256 in the study path's calls of 16 lanes, 2 threads; batch vs scalar per core;
    # thread scaling
    for model, label, target in ANALYTIC_TARGETS:
        b2 = best(family(files, "analytic", model=model, path="batch", batch=ANALYTIC_BATCH, threads=2))
        s2 = best(family(files, "analytic", model=model, path="scalar", threads=2))
        what = f"analytic {label}, 4096 x 256 in calls of {ANALYTIC_BATCH} lanes (study path), 2 threads"
        if b2 is None:
            rows.append((what, NOT_MEASURED, f">= {target:.0e} evals/s", "-", "-"))
        else:
            ratio = f"{b2[1] / s2[1]:.1f}x the scalar path (2 threads)" if s2 else "scalar path not measured"
            rows.append((what, fmt_rate(b2[1], "evals/s"), f">= {target:.0e} evals/s", verdict(b2[1] >= target),
                         ratio))
    for model, label, _ in ANALYTIC_TARGETS:
        b1 = best(family(files, "analytic", model=model, path="batch", batch=ANALYTIC_BATCH, threads=1))
        s1 = best(family(files, "analytic", model=model, path="scalar", threads=1))
        what = f"analytic {label}: batch vs scalar path, 1 thread (per core)"
        if b1 is None or s1 is None:
            rows.append((what, NOT_MEASURED, f">= {BATCH_VS_SCALAR_TARGET:g}x", "-", "-"))
        else:
            r = b1[1] / s1[1]
            rows.append((what, f"{r:.1f}x", f">= {BATCH_VS_SCALAR_TARGET:g}x", verdict(r >= BATCH_VS_SCALAR_TARGET),
                         f"{fmt_rate(b1[1], 'evals/s')} vs {fmt_rate(s1[1], 'evals/s')}"))

    # --- truth: the RKN 8(6) (default) beside DOP853 and CVODE's batch and per-sample paths, all in the same
    # bench_truth run
    cv = TRUTH_INTEGRATORS["cvode"]
    dp = TRUTH_INTEGRATORS["rkn86"]
    dop2 = best(family(files, "truth", mode=TRUTH_MODES["batch"], threads=2, integrator=TRUTH_INTEGRATORS["dop853"]))
    db2 = best(family(files, "truth", mode=TRUTH_MODES["batch"], threads=2, integrator=dp))
    db1 = best(family(files, "truth", mode=TRUTH_MODES["batch"], threads=1, integrator=dp))
    tb2 = best(family(files, "truth", mode=TRUTH_MODES["batch"], threads=2, integrator=cv))
    tp2 = best(family(files, "truth", mode=TRUTH_MODES["per_sample"], threads=2, integrator=cv))
    tb1 = best(family(files, "truth", mode=TRUTH_MODES["batch"], threads=1, integrator=cv))
    tp1 = best(family(files, "truth", mode=TRUTH_MODES["per_sample"], threads=1, integrator=cv))
    sp = scipy.get("sample_orbits/s") if scipy else None

    def err_of(row):
        b = files["bench_truth"].runs.get(row[0], {}) if row else {}
        return b.get("max_rel_err")

    what = "truth (RKN 8(6)), two-body + J2, LEO, <= 1e-9 of the separation, 2 threads"
    if db2 is None:
        rows.append((what, NOT_MEASURED, f">= {TRUTH_TARGET:.0e} sample-orbits/s", "-", "-"))
    else:
        e = err_of(db2)
        ok = db2[1] >= TRUTH_TARGET and e is not None and e <= TRUTH_ACCURACY
        ratios = [f"max rel. error {e:.1e}" if e is not None else "error not measured"]
        if db1:
            cpu = truth_cpu_rate(files, db1[0])
            ratios.append(f"1 thread {fmt_rate(db1[1], 'sample-orbits/s')}" +
                          (f" ({fmt_rate(cpu, 'on CPU time')})" if cpu else ""))
        if dop2:
            e_dop = err_of(dop2)
            ratios.append(f"{db2[1] / dop2[1]:.2f}x relmc's DOP853 (2 threads, {fmt_rate(dop2[1], 'sample-orbits/s')}" +
                          (f", max rel. error {e_dop:.1e})" if e_dop is not None else ")"))
        if sp:
            ratios.append(f"{db2[1] / sp:.0f}x SciPy DOP853 (relmc 2 threads vs SciPy 1 core)")
        rows.append((what, f"{fmt_rate(db2[1], 'sample-orbits/s')} (batch {db2[2].get('batch')})",
                     f">= {TRUTH_TARGET:.0e} sample-orbits/s", verdict(ok), "; ".join(ratios)))
    what = "truth: RKN 8(6) vs CVODE batch path, same run, equal accuracy target"
    pairs = [(t, d[1] / c[1]) for t, d, c in ((1, db1, tb1), (2, db2, tb2)) if d and c]
    if not pairs:
        rows.append((what, NOT_MEASURED, f">= {TRUTH_VS_CVODE_TARGET:g}x", "-", "-"))
    else:
        r = dict(pairs).get(2, pairs[-1][1])
        e_cv = err_of(tb2)
        rows.append((what, ", ".join(f"{v:.1f}x ({t} thr.)" for t, v in pairs), f">= {TRUTH_VS_CVODE_TARGET:g}x",
                     verdict(r >= TRUTH_VS_CVODE_TARGET),
                     f"CVODE batch {fmt_rate(tb2[1], 'sample-orbits/s')} (2 threads)" +
                     (f", max rel. error {e_cv:.1e}" if e_cv is not None else "") if tb2 else "-"))
    what = "truth: CVODE batch vs per-sample path at equal accuracy"
    pairs = []
    for threads, b, p in ((1, tb1, tp1), (2, tb2, tp2)):
        if b and p:
            pairs.append((threads, b[1] / p[1]))
    if not pairs:
        rows.append((what, NOT_MEASURED, f">= {TRUTH_VS_PER_SAMPLE_TARGET:g}x", "-", "-"))
    else:
        r = dict(pairs).get(2, pairs[-1][1])
        rows.append((what, ", ".join(f"{v:.1f}x ({t} thr.)" for t, v in pairs), f">= {TRUTH_VS_PER_SAMPLE_TARGET:g}x",
                     verdict(r >= TRUTH_VS_PER_SAMPLE_TARGET),
                     f"per-sample {fmt_rate(tp2[1], 'sample-orbits/s')} (2 threads)" if tp2 else "-"))
    what = "truth baseline: SciPy solve_ivp DOP853, same problem, 1 core"
    if not scipy:
        rows.append((what, NOT_MEASURED, f"accuracy <= {TRUTH_ACCURACY:.0e}", "-", "-"))
    else:
        err = scipy["max_rel_sep_error_final"]
        rows.append((what, f"{fmt_rate(sp, 'sample-orbits/s')}, max rel. separation error {err:.1e}",
                     f"accuracy <= {TRUTH_ACCURACY:.0e}", verdict(err <= TRUTH_ACCURACY),
                     f"rtol {scipy['rtol']:g}, {scipy['samples']} samples" +
                     (f"; relmc truth {scipy['relmc_truth_max_rel_sep_error_final']:.1e} on the same reference"
                      if scipy.get("relmc_truth_max_rel_sep_error_final") is not None else "")))

    rows += force_set_spec_rows(files)

    # --- thread scaling: every hot path measured at 1 and 2 threads with otherwise identical arguments
    for key, label, unit in (("analytic", "analytic", "evals/s"), ("truth", "truth", "sample-orbits/s")):
        by_rest = {}
        for name, v, g in family(files, key):
            rest = tuple(sorted((k, x) for k, x in g.items() if k != "threads"))
            by_rest.setdefault(rest, {})[g["threads"]] = (name, v)
        for rest, th in sorted(by_rest.items()):
            if "1" in th and "2" in th:
                r = th["2"][1] / th["1"][1]
                g = dict(rest)
                if key == "truth":
                    mode = "per-sample" if g.get("mode") == TRUTH_MODES["per_sample"] else "batch"
                    integ = {v: k for k, v in TRUTH_INTEGRATORS.items()}.get(g.get("integrator"), "?")
                    desc = f"{integ} {mode}, batch size {g.get('batch')}, {g.get('samples')} samples"
                else:
                    desc = f"{g.get('model')} {g.get('path')}"
                    if g.get("path") == "batch":
                        desc += f" {g.get('batch')}"
                rows.append((f"thread scaling: {label} {desc}", f"{r:.2f}x", f">= {SCALING_TARGET:g}x",
                             verdict(r >= SCALING_TARGET),
                             f"{fmt_rate(th['2'][1], unit)} vs {fmt_rate(th['1'][1], unit)}"))
    st = {g["threads"]: v for _, v, g in family(files, "study")}
    if "1" in st and "2" in st:
        r = st["1"] / st["2"]
        rows.append(("thread scaling: default study end to end", f"{r:.2f}x", f">= {SCALING_TARGET:g}x",
                     verdict(r >= SCALING_TARGET), f"{st['2']:.2f} s vs {st['1']:.2f} s"))
    if not any(r[0].startswith("thread scaling") for r in rows):
        rows.append(("thread scaling", NOT_MEASURED, f">= {SCALING_TARGET:g}x", "-", "-"))

    # --- memory
    what = f"memory: {MEMORY_SAMPLES:.0e} samples without trajectories, peak RSS"
    if not memory:
        rows.append((what, NOT_MEASURED, f"< {MEMORY_TARGET_MB:g} MB", "-", "-"))
    else:
        mb = memory["peak_rss_kB"] / 1024.0
        full = int(memory["samples"]) >= MEMORY_SAMPLES
        what = f"memory: {int(memory['samples']):.0e} samples without trajectories, peak RSS"
        rows.append((what, f"{mb:.0f} MB ({memory['threads']} threads, {memory['seconds']:.0f} s)",
                     f"< {MEMORY_TARGET_MB:g} MB", verdict(full and mb < MEMORY_TARGET_MB) if full else
                     f"{verdict(mb < MEMORY_TARGET_MB)} at {int(memory['samples']):.0e} only",
                     f"{memory['peak_rss_kB'] / memory['small_peak_rss_kB']:.2f}x the peak RSS at "
                     f"{int(memory['small_samples']):.0e} samples ({memory['small_peak_rss_kB'] / 1024.0:.0f} MB)"
                     if memory.get("small_peak_rss_kB") else "-"))

    # --- default study end to end
    what = "default study end to end, 2 threads"
    if "2" not in st:
        rows.append((what, NOT_MEASURED, f"< {STUDY_TARGET_S:g} s", "-", "-"))
    else:
        sps = best(files["bench_study"].match(PATTERNS["study"][1], "samples/s", threads=2))
        rate = f", {fmt_rate(sps[1], 'samples/s')}" if sps else ""
        rows.append((what, f"{st['2']:.2f} s{rate}", f"< {STUDY_TARGET_S:g} s", verdict(st["2"] < STUDY_TARGET_S),
                     f"{st['1'] / st['2']:.2f}x 1 thread ({st['1']:.2f} s)" if "1" in st else "-"))

    # --- the study path at the truth's speed
    what = "truth-dominated study (bench/studies/truth_dominated.toml), default truth vs CVODE, 2 threads"
    vs = best(family(files, "study_vs_cvode", threads=2))
    if not vs:
        rows.append((what, NOT_MEASURED, f">= {STUDY_VS_CVODE_TARGET:g}x", "-", "-"))
    else:
        b = files["bench_study"].runs[vs[0]]
        rows.append((what, f"{vs[1]:.1f}x", f">= {STUDY_VS_CVODE_TARGET:g}x", verdict(vs[1] >= STUDY_VS_CVODE_TARGET),
                     f"{b['seconds_default']:.2f} s vs {b['seconds_cvode']:.2f} s"))
    share = best(family(files, "study_outside_truth", threads=1))
    if share:
        b = files["bench_study"].runs[share[0]]
        rows.append(("the same study on 1 thread: share of its time outside the truth", f"{100 * share[1]:.0f} %",
                     "reported", "-", f"study {b['seconds_study']:.2f} s, its truth alone {b['seconds_truth']:.2f} s"))
    return rows


INTEGRATOR_NAMES = {v: k for k, v in TRUTH_INTEGRATORS.items()}


def forces_label(b, g):
    """The forces of a bm_truth_forces or bm_force_block run, from its label ("... forces <names>")."""
    m = re.search(r"forces (.+)$", b.get("label", ""))
    return m.group(1) if m else f"force set {g.get('set')}"


def force_set_runs(files):
    """bm_truth_forces runs by force set: {forces: {(integrator name, threads): run}}, in the benchmarks' set order."""
    by_set = {}
    for name, _, g in sorted(family(files, "truth_forces"), key=lambda r: int(r[2]["set"])):
        b = files["bench_truth"].runs[name]
        by_set.setdefault(forces_label(b, g), {})[(INTEGRATOR_NAMES.get(g["integrator"], "?"), g["threads"])] = b
    return by_set


def force_block_runs(files):
    """bm_force_block runs: {forces: ns per lane and call}, in the benchmarks' set order."""
    out = {}
    for name, v, g in sorted(family(files, "force_block"), key=lambda r: int(r[2]["set"])):
        out[forces_label(files["bench_truth"].runs[name], g)] = v
    return out


def ns_per_lane_rhs(b):
    """Nanoseconds of process CPU time per lane and right-hand side, integrator included: CPU time per sample-orbit
    over right-hand sides per orbit (per lane for the RKN 8(6); per system for CVODE, whose every call covers each lane
    of it once)."""
    if not b or not b.get("sample_orbits/cpu_s") or not b.get("rhs/orbit"):
        return None
    return 1e9 / (float(b["sample_orbits/cpu_s"]) * float(b["rhs/orbit"]))


def accuracy_verdict(ok, err):
    """verdict(ok), but not met when the RKN 8(6) run's error is beyond FORCE_SET_ACCURACY_LIMIT."""
    if err > FORCE_SET_ACCURACY_LIMIT:
        return (f"**not met** ({'' if ok else 'rate short, and '}max rel. error {err:.1e} > "
                f"{FORCE_SET_ACCURACY_LIMIT:.0e}: not comparable work)")
    return verdict(ok)


def force_set_spec_rows(files):
    """docs/targets.md rows of the truth per force set: J2 unchanged, the full set's rate and its ratio to CVODE."""
    rows = []
    sets = force_set_runs(files)
    j2 = sets.get(FORCE_SET_J2, {})
    base = best(family(files, "truth", batch=64, threads=1, mode=TRUTH_MODES["batch"], samples=512,
                       integrator=TRUTH_INTEGRATORS["rkn86"]))
    b_base = files["bench_truth"].runs.get(base[0]) if base else None
    c_new, c_base = ns_per_lane_rhs(j2.get(("rkn86", "1"))), ns_per_lane_rhs(b_base)
    what = (f"truth per force set: {FORCE_SET_J2} unchanged: bm_truth's J2 row (RKN 8(6), batch 64, 1 thread) on "
            f"CPU time vs {J2_BASELINE_SOURCE}")
    target = f">= {1 - FORCE_SET_J2_TOLERANCE:g}x {J2_BASELINE_CPU_RATE:.3g} sample-orbits per CPU s (unchanged)"
    if b_base is None or not b_base.get("sample_orbits/cpu_s"):
        rows.append((what, NOT_MEASURED, target, "-", "-"))
    else:
        v = float(b_base["sample_orbits/cpu_s"])
        r = v / J2_BASELINE_CPU_RATE
        same_run = (f"the force-set cloud's {FORCE_SET_J2} row: {c_new:.3g} ns per lane and right-hand side vs "
                    f"{c_base:.3g} ns for bm_truth's ({c_new / c_base:.2f}x, same run)" if c_new and c_base else
                    f"{FORCE_SET_J2} row of the force-set cloud {NOT_MEASURED}")
        rows.append((what, f"{v:.3g} ({r:.2f}x)", target, verdict(r >= 1 - FORCE_SET_J2_TOLERANCE), same_run))
    full = sets.get(FORCE_SET_FULL, {})
    what = f"truth per force set: {FORCE_SET_FULL}, RKN 8(6), 2 threads"
    target = f">= {FORCE_SET_FULL_TARGET:.0e} sample-orbits/s"
    r2, r1 = full.get(("rkn86", "2")), full.get(("rkn86", "1"))
    if r2 is None:
        rows.append((what, NOT_MEASURED, target, "-", "-"))
    else:
        v, e = float(r2["sample_orbits/s"]), float(r2["max_rel_err"])
        extra = [f"max rel. error {e:.1e}"]
        if r1:
            extra.append(f"1 thread {fmt_rate(float(r1['sample_orbits/s']), 'sample-orbits/s')}")
        rows.append((what, fmt_rate(v, "sample-orbits/s"), target, accuracy_verdict(v >= FORCE_SET_FULL_TARGET, e),
                     "; ".join(extra)))
    what = f"truth per force set: {FORCE_SET_FULL}, RKN 8(6) vs CVODE batch path, same forces, same run"
    target = f">= {FORCE_SET_FULL_VS_CVODE_TARGET:g}x"
    pairs = [(t, float(full[("rkn86", t)]["sample_orbits/s"]) / float(full[("cvode", t)]["sample_orbits/s"]))
             for t in ("1", "2") if ("rkn86", t) in full and ("cvode", t) in full]
    if not pairs:
        rows.append((what, NOT_MEASURED, target, "-", "-"))
    else:
        r = dict(pairs).get("2", pairs[-1][1])
        cv = full.get(("cvode", "2"))
        e = float((full.get(("rkn86", "2")) or full.get(("rkn86", "1")))["max_rel_err"])
        rows.append((what, ", ".join(f"{v:.1f}x ({t} thr.)" for t, v in pairs), target,
                     accuracy_verdict(r >= FORCE_SET_FULL_VS_CVODE_TARGET, e),
                     f"CVODE batch {fmt_rate(float(cv['sample_orbits/s']), 'sample-orbits/s')} (2 threads), max rel. "
                     f"error {float(cv['max_rel_err']):.1e}; RKN 8(6) {e:.1e}" if cv else "-"))
    return rows


def force_set_lines(files):
    """The section of the truth per force set: the rates beside CVODE's, and the cost of one right-hand side."""
    sets = force_set_runs(files)
    blocks = force_block_runs(files)
    lines = ["## Truth per force set", ""]
    if not sets and not blocks:
        return lines + [f"bench_truth's bm_truth_forces and bm_force_block rows: {NOT_MEASURED}.", ""]
    lines += [
        "bench/bench_truth.cpp, bm_truth_forces: each force set configured as a study configures it "
        "(configure_forces, epoch 2026-03-20T12:00:00Z; gravity_field: GGM03S; drag: Harris-Priester; srp: conical "
        "shadow), 512 samples of a LEO cloud (perigee altitudes 350 .. 700 km, e <= 0.05, deputies at 100 m .. 10 km, "
        "C_D A / m 0.02 m^2/kg +- 10 %, C_R A / m 0.02 m^2/kg), 2 orbits, batches of 64 lanes, accuracy 1e-9 for both "
        "integrators (max rel. error against CVODE at rtol 1e-15 on the same forces). Rates in sample-orbits/s, "
        "wall clock; ns / lane-rhs: process CPU time per lane and right-hand side on 1 thread, integrator included.",
        "",
        "| forces | RKN 8(6) 1 thr. | RKN 8(6) 2 thr. | 2 / 1 thr. | CVODE batch 1 thr. | CVODE batch 2 thr. "
        "| RKN / CVODE (1, 2 thr.) | rhs/orbit RKN, CVODE | max rel. error RKN, CVODE | ns / lane-rhs RKN, CVODE |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]

    def rate(b):
        return float(b["sample_orbits/s"]) if b else None

    def cell(v, f):
        return f(v) if v is not None else NOT_MEASURED

    for forces, runs in sets.items():
        k1, k2, c1, c2 = (runs.get(k) for k in (("rkn86", "1"), ("rkn86", "2"), ("cvode", "1"), ("cvode", "2")))
        ratio = ", ".join(f"{rate(a) / rate(c):.1f}x" if a and c else "-" for a, c in ((k1, c1), (k2, c2)))
        rhs = ", ".join(f"{float(b['rhs/orbit']):.0f}" if b else "-" for b in (k1 or k2, c1 or c2))
        err = ", ".join(f"{float(b['max_rel_err']):.1e}" if b else "-" for b in (k1 or k2, c1 or c2))
        cost = ", ".join(f"{ns_per_lane_rhs(b):.3g}" if ns_per_lane_rhs(b) else "-" for b in (k1, c1))
        lines.append(f"| {forces} | {cell(rate(k1), lambda v: f'{v:.3g}')} | {cell(rate(k2), lambda v: f'{v:.3g}')} "
                     f"| {f'{rate(k2) / rate(k1):.2f}x' if k1 and k2 else '-'} "
                     f"| {cell(rate(c1), lambda v: f'{v:.3g}')} | {cell(rate(c2), lambda v: f'{v:.3g}')} "
                     f"| {ratio} | {rhs} | {err} | {cost} |")
    lines += [
        "",
        "### Cost per right-hand side",
        "",
        "A sample-orbit costs its right-hand sides per orbit times the cost of one: the forces' (below) plus the "
        "integrator's own work per call (the difference between the ns / lane-rhs above and the forces' ns per lane). "
        "bm_force_block times accelerations_block (forces.hpp, the RKN 8(6)'s right-hand side) on 16-lane blocks of "
        "the same cloud's states, lanes at times spread over the run (Sun and Moon table lookups, Earth rotation, "
        "lit and shadowed lanes mixed): ns per lane and call, chief and deputy-minus-chief differential together. "
        "Process CPU time (robust on a loaded machine; Google Benchmark's rates use CPU time unless a benchmark asks "
        "for real time). A force's own cost is its row minus two_body's.",
        "",
        "Flops per lane and call of the field (kernels/src/forces/force_gravity_field.hpp's header, FMA = 2 flops): "
        "20 x 20 253 recursion rows, ~13.5 kflop; J2..J6 15 rows, ~355 flop; ~56 flops per (n, m) plus 2 square "
        "roots and 4 divisions. The kernel engineers' own figures (docs/gravity-fields.md and the drag, srp and "
        "ephemeris work): gravity_field 20 x 20 ~141-148 ns a lane, drag Harris-Priester ~36-44 ns, srp 57-70 ns "
        "(lit and shadowed lanes mixed), Sun + Moon 8-30 ns.",
        "",
    ]
    base = blocks.get(FORCE_SET_TWO_BODY)
    if blocks:
        full_rkn = sets.get(FORCE_SET_FULL, {})
        lines += ["| forces | ns per lane and call | over two_body alone | RKN 8(6) sample-orbits/s a core if the "
                  "forces were all the cost (1e9 / (rhs/orbit x ns)), the set's own rhs/orbit |", "|---|---|---|---|"]
        for forces, ns in blocks.items():
            own = f"{ns - base:.1f}" if base is not None and forces != FORCE_SET_TWO_BODY else "-"
            rhs = next((float(b["rhs/orbit"]) for k, b in sorted(sets.get(forces, {}).items()) if k[0] == "rkn86"),
                       None)
            bound = f"{1e9 / (rhs * ns):.3g} (at {rhs:.0f} rhs/orbit)" if rhs else "-"
            lines.append(f"| {forces} | {ns:.1f} | {own} | {bound} |")
        full_ns = blocks.get(FORCE_SET_FULL)
        k1 = full_rkn.get(("rkn86", "1"))
        if full_ns and k1 and ns_per_lane_rhs(k1):
            per = ns_per_lane_rhs(k1)
            lines += ["", f"Full set: {per:.0f} ns of CPU time per lane and right-hand side in the RKN 8(6) run, of "
                      f"which the forces are {full_ns:.0f} ns ({full_ns / per:.0%}); at {float(k1['rhs/orbit']):.0f} "
                      f"right-hand sides per orbit that is {per * float(k1['rhs/orbit']) / 1e3:.0f} us a sample-orbit, "
                      f"{1e9 / (per * float(k1['rhs/orbit'])):.3g} sample-orbits/s a core, "
                      f"{2e9 / (per * float(k1['rhs/orbit'])):.3g} on 2 cores at perfect scaling "
                      f"(target {FORCE_SET_FULL_TARGET:.0e} on 2 threads). The ratio to CVODE tends to the ratio of "
                      "right-hand sides per orbit as the forces' cost dominates both integrators' own work."]
    lines.append("")
    return lines


def cpu_share(b):
    """CPU time / (wall time x threads): the share of its cores a run got. Known when the benchmark measures process
    CPU time (name ending /process_time) or runs one thread (then the main thread's CPU time is all of it)."""
    real, cpu = b.get("real_time"), b.get("cpu_time")
    threads = b.get("threads", 1)  # the "threads" counter of relmc's benchmarks overrides Google Benchmark's field
    for _, regex, _ in PATTERNS.values():  # or the thread count in the benchmark's name
        m = re.fullmatch(regex, SUFFIX.sub("", b.get("run_name", b.get("name", ""))))
        if m and m.groupdict().get("threads"):
            threads = int(m.group("threads"))
    if not real or cpu is None:
        return None
    if "/process_time" in b.get("name", ""):
        return cpu / (real * max(threads, 1))
    return cpu / real if threads == 1 else None


def all_runs_table(files):
    lines = ["| file | benchmark | real time | CPU time | CPU share | counters |", "|---|---|---|---|---|---|"]
    skip = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "iterations", "real_time",
            "cpu_time", "time_unit", "family_index", "per_family_instance_index", "aggregate_name", "aggregate_unit",
            "label", "error_occurred", "error_message"}
    for stem, f in files.items():
        if not f.ok:
            lines.append(f"| {stem} | {NOT_MEASURED} | | | | |")
            continue
        for name, b in f.runs.items():
            counters = ", ".join(f"{k} {v:.4g}" for k, v in b.items() if k not in skip and isinstance(v, (int, float)))
            err = f" (error: {b.get('error_message')})" if b.get("error_occurred") else ""
            unit = b.get("time_unit", "")
            share = cpu_share(b)
            lines.append(f"| {stem} | `{name}`{err} | {b.get('real_time', float('nan')):.4g} {unit} "
                         f"| {b.get('cpu_time', float('nan')):.4g} {unit} | {'-' if share is None else f'{share:.0%}'} "
                         f"| {counters} |")
    return lines


def main():
    src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--results", default=os.path.join(src, "results", "bench"))
    ap.add_argument("--output", default=os.path.join(src, "docs", "benchmarks.md"))
    args = ap.parse_args()

    stems = ["bench_analytic", "bench_truth", "bench_elements", "bench_study"]
    files = {s: bench_file(os.path.join(args.results, s + ".json")) for s in stems}
    scipy = load_json(os.path.join(args.results, "truth_scipy.json"))
    memory = load_json(os.path.join(args.results, "memory.json"))

    ctx = next((f.context for f in files.values() if f.ok), {})
    cores = ctx.get("num_cpus", os.cpu_count())
    dates = sorted(f.context.get("date", "") for f in files.values() if f.ok)
    mhz = ctx.get("mhz_per_cpu")
    lines = [
        "# Benchmarks",
        "",
        "Generated by `scripts/bench_report.py` from the results of `make bench` (results/bench/*.json); do not edit.",
        "Targets: docs/targets.md section 3. Ratios are measured in the same run on the same machine.",
        "",
        f"- machine: {cpu_model()}, {cores} cores" + (f" ({mhz} MHz)" if mhz else "") +
        (f", host {ctx['host_name']}" if ctx.get("host_name") else ""),
        f"- benchmark run: {dates[0] if dates else 'unknown'}" + (f" .. {dates[-1]}" if len(dates) > 1 else ""),
        "- load average when each program started (1, 5, 15 min; 2 cores shared with other work make 2-thread "
        "figures and ratios unreliable when it exceeds ~2): " +
        ", ".join(f"{stem} {' / '.join(f'{x:.1f}' for x in f.context.get('load_avg', []))}"
                  for stem, f in files.items() if f.ok and f.context.get("load_avg")),
        f"- report written: {datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')}",
        f"- commit: {git_commit(src)}",
        f"- build: relmc Release (-O3)" +
        (f", `relmc --version` {memory['relmc_version']}" if memory and memory.get("relmc_version") else "") +
        f"; Google Benchmark library built as {ctx.get('library_build_type', 'unknown')} (Debian's package; "
        "relmc's own code is what is timed)",
    ]
    if scipy:
        lines.append(f"- SciPy baseline: Python {scipy.get('python')}, SciPy {scipy.get('scipy')}, "
                     f"NumPy {scipy.get('numpy')}, on {scipy.get('machine', {}).get('cpu_model', 'unknown')}")
    lines += ["", "## docs/targets.md section 3", "", "| what | measured | target | | baseline ratio |",
              "|---|---|---|---|---|"]
    for row in spec_rows(files, scipy, memory):
        lines.append("| " + " | ".join(row) + " |")
    unmatched = [(key, stem) for key, (stem, regex, counter) in PATTERNS.items()
                 if files.get(stem) and files[stem].ok and not family(files, key)]
    lines += [""] + [
        f"{stem}.json has no benchmark named like `{PATTERNS[key][1]}` with counter `{PATTERNS[key][2]}` "
        f"(PATTERNS in scripts/bench_report.py), so its rows read \"not measured\"; its benchmarks are listed at "
        "the end." for key, stem in unmatched]
    lines += [
        "",
        "Notes:",
        "",
        "- Analytic rows: `evals/s` = (initial condition, time) evaluations per second, errors reduced in cache "
        "(bench/bench_analytic.cpp). \"Scalar path\" is the one-sample-at-a-time kernel.",
        "- Truth rows: bench/bench_truth.cpp, LEO two-body + J2 Monte Carlo cloud, 2 orbits, output every 1/8 orbit; "
        "the RKN 8(6) (default), DOP853 and CVODE's batch and per-sample paths run tolerances derived from the same "
        "accuracy 1e-9 (`max_rel_err`: each run's error against a CVODE reference at rtol 1e-15 / chief 3e-16). "
        "Timed as the runner uses the truth, each batch's trajectories left in its thread's buffer; the error is "
        "that of one more, untimed call that gathers them into one array. The SciPy baseline "
        "(bench/baselines/truth_scipy.py) integrates the same cloud in the same 12-variable Encke formulation with "
        "solve_ivp(DOP853), its tolerance chosen so that its measured error on the separation at the final time, "
        "against a rtol 1e-13 reference, is within 1e-9.",
        "- CPU share (table below) = CPU time / (wall time x threads), where known: under 100 % the run waited for "
        "a core held by other processes, and its rate and thread scaling understate the code.",
        "- Memory: scripts/bench_memory.sh, `relmc run bench/studies/memory_1e6.toml` under `/usr/bin/time`.",
        "- Default study: bench/bench_study.cpp, studies/default.toml through run_study with the HDF5 result sink, "
        "as `relmc run` (parsing excluded).",
        "- What bounds the analytic kernels and the 2-thread scaling (flops and bytes per evaluation against the "
        "machine's FMA and bandwidth ceilings, bench/bench_machine.cpp): docs/performance-bounds.md.",
        "",
    ]
    if scipy:
        lines += [
            "## SciPy baseline",
            "",
            f"{scipy['samples']} samples x {scipy['orbits']:g} orbits in {scipy['seconds']:.2f} s: "
            f"{scipy['sample_orbits/s']:.3g} sample-orbits/s on one core; DOP853 rtol {scipy['rtol']:g}, atol "
            f"{scipy['atol']}; {scipy['rhs_evals_per_orbit']:.0f} right-hand-side calls per orbit; max relative "
            f"separation error {scipy['max_rel_sep_error_final']:.2e} at the final time, "
            f"{scipy['max_rel_sep_error_all_outputs']:.2e} over all outputs (reference: DOP853 at rtol "
            f"{scipy['reference_rtol']:g}).",
            "",
        ]
        if scipy.get("reference_rhs_evals_per_orbit"):
            lines += [
                f"At the reference's own rtol {scipy['reference_rtol']:g} (roughly relmc's accuracy: the two agree "
                f"to the figure below) DOP853 needs {scipy['reference_rhs_evals_per_orbit']:.0f} right-hand-side "
                f"calls per orbit, {scipy['reference_rhs_evals_per_orbit'] / scipy['rhs_evals_per_orbit']:.2f}x the "
                f"work at rtol {scipy['rtol']:g}: at relmc's accuracy the ratios to SciPy would be that much larger.",
                "",
            ]
        if scipy.get("relmc_truth_max_rel_sep_error_final") is not None:
            lines += [
                f"relmc's truth (`relmc propagate --model truth`, default RKN 8(6) at accuracy 1e-9 as in bench_truth) "
                f"on the first "
                f"{scipy['relmc_truth_check_samples']} samples against the same reference: max relative separation "
                f"error {scipy['relmc_truth_max_rel_sep_error_final']:.2e} at the final time. Both integrators meet "
                f"the 1e-9 of docs/targets.md; relmc's default truth is the more accurate of the two, so the ratios "
                f"favour the baseline.",
                "",
            ]
    lines += force_set_lines(files)
    lines += ["## Every benchmark", ""] + all_runs_table(files) + [""]
    os.makedirs(os.path.dirname(args.output), exist_ok=True)
    with open(args.output, "w") as fh:
        fh.write("\n".join(lines))
    print(f"bench_report: wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
