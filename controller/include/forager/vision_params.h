// Parameters of the vision stage (thesis chapter 4) and their JSON form, the "vision" section of
// a controller parameter file. Every key, its default and its meaning: controller/README.md
// ("vision" section) and DefaultVisionParams() below.
#ifndef FORAGER_VISION_PARAMS_H_
#define FORAGER_VISION_PARAMS_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "forager/profile.h"

namespace forager {

// A colour in OpenCV's 8-bit HSV: hue 0..179 (degrees / 2), saturation and value 0..255.
struct Hsv {
  int h = 0;
  int s = 0;
  int v = 0;
};

// One colour of interest: an inclusive HSV box. When lower.h > upper.h the hue range wraps
// through 179/0, so red is written lower.h = 170, upper.h = 10 (hues 170..179 and 0..10).
struct ColourRange {
  std::string name;  // as used in Percept::blobs and by behaviours, e.g. "puck", "green"
  Hsv lower;
  Hsv upper;
  // Report the colour's blobs in Percept::blobs. False for colours used only by the obstacle
  // or gripper regions (the obstacle colour by default).
  bool blobs = true;
  // AprilTag 16h5 ids carried by markers of this colour (thesis 4.6: a colour band above a
  // tag). See Vision for how a tag and a blob are combined. Ids are 0..29, each id in at most
  // one colour.
  std::vector<int> tag_ids;
  // Keep only the blobs confirmed by one of tag_ids (lets two markers share one colour).
  bool require_tag = false;

  bool WrapsHue() const { return lower.h > upper.h; }
  // True when (h, s, v) lies in the range (bounds inclusive).
  bool Contains(int h, int s, int v) const;
};

// An axis-aligned rectangle in fractions of the image: x, width of its width; y, height of its
// height; (x, y) is the top-left corner. All in [0, 1], x + width <= 1, y + height <= 1.
struct RegionRect {
  double x = 0;
  double y = 0;
  double width = 0;
  double height = 0;
};

// Obstacle regions (thesis 4.5.2). ahead/left/right are the ROBOT's directions; in the
// mirrored simbot image the robot's right lies left of the centre column.
struct ObstacleParams {
  std::string colour = "obstacle";  // a colour name in VisionParams::colours
  RegionRect ahead;
  RegionRect left;
  RegionRect right;
};

// The gripper region (SimBot, thesis 5.1.3.3): a held puck fills it with puck colour.
struct GripperParams {
  bool enabled = true;
  std::string colour = "puck";  // a colour name in VisionParams::colours
  RegionRect region;
  double fill = 0.5;  // fraction of the region's pixels of `colour` that means "filled", (0, 1]
};

// AprilTag 16h5 detection (thesis 4.3-4.4).
struct TagParams {
  bool enabled = false;
  double decimate = 1.0;     // apriltag quad_decimate, >= 1 (2: detect on a half-size copy)
  double sigma = 0.0;        // apriltag quad_sigma, Gaussian blur in pixels, >= 0
  int max_hamming = 0;       // bit errors corrected, 0..2 (16h5 is weak: 0 avoids false hits)
  double min_margin = 30.0;  // detections with a smaller decision_margin are dropped, >= 0
  bool refine_edges = true;
  // A tag and a blob of its colour belong to one marker when their centres are closer than
  // link_factor * max(tag side, sqrt(blob area)) pixels, > 0.
  double link_factor = 2.0;
};

// Which implementation classifies colours; both give identical detections.
enum class ColourMethod {
  kPerColour,   // thesis 4.5.1 literally: one cv::inRange mask per colour
  kSinglePass,  // one pass labels every pixel for all colours (separable HSV lookup tables)
};

// Maximum number of colours in VisionParams::colours (bits of the single-pass label).
inline constexpr int kMaxColours = 16;

struct VisionParams {
  // The simbot defaults (DefaultVisionParams(ProfileKind::kSimbot)).
  VisionParams();
  // The built-in defaults of one profile.
  explicit VisionParams(ProfileKind kind);

  Geometry geometry;                 // includes the profile kind
  std::vector<ColourRange> colours;  // at most kMaxColours, unique names
  ObstacleParams obstacle;
  GripperParams gripper;
  double min_blob_area = 1.0;  // pixels (contour area m00); smaller blobs are dropped
  TagParams tags;
  ColourMethod method = ColourMethod::kSinglePass;

  ProfileKind profile() const { return geometry.kind; }
  // The colour named `name`, or nullptr. Owned by this struct.
  const ColourRange* FindColour(const std::string& name) const;
};

// Built-in defaults, tuned to pure rendered colours under uniform lighting (simbot) and to
// the thesis' real arena (bupimo):
//  simbot: puck red, nest yellow, source purple, beacons green, cyan, pink and orange,
//          obstacle blue (walls' bars and other robots); tags off (the simulation uses colour
//          markers only).
//  bupimo: puck green (0.1, 0.7, 0.1), obstacle black, nest yellow (tag 0), source purple
//          (tag 1), beacons green (tag 2), cyan (tag 3), pink (tag 4) and orange (tag 5);
//          doughnut geometry;
//          tags on. Matches the project's Bupimo scene; a real camera needs calibration.
VisionParams DefaultVisionParams(ProfileKind kind);

// Applies the "vision" section `j` on top of *out and validates the result. If j names a
// "profile", *out is first reset to that profile's defaults. Keys absent from j keep *out's
// values; "colours" entries are merged by name (a new name needs "lower" and "upper"; null
// removes a colour). Returns false and sets *error to "vision.<key path>: <why>" on an unknown
// key, a value of the wrong type or range, or a dangling colour reference; *out is then
// unchanged. error must not be null.
bool ParseVisionParams(const nlohmann::json& j, VisionParams* out, std::string* error);

// Cross-checks of a params struct (colour count and names, referenced colours exist, tag ids
// unique and in 0..29, regions inside the image, geometry sizes positive). Returns false and
// sets *error ("vision.<key path>: <why>") on the first problem.
bool ValidateVisionParams(const VisionParams& p, std::string* error);

// The JSON form of p; ParseVisionParams(VisionParamsToJson(p)) reproduces p.
nlohmann::json VisionParamsToJson(const VisionParams& p);

}  // namespace forager

#endif  // FORAGER_VISION_PARAMS_H_
