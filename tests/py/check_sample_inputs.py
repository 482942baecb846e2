#!/usr/bin/env python3
"""A result file is analysable alone: re-run samples from their recorded inputs, bin errors by an input.

Usage: check_sample_inputs.py FILE.h5 [--plot OUT.png] [--samples N]

Uses h5py, NumPy and SciPy only (matplotlib for --plot); nothing of relmc.

1. Independent truth. For up to N samples with stored trajectories per rule, the inputs come from the file alone:
   the chief's osculating elements at t = 0 (/samples: a_m, e, i_rad, raan_rad, argp_rad, f_rad), the rule's
   initialized deputy state (/results/<rule>/truth/samples: x0, y0, z0 and the inertial-difference velocity vx0_w,
   vy0_w, vz0_w, which needs no frame rate to go inertial), the constants (/constants) and the forces (the study
   text). The chief and the deputy are integrated in inertial coordinates (two-body + J2, scipy solve_ivp DOP853,
   rtol 1e-13; the deputy as a relative state so that its digits are kept) on the sample's time grid in seconds
   (/time/t times the sample's period for an orbit grid), and the deputy's LVLH position is compared with the
   stored truth /trajectories/<rule>/truth/r_DC_H.
   Tolerance: max over the grid of |delta rho| / |rho| <= 2e-8 for rule `given`. That is the documented accuracy
   of the default truth tolerances (docs/studies.md: rtol 1e-10 keeps the truth within 2e-8 of the separation for
   e = 0 and 0.1); measured on tests/data/studies/e2e/inputs.toml: 2.8e-9 (e = 0) .. 1.2e-8 (e = 0.1). A more
   accurate truth only lowers it (docs/targets.md: 1e-9), and any convention, frame, unit or input error shows at
   1e-4 or more. Other rules must stay within 1e-5 of the largest separation of the run: the truth's error is about
   1e-4 m absolute over 5 orbits whatever the rule (measured), and the deputies of the drift-free rules come as
   close as 36 m to the chief, where the pointwise ratio reaches 6e-6 (printed, not tested).
   The SciPy reference's own error, measured by halving its tolerances: rtol 1e-12 and 1e-13 differ by 7e-12 of
   the separation (e = 0.1 sample), far below the tolerance.
2. Error against an input parameter: pos_err_max of every (rule, model) binned by the chief eccentricity using
   /samples alone (merged on sample_index); the bins must cover every valid sample exactly once.
"""
import argparse
import sys
import tomllib

import h5py
import numpy as np
from scipy.integrate import solve_ivp

from orbit_elements import cartesian_from_elements

TOL_GIVEN = 2e-8
TOL_OTHER = 1e-5


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def dcm_HN(r, v):
    """Rows: LVLH x (radial), y (along-track), z (orbit normal) in inertial components."""
    x = r / np.linalg.norm(r)
    h = np.cross(r, v)
    z = h / np.linalg.norm(h)
    return np.array([x, np.cross(z, x), z])


def gravity(r, mu, r_e, j2, use_j2):
    rn = np.linalg.norm(r)
    a = -mu * r / rn**3
    if use_j2:
        zr2 = (r[2] / rn) ** 2
        k = -1.5 * j2 * mu * r_e**2 / rn**5
        a = a + k * np.array([r[0] * (1 - 5 * zr2), r[1] * (1 - 5 * zr2), r[2] * (3 - 5 * zr2)])
    return a


def reference_relative_positions(f, inputs, truth_row, t_s):
    """LVLH positions of the deputy at t_s from the file's inputs, integrated here."""
    mu, r_e, j2 = (float(f[f"/constants/{k}"][()]) for k in ("mu", "r_e", "j2"))
    study = tomllib.loads(f["/study/text"][()].decode())
    forces = study.get("truth", {}).get("forces", ["two_body", "j2"])
    if set(forces) - {"two_body", "j2"}:
        raise ValueError("this check integrates two-body + J2 only")
    use_j2 = "j2" in forces
    rc, vc = cartesian_from_elements(inputs["a_m"], inputs["e"], inputs["i_rad"], inputs["raan_rad"],
                                     inputs["argp_rad"], inputs["f_rad"], mu)
    c0 = dcm_HN(rc, vc)
    rho = c0.T @ np.array([truth_row["x0"], truth_row["y0"], truth_row["z0"]])
    rho_dot = c0.T @ np.array([truth_row["vx0_w"], truth_row["vy0_w"], truth_row["vz0_w"]])  # inertial difference

    def rhs(_, y):
        r, v, d, dv = y[0:3], y[3:6], y[6:9], y[9:12]
        a_c = gravity(r, mu, r_e, j2, use_j2)
        return np.concatenate([v, a_c, dv, gravity(r + d, mu, r_e, j2, use_j2) - a_c])

    y0 = np.concatenate([rc, vc, rho, rho_dot])
    scale = np.concatenate([np.full(3, np.linalg.norm(rc)), np.full(3, np.linalg.norm(vc)),
                            np.full(3, np.linalg.norm(rho)), np.full(3, max(np.linalg.norm(rho_dot), 1e-3))])
    sol = solve_ivp(rhs, (t_s[0], t_s[-1]), y0, method="DOP853", t_eval=t_s, rtol=1e-13, atol=1e-15 * scale)
    if not sol.success:
        raise RuntimeError(sol.message)
    out = np.empty((len(t_s), 3))
    for k in range(len(t_s)):
        y = sol.y[:, k]
        out[k] = dcm_HN(y[0:3], y[3:6]) @ y[6:9]
    return out


