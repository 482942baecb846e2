#!/usr/bin/env python3
"""Every error_vs_time statistic of a result file, recomputed from the per-sample errors it stores.

Usage: check_error_vs_time.py FILE.h5

The file must store the trajectory of every sample (`[output] trajectories` >= the sample count). For every
(rule, model) and time point k, the position error |r_model - r_truth| of each sample is recomputed from
/trajectories/<rule>/{truth,<model>}/r_DC_H, over the samples with status 0 and a finite error there, pooled and per
sweep point (`/samples` sweep_point), and compared with /results/<rule>/<model>/error_vs_time/position_error and its
by_sweep_point/ [G, T] datasets:
  count: exact; min, max: within 4 ulp (relmc forms the norm with FMA contraction, NumPy without); mean, rms: within
  1e-12 relative (exact sums rounded once against NumPy's pairwise sums);
  p1, p5, p25, p50, p75, p90, p95, p99: within the root attribute quantile_relative_accuracy of the order statistic
  x_(k), k = ceil(q n) (docs/hdf5-schema.md, "Statistics"), and that bound must be <= 1 %.
Prints the worst relative error of each quantile over every series and time point, and how many quantiles lie
more than 12 decades below their time point's maximum (the range the bound is promised over).
"""
import sys

import h5py
import numpy as np

QUANTILES = (("p1", 1), ("p5", 5), ("p25", 25), ("p50", 50), ("p75", 75), ("p90", 90), ("p95", 95), ("p99", 99))


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def check_point(where, x, stored, k, accuracy, worst):
    """x: the valid finite errors at time point k; stored: name -> array over time points."""
    if stored["count"][k] != len(x):
        fail(f"{where} k={k}: count {stored['count'][k]}, the stored errors give {len(x)}")
    if len(x) == 0:
        for name, _ in QUANTILES:
            if not np.isnan(stored[name][k]):
                fail(f"{where} k={k}: {name} of no values is {stored[name][k]}, not NaN")
        return 0
    x = np.sort(x)
    ulp4 = 4 * np.finfo(float).eps
    if abs(stored["min"][k] - x[0]) > ulp4 * x[0] or abs(stored["max"][k] - x[-1]) > ulp4 * x[-1]:
        fail(f"{where} k={k}: min/max {stored['min'][k]}/{stored['max'][k]} vs {x[0]}/{x[-1]}")
    for name, ref in (("mean", x.mean()), ("rms", np.sqrt(np.mean(x * x)))):
        if abs(stored[name][k] - ref) > 1e-12 * abs(ref):
            fail(f"{where} k={k}: {name} {stored[name][k]!r} vs {ref!r}")
    deep = 0
    n = len(x)
    for name, pct in QUANTILES:
        i = min(max(-(-pct * n // 100), 1), n)  # ceil(pct n / 100) in integers
        ref = x[i - 1]
        got = stored[name][k]
        rel = abs(got - ref) / abs(ref) if ref != 0 else abs(got)
        # The norm itself may differ from relmc's in its last bits (FMA): 4 ulp on top of the sketch's bound.
        if rel > accuracy + ulp4:
            fail(f"{where} k={k}: {name} = {got!r}, x_({i}) of {n} = {ref!r}: relative error {rel:.3g} > {accuracy}")
        worst[name] = max(worst[name], rel)
        deep += int(ref > 0 and ref < 1e-12 * x[-1])
    return deep


def main(path):
    with h5py.File(path, "r") as f:
        n = int(f.attrs["samples_total"])
        if f["/trajectories/sample_index"].shape[0] != n:
            fail(f"the file stores {f['/trajectories/sample_index'].shape[0]} of {n} trajectories; it must store all")
        accuracy = float(f.attrs["quantile_relative_accuracy"])
        if not accuracy <= 0.01:
            fail(f"quantile_relative_accuracy = {accuracy}: above the 1 % docs/hdf5-schema.md states")
        groups = int(f.attrs.get("sweep_points", 1))
        traj_index = f["/trajectories/sample_index"][()]
        point = f["/samples"]["sweep_point"][traj_index]
        names = ["count", "mean", "rms", "min", "max"] + [q for q, _ in QUANTILES]
        worst = {q: 0.0 for q, _ in QUANTILES}
        points = 0
        deep = 0
        for rule in f.attrs["rules"]:
            r_truth = f[f"/trajectories/{rule}/truth/r_DC_H"][()]
            for model in f.attrs["models"]:
                valid = f[f"/results/{rule}/{model}/samples"]["status"][traj_index] == 0  # the model's status
                err = np.linalg.norm(f[f"/trajectories/{rule}/{model}/r_DC_H"][()] - r_truth, axis=2)  # [K, T]
                g = f[f"/results/{rule}/{model}/error_vs_time/position_error"]
                pooled = {s: g[s][()] for s in names}
                by_point = {s: g["by_sweep_point/" + s][()] for s in names} if groups > 1 else None
                if groups == 1 and "by_sweep_point" in g:
                    fail(f"{rule}/{model}: by_sweep_point without a sweep")
                for k in range(err.shape[1]):
                    e = err[:, k]
                    ok = valid & np.isfinite(e)
                    deep += check_point(f"{rule}/{model}", e[ok], pooled, k, accuracy, worst)
                    points += 1
                    for gp in range(groups if groups > 1 else 0):
                        stored = {s: v[gp] for s, v in by_point.items()}
                        deep += check_point(f"{rule}/{model} sweep point {gp}", e[ok & (point == gp)], stored, k,
                                            accuracy, worst)
                        points += 1
        print(f"check_error_vs_time: {path}: {points} series time points (pooled and per sweep point), every "
              f"statistic within its bound; quantile_relative_accuracy {accuracy}")
        print("  worst relative error per quantile: " + ", ".join(f"{q} {worst[q]:.3g}" for q, _ in QUANTILES))
        print(f"  worst over all: {max(worst.values()):.4g}; quantiles more than 12 decades below their maximum: "
              f"{deep}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
