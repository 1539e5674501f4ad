#!/usr/bin/env python3
"""Writes every MJCF file under models/ from the dimensions below.

MuJoCo 2.2.2 has <include> (each file at most once per model) but neither <attach> nor
<replicate>, so the N robots and N pucks of a scene are written out here, leaning on the
<default> classes of the robot files. The output is committed; `generate.py --check` fails,
naming the file, when a committed file differs from what this script would write.

Usage:
  python3 models/generate.py            # (re)write the files
  python3 models/generate.py --check    # exit 1 if any committed file is stale
  python3 models/generate.py scene --robots N --beacons K ... --out FILE   # one new scene
                                                          # (not committed; `scene --help`)

Every length is in metres, every angle in radians; z is up and the floor is z = 0. Where each
number comes from is in models/README.md (thesis section references).
"""

import argparse
import json
import math
import os
import sys

MODELS_DIR = os.path.dirname(os.path.abspath(__file__))

# ---------------------------------------------------------------------------------------------
# Dimensions. Thesis facts carry their section; everything else is our choice (README.md).
# ---------------------------------------------------------------------------------------------

# Physics (ours). Robots and pucks never leave the floor, so they move in the plane, as in the
# 2D simulators of swarm robotics (ARGoS' dynamics2d, Enki, Stage): every robot and puck body
# has three joints, slide x, slide y and hinge z (world frame), nothing touches the floor, and
# contacts are those between robots, pucks and walls. 10 ms steps: the largest step at which
# the scene tests' straight drive (1 %), one-wheel turn (2 degrees) and gripper hold pass; it
# also sets MuJoCo's softest allowed contact time constant (2 steps).
TIMESTEP = 0.01

# Thesis arena (5.3.1.1).
THESIS_ARENA = 5.0          # inner floor side
THESIS_WALL_H = 0.10        # wall height
THESIS_WALL_T = 0.05        # wall thickness (ours), outside the 5 m square
THESIS_BAR_H = 0.05         # blue bar height
THESIS_BAR_T = 0.01         # blue bar thickness (ours), inside the 5 m square
THESIS_NEST_FROM_WALL = 0.25
THESIS_SOURCE_FROM_WALL = 0.50
FLAT_MARKER = 0.05          # nest and source markers are 5 cm x 5 cm
# Their thickness (ours): 1 cm, as the thesis' beacon markers; at 2 mm they were reliable only
# to 0.5 m at our 128 px cube faces (a flat marker's image height falls with the square of its
# distance). Their sighting range is the thesis' (thesis_sighting() below, models/README.md).
FLAT_MARKER_T = 0.01

# Puck (ours: the thesis gives no size). Fits between the gripper cuboids with 2 mm each side
# and is as high as the gripper so that a held puck shows over the chassis' front edge.
PUCK_R = 0.02
PUCK_H = 0.03
PUCK_MASS = 0.02

# SimBot (3.2, 5.3.1.1): body 10 x 10 x 3 cm, gripper cuboids 7 x 1 x 3 cm.
SB_BODY = (0.10, 0.10, 0.03)
SB_BODY_Z0 = 0.01           # chassis underside (ours: wheel radius minus half of it)
SB_GRIP = (0.07, 0.01, 0.03)
SB_GRIP_Z0 = 0.005          # gripper underside, 5 mm above the floor (ours)
SB_GRIP_GAP = 2 * PUCK_R + 0.004   # clear width between the two cuboids (ours)
SB_PROP_L = 0.02            # prop length along x (ours): shifts a held puck 2 cm forwards
SB_ORB_R = 0.015            # camera orb radius (ours)
SB_MASS = 0.25              # chassis mass (ours, about a Zumo 32U4 with batteries)
SB_GRIP_MASS = 0.005        # each gripper cuboid and the prop (ours)
WHEEL_R = 0.02              # wheel radius (ours, about the Zumo 32U4's sprocket with track)
WHEEL_W = 0.01              # wheel width (ours)
WHEEL_Y = 0.04              # wheel centre from the mid-plane (ours): an 8 cm track, as a Zumo's
TRACK = 2 * WHEEL_Y         # distance between the wheels' contact lines
MAX_SURFACE_SPEED = 0.30    # m/s at the wheel rim (ours; README explains)

# The drive (ours): an exact differential drive with traction-limited force. Three velocity
# servos, one on each planar joint, whose targets the simulation sets before every physics step
# from the two wheel speeds l and r (m/s, what the controller commands) and the robot's heading:
# v = (l + r) / 2 along the heading, nothing sideways (the wheels' grip), w = (r - l) / TRACK
# (plugin/include/forager/drive.h). The track is the distance between the sites
# `<robot>_left_wheel_contact` and `_right_wheel_contact`. Gains settle a servo in one physics
# step (WHEEL_KV_STEPS = h kv / m; explicit Euler is stable below 2); forces are limited by the
# wheels' traction (TRACTION times the robot's weight, and that times TRACK / 2 as a torque), so
# a robot pushes a puck at its commanded speed but stalls against a wall or another robot, as a
# Zumo does. The servos are the plugin's, declared in the custom numeric `<robot>_drive`
# (drive_numeric()), not MuJoCo actuators: MuJoCo 2.2.2 keeps a dense row of nv moment arms per
# actuator, filled and multiplied every step, which at 192 robots and 960 pucks was three
# quarters of the physics.
WHEEL_KV_STEPS = 1.0
TRACTION = 1.0

# Floor friction of a puck (ours: the thesis gives no material): viscous drag on its planar
# joints (the same in every direction, no constraint rows) with time constant PUCK_TAU; its
# spin is damped with the same time constant (a disc's own drag, b r^2 / 2). Chosen from the
# thesis' fact that its turns keep a puck in the gripper (5.1.3.1): the scene tests turn a
# SimBot holding a puck 20 times each way; held through every hard avoidance turn (one wheel
# forwards, the other two thirds backwards) at the wheels' top speed (MAX_SURFACE_SPEED) with
# PUCK_TAU = 0.01 s; at 0.0125 s it rolls out along a gripper cuboid after 10 such turns, at
# 0.02 s after 2 (0.15 m/s), at 0.025 s after 6 turns at the controller's own 0.1 m/s. A puck
# pushed at 0.15 m/s and let go slides 1.5 mm.
PUCK_TAU = 0.01
# BeaconBot (3.2, 5.3.1.1): SimBot body, no gripper or camera, marker 5 x 7 x 1 cm on top.
BEACON_MARKER = (0.07, 0.05, 0.01)

# Bupimo arena (5.3.2.1): 188 x 188 cm, black walls 15.5 cm high inside a 32 cm white frame.
BUPIMO_ARENA = 1.88
BUPIMO_WALL_H = 0.155
BUPIMO_WALL_T = 0.01        # black panel thickness (ours)
BUPIMO_FRAME_H = 0.32
BUPIMO_FRAME_T = 0.05       # white frame thickness (ours)
BUPIMO_WALL_MARKER = 0.14   # nest and source markers on the walls, 14 x 14 cm (ours)
BUPIMO_WALL_MARKER_Z = 0.085
BUPIMO_WALL_MARKER_T = 0.004
# Their faces (thesis 4.6, Figure 5.10): an AprilTag 16h5 over a colour band, textures written
# by `forager marker-texture` (cli/commands/marker_texture.cc) from libapriltag's own family:
#   build/bin/forager marker-texture --tag 0 --band 255,255,0 --out models/textures/nest_marker.png
#   build/bin/forager marker-texture --tag 1 --band 153,0,230 --out models/textures/source_marker.png
# Ids and colours are the bupimo profile's defaults (nest yellow tag 0, source purple tag 1).
BUPIMO_MARKER_TEXTURES = {'nest_marker': 'nest_marker.png', 'source_marker': 'source_marker.png'}
# Their sighting range (`forager_camera_sighting`): "The Bupimos can detect both at a distance of
# approximately 50 cm" (5.3.2.1), eye to the marker's nearest point. The doughnut camera and the
# vision alone see the colour band from across the arena (`forager bench --mode markers
# models/bupimo_si.xml` without it: every pose to 1.75 m) and decode the tag to 75 cm and beyond
# (thesis 4.4.4.1 measured 75 cm for a 16h5 tag alone; BupimoTagTest).
BUPIMO_SIGHTING = 'nest_marker 0.5 source_marker 0.5'
# The scripted operator of the HSI scene (relative to the scene's folder): the defaults' posts,
# 0.6 m short of the source and 0.35 m of the nest, 0.3 m to the side, are where SimBots see the
# markers from 1.5 m; a Bupimo sees them from 0.5 m, so its beacons wait 0.35 m short of each
# marker and 0.15 m to the side (0.38 m from it, behind the pucks lying 0.2 m from the source
# wall). With the defaults' posts (0.67 m from the source) the Bupimos round a beacon never
# saw the source: 1 puck in 14 min (seed 7349581256179958). With these posts and beacons that
# touched everything the HSI runs stalled: a beacon on its lane (0.7 m off the nest-source
# line, 0.24 m from the wall here) was pressed against the wall by its followers
# (docs/reproduction.md, "The Bupimo scenes"); hence BUPIMO_BEACON_CONTACTS.
BUPIMO_OPERATOR = 'operator/bupimo.json'
# What the HSI scene's beacons touch (`forager_beacon_contacts`): the thesis' Bupimo beacons are
# "visual markers [...] held and moved physically by the operator" (5.3.2.2), rested against a
# wall or set down on wooden blocks. So they are `held`: carried over the swarm while they move
# (touching only the walls), set down where nothing that moves lies, and there they stand,
# touching everything, where no robot can push or pin them (the world pins a held beacon; its
# mass, BUPIMO_BEACON_MASS, is what the contact solver sees). Measured on the HSI runs with the
# 50 cm marker range (docs/reproduction.md): with `all` (a light block on its hidden drive, a
# BeaconBot) followers pinned a beacon against the south wall and the runs stalled after 1 or 2
# pucks; with `walls` (always carried) robots drove through standing blocks. Both with `walls`
# and with `held`, pairs of Bupimos locked each other nose to nose (fork grippers meshed), which
# the controller's blocked_ahead_max_s breaks (results/bupimo_blocked_ahead: 5 of 5 finish), 10 s
# in params/bupimo.json.
BUPIMO_BEACON_CONTACTS = 'held'
# The block's mass (ours): the person's hand. 100 times a 0.2 kg block, so that within a
# physics step a Bupimo pushing it (its traction, 4.6 N) moves it 2 mm/s rather than the block
# giving way; the world's pin then undoes that creep. Its drive scales with the mass
# (robot_frame()), so the operator moves it as before. A follower pressing on a pinned 0.2 kg
# block sank 1.6 cm into it; into this one 1 mm, as into one it could push (BeaconContactsTest).
BUPIMO_BEACON_MASS = 20.0

