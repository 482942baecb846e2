#!/usr/bin/env bash
# Kills at random times (docs/targets.md section 4: an interrupted run resumes to the same bytes): SIGINT, SIGTERM or SIGKILL at a random moment of a run, a third of
# them within its first 0.1 s (while the file is being created). After every kill the output path holds either
# no file (killed before the skeleton was complete; then a plain re-run must start without --force) or a file
# that opens, that `relmc info --verify` accepts, and that `relmc run --resume` completes to the same bytes
# (every dataset outside /checkpoint) as an uninterrupted run. Never a file that nothing can open, and never a
# temporary file left where the output should be.
# RELMC_KILL_TRIALS (default 6) sets the number of trials; RELMC_KILL_SEED the random seed (default: $RANDOM).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/interrupt.toml"
trials="${RELMC_KILL_TRIALS:-6}"
seed="${RELMC_KILL_SEED:-$RANDOM}"
RANDOM=$seed
now() { date +%s.%N; }
t0=$(now)
"$relmc" run "$study" --output "$tmp/ref.h5" --threads 2 --quiet >/dev/null 2>"$tmp/ref.err" || fail "reference run: $(cat "$tmp/ref.err")"
t_ref=$(echo "$(now) - $t0" | bc -l)
printf 'reference run %.2f s; %d trials, seed %d\n' "$t_ref" "$trials" "$seed"
sigs=(INT TERM KILL)
no_file=0; resumed=0
for ((i = 0; i < trials; ++i)); do
  sig=${sigs[$((RANDOM % 3))]}
  if ((i % 3 == 0)); then delay=$(echo "$((RANDOM % 100)) / 1000" | bc -l); else delay=$(echo "$t_ref * $((RANDOM % 1000)) / 1000" | bc -l); fi
  out="$tmp/k$i.h5"
  # Default signal actions, as in a terminal (a shell's background job would otherwise ignore SIGINT).
  env --default-signal=INT,TERM "$relmc" run "$study" --output "$out" --threads 2 --quiet >/dev/null 2>"$tmp/k$i.err" &
  pid=$!
  sleep "$delay"
  kill -"$sig" "$pid" 2>/dev/null
  wait "$pid"; rc=$?
  what=$(printf 'trial %d: SIG%s after %.3f s, exit %d' "$i" "$sig" "$delay" "$rc")
  case "$sig:$rc" in INT:130|TERM:130|TERM:143|KILL:137|*:0) ;; *) fail "$what: unexpected exit code ($(cat "$tmp/k$i.err"))" ;; esac
  ls -a "$tmp" | grep -q "^\.k$i\.h5\.partial$" && [ "$sig" != KILL ] && fail "$what: temporary file left behind"
  if [ ! -e "$out" ]; then
    "$relmc" run "$study" --output "$out" --threads 2 --quiet >/dev/null 2>"$tmp/k$i.rerun.err" \
      || fail "$what: no file, and a plain re-run failed: $(cat "$tmp/k$i.rerun.err")"
    no_file=$((no_file + 1))
  else
    "$relmc" info "$out" --verify >/dev/null 2>"$tmp/k$i.info.err" || fail "$what: info --verify: $(cat "$tmp/k$i.info.err")"
    if [ "$rc" -ne 0 ]; then
      "$relmc" run "$study" --output "$out" --threads 2 --resume --quiet >/dev/null 2>"$tmp/k$i.resume.err" \
        || fail "$what: --resume: $(cat "$tmp/k$i.resume.err")"
      resumed=$((resumed + 1))
    fi
  fi
  "$py" "$src/tests/py/compare_results.py" "$tmp/ref.h5" "$out" >/dev/null || fail "$what: final file differs from the uninterrupted run"
  echo "ok   $what: $([ "$rc" -eq 0 ] && echo complete || echo finished) to the uninterrupted result"
  rm -f "$out"
done
echo "random kills: ok ($trials trials: $resumed resumed, $no_file left no file and re-ran)"
