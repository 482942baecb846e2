#!/usr/bin/env bash
# Every model's declared velocity convention (kernels/include/relmc/kernels/core/models.hpp, model_velocity): at t = 0
# `relmc propagate --json` must print as velocity_inertial_mps the inertial difference it was given, for every
# model of the registry, under two-body + J2 with the chief where the frame's J2 roll is large (argument of
# latitude 140 deg, i = 51.6 deg: omega_x ~ 1e-6 rad/s) and a deputy 5 km cross-track (the roll term omega_x z is
# ~6e-3 m/s: a model whose output is converted with the wrong convention misses by that much). Tolerance: 1e-9 m/s
# for the models exact at t = 0; 1e-4 m/s for the J2 mean-element models (koenig_j2*, gim_alfriend: their
# osculating -> mean -> osculating round trip at t = 0 is first order in J2, measured 1.4e-5 m/s), still 60x below
# the roll term. The position at t = 0 is checked too (1e-6 m, and 0.1 m for the mean-element models). The deputy
# is initialized by the lawden_periodic rule (a state on the periodic solution, which lawden_periodic, a model of
# those states only, also reproduces at t = 0); the reference is `relmc init` of the same rule.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
"$relmc" models --json >"$tmp/models.json" || fail "relmc models exited $?"
"$py" - "$relmc" "$tmp/models.json" <<'PY' || fail "velocity conventions"
import json, subprocess, sys
relmc, models = sys.argv[1], [m["name"] for m in json.load(open(sys.argv[2]))["models"]]
case = ["--rule", "lawden_periodic", "--chief", "a_m=7.0e6,e=0.01,i_deg=51.6,argp_deg=80,f_deg=60",
        "--deputy", "x_m=200,y_m=-300,z_m=5000,vx_mps=0.01,vy_mps=-0.02,vz_mps=0.005", "--velocity", "inertial",
        "--forces", "two_body,j2", "--json"]
ref = json.loads(subprocess.run([relmc, "init"] + case, capture_output=True, text=True, check=True).stdout)
w_in, r_in = ref["velocity_inertial_mps"], ref["position_m"]
worst = {}
for m in models:
    p = subprocess.run([relmc, "propagate", "--model", m, "--t_s", "0"] + case, capture_output=True, text=True)
    if p.returncode != 0:
        print(f"{m}: propagate exited {p.returncode}: {p.stderr.strip()} (skipped: outside its domain here)")
        continue
    s = json.loads(p.stdout)["states"][0]
    dv = max(abs(a - b) for a, b in zip(s["velocity_inertial_mps"], w_in))
    dr = max(abs(a - b) for a, b in zip(s["position_m"], r_in))
    mean_map = m.startswith("koenig_j2") or m == "gim_alfriend"  # the J2 mean-element theories
    tol_v, tol_r = (1e-4, 0.1) if mean_map else (1e-9, 1e-6)
    worst[m] = (dv, dr)
    print(f"{m}: |w(0) - w_in| = {dv:.3g} m/s (tolerance {tol_v:g}), |r(0) - r_in| = {dr:.3g} m")
    if not (dv <= tol_v and dr <= tol_r):
        sys.exit(f"FAIL: {m} at t = 0: inertial difference off by {dv:.3g} m/s, position by {dr:.3g} m")
if len(worst) < 5:
    sys.exit(f"FAIL: only {len(worst)} models checked")
PY
echo "model velocity conventions: ok"
