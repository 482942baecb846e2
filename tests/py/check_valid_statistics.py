#!/usr/bin/env python3
"""error_vs_time and the summary tables are over exactly the valid samples (status 0).

Usage: check_valid_statistics.py FILE.h5

The file must store the trajectory of every sample and hold excluded samples: at least one impact (status 1) and
one unbound deputy (status 4, specific energy >= 0 at t = 0). For every (rule, model) and time point k, the
position error |r_model - r_truth| is recomputed from /trajectories for the samples with status 0 and compared
with /results/<rule>/<model>/error_vs_time/position_error:
  count: exact; min, max: within 4 ulp (relmc forms |r_model - r_truth| with FMA contraction under -march, NumPy
  without, so the same norm can round differently in its last bits); mean, rms: within 1e-12 relative (the file's are exact sums rounded once, NumPy's are
  pairwise sums: both within ~n eps); p50, p90, p99: within quantile_relative_accuracy of the order statistic
  x_(ceil(q n)) (the per-time sketch's documented accuracy, its error_vs_time attribute).
The test can fail: it also shows that the statistics with the excluded samples added differ (for the impact samples
their errors before the impact are finite), so a run loop that counted them would be caught.
Also checked: the unbound deputies really have energy >= 0 from their stored inputs, and the summary tables'
`excluded` column counts the rows with status != 0.
"""
import sys

import h5py
import numpy as np


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def order_statistic(x, q):
    k = min(max(int(np.ceil(q * len(x))), 1), len(x))
    return np.sort(x)[k - 1]


def main(path):
    with h5py.File(path, "r") as f:
        n = int(f.attrs["samples_total"])
        if f["/trajectories/sample_index"].shape[0] != n:
            fail("the study must store the trajectory of every sample")
        mu = float(f["/constants/mu"][()])
        for rule in f.attrs["rules"]:
            truth = f[f"/results/{rule}/truth/samples"][()]
            status = truth["status"]
            valid = status == 0
            counts = {int(s): int((status == s).sum()) for s in np.unique(status)}
            print(f"{rule}: samples by status {counts}")
            if counts.get(1, 0) == 0 or counts.get(4, 0) == 0:
                fail(f"{rule}: the study must have impacting (1) and unbound (4) samples, has {counts}")
            # Unbound: energy of the deputy at t = 0 from the stored inputs (inertial-difference velocity).
            inputs = f["/samples"][()]
            for i in np.flatnonzero(status == 4):
                a, e = inputs["a_m"][i], inputs["e"][i]
                f0 = inputs["f_rad"][i]
                p = a * (1 - e * e)
                r_c = p / (1 + e * np.cos(f0))
                v_c_H = np.sqrt(mu / p) * np.array([e * np.sin(f0), 1 + e * np.cos(f0), 0.0])  # LVLH components
                r_d = np.array([r_c + truth["x0"][i], truth["y0"][i], truth["z0"][i]])
                v_d = v_c_H + np.array([truth["vx0_w"][i], truth["vy0_w"][i], truth["vz0_w"][i]])
                energy = 0.5 * v_d @ v_d - mu / np.linalg.norm(r_d)
                if not energy >= 0:
                    fail(f"{rule} sample {i}: status unbound but energy {energy:.6g} J/kg < 0")
            r_truth = f[f"/trajectories/{rule}/truth/r_DC_H"][()]
            for model in f.attrs["models"]:
                # A model's valid samples: the truth's, less those outside the model's domain (status 5, 6).
                valid = f[f"/results/{rule}/{model}/samples"]["status"] == 0
                if np.any(valid & (status != 0)):
                    fail(f"{rule}/{model}: a sample invalid for the truth is valid for the model")
                r_model = f[f"/trajectories/{rule}/{model}/r_DC_H"][()]
                err = np.linalg.norm(r_model - r_truth, axis=2)  # [N, T]
                g = f[f"/results/{rule}/{model}/error_vs_time/position_error"]
                stored = {k: g[k][()] for k in ("count", "mean", "rms", "min", "max", "p50", "p90", "p99")}
                # The per-time sketch's own documented accuracy (attribute of the error_vs_time group).
                acc = float(g.parent.attrs["quantile_relative_accuracy"])
                changed_by_invalid = 0
                for k in range(err.shape[1]):
                    x = err[valid, k]
                    x = x[np.isfinite(x)]
                    with_invalid = err[:, k][np.isfinite(err[:, k])]
                    changed_by_invalid += int(len(with_invalid) != len(x))
                    if stored["count"][k] != len(x):
                        fail(f"{rule}/{model} k={k}: count {stored['count'][k]}, valid samples give {len(x)}")
                    if len(x) == 0:
                        continue
                    ulp4 = 4 * np.finfo(float).eps
                    if (abs(stored["min"][k] - x.min()) > ulp4 * x.min()
                            or abs(stored["max"][k] - x.max()) > ulp4 * x.max()):
                        fail(f"{rule}/{model} k={k}: min/max {stored['min'][k]}/{stored['max'][k]} vs "
                             f"{x.min()}/{x.max()}")
                    for name, ref in (("mean", x.mean()), ("rms", np.sqrt(np.mean(x * x)))):
                        if abs(stored[name][k] - ref) > 1e-12 * abs(ref):
                            fail(f"{rule}/{model} k={k}: {name} {stored[name][k]!r} vs {ref!r}")
                    for name, q in (("p50", 0.5), ("p90", 0.9), ("p99", 0.99)):
                        ref = order_statistic(x, q)
                        if abs(stored[name][k] - ref) > acc * abs(ref):
                            fail(f"{rule}/{model} k={k}: {name} {stored[name][k]!r} vs x_(ceil(q n)) = {ref!r}")
                if changed_by_invalid == 0:
                    fail(f"{rule}/{model}: the excluded samples change no time point; the check would be vacuous")
                summary = f[f"/results/{rule}/{model}/summary"][()]
                if not np.all(summary["excluded"] == int((~valid).sum())):
                    fail(f"{rule}/{model}: summary excluded {summary['excluded']} != {int((~valid).sum())}")
                print(f"  {model}: error_vs_time matches the valid samples at all {err.shape[1]} points "
                      f"({changed_by_invalid} points would change with the excluded samples)")
    print("valid statistics: ok")


if __name__ == "__main__":
    main(sys.argv[1])
