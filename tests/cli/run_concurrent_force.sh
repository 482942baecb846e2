#!/usr/bin/env bash
# A concurrent --force (docs/targets.md section 4; README "When a run is interrupted or fails"): while a run writes d.h5, a second `relmc run --force` (and a
# --resume, and a plain run) on the same output is refused with exit 2 and one line naming the lock, before it
# touches the file; the first run completes to the same bytes as an undisturbed run. `relmc info` reads the file
# meanwhile (no writer lock needed) and shows its progress.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/interrupt.toml"
"$relmc" run "$study" --output "$tmp/ref.h5" --threads 2 --quiet >/dev/null 2>"$tmp/ref.err" || fail "reference run: $(cat "$tmp/ref.err")"
"$relmc" run "$study" --output "$tmp/d.h5" --threads 1 --quiet >/dev/null 2>"$tmp/first.err" &
pid=$!
for _ in $(seq 100); do [ -f "$tmp/d.h5" ] && break; sleep 0.05; done
[ -f "$tmp/d.h5" ] || fail "the first run created no file"
for mode in "--force" "--resume" ""; do
  err=$("$relmc" run "$study" --output "$tmp/d.h5" $mode --quiet 2>&1 >/dev/null); rc=$?
  [ "$rc" -eq 2 ] || fail "second run ($mode) while the first writes: exit $rc, expected 2: $err"
  [ "$(wc -l <<<"$err")" -eq 1 ] || fail "second run ($mode): message is not one line: $err"
  grep -q "being written by" <<<"$err" || fail "second run ($mode): message does not say the file is in use: $err"
  kill -0 "$pid" 2>/dev/null || break
done
echo "ok   concurrent --force, --resume and plain run refused: $err"
info=$("$relmc" info "$tmp/d.h5" 2>&1) || fail "relmc info on the running file: $info"
grep -qE "status: +(running|complete)" <<<"$info" || fail "relmc info shows no status: $info"
grep -qE "[0-9]+ / 6400 samples written" <<<"$info" || fail "relmc info shows no progress: $info"
echo "ok   relmc info during the run: $(grep samples: <<<"$info")"
wait "$pid" || fail "the first run failed after the concurrent attempts: $(cat "$tmp/first.err")"
"$py" "$src/tests/py/compare_results.py" "$tmp/ref.h5" "$tmp/d.h5" >/dev/null || fail "the first run's file differs from an undisturbed run"
[ ! -e "$tmp/d.h5.lock" ] || fail "the lock file is left behind"
echo "concurrent --force: ok"
