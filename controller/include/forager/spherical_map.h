// Cube-to-sphere resampling: the geometry of a 360-degree camera made of cube faces, and a
// precomputed lookup table that turns a tile of rendered cube faces into one equirectangular
// (spherical) image, as V-REP's spherical vision sensor did (thesis 4.1).
//
// Pure functions and value types only: no MuJoCo, no OpenGL. The simulator's renderer
// (plugin/) renders the faces that a map needs into the windows it asks for; anything else
// that has cube faces (tests, a future doughnut image for the Bupimo) can reuse it.
//
// Frames. The camera frame has x forwards, y to the left, z up (the `<robot>_eye` site's
// frame). A direction is any non-zero vector in that frame. Azimuth is measured from +x
// towards +y (counter-clockwise seen from above, positive to the robot's left), elevation from
// the xy plane towards +z; both in degrees in the configuration, radians elsewhere.
//
// Face images. Every face is a 90-degree pinhole camera with square pixels looking along its
// `forward` axis; on its image plane at unit distance, x grows to the image's right and y
// upwards, both in [-1, 1] ("tan units"). Face pixels count from the top-left corner: column
// c covers x in [-1 + 2c/N, -1 + 2(c+1)/N], row r covers y in [1 - 2(r+1)/N, 1 - 2r/N], with N
// the face size in pixels.
//
// Output image. RGB8, tightly packed (width * 3 bytes a row), row 0 at the top. Two
// projections (SphericalMapConfig::projection):
//  - equirectangular (the SimBot's, thesis 4.1): row 0 is the highest elevation, the centre
//    column looks forwards; mirrored (the default, like V-REP's sensor): objects on the robot's
//    right appear on the image's left.
//  - doughnut (the Bupimo's Bubblescope, thesis 4.7 and Figure 4.16): an annulus about the
//    centre (cx, cy). A pixel at radius r from the centre, inner_radius <= r <= outer_radius,
//    looks at elevation elev_inner + (r - inner_radius) / (outer_radius - inner_radius) *
//    (elev_outer - elev_inner), linear in r, elev_outer > elev_inner: farther ground points
//    lie farther out, so forager::Geometry's distance r / outer_radius grows with range. The
//    angle about the centre is the azimuth: forwards along the image's +x axis, the robot's
//    left (positive azimuth) towards the image's top unless `doughnut.mirrored`. Pixels
//    outside the annulus are black. cx, cy and the radii are in the controller's pixel
//    convention (forager/profile.h: the centre of pixel (i, j) is at (i, j)), so they are the
//    numbers of a doughnut forager::Geometry (CameraGeometry()).
#ifndef FORAGER_SPHERICAL_MAP_H_
#define FORAGER_SPHERICAL_MAP_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "forager/profile.h"

