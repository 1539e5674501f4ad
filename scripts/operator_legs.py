#!/usr/bin/env python3
"""What the scripted operator did in runs: legs, waits and fetches from operator.csv.

Usage: scripts/operator_legs.py [--window MIN] RUN_DIR [RUN_DIR ...]

For each run folder (one holding operator.csv and run.json) and each beacon: how many legs of
each kind (to_source, at_source, to_nest, at_nest) it began and how long they lasted (mean and
longest, min), what ended its waits (the `detail` of the next leg), and its fetches (`herd`):
how many, their time in all, and how many followers were given up (`left_behind`); the operator's turns of attention
(`focus`, one beacon driven at a time): how many, the longest, those over 10 min. With
--window the time on each kind of leg is also given per window of MIN simulated minutes, as
shares of the window. The operator log's format: docs/CONVENTIONS.md.
"""
import argparse
import collections
import csv
import json
import os
import signal
import sys

LEGS = ("to_source", "at_source", "to_nest", "at_nest")


def read_run(path):
    log = os.path.join(path, "operator.csv")
    try:
        with open(log, newline="") as f:
            rows = list(csv.DictReader(f))
        with open(os.path.join(path, "run.json")) as f:
            run = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"operator_legs.py: {path}: {e}")
    if rows and set(rows[0].keys()) != {"time_s", "beacon", "decision", "robot", "detail"}:
        sys.exit(f"operator_legs.py: {log}: not an operator log (header {list(rows[0].keys())})")
    return rows, float(run.get("sim_time_s", 0.0)), run


def spans(rows, end):
    """Per beacon, the legs as (kind, start, end, why) and the fetches as (start, end, how)."""
    legs = collections.defaultdict(list)
    fetches = collections.defaultdict(list)
    open_leg, open_fetch = {}, {}
    for r in rows:
        t, b, d = float(r["time_s"]), r["beacon"], r["decision"]
        if d in LEGS:
            if b in open_leg:
                kind, t0, why = open_leg[b]
                legs[b].append((kind, t0, t, why))
            open_leg[b] = (d, t, r["detail"])
        elif d == "herd":
            open_fetch[b] = t
        elif d == "herd_end" and b in open_fetch:
            fetches[b].append((open_fetch.pop(b), t, r["detail"]))
    for b, (kind, t0, why) in open_leg.items():
        legs[b].append((kind, t0, end, why))
    for b, t0 in open_fetch.items():
        fetches[b].append((t0, end, "run_ended"))
    return legs, fetches


def focus_spans(rows, end):
    """The operator's attention (one_beacon_at_a_time): (beacon, start, end) from its focus notes."""
    out, cur = [], None
    for r in rows:
        if r["decision"] not in ("focus", "released"):
            continue
        t = float(r["time_s"])
        if cur is not None:
            out.append((cur[0], cur[1], t))
        cur = (r["beacon"], t) if r["decision"] == "focus" else None
    if cur is not None:
        out.append((cur[0], cur[1], end))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--window", type=float, default=0, help="minutes per window (0: none)")
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    for path in a.runs:
        rows, end, run = read_run(path)
        legs, fetches = spans(rows, end)
        print(f"{path}: {run.get('status')}, {run.get('deposited')} deposited, "
              f"{end / 60:.1f} min, operator {run.get('operator')}")
        if not legs:
            print("  no decisions logged")
        focus = focus_spans(rows, end)
        if focus:
            longest = max(focus, key=lambda f: f[2] - f[1])
            long = [f for f in focus if f[2] - f[1] > 600]
            print(f"  focus: {len(focus)} turns, longest {(longest[2] - longest[1]) / 60:.1f} min "
                  f"({longest[0]} from {longest[1] / 60:.1f} min); {len(long)} over 10 min, "
                  f"{sum(f[2] - f[1] for f in long) / 60:.1f} min in all")
        for b in sorted(legs):
            print(f"  {b}:")
            for kind in LEGS:
                mine = [(t1 - t0) / 60 for k, t0, t1, _ in legs[b] if k == kind]
                if not mine:
                    continue
                whys = collections.Counter(w for k, _, _, w in legs[b] if k == kind)
                why = ", ".join(f"{w or '-'} {n}" for w, n in whys.most_common())
                print(f"    {kind:9s} {len(mine):3d} legs, mean {sum(mine) / len(mine):5.1f} min, "
                      f"longest {max(mine):5.1f}, all {sum(mine):6.1f} min"
                      + (f"   ({why})" if kind in ("to_source", "to_nest") else ""))
            f = fetches.get(b, [])
            how = collections.Counter(h for _, _, h in f)
            print(f"    herd      {len(f):3d} fetches, {sum(t1 - t0 for t0, t1, _ in f) / 60:6.1f} min "
                  f"in all ({', '.join(f'{h} {n}' for h, n in how.most_common())})")
            if a.window > 0:
                w = a.window * 60
                for k in range(int(end // w) + 1):
                    lo, hi = k * w, min((k + 1) * w, end)
                    if hi - lo < 1:
                        continue
                    share = collections.Counter()
                    for kind, t0, t1, _ in legs[b]:
                        share[kind] += max(0.0, min(t1, hi) - max(t0, lo))
                    herd = sum(max(0.0, min(t1, hi) - max(t0, lo)) for t0, t1, _ in f)
                    print(f"      {lo / 60:5.0f}-{hi / 60:5.0f} min: "
                          + " ".join(f"{kind} {share[kind] / (hi - lo):4.2f}" for kind in LEGS)
                          + f"  herding {herd / (hi - lo):4.2f}")


if __name__ == "__main__":
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # quiet under `| head`
    main()
