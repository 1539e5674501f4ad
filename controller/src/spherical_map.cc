#include "forager/spherical_map.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <sstream>

namespace forager {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
// Largest accepted image or face side, pixels: keeps tile coordinates and offsets in 32 bits.
constexpr int kMaxSide = 8192;

double Clamp(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

}  // namespace

const char* CubeFaceName(CubeFace face) {
  switch (face) {
    case CubeFace::kFront:
      return "front";
    case CubeFace::kLeft:
      return "left";
    case CubeFace::kBack:
      return "back";
    case CubeFace::kRight:
      return "right";
    case CubeFace::kUp:
      return "up";
    case CubeFace::kDown:
      return "down";
  }
  return "unknown";
}

FaceFrame CubeFaceFrame(CubeFace face) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  FaceFrame f;
  switch (face) {
    case CubeFace::kFront:
      f.forward = x, f.up = z;
      break;
    case CubeFace::kLeft:
      f.forward = y, f.up = z;
      break;
    case CubeFace::kBack:
      f.forward = -x, f.up = z;
      break;
    case CubeFace::kRight:
      f.forward = -y, f.up = z;
      break;
    case CubeFace::kUp:
      f.forward = z, f.up = -x;
      break;
    case CubeFace::kDown:
      f.forward = -z, f.up = x;
      break;
  }
  f.right = f.forward.cross(f.up);
  return f;
}

FacePoint DirectionToFace(const Eigen::Vector3d& dir) {
  // The face whose axis is closest to the direction: the largest component, by sign.
  const Eigen::Vector3d a = dir.cwiseAbs();
  CubeFace face;
  if (a.x() >= a.y() && a.x() >= a.z()) {
    face = dir.x() >= 0 ? CubeFace::kFront : CubeFace::kBack;
  } else if (a.y() >= a.z()) {
    face = dir.y() >= 0 ? CubeFace::kLeft : CubeFace::kRight;
  } else {
    face = dir.z() >= 0 ? CubeFace::kUp : CubeFace::kDown;
  }
  const FaceFrame f = CubeFaceFrame(face);
  const double depth = dir.dot(f.forward);
  FacePoint p;
  p.face = face;
  p.x = Clamp(dir.dot(f.right) / depth, -1.0, 1.0);
  p.y = Clamp(dir.dot(f.up) / depth, -1.0, 1.0);
  return p;
}

Eigen::Vector3d FaceToDirection(CubeFace face, double x, double y) {
  const FaceFrame f = CubeFaceFrame(face);
  return (f.forward + x * f.right + y * f.up).normalized();
}

std::string ValidateSphericalMapConfig(const SphericalMapConfig& c) {
  std::ostringstream msg;
  const bool doughnut = c.projection == Projection::kDoughnut;
  if (c.width <= 0 || c.width > kMaxSide) {
    msg << "camera width must be in 1.." << kMaxSide << " pixels, got " << c.width;
  } else if (c.height <= 0 || c.height > kMaxSide) {
    msg << "camera height must be in 1.." << kMaxSide << " pixels, got " << c.height;
  } else if (doughnut) {
    if (!std::isfinite(c.doughnut.cx) || !std::isfinite(c.doughnut.cy)) {
      msg << "camera doughnut centre must be finite, got (" << c.doughnut.cx << ", "
          << c.doughnut.cy << ")";
    } else if (!(c.doughnut.inner_radius >= 0 && c.doughnut.outer_radius > c.doughnut.inner_radius &&
                 c.doughnut.outer_radius <= kMaxSide)) {
      msg << "camera doughnut radii must satisfy 0 <= inner < outer <= " << kMaxSide
          << " pixels, got inner " << c.doughnut.inner_radius << ", outer " << c.doughnut.outer_radius;
    } else if (!(c.doughnut.elev_inner_deg > -90 && c.doughnut.elev_outer_deg < 90 &&
                 c.doughnut.elev_inner_deg < c.doughnut.elev_outer_deg)) {
      msg << "camera doughnut elevations must satisfy -90 < elev_inner < elev_outer < 90 "
             "degrees (farther out = higher, so image distance grows with range), got inner "
          << c.doughnut.elev_inner_deg << ", outer " << c.doughnut.elev_outer_deg;
    } else if (c.face_size <= 0 || c.face_size > kMaxSide) {
      msg << "camera face_size must be in 1.." << kMaxSide << " pixels, got " << c.face_size;
    }
  } else if (!(c.hfov_deg > 0 && c.hfov_deg <= 360)) {
    msg << "camera hfov must be in (0, 360] degrees, got " << c.hfov_deg;
  } else if (!(c.vfov_deg > 0 && c.vfov_deg < 180)) {
    msg << "camera vfov must be in (0, 180) degrees, got " << c.vfov_deg;
  } else if (c.face_size <= 0 || c.face_size > kMaxSide) {
    msg << "camera face_size must be in 1.." << kMaxSide << " pixels, got " << c.face_size;
  }
  return msg.str();
}

