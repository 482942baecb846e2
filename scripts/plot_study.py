#!/usr/bin/python3
"""Draw the figures of a relmc result file (docs/hdf5-schema.md) as PNG files.

Usage: plot_study.py FILE.h5 --out DIR [--prefix NAME] [--dpi N]

Writes into DIR (created if missing) and prints the path of every PNG it wrote, one per line:

  PREFIX_error_vs_time.png   position error against time: median (p50) line, p50..p90 band and p99 dotted line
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
import math
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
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

# Fixed colours per model and rule so that the same model has the same colour in every figure of every study.
MODEL_ORDER = ["cw", "zhang_exact", "zhang_first_order", "lawden_periodic", "yamanaka_ankersen"]
RULE_ORDER = ["given", "cw_no_drift", "energy_match", "zhang_circle", "hill_circle", "lawden_periodic", "j2_rule1",
              "j2_rule1_nl", "j2_rule2", "j2_rule2_nl"]
RULE_LABEL = {"j2_rule1": "j2_rule1 (eq. 28)", "j2_rule1_nl": "j2_rule1_nl (eq. 30)",
              "j2_rule2": "j2_rule2 (eq. 31)", "j2_rule2_nl": "j2_rule2_nl (eq. 32)"}

DRIFT_COLUMNS = [("d_raan_rate", "|d_raan_rate|", "drift of ΔΩ (RAAN)"),
                 ("d_arglat_rate", "|d_arglat_rate|", "drift of Δ(M + ω)"),
                 ("d_mean_anomaly_rate", "|d_mean_anomaly_rate|", "drift of ΔM"),
                 ("along_track_rate", "|along_track_rate|", "along-track drift")]


class NotAResultFile(Exception):
    pass


def text(v):
    if isinstance(v, (bytes, np.bytes_)):
        return v.decode("utf-8")
    return str(v)


def colour(name, order):
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    i = order.index(name) if name in order else len(order) + abs(hash(name)) % 5
    return cycle[i % len(cycle)]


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
            if version != 1:
                raise NotAResultFile(f"{path}: relmc result schema version {version}; this script reads version 1")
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
                        self.evt[(rule, model)] = {k: f[g][k][()] for k in f[g].keys()}

            self.trajectories = {}  # rule -> {"truth": r[K, T, 3]}
            self.n_traj = int(f.attrs.get("n_trajectories", 0))
            if self.n_traj > 0 and "/trajectories" in f:
                for rule in self.rules:
                    p = f"/trajectories/{rule}/truth/r_DC_H"
                    if p in f:
                        k = min(self.n_traj, 3)
                        self.trajectories[rule] = f[p][:k]
                        self.traj_units = text(f[p].attrs.get("units", b"m"))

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


def panel_grid(n, width=4.6, height=3.3, max_cols=3):
    cols = min(n, max_cols)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows + 0.9), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def time_label(res):
    return "time [orbits of the chief]" if res.t_units == "orbit" else f"time{unit_label(res.t_units)}"


def fig_error_vs_time(res):
    fig, axes = panel_grid(len(res.rules))
    n_max = 0
    for ax, rule in zip(axes, res.rules):
        for model in res.models:
            s = res.evt.get((rule, model))
            if s is None:
                continue
            c = colour(model, MODEL_ORDER)
            count = s.get("count", np.zeros_like(res.t))
            n_max = max(n_max, int(np.max(count)) if len(count) else 0)
            ax.plot(res.t, s["p50"], color=c, lw=1.4, label=model)
            if n_max > 1:
                ax.fill_between(res.t, s["p50"], s["p90"], color=c, alpha=0.18, lw=0)
                ax.plot(res.t, s["p99"], color=c, lw=0.8, ls=":")
        ax.set_yscale("log", nonpositive="mask")
        ax.set_title(RULE_LABEL.get(rule, rule), fontsize=10)
        ax.set_xlabel(time_label(res), fontsize=9)
        ax.set_ylabel(f"{res.metric.replace('_', ' ')}{unit_label(res.metric_units)}", fontsize=9)
        ax.grid(True, which="major", alpha=0.3)
        ax.tick_params(labelsize=8)
    axes[0].legend(fontsize=8, loc="best")
    if n_max > 1:
        how = (f"line: median over samples; band: median to p90; dotted: p99 "
               f"(up to {n_max} samples per time point)")
    else:
        how = "one sample per time point: the line is that sample's error"
    fig.suptitle(f"{res.title()}: model position error against truth\n{how}", fontsize=10)
    fig.tight_layout()
    return fig


def fig_sweep(res, key, values, is_log):
    label, unit = PARAM_LABEL.get(key, (key, ""))
    sv = res.sweep_value[key]
    others = [k for k, _, _ in res.sweeps if k != key]
    n_panels = len(res.rules) + 1
    fig, axes = panel_grid(n_panels)
    xs = np.asarray(values)
    positive = np.all(xs > 0)
    logx = is_log or (positive and xs.max() / xs.min() >= 100)
    col = "pos_err_max"
    for ax, rule in zip(axes, res.rules):
        for model in res.models:
            rows = res.samples[(rule, model)]
            idx = res.index[(rule, model)]
            med, p90 = [], []
            for v in values:
                y = rows[col][sv[idx] == v]
                y = y[np.isfinite(y)]
                med.append(np.percentile(y, 50) if len(y) else np.nan)
                p90.append(np.percentile(y, 90) if len(y) else np.nan)
            c = colour(model, MODEL_ORDER)
            ax.plot(xs, med, color=c, marker="o", ms=3.5, lw=1.4, label=model)
            if res.draws > 1:
                ax.plot(xs, p90, color=c, marker="^", ms=3, lw=0.9, ls="--")
        units = res.units[(rule, res.models[0])].get(col, "m")
        ax.set_yscale("log", nonpositive="mask")
        if logx:
            ax.set_xscale("log")
        ax.set_title(RULE_LABEL.get(rule, rule), fontsize=10)
        ax.set_xlabel(f"{label}{unit_label(unit)}", fontsize=9)
        ax.set_ylabel(f"max position error{unit_label(units)}", fontsize=9)
        ax.grid(True, which="major", alpha=0.3)
        ax.tick_params(labelsize=8)
    axes[0].legend(fontsize=8, loc="best")

    # Last panel: the truth's along-track drift per rule against the same swept value.
    ax = axes[-1]
    dcol = "along_track_rate"
    for rule in res.rules:
        rows = res.samples[(rule, "truth")]
        idx = res.index[(rule, "truth")]
        med = []
        for v in values:
            y = np.abs(rows[dcol][sv[idx] == v])
            y = y[np.isfinite(y)]
            med.append(np.percentile(y, 50) if len(y) else np.nan)
        ax.plot(xs, med, color=colour(rule, RULE_ORDER), marker="s", ms=3.5, lw=1.4,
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
    ax.legend(fontsize=8, loc="best")

    if res.draws > 1:
        how = f"solid: median, dashed: p90 over the {res.draws} draws at each value"
    else:
        how = "one sample per value"
    if others:
        how += f", pooled over the other swept parameters ({', '.join(others)})"
    fig.suptitle(f"{res.title()}: maximum position error over the time grid against {key}\n{how}", fontsize=10)
    fig.tight_layout()
    return fig


def fig_drift(res):
    fig, axes = plt.subplots(1, 4, figsize=(4.2 * 4, 4.4), squeeze=False)
    axes = list(axes.flat)
    chief = res.study.get("chief", {})
    circular = chief.get("e", 0.0) == 0.0 or chief.get("e", 0.0) == [0.0]
    labels = [RULE_LABEL.get(r, r) for r in res.rules]
    for ax, (col, ylabel, title) in zip(axes, DRIFT_COLUMNS):
        data, hidden = [], 0
        for rule in res.rules:
            y = np.abs(res.samples[(rule, "truth")][col])
            y = y[np.isfinite(y)]
            hidden += int(np.sum(y == 0))
            data.append(y[y > 0])
        units = res.units[(res.rules[0], "truth")].get(col, "")
        pos = np.arange(1, len(res.rules) + 1)
        few = max((len(d) for d in data), default=0) < 5
        if few:
            for p, d, rule in zip(pos, data, res.rules):
                ax.plot(np.full(len(d), p), d, ls="none", marker="o", ms=6, color=colour(rule, RULE_ORDER))
                if len(d) == 1:
                    ax.annotate(f"{d[0]:.3g}", (p, d[0]), textcoords="offset points", xytext=(6, 0),
                                fontsize=7, va="center")
        else:
            nonempty = [(p, d) for p, d in zip(pos, data) if len(d)]
            if nonempty:
                ax.boxplot([d for _, d in nonempty], positions=[p for p, _ in nonempty], widths=0.6,
                           whis=(5, 95), showfliers=True, flierprops={"markersize": 2, "alpha": 0.4})
        ax.set_yscale("log")
        ax.set_xticks(pos)
        ax.set_xticklabels(labels, rotation=35, ha="right", fontsize=8)
        ax.set_xlim(0.4, len(res.rules) + 0.6)
        ax.set_ylabel(f"{ylabel}{unit_label(units)}", fontsize=9)
        t = title
        if hidden:
            t += f"\n({hidden} exact zeros not shown)"
        if col == "d_mean_anomaly_rate" and circular:
            t += "\n(chief e = 0: M is undefined, do not read)"
        ax.set_title(t, fontsize=9)
        ax.grid(True, axis="y", which="major", alpha=0.3)
        ax.tick_params(axis="y", labelsize=8)
    n = max(len(res.samples[(r, "truth")]) for r in res.rules)
    how = ("values of the individual samples" if n < 5 else
           "box: quartiles and median, whiskers: 5th-95th percentile, points beyond")
    fig.suptitle(f"{res.title()}: formation drift under truth, per revolution (absolute values; {how})",
                 fontsize=10)
    fig.tight_layout()
    return fig


def fig_tracks(res):
    k = min(len(r) for r in res.trajectories.values())
    fig, axes = plt.subplots(k, 2, figsize=(9.5, 3.8 * k + 0.7), squeeze=False)
    u = unit_label(res.traj_units)
    scale, su = (1e3, " [km]") if res.traj_units == "m" else (1.0, u)
    for j in range(k):
        tag = f"sample {j}"
        for key, _, _ in res.sweeps:
            lab, unit = PARAM_LABEL.get(key, (key, ""))
            tag += f", {key} = {res.sweep_value[key][j]:.6g}"
        for rule, r in res.trajectories.items():
            c = colour(rule, RULE_ORDER)
            x, y, z = r[j, :, 0] / scale, r[j, :, 1] / scale, r[j, :, 2] / scale
            axes[j][0].plot(y, x, color=c, lw=0.9, label=RULE_LABEL.get(rule, rule))
            axes[j][1].plot(y, z, color=c, lw=0.9, label=RULE_LABEL.get(rule, rule))
            axes[j][0].plot(y[0], x[0], marker="o", color=c, ms=4)
            axes[j][1].plot(y[0], z[0], marker="o", color=c, ms=4)
        axes[j][0].set_xlabel(f"y, along-track{su}", fontsize=9)
        axes[j][0].set_ylabel(f"x, radial{su}", fontsize=9)
        axes[j][0].set_title(f"in-plane, {tag}", fontsize=9)
        axes[j][1].set_xlabel(f"y, along-track{su}", fontsize=9)
        axes[j][1].set_ylabel(f"z, cross-track{su}", fontsize=9)
        axes[j][1].set_title(f"track plane, {tag}", fontsize=9)
        for ax in axes[j]:
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(True, alpha=0.3)
            ax.tick_params(labelsize=8)
    axes[0][0].legend(fontsize=8, loc="best")
    span = f"{res.t[-1]:g} orbits" if res.t_units == "orbit" else f"{res.t[-1]:g}{u}"
    fig.suptitle(f"{res.title()}: truth relative trajectory in LVLH over {span} (dot: start)", fontsize=10)
    fig.tight_layout()
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description="Plot a relmc result file (PNG files).")
    ap.add_argument("file", help="relmc result file (.h5) written by `relmc run`")
    ap.add_argument("--out", required=True, help="output directory (created if missing)")
    ap.add_argument("--prefix", help="file name prefix (default: the study name)")
    ap.add_argument("--dpi", type=int, default=100, help="resolution of the PNG files (default 100)")
    args = ap.parse_args(argv)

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
    figures = [("error_vs_time", fig_error_vs_time(res))]
    for key, values, is_log in res.sweeps:
        if len(values) >= 2:
            figures.append((f"sweep_{key}", fig_sweep(res, key, values, is_log)))
    figures.append(("drift", fig_drift(res)))
    if res.trajectories:
        figures.append(("tracks", fig_tracks(res)))

    for tag, fig in figures:
        path = os.path.join(args.out, f"{prefix}_{tag}.png")
        fig.savefig(path, dpi=args.dpi)
        plt.close(fig)
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
