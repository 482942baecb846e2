#!/usr/bin/env bash
# A study with every force of the truth (tests/data/studies/valid/all_forces.toml: 20 x 20 field, drag with drawn
# deputy C_D A / m, srp, Sun and Moon), then its result file read with h5py and checked from outside relmc:
#  - /truth records each enabled force with its parameters; the coefficient file's SHA-256 there equals hashlib's of
#    the shipped file, and its degree and order are the study's;
#  - /truth's epoch is the study's, normalized;
#  - the per-sample coefficients in /samples are the drawn ones (deputy C_D A / m inside its uniform range; the
#    chief's the fixed value), so differential drag is a Monte Carlo dimension of the file;
#  - every declared option of every enabled force is in its record with the value it ran with (a second study
#    covers zonal, exponential drag and the circular Moon);
#  - relmc info prints the records;
#  - relmc propagate --model truth with the same forces on the command line gives finite states, and refuses drag
#    without its epoch-free density model and no epoch.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/valid/all_forces.toml"
"$relmc" run "$study" --output "$tmp/f.h5" --quiet >"$tmp/run.out" 2>"$tmp/run.err" || fail "run exited $?: $(cat "$tmp/run.err")"
"$py" - "$tmp/f.h5" "$src/data/gravity/GGM03S.txt" <<'PY' || fail "the /truth record or the sample coefficients"
import hashlib, sys
import h5py, numpy as np

path, field_file = sys.argv[1], sys.argv[2]
with h5py.File(path, "r") as f:
    t = f["/truth"]
    forces = [x.decode() if isinstance(x, bytes) else x for x in t.attrs["forces"]]
    assert forces == ["two_body", "gravity_field", "drag", "srp", "sun", "moon"], forces
    epoch = t.attrs["epoch"]
    epoch = epoch.decode() if isinstance(epoch, bytes) else epoch
    assert epoch == "2026-03-20T12:00:00.000Z", epoch

    def record(name):
        g = t[name]
        names = [x.decode() if isinstance(x, bytes) else x for x in g.attrs["parameter_names"]]
        values = [x.decode() if isinstance(x, bytes) else x for x in g.attrs["parameter_values"]]
        assert len(names) == len(values) and names, (name, names, values)
        return dict(zip(names, values))

    field = record("gravity_field")
    want = hashlib.sha256(open(field_file, "rb").read()).hexdigest()
    assert field["sha256"] == want, (field["sha256"], want)
    assert field["degree"] == "20" and field["order"] == "20" and field["model"] == "GGM03S", field
    drag = record("drag")
    assert drag["density"] == "harris_priester", drag
    assert record("srp")["shadow"] == "conical"
    for body in ("sun", "moon"):
        assert float(record(body)["mu_m3ps2"]) > 1e12
    s = f["/samples"][()]
    cd_c, cd_d = s["cd_area_over_mass_chief"], s["cd_area_over_mass_deputy"]
    assert np.all(cd_c == 0.022), cd_c
    assert np.all((cd_d >= 0.0198) & (cd_d <= 0.0242)) and np.ptp(cd_d) > 0.001, cd_d
    assert np.all(s["cr_area_over_mass_chief"] == 0.02) and np.all(s["cr_area_over_mass_deputy"] == 0.02)
print("truth record: ok")
PY
# Every parameter of every force in /truth (the record and the force registry's declaration, `relmc models --json`,
# cannot drift apart): a second study with the other forces (zonal, exponential drag with a given scale height, the
# circular Moon turned 5 deg), then for both files each declared option of each enabled force is in its record
# with the value the study gave, else its default; the circular Moon's orbit is the study's (degrees to radians).
sed -e 's/^forces = .*/forces = ["two_body", "zonal", "drag", "moon_circular"]\nmoon_inclination_deg = 5.0/' \
    -e '/^epoch = /d' -e 's/^\[truth.gravity_field\]/[truth.zonal]/' -e 's/^degree = 20/degree = 4/' \
    -e 's/^density = "harris_priester"/density = "exponential"\nscale_height_m = 60000.0/' "$study" >"$tmp/other.toml"
