#!/usr/bin/env bash
# What a resume or merge may continue (docs/cluster.md "Part files", README "When a run is interrupted"):
#  - a shard part records its shard when it is created: killed with SIGKILL after its first chunk, it is refused
#    (exit 2, one line) when resumed without --shard or as another shard, and resumed as its own shard it completes;
#    a whole-study file is refused when resumed with --shard;
#  - a file records the build that wrote it (engine_build: compiler, flags, RELMC_ARCH, sanitizer, integrator
#    tables): a --resume or merge by another build (simulated by rewriting the attribute, or removing it as in a file
#    from before it was recorded) is refused with exit 2 unless --force-build-mismatch;
#  - the merged parts equal one process's run bit for bit.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
cd "$tmp" || exit 1
# The interrupt study over 12 orbits instead of 2: a run of several seconds, long enough to act on mid-run.
sed 's/^orbits = 2$/orbits = 12/' "$src/tests/data/studies/e2e/interrupt.toml" > long.toml
study="$tmp/long.toml"
expect2() { # "description" "needle" command...
  local what="$1" needle="$2"; shift 2
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  [ "$rc" -eq 2 ] || fail "$what: exit $rc, expected 2: $err"
  [ "$(wc -l <<<"$err")" -eq 1 ] || fail "$what: message is not one line: $err"
  grep -qF -- "$needle" <<<"$err" || fail "$what: message does not say '$needle': $err"
  echo "ok   $what: $err"
}
# killed_after_first_chunk OUT ARGS...: a run killed with SIGKILL once a chunk is on disk.
killed_after_first_chunk() {
  local out="$1"; shift
  "$relmc" run "$study" --output "$out" --threads 1 --quiet "$@" >/dev/null 2>&1 &
  local pid=$!
  for _ in $(seq 1000); do
    "$relmc" info "$out" 2>/dev/null | grep -qE '\(chunks [1-9][0-9]* /' && break
    sleep 0.02
  done
  kill -KILL "$pid" 2>/dev/null || fail "$out: the run ended before the kill"
  wait "$pid" 2>/dev/null
  "$relmc" info "$out" 2>/dev/null | grep -qE '\(chunks [1-9][0-9]* /' || fail "$out: no chunk on disk when killed"
}
"$relmc" run "$study" --output ref.h5 --threads 2 --quiet >/dev/null 2>ref.err || fail "reference run: $(cat ref.err)"
"$py" -c 'import h5py, sys; b = h5py.File(sys.argv[1], "r").attrs["engine_build"]; b = b.decode() if isinstance(b, bytes) else b; print(b); assert "sanitize=" in b and "integrator tables" in b and "RELMC_ARCH=" in b' ref.h5 \
  || fail "ref.h5 does not record its build"

killed_after_first_chunk p0.h5 --shard 0/2
"$py" -c 'import h5py, sys; a = h5py.File(sys.argv[1], "r").attrs; assert (a["shard_index"], a["shard_count"]) == (0, 2)' p0.h5 \
  || fail "a killed part does not record its shard"
expect2 "killed part resumed without --shard" "--shard 0/2" "$relmc" run "$study" --output p0.h5 --resume --quiet
expect2 "killed part resumed as another shard" "--shard 0/2" "$relmc" run "$study" --output p0.h5 --resume --shard 1/2 --quiet
"$relmc" run "$study" --output p0.h5 --resume --shard 0/2 --quiet >/dev/null 2>r0.err || fail "resume as its shard: $(cat r0.err)"
"$relmc" run "$study" --output p1.h5 --shard 1/2 --quiet >/dev/null 2>r1.err || fail "shard 1/2: $(cat r1.err)"

killed_after_first_chunk whole.h5
expect2 "whole-study file resumed with --shard" "without --shard" "$relmc" run "$study" --output whole.h5 --resume --shard 1/2 --quiet

# Another build: the recorded engine_build rewritten, or absent.
cp whole.h5 other.h5
"$py" -c 'import h5py, sys; h5py.File(sys.argv[1], "r+").attrs["engine_build"] = "GNU 1.0, Debug [-O0], RELMC_ARCH=x86-64 [], sanitize=ON"' other.h5
expect2 "--resume by another build" "--force-build-mismatch" "$relmc" run "$study" --output other.h5 --resume --quiet
cp whole.h5 old.h5
"$py" -c 'import h5py, sys; del h5py.File(sys.argv[1], "r+").attrs["engine_build"]' old.h5
expect2 "--resume of a file without a recorded build" "not recorded" "$relmc" run "$study" --output old.h5 --resume --quiet
"$relmc" run "$study" --output other.h5 --resume --force-build-mismatch --quiet >/dev/null 2>o.err \
  || fail "--resume --force-build-mismatch: $(cat o.err)"
"$relmc" run "$study" --output whole.h5 --resume --quiet >/dev/null 2>w.err || fail "resume by the same build: $(cat w.err)"
"$py" "$src/tests/py/compare_results.py" ref.h5 whole.h5 >/dev/null || fail "the resumed whole file differs from one run"

cp p1.h5 p1_other.h5
"$py" -c 'import h5py, sys; h5py.File(sys.argv[1], "r+").attrs["engine_build"] = "clang 99, sanitize=ON"' p1_other.h5
expect2 "merge of a part by another build" "another build" "$relmc" merge p0.h5 p1_other.h5 --output m_other.h5
[ ! -e m_other.h5 ] || fail "a refused merge wrote its output"
"$relmc" merge p0.h5 p1_other.h5 --output m_other.h5 --force-build-mismatch >/dev/null 2>mo.err \
  || fail "merge --force-build-mismatch: $(cat mo.err)"
"$relmc" merge p1.h5 p0.h5 --output merged.h5 >/dev/null 2>m.err || fail "merge: $(cat m.err)"
"$py" "$src/tests/py/compare_results.py" ref.h5 merged.h5 >/dev/null || fail "the merged parts differ from one run"
echo "ok   resumed and merged parts equal one process's run"
echo "shards and builds: ok"
