#!/usr/bin/env bash
# mpirun -np N relmc run gives the bits of one process (docs/cluster.md "MPI runs"; engine/mpi/include/relmc/mpi/mpi_runner.hpp): the study of
# tests/data/studies/e2e/mpi.toml (12 chunks, e sweep, J2 + Moon truth, trajectories) is run
#   ref: one process (no mpirun), --threads 1;
#   np2: mpirun -np 2 --threads 1 (rank 0 writes and computes, rank 1 computes);
#   np4: mpirun -np 4 --threads 1, oversubscribed (4 ranks on 2 cores: chunks arrive in another order);
#   np2t2: mpirun -np 2 --threads 2 (ranks x threads);
#   np1: mpirun -np 1 (MPI initialized, one rank: the one-process path).
# Every dataset, attribute (except the wall-clock stamps) and the checkpoint state must equal the reference
# (tests/py/compare_results.py). The comparator is first shown to catch a one-word change of the checkpoint, and the
# MPI runs must really have spread chunks (the writer's line counts chunks from other ranks).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" "$@"
reference

cp "$tmp/ref.h5" "$tmp/ref_word.h5"
"$py" - "$tmp/ref_word.h5" <<'PY' || fail "could not perturb the copy"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    for name in ("state_0", "state_1"):
        ds = f["checkpoint"][name]
        if ds.shape[0] > 0:
            w = ds[()]
            w[-2] ^= np.uint64(1)  # one bit of the last accumulator word (the checksum is the last word)
            ds[...] = w
PY
if "$py" "$compare" "$tmp/ref.h5" "$tmp/ref_word.h5" >"$tmp/word.log"; then
  cat "$tmp/word.log"; fail "compare_results.py did not detect a one-bit change of the checkpoint"
fi
echo "ok   comparator detects a one-bit change of the checkpoint: $(grep DIFF "$tmp/word.log" | head -1)"

run_mpi() { # NAME NP THREADS
  mpi "$2" run "$study" --output "$tmp/$1.h5" --threads "$3" >"$tmp/$1.out" 2>"$tmp/$1.err" \
    || fail "$1: mpirun -np $2 exited $?: $(tail -5 "$tmp/$1.err")"
}
for spec in "np2 2 1" "np4 4 1" "np2t2 2 2"; do
  set -- $spec
  run_mpi "$1" "$2" "$3"
  line=$(grep "relmc: MPI: $2 ranks" "$tmp/$1.err") || fail "$1: no writer line on stderr: $(tail -3 "$tmp/$1.err")"
  remote=$(sed -n 's/.*appended [0-9]* chunks (\([0-9]*\) from other ranks).*/\1/p' <<<"$line")
  [ "${remote:-0}" -gt 0 ] || fail "$1: no chunk came from another rank: $line"
  same "$1" "$tmp/$1.h5"
  echo "     $line"
done
run_mpi np1 1 1
same np1 "$tmp/np1.h5"
echo "mpi bit identity: ok"