Geometry CameraGeometry(const SphericalMapConfig& c, ProfileKind kind) {
  Geometry g;
  g.kind = kind;
  g.width = c.width;
  g.height = c.height;
  if (c.projection == Projection::kDoughnut) {
    g.projection = Projection::kDoughnut;
    g.cx = c.doughnut.cx;
    g.cy = c.doughnut.cy;
    g.inner_radius = c.doughnut.inner_radius;
    g.outer_radius = c.doughnut.outer_radius;
    g.mirrored = c.doughnut.mirrored;
  } else {
    g.projection = Projection::kEquirectangular;
    g.hfov = c.hfov_deg * kDegToRad;
  }
  return g;
}

namespace {

// Doughnut: radius of an output point from the centre, and its offset (controller pixels:
// the centre of output pixel (c, r) is (c, r), continuous (col, row) is (col - 0.5, row - 0.5)).
void DoughnutOffset(const SphericalMapConfig& c, double col, double row, double* dx,
                    double* dy) {
  *dx = (col - 0.5) - c.doughnut.cx;
  *dy = (row - 0.5) - c.doughnut.cy;
}

}  // namespace

bool OutputPixelInView(const SphericalMapConfig& c, double col, double row) {
  if (c.projection != Projection::kDoughnut) return true;
  double dx, dy;
  DoughnutOffset(c, col, row, &dx, &dy);
  const double r = std::hypot(dx, dy);
  return r >= c.doughnut.inner_radius && r <= c.doughnut.outer_radius;
}

void OutputPixelAngles(const SphericalMapConfig& c, double col, double row, double* azimuth,
                       double* elevation) {
  if (c.projection == Projection::kDoughnut) {
    // The same polar angle as forager::Geometry::BearingDistance: image y runs downwards, so
    // the robot's left (positive azimuth) is towards the top (-dy) unless mirrored.
    double dx, dy;
    DoughnutOffset(c, col, row, &dx, &dy);
    const double r = std::hypot(dx, dy);
    *azimuth = (dx == 0 && dy == 0) ? 0.0 : std::atan2(c.doughnut.mirrored ? dy : -dy, dx);
    const double t = (r - c.doughnut.inner_radius) / (c.doughnut.outer_radius - c.doughnut.inner_radius);
    *elevation = (c.doughnut.elev_inner_deg + t * (c.doughnut.elev_outer_deg - c.doughnut.elev_inner_deg)) * kDegToRad;
    return;
  }
  // Mirrored: column grows with azimuth (the robot's right, negative azimuth, on the left).
  const double u = col / c.width - 0.5;
  *azimuth = (c.mirror ? 1.0 : -1.0) * u * c.hfov_deg * kDegToRad;
  *elevation = (0.5 - row / c.height) * c.vfov_deg * kDegToRad;
}

Eigen::Vector3d OutputPixelDirection(const SphericalMapConfig& c, double col, double row) {
  double az, el;
  OutputPixelAngles(c, col, row, &az, &el);
  return Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                         std::sin(el));
}