def sample_time_grid(f, inputs):
    """The sample's time grid in seconds, from /time/t and its units."""
    t = f["/time/t"][()]
    return t * inputs["period"] if f["/time/t"].attrs["units"] == "orbit" else t


def check_truth(f, per_rule):
    if "trajectories" not in f:
        fail("the file stores no trajectories")
    inputs = f["/samples"][()]
    rules = list(f.attrs["rules"])
    kept = f["/trajectories/sample_index"][()]  # row j of the trajectory datasets is sample kept[j]
    worst = {}
    for rule in rules:
        truth = f[f"/results/{rule}/truth/samples"][()]
        ok = [int(i) for i in kept if truth["status"][i] == 0]
        # A few samples of each sweep point that stores some.
        picked = []
        for g in np.unique(inputs["sweep_point"][ok]):
            picked += [i for i in ok if inputs["sweep_point"][i] == g][:per_rule]
        for i in picked:
            j = int(np.searchsorted(kept, i))
            t_s = sample_time_grid(f, inputs[i])
            stored_t = f[f"/trajectories/{rule}/t"][j]
            if not np.allclose(t_s, stored_t, rtol=1e-14, atol=1e-9):
                fail(f"{rule} sample {i}: /time/t x period is not the stored time grid")
            ref = reference_relative_positions(f, inputs[i], truth[i], t_s)
            stored = f[f"/trajectories/{rule}/truth/r_DC_H"][j]
            diff = np.linalg.norm(stored - ref, axis=1)
            sep = np.linalg.norm(ref, axis=1)
            pointwise, of_max = np.max(diff / sep), diff.max() / sep.max()
            print(f"truth {rule:16s} sample {i:5d} e = {inputs['e'][i]:.3f}: max |d rho| / |rho| = {pointwise:.2e}, "
                  f"max |d rho| / max |rho| = {of_max:.2e}, max |d rho| = {diff.max():.2e} m")
            rel = pointwise if rule == "given" else of_max
            worst[rule] = max(worst.get(rule, 0.0), rel)
            tol = TOL_GIVEN if rule == "given" else TOL_OTHER
            if not rel <= tol:
                fail(f"{rule} sample {i}: stored truth differs from the SciPy integration by {rel:.3e} of the "
                     f"separation (tolerance {tol:g})")
    if "given" in rules and "given" not in worst:
        fail("no valid `given` sample with a trajectory to check")
    return worst


def error_against_eccentricity(f, plot=None):
    """pos_err_max per (rule, model) binned by the chief eccentricity, from the file alone."""
    inputs = f["/samples"][()]
    ecc = inputs["e"]
    edges = np.unique(ecc)
    table = []
    for rule in f.attrs["rules"]:
        for model in f.attrs["models"]:
            rows = f[f"/results/{rule}/{model}/samples"][()]
            if not np.array_equal(rows["sample_index"], inputs["sample_index"]):
                fail(f"{rule}/{model}: samples not keyed like /samples")
            ok = rows["status"] == 0
            counted = 0
            for e in edges:
                sel = ok & (ecc == e)
                counted += int(sel.sum())
                if sel.any():
                    table.append((rule, model, e, int(sel.sum()), float(np.median(rows["pos_err_max"][sel]))))
            if counted != int(ok.sum()):
                fail(f"{rule}/{model}: eccentricity bins hold {counted} of {int(ok.sum())} valid samples")
    print("median pos_err_max [m] by chief eccentricity (valid samples)")
    for rule, model, e, n, med in table:
        print(f"  {rule:16s} {model:18s} e = {e:.3f}  n = {n:5d}  median = {med:.3g}")
    if plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4))
        rule, model = f.attrs["rules"][0], f.attrs["models"][0]
        ds = f[f"/results/{rule}/{model}/samples"]
        rows = ds[()]
        units = dict(zip(rows.dtype.names, ds.attrs["units"]))
        ok = rows["status"] == 0
        ax.semilogy(ecc[ok], rows["pos_err_max"][ok], ".", alpha=0.5)
        ax.set_xlabel("chief eccentricity e (/samples)")
        ax.set_ylabel(f"pos_err_max [{units['pos_err_max']}]")
        ax.set_title(f"{rule} / {model}")
        fig.savefig(plot, dpi=80)
    return table


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("file")
    ap.add_argument("--plot")
    ap.add_argument("--samples", type=int, default=2, help="samples checked per rule and sweep point")
    a = ap.parse_args()
    with h5py.File(a.file, "r") as f:
        worst = check_truth(f, a.samples)
        error_against_eccentricity(f, a.plot)
    print("worst truth difference per rule:", {k: f"{v:.2e}" for k, v in worst.items()})
    print("sample inputs: ok")


if __name__ == "__main__":
    main()
