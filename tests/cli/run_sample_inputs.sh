#!/usr/bin/env bash
# A result file is analysable alone (tests/py/check_sample_inputs.py, tests/py/check_valid_statistics.py,
# tests/py/check_recipes.py): samples re-integrated with SciPy from their recorded inputs match the stored truth,
# errors bin by the chief eccentricity from /samples, error_vs_time equals a recomputation from the stored
# trajectories of the valid samples in a study with impacting and escaping deputies, and the schema document's
# recipes run. Also checks `relmc info` (one screen, --datasets) on the same files.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
# The default study's own file: one sample per rule re-integrated, errors against e (its trajectories are all at
# e = 0; inputs.toml covers e = 0.1).
"$relmc" run "$src/studies/default.toml" --output "$tmp/default.h5" --quiet >"$tmp/default.out" 2>&1 ||
    fail "run default exited $?: $(tail -3 "$tmp/default.out")"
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
