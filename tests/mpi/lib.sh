# Set-up shared by the tests/mpi/*.sh scripts, sourced with their arguments (relmc executable, source dir, mpiexec):
# everything of tests/cli/lib/setup.sh, plus mpi NP ARGS... running relmc ARGS on NP ranks. Open MPI refuses root
# without the two variables (CI containers run as root); --oversubscribe lets 4 ranks share this machine's 2 cores;
# vader's single-copy (CMA) needs ptrace rights that containers often lack, so it is off (copies through shared
# memory instead).
source "$(dirname "${BASH_SOURCE[0]}")/../cli/lib/setup.sh" "$1" "$2"
mpiexec="$3"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none
study="$src/tests/data/studies/e2e/mpi.toml"
compare="$src/tests/py/compare_results.py"
mpi() { local np="$1"; shift; "$mpiexec" --oversubscribe -np "$np" "$relmc" "$@"; }
# same NAME FILE: FILE holds the bits of the reference $tmp/ref.h5 (every dataset, attributes, the checkpoint).
same() {
  "$py" "$compare" "$tmp/ref.h5" "$2" >"$tmp/cmp_$1.log" || { head -20 "$tmp/cmp_$1.log"; fail "$1: differs from one process"; }
  echo "ok   $1: identical to one process: $(tail -1 "$tmp/cmp_$1.log" | sed 's/.*: \([0-9]* datasets\)/\1/')"
}
# The one-process reference run, --threads 1, timed (ref_s).
reference() {
  local t0; t0=$(date +%s.%N)
  "$relmc" run "$study" --output "$tmp/ref.h5" --threads 1 --quiet >"$tmp/ref.out" 2>"$tmp/ref.err" \
    || fail "reference run exited $?: $(cat "$tmp/ref.err")"
  ref_s=$(echo "$(date +%s.%N) - $t0" | bc -l)
  printf 'reference run (1 process, 1 thread): %.2f s\n' "$ref_s"
}
# rank_pid JOB_PID RANK: the pid of that rank of the job started as JOB_PID (a subshell running mpirun: the ranks
# are its grandchildren; Open MPI sets OMPI_COMM_WORLD_RANK in each rank's environment).
rank_pid() {
  local p c
  for _ in $(seq 100); do
    for p in $(for c in $(pgrep -P "$1"); do pgrep -P "$c"; done); do
      if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2"; then echo "$p"; return 0; fi
    done
    sleep 0.05
  done
  return 1
}
# first_chunk_written FILE: wait (up to 60 s) until the file being written reports a chunk done (the writer's
# flushed progress, which `relmc info` reads without the writer's lock).
first_chunk_written() {
  for _ in $(seq 3000); do
    if [ -f "$1" ] && "$relmc" info "$1" 2>/dev/null | grep -qE '\(chunks [1-9][0-9]* /'; then return 0; fi
    sleep 0.01
  done
  return 1
}