"$relmc" run "$tmp/other.toml" --output "$tmp/o.h5" --quiet >"$tmp/run.out" 2>"$tmp/run.err" ||
    fail "run of the second study exited $?: $(cat "$tmp/run.err")"
"$relmc" models --json >"$tmp/models.json" || fail "relmc models --json exited $?"
"$py" - "$tmp/models.json" "$study" "$tmp/f.h5" "$tmp/other.toml" "$tmp/o.h5" <<'PY' || fail "a force parameter missing from /truth"
import json, math, sys, tomllib
import h5py

declared = {f["name"]: f["options"] for f in json.load(open(sys.argv[1]))["forces"]}
text = lambda x: x.decode() if isinstance(x, bytes) else x
checked = 0
for study, path in zip(sys.argv[2::2], sys.argv[3::2]):
    truth = tomllib.load(open(study, "rb"))["truth"]
    with h5py.File(path, "r") as f:
        t = f["/truth"]
        for force in map(text, t.attrs["forces"]):
            g = t[force]
            rec = dict(zip(map(text, g.attrs["parameter_names"]), map(text, g.attrs["parameter_values"])))
            given = truth.get(force, {})
            opts = {o["name"]: o for o in declared[force]}
            for name, o in opts.items():
                assert name in rec, f"{path}: /truth/{force} lacks {name} (has {sorted(rec)})"
                want = given.get(name, o["default"])
                if want in opts:  # a default naming another option (gravity_field order = degree)
                    want = given.get(want, opts[want]["default"])
                if o["domain"].startswith("one of") or o["unit"] == "":
                    assert rec[name] == str(want), (force, name, rec[name], want)
                else:
                    assert float(rec[name]) == float(want), (force, name, rec[name], want)
                checked += 1
            if force == "moon_circular":
                assert float(rec["inclination_rad"]) == truth["moon_inclination_deg"] * math.pi / 180, rec
                assert float(rec["phase_rad"]) == 0.0 and float(rec["mu_m3ps2"]) > 0, rec
                checked += 1
# gravity_field 3, drag 6 (twice), srp 2, zonal 2, the circular Moon's orbit 1
assert checked == 3 + 6 + 2 + 2 + 6 + 1, checked
print(f"truth parameters: {checked} declared options and orbits recorded as run")
PY
info=$("$relmc" info "$tmp/f.h5") || fail "relmc info exited $?"
grep -q "gravity_field: file = GGM03S" <<<"$info" || fail "relmc info does not print the field's record: $info"
grep -q "epoch 2026-03-20T12:00:00.000Z" <<<"$info" || fail "relmc info does not print the epoch: $info"
case_args=(--chief a_m=6878137,e=0.001,i_deg=51.6 --deputy x_m=0,y_m=1000,z_m=0,vx_mps=0,vy_mps=0,vz_mps=0
           --t_s 0,6000 --cd_area_over_mass 0.022,0.0242 --cr_area_over_mass 0.02,0.02 --json)
out=$("$relmc" propagate --model truth --forces two_body,gravity_field,drag,srp,sun,moon \
      --epoch 2026-03-20T12:00:00Z "${case_args[@]}") || fail "propagate with every force exited $?"
"$py" -c 'import json, sys, math; s = json.loads(sys.argv[1])["states"]; assert all(math.isfinite(v) for st in s for v in st["position_m"]), s' "$out" \
    || fail "propagate gave non-finite states: $out"
if err=$("$relmc" propagate --model truth --forces two_body,drag "${case_args[@]}" 2>&1); then
    fail "propagate accepted Harris-Priester drag without an epoch: $err"
fi
grep -q "need.*epoch" <<<"$err" || fail "the refusal does not say the epoch is missing: $err"
"$relmc" propagate --model truth --forces two_body,drag --force-option drag.density=exponential "${case_args[@]}" \
    >/dev/null || fail "exponential drag needs no epoch but was refused"
echo "truth forces: ok"
