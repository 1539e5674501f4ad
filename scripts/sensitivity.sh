#!/usr/bin/env bash
# What each modelling decision changes (issue 15; README, "What each decision changes"): the
# thesis scenes at 10 pucks, RUNS + RUNS runs (SI and HSI, the same seeds in every variant),
# each variant changing one setting from the defaults. Writes OUT/<variant>/ (a forager batch
# with its report/) and OUT/table.md, the README's table.
#
#   scripts/sensitivity.sh [OUT] [RUNS] [JOBS]     (defaults: results/sensitivity 5 2)
#
# FORAGER (default build/bin/forager) is the binary; a finished variant is resumed, not re-run
# (forager batch refuses a resume whose settings or files changed).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-results/sensitivity}
RUNS=${2:-5}
JOBS=${3:-2}
FORAGER=${FORAGER:-build/bin/forager}
export EGL_PLATFORM=${EGL_PLATFORM:-surfaceless}
SI=models/thesis_si.xml
HSI=models/thesis_hsi.xml
COMMON=(--runs "$RUNS" --jobs "$JOBS" --seed 1 --pucks 10 --max-time 7200 --timeout 3000)

# variant  scenes  extra batch options
variant() {
  local name=$1 scenes=$2
  shift 2
  local args=()
  for s in $scenes; do args+=(--scene "$s"); done
  echo "== $name"
  # Exit 1 (some run failed) or 3 (some incomplete) is a result, listed by the report.
  "$FORAGER" batch "${args[@]}" "${COMMON[@]}" "$@" --out "$OUT/$name" || [ $? -le 3 ]
  "$FORAGER" report "$OUT/$name" --out "$OUT/$name/report" > /dev/null
}

variant defaults "$SI $HSI"
variant sighting_off "$SI $HSI" --set forager_camera_sighting=
variant refill_ring "$SI $HSI" --set "forager_refill_ring=0.12 0.45"
variant nest_clear "$SI $HSI" --nest-clear-after 5
variant patient_operator "$HSI" --operator scripted:models/operator/patient.json
variant control_20hz "$SI $HSI" --set forager_control_hz=20
# Item 2 needs no runs: the default runs read with the earlier count of wandering by a beacon.
"$FORAGER" report "$OUT/defaults" --beacon-wandering active \
  --out "$OUT/defaults/report_beacon_wandering_active" > /dev/null

python3 - "$OUT" <<'EOF'
import csv, json, os, sys
out = sys.argv[1]
rows = [
    ("defaults", "defaults", "report"),
    ("1. no sighting ranges (markers seen to the 3 m cull)", "sighting_off", "report"),
    ("2. wandering by a beacon counted as following", "defaults", "report_beacon_wandering_active"),
    ("4. refills at random 0.12-0.45 m round the source", "refill_ring", "report"),
    ("5. deposited pucks cleared after 5 s", "nest_clear", "report"),
    ("6. patient operator (SI: the defaults' runs)", "patient_operator", "report"),
    ("control at 20 Hz", "control_20hz", "report"),
]
metrics = ["total_time_min", "deposits_per_robot", "avg_time_per_deposit_min",
           "wandering_time_min", "active_time_min"]
def summary(variant, report):
    path = os.path.join(out, variant, report, "summary.csv")
    with open(path) as f:
        return {r["metric"]: r for r in csv.DictReader(f)}
def cell(r, a):
    n, m, sd = r[a + "_n"], r[a + "_mean"], r[a + "_sd"]
    if not m:
        return "-"
    return f"{float(m):.2f} ± {float(sd):.2f}" if sd else f"{float(m):.2f}"
base = summary("defaults", "report")
lines = ["| change (one at a time) | approach | n | total | deposits/robot | avg/deposit | "
         "wandering | active | HSI/SI total |",
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
for label, variant, report in rows:
    s = summary(variant, report)
    for a in ("si", "hsi"):
        src = s if s["total_time_min"][a + "_n"] not in ("", "0") else base
        n = src["total_time_min"][a + "_n"]
        ratio = ""
        if a == "hsi":
            hsi = float(s["total_time_min"]["hsi_mean"])
            si_src = s if s["total_time_min"]["si_n"] not in ("", "0") else base
            ratio = f"{hsi / float(si_src['total_time_min']['si_mean']):.2f}"
        lines.append(f"| {label if a == 'si' else ''} | {a.upper()} | {n} | " +
                     " | ".join(cell(src[k], a) for k in metrics) + f" | {ratio} |")
batch = json.load(open(os.path.join(out, "defaults", "batch.json")))
seeds = {}
for r in batch.get("runs", []):
    seeds.setdefault(r["dir"].split("/")[0], []).append(str(r["seed"]))
with open(os.path.join(out, "table.md"), "w") as f:
    f.write("Minutes (mean ± sd over runs) except deposits; 10 pucks; seeds: " +
            "; ".join(f"{k} {', '.join(v)}" for k, v in sorted(seeds.items())) + "\n\n")
    f.write("\n".join(lines) + "\n")
print(open(os.path.join(out, "table.md")).read())
EOF
