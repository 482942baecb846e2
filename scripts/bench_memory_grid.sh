#!/usr/bin/env bash
# Peak resident memory against the time grid (docs/targets.md section 3, memory: O(threads x batch), bounded by design). Runs studies/default.toml with
# [time] points_per_orbit = 64 (321 points), 1000 (5001 points) and 4000 (20001 points) under
# /usr/bin/time -f "%e %M" and prints one line each: points, wall seconds, peak RSS [MB], relmc's own estimate;
# then checks that `relmc validate` refuses samples = 10^12 (exit 2) at once. Targets: 5001 points under 1 GB,
# 20001 points run to completion. Writes results/bench/memory_grid.json.
#
# Usage: scripts/bench_memory_grid.sh [RELMC]   (THREADS, default 2; POINTS, default "64 1000 4000")
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
relmc="$(readlink -f "${1:-${RELMC:-$src/build/relmc}}")"
threads="${THREADS:-2}"
out="${OUT:-$src/results/bench/memory_grid.json}"
mkdir -p "$(dirname "$out")"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
echo "[" > "$out.tmp"
first=1
for ppo in ${POINTS:-64 1000 4000}; do
  sed "s/^points_per_orbit = 64/points_per_orbit = $ppo/; s|^path = .*|path = \"$tmp/d$ppo.h5\"|" \
    "$src/studies/default.toml" > "$tmp/d$ppo.toml"
  est=$("$relmc" validate "$tmp/d$ppo.toml" | sed -n 's/^  needs: *estimated peak memory \([0-9]*\) MB.*/\1/p')
  /usr/bin/time -f "%e %M" -o "$tmp/time" "$relmc" run "$tmp/d$ppo.toml" --threads "$threads" --quiet > /dev/null
  read -r secs kb < "$tmp/time"
  points=$((5 * ppo + 1))
  printf 'points %6d: %8.1f s, peak RSS %7.1f MB (estimate %s MB), complete\n' "$points" "$secs" "$(echo "$kb / 1000" | bc -l)" "$est"
  [ $first -eq 1 ] || echo "," >> "$out.tmp"; first=0
  printf '  {"points": %d, "seconds": %s, "peak_rss_kB": %d, "estimate_MB": %s, "threads": %d}' "$points" "$secs" "$kb" "$est" "$threads" >> "$out.tmp"
done
echo "" >> "$out.tmp"; echo "]" >> "$out.tmp"; mv "$out.tmp" "$out"
sed "s/^samples = 512 .*/samples = 1000000000000/; s|^path = .*|path = \"$tmp/big.h5\"|" "$src/studies/default.toml" > "$tmp/big.toml"
set +e
t0=$(date +%s.%N); msg=$("$relmc" validate "$tmp/big.toml" 2>&1 >/dev/null); rc=$?; t1=$(date +%s.%N)
set -e
printf 'samples = 10^12: validate exit %d after %.2f s: %s\n' "$rc" "$(echo "$t1 - $t0" | bc -l)" "$msg"
echo "wrote $out"
