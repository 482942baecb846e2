#!/usr/bin/python3
"""Figure and tables of the J2 model assessment (studies/j2_model_assessment.toml), from its result file only.

Usage: plot_j2_assessment.py FILE.h5 --out docs/figures/j2_model_assessment.png [--table]

Reads (docs/hdf5-schema.md): /samples (e), /results/<rule>/truth/samples (separation0, status),
/results/<rule>/<model>/samples (pos_err_norm_max), /trajectories/<rule>/{truth,<model>}/r_DC_H and /time/t. Only
status-0 samples enter. The figure has two rows of three panels, one panel per eccentricity group:
  top:    position error / initial separation against time [orbits], median over the group's samples, per model;
  bottom: max position error over the run / initial separation against the initial separation (decade bins),
          median per bin, per model.
--table prints, as Markdown, the median max error / separation per model, eccentricity and separation decade.
Exit status 0 on success, 2 when the file is not a relmc result file with trajectories.
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py  # noqa: E402
except ImportError:  # pragma: no cover
    sys.exit("plot_j2_assessment.py: h5py is not installed for this interpreter; run it with /usr/bin/python3")

E_GROUPS = [("e <= 0.01", 0.0, 0.011), ("0.1 <= e <= 0.3", 0.09, 0.31), ("0.5 <= e <= 0.7", 0.49, 0.71)]


def as_str(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def load(path):
    with h5py.File(path, "r") as f:
        rules = [as_str(r) for r in f.attrs["rules"]]
        models = [as_str(m) for m in f.attrs["models"]]
        rule = rules[0]
        e = f["/samples"]["e"][:]
        truth = f[f"/results/{rule}/truth/samples"]
        sep0 = truth["separation0"][:]
        ok = truth["status"][:] == 0
        t_orbits = f["/time/t"][:]
        if f"/trajectories/{rule}" not in f:
            raise KeyError("no trajectories")
        r_truth = f[f"/trajectories/{rule}/truth/r_DC_H"][:]
        kept = f["/trajectories/sample_index"][:]  # row j of the trajectories is sample kept[j]
        out = {"models": models, "e": e[kept], "sep0": sep0[kept], "ok": ok[kept], "t": t_orbits, "err_t": {},
               "max": {}}
        for m in models:
            r_m = f[f"/trajectories/{rule}/{m}/r_DC_H"][:]
            out["err_t"][m] = np.linalg.norm(r_m - r_truth, axis=2) / sep0[kept, None]
            out["max"][m] = f[f"/results/{rule}/{m}/samples"]["pos_err_norm_max"][kept]
    return out


def decade(sep):
    return np.round(np.log10(sep)).astype(int)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("file")
    ap.add_argument("--out", required=True)
    ap.add_argument("--table", action="store_true")
    args = ap.parse_args()
    try:
        d = load(args.file)
    except (OSError, KeyError) as exc:
        print(f"plot_j2_assessment.py: {args.file}: not a relmc result file with trajectories ({exc})",
              file=sys.stderr)
        return 2
    models, e, ok, sep0 = d["models"], d["e"], d["ok"], d["sep0"]
    dec = decade(sep0)
    decades = sorted(set(dec[ok]))
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5), constrained_layout=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for g, (label, lo, hi) in enumerate(E_GROUPS):
        sel = ok & (e >= lo) & (e <= hi)
        ax_t, ax_s = axes[0, g], axes[1, g]
        for k, m in enumerate(models):
            c = colors[k % len(colors)]
            err = d["err_t"][m][sel]
            med = np.nanmedian(err, axis=0)
            ax_t.semilogy(d["t"][1:], med[1:], color=c, label=m)
            xs, ys = [], []
            for q in decades:
                s = sel & (dec == q)
                if s.any():
                    xs.append(np.median(sep0[s]))
                    ys.append(np.nanmedian(d["max"][m][s]))
            ax_s.loglog(xs, ys, "o-", color=c, label=m)
        ax_t.set_title(f"{label}: median error vs time, {int(sel.sum())} samples", fontsize=10)
        ax_t.set_xlabel("time [chief orbits]")
        ax_t.set_ylabel("|r_model - r_truth| / |rho_0|")
        ax_s.set_title(f"{label}: max error over the run vs separation", fontsize=10)
        ax_s.set_xlabel("initial separation |rho_0| [m]")
        ax_s.set_ylabel("max |r_model - r_truth| / |rho_0| (median)")
        for ax in (ax_t, ax_s):
            ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=8, title="lawden_periodic lies under\nyamanaka_ankersen", title_fontsize=7)
    fig.suptitle("J2 model assessment: every model against J2 truth (studies/j2_model_assessment.toml)")
    fig.savefig(args.out, dpi=110)
    print(args.out)
    if args.table:
        es = sorted(set(np.round(e[ok], 4)))
        print("\n| model | e | " + " | ".join(f"~1e{q} m" for q in decades) + " |")
        print("|---|---|" + "---|" * len(decades))
        for m in models:
            for ev in es:
                row = []
                for q in decades:
                    s = ok & (np.round(e, 4) == ev) & (dec == q)
                    row.append(f"{np.nanmedian(d['max'][m][s]):.2g}" if s.any() else "-")
                print(f"| {m} | {ev:g} | " + " | ".join(row) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
