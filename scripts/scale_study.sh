#!/usr/bin/env bash
# Priority-based HSI against the swarm alone as the swarm grows (issue 18, docs/scale.md): for
# each robot count N, a scene made by `generate.py scene --robots N --beacons 2 --density D`
# with the thesis' proportions (10 pucks to forage per 6 robots, N / 2 pucks at the source),
# RUNS runs with HSI and RUNS with SI (`--approach si`: the same scene and seeds, its beacons
# parked out of play), geometric perception. Writes OUT/scenes/, OUT/N<N>.../{hsi,si}/ (forager
# batches) and OUT/report/: `forager report --group-by robots,beacons,perception,
# beacon_contacts,operator,priorities` over every set in OUT (groups.md, groups.csv, line plots
# of each metric against the swarm's size, one full report per group).
#
#   scripts/scale_study.sh [OUT] [COUNTS] [RUNS] [JOBS] [DENSITY] [BEACONS] [PERCEPTION]
#       (defaults: results/scale 6,12 5 2 0.24 2 geometric)
#
# FORAGER (default build/bin/forager) is the binary; finished runs are resumed, not re-run.
# MAX_TIME (default 14400) is every run's limit in simulated seconds; HORIZON, when set, makes
# the report compare the runs over their first HORIZON minutes (`forager report --horizon`).
# POOL=1 lets the report average runs made by different builds (`forager report --pool`, which
# lists the differences; without it a set that mixes commits is refused by name).
# AT_SOURCE replaces the N / 2 pucks at the source (at most 80 fit within the thesis' 0.75 m
# source radius, so 192 robots need AT_SOURCE=80; the generator refuses more by name).
# BEACON_CONTACTS=walls makes beacons that touch only the walls (`generate.py scene
# --beacon-contacts walls`; sets N<N>..._beacon_walls, scenes scale_<N>..._walls.xml).
# OPERATOR=FILE runs both approaches with `--operator scripted:FILE` (e.g.
# models/operator/crowd.json; sets N<N>..._op_<file stem>, on the same scenes and seeds).
# PRIORITIES=round-robin|same|FILE gives the robots other priority lists (`generate.py scene
# --priorities`; sets N<N>..._priorities_<name or file stem>, scenes scale_<N>..._<name>.xml).
# APPROACHES (default "hsi si") picks the approaches run: under SI the beacons are out of play
# and no operator acts, so an OPERATOR set's SI runs are those of the set without OPERATOR
# (the same events), and APPROACHES=hsi leaves them out.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-results/scale}
COUNTS=${2:-6,12}
RUNS=${3:-5}
JOBS=${4:-2}
DENSITY=${5:-0.24}
BEACONS=${6:-2}
PERCEPTION=${7:-geometric}
BEACON_CONTACTS=${BEACON_CONTACTS:-all}
OPERATOR=${OPERATOR:-}
PRIORITIES=${PRIORITIES:-}
priorities_name=$(basename "$PRIORITIES" .json | tr - _)
APPROACHES=${APPROACHES:-hsi si}
operator_opts=()
[ -n "$OPERATOR" ] && operator_opts=(--operator "scripted:$OPERATOR")
FORAGER=${FORAGER:-build/bin/forager}
MAX_TIME=${MAX_TIME:-14400}
report_opts=()
[ -n "${HORIZON:-}" ] && report_opts+=(--horizon "$HORIZON")
[ "${POOL:-0}" = 1 ] && report_opts+=(--pool)
export EGL_PLATFORM=${EGL_PLATFORM:-surfaceless}
mkdir -p "$OUT/scenes"
# The robot's classes and parameters next to the scenes; a set made earlier keeps its own copies
# (its runs' provenance names them).
cp -rn models/simbot models/params "$OUT/scenes/"

