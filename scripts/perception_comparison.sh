#!/usr/bin/env bash
# The same experiment seen two ways (issue 18, README "Perception without rendering"): the thesis
# scenes at 10 pucks, RUNS + RUNS runs (SI and HSI, the same seeds) with the rendered camera and
# again with geometric perception. Writes OUT/rendered/ and OUT/geometric/ (each a forager batch
# with its report/) and OUT/table.md, the five metrics side by side.
#
#   scripts/perception_comparison.sh [OUT] [RUNS] [JOBS]   (defaults: results/perception 10 2)
#
# FORAGER (default build/bin/forager) is the binary; a finished mode is resumed, not re-run.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-results/perception}
RUNS=${2:-10}
JOBS=${3:-2}
FORAGER=${FORAGER:-build/bin/forager}
export EGL_PLATFORM=${EGL_PLATFORM:-surfaceless}
COMMON=(--scene models/thesis_si.xml --scene models/thesis_hsi.xml --runs "$RUNS" --jobs "$JOBS"
        --seed 1 --pucks 10 --max-time 7200 --timeout 3000)

for mode in rendered geometric; do
  echo "== $mode"
  # Exit 1 (some run failed) or 3 (some incomplete) is a result, listed by the report.
  "$FORAGER" batch "${COMMON[@]}" --perception "$mode" --out "$OUT/$mode" || [ $? -le 3 ]
  "$FORAGER" report "$OUT/$mode" --out "$OUT/$mode/report" > /dev/null
done

python3 - "$OUT" <<'EOF'
import csv, os, sys
out = sys.argv[1]
metrics = [("total_time_min", "total time, min"), ("deposits_per_robot", "deposits per robot"),
           ("avg_time_per_deposit_min", "time per deposit, min"),
           ("wandering_time_min", "wandering time, min"), ("active_time_min", "active time, min")]
def summary(mode):
    with open(os.path.join(out, mode, "report", "summary.csv")) as f:
        return {r["metric"]: r for r in csv.DictReader(f)}
rendered, geometric = summary("rendered"), summary("geometric")
lines = ["| approach | metric | rendered (mean ± sd, n) | geometric (mean ± sd, n) | "
         "difference / larger sd |", "|---|---|---|---|---|"]
for approach in ("si", "hsi"):
    for key, name in metrics:
        r, g = rendered.get(key), geometric.get(key)
        if r is None or g is None:
            continue
        rm, rs, rn = float(r[approach + "_mean"]), float(r[approach + "_sd"]), r[approach + "_n"]
        gm, gs, gn = float(g[approach + "_mean"]), float(g[approach + "_sd"]), g[approach + "_n"]
        sd = max(rs, gs)
        ratio = abs(gm - rm) / sd if sd > 0 else (0.0 if gm == rm else float("inf"))
        lines.append(f"| {approach.upper()} | {name} | {rm:.2f} ± {rs:.2f} ({rn}) | "
                     f"{gm:.2f} ± {gs:.2f} ({gn}) | {ratio:.2f} |")
def walls(mode):
    w = {}
    with open(os.path.join(out, mode, "report", "runs.csv")) as f:
        for r in csv.DictReader(f):
            if r["status"] == "complete" and r["wall_time_s"]:
                w.setdefault(r["approach"], []).append(float(r["wall_time_s"]))
    return w
wr, wg = walls("rendered"), walls("geometric")
lines += ["", "| approach | wall time per run, s: rendered | geometric | rendered / geometric |",
          "|---|---|---|---|"]
for approach in ("si", "hsi"):
    if approach in wr and approach in wg:
        a, b = sum(wr[approach]) / len(wr[approach]), sum(wg[approach]) / len(wg[approach])
        lines.append(f"| {approach.upper()} | {a:.0f} | {b:.0f} | {a / b:.1f} |")
text = "\n".join(lines) + "\n"
with open(os.path.join(out, "table.md"), "w") as f:
    f.write(text)
print(text, end="")
EOF
