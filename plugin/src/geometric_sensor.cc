#include "forager/geometric_sensor.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "fast_atan.h"
#include "forager/vision_colour.h"
#include "row_search.h"

namespace forager {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

// mjv_defaultOption shows geom groups 0, 1 and 2, which is what the renderer draws.
constexpr int kDrawnGroups = 3;

// The headlight of the thesis scenes lights a face by ambient + diffuse * cos(angle to the
// camera); a face turned halfway (cos 0.5) sits between the brightest and darkest shade.
double LightFactor(const mjModel* m) {
  const double ambient = m->vis.headlight.ambient[0];
  const double diffuse = m->vis.headlight.diffuse[0];
  return std::min(1.0, ambient + 0.5 * diffuse);
}

// A geom's colour as the renderer takes it: the material's unless the geom's own rgba was set.
void GeomRgba(const mjModel* m, int g, float rgba[4]) {
  const float* own = m->geom_rgba + 4 * g;
  const bool own_default = own[0] == 0.5f && own[1] == 0.5f && own[2] == 0.5f && own[3] == 1.0f;
  const int mat = m->geom_matid[g];
  const float* src = (mat >= 0 && own_default) ? m->mat_rgba + 4 * mat : own;
  std::copy(src, src + 4, rgba);
}

// What the azimuth intervals are widened by: ten times FastAtan2's error bound (a column spans
// 12 mrad at 512 columns).
constexpr double kAzimuthSlack = 10 * kFastAtan2MaxError;

// What a body's bounds are widened by, metres: far more than the rounding of its geoms' own
// distances, far less than anything seen.
constexpr double kBodyMargin = 1e-6;

double WrapPi(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

}  // namespace

GeometricSensor::~GeometricSensor() = default;

std::unique_ptr<GeometricSensor> GeometricSensor::Create(const mjModel* m,
                                                         const std::vector<std::string>& robots,
                                                         const CameraConfig& camera,
                                                         const VisionParams& vision,
                                                         std::string* error) {
  if (camera.projection != Projection::kEquirectangular) {
    *error = "geometric perception models the SimBot's equirectangular camera only; this scene's "
             "camera is a doughnut (forager_camera_doughnut)";
    return nullptr;
  }
  if (vision.tags.enabled) {
    *error = "geometric perception does not model AprilTags; the vision parameters have "
             "vision.tags.enabled";
    return nullptr;
  }
  if (vision.geometry.projection != Projection::kEquirectangular) {
    *error = "geometric perception needs the vision parameters' equirectangular geometry";
    return nullptr;
  }
  if (camera.width <= 0 || camera.height <= 0 || !(camera.hfov_deg > 0 && camera.hfov_deg <= 360) ||
      !(camera.vfov_deg > 0 && camera.vfov_deg < 180)) {
    *error = "geometric perception: bad camera size or field of view";
    return nullptr;
  }
  std::unique_ptr<GeometricSensor> s(new GeometricSensor());
  s->camera_ = camera;
  s->vision_ = vision;
  for (size_t k = 0; k < vision.colours.size(); ++k) {
    if (vision.colours[k].name == vision.obstacle.colour) s->obstacle_colour_ = static_cast<int>(k);
    if (vision.gripper.enabled && vision.colours[k].name == vision.gripper.colour) {
      s->gripper_colour_ = static_cast<int>(k);
    }
  }
  for (const std::string& name : robots) {
    RobotInfo r;
    r.name = name;
    const std::string eye = name + "_eye";
    r.eye_site = mj_name2id(m, mjOBJ_SITE, eye.c_str());
    if (r.eye_site < 0) {
      *error = "robot '" + name + "' has no eye site '" + eye + "'";
      return nullptr;
    }
    s->robots_.push_back(r);
  }
  if (s->robots_.empty()) {
    *error = "no camera robots to sense for";
    return nullptr;
  }

  const std::vector<int> hidden = CameraHiddenFor(m, robots, camera.own_visible, mjOBJ_GEOM);
  const std::vector<double> ranges = CameraGeomRanges(m, camera);
  const double light = LightFactor(m);
  s->geoms_.resize(m->ngeom);
  for (int g = 0; g < m->ngeom; ++g) {
    GeomInfo& gi = s->geoms_[g];
    const int type = m->geom_type[g];
    float rgba[4];
    GeomRgba(m, g, rgba);
    gi.drawn = (type == mjGEOM_BOX || type == mjGEOM_CYLINDER || type == mjGEOM_SPHERE ||
                type == mjGEOM_CAPSULE || type == mjGEOM_ELLIPSOID) &&
               m->geom_group[g] >= 0 && m->geom_group[g] < kDrawnGroups && rgba[3] > 0;
    if (!gi.drawn) continue;
    gi.hidden_for = hidden[g];
    gi.range = ranges[g];
    // Its colour as lit, in OpenCV's 8-bit HSV, through the vision's own colour boxes.
    cv::Mat rgb(1, 1, CV_8UC3), hsv;
    for (int c = 0; c < 3; ++c) {
      rgb.at<cv::Vec3b>(0, 0)[c] =
          static_cast<uint8_t>(std::lround(std::clamp(rgba[c] * light, 0.0, 1.0) * 255));
    }
    cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
    const cv::Vec3b px = hsv.at<cv::Vec3b>(0, 0);
    for (size_t k = 0; k < vision.colours.size() && k < 32; ++k) {
      if (vision.colours[k].Contains(px[0], px[1], px[2])) gi.colours |= 1u << k;
    }
    s->drawn_.push_back(g);
    s->max_range_ = std::max(s->max_range_, gi.range);
  }
  for (size_t k = 0; k < vision.colours.size() && k < 32; ++k) {
    if (vision.colours[k].blobs) s->blob_colours_ |= 1u << k;
  }
  if (s->obstacle_colour_ >= 0) s->region_colours_ |= 1u << s->obstacle_colour_;
  if (s->gripper_colour_ >= 0) s->region_colours_ |= 1u << s->gripper_colour_;
  // The bodies judged as a whole: not the world's, no blob colour among their drawn geoms.
  s->geom_body_.assign(m->ngeom, -1);
  std::vector<int> body_index(m->nbody, -1);
  std::vector<bool> has_blob(m->nbody, false);
  for (int g : s->drawn_) {
    if (s->geoms_[g].colours & s->blob_colours_) has_blob[m->geom_bodyid[g]] = true;
  }
  for (int g : s->drawn_) {
    const int b = m->geom_bodyid[g];
    if (b == 0 || has_blob[b]) continue;
    if (body_index[b] < 0) {
      body_index[b] = static_cast<int>(s->bodies_.size());
      s->bodies_.emplace_back();
      s->bodies_.back().body = b;
    }
    BodyInfo& bi = s->bodies_[body_index[b]];
    bi.geoms.push_back(g);
    bi.range = std::max(bi.range, s->geoms_[g].range);
    bi.region = bi.region || (s->geoms_[g].colours & s->region_colours_) != 0;
    s->geom_body_[g] = body_index[b];
  }
  // The highest top row of the obstacle and gripper regions, as tan(elevation) of its centre.
  int region_top = camera.height;
  for (const RegionRect* r : {&vision.obstacle.ahead, &vision.obstacle.left, &vision.obstacle.right,
                              &vision.gripper.region}) {
    if (r->width > 0 && r->height > 0) {
      region_top = std::min(region_top, RegionToPixels(*r, camera.width, camera.height).y);
    }
  }
  // Per column, the rows of the regions over it (their hull): all that an obstacle or gripper
  // colour that is not also a blob colour can change.
  s->region_lo_.assign(camera.width, camera.height);
  s->region_hi_.assign(camera.width, -1);
  const RegionRect* region_rects[4] = {nullptr, nullptr, nullptr, nullptr};
  if (s->obstacle_colour_ >= 0) {
    region_rects[0] = &vision.obstacle.ahead;
    region_rects[1] = &vision.obstacle.left;
    region_rects[2] = &vision.obstacle.right;
  }
  if (s->gripper_colour_ >= 0) region_rects[3] = &vision.gripper.region;
  for (const RegionRect* r : region_rects) {
    if (r == nullptr) continue;
    const cv::Rect px = RegionToPixels(*r, camera.width, camera.height);
    if (px.area() <= 0) continue;
    for (int col = std::max(0, px.x); col < std::min(camera.width, px.x + px.width); ++col) {
      s->region_lo_[col] = std::min(s->region_lo_[col], std::max(0, px.y));
      s->region_hi_[col] =
          std::max(s->region_hi_[col], std::min(camera.height, px.y + px.height) - 1);
    }
  }
  region_top = std::max(0, region_top - 3);  // a face pixel's worth of rows above it
  s->region_tan_ = std::tan((0.5 - (region_top + 0.5) / camera.height) * camera.vfov_deg * kDegToRad);
  s->col_lo_.assign(camera.width, camera.height);
  s->col_hi_.assign(camera.width, -1);
  s->col_far_.assign(camera.width, 0.0);
  s->target_cols_.assign(camera.width + 1, 0);
  s->prisms_.resize(m->ngeom);
  // No pose yet: NaNs, which no pose of a running simulation holds.
  s->last_pose_.assign(static_cast<size_t>(12) * m->ngeom,
                       std::numeric_limits<mjtNum>::quiet_NaN());
  s->seen_stamp_.assign(m->ngeom, 0);
  s->percepts_.resize(s->robots_.size());
  s->cell_ = std::max(0.25, s->max_range_ / 3);
  // Where each pixel's sample looks (forager/spherical_map.h: output pixel centres at +0.5,
  // face pixels' centres in tan units).
  const SphericalMapConfig mc = MapConfigOf(camera);
  const int n = camera.face_size;
  const auto face_centre = [n](double t) {
    const int i = std::clamp(static_cast<int>(std::floor((t + 1) / 2 * n)), 0, n - 1);
    return -1 + (2.0 * i + 1) / n;
  };
  s->col_az_.resize(camera.width);
  s->col_dx_.resize(camera.width);
  s->col_dy_.resize(camera.width);
  s->group_begin_.assign(camera.width + 1, 0);
  s->col_inv_step_.resize(camera.width);
  s->row_group_.resize(static_cast<size_t>(camera.width) * camera.height);
  for (int col = 0; col < camera.width; ++col) {
    s->group_begin_[col] = static_cast<int>(s->group_tan_.size());
    for (int row = 0; row < camera.height; ++row) {
      const Eigen::Vector3d ray = OutputPixelDirection(mc, col + 0.5, row + 0.5);
      const FacePoint fp = DirectionToFace(ray);
      // Face x grows to the face image's right, y upwards (rows count downwards).
      const double xc = face_centre(fp.x), yc = -face_centre(-fp.y);
      const Eigen::Vector3d seen = FaceToDirection(fp.face, xc, yc);
      const double horizontal = std::hypot(seen.x(), seen.y());
      const double tan_el = seen.z() / horizontal;
      if (row == 0 || tan_el != s->group_tan_.back()) {
        s->group_tan_.push_back(tan_el);
        s->group_inv_tan_.push_back(seen.z() != 0 ? horizontal / seen.z() : 0);
        s->group_first_.push_back(row);
        s->group_last_.push_back(row);
      }
      s->group_last_.back() = row;
      s->row_group_[static_cast<size_t>(col) * camera.height + row] =
          static_cast<uint16_t>(s->group_tan_.size() - 1 - s->group_begin_[col]);
      if (row == camera.height / 2) {
        s->col_az_[col] = std::atan2(seen.y(), seen.x());
        s->col_dx_[col] = seen.x() / horizontal;
        s->col_dy_[col] = seen.y() / horizontal;
      }
    }
    const int first = s->group_begin_[col], groups = static_cast<int>(s->group_tan_.size()) - first;
    const double spread = s->group_tan_[first] - s->group_tan_.back();
    s->col_inv_step_[col] = groups > 1 && spread > 0 ? (groups - 1) / spread : 0;
  }
  s->group_begin_[camera.width] = static_cast<int>(s->group_tan_.size());
  return s;
}

void GeometricSensor::UpdatePrisms(const mjModel* m, const mjData* d) {
  for (int g : drawn_) {
    Prism& p = prisms_[g];
    const mjtNum* pos = d->geom_xpos + 3 * g;
    const mjtNum* mat = d->geom_xmat + 9 * g;  // row-major: column k is local axis k
    // A geom that has not moved since the last Sense keeps its prism: the walls, the pucks
    // parked out of play or lying still. The same pose gives the same prism, bit for bit.
    mjtNum* last = last_pose_.data() + 12 * g;
    if (!exhaustive_ && std::memcmp(last, pos, 3 * sizeof(mjtNum)) == 0 &&
        std::memcmp(last + 3, mat, 9 * sizeof(mjtNum)) == 0) {
      continue;
    }
    std::memcpy(last, pos, 3 * sizeof(mjtNum));
    std::memcpy(last + 3, mat, 9 * sizeof(mjtNum));
    if (geom_body_[g] >= 0) bodies_[geom_body_[g]].moved = true;
    const mjtNum* size = m->geom_size + 3 * g;
    double half[3] = {size[0], size[1], size[2]};
    const int type = m->geom_type[g];
    switch (type) {
      case mjGEOM_CYLINDER:
        half[0] = half[1] = size[0];
        half[2] = size[1];
        break;
      case mjGEOM_CAPSULE:
        half[0] = half[1] = size[0];
        half[2] = size[1] + size[0];
        break;
      case mjGEOM_SPHERE:
        half[0] = half[1] = half[2] = size[0];
        break;
      default:
        break;
    }
    for (int k = 0; k < 3; ++k) {
      p.half[k] = std::abs(half[k]);
      for (int i = 0; i < 3; ++i) p.axis[k][i] = mat[3 * i + k];
    }
    p.cx = pos[0];
    p.cy = pos[1];
    p.bz = pos[2];
    int vertical = -1;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(mat[6 + k]) > 0.999) vertical = k;
    }
    if (vertical >= 0) {
      p.z0 = pos[2] - p.half[vertical];
      p.z1 = pos[2] + p.half[vertical];
      const int a = (vertical + 1) % 3, b = (vertical + 2) % 3;
      const bool round_about_vertical =
          type == mjGEOM_SPHERE ||
          ((type == mjGEOM_CYLINDER || type == mjGEOM_CAPSULE) && vertical == 2) ||
          (type == mjGEOM_ELLIPSOID && p.half[a] == p.half[b]);
      if (round_about_vertical) {
        p.circle = true;
        p.radius = p.half[a];
      } else {
        p.circle = false;
        const double un = std::hypot(mat[a], mat[3 + a]), vn = std::hypot(mat[b], mat[3 + b]);
        p.ux = mat[a] / un;
        p.uy = mat[3 + a] / un;
        p.hu = p.half[a];
        p.vx = mat[b] / vn;
        p.vy = mat[3 + b] / vn;
        p.hv = p.half[b];
        p.radius = std::hypot(p.hu, p.hv);
      }
    } else {
      // Tilted: its upright bounding box.
      double ext[3] = {0, 0, 0};
      for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k) ext[i] += std::abs(mat[3 * i + k]) * p.half[k];
      }
      p.circle = false;
      p.ux = 1;
      p.uy = 0;
      p.hu = ext[0];
      p.vx = 0;
      p.vy = 1;
      p.hv = ext[1];
      p.z0 = pos[2] - ext[2];
      p.z1 = pos[2] + ext[2];
      p.radius = std::hypot(ext[0], ext[1]);
    }
  }
  for (BodyInfo& bi : bodies_) {
    if (!bi.moved) continue;
    bi.moved = false;
    bi.cx = d->xpos[3 * bi.body];
    bi.cy = d->xpos[3 * bi.body + 1];
    bi.radius = bi.box_radius = 0;
    bi.region_z0 = 1e300;
    for (int g : bi.geoms) {
      const Prism& p = prisms_[g];
      const double off =
          std::sqrt((p.cx - bi.cx) * (p.cx - bi.cx) + (p.cy - bi.cy) * (p.cy - bi.cy));
      bi.radius = std::max(bi.radius, off + p.radius);
      // Any point of its bounding box lies within the box's half diagonal of its centre.
      bi.box_radius = std::max(
          bi.box_radius,
          off + std::sqrt(p.half[0] * p.half[0] + p.half[1] * p.half[1] + p.half[2] * p.half[2]));
      if (geoms_[g].colours & region_colours_) bi.region_z0 = std::min(bi.region_z0, p.z0);
    }
  }
}