for n in ${COUNTS//,/ }; do
  scene="$OUT/scenes/scale_$n$([ "$BEACONS" = 2 ] || echo "_b$BEACONS")"
  scene="$scene$([ "$BEACON_CONTACTS" = all ] || echo "_$BEACON_CONTACTS")"
  scene="$scene$([ -z "$PRIORITIES" ] || echo "_$priorities_name").xml"
  set_dir="$OUT/N$n$([ "$BEACONS" = 2 ] || echo "_beacons$BEACONS")"
  set_dir="$set_dir$([ "$PERCEPTION" = geometric ] || echo "_$PERCEPTION")"
  set_dir="$set_dir$([ "$BEACON_CONTACTS" = all ] || echo "_beacon_$BEACON_CONTACTS")"
  [ -n "$PRIORITIES" ] && set_dir="${set_dir}_priorities_$priorities_name"
  [ -n "$OPERATOR" ] && set_dir="${set_dir}_op_$(basename "$OPERATOR" .json)"
  pucks=$(((10 * n + 5) / 6))
  at_source=${AT_SOURCE:-$(((n + 1) / 2))}
  [ "$at_source" -lt 3 ] && at_source=3
  scene_opts=()
  [ "$BEACON_CONTACTS" = all ] || scene_opts=(--beacon-contacts "$BEACON_CONTACTS")
  [ -z "$PRIORITIES" ] || scene_opts+=(--priorities "$PRIORITIES")
  # A scene made by an earlier call is kept as it is: its runs record its SHA-256, and a resumed
  # batch refuses a scene that differs. The scene is made anew (generate.py replaces the file
  # atomically, so a batch reading it meanwhile sees the one or the other) and compared; where it
  # differs, the earlier one is put back and the call stops. A copy of the earlier one stands
  # beside it meanwhile, under a name of its own, so that no later call can mistake it.
  kept=""
  if [ -e "$scene" ]; then
    kept=$(mktemp "$scene.kept.XXXXXX")
    cp "$scene" "$kept"
  fi
  # The scene's includes and parameter file, next to it, so that the set is self-contained.
  if ! python3 models/generate.py scene --robots "$n" --beacons "$BEACONS" --density "$DENSITY" \
      --pucks "$pucks" --at-source "$at_source" "${scene_opts[@]}" --out "$scene" > /dev/null ||
    ! sed -i -e "s|file=\"[^\"]*simbot/simbot_classes.xml\"|file=\"simbot/simbot_classes.xml\"|" \
      -e "s|data=\"[^\"]*params/simbot.json\"|data=\"params/simbot.json\"|" "$scene"; then
    [ -z "$kept" ] || mv "$kept" "$scene"
    echo "scale_study.sh: $scene: could not be made (above)" >&2
    exit 1
  fi
  if [ -n "$kept" ]; then
    if ! cmp -s "$scene" "$kept"; then
      mv "$scene" "$scene.new"
      mv "$kept" "$scene"
      echo "scale_study.sh: $scene: generate.py now makes another scene there (see $scene.new);" \
        "the one there is kept. The scene's first lines record the generator's options, --out" \
        "as given, so another spelling of OUT makes another scene too. Remove it (and the runs" \
        "made on it) to make it anew." >&2
      exit 1
    fi
    rm "$kept"
  fi
  for approach in $APPROACHES; do
    echo "== $n robots, $BEACONS beacons, $PERCEPTION perception, $approach"
    "$FORAGER" batch --scene "$scene" --runs "$RUNS" --jobs "$JOBS" --seed 1 --approach "$approach" \
      --perception "$PERCEPTION" --max-time "$MAX_TIME" --timeout 7200 "${operator_opts[@]}" \
      --out "$set_dir/$approach" ||
      [ $? -le 3 ]
  done
done

# Every set in OUT so far (a later call with other COUNTS, BEACONS, PERCEPTION,
# BEACON_CONTACTS, OPERATOR or PRIORITIES adds groups).
sets=$(find "$OUT" -mindepth 1 -maxdepth 1 -type d -name 'N*' | sort)
# shellcheck disable=SC2086
"$FORAGER" report $sets --group-by robots,beacons,perception,beacon_contacts,operator,priorities \
  "${report_opts[@]}" \
  --out "$OUT/report"
