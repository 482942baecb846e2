#!/usr/bin/env bash
# relmc run interrupted and resumed (docs/targets.md section 4, docs/hdf5-schema.md "Interruption and --resume"):
#  - SIGINT mid-run: exit 130, the file opens with relmc info and then h5py, some but not all chunks are marked
#    written and their rows are final; `relmc run --resume` completes it to the same bytes (every dataset outside
#    /checkpoint) as an uninterrupted run;
#  - a second SIGINT (immediate stop) and SIGKILL mid-run: the same, with exit codes 130 and 137;
#  - an existing output is refused without --force (exit 2, file unchanged); --force overwrites it;
#    --resume of a complete file is refused (exit 2, file unchanged); --resume of a missing file exits 2.
# Signal times are fractions of the measured uninterrupted run time, so the test adapts to the machine's speed.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/interrupt.toml"
now() { date +%s.%N; }

# The uninterrupted reference run, timed.
t0=$(now)
"$relmc" run "$study" --output "$tmp/ref.h5" --threads 2 --quiet >"$tmp/ref.out" 2>"$tmp/ref.err" \
  || fail "reference run exited $?: $(cat "$tmp/ref.err")"
t_ref=$(echo "$(now) - $t0" | bc -l)
printf 'reference run: %.2f s\n' "$t_ref"
"$py" - "$tmp/ref.h5" <<'PY' || fail "reference file is not complete"
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    assert f.attrs["status"] in (b"complete", "complete"), f.attrs["status"]
    assert f["/progress/chunk_written"][()].all()
    assert int(f.attrs["chunks_total"]) >= 10, "study too small to interrupt mid-run"
PY

# interrupt NAME SIGNALS FRACTION EXPECTED_RC: start a run into NAME.h5, after FRACTION of the reference time send
# the signals (space separated, 0.05 s apart), check the exit code and the partial file, then resume and compare.
interrupt() {
  local name="$1" sigs="$2" frac="$3" want_rc="$4"
  local out="$tmp/$name.h5"
  "$relmc" run "$study" --output "$out" --threads 2 --quiet >"$tmp/$name.out" 2>"$tmp/$name.err" &
  local pid=$!
  sleep "$(echo "$t_ref * $frac" | bc -l)"
  for s in $sigs; do kill -"$s" "$pid" 2>/dev/null; sleep 0.05; done
  wait "$pid"; local rc=$?
  [ "$rc" -eq "$want_rc" ] || fail "$name: exit code $rc after SIG$sigs, expected $want_rc ($(cat "$tmp/$name.err"))"
  [ -f "$out" ] || fail "$name: no output file after the interruption"
  # A process killed while a checkpoint was being applied leaves it for the next open through relmc's driver to
  # finish, which h5py alone would read half made (docs/hdf5-schema.md "Interruption and --resume"): relmc opens it
  # first, as a user is told to.
  "$relmc" info "$out" >/dev/null 2>"$tmp/$name.info.err" || fail "$name: relmc info: $(cat "$tmp/$name.info.err")"
  "$py" "$src/tests/py/check_partial.py" "$out" "$tmp/ref.h5" || fail "$name: partial file check"
  cp "$out" "$tmp/$name.partial.h5"
  "$relmc" run "$study" --output "$out" --threads 2 --resume --quiet >"$tmp/$name.resume.out" 2>"$tmp/$name.resume.err" \
    || fail "$name: --resume exited $?: $(cat "$tmp/$name.resume.err")"
  "$py" "$src/tests/py/compare_results.py" "$tmp/ref.h5" "$out" || fail "$name: resumed file differs from the uninterrupted run"
  echo "ok   $name: exit $rc, resumed to the uninterrupted result"
}

interrupt sigint "INT" 0.4 130
grep -q -- "--resume" "$tmp/sigint.err" || fail "sigint: no hint to --resume on stderr: $(cat "$tmp/sigint.err")"
interrupt sigint_twice "INT INT" 0.4 130
interrupt sigkill "KILL" 0.5 137

# An existing output is never overwritten without --force; the refused run leaves it byte-identical.
cp "$tmp/sigint.partial.h5" "$tmp/existing.h5"
sum0=$(md5sum <"$tmp/existing.h5")
err=$("$relmc" run "$study" --output "$tmp/existing.h5" --quiet 2>&1 >/dev/null); rc=$?
[ "$rc" -eq 2 ] || fail "existing output without --force: exit $rc, expected 2 ($err)"
grep -q -- "--force" <<<"$err" || fail "existing output: message does not mention --force: $err"
[ "$(md5sum <"$tmp/existing.h5")" = "$sum0" ] || fail "existing output without --force: the file changed"
echo "ok   existing output refused: $err"

# --force overwrites it with a complete run (equal to the reference).
"$relmc" run "$study" --output "$tmp/existing.h5" --force --threads 2 --quiet >/dev/null 2>"$tmp/force.err" \
  || fail "--force exited $?: $(cat "$tmp/force.err")"
"$py" "$src/tests/py/compare_results.py" "$tmp/ref.h5" "$tmp/existing.h5" || fail "--force result differs from the reference"
echo "ok   --force overwrote the existing file"

# --resume of a complete file has nothing to do: exit 0, the file unchanged, one line saying so (a run killed after its
# last write, or a requeued job that always resumes, ends cleanly; tests/cli/run_random_kills.sh reaches this).
sum0=$(md5sum <"$tmp/ref.h5")
err=$("$relmc" run "$study" --output "$tmp/ref.h5" --resume --quiet 2>&1 >/dev/null); rc=$?
[ "$rc" -eq 0 ] || fail "--resume of a complete file: exit $rc, expected 0 ($err)"
[ "$(md5sum <"$tmp/ref.h5")" = "$sum0" ] || fail "--resume of a complete file changed it"
grep -q "already complete" <<<"$err" || fail "--resume of a complete file: no message saying so ($err)"
echo "ok   --resume of a complete file leaves it as it is: $err"
# ... but of a complete file of another study it is refused (exit 2), the file unchanged.
other="$tmp/other_study.toml"
sed 's/^seed = .*/seed = 999/' "$study" >"$other"
grep -q "^seed = 999" "$other" || fail "could not make a second study from $study"
err=$("$relmc" run "$other" --output "$tmp/ref.h5" --resume --quiet 2>&1 >/dev/null); rc=$?
[ "$rc" -eq 2 ] || fail "--resume of a complete file of another study: exit $rc, expected 2 ($err)"
[ "$(md5sum <"$tmp/ref.h5")" = "$sum0" ] || fail "--resume with another study changed the file"
echo "ok   --resume of a complete file with another study refused: $err"

# --resume of a missing file is refused and creates nothing.
err=$("$relmc" run "$study" --output "$tmp/missing.h5" --resume --quiet 2>&1 >/dev/null); rc=$?
[ "$rc" -eq 2 ] || fail "--resume of a missing file: exit $rc, expected 2 ($err)"
[ ! -e "$tmp/missing.h5" ] || fail "--resume of a missing file created it"
echo "ok   --resume of a missing file refused: $err"

# --force together with --resume is refused.
err=$("$relmc" run "$study" --output "$tmp/ref.h5" --resume --force --quiet 2>&1 >/dev/null); rc=$?
[ "$rc" -eq 2 ] || fail "--force --resume: exit $rc, expected 2 ($err)"
[ "$(md5sum <"$tmp/ref.h5")" = "$sum0" ] || fail "--force --resume changed the file"
echo "ok   --force with --resume refused: $err"
echo "interrupt/resume: ok"
