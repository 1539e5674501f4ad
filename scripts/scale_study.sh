#!/usr/bin/env bash
# Priority-based HSI against the swarm alone as the swarm grows (issue 18, docs/scale.md): for
# each robot count N, a scene made by `generate.py scene --robots N --beacons 2 --density D`
# with the thesis' proportions (10 pucks to forage per 6 robots, N / 2 pucks at the source),
# RUNS runs with HSI and RUNS with SI (`--approach si`, same scene and seeds), geometric
# perception. Writes OUT/scenes/, OUT/N<N>/{hsi,si}/ (forager batches), OUT/N<N>/report/ (both
# approaches in one forager report), OUT/table.md, and OUT/scale.png (gnuplot: total time and
# time per deposit against the swarm's size, mean and sd; data in OUT/scale_{hsi,si}.dat).
#
#   scripts/scale_study.sh [OUT] [COUNTS] [RUNS] [JOBS] [DENSITY]
#       (defaults: results/scale 6,12 5 2 0.24)
#
# FORAGER (default build/bin/forager) is the binary; finished runs are resumed, not re-run.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-results/scale}
COUNTS=${2:-6,12}
RUNS=${3:-5}
JOBS=${4:-2}
DENSITY=${5:-0.24}
FORAGER=${FORAGER:-build/bin/forager}
export EGL_PLATFORM=${EGL_PLATFORM:-surfaceless}
mkdir -p "$OUT/scenes"
cp -r models/simbot models/params "$OUT/scenes/"

for n in ${COUNTS//,/ }; do
  scene="$OUT/scenes/scale_$n.xml"
  pucks=$(((10 * n + 5) / 6))
  at_source=$(((n + 1) / 2))
  [ "$at_source" -lt 3 ] && at_source=3
  python3 models/generate.py scene --robots "$n" --beacons 2 --density "$DENSITY" \
    --pucks "$pucks" --at-source "$at_source" --out "$scene" > /dev/null
  # The scene's includes and parameter file, next to it, so that the set is self-contained.
  sed -i -e "s|file=\"[^\"]*simbot/simbot_classes.xml\"|file=\"simbot/simbot_classes.xml\"|" \
    -e "s|data=\"[^\"]*params/simbot.json\"|data=\"params/simbot.json\"|" "$scene"
  for approach in hsi si; do
    echo "== $n robots, $approach"
    "$FORAGER" batch --scene "$scene" --runs "$RUNS" --jobs "$JOBS" --seed 1 --approach "$approach" \
      --perception geometric --max-time 14400 --timeout 7200 --out "$OUT/N$n/$approach" ||
      [ $? -le 3 ]
  done
  "$FORAGER" report "$OUT/N$n/hsi" "$OUT/N$n/si" --out "$OUT/N$n/report" > /dev/null
done

# The table and the plot's data: every count done so far in OUT (a later call with other
# COUNTS adds rows).
python3 - "$OUT" <<'EOF'
import csv, os, re, sys
out = sys.argv[1]
counts = sorted(int(m.group(1)) for d in os.listdir(out)
                if (m := re.fullmatch(r"N(\d+)", d)) and
                os.path.exists(os.path.join(out, d, "report", "summary.csv")))
lines = ["| robots | pucks | HSI total time, min | SI total time, min | HSI / SI | "
         "HSI time per deposit, min | SI time per deposit, min |", "|---|---|---|---|---|---|---|"]
dat = {"hsi": [], "si": []}
for n in counts:
    with open(os.path.join(out, f"N{n}", "report", "summary.csv")) as f:
        rows = {r["metric"]: r for r in csv.DictReader(f)}
    t, d = rows["total_time_min"], rows["avg_time_per_deposit_min"]
    def cell(r, a):
        return f"{float(r[a + '_mean']):.1f} ± {float(r[a + '_sd']):.1f} ({r[a + '_n']})"
    ratio = float(t["hsi_mean"]) / float(t["si_mean"]) if float(t["si_mean"]) else float("nan")
    lines.append(f"| {n} | {(10 * n + 5) // 6} | {cell(t, 'hsi')} | {cell(t, 'si')} | "
                 f"{ratio:.2f} | {cell(d, 'hsi')} | {cell(d, 'si')} |")
    for a in dat:
        dat[a].append((n, float(t[a + "_mean"]), float(t[a + "_sd"]), float(d[a + "_mean"]),
                       float(d[a + "_sd"])))
text = "\n".join(lines) + "\n"
open(os.path.join(out, "table.md"), "w").write(text)
print(text, end="")
for a, rows in dat.items():
    with open(os.path.join(out, f"scale_{a}.dat"), "w") as f:
        f.write("# robots total_mean total_sd per_deposit_mean per_deposit_sd\n")
        for r in rows:
            f.write(" ".join(f"{v:g}" for v in r) + "\n")
EOF

gnuplot <<EOF
set terminal pngcairo size 1100,450 font "sans,10"
set output "$OUT/scale.png"
set multiplot layout 1,2 title "HSI against SI with the swarm's size (geometric perception, $DENSITY robots per m^2; mean and sd)"
set logscale x 2
set xrange [4:64]
set xlabel "robots"
set key top left
set ylabel "total time, min"
plot "$OUT/scale_hsi.dat" using 1:2:3 with yerrorlines title "HSI", \
     "$OUT/scale_si.dat" using 1:2:3 with yerrorlines title "SI"
set ylabel "time per deposit, min"
plot "$OUT/scale_hsi.dat" using 1:4:5 with yerrorlines title "HSI", \
     "$OUT/scale_si.dat" using 1:4:5 with yerrorlines title "SI"
unset multiplot
EOF
