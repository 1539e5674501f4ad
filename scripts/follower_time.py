#!/usr/bin/env python3
"""Whose company the robots kept: shares of robot-time from a run's event log.

  scripts/follower_time.py RUN_DIR [RUN_DIR ...] [--until SECONDS]

For each RUN_DIR (a `forager run` output folder: run.json, events.csv) and each robot with a
priority list (run.json settings.robots), the time from its experiment_start to its
experiment_end (or --until) split three ways by its behaviour events:
  own:   following its first-ranked beacon, or wandering round it (a follow_beacon or wander
         event whose detail names that colour);
  other: the same with another beacon's colour;
  alone: everything else (approaching, picking up, depositing, wandering with no beacon).
Prints a Markdown table, one row per run, the shares of the swarm's robot-time summed over its
robots.
"""
import argparse
import csv
import json
import os
import sys


def shares(run_dir, until):
  with open(os.path.join(run_dir, 'run.json')) as f:
    robots = json.load(f)['settings']['robots']
  first = {r['name']: r['priorities'][0] for r in robots if r.get('priorities')}
  if not first:
    sys.exit('follower_time: %s: no robot has a priority list (an HSI run?)' % run_dir)
  state, since = {}, {}
  total = {'own': 0.0, 'other': 0.0, 'alone': 0.0}

  def close(name, t):
    if name in state:
      total[state[name]] += max(0.0, min(t, until) - since[name])
      del state[name]

  with open(os.path.join(run_dir, 'events.csv')) as f:
    for row in csv.DictReader(f):
      name, event, detail = row['robot'], row['event'], row['detail']
      if name not in first:
        continue
      t = float(row['time_s'])
      if event == 'experiment_end':
        close(name, t)
        continue
      if event in ('puck_deposited',):
        continue  # the world's record, not a behaviour
      if event == 'follow_beacon' or (event.startswith('wander') and detail):
        kind = 'own' if detail == first[name] else 'other'
      else:
        kind = 'alone'
      close(name, t)
      if t < until:
        state[name], since[name] = kind, t
  for name in list(state):
    close(name, until)
  whole = sum(total.values())
  return {k: v / whole if whole else 0.0 for k, v in total.items()}, len(first)


def main():
  ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
  ap.add_argument('run_dirs', nargs='+')
  ap.add_argument('--until', type=float, default=float('inf'))
  a = ap.parse_args()
  print('| run | robots | own beacon | other beacon | alone |')
  print('|---|---|---|---|---|')
  for d in a.run_dirs:
    for path in ('run.json', 'events.csv'):
      if not os.path.isfile(os.path.join(d, path)):
        sys.exit('follower_time: %s: no such file (a forager run folder?)' % os.path.join(d, path))
    s, n = shares(d, a.until)
    print('| %s | %d | %.3f | %.3f | %.3f |' % (d, n, s['own'], s['other'], s['alone']))


if __name__ == '__main__':
  main()
