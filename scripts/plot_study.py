#!/usr/bin/python3
"""Draw the figures of a relmc result file (docs/hdf5-schema.md) as PNG files.

Usage: plot_study.py FILE.h5 --out DIR [--prefix NAME] [--dpi N] [--figures error_vs_time,sweep,drift,tracks]

Writes into DIR (created if missing) and prints the path of every PNG it wrote, one per line; beside each PNG a
PREFIX_KIND.json with the numbers it plots (figure_data):

  PREFIX_error_vs_time.png   position error against time: median (p50) line, p25..p75 and p5..p95 bands and p99
                             dotted line
                             per model, log y, one panel per initialization rule
                             (/results/<rule>/<model>/error_vs_time/position_error/*)
  PREFIX_sweep_<param>.png   only for studies with a swept parameter (a list or grid of at least two values):
                             pos_err_max against the swept value, median and p90 over the samples at that value,
                             per model, one panel per rule; plus the truth's |along-track drift| per rule
  PREFIX_drift.png           drift rates of the truth per rule (|d_raan_rate|, |d_arglat_rate|,
                             |d_mean_anomaly_rate|, |along_track_rate|): box plots, or the individual values when a
                             rule has fewer than 5 samples; log y
  PREFIX_tracks.png          only when the file stores trajectories: the truth's relative trajectory of the first
                             stored samples (at most 3), every rule, in the in-plane (x, y) and track (z, y) planes

PREFIX defaults to the file's study_name attribute. The swept value of each sample is not stored in the file; it
is recovered from the study text (/study/text) by the documented sample layout (docs/studies.md): sample i is
draw i mod samples at sweep point i div samples; the sweep points are the full factorial of the swept parameters
in canonical order, the last swept parameter varying fastest. Rows whose status is not 0 (failed or not yet
computed) are left out of every figure.

Exit status: 0 on success, 2 when the file is not a readable relmc result file (one message on stderr).
"""
import argparse
import io
import json
import math
import os
import subprocess
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py  # noqa: E402
except ImportError:  # pragma: no cover - depends on the interpreter
    sys.exit("plot_study.py: h5py is not installed for this interpreter; run it with /usr/bin/python3")

# Canonical parameter order of docs/studies.md: fixes the sweep nesting. (section, key)
CANONICAL = [("chief", "a_m"), ("chief", "hp_m"), ("chief", "e"), ("chief", "i_deg"), ("chief", "raan_deg"),
             ("chief", "argp_deg"), ("chief", "f_deg"), ("deputy", "x_m"), ("deputy", "y_m"), ("deputy", "z_m"),
             ("deputy", "vx_mps"), ("deputy", "vy_mps"), ("deputy", "vz_mps"), ("deputy", "rho_m")]

# Readable axis labels of the study keys: (label, unit as written in the study file).
PARAM_LABEL = {
    "a_m": ("chief semi-major axis a", "m"), "hp_m": ("chief perigee altitude", "m"),
    "e": ("chief eccentricity e", "1"), "i_deg": ("chief inclination i", "deg"),
    "raan_deg": ("chief RAAN", "deg"), "argp_deg": ("chief argument of perigee", "deg"),
    "f_deg": ("chief true anomaly f", "deg"), "x_m": ("deputy x0 (radial)", "m"),
    "y_m": ("deputy y0 (along-track)", "m"), "z_m": ("deputy z0 (cross-track)", "m"),
    "vx_mps": ("deputy vx0", "m/s"), "vy_mps": ("deputy vy0", "m/s"), "vz_mps": ("deputy vz0", "m/s"),
    "rho_m": ("track radius rho", "m"),
}

# Fixed colours per model and rule, so that the same model has the same colour in every figure of every study: the
# position in the registry (`relmc models --json`, read once). The relmc program is $RELMC, else the build next to
# this script (../build/relmc), else relmc on PATH; without one, the result file's own order sets the colours.
_REGISTRY = None


