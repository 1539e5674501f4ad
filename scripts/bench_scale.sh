#!/usr/bin/env bash
# The whole loop with geometric perception against the swarm's size at constant density
# (issue 18; docs/performance.md, "Geometric perception at scale"): for each robot count N,
# `generate.py scene --robots N --beacons 2 --density D --pucks 5N` (the thesis' 6 robots in
# 25 m^2 and 5 pucks a robot), then `forager bench --mode loop --perception geometric`, and a
# table of the cost per tick and per robot, each row against the first one of the same run.
#
#   scripts/bench_scale.sh [COUNTS] [SECONDS] [DENSITY] [WARMUP] [START]
#       (defaults: 6,12,24,48,96,192 10 0.24 60 nest: measured after 60 simulated seconds, when
#       the swarm has left its start round the nest; START spread: `generate.py scene --start
#       spread`, the robots spread over the arena from the start)
#
# FORAGER (default build/bin/forager) is the binary. The scenes go to a temporary folder.
set -euo pipefail
cd "$(dirname "$0")/.."
COUNTS=${1:-6,12,24,48,96,192}
SECONDS_SIM=${2:-10}
DENSITY=${3:-0.24}
WARMUP=${4:-60}
START=${5:-nest}
FORAGER=${FORAGER:-build/bin/forager}
export EGL_PLATFORM=${EGL_PLATFORM:-surfaceless}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

rows=()
for n in ${COUNTS//,/ }; do
  scene="$tmp/scale_$n.xml"
  python3 models/generate.py scene --robots "$n" --beacons 2 --density "$DENSITY" \
    --pucks $((5 * n)) --start "$START" --out "$scene" > /dev/null
  out=$("$FORAGER" bench --mode loop --perception geometric --no-baseline \
    --seconds "$SECONDS_SIM" --warmup "$WARMUP" "$scene")
  echo "$out" | sed "s/^/  [$n] /"
  rows+=("$n|$out")
done

python3 - "$DENSITY" "$WARMUP" "$START" "${rows[@]}" <<'EOF'
import math, re, sys
density = float(sys.argv[1])
table = []
warmup = sys.argv[2]
start = sys.argv[3]
for row in sys.argv[4:]:
    n, out = row.split("|", 1)
    n = int(n)
    def num(pattern):
        m = re.search(pattern, out)
        return float(m.group(1)) if m else float("nan")
    table.append(dict(n=n, side=math.sqrt(n / density), physics=num(r"physics ([0-9.]+) \|"),
                      sense=num(r"geometric sensing ([0-9.]+)"),
                      tick=num(r"\(([0-9.]+) ms wall, [0-9.]+ ms CPU per tick"),
                      rt=num(r"real-time factor ([0-9.]+)x wall")))
first = table[0]["tick"] / table[0]["n"]
first_sense = table[0]["sense"] / table[0]["n"]
print(f"\ngeometric loop against the swarm's size, {density} robots per m^2, 5 pucks a robot "
      f"(forager bench --mode loop --perception geometric, after {warmup} simulated s, "
      f"robots starting {'round the nest' if start == 'nest' else 'spread over the arena'}):")
print("| robots | arena side, m | physics, ms/tick | sensing, ms/tick | tick, ms | "
      "real-time factor | tick per robot, ms | vs first | sensing per robot, ms | vs first |")
print("|---|---|---|---|---|---|---|---|---|---|")
for r in table:
    per = r["tick"] / r["n"]
    sense = r["sense"] / r["n"]
    print(f"| {r['n']} | {r['side']:.1f} | {r['physics']:.2f} | {r['sense']:.2f} | "
          f"{r['tick']:.2f} | {r['rt']:.1f}x | {per:.3f} | {per / first:.2f}x | "
          f"{sense:.3f} | {sense / first_sense:.2f}x |")
EOF
