#!/usr/bin/python3
"""Truth ladder: each model's error against truths of growing fidelity, and what each perturbation adds.

Usage: truth_ladder.py RELMC [--study studies/leo_truth_ladder.toml] [--results DIR] [--figure PNG] [--threads N]
                       [--samples N] [--no-run]

The study file is the top rung (its [truth] forces and [truth.<force>] tables). The lower rungs are written from it
by replacing only [truth] forces and the force tables, so every rung has the same seed, samples, initial states,
rules and models:
  a  two_body + j2                      (constants' J2)
  b  two_body + zonal J2 .. J6          ([truth.zonal] degree = 6)
  c  two_body + gravity_field           (the top rung's [truth.gravity_field] table)
  d  c + drag                           (the top rung's [truth.drag] table)
  e  the study file itself              (d + srp + sun + moon)
Each rung is run with `RELMC run RUNG.toml --output DIR/RUNG.h5 --force --quiet`; then only the result files are
read (docs/hdf5-schema.md): /samples, /results/<rule>/truth/samples (status, separation0),
/results/<rule>/<model>/samples (pos_err_max: the largest position error over the whole grid),
/results/<rule>/<model>/summary, /trajectories/<rule>/{truth,<model>}/r_DC_H (the largest error over the first
orbit) and /time/t (in orbits). Only samples with status 0 at every rung enter, so the rungs compare the same
samples. Quantiles are order statistics x_(ceil(q n)) (numpy's "inverted_cdf"), the definition of the file's
summary tables.

Prints Markdown tables (order statistics over the samples valid at every rung):
  - what each rung does to the truth itself: median / p90 of max |r_truth - r_truth of the rung below| over 1 and
    over 15 orbits;
  - per model and rung: median / p90 of the largest position error over 1 and over 15 orbits [m], the median of it
    divided by the initial separation, and the median over the samples of its change from the rung below;
  - the drag step (rung c -> d) by chief perigee altitude and ballistic-coefficient difference;
  - rungs a and e by chief eccentricity, and rungs a, c, e by formation size (normalized).
Draws FIGURE: per model, the median error at each rung (grouped bars, log scale) and the median size of each rung's
step, with the truth's own shift, for 1 and for 15 orbits.

Cross-checks (exit 1 with a message on any mismatch): each file's /truth record has the rung's forces and every
[truth.<force>] option the rung set, and a force shared with the top rung ran with the same parameters; every rung's
/samples table equals the top rung's (same draws; the drawn velocity's other convention goes through the truth's
frame rate and may differ) and so does the initialized inertial state (x0 .. z0, vx0_w .. vz0_w of truth/samples);
at every rung the file's summary p50 and p90 of pos_err_max of every model equal the order statistics recomputed
here from the per-sample table within the stored quantile_relative_accuracy, and its count equals the number of
status-0 rows; pos_err_max equals the largest error recomputed from the stored trajectories (relative 1e-12); every
model's trajectories are the same bits at every rung (the models never see the truth's forces), so a model's error
moves between rungs by at most the truth's own shift, checked sample by sample; every valid truth trajectory is
smooth on its grid (second differences below 4 h^2 of its median |r|, h the grid's phase step), which catches output
values that jump although the sample's status is 0. Exit 2 on bad arguments or a study without the expected forces.
"""
import argparse
import os
import re
import resource
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py  # noqa: E402
except ImportError:  # pragma: no cover
    sys.exit("truth_ladder.py: h5py is not installed for this interpreter; run it with /usr/bin/python3")

SRC = Path(__file__).resolve().parent.parent