def registry_order():
    """(model names, rule names) in registry order, or ([], []) when no relmc program answers."""
    global _REGISTRY
    if _REGISTRY is None:
        here = os.path.dirname(os.path.abspath(__file__))
        candidates = [os.environ.get("RELMC"), os.path.join(here, "..", "build", "relmc"), "relmc"]
        _REGISTRY = ([], [])
        for exe in [c for c in candidates if c]:
            try:
                out = subprocess.run([exe, "models", "--json"], capture_output=True, text=True, timeout=30,
                                     check=True).stdout
                reg = json.loads(out)
                _REGISTRY = ([m["name"] for m in reg["models"]], [r["name"] for r in reg["rules"]])
                break
            except (OSError, subprocess.SubprocessError, ValueError, KeyError):
                continue
    return _REGISTRY


RULE_LABEL = {"j2_rule1": "j2_rule1 (eq. 28)", "j2_rule1_nl": "j2_rule1_nl (eq. 30)",
              "j2_rule2": "j2_rule2 (eq. 31)", "j2_rule2_nl": "j2_rule2_nl (eq. 32)"}

DRIFT_COLUMNS = [("d_raan_rate", "|d_raan_rate|", "drift of ΔΩ (RAAN)"),
                 ("d_arglat_rate", "|d_arglat_rate|", "drift of Δ(M + ω)"),
                 ("d_mean_anomaly_rate", "|d_mean_anomaly_rate|", "drift of ΔM"),
                 ("along_track_rate", "|along_track_rate|", "along-track drift")]


KINDS = ["error_vs_time", "sweep", "drift", "tracks"]
FEW = 6  # at most this many samples: show each one rather than percentiles


class NotAResultFile(Exception):
    pass


def text(v):
    if isinstance(v, (bytes, np.bytes_)):
        return v.decode("utf-8")
    return str(v)


def colour(name, order):
    """Colour of a model or rule from its position in order (registry order, else the result file's)."""
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    i = order.index(name) if name in order else 0
    return cycle[i % len(cycle)]


def model_order(res):
    return registry_order()[0] or res.models


def rule_order(res):
    return registry_order()[1] or res.rules


def unit_label(u):
    """'m' -> '[m]'; dimensionless '1' -> '' (nothing to say)."""
    u = text(u)
    return "" if u in ("", "1") else f" [{u}]"


def column_units(ds):
    names = ds.dtype.names
    units = [text(u) for u in ds.attrs["units"]] if "units" in ds.attrs else [""] * len(names)
    return dict(zip(names, units))


# --------------------------------------------------------------------------------------------------------------
# Reading


