#!/usr/bin/env bash
# ctest slurm_test: examples/slurm_batch.sbatch on a real Slurm. Starts a private single-node
# cluster on this machine (its own munged, slurmctld and slurmd as the current user; config,
# munge key, spool, state and logs in one temporary folder; free ports), and
#   1. submits the script as a 4-task array over a sweep of 6 short runs (shards of 1, 2, 1 and
#      2 runs), watches it with squeue until it has left the queue, and checks that every task
#      completed with exit code 0 (Slurm's job completion records), that each of the 4 shard
#      indexes OUT/batch.shard-K-of-4.json holds exactly the K-th slice of the run list, and
#      that `forager report OUT` finds every run exactly once, complete, with its shard's seed;
#   2. resumes: one run's run.json removed, SHARDS=4 --array=1 redoes exactly that run;
#   3. refuses an array that is not every index from 0 (--array=0,3: both tasks exit 2).
# Everything it started is stopped on exit (also on failure, Ctrl-C or SIGTERM), any process
# of the job still running is killed, and the folder is removed.
#
#   tests/slurm/slurm_test.sh FORAGER [SOURCE_DIR]
#
# FORAGER_SLURM_TEST_KEEP=1 keeps the folder (config, logs, outputs) for a look afterwards.
# Exit 77 (ctest: skipped) when Slurm or munge is not installed (scripts/setup.sh installs
# them). Root is not needed: SlurmUser and SlurmdUser are whoever runs it (root in CI; also
# passes as nobody).
set -euo pipefail
forager="$(realpath "$1")"
src="$(cd "${2:-$(dirname "$0")/../..}" && pwd)"
name=slurm_test
# Every wait below ends by this deadline, well before ctest's TIMEOUT (whose SIGKILL would skip
# the clean-up).
deadline=$((SECONDS + 240))
say() { echo "== $*"; }
skip() { echo "$name: SKIPPED: $*" >&2; exit 77; }

for tool in munged mungekey munge unmunge slurmctld slurmd sbatch squeue sinfo scancel python3; do
  command -v "$tool" >/dev/null 2>&1 ||
    skip "$tool is not installed (Debian: slurm-wlm, munge, python3; scripts/setup.sh" \
      "installs them)"
done
[[ -x "$forager" ]] || { echo "$name: FAILED: $forager is not an executable" >&2; exit 1; }
# A test started inside a Slurm job (or with sbatch defaults set) must not hand its outer job's
# settings to this cluster.
for v in $(compgen -e); do
  case "$v" in SLURM_* | SBATCH_* | SQUEUE_* | SINFO_*) unset "$v" ;; esac
done
unset FORAGER_CONTROLLER  # the default controller, whatever the caller's environment says

tmp="$(mktemp -d "${TMPDIR:-/tmp}/forager-slurm.XXXXXX")"
chmod 755 "$tmp"  # munged refuses a socket under a folder that not everyone may traverse
logs="$tmp/log"
mkdir -p "$logs" "$tmp/state" "$tmp/spool" "$tmp/munge" "$tmp/jobs"
chmod 755 "$tmp/munge"
export SLURM_CONF="$tmp/slurm.conf"
daemons=()  # pids, in start order
names=()    # their names
jobs=()     # job ids submitted