void GeometricSensor::Sense(const mjModel* m, const mjData* d) {
  const auto t0 = std::chrono::steady_clock::now();
  UpdatePrisms(m, d);

  // The grid covers the eyes' reach only: parked pucks far outside the arena stay out of it.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const RobotInfo& r : robots_) {
    const mjtNum* e = d->site_xpos + 3 * r.eye_site;
    x0 = std::min(x0, e[0]);
    y0 = std::min(y0, e[1]);
    x1 = std::max(x1, e[0]);
    y1 = std::max(y1, e[1]);
  }
  const double reach = max_range_ + 1e-6;
  grid_x0_ = x0 - reach;
  grid_y0_ = y0 - reach;
  grid_nx_ = std::max(1, static_cast<int>(std::ceil((x1 - x0 + 2 * reach) / cell_)));
  grid_ny_ = std::max(1, static_cast<int>(std::ceil((y1 - y0 + 2 * reach) / cell_)));
  const size_t ncells = static_cast<size_t>(grid_nx_) * grid_ny_;
  if (cells_.size() < ncells) cells_.resize(ncells);
  for (size_t c = 0; c < ncells; ++c) cells_[c].clear();
  for (int g : drawn_) {
    const Prism& p = prisms_[g];
    const int cx0 = static_cast<int>(std::floor((p.cx - p.radius - grid_x0_) / cell_));
    const int cx1 = static_cast<int>(std::floor((p.cx + p.radius - grid_x0_) / cell_));
    const int cy0 = static_cast<int>(std::floor((p.cy - p.radius - grid_y0_) / cell_));
    const int cy1 = static_cast<int>(std::floor((p.cy + p.radius - grid_y0_) / cell_));
    if (cx1 < 0 || cy1 < 0 || cx0 >= grid_nx_ || cy0 >= grid_ny_) continue;
    for (int cy = std::max(0, cy0); cy <= std::min(grid_ny_ - 1, cy1); ++cy) {
      for (int cx = std::max(0, cx0); cx <= std::min(grid_nx_ - 1, cx1); ++cx) {
        cells_[static_cast<size_t>(cy) * grid_nx_ + cx].push_back(g);
      }
    }
  }

  last_considered_ = 0;
  for (size_t i = 0; i < robots_.size(); ++i) SenseRobot(static_cast<int>(i), d);
  last_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                 .count();
}