class Result:
    """What the figures need from a result file, read once."""

    def __init__(self, path):
        if not os.path.exists(path):
            raise NotAResultFile(f"{path}: no such file")
        if not h5py.is_hdf5(path):
            raise NotAResultFile(f"{path}: not an HDF5 file (a relmc result file is written by `relmc run`)")
        try:
            f = h5py.File(path, "r")
        except OSError as exc:
            raise NotAResultFile(f"{path}: cannot open as HDF5: {exc}") from exc
        with f:
            missing = [k for k in ("schema_version", "study_name", "rules", "models", "samples_total")
                       if k not in f.attrs]
            missing += [p for p in ("/study/text", "/time/t", "/results") if p not in f]
            if missing:
                raise NotAResultFile(f"{path}: HDF5 but not a relmc result file (missing {', '.join(missing)})")
            version = int(f.attrs["schema_version"])
            if version not in (1, 2):
                raise NotAResultFile(f"{path}: relmc result schema version {version}; this script reads 1 and 2")
            self.path = path
            self.name = text(f.attrs["study_name"])
            self.status = text(f.attrs.get("status", b"?"))
            self.samples_total = int(f.attrs["samples_total"])
            self.samples_done = int(f.attrs.get("samples_done", self.samples_total))
            self.rules = [text(r) for r in f.attrs["rules"]]
            self.models = [text(m) for m in f.attrs["models"]]
            self.study_text = text(f["/study/text"][()])
            self.t = f["/time/t"][()]
            self.t_units = text(f["/time/t"].attrs.get("units", b"s"))
            metrics = [text(m) for m in f["/results"].attrs.get("time_metrics", [b"position_error"])]
            metric_units = [text(u) for u in f["/results"].attrs.get("time_metric_units", [b"m"])]
            self.metric = "position_error" if "position_error" in metrics else metrics[0]
            self.metric_units = dict(zip(metrics, metric_units)).get(self.metric, "m")

            self.evt = {}      # (rule, model) -> {stat: array[T]}
            self.samples = {}  # (rule, model or "truth") -> structured array of the status-0 rows
            self.units = {}    # (rule, model or "truth") -> {column: units}
            self.index = {}    # (rule, model or "truth") -> sample_index of those rows
            for rule in self.rules:
                for model in self.models + ["truth"]:
                    base = f"/results/{rule}/{model}"
                    if base + "/samples" not in f:
                        raise NotAResultFile(f"{path}: {base}/samples missing")
                    ds = f[base + "/samples"]
                    rows = ds[()]
                    ok = rows[rows["status"] == 0]
                    self.samples[(rule, model)] = ok
                    self.index[(rule, model)] = ok["sample_index"].astype(np.int64)
                    self.units[(rule, model)] = column_units(ds)
                    g = f"{base}/error_vs_time/{self.metric}"
                    if model != "truth" and g in f:
                        self.evt[(rule, model)] = {k: v[()] for k, v in f[g].items()
                                                   if isinstance(v, h5py.Dataset)}  # not by_sweep_point/

            # Stored trajectories: the truth of the first (at most 3) stored samples for the track figure, and
            # every model's when all samples are stored and there are few of them (per-sample error curves). Row
            # j of /trajectories is sample /trajectories/sample_index[j].
            self.trajectories = {}  # rule -> truth r_DC_H[k, T, 3]
            self.model_traj = {}    # (rule, model) -> r_DC_H[N, T, 3], only when N <= FEW and K == N
            self.traj_units = "m"
            self.n_traj = int(f.attrs.get("n_trajectories", 0))
            self.traj_samples = []  # the samples of self.trajectories' rows
            if self.n_traj > 0 and "/trajectories" in f:
                self.traj_samples = [int(i) for i in f["/trajectories/sample_index"][:min(self.n_traj, 3)]]
                per_sample = self.n_traj >= self.samples_total and self.samples_total <= FEW
                for rule in self.rules:
                    p = f"/trajectories/{rule}/truth/r_DC_H"
                    if p not in f:
                        continue
                    self.trajectories[rule] = f[p][:min(self.n_traj, 3)]
                    self.traj_units = text(f[p].attrs.get("units", b"m"))
                    if per_sample:
                        truth = f[p][()]
                        for model in self.models:
                            q = f"/trajectories/{rule}/{model}/r_DC_H"
                            if q in f:
                                self.model_traj[(rule, model)] = np.linalg.norm(f[q][()] - truth, axis=2)

        try:
            self.study = tomllib.loads(self.study_text)
        except tomllib.TOMLDecodeError as exc:
            raise NotAResultFile(f"{path}: /study/text is not valid TOML: {exc}") from exc
        self.description = self.study.get("study", {}).get("description", "")
        self.draws = int(self.study.get("study", {}).get("samples", 1))
        self.sweeps = swept_parameters(self.study)
        self.sweep_value = sample_sweep_values(self.sweeps, self.draws, self.samples_total)

    def title(self):
        s = self.name
        if self.status != "complete":
            s += f" (INCOMPLETE: {self.samples_done} of {self.samples_total} samples)"
        return s


def grid_values(spec):
    """Values of a swept parameter: a list, or a linear/log grid as in docs/studies.md (ends exactly as written)."""
    if isinstance(spec, list):
        return [float(v) for v in spec]
    count = int(spec["count"])
    a, b = float(spec["from"]), float(spec["to"])
    if spec["grid"] == "log":
        la, lb = math.log10(a), math.log10(b)
        v = [10.0 ** (la + (lb - la) * j / (count - 1)) for j in range(count)]
    else:
        v = [a + (b - a) * j / (count - 1) for j in range(count)]
    v[0], v[-1] = a, b
    return v


def swept_or_fixed(spec):
    """Every value a fixed, listed or gridded parameter takes; None for a distribution."""
    if isinstance(spec, (int, float)):
        return [float(spec)]
    if isinstance(spec, list) or (isinstance(spec, dict) and "grid" in spec):
        return grid_values(spec)
    return None


def swept_parameters(study):
    """[(key, values, is_log_grid)] of the swept parameters (lists and grids) in canonical order."""
    out = []
    for section, key in CANONICAL:
        spec = study.get(section, {}).get(key)
        if isinstance(spec, list) or (isinstance(spec, dict) and "grid" in spec):
            out.append((key, grid_values(spec), isinstance(spec, dict) and spec.get("grid") == "log"))
    return out