# The Bupimo's Bubblescope as a doughnut image (thesis 4.7, Figure 4.16): `forager_camera`
# (1024 x 768, the thesis' capture size; hfov and vfov unused) and `forager_camera_doughnut`:
# centre and radii as the bupimo profile's default geometry and bridge/config/calibration.json,
# elevation -50 degrees at the inner radius (the floor from 14 cm out: the thesis' 15 cm blind
# spot) to +10 at the outer. 512 px faces: sharp enough for the tags at 15-75 cm (README).
BUPIMO_CAMERA = (1024, 768, 360, 60, 512)
# Its Pixy (CMUcam5; thesis 3.1.1: it sees the last 15 cm before a puck), `forager_pixy`: the
# CMUcam5 lens' 75 x 47 degrees, rendered 100 rows high (its 320 x 200 frame at half size), the
# puck colour taught as signature 1 (bupimo.json's pixy_puck_signature). At the site
# `bupimo_<i>_pixy`, 6 cm up at the base's front, tilted 30 degrees down, it sees the floor
# from 4 to 53 cm ahead.
BUPIMO_PIXY = (75, 47, 100, 1)
BUPIMO_DOUGHNUT = (511.5, 383.5, 100, 370, -50, 10)

# Bupimo (3.1, 5.3.2.1): 17 x 10 x 19 cm overall.
BP_LEN, BP_WID, BP_HGT = 0.17, 0.10, 0.19
BP_BASE = (0.10, 0.10, 0.03)    # the Zumo 32U4 base (ours, from the Zumo's 10 x 10 cm)
BP_BASE_Z0 = 0.01
BP_GRIP = (0.07, 0.01, 0.03)    # gripper arms, so that base + arms = 17 cm
BP_GRIP_Z0 = 0.005
BP_GRIP_GAP = SB_GRIP_GAP
BP_SCOPE_R = 0.025              # Bubblescope cylinder radius (ours)
BP_SCOPE_H = 0.04               # Bubblescope height; its top is the robot's 19 cm
BP_MASS = 0.45
HAND_BEACON = (0.02, 0.10, 0.10)   # upright colour panel of a Bupimo beacon (ours)
PROXIMITY_RANGE = 0.3           # rangefinder cutoff (ours; the Zumo's sensors reach ~30 cm)

# ---------------------------------------------------------------------------------------------
# A small XML writer: elements keep their attribute order; numbers are printed compactly.
# ---------------------------------------------------------------------------------------------


def num(x):
  """Formats a number the shortest way that keeps 6 significant digits."""
  if isinstance(x, str):
    return x
  if isinstance(x, int):
    return str(x)
  s = '%.6g' % x
  if s in ('-0', '-0.0'):
    s = '0'
  return s


def vec(*xs):
  return ' '.join(num(x) for x in xs)


class El:
  """One XML element: tag, ordered attributes, children (El or comment strings)."""

  def __init__(self, tag, attrs=None, children=None):
    self.tag = tag
    self.attrs = []
    for k, v in (attrs or []):
      if v is None:
        continue
      if isinstance(v, (tuple, list)):
        v = vec(*v)
      self.attrs.append((k, num(v)))
    self.children = list(children or [])

  def add(self, *children):
    self.children.extend(children)
    return self

  def render(self, indent=0, out=None):
    out = [] if out is None else out
    pad = '  ' * indent
    tokens = ['<' + self.tag] + ['%s="%s"' % (k, v) for k, v in self.attrs]
    # Wrap long lines between attributes so that files stay within 100 columns.
    lines = [pad + tokens[0]]
    for tok in tokens[1:]:
      if len(lines[-1]) + 1 + len(tok) + 2 > 100 and len(lines[-1].strip()) > len(tokens[0]):
        lines.append(pad + '    ' + tok)
      else:
        lines[-1] += ' ' + tok
    head = '\n'.join(lines)
    if not self.children:
      out.append(head + '/>')
      return out
    out.append(head + '>')
    for c in self.children:
      if isinstance(c, str):
        out.extend(comment_lines(c, '  ' * (indent + 1)))
      else:
        c.render(indent + 1, out)
    out.append(pad + '</' + self.tag + '>')
    return out


def comment_lines(text, pad):
  """An XML comment, wrapped at 100 columns."""
  words = text.split()
  lines = [pad + '<!--']
  for w in words:
    if len(lines[-1]) + 1 + len(w) + 4 > 100 and lines[-1].strip() != '<!--':
      lines.append(pad + '    ' + w)
    else:
      lines[-1] += ' ' + w
  lines[-1] += ' -->'
  return lines


def E(tag, *attrs, children=None):
  """E('geom', ('name', 'x'), ('size', (1, 2))) -> El."""
  return El(tag, attrs, children)


def document(root, header):
  lines = []
  for line in header:
    lines.extend(comment_lines(line, ''))
  return '\n'.join(lines + root.render()) + '\n'


GENERATED = [
    'Generated by models/generate.py: do not edit by hand; edit the script and rerun it.',
]

# ---------------------------------------------------------------------------------------------
# Settings shared by every scene: compiler, option, size, visual.
# ---------------------------------------------------------------------------------------------


def scene_settings(extent, znear, nconmax=200):
  """The compiler/option/visual/statistic elements of a scene.

  Rendering is set for cheap, pose-independent colours: no shadows, reflections, skybox or
  multisampling; one headlight with no specular part and no world lights, so a surface's
  hue and saturation never change with the view and its value only between 75 and 100 %.
  znear is a fraction of the extent (MuJoCo's convention).
  """
  return [
      E('compiler', ('angle', 'radian'), ('autolimits', 'true')),
      E('option', ('timestep', TIMESTEP), ('cone', 'pyramidal'),
        ('jacobian', 'sparse')),
      E('size', ('nconmax', nconmax), ('njmax', 4 * nconmax)),
      E('statistic', ('extent', extent), ('center', (0, 0, 0))),
      E('visual', children=[
          E('global', ('offwidth', 1024), ('offheight', 1024)),
          E('quality', ('shadowsize', 0), ('offsamples', 0), ('numslices', 12),
            ('numstacks', 6), ('numquads', 1)),
          E('headlight', ('ambient', (0.75, 0.75, 0.75)), ('diffuse', (0.25, 0.25, 0.25)),
            ('specular', (0, 0, 0))),
          E('map', ('znear', znear), ('zfar', 3.0)),
          E('rgba', ('haze', (0, 0, 0, 1))),
      ]),
  ]


def custom_block(numerics, texts):
  c = E('custom')
  for k, v in numerics:
    c.add(E('numeric', ('name', k), ('data', v if isinstance(v, tuple) else (v,))))
  for k, v in texts:
    c.add(E('text', ('name', k), ('data', v)))
  return c


def material(name, rgba):
  return E('material', ('name', name), ('rgba', rgba), ('specular', 0), ('shininess', 0),
           ('reflectance', 0))


# ---------------------------------------------------------------------------------------------
# Colours. Pure hues (HSV hue in degrees in the comment) so thresholds are easy to state.
# ---------------------------------------------------------------------------------------------

COLOURS = {
    'simbot_blue': (0, 0, 1, 1),          # 240: the obstacle colour (robots, wall bar)
    'wall_blue_bar': (0, 0, 1, 1),        # 240
    'puck_red': (1, 0, 0, 1),             # 0
    'nest_yellow': (1, 1, 0, 1),          # 60
    'source_purple': (0.6, 0, 0.9, 1),    # 280
    'beacon_green': (0, 1, 0, 1),         # 120
    'beacon_cyan': (0, 1, 1, 1),          # 180
    'orb_black': (0.02, 0.02, 0.02, 1),
    'gripper_grey': (0.35, 0.35, 0.35, 1),
    'tyre_black': (0.1, 0.1, 0.1, 1),
    'floor_grey': (0.6, 0.6, 0.6, 1),
    'wall_white': (0.85, 0.85, 0.85, 1),
    # Bupimo arena and robot.
    'wall_black': (0.05, 0.05, 0.05, 1),
    'frame_white': (0.95, 0.95, 0.95, 1),
    'puck_green': (0.1, 0.7, 0.1, 1),     # 120
    'bupimo_black': (0.08, 0.08, 0.08, 1),
    'bupimo_board_green': (0.1, 0.35, 0.2, 1),
    'scope_clear': (0.6, 0.7, 0.8, 0.35),
    'wood': (0.72, 0.55, 0.35, 1),
}


# ---------------------------------------------------------------------------------------------
# Default classes shared by the robot files.
# ---------------------------------------------------------------------------------------------


def drive_defaults():
  """Classes common to every robot: wheel, drive, visual, collision, marker, arena, puck."""
  return [
      E('default', ('class', 'visual'), children=[
          E('geom', ('contype', 0), ('conaffinity', 0), ('group', 2), ('density', 0)),
      ]),
      E('default', ('class', 'collision'), children=[
          E('geom', ('group', 3), ('condim', 3), ('friction', (0.6, 0.005, 0.0001))),
      ]),
      # The wheels are drawn, never simulated: the drive site's two motors move the robot.
      E('default', ('class', 'wheel'), children=[
          E('geom', ('type', 'cylinder'), ('size', (WHEEL_R, WHEEL_W / 2)),
            ('euler', (math.pi / 2, 0, 0)), ('contype', 0), ('conaffinity', 0),
            ('group', 2), ('density', 0), ('material', 'tyre_black')),
      ]),
      # The drive's servos and its wheels' contact sites (robot_frame()).
      E('default', ('class', 'drive'), children=[
          E('site', ('type', 'sphere'), ('size', (0.004,)), ('group', 4)),
      ]),
      # Flat markers lying on the floor: seen, never touched.
      E('default', ('class', 'flat_marker'), children=[
          E('geom', ('type', 'box'), ('contype', 0), ('conaffinity', 0), ('group', 2),
            ('density', 0)),
      ]),
      # The arena's walls are seen, never touched: the fence planes at their inner faces
      # (fence()) are what robots and pucks meet.
      E('default', ('class', 'arena'), children=[
          E('geom', ('type', 'box'), ('contype', 0), ('conaffinity', 0), ('group', 0)),
      ]),
      E('default', ('class', 'fence'), children=[
          E('geom', ('type', 'plane'), ('size', (1, 1, 0.1)), ('condim', 3),
            ('friction', (0.6, 0.005, 0.0001)), ('group', 3)),
      ]),
      E('default', ('class', 'puck'), children=[
          E('geom', ('type', 'cylinder'), ('size', (PUCK_R, PUCK_H / 2)), ('mass', PUCK_MASS),
            ('condim', 3), ('friction', (0.1, 0.005, 0.0001)), ('group', 0)),
      ]),
      # What a SimBot-world puck touches with (puck()): the sphere of its radius at its centre.
      E('default', ('class', 'puck_hull'), children=[
          E('geom', ('type', 'sphere'), ('size', (PUCK_R,)), ('density', 0), ('condim', 3),
            ('friction', (0.1, 0.005, 0.0001)), ('group', 3)),
      ]),
  ]


