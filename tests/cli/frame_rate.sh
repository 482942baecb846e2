#!/usr/bin/env bash
# relmc init / propagate under J2: the LVLH frame's true rate (lvlh.hpp). Checks, with the forces of the command:
#  - init keeps a given rotating velocity and converts it to the inertial difference with the rolling frame: the
#    inertial difference differs from the two-body reading by (0, -omega_x z, omega_x y), one omega_x for both;
#  - the truth's rotating velocity is d/dt of its LVLH positions: a fourth-order central difference of positions
#    printed by propagate --model truth matches it (to 1e-7 m/s; the two-body rate misses by more than 1e-3 m/s);
#  - a J2 rule's inertial difference (Hou eq. 28) does not depend on the frame's rate, and the truth starts from it;
#  - a model starts from the deputy's exact inertial state read with the osculating two-body rate: under J2 its
#    velocity at t = 0 is the two-body reading of the same inertial state.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
chief="a_m=7.0e6,e=0.05,i_deg=51.6,raan_deg=20,argp_deg=30,f_deg=80"
dep="x_m=2000,y_m=-30000,z_m=20000,vx_mps=0.5,vy_mps=-4.4,vz_mps=3"
h=4
for f in two_body two_body,j2; do
    "$relmc" init --rule given --chief "$chief" --deputy "$dep" --forces "$f" --json >"$tmp/init_$f.json" ||
        fail "init --forces $f exited $?"
done
"$relmc" propagate --model truth --rule given --chief "$chief" --deputy "$dep" --forces two_body,j2 --json \
    --t_s "0,$((3000 - 2 * h)),$((3000 - h)),3000,$((3000 + h)),$((3000 + 2 * h))" >"$tmp/truth.json" ||
    fail "propagate truth exited $?"
"$relmc" propagate --model cw --rule given --chief "$chief" --deputy "$dep" --forces two_body,j2 --json --t_s 0 \
    >"$tmp/cw.json" || fail "propagate cw exited $?"
hou="--constants hou2012 --chief a_m=1.3156e7,e=0.5,i_deg=45,raan_deg=0,argp_deg=30,f_deg=30"
hou_dep="x_m=344.2817,y_m=0,z_m=68.8564,vz_mps=0.1070"
for f in two_body two_body,j2; do
    # shellcheck disable=SC2086
    "$relmc" init --rule j2_rule1 $hou --deputy "$hou_dep" --velocity inertial --forces "$f" --json \
        >"$tmp/hou_$f.json" || fail "init j2_rule1 --forces $f exited $?"
done
# shellcheck disable=SC2086
"$relmc" propagate --model truth --rule j2_rule1 $hou --deputy "$hou_dep" --velocity inertial --forces two_body,j2 \
    --t_s 0 --json >"$tmp/hou_truth.json" || fail "propagate truth j2_rule1 exited $?"

"$py" - "$tmp" "$h" <<'PY' || fail "frame-rate checks"
import json, sys
import numpy as np
tmp, h = sys.argv[1], float(sys.argv[2])
load = lambda name: json.load(open(f"{tmp}/{name}.json"))
a, b = load("init_two_body"), load("init_two_body,j2")
rho = np.array(b["position_m"])
v_given = np.array([0.5, -4.4, 3.0])
ok = True
def check(cond, msg):
    global ok
    if not cond:
        print("FAIL:", msg); ok = False
# A given rotating velocity is kept as given, whatever the forces.
check(np.array_equal(b["velocity_rotating_mps"], v_given) and np.array_equal(a["velocity_rotating_mps"], v_given),
      f"init changed the given rotating velocity: {a['velocity_rotating_mps']}, {b['velocity_rotating_mps']}")
