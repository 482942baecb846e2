#!/usr/bin/env bash
# One lock per file, whatever it is called (the probe's corrupt file with both runs exiting 0): while a run writes
# a.h5, a --resume through a symlink to it (with HDF5's own file locking off, as on Lustre / NFS clusters), through
# "./a.h5" and through "sub/../a.h5" is refused with exit 2 and one line saying the file is being written; the first
# run finishes to the bytes of an undisturbed run and `relmc info --verify` accepts it. With HDF5 locking on the
# same (our lock comes first, so no raw HDF5 message and no exit 1).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
cd "$tmp" || exit 1
# The interrupt study over 12 orbits instead of 2: a run of several seconds, long enough to act on mid-run.
sed 's/^orbits = 2$/orbits = 12/' "$src/tests/data/studies/e2e/interrupt.toml" > long.toml
study="$tmp/long.toml"
mkdir sub
"$relmc" run "$study" --output ref.h5 --threads 2 --quiet >/dev/null 2>ref.err || fail "reference run: $(cat ref.err)"
"$relmc" run "$study" --output a.h5 --threads 1 --quiet >/dev/null 2>first.err &
pid=$!
for _ in $(seq 200); do [ -f a.h5 ] && break; sleep 0.05; done
[ -f a.h5 ] || fail "the first run created no file"
ln -s a.h5 alink.h5
ln -s "$tmp/a.h5" sub/abs_link.h5
tried=0
for target in alink.h5 ./a.h5 sub/../a.h5 sub/abs_link.h5; do
  for locking in FALSE TRUE; do
    kill -0 "$pid" 2>/dev/null || break 2
    err=$(HDF5_USE_FILE_LOCKING=$locking "$relmc" run "$study" --output "$target" --resume --quiet 2>&1 >/dev/null); rc=$?
    kill -0 "$pid" 2>/dev/null || break 2 # the first run ended meanwhile: the attempt proves nothing
    [ "$rc" -eq 2 ] || fail "--resume via $target (HDF5 locking $locking) while a.h5 is written: exit $rc, expected 2: $err"
    [ "$(wc -l <<<"$err")" -eq 1 ] || fail "--resume via $target: message is not one line: $err"
    grep -q "being written by" <<<"$err" || fail "--resume via $target: message does not say the file is in use: $err"
    tried=$((tried + 1))
  done
done
[ "$tried" -ge 2 ] || fail "the first run ended before two attempts ($tried); the test proves nothing"
echo "ok   $tried resumes through other names refused: $err"
wait "$pid" || fail "the first run failed: $(cat first.err)"
"$relmc" info a.h5 --verify >/dev/null 2>verify.err || fail "info --verify a.h5: $(cat verify.err)"
"$py" "$src/tests/py/compare_results.py" ref.h5 a.h5 >/dev/null || fail "a.h5 differs from an undisturbed run"
ls -a | grep -q '\.lock$' && fail "a lock file is left behind: $(ls -a | grep '\.lock$')"
echo "lock identity: ok"
