#!/usr/bin/env python3
"""Read a relmc result file back with h5py and pandas and check it against the study and the kernels.

Usage: check_readback.py RELMC STUDY.toml RESULT.h5

For a study whose inputs are all fixed (one sample, explicit t_s times, one stored trajectory; e.g.
tests/data/studies/e2e/readback.toml), checks (docs/hdf5-schema.md):
  - root provenance attributes (schema_version 2, engine_version, engine_commit, creation_time in UTC ISO 8601,
    study_name, seed = the study's, status complete) and /study/text equal to the study file, byte for byte;
  - /models: source, validity and option values of each model (`relmc models --json`, the study's [models.<model>]);
  - /truth: the integrator, accuracy and forces the study asks for (or the documented defaults of docs/studies.md:
    rkn86, 1e-9), and derived tolerances with the chief's the tighter (truth.hpp);
  - every numeric dataset has a `units` attribute, compound tables one entry per column, and the documented units
    of the key datasets; /samples and each rule's truth and model tables have exactly the columns, types and units
    of docs/hdf5-schema.md's tables, read from the document (schema_columns.py);
  - every per-sample table and summary table loads into a pandas DataFrame with the documented columns;
  - /time/t equals the study's t_s, and /trajectories/<rule>/t too;
  - the initial state in /results/<rule>/truth/samples equals `relmc init --rule <rule> --json` (both velocity
    conventions), and separation0 = |rho_0|;
  - /trajectories/<rule>/<model>/{r_DC_H, v_DC_H} equal `relmc propagate --model <model> --rule <rule> --json` at
    the same times (with --option for the options the study sets; those trajectories must also differ from the
    defaults'), to 1e-9 relative (the run uses the batch kernels, the CLI the scalar ones; both are the same
    closed form evaluated in double precision, so they agree to rounding, ~1e-15; 1e-9 leaves room for the
    Kepler-solver iterations and the conversion of times);
  - the error columns of /results/<rule>/<model>/samples (pos/vel, max/rms/final, absolute and normalized) equal
    the errors recomputed from the stored model and truth trajectories, to 1e-12 relative (the same doubles, only
    the order of the norm's operations may differ), the truth's velocity read in each model's declared convention
    (`relmc models --json` velocity; an osculating model's without the truth frame's roll, the roll derived from
    relmc propagate's two readings of the truth), and error_vs_time/position_error/{mean,max} (one sample)
    equal |model - truth| at each time point to the same tolerance.
Prints each check's worst deviation; exit 0 when all pass.
"""
import json
import re
import subprocess
import sys
import tomllib

import h5py
import numpy as np
import pandas as pd

from schema_columns import column_tables

# The documented columns (name, type, units) of each per-sample table: docs/hdf5-schema.md's tables, so that the
# document is what is checked (schema_columns.py).
DOC_COLUMNS = column_tables()
SUMMARY_COLUMNS = ["column", "units", "count", "nonfinite", "excluded", "mean", "rms", "min", "max", "p1", "p5",
                   "p25", "p50", "p75", "p90", "p95", "p99"]

failures = []


def documented_columns(ds, table):
    """The dataset's columns, types and units equal docs/hdf5-schema.md's table (compound dtype, `units` attribute)."""
    doc = DOC_COLUMNS.get(table)
    if not check(doc, f"docs/hdf5-schema.md has no column table for {table}"):
        return
    names = list(ds.dtype.names)
    check(names == [n for n, _, _ in doc],
          f"{ds.name}: columns {names} differ from docs/hdf5-schema.md's {[n for n, _, _ in doc]}")
    for (n, ty, un), u in zip(doc, ds.attrs["units"]):
        if n in names:
            check(str(ds.dtype[n]) == ty, f"{ds.name}: column {n} is {ds.dtype[n]}, docs/hdf5-schema.md says {ty}")
            check(text(u) == un, f"{ds.name}: column {n} units {text(u)}, docs/hdf5-schema.md says {un}")


def check(cond, msg):
    if not cond:
        failures.append(msg)
    return cond


def text(v):
    return v.decode("utf-8") if isinstance(v, (bytes, np.bytes_)) else str(v)


def rel_dev(got, want):
    got, want = np.asarray(got, float), np.asarray(want, float)
    scale = np.maximum(np.abs(want).max(), 1e-300)
    return float(np.abs(got - want).max() / scale)


def cli_json(relmc, args):
    p = subprocess.run([relmc] + args + ["--json"], capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"FAIL: relmc {' '.join(args)} exited {p.returncode}: {p.stderr.strip()}")
    return json.loads(p.stdout)


