#!/usr/bin/env bash
# Peak resident memory of a large study without trajectories (docs/targets.md section 3: 1e6 samples under 500 MB peak RSS).
#
# Runs bench/studies/memory_1e6.toml with `relmc run` under /usr/bin/time -f "%e %M" (wall seconds, peak RSS in kB)
# and writes results/bench/memory.json: {samples, seconds, peak_rss_kB, threads, study, ...}, after a run of the same
# study at SMALL_SAMPLES (default 1e4) samples whose peak RSS goes beside it (small_samples, small_peak_rss_kB).
#
# Usage: scripts/bench_memory.sh [RELMC]
#   RELMC    relmc executable (default: $RELMC, else build/relmc)
#   SAMPLES  override the study's sample count (default: the file's 1000000), e.g. SAMPLES=100000
#   THREADS  relmc run --threads (default: 2, the 2-core target machine)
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

# The same study at a small sample count first: the ratio of the two peaks shows what grows with the sample count.
small="${SMALL_SAMPLES:-10000}"
sed -E "s/^samples = [0-9]+/samples = ${small}/" "$study_src" > "$tmp/small.toml"
/usr/bin/time -f "%e %M" -o "$tmp/time_small" "$relmc" run "$tmp/small.toml" --output "$tmp/small.h5" \
    --threads "$threads" --quiet > /dev/null
read -r small_seconds small_rss_kb < "$tmp/time_small"
rm -f "$tmp/small.h5"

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
  "small_samples": $small,
  "small_seconds": $small_seconds,
  "small_peak_rss_kB": $small_rss_kb,
  "relmc_version": "$("$relmc" --version | head -1)",
  "measured_with": "/usr/bin/time -f '%e %M' relmc run --threads $threads",
  "date": "$(date -u +%Y-%m-%dT%H:%M:%SZ)"
}
EOF
echo "bench_memory: $samples samples in $seconds s, peak RSS $((rss_kb / 1024)) MB (result file" \
    "$((file_kb / 1024)) MB; $small samples: $((small_rss_kb / 1024)) MB) -> $out"
