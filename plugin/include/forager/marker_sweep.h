// How far a robot's camera and vision see the scene's markers, measured end to end: the
// renderer draws the first camera robot's image with one marker at a given distance and
// direction, the controller's vision (the scene's parameter file) perceives it, and a sighting
// is a blob of the marker's colour within 10 degrees of the marker's true bearing.
//
// A marker lying on the floor (a flat marker, a beacon) is moved round the robot, which stands
// at the origin. A marker hanging on a wall (its thinnest axis horizontal: the Bupimo arena's)
// stays where it hangs and the robot is placed in front of it instead, off the marker's normal
// (the side facing the origin) by the marker turns' angles, turned so that the marker shows at
// each direction. Poses that put the moved marker, or the eye in front of a hung one, within
// 5 cm of a fence plane (`fence_*`) or beyond are not tried. Everything else that moves is
// parked out of sight meanwhile.
//
// The thesis gives the ranges this checks: in the V-REP arena the flat 5 x 5 cm nest and source
// markers are seen from 100 to 150 cm, the beacons' 5 x 7 x 1 cm markers from 150 to 175 cm
// (5.3.1.1); in the lab arena the Bupimos see the wall markers from about 50 cm (5.3.2.1).
#ifndef FORAGER_MARKER_SWEEP_H_
#define FORAGER_MARKER_SWEEP_H_

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "forager/scene_config.h"

namespace forager {

struct MarkerSighting {
  std::string marker;  // "nest", "source", or the beacon's body name ("beacon_0")
  std::string colour;  // the vision's colour name it is detected as
  bool hung = false;   // on a wall: the robot moved, not the marker
  std::vector<double> distances;  // m, eye to the marker's centre, along the floor
  std::vector<int> seen;          // poses at each distance where it was seen
  std::vector<int> poses;         // poses tried at each distance
};

struct MarkerSweepOptions {
  std::vector<double> distances = {0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0};
  // Directions of the marker from the robot's heading (degrees; the face centres and edges of
  // the cube camera), and the marker's own turn (degrees) at each; for a hung marker, the
  // robot's angle off the marker's normal.
  std::vector<double> bearings_deg = {0, 45, 90, 135, 180, 225, 270, 315};
  std::vector<double> marker_turns_deg = {0, 30};
  // And small changes of the distance (m): a flat marker far away covers a pixel or not
  // depending on the centimetre.
  std::vector<double> distance_offsets = {-0.02, 0.0, 0.02};
  int face_size = 0;  // > 0 overrides the scene's cube-face size
};

// Sweeps every marker of the scene (nest, source, each beacon's marker). `m` is modified while
// sweeping (marker geoms moved) and restored. Returns false with a message on failure.
bool SweepMarkers(mjModel* m, const SceneConfig& config, const MarkerSweepOptions& options,
                  std::vector<MarkerSighting>* out, std::string* error);

}  // namespace forager

#endif  // FORAGER_MARKER_SWEEP_H_
