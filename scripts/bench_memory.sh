#!/usr/bin/env bash
# Peak resident memory of a large study without trajectories (SPEC section 7: 1e6 samples under 500 MB peak RSS).
#
# Runs bench/studies/memory_1e6.toml with `relmc run` under /usr/bin/time -f "%e %M" (wall seconds, peak RSS in kB)
# and writes results/bench/memory.json: {samples, seconds, peak_rss_kB, threads, study, ...}.
#
# Usage: scripts/bench_memory.sh [RELMC]
#   RELMC    relmc executable (default: $RELMC, else build/relmc)
#   SAMPLES  override the study's sample count (default: the file's 1000000), e.g. SAMPLES=100000
#   THREADS  relmc run --threads (default: 2, the SPEC machine)
#   OUT      JSON output (default: results/bench/memory.json)
set -euo pipefail

src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$src"
relmc="${1:-${RELMC:-build/relmc}}"
threads="${THREADS:-2}"
out="${OUT:-results/bench/memory.json}"
study_src="bench/studies/memory_1e6.toml"
if [[ ! -x "$relmc" ]]; then
    echo "bench_memory.sh: relmc executable '$relmc' not found (build it, or pass its path / set RELMC)" >&2
    exit 2
fi
mkdir -p "$(dirname "$out")"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

study="$study_src"
if [[ -n "${SAMPLES:-}" ]]; then
    study="$tmp/memory.toml"
    sed -E "s/^samples = [0-9]+/samples = ${SAMPLES}/" "$study_src" > "$study"
fi
samples="$(sed -nE 's/^samples = ([0-9]+).*/\1/p' "$study")"

echo "bench_memory: $samples samples, $threads threads ($study_src)"
/usr/bin/time -f "%e %M" -o "$tmp/time" "$relmc" run "$study" --output "$tmp/memory.h5" --threads "$threads" \
    --quiet > "$tmp/summary.txt"
read -r seconds rss_kb < "$tmp/time"
file_kb="$(du -k "$tmp/memory.h5" | cut -f1)"

cat > "$out" <<EOF
{
  "study": "$study_src",
  "samples": $samples,
  "threads": $threads,
  "trajectories": 0,
  "seconds": $seconds,
  "peak_rss_kB": $rss_kb,
  "result_file_kB": $file_kb,
  "measured_with": "/usr/bin/time -f '%e %M' relmc run --threads $threads",
  "date": "$(date -u +%Y-%m-%dT%H:%M:%SZ)"
}
EOF
echo "bench_memory: $samples samples in $seconds s, peak RSS $((rss_kb / 1024)) MB (result file $((file_kb / 1024)) MB) -> $out"