# The rungs below the top, bottom first: (key, label, forces, force tables). A table given as None is copied from
# the top rung's [truth.<force>] table (so the field and the atmosphere are the same as at the top).
LOWER_RUNGS = [
    ("a", "J2", ["two_body", "j2"], {}),
    ("b", "zonal J2..J6", ["two_body", "zonal"], {"zonal": {"degree": 6}}),
    ("c", "20x20 field", ["two_body", "gravity_field"], {"gravity_field": None}),
    ("d", "+ drag", ["two_body", "gravity_field", "drag"], {"gravity_field": None, "drag": None}),
]
TOP_RUNG = ("e", "+ SRP, Sun, Moon")
TOP_EXTRA = {"srp", "sun", "moon"}  # what the top adds to rung d


class CheckFailed(Exception):
    pass


def as_str(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    raise TypeError(f"cannot write {v!r} as TOML")


def rung_text(top_text, name, forces, tables, top_tables):
    """The top study's text with [truth] forces replaced, every [truth.<force>] table dropped and the rung's
    tables appended; the study name gets the rung's suffix (the name does not enter the draws)."""
    out, section = [], None
    for line in top_text.splitlines():
        m = re.match(r"^\s*\[([^\[\]]+)\]\s*(#.*)?$", line)
        if m:
            section = m.group(1).strip()
            if section.startswith("truth."):
                continue
        elif section is not None and section.startswith("truth."):
            continue
        if section == "truth" and re.match(r"^\s*forces\s*=", line):
            line = "forces = [" + ", ".join(toml_value(f) for f in forces) + "]"
        if section == "study" and re.match(r"^\s*name\s*=", line):
            line = f"name = {toml_value(name)}"
        out.append(line)
    for force, table in tables.items():
        table = top_tables[force] if table is None else table
        out.append(f"\n[truth.{force}]")
        out.extend(f"{k} = {toml_value(v)}" for k, v in table.items())
    return "\n".join(out) + "\n"


def set_samples(text, samples):
    return re.sub(r"(?m)^(samples\s*=\s*)\d+", rf"\g<1>{samples}", text, count=1)


def make_rungs(study_path, outdir, samples):
    top_text = study_path.read_text()
    if samples:
        top_text = set_samples(top_text, samples)
        # every draw of every sweep point keeps its trajectory (the one-orbit maxima; trajectories_of = "all")
        top_text = re.sub(r"(?m)^(trajectories\s*=\s*)\d+", rf"\g<1>{samples}", top_text, count=1)
    top = tomllib.loads(top_text)
    top_forces = top["truth"]["forces"]
    top_tables = {k: v for k, v in top["truth"].items() if isinstance(v, dict)}
    if set(top_forces) != set(LOWER_RUNGS[-1][2]) | TOP_EXTRA:
        raise ValueError(f"{study_path}: [truth] forces = {top_forces}, the ladder expects "
                         f"{sorted(set(LOWER_RUNGS[-1][2]) | TOP_EXTRA)}")
    rungs = []
    for key, label, forces, tables in LOWER_RUNGS:
        text = rung_text(top_text, f"{top['study']['name']}_{key}", forces, tables, top_tables)
        rungs.append((key, label, forces, text))
    rungs.append((TOP_RUNG[0], TOP_RUNG[1], top_forces, top_text))

    # Only [truth] forces, the force tables and the study name may differ from the top rung.
    def scalars(t):
        return {k: v for k, v in t.items() if k != "forces" and not isinstance(v, dict)}

    for key, _, forces, text in rungs:
        d = tomllib.loads(text)
        if set(d) != set(top) or any(d[s] != top[s] for s in top if s not in ("study", "truth")):
            raise ValueError(f"rung {key}: a section other than [study] and [truth] differs from the top rung")
        if {k: v for k, v in d["study"].items() if k != "name"} != {k: v for k, v in top["study"].items()
                                                                    if k != "name"}:
            raise ValueError(f"rung {key}: [study] differs from the top rung beyond its name")
        if scalars(d["truth"]) != scalars(top["truth"]) or d["truth"]["forces"] != list(forces):
            raise ValueError(f"rung {key}: [truth] differs from the top rung beyond forces and force tables")
    out = []
    outdir.mkdir(parents=True, exist_ok=True)
    for key, label, forces, text in rungs:
        path = outdir / f"rung_{key}.toml"
        path.write_text(text)
        out.append((key, label, forces, path))
    return out


def run_rungs(relmc, rungs, outdir, threads):
    times = {}
    for key, _, forces, path in rungs:
        out = outdir / f"rung_{key}.h5"
        cmd = [relmc, "run", str(path), "--output", str(out), "--force", "--quiet"]
        if threads:
            cmd += ["--threads", str(threads)]
        t0 = time.monotonic()
        res = subprocess.run(cmd, capture_output=True, text=True)
        times[key] = time.monotonic() - t0
        if res.returncode != 0:
            raise CheckFailed(f"{' '.join(cmd)}: exit {res.returncode}\n{res.stderr}")
        (outdir / f"rung_{key}.log").write_text(res.stdout)
        print(f"rung {key} ({' + '.join(forces)}): relmc run {times[key]:.1f} s", file=sys.stderr)
    return times


def order_stat(x, q):
    """x_(ceil(q n)), 1-based, clamped: the definition of the summary tables' quantiles (docs/hdf5-schema.md)."""
    s = np.sort(x)
    k = min(max(int(np.ceil(q * len(s))), 1), len(s))
    return s[k - 1]


def load(path):
    with h5py.File(path, "r") as f:
        rules = [as_str(r) for r in f.attrs["rules"]]
        models = [as_str(m) for m in f.attrs["models"]]
        if len(rules) != 1:
            raise CheckFailed(f"{path}: the ladder expects one rule, the file has {rules}")
        rule = rules[0]
        t = f["/time/t"][()]
        if as_str(f["/time/t"].attrs["units"]) != "orbit":
            raise CheckFailed(f"{path}: /time/t is not in orbits")
        one = t <= 1.0 + 1e-12
        dt_orbit = float(np.max(np.diff(t)))
        truth = f[f"/results/{rule}/truth/samples"][()]
        n = len(truth)
        r_truth = f[f"/trajectories/{rule}/truth/r_DC_H"][()]
        if not np.array_equal(f["/trajectories/sample_index"][()], np.arange(n)):
            raise CheckFailed(f"{path}: trajectories of {r_truth.shape[0]} of {n} samples; the one-orbit maxima "
                              "need every sample's ([output] trajectories = samples, trajectories_of = \"all\")")
        d = {
            "rule": rule, "models": models, "samples": f["/samples"][()], "status": truth["status"],
            "sep0": truth["separation0"], "init": truth, "dt_orbit": dt_orbit,
            "velocity": as_str(f.attrs["deputy_velocity"]), "forces": [as_str(x) for x in f["/truth"].attrs["forces"]],
            "qacc": float(f.attrs["quantile_relative_accuracy"]), "max15": {}, "max1": {}, "max15_traj": {},
            "records": {k: dict(zip([as_str(x) for x in g.attrs["parameter_names"]],
                                    [as_str(x) for x in g.attrs["parameter_values"]]))
                        for k, g in f["/truth"].items() if "parameter_names" in g.attrs},
            "summary": {}, "one": one, "r_truth": r_truth, "r_model": {},
        }
        for m in models:
            tab = f[f"/results/{rule}/{m}/samples"][()]
            if not np.array_equal(tab["status"], d["status"]):
                raise CheckFailed(f"{path}: status of {m} differs from the truth table's")
            d["r_model"][m] = f[f"/trajectories/{rule}/{m}/r_DC_H"][()]
            err = np.linalg.norm(d["r_model"][m] - r_truth, axis=2)
            d["max15"][m] = tab["pos_err_max"]
            d["max1"][m] = err[:, one].max(axis=1)
            d["max15_traj"][m] = err.max(axis=1)
            summ = f[f"/results/{rule}/{m}/summary"][()]
            row = summ[[as_str(c) == "pos_err_max" for c in summ["column"]]][0]
            d["summary"][m] = {k: float(row[k]) for k in ("count", "p50", "p90")}
    return d


def check_records(key, d, truth_table, top):
    """The file's /truth/<force> record (what the engine ran) holds every option the rung's [truth.<force>] table
    set, and a force shared with the top rung ran with the same parameters there (same field file, same density
    model). Files written before relmc recorded the forces have no records and skip this check."""
    if not d["records"]:
        return
    for force, table in ((k, v) for k, v in truth_table.items() if isinstance(v, dict)):
        rec = d["records"].get(force)
        if rec is None:
            raise CheckFailed(f"rung {key}: no /truth/{force} record in the file")
        for name, value in table.items():
            got = rec.get(name)
            same = got is not None and (got == str(value) if isinstance(value, str) else
                                        np.isclose(float(got), float(value), rtol=1e-15, atol=0))
            if not same:
                raise CheckFailed(f"rung {key}: [truth.{force}] {name} = {value!r}, the file's record has {got!r}")
    for force, rec in d["records"].items():
        if force in top["records"] and rec != top["records"][force]:
            other = top["records"][force]
            diff = sorted(k for k in set(rec) | set(other) if rec.get(k) != other.get(k))
            raise CheckFailed(f"rung {key}: /truth/{force} differs from the top rung's in {diff}")


def cross_check(key, d, top):
    """One check per rung and model, from the stored per-sample table recomputed a different way."""
    # The drawn inputs are the same at every rung; the drawn velocity's other reading (`_w` for a rotating study,
    # `_rot` for an inertial one) goes through the truth's frame rate, which depends on the forces, so it may differ.
    # The initialized deputy (the rule's inertial state, what every model and the truth start from) must not.
    other = ("vx_w", "vy_w", "vz_w") if d["velocity"] == "rotating" else ("vx_rot", "vy_rot", "vz_rot")
    for c in d["samples"].dtype.names:
        if c not in other and not np.array_equal(d["samples"][c], top["samples"][c]):
            raise CheckFailed(f"rung {key}: /samples column {c} differs from the top rung's: not the same draws")
    for c in ("x0", "y0", "z0", "vx0_w", "vy0_w", "vz0_w"):
        if not np.array_equal(d["init"][c], top["init"][c]):
            raise CheckFailed(f"rung {key}: initialized state {c} differs from the top rung's")
    # The models see only the initial state (the same at every rung) and the constants, never the truth's forces:
    # their predictions must be the same bits at every rung, so a change of a model's error between two rungs is at
    # most the truth's own shift between them (triangle inequality), sample by sample and time by time.
    if d["models"] != top["models"]:
        raise CheckFailed(f"rung {key}: models {d['models']} are not the top rung's {top['models']}")
    for m in d["models"]:
        if not np.array_equal(d["r_model"][m], top["r_model"][m]):
            raise CheckFailed(f"rung {key}: the {m} trajectories differ from the top rung's although the model "
                              "does not see the truth's forces")
    ok = d["status"] == 0
    # The truth must be smooth on its grid: relative motion sampled at a phase step h = 2 pi dt (dt in orbits) has
    # second differences |r_k - (r_k-1 + r_k+1) / 2| of about h^2 / 2 of its amplitude (0.121 of the sample's median
    # |r| at most in this study at 16 points an orbit); a lane whose output jumps (a value from another sample, a
    # failed interpolation) shows as a far larger one although its status is 0. Bound: 4 h^2 x the median |r|.
    h = 2.0 * np.pi * d["dt_orbit"]
    r = d["r_truth"][ok]
    d2 = np.linalg.norm(r[:, 1:-1] - 0.5 * (r[:, :-2] + r[:, 2:]), axis=2).max(axis=1)
    scale = np.median(np.linalg.norm(r, axis=2), axis=1)
    bad = d2 > 4.0 * h * h * scale
    if bad.any():
        i = np.flatnonzero(bad)
        j = int(i[np.argmax(d2[i] / scale[i])])
        rows = np.flatnonzero(ok)
        raise CheckFailed(f"rung {key} ({' + '.join(d['forces'])}): the truth trajectories of {len(i)} of {len(r)} "
                          f"valid samples jump; sample {rows[j]}: second difference {d2[j]:.4g} m against a median "
                          f"|r| of {scale[j]:.4g} m (bound {4 * h * h:.3g} x): not relative motion, a truth output "
                          "error")
    for m in d["models"]:
        x = d["max15"][m][ok]
        s = d["summary"][m]
        if s["count"] != len(x):
            raise CheckFailed(f"rung {key} {m}: summary count {s['count']:.0f} != {len(x)} status-0 rows")
        for q, col in ((0.5, "p50"), (0.9, "p90")):
            mine = order_stat(x, q)
            if abs(s[col] - mine) > d["qacc"] * abs(mine):
                raise CheckFailed(f"rung {key} {m}: summary {col} of pos_err_max {s[col]:.6g} m, recomputed "
                                  f"{mine:.6g} m: off by {abs(s[col] / mine - 1):.3g} > {d['qacc']:.3g}")
        rt = d["max15_traj"][m][ok]
        bad = np.abs(rt - x) > 1e-12 * np.abs(x)
        if bad.any():
            i = np.flatnonzero(bad)[0]
            raise CheckFailed(f"rung {key} {m}: pos_err_max {x[i]:.17g} m of a sample, its trajectory gives "
                              f"{rt[i]:.17g} m")


def fmt(v):
    if not np.isfinite(v):
        return "-"
    a = abs(v)
    return f"{v:.3g}" if 1e-2 <= a < 1e5 or a == 0 else f"{v:.2e}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("relmc", help="relmc executable")
    ap.add_argument("--study", default=str(SRC / "studies/leo_truth_ladder.toml"), help="the top rung's study")
    ap.add_argument("--results", default=str(SRC / "build/figure-results/leo_truth_ladder"),
                    help="where the rung studies, result files and logs go")
    ap.add_argument("--figure", default=str(SRC / "docs/figures/leo_truth_ladder.png"))
    ap.add_argument("--threads", type=int, default=0, help="relmc run --threads (default: relmc's)")
    ap.add_argument("--samples", type=int, default=0, help="override [study] samples (quick looks only)")
    ap.add_argument("--no-run", action="store_true", help="read the result files of an earlier run")
    args = ap.parse_args()
    outdir = Path(args.results)
    try:
        rungs = make_rungs(Path(args.study), outdir, args.samples)
    except (OSError, ValueError, tomllib.TOMLDecodeError) as exc:
        print(f"truth_ladder.py: {exc}", file=sys.stderr)
        return 2
    load0 = os.getloadavg()
    try:
        if not args.no_run:
            if not os.access(args.relmc, os.X_OK):
                print(f"truth_ladder.py: relmc executable '{args.relmc}' not found", file=sys.stderr)
                return 2
            t0 = time.monotonic()
            cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            times = run_rungs(args.relmc, rungs, outdir, args.threads)
            total = time.monotonic() - t0
            cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
            load1 = os.getloadavg()
            print(f"all rungs: relmc run {total:.1f} s wall ({', '.join(f'{k} {v:.1f}' for k, v in times.items())}), "
                  f"{cpu:.1f} s CPU, on {os.cpu_count()} cores; load average (1 min) {load0[0]:.1f} before, "
                  f"{load1[0]:.1f} after", file=sys.stderr)
        data = {key: load(outdir / f"rung_{key}.h5") for key, *_ in rungs}
        top = data[rungs[-1][0]]
        for key, _, forces, path in rungs:
            if data[key]["forces"] != list(forces):
                raise CheckFailed(f"rung {key}: the file's /truth forces {data[key]['forces']} are not {forces}")
            check_records(key, data[key], tomllib.loads(path.read_text())["truth"], top)
            cross_check(key, data[key], top)
    except CheckFailed as exc:
        print(f"truth_ladder.py: CHECK FAILED: {exc}", file=sys.stderr)
        return 1

    try:
        report(rungs, data, Path(args.study).name, Path(args.figure))
    except CheckFailed as exc:
        print(f"truth_ladder.py: CHECK FAILED: {exc}", file=sys.stderr)
        return 1
    return 0


def median_or_nan(x, q=0.5):
    return order_stat(x, q) if len(x) else float("nan")


def report(rungs, data, study_name, figure):
    top = data[rungs[-1][0]]
    models, rule = top["models"], top["rule"]
    keys = [k for k, *_ in rungs]
    labels = {k: lab for k, lab, *_ in rungs}
    ok = np.logical_and.reduce([data[k]["status"] == 0 for k in keys])
    n_ok = int(ok.sum())
    sep0 = top["sep0"][ok]
    smp = top["samples"][ok]
    one = top["one"]

    # The truth's own shift from the rung below: max over the horizon of |r_truth,k - r_truth,k-1| per sample.
    shift = {}
    for j, k in enumerate(keys[1:], start=1):
        dr = np.linalg.norm(data[k]["r_truth"][ok] - data[keys[j - 1]]["r_truth"][ok], axis=2)
        shift[k] = {"1": dr[:, one].max(axis=1), "15": dr.max(axis=1)}

    # The bound the identical model trajectories guarantee (cross_check): a model's error moves by at most the truth's
    # shift. Checked here on the stored maxima, so that a model error growing beyond the perturbation fails loudly.
    for j, k in enumerate(keys[1:], start=1):
        for m in models:
            for hz in ("1", "15"):
                step = np.abs(data[k][f"max{hz}"][m][ok] - data[keys[j - 1]][f"max{hz}"][m][ok])
                excess = step - shift[k][hz] * (1 + 1e-9) - 1e-9
                if (excess > 0).any():
                    i = int(np.argmax(excess))
                    raise CheckFailed(f"rung {k} {m}: over {hz} orbit(s) the error of a sample changed by "
                                      f"{step[i]:.6g} m, more than the truth's own shift {shift[k][hz][i]:.6g} m")

    print(f"cross-checks passed: the same draws, initial states and model trajectories at every rung; smooth truth "
          f"trajectories; summary p50 / p90 / count of pos_err_max equal "
          f"the recomputed order statistics within {top['qacc']:.3g} for every model at every rung; pos_err_max "
          "equals the maximum over the stored trajectories; no model error moved by more than the truth's shift",
          file=sys.stderr)

    stats = {}
    for j, k in enumerate(keys):
        d = data[k]
        for m in models:
            e1, e15 = d["max1"][m][ok], d["max15"][m][ok]
            s = {"m1": order_stat(e1, 0.5), "p1": order_stat(e1, 0.9), "n1": order_stat(e1 / sep0, 0.5),
                 "m15": order_stat(e15, 0.5), "p15": order_stat(e15, 0.9), "n15": order_stat(e15 / sep0, 0.5)}
            if j:
                below = data[keys[j - 1]]
                for hz, e in (("1", e1), ("15", e15)):
                    inc = e - below[f"max{hz}"][m][ok]
                    s[f"inc{hz}"] = order_stat(inc, 0.5)
                    s[f"absinc{hz}"] = order_stat(np.abs(inc), 0.5)
            stats[m, k] = s

    print(f"\nTruth ladder, {study_name}: {n_ok} of {len(ok)} samples valid at every rung; rule {rule}.")
    print("\nWhat each rung does to the truth itself: the largest |r_truth - r_truth of the rung below| over the "
          "horizon [m] (median / p90 over the samples; norm.: median of it / initial separation)\n")
    print("| rung | adds | 1 orbit median | 1 orbit p90 | 15 orbits median | 15 orbits p90 | 15 orbits norm. |")
    print("|---|---|---|---|---|---|---|")
    for k in keys[1:]:
        a, b = shift[k]["1"], shift[k]["15"]
        print(f"| {k} | {labels[k]} | {fmt(order_stat(a, 0.5))} | {fmt(order_stat(a, 0.9))} | "
              f"{fmt(order_stat(b, 0.5))} | {fmt(order_stat(b, 0.9))} | {fmt(order_stat(b / sep0, 0.5))} |")

    print("\nEach model against each rung: the largest position error over the first orbit and over all 15 [m] "
          "(median / p90 over the samples; norm.: median of error / initial separation); step: median over the "
          "samples of the change of the 15-orbit error from the rung below, and of its size\n")
    print("| model | rung | 1 orbit median | 1 orbit p90 | 1 orbit norm. | 15 orbits median | 15 orbits p90 | "
          "15 orbits norm. | step 15 median | abs. step 15 median |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for m in models:
        for j, k in enumerate(keys):
            s = stats[m, k]
            inc = (fmt(s["inc15"]), fmt(s["absinc15"])) if j else ("-", "-")
            print(f"| `{m}` | {k}: {labels[k]} | {fmt(s['m1'])} | {fmt(s['p1'])} | {fmt(s['n1'])} | "
                  f"{fmt(s['m15'])} | {fmt(s['p15'])} | {fmt(s['n15'])} | {inc[0]} | {inc[1]} |")

    # Where the drag drift comes from: rungs c and d by perigee altitude and ballistic-coefficient difference.
    hp = smp["hp_m"] / 1e3
    dB = smp["cd_area_over_mass_deputy"] / smp["cd_area_over_mass_chief"] - 1.0
    hp_bands = [(350, 467), (467, 583), (583, 700)]
    db_bands = [(0.0, 0.1), (0.1, 0.2)]
    cells = [(h, b) for h in hp_bands for b in db_bands]
    print("\nThe drag step by chief perigee altitude hp and ballistic-coefficient difference dB = deputy / chief "
          "C_D A/m - 1: median over the cell's samples of the 15-orbit error at rung c -> at rung d [m], "
          "(samples)\n")
    print("| model | " + " | ".join(f"hp {h[0]}..{h[1]} km, dB {b[0]:.0%}..{b[1]:.0%}" for h, b in cells) + " |")
    print("|---|" + "---|" * len(cells))
    sels = [(hp >= h[0]) & (hp <= h[1]) & (dB >= b[0]) & (dB <= b[1]) for h, b in cells]
    row = [f"{fmt(median_or_nan(shift['d']['1'][sel]))} ({int(sel.sum())})" for sel in sels]
    print("| truth shift d - c, 1 orbit | " + " | ".join(row) + " |")
    row = [f"{fmt(median_or_nan(shift['d']['15'][sel]))} ({int(sel.sum())})" for sel in sels]
    print("| truth shift d - c, 15 orbits | " + " | ".join(row) + " |")
    for m in models:
        row = [f"{fmt(median_or_nan(data['c']['max15'][m][ok][sel]))} -> "
               f"{fmt(median_or_nan(data['d']['max15'][m][ok][sel]))}" for sel in sels]
        print(f"| `{m}` | " + " | ".join(row) + " |")

    # Chief eccentricity bands: the circular-chief models (cw, schweighart_sedwick) against the others.
    e_bands = [(0.001, 0.01), (0.01, 0.03), (0.03, 0.05)]
    esel = [(smp["e"] >= lo) & (smp["e"] <= hi) for lo, hi in e_bands]
    print("\nBy chief eccentricity: median of the largest error / initial separation over the first orbit / over 15 "
          "orbits, at rung a (J2) and at rung e (full truth)\n")
    print("| model | " + " | ".join(f"e {lo:g}..{hi:g} ({int(sel.sum())} samples)" for (lo, hi), sel in
                                    zip(e_bands, esel)) + " |")
    print("|---|" + "---|" * len(e_bands))
    for m in models:
        row = []
        for sel in esel:
            v = [fmt(median_or_nan(data[k][f"max{hz}"][m][ok][sel] / sep0[sel])) for k in ("a", "e") for hz in "1"]
            v15 = [fmt(median_or_nan(data[k]["max15"][m][ok][sel] / sep0[sel])) for k in ("a", "e")]
            row.append(f"a: {v[0]} / {v15[0]}; e: {v[1]} / {v15[1]}")
        print(f"| `{m}` | " + " | ".join(row) + " |")

    # Separation classes: the larger of the radial and cross-track offsets.
    off = np.round(np.maximum(np.abs(smp["x_m"]), np.abs(smp["z_m"])), 2)
    classes = sorted(set(off))
    for hz, span in (("1", "the first orbit"), ("15", "15 orbits")):
        print(f"\nBy formation size (the larger of the radial and cross-track offsets; separations in brackets): "
              f"median of the largest error over {span} / initial separation at rungs a (J2) / c (20 x 20 field) / "
              "e (full truth)\n")
        print("| model | " + " | ".join(f"offset {c:g} m (sep. {sep0[off == c].min():.0f} .. "
                                        f"{sep0[off == c].max():.0f} m, {int((off == c).sum())} samples)"
                                        for c in classes) + " |")
        print("|---|" + "---|" * len(classes))
        for m in models:
            row = []
            for c in classes:
                sel = off == c
                row.append(" / ".join(fmt(order_stat(data[k][f"max{hz}"][m][ok][sel] / sep0[sel], 0.5))
                                      for k in ("a", "c", "e")))
            print(f"| `{m}` | " + " | ".join(row) + " |")

    # Figure: per horizon, grouped bars of the median per rung (left) and of the per-sample steps (right), with the
    # truth's own shift (the bound of every step) as a black tick.
    fig, axes = plt.subplots(2, 2, figsize=(15, 9.5), constrained_layout=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    x = np.arange(len(models))
    w = 0.8 / len(keys)
    wi = 0.8 / (len(keys) - 1)
    for r, hz in enumerate(("1", "15")):
        ax, axd = axes[r, 0], axes[r, 1]
        for j, k in enumerate(keys):
            ax.bar(x + (j - (len(keys) - 1) / 2) * w, [stats[m, k]["m" + hz] for m in models], w, color=colors[j],
                   label=f"{k}: {labels[k]}")
            if j:
                xs = x + (j - 1 - (len(keys) - 2) / 2) * wi
                axd.bar(xs, [stats[m, k]["absinc" + hz] for m in models], wi, color=colors[j],
                        label=f"{k} - {keys[j - 1]}: {labels[k]}")
                axd.plot(xs, np.full(len(models), order_stat(shift[k][hz], 0.5)), "k_", ms=14, mew=2,
                         label="truth's own shift (median)" if j == 1 else None)
        for a in (ax, axd):
            a.set_yscale("log")
            a.set_xticks(x, models, rotation=12)
            a.grid(True, axis="y", which="both", alpha=0.3)
        span = "the first orbit" if hz == "1" else "15 orbits"
        ax.set_ylabel("median max position error [m]")
        ax.set_title(f"each model against each rung of the truth: largest error over {span}", fontsize=10)
        axd.set_ylabel("median |error - error one rung below| [m]")
        axd.set_title(f"what each rung adds over {span} (black: the truth's own shift, median)", fontsize=10)
    axes[0, 0].legend(fontsize=8, loc="upper right")
    axes[0, 1].legend(fontsize=8, loc="center", bbox_to_anchor=(0.5, 0.36), ncol=3, framealpha=0.9)
    fig.suptitle(f"LEO truth ladder ({study_name}, {n_ok} samples, rule {rule}): perigee 350..700 km, "
                 "e 0.001..0.05, separations 100 m..10 km, C_D A/m difference 0..20 %", fontsize=11)
    figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(figure, dpi=100)
    print(f"\n{figure}")


if __name__ == "__main__":
    sys.exit(main())
