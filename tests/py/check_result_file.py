#!/usr/bin/env python3
"""Check that a relmc result file reads as documented in docs/hdf5-schema.md with h5py and pandas.

Usage: check_result_file.py FILE.h5   (exit status 0 when every check passes)

Checks: root provenance attributes; every per-sample and summary table loads with pd.DataFrame(ds[()]) with the
expected columns; every numeric dataset has a `units` attribute (compound tables: one entry per column);
error-vs-time datasets have the time dimension scale attached; the study text decodes as UTF-8.
"""
import sys

import h5py
import numpy as np
import pandas as pd


def text(v):
    return v.decode("utf-8") if isinstance(v, (bytes, np.bytes_)) else str(v)


def main(path):
    failures = []

    def check(cond, msg):
        if not cond:
            failures.append(msg)

    with h5py.File(path, "r") as f:
        for key in ("schema_version", "engine_version", "engine_commit", "creation_time", "study_name", "seed",
                    "status", "samples_total", "samples_done"):
            check(key in f.attrs, f"root attribute {key} missing")
        check(int(f.attrs["schema_version"]) == 2, "schema_version != 2")
        # String attributes are variable-length UTF-8: h5py gives str, so they compare as they look.
        check(isinstance(f.attrs["status"], str) and f.attrs["status"] in ("running", "complete"), "status is a str")
        check(f["/time/t"].attrs["units"] in ("s", "orbit"), "/time/t units is the str 's' or 'orbit'")
        check(f["/constants/mu"].attrs["units"] == "m^3/s^2", "/constants/mu units == 'm^3/s^2'")
        study = text(f["/study/text"][()])
        check(len(study) > 0, "empty /study/text")
        rules = [text(r) for r in f.attrs["rules"]]
        models = [text(m) for m in f.attrs["models"]]
        n = int(f.attrs["samples_total"])

        inputs = pd.DataFrame(f["/samples"][()])
        check(list(inputs["sample_index"]) == list(range(n)), "/samples sample_index not 0..N-1")
        for col in ("a_m", "e", "i_deg", "raan_deg", "argp_deg", "f_deg", "i_rad", "period", "x_m", "vx_rot", "vx_w"):
            check(col in inputs.columns, f"/samples has no column {col}")
        check(np.allclose(np.deg2rad(inputs["i_deg"]), inputs["i_rad"], rtol=1e-15, atol=0), "/samples i_deg vs i_rad")
        check(np.allclose(inputs["period"], 2 * np.pi * np.sqrt(inputs["a_m"] ** 3 / f["/constants/mu"][()]),
                          rtol=1e-14, atol=0), "/samples period = 2 pi sqrt(a^3 / mu)")
        for key in f["/sweep"].attrs["parameters"]:
            values = f[f"/sweep/{key}"][()]
            column = {"a_m": "a_m", "hp_m": "hp_m"}.get(key, key)
            if column in inputs.columns:
                s_idx = list(f["/sweep"].attrs["parameters"]).index(key)
                coords = f["/sweep/points"][()][inputs["sweep_point"], s_idx]
                check(np.array_equal(values[coords], inputs[column].to_numpy()), f"/sweep/{key} vs /samples {column}")

        tables = 0
        for rule in rules:
            for model in models + ["truth"]:
                base = f"/results/{rule}/{model}"
                df = pd.DataFrame(f[base + "/samples"][()])
                tables += 1
                check(len(df) == n, f"{base}/samples has {len(df)} rows, expected {n}")
                check(list(df["sample_index"]) == list(range(n)), f"{base}/samples sample_index not 0..N-1")
                ok = df[df["status"] == 0]
                check(len(ok) > 0, f"{base}/samples has no ok rows")
                summary = pd.DataFrame(f[base + "/summary"][()])
                summary["column"] = summary["column"].str.decode("utf-8")
                check(set(summary["column"]) <= set(df.columns), f"{base}/summary names unknown columns")
                col = "pos_err_max" if model != "truth" else "separation0"
                row = summary[summary["column"] == col].iloc[0]
                # pandas cross-check of the engine's exact statistics: mean agrees to rounding, max exactly.
                check(int(row["count"]) == len(ok), f"{base}/summary count {row['count']} != {len(ok)}")
                check(abs(row["mean"] - ok[col].mean()) <= 1e-12 * abs(ok[col].mean()), f"{base} mean of {col}")
                check(row["max"] == ok[col].max(), f"{base} max of {col}")
                if model != "truth":
                    p90 = f[base + "/error_vs_time/position_error/p90"]
                    # attached one way (no REFERENCE_LIST on the scale, hdf5_file.hpp): DIMENSION_LIST names it
                    check(len(p90.dims[0]) == 1, f"{base} p90 lacks the time scale")
                    check(p90.dims[0][0].name == "/time/t", f"{base} p90 dims[0] is not /time/t")

        def visit(name, obj):
            if not isinstance(obj, h5py.Dataset) or name.startswith("study/"):
                return
            if "units" not in obj.attrs:
                failures.append(f"/{name} has no units attribute")
                return
            if obj.dtype.names is not None:
                u = obj.attrs["units"]
                check(len(u) == len(obj.dtype.names), f"/{name}: {len(u)} units for {len(obj.dtype.names)} columns")

        f.visititems(visit)
        check(tables == len(rules) * (len(models) + 1), "table count")

    for msg in failures:
        print("FAIL:", msg)
    print(f"check_result_file: {path}: {'ok' if not failures else str(len(failures)) + ' failures'}")
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
