#!/usr/bin/python3
"""Drag assessment: every model, the drag-aware Koenig-Guffanti-D'Amico STMs included, against truths with drag.

Usage: drag_assessment.py RELMC [--study studies/leo_drag_assessment.toml] [--results DIR] [--figure PNG]
                          [--threads N] [--samples N] [--no-run]

The study file is run as given and in three variants written from it, which change only [truth] forces (and add
[truth.gravity_field] degree = 20) and the `derivatives` option of the drag models ([models.koenig_j2_drag],
[models.koenig_j2_drag_eccentric]), so every run has the same seed, samples and initial states:
  j2_gauss     the study file: two_body + j2 + drag, derivatives = "gauss"
  j2_fit       the same truth, derivatives = "fit"
  field_gauss  two_body + gravity_field 20 x 20 + drag (the truth ladder's rung d), "gauss"
  field_fit    the same, "fit"
Each is run with `RELMC run RUN.toml --output DIR/RUN.h5 --force --quiet`; then only the result files are read
(docs/hdf5-schema.md): /samples (hp_m, e, cd_area_over_mass of chief and deputy), /results/<rule>/truth/samples
(status, separation0), /trajectories/<rule>/{truth,<model>}/r_DC_H (every sample's: the largest error up to 1, 2, 5,
10 and 15 orbits), /models/<model> (the options each model ran with) and /time/t (in orbits). Only samples with status
0 in every run enter; koenig_j2_drag_eccentric's figures are over the samples of its domain (chief e >= 0.05: the
e = 0.07 ones), where its predictions are finite. Quantiles are order statistics x_(ceil(q n)).

Prints Markdown tables (median, p90 in parentheses, over the valid samples):
  - per truth, every model's largest position error over 1 / 5 / 15 orbits divided by the initial separation, and
    over 15 orbits in meters, the drag models once per derivative source;
  - the 15-orbit error [m] of koenig_j2 and of koenig_j2_drag (gauss, fit) by chief perigee altitude (the swept
    350 / 500 / 700 km) and ballistic-coefficient difference dB (0 .. 10 %, 10 .. 20 %), the normalized one by
    formation size and eccentricity, and koenig_j2_drag_eccentric against koenig_j2_drag on the e = 0.07 chiefs.
Draws FIGURE: per truth, the median normalized error against the horizon for the J2 models and the drag models, and
the 15-orbit median error [m] by perigee altitude and dB.

Cross-checks (exit 1 with a message on a mismatch): each file's /models/<model> records the derivatives the run asked
for (option_texts); every run's /samples equals the first run's (same draws); a drag-blind model's trajectories are
the same bits in all four runs (it sees neither the truth nor the derivatives option); with derivatives = "gauss" the
drag models' trajectories are the same bits under both truths (gauss reads only the truth's density model and the
coefficients, which the truths share); koenig_j2_drag_eccentric is NaN exactly for the chiefs of mean e < 0.05, i.e.
here for e = 0.001 and 0.02 and for none of e = 0.07. Exit 2 on bad arguments.
"""
import argparse
import re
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
    sys.exit("drag_assessment.py: h5py is not installed for this interpreter; run it with /usr/bin/python3")

SRC = Path(__file__).resolve().parent.parent
DRAG_MODELS = ("koenig_j2_drag", "koenig_j2_drag_eccentric")
FIELD_FORCES = ["two_body", "gravity_field", "drag"]
# (key, label, field truth?, derivatives)
RUNS = [
    ("j2_gauss", "J2 + drag", False, "gauss"),
    ("j2_fit", "J2 + drag", False, "fit"),
    ("field_gauss", "20x20 field + drag", True, "gauss"),
    ("field_fit", "20x20 field + drag", True, "fit"),
]
HORIZONS = (1, 2, 5, 10, 15)


class CheckFailed(Exception):
    pass