def main(relmc, study_path, path):
    raw = open(study_path, "rb").read()
    st = tomllib.loads(raw.decode("utf-8"))
    ch, dep = st["chief"], st["deputy"]
    chief_arg = ",".join(f"{k}={ch[k]!r}" for k in ("a_m", "e", "i_deg", "raan_deg", "argp_deg", "f_deg"))
    deputy_arg = ",".join(f"{k}={dep[k]!r}" for k in ("x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"))
    common = ["--chief", chief_arg, "--deputy", deputy_arg, "--velocity", dep.get("velocity", "rotating"),
              "--constants", st.get("constants", {}).get("preset", "egm2008"),
              "--forces", ",".join(st.get("truth", {}).get("forces", ["two_body"]))]
    t_s = np.array(st["time"]["t_s"], float)
    rules, models = st["initializations"]["rules"], st["models"]["list"]
    worst = {}

    with h5py.File(path, "r") as f:
        # Provenance.
        a = f.attrs
        for k in ("schema_version", "engine_version", "engine_commit", "creation_time", "completion_time",
                  "study_name", "seed", "status"):
            check(k in a, f"root attribute {k} missing")
        check(int(a["schema_version"]) == 2, f"schema_version = {a['schema_version']}")
        check(re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", text(a["creation_time"])) is not None,
              f"creation_time {text(a['creation_time'])!r} is not UTC ISO 8601")
        check(re.fullmatch(r"[0-9a-f]{7,40}(-dirty)?|unknown", text(a["engine_commit"])) is not None,
              f"engine_commit {text(a['engine_commit'])!r}")
        check(len(text(a["engine_version"])) > 0, "empty engine_version")
        check(text(a["study_name"]) == st["study"]["name"], f"study_name {text(a['study_name'])!r}")
        check(int(a["seed"]) == st["study"]["seed"], f"seed {a['seed']}")
        check(text(a["status"]) == "complete", f"status {text(a['status'])!r}")
        # /samples holds the study's inputs exactly (the one fixed sample): the keys' values in the keys' units.
        documented_columns(f["/samples"], "/samples")
        inp = f["/samples"][0]
        for k in ("a_m", "e", "i_deg", "raan_deg", "argp_deg", "f_deg"):
            check(np.isclose(inp[k], ch[k], rtol=1e-15, atol=0), f"/samples {k} = {inp[k]!r}, study {ch[k]!r}")
        for k in ("x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"):
            check(inp[k] == dep[k], f"/samples {k} = {inp[k]!r}, study {dep[k]!r}")
        check(a["deputy_velocity"] == dep.get("velocity", "rotating"), f"deputy_velocity {a['deputy_velocity']!r}")
        check(np.array_equal([inp["vx_rot"], inp["vy_rot"], inp["vz_rot"]], [dep["vx_mps"], dep["vy_mps"], dep["vz_mps"]]),
              "/samples v*_rot equals the drawn rotating-frame velocity")
        given = f["/results/given/truth/samples"][0]
        check(np.allclose([inp["vx_w"], inp["vy_w"], inp["vz_w"]], [given["vx0_w"], given["vy0_w"], given["vz0_w"]],
                          rtol=1e-15, atol=1e-15), "/samples v*_w equals the given rule's inertial-difference velocity")
        check([text(r) for r in a["rules"]] == rules, f"rules attribute {a['rules']}")
        check([text(m) for m in a["models"]] == models, f"models attribute {a['models']}")
        stored = f["/study/text"][()]
        check(stored == raw, "/study/text differs from the study file")
        # /models: each model as `relmc models --json` declares it, with the study's option values over the defaults.
        registry = {m["name"]: m for m in cli_json(relmc, ["models"])["models"]}
        for model in models:
            g, reg = f[f"/models/{model}"].attrs, registry[model]
            check(text(g["source"]) == reg["source"], f"/models/{model} source")
            check(text(g["validity"]) == reg["validity"], f"/models/{model} validity")
            want_opts = {o["name"]: float(st["models"].get(model, {}).get(o["name"], o["default"])) for o in reg["options"]}
            got_opts = dict(zip([text(x) for x in g["option_names"]], [float(x) for x in g["option_values"]]))
            check(got_opts == want_opts, f"/models/{model} options {got_opts}, expected {want_opts}")
        tr, want = f["/truth"].attrs, st.get("truth", {})
        check(text(tr["integrator"]) == want.get("integrator", "rkn86"), f"/truth integrator {tr['integrator']!r}")
        check(float(tr["accuracy"]) == want.get("accuracy", 1e-9), f"/truth accuracy {tr['accuracy']!r}")
        check([text(x) for x in tr["forces"]] == want.get("forces", ["two_body", "j2"]), f"/truth forces {tr['forces']}")
        check(0.0 < float(tr["rtol_chief"]) < float(tr["rtol"]) < 1.0,
              f"/truth tolerances rtol {tr['rtol']!r}, rtol_chief {tr['rtol_chief']!r}")

        # Units on every numeric dataset.
        n_units = 0

        def visit(name, obj):
            nonlocal n_units
            if not isinstance(obj, h5py.Dataset) or obj.dtype.kind in "SUO":
                return
            if not check("units" in obj.attrs, f"/{name} has no units attribute"):
                return
            n_units += 1
            if obj.dtype.names is not None:
                check(len(obj.attrs["units"]) == len(obj.dtype.names), f"/{name}: units per column")

        f.visititems(visit)
        check(text(f["/constants/mu"].attrs["units"]) == "m^3/s^2", "/constants/mu units")
        check(text(f["/constants/r_e"].attrs["units"]) == "m", "/constants/r_e units")
        check(text(f["/time/t"].attrs["units"]) == "s", "/time/t units (explicit t_s grid)")
        check(np.array_equal(f["/time/t"][()], t_s), "/time/t differs from the study's t_s")

        for rule in rules:
            tr = pd.DataFrame(f[f"/results/{rule}/truth/samples"][()])
            documented_columns(f[f"/results/{rule}/truth/samples"], "/results/<rule>/truth/samples")
            check(len(tr) == 1 and tr.status[0] == 0 and tr.sample_index[0] == 0, f"{rule}: truth row {tr}")
            summ = pd.DataFrame(f[f"/results/{rule}/truth/summary"][()])
            check(list(summ.columns) == SUMMARY_COLUMNS, f"{rule}/truth/summary columns {list(summ.columns)}")

            # Initial state vs relmc init.
            ini = cli_json(relmc, ["init", "--rule", rule] + common)
            got = tr.loc[0, ["x0", "y0", "z0", "vx0", "vy0", "vz0", "vx0_w", "vy0_w", "vz0_w"]].to_numpy(float)
            want = np.array(ini["position_m"] + ini["velocity_rotating_mps"] + ini["velocity_inertial_mps"])
            worst[f"{rule} init"] = d = rel_dev(got, want)
            check(d <= 1e-12, f"{rule}: initial state {got} vs relmc init {want} (rel {d:.2e})")
            sep = np.linalg.norm(want[:3])
            check(abs(tr.separation0[0] - sep) <= 1e-14 * sep, f"{rule}: separation0 {tr.separation0[0]} vs {sep}")

            tt = f[f"/trajectories/{rule}/t"][()]
            check(tt.shape == (1, len(t_s)) and np.array_equal(tt[0], t_s), f"{rule}: trajectory times")
            check(text(f[f"/trajectories/{rule}/t"].attrs["units"]) == "s", f"{rule}: trajectory t units")
            r_truth = f[f"/trajectories/{rule}/truth/r_DC_H"][()]
            v_truth = f[f"/trajectories/{rule}/truth/v_DC_H"][()]
            check(r_truth.shape == (1, len(t_s), 3), f"{rule}: truth r_DC_H shape {r_truth.shape}")
            # The truth frame's rate (omega_x, 0, omega_z) at each time from relmc propagate's two readings of the
            # truth: w - v_rot = omega x rho = (-omega_z y, omega_z x - omega_x z, omega_x y), least squares.
            pt = cli_json(relmc, ["propagate", "--model", "truth", "--rule", rule, "--t_s",
                                  ",".join(repr(float(t)) for t in t_s)] + common)["states"]
            roll = []
            for s, (x, y, z) in zip(pt, r_truth[0]):
                a = np.array([[0.0, -y], [-z, x], [y, 0.0]])
                dw = np.array(s["velocity_inertial_mps"]) - np.array(s["velocity_rotating_mps"])
                roll.append(np.linalg.lstsq(a, dw, rcond=None)[0][0])
            roll = np.array(roll)  # [rad/s] the truth frame's roll omega_x
            check(np.all(np.abs(roll) > 1e-7), f"{rule}: the truth (J2) frame does not roll; the check is vacuous")
            check(np.allclose(r_truth[0, 0], want[:3], rtol=1e-12, atol=0), f"{rule}: truth r at t = 0")
            for model in models:
                base = f"/trajectories/{rule}/{model}"
                check(text(f[base + "/r_DC_H"].attrs["units"]) == "m", f"{base}/r_DC_H units")
                check(text(f[base + "/v_DC_H"].attrs["units"]) == "m/s", f"{base}/v_DC_H units")
                r_m, v_m = f[base + "/r_DC_H"][()][0], f[base + "/v_DC_H"][()][0]
                times = ["--t_s", ",".join(repr(float(t)) for t in t_s)]
                set_opts = st["models"].get(model, {})
                opt_arg = ["--option", ",".join(f"{k}={str(v).lower()}" for k, v in set_opts.items())] if set_opts else []
                prop = cli_json(relmc, ["propagate", "--model", model, "--rule", rule] + times + opt_arg + common)
                if set_opts:  # the option reached the run: the defaults give another trajectory
                    dflt = cli_json(relmc, ["propagate", "--model", model, "--rule", rule] + times + common)
                    r_d = np.array([s["position_m"] for s in dflt["states"]])
                    check(rel_dev(r_m, r_d) > 1e-6, f"{base}: the option {set_opts} made no difference")
                check([s["t_s"] for s in prop["states"]] == list(t_s), f"{model}: propagate times")
                r_c = np.array([s["position_m"] for s in prop["states"]])
                v_c = np.array([s["velocity_rotating_mps"] for s in prop["states"]])
                worst[f"{rule}/{model} r vs propagate"] = d = rel_dev(r_m, r_c)
                check(d <= 1e-9, f"{base}/r_DC_H vs relmc propagate: rel {d:.2e}")
                worst[f"{rule}/{model} v vs propagate"] = d = rel_dev(v_m, v_c)
                check(d <= 1e-9, f"{base}/v_DC_H vs relmc propagate: rel {d:.2e}")

                # Error metrics from the stored trajectories.
                ds = f[f"/results/{rule}/{model}/samples"]
                df = pd.DataFrame(ds[()])
                documented_columns(ds, "/results/<rule>/<model>/samples")
                ep = np.linalg.norm(r_m - r_truth[0], axis=1)
                # The truth's velocity in the model's declared convention (docs/studies.md "Velocity conventions"):
                # an osculating model's frame does not roll, so the truth's is read without its roll,
                # v + omega_x (0, -z, y); a j2_rolling model's has the J2 roll, the truth's own under J2 alone.
                v_ref = v_truth[0].copy()
                if registry[model]["velocity"] == "osculating":
                    v_ref[:, 1] -= roll * r_truth[0][:, 2]
                    v_ref[:, 2] += roll * r_truth[0][:, 1]
                else:
                    check(registry[model]["velocity"] == "j2_rolling" and st["truth"]["forces"] == ["two_body", "j2"],
                          f"{model}: convention {registry[model]['velocity']} under {st['truth']['forces']}")
                ev = np.linalg.norm(v_m - v_ref, axis=1)
                rec = {"pos_err_max": ep.max(), "pos_err_rms": np.sqrt(np.mean(ep ** 2)), "pos_err_final": ep[-1],
                       "vel_err_max": ev.max(), "vel_err_rms": np.sqrt(np.mean(ev ** 2)), "vel_err_final": ev[-1]}
                for k in list(rec):
                    rec[k.replace("_err_", "_err_norm_")] = rec[k] / sep
                dev = max(abs(df.loc[0, k] - v) / abs(v) for k, v in rec.items())
                worst[f"{rule}/{model} errors"] = dev
                check(dev <= 1e-12, f"{rule}/{model}: error columns vs recomputed from trajectories: rel {dev:.2e}")
                g = f[f"/results/{rule}/{model}/error_vs_time/position_error"]
                for stat in ("mean", "max", "min"):
                    d = rel_dev(g[stat][()], ep)
                    worst[f"{rule}/{model} error_vs_time {stat}"] = d
                    check(d <= 1e-12, f"{rule}/{model}: error_vs_time/{stat} vs |model - truth|: rel {d:.2e}")
                check(np.array_equal(g["count"][()], np.ones(len(t_s), np.uint64)), f"{rule}/{model}: count")
                summ = pd.DataFrame(f[f"/results/{rule}/{model}/summary"][()])
                summ["column"] = summ["column"].str.decode("utf-8")
                row = summ[summ.column == "pos_err_max"].iloc[0]
                check(row["max"] == df.pos_err_max[0] and row["count"] == 1, f"{rule}/{model}: summary pos_err_max")

    kinds = {}
    for k, v in worst.items():  # worst deviation per kind of check, and where
        kind = k.split(" ", 1)[1]
        if kind not in kinds or v > kinds[kind][0]:
            kinds[kind] = (v, k.split(" ", 1)[0])
    for kind, (v, where) in kinds.items():
        print(f"  {kind:<28} worst rel. deviation {v:.2e} ({where})")
    print(f"  {n_units} numeric datasets, all with units")
    for m in failures:
        print("FAIL:", m)
    print(f"check_readback: {path}: {'ok' if not failures else str(len(failures)) + ' failures'}")
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