def sample_sweep_values(sweeps, draws, total):
    """{key: array[total]}: the swept value of every sample index (last swept parameter varying fastest)."""
    if not sweeps:
        return {}
    shape = [len(v) for _, v, _ in sweeps]
    points = int(np.prod(shape))
    if points * draws != total:
        raise NotAResultFile(f"study text gives {points} sweep points x {draws} draws = {points * draws} samples, "
                             f"but the file holds {total}: the sweep layout cannot be recovered")
    g = np.arange(total, dtype=np.int64) // draws
    coords = np.unravel_index(g, shape)  # C order: the last axis varies fastest
    return {key: np.asarray(values)[c] for (key, values, _), c in zip(sweeps, coords)}


# --------------------------------------------------------------------------------------------------------------
# Figures


def panel_grid(n, width=4.6, height=3.3, max_cols=3, extra=1.2):
    """n panels in rows of at most max_cols; extra [in] of height for the title and the legends."""
    cols = min(n, max_cols)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows + extra), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def finish(fig, title, legends=(), ncol=6):
    """Suptitle on top, legends [(handles, labels, legend title)] stacked under the panels, then tight layout.

    Legends go below the panels rather than inside one, where they would hide curves."""
    w, h = fig.get_size_inches()
    y = 0.05 / h
    for handles, labels, ltitle in reversed(legends):
        if not handles:
            continue
        n = min(len(handles), ncol)
        rows = math.ceil(len(handles) / n) + (1 if ltitle else 0)
        fig.legend(handles, labels, loc="lower center", bbox_to_anchor=(0.5, y), ncol=n, fontsize=8,
                   title=ltitle, title_fontsize=8, frameon=False)
        y += (0.2 * rows + 0.08) / h
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, y, 1, 1))


def time_label(res):
    return "time [orbits of the chief]" if res.t_units == "orbit" else f"time{unit_label(res.t_units)}"


def sample_tag(res, j):
    """'rho_m = 1e+04 m' for sample j of a sweep, or 'sample j'."""
    parts = []
    for key, _, _ in res.sweeps:
        unit = PARAM_LABEL.get(key, (key, ""))[1]
        parts.append(f"{key} = {res.sweep_value[key][j]:.4g}" + ("" if unit in ("", "1") else f" {unit}"))
    return ", ".join(parts) if parts else f"sample {j}"


def log_floor(ax, curves, t):
    """Lower y limit of a log axis: the smallest positive value after the first 2 % of the span, / 3.

    The error is ~0 at t = 0 by construction (the model starts from the truth's initial state); without this the
    axis would spend many decades on the first grid point."""
    late = t >= t[0] + 0.02 * (t[-1] - t[0])
    lo = [np.min(c[late][c[late] > 0]) for c in curves if np.any(c[late] > 0)]
    hi = [np.max(c[np.isfinite(c)]) for c in curves if np.any(np.isfinite(c))]
    if lo and hi:
        ax.set_ylim(min(lo) / 3, max(hi) * 3)


