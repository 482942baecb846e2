#!/usr/bin/env bash
# Stops, failures and resume under MPI (docs/cluster.md "MPI runs"; engine/mpi/include/relmc/mpi/mpi_runner.hpp "Stopping"):
#  - SIGTERM to a compute rank (rank 1 of mpirun -np 2) mid-run: every rank stops after its chunks in progress, the
#    job exits 130, the file is a valid partial one (tests/py/check_partial.py); `--resume` under mpirun -np 4
#    (another rank count) completes it to the bits of one process;
#  - SIGINT to the writer rank (rank 0 of -np 4): the same, resumed by one process (no mpirun);
#  - kill -9 of a compute rank (rank 1 of -np 2): the job fails (non-zero exit), the writer's file is left in its
#    last flushed state, which is resumable: `--resume` under -np 2 completes it to the same bits;
#  - SIGTERM to mpirun (a scheduler's time limit): forwarded to the ranks; resumed under -np 3.
# Signal times are fractions of the measured one-process run, so the test adapts to the machine's speed; a run that
# ends before the signal would make the test fail (not pass vacuously): check_partial.py requires missing chunks.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" "$@"
study="$src/tests/data/studies/e2e/mpi_interrupt.toml"
reference

# interrupt NAME NP RANK SIGNAL FRACTION WANT_RC RESUME_NP: a run on NP ranks, SIGNAL to RANK after FRACTION of
# the reference time, the exit code checked (WANT_RC "nonzero": any failure), the partial file checked, then resumed
# on RESUME_NP ranks (0: one process, no mpirun) and compared with the reference.
interrupt() {
  local name="$1" np="$2" rank="$3" sig="$4" frac="$5" want="$6" resume_np="$7"
  local out="$tmp/$name.h5"
  mpi "$np" run "$study" --output "$out" --threads 1 --quiet >"$tmp/$name.out" 2>"$tmp/$name.err" &
  local job=$!
  local pid
  if [ "$rank" = mpirun ]; then
    for _ in $(seq 100); do pid=$(pgrep -P "$job" | head -1); [ -n "$pid" ] && break; sleep 0.05; done
  else
    pid=$(rank_pid "$job" "$rank") || fail "$name: rank $rank of the job not found"
  fi
  # Not before the first chunk is on disk (MPI start-up takes a varying share of the run, and a kill -9 before any
  # chunk leaves nothing to resume), then after FRACTION of the reference time.
  first_chunk_written "$out" || fail "$name: no chunk written within 60 s"
  sleep "$(echo "$ref_s * $frac" | bc -l)"
  kill -"$sig" "$pid" 2>/dev/null || fail "$name: rank $rank ended before the signal"
  wait "$job"; local rc=$?
  if [ "$want" = nonzero ]; then
    [ "$rc" -ne 0 ] || fail "$name: exit code 0 after SIG$sig of rank $rank, expected a failure"
  else
    [ "$rc" -eq "$want" ] || fail "$name: exit code $rc after SIG$sig of rank $rank, expected $want ($(tail -3 "$tmp/$name.err"))"
  fi
  [ -f "$out" ] || fail "$name: no output file after the interruption"
  # relmc opens it first, finishing a checkpoint the killed writer left half applied (h5py alone would read it so;
  # docs/hdf5-schema.md "Interruption and --resume").
  "$relmc" info "$out" >/dev/null 2>"$tmp/$name.info.err" || fail "$name: relmc info: $(cat "$tmp/$name.info.err")"
  "$py" "$src/tests/py/check_partial.py" "$out" "$tmp/ref.h5" || fail "$name: partial file check"
  if [ "$resume_np" -eq 0 ]; then
    "$relmc" run "$study" --output "$out" --threads 2 --resume --quiet >"$tmp/$name.resume.out" 2>"$tmp/$name.resume.err"
  else
    mpi "$resume_np" run "$study" --output "$out" --threads 1 --resume --quiet >"$tmp/$name.resume.out" 2>"$tmp/$name.resume.err"
  fi || fail "$name: --resume on $resume_np ranks exited $?: $(tail -3 "$tmp/$name.resume.err")"
  local where="mpirun -np $resume_np"; [ "$resume_np" -eq 0 ] && where="one process"
  same "$name (exit $rc, resumed by $where)" "$out"
}

interrupt term_rank1 2 1 TERM 0.05 130 4
grep -q -- "--resume" "$tmp/term_rank1.err" || fail "term_rank1: no hint to --resume on stderr: $(cat "$tmp/term_rank1.err")"
# Rank 0 right after the first chunk. With 0.05 of the reference time this case exited 0 in the minimal-Debian check
# and failed 1 of 4 runs here (2026-12-15), presumably because a stop after the last of the 12 chunks was granted
# lets the chunks in progress complete the study (exit 0, a complete file): not confirmed.
interrupt int_rank0 4 0 INT 0 130 0
interrupt kill_rank1 2 1 KILL 0.05 nonzero 2
# SIGTERM to mpirun itself (what a scheduler's time limit does): Open MPI forwards it to every rank, which stop
# cleanly (exit 130); mpirun's own exit code is then 1.
interrupt term_mpirun 2 mpirun TERM 0.05 nonzero 3
echo "mpi interrupt and resume: ok"