def simbot_classes_file():
  asset = E('asset')
  for name in ['simbot_blue', 'wall_blue_bar', 'puck_red', 'nest_yellow', 'source_purple',
               'beacon_green', 'beacon_cyan', 'orb_black', 'gripper_grey', 'tyre_black',
               'floor_grey', 'wall_white']:
    asset.add(material(name, COLOURS[name]))
  d = E('default', children=drive_defaults() + [
      E('default', ('class', 'simbot'), children=[
          E('geom', ('type', 'box'), ('condim', 3), ('friction', (0.6, 0.005, 0.0001)),
            ('group', 0)),
          # The gripper and the prop: low friction so that a held puck slides along them.
          E('default', ('class', 'gripper'), children=[
              E('geom', ('friction', (0.1, 0.005, 0.0001)), ('material', 'gripper_grey'),
                ('mass', SB_GRIP_MASS)),
          ]),
      ]),
  ])
  root = E('mujoco', ('model', 'simbot_classes'), children=[asset, d])
  header = GENERATED + [
      'Materials and default classes of the SimBot, the BeaconBot, the pucks and the thesis',
      'arena (thesis 3.2, 5.3.1). Included once by each thesis scene; the robot bodies are',
      'written out in the scenes by generate.py (MuJoCo 2.2.2 has no <replicate>).',
  ]
  return document(root, header)


def bupimo_classes_file():
  asset = E('asset')
  for name in ['wall_black', 'frame_white', 'puck_green', 'bupimo_black',
               'bupimo_board_green', 'scope_clear', 'tyre_black', 'gripper_grey',
               'floor_grey', 'nest_yellow', 'source_purple', 'beacon_green', 'beacon_cyan',
               'wood']:
    asset.add(material(name, COLOURS[name]))
  d = E('default', children=drive_defaults() + [
      E('default', ('class', 'bupimo'), children=[
          E('geom', ('type', 'box'), ('condim', 3), ('friction', (0.6, 0.005, 0.0001)),
            ('group', 0)),
          E('default', ('class', 'gripper'), children=[
              E('geom', ('friction', (0.1, 0.005, 0.0001)), ('material', 'gripper_grey'),
                ('mass', SB_GRIP_MASS)),
          ]),
          # The servo-driven flap that closes the gripper's mouth: ctrl is the closing angle.
          E('default', ('class', 'gripper_servo'), children=[
              E('joint', ('type', 'hinge'), ('axis', (0, -1, 0)), ('range', (0, math.pi / 2)),
                ('damping', 0.001), ('armature', 1e-5)),
              E('position', ('kp', 0.05), ('ctrlrange', (0, math.pi / 2)),
                ('forcerange', (-0.2, 0.2))),
          ]),
          E('default', ('class', 'proximity'), children=[
              E('site', ('type', 'sphere'), ('size', (0.003,)), ('group', 4),
                ('rgba', (1, 0, 0, 0.5))),
          ]),
      ]),
  ])
  root = E('mujoco', ('model', 'bupimo_classes'), children=[asset, d])
  header = GENERATED + [
      'Materials and default classes of the Bupimo, its pucks, beacons and arena (thesis 3.1,',
      '5.3.2). Included once by each Bupimo scene; the bodies are written out by generate.py.',
  ]
  return document(root, header)


# ---------------------------------------------------------------------------------------------
# Arenas.
# ---------------------------------------------------------------------------------------------


def fence(half):
  """What robots and pucks touch at the walls: four planes, the half-spaces beyond |x|, |y| =
  half (the innermost wall faces), not drawn.

  Exact for this world: every collision geom is an upright box, cylinder or sphere whose height
  overlaps the innermost wall's (the 5 cm bar in the thesis arena), so it meets the wall where
  it meets the plane, and nothing in play is ever beyond a wall. A plane costs one analytic test
  a geom; a wall box is 5 m long, its bounding sphere covers most of the arena, and MuJoCo
  2.2.2 ran a box-box or libccd test against it for nearly every geom in every step."""
  return [E('geom', ('name', 'fence_' + side), ('class', 'fence'), ('pos', pos),
            ('zaxis', axis))
          for side, pos, axis in [('north', (0, half, 0), (0, -1, 0)),
                                  ('south', (0, -half, 0), (0, 1, 0)),
                                  ('east', (half, 0, 0), (-1, 0, 0)),
                                  ('west', (-half, 0, 0), (1, 0, 0))]]


def square_walls(inner, wall_h, wall_t, wall_mat, name='wall', cls='arena', inset=0.0):
  """Four boxes whose inner faces lie at +-(inner/2 - inset)."""
  half = inner / 2 - inset
  geoms = []
  for side, (cx, cy, sx, sy) in {
      'north': (0, half + wall_t / 2, half + wall_t, wall_t / 2),
      'south': (0, -half - wall_t / 2, half + wall_t, wall_t / 2),
      'east': (half + wall_t / 2, 0, wall_t / 2, half),
      'west': (-half - wall_t / 2, 0, wall_t / 2, half),
  }.items():
    geoms.append(E('geom', ('name', '%s_%s' % (name, side)), ('class', cls),
                   ('pos', (cx, cy, wall_h / 2)), ('size', (sx, sy, wall_h / 2)),
                   ('material', wall_mat)))
  return geoms


# The cameras' far distance (forager_camera_far): nothing farther is drawn.
CAMERA_FAR = 3.0
# Sighting ranges (thesis 5.3.1.1; `forager_camera_sighting`): the flat 5 x 5 cm nest and source
# markers "to reduce their detection range", an "implicit detection range of 100-150 cm"; the
# beacons' markers are seen from 150 to 175 cm. Measured end to end (`forager bench --mode
# markers`): without a limit the 1 cm markers are detected from some poses at 1.75 to 3 m,
# because whether a marker a pixel tall covers a pixel centre depends on the centimetre; with
# it, in none beyond the thesis' upper ends. Nearer, the camera and vision alone decide.
def thesis_sighting(beacons):
  return 'nest_marker 1.5 source_marker 1.5' + (' beacon_*_marker 1.75' if beacons else '')



def floor_geom(half_arena, mat='floor_grey'):
  """The floor is seen, never touched: robots and pucks move in the plane above it.

  It reaches a metre beyond every camera's far distance from any point of the arena, so that no
  robot ever sees its edge (the spherical renderer fills the floor in below the far plane's
  row, plugin/include/forager/spherical_renderer.h)."""
  size = half_arena + CAMERA_FAR + 1.0
  # size[2] is only the spacing of the grid MuJoCo draws the plane as (the viewer's floor).
  return E('geom', ('name', 'floor'), ('type', 'plane'), ('size', (size, size, 0.25)),
           ('material', mat), ('contype', 0), ('conaffinity', 0))


def thesis_arena(side):
  """The thesis arena (5.3.1.1): floor, 10 cm walls, 5 cm blue bar lining them inside."""
  geoms = ['Arena (thesis 5.3.1.1): %g m x %g m floor; walls %g cm high outside it; a %g cm '
           'high blue bar lines them inside.' % (side, side, THESIS_WALL_H * 100,
                                                 THESIS_BAR_H * 100),
           floor_geom(side / 2)]
  geoms += square_walls(side, THESIS_WALL_H, THESIS_WALL_T, 'wall_white')
  geoms += square_walls(side, THESIS_BAR_H, THESIS_BAR_T, 'wall_blue_bar', name='bar',
                        inset=THESIS_BAR_T)
  geoms += fence(side / 2 - THESIS_BAR_T)
  return geoms


def flat_marker(name, mat, x, y, sx=FLAT_MARKER, sy=FLAT_MARKER):
  return E('geom', ('name', name), ('class', 'flat_marker'),
           ('pos', (x, y, FLAT_MARKER_T / 2)), ('size', (sx / 2, sy / 2, FLAT_MARKER_T / 2)),
           ('material', mat))


# ---------------------------------------------------------------------------------------------
# Robots.
# ---------------------------------------------------------------------------------------------


def yaw_quat(yaw):
  return (math.cos(yaw / 2), 0, 0, math.sin(yaw / 2))


def planar_joints(prefix, x, y, yaw, damping, damping_yaw):
  """Slide x, slide y (world axes) and hinge z of a body placed at (x, y) with heading yaw.

  Each joint's ref is its value in the scene's pose, so qpos holds the world x, y and heading
  themselves. The slides come first, so their axes are fixed in the body's initial frame: they
  are written as the world's x and y axes seen from a body turned by yaw."""
  c, s = math.cos(yaw), math.sin(yaw)
  return [
      E('joint', ('name', prefix + '_x'), ('type', 'slide'), ('axis', (c, -s, 0)), ('ref', x),
        ('damping', damping)),
      E('joint', ('name', prefix + '_y'), ('type', 'slide'), ('axis', (s, c, 0)), ('ref', y),
        ('damping', damping)),
      E('joint', ('name', prefix + '_yaw'), ('type', 'hinge'), ('axis', (0, 0, 1)),
        ('ref', yaw), ('damping', damping_yaw)),
  ]


def box_izz(mass, sx, sy, cx=0.0, cy=0.0):
  """Moment of inertia about the body's z axis of a box sx x sy centred at (cx, cy)."""
  return mass * ((sx * sx + sy * sy) / 12 + cx * cx + cy * cy)


def drive_numeric(prefix, mass, izz, weight):
  """The custom numeric `<prefix>_drive` declaring a robot's three servos: kv_linear, kv_yaw,
  force_max, torque_max, speed_max, yaw_rate_max (plugin/include/forager/drive.h)."""
  return E('numeric', ('name', prefix + '_drive'),
           ('data', (WHEEL_KV_STEPS * mass / TIMESTEP, WHEEL_KV_STEPS * izz / TIMESTEP,
                     TRACTION * weight, TRACTION * weight * TRACK / 2, MAX_SURFACE_SPEED,
                     2 * MAX_SURFACE_SPEED / TRACK)))


def robot_frame(prefix, x, y, yaw, mass, izz, com_z, actuators):
  """A robot body's planar joints, its inertia, its wheel contact sites; its drive's numeric
  goes to `actuators`, which scene() files under <custom>."""
  weight = mass * 9.81
  parts = planar_joints(prefix, x, y, yaw, 0, 0)
  # Roll and pitch inertia do not matter in the plane; a flat box's proportions keep them valid.
  parts.append(E('inertial', ('pos', (0, 0, com_z)), ('mass', mass),
                 ('diaginertia', (0.6 * izz, 0.6 * izz, izz))))
  for side, sgn in (('left', 1), ('right', -1)):
    parts.append(E('site', ('name', '%s_%s_wheel_contact' % (prefix, side)), ('class', 'drive'),
                   ('pos', (0, sgn * TRACK / 2, 0))))
  actuators.append(drive_numeric(prefix, mass, izz, weight))
  return parts


def wheels(prefix):
  """The two wheels, drawn at the Zumo's track."""
  return [E('geom', ('name', '%s_%s_wheel' % (prefix, side)), ('class', 'wheel'),
            ('pos', (0, sgn * WHEEL_Y, WHEEL_R))) for side, sgn in (('left', 1), ('right', -1))]


