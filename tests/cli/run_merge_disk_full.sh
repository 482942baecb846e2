#!/usr/bin/env bash
# relmc merge onto a disk that fills (a small tmpfs; root only, skipped otherwise): exit 1 with one line that says
# to free space and merge again (merge has no --resume, so it must not advise one), no crash (exit >= 128), no
# incomplete output and no temporary file left, the parts unchanged; with space, the same merge then succeeds and
# equals one process's run.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
if [ "$(id -u)" -ne 0 ]; then echo "merge disk full: skipped (needs root to mount a tmpfs)"; exit 0; fi
study="$src/tests/data/studies/e2e/interrupt.toml"
cd "$tmp" || exit 1
"$relmc" run "$study" --output ref.h5 --threads 2 --quiet >/dev/null 2>ref.err || fail "reference run: $(cat ref.err)"
for k in 0 1; do
  "$relmc" run "$study" --output "p$k.h5" --shard "$k/2" --threads 2 --quiet >/dev/null 2>"p$k.err" || fail "shard $k/2: $(cat "p$k.err")"
done
size=$(stat -c %s ref.h5)
mkdir small
mount -t tmpfs -o size=$((size / 2)) tmpfs small || { echo "merge disk full: skipped (mount failed)"; exit 0; }
trap 'umount "$tmp/small" 2>/dev/null; rm -rf "$tmp"' EXIT
sums0=$(md5sum p0.h5 p1.h5)
err=$("$relmc" merge p0.h5 p1.h5 --output small/m.h5 2>&1 >/dev/null); rc=$?
[ "$rc" -eq 1 ] || fail "merge onto a full disk: exit $rc, expected 1: $err"
[ "$(wc -l <<<"$err")" -eq 1 ] || fail "merge onto a full disk: message is not one line: $err"
grep -q "merge again" <<<"$err" || fail "merge onto a full disk: message does not say to merge again: $err"
grep -q -- "--resume" <<<"$err" && fail "merge onto a full disk advises --resume, which merge does not have: $err"
[ -z "$(ls -A small)" ] || fail "merge onto a full disk left files: $(ls -A small)"
[ "$(md5sum p0.h5 p1.h5)" = "$sums0" ] || fail "merge onto a full disk changed a part"
echo "ok   full disk: exit 1: $err"
mount -o remount,size=$((size * 3)) small || fail "cannot resize the tmpfs"
"$relmc" merge p0.h5 p1.h5 --output small/m.h5 >/dev/null 2>m.err || fail "merge with space: $(cat m.err)"
"$py" "$src/tests/py/compare_results.py" ref.h5 small/m.h5 >/dev/null || fail "the merged file differs from one run"
echo "merge disk full: ok"
