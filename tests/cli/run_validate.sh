#!/usr/bin/env bash
# relmc validate / relmc run on good and broken study files (docs/targets.md section 4: "A malformed or invalid study file
# gets one clear message naming the file, line and key, and exit code 2; nothing is written"):
#  - every shipped study in studies/ validates (exit 0, "valid study '<name>'");
#  - every file of tests/data/studies/invalid/ is refused by validate with exit 2 and exactly the one-line message
#    its "# expect:" comment gives (path:line:column: [section] key: reason); every 4th file (same parser, kept
#    short for the CI budget) also by run, which must write nothing into its (empty, temporary) working directory;
#  - a shipped study broken at a known line (e out of range; a TOML syntax error) is refused with file:line of that
#    line, and run creates no output file.
set -uo pipefail
relmc="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }

n=0
for f in "$src"/studies/*.toml; do
  out=$("$relmc" validate "$f" 2>&1); rc=$?
  name=$(sed -n 's/^name *= *"\(.*\)".*/\1/p' "$f" | head -1)
  if [ "$rc" -ne 0 ]; then bad "validate $f: exit $rc: $out"; continue; fi
  grep -qF "valid study '$name'" <<<"$out" || bad "validate $f: unexpected output: $out"
  n=$((n + 1))
done
[ "$n" -ge 5 ] || bad "only $n shipped studies validated"
echo "ok   $n shipped studies validate"

# The invalid corpus, run from its parent directory so the messages carry the relative path of the # expect: lines.
mkdir "$tmp/work"
n=0
cd "$src/tests/data/studies" || exit 1
# {models}, {rules} and {forces} in an expected message stand for the registries' names (relmc models --json), comma
# separated.
names() { "$relmc" models --json | /usr/bin/python3 -c "import json, sys; print(', '.join(x['name'] for x in json.load(sys.stdin)['$1']))"; }
models_list="$(names models)"
rules_list="$(names rules)"
forces_list="$(names forces)"
for f in invalid/*.toml; do
  want="relmc: $(sed -n 's/^# expect: //p' "$f" | head -1)"
  want="${want//\{models\}/$models_list}"
  want="${want//\{rules\}/$rules_list}"
  want="${want//\{forces\}/$forces_list}"
  [ "$want" != "relmc: " ] || { bad "$f has no '# expect:' line"; continue; }
  cmds=validate; [ $((n % 4)) -eq 0 ] && cmds="validate run"
  for cmd in $cmds; do
    if [ "$cmd" = run ]; then
      got=$(cd "$tmp/work" && "$relmc" run "$src/tests/data/studies/$f" --quiet 2>&1 >/dev/null); rc=$?
      got=${got//"$src/tests/data/studies/"/}
    else
      got=$("$relmc" validate "$f" 2>&1 >/dev/null); rc=$?
    fi
    [ "$rc" -eq 2 ] || { bad "$cmd $f: exit $rc, expected 2 ($got)"; continue; }
    [ "$got" = "$want" ] || bad "$cmd $f: message
      got:  $got
      want: $want"
  done
  [ -z "$(ls -A "$tmp/work")" ] || { bad "run $f wrote $(ls -A "$tmp/work")"; rm -rf "$tmp/work"/*; }
  n=$((n + 1))
done
cd "$tmp" || exit 1
[ "$n" -ge 20 ] || bad "only $n invalid study files found"
echo "ok   $n invalid study files refused with exit 2 and the expected message (validate; run on every 4th: nothing written)"

# A shipped study broken at a known line.
broken() { # broken DESCRIPTION SED_SCRIPT NEEDLE
  local what="$1" script="$2" needle="$3"
  mkdir -p "$tmp/b" && rm -rf "$tmp/b"/*
  sed "$script" "$src/studies/default.toml" >"$tmp/b/broken.toml"
  local line
  line=$(grep -n "$needle" "$tmp/b/broken.toml" | head -1 | cut -d: -f1)
  [ -n "$line" ] || { bad "$what: sed did not break the file"; return; }
  for cmd in validate run; do
    local got rc
    got=$(cd "$tmp/b" && "$relmc" $cmd broken.toml 2>&1 >/dev/null); rc=$?
    [ "$rc" -eq 2 ] || { bad "$what: $cmd exit $rc, expected 2 ($got)"; continue; }
    [ "$(wc -l <<<"$got")" -eq 1 ] || bad "$what: $cmd message is not one line: $got"
    grep -qE "^relmc: broken\.toml:$line:[0-9]+: " <<<"$got" || bad "$what: $cmd message lacks broken.toml:$line: $got"
    echo "ok   $what ($cmd): $got"
  done
  [ "$(ls -A "$tmp/b")" = "broken.toml" ] || bad "$what: run wrote $(ls -A "$tmp/b")"
}
broken "eccentricity 1.2" 's/^e = \[0.0, 0.1\]/e = [0.0, 1.2]/' '^e = \[0.0, 1.2\]'
broken "syntax error" 's/^i_deg = 51.6/i_deg = = 51.6/' '^i_deg = = 51.6'
broken "misspelt key" 's/^seed = /sed = /' '^sed = '
[ "$fail" -eq 0 ] && echo "validate: ok"
exit $fail
