#include "forager/marker_sweep.h"

#include <cmath>
#include <memory>

#include "forager/mujoco_util.h"
#include "forager/params.h"
#include "forager/spherical_renderer.h"
#include "forager/text_file.h"
#include "forager/vision.h"

namespace forager {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

double WrapAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

}  // namespace

bool SweepMarkers(mjModel* m, const SceneConfig& c, const MarkerSweepOptions& options,
                  std::vector<MarkerSighting>* out, std::string* error) {
  out->clear();
  if (c.robots.empty()) {
    *error = "no camera robot";
    return false;
  }
  std::string text;
  if (!ReadTextFile(c.params_path, &text, error)) return false;
  ControllerParams params;
  if (!ParseControllerParams(text, &params, error)) {
    *error = c.params_path + ": " + *error;
    return false;
  }
  Vision vision(params.vision);
  CameraConfig cam = SceneCameraConfig(c);
  if (options.face_size > 0) cam.face_size = options.face_size;
  auto renderer = SphericalRenderer::Create(m, {c.robots[0].name}, cam, error);
  if (!renderer) return false;
  DataPtr d(mj_makeData(m));

  // Everyone out of the way (far beyond the cameras' far distance), the first camera robot at
  // the arena's centre facing +x.
  const auto park = [&](const RobotSpec& r, double x) {
    d->qpos[r.qpos_adr] = x;
    d->qpos[r.qpos_adr + 1] = 50;
    d->qpos[r.qpos_adr + 2] = 0;
  };
  for (size_t i = 1; i < c.robots.size(); ++i) park(c.robots[i], 10.0 * i);
  for (size_t b = 0; b < c.beacons.size(); ++b) park(c.beacons[b], -10.0 * (b + 1));
  const RobotSpec& robot = c.robots[0];
  d->qpos[robot.qpos_adr] = 0;
  d->qpos[robot.qpos_adr + 1] = 0;
  d->qpos[robot.qpos_adr + 2] = 0;
  mj_forward(m, d.get());
  const double ex = d->site_xpos[3 * robot.eye_site], ey = d->site_xpos[3 * robot.eye_site + 1];

  struct Target {
    std::string marker, colour;
    int geom = -1;                    // a floor marker geom, moved itself
    const RobotSpec* body = nullptr;  // or a beacon, moved on its planar joints
  };
  std::vector<Target> targets;
  targets.push_back({"nest", params.behaviour.nest_colour, c.nest_geom, nullptr});
  targets.push_back({"source", params.behaviour.source_colour, c.source_geom, nullptr});
  for (const RobotSpec& b : c.beacons) targets.push_back({b.name, b.marker_colour, -1, &b});

  for (const Target& t : targets) {
    MarkerSighting s;
    s.marker = t.marker;
    s.colour = t.colour;
    s.distances = options.distances;
    s.poses = static_cast<int>(options.bearings_deg.size() * options.marker_turns_deg.size() *
                               options.distance_offsets.size());
    mjtNum saved_pos[3] = {0, 0, 0}, saved_quat[4] = {1, 0, 0, 0};
    if (t.geom >= 0) {
      for (int k = 0; k < 3; ++k) saved_pos[k] = m->geom_pos[3 * t.geom + k];
      for (int k = 0; k < 4; ++k) saved_quat[k] = m->geom_quat[4 * t.geom + k];
    }
    for (double dist : options.distances) {
      int seen = 0;
      for (double bearing_deg : options.bearings_deg) {
        for (double turn_deg : options.marker_turns_deg) {
          for (double offset : options.distance_offsets) {
            const double bearing = bearing_deg * kDeg, turn = turn_deg * kDeg;
            const double x = ex + (dist + offset) * std::cos(bearing);
            const double y = ey + (dist + offset) * std::sin(bearing);
            if (t.geom >= 0) {
              m->geom_pos[3 * t.geom] = x;
              m->geom_pos[3 * t.geom + 1] = y;
              const mjtNum yaw_quat[4] = {std::cos(turn / 2), 0, 0, std::sin(turn / 2)};
              mju_mulQuat(m->geom_quat + 4 * t.geom, yaw_quat, saved_quat);
            } else {
              d->qpos[t.body->qpos_adr] = x;
              d->qpos[t.body->qpos_adr + 1] = y;
              d->qpos[t.body->qpos_adr + 2] = bearing + kPi / 2 + turn;
            }
            mj_forward(m, d.get());
            if (!renderer->Render(m, d.get(), error)) return false;
            Percept p;
            const cv::Mat image(renderer->height(), renderer->width(), CV_8UC3,
                                const_cast<uint8_t*>(renderer->Image(0)));
            if (!vision.Perceive(image, PixelOrder::kRgb, &p, error)) return false;
            const auto it = p.blobs.find(t.colour);
            bool hit = false;
            if (it != p.blobs.end()) {
              for (const Blob& blob : it->second) {
                hit = hit || std::abs(WrapAngle(blob.bearing - bearing)) < 10 * kDeg;
              }
            }
            seen += hit;
          }
        }
      }
      s.seen.push_back(seen);
    }
    if (t.geom >= 0) {
      for (int k = 0; k < 3; ++k) m->geom_pos[3 * t.geom + k] = saved_pos[k];
      for (int k = 0; k < 4; ++k) m->geom_quat[4 * t.geom + k] = saved_quat[k];
    } else {
      park(*t.body, -10.0);
    }
    out->push_back(s);
  }
  return true;
}

}  // namespace forager