def fig_error_vs_time(res):
    fig, axes = panel_grid(len(res.rules))
    per_sample = bool(res.model_traj)
    styles = ["-", "--", ":", "-.", (0, (5, 1, 1, 1)), (0, (1, 3))]
    n_max = 0
    for ax, rule in zip(axes, res.rules):
        curves = []
        for m, model in enumerate(res.models):
            c = colour(model, model_order(res))
            lw = max(2.4 - 0.45 * m, 0.9)  # earlier models wider: coinciding curves stay visible
            if per_sample:
                err = res.model_traj.get((rule, model))
                if err is None:
                    continue
                ok = set(res.index[(rule, model)].tolist())
                for j in range(err.shape[0]):
                    if j in ok:
                        ax.plot(res.t, err[j], color=c, lw=lw * 0.7, ls=styles[j % len(styles)])
                        curves.append(err[j])
                ax.plot([], [], color=c, lw=lw, label=model)
                continue
            s = res.evt.get((rule, model))
            if s is None:
                continue
            count = s.get("count", np.zeros_like(res.t))
            n_max = max(n_max, int(np.max(count)) if len(count) else 0)
            ax.plot(res.t, s["p50"], color=c, lw=lw, label=model)
            curves.append(s["p50"])
            if n_max > 1:
                ax.fill_between(res.t, s["p25"], s["p75"], color=c, alpha=0.2, lw=0)
                ax.fill_between(res.t, s["p5"], s["p95"], color=c, alpha=0.08, lw=0)
                ax.plot(res.t, s["p99"], color=c, lw=0.8, ls=":")
                curves += [s["p5"], s["p99"]]
        ax.set_yscale("log", nonpositive="mask")
        log_floor(ax, curves, res.t)
        ax.set_title(RULE_LABEL.get(rule, rule), fontsize=10)
        ax.set_xlabel(time_label(res), fontsize=9)
        ax.set_ylabel(f"{res.metric.replace('_', ' ')}{unit_label(res.metric_units)}", fontsize=9)
        ax.grid(True, which="major", alpha=0.3)
        ax.tick_params(labelsize=8)
    handles, labels = axes[0].get_legend_handles_labels()
    if per_sample:
        n = max(e.shape[0] for e in res.model_traj.values())
        if n > 1:
            for j in range(n):
                handles.append(Line2D([], [], color="0.3", lw=1, ls=styles[j % len(styles)]))
                labels.append(sample_tag(res, j))
            how = "one line per sample (|r_model - r_truth| from the stored trajectories)"
        else:
            how = "one sample: |r_model - r_truth| from its stored trajectory"
    elif n_max > 1:
        how = (f"line: median over samples; bands: p25..p75 and p5..p95; dotted: p99 "
               f"(up to {n_max} samples per time point)")
    else:
        how = "one sample: the line is that sample's error"
    if res.sweeps and not per_sample:
        how += f", pooled over the swept {', '.join(k for k, _, _ in res.sweeps)}"
    finish(fig, f"{res.title()}: model position error against truth\n{how}", [(handles, labels, None)])
    return fig


def fig_sweep(res, key, values, is_log):
    label, unit = PARAM_LABEL.get(key, (key, ""))
    sv = res.sweep_value[key]
    others = [k for k, _, _ in res.sweeps if k != key]
    n_panels = len(res.rules) + 1
    fig, axes = panel_grid(n_panels, extra=1.6 + 0.2 * math.ceil(len(res.rules) / 6))
    xs = np.asarray(values)
    positive = np.all(xs > 0)
    logx = is_log or (positive and xs.max() / xs.min() >= 100)
    col = "pos_err_max"
    for ax, rule in zip(axes, res.rules):
        empty = set()
        for m, model in enumerate(res.models):
            rows = res.samples[(rule, model)]
            idx = res.index[(rule, model)]
            med, p90 = [], []
            for v in values:
                y = rows[col][sv[idx] == v]
                y = y[np.isfinite(y)]
                if not len(y):
                    empty.add(v)
                med.append(np.percentile(y, 50) if len(y) else np.nan)
                p90.append(np.percentile(y, 90) if len(y) else np.nan)
            c = colour(model, model_order(res))
            lw = max(2.6 - 0.5 * m, 0.9)  # earlier models wider: coinciding curves stay visible
            ax.plot(xs, med, color=c, marker="o", ms=lw + 2, lw=lw, label=model)
            if res.draws > 1:
                ax.plot(xs, p90, color=c, marker="^", ms=3, lw=0.9, ls="--")
        if empty:
            vals = ", ".join(f"{v:.3g}" for v in values if v in empty)
            ax.text(0.02, 0.98, f"no valid sample at {key} = {vals}", transform=ax.transAxes, fontsize=7.5,
                    va="top", color="0.3")
        units = res.units[(rule, res.models[0])].get(col, "m")
        ax.set_yscale("log", nonpositive="mask")
        if logx:
            ax.set_xscale("log")
        ax.set_title(RULE_LABEL.get(rule, rule), fontsize=10)
        ax.set_xlabel(f"{label}{unit_label(unit)}", fontsize=9)
        ax.set_ylabel(f"max position error{unit_label(units)}", fontsize=9)
        ax.grid(True, which="major", alpha=0.3)
        ax.tick_params(labelsize=8)
    for ax in axes:
        pad = 0.04 * (xs.max() - xs.min()) if not logx else 0
        ax.set_xlim(xs.min() - pad, xs.max() + pad) if not logx else ax.set_xlim(xs.min() / 1.3, xs.max() * 1.3)
    model_legend = axes[0].get_legend_handles_labels()

    # Last panel: the truth's along-track drift per rule against the same swept value.
    ax = axes[-1]
    dcol = "along_track_rate"
    for r, rule in enumerate(res.rules):
        rows = res.samples[(rule, "truth")]
        idx = res.index[(rule, "truth")]
        med = []
        for v in values:
            y = np.abs(rows[dcol][sv[idx] == v])
            y = y[np.isfinite(y)]
            med.append(np.percentile(y, 50) if len(y) else np.nan)
        lw = max(2.6 - 0.4 * r, 0.9)
        ax.plot(xs, med, color=colour(rule, rule_order(res)), marker="s", ms=lw + 2, lw=lw,
                label=RULE_LABEL.get(rule, rule))
    du = res.units[(res.rules[0], "truth")].get(dcol, "m/rev")
    ax.set_yscale("log", nonpositive="mask")
    if logx:
        ax.set_xscale("log")
    ax.set_title("truth: along-track drift (median of |rate|)", fontsize=10)
    ax.set_xlabel(f"{label}{unit_label(unit)}", fontsize=9)
    ax.set_ylabel(f"|along_track_rate|{unit_label(du)}", fontsize=9)
    ax.grid(True, which="major", alpha=0.3)
    ax.tick_params(labelsize=8)
    rule_legend = ax.get_legend_handles_labels()

    if res.draws > 1:
        how = f"solid: median, dashed: p90 over the {res.draws} draws at each value"
    else:
        how = "one sample per value"
    if others:
        how += f", pooled over the other swept parameters ({', '.join(others)})"
    finish(fig, f"{res.title()}: maximum position error over the time grid against {key}\n{how}",
           [(*model_legend, "models (error panels)"), (*rule_legend, "rules (drift panel)")])
    return fig