void GeometricSensor::SenseRobot(int robot, const mjData* d) {
  const RobotInfo& r = robots_[robot];
  const mjtNum* e = d->site_xpos + 3 * r.eye_site;
  const mjtNum* em = d->site_xmat + 9 * r.eye_site;
  const double eye[3] = {e[0], e[1], e[2]};
  const double heading = std::atan2(em[3], em[0]);
  eye_z_ = eye[2];
  hits_.clear();
  if (++stamp_ == 0) {
    std::fill(seen_stamp_.begin(), seen_stamp_.end(), 0);
    stamp_ = 1;
  }
  const int cx0 = std::max(0, static_cast<int>(std::floor((eye[0] - max_range_ - grid_x0_) / cell_)));
  const int cx1 = std::min(grid_nx_ - 1, static_cast<int>(std::floor((eye[0] + max_range_ - grid_x0_) / cell_)));
  const int cy0 = std::max(0, static_cast<int>(std::floor((eye[1] - max_range_ - grid_y0_) / cell_)));
  const int cy1 = std::min(grid_ny_ - 1, static_cast<int>(std::floor((eye[1] + max_range_ - grid_y0_) / cell_)));
  candidates_.clear();
  for (int cy = cy0; cy <= cy1; ++cy) {
    for (int cx = cx0; cx <= cx1; ++cx) {
      for (int g : cells_[static_cast<size_t>(cy) * grid_nx_ + cx]) {
        if (seen_stamp_[g] == stamp_) continue;
        seen_stamp_[g] = stamp_;
        if (geoms_[g].hidden_for == robot) continue;
        candidates_.push_back(g);
      }
    }
  }
  last_considered_ += static_cast<int>(candidates_.size());
  // What the vision reports first (blob colours; obstacle and gripper colours near enough to
  // reach their regions), then everything else only where it can hide one of those: a far wall
  // matters only in the columns where something stands before it.
  std::fill(col_lo_.begin(), col_lo_.end(), camera_.height);
  std::fill(col_hi_.begin(), col_hi_.end(), -1);
  std::fill(col_far_.begin(), col_far_.end(), 0.0);
  const double heading_cs[2] = {std::cos(heading), std::sin(heading)};
  // Each candidate in the camera frame, once; those out of sighting range dropped.
  near_.clear();
  sequence_.clear();
  for (int g : candidates_) {
    const int b = geom_body_[g];
    if (!exhaustive_ && b >= 0) {
      const int verdict = BodyVerdict(b, eye, heading_cs);
      if (verdict == kBodyOut) continue;
      if (verdict == kBodyDeferred) {
        sequence_.push_back(-1 - g);
        continue;
      }
    }
    Near n;
    if (Place(g, eye, heading_cs, &n)) {
      sequence_.push_back(static_cast<int>(near_.size()));
      near_.push_back(n);
    }
  }
  if (exhaustive_) {
    for (Near& n : near_) {
      n.target = true;
      n.region_only = false;
    }
  }
  for (const Near& n : near_) {
    if (n.target) AddHits(n, eye, /*targets=*/true);
  }
  // Which columns hold a target (a prefix count), and how far the farthest one reaches.
  targets_far_ = 0;
  target_cols_[0] = 0;
  for (int col = 0; col < camera_.width; ++col) {
    target_cols_[col + 1] = target_cols_[col] + (col_hi_[col] >= 0);
    targets_far_ = std::max(targets_far_, col_far_[col]);
  }
  // The occluders, in the candidates' order (the order they had before the bodies' verdicts).
  for (const int entry : sequence_) {
    if (entry >= 0) {
      const Near& n = near_[entry];
      if (!n.target || n.region_only) AddHits(n, eye, /*targets=*/false);
      continue;
    }
    const int g = -1 - entry;
    Near n;
    if (BodyMayHide(geom_body_[g]) && Place(g, eye, heading_cs, &n)) {
      assert(!n.target);
      AddHits(n, eye, /*targets=*/false);
    }
  }
  Detect(robot);
}

