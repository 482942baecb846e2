#!/usr/bin/env bash
# MPI benchmark (docs/cluster.md "Measured on this machine"): usage bench/mpi_scaling.sh RELMC [OUT.md]
#  1. Scaling on this machine for a truth-dominated study (bench/studies/mpi_truth.toml): 1 process x 1 thread, then
#     mpirun -np 2 x 1 thread, in the same run, the ratio of wall times (target >= 1.85x); and ranks x threads mixes
#     (1 x 2, 2 x 2, 4 x 1). Every MPI output is compared with the 1 x 1 file (tests/py/compare_results.py).
#  2. The MPI start-up on its own: a 32-sample study (bench/studies/smoke_study.toml) in one process and under
#     mpirun -np 2; the difference is what mpirun, MPI_Init and MPI_Finalize add to any run, whatever its length.
#  3. 64 ranks oversubscribed on a writer-bound study (bench/studies/mpi_writer.toml): the file must equal the one
#     of one process, and the writer's line gives its throughput in rows/s (rows appended per second of appending),
#     which bounds how many ranks one writer can feed; and the default study (output-heavy) on 2 ranks, for its
#     writer rate.
# Each case records wall time, CPU time (user + sys of every process) and the load average when it started: on a
# shared machine the wall-time ratio is only meaningful when the load stays below the core count.
set -uo pipefail
relmc="$(realpath "$1")"; out="${2:-results/bench/mpi_scaling.md}"
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
py=/usr/bin/python3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$(dirname "$out")"
rows=()

# case NAME STUDY NP THREADS: NP = 0 runs one process without mpirun. Sets wall, cpu, load, line.
case_run() {
  local name="$1" study="$2" np="$3" threads="$4"
  load=$(cut -d' ' -f1-3 /proc/loadavg)
  local cmd=("$relmc" run "$study" --output "$tmp/$name.h5" --threads "$threads")
  [ "$np" -gt 0 ] && cmd=(mpirun --oversubscribe -np "$np" "${cmd[@]}")
  /usr/bin/time -f "%e %U %S" -o "$tmp/$name.time" "${cmd[@]}" >"$tmp/$name.out" 2>"$tmp/$name.err" \
    || { echo "FAIL: $name: $(tail -3 "$tmp/$name.err")"; exit 1; }
  read -r wall user sys <"$tmp/$name.time"
  cpu=$(echo "$user + $sys" | bc -l)
  line=$(grep "relmc: MPI:" "$tmp/$name.err" || true)
}
identical() { # NAME REF: "identical" or the first difference
  if "$py" "$src/tests/py/compare_results.py" "$tmp/$2.h5" "$tmp/$1.h5" >"$tmp/$1.cmp"; then echo identical; else
    grep DIFF "$tmp/$1.cmp" | head -1; fi
}

truth="$src/bench/studies/mpi_truth.toml"
echo "| case | ranks x threads | wall [s] | CPU [s] | load at start | file vs 1 x 1 |" >"$tmp/table"
echo "|---|---|---|---|---|---|" >>"$tmp/table"
declare -A wall_of
for spec in "r1t1 0 1" "r2t1 2 1" "r1t2 0 2" "r2t2 2 2" "r4t1 4 1"; do
  set -- $spec
  case_run "$1" "$truth" "$2" "$3"
  wall_of[$1]=$wall
  ranks=$([ "$2" -eq 0 ] && echo "1 (no mpirun)" || echo "$2")
  same=$([ "$1" = r1t1 ] && echo "reference" || identical "$1" r1t1)
  echo "| $1 | $ranks x $3 | $wall | $cpu | $load | $same |" >>"$tmp/table"
  echo "$1: wall $wall s, CPU $cpu s, load $load, $same ${line:+; $line}"
done
ratio=$(echo "${wall_of[r1t1]} / ${wall_of[r2t1]}" | bc -l)

tiny="$src/bench/studies/smoke_study.toml"
case_run s1 "$tiny" 0 1
s1_wall=$wall
case_run s2 "$tiny" 2 1
s2_wall=$wall; s2_load=$load
startup=$(echo "$s2_wall - $s1_wall" | bc -l)
echo "start-up: one process $s1_wall s, mpirun -np 2 $s2_wall s (load $s2_load)"

writer="$src/bench/studies/mpi_writer.toml"
case_run w1 "$writer" 0 1
w1_wall=$wall; w1_cpu=$cpu; w1_load=$load
case_run w64 "$writer" 64 1
w64_same=$(identical w64 w1)
echo "w64: wall $wall s, CPU $cpu s, load $load, $w64_same; $line"
w64_wall=$wall; w64_cpu=$cpu; w64_load=$load; w64_line=$line
case_run d2 "$src/studies/default.toml" 2 1
d2_line=$line
echo "default study 2 x 1: wall $wall s, load $load; $d2_line"

{
  echo "# MPI benchmark ($(date -u +%Y-%m-%dT%H:%M:%SZ), $(nproc) cores, $("$relmc" --version | tr '\n' ' '))"
  echo
  echo "Truth-dominated study bench/studies/mpi_truth.toml:"
  echo
  cat "$tmp/table"
  echo
  printf 'Scaling 1 -> 2 ranks x 1 thread (wall time ratio, same run): **%.2fx** (target >= 1.85x)\n' "$ratio"
  echo
  printf 'MPI start-up (32-sample study: one process %s s, mpirun -np 2 %s s, load %s): **%.2f s** a run\n' \
    "$s1_wall" "$s2_wall" "$s2_load" "$startup"
  echo
  echo "Writer-bound study bench/studies/mpi_writer.toml: 1 process x 1 thread ${w1_wall} s wall, ${w1_cpu} s CPU (load $w1_load);"
  echo "64 ranks oversubscribed: ${w64_wall} s wall, ${w64_cpu} s CPU (load $w64_load), file vs one process: $w64_same"
  echo
  echo "    ${w64_line#relmc: }"
  echo
  echo "Output-heavy default study (studies/default.toml), 2 x 1:"
  echo
  echo "    ${d2_line#relmc: }"
} >"$out"
cat "$out"
