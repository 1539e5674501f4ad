// Image profiles: the geometry that turns an image position into the distance and bearing that
// behaviours see (thesis 4.7). Behaviours never see a profile; only the vision stage does.
//
// Pixel coordinates are OpenCV's: column x grows to the right, row y grows downwards, and the
// centre of pixel (i, j) is at (x, y) = (i, j); the image spans [-0.5, width - 0.5] in x.
//
// Two projections exist:
//  - equirectangular: the simulated spherical camera's image (thesis 4.1, 360 x 60 degrees,
//    512 x 256 for the SimBot). It is MIRRORED left-right like V-REP's sensor: an object on the
//    robot's right appears in the image's left half. The robot's forward heading is the image's
//    vertical centre line. Bearing = (x - cx) / width * hfov with cx = (width - 1) / 2, so the
//    image's right half (x > cx) is the robot's left (positive bearing). Distance =
//    (height - 0.5 - y) / height: 0 at the bottom edge (closest ground), 1 at the top edge.
//    Matches forager::SphericalMap (spherical_map.h), whose pixel centres sit at +0.5.
//  - doughnut: the Bupimo's Bubblescope image. Distance = Euclidean pixel distance from the
//    doughnut's centre (cx, cy) / outer_radius; bearing = angle of the detection from the
//    image's +x axis, which points forwards. Unless `mirrored`, positive bearing (robot's left)
//    is towards the image's top (counter-clockwise as the picture is displayed).
// The "simbot" profile defaults to equirectangular, "bupimo" to doughnut; a simulated Bupimo
// whose simulator renders a spherical image sets projection "equirectangular".
#ifndef FORAGER_PROFILE_H_
#define FORAGER_PROFILE_H_

#include <string>

namespace forager {

enum class ProfileKind { kSimbot, kBupimo };
enum class Projection { kEquirectangular, kDoughnut };

// "simbot" or "bupimo".
const char* ProfileName(ProfileKind kind);
// Parses a profile name; returns false (and leaves *kind alone) for anything else.
bool ParseProfileName(const std::string& name, ProfileKind* kind);
// "equirectangular" or "doughnut".
const char* ProjectionName(Projection projection);

// The image geometry of one profile. A plain value; all lengths in pixels of an image of
// width x height. Images of another size are handled by Scaled().
struct Geometry {
  ProfileKind kind = ProfileKind::kSimbot;  // which profile's defaults these are
  Projection projection = Projection::kEquirectangular;
  int width = 512;   // pixels, the image size the other numbers refer to
  int height = 256;  // pixels
  // equirectangular: horizontal field of view covered by `width` columns, radians (360 deg).
  double hfov = 6.283185307179586;
  // doughnut: centre and radii, pixels (from calibration).
  double cx = 511.5;
  double cy = 383.5;
  double inner_radius = 100;  // detections closer to the centre are the robot itself
  double outer_radius = 370;  // detections farther out are outside the mirror
  bool mirrored = false;      // doughnut only: true when the doughnut is seen mirrored

  // Distance (profile units, >= 0) and bearing (radians, (-pi, pi], positive = robot's left)
  // of image point (x, y) in pixels. Pure; no allocation.
  void BearingDistance(double x, double y, double* bearing, double* distance) const;

  // True where (x, y) lies in the usable part of the image (doughnut: inside the annulus
  // inner_radius..outer_radius; equirectangular: everywhere).
  bool Usable(double x, double y) const;

  // True for an equirectangular image covering the full circle: its first and last columns
  // are neighbours, and a blob on that seam is one blob.
  bool WrapsColumns() const;

  // The same geometry for an image of new_width x new_height pixels (the doughnut calibration
  // scales with the image; equirectangular only changes its size).
  Geometry Scaled(int new_width, int new_height) const;

  // Built-in defaults: simbot equirectangular 512x256, 360 degrees; bupimo doughnut 1024x768
  // (the thesis' capture size) centred, radii 100 and 370 pixels.
  static Geometry Default(ProfileKind kind);
};

}  // namespace forager

#endif  // FORAGER_PROFILE_H_