def fig_drift(res):
    fig, axes = plt.subplots(1, 4, figsize=(4.2 * 4, 5.0), squeeze=False)
    axes = list(axes.flat)
    chief = res.study.get("chief", {})
    e_values = swept_or_fixed(chief.get("e", 0.0))
    i_values = swept_or_fixed(chief.get("i_deg", 0.0))
    circular = e_values is not None and 0.0 in e_values
    equatorial = i_values is not None and (0.0 in i_values or 180.0 in i_values)
    partly = lambda values: values is not None and len(values) > 1  # noqa: E731
    labels = [RULE_LABEL.get(r, r) for r in res.rules]
    few = max(len(res.samples[(r, "truth")]) for r in res.rules) <= FEW
    markers = ["o", "s", "^", "D", "v", "P"]
    pos = np.arange(1, len(res.rules) + 1)
    for ax, (col, ylabel, title) in zip(axes, DRIFT_COLUMNS):
        data, signed, hidden = [], [], 0
        for rule in res.rules:
            rows = res.samples[(rule, "truth")]
            y = rows[col]
            keep = np.isfinite(y)
            data.append(np.abs(y[keep]))
            signed.append((y[keep], res.index[(rule, "truth")][keep]))
        allv = np.concatenate(data) if data else np.zeros(0)
        posv = allv[allv > 0]
        logy = len(posv) > 0 and posv.max() / posv.min() >= 10
        if logy:
            hidden = int(np.sum(allv == 0))
        units = res.units[(res.rules[0], "truth")].get(col, "")
        if few:
            for p, (y, idx), rule in zip(pos, signed, res.rules):
                for v, j in zip(y, idx):
                    mk = markers[j % len(markers)] if len(res.samples[(rule, "truth")]) > 1 else "o"
                    ax.plot([p], [abs(v)], ls="none", marker=mk, ms=6, color=colour(rule, rule_order(res)))
                    if len(y) == 1:
                        ax.annotate(f"{v:.3g}", (p, abs(v)), textcoords="offset points", xytext=(6, 0),
                                    fontsize=7, va="center")
        else:
            nonempty = [(p, d) for p, d in zip(pos, data) if len(d[d > 0] if logy else d)]
            if nonempty:
                ax.boxplot([d[d > 0] if logy else d for _, d in nonempty], positions=[p for p, _ in nonempty],
                           widths=0.6, whis=(5, 95), showfliers=True, flierprops={"markersize": 2, "alpha": 0.4})
        if logy:
            ax.set_yscale("log")
        else:
            ax.set_ylim(bottom=0, top=(allv.max() * 1.15 if len(allv) and allv.max() > 0 else 1))
        ax.set_xticks(pos)
        ax.set_xticklabels(labels, rotation=35, ha="right", fontsize=8)
        ax.set_xlim(0.4, len(res.rules) + 0.6)
        ax.set_ylabel(f"{ylabel}{unit_label(units)}", fontsize=9)
        t = title
        if hidden:
            t += f"\n({hidden} exact zeros not shown)"
        if col == "d_mean_anomaly_rate" and circular:
            t += ("\n(includes chief e = 0, where M is undefined)" if partly(e_values) else
                  "\n(chief e = 0: M undefined, do not read)")
        if col == "d_raan_rate" and equatorial:
            t += ("\n(includes an equatorial chief: node undefined)" if partly(i_values) else
                  "\n(equatorial chief: node undefined, do not read)")
        ax.set_title(t, fontsize=9)
        ax.grid(True, axis="y", which="major", alpha=0.3)
        ax.tick_params(axis="y", labelsize=8)
    legends = []
    if few:
        n = max(len(res.samples[(r, "truth")]) for r in res.rules)
        if n > 1:
            handles = [Line2D([], [], ls="none", marker=markers[j % len(markers)], color="0.3")
                       for j in range(n)]
            legends.append((handles, [sample_tag(res, j) for j in range(n)], None))
        how = "the individual samples" + ("; numbers: signed value" if n == 1 else "")
    else:
        how = "box: quartiles and median, whiskers: 5th-95th percentile, points beyond"
    finish(fig, f"{res.title()}: formation drift under truth, per revolution\n(absolute values; {how})",
           legends)
    return fig


