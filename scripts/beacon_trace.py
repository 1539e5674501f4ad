#!/usr/bin/env python3
"""Where the beacons went and who stayed with them: a table from a run's trajectory.

  scripts/beacon_trace.py RUN_DIR [--every SECONDS] [--sight METRES]

RUN_DIR is a `forager run --trajectory S` output folder (run.json, trajectory.csv). Every
--every seconds (default 60) of the trajectory, for each beacon: its distance to the source
and to the nest marker (m), how many of its own followers (the robots that rank its colour
first, run.json settings.robots) are within --sight of it (default 1.5 m, the scripted
operator's sight), and how far its farthest follower is. The markers' positions come from the
run's scene file (geoms nest_marker and source_marker). Prints a Markdown table.

With --near METRES it also prints how often a robot's centre lay within METRES of a beacon's,
over every (robot, beacon) pair and trajectory sample, split by whether the beacon stood (moved
less than 1 cm since the sample before) or moved: with beacons that touch only the walls
(forager_beacon_contacts walls) this is how much the robots drove through them.
"""
import argparse
import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET


def marker_positions(scene):
  """(x, y) of the geoms named nest_marker and source_marker, summed over their bodies' pos."""
  found = {}

  def walk(node, ox, oy):
    for child in node:
      if child.tag == 'body':
        p = [float(v) for v in child.get('pos', '0 0 0').split()]
        walk(child, ox + p[0], oy + p[1])
      elif child.tag == 'geom' and child.get('name') in ('nest_marker', 'source_marker'):
        p = [float(v) for v in child.get('pos', '0 0 0').split()]
        found[child.get('name')] = (ox + p[0], oy + p[1])

  root = ET.parse(scene).getroot()
  for world in root.iter('worldbody'):
    walk(world, 0.0, 0.0)
  missing = [n for n in ('nest_marker', 'source_marker') if n not in found]
  if missing:
    raise SystemExit('beacon_trace: %s: no geom %s' % (scene, ', '.join(missing)))
  return found['nest_marker'], found['source_marker']


def main():
  ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
  ap.add_argument('run_dir')
  ap.add_argument('--every', type=float, default=60)
  ap.add_argument('--sight', type=float, default=1.5)
  ap.add_argument('--near', type=float, default=None)
  a = ap.parse_args()
  run_json = os.path.join(a.run_dir, 'run.json')
  traj = os.path.join(a.run_dir, 'trajectory.csv')
  for path in (run_json, traj):
    if not os.path.isfile(path):
      sys.exit('beacon_trace: %s: no such file (a forager run --trajectory folder?)' % path)
  with open(run_json) as f:
    run = json.load(f)
  settings = run['settings']
  beacons = [(b['name'], b['colour']) for b in settings['beacons']]
  if not beacons:
    sys.exit('beacon_trace: %s: the run has no beacons' % run_json)
  followers = {name: [r['name'] for r in settings['robots']
                      if r.get('priorities') and r['priorities'][0] == colour]
               for name, colour in beacons}
  nest, source = marker_positions(run['scene'])
  frames = {}
  with open(traj) as f:
    for row in csv.DictReader(f):
      t = float(row['time_s'])
      frames.setdefault(t, {})[row['name']] = (float(row['x']), float(row['y']))
  print('Run %s (%s, seed %s, %s perception); nest (%.2f, %.2f), source (%.2f, %.2f).\n'
        % (a.run_dir, os.path.basename(run['scene']), run.get('seed'), run.get('perception'),
           nest[0], nest[1], source[0], source[1]))
  head = '| min |' + ''.join(' %s: to source, to nest (m) | followers within %g m | farthest (m) |'
                             % (name, a.sight) for name, _ in beacons)
  print(head)
  print('|---|' + '---|---|---|' * len(beacons))
  next_t = 0.0
  for t in sorted(frames):
    if t + 1e-6 < next_t:
      continue
    next_t = t + a.every
    cells = []
    for name, _ in beacons:
      bx, by = frames[t][name]
      ds = [math.hypot(frames[t][r][0] - bx, frames[t][r][1] - by)
            for r in followers[name] if r in frames[t]]
      cells.append(' %.1f, %.1f | %d of %d | %.1f |'
                   % (math.hypot(bx - source[0], by - source[1]),
                      math.hypot(bx - nest[0], by - nest[1]),
                      sum(d <= a.sight for d in ds), len(ds), max(ds) if ds else float('nan')))
    print('| %.1f |' % (t / 60) + ''.join(cells))
  if a.near is not None:
    print()
    print(near_share(frames, [name for name, _ in beacons],
                     [r['name'] for r in settings['robots']], a.near))


def near_share(frames, beacons, robots, near):
  """The --near line: robot-beacon samples within `near`, while the beacon stood and moved."""
  counts = {True: [0, 0], False: [0, 0]}  # stood: [near, all]
  times = sorted(frames)
  for before, t in zip(times, times[1:]):
    for b in beacons:
      if b not in frames[t] or b not in frames[before]:
        continue
      stood = math.dist(frames[t][b], frames[before][b]) < 0.01
      for r in robots:
        if r in frames[t]:
          counts[stood][0] += math.dist(frames[t][b], frames[t][r]) < near
          counts[stood][1] += 1

  def share(c):
    return '%d of %d (%.1f %%)' % (c[0], c[1], 100.0 * c[0] / c[1] if c[1] else 0.0)

  return ('Robots within %g m of a beacon: %s robot-beacon samples while it stood, %s while it '
          'moved.' % (near, share(counts[True]), share(counts[False])))


if __name__ == '__main__':
  main()
