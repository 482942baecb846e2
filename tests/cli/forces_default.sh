#!/usr/bin/env bash
# One default for the truth's forces (force_registry.hpp default_force_names, docs/studies.md [truth]): a study
# without [truth] forces and relmc propagate --model truth without --forces integrate the same case under the same
# forces. The case: an eccentric LEO chief (e = 0.05, i = 51.6 deg), a deputy ~230 m away, one explicit output time
# 3000 s after epoch. Under two-body + J2 the deputy at 3000 s differs from two-body alone by 8.6e-3 of the
# separation (measured with the build whose study default was two-body + J2 and propagate's two-body: this test
# failed there), against a truth accuracy of 1e-9 of the separation each: the two positions must agree to 1e-6 of
# the separation, so a default that differs on one side fails by 4 decades.
# The same comparison with --forces two_body,j2 on the command line must then disagree (the test can fail).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
chief="a_m=7000000,e=0.05,i_deg=51.6,raan_deg=30,argp_deg=40,f_deg=50"
deputy="x_m=100,y_m=200,z_m=50,vx_mps=0.01,vy_mps=-0.2,vz_mps=0.05"
cat >"$tmp/s.toml" <<'TOML'
[study]
name = "forces_default"
seed = 1
[chief]
a_m = 7000000.0
e = 0.05
i_deg = 51.6
raan_deg = 30.0
argp_deg = 40.0
f_deg = 50.0
[deputy]
x_m = 100.0
y_m = 200.0
z_m = 50.0
vx_mps = 0.01
vy_mps = -0.2
vz_mps = 0.05
[initializations]
rules = ["given"]
[models]
list = ["cw"]
[time]
t_s = [0.0, 3000.0]
[output]
path = "s.h5"
trajectories = 1
TOML
"$relmc" run "$tmp/s.toml" --output "$tmp/s.h5" --quiet >"$tmp/run.out" 2>&1 || fail "run exited $?: $(tail -3 "$tmp/run.out")"
"$relmc" propagate --model truth --chief "$chief" --deputy "$deputy" --t_s 0,3000 --json >"$tmp/default.json" ||
    fail "propagate exited $?"
"$relmc" propagate --model truth --chief "$chief" --deputy "$deputy" --t_s 0,3000 --forces two_body,j2 --json \
    >"$tmp/j2.json" || fail "propagate --forces two_body,j2 exited $?"
"$py" - "$tmp/s.h5" "$tmp/default.json" "$tmp/j2.json" <<'PY' || fail "the study's and propagate's default truths differ"
import json, sys
import h5py, numpy as np

with h5py.File(sys.argv[1], "r") as f:
    forces = [x.decode() if isinstance(x, bytes) else x for x in f["/truth"].attrs["forces"]]
    r_study = f["/trajectories/given/truth/r_DC_H"][0, -1, :]
r_default = np.array(json.load(open(sys.argv[2]))["states"][-1]["position_m"])
r_j2 = np.array(json.load(open(sys.argv[3]))["states"][-1]["position_m"])
sep = np.linalg.norm(r_study)
same = np.linalg.norm(r_default - r_study) / sep
other = np.linalg.norm(r_j2 - r_study) / sep
print(f"study forces {forces}; |propagate - study| / separation = {same:.2e}; with --forces two_body,j2 {other:.2e}")
assert same < 1e-6, same
assert other > 1e-4, other  # the comparison resolves the forces
PY
echo "forces default: ok"
