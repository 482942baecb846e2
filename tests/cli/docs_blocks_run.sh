#!/usr/bin/env bash
# The code blocks of README.md, docs/studies.md and docs/hdf5-schema.md run as written (tests/py/check_doc_blocks.py):
# Python recipes on the default study's file and on a file with a sweep, the README's relmc commands, every study
# block through relmc validate, the README's default study equal to studies/default.toml. The schema's "Recipes"
# are run_sample_inputs.sh's (tests/py/check_recipes.py), its Octave block tests/octave/run_octave_readback.sh's.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
"$relmc" run "$src/studies/default.toml" --output "$tmp/default.h5" --quiet >"$tmp/default.out" 2>&1 ||
    fail "run default exited $?: $(tail -3 "$tmp/default.out")"
"$relmc" run "$src/tests/data/studies/e2e/inputs.toml" --output "$tmp/inputs.h5" --quiet >"$tmp/inputs.out" 2>&1 ||
    fail "run inputs exited $?: $(tail -3 "$tmp/inputs.out")"
"$py" "$src/tests/py/check_doc_blocks.py" "$relmc" "$src" "$tmp/default.h5" "$tmp/inputs.h5" || fail "doc blocks"
echo "doc blocks: ok"