def fig_tracks(res):
    k = min(len(r) for r in res.trajectories.values())
    fig, axes = plt.subplots(2, k, figsize=(4.2 * k + 0.6, 8.0), squeeze=False)
    scale, su = (1e3, " [km]") if res.traj_units == "m" else (1.0, unit_label(res.traj_units))
    for j in range(k):
        tag = sample_tag(res, res.traj_samples[j])
        for rule, r in res.trajectories.items():
            c = colour(rule, rule_order(res))
            x, y, z = r[j, :, 0] / scale, r[j, :, 1] / scale, r[j, :, 2] / scale
            axes[0][j].plot(y, x, color=c, lw=0.8, label=RULE_LABEL.get(rule, rule))
            axes[1][j].plot(y, z, color=c, lw=0.8, label=RULE_LABEL.get(rule, rule))
            axes[0][j].plot(y[0], x[0], marker="o", color=c, ms=4)
            axes[1][j].plot(y[0], z[0], marker="o", color=c, ms=4)
        axes[0][j].set_ylabel(f"x, radial{su}", fontsize=9)
        axes[0][j].set_title(f"in-plane, {tag}", fontsize=9)
        axes[1][j].set_ylabel(f"z, cross-track{su}", fontsize=9)
        axes[1][j].set_title(f"track plane, {tag}", fontsize=9)
        for ax in (axes[0][j], axes[1][j]):
            ax.set_xlabel(f"y, along-track{su}", fontsize=9)
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(True, alpha=0.3)
            ax.tick_params(labelsize=8)
    span = f"{res.t[-1]:g} orbits" if res.t_units == "orbit" else f"{res.t[-1]:g}{unit_label(res.t_units)}"
    finish(fig, f"{res.title()}: truth relative trajectory in LVLH over {span} (dot: start)",
           [(*axes[0][0].get_legend_handles_labels(), None)])
    return fig