namespace forager {

// The six cube faces, named by where they look in the camera frame.
enum class CubeFace : int {
  kFront = 0,  // +x
  kLeft = 1,   // +y
  kBack = 2,   // -x
  kRight = 3,  // -y
  kUp = 4,     // +z
  kDown = 5,   // -z
};
inline constexpr int kNumCubeFaces = 6;

// "front", "left", ...: for messages and file names.
const char* CubeFaceName(CubeFace face);

// A face camera's orthonormal frame in the camera frame: it looks along `forward`, `right` is
// the face image's +x, `up` its +y (right = forward x up). The four side faces have up = +z;
// the up face has its image top towards -x (behind), the down face towards +x (ahead).
struct FaceFrame {
  Eigen::Vector3d forward;
  Eigen::Vector3d right;
  Eigen::Vector3d up;
};
FaceFrame CubeFaceFrame(CubeFace face);

// Where a direction meets the cube: the face it passes through (the one whose forward axis is
// closest to it) and the point on that face's image plane, in tan units (each in [-1, 1]).
struct FacePoint {
  CubeFace face = CubeFace::kFront;
  double x = 0;
  double y = 0;
};
// `dir` need not be unit length but must not be zero.
FacePoint DirectionToFace(const Eigen::Vector3d& dir);

// Unit direction, camera frame, through (x, y) in tan units on `face`.
Eigen::Vector3d FaceToDirection(CubeFace face, double x, double y);

// How an output pixel takes its colour from the face pixels.
enum class Interpolation {
  kNearest,   // the face pixel containing the ray (crisp colours; the default)
  kBilinear,  // the four nearest face pixels (smoother; mixes colours at edges)
};

// One spherical camera configuration. Matches the scene's `forager_camera` custom field
// (width height hfov vfov face_size) and, for the doughnut, `forager_camera_doughnut`
// (cx cy inner_radius outer_radius elev_inner elev_outer), see docs/CONVENTIONS.md.
// The Bubblescope's doughnut image: where the annulus lies and which elevations its radii
// see. Pixels, controller convention (pixel (i, j)'s centre at (i, j)); degrees, in (-90, 90),
// elev_inner_deg < elev_outer_deg. One value type for the scene's `forager_camera_doughnut`,
// the renderer's camera and the map.
struct DoughnutGeometry {
  double cx = 511.5;
  double cy = 383.5;
  double inner_radius = 100;
  double outer_radius = 370;
  double elev_inner_deg = -50;
  double elev_outer_deg = 10;
  bool mirrored = false;  // true: the robot's left towards the image's bottom
};

struct SphericalMapConfig {
  Projection projection = Projection::kEquirectangular;
  int width = 512;         // output image width, pixels (> 0)
  int height = 256;        // output image height, pixels (> 0)
  double hfov_deg = 360;   // equirectangular: horizontal field of view, degrees, in (0, 360]
  double vfov_deg = 60;    // equirectangular: vertical field of view, degrees, in (0, 180)
  int face_size = 128;     // full cube-face width and height, pixels (> 0), for 90 degrees
  bool mirror = true;      // equirectangular: true puts the robot's right on the image's left
  DoughnutGeometry doughnut;  // doughnut only (see the top of this file)
  Interpolation interpolation = Interpolation::kNearest;
  // true: each face's window is cropped to the rows and columns the output samples; false: a
  // required face is rendered whole (face_size x face_size), e.g. for a baseline.
  bool crop = true;
  // Tile layout: false puts the windows side by side, top-aligned (one row of faces); true
  // stacks them, in CubeFace order from the top, each bottom-aligned in a slot as large as the
  // largest window, which is the memory layout of a renderer that draws every face into its
  // own layer of a texture array and reads the array back at once.
  bool stack_faces = false;
};

// Empty when `config` is usable; otherwise a message naming the bad field and its value.
std::string ValidateSphericalMapConfig(const SphericalMapConfig& config);

// The controller's image geometry (forager/profile.h) of this camera's image: doughnut
// (centre, radii, mirrored) or equirectangular (size, hfov; mirrored as V-REP). A simulated
// Bupimo's controller gets this, so that its bearings and distances are the camera's own.
Geometry CameraGeometry(const SphericalMapConfig& config, ProfileKind kind);

// True where output pixel coordinates (col, row) (continuous, centres at +0.5) see the world:
// everywhere for equirectangular, inside the annulus for the doughnut.
bool OutputPixelInView(const SphericalMapConfig& config, double col, double row);

// Direction (unit, camera frame) of the ray through output pixel coordinates (col, row);
// pixel centres sit at integer + 0.5 (so the centre of pixel (c, r) is (c + 0.5, r + 0.5)).
// Doughnut: pixels outside the annulus get the direction of the linear mapping extended.
Eigen::Vector3d OutputPixelDirection(const SphericalMapConfig& config, double col, double row);

// Azimuth and elevation in radians of output pixel coordinates (col, row), as above.
void OutputPixelAngles(const SphericalMapConfig& config, double col, double row,
                       double* azimuth, double* elevation);

// Output pixel coordinates (continuous, pixel centres at +0.5) at which a direction appears.
// Returns false when the direction lies outside the field of view (doughnut: elevation outside
// elev_inner..elev_outer).
bool DirectionToOutputPixel(const SphericalMapConfig& config, const Eigen::Vector3d& dir,
                            double* col, double* row);

// The part of one face that a map samples, and where it sits in a robot's tile.
struct FaceWindow {
  CubeFace face = CubeFace::kFront;
  // The window in full-face pixels (row 0 at the face's top).
  int x0 = 0;
  int y0 = 0;
  int width = 0;
  int height = 0;
  // Its top-left corner in the tile, pixels (row 0 at the tile's top).
  int tile_x = 0;
  int tile_y = 0;
  // The window's edges on the face's image plane at unit distance, tan units: what a renderer
  // sets as its frustum (times the near distance). left < right, bottom < top.
  double left = 0;
  double right = 0;
  double bottom = 0;
  double top = 0;
};

// A precomputed cube-to-sphere map for one configuration. Built once (O(width * height)),
// then Remap() is a table lookup per output pixel. Copyable value type; thread-compatible
// (const methods may run concurrently).
//
// The renderer draws each window of faces() into one tile of tile_width() x tile_height()
// pixels, at (tile_x, tile_y), the window's top row at the tile's top; many robots' tiles may
// sit in one larger atlas (see SetAtlasStride()).
// How the renderer's tile stores a pixel: RGB8 (3 bytes), BGRA8 (4 bytes, blue first, as
// OpenGL reads a renderbuffer back without converting on Mesa's llvmpipe) or RGBA8 (4 bytes,
// llvmpipe's layout of an RGBA8 texture).
enum class TilePixels { kRGB8, kBGRA8, kRGBA8 };

class SphericalMap {
 public:
  // Builds the map; std::nullopt with *error (if non-null) naming the bad field otherwise.
  static std::optional<SphericalMap> Create(const SphericalMapConfig& config,
                                            std::string* error);

