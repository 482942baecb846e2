#!/usr/bin/env bash
# Studies a machine cannot hold (docs/targets.md sections 3 and 4): `validate` and `run` print the estimated memory and output
# size and refuse with exit 2 and one line naming what to change - a study needing more memory than there is
# (a huge trajectory request), one whose output exceeds the free disk (samples = 10^12) - before writing
# anything; the default study is accepted and its estimate printed.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
base="$src/studies/default.toml"
sed "s/^samples = 512 .*/samples = 1000000000000/; s|^path = .*|path = \"$tmp/big.h5\"|" "$base" > "$tmp/big.toml"
sed "s/^points_per_orbit = 64/points_per_orbit = 20000/; s/^trajectories = 16 .*/trajectories = 512\ntrajectories_of = \"all\"/; s|^path = .*|path = \"$tmp/mem.h5\"|" "$base" > "$tmp/mem.toml"
sed "s|^path = .*|path = \"$tmp/ok.h5\"|" "$base" > "$tmp/ok.toml"
for cmd in validate run; do
  for case in big:"samples" mem:"trajectories"; do
    name=${case%%:*}; key=${case#*:}
    err=$("$relmc" $cmd "$tmp/$name.toml" 2>&1 >/dev/null | grep -v "^relmc: estimated"); rc=${PIPESTATUS[0]}
    [ "$rc" -eq 2 ] || fail "$cmd $name: exit $rc, expected 2: $err"
    [ "$(wc -l <<<"$err")" -eq 1 ] || fail "$cmd $name: not one line: $err"
    grep -q "$key" <<<"$err" || fail "$cmd $name: the message does not name $key: $err"
    [ ! -e "$tmp/$name.h5" ] || fail "$cmd $name: a file was written"
    echo "ok   $cmd $name refused: $err"
  done
done
out=$("$relmc" validate "$tmp/ok.toml" 2>&1) || fail "default study refused: $out"
grep -q "estimated peak memory" <<<"$out" || fail "validate prints no estimate: $out"
echo "ok   default study accepted: $(grep needs: <<<"$out")"
echo "resource refusal: ok"