# The processes whose environment names this cluster's slurm.conf: the daemons started after
# the export, the job's slurmstepd (which slurmd starts detached) and whatever the job runs.
cluster_processes() {
  local d p
  for d in /proc/[0-9]*; do
    p=${d#/proc/}
    [[ "$p" == "$$" || "$p" == "$BASHPID" ]] && continue
    tr '\0' '\n' 2>/dev/null < "$d/environ" | grep -qxF "SLURM_CONF=$SLURM_CONF" && echo "$p"
  done
  return 0
}
cleanup() {
  local rc=$? p i left=()
  set +e
  trap '' INT TERM
  # The job first, through Slurm (slurmd signals its whole step), while the daemons still run.
  local queued=() list
  list=$(IFS=,; echo "${jobs[*]}")
  if [[ -n "$list" ]] && kill -0 "${daemons[1]:-0}" 2>/dev/null; then  # slurmctld runs
    mapfile -t queued < <(timeout 10 squeue --noheader --jobs="$list" --format=%i 2>/dev/null)
  fi
  if ((${#queued[@]})); then
    echo "$name: cancelling ${queued[*]}" >&2
    timeout 10 scancel "${jobs[@]}" 2>/dev/null
    for _ in $(seq 50); do
      [[ -z "$(timeout 5 squeue --noheader --jobs="$list" 2>/dev/null)" ]] && break
      sleep 0.2
    done
  fi
  for ((i = ${#daemons[@]} - 1; i >= 0; i--)); do kill "${daemons[i]}" 2>/dev/null; done
  for p in "${daemons[@]}"; do
    for _ in $(seq 100); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
    wait "$p" 2>/dev/null
  done
  mapfile -t left < <(cluster_processes)
  if ((${#left[@]})); then
    echo "$name: killing what the job left running: ${left[*]}" >&2
    kill -9 "${left[@]}" 2>/dev/null
  fi
  if [[ -n "${FORAGER_SLURM_TEST_KEEP:-}" ]]; then
    echo "$name: kept $tmp (FORAGER_SLURM_TEST_KEEP)" >&2
  else
    rm -rf "$tmp"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

fail() {
  echo "$name: FAILED: $*" >&2
  local f log
  # Each daemon's log (its stdout and stderr when it never opened the log), then the tasks'.
  for f in munged slurmctld slurmd; do
    log="$logs/$f.log"
    [[ -s "$log" ]] || log="$logs/$f.out"
    [[ -s "$log" ]] || continue
    echo "---- last lines of $f's log" >&2
    tail -n 25 "$log" >&2
  done
  for f in "$logs/jobcomp.txt" "$tmp"/jobs/*.out; do
    [[ -s "$f" ]] || continue
    echo "---- last lines of $(basename "$f")" >&2
    tail -n 15 "$f" >&2
  done
  exit 1
}
alive() {
  local i
  for i in "${!daemons[@]}"; do
    kill -0 "${daemons[i]}" 2>/dev/null || fail "${names[i]} (pid ${daemons[i]}) has exited"
  done
}
time_left() { local t=$((deadline - SECONDS)); echo $((t > 1 ? t : 1)); }

# Two free TCP ports: none that /proc/net/tcp{,6} lists (listening or connected).
declare -A used=()
for f in /proc/net/tcp /proc/net/tcp6; do
  [[ -r "$f" ]] || continue
  while read -r _ local _; do
    [[ "$local" == *:* ]] && used[$((16#${local##*:}))]=1
  done < <(tail -n +2 "$f")
done
ports=()
while ((${#ports[@]} < 2)); do
  p=$((20000 + RANDOM % 30000))
  [[ -z "${used[$p]:-}" ]] && used[$p]=1 && ports+=("$p")
done

cpus=$(nproc)
mem_mb=$(($(awk '/^MemTotal:/ {print $2}' /proc/meminfo) * 9 / 10240))
user=$(id -un)
node=localhost

say "munged (key, socket and logs in $tmp)"
mungekey --create --keyfile="$tmp/munge.key" --bits=1024 >/dev/null 2>&1 ||
  fail "mungekey could not create $tmp/munge.key"
munge_socket="$tmp/munge/munge.socket"
# In the foreground munged logs to stderr, not to a log file.
munged --foreground --socket="$munge_socket" --key-file="$tmp/munge.key" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  >"$logs/munged.out" 2>&1 &
daemons+=($!) names+=(munged)
for _ in $(seq 100); do [[ -S "$munge_socket" ]] && break; sleep 0.1; done
[[ -S "$munge_socket" ]] || fail "munged did not create $munge_socket"
echo ok | munge --socket="$munge_socket" | unmunge --socket="$munge_socket" >/dev/null ||
  fail "a credential made by the private munged does not decode"

# No cgroups (a container may have none to give): processes tracked through /proc, no task
# binding (and cgroup.conf below). No accounting database: each finished job (an array task is
# one) goes to jobcomp.txt with its state and exit code. config_overrides: the node is what
# this file says, whatever slurmd detects (no drain over a core layout or a few MB of memory).
cat > "$SLURM_CONF" <<EOF
ClusterName=forager-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$logs/slurmctld.log
SlurmdLogFile=$logs/slurmd.log
SlurmdParameters=config_overrides
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$logs/jobcomp.txt
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SchedulerType=sched/builtin
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

# slurmd 22.05 loads a cgroup plugin whatever else the config says (no "disabled" before 24.05),
# and its default, autodetect, fails where /sys/fs/cgroup is missing ("cgroup filesystem not
# mounted") or is cgroup2 on a machine with v1 hierarchies ("Hybrid mode is not supported").
# The v1 plugin touches no cgroup unless a cgroup plugin (proctrack, task, jobacct) asks, and
# none does here.
echo "CgroupPlugin=cgroup/v1" > "$tmp/cgroup.conf"

say "slurmctld on port ${ports[0]}, slurmd on port ${ports[1]}" \
  "($node: $cpus CPUs, $mem_mb MB; user $user)"
slurmctld -D -i >"$logs/slurmctld.out" 2>&1 &
daemons+=($!) names+=(slurmctld)
slurmd -D -N "$node" >"$logs/slurmd.out" 2>&1 &
daemons+=($!) names+=(slurmd)
state=""
for _ in $(seq 300); do
  state=$(sinfo --noheader --nodes="$node" --format=%t 2>/dev/null || true)
  [[ "$state" == idle ]] && break
  alive
  sleep 0.1
done
[[ "$state" == idle ]] || fail "node $node is '${state:-unknown}', not idle, 30 s after the start"
sinfo

# The sweep: 6 runs of the one-robot scene (a run is complete when its puck is home, after
# about 13 simulated seconds, 1 s wall), so the 4 shards hold 1, 2, 1 and 2 runs (ShardRange:
# [6K/4, 6(K+1)/4)). One scene: complete runs of two scenes of one approach differ in
# provenance (each scene's SHA-256), which `forager report` refuses to average without --pool.
# MAX_TIME only bounds a run gone wrong (it would end incomplete and fail the test).
scenes="models/testing/single_forager.xml"
runs=6
shards=4
out="$tmp/sweep"
# The script asks for 2 CPUs and 2 GB per CPU a task; a smaller machine gets what it has.
extra=()
((cpus < 2)) && extra+=(--cpus-per-task=1)
((mem_mb < 4096)) && extra+=(--mem-per-cpu=$((mem_mb / 2))M)

# submit ENV... -- SBATCH_ARGS...: submits the script from the source root as the README says;
# only the task outputs go elsewhere (the source tree stays clean). Sets $job.
submit() {
  local env=()
  while [[ "$1" != -- ]]; do env+=("$1"); shift; done
  shift
  say "${env[*]:+${env[*]} }sbatch $* examples/slurm_batch.sbatch"
  (cd "$src" && env FORAGER="$forager" OUT="$out" SCENES="$scenes" RUNS=$runs SEED=5 MAX_TIME=60 \
    EGL_PLATFORM="${EGL_PLATFORM:-surfaceless}" "${env[@]}" \
    sbatch --parsable --output="$tmp/jobs/slurm-%A_%a.out" "${extra[@]}" "$@" \
    examples/slurm_batch.sbatch) > "$tmp/sbatch.txt" 2>&1 ||
    { cat "$tmp/sbatch.txt"; fail "sbatch refused the job"; }
  job=$(cut -d';' -f1 "$tmp/sbatch.txt")
  [[ "$job" =~ ^[0-9]+$ ]] || fail "sbatch printed '$(cat "$tmp/sbatch.txt")', not a job id"
  jobs+=("$job")
}

# Watched as a user would (squeue lists a task while it is pending or running). Not sbatch
# --wait: it sleeps 2, 8, then 32 s between its polls (_job_wait in sbatch.c), so an array done
# in 15 s is seen done after 42.
watch_job() {
  local t0=$SECONDS last="" queue
  while :; do
    alive
    queue=$(timeout 30 squeue --noheader --jobs="$job" --format="%i %T" 2>&1) ||
      fail "squeue failed: $queue"
    [[ -z "$queue" ]] && break
    if [[ "$queue" != "$last" ]]; then
      echo "[$((SECONDS - t0)) s] $(tr '\n' ' ' <<<"$queue")"
      last=$queue
    fi
    ((SECONDS < deadline)) ||
      fail "job $job is still in the queue after $((SECONDS - t0)) s: $queue"
    sleep 0.5
  done
  echo "[$((SECONDS - t0)) s] job $job has left the queue"
}

# expect_task K STATE EXIT_CODE: array task K of $job ended so (its jobcomp.txt record, written
# when the task ends) and wrote its output file.
expect_task() {
  local k=$1 rec="" st ec
  for _ in $(seq 50); do
    rec=$(grep -E "ArrayJobId=$job ArrayTaskId=$k " "$logs/jobcomp.txt" 2>/dev/null || true)
    [[ -n "$rec" ]] && break
    sleep 0.1
  done
  [[ -n "$rec" ]] || fail "no completion record of array task ${job}_$k in jobcomp.txt"
  st=$(sed -n 's/.* JobState=\([A-Z_]*\) .*/\1/p' <<<"$rec")
  ec=$(sed -n 's/.* ExitCode=\([0-9:]*\).*/\1/p' <<<"$rec")
  echo "array task ${job}_$k: $st, exit code $ec"
  [[ "$st" == "$2" && "$ec" == "$3" ]] ||
    fail "array task ${job}_$k ended $st with exit code $ec, not $2 with $3" \
      "(its output: slurm-${job}_$k.out)"
  [[ -s "$tmp/jobs/slurm-${job}_$k.out" ]] || fail "array task ${job}_$k wrote no output file"
}
show_outputs() {
  local f
  for f in "$tmp"/jobs/slurm-"${job}"_*.out; do
    echo "---- $(basename "$f")"
    cat "$f"
  done
}

# check_runs: the shard indexes and `forager report` hold every run of the sweep exactly once.
check_runs() {
  say "forager report $out"
  rm -rf "$tmp/report"
  local rc=0
  timeout "$(time_left)" "$forager" report "$out" --out "$tmp/report" > "$tmp/report.txt" 2>&1 ||
    rc=$?
  ((rc == 0)) || { cat "$tmp/report.txt"; fail "forager report exited $rc"; }
  python3 - "$out" "$tmp/report/runs.csv" "$scenes" "$runs" "$shards" <<'EOF' ||
import csv, json, os, sys
out, runs_csv, scenes = sys.argv[1], sys.argv[2], sys.argv[3].split()
runs, shards = int(sys.argv[4]), int(sys.argv[5])
stems = [os.path.splitext(os.path.basename(s))[0] for s in scenes]
plan = [(stem, k) for k in range(runs) for stem in stems]  # run-major, as forager batch plans
bad, seeds = [], {}
for shard in range(shards):
    path = f"{out}/batch.shard-{shard}-of-{shards}.json"
    if not os.path.isfile(path):
        bad.append(f"{path} is missing")
        continue
    index = json.load(open(path))
    got = [(r["stem"], r["run"]) for r in index["runs"]]
    want = plan[len(plan) * shard // shards:len(plan) * (shard + 1) // shards]
    if index.get("shard") != {"index": shard, "count": shards}:
        bad.append(f"{path}: shard {index.get('shard')}, not {shard} of {shards}")
    if got != want:
        bad.append(f"{path}: runs {got}, not its slice {want}")
    for r in index["runs"]:
        if r["status"] != "complete":
            bad.append(f"{path}: {r['dir']} is {r['status']}")
        seeds[(r["stem"], r["run"])] = r["seed"]
    print(f"{os.path.basename(path)}: {', '.join(f'{s}/run_{k}' for s, k in got) or 'no runs'}")
found = {}
for row in csv.DictReader(open(runs_csv)):
    stem, run = row["dir"].rstrip("/").split("/")[-2:]
    found.setdefault((stem, int(run.removeprefix("run_"))), []).append(row)
for key in plan:
    rows = found.pop(key, [])
    what = f"report: {key[0]}/run_{key[1]}"
    if len(rows) != 1:
        bad.append(f"{what} found {len(rows)} times, not once")
        continue
    if rows[0]["status"] != "complete" or rows[0]["averaged"] != "yes":
        bad.append(f"{what} is {rows[0]['status']}, averaged: {rows[0]['averaged']}")
    if key in seeds and int(rows[0]["seed"]) != seeds[key]:
        bad.append(f"{what} has seed {rows[0]['seed']}, its shard index {seeds[key]}")
for key, rows in found.items():
    bad.append(f"report: {key[0]}/run_{key[1]} is not a run of the sweep ({len(rows)} rows)")
for b in bad:
    print("  " + b, file=sys.stderr)
if not bad:
    print(f"report: each of the {len(plan)} runs ({len(stems)} scene(s) x {runs}) once, complete")
sys.exit(1 if bad else 0)
EOF
    fail "the shard indexes or the report do not hold every run exactly once (above)"
}

# 1. The sweep as 4 array tasks.
submit -- --array=0-$((shards - 1))
watch_job
show_outputs
for ((k = 0; k < shards; k++)); do expect_task "$k" COMPLETED 0:0; done
check_runs
first_job=$job

# 2. Resume one shard: run_2 (shard 1 holds run_1 and run_2) lost its result.
rm "$out/single_forager/run_2/run.json"
submit SHARDS=$shards -- --array=1
watch_job
show_outputs
expect_task 1 COMPLETED 0:0
python3 - "$out/batch.shard-1-of-$shards.json" <<'EOF' ||
import json, sys
runs = {r["run"]: r for r in json.load(open(sys.argv[1]))["runs"]}
sys.exit(0 if runs[1].get("skipped") and not runs[2].get("skipped") else 1)
EOF
  fail "the resubmitted shard 1 did not skip run_1 and redo run_2 (its output above)"
echo "shard 1 again: run_1 skipped (complete), run_2 redone"
check_runs

# 3. An array that is not every index from 0 is refused by the script, before forager runs.
submit -- --array=0,3
watch_job
for k in 0 3; do
  expect_task "$k" FAILED 2:0
  grep -q "set SHARDS=N" "$tmp/jobs/slurm-${job}_$k.out" ||
    fail "task $k of --array=0,3 did not say why it refused: $(cat "$tmp/jobs/slurm-${job}_$k.out")"
done
echo "--array=0,3: both tasks refused: $(head -n 1 "$tmp/jobs/slurm-${job}_0.out")"

echo "$name: passed (array $first_job: $shards shards merged by forager report; resume; refusal)"
