#!/usr/bin/env bash
# Batch throughput: the same small batch (thesis SI scene, RUNS runs of PUCKS pucks) with
# --jobs 1 and then --jobs 2, in one session, and the ratio of their runs per hour.
# Usage: scripts/bench_batch.sh [RUNS] [PUCKS]   (default 4 runs of 3 pucks)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-4}
pucks=${2:-3}
export EGL_PLATFORM=surfaceless
dir=$(mktemp -d /tmp/forager-bench-batch.XXXXXX)
trap 'rm -rf "$dir"' EXIT
declare -A per_hour
for jobs in 1 2; do
  start=$(date +%s.%N)
  build/bin/forager batch --scene models/thesis_si.xml --runs "$runs" --jobs "$jobs" --seed 1 \
    --pucks "$pucks" --max-time 1800 --out "$dir/jobs$jobs" > "$dir/jobs$jobs.log" 2>&1 ||
    echo "  (batch exit status $?: see its runs)"
  end=$(date +%s.%N)
  per_hour[$jobs]=$(awk -v n="$runs" -v a="$start" -v b="$end" 'BEGIN { print n * 3600 / (b - a) }')
  awk -v j="$jobs" -v n="$runs" -v a="$start" -v b="$end" -v h="${per_hour[$jobs]}" \
    'BEGIN { printf "--jobs %d: %d runs in %.1f s wall = %.1f runs per hour\n", j, n, b - a, h }'
  grep -c '"status": "complete"' "$dir"/jobs"$jobs"/thesis_si/run_*/run.json | \
    awk -F: '{ n += $2 } END { printf "  complete: %d\n", n }'
done
awk -v a="${per_hour[1]}" -v b="${per_hour[2]}" \
  'BEGIN { printf "ratio --jobs 2 / --jobs 1: %.2fx (target >= 1.7x)\n", b / a }'
