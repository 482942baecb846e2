#!/usr/bin/env bash
# Every output-path problem and bad study path (docs/targets.md section 4) exits 2 with one line naming the path and
# the reason, and writes nothing: a missing directory, a read-only file system (root: a read-only tmpfs), a
# directory as the output (with --force too), /dev/full, a name too long, a directory as the study file, a
# study named "." (which would write the hidden file "..h5").
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/readback.toml"
relmc=$(readlink -f "$relmc")
expect2() { # expect2 WHAT NEEDLE ARGS...
  local what="$1" needle="$2"; shift 2
  local err rc
  err=$("$relmc" "$@" 2>&1 >/dev/null); rc=$?
  [ "$rc" -eq 2 ] || fail "$what: exit $rc, expected 2: $err"
  [ "$(wc -l <<<"$err")" -eq 1 ] || fail "$what: not one line: $err"
  grep -qi -- "$needle" <<<"$err" || fail "$what: message lacks '$needle': $err"
  echo "ok   $what: $err"
}
mkdir -p "$tmp/dir"
expect2 "missing directory" "no such file or directory" run "$study" --output "$tmp/nope/d.h5" --quiet
expect2 "directory as output" "is a directory" run "$study" --output "$tmp/dir" --quiet
expect2 "directory as output, --force" "is a directory" run "$study" --output "$tmp/dir" --force --quiet
expect2 "directory as output, trailing /" "directory" run "$study" --output "$tmp/dir/" --force --quiet
expect2 "/dev/full" "not a regular file" run "$study" --output /dev/full --force --quiet
expect2 "name too long" "too long" run "$study" --output "$tmp/$(printf 'x%.0s' $(seq 300)).h5" --quiet
expect2 "directory as study" "is a directory" run "$tmp/dir" --quiet
expect2 "directory as study (validate)" "is a directory" validate "$tmp/dir"
printf '[study]\nname = "."\nseed = 1\n[chief]\na_m = 7e6\n[initializations]\nrules = ["given"]\n[models]\nlist = ["cw"]\n[time]\norbits = 1\n' > "$tmp/dot.toml"
(cd "$tmp" && expect2 "study named ." "name must start" run "$tmp/dot.toml" --quiet)
[ ! -e "$tmp/..h5" ] || fail "study named . wrote ..h5"
expect2 "resume of a missing file" "does not exist" run "$study" --output "$tmp/missing.h5" --resume --quiet
if [ "$(id -u)" -eq 0 ] && mkdir -p "$tmp/ro" && mount -t tmpfs -o size=1m,ro tmpfs "$tmp/ro" 2>/dev/null; then
  expect2 "read-only file system" "read-only" run "$study" --output "$tmp/ro/d.h5" --quiet
  umount "$tmp/ro"
else
  echo "skip read-only file system (needs root)"
fi
left=$(ls -A "$tmp/dir")
[ -z "$left" ] || fail "files written into the directory: $left"
echo "output paths: ok"
