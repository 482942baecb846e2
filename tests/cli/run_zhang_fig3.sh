#!/usr/bin/env bash
# Zhang et al. 2002 Fig. 3 through relmc run (docs/targets.md section 1): on a shortened copy of studies/zhang2002_fig3.toml
# (same physics, 4 orbits), the zhang_circle design has no along-track drift, the hill_circle design drifts, more
# so at larger track radius (10, 150, 1000 km), quadratically. Numbers and tolerances: tests/py/check_orderings.py.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/zhang2002_fig3_short.toml"
"$relmc" validate "$src/studies/zhang2002_fig3.toml" >/dev/null || fail "studies/zhang2002_fig3.toml does not validate"
"$relmc" run "$study" --output "$tmp/z.h5" --quiet >"$tmp/run.out" 2>"$tmp/run.err" || fail "run exited $?: $(cat "$tmp/run.err")"
"$py" "$src/tests/py/check_orderings.py" zhang "$tmp/z.h5" || fail "Zhang Fig. 3 orderings"