def as_str(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def run_text(text, name, field, derivatives):
    """The study's text with [truth] forces replaced (field: the 20 x 20 field instead of J2, and its table), the
    drag models' derivatives set, and the study name suffixed."""
    out, section = [], None
    for line in text.splitlines():
        m = re.match(r"^\s*\[([^\[\]]+)\]\s*(#.*)?$", line)
        if m:
            section = m.group(1).strip()
        if section == "truth" and field and re.match(r"^\s*forces\s*=", line):
            line = "forces = [" + ", ".join(f'"{f}"' for f in FIELD_FORCES) + "]"
        if section in ("models." + d for d in DRAG_MODELS) and re.match(r"^\s*derivatives\s*=", line):
            line = f'derivatives = "{derivatives}"'
        if section == "study" and re.match(r"^\s*name\s*=", line):
            line = f'name = "{name}"'
        out.append(line)
    if field:
        out += ["", "[truth.gravity_field]", "degree = 20"]
    return "\n".join(out) + "\n"


def make_runs(study_path, outdir, samples):
    text = study_path.read_text()
    if samples:
        text = re.sub(r"(?m)^(samples\s*=\s*)\d+", rf"\g<1>{samples}", text, count=1)
        # every draw of every sweep point keeps its trajectory (the study says trajectories_of = "all")
        text = re.sub(r"(?m)^(trajectories\s*=\s*)\d+", rf"\g<1>{samples}", text, count=1)
    study = tomllib.loads(text)
    if study["truth"]["forces"] != ["two_body", "j2", "drag"]:
        raise ValueError(f"{study_path}: [truth] forces = {study['truth']['forces']}, expected two_body, j2, drag")
    for d in DRAG_MODELS:
        if study["models"].get(d, {}).get("derivatives") != "gauss":
            raise ValueError(f"{study_path}: expected [models.{d}] derivatives = \"gauss\"")
    outdir.mkdir(parents=True, exist_ok=True)
    runs = []
    for key, label, field, derivatives in RUNS:
        t = run_text(text, f"{study['study']['name']}_{key}", field, derivatives)
        d = tomllib.loads(t)
        # Only [truth] forces / [truth.gravity_field], the drag models' derivatives and the name may differ.
        for s in study:
            if s not in ("study", "truth", "models") and d[s] != study[s]:
                raise ValueError(f"run {key}: [{s}] differs from the study's")
        path = outdir / f"{key}.toml"
        path.write_text(t)
        runs.append((key, label, field, derivatives, path))
    return runs


def run_all(relmc, runs, outdir, threads):
    for key, _, _, _, path in runs:
        cmd = [relmc, "run", str(path), "--output", str(outdir / f"{key}.h5"), "--force", "--quiet"]
        if threads:
            cmd += ["--threads", str(threads)]
        t0 = time.monotonic()
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            raise CheckFailed(f"{' '.join(cmd)}: exit {res.returncode}\n{res.stderr}")
        print(f"run {key}: relmc run {time.monotonic() - t0:.1f} s", file=sys.stderr)


def load(path, derivatives):
    with h5py.File(path, "r") as f:
        rules = [as_str(r) for r in f.attrs["rules"]]
        if len(rules) != 1:
            raise CheckFailed(f"{path}: one rule expected, the file has {rules}")
        rule = rules[0]
        models = [as_str(m) for m in f.attrs["models"]]
        t = f["/time/t"][()]
        if as_str(f["/time/t"].attrs["units"]) != "orbit":
            raise CheckFailed(f"{path}: /time/t is not in orbits")
        for m in DRAG_MODELS:
            if m not in models:
                raise CheckFailed(f"{path}: model {m} missing")
            g = f[f"/models/{m}"].attrs
            opts = dict(zip([as_str(x) for x in g["option_names"]], [as_str(x) for x in g["option_texts"]]))
            if opts.get("derivatives") != derivatives:
                raise CheckFailed(f"{path}: /models/{m} records derivatives = {opts.get('derivatives')!r}, the run "
                                  f"asked for {derivatives!r}")
        truth = f[f"/results/{rule}/truth/samples"][()]
        r_truth = f[f"/trajectories/{rule}/truth/r_DC_H"][()]
        if not np.array_equal(f["/trajectories/sample_index"][()], np.arange(len(truth))):
            raise CheckFailed(f"{path}: trajectories of {r_truth.shape[0]} of {len(truth)} samples; every sample's is "
                              "needed ([output] trajectories = samples, trajectories_of = \"all\")")
        d = {"t": t, "samples": f["/samples"][()], "status": truth["status"], "sep0": truth["separation0"],
             "models": models, "r_model": {}, "err": {}}
        for m in models:
            d["r_model"][m] = f[f"/trajectories/{rule}/{m}/r_DC_H"][()]
            d["err"][m] = np.linalg.norm(d["r_model"][m] - r_truth, axis=2)
    return d


def cross_check(data):
    first = data["j2_gauss"]
    for key, d in data.items():
        for c in first["samples"].dtype.names:
            if c in ("vx_w", "vy_w", "vz_w"):
                continue  # the drawn velocity's other reading goes through the truth's frame rate
            if not np.array_equal(d["samples"][c], first["samples"][c]):
                raise CheckFailed(f"run {key}: /samples column {c} differs from j2_gauss's: not the same draws")
        for m in d["models"]:
            if m not in DRAG_MODELS and not np.array_equal(d["r_model"][m], first["r_model"][m], equal_nan=True):
                raise CheckFailed(f"run {key}: the {m} trajectories differ from j2_gauss's although {m} sees neither "
                                  "the truth nor the derivatives")
    for m in DRAG_MODELS:
        if not np.array_equal(data["j2_gauss"]["r_model"][m], data["field_gauss"]["r_model"][m], equal_nan=True):
            raise CheckFailed(f"{m} with derivatives = gauss predicts differently under the two truths, which share "
                              "the density model and the coefficients gauss reads")
    e = first["samples"]["e"]
    for key, d in data.items():
        nan = np.isnan(d["r_model"]["koenig_j2_drag_eccentric"]).any(axis=(1, 2))
        valid = d["status"] == 0
        if not np.array_equal(nan[valid], (e < 0.05)[valid]):
            raise CheckFailed(f"run {key}: koenig_j2_drag_eccentric's NaN predictions are not exactly the chiefs "
                              "below e = 0.05")
        if np.isnan(d["r_model"]["koenig_j2_drag"][valid]).any():
            raise CheckFailed(f"run {key}: koenig_j2_drag predicts NaN for a valid sample")


def order_stat(x, q):
    s = np.sort(x)
    if len(s) == 0:
        return np.nan
    k = min(max(int(np.ceil(q * len(s))), 1), len(s))
    return s[k - 1]


def fmt(v):
    if not np.isfinite(v):
        return "-"
    a = abs(v)
    return f"{v:.3g}" if 1e-2 <= a < 1e5 or a == 0 else f"{v:.2e}"


def med_p90(x):
    return f"{fmt(order_stat(x, 0.5))} ({fmt(order_stat(x, 0.9))})"


def horizon_max(d, m, h):
    k = d["t"] <= h + 1e-9
    return d["err"][m][:, k].max(axis=1)


def labelled(data):
    """(row label, run key, model) of the table and figure rows: the drag-blind models from the gauss run, then the
    drag models once per source, each group in the file's order."""
    models = data["j2_gauss"]["models"]
    rows = [(f"`{m}`", "gauss", m) for m in models if m not in DRAG_MODELS]
    for m in (m for m in models if m in DRAG_MODELS):
        rows += [(f"`{m}` gauss", "gauss", m), (f"`{m}` fit", "fit", m)]
    return rows


def sample_axes(data):
    """The per-sample axes every table and panel is cut along (the samples of the first run; all runs share them):
    the /samples columns, the initial separation, the eccentric chiefs, the ballistic difference, perigee [km]."""
    first = data["j2_gauss"]
    s = first["samples"]
    return (s, first["sep0"], s["e"] >= 0.05,
            s["cd_area_over_mass_deputy"] / s["cd_area_over_mass_chief"] - 1.0, s["hp_m"] / 1e3)


def tables(data, ok):
    s, sep, ecc, dB, hp = sample_axes(data)
    size = np.maximum(np.abs(s["x_m"]), np.abs(s["z_m"]))
    out = []
    for truth, label in (("j2", "J2 + drag"), ("field", "20x20 field + drag")):
        out.append(f"\n### Truth {label}: largest position error / initial separation over 1 / 5 / 15 orbits, "
                   "median (p90), and over 15 orbits [m]\n")
        out.append("| model | 1 orbit | 5 orbits | 15 orbits | 15 orbits [m] |")
        out.append("|---|---|---|---|---|")
        for row, src, m in labelled(data):
            d = data[f"{truth}_{src}"]
            sel = ok & ecc if m == "koenig_j2_drag_eccentric" else ok
            cells = [med_p90(horizon_max(d, m, h)[sel] / sep[sel]) for h in (1, 5, 15)]
            extra = " (e = 0.07 only)" if m == "koenig_j2_drag_eccentric" else ""
            out.append(f"| {row}{extra} | " + " | ".join(cells) + f" | {med_p90(horizon_max(d, m, 15)[sel])} |")
        out.append(f"\n### Truth {label}: median 15-orbit error [m] by perigee altitude hp and C_D A/m difference dB "
                   "(koenig_j2 / koenig_j2_drag gauss / fit)\n")
        hp_values = sorted(set(np.round(hp, 3)))
        db_bins = [(0.0, 0.10), (0.10, 0.20)]
        out.append("| dB | " + " | ".join(f"hp {h:.0f} km" for h in hp_values) + " |")
        out.append("|---|" + "---|" * len(hp_values))
        for lo, hi in db_bins:
            cells = []
            for h in hp_values:
                sel = ok & (np.abs(hp - h) < 1e-3) & (dB >= lo) & (dB < hi + 1e-12)
                v = [order_stat(horizon_max(data[f"{truth}_{src}"], m, 15)[sel], 0.5)
                     for src, m in (("gauss", "koenig_j2"), ("gauss", "koenig_j2_drag"), ("fit", "koenig_j2_drag"))]
                cells.append(" / ".join(fmt(x) for x in v) + f" (n={int(sel.sum())})")
            out.append(f"| {100 * lo:.0f} .. {100 * hi:.0f} % | " + " | ".join(cells) + " |")
        out.append(f"\n### Truth {label}: median 15-orbit error / separation by formation size and eccentricity "
                   "(koenig_j2 / koenig_j2_drag gauss / fit)\n")
        sizes = [(0, 200, "100 m"), (200, 2000, "0.7 .. 1 km"), (2000, 1e9, "7 .. 10 km")]
        eccs = [(0.0, 0.005, "e = 0.001"), (0.005, 0.05, "e = 0.02"), (0.05, 1.0, "e = 0.07")]
        out.append("| size | " + " | ".join(x[2] for x in eccs) + " |")
        out.append("|---|" + "---|" * len(eccs))
        for lo, hi, name in sizes:
            cells = []
            for elo, ehi, _ in eccs:
                sel = ok & (size > lo) & (size <= hi) & (s["e"] > elo) & (s["e"] <= ehi)
                v = [order_stat((horizon_max(data[f"{truth}_{src}"], m, 15) / sep)[sel], 0.5)
                     for src, m in (("gauss", "koenig_j2"), ("gauss", "koenig_j2_drag"), ("fit", "koenig_j2_drag"))]
                cells.append(" / ".join(fmt(x) for x in v))
            out.append(f"| {name} | " + " | ".join(cells) + " |")
        sel = ok & ecc
        out.append(f"\nTruth {label}, e = 0.07 ({int(sel.sum())} samples): median 15-orbit error [m], "
                   "koenig_j2_drag_eccentric / koenig_j2_drag: gauss "
                   + " / ".join(fmt(order_stat(horizon_max(data[f"{truth}_gauss"], m, 15)[sel], 0.5))
                                for m in ("koenig_j2_drag_eccentric", "koenig_j2_drag"))
                   + ", fit "
                   + " / ".join(fmt(order_stat(horizon_max(data[f"{truth}_fit"], m, 15)[sel], 0.5))
                                for m in ("koenig_j2_drag_eccentric", "koenig_j2_drag")))
    return "\n".join(out)


def figure(data, ok, path):
    s, sep, ecc, dB, hp = sample_axes(data)
    curves = [("koenig_j2", "gauss", "koenig_j2", "C0", "-"), ("gim_alfriend", "gauss", "gim_alfriend", "C1", "-"),
              ("yamanaka_ankersen", "gauss", "yamanaka_ankersen", "C2", "-"),
              ("koenig_j2_drag, gauss", "gauss", "koenig_j2_drag", "C3", "-"),
              ("koenig_j2_drag, fit", "fit", "koenig_j2_drag", "C3", "--"),
              ("koenig_j2_drag_eccentric, gauss (e = 0.07)", "gauss", "koenig_j2_drag_eccentric", "C4", "-"),
              ("koenig_j2_drag_eccentric, fit (e = 0.07)", "fit", "koenig_j2_drag_eccentric", "C4", "--")]
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5))
    hs = np.arange(1, 16)
    for row, (truth, label) in enumerate((("j2", "J2 + drag"), ("field", "20x20 field + drag"))):
        ax = axes[row, 0]
        for name, src, m, col, ls in curves:
            d = data[f"{truth}_{src}"]
            sel = ok & ecc if m == "koenig_j2_drag_eccentric" else ok
            y = [order_stat((horizon_max(d, m, h) / sep)[sel], 0.5) for h in hs]
            ax.semilogy(hs, y, color=col, ls=ls, marker="o", ms=3, label=name)
        ax.set_xlabel("horizon [orbits]")
        ax.set_ylabel("median of max |error| / separation")
        ax.set_title(f"truth: {label}")
        ax.grid(True, which="both", alpha=0.3)
        if row == 0:
            ax.legend(fontsize=7)
        ax = axes[row, 1]
        hp_values = sorted(set(np.round(hp, 3)))
        cells = [(h, lo, hi) for lo, hi in ((0.0, 0.1), (0.1, 0.2)) for h in hp_values]
        x = np.arange(len(cells))
        for j, (name, src, m, col) in enumerate((("koenig_j2", "gauss", "koenig_j2", "C0"),
                                                 ("koenig_j2_drag, gauss", "gauss", "koenig_j2_drag", "C3"),
                                                 ("koenig_j2_drag, fit", "fit", "koenig_j2_drag", "C8"))):
            d = data[f"{truth}_{src}"]
            y = []
            for h, lo, hi in cells:
                sel = ok & (np.abs(hp - h) < 1e-3) & (dB >= lo) & (dB < hi + 1e-12)
                y.append(order_stat(horizon_max(d, m, 15)[sel], 0.5))
            ax.bar(x + (j - 1) * 0.27, y, width=0.27, color=col, label=name)
        ax.set_yscale("log")
        ax.set_xticks(x)
        ax.set_xticklabels([f"hp {h:.0f} km\ndB {100 * lo:.0f}..{100 * hi:.0f}%" for h, lo, hi in cells],
                           fontsize=7)
        ax.set_ylabel("median max |error| over 15 orbits [m]")
        ax.set_title(f"truth: {label}: 15 orbits, by hp and dB")
        ax.grid(True, axis="y", which="both", alpha=0.3)
        if row == 0:
            ax.legend(fontsize=7)
    fig.suptitle("LEO drag assessment (studies/leo_drag_assessment.toml): drag-blind and drag-aware models")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("relmc")
    ap.add_argument("--study", default=str(SRC / "studies" / "leo_drag_assessment.toml"))
    ap.add_argument("--results", default="drag-assessment-results")
    ap.add_argument("--figure", default=None)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--samples", type=int, default=0, help="LHS draws per sweep point (default: the study's)")
    ap.add_argument("--no-run", action="store_true", help="read the result files of an earlier run")
    try:
        a = ap.parse_args()
    except SystemExit as e:
        sys.exit(2 if e.code else 0)
    outdir = Path(a.results)
    try:
        runs = make_runs(Path(a.study), outdir, a.samples)
    except (ValueError, OSError, tomllib.TOMLDecodeError) as e:
        print(f"drag_assessment.py: {e}", file=sys.stderr)
        sys.exit(2)
    try:
        if not a.no_run:
            run_all(a.relmc, runs, outdir, a.threads)
        data = {key: load(outdir / f"{key}.h5", derivatives) for key, _, _, derivatives, _ in runs}
        cross_check(data)
    except CheckFailed as e:
        print(f"drag_assessment.py: FAIL: {e}", file=sys.stderr)
        sys.exit(1)
    ok = np.logical_and.reduce([d["status"] == 0 for d in data.values()])
    n = len(ok)
    print(f"# LEO drag assessment: {int(ok.sum())} of {n} samples valid in every run")
    print(tables(data, ok))
    if a.figure:
        figure(data, ok, a.figure)
        print(f"\nfigure: {a.figure}", file=sys.stderr)


if __name__ == "__main__":
    main()
