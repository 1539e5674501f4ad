#!/usr/bin/env python3
"""`models/generate.py scene` end to end: scenes made from the command line load and run in the
real forager with the robots apart at the start and the priority lists asked for; bad
combinations are refused with exit 2, naming the option (the generator) or the field (the
scene reader).

Usage: scene_cli_test.py FORAGER_BINARY   (from the source tree; ctest: models_scene_cli_test)
"""

import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GENERATE = os.path.join(ROOT, 'models', 'generate.py')
FAILURES = []

# A SimBot seen from above (models/README.md, SimBot): chassis +-5 cm, gripper cuboids from 5
# to 12 cm ahead whose outer faces lie 3.2 cm out; a BeaconBot is the chassis alone.
SIMBOT_PARTS = [(-0.05, 0.05, -0.05, 0.05), (0.05, 0.12, -0.032, 0.032)]
BEACON_PARTS = [(-0.05, 0.05, -0.05, 0.05)]


def check(ok, what):
  print(('ok    ' if ok else 'FAIL  ') + what)
  if not ok:
    FAILURES.append(what)


def generate(*args):
  return subprocess.run([sys.executable, GENERATE, 'scene'] + list(args), capture_output=True,
                        text=True)


def corners(x, y, heading, part):
  x0, x1, y0, y1 = part
  c, s = math.cos(heading), math.sin(heading)
  return [(x + c * px - s * py, y + s * px + c * py) for px, py in
          ((x0, y0), (x1, y0), (x1, y1), (x0, y1))]


def rectangles_overlap(a, b):
  """Separating axis test of two convex quadrilaterals (lists of 4 corners)."""
  for poly in (a, b):
    for i in range(4):
      (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % 4]
      nx, ny = y1 - y0, x0 - x1
      pa = [nx * x + ny * y for x, y in a]
      pb = [nx * x + ny * y for x, y in b]
      if max(pa) <= min(pb) or max(pb) <= min(pa):
        return False
  return True


def overlapping(poses):
  """Pairs of robots (name, x, y, heading) whose footprints overlap."""
  shapes = [(name, [corners(x, y, h, p) for p in
                    (BEACON_PARTS if name.startswith('beacon') else SIMBOT_PARTS)])
            for name, x, y, h in poses]
  pairs = []
  for i in range(len(shapes)):
    for j in range(i + 1, len(shapes)):
      if any(rectangles_overlap(a, b) for a in shapes[i][1] for b in shapes[j][1]):
        pairs.append((shapes[i][0], shapes[j][0]))
  return pairs


def scene_priorities(path):
  root = ET.parse(path).getroot()
  return {t.get('name')[len('forager_priority_'):]: t.get('data').split(',')
          for t in root.iter('text') if t.get('name').startswith('forager_priority_')}


def run_scene(forager, scene, out):
  env = dict(os.environ, EGL_PLATFORM='surfaceless')
  return subprocess.run([forager, 'run', scene, '--max-time', '20', '--trajectory', '1', '--out',
                         out], capture_output=True, text=True, env=env, cwd=ROOT)


def start_poses(trajectory):
  with open(trajectory, newline='') as f:
    rows = [r for r in csv.DictReader(f) if r['kind'] in ('robot', 'beacon')]
  t0 = min(float(r['time_s']) for r in rows)
  return [(r['name'], float(r['x']), float(r['y']), float(r['heading_rad'])) for r in rows
          if float(r['time_s']) == t0]


def rotated(colours, k):
  return colours[k:] + colours[:k]


