#include "forager/profile.h"

#include <cmath>

namespace forager {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Maps an angle in [-pi, pi] into (-pi, pi] (atan2 gives -pi for -0.0 on the left).
double HalfOpen(double a) { return a <= -kPi ? a + 2 * kPi : a; }

}  // namespace

const char* ProfileName(ProfileKind kind) {
  return kind == ProfileKind::kBupimo ? "bupimo" : "simbot";
}

bool ParseProfileName(const std::string& name, ProfileKind* kind) {
  if (name == "simbot") {
    *kind = ProfileKind::kSimbot;
    return true;
  }
  if (name == "bupimo") {
    *kind = ProfileKind::kBupimo;
    return true;
  }
  return false;
}

const char* ProjectionName(Projection projection) {
  return projection == Projection::kDoughnut ? "doughnut" : "equirectangular";
}

bool Geometry::WrapsColumns() const {
  return projection == Projection::kEquirectangular && hfov >= 2 * kPi - 1e-9;
}

void Geometry::BearingDistance(double x, double y, double* bearing, double* distance) const {
  if (projection == Projection::kEquirectangular) {
    // Mirrored equirectangular image: the right half is the robot's left.
    const double centre_x = 0.5 * (width - 1);
    *bearing = HalfOpen((x - centre_x) / width * hfov);
    *distance = (height - 0.5 - y) / height;
    return;
  }
  // Doughnut: polar coordinates about the centre, x axis forwards, image y axis downwards.
  const double dx = x - cx;
  const double dy = y - cy;
  *distance = std::hypot(dx, dy) / outer_radius;
  *bearing = (dx == 0 && dy == 0) ? 0.0 : HalfOpen(std::atan2(mirrored ? dy : -dy, dx));
}

bool Geometry::Usable(double x, double y) const {
  if (projection == Projection::kEquirectangular) return true;
  const double r = std::hypot(x - cx, y - cy);
  return r >= inner_radius && r <= outer_radius;
}

Geometry Geometry::Scaled(int new_width, int new_height) const {
  Geometry g = *this;
  if (new_width == width && new_height == height) return g;
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  g.width = new_width;
  g.height = new_height;
  // Centre coordinates scale about the pixel grid's origin corner (-0.5, -0.5).
  g.cx = (cx + 0.5) * sx - 0.5;
  g.cy = (cy + 0.5) * sy - 0.5;
  // Radii follow the horizontal scale (square pixels assumed).
  g.inner_radius = inner_radius * sx;
  g.outer_radius = outer_radius * sx;
  return g;
}

Geometry Geometry::Default(ProfileKind kind) {
  Geometry g;
  g.kind = kind;
  if (kind == ProfileKind::kBupimo) {
    g.projection = Projection::kDoughnut;
    g.width = 1024;
    g.height = 768;
    g.cx = 511.5;
    g.cy = 383.5;
    g.inner_radius = 100;
    g.outer_radius = 370;
  }
  return g;
}

}  // namespace forager
