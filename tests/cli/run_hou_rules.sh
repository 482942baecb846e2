#!/usr/bin/env bash
# Hou et al. 2012 sec. 3, Figs 1-7 through relmc run (docs/targets.md section 1): on a shortened copy of
# studies/hou2012_rules.toml (same chief, deputy, rules, constants, J2 truth; 20 revolutions), the measured drift
# rates agree with first-order J2 theory of each rule's initial state, and rule 2 + compensation < rule 1 +
# compensation < rule 1 < Lawden for the drift of Delta(M + omega); Delta Omega and Delta M as Hou describes.
# Numbers and tolerances: tests/py/check_orderings.py.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/hou2012_rules_short.toml"
"$relmc" validate "$src/studies/hou2012_rules.toml" >/dev/null || fail "studies/hou2012_rules.toml does not validate"
"$relmc" run "$study" --output "$tmp/h.h5" --quiet >"$tmp/run.out" 2>"$tmp/run.err" || fail "run exited $?: $(cat "$tmp/run.err")"
"$py" "$src/tests/py/check_orderings.py" hou "$study" "$tmp/h.h5" || fail "Hou sec. 3 drift checks"
