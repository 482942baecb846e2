#!/usr/bin/env bash
# relmc run is deterministic (docs/targets.md section 2: "results never depend on thread count, batch size, or how a run was
# split"; evaluate.hpp: "Thread count, chunk size and how a run is split or resumed then never change a result
# bit"). One study of 600 samples (3 run chunks of 256, the last one short; e-sweep x LHS draws, J2 truth, 4 rules,
# 3 models, 5 trajectories) is run
#   A: --threads 1 (chunks in index order, one propagator),
#   B: --threads 2 (chunks spread over two propagators, completed in either order),
#   C: --threads 3 (every chunk on its own thread, completion order arbitrary),
#   D: --threads 2 with a different heap layout (glibc malloc tunable: every buffer >= 4 KiB mmap'ed), so buffer
#      addresses and alignments differ from run B; the results must not depend on where the data live.
# Every dataset outside /checkpoint (all of /results, /trajectories, /time, /progress, ...) must be byte-identical
# to run A, NaNs included; attributes too except creation_time / completion_time. The comparator is first shown to
# detect a one-ulp change in one element, so the test can fail.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/determinism.toml"

run() { # run NAME THREADS [env assignments...]
  local name="$1" threads="$2"; shift 2
  env "$@" "$relmc" run "$study" --output "$tmp/$name.h5" --threads "$threads" --quiet >"$tmp/$name.out" 2>"$tmp/$name.err" \
    || fail "run $name (--threads $threads $*) exited $?: $(cat "$tmp/$name.err")"
}
run A 1
"$py" - "$tmp/A.h5" <<'PY' || fail "study does not exercise several chunks, trajectories and NaN-free results"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    assert int(f.attrs["chunks_total"]) >= 3, f.attrs["chunks_total"]
    assert int(f.attrs["samples_total"]) % int(f.attrs["chunk_size"]) != 0, "want a short last chunk"
    assert "trajectories" in f and int(f.attrs["n_trajectories"]) > 0
    assert f.attrs["status"] in (b"complete", "complete")
PY

# The comparator can fail: a copy of A with one element of one table moved by one ulp must differ.
cp "$tmp/A.h5" "$tmp/A_ulp.h5"
"$py" - "$tmp/A_ulp.h5" <<'PY' || fail "could not perturb the copy"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    rule = f.attrs["rules"][0]  # str: variable-length UTF-8
    ds = f[f"/results/{rule}/truth/samples"]
    row = ds[300]
    row["along_track_rate"] = np.nextafter(row["along_track_rate"], np.inf)
    ds[300] = row
PY
if "$py" "$src/tests/py/compare_results.py" "$tmp/A.h5" "$tmp/A_ulp.h5" >"$tmp/ulp.log"; then
  cat "$tmp/ulp.log"; fail "compare_results.py did not detect a one-ulp change"
fi
echo "ok   comparator detects a one-ulp change: $(grep DIFF "$tmp/ulp.log" | head -1)"

run B 2
run C 3
run D 2 GLIBC_TUNABLES=glibc.malloc.mmap_threshold=4096
status=0
for r in B C D; do
  if "$py" "$src/tests/py/compare_results.py" "$tmp/A.h5" "$tmp/$r.h5" >"$tmp/cmp_$r.log"; then
    echo "ok   run $r identical to run A: $(tail -1 "$tmp/cmp_$r.log")"
  else
    head -20 "$tmp/cmp_$r.log"; echo "FAIL: run $r differs from run A (see above)"; status=1
  fi
done
[ "$status" -eq 0 ] && echo "determinism: ok"
exit $status