def figure_data(fig):
    """The numbers a figure plots, for a data file beside its PNG (PREFIX_KIND.json): per axes (its title) each line
    (label, x, y) and each scatter (offsets), at 7 significant digits (null for NaN). tests/cli/figures_current.sh
    recomputes them from a fresh run and compares, so a figure drawn by an older build fails there."""
    def num(v):
        return [None if not np.isfinite(x) else float(f"{x:.7g}") for x in v]

    def entry(ax_id, label, x, y):
        x, y = np.asarray(x, dtype=float).ravel(), np.asarray(y, dtype=float).ravel()
        e = {"axes": ax_id, "label": label, "n": int(len(y))}
        if len(y) > 65:  # a long curve (tracks, error against time): 33 points spread over it, and its y range
            k = np.unique(np.linspace(0, len(y) - 1, 33).round().astype(int))
            fin = y[np.isfinite(y)]
            e["range"] = num([fin.min(), fin.max()] if len(fin) else [np.nan, np.nan])
            x, y = x[k], y[k]
        e["x"], e["y"] = num(x), num(y)
        return e

    out = []
    for a, ax in enumerate(fig.axes):
        for ln in ax.get_lines():
            out.append(entry(f"{a}: {ax.get_title()}", ln.get_label(), ln.get_xdata(), ln.get_ydata()))
        for c in ax.collections:
            xy = np.asarray(c.get_offsets(), dtype=float).reshape(-1, 2)
            if len(xy):
                out.append(entry(f"{a}: {ax.get_title()}", c.get_label(), xy[:, 0], xy[:, 1]))
    return out


def save_png(fig, path, dpi):
    """PNG with a 256-colour palette when Pillow is there and the palette keeps every pixel within 16 levels per
    channel of the full-colour image (a third of the file size); the full-colour PNG otherwise."""
    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, format="png")
    try:
        from PIL import Image
    except ImportError:
        Image = None
    if Image is not None:
        buf.seek(0)
        with Image.open(buf) as im:
            rgb = im.convert("RGB")
            pal = rgb.quantize(colors=256, method=Image.Quantize.MAXCOVERAGE)
            err = np.abs(np.asarray(rgb, dtype=np.int16) - np.asarray(pal.convert("RGB"), dtype=np.int16)).max()
            if err <= 16:
                pal.save(path, optimize=True)
                return
    with open(path, "wb") as out:
        out.write(buf.getvalue())


def main(argv=None):
    ap = argparse.ArgumentParser(description="Plot a relmc result file (PNG files).")
    ap.add_argument("file", help="relmc result file (.h5) written by `relmc run`")
    ap.add_argument("--out", required=True, help="output directory (created if missing)")
    ap.add_argument("--prefix", help="file name prefix (default: the study name)")
    ap.add_argument("--dpi", type=int, default=100, help="resolution of the PNG files (default 100)")
    ap.add_argument("--figures", default=",".join(KINDS),
                    help=f"comma-separated subset of {','.join(KINDS)} (default: all that apply)")
    args = ap.parse_args(argv)
    kinds = [k.strip() for k in args.figures.split(",") if k.strip()]
    unknown = [k for k in kinds if k not in KINDS]
    if unknown:
        ap.error(f"--figures: unknown kind(s) {', '.join(unknown)} (known: {', '.join(KINDS)})")

    try:
        res = Result(args.file)
    except NotAResultFile as exc:
        print(f"plot_study.py: {exc}", file=sys.stderr)
        return 2
    if all(len(res.samples[(r, "truth")]) == 0 for r in res.rules):
        print(f"plot_study.py: {args.file}: no sample with status 0 (nothing to plot)", file=sys.stderr)
        return 2

    os.makedirs(args.out, exist_ok=True)
    prefix = args.prefix or res.name
    figures = []
    if "error_vs_time" in kinds:
        figures.append(("error_vs_time", fig_error_vs_time(res)))
    if "sweep" in kinds:
        for key, values, is_log in res.sweeps:
            if len(values) >= 2:
                figures.append((f"sweep_{key}", fig_sweep(res, key, values, is_log)))
    if "drift" in kinds:
        figures.append(("drift", fig_drift(res)))
    if "tracks" in kinds and res.trajectories:
        figures.append(("tracks", fig_tracks(res)))

    for tag, fig in figures:
        path = os.path.join(args.out, f"{prefix}_{tag}.png")
        save_png(fig, path, args.dpi)
        with open(os.path.splitext(path)[0] + ".json", "w", encoding="utf-8") as out:
            json.dump(figure_data(fig), out, separators=(",", ":"))
            out.write("\n")
        plt.close(fig)
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