int GeometricSensor::BodyVerdict(int b, const double eye[3], const double heading_cs[2]) {
  BodyInfo& bi = bodies_[b];
  if (bi.stamp == stamp_) return bi.verdict;
  bi.stamp = stamp_;
  const double dx = bi.cx - eye[0], dy = bi.cy - eye[1];
  bi.dist = std::sqrt(dx * dx + dy * dy);
  bi.lo = bi.dist - bi.radius - kBodyMargin;
  bi.px = heading_cs[0] * dx + heading_cs[1] * dy;
  bi.py = -heading_cs[1] * dx + heading_cs[0] * dy;
  if (bi.dist - bi.box_radius - kBodyMargin > bi.range) {
    // Every geom's bounding box lies beyond its sighting range (Place's test).
    bi.verdict = kBodyOut;
  } else if (bi.region && !(region_tan_ < 0 && bi.lo > (bi.region_z0 - eye[2]) / region_tan_)) {
    // A region-colour geom of it may reach the regions' rows (Place's target test).
    bi.verdict = kBodyPlaced;
  } else {
    bi.verdict = kBodyDeferred;
  }
  return bi.verdict;
}

bool GeometricSensor::BodyMayHide(int b) {
  BodyInfo& bi = bodies_[b];
  if (bi.hides_stamp == stamp_) return bi.hides;
  bi.hides_stamp = stamp_;
  bi.hides = true;
  // AddHits' tests for an occluder, for all of the body's geoms at once: each of them begins
  // beyond lo in every column, and spans columns within its circle's.
  if (bi.lo >= targets_far_) {
    bi.hides = false;
  } else if (bi.dist > bi.radius + kBodyMargin) {
    const int width = camera_.width;
    const double hfov = camera_.hfov_deg * kDegToRad;
    const bool wraps = camera_.hfov_deg >= 360;
    const double az = FastAtan2(bi.py, bi.px);  // its error is within the slack below
    const double half = std::asin(std::min(1.0, (bi.radius + kBodyMargin) / bi.dist)) +
                        3 * hfov / width + 2 * kAzimuthSlack;
    double u0 = ColumnOf(az - half), u1 = ColumnOf(az + half);
    if (u0 > u1) std::swap(u0, u1);
    int k0 = static_cast<int>(std::floor(u0)) - 2, k1 = static_cast<int>(std::ceil(u1)) + 2;
    if (!wraps || k1 - k0 + 1 >= width) {
      k0 = std::max(k0, 0);
      k1 = std::min(k1, width - 1);
    }
    bi.hides = false;
    for (int k = k0; k <= k1 && !bi.hides; ++k) {
      const int col = ((k % width) + width) % width;
      bi.hides = col_hi_[col] >= 0 && col_far_[col] > bi.lo;
    }
  }
  return bi.hides;
}

