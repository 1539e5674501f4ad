#!/bin/bash
# The thesis' sweep (15 runs of each scene, with and without HSI) as a Slurm job array: each
# array task runs one shard of the same `forager batch`, so N tasks split the 30 runs into N
# slices that differ in size by at most one.
#
# Submit from the repository root, with a contiguous array starting at 0:
#
#   sbatch --array=0-9 examples/slurm_batch.sbatch           # 10 shards of 3 runs each
#   sbatch --array=0-9%4 examples/slurm_batch.sbatch         # the same, at most 4 at a time
#   RUNS=30 SEED=7 OUT=out/sweep7 sbatch --array=0-14 examples/slurm_batch.sbatch
#
# Every task writes into the same OUT directory (it must be on a filesystem all nodes share):
# its runs go to OUT/<scene stem>/run_<k>/ (disjoint between shards) and its index to
# OUT/batch.shard-K-of-N.json. A run's seed depends only on SEED, the scene and k, so the
# shards together are exactly the unsharded batch.
#
# Resume: submit the same command again (same --array range). Finished runs (complete, or
# ended at --max-time) are skipped; interrupted, failed, timed-out and killed ones are redone.
# When Slurm stops a task at its time limit it sends SIGTERM first: the batch stops its runs
# (recorded as interrupted) and exits; the next submission redoes only those. To redo only
# some shards, name the shard count:
#
#   SHARDS=10 sbatch --array=3,7 examples/slurm_batch.sbatch   # shards 3 and 7 of 10
#
# (Without SHARDS the shard count is the array's highest index + 1, so an array that does not
# hold every index from 0 up, such as 3,7 or 0-9:2, is refused rather than mis-split.)
#
# Merge and report (from any node that sees OUT):
#
#   squeue --me                    # the tasks still pending or running
#   build/bin/forager report out/thesis_sweep --out out/thesis_report
#
# Each task's output goes to slurm-<job>_<task>.out in the directory sbatch ran in (sbatch
# --output=DIR/slurm-%A_%a.out puts it elsewhere).
#
# (`forager report DIR1 DIR2 ...` also merges shards that were written to different
# directories or copied from different clusters; a run found twice is counted once.)
#
# Each task runs JOBS runs at a time (default: the CPUs Slurm gave it); every run renders with
# llvmpipe in the run's own thread (LP_NUM_THREADS=0, set by forager batch), or on the node's
# GPU through EGL when there is one.
#
#SBATCH --job-name=forager-sweep
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=2G
#SBATCH --time=08:00:00
#SBATCH --output=slurm-%A_%a.out

set -euo pipefail

FORAGER=${FORAGER:-build/bin/forager}
OUT=${OUT:-out/thesis_sweep}
RUNS=${RUNS:-15}
SEED=${SEED:-1}
SCENES=${SCENES:-"models/thesis_si.xml models/thesis_hsi.xml"}
JOBS=${JOBS:-${SLURM_CPUS_PER_TASK:-1}}
# Optional: TIMEOUT=wall seconds after which one run is killed (recorded as a timeout);
# MAX_TIME=simulated seconds after which one run stops (recorded as incomplete).
export EGL_PLATFORM=${EGL_PLATFORM:-surfaceless}

K=${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=0-N-1 (this is not an array task)}
if [[ -n "${SHARDS:-}" ]]; then
  N=$SHARDS  # some shards of an N-shard sweep (--array=3,7); forager batch checks K < N
else
  # The array is the shard list: every index from 0 to its maximum. Anything else (an array
  # from 3, a list such as 0,7 or a step such as 0-9:2) would leave shards out unnoticed.
  if [[ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ]]; then
    echo "slurm_batch.sbatch: the array must start at 0" \
      "(got --array=${SLURM_ARRAY_TASK_MIN}-...);" \
      "to redo some shards of an N-shard sweep, set SHARDS=N" >&2
    exit 2
  fi
  N=$((SLURM_ARRAY_TASK_MAX + 1))
  if [[ "${SLURM_ARRAY_TASK_COUNT:-$N}" != "$N" ]]; then
    echo "slurm_batch.sbatch: the array must be every index 0-$((N - 1)) (got" \
      "${SLURM_ARRAY_TASK_COUNT} tasks up to ${SLURM_ARRAY_TASK_MAX});" \
      "to redo some shards of an N-shard sweep, set SHARDS=N" >&2
    exit 2
  fi
fi

args=()
for s in $SCENES; do args+=(--scene "$s"); done
[[ -n "${TIMEOUT:-}" ]] && args+=(--timeout "$TIMEOUT")
[[ -n "${MAX_TIME:-}" ]] && args+=(--max-time "$MAX_TIME")

echo "shard $K/$N of: ${SCENES} x ${RUNS} runs, seed ${SEED}, ${JOBS} at a time, into ${OUT}"
# exec: Slurm's SIGTERM at the time limit reaches forager batch itself.
exec "$FORAGER" batch "${args[@]}" --runs "$RUNS" --seed "$SEED" --jobs "$JOBS" \
  --shard "$K/$N" --out "$OUT"
