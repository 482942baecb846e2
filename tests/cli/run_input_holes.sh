#!/usr/bin/env bash
# Inputs that once hung relmc or gave it a wrong exit code (the probe's "five hangs", "junk accepted", "uneven exit
# codes"); each must now end at once with exit 2 and one line, and write nothing:
#  - study files that are no regular files (/dev/zero, /dev/urandom, a FIFO without a writer) or too large, for
#    validate and run; a FIFO given to relmc info;
#  - empty --output and --shard; an output path that is a symlink loop or a dangling symlink;
#  - --resume onto a text file, an empty file, another program's HDF5 file, a result file cut short by one byte;
#  - relmc info --verify on a result file whose truth table is damaged: exit 1 (damage), as for any other dataset.
# Every command runs under `timeout 20`: a hang is exit 124, reported as such.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/readback.toml"
cd "$tmp" || exit 1
# expect WANT_RC "description" "needle" command...: exit code, one line, the needle in it.
expect() {
  local want="$1" what="$2" needle="$3"; shift 3
  local err rc
  err=$(timeout 20 "$@" 2>&1 >/dev/null); rc=$?
  [ "$rc" -ne 124 ] || fail "$what: hangs (killed after 20 s)"
  [ "$rc" -eq "$want" ] || fail "$what: exit $rc, expected $want: $err"
  [ "$(wc -l <<<"$err")" -eq 1 ] || fail "$what: message is not one line: $err"
  grep -qF -- "$needle" <<<"$err" || fail "$what: message does not say '$needle': $err"
  echo "ok   $what: $err"
}
mkfifo fifo
expect 2 "validate /dev/zero" "not a regular file" "$relmc" validate /dev/zero
expect 2 "validate /dev/urandom" "not a regular file" "$relmc" validate /dev/urandom
expect 2 "validate a FIFO without a writer" "not a regular file" "$relmc" validate fifo
expect 2 "run /dev/zero" "not a regular file" "$relmc" run /dev/zero --quiet
expect 2 "info on a FIFO without a writer" "not a regular file" "$relmc" info fifo
expect 2 "info --verify on a FIFO" "not a regular file" "$relmc" info fifo --verify
head -c $((17 * 1024 * 1024)) /dev/zero | tr '\0' '#' > big.toml
expect 2 "validate a 17 MB file" "at most" "$relmc" validate big.toml
expect 2 "run --output ''" "--output" "$relmc" run "$study" --output "" --quiet
expect 2 "run --shard ''" "--shard" "$relmc" run "$study" --output s.h5 --shard "" --quiet
[ ! -e s.h5 ] || fail "run --shard '' wrote s.h5"
ln -s loop1.h5 loop2.h5; ln -s loop2.h5 loop1.h5
expect 2 "output a symlink loop" "loop1.h5" "$relmc" run "$study" --output loop1.h5 --quiet
expect 2 "output a symlink loop, --resume" "loop1.h5" "$relmc" run "$study" --output loop1.h5 --resume --quiet
ln -s nowhere/x.h5 dangling.h5
expect 2 "output a dangling symlink" "dangling.h5" "$relmc" run "$study" --output dangling.h5 --quiet

# The first SIGTERM counts from the start: one that arrives while a (large, valid) study is being read stops the
# run before anything is written (exit 130; 143 if it came before the handler), never after a first chunk.
{ cat "$study"; for _ in $(seq 200000); do echo "# padding padding padding padding padding padding"; done; } > padded.toml
# The delay before the signal is tried from 0.3 s down, until one run stops with 130 or 143 and no file: on a fast,
# quiet machine the whole run can end before 0.3 s (start-up ~0.15 s and reading the 10 MB study ~0.6 s under
# load), and on a loaded one a signal at 0.3 s can land after the study was read, when stopping with a resumable
# sig.h5 is right. At 0.02 s the signal lands in the start-up or the read on any machine, so a run that ignores it
# while reading (exit 0, or a sig.h5 from its first chunk) fails at every delay.
ok=""
for delay in 0.3 0.15 0.08 0.04 0.02; do
  rm -f sig.h5
  env --default-signal=TERM "$relmc" run padded.toml --output sig.h5 --quiet >/dev/null 2>sig.err &
  pid=$!
  sleep "$delay"
  kill -TERM "$pid" 2>/dev/null
  t0=$(date +%s)
  rc=0; wait "$pid" || rc=$?
  [ $(($(date +%s) - t0)) -lt 15 ] || fail "run after SIGTERM while reading the study took over 15 s"
  case "$rc" in 130|143) [ -e sig.h5 ] || { ok=1; break; } ;; esac
  echo "     SIGTERM after ${delay} s: exit $rc$([ -e sig.h5 ] && echo ', sig.h5 written'): tried again sooner"
done
[ -n "$ok" ] || fail "SIGTERM while the study is read: exit $rc$([ -e sig.h5 ] && echo ' and sig.h5 written') at every delay down to 0.02 s: $(cat sig.err)"
echo "ok   SIGTERM while the study is read: exit $rc, nothing written ($(cat sig.err))"

# --resume onto files that are not (whole) relmc result files.
echo "not hdf5" > text.h5
: > empty.h5
"$py" -c 'import h5py, sys; f = h5py.File(sys.argv[1], "w"); f["x"] = [1, 2, 3]; f.close()' foreign.h5
"$relmc" run "$study" --output good.h5 --quiet >/dev/null 2>good.err || fail "reference run: $(cat good.err)"
cp good.h5 short.h5; truncate -s -1 short.h5
for f in text.h5 empty.h5 foreign.h5; do
  sum0=$(md5sum <"$f")
  expect 2 "--resume onto $f" "$f" "$relmc" run "$study" --output "$f" --resume --quiet
  [ "$(md5sum <"$f")" = "$sum0" ] || fail "--resume onto $f changed it"
done
expect 2 "--resume onto a result file one byte short" "short.h5" "$relmc" run "$study" --output short.h5 --resume --quiet
expect 2 "info on a text file" "text.h5" "$relmc" info text.h5
expect 2 "info on another program's HDF5 file" "foreign.h5" "$relmc" info foreign.h5

# A damaged truth table (/results/<rule>/truth/samples, which the summary reads): exit 1 like any damaged dataset.
read -r offset size < <("$py" - good.h5 <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    rule = sorted(f["/results"].keys())[0]
    ds = f[f"/results/{rule}/truth/samples"]
    info = ds.id.get_chunk_info(0)
    print(info.byte_offset, info.size)
PY
) || fail "cannot locate the truth table's chunk"
cp good.h5 bad_truth.h5
head -c "$((size < 64 ? size : 64))" /dev/urandom | dd of=bad_truth.h5 bs=1 seek="$((offset + size / 2))" conv=notrunc status=none
expect 1 "info --verify on a damaged truth table" "truth" "$relmc" info bad_truth.h5 --verify
expect 1 "info on a damaged truth table" "truth" "$relmc" info bad_truth.h5
echo "input holes: ok"