bool DirectionToOutputPixel(const SphericalMapConfig& c, const Eigen::Vector3d& dir,
                            double* col, double* row) {
  const double az = std::atan2(dir.y(), dir.x());
  const double el = std::atan2(dir.z(), std::hypot(dir.x(), dir.y()));
  if (c.projection == Projection::kDoughnut) {
    const double el_deg = el / kDegToRad;
    // (A hair of slack so that the range's own ends, through trigonometry, stay in view.)
    if (el_deg < c.doughnut.elev_inner_deg - 1e-9 || el_deg > c.doughnut.elev_outer_deg + 1e-9) return false;
    const double t = (el_deg - c.doughnut.elev_inner_deg) / (c.doughnut.elev_outer_deg - c.doughnut.elev_inner_deg);
    const double r = c.doughnut.inner_radius + t * (c.doughnut.outer_radius - c.doughnut.inner_radius);
    const double dy = -r * std::sin(az);
    *col = c.doughnut.cx + r * std::cos(az) + 0.5;
    *row = c.doughnut.cy + (c.doughnut.mirrored ? -dy : dy) + 0.5;
    return true;
  }
  double u = (c.mirror ? 1.0 : -1.0) * az / (c.hfov_deg * kDegToRad);
  const double v = 0.5 - el / (c.vfov_deg * kDegToRad);
  // A full circle wraps: azimuth 180 degrees is the image's first column as much as its last.
  if (c.hfov_deg >= 360 && u >= 0.5) u -= 1.0;
  if (u < -0.5 || u > 0.5 || v < 0 || v > 1) return false;
  *col = (u + 0.5) * c.width;
  *row = v * c.height;
  return true;
}

std::optional<SphericalMap> SphericalMap::Create(const SphericalMapConfig& config,
                                                 std::string* error) {
  const std::string problem = ValidateSphericalMapConfig(config);
  if (!problem.empty()) {
    if (error) *error = problem;
    return std::nullopt;
  }
  SphericalMap map;
  map.config_ = config;
  const int n = config.face_size;
  const bool bilinear = config.interpolation == Interpolation::kBilinear;
  const size_t count = static_cast<size_t>(config.width) * config.height;

  // Pass 1: for every output pixel, its face and the full-face pixel(s) it samples.
  struct Raw {
    uint8_t face;
    int32_t ix, iy;
    uint8_t dx, dy;
    uint16_t wx, wy;
  };
  std::vector<Raw> raw(count);
  int min_x[kNumCubeFaces], min_y[kNumCubeFaces], max_x[kNumCubeFaces], max_y[kNumCubeFaces];
  std::fill(min_x, min_x + kNumCubeFaces, INT_MAX);
  std::fill(min_y, min_y + kNumCubeFaces, INT_MAX);
  std::fill(max_x, max_x + kNumCubeFaces, INT_MIN);
  std::fill(max_y, max_y + kNumCubeFaces, INT_MIN);
  std::vector<bool> in_view(count, true);
  for (int row = 0; row < config.height; ++row) {
    for (int col = 0; col < config.width; ++col) {
      if (!OutputPixelInView(config, col + 0.5, row + 0.5)) {
        // Black: it samples nothing, so it neither requires a face nor widens a window.
        in_view[static_cast<size_t>(row) * config.width + col] = false;
        map.black_.push_back(static_cast<uint32_t>(static_cast<size_t>(row) * config.width + col));
        continue;
      }
      const FacePoint p = DirectionToFace(OutputPixelDirection(config, col + 0.5, row + 0.5));
      // Continuous face pixel coordinates, (0, 0) at the face's top-left corner.
      const double px = (p.x + 1.0) * 0.5 * n;
      const double py = (1.0 - p.y) * 0.5 * n;
      Raw r{static_cast<uint8_t>(p.face), 0, 0, 0, 0, 0, 0};
      if (!bilinear) {
        r.ix = std::clamp(static_cast<int>(std::floor(px)), 0, n - 1);
        r.iy = std::clamp(static_cast<int>(std::floor(py)), 0, n - 1);
      } else {
        // Neighbours around the pixel centres; at the face's edge the weight goes to the edge.
        const double fx = px - 0.5, fy = py - 0.5;
        int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
        double wx = fx - ix, wy = fy - iy;
        if (ix < 0) ix = 0, wx = 0;
        if (iy < 0) iy = 0, wy = 0;
        if (ix >= n - 1) ix = n - 1, wx = 0;
        if (iy >= n - 1) iy = n - 1, wy = 0;
        r.ix = ix, r.iy = iy;
        r.wx = static_cast<uint16_t>(std::lround(wx * 256));
        r.wy = static_cast<uint16_t>(std::lround(wy * 256));
        r.dx = (r.wx > 0 && ix + 1 < n) ? 1 : 0;
        r.dy = (r.wy > 0 && iy + 1 < n) ? 1 : 0;
        if (!r.dx) r.wx = 0;
        if (!r.dy) r.wy = 0;
      }
      const int f = r.face;
      min_x[f] = std::min(min_x[f], r.ix);
      min_y[f] = std::min(min_y[f], r.iy);
      max_x[f] = std::max(max_x[f], r.ix + r.dx);
      max_y[f] = std::max(max_y[f], r.iy + r.dy);
      raw[static_cast<size_t>(row) * config.width + col] = r;
    }
  }

  // Pass 2: one window per sampled face, side by side in the tile, in CubeFace order.
  int tile_x[kNumCubeFaces] = {}, tile_y[kNumCubeFaces] = {};
  for (int f = 0; f < kNumCubeFaces; ++f) {
    map.required_[f] = max_x[f] >= min_x[f];
    if (!map.required_[f]) continue;
    if (!config.crop) min_x[f] = min_y[f] = 0, max_x[f] = max_y[f] = n - 1;
    FaceWindow w;
    w.face = static_cast<CubeFace>(f);
    w.x0 = min_x[f];
    w.y0 = min_y[f];
    w.width = max_x[f] - min_x[f] + 1;
    w.height = max_y[f] - min_y[f] + 1;
    w.tile_x = map.tile_width_;
    w.tile_y = 0;
    w.left = -1.0 + 2.0 * w.x0 / n;
    w.right = -1.0 + 2.0 * (w.x0 + w.width) / n;
    w.top = 1.0 - 2.0 * w.y0 / n;
    w.bottom = 1.0 - 2.0 * (w.y0 + w.height) / n;
    map.tile_width_ += w.width;
    map.tile_height_ = std::max(map.tile_height_, w.height);
    map.faces_.push_back(w);
  }
  if (config.stack_faces) {
    int slot_w = 0, slot_h = 0;
    for (const FaceWindow& w : map.faces_) {
      slot_w = std::max(slot_w, w.width);
      slot_h = std::max(slot_h, w.height);
    }
    for (size_t j = 0; j < map.faces_.size(); ++j) {
      FaceWindow& w = map.faces_[j];
      w.tile_x = 0;
      w.tile_y = static_cast<int>(j) * slot_h + (slot_h - w.height);
    }
    map.tile_width_ = slot_w;
    map.tile_height_ = static_cast<int>(map.faces_.size()) * slot_h;
  }
  for (const FaceWindow& w : map.faces_) {
    const int f = static_cast<int>(w.face);
    tile_x[f] = w.tile_x - w.x0;
    tile_y[f] = w.tile_y - w.y0;
  }

  if (map.faces_.empty()) {
    if (error) *error = "camera doughnut annulus lies wholly outside the image";
    return std::nullopt;
  }

  // Pass 3: face pixels to tile pixels.
  map.samples_.resize(count);
  for (size_t i = 0; i < count; ++i) {
    const Raw& r = raw[i];
    if (!in_view[i]) {
      // Any valid tile pixel (Remap overwrites it with black): the first window's corner.
      map.samples_[i] = Sample{-1, -1, 0, 0, 0, 0};
      continue;
    }
    map.samples_[i] = Sample{r.ix + tile_x[r.face], r.iy + tile_y[r.face], r.dx, r.dy, r.wx, r.wy};
  }
  map.stride_px_ = map.tile_width_;
  map.bottom_up_ = false;
  map.BuildOffsets();
  return map;
}