# Inertial differences: w_J2 - w_2body = (omega_x, 0, 0) x rho = (0, -omega_x z, omega_x y).
d = np.array(b["velocity_inertial_mps"]) - np.array(a["velocity_inertial_mps"])
wx_y, wx_z = -d[1] / rho[2], d[2] / rho[1]
print(f"init: omega_x from the y and z components: {wx_y:.6e}, {wx_z:.6e} rad/s")
check(abs(d[0]) < 1e-12, f"x inertial velocity moved by {d[0]}")
check(1e-8 < abs(wx_y) < 1e-5 and abs(wx_y - wx_z) < 1e-9 * abs(wx_y), f"roll {wx_y} vs {wx_z}")
# Truth: d/dt of the printed LVLH positions against the printed rotating velocity at t = 3000 s.
s = load("truth")["states"]
r = [np.array(x["position_m"]) for x in s[1:]]
fd = (8 * (r[3] - r[1]) - (r[4] - r[0])) / (12 * h)
v_rot, w = np.array(s[3]["velocity_rotating_mps"]), np.array(s[3]["velocity_inertial_mps"])
e_true = np.abs(fd - v_rot).max()
# The two-body reading of the same inertial state: v = w - (0, 0, omega_z) x rho, omega_z from v_rot and w.
rho3 = np.array(s[3]["position_m"])
omega_z = (w[0] - v_rot[0]) / -rho3[1]
v_2b = w - np.cross([0.0, 0.0, omega_z], rho3)
e_2b = np.abs(fd - v_2b).max()
print(f"truth t = 3000 s: |v - finite difference| {e_true:.2e} m/s (true rate), {e_2b:.2e} m/s (two-body rate)")
# Central difference truncation h^4/30 n^5 |rho| ~ 1e-11 m/s here; the printed 17 digits and the integrator's
# smooth error (rtol 1e-12 of |rho|) differenced over 2h make ~1e-9 m/s; 1e-7 leaves margin.
check(e_true < 1e-7, f"truth rotating velocity vs finite difference: {e_true}")
check(e_2b > 1e-3, f"the two-body rate should miss the finite difference, by {e_2b}")
# The truth starts from init's state in both conventions.
s0 = s[0]
check(np.allclose(s0["velocity_rotating_mps"], v_given, rtol=0, atol=1e-12), f"truth t = 0: {s0}")
check(np.allclose(s0["velocity_inertial_mps"], b["velocity_inertial_mps"], rtol=0, atol=1e-12), f"truth t = 0: {s0}")
# A model starts from the osculating reading of the inertial state: the two-body init's rotating velocity.
c0 = load("cw")["states"][0]
omega0_z = (v_given[0] - a["velocity_inertial_mps"][0]) / rho[1]  # w_x = v_x - omega_z y
v_osc = np.array(b["velocity_inertial_mps"]) - np.cross([0.0, 0.0, omega0_z], rho)
check(np.allclose(c0["velocity_rotating_mps"], v_osc, rtol=0, atol=1e-12),
      f"cw at t = 0: {c0['velocity_rotating_mps']} vs {v_osc}")
check(np.allclose(c0["velocity_inertial_mps"], b["velocity_inertial_mps"], rtol=0, atol=1e-12),
      f"cw at t = 0 inertial: {c0['velocity_inertial_mps']} vs {b['velocity_inertial_mps']}")
# Hou eq. (28): the inertial difference the rule solves does not depend on the frame's rate, and is integrated.
h2, hj = load("hou_two_body"), load("hou_two_body,j2")
check(np.allclose(h2["velocity_inertial_mps"], hj["velocity_inertial_mps"], rtol=0, atol=1e-14),
      f"j2_rule1 inertial velocity: {h2['velocity_inertial_mps']} vs {hj['velocity_inertial_mps']}")
check(abs(hj["velocity_inertial_mps"][0] - 0.9664) < 2e-4 and abs(hj["velocity_inertial_mps"][1] + 0.4864) < 2e-4,
      f"Hou eq. (28): {hj['velocity_inertial_mps']}")
t0 = load("hou_truth")["states"][0]
check(np.allclose(t0["velocity_inertial_mps"], hj["velocity_inertial_mps"], rtol=0, atol=1e-14),
      f"truth starts from {t0['velocity_inertial_mps']}, rule gave {hj['velocity_inertial_mps']}")
check(np.allclose(t0["velocity_rotating_mps"], hj["velocity_rotating_mps"], rtol=0, atol=1e-13),
      f"truth rotating at t = 0 {t0['velocity_rotating_mps']} vs init {hj['velocity_rotating_mps']}")
sys.exit(0 if ok else 1)
PY
echo "frame rate: ok"
