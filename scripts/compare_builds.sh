#!/usr/bin/env bash
# Bit identity of two relmc builds over the default and paper studies: runs every studies/*.toml with each
# executable and compares the two result files of each study dataset by dataset, byte for byte
# (tests/py/compare_results.py: every dataset, attribute and the checkpoint state; only the wall-clock stamps and
# engine_commit, which names the source commit, may differ). For a change that must not move a bit (a folder
# move, a split of a file, a reformat): build the commit before and the commit after, then
#
# Usage: scripts/compare_builds.sh RELMC_BEFORE RELMC_AFTER [STUDY.toml ...]
#   STUDY.toml   the studies to run (default: every studies/*.toml)
#   OUT_DIR      where the result files go (default: a temporary directory, removed at the end)
#   THREADS      relmc run --threads (default: relmc's own; results do not depend on it, README "Building")
# Exit 0 when every study's files are identical; otherwise prints each difference and exits 1. Prints each study's
# dataset count and wall time.
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if (( $# < 2 )); then sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 2; fi
before="$(realpath "$1")"; after="$(realpath "$2")"; shift 2
studies=("$@")
(( ${#studies[@]} )) || studies=("$src"/studies/*.toml)
py=/usr/bin/python3
out="${OUT_DIR:-}"
if [[ -z "$out" ]]; then out="$(mktemp -d)"; trap 'rm -rf "$out"' EXIT; fi
mkdir -p "$out"
threads=()
[[ -n "${THREADS:-}" ]] && threads=(--threads "$THREADS")
failed=0
for study in "${studies[@]}"; do
    name="$(basename "$study" .toml)"
    for side in before after; do
        exe="$before"; [[ $side == after ]] && exe="$after"
        start=$(date +%s)
        "$exe" run "$study" --output "$out/$name.$side.h5" --force --quiet ${threads[@]+"${threads[@]}"} >/dev/null
        echo "compare_builds: $name ($side) $(( $(date +%s) - start )) s"
    done
    "$py" "$src/tests/py/compare_results.py" --ignore-attribute engine_commit \
        "$out/$name.before.h5" "$out/$name.after.h5" || failed=$((failed + 1))
done
echo "compare_builds: ${#studies[@]} studies, $failed with differences"
(( failed == 0 ))
