#!/usr/bin/env python3
"""Two sets of runs of the same seeds side by side: what a change of one setting did, run by run.

Usage: scripts/paired_runs.py SET_A SET_B

SET_A and SET_B are folders holding run folders (run.json + events.csv) at any depth, e.g. the
--out of two `forager batch` calls that differ in one option. Runs are paired by their scene's
file name and their seed. For each pair: total time (min, "inc" for a run that did not
finish), deposits, pucks returned to the source, and whether the two event logs are the same
byte for byte (a setting that never came into play leaves a run as it was). Then, over the
pairs of each scene: how many are the same, how many changed and by how much (B - A, over the
pairs where both finished), and each set's mean +- sd of total time over its finished runs and
of deposits over all its paired runs (what compares runs that stopped at a time limit). Runs
without a partner are listed. Markdown on stdout; exit 2 when a set is missing or holds no run.
"""
import filecmp
import json
import os
import statistics
import sys


def fail(message):
    sys.stderr.write(f"paired_runs.py: {message}\n")
    sys.exit(2)


def runs_in(root):
    if not os.path.isdir(root):
        fail(f"{root}: no such folder")
    found = {}
    for folder, _, files in os.walk(root):
        if "run.json" not in files or "events.csv" not in files:
            continue
        path = os.path.join(folder, "run.json")
        try:
            with open(path) as f:
                run = json.load(f)
            key = (os.path.basename(run["scene"]), int(run["seed"]))
            status = run["status"]
        except (OSError, ValueError, KeyError, TypeError) as e:
            fail(f"{path}: {e}")
        if status == "running":
            continue  # under way (or interrupted): not a result yet
        found[key] = (folder, run)
    if not found:
        fail(f"{root}: no finished run folder (run.json + events.csv) in it")
    return found


def minutes(run):
    return run.get("sim_time_s", 0.0) / 60.0


def cell(run):
    t = "%.1f" % minutes(run) if run["status"] == "complete" else "inc (%.0f)" % minutes(run)
    return "%s | %d | %d" % (t, run.get("deposited", 0), run.get("returned_to_source", 0))


def mean_sd(values):
    if not values:
        return "-"
    if len(values) == 1:
        return "%.1f (1)" % values[0]
    return "%.1f +- %.1f (%d)" % (statistics.mean(values), statistics.stdev(values), len(values))


def main(argv):
    if len(argv) != 3 or argv[1].startswith("-"):
        sys.stderr.write(__doc__)
        return 2
    a, b = runs_in(argv[1]), runs_in(argv[2])
    print(f"A: {argv[1]}  \nB: {argv[2]}\n")
    print("| scene | seed | A: min | A: deposited | A: returned | B: min | B: deposited "
          "| B: returned | events |")
    print("|---|---|---|---|---|---|---|---|---|")
    rows = {}
    for key in sorted(set(a) & set(b)):
        (fa, ra), (fb, rb) = a[key], b[key]
        identical = filecmp.cmp(os.path.join(fa, "events.csv"), os.path.join(fb, "events.csv"),
                                shallow=False)
        rows.setdefault(key[0], []).append((ra, rb, identical))
        print(f"| {key[0]} | {key[1]} | {cell(ra)} | {cell(rb)} | "
              f"{'same' if identical else 'changed'} |")
    print()
    for scene, pairs in rows.items():  # one summary per scene: its runs are one experiment
        same = sum(identical for _, _, identical in pairs)
        deltas = [minutes(rb) - minutes(ra) for ra, rb, identical in pairs
                  if not identical and ra["status"] == rb["status"] == "complete"]
        print(f"{scene}: {len(pairs)} pairs: {same} with the same event log, "
              f"{len(pairs) - same} changed", end="")
        if deltas:
            print(f"; of the changed that both finished ({len(deltas)}), B took "
                  f"{statistics.mean(deltas):+.1f} min on average "
                  f"({sum(d < 0 for d in deltas)} faster, {sum(d > 0 for d in deltas)} slower)",
                  end="")
        print(".")
        for name, side in (("A", 0), ("B", 1)):
            done = [minutes(p[side]) for p in pairs if p[side]["status"] == "complete"]
            deposited = [p[side].get("deposited", 0) for p in pairs]
            print(f"{scene}: {name}, total time of the paired runs that finished: "
                  f"{mean_sd(done)} min; deposits of all its paired runs: {mean_sd(deposited)}")
    for name, mine, other in (("A", a, b), ("B", b, a)):
        alone = sorted(set(mine) - set(other))
        if alone:
            print(f"only in {name}: " + ", ".join(f"{s} seed {n}" for s, n in alone))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except BrokenPipeError:
        sys.exit(0)
