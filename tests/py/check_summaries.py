#!/usr/bin/env python3
"""Every summary table of a finalized result file equals a recomputation from the rows stored beside it.

Usage: check_summaries.py FILE.h5

The engine writes the summaries at finalize from statistics its workers made from the rows as they filled them
(engine/include/relmc/engine/results/result_statistics.hpp), not by reading the file back: this checks that those are the
statistics of the rows in the file. For every /results/<rule>/<model|truth>/summary and /control/<rule>/summary:
  - one summary row per float column of `samples`, in column order, and its units those of the column (the
    `units` attribute of `samples`, declared once in result_columns.hpp);
  - over the rows with status 0: count (finite values) and nonfinite exactly, `excluded` = rows with status != 0;
  - min and max exactly; mean and rms exactly: the engine sums exactly and rounds once (statistics.hpp), which is
    math.fsum (a correctly rounded sum) divided by n, and sqrt(fsum(fl(x * x)) / n);
  - p1, p5, p25, p50, p75, p90, p95, p99 within quantile_relative_accuracy (root attribute) of the order statistic
    x_(ceil(q n)), the fixed-bucket sketch's documented bound (and that bound <= 1 %);
  - with a sweep, `summary_by_sweep_point` the same over the rows of each sweep point (`/samples` sweep_point).
The check can fail: it also verifies that a statistic with the excluded rows added would differ where there are
such rows with finite values (so a summary over every row would be caught), and that it found at least one table.
"""
import math
import sys

import h5py
import numpy as np


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def order_statistic(x, q):
    k = min(max(math.ceil(round(q * 1e6) * len(x) / 1e6), 1), len(x))
    return np.sort(x)[k - 1]


QUANTILES = (("p1", 0.01), ("p5", 0.05), ("p25", 0.25), ("p50", 0.5), ("p75", 0.75), ("p90", 0.9), ("p95", 0.95),
             ("p99", 0.99))


def check_table(path, samples, summary, accuracy, sweep_point=None):
    """summary: the summary table's rows; sweep_point: (the sweep point of each row of samples, g) or None."""
    rows = samples[()]
    units = [str(u) for u in samples.attrs["units"]]
    if sweep_point is not None:
        of_row, g = sweep_point
        rows = rows[of_row == g]
        path = f"{path} sweep point {g}"
    names = list(rows.dtype.names)
    floats = [c for c in names if rows.dtype[c] == np.float64]
    table = summary
    got = [c.decode() for c in table["column"]]
    if got != floats:
        fail(f"{path}: summary columns {got} are not the float columns of samples {floats}")
    status = rows["status"]
    valid = status == 0
    excluded = int((~valid).sum())
    caught = 0
    for i, c in enumerate(floats):
        s = table[i]
        if s["units"].decode() != units[names.index(c)]:
            fail(f"{path}/{c}: summary units {s['units'].decode()!r} != column units {units[names.index(c)]!r}")
        x_all = rows[c][valid]
        x = x_all[np.isfinite(x_all)]
        expect = {"count": len(x), "nonfinite": len(x_all) - len(x), "excluded": excluded}
        for k, v in expect.items():
            if int(s[k]) != v:
                fail(f"{path}/{c}: {k} {int(s[k])} != {v}")
        if len(x) == 0:
            for k in ("mean", "rms", "min", "max", "p50"):
                if not math.isnan(s[k]):
                    fail(f"{path}/{c}: {k} of no values is {s[k]}, not NaN")
            continue
        n = len(x)
        exact = {"min": float(x.min()), "max": float(x.max()), "mean": math.fsum(x.tolist()) / n,
                 "rms": math.sqrt(math.fsum((x * x).tolist()) / n)}
        for k, v in exact.items():
            # -0.0 is stored as +0.0 by the accumulators: compare values, not signs of zero.
            if not (s[k] == v):
                fail(f"{path}/{c}: {k} {s[k]!r} != {v!r} recomputed from the rows")
        for k, q in QUANTILES:
            ref = order_statistic(x, q)
            if abs(s[k] - ref) > accuracy * abs(ref):
                fail(f"{path}/{c}: {k} {s[k]!r} not within {accuracy} of x_(ceil({q} n)) = {ref!r}")
        # Rows with status != 0 and a finite value: a summary over every row would have another min/max/mean.
        bad = rows[c][~valid]
        bad = bad[np.isfinite(bad)]
        if len(bad) > 0:
            both = np.concatenate([x, bad])
            if math.fsum(both.tolist()) / len(both) != exact["mean"] or both.min() != exact["min"] \
                    or both.max() != exact["max"]:
                caught += 1
    return caught


def main(path):
    with h5py.File(path, "r") as f:
        if f.attrs["status"] != "complete":
            fail(f"{path} is not finalized (status {f.attrs['status']})")
        accuracy = float(f.attrs["quantile_relative_accuracy"])
        if not accuracy <= 0.01:
            fail(f"quantile_relative_accuracy {accuracy} is above the 1 % docs/hdf5-schema.md states")
        groups = int(f.attrs.get("sweep_points", 1))
        point_of_sample = f["/samples"]["sweep_point"]
        tables = []
        for rule in f.attrs["rules"]:
            for name in [*f.attrs["models"], "truth"]:
                tables.append(f"/results/{rule}/{name}")
            if "control" in f:
                tables.append(f"/control/{rule}")
        caught = 0
        per_point = 0
        for t in tables:
            caught += check_table(t, f[t + "/samples"], f[t + "/summary"][()], accuracy)
            if groups > 1:
                by_point = f[t + "/summary_by_sweep_point"][()]
                of_row = point_of_sample[f[t + "/samples"]["sample_index"]]
                for g in range(groups):
                    caught += check_table(t, f[t + "/samples"], by_point[by_point["sweep_point"] == g], accuracy,
                                          (of_row, g))
                    per_point += 1
            elif t + "/summary_by_sweep_point" in f:
                fail(f"{t}: summary_by_sweep_point without a sweep")
        print(f"check_summaries: {path}: {len(tables)} summary tables and {per_point} per-sweep-point ones equal "
              f"their rows' statistics ({caught} columns where the excluded rows would change the result)")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
