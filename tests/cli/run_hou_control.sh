#!/usr/bin/env bash
# Hou et al. 2012 sec. 4 loose control through relmc run, on a shortened copy of studies/hou2012_control.toml
# (same chief, constants, rule and J2 truth; 100 revolutions with a maneuver every 25; two deputy positions).
# Checks the HDF5 control tables with h5py: 4 maneuver slots per sample, all applied, at the chief's f = 30 deg
# passage after each 25 revolutions, |dv| the norm of its components, dv_total their sum and the summary line; the
# same study with apply = false records the same first maneuver and applies nothing; --threads does not change a bit;
# the two tables have the columns, types and units of docs/hdf5-schema.md ("/control/<rule>/samples columns").
# (That the drift falls after each maneuver is checked on the paper's case in tests/engine/truth/test_hou_control.cpp: on these
# short 25-revolution segments at rtol 1e-11 the estimates are at their noise floor and it need not.)
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
for s in "$src"/studies/hou2012_control*.toml; do
    "$relmc" validate "$s" >/dev/null || fail "$s does not validate"
done
write_study() { # name apply
    cat > "$tmp/$1.toml" <<TOML
[study]
name = "$1"
seed = 6
samples = 2

[constants]
preset = "hou2012"

[chief]
a_m = 1.3156e7
e = 0.5
i_deg = 88.0
raan_deg = 0.0
argp_deg = 30.0
f_deg = 30.0

[deputy]
velocity = "inertial"
x_m = {dist = "uniform", min = 5000.0, max = 8000.0}
y_m = 6378.1363
z_m = 6378.1363

[initializations]
rules = ["j2_rule2_nl"]

[models]
list = ["cw"]

[truth]
forces = ["two_body", "j2"]
rtol = 1e-11
atol_m = 1e-6

[time]
orbits = 100
points_per_orbit = 4

[control]
every_revs = 25
points_per_orbit = 16
apply = $2

[output]
trajectories = 1
TOML
}
write_study ctl true
write_study free false
"$relmc" run "$tmp/ctl.toml" --output "$tmp/ctl.h5" --quiet --threads 2 >"$tmp/ctl.out" 2>"$tmp/ctl.err" \
    || fail "run exited $?: $(cat "$tmp/ctl.err")"
"$relmc" run "$tmp/ctl.toml" --output "$tmp/ctl1.h5" --quiet --threads 1 >/dev/null 2>"$tmp/ctl1.err" \
    || fail "run --threads 1 exited $?: $(cat "$tmp/ctl1.err")"
"$relmc" run "$tmp/free.toml" --output "$tmp/free.h5" --quiet >"$tmp/free.out" 2>"$tmp/free.err" \
    || fail "free run exited $?: $(cat "$tmp/free.err")"
grep -q "Hou sec. 4 loose control: one maneuver every 25 revolutions" "$tmp/ctl.out" || fail "no control summary"
"$py" - "$tmp" "$src/tests/py" <<'PY' || fail "control tables"
import math, sys
import h5py, numpy as np
tmp = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from schema_columns import column_tables
def tables(name):
    f = h5py.File(f"{tmp}/{name}.h5", "r")
    g = f["control/j2_rule2_nl"]
    return f, g["samples"][:], g["maneuvers"][:]
f, s, m = tables("ctl")
J = int(f["control"].attrs["maneuver_slots"])
assert J == 4, J
assert len(s) == 2 and len(m) == 2 * J, (len(s), len(m))
assert f.attrs["status"] == b"complete" or f.attrs["status"] == "complete"
for i in range(2):
    assert s["status"][i] == 0 and s["maneuvers"][i] == J, s[i]
    rows = m[i * J:(i + 1) * J]
    assert (rows["sample_index"] == i).all() and (rows["maneuver"] == np.arange(J)).all()
    assert (rows["status"] == 0).all(), rows["status"]
    for j, r in enumerate(rows):
        # control point: first f = 30 deg passage after (j + 1) * 25 revolutions, within one revolution
        assert 25 * (j + 1) < r["revolution"] < 25 * (j + 1) + 1, (j, r["revolution"])
        assert abs(r["chief_f"] - math.radians(30.0)) < 1e-9, r["chief_f"]
        dv = math.sqrt(r["dv_x"] ** 2 + r["dv_y"] ** 2 + r["dv_z"] ** 2)
        assert r["dv"] > 0 and abs(r["dv"] - dv) <= 1e-15 + 1e-12 * dv, (r["dv"], dv)
        assert 1e4 < r["condition"] < 1e6, r["condition"]  # ~7.2e4 at f = 30 deg (hou_loose_control.hpp)
        assert r["revolutions"] == (24 if j == 0 else 23), r["revolutions"]
    total = rows["dv"].sum()
    assert abs(s["dv_total"][i] - total) <= 1e-12 * total, (s["dv_total"][i], total)
    assert 1e-4 < total < 1.0, total
ra = f["control/j2_rule2_nl/revolution_averages"]
assert ra.shape == (1, 100, 3) and np.isfinite(ra[:]).all(), ra.shape
assert f["control/j2_rule2_nl/revolution_averages"].attrs["units"] in (b"rad", "rad")
# the summary line prints the mean of dv_total over the samples
out = open(f"{tmp}/ctl.out").read().splitlines()
line = [l for l in out if l.strip().startswith("j2_rule2_nl") and len(l.split()) == 6][-1]
assert abs(float(line.split()[2]) - s["dv_total"].mean()) <= 5e-4 * s["dv_total"].mean(), line
# same bits with one thread
f1, s1, m1 = tables("ctl1")
assert s1.tobytes() == s.tobytes() and m1.tobytes() == m.tobytes(), "--threads changed the control tables"
# without control: same first maneuver computed, nothing applied
g, sf, mf = tables("free")
assert (sf["dv_total"] == 0).all() and (sf["maneuvers"] == 0).all()
assert (mf["status"] == 2).all(), mf["status"]
for i in range(2):
    assert mf[i * J]["dv"] == m[i * J]["dv"], (mf[i * J]["dv"], m[i * J]["dv"])
    # before the first maneuver both runs are the same integration
    for c in ("d_raan_rate", "d_arglat_rate", "d_mean_anomaly_rate", "dv_x", "dv_y", "dv_z"):
        assert mf[i * J][c] == m[i * J][c], c
    assert np.isfinite(mf["dv"]).all()
# the tables have exactly the columns, types and units of docs/hdf5-schema.md's tables (schema_columns.py)
doc = column_tables()
for table in ("samples", "maneuvers"):
    ds = f[f"control/j2_rule2_nl/{table}"]
    want = doc[f"/control/<rule>/{table}"]
    assert list(ds.dtype.names) == [n for n, _, _ in want], (table, ds.dtype.names, want)
    units = [u.decode() if isinstance(u, bytes) else str(u) for u in ds.attrs["units"]]
    got = [(n, str(ds.dtype[n]), u) for n, u in zip(ds.dtype.names, units)]
    assert got == want, (table, [(g, w) for g, w in zip(got, want) if g != w])
print("control tables ok:", s["dv_total"])
PY
echo "ok"