void SphericalMap::SetAtlasStride(int stride_px, bool rows_bottom_up, TilePixels format) {
  stride_px_ = std::max(stride_px, tile_width_);
  bottom_up_ = rows_bottom_up;
  format_ = format;
  BuildOffsets();
}

void SphericalMap::BuildOffsets() {
  const bool bilinear = config_.interpolation == Interpolation::kBilinear;
  const int64_t bpp = format_ == TilePixels::kRGB8 ? 3 : 4;
  const int64_t row_step = (bottom_up_ ? -bpp : bpp) * static_cast<int64_t>(stride_px_);
  offsets_.assign(samples_.size() * (bilinear ? 4 : 1), 0);
  for (size_t i = 0; i < samples_.size(); ++i) {
    const Sample& s = samples_[i];
    const auto offset = [&](int x, int y) {
      // Out-of-view pixels read the tile's first pixel (always valid) and are blacked out.
      if (x < 0 || y < 0) return int32_t{0};
      return static_cast<int32_t>(bpp * static_cast<int64_t>(x) + row_step * y);
    };
    if (!bilinear) {
      offsets_[i] = offset(s.x, s.y);
    } else {
      offsets_[4 * i + 0] = offset(s.x, s.y);
      offsets_[4 * i + 1] = offset(s.x + s.dx, s.y);
      offsets_[4 * i + 2] = offset(s.x, s.y + s.dy);
      offsets_[4 * i + 3] = offset(s.x + s.dx, s.y + s.dy);
    }
  }
  max_offset_ = offsets_.empty() ? 0 : *std::max_element(offsets_.begin(), offsets_.end());
}