def simbot_body(i, x, y, yaw, actuators):
  """SimBot i (thesis 3.2): blue 10x10x3 cm chassis, gripper, prop, black camera orb."""
  p = 'simbot_%d' % i
  bx, by, bz = SB_BODY
  gx, gy, gz = SB_GRIP
  grip_y = SB_GRIP_GAP / 2 + gy / 2
  top = SB_BODY_Z0 + bz
  eye_z = top + SB_ORB_R
  grip_x = bx / 2 + gx / 2
  prop_x = bx / 2 + SB_PROP_L / 2
  mass = SB_MASS + 3 * SB_GRIP_MASS
  izz = (box_izz(SB_MASS, bx, by) + 2 * box_izz(SB_GRIP_MASS, gx, gy, grip_x, grip_y) +
         box_izz(SB_GRIP_MASS, SB_PROP_L, SB_GRIP_GAP, prop_x))
  body = E('body', ('name', p), ('childclass', 'simbot'), ('pos', (x, y, 0)),
           ('quat', yaw_quat(yaw)), children=robot_frame(
               p, x, y, yaw, mass, izz, SB_BODY_Z0 + bz / 2, actuators) + [
      E('geom', ('name', p + '_chassis'), ('pos', (0, 0, SB_BODY_Z0 + bz / 2)),
        ('size', (bx / 2, by / 2, bz / 2)), ('material', 'simbot_blue')),
      E('geom', ('name', p + '_left_gripper'), ('class', 'gripper'),
        ('pos', (bx / 2 + gx / 2, grip_y, SB_GRIP_Z0 + gz / 2)),
        ('size', (gx / 2, gy / 2, gz / 2))),
      E('geom', ('name', p + '_right_gripper'), ('class', 'gripper'),
        ('pos', (bx / 2 + gx / 2, -grip_y, SB_GRIP_Z0 + gz / 2)),
        ('size', (gx / 2, gy / 2, gz / 2))),
      E('geom', ('name', p + '_prop'), ('class', 'gripper'),
        ('pos', (bx / 2 + SB_PROP_L / 2, 0, SB_GRIP_Z0 + gz / 2)),
        ('size', (SB_PROP_L / 2, SB_GRIP_GAP / 2, gz / 2))),
      E('geom', ('name', p + '_orb'), ('class', 'visual'), ('type', 'sphere'),
        ('size', (SB_ORB_R,)), ('pos', (0, 0, eye_z)), ('material', 'orb_black')),
      E('site', ('name', p + '_eye'), ('pos', (0, 0, eye_z)), ('size', (0.005,)),
        ('group', 4)),
  ] + wheels(p))
  return body


def beaconbot_body(i, colour, x, y, yaw, actuators):
  """BeaconBot i (thesis 3.2, 5.3.1.1): SimBot chassis, no gripper or camera, a flat marker."""
  p = 'beacon_%d' % i
  bx, by, bz = SB_BODY
  mx, my, mz = BEACON_MARKER
  top = SB_BODY_Z0 + bz
  return E('body', ('name', p), ('childclass', 'simbot'), ('pos', (x, y, 0)),
           ('quat', yaw_quat(yaw)), children=robot_frame(
               p, x, y, yaw, SB_MASS, box_izz(SB_MASS, bx, by), SB_BODY_Z0 + bz / 2,
               actuators) + [
      E('geom', ('name', p + '_chassis'), ('pos', (0, 0, SB_BODY_Z0 + bz / 2)),
        ('size', (bx / 2, by / 2, bz / 2)), ('material', 'simbot_blue')),
      E('geom', ('name', p + '_marker'), ('class', 'visual'), ('type', 'box'),
        ('pos', (0, 0, top + mz / 2)), ('size', (mx / 2, my / 2, mz / 2)),
        ('material', 'beacon_' + colour)),
  ] + wheels(p))


def bupimo_body(i, x, y, yaw, actuators, sensors):
  """Bupimo i (thesis 3.1): Zumo base, gripper with a servo flap, Bubblescope, Pixy."""
  p = 'bupimo_%d' % i
  bx, by, bz = BP_BASE
  gx, gy, gz = BP_GRIP
  grip_y = BP_GRIP_GAP / 2 + gy / 2
  top = BP_BASE_Z0 + bz
  scope_z = BP_HGT - BP_SCOPE_H / 2
  eye_z = BP_HGT - BP_SCOPE_H / 2
  mast_top = BP_HGT - BP_SCOPE_H
  tip_x = bx / 2 + gx
  grip_x = bx / 2 + gx / 2
  mass = BP_MASS + 2 * SB_GRIP_MASS
  izz = box_izz(BP_MASS, bx, by) + 2 * box_izz(SB_GRIP_MASS, gx, gy, grip_x, grip_y)
  body = E('body', ('name', p), ('childclass', 'bupimo'), ('pos', (x, y, 0)),
           ('quat', yaw_quat(yaw)), children=robot_frame(
               p, x, y, yaw, mass, izz, BP_BASE_Z0 + bz / 2, actuators) + [
      E('geom', ('name', p + '_chassis'), ('pos', (0, 0, BP_BASE_Z0 + bz / 2)),
        ('size', (bx / 2, by / 2, bz / 2)), ('material', 'bupimo_black')),
      E('geom', ('name', p + '_left_gripper'), ('class', 'gripper'),
        ('pos', (bx / 2 + gx / 2, grip_y, BP_GRIP_Z0 + gz / 2)),
        ('size', (gx / 2, gy / 2, gz / 2))),
      E('geom', ('name', p + '_right_gripper'), ('class', 'gripper'),
        ('pos', (bx / 2 + gx / 2, -grip_y, BP_GRIP_Z0 + gz / 2)),
        ('size', (gx / 2, gy / 2, gz / 2))),
      # The Raspberry Pi 3 with its PWM HAT and the power bank, on the base (visual only).
      E('geom', ('name', p + '_pi'), ('class', 'visual'), ('type', 'box'),
        ('pos', (-0.02, 0, top + 0.02)), ('size', (0.03, 0.045, 0.02)),
        ('material', 'bupimo_board_green')),
      E('geom', ('name', p + '_mast'), ('class', 'visual'), ('type', 'cylinder'),
        ('fromto', (0.0, 0, top + 0.04, 0.0, 0, mast_top)), ('size', (0.006,)),
        ('material', 'bupimo_black')),
      E('geom', ('name', p + '_bubblescope'), ('class', 'visual'), ('type', 'cylinder'),
        ('pos', (0, 0, scope_z)), ('size', (BP_SCOPE_R, BP_SCOPE_H / 2)),
        ('material', 'scope_clear')),
      E('site', ('name', p + '_eye'), ('pos', (0, 0, eye_z)), ('size', (0.005,)),
        ('group', 4)),
      # The Pixy camera at the front, tilted 30 degrees down (thesis 3.1.1).
      E('geom', ('name', p + '_pixy'), ('class', 'visual'), ('type', 'box'),
        ('pos', (bx / 2 - 0.015, 0, top + 0.02)), ('size', (0.015, 0.02, 0.02)),
        ('material', 'bupimo_black')),
      E('site', ('name', p + '_pixy'), ('pos', (bx / 2, 0, top + 0.02)),
        ('euler', (0, math.pi / 6, 0)), ('size', (0.005,)), ('group', 4)),
      # Proximity sensors in the Zumo link's order (bridge/include/forager/zumo_protocol.h):
      # 0 left, 1 front-left, 2 front-right, 3 right. The two front ones look forwards into
      # the gripper: a held puck lies within 1 cm of them, the closed flap 7.3 cm away.
      E('site', ('name', p + '_proximity_0'), ('class', 'proximity'),
        ('pos', (0.03, by / 2 - 0.005, BP_BASE_Z0 + bz / 2)), ('zaxis', (0, 1, 0))),
      E('site', ('name', p + '_proximity_1'), ('class', 'proximity'),
        ('pos', (bx / 2 - 0.005, 0.01, BP_GRIP_Z0 + gz / 2)), ('zaxis', (1, 0, 0))),
      E('site', ('name', p + '_proximity_2'), ('class', 'proximity'),
        ('pos', (bx / 2 - 0.005, -0.01, BP_GRIP_Z0 + gz / 2)), ('zaxis', (1, 0, 0))),
      E('site', ('name', p + '_proximity_3'), ('class', 'proximity'),
        ('pos', (0.03, -by / 2 + 0.005, BP_BASE_Z0 + bz / 2)), ('zaxis', (0, -1, 0))),
      # The flap lies back over the gripper when open (ctrl 0) and swings down across the
      # mouth at the arms' tips when closed (ctrl pi/2), hinged at the tips' top edge.
      E('body', ('name', p + '_flap'), ('pos', (tip_x, 0, BP_GRIP_Z0 + gz + 0.002)), children=[
          E('joint', ('name', p + '_gripper'), ('class', 'gripper_servo')),
          E('geom', ('name', p + '_flap'), ('class', 'gripper'),
            ('pos', (-gz / 2, 0, 0)), ('size', (gz / 2, BP_GRIP_GAP / 2 - 0.001, 0.002))),
      ]),
  ] + wheels(p))
  actuators.append(E('position', ('name', p + '_gripper_servo'), ('class', 'gripper_servo'),
                     ('joint', p + '_gripper')))
  for k in range(4):
    sensors.append(E('rangefinder', ('name', '%s_proximity_%d' % (p, k)),
                     ('site', '%s_proximity_%d' % (p, k)), ('cutoff', PROXIMITY_RANGE)))
  return body


def hand_beacon(i, colour, x, y, yaw, actuators):
  """A Bupimo beacon (thesis 5.3.2.2): a colour panel on a wooden block, which the operator
  moves. The block rides on the SimBot's hidden drive so that the operator code moves it the
  way it moves a BeaconBot (wheel motors), instead of teleporting it through a mocap body."""
  p = 'beacon_%d' % i
  bx, by, bz = SB_BODY
  top = SB_BODY_Z0 + bz
  mass = BUPIMO_BEACON_MASS
  return E('body', ('name', p), ('childclass', 'bupimo'), ('pos', (x, y, 0)),
           ('quat', yaw_quat(yaw)), children=robot_frame(
               p, x, y, yaw, mass, box_izz(mass, bx, by), SB_BODY_Z0 + bz / 2, actuators) + [
      E('geom', ('name', p + '_block'), ('pos', (0, 0, SB_BODY_Z0 + bz / 2)),
        ('size', (bx / 2, by / 2, bz / 2)), ('material', 'wood')),
      E('geom', ('name', p + '_marker'), ('pos', (0, 0, top + HAND_BEACON[2] / 2)),
        ('size', tuple(v / 2 for v in HAND_BEACON)), ('material', 'beacon_' + colour)),
  ] + wheels(p))