def main():
  forager = os.path.abspath(sys.argv[1])
  # The overlap check itself: 10 cm apart side by side is clear, 5 cm or a gripper into a
  # neighbour's side is not.
  check(not overlapping([('simbot_0', 0, 0, 0), ('simbot_1', 0, 0.101, 0)]) and
        overlapping([('simbot_0', 0, 0, 0), ('simbot_1', 0, 0.05, 0)]) and
        overlapping([('simbot_0', 0, 0, 0), ('beacon_0', 0.16, 0, math.pi / 2)]),
        'the footprint check tells touching from clear')
  four = ['green', 'cyan', 'pink', 'orange']
  tmp = tempfile.mkdtemp(prefix='forager_scene_cli_')
  priorities_file = os.path.join(tmp, 'priorities.json')
  own = {'simbot_%d' % i: (['pink', 'green', 'cyan'] if i % 3 else ['cyan', 'pink'])
         for i in range(9)}
  with open(priorities_file, 'w') as f:
    json.dump(own, f)
  cases = [
      # name, arguments, the robots' expected lists, robots, beacons
      ('split20', ['--robots', '20', '--beacons', '4', '--density', '0.8', '--pucks', '10'],
       {'simbot_%d' % i: rotated(four, i // 5) for i in range(20)}, 20, 4),
      ('roundrobin20', ['--robots', '20', '--beacons', '4', '--arena', '4',
                        '--priorities', 'round-robin', '--pucks', '10'],
       {'simbot_%d' % i: rotated(four, i % 4) for i in range(20)}, 20, 4),
      ('file9', ['--robots', '9', '--beacons', '3', '--colours', 'pink,green,cyan', '--priorities',
                 priorities_file, '--nest', '0,1.5', '--source', '0,-1.5', '--at-source', '5',
                 '--pucks', '12'], own, 9, 3),
      ('dense40', ['--robots', '40', '--density', '2', '--pucks', '5'], {}, 40, 0),
      ('spread24', ['--robots', '24', '--beacons', '2', '--density', '0.24', '--pucks', '12',
                    '--at-source', '12', '--start', 'spread'],
       {'simbot_%d' % i: rotated(['green', 'cyan'], i // 12) for i in range(24)}, 24, 2),
      ('same6', ['--robots', '6', '--beacons', '2', '--priorities', 'same'],
       {'simbot_%d' % i: ['green', 'cyan'] for i in range(6)}, 6, 2),
      ('walls6', ['--robots', '6', '--beacons', '2', '--beacon-contacts', 'walls'],
       {'simbot_%d' % i: rotated(['green', 'cyan'], i // 3) for i in range(6)}, 6, 2),
      ('held6', ['--robots', '6', '--beacons', '2', '--beacon-contacts', 'held'],
       {'simbot_%d' % i: rotated(['green', 'cyan'], i // 3) for i in range(6)}, 6, 2),
  ]
  for name, args, expected, n_robots, n_beacons in cases:
    scene = os.path.join(tmp, name + '.xml')
    g = generate(*(args + ['--out', scene]))
    check(g.returncode == 0, '%s: generated (%s)' % (name, g.stderr.strip()))
    if g.returncode != 0:
      continue
    check(scene_priorities(scene) == expected, '%s: the scene holds the priorities asked for'
          % name)
    out = os.path.join(tmp, name)
    r = run_scene(forager, scene, out)
    check(r.returncode == 3, '%s: forager run --max-time 20 stops as incomplete (rc %d: %s)'
          % (name, r.returncode, r.stderr.strip()[-400:]))
    if r.returncode != 3:
      continue
    with open(os.path.join(out, 'run.json')) as f:
      settings = json.load(f)['settings']
    check({x['name']: x['priorities'] for x in settings['robots'] if x['priorities']} == expected,
          '%s: run.json: the world runs those priorities' % name)
    check(len(settings['robots']) == n_robots and len(settings['beacons']) == n_beacons,
          '%s: run.json: %d robots, %d beacons' % (name, n_robots, n_beacons))
    contacts = (args[args.index('--beacon-contacts') + 1] if '--beacon-contacts' in args
                else 'all')
    check(settings.get('beacon_contacts') == contacts,
          '%s: run.json: beacon_contacts %s (%s)' % (name, contacts, settings.get('beacon_contacts')))
    poses = start_poses(os.path.join(out, 'trajectory.csv'))
    check(len(poses) == n_robots + n_beacons, '%s: trajectory: every robot and beacon' % name)
    if n_beacons:
      # scripts/beacon_trace.py on the run: a row every 10 s (0, 10, 20), each beacon's
      # distances and its followers (the robots ranking its colour first) counted.
      t = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'beacon_trace.py'), out,
                          '--every', '10'], capture_output=True, text=True)
      rows = [l for l in t.stdout.splitlines() if re.match(r'\| \d', l)]
      firsts = [x['priorities'][0] for x in settings['robots'] if x['priorities']]
      counts = ['of %d |' % firsts.count(b['colour']) for b in settings['beacons']]
      check(t.returncode == 0 and len(rows) == 3 and
            all(c in rows[0] for c in counts) and 'beacon_%d:' % (n_beacons - 1) in t.stdout,
            '%s: beacon_trace.py tabulates the run (rc %d: %s%s)'
            % (name, t.returncode, t.stderr.strip(), t.stdout[-300:]))
    pairs = overlapping(poses)
    check(not pairs, '%s: no two footprints overlap at the start %s' % (name, pairs[:3]))
    if '--start' in args:
      # Spread over the arena (10 m: density 0.24), not round the nest: the robots span most of
      # it both ways, and none starts within the nest zone (0.35 m).
      xs = [x for n, x, y, h in poses if n.startswith('simbot')]
      ys = [y for n, x, y, h in poses if n.startswith('simbot')]
      side = math.sqrt(24 / 0.24)
      check(max(xs) - min(xs) > 0.6 * side and max(ys) - min(ys) > 0.6 * side,
            '%s: the robots span the arena (%.1f x %.1f m of %.1f)'
            % (name, max(xs) - min(xs), max(ys) - min(ys), side))
      nest_x = side / 2 - 0.25
      check(all(math.hypot(x - nest_x, y) > 0.35 for x, y in zip(xs, ys)),
            '%s: no robot starts in the nest zone' % name)

  # scripts/follower_time.py on a hand-made run: robot a (green first) spends 0-10 s with
  # green, 10-30 s with cyan (wandering round it), 30-40 s alone; robot b (cyan first) 0-40 s
  # alone but for 20-30 s following cyan. Robot-time 80 s: own 20, other 20, alone 40.
  hand = os.path.join(tmp, 'hand')
  os.makedirs(hand)
  with open(os.path.join(hand, 'run.json'), 'w') as f:
    json.dump({'settings': {'robots': [{'name': 'a', 'priorities': ['green', 'cyan']},
                                       {'name': 'b', 'priorities': ['cyan', 'green']}]}}, f)
  with open(os.path.join(hand, 'events.csv'), 'w') as f:
    f.write('time_s,robot,event,detail\n0,a,experiment_start,\n0,a,follow_beacon,green\n'
            '0,b,experiment_start,\n0,b,approach_source,\n10,a,wander_without_puck,cyan\n'
            '20,b,follow_beacon,cyan\n25,b,puck_deposited,puck_01\n30,a,approach_nest,\n'
            '30,b,wander_with_puck,\n40,a,experiment_end,\n40,b,experiment_end,\n')
  ft = os.path.join(ROOT, 'scripts', 'follower_time.py')
  t = subprocess.run([sys.executable, ft, hand], capture_output=True, text=True)
  check(t.returncode == 0 and '| 2 | 0.250 | 0.250 | 0.500 |' in t.stdout,
        'follower_time.py: shares of robot-time (rc %d: %s%s)' % (t.returncode, t.stderr, t.stdout))
  t = subprocess.run([sys.executable, ft, hand, '--until', '20'], capture_output=True, text=True)
  check(t.returncode == 0 and '| 2 | 0.250 | 0.250 | 0.500 |' in t.stdout,
        'follower_time.py --until 20: a 10 s own and 10 s other, b 20 s alone (%s)' % t.stdout)
  t = subprocess.run([sys.executable, ft, os.path.join(tmp, 'nowhere')], capture_output=True,
                     text=True)
  check(t.returncode != 0 and 'no such file' in t.stderr,
        'follower_time.py: a folder without a run is named (%s)' % t.stderr.strip())

  # scripts/beacon_trace.py --near on a hand-made trajectory of the Bupimo HSI scene: beacon_0
  # stands at (0, 0) for samples 0-2 s and moves 0.1 m a sample from 3 s; robot a sits 5 cm
  # from it at 1 s and 4 s (stood, moved), robot b always 1 m away. Pairs: 4 stood samples
  # (1 s, 2 s for a and b), 4 moved (3 s, 4 s); 1 near in each.
  near = os.path.join(tmp, 'near')
  os.makedirs(near)
  with open(os.path.join(near, 'run.json'), 'w') as f:
    json.dump({'scene': os.path.join(ROOT, 'models', 'bupimo_hsi.xml'), 'seed': 1,
               'perception': 'rendered',
               'settings': {'robots': [{'name': 'a', 'priorities': ['green']},
                                       {'name': 'b', 'priorities': ['green']}],
                            'beacons': [{'name': 'beacon_0', 'colour': 'green'}]}}, f)
  beacon_x = [0, 0, 0, 0.1, 0.2]
  a_x = [0.5, 0.05, 0.5, 0.5, 0.25]
  with open(os.path.join(near, 'trajectory.csv'), 'w') as f:
    f.write('time_s,kind,name,x,y,heading_rad,state\n')
    for i in range(5):
      f.write('%d,beacon,beacon_0,%g,0,0,\n%d,robot,a,%g,0,0,\n%d,robot,b,%g,1,0,\n'
              % (i, beacon_x[i], i, a_x[i], i, beacon_x[i]))
  t = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'beacon_trace.py'), near,
                      '--near', '0.12'], capture_output=True, text=True)
  check(t.returncode == 0 and 'Robots within 0.12 m of a beacon: 1 of 4 (25.0 %) robot-beacon '
        'samples while it stood, 1 of 4 (25.0 %) while it moved.' in t.stdout,
        'beacon_trace.py --near: shares while the beacon stood and moved (rc %d: %s%s)'
        % (t.returncode, t.stderr.strip(), t.stdout[-300:]))

  # scripts/interlocks.py on a hand-made trajectory: robot a at the origin facing east; b 18 cm
  # east of it facing west (nose to nose) at 0-30 s, 1 m away at 40 s, back at 50 s (the end);
  # c 15 cm north of a facing it, but a does not face c. One episode of 40 s is printed; the
  # one at the end, 0 s long, is below --min-s.
  locks = os.path.join(tmp, 'locks')
  os.makedirs(locks)
  with open(os.path.join(locks, 'trajectory.csv'), 'w') as f:
    f.write('time_s,kind,name,x,y,heading_rad,state\n')
    for t in range(0, 60, 10):
      f.write('%d,robot,a,0,0,0,\n%d,robot,b,%g,0,%g,\n%d,robot,c,0,0.15,%g,\n'
              '%d,beacon,beacon_0,0.09,0,0,green\n'
              % (t, t, 1.0 if t == 40 else 0.18, math.pi, t, -math.pi / 2, t))
  t = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'interlocks.py'), locks],
                     capture_output=True, text=True)
  check(t.returncode == 0 and t.stdout == 'a and b nose to nose from 0.0 s to 40.0 s (40.0 s)\n'
        'Robot pairs nose to nose for 40.0 s in episodes of at least 30 s, in a trajectory of '
        '50.0 s.\n', 'interlocks.py: the 40 s episode of a and b (rc %d: %s%s)'
        % (t.returncode, t.stderr.strip(), t.stdout))
  t = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'interlocks.py'), locks,
                      '--min-s', '0', '--facing', '100'], capture_output=True, text=True)
  check(t.returncode == 0 and 'a and c nose to nose from 0.0 s to 50.0 s (to the end)' in t.stdout
        and 'a and b nose to nose from 50.0 s to 50.0 s (to the end) (0.0 s)' in t.stdout,
        'interlocks.py --facing 100 --min-s 0: a and c too, and the episode at the end (%s)'
        % t.stdout)

  # scripts/operator_legs.py on a hand-made operator log: beacon_0 goes out at 0 s, waits at
  # the source from 120 s, heads back at 150 s (done) and waits at the nest from 240 s to the
  # run's end at 300 s; one fetch of 15 s; the operator's attention on it from 0 to 240 s.
  legs_run = os.path.join(tmp, 'legs')
  os.makedirs(legs_run)
  with open(os.path.join(legs_run, 'run.json'), 'w') as f:
    json.dump({'status': 'complete', 'deposited': 2, 'sim_time_s': 300, 'operator': 'scripted'}, f)
  with open(os.path.join(legs_run, 'operator.csv'), 'w') as f:
    f.write('time_s,beacon,decision,robot,detail\n0.000,beacon_0,to_source,,start\n'
            '0.000,beacon_0,focus,,\n30.000,beacon_0,herd,simbot_1,lagging\n'
            '45.000,beacon_0,herd_end,simbot_1,reached\n120.000,beacon_0,at_source,,1 2\n'
            '150.000,beacon_0,to_nest,,done\n240.000,beacon_0,at_nest,,3 4\n'
            '240.000,beacon_0,released,,\n')
  t = subprocess.run([sys.executable, os.path.join(ROOT, 'scripts', 'operator_legs.py'), legs_run],
                     capture_output=True, text=True)
  expected = ['complete, 2 deposited, 5.0 min, operator scripted',
              'focus: 1 turns, longest 4.0 min (beacon_0 from 0.0 min); 0 over 10 min',
              'to_source   1 legs, mean   2.0 min, longest   2.0, all    2.0 min   (start 1)',
              'at_source   1 legs, mean   0.5 min', 'to_nest     1 legs, mean   1.5 min',
              '(done 1)', 'at_nest     1 legs, mean   1.0 min',
              'herd        1 fetches,    0.2 min in all (reached 1)']
  check(t.returncode == 0 and all(e in t.stdout for e in expected),
        'operator_legs.py: legs, reasons, the fetch and the turn of attention (rc %d: %s%s)'
        % (t.returncode, t.stderr, t.stdout))

  # scripts/paired_runs.py on two hand-made sets of the same seeds: seed 1 the same event log
  # in both, seed 2 changed and 2 min faster in B, seed 3 unfinished in A, seed 4 in B alone.
  def hand_run(root, seed, minutes, status, events):
    folder = os.path.join(root, 'scene', 'run_%d' % seed)
    os.makedirs(folder)
    with open(os.path.join(folder, 'run.json'), 'w') as f:
      json.dump({'scene': 'models/scene.xml', 'seed': seed, 'status': status,
                 'sim_time_s': 60 * minutes, 'deposited': 3, 'returned_to_source': 1}, f)
    with open(os.path.join(folder, 'events.csv'), 'w') as f:
      f.write(events)
  set_a, set_b = os.path.join(tmp, 'set_a'), os.path.join(tmp, 'set_b')
  hand_run(set_a, 1, 10, 'complete', 'one\n')
  hand_run(set_b, 1, 10, 'complete', 'one\n')
  hand_run(set_a, 2, 12, 'complete', 'two\n')
  hand_run(set_b, 2, 10, 'complete', 'two, otherwise\n')
  hand_run(set_a, 3, 30, 'incomplete', 'three\n')
  hand_run(set_b, 3, 14, 'complete', 'three, finished\n')
  hand_run(set_b, 4, 9, 'complete', 'four\n')
  paired = os.path.join(ROOT, 'scripts', 'paired_runs.py')
  t = subprocess.run([sys.executable, paired, set_a, set_b], capture_output=True, text=True)
  expected = ['| scene.xml | 1 | 10.0 | 3 | 1 | 10.0 | 3 | 1 | same |',
              '| scene.xml | 2 | 12.0 | 3 | 1 | 10.0 | 3 | 1 | changed |',
              '| scene.xml | 3 | inc (30) | 3 | 1 | 14.0 | 3 | 1 | changed |',
              'scene.xml: 3 pairs: 1 with the same event log, 2 changed; of the changed that both '
              'finished (1), B took -2.0 min on average (1 faster, 0 slower).',
              'scene.xml: A, total time of the paired runs that finished: 11.0 +- 1.4 (2) min; '
              'deposits of all its paired runs: 3.0 +- 0.0 (3)',
              'scene.xml: B, total time of the paired runs that finished: 11.3 +- 2.3 (3) min',
              'only in B: scene.xml seed 4']
  check(t.returncode == 0 and all(e in t.stdout for e in expected),
        'paired_runs.py: pairs by seed, same or changed, the differences (rc %d: %s%s)'
        % (t.returncode, t.stderr, t.stdout))
  t = subprocess.run([sys.executable, paired, set_a, os.path.join(tmp, 'nowhere')],
                     capture_output=True, text=True)
  check(t.returncode == 2 and 'nowhere: no such folder' in t.stderr,
        'paired_runs.py: a missing set is named, exit 2 (%s)' % t.stderr.strip())

  # Refusals: exit 2 and the option with its value named.
  scene = os.path.join(tmp, 'refused.xml')
  bad_colour = os.path.join(tmp, 'bad_colour.json')
  with open(bad_colour, 'w') as f:
    json.dump({'simbot_0': ['green', 'pink'], 'simbot_1': ['cyan']}, f)
  refusals = [
      (['--robots', '200', '--arena', '2'], '--robots 200: only'),
      (['--robots', '50', '--density', '12'], '--robots 50: only'),
      (['--robots', '4', '--beacons', '5'], '--beacons 5: at most 4'),
      (['--robots', '2', '--beacons', '2', '--priorities', bad_colour],
       'simbot_0 ranks pink, which no beacon carries'),
      (['--robots', '2', '--beacons', '2', '--colours', 'green,purple'],
       '--colours green,purple: purple is not a beacon colour'),
      (['--robots', '2', '--priorities', 'split'], '--priorities split: the scene has no beacons'),
      (['--robots', '2', '--pucks', '2', '--at-source', '3'], '--at-source 3'),
      (['--robots', '2', '--nest', '9,0'], '--nest 9,0: outside'),
      (['--robots', '200', '--arena', '3', '--start', 'spread'], '--robots 200 --start spread'),
      (['--robots', '2', '--beacon-contacts', 'walls'],
       '--beacon-contacts walls: the scene has no beacons'),
  ]
  for args, message in refusals:
    g = generate(*(args + ['--out', scene]))
    check(g.returncode == 2 and message in g.stderr and not os.path.exists(scene),
          'refused: %s -> %r (rc %d: %s)' % (' '.join(args), message, g.returncode,
                                             g.stderr.strip()))
  # The scene reader refuses a priority naming a colour that no beacon carries, by field.
  two = os.path.join(tmp, 'two.xml')
  generate('--robots', '2', '--beacons', '2', '--out', two)
  env = dict(os.environ, EGL_PLATFORM='surfaceless')
  r = subprocess.run([forager, 'run', two, '--max-time', '1', '--set',
                      'forager_priority_simbot_1=cyan,orange', '--out', os.path.join(tmp, 'x')],
                     capture_output=True, text=True, env=env, cwd=ROOT)
  check(r.returncode == 2 and "forager_priority_simbot_1' names colour 'orange', which no beacon "
        "carries (beacons: green, cyan)" in r.stderr,
        'forager run refuses a priority colour no beacon carries (rc %d: %s)'
        % (r.returncode, r.stderr.strip()))
  if FAILURES:
    print('%d failed; files in %s' % (len(FAILURES), tmp))
    return 1
  shutil.rmtree(tmp)
  return 0


if __name__ == '__main__':
  sys.exit(main())
