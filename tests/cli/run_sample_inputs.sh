#!/usr/bin/env bash
# A result file is analysable alone (tests/py/check_sample_inputs.py, tests/py/check_valid_statistics.py,
# tests/py/check_recipes.py): samples re-integrated with SciPy from their recorded inputs match the stored truth,
# errors bin by the chief eccentricity from /samples, error_vs_time equals a recomputation from the stored
# trajectories of the valid samples in a study with impacting and escaping deputies, and the schema document's
# recipes run. Also checks `relmc info` (one screen, --datasets) on the same files.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
# The default study's own file: one sample per rule re-integrated, errors against e (its trajectories are the first
# 16 draws of a chief case valid under every rule: none at e = 0, where the J2 rules are invalid; inputs.toml keeps
# both chief cases).
"$relmc" run "$src/studies/default.toml" --output "$tmp/default.h5" --quiet >"$tmp/default.out" 2>&1 ||
    fail "run default exited $?: $(tail -3 "$tmp/default.out")"
# Its stored trajectories are all at e = 0.1 and finite for every rule and model, the J2 rules' included (they were
# all NaN when the first 16 samples, all at e = 0, were kept), and the file says e = 0 fell short.
"$py" - "$tmp/default.h5" <<'PY' || fail "default study: stored trajectories at e = 0.1 not all finite"
import sys
import h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    kept = f["/trajectories/sample_index"][()]
    e = f["/samples"]["e"][kept]
    assert len(kept) == 16 and (e == 0.1).all(), (kept, e)
    assert f.attrs["trajectories_per_sweep_point"] == 16 and f.attrs["trajectories_of"] == "valid"
    assert f.attrs["trajectory_sweep_points_short"] == 1
    n = 0
    for rule in f.attrs["rules"]:
        assert (f[f"/results/{rule}/truth/samples"]["status"][kept] == 0).all(), rule
        for src in ["truth", *f.attrs["models"]]:
            r = f[f"/trajectories/{rule}/{src}/r_DC_H"][()]
            assert np.isfinite(r).all(), (rule, src)
            n += r.size
    print(f"default study: {len(kept)} trajectories at e = 0.1, {n} stored positions, all finite")
PY
"$py" "$src/tests/py/check_sample_inputs.py" "$tmp/default.h5" --samples 1 --plot "$tmp/default_ecc.png" ||
    fail "sample inputs (default study)"
for name in inputs invalid_samples; do
    "$relmc" run "$src/tests/data/studies/e2e/$name.toml" --output "$tmp/$name.h5" --quiet >"$tmp/$name.out" \
        2>"$tmp/$name.err" || fail "run $name exited $?: $(cat "$tmp/$name.err")"
done
"$py" "$src/tests/py/check_sample_inputs.py" "$tmp/inputs.h5" --plot "$tmp/ecc.png" || fail "sample inputs"
[ -s "$tmp/ecc.png" ] || fail "no eccentricity plot written"
"$py" "$src/tests/py/check_valid_statistics.py" "$tmp/invalid_samples.h5" || fail "valid statistics"
"$py" "$src/tests/py/check_recipes.py" "$src/docs/hdf5-schema.md" "$tmp/inputs.h5" || fail "schema recipes"
"$py" "$src/tests/py/check_result_file.py" "$tmp/invalid_samples.h5" || fail "schema check"
# PyTables / pandas.read_hdf, where installed (python3-tables is not a dependency): no crash, documented reach.
if "$py" -c "import tables" 2>/dev/null; then
    "$py" "$src/tests/py/check_pytables.py" "$tmp/inputs.h5" || fail "PyTables read-back"
fi
# The printed drift table names rates with their units.
grep -q "max sep \[m/rev\]" "$tmp/inputs.out" || fail "drift table: no 'max sep [m/rev]' column"
info=$("$relmc" info "$tmp/invalid_samples.h5") || fail "relmc info exited $?"
lines=$(wc -l <<<"$info")
[ "$lines" -le 30 ] || fail "relmc info prints $lines lines (one screen: <= 30)"
grep -Eq "impact [1-9]" <<<"$info" && grep -Eq "unbound [1-9]" <<<"$info" || fail "relmc info: status counts missing: $info"
full=$("$relmc" info --datasets "$tmp/invalid_samples.h5") || fail "relmc info --datasets exited $?"
grep -q "^/results/given/cw/error_vs_time/position_error/p90 " <<<"$full" || fail "--datasets lacks p90: $full"
echo "sample inputs: ok"