def puck(j, x, y, mat, in_play=True, hull=True):
  """Puck j at (x, y) on the floor, moving in the plane with the floor's drag (PUCK_TAU).

  With hull, the drawn cylinder touches nothing and the sphere of its radius at its centre,
  puck_<j>_hull, does the touching. In the plane that is exact wherever what the puck meets is
  an upright prism spanning the puck's mid-height (every SimBot, BeaconBot and fence: the scene
  tests check it), and sphere-sphere and sphere-box are analytic where cylinder-cylinder and
  cylinder-box go through libccd: a pile of 29 pucks at the nest cost more physics than the
  rest of the scene. The Bupimo's gripper flap is a plate above the puck's middle, so its
  pucks touch as cylinders (hull=False). A puck out of play touches nothing (World parks it
  so; the scene says so too, so that the bare model, stepped without the world, agrees)."""
  p = 'puck_%02d' % j
  izz = PUCK_MASS * PUCK_R * PUCK_R / 2
  off = (('contype', 0), ('conaffinity', 0))
  geoms = [E('geom', ('name', p), ('class', 'puck'), ('material', mat),
             *(off if hull or not in_play else ()))]
  if hull:
    geoms.append(E('geom', ('name', p + '_hull'), ('class', 'puck_hull'),
                   *(() if in_play else off)))
  return E('body', ('name', p), ('pos', (x, y, PUCK_H / 2)), children=planar_joints(
      p, x, y, 0.0, PUCK_MASS / PUCK_TAU, izz / PUCK_TAU) + geoms)


# ---------------------------------------------------------------------------------------------
# Scenes.
# ---------------------------------------------------------------------------------------------


def static_scenery(world):
  """The worldbody's items with every geom seen but never touched (floor, walls, markers), and
  the comments leading to them, moved into one body without joints, 'arena', where the first
  of them stood; the fences stay in the world body.

  MuJoCo 2.2.2 pairs the world body with every other body and tests each pair of their geoms
  against the contact filter, untouchable ones too: the thesis scene's eleven scenery geoms
  there made over a thousand such tests a step (its collision phase took 9.0 us a step with
  them in this body, 15.3 us in the world body). A static body's geoms stand where they stood
  in the world body (it sits at the origin, unrotated)."""
  out, arena, pending, placed = [], E('body', ('name', 'arena')), [], False
  for item in world:
    if isinstance(item, str):
      pending.append(item)
      continue
    if item.tag == 'geom' and dict(item.attrs).get('class') != 'fence':
      arena.children.extend(pending + [item])
      if not placed:
        out.append(arena)
        placed = True
    else:
      out.extend(pending + [item])
    pending = []
  return out + pending


def scene(model, header, settings, include, custom, world, actuators, sensors=None, asset=None):
  root = E('mujoco', ('model', model))
  root.children.extend(settings)
  root.add(E('include', ('file', include)))
  if asset is not None:
    root.add(asset)
  # The robots' drives are custom numerics (drive_numeric()); the rest are MuJoCo actuators.
  custom.children.extend(a for a in actuators if a.tag == 'numeric')
  actuators = [a for a in actuators if a.tag != 'numeric']
  root.add(custom)
  root.add(E('worldbody', children=static_scenery(world)))
  if actuators:
    root.add(E('actuator', children=actuators))
  if sensors:
    root.add(E('sensor', children=sensors))
  return document(root, GENERATED + header)


def parked_row(first, count, y, x0, mat, hull=True):
  """Pucks out of play: a row on the floor outside the arena, 10 cm apart, at rest."""
  return [puck(first + k, x0 + 0.1 * k, y, mat, in_play=False, hull=hull)
          for k in range(count)]


def thesis_positions(side):
  half = side / 2
  nest = (half - THESIS_NEST_FROM_WALL, 0.0)
  source = (-half + THESIS_SOURCE_FROM_WALL, 0.0)
  return nest, source


# Pucks in play next to a source at (sx, sy), on the arena's side of it (thesis Figure 5.6).
SUPPLY_OFFSETS = [(0.20, 0.12), (0.20, -0.12), (0.30, 0.0)]


