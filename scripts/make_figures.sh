#!/usr/bin/env bash
# Run the paper studies with a built relmc and draw the figures of docs/figures/ (docs/reproduction.md says what
# each one reproduces).
#
# Usage: scripts/make_figures.sh [RELMC]
#   RELMC        relmc executable (default: $RELMC, else build/relmc)
#   RESULTS_DIR  where the result files go (default: build/figure-results); existing files are overwritten
#   FIGURES_DIR  where the PNG files go (default: docs/figures)
#   PYTHON       a Python 3.11+ with h5py, numpy and matplotlib (default: /usr/bin/python3)
#   THREADS      relmc run --threads (default: relmc's own default)
#
# Run from anywhere; paths are relative to the source directory. Prints each study's wall time and every PNG.
# plot_study.py writes each figure's plotted numbers beside its PNG (PREFIX_KIND.json), which
# tests/cli/figures_current.sh recomputes from this build: commit them with the PNG files.
set -euo pipefail

src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
relmc="${1:-${RELMC:-build/relmc}}"
results="${RESULTS_DIR:-build/figure-results}"
figures="${FIGURES_DIR:-docs/figures}"
python="${PYTHON:-/usr/bin/python3}"

cd "$src"
if [[ ! -x "$relmc" ]]; then
    echo "make_figures.sh: relmc executable '$relmc' not found (build it, or pass its path / set RELMC)" >&2
    exit 2
fi
relmc="$(cd "$(dirname "$relmc")" && pwd)/$(basename "$relmc")"
mkdir -p "$results" "$figures"
threads=()
[[ -n "${THREADS:-}" ]] && threads=(--threads "$THREADS")

# study name and the figure kinds that go into docs/figures (plot_study.py --figures)
studies=(
    "zhang2002_fig3 tracks,sweep,error_vs_time"
    "hou2012_rules drift,tracks"
    "separation_sweep sweep"
    "eccentricity_sweep sweep,drift"
)

for entry in "${studies[@]}"; do
    read -r name kinds <<<"$entry"
    out="$results/$name.h5"
    start=$(date +%s%N)
    "$relmc" run "studies/$name.toml" --output "$out" --force --quiet ${threads[@]+"${threads[@]}"} \
        >"$results/$name.log"
    end=$(date +%s%N)
    ms=$(( (end - start) / 1000000 ))
    printf '%s: relmc run %d.%01d s (summary table in %s)\n' "$name" $((ms / 1000)) $((ms % 1000 / 100)) \
        "$results/$name.log"
    "$python" scripts/plot_study.py "$out" --out "$figures" --figures "$kinds"
done

# The LEO truth ladder (README "Which model to use where"): studies/leo_truth_ladder.toml and the four lower rungs
# truth_ladder.py writes from it, 1728 samples each (~1.5 min on 2 cores); the Markdown tables go to a file.
start=$(date +%s%N)
"$python" scripts/truth_ladder.py "$relmc" --results "$results/leo_truth_ladder" \
    --figure "$figures/leo_truth_ladder.png" ${THREADS:+--threads "$THREADS"} >"$results/leo_truth_ladder.md"
end=$(date +%s%N)
ms=$(( (end - start) / 1000000 ))
printf 'leo_truth_ladder: 5 rungs %d.%01d s (tables in %s)\n' $((ms / 1000)) $((ms % 1000 / 100)) \
    "$results/leo_truth_ladder.md"
echo "$figures/leo_truth_ladder.png"

# The LEO drag assessment (README "Which model to use where"): studies/leo_drag_assessment.toml and the three variants
# drag_assessment.py writes from it (derivatives gauss / fit, truth J2 + drag / 20 x 20 field + drag), 1296 samples
# each; the Markdown tables go to a file.
start=$(date +%s%N)
"$python" scripts/drag_assessment.py "$relmc" --results "$results/leo_drag_assessment" \
    --figure "$figures/leo_drag_assessment.png" ${THREADS:+--threads "$THREADS"} >"$results/leo_drag_assessment.md"
end=$(date +%s%N)
ms=$(( (end - start) / 1000000 ))
printf 'leo_drag_assessment: 4 runs %d.%01d s (tables in %s)\n' $((ms / 1000)) $((ms % 1000 / 100)) \
    "$results/leo_drag_assessment.md"
echo "$figures/leo_drag_assessment.png"

# Hou sec. 4 control studies (docs/hou-control.md): four single-sample runs of 5000 revolutions, ~10 s each, and
# the 32-sample Monte Carlo (~2 min on 2 cores).
for name in hou2012_control hou2012_control_free hou2012_control_moon hou2012_control_moon_free hou2012_control_mc; do
    start=$(date +%s%N)
    "$relmc" run "studies/$name.toml" --output "$results/$name.h5" --force --quiet ${threads[@]+"${threads[@]}"} \
        >"$results/$name.log"
    end=$(date +%s%N)
    ms=$(( (end - start) / 1000000 ))
    printf '%s: relmc run %d.%01d s (summary table in %s)\n' "$name" $((ms / 1000)) $((ms % 1000 / 100)) \
        "$results/$name.log"
done
"$python" scripts/plot_control.py "$results" --out "$figures"
