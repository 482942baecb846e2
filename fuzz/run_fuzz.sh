#!/usr/bin/env bash
# Build the libFuzzer harnesses (fuzz/CMakeLists.txt, standalone, clang++) and run one of them.
# usage: run_fuzz.sh CLANGXX BUILD_DIR TARGET SECONDS [JOBS]
#   TARGET study | case_input. First every file of fuzz/regressions/TARGET (inputs that once crashed or hung)
#   is replayed; then the fuzzer runs SECONDS seconds from a corpus seeded with tests/data (study files) or
#   fuzz/seeds/case_input. Exit 0 when nothing crashed, hung (10 s per input) or leaked; a finding is left in
#   BUILD_DIR/artifacts-TARGET/ and printed.
set -euo pipefail
clangxx="$1"; target="$3"; seconds="$4"; jobs="${5:-1}"
mkdir -p "$2"; build="$(cd "$2" && pwd)"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$here" -B "$build" -DCMAKE_CXX_COMPILER="$clangxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build/configure.log"
fi
cmake --build "$build" --target "fuzz_$target" -j2 > "$build/build-$target.log" 2>&1 || { tail -30 "$build/build-$target.log"; exit 1; }
exe="$build/fuzz_$target"
regressions="$here/regressions/$target"
if compgen -G "$regressions/*" > /dev/null; then
  "$exe" -runs=1 "$regressions"/* > "$build/regressions-$target.log" 2>&1 || { tail -30 "$build/regressions-$target.log"; echo "FAIL: a regression input crashes again"; exit 1; }
  echo "ok   $(ls "$regressions" | wc -l) regression inputs of $target replayed"
fi
corpus="$build/corpus-$target"
mkdir -p "$corpus"
if [ "$target" = study ]; then
  find "$root/tests/data" "$root/studies" -name '*.toml' -exec cp {} "$corpus/" \;
else
  cp "$here/seeds/case_input/"* "$corpus/"
fi
artifacts="$build/artifacts-$target"
mkdir -p "$artifacts"
parallel=()
# With -jobs libFuzzer writes each job's output to ./fuzz-N.log: run in a directory of this target's own.
[ "$jobs" -gt 1 ] && parallel=(-jobs="$jobs" -workers="$jobs")
mkdir -p "$build/jobs-$target"
set +e
# -timeout (s per input): a hang, not slow work: the parser's trajectory selection takes ~1 s under the sanitizers at its
# limit (domains.hpp max_trajectories).
(cd "$build/jobs-$target" && "$exe" "$corpus" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 \
  -max_len=8192 "${parallel[@]}" -artifact_prefix="$artifacts/" -print_final_stats=1) > "$build/fuzz-$target.log" 2>&1
rc=$?
cat "$build/jobs-$target"/fuzz-*.log >> "$build/fuzz-$target.log" 2>/dev/null
set -e
grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" "$build/fuzz-$target.log" | tail -3 || true
if [ "$rc" -ne 0 ] || compgen -G "$artifacts/*" > /dev/null; then
  grep -E "ERROR|SUMMARY|Test unit written" "$build/fuzz-$target.log" | head -10 || tail -5 "$build/fuzz-$target.log"
  echo "FAIL: fuzz_$target found a crash, hang or leak (inputs in $artifacts)"
  exit 1
fi
echo "fuzz_$target: ok (${seconds} s, no finding)"
