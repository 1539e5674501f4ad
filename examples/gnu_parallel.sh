#!/usr/bin/env bash
# The thesis' sweep (15 runs of each scene, with and without HSI) split over several hosts with
# GNU parallel (Debian package `parallel`): one shard of the same `forager batch` per host, each
# into its own directory, copied back and merged by `forager report`.
#
# Usage, from the repository root (built on every host at the same path, reachable by ssh
# without a password):
#
#   examples/gnu_parallel.sh host1,host2,host3          # 3 shards, one per host
#   SHARDS=6 examples/gnu_parallel.sh host1,host2,host3 # 6 shards, two per host in turn
#   examples/gnu_parallel.sh :                          # ":" is this machine (a dry run)
#
# Environment: RUNS (15), SEED (1), OUT (out/thesis_sweep), SCENES, JOBS (runs at a time on a
# host; default its core count), TIMEOUT (wall s per run), MAX_TIME (sim s per run), FORAGER.
#
# Every shard writes OUT/shard_K/ (runs in OUT/shard_K/<scene stem>/run_<k>/, index
# OUT/shard_K/batch.shard-K-of-N.json); parallel's --return copies it back here when the shard
# ends. A run's seed depends only on SEED, the scene and k, so the shards together are exactly
# the unsharded batch.
#
# Resume: run the same command again. Each shard skips its finished runs (complete, or ended at
# --max-time; on the host that holds them) and redoes the rest.
#
# Merge and report (done at the end of this script; again by hand at any time):
#
#   build/bin/forager report out/thesis_sweep/shard_* --out out/thesis_sweep/report
#
# A run found twice (e.g. a shard copied back twice) is counted once.
set -euo pipefail

HOSTS=${1:?usage: examples/gnu_parallel.sh HOST[,HOST...]   (":" = this machine)}
IFS=, read -r -a host_list <<< "$HOSTS"
SHARDS=${SHARDS:-${#host_list[@]}}
FORAGER=${FORAGER:-build/bin/forager}
OUT=${OUT:-out/thesis_sweep}
RUNS=${RUNS:-15}
SEED=${SEED:-1}
SCENES=${SCENES:-"models/thesis_si.xml models/thesis_hsi.xml"}
REPO=$(pwd)

command -v parallel > /dev/null || { echo "gnu_parallel.sh: install GNU parallel" >&2; exit 2; }

scene_args=""
for s in $SCENES; do scene_args+=" --scene $s"; done
extra=""
[[ -n "${TIMEOUT:-}" ]] && extra+=" --timeout $TIMEOUT"
[[ -n "${MAX_TIME:-}" ]] && extra+=" --max-time $MAX_TIME"
# JOBS unset: each host uses all its cores ($(nproc) is expanded there, not here).
jobs=${JOBS:-'$(nproc)'}

mkdir -p "$OUT"
status=0
# One shard per host slot at a time (--jobs 1: the batch itself runs JOBS runs in parallel).
parallel --jobs 1 --sshlogin "$HOSTS" --workdir "$REPO" --return "$OUT/shard_{}" \
  --line-buffer --tagstring "shard {}" \
  "EGL_PLATFORM=\${EGL_PLATFORM:-surfaceless} $FORAGER batch $scene_args --runs $RUNS \
   --seed $SEED --jobs $jobs $extra --shard {}/$SHARDS --out $OUT/shard_{}" \
  ::: $(seq 0 $((SHARDS - 1))) || status=$?
if ((status != 0)); then
  echo "gnu_parallel.sh: $status shard(s) ended with failed, timed-out or incomplete runs" \
       "(see $OUT/shard_*/batch.shard-*.json); rerun this command to redo them" >&2
fi

"$FORAGER" report "$OUT"/shard_* --out "$OUT/report"
exit "$status"
