#!/usr/bin/env bash
# relmc run, then read the result back with h5py and pandas: provenance attributes, the stored study text, units,
# pandas tables, and values against the kernels (trajectories vs `relmc propagate`, initial states vs `relmc init`,
# error columns vs errors recomputed from the stored trajectories). See tests/py/check_readback.py.
# Also runs the generic schema check tests/py/check_result_file.py on the same file, and `relmc info` on it.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/readback.toml"
"$relmc" run "$study" --output "$tmp/r.h5" --quiet >"$tmp/run.out" 2>"$tmp/run.err" || fail "run exited $?: $(cat "$tmp/run.err")"
grep -q "wrote $tmp/r.h5" "$tmp/run.out" || fail "run did not report the file it wrote: $(tail -2 "$tmp/run.out")"
"$py" "$src/tests/py/check_readback.py" "$relmc" "$study" "$tmp/r.h5" || fail "read-back checks"
"$py" "$src/tests/py/check_result_file.py" "$tmp/r.h5" || fail "schema check"
info=$("$relmc" info "$tmp/r.h5") || fail "relmc info exited $?"
grep -q "status: *complete" <<<"$info" || fail "relmc info does not say complete: $info"
grep -q "e2e_readback" <<<"$info" || fail "relmc info does not name the study: $info"
echo "readback: ok"
