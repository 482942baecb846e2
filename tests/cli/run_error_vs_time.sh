#!/usr/bin/env bash
# Every error_vs_time statistic of the default study's layout (10 rules x 6 models, e = 0 and 0.1 swept, 5 orbits
# at 64 points), recomputed from the per-sample errors of a run that stores every sample's trajectory
# (tests/py/check_error_vs_time.py: pooled and per sweep point, every quantile within the root attribute
# quantile_relative_accuracy <= 1 % of the exact order statistic); the summary tables, pooled and per sweep point,
# against their rows (tests/py/check_summaries.py). 40 draws per sweep point instead of 512 keep the file small;
# the J2 rules' invalid circular sweep point and their fast deputies (errors up to ~1e7 m beside ~1e2 m) are kept.
# Both checks must refuse a copy with one stored quantile 2 % off.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
sed 's/^samples = 512 .*/samples = 40/; s/^trajectories = 16 .*/trajectories = 40\ntrajectories_of = "all"/' "$src/studies/default.toml" \
    > "$tmp/all.toml"
"$relmc" run "$tmp/all.toml" --output "$tmp/all.h5" --quiet >"$tmp/run.out" 2>&1 ||
    fail "run exited $?: $(tail -3 "$tmp/run.out")"
"$py" "$src/tests/py/check_error_vs_time.py" "$tmp/all.h5" || fail "error_vs_time vs the stored errors"
"$py" "$src/tests/py/check_summaries.py" "$tmp/all.h5" || fail "summaries vs rows"
for what in pooled by_sweep_point summary; do
    cp "$tmp/all.h5" "$tmp/mutated.h5"
    "$py" - "$tmp/mutated.h5" "$what" <<'PY' || fail "could not mutate the copy ($what)"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    g = f["/results/j2_rule2/yamanaka_ankersen/error_vs_time/position_error"]
    if sys.argv[2] == "pooled":
        d = g["p25"]
        v = d[()]
        v[-1] *= 1.02
    elif sys.argv[2] == "by_sweep_point":
        d = g["by_sweep_point/p75"]
        v = d[()]
        v[1, 100] *= 1.02
    else:
        d = f["/results/given/cw/summary_by_sweep_point"]
        v = d[()]
        v["p5"][1] *= 1.02
    d[...] = v
PY
    check=check_error_vs_time.py
    [ "$what" = summary ] && check=check_summaries.py
    if "$py" "$src/tests/py/$check" "$tmp/mutated.h5" >"$tmp/mutated.out"; then
        fail "$check accepted a $what quantile 2 % off"
    fi
done
echo "error_vs_time: ok"
