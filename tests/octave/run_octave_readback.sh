#!/usr/bin/env bash
# Octave 7 (Debian) reads a relmc result file with its own `load`: runs a small study and tests/octave/read_result.m
# on the file (time grid, error-vs-time statistics, constants, study text, trajectories), then docs/hdf5-schema.md's
# Octave block (headless plot, attributes through scripts/relmc_attribute.m). Registered in ctest only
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
# docs/hdf5-schema.md's Octave block as written, from a directory laid out like the source tree (scripts/, result.h5):
# it plots headless into p90.png (gnuplot-nox, fonts-freefont-otf: scripts/install-deps.sh) and reads attributes
# through scripts/relmc_attribute.m, whose values must equal h5py's bit for bit.
mkdir "$tmp/doc" && ln -s "$src/scripts" "$tmp/doc/scripts" && cp "$tmp/r.h5" "$tmp/doc/result.h5"
awk '/^## Octave/{s=1} s && /^```octave/{b=1; next} b && /^```/{exit} b' "$src/docs/hdf5-schema.md" >"$tmp/doc/block.m"
[ "$(wc -l <"$tmp/doc/block.m")" -ge 10 ] || fail "no Octave block in docs/hdf5-schema.md"
want=$(/usr/bin/python3 -c 'import h5py, sys; f = h5py.File(sys.argv[1], "r"); print("attributes:", "%.17g" % f.attrs["quantile_relative_accuracy"], f["/time/t"].attrs["units"], ",".join(f.attrs["rules"]))' "$tmp/r.h5") ||
    fail "h5py could not read the attributes"
(cd "$tmp/doc" && "$octave" --no-gui --no-window-system -q --eval \
    "source('block.m'); printf('attributes: %.17g %s %s\n', bound, t_units, strjoin(rules', ',')); assert(isequal(size(r, 1), 3))") \
    >"$tmp/doc.out" 2>&1 || fail "the documented Octave block: $(grep -v '^warning' "$tmp/doc.out" | head -5)"
got=$(grep '^attributes: ' "$tmp/doc.out")
[ "$got" = "$want" ] || fail "relmc_attribute read '$got', h5py '$want'"
head -c 8 "$tmp/doc/p90.png" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" && [ "$(stat -c %s "$tmp/doc/p90.png")" -gt 2000 ] ||
    fail "the documented Octave block wrote no PNG headless"
echo "octave docs block: $got, p90.png $(stat -c %s "$tmp/doc/p90.png") bytes"
echo "octave readback: ok"
