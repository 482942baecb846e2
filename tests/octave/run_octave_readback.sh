#!/usr/bin/env bash
# Octave 7 (Debian) reads a relmc result file with its own `load`: runs a small study and tests/octave/read_result.m
# on the file (time grid, error-vs-time statistics, constants, study text, trajectories). Registered in ctest only
# when an octave executable is found (tests/CMakeLists.txt). Arguments: relmc executable, source dir, octave.
set -uo pipefail
relmc="$1"; src="$2"; octave="$3"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
study="$src/tests/data/studies/e2e/inputs.toml"
"$relmc" run "$study" --output "$tmp/r.h5" --quiet >"$tmp/run.out" 2>"$tmp/run.err" || fail "run exited $?: $(cat "$tmp/run.err")"
# inputs.toml: 2 orbits x 32 points per orbit + 1 = 65 time points, 24 stored trajectories.
"$octave" --no-gui --no-window-system -q \
    --eval "addpath('$src/tests/octave'); read_result('$tmp/r.h5', 'given', 'cw', 65, 24)" >"$tmp/oct.out" 2>&1 ||
    fail "octave: $(grep -v '^warning\|^ *#\|major:\|minor:' "$tmp/oct.out" | head -5)"
grep "read_result:" "$tmp/oct.out"
echo "octave readback: ok"
