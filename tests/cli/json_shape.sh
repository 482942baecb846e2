#!/usr/bin/env bash
# relmc init/propagate --json: the documented keys and shapes (issue: "exactly this shape, because scripts will
# call it"), and Hou's published eq. (28) velocities through the command line.
set -euo pipefail
relmc="$1"
chief="a_m=1.3156e7,e=0.5,i_deg=45,raan_deg=0,argp_deg=30,f_deg=30"
out=$("$relmc" init --rule j2_rule1 --constants hou2012 --chief "$chief" \
      --deputy x_m=344.2817,y_m=0,z_m=68.8564,vz_mps=0.1070 --velocity inertial --json)
/usr/bin/python3 - "$out" <<'PY'
import json, sys
d = json.loads(sys.argv[1])
assert set(d) == {"rule", "position_m", "velocity_rotating_mps", "velocity_inertial_mps"}, d
assert d["rule"] == "j2_rule1"
for k in ("position_m", "velocity_rotating_mps", "velocity_inertial_mps"):
    assert len(d[k]) == 3 and all(isinstance(x, float) for x in d[k]), k
# Hou et al. 2012 sec. 3: eq. (28) gives 0.9664, -0.4864 m/s (inertial difference), printed to 4 decimals.
vx, vy, vz = d["velocity_inertial_mps"]
assert abs(vx - 0.9664) < 2e-4 and abs(vy + 0.4864) < 2e-4 and abs(vz - 0.1070) < 1e-12, d
assert d["position_m"] == [344.2817, 0.0, 68.8564], d
PY
out=$("$relmc" propagate --model cw --chief a_m=7e6,e=0 \
      --deputy x_m=100,y_m=0,z_m=50,vx_mps=0,vy_mps=-0.2,vz_mps=0.1 --t_s 0,3000,6000 --json)
/usr/bin/python3 - "$out" <<'PY'
import json, sys
d = json.loads(sys.argv[1])
assert set(d) == {"model", "states"} and d["model"] == "cw", d
assert [s["t_s"] for s in d["states"]] == [0.0, 3000.0, 6000.0]
for s in d["states"]:
    assert set(s) == {"t_s", "position_m", "velocity_rotating_mps", "velocity_inertial_mps"}, s
    assert all(len(s[k]) == 3 for k in ("position_m", "velocity_rotating_mps", "velocity_inertial_mps"))
# At t = 0 the prediction is the initial state (to round-off of the state transition matrix at t = 0).
s0 = d["states"][0]
for got, want in zip(s0["position_m"] + s0["velocity_rotating_mps"], [100.0, 0.0, 50.0, 0.0, -0.2, 0.1]):
    assert abs(got - want) < 1e-12, s0
PY
# A model with options adds "options" with the values it ran with (--option, else the defaults).
for opt in "" "--option mean_map=false"; do
    out=$("$relmc" propagate --model koenig_j2 --chief a_m=7e6,e=0.01,i_deg=50 \
          --deputy x_m=100,y_m=0,z_m=50,vx_mps=0,vy_mps=-0.2,vz_mps=0.1 --t_s 0,3000 $opt --json)
    /usr/bin/python3 - "$out" "$opt" <<'PY'
import json, sys
d = json.loads(sys.argv[1])
assert set(d) == {"model", "options", "states"} and d["model"] == "koenig_j2", d
assert d["options"] == {"mean_map": 0.0 if sys.argv[2] else 1.0}, d["options"]
PY
done
echo "json shape: ok"