void SphericalMap::Remap(const uint8_t* tile_origin, uint8_t* out) const {
  const size_t count = samples_.size();
  const size_t wide = count > 0 ? count - 1 : 0;  // the last output pixel has no slack byte
  const bool bgra = format_ == TilePixels::kBGRA8;
  if (config_.interpolation == Interpolation::kNearest) {
    const int32_t* off = offsets_.data();
    if (bgra) {
      for (size_t i = 0; i < wide; ++i) {
        uint32_t px;
        std::memcpy(&px, tile_origin + off[i], 4);
        // Little-endian B G R A in, R G B (and a byte the next pixel overwrites) out: a byte
        // swap and a shift (half the cost of masking the three bytes into place).
        const uint32_t rgb = __builtin_bswap32(px) >> 8;
        std::memcpy(out + 3 * i, &rgb, 4);
      }
      for (size_t i = wide; i < count; ++i) {
        const uint8_t* src = tile_origin + off[i];
        uint8_t* dst = out + 3 * i;
        dst[0] = src[2];
        dst[1] = src[1];
        dst[2] = src[0];
      }
    } else if (format_ == TilePixels::kRGBA8) {
      // R G B A in, R G B (and a byte the next pixel overwrites) out.
      for (size_t i = 0; i < wide; ++i) std::memcpy(out + 3 * i, tile_origin + off[i], 4);
      for (size_t i = wide; i < count; ++i) std::memcpy(out + 3 * i, tile_origin + off[i], 3);
    } else {
      const int32_t last = max_offset_;
      for (size_t i = 0; i < wide; ++i) {
        const uint8_t* src = tile_origin + off[i];
        uint8_t* dst = out + 3 * i;
        if (off[i] != last) {
          uint32_t px;
          std::memcpy(&px, src, 4);
          std::memcpy(dst, &px, 4);
        } else {
          dst[0] = src[0];
          dst[1] = src[1];
          dst[2] = src[2];
        }
      }
      for (size_t i = wide; i < count; ++i) {
        const uint8_t* src = tile_origin + off[i];
        uint8_t* dst = out + 3 * i;
        dst[0] = src[0];
        dst[1] = src[1];
        dst[2] = src[2];
      }
    }
    for (uint32_t i : black_) std::memset(out + 3 * static_cast<size_t>(i), 0, 3);
    return;
  }
  for (size_t i = 0; i < count; ++i) {
    const Sample& s = samples_[i];
    const int32_t* off = offsets_.data() + 4 * i;
    const uint32_t wx = s.wx, wy = s.wy;
    const uint32_t w00 = (256 - wx) * (256 - wy), w10 = wx * (256 - wy), w01 = (256 - wx) * wy,
                   w11 = wx * wy;
    const uint8_t *a = tile_origin + off[0], *b = tile_origin + off[1], *c = tile_origin + off[2],
                  *d = tile_origin + off[3];
    uint8_t* dst = out + 3 * i;
    for (int k = 0; k < 3; ++k) {
      const int j = bgra ? 2 - k : k;
      dst[k] = static_cast<uint8_t>((a[j] * w00 + b[j] * w10 + c[j] * w01 + d[j] * w11 + 32768) >>
                                    16);
    }
  }
  for (uint32_t i : black_) std::memset(out + 3 * static_cast<size_t>(i), 0, 3);
}

void SphericalMap::SourcePixel(int col, int row, int* tile_x, int* tile_y) const {
  const Sample& s = samples_[static_cast<size_t>(row) * config_.width + col];
  if (s.x < 0) {
    *tile_x = *tile_y = -1;
    return;
  }
  *tile_x = s.x + (s.wx >= 128 ? s.dx : 0);
  *tile_y = s.y + (s.wy >= 128 ? s.dy : 0);
}

}  // namespace forager