  const SphericalMapConfig& config() const { return config_; }

  // Which faces the output samples at all, indexed by CubeFace. A face not required need not
  // be rendered (at 60 degrees vertical: neither the up nor the down face).
  const std::array<bool, kNumCubeFaces>& RequiredFaces() const { return required_; }

  // The windows to render, one per required face, in CubeFace order.
  const std::vector<FaceWindow>& faces() const { return faces_; }

  // The tile holding every window, pixels.
  int tile_width() const { return tile_width_; }
  int tile_height() const { return tile_height_; }

  // Says how the tile's pixels lie in memory for Remap(): `stride_px` pixels from one tile row
  // to the next (>= tile_width(); an atlas width when tiles share a buffer), and whether rows
  // run bottom-up in memory (true for OpenGL's glReadPixels), and the tile's pixel format.
  // Default: tile_width(), top-down, RGB8.
  void SetAtlasStride(int stride_px, bool rows_bottom_up,
                      TilePixels format = TilePixels::kRGB8);

  // Fills `out` (width * height * 3 bytes, RGB8, row 0 at the top) from one tile.
  // `tile_origin` points at the tile's top-left pixel (in the format of SetAtlasStride()): for
  // a bottom-up atlas that is the first pixel of the tile's top row, which has the highest
  // address of the tile's rows. Neither pointer is kept; the buffers must not overlap.
  void Remap(const uint8_t* tile_origin, uint8_t* out) const;

  // The tile pixel (x, y), row 0 at the tile's top, that output pixel (col, row) takes its
  // colour from (with bilinear: the nearest of its four). For tests and tools. (-1, -1) for a
  // pixel that is always black (doughnut: outside the annulus).
  void SourcePixel(int col, int row, int* tile_x, int* tile_y) const;

 private:
  SphericalMap() = default;
  void BuildOffsets();

  SphericalMapConfig config_;
  std::array<bool, kNumCubeFaces> required_{};
  std::vector<FaceWindow> faces_;
  int tile_width_ = 0;
  int tile_height_ = 0;
  int stride_px_ = 0;
  bool bottom_up_ = false;
  TilePixels format_ = TilePixels::kRGB8;

  // Per output pixel: the tile pixel (x, y) of the sample's top-left neighbour and, for
  // bilinear, the step to its right/lower neighbour (0 or 1, clamped at the window's edge) and
  // the weights of the right and lower neighbours in 1/256.
  struct Sample {
    int32_t x;
    int32_t y;
    uint8_t dx;
    uint8_t dy;
    uint16_t wx;
    uint16_t wy;
  };
  std::vector<Sample> samples_;
  // Output pixels outside the field of view (the doughnut's centre and corners): always black.
  std::vector<uint32_t> black_;
  // Byte offsets from tile_origin, derived from samples_ and the stride: one per pixel
  // (nearest) or four per pixel (bilinear).
  std::vector<int32_t> offsets_;
  // Nearest sampling copies 4 bytes a pixel (one load, one store whose fourth byte the next
  // pixel overwrites). From an RGB8 tile only the source pixel at the highest offset could
  // read past the tile's memory; it is copied byte by byte.
  int32_t max_offset_ = 0;
};

}  // namespace forager

#endif  // FORAGER_SPHERICAL_MAP_H_