def thesis_scene(model, hsi):
  side = THESIS_ARENA
  nest, source = thesis_positions(side)
  n_robots = 6
  actuators = []
  world = thesis_arena(side)
  world.append('Nest: yellow %g cm marker flat on the floor, %g cm from the east wall.'
               % (FLAT_MARKER * 100, THESIS_NEST_FROM_WALL * 100))
  world.append(flat_marker('nest_marker', 'nest_yellow', *nest))
  world.append('Source: purple %g cm marker flat on the floor, %g cm from the west wall.'
               % (FLAT_MARKER * 100, THESIS_SOURCE_FROM_WALL * 100))
  world.append(flat_marker('source_marker', 'source_purple', *source))
  world.append('Six SimBots on a half circle of radius 0.3 m around the nest, facing out.')
  for i in range(n_robots):
    a = math.pi / 2 + math.pi * (i + 0.5) / n_robots
    world.append(simbot_body(i, nest[0] + 0.3 * math.cos(a), nest[1] + 0.3 * math.sin(a), a,
                             actuators))
  if hsi:
    world.append('Two BeaconBots west of the nest: beacon_0 green (north), beacon_1 cyan.')
    world.append(beaconbot_body(0, 'green', nest[0] - 0.7, 0.45, math.pi, actuators))
    world.append(beaconbot_body(1, 'cyan', nest[0] - 0.7, -0.45, math.pi, actuators))
  world.append('Pucks: 3 in play within 0.75 m of the source; the other 27 parked in a row on '
               'the floor 3.25 m south of the south wall (y = -5.75): beyond every camera\'s far '
               'distance (3 m), so no face ever draws them.')
  for j, (dx, dy) in enumerate(SUPPLY_OFFSETS):
    world.append(puck(j, source[0] + dx, source[1] + dy, 'puck_red'))
  world += parked_row(3, 27, -side / 2 - 3.25, -1.3, 'puck_red')
  texts = [('forager_profile', 'simbot'), ('forager_params', 'params/simbot.json'),
           ('forager_operator', 'scripted' if hsi else 'none'),
           ('forager_camera_sighting', thesis_sighting(hsi))]
  if hsi:
    for i in range(n_robots):
      texts.append(('forager_priority_simbot_%d' % i,
                    'green,cyan' if i < n_robots // 2 else 'cyan,green'))
  custom = custom_block(
      [('forager_pucks_to_forage', 30), ('forager_pucks_total', 30),
       ('forager_pucks_at_source', 3), ('forager_source_radius', 0.75),
       ('forager_nest_radius', 0.35), ('forager_control_hz', 10),
       ('forager_camera', (512, 256, 360, 60, 128)), ('forager_camera_far', CAMERA_FAR)], texts)
  header = [
      'Thesis simulation, %s (thesis 5.3.1): 5 m x 5 m arena, 6 SimBots%s, 30 red pucks.'
      % ('with HSI' if hsi else 'without HSI', ', 2 BeaconBots' if hsi else ''),
      'World frame: x east, y north; nest at (%g, %g), source at (%g, %g).' % (nest + source),
  ]
  return scene(model, header, scene_settings(3.6, 0.0046, 400), 'simbot/simbot_classes.xml', custom,
               world, actuators)


def bupimo_arena():
  side = BUPIMO_ARENA
  half = side / 2
  world = ['Arena (thesis 5.3.2.1): %g cm square; black walls %g cm high inside a %g cm '
           'white frame.' % (side * 100, BUPIMO_WALL_H * 100, BUPIMO_FRAME_H * 100),
           floor_geom(half)]
  world += square_walls(side + 2 * BUPIMO_WALL_T, BUPIMO_FRAME_H, BUPIMO_FRAME_T, 'frame_white',
                        name='frame')
  world += square_walls(side, BUPIMO_WALL_H, BUPIMO_WALL_T, 'wall_black', name='wall')
  world += fence(half)
  return world


def bupimo_positions():
  half = BUPIMO_ARENA / 2
  return (half, 0.0), (-half, 0.0)   # wall faces the markers hang on


def bupimo_marker_assets(textures_dir):
  """Textures and materials of the wall markers; textures_dir is relative to the scene file."""
  asset = E('asset')
  for name, png in BUPIMO_MARKER_TEXTURES.items():
    asset.add(E('texture', ('name', name), ('type', '2d'), ('file', textures_dir + png)))
    asset.add(E('material', ('name', name), ('texture', name), ('rgba', (1, 1, 1, 1)),
                ('specular', 0), ('shininess', 0), ('reflectance', 0)))
  return asset


def bupimo_markers():
  """Nest (east wall) and source (west wall) markers, tag and band facing into the arena.

  MuJoCo maps a 2d texture onto a box's local +-z faces (local x across, local y up), so each
  marker's local z points into the arena and its local y up."""
  (nwx, nwy), (swx, swy) = bupimo_positions()
  m = BUPIMO_WALL_MARKER
  t = BUPIMO_WALL_MARKER_T
  return [
      'Nest (east wall) and source (west wall) markers hang on the walls: an AprilTag 16h5 '
      '(nest id 0, source id 1) over a colour band (thesis Figure 5.10).',
      E('geom', ('name', 'nest_marker'), ('class', 'flat_marker'),
        ('pos', (nwx - t / 2, nwy, BUPIMO_WALL_MARKER_Z)), ('xyaxes', (0, -1, 0, 0, 0, 1)),
        ('size', (m / 2, m / 2, t / 2)), ('material', 'nest_marker')),
      E('geom', ('name', 'source_marker'), ('class', 'flat_marker'),
        ('pos', (swx + t / 2, swy, BUPIMO_WALL_MARKER_Z)), ('xyaxes', (0, 1, 0, 0, 0, 1)),
        ('size', (m / 2, m / 2, t / 2)), ('material', 'source_marker')),
  ]


def bupimo_camera_numerics():
  return [('forager_camera', BUPIMO_CAMERA), ('forager_camera_doughnut', BUPIMO_DOUGHNUT),
          ('forager_camera_far', CAMERA_FAR), ('forager_pixy', BUPIMO_PIXY)]


def bupimo_scene(model, hsi):
  (nwx, nwy), (swx, swy) = bupimo_positions()
  actuators, sensors = [], []
  world = bupimo_arena()
  world += bupimo_markers()
  world.append('Four Bupimos near the nest, facing west.')
  for i, (x, y) in enumerate([(0.55, 0.15), (0.55, -0.15), (0.40, 0.40), (0.40, -0.40)]):
    world.append(bupimo_body(i, x, y, math.pi, actuators, sensors))
  if hsi:
    world.append('Two beacons, colour panels on wooden blocks that the operator moves (on a '
                 'hidden drive): beacon_0 green, beacon_1 cyan.')
    world.append(hand_beacon(0, 'green', 0.0, 0.45, math.pi, actuators))
    world.append(hand_beacon(1, 'cyan', 0.0, -0.45, math.pi, actuators))
  world.append('Pucks: 2 in play in front of the source; the other 18 parked in a row on the '
               'floor 3.3 m south of the south frame (y = -4.25), beyond every camera\'s far distance.')
  world.append(puck(0, swx + 0.20, 0.07, 'puck_green', hull=False))
  world.append(puck(1, swx + 0.20, -0.07, 'puck_green', hull=False))
  world += parked_row(2, 18, -4.25, -0.85, 'puck_green', hull=False)
  texts = [('forager_profile', 'bupimo'), ('forager_params', 'params/bupimo.json'),
           ('forager_operator', 'scripted:' + BUPIMO_OPERATOR if hsi else 'none'),
           ('forager_camera_sighting', BUPIMO_SIGHTING)]
  if hsi:
    texts.append(('forager_beacon_contacts', BUPIMO_BEACON_CONTACTS))
    for i in range(4):
      texts.append(('forager_priority_bupimo_%d' % i, 'green,cyan' if i < 2 else 'cyan,green'))
  custom = custom_block(
      [('forager_pucks_to_forage', 20), ('forager_pucks_total', 20),
       ('forager_pucks_at_source', 2), ('forager_source_radius', 0.35),
       ('forager_nest_radius', 0.30), ('forager_control_hz', 10)] + bupimo_camera_numerics(),
      texts)
  header = [
      'Bupimo lab experiment, %s (thesis 5.3.2): 188 cm arena, 4 Bupimos%s, 20 green pucks.'
      % ('with HSI' if hsi else 'without HSI', ', 2 hand-held beacons' if hsi else ''),
      'World frame: x east, y north; nest marker on the east wall face (x = %g), source on the '
      'west (x = %g).' % (nwx, swx),
  ]
  return scene(model, header, scene_settings(1.3, 0.03, 300), 'bupimo/bupimo_classes.xml', custom,
               world, actuators, sensors, bupimo_marker_assets('textures/'))


def testing_bupimo_forager():
  (nwx, nwy), (swx, swy) = bupimo_positions()
  actuators, sensors = [], []
  world = bupimo_arena()
  world += bupimo_markers()
  world.append('One Bupimo 55 cm from the source wall, facing it.')
  world.append(bupimo_body(0, swx + 0.55, 0.0, math.pi, actuators, sensors))
  world.append('Two pucks in front of the source, as in the Bupimo scenes; none parked.')
  world.append(puck(0, swx + 0.20, 0.07, 'puck_green', hull=False))
  world.append(puck(1, swx + 0.20, -0.07, 'puck_green', hull=False))
  custom = custom_block(
      [('forager_pucks_to_forage', 1), ('forager_pucks_total', 2),
       ('forager_pucks_at_source', 2), ('forager_source_radius', 0.35),
       ('forager_nest_radius', 0.30), ('forager_control_hz', 10)] + bupimo_camera_numerics(),
      # No sighting range (BUPIMO_SIGHTING): this scene tests the pick-up and the deposit, not
      # the search. With the experiment's 50 cm the robot, 55 cm from the source wall, wanders
      # first, and with its puck for 66 to 414 s before it sees the nest (seeds 1 to 3).
      [('forager_profile', 'bupimo'), ('forager_params', '../params/bupimo.json'),
       ('forager_operator', 'none')])
  header = [
      'Test scene: the Bupimo arena (thesis 5.3.2.1) with one Bupimo at (%g, 0) facing the '
      'source' % (swx + 0.55),
      'marker (west wall, x = %g), two green pucks in front of it; nest marker on the east wall '
      '(x = %g).' % (swx, nwx),
  ]
  return scene('bupimo_forager', header, scene_settings(1.3, 0.03, 300),
               '../bupimo/bupimo_classes.xml', custom, world, actuators, sensors,
               bupimo_marker_assets('../textures/'))


def testing_single_forager():
  side = 2.0
  half = side / 2
  nest = (half - THESIS_NEST_FROM_WALL, 0.0)
  source = (-half + THESIS_SOURCE_FROM_WALL, 0.0)
  actuators = []
  world = thesis_arena(side)
  world.append(flat_marker('nest_marker', 'nest_yellow', *nest))
  world.append(flat_marker('source_marker', 'source_purple', *source))
  world.append('One SimBot between nest and source, facing the source.')
  world.append(simbot_body(0, 0.2, 0.0, math.pi, actuators))
  world.append('Three pucks in play next to the source; none parked.')
  for j, (dx, dy) in enumerate(SUPPLY_OFFSETS):
    world.append(puck(j, source[0] + dx, source[1] + dy, 'puck_red'))
  custom = custom_block(
      [('forager_pucks_to_forage', 1), ('forager_pucks_total', 3),
       ('forager_pucks_at_source', 3), ('forager_source_radius', 0.4),
       ('forager_nest_radius', 0.35), ('forager_control_hz', 10),
       ('forager_camera', (512, 256, 360, 60, 128)), ('forager_camera_far', CAMERA_FAR)],
      [('forager_profile', 'simbot'), ('forager_params', '../params/simbot.json'),
       ('forager_operator', 'none'), ('forager_camera_sighting', thesis_sighting(False))])
  header = [
      'Test scene: a 2 m thesis-style arena, one SimBot at (0.2, 0) facing the source,',
      'nest at (%g, %g), source at (%g, %g), 3 pucks next to the source.' % (nest + source),
  ]
  return scene('single_forager', header, scene_settings(1.5, 0.011),
               '../simbot/simbot_classes.xml', custom, world, actuators)


def testing_split():
  side = THESIS_ARENA
  nest, source = thesis_positions(side)
  actuators = []
  world = thesis_arena(side)
  world.append(flat_marker('nest_marker', 'nest_yellow', *nest))
  world.append(flat_marker('source_marker', 'source_purple', *source))
  world.append('Two SimBots at the centre, each nearer the beacon it ranks second, side by side so '
               'that they pass each other on their ways.')
  world.append(simbot_body(0, -0.15, -0.15, math.pi / 2, actuators))
  world.append(simbot_body(1, 0.15, 0.15, -math.pi / 2, actuators))
  world.append('Two BeaconBots that never move: green north, cyan south, 0.9 m from centre.')
  world.append(beaconbot_body(0, 'green', 0.0, 0.9, 0.0, actuators))
  world.append(beaconbot_body(1, 'cyan', 0.0, -0.9, 0.0, actuators))
  world.append('Three pucks in play next to the source; none parked.')
  for j, (dx, dy) in enumerate(SUPPLY_OFFSETS):
    world.append(puck(j, source[0] + dx, source[1] + dy, 'puck_red'))
  custom = custom_block(
      [('forager_pucks_to_forage', 3), ('forager_pucks_total', 3),
       ('forager_pucks_at_source', 3), ('forager_source_radius', 0.75),
       ('forager_nest_radius', 0.35), ('forager_control_hz', 10),
       ('forager_camera', (512, 256, 360, 60, 128)), ('forager_camera_far', CAMERA_FAR)],
      [('forager_profile', 'simbot'), ('forager_params', '../params/simbot.json'),
       ('forager_operator', 'none'), ('forager_camera_sighting', thesis_sighting(True)),
       ('forager_priority_simbot_0', 'green,cyan'), ('forager_priority_simbot_1', 'cyan,green')])
  header = [
      'Test scene: the thesis arena with two SimBots at (-0.15, -0.15) facing north and at',
      '(0.15, 0.15) facing south, two stationary BeaconBots, green at (0, 0.9), cyan at (0, -0.9).',
      'simbot_0 ranks green first, simbot_1 cyan; each starts nearer its second choice.',
      'Nest (%g, %g) and source (%g, %g) lie farther than 1.5 m from both robots.'
      % (nest + source),
  ]
  return scene('split', header, scene_settings(3.6, 0.0046), '../simbot/simbot_classes.xml',
               custom, world, actuators)


# ---------------------------------------------------------------------------------------------
# Any scene from the command line: `generate.py scene --robots N --beacons K ...` writes one
# thesis-style scene (SimBots, BeaconBots, red pucks) from the builders above. Nothing here is
# committed; `--check` and the plain run never call it.
# ---------------------------------------------------------------------------------------------

# Beacon colours, in the order a scene takes them, with their material (HSV hue in degrees).
# Green and cyan are the thesis'; pink and orange lie in the widest hue gaps the vision
# profiles leave between the puck (red, 0), the nest (yellow, 60), the source (purple, 280),
# the bodies and bars (blue, 240) and the other beacons; measured through the renderer and the
# vision in models/README.md ("Beacon colours of generated scenes").
BEACON_COLOURS = {
    'green': (0, 1, 0, 1),       # 120
    'cyan': (0, 1, 1, 1),        # 180
    'pink': (1, 0, 0.6, 1),      # 324
    'orange': (1, 0.5, 0, 1),    # 30
}

# What a SimBot covers seen from above: its chassis (+-5 cm) and gripper (to 12 cm ahead,
# +-3.2 cm) lie within a circle of this radius about a point this far ahead of the body origin.
SB_REACH_AHEAD = 0.035
SB_REACH_R = 0.1
BEACON_REACH_R = 0.075       # the BeaconBot's 10 x 10 cm chassis
PLACE_CLEARANCE = 0.03       # free space between any two robots' circles at the start (ours)
WALL_CLEARANCE = 0.05        # and between a circle and the blue bar
FIRST_RING = 0.3             # the thesis' robots stand 0.3 m from the nest (thesis_scene)
BEACON_FROM_NEST = 0.7       # the thesis' beacons stand 0.7 m from the nest towards the source
BEACON_SPACING = 0.9         # and 0.9 m apart (thesis_scene: y = +-0.45)


class SceneError(Exception):
  """A refused option: the message names the option and its value."""


def parse_point(option, text):
  try:
    x, y = (float(v) for v in text.split(','))
  except ValueError:
    raise SceneError('%s %s: expected X,Y in metres' % (option, text))
  if not all(math.isfinite(v) for v in (x, y)):
    raise SceneError('%s %s: expected finite numbers' % (option, text))
  return x, y


class Placer:
  """Circles already taken on the floor; a new one must keep clear of them and of the walls."""

  def __init__(self, half):
    self.half = half
    self.taken = []

  def fits(self, cx, cy, r):
    limit = self.half - THESIS_BAR_T - WALL_CLEARANCE - r
    if abs(cx) > limit or abs(cy) > limit:
      return False
    return all(math.hypot(cx - x, cy - y) >= r + q + PLACE_CLEARANCE for x, y, q in self.taken)

  def take(self, cx, cy, r):
    self.taken.append((cx, cy, r))


def place_robots(n, nest, toward, placer):
  """Poses of n SimBots on rings round the nest, facing away from it, none overlapping.

  Ring k lies FIRST_RING + k x ring step from the nest; on each ring the places nearest the
  direction `toward` (the source) are taken first, so a partial ring faces the arena."""
  step = 2 * SB_REACH_R + PLACE_CLEARANCE
  ring_step = SB_REACH_AHEAD + 2 * SB_REACH_R + PLACE_CLEARANCE
  poses = []
  radius = FIRST_RING
  limit = 2 * math.sqrt(2) * placer.half
  while len(poses) < n and radius < limit:
    count = max(1, int(2 * math.pi * radius / step))
    d_theta = 2 * math.pi / count
    # Nearest `toward` first, alternating sides: j = 0, 1, count - 1, 2, count - 2, ...
    for j in sorted(range(count), key=lambda j: (min(j, count - j), j)):
      a = toward + j * d_theta
      x, y = nest[0] + radius * math.cos(a), nest[1] + radius * math.sin(a)
      cx, cy = x + SB_REACH_AHEAD * math.cos(a), y + SB_REACH_AHEAD * math.sin(a)
      if placer.fits(cx, cy, SB_REACH_R):
        placer.take(cx, cy, SB_REACH_R)
        poses.append((x, y, a))
        if len(poses) == n:
          break
    radius += ring_step
  return poses


def place_robots_spread(n, toward, placer):
  """Poses of n SimBots spread evenly over the whole arena, none overlapping (--start spread).

  The arena's inside is cut into the smallest square grid whose free cells (clear of what the
  placer holds: the markers, the pucks at the source, the nest zone) number at least n; of
  those cells n are taken evenly in row order, each robot at its cell's centre, headings turned
  by the golden angle from one robot to the next, starting towards the source."""
  limit = placer.half - THESIS_BAR_T - WALL_CLEARANCE - SB_REACH_R
  golden = math.pi * (3 - math.sqrt(5))
  m = max(1, int(math.ceil(math.sqrt(n))))
  while True:
    cell = 2 * limit / m
    if cell < 2 * SB_REACH_R + PLACE_CLEARANCE:
      return []
    free = []
    for row in range(m):
      for col in range(m):
        cx, cy = -limit + (col + 0.5) * cell, -limit + (row + 0.5) * cell
        if placer.fits(cx, cy, SB_REACH_R):
          free.append((cx, cy))
    if len(free) >= n:
      break
    m += 1
  poses = []
  for i in range(n):
    cx, cy = free[(i * len(free)) // n]
    a = toward + i * golden
    # The footprint's circle lies SB_REACH_AHEAD ahead of the body's origin.
    x, y = cx - SB_REACH_AHEAD * math.cos(a), cy - SB_REACH_AHEAD * math.sin(a)
    placer.take(cx, cy, SB_REACH_R)
    poses.append((x, y, a))
  return poses


def place_beacons(k, nest, toward, placer):
  """Beacon poses on a line across the nest-source direction, beyond the robots, facing it."""
  u = (math.cos(toward), math.sin(toward))
  v = (-u[1], u[0])
  reach = max([math.hypot(x - nest[0], y - nest[1]) + r for x, y, r in placer.taken
               if r == SB_REACH_R] + [0])
  dist = max(BEACON_FROM_NEST, reach + BEACON_REACH_R + 2 * PLACE_CLEARANCE)
  poses = []
  for i in range(k):
    # The thesis' order: beacon 0 on the -v side (north in the thesis arena), beacon 1 on +v.
    offset = i - (k - 1) / 2
    x = nest[0] + dist * u[0] + offset * BEACON_SPACING * v[0]
    y = nest[1] + dist * u[1] + offset * BEACON_SPACING * v[1]
    if not placer.fits(x, y, BEACON_REACH_R):
      return None
    placer.take(x, y, BEACON_REACH_R)
    poses.append((x, y, toward))
  return poses


def supply_places(count, source, toward, radius, placer):
  """Places of the pucks in play at the start: the thesis' three next to the source on the
  arena side (SUPPLY_OFFSETS, turned to face `toward`), then more on a 10 cm grid round them."""
  c, s = math.cos(toward), math.sin(toward)
  offsets = list(SUPPLY_OFFSETS)
  grid = [(0.1 * a, 0.1 * b) for a in range(1, 8) for b in range(-7, 8)]
  grid.sort(key=lambda p: (math.hypot(p[0] - 0.25, p[1]), p))
  offsets += [p for p in grid if p not in offsets]
  places = []
  for dx, dy in offsets:
    if len(places) == count:
      break
    x, y = source[0] + c * dx - s * dy, source[1] + s * dx + c * dy
    if math.hypot(dx, dy) <= radius - PUCK_R and placer.fits(x, y, PUCK_R):
      placer.take(x, y, PUCK_R)
      places.append((x, y))
  return places


def priority_lists(mode, robots, colours):
  """Each robot's priority list: `split` (the thesis': the swarm in K equal blocks, block k
  ranking colour k first), `round-robin` (robot i ranks colour i mod K first), `same` (every
  robot ranks the colours in the beacons' order: one swarm behind beacon 0, the others led only
  by robots that cannot see it), or a JSON file {"simbot_0": ["green", "cyan"], ...} naming
  every robot."""
  k = len(colours)

  def rotated(first):
    return colours[first:] + colours[:first]

  if mode == 'split':
    return {r: rotated(i * k // len(robots)) for i, r in enumerate(robots)}
  if mode == 'round-robin':
    return {r: rotated(i % k) for i, r in enumerate(robots)}
  if mode == 'same':
    return {r: list(colours) for r in robots}
  try:
    with open(mode, encoding='utf-8') as f:
      doc = json.load(f)
  except OSError as e:
    raise SceneError('--priorities %s: not split, round-robin, same or a readable file (%s)'
                     % (mode, e.strerror))
  except ValueError as e:
    raise SceneError('--priorities %s: not JSON (%s)' % (mode, e))
  if not isinstance(doc, dict):
    raise SceneError('--priorities %s: expected an object {"simbot_0": ["green", ...], ...}'
                     % mode)
  lists = {}
  for robot, value in doc.items():
    if robot not in robots:
      raise SceneError('--priorities %s: %s is no robot of the scene (simbot_0..simbot_%d)'
                       % (mode, robot, len(robots) - 1))
    if isinstance(value, str):
      value = [c for c in value.split(',') if c]
    if not isinstance(value, list) or not value or not all(isinstance(c, str) for c in value):
      raise SceneError('--priorities %s: %s: expected a non-empty list of colours' % (mode, robot))
    if len(set(value)) != len(value):
      raise SceneError('--priorities %s: %s names a colour twice' % (mode, robot))
    lists[robot] = value
  missing = [r for r in robots if r not in lists]
  if missing:
    raise SceneError('--priorities %s: no list for %s' % (mode, ', '.join(missing)))
  return lists


def scene_parser():
  p = argparse.ArgumentParser(
      prog='generate.py scene',
      description='Writes one thesis-style scene (5.3.1): SimBots round the nest, BeaconBots, '
      'red pucks. Exit 2, naming the option, when a combination cannot be built.')
  p.add_argument('--robots', type=int, required=True, help='number of SimBots (>= 1)')
  p.add_argument('--beacons', type=int, default=0,
                 help='number of BeaconBots, one colour each (0: no HSI)')
  size = p.add_mutually_exclusive_group()
  size.add_argument('--arena', type=float, help='inner floor side in m (default 5, the thesis\')')
  size.add_argument('--density', type=float, metavar='ROBOTS_PER_M2',
                    help='scale the arena with the swarm: side = sqrt(robots / density)')
  p.add_argument('--pucks', type=int, default=30, help='pucks in all (forager_pucks_total)')
  p.add_argument('--forage', type=int, help='the run ends at this many deposits (default: --pucks)')
  p.add_argument('--at-source', type=int, default=3,
                 help='supply rule: at most this many pucks lie at the source (default 3)')
  p.add_argument('--source-radius', type=float, default=0.75,
                 help='supply rule: the supply zone\'s radius in m (default 0.75)')
  p.add_argument('--refill-ring', metavar='INNER,OUTER',
                 help='supply rule: refills at random this far from the source (default: the '
                 'first pucks\' places)')
  p.add_argument('--start', choices=('nest', 'spread'), default='nest',
                 help='the robots\' start: on rings round the nest (default, the thesis\') or '
                 'spread evenly over the arena')
  p.add_argument('--nest', metavar='X,Y', help='nest marker (default: 25 cm from the east wall)')
  p.add_argument('--source', metavar='X,Y',
                 help='source marker (default: 50 cm from the west wall)')
  p.add_argument('--colours', metavar='C0,C1,...',
                 help='each beacon\'s colour (default the first K of %s)'
                 % ','.join(BEACON_COLOURS))
  p.add_argument('--priorities', metavar='split|round-robin|same|FILE',
                 help='each robot\'s priority list (default split, as the thesis)')
  p.add_argument('--operator', default=None, help='forager_operator (default scripted with '
                 'beacons, none without)')
  p.add_argument('--beacon-contacts', choices=('all', 'walls', 'held'), default='all',
                 help='forager_beacon_contacts: all (default, the thesis\' BeaconBot), walls '
                 '(beacons pass through robots and pucks) or held (carried so while they move, '
                 'set down where nothing lies and pinned there while they stand)')
  p.add_argument('--out', required=True, help='the scene file to write')
  return p


def build_scene(args, command):
  """The text of the scene `args` asks for; raises SceneError naming the option."""
  n, k = args.robots, args.beacons
  if n < 1:
    raise SceneError('--robots %d: at least 1' % n)
  if k < 0:
    raise SceneError('--beacons %d: at least 0' % k)
  if k > len(BEACON_COLOURS):
    raise SceneError('--beacons %d: at most %d, one per colour (%s)'
                     % (k, len(BEACON_COLOURS), ', '.join(BEACON_COLOURS)))
  if args.density is not None:
    if not (math.isfinite(args.density) and args.density > 0):
      raise SceneError('--density %g: expected robots per m^2 > 0' % args.density)
    side = math.sqrt(n / args.density)
    size_option = '--density %g' % args.density
  else:
    side = THESIS_ARENA if args.arena is None else args.arena
    size_option = '--arena %g' % side
  if not (math.isfinite(side) and 1.0 <= side <= 50.0):
    raise SceneError('%s: the arena side must be 1 to 50 m, got %g m' % (size_option, side))
  half = side / 2
  if args.pucks < 1:
    raise SceneError('--pucks %d: at least 1' % args.pucks)
  forage = args.pucks if args.forage is None else args.forage
  if not 1 <= forage <= args.pucks:
    raise SceneError('--forage %d: 1 to --pucks (%d)' % (forage, args.pucks))
  if not 1 <= args.at_source <= args.pucks:
    raise SceneError('--at-source %d: 1 to --pucks (%d)' % (args.at_source, args.pucks))
  if not (math.isfinite(args.source_radius) and 0.1 <= args.source_radius <= half):
    raise SceneError('--source-radius %g: 0.1 m to half the arena (%g m)'
                     % (args.source_radius, half))
  ring = (0.0, 0.0)
  if args.refill_ring is not None:
    ring = parse_point('--refill-ring', args.refill_ring)
    if not 0 <= ring[0] < ring[1] <= args.source_radius:
      raise SceneError('--refill-ring %s: expected 0 <= INNER < OUTER <= --source-radius (%g)'
                       % (args.refill_ring, args.source_radius))
  nest, source = thesis_positions(side)
  inside = half - THESIS_BAR_T - FLAT_MARKER
  for option, text in (('--nest', args.nest), ('--source', args.source)):
    if text is None:
      continue
    point = parse_point(option, text)
    if abs(point[0]) > inside or abs(point[1]) > inside:
      raise SceneError('%s %s: outside the %g m arena (|x|, |y| <= %g)' % (option, text, side,
                                                                          inside))
    if option == '--nest':
      nest = point
    else:
      source = point
  nest_radius = 0.35
  gap = math.hypot(source[0] - nest[0], source[1] - nest[1])
  if gap < nest_radius + args.source_radius:
    raise SceneError('--nest/--source: nest (%g, %g) and source (%g, %g) are %.2f m apart; '
                     'their zones (%g + %g m) would overlap'
                     % (nest + source + (gap, nest_radius, args.source_radius)))

  # Colours and priorities.
  colours = list(BEACON_COLOURS)[:k]
  if args.colours is not None:
    colours = [c for c in args.colours.split(',') if c]
    for c in colours:
      if c not in BEACON_COLOURS:
        raise SceneError('--colours %s: %s is not a beacon colour (%s)'
                         % (args.colours, c, ', '.join(BEACON_COLOURS)))
    if len(set(colours)) != len(colours):
      raise SceneError('--colours %s: two beacons of one colour' % args.colours)
    if len(colours) != k:
      raise SceneError('--colours %s: %d colours for --beacons %d' % (args.colours,
                                                                      len(colours), k))
  robots = ['simbot_%d' % i for i in range(n)]
  priorities = {}
  if k == 0:
    if args.priorities is not None:
      raise SceneError('--priorities %s: the scene has no beacons (--beacons 0)'
                       % args.priorities)
  else:
    priorities = priority_lists(args.priorities or 'split', robots, colours)
    for robot, lst in priorities.items():
      for c in lst:
        if c not in colours:
          raise SceneError('--priorities %s: %s ranks %s, which no beacon carries (%s)'
                           % (args.priorities, robot, c, ', '.join(colours)))

  # Places: robots round the nest, beacons beyond them, the pucks in play by the source; or,
  # with --start spread, the pucks and the beacons (where they stand with the robots round the
  # nest) first, then the robots over the arena, clear of them and of the nest zone.
  toward = math.atan2(source[1] - nest[1], source[0] - nest[0])
  placer = Placer(half)
  placer.take(source[0], source[1], FLAT_MARKER)  # nobody starts on the source marker

  def supply():
    places = supply_places(args.at_source, source, math.atan2(-source[1], -source[0])
                           if math.hypot(*source) > 1e-9 else toward + math.pi,
                           args.source_radius, placer)
    if len(places) < args.at_source:
      raise SceneError('--at-source %d: only %d pucks fit within --source-radius %g of the '
                       'source' % (args.at_source, len(places), args.source_radius))
    return places

  def beacons():
    places = place_beacons(k, nest, toward, placer)
    if places is None:
      raise SceneError('--beacons %d: no room for them %.2f m apart beyond the robots in a %g m '
                       'arena (%s)' % (k, BEACON_SPACING, side, size_option))
    return places

  if args.start == 'spread':
    at_source = supply()
    beacon_poses = beacons()
    placer.take(nest[0], nest[1], nest_radius)
    poses = place_robots_spread(n, toward, placer)
    if len(poses) < n:
      raise SceneError('--robots %d --start spread: they do not fit apart in a %g m arena (%s); '
                       'give a larger arena or a smaller swarm' % (n, side, size_option))
  else:
    poses = place_robots(n, nest, toward, placer)
    if len(poses) < n:
      raise SceneError('--robots %d: only %d fit round the nest at (%g, %g) in a %g m arena '
                       '(%s); give a larger arena or a smaller swarm'
                       % (n, len(poses), nest[0], nest[1], side, size_option))
    beacon_poses = beacons()
    at_source = supply()

  actuators = []
  world = thesis_arena(side)
  world.append('Nest and source: yellow and purple %g cm markers flat on the floor.'
               % (FLAT_MARKER * 100))
  world.append(flat_marker('nest_marker', 'nest_yellow', *nest))
  world.append(flat_marker('source_marker', 'source_purple', *source))
  world.append('%d SimBot(s) on rings round the nest, facing away from it.' % n)
  for i, (x, y, a) in enumerate(poses):
    world.append(simbot_body(i, x, y, a, actuators))
  if k:
    world.append('%d BeaconBot(s) beyond the robots, facing the source: %s.'
                 % (k, ', '.join('beacon_%d %s' % (i, c) for i, c in enumerate(colours))))
    for i, (x, y, a) in enumerate(beacon_poses):
      world.append(beaconbot_body(i, colours[i], x, y, a, actuators))
  parked = args.pucks - args.at_source
  world.append('Pucks: %d in play next to the source; %d parked in rows 3.25 m and more south '
               'of the south wall, beyond every camera\'s far distance.'
               % (args.at_source, parked))
  for j, (x, y) in enumerate(at_source):
    world.append(puck(j, x, y, 'puck_red'))
  per_row = 30
  for row in range((parked + per_row - 1) // per_row):
    count = min(per_row, parked - row * per_row)
    world += parked_row(args.at_source + row * per_row, count, -half - 3.25 - 0.1 * row, -1.45,
                        'puck_red')

  # Paths to models/ relative to the scene: MuJoCo 2.2.2 reads an <include> file relative to
  # the model's folder only (an absolute path is appended to it too).
  models = os.path.relpath(MODELS_DIR, os.path.dirname(os.path.abspath(args.out)))
  texts = [('forager_profile', 'simbot'),
           ('forager_params', os.path.join(models, 'params', 'simbot.json')),
           ('forager_operator', args.operator or ('scripted' if k else 'none')),
           ('forager_camera_sighting', thesis_sighting(k > 0))]
  texts += [('forager_priority_' + r, ','.join(priorities[r])) for r in robots if r in priorities]
  if args.beacon_contacts != 'all':
    if not k:
      raise SceneError('--beacon-contacts %s: the scene has no beacons' % args.beacon_contacts)
    texts.append(('forager_beacon_contacts', args.beacon_contacts))
  numerics = [('forager_pucks_to_forage', forage), ('forager_pucks_total', args.pucks),
              ('forager_pucks_at_source', args.at_source),
              ('forager_source_radius', args.source_radius),
              ('forager_nest_radius', nest_radius), ('forager_control_hz', 10),
              ('forager_camera', (512, 256, 360, 60, 128)), ('forager_camera_far', CAMERA_FAR)]
  if args.refill_ring is not None:
    numerics.append(('forager_refill_ring', ring))
  asset = None
  extra = [c for c in colours if 'beacon_' + c not in COLOURS]
  if extra:
    # Materials the classes file does not hold (it stays as the committed scenes read it).
    asset = E('asset', children=[material('beacon_' + c, BEACON_COLOURS[c]) for c in extra])
  # The thesis' extent per metre of arena; znear stays 1.65 cm (README, "Rendering settings").
  extent = max(1.5, 0.72 * side)
  model = os.path.splitext(os.path.basename(args.out))[0] or 'scene'
  header = [
      'Generated scene: %g m x %g m arena, %d SimBot(s), %d BeaconBot(s) (%s), %d red puck(s).'
      % (side, side, n, k, ', '.join(colours) or 'none', args.pucks),
      'World frame: x east, y north; nest at (%g, %g), source at (%g, %g).' % (nest + source),
      'Made by generate.py scene with the options (their leading dashes left out: an XML '
      'comment cannot hold two): ' + command,
  ]
  # Contacts: the thesis scenes' 400, more for large swarms, at most 1000 (MuJoCo 2.2.2 allocates
  # njmax = 4 nconmax squared doubles: 128 MB at 1000).
  nconmax = min(1000, max(400, 10 * (n + k)))
  return scene(model, header, scene_settings(extent, 0.01656 / extent, nconmax),
               os.path.join(models, 'simbot', 'simbot_classes.xml'), custom_block(numerics, texts),
               world, actuators, asset=asset)


def write_atomically(path, text):
  """Writes `text` to `path` through a temporary file beside it and a rename, so that a reader
  (a batch loading the scene) sees the old file or the new one, never part of either."""
  tmp = '%s.tmp.%d' % (path, os.getpid())
  try:
    with open(tmp, 'w', encoding='utf-8') as f:
      f.write(text)
      f.flush()
      os.fsync(f.fileno())
    os.replace(tmp, path)
  except OSError:
    if os.path.exists(tmp):
      os.remove(tmp)
    raise


def scene_main(argv):
  args = scene_parser().parse_args(argv)
  command = ' '.join(a[2:] if a.startswith('--') else a for a in argv).replace('--', '-')
  try:
    text = build_scene(args, command)
  except SceneError as e:
    print('generate.py scene: %s' % e, file=sys.stderr)
    return 2
  try:
    write_atomically(args.out, text)
  except OSError as e:
    print('generate.py scene: --out %s: %s' % (args.out, e.strerror), file=sys.stderr)
    return 2
  return 0


def outputs():
  """Every file this script owns, relative to models/, and its content."""
  return {
      'simbot/simbot_classes.xml': simbot_classes_file(),
      'bupimo/bupimo_classes.xml': bupimo_classes_file(),
      'thesis_si.xml': thesis_scene('thesis_si', hsi=False),
      'thesis_hsi.xml': thesis_scene('thesis_hsi', hsi=True),
      'bupimo_si.xml': bupimo_scene('bupimo_si', hsi=False),
      'bupimo_hsi.xml': bupimo_scene('bupimo_hsi', hsi=True),
      'testing/single_forager.xml': testing_single_forager(),
      'testing/split.xml': testing_split(),
      'testing/bupimo_forager.xml': testing_bupimo_forager(),
  }


def main():
  if sys.argv[1:2] == ['scene']:
    return scene_main(sys.argv[2:])
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument('--check', action='store_true',
                      help='compare the committed files with the output; exit 1 if stale')
  parser.add_argument('--out', default=MODELS_DIR, help='directory to write (default models/)')
  args = parser.parse_args()
  stale = []
  for rel, text in outputs().items():
    path = os.path.join(args.out, rel)
    if args.check:
      try:
        with open(path, encoding='utf-8') as f:
          current = f.read()
      except OSError:
        current = None
      if current != text:
        stale.append(path)
        print('generate.py --check: %s %s' % (path, 'is missing' if current is None else
                                              'differs from the generator output'),
              file=sys.stderr)
      continue
    os.makedirs(os.path.dirname(path), exist_ok=True)
    write_atomically(path, text)
  if stale:
    print('generate.py --check: run `python3 models/generate.py` and commit the result',
          file=sys.stderr)
    return 1
  return 0


if __name__ == '__main__':
  sys.exit(main())