double GeometricSensor::ColumnOf(double azimuth) const {
  const double hfov = camera_.hfov_deg * kDegToRad;
  const double sign = camera_.mirror ? 1.0 : -1.0;  // mirrored: the column grows with azimuth
  return (sign * azimuth / hfov + 0.5) * camera_.width;
}

bool GeometricSensor::AnyTargetColumn(int k0, int k1, bool wraps) const {
  const int width = camera_.width;
  if (k1 - k0 + 1 >= width) return target_cols_[width] > 0;
  if (!wraps) {
    k0 = std::max(k0, 0);
    k1 = std::min(k1, width - 1);
    return k0 <= k1 && target_cols_[k1 + 1] - target_cols_[k0] > 0;
  }
  const int a = ((k0 % width) + width) % width, b = ((k1 % width) + width) % width;
  if (a <= b) return target_cols_[b + 1] - target_cols_[a] > 0;
  return target_cols_[width] - target_cols_[a] + target_cols_[b + 1] > 0;  // across the seam
}

bool GeometricSensor::Place(int g, const double eye[3], const double heading_cs[2],
                            Near* n) const {
  const Prism& p = prisms_[g];
  // Sighting: the nearest point of its bounding box, as the renderer culls.
  const double v[3] = {p.cx - eye[0], p.cy - eye[1], p.bz - eye[2]};
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double a = v[0] * p.axis[k][0] + v[1] * p.axis[k][1] + v[2] * p.axis[k][2];
    const double out = std::max(std::abs(a) - p.half[k], 0.0);
    d2 += out * out;
  }
  if (d2 > geoms_[g].range * geoms_[g].range) return false;

  // The prism in the camera frame (x forwards, y to the left).
  const double c = heading_cs[0], s = heading_cs[1];
  n->geom = g;
  n->px = c * v[0] + s * v[1];
  n->py = -s * v[0] + c * v[1];
  n->ux = c * p.ux + s * p.uy;
  n->uy = -s * p.ux + c * p.uy;
  n->vx = c * p.vx + s * p.vy;
  n->vy = -s * p.vx + c * p.vy;
  // Its distance on the floor, and the eye in a rectangle's own frame.
  n->dist = std::sqrt(n->px * n->px + n->py * n->py);
  n->eu = -(n->px * n->ux + n->py * n->uy);
  n->ev = -(n->px * n->vx + n->py * n->vy);

  // A target: a blob colour, or an obstacle or gripper colour low enough in the image to reach
  // the lowest region's top row from its nearest point.
  const uint32_t bits = geoms_[g].colours;
  n->target = (bits & blob_colours_) != 0;
  if (!n->target && (bits & region_colours_) != 0) {
    double near_h;
    if (p.circle) {
      near_h = std::max(0.0, n->dist - p.radius);
    } else {
      const double du = std::max(0.0, std::abs(n->eu) - p.hu),
                   dv = std::max(0.0, std::abs(n->ev) - p.hv);
      near_h = std::sqrt(du * du + dv * dv);
    }
    n->target = p.z0 - eye[2] <= region_tan_ * near_h;
    n->region_only = n->target;
  }
  return true;
}

