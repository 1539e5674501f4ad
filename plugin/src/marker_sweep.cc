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
  for (size_t p = 0; p < c.pucks.size(); ++p) {
    d->qpos[c.pucks[p].qpos_adr] = 0.2 * static_cast<double>(p);
    d->qpos[c.pucks[p].qpos_adr + 1] = -50;
  }
  const RobotSpec& robot = c.robots[0];
  const auto place_robot = [&](double x, double y, double heading) {
    d->qpos[robot.qpos_adr] = x;
    d->qpos[robot.qpos_adr + 1] = y;
    d->qpos[robot.qpos_adr + 2] = heading;
  };
  place_robot(0, 0, 0);
  mj_forward(m, d.get());
  const double ex = d->site_xpos[3 * robot.eye_site], ey = d->site_xpos[3 * robot.eye_site + 1];
  // The eye's offset from the robot's planar position at heading 0, to place the eye itself.
  const double eye_dx = ex - d->qpos[robot.qpos_adr], eye_dy = ey - d->qpos[robot.qpos_adr + 1];

  // The fence planes (`fence_*`): every pose keeps the moved marker, or the eye in front of a
  // hung one, 5 cm inside each.
  std::vector<int> fences;
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    if (m->geom_type[g] == mjGEOM_PLANE && name && std::string(name).rfind("fence_", 0) == 0) {
      fences.push_back(g);
    }
  }
  const auto inside = [&](double x, double y) {
    for (int g : fences) {
      const mjtNum* n = d->geom_xmat + 9 * g;  // the plane's normal: its frame's z column
      const mjtNum* p = d->geom_xpos + 3 * g;
      if (n[2] * (x - p[0]) + n[5] * (y - p[1]) < 0.05) return false;
    }
    return true;
  };

  struct Target {
    std::string marker, colour;
    int geom = -1;                    // a marker geom of the scenery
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
    // A geom hangs when its thinnest axis is horizontal; its normal is that axis, turned to the
    // side of the origin.
    double cx = 0, cy = 0, nx = 0, ny = 0;
    if (t.geom >= 0) {
      int thin = 0;
      for (int k = 1; k < 3; ++k) {
        if (m->geom_size[3 * t.geom + k] < m->geom_size[3 * t.geom + thin]) thin = k;
      }
      const mjtNum* R = d->geom_xmat + 9 * t.geom;
      const double ax = R[thin], ay = R[3 + thin], az = R[6 + thin];
      cx = d->geom_xpos[3 * t.geom];
      cy = d->geom_xpos[3 * t.geom + 1];
      s.hung = std::abs(az) < 0.5;
      if (s.hung) {
        const double len = std::hypot(ax, ay), side = ax * -cx + ay * -cy >= 0 ? 1.0 : -1.0;
        nx = side * ax / len;
        ny = side * ay / len;
      }
    }
    mjtNum saved_pos[3] = {0, 0, 0}, saved_quat[4] = {1, 0, 0, 0};
    if (t.geom >= 0) {
      for (int k = 0; k < 3; ++k) saved_pos[k] = m->geom_pos[3 * t.geom + k];
      for (int k = 0; k < 4; ++k) saved_quat[k] = m->geom_quat[4 * t.geom + k];
    }
    for (double dist : options.distances) {
      int seen = 0, poses = 0;
      for (double bearing_deg : options.bearings_deg) {
        for (double turn_deg : options.marker_turns_deg) {
          for (double offset : options.distance_offsets) {
            const double bearing = bearing_deg * kDeg, turn = turn_deg * kDeg;
            if (s.hung) {
              // The eye off the normal by `turn`, the robot turned so the marker shows at
              // `bearing`.
              const double dx = nx * std::cos(turn) - ny * std::sin(turn);
              const double dy = nx * std::sin(turn) + ny * std::cos(turn);
              const double x = cx + (dist + offset) * dx, y = cy + (dist + offset) * dy;
              if (!inside(x, y)) continue;
              const double heading = std::atan2(-dy, -dx) - bearing;
              place_robot(x - (std::cos(heading) * eye_dx - std::sin(heading) * eye_dy),
                          y - (std::sin(heading) * eye_dx + std::cos(heading) * eye_dy), heading);
            } else {
              const double x = ex + (dist + offset) * std::cos(bearing);
              const double y = ey + (dist + offset) * std::sin(bearing);
              if (!inside(x, y)) continue;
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
            }
            ++poses;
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
      s.poses.push_back(poses);
    }
    if (t.geom >= 0) {
      for (int k = 0; k < 3; ++k) m->geom_pos[3 * t.geom + k] = saved_pos[k];
      for (int k = 0; k < 4; ++k) m->geom_quat[4 * t.geom + k] = saved_quat[k];
    } else {
      park(*t.body, -10.0);
    }
    place_robot(0, 0, 0);
    out->push_back(s);
  }
  return true;
}

}  // namespace forager
