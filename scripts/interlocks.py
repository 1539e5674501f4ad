#!/usr/bin/env python3
"""Pairs of robots standing nose to nose: the episodes, from a run's trajectory.

  scripts/interlocks.py RUN_DIR [--gap METRES] [--facing DEGREES] [--min-s SECONDS]

RUN_DIR is a `forager run --trajectory S` output folder (its trajectory.csv). A pair of camera
robots stands nose to nose in a sample when their centres lie within --gap of each other
(default 0.2 m: two Bupimos whose gripper arms, 7 cm ahead of a 10 cm base, overlap) and each
faces the other (the bearing to the other's centre within --facing of its heading, default
45 degrees). An episode is a run of consecutive samples in which a pair does; it ends at the
first sample in which the pair does not (or at the trajectory's end, marked "to the end").
Prints every episode of at least --min-s seconds (default 30), then the robot-pair seconds they
add up to, against the trajectory's length: two Bupimos whose fork grippers mesh, each arm in
the other's mouth, stay so for minutes (docs/reproduction.md, "The Bupimo scenes").
"""
import argparse
import csv
import math
import os
import sys


def read_robots(path):
  """{time: {robot name: (x, y, heading)}} of the camera robots, in time order."""
  samples = {}
  with open(path, newline='') as f:
    for row in csv.DictReader(f):
      if row['kind'] != 'robot':
        continue
      samples.setdefault(float(row['time_s']), {})[row['name']] = (
          float(row['x']), float(row['y']), float(row['heading_rad']))
  return dict(sorted(samples.items()))


def faces(a, b, limit):
  """Whether the robot at pose a faces the centre of b within `limit` radians."""
  off = math.atan2(b[1] - a[1], b[0] - a[0]) - a[2]
  return abs(math.atan2(math.sin(off), math.cos(off))) <= limit


def episodes(samples, gap, facing):
  """[(robot a, robot b, start s, end s, to_the_end)] for every pair nose to nose."""
  limit = math.radians(facing)
  since = {}
  found = []
  times = list(samples)
  for t in times:
    poses = samples[t]
    names = sorted(poses)
    now = set()
    for i, a in enumerate(names):
      for b in names[i + 1:]:
        pa, pb = poses[a], poses[b]
        if (math.hypot(pa[0] - pb[0], pa[1] - pb[1]) < gap and faces(pa, pb, limit)
            and faces(pb, pa, limit)):
          now.add((a, b))
    for pair in now:
      since.setdefault(pair, t)
    for pair in [p for p in since if p not in now]:
      found.append((pair[0], pair[1], since.pop(pair), t, False))
  for pair, start in since.items():
    found.append((pair[0], pair[1], start, times[-1], True))
  return sorted(found, key=lambda e: (e[2], e[0], e[1]))


def main():
  ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
  ap.add_argument('run_dir')
  ap.add_argument('--gap', type=float, default=0.2)
  ap.add_argument('--facing', type=float, default=45.0)
  ap.add_argument('--min-s', type=float, default=30.0)
  args = ap.parse_args()
  path = os.path.join(args.run_dir, 'trajectory.csv')
  if not os.path.isfile(path):
    sys.exit('interlocks.py: %s: no such file (a `forager run --trajectory S` folder)' % path)
  samples = read_robots(path)
  if not samples:
    sys.exit('interlocks.py: %s: no robot rows' % path)
  total = 0.0
  for a, b, start, end, open_end in episodes(samples, args.gap, args.facing):
    if end - start < args.min_s:
      continue
    total += end - start
    print('%s and %s nose to nose from %.1f s to %.1f s%s (%.1f s)'
          % (a, b, start, end, ' (to the end)' if open_end else '', end - start))
  length = list(samples)[-1] - list(samples)[0]
  print('Robot pairs nose to nose for %.1f s in episodes of at least %g s, in a trajectory of '
        '%.1f s.' % (total, args.min_s, length))


if __name__ == '__main__':
  main()
