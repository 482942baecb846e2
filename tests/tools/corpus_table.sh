#!/usr/bin/env bash
# The in-tree bad-input corpus in the probe's form: tests/tools/corpus_table.sh RELMC SRC prints a Markdown table
# of, per corpus, how many inputs were tried and how each ended: a clean exit 2 (one line on stderr, nothing
# written), a crash (a signal exit other than a timeout, or a sanitizer report), a hang (killed after 20 s), a wrong
# exit code (or a message of more than one line), a partial file (anything written where the run would write), or a
# corrupt one (a written result file that `relmc info --verify` refuses). Corpora: every study of
# tests/data/studies/invalid/ through `relmc validate` and through `relmc run` (in an empty directory, its default
# output and an explicit --output), every case of tests/cli/bad_input.sh (its commands, replayed), and the path and
# file cases of tests/cli/run_input_holes.sh (files outside the run's directory, so "partial file" counts only what a
# run writes there).
set -uo pipefail
relmc="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
declare -A tried clean crash hang wrong partial corrupt
# Virtual memory per command (a build that reads /dev/zero without bound would otherwise take the machine's memory);
# unlimited for a sanitizer build, whose shadow memory needs terabytes of address space.
vmem=8000000
"$relmc" --version | grep -q "sanitize=ON" && vmem=unlimited
corpora=()
# classify CORPUS COMMAND...: run it in an empty directory and count how it ended.
classify() {
  local corpus="$1"; shift
  [[ " ${corpora[*]} " == *" $corpus "* ]] || { corpora+=("$corpus"); tried[$corpus]=0; clean[$corpus]=0; crash[$corpus]=0
    hang[$corpus]=0; wrong[$corpus]=0; partial[$corpus]=0; corrupt[$corpus]=0; }
  local work="$tmp/w"; rm -rf "$work"; mkdir "$work"
  local err rc t0 t1
  # SIGTERM at 20 s, SIGKILL 5 s later (a process that ignores the first SIGTERM would otherwise never end); a
  # command still running at 20 s is a hang, whatever its exit code then.
  t0=$(date +%s)
  err=$(cd "$work" && ulimit -v "$vmem" && timeout -k 5 20 "$@" 2>&1 >/dev/null); rc=$?
  t1=$(date +%s)
  tried[$corpus]=$((tried[$corpus] + 1))
  local written; written=$(ls -A "$work")
  if [ "$rc" -eq 124 ] || [ $((t1 - t0)) -ge 20 ]; then hang[$corpus]=$((hang[$corpus] + 1)); echo "hang ($rc): $*" >&2
  elif [ "$rc" -ge 128 ] || grep -qE "Sanitizer|runtime error:" <<<"$err"; then crash[$corpus]=$((crash[$corpus] + 1)); echo "crash ($rc): $*: $err" >&2
  elif [ -n "$written" ]; then
    local bad=0 f
    for f in "$work"/*.h5; do [ -e "$f" ] && ! "$relmc" info "$f" --verify >/dev/null 2>&1 && bad=1; done
    if [ "$bad" -eq 1 ]; then corrupt[$corpus]=$((corrupt[$corpus] + 1)); else partial[$corpus]=$((partial[$corpus] + 1)); fi
    echo "wrote $written: $*" >&2
  elif [ "$rc" -ne 2 ] || [ "$(wc -l <<<"$err")" -ne 1 ]; then wrong[$corpus]=$((wrong[$corpus] + 1)); echo "exit $rc: $*: $err" >&2
  else clean[$corpus]=$((clean[$corpus] + 1)); fi
}
for f in "$src"/tests/data/studies/invalid/*.toml; do
  classify "invalid studies: validate" "$relmc" validate "$f"
  classify "invalid studies: run" "$relmc" run "$f" --quiet
  classify "invalid studies: run --output" "$relmc" run "$f" --output out.h5 --quiet
done
# bad_input.sh's cases: its variable set-up and expect lines, with expect replaced by classify.
expect() { shift 2; classify "tests/cli/bad_input.sh" "$@"; }
awk '/^expect\(\) \{/ {skip = 1} skip && /^\}/ {skip = 0; next} !skip && !/^exit / && !/^set / && !/^relmc=/' \
  "$src/tests/cli/bad_input.sh" > "$tmp/cases.sh"
relmc_bin="$relmc"
# shellcheck disable=SC1091
relmc="$relmc_bin" fail=0 source "$tmp/cases.sh"
relmc="$relmc_bin"
# Paths and files (tests/cli/run_input_holes.sh's kinds): non-regular and oversized study files, empty --output and
# --shard, symlink loops and dangling links as the output, --resume onto what is not a whole relmc result file.
study="$src/tests/data/studies/e2e/readback.toml"
files="$tmp/files"; mkdir "$files"
mkfifo "$files/fifo"
head -c $((17 * 1024 * 1024)) /dev/zero | tr '\0' '#' > "$files/big.toml"
ln -s "$files/loop1.h5" "$files/loop2.h5"; ln -s "$files/loop2.h5" "$files/loop1.h5"
ln -s "$files/nowhere/x.h5" "$files/dangling.h5"
echo "not hdf5" > "$files/text.h5"; : > "$files/empty.h5"
/usr/bin/python3 -c 'import h5py, sys; h5py.File(sys.argv[1], "w")["x"] = [1]' "$files/foreign.h5"
(cd "$tmp" && "$relmc" run "$study" --output "$files/good.h5" --quiet >/dev/null 2>&1)
cp "$files/good.h5" "$files/short.h5"; truncate -s -1 "$files/short.h5"
c="paths and files"
for f in /dev/zero /dev/urandom "$files/fifo" "$files/big.toml"; do
  classify "$c" "$relmc" validate "$f"
  classify "$c" "$relmc" run "$f" --quiet
done
classify "$c" "$relmc" info "$files/fifo"
classify "$c" "$relmc" info "$files/text.h5"
classify "$c" "$relmc" info "$files/foreign.h5"
classify "$c" "$relmc" run "$study" --output "" --quiet
classify "$c" "$relmc" run "$study" --shard "" --quiet
for f in loop1.h5 dangling.h5; do
  classify "$c" "$relmc" run "$study" --output "$files/$f" --quiet
  classify "$c" "$relmc" run "$study" --output "$files/$f" --resume --quiet
done
for f in text.h5 empty.h5 foreign.h5 short.h5; do
  classify "$c" "$relmc" run "$study" --output "$files/$f" --resume --quiet
done
echo "| corpus | tried | clean exit 2 | crash | hang | wrong exit | partial file | corrupt |"
echo "|---|---|---|---|---|---|---|---|"
for c in "${corpora[@]}"; do
  echo "| $c | ${tried[$c]} | ${clean[$c]} | ${crash[$c]} | ${hang[$c]} | ${wrong[$c]} | ${partial[$c]} | ${corrupt[$c]} |"
done