void GeometricSensor::AddHits(const Near& n, const double eye[3], bool targets) {
  const int g = n.geom;
  const Prism& p = prisms_[g];
  const double px = n.px, py = n.py, ux = n.ux, uy = n.uy, vx = n.vx, vy = n.vy;
  const double dist = n.dist, eu = n.eu, ev = n.ev;

  const int width = camera_.width;
  const double hfov = camera_.hfov_deg * kDegToRad;
  const bool wraps = camera_.hfov_deg >= 360;
  // Cheap tests first: an occluder beyond every target hides nothing.
  if (!targets && dist - p.radius >= targets_far_) return;
  // Its azimuth interval, widened by more than FastAtan2's error: the columns it spans are a
  // superset of those of the exact interval, and each column's own ray test decides.
  const double az_c = FastAtan2(py, px);
  if (!targets) {
    // Nor does one whose bounding circle's columns hold no target.
    if (dist > p.radius) {
      // Two columns' margin.
      const double half = std::asin(p.radius / dist) + 2 * hfov / width + kAzimuthSlack;
      double u0 = ColumnOf(az_c - half), u1 = ColumnOf(az_c + half);
      if (u0 > u1) std::swap(u0, u1);
      if (!AnyTargetColumn(static_cast<int>(std::floor(u0)), static_cast<int>(std::ceil(u1)),
                           wraps)) {
        return;
      }
    }
  }
  double a0, a1;
  if (p.circle) {
    if (dist <= p.radius * (1 + 1e-9)) return;  // the eye is above or inside it
    const double half = std::asin(p.radius / dist) + kAzimuthSlack;
    a0 = az_c - half;
    a1 = az_c + half;
  } else {
    if (std::abs(eu) <= p.hu && std::abs(ev) <= p.hv) return;
    a0 = 1e9;
    a1 = -1e9;
    for (int corner = 0; corner < 4; ++corner) {
      const double su = (corner & 1) ? 1 : -1, sv = (corner & 2) ? 1 : -1;
      const double qx = px + su * p.hu * ux + sv * p.hv * vx;
      const double qy = py + su * p.hu * uy + sv * p.hv * vy;
      const double rel = WrapPi(FastAtan2(qy, qx) - az_c);
      a0 = std::min(a0, az_c + rel);
      a1 = std::max(a1, az_c + rel);
    }
    a0 -= kAzimuthSlack;
    a1 += kAzimuthSlack;
  }

  // Columns whose centre azimuth lies in it. Mirrored: the column grows with azimuth.
  const int height = camera_.height;
  double u0 = ColumnOf(a0), u1 = ColumnOf(a1);
  if (u0 > u1) std::swap(u0, u1);
  // One column more on each side: a column's sample looks a little off its centre.
  int k0 = static_cast<int>(std::ceil(u0 - 0.5)) - 1, k1 = static_cast<int>(std::floor(u1 - 0.5)) + 1;
  if (!wraps) {
    k0 = std::max(k0, 0);
    k1 = std::min(k1, width - 1);
  }
  const double zt = p.z1 - eye[2], zb = p.z0 - eye[2];
  for (int k = k0; k <= k1; ++k) {
    const int col = ((k % width) + width) % width;
    if (!targets && col_hi_[col] < 0) continue;
    if (targets && n.region_only && region_hi_[col] < 0) continue;
    const double dx = col_dx_[col], dy = col_dy_[col];
    double t0, t1;
    if (p.circle) {
      const double b = px * dx + py * dy;
      const double disc = b * b - (px * px + py * py - p.radius * p.radius);
      if (disc < 0) continue;
      const double sq = std::sqrt(disc);
      t0 = b - sq;
      t1 = b + sq;
    } else {
      // Slabs in the rectangle's frame, the eye at (eu, ev).
      const double du = dx * ux + dy * uy, dv = dx * vx + dy * vy;
      t0 = -1e300;
      t1 = 1e300;
      const double o[2] = {eu, ev}, dd[2] = {du, dv}, h[2] = {p.hu, p.hv};
      bool miss = false;
      for (int a = 0; a < 2 && !miss; ++a) {
        if (std::abs(dd[a]) < 1e-12) {
          miss = std::abs(o[a]) > h[a];
          continue;
        }
        double ta = (-h[a] - o[a]) / dd[a], tb = (h[a] - o[a]) / dd[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
      if (miss || t0 > t1) continue;
    }
    if (t0 <= 0) continue;  // behind the eye, or the eye inside it
    if (!targets && t0 >= col_far_[col]) continue;  // behind every target of the column
    // The rows whose samples' elevation lies between the geom's lowest and highest point in
    // this column's plane (tan(elevation) decreases down the column).
    const double tan_top = zt / (zt > 0 ? t0 : t1), tan_bot = zb / (zb < 0 ? t0 : t1);
    const int g0 = group_begin_[col], groups = group_begin_[col + 1] - g0;
    const double* gt = group_tan_.data() + g0;
    const int jt = FirstGroupBy<true>(gt, groups, col_inv_step_[col], tan_top);
    const int jb = FirstGroupBy<false>(gt, groups, col_inv_step_[col], tan_bot);
    int top = jt < groups ? group_first_[g0 + jt] : height;
    int bottom = (jb < groups ? group_first_[g0 + jb] : height) - 1;
    if (top > bottom) continue;
    // A region colour's own pixels count only in the regions' rows; the first pass traced it
    // there (rows r0 .. r1 of this column), the second traces the rest of it as an occluder.
    const int r0 = n.region_only ? std::max(top, region_lo_[col]) : 0;
    const int r1 = n.region_only ? std::min(bottom, region_hi_[col]) : -1;
    if (targets) {
      if (n.region_only) {
        if (r0 > r1) continue;
        top = r0;
        bottom = r1;
      }
      col_lo_[col] = std::min(col_lo_[col], top);
      col_hi_[col] = std::max(col_hi_[col], bottom);
      col_far_[col] = std::max(col_far_[col], t1);
      hits_.push_back(Hit{col, t0, t1, top, bottom, g});
    } else if (bottom >= col_lo_[col] && top <= col_hi_[col]) {
      // Only the rows where it may hide a target matter.
      top = std::max(top, col_lo_[col]);
      bottom = std::min(bottom, col_hi_[col]);
      if (r0 <= r1) {
        if (top < r0) hits_.push_back(Hit{col, t0, t1, top, std::min(bottom, r0 - 1), g});
        if (bottom > r1) hits_.push_back(Hit{col, t0, t1, std::max(top, r1 + 1), bottom, g});
      } else {
        hits_.push_back(Hit{col, t0, t1, top, bottom, g});
      }
    }
  }
}

void GeometricSensor::Detect(int robot) {
  const int width = camera_.width, height = camera_.height;
  // Grouped by column (a counting sort: the depth test below keeps the nearest per row, so the
  // order within a column does not matter).
  col_start_.assign(width + 1, 0);
  for (const Hit& h : hits_) ++col_start_[h.col + 1];
  for (int col = 0; col < width; ++col) col_start_[col + 1] += col_start_[col];
  sorted_hits_.resize(hits_.size());
  for (const Hit& h : hits_) sorted_hits_[col_start_[h.col]++] = h;
  hits_.swap(sorted_hits_);
  // Occlusion, per column: each row shows the geom its ray enters first. In the column's
  // vertical plane every hit is a rectangle (depth t0..t1, height z0..z1); the ray of a row at
  // elevation e runs at height eye + t tan(e) and enters the rectangle at the first depth >= t0
  // where its height lies in z0..z1.
  runs_.clear();
  if (static_cast<int>(row_depth_.size()) != height) {
    row_depth_.assign(height, 0);
    row_geom_.assign(height, -1);
  }
  for (size_t i = 0; i < hits_.size();) {
    const int col = hits_[i].col;
    size_t end_hit = i;
    int lo = height, hi = -1;
    for (; end_hit < hits_.size() && hits_[end_hit].col == col; ++end_hit) {
      lo = std::min(lo, hits_[end_hit].top);
      hi = std::max(hi, hits_[end_hit].bottom);
    }
    std::fill(row_geom_.begin() + lo, row_geom_.begin() + hi + 1, -1);
    for (; i < end_hit; ++i) {
      const Hit& h = hits_[i];
      const Prism& p = prisms_[h.geom];
      const double zb = p.z0 - eye_z_, zt = p.z1 - eye_z_;
      const int g0 = group_begin_[col];
      const double* tan_el = group_tan_.data() + g0;
      const double* inv_tan = group_inv_tan_.data() + g0;
      const int* group_last = group_last_.data() + g0;
      // Rows sampling one face pixel look the same way: one entry depth for each such group.
      int j = row_group_[static_cast<size_t>(col) * height + h.top];
      for (int row = h.top; row <= h.bottom; ++j) {
        const int last = std::min(h.bottom, group_last[j]);
        const double k = tan_el[j];
        double enter = h.depth;
        bool covered = true;
        if (k > 1e-12) {
          enter = std::max(enter, zb * inv_tan[j]);
          covered = enter <= std::min(h.depth_far, zt * inv_tan[j]);
        } else if (k < -1e-12) {
          enter = std::max(enter, zt * inv_tan[j]);
          covered = enter <= std::min(h.depth_far, zb * inv_tan[j]);
        } else {
          covered = zb <= 0 && zt >= 0;
        }
        if (covered) {
          for (int r = row; r <= last; ++r) {
            if (row_geom_[r] < 0 || enter < row_depth_[r]) {
              row_depth_[r] = enter;
              row_geom_[r] = h.geom;
            }
          }
        }
        row = last + 1;
      }
    }
    for (int row = lo; row <= hi;) {
      const int g = row_geom_[row];
      int end = row;
      while (end + 1 <= hi && row_geom_[end + 1] == g) ++end;
      if (g >= 0) runs_.push_back(Run{col, row, end, g});
      row = end + 1;
    }
  }

  forager_percept& out = percepts_[robot];
  std::memset(&out, 0, sizeof(out));
  out.can_move_forwards = out.can_turn_left = out.can_turn_right = 1;

  // Obstacle regions: any obstacle-colour pixel blocks; the gripper: puck colour's share.
  const cv::Rect regions[3] = {RegionToPixels(vision_.obstacle.ahead, width, height),
                               RegionToPixels(vision_.obstacle.left, width, height),
                               RegionToPixels(vision_.obstacle.right, width, height)};
  int32_t* const flags[3] = {&out.can_move_forwards, &out.can_turn_left, &out.can_turn_right};
  const cv::Rect grip = RegionToPixels(vision_.gripper.region, width, height);
  int grip_pixels = 0;
  const auto overlap = [](const Run& run, const cv::Rect& r) {
    if (run.col < r.x || run.col >= r.x + r.width) return 0;
    return std::max(0, std::min(run.bottom, r.y + r.height - 1) - std::max(run.top, r.y) + 1);
  };
  for (const Run& run : runs_) {
    const uint32_t bits = geoms_[run.geom].colours;
    if (obstacle_colour_ >= 0 && (bits >> obstacle_colour_ & 1u)) {
      for (int k = 0; k < 3; ++k) {
        if (regions[k].area() > 0 && overlap(run, regions[k]) > 0) *flags[k] = 0;
      }
    }
    if (gripper_colour_ >= 0 && (bits >> gripper_colour_ & 1u)) grip_pixels += overlap(run, grip);
  }
  out.gripper_filled = gripper_colour_ >= 0 && grip.area() > 0 &&
                       grip_pixels >= vision_.gripper.fill * grip.area();

  // Blobs: per colour, the runs' 8-connected regions.
  std::vector<Found>& found = found_;
  std::vector<int>& idx = idx_;
  std::vector<int>& parent = parent_;
  found.clear();
  const bool wraps = camera_.hfov_deg >= 360;
  for (size_t k = 0; k < vision_.colours.size() && k < 32; ++k) {
    if (!vision_.colours[k].blobs) continue;
    idx.clear();
    for (size_t i = 0; i < runs_.size(); ++i) {
      if (geoms_[runs_[i].geom].colours >> k & 1u) idx.push_back(static_cast<int>(i));
    }
    if (idx.empty()) continue;
    // runs_ is in column order and, within a column, top to bottom (the occlusion loop above
    // goes through the columns in order, each from its top row), so idx is too.
    assert(std::is_sorted(idx.begin(), idx.end(), [&](int a, int b) {
      return runs_[a].col != runs_[b].col ? runs_[a].col < runs_[b].col : runs_[a].top < runs_[b].top;
    }));
    parent.resize(idx.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto root = [&](int i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    const auto touch = [&](const Run& a, const Run& b) {
      return b.top <= a.bottom + 1 && a.top <= b.bottom + 1;
    };
    // Same column or the next one (and across the seam).
    for (size_t a = 0; a < idx.size(); ++a) {
      const Run& ra = runs_[idx[a]];
      for (size_t b = a + 1; b < idx.size(); ++b) {
        const Run& rb = runs_[idx[b]];
        if (rb.col > ra.col + 1) break;
        if (touch(ra, rb)) parent[root(static_cast<int>(a))] = root(static_cast<int>(b));
      }
    }
    if (wraps && runs_[idx.front()].col == 0 && runs_[idx.back()].col == width - 1) {
      for (size_t a = 0; a < idx.size() && runs_[idx[a]].col == 0; ++a) {
        for (size_t b = idx.size(); b-- > 0 && runs_[idx[b]].col == width - 1;) {
          if (touch(runs_[idx[a]], runs_[idx[b]])) {
            parent[root(static_cast<int>(a))] = root(static_cast<int>(b));
          }
        }
      }
    }
    // Per region: its top and bottom row per column (columns in order, the seam unwrapped),
    // then the contour polygon through the edge pixel centres, strip by strip.
    // The runs of each region, in idx order (a counting sort by root).
    std::vector<int>& members = members_;
    std::vector<int>& start = region_start_;
    std::vector<int>& roots = roots_;
    start.assign(idx.size() + 1, 0);
    roots.resize(idx.size());
    for (size_t b = 0; b < idx.size(); ++b) {
      roots[b] = root(static_cast<int>(b));
      ++start[roots[b] + 1];
    }
    for (size_t a = 0; a < idx.size(); ++a) start[a + 1] += start[a];
    members.resize(idx.size());
    for (size_t b = 0; b < idx.size(); ++b) members[start[roots[b]]++] = idx[b];
    for (size_t a = idx.size(); a-- > 0;) start[a + 1] = start[a];
    start[0] = 0;
    for (size_t a = 0; a < idx.size(); ++a) {
      if (roots[a] != static_cast<int>(a)) continue;
      bool at_first = false, at_last = false;
      for (int m = start[a]; m < start[a + 1]; ++m) {
        at_first |= runs_[members[m]].col == 0;
        at_last |= runs_[members[m]].col == width - 1;
      }
      const bool unwrap = wraps && at_first && at_last;
      std::vector<Column>& cols = cols_;
      cols.clear();
      for (int m = start[a]; m < start[a + 1]; ++m) {
        const Run& r = runs_[members[m]];
        const int col = (unwrap && r.col < width / 2) ? r.col + width : r.col;
        cols.push_back(Column{col, r.top, r.bottom});
      }
      // In column order already (members keep idx's order), but where the seam was unwrapped.
      if (unwrap) {
        std::sort(cols.begin(), cols.end(), [](const Column& p, const Column& q) { return p.col < q.col; });
      }
      size_t n = 0;
      for (size_t i = 0; i < cols.size(); ++i) {
        if (n > 0 && cols[n - 1].col == cols[i].col) {
          cols[n - 1].top = std::min(cols[n - 1].top, cols[i].top);
          cols[n - 1].bottom = std::max(cols[n - 1].bottom, cols[i].bottom);
        } else {
          cols[n++] = cols[i];
        }
      }
      cols.resize(n);
      double area = 0, sx = 0, sy = 0;
      for (size_t i = 0; i + 1 < cols.size(); ++i) {
        if (cols[i + 1].col != cols[i].col + 1) continue;
        const double strip =
            0.5 * ((cols[i].bottom - cols[i].top) + (cols[i + 1].bottom - cols[i + 1].top));
        area += strip;
        sx += strip * (cols[i].col + 0.5);
        sy += strip * 0.25 * (cols[i].top + cols[i].bottom + cols[i + 1].top + cols[i + 1].bottom);
      }
      double x, y;
      if (area > 0) {
        x = sx / area;
        y = sy / area;
      } else {
        x = y = 0;
        for (const Column& q : cols) {
          x += q.col;
          y += 0.5 * (q.top + q.bottom);
        }
        x /= static_cast<double>(cols.size());
        y /= static_cast<double>(cols.size());
      }
      if (area < vision_.min_blob_area) continue;
      if (x >= width - 0.5) x -= width;
      found.push_back(Found{static_cast<int>(k), x, y, area});
    }
  }

  // At most FORAGER_MAX_BLOBS: the largest of every colour first, then the next largest, ...
  std::stable_sort(found.begin(), found.end(),
                   [](const Found& a, const Found& b) { return a.area > b.area; });
  std::vector<int>& rank = rank_;
  rank.assign(vision_.colours.size(), 0);
  std::vector<std::pair<int, int>>& order = order_;  // (rank within its colour, index in found)
  order.clear();
  for (size_t i = 0; i < found.size(); ++i) order.push_back({rank[found[i].colour]++, static_cast<int>(i)});
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [r, i] : order) {
    if (out.num_blobs >= FORAGER_MAX_BLOBS) break;
    forager_blob& b = out.blobs[out.num_blobs++];
    std::snprintf(b.colour, sizeof(b.colour), "%s", vision_.colours[found[i].colour].name.c_str());
    b.x = found[i].x;
    b.y = found[i].y;
    b.area = found[i].area;
    b.tag_id = -1;
  }
}

}  // namespace forager
