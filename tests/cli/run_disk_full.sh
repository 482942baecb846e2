#!/usr/bin/env bash
# A full disk (docs/targets.md section 4), on a small tmpfs (root only; skipped otherwise): the run stops with a non-zero
# exit and one line saying the disk is full, with no crash (no exit >= 128) and a file that `relmc info --verify`
# accepts; after space is freed (the tmpfs is enlarged), `relmc run --resume` completes it to the same bytes as an
# uninterrupted run. A study whose estimated output exceeds the free space is refused up front (exit 2).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
if [ "$(id -u)" -ne 0 ]; then echo "disk full: skipped (needs root to mount a tmpfs)"; exit 0; fi
study="$src/tests/data/studies/e2e/interrupt.toml"
mnt="$tmp/small"; mkdir -p "$mnt"
mount -t tmpfs -o size=6m tmpfs "$mnt" || { echo "disk full: skipped (mount failed)"; exit 0; }
trap 'umount "$mnt" 2>/dev/null; rm -rf "$tmp"' EXIT
"$relmc" run "$study" --output "$tmp/ref.h5" --threads 2 --quiet >/dev/null 2>"$tmp/ref.err" || fail "reference run: $(cat "$tmp/ref.err")"
# 1. Up front: less free space than the estimated output: refused before anything is written.
size=$(stat -c %s "$tmp/ref.h5")
head -c $((6 * 1024 * 1024 - size / 4)) /dev/zero > "$mnt/filler" 2>/dev/null || true
err=$("$relmc" run "$study" --output "$mnt/d.h5" --threads 2 --quiet 2>&1 >/dev/null); rc=$?
[ "$rc" -eq 2 ] || fail "too little space up front: exit $rc, expected 2: $err"
grep -q "free on its file system" <<<"$err" || fail "up-front refusal does not mention the free space: $err"
[ ! -e "$mnt/d.h5" ] || fail "up-front refusal wrote a file"
echo "ok   refused up front: $err"
rm -f "$mnt/filler"
if [ "${RELMC_DISK_FULL_DURING_RUN:-0}" != 1 ]; then
  echo "disk full: up-front refusal ok (the fill-during-run case is cli_run_disk_full_during_run)"
  exit 0
fi
# 2. The disk fills while the run writes (another process takes the space once the file exists).
mount -o remount,size=24m "$mnt" || fail "cannot resize the tmpfs"
"$relmc" run "$study" --output "$mnt/d.h5" --threads 2 --quiet >/dev/null 2>"$tmp/full.err" &
pid=$!
for _ in $(seq 200); do [ -f "$mnt/d.h5" ] && break; sleep 0.02; done
head -c $((24 * 1024 * 1024)) /dev/zero > "$mnt/filler" 2>/dev/null || true
wait "$pid"; rc=$?
err=$(cat "$tmp/full.err")
echo "disk filled during the run: exit $rc: $err"
[ "$rc" -ne 0 ] && [ "$rc" -lt 128 ] || fail "full disk: exit $rc, expected a clean non-zero exit"
[ "$(wc -l <<<"$err")" -eq 1 ] || fail "full disk: not one message line: $err"
grep -qiE "disk|space" <<<"$err" || fail "full disk: message does not say the disk is full: $err"
[ -e "$mnt/d.h5" ] || fail "full disk: the file is gone"
"$relmc" info "$mnt/d.h5" --verify >/dev/null 2>"$tmp/info.err" || fail "full disk left an unreadable file: $(cat "$tmp/info.err")"
rm -f "$mnt/filler" # space freed
"$relmc" run "$study" --output "$mnt/d.h5" --threads 2 --resume --quiet >/dev/null 2>"$tmp/resume.err" \
  || fail "--resume after freeing space: $(cat "$tmp/resume.err")"
"$py" "$src/tests/py/compare_results.py" "$tmp/ref.h5" "$mnt/d.h5" >/dev/null || fail "resumed file differs from the uninterrupted run"
echo "ok   resumed after freeing space to the uninterrupted result"
ls -a "$mnt" | grep -q partial && fail "a temporary file is left on the full disk"
echo "disk full: ok"
