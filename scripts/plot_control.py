#!/usr/bin/python3
"""Draw the Hou et al. (2012) sec. 4 control figures (docs/hou-control.md) from relmc result files.

Usage: plot_control.py RESULTS_DIR --out DIR [--dpi N]

RESULTS_DIR holds the result files of the control studies, named after them (relmc run studies/<name>.toml
--output RESULTS_DIR/<name>.h5):
  hou2012_control.h5, hou2012_control_free.h5        J2, with and without control (Figs 8-11)
  hou2012_control_moon.h5, hou2012_control_moon_free.h5   J2 + Moon, with and without control (optional)
  hou2012_control_mc.h5                              Monte Carlo over the deputy's position (optional)

Writes into DIR, and prints each path:
  hou_control_tracks.png     the formation (truth relative position, LVLH) over the whole run, in-plane (x, y) and
                             out-of-plane (y, z), with control (Fig. 8) and without (Fig. 10)
  hou_control_elements.png   revolution-averaged Delta Omega, Delta(M + omega), Delta M (eq. (34)) against the
                             revolution, with and without control, J2 and J2 + Moon; maneuvers as vertical lines
                             (Figs 9 and 11)
  hou_control_maneuvers.png  |dv| of each maneuver (J2 and J2 + Moon), and the distribution of the total delta-v
                             over the Monte Carlo samples (when hou2012_control_mc.h5 is there)

Reads /control/<rule>/{samples,maneuvers,revolution_averages} and /trajectories (docs/hdf5-schema.md).
Exit status 0, or 2 when a required file is missing or not a relmc result file with a [control] table.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py  # noqa: E402
except ImportError:  # pragma: no cover - depends on the interpreter
    sys.exit("plot_control.py: h5py is not installed for this interpreter; run it with /usr/bin/python3")

PAPER_DV = 0.0944  # [m/s] Hou et al. 2012 sec. 4, 5000 revolutions, one maneuver every 1000
CASES = [  # file stem, label, colour, line style
    ("hou2012_control", "J2, control", "C0", "-"),
    ("hou2012_control_free", "J2, no control", "C3", "-"),
    ("hou2012_control_moon", "J2 + Moon, control", "C2", "--"),
    ("hou2012_control_moon_free", "J2 + Moon, no control", "C1", "--"),
]


def die(msg):
    print(f"plot_control.py: {msg}", file=sys.stderr)
    sys.exit(2)


def s(x):
    return x.decode() if isinstance(x, bytes) else str(x)


class control_file:
    def __init__(self, path):
        try:
            self.f = h5py.File(path, "r")
        except OSError as e:
            die(f"{path}: not readable as HDF5 ({e})")
        if "schema_version" not in self.f.attrs or "control" not in self.f:
            die(f"{path}: not a relmc result file of a study with [control]")
        rules = [s(r) for r in self.f.attrs["rules"]]
        self.rule = rules[0]
        g = self.f["control"][self.rule]
        self.samples = g["samples"][:]
        self.maneuvers = g["maneuvers"][:]
        self.slots = int(self.f["control"].attrs["maneuver_slots"])
        self.avg = g["revolution_averages"][0] if "revolution_averages" in g else None
        self.rev = self.f["control/revolution"][:] if "revolution" in self.f["control"] else None
        tr = self.f.get(f"trajectories/{self.rule}/truth/r_DC_H")
        self.r = tr[0] if tr is not None else None


def load(results, stem, required):
    path = os.path.join(results, stem + ".h5")
    if not os.path.exists(path):
        if required:
            die(f"{path}: missing (run relmc run studies/{stem}.toml --output {path})")
        return None
    return control_file(path)


def save(fig, out, name, dpi):
    """Lay out, write out/name and close the figure; returns the path."""
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def plot_tracks(files, out, dpi):
    fig, ax = plt.subplots(2, 2, figsize=(10, 9))
    for row, stem in enumerate(["hou2012_control", "hou2012_control_free"]):
        cf = files[stem]
        r = cf.r / 1e3
        lab = [c[1] for c in CASES if c[0] == stem][0]
        ax[row, 0].plot(r[:, 0], r[:, 1], lw=0.15, color="C0" if row == 0 else "C3")
        ax[row, 0].set_xlabel("x (radial) [km]")
        ax[row, 0].set_ylabel("y (along-track) [km]")
        ax[row, 0].set_title(f"{lab}: in-plane")
        ax[row, 1].plot(r[:, 1], r[:, 2], lw=0.15, color="C0" if row == 0 else "C3")
        ax[row, 1].set_xlabel("y (along-track) [km]")
        ax[row, 1].set_ylabel("z (orbit normal) [km]")
        ax[row, 1].set_title(f"{lab}: out-of-plane")
        for a in ax[row]:
            a.set_aspect("equal", adjustable="datalim")
            a.grid(alpha=0.3)
            a.plot(r[0, 0 if a is ax[row, 0] else 1], r[0, 1 if a is ax[row, 0] else 2], "k.", ms=6)
    fig.suptitle("Hou et al. 2012 sec. 4 formation over 5000 revolutions (relmc truth, J2; dot: start)\n"
                 "top: one maneuver every 1000 revolutions (Fig. 8); bottom: no control (Fig. 10)")
    return save(fig, out, "hou_control_tracks.png", dpi)


def plot_elements(files, out, dpi):
    names = ["$\\Delta\\Omega$", "$\\Delta(M + \\omega)$", "$\\Delta M$"]
    fig, ax = plt.subplots(3, 1, figsize=(10, 10), sharex=True)
    for stem, lab, col, ls in CASES:
        cf = files.get(stem)
        if cf is None or cf.avg is None:
            continue
        for c in range(3):
            ax[c].plot(cf.rev, cf.avg[:, c], color=col, ls=ls, lw=1.0, label=lab)
        if not stem.endswith("_free"):
            for m in cf.maneuvers:
                if m["status"] == 0:
                    for a in ax:
                        a.axvline(m["revolution"], color=col, lw=0.6, alpha=0.5, ls=":")
    for c in range(3):
        ax[c].set_ylabel(f"{names[c]} [rad]\n(revolution average)")
        ax[c].grid(alpha=0.3)
    ax[0].legend(loc="best", fontsize=8)
    ax[2].set_xlabel("revolution")
    fig.suptitle("Revolution-averaged element differences deputy - chief (eq. (34)); dotted: maneuvers\n"
                 "(Hou Fig. 9 with control, Fig. 11 without)")
    return save(fig, out, "hou_control_elements.png", dpi)


def plot_maneuvers(files, mc, out, dpi):
    ncol = 2 if mc is not None else 1
    fig, ax = plt.subplots(1, ncol, figsize=(6 * ncol, 4.5), squeeze=False)
    a = ax[0, 0]
    width = 0.38
    for k, (stem, lab, col) in enumerate([("hou2012_control", "J2", "C0"), ("hou2012_control_moon", "J2 + Moon", "C2")]):
        cf = files.get(stem)
        if cf is None:
            continue
        m = cf.maneuvers[:cf.slots]
        x = np.arange(len(m)) + (k - 0.5) * width
        total = cf.samples["dv_total"][0]
        a.bar(x, m["dv"] * 1e3, width, color=col, label=f"{lab}: total {total:.4f} m/s")
    a.set_xticks(np.arange(files["hou2012_control"].slots))
    a.set_xticklabels([f"{1000 * (j + 1)}" for j in range(files["hou2012_control"].slots)])
    a.set_xlabel("maneuver after revolution")
    a.set_ylabel("|dv| [mm/s]")
    a.set_title(f"impulses of eq. (33) (paper total, J2: {PAPER_DV} m/s)")
    a.legend(fontsize=8)
    a.grid(alpha=0.3, axis="y")
    if mc is not None:
        b = ax[0, 1]
        ok = mc.samples[mc.samples["status"] == 0]
        b.hist(ok["dv_total"], bins=16, color="C0", alpha=0.8)
        b.axvline(PAPER_DV, color="k", ls="--", lw=1, label=f"paper, nominal deputy: {PAPER_DV} m/s")
        nom = files["hou2012_control"].samples["dv_total"][0]
        b.axvline(nom, color="C3", ls="-", lw=1, label=f"relmc, nominal deputy: {nom:.4f} m/s")
        b.set_xlabel("total delta-v over 5000 revolutions [m/s]")
        b.set_ylabel("samples")
        b.set_title(f"Monte Carlo: xi, eta, zeta uniform in 6378 m +-50 % ({len(ok)} samples)\n"
                    f"median {np.median(ok['dv_total']):.4f}, min {ok['dv_total'].min():.4f}, "
                    f"max {ok['dv_total'].max():.4f} m/s", fontsize=9)
        b.legend(fontsize=8)
        b.grid(alpha=0.3, axis="y")
    return save(fig, out, "hou_control_maneuvers.png", dpi)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--out", required=True)
    ap.add_argument("--dpi", type=int, default=110)
    a = ap.parse_args()
    files = {}
    for stem, *_ in CASES:
        cf = load(a.results, stem, stem in ("hou2012_control", "hou2012_control_free"))
        if cf is not None:
            files[stem] = cf
    for stem in ("hou2012_control", "hou2012_control_free"):
        if files[stem].r is None or files[stem].avg is None:
            die(f"{stem}.h5: no stored trajectory (the study needs [output] trajectories = 1)")
    mc = load(a.results, "hou2012_control_mc", False)
    os.makedirs(a.out, exist_ok=True)
    for p in (plot_tracks(files, a.out, a.dpi), plot_elements(files, a.out, a.dpi),
              plot_maneuvers(files, mc, a.out, a.dpi)):
        print(p)


if __name__ == "__main__":
    main()
