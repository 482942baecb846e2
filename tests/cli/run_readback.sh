#!/usr/bin/env bash
# relmc run, then read the result back with h5py and pandas: provenance attributes, the stored study text, units,
# pandas tables, and values against the kernels (trajectories vs `relmc propagate`, initial states vs `relmc init`,
# error columns vs errors recomputed from the stored trajectories). See tests/py/check_readback.py.
# Also runs the generic schema check tests/py/check_result_file.py on the same file, the summaries-vs-rows check
# tests/py/check_summaries.py (with a one-ulp mutation it must refuse), and `relmc info` on it.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/readback.toml"
"$relmc" run "$study" --output "$tmp/r.h5" --quiet >"$tmp/run.out" 2>"$tmp/run.err" || fail "run exited $?: $(cat "$tmp/run.err")"
grep -q "wrote $tmp/r.h5" "$tmp/run.out" || fail "run did not report the file it wrote: $(tail -2 "$tmp/run.out")"
"$py" "$src/tests/py/check_readback.py" "$relmc" "$study" "$tmp/r.h5" || fail "read-back checks"
"$py" "$src/tests/py/check_result_file.py" "$tmp/r.h5" || fail "schema check"
# The summaries, written from the workers' statistics (never re-read), equal the stored rows' statistics; and the
# check refuses a file whose summary mean is one ulp off.
"$py" "$src/tests/py/check_summaries.py" "$tmp/r.h5" || fail "summaries vs rows"
cp "$tmp/r.h5" "$tmp/mutated.h5"
"$py" - "$tmp/mutated.h5" <<'PY' || fail "could not mutate the copy"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    rule, model = f.attrs["rules"][0], f.attrs["models"][0]
    d = f[f"/results/{rule}/{model}/summary"]
    t = d[()]
    t["mean"][0] = np.nextafter(t["mean"][0], np.inf)
    d[...] = t
PY
if "$py" "$src/tests/py/check_summaries.py" "$tmp/mutated.h5" >"$tmp/mutated.out"; then
    fail "check_summaries accepted a summary mean one ulp off"
fi
info=$("$relmc" info "$tmp/r.h5") || fail "relmc info exited $?"
grep -q "status: *complete" <<<"$info" || fail "relmc info does not say complete: $info"
grep -q "e2e_readback" <<<"$info" || fail "relmc info does not name the study: $info"
echo "readback: ok"
