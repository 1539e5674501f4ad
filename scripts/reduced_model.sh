#!/usr/bin/env bash
# What a model without the parked pucks' joints would save and whether runs would stay the
# same (docs/performance.md, "What is left of physics"): for each SCENE:K, writes the scene
# with the planar joints of every puck from puck K on deleted (a hidden file beside it, so that
# its includes resolve; removed at the end) and runs scripts/reduced_model.cc on the pair.
#
#   scripts/reduced_model.sh [STEPS] [ROUNDS] [SCENE:K ...]
#       (defaults: 20000 5 models/thesis_hsi.xml:4 models/thesis_si.xml:6)
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${1:-20000}
ROUNDS=${2:-5}
shift $(($# < 2 ? $# : 2))
PAIRS=("$@")
[ ${#PAIRS[@]} -gt 0 ] || PAIRS=(models/thesis_hsi.xml:4 models/thesis_si.xml:6)
tmp=$(mktemp -d)
written=()
trap 'rm -rf "$tmp"; rm -f "${written[@]}"' EXIT
g++ -O2 -std=c++17 scripts/reduced_model.cc -o "$tmp/reduced_model" -lmujoco

for pair in "${PAIRS[@]}"; do
  scene=${pair%:*}
  k=${pair##*:}
  reduced="$(dirname "$scene")/.reduced_$(basename "$scene" .xml)_$k.xml"
  written+=("$reduced")
  python3 - "$scene" "$k" "$reduced" <<'PY'
import re, sys
scene, k, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
text = open(scene).read()
def strip(m):
    return re.sub(r'\s*<joint [^>]*/>', '', m.group(0)) if int(m.group(1)) >= k else m.group(0)
reduced, n = re.subn(r'<body name="puck_(\d+)".*?</body>', strip, text, flags=re.S)
if n == 0:
    sys.exit(scene + ': no <body name="puck_NN"> found')
open(out, 'w').write(reduced)
PY
  echo "== $scene, pucks from $k on without joints"
  "$tmp/reduced_model" "$scene" "$reduced" "$STEPS" "$ROUNDS"
done
