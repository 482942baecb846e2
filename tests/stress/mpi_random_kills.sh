#!/usr/bin/env bash
# Kill and resume under MPI at random (label stress; the probe's 36 timed kills under mpirun, kept in the tree): each
# trial starts the MPI interrupt study on 2 or 3 ranks, waits until a chunk is on disk, then after a random share of
# the one-process run time sends SIGTERM, SIGINT or SIGKILL to mpirun, to the writer (rank 0) or to a compute rank.
# Afterwards the output is either complete or a file that `relmc info --verify` accepts, and `--resume` on a random
# rank count (one process, 2 or 3 ranks) completes it to the bits of one process (tests/py/compare_results.py). A
# SIGKILL to mpirun or the writer may also leave a file the writer never finished flushing: --resume must still
# take it (or refuse it with exit 2 and one line, never exit 1 or crash), and the trial then re-runs with --force.
# RELMC_MPI_KILL_TRIALS (default 3, 2.6 min here at load ~6; the probe ran 36) sets the number of trials, RELMC_KILL_SEED the seed.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../mpi/lib.sh" "$@"
study="$src/tests/data/studies/e2e/mpi_interrupt.toml"
trials="${RELMC_MPI_KILL_TRIALS:-3}"
seed="${RELMC_KILL_SEED:-$RANDOM}"
RANDOM=$seed
reference
echo "$trials trials, seed $seed"
sigs=(TERM INT KILL)
targets=(mpirun 0 1) # mpirun, the writer rank, a compute rank
counts=""
for ((i = 0; i < trials; ++i)); do
  np=$((2 + RANDOM % 2)); sig=${sigs[$((RANDOM % 3))]}; target=${targets[$((RANDOM % 3))]}
  frac=$(echo "$((RANDOM % 600)) / 1000" | bc -l)
  resume_np=$((RANDOM % 3)); [ "$resume_np" -eq 1 ] && resume_np=3
  out="$tmp/t$i.h5"
  mpi "$np" run "$study" --output "$out" --threads 1 --quiet >"$tmp/t$i.out" 2>"$tmp/t$i.err" &
  job=$!
  if [ "$target" = mpirun ]; then
    for _ in $(seq 100); do pid=$(pgrep -P "$job" | head -1); [ -n "$pid" ] && break; sleep 0.05; done
  else
    pid=$(rank_pid "$job" "$target") || fail "trial $i: rank $target not found"
  fi
  first_chunk_written "$out" || fail "trial $i: no chunk written within 60 s"
  sleep "$(echo "$ref_s * $frac" | bc -l)"
  kill -"$sig" "$pid" 2>/dev/null
  wait "$job" 2>/dev/null; rc=$?
  sleep 0.5 # ranks of a killed mpirun may take a moment to go
  who=$target; [ "$target" != mpirun ] && who="rank $target"
  what=$(printf 'trial %d: SIG%s to %s of -np %d after %.2f of the run, exit %d' "$i" "$sig" "$who" "$np" "$frac" "$rc")
  # mpirun's own code (< 128) after a rank failed, 130 after a clean stop, 137 / 143 for a killed mpirun; any
  # other signal code is a crash.
  case "$rc" in 130|137|143) ;; *) [ "$rc" -lt 128 ] || fail "$what: crashed ($(tail -2 "$tmp/t$i.err"))" ;; esac
  [ -f "$out" ] || fail "$what: no output file (a chunk was on disk before the signal)"
  if [ "$rc" -ne 0 ]; then
    "$relmc" info "$out" --verify >/dev/null 2>"$tmp/t$i.verify" \
      || { [ "$sig" = KILL ] || fail "$what: info --verify after a clean stop: $(cat "$tmp/t$i.verify")"; }
    if [ "$resume_np" -eq 0 ]; then
      "$relmc" run "$study" --output "$out" --threads 2 --resume --quiet >/dev/null 2>"$tmp/t$i.resume"
    else
      mpi "$resume_np" run "$study" --output "$out" --threads 1 --resume --quiet >/dev/null 2>"$tmp/t$i.resume"
    fi
    rrc=$?
    if [ "$rrc" -ne 0 ]; then
      [ "$sig" = KILL ] || fail "$what: --resume on $resume_np ranks exited $rrc: $(tail -2 "$tmp/t$i.resume")"
      [ "$rrc" -eq 2 ] && [ "$(wc -l <"$tmp/t$i.resume")" -le 1 ] \
        || fail "$what: --resume of a killed file exited $rrc (expected 0, or 2 with one line): $(tail -3 "$tmp/t$i.resume")"
      echo "     $what: --resume refused it: $(cat "$tmp/t$i.resume"); re-run with --force"
      "$relmc" run "$study" --output "$out" --threads 2 --force --quiet >/dev/null 2>"$tmp/t$i.force" \
        || fail "$what: --force re-run: $(cat "$tmp/t$i.force")"
    fi
  fi
  by="one process"; [ "$resume_np" -gt 0 ] && by="$resume_np ranks"
  same "$what, resumed by $by" "$out"
  rm -f "$out"
done
echo "mpi random kills: ok ($trials trials, seed $seed)"
