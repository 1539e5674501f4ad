// The vision stage of the controller (thesis chapter 4): one image in, one Percept out.
//
//   forager::Vision vision(params);          // once per robot
//   forager::Percept p;
//   std::string error;
//   if (!vision.Perceive(image, forager::PixelOrder::kRgb, &p, &error)) { ... }
//
// Per image: convert to HSV; classify the colours of interest (no morphology); contours and
// moments give each blob's centre and area (thesis 4.5.1); the obstacle colour is checked in
// three fixed regions close to the robot, ahead/left/right, any pixel meaning blocked (4.5.2);
// the gripper region tells a held puck (SimBot); AprilTag 16h5 tags are decoded when enabled;
// the profile's Geometry turns every image position into distance and bearing (4.7).
//
// Markers (thesis 4.6). A colour that lists tag ids (vision.colours.<name>.tags) is a marker
// colour: the marker is a band of that colour with one of those tags. For every decoded tag
// whose id a colour C lists:
//  1. the nearest blob of C whose centre lies within link_factor * max(tag side, sqrt(blob
//     area)) pixels of the tag's centre is confirmed: its tag_id becomes the tag's id;
//  2. if no blob of C is that close (close range: the band is out of view or washed out), a
//     blob of C is added at the tag's centre with the tag's area and tag_id set;
//  3. the tag is reported with colour = C.
// Afterwards a colour with require_tag keeps only its confirmed blobs (so two markers may share
// a colour and be told apart by their tags). Tags no colour lists are reported with colour "".
// Far away, a marker is thus seen by its colour alone; close up, by its tag.
#ifndef FORAGER_VISION_H_
#define FORAGER_VISION_H_

#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "forager/controller_abi.h"
#include "forager/percept.h"
#include "forager/profile.h"
#include "forager/vision_colour.h"
#include "forager/vision_params.h"

namespace forager {

class TagDetector;

// Byte order of a 3-channel image: the simulator's images are RGB (mjr_readPixels), the Pi
// camera's BGR (OpenCV's VideoCapture).
enum class PixelOrder { kRgb, kBgr };

// Wraps a host's forager_image as a cv::Mat view without copying (the Mat does not own the
// pixels; it is valid while the host's buffer is). Accepts FORAGER_PIXEL_RGB8 and
// FORAGER_PIXEL_BGR8 (CV_8UC3); returns false and sets *error for another format, a null data
// pointer, a size <= 0 or a stride smaller than width * 3.
bool WrapImage(const forager_image& image, cv::Mat* out, PixelOrder* order, std::string* error);

class Vision {
 public:
  // params should have passed ParseVisionParams / ValidateVisionParams; a colour reference
  // that does not resolve disables that feature (no obstacle, no gripper) instead of failing.
  explicit Vision(VisionParams params);
  ~Vision();
  Vision(const Vision&) = delete;
  Vision& operator=(const Vision&) = delete;

  // Perceives one image: a non-empty CV_8UC3 Mat (any step) in `order`. An image whose size
  // differs from params.geometry is handled by scaling the geometry (Geometry::Scaled).
  // Returns false and sets *error (and leaves *out as a Percept with no detections and every
  // direction blocked) for a bad image. Keeps work buffers between calls, so one instance must
  // not be used from two threads at once; it allocates nothing after the first image of a
  // size. Blobs are listed for every colour with blobs = true (possibly empty vectors).
  bool Perceive(const cv::Mat& image, PixelOrder order, Percept* out, std::string* error);

  // The same; a bad image gives the "everything blocked, nothing seen" Percept.
  Percept Perceive(const cv::Mat& image, PixelOrder order = PixelOrder::kRgb);

  // The same for a host's image (see WrapImage).
  bool Perceive(const forager_image& image, Percept* out, std::string* error);

  // The vision stage's output from detections a host made without pixels (forager_percept,
  // controller_abi.h) in an image of width x height: every blob of a colour with blobs = true
  // and an area >= min_blob_area, in the usable image, gets distance and bearing from the
  // geometry scaled to that size (as Perceive does), sorted by area; flags copied. Returns false
  // and sets *error (and *out to the "everything blocked, nothing seen" Percept) for a count out
  // of range, a colour name that is not NUL-terminated or not a colour of the parameters, a
  // non-finite number or a size <= 0.
  bool FromDetections(const forager_percept& in, int width, int height, Percept* out,
                      std::string* error) const;

  const VisionParams& params() const { return params_; }

 private:
  void DetectColours(int width, int height, bool wraps_columns, Percept* out);
  void DetectTags(const cv::Mat& image, PixelOrder order, const Geometry& geometry, Percept* out);

  VisionParams params_;
  ColourClassifier classifier_;
  int obstacle_index_ = -1;  // index in params_.colours, -1 if none
  int gripper_index_ = -1;
  std::unique_ptr<TagDetector> tags_;  // null when tags are off
  // Work buffers, reused between calls.
  cv::Mat hsv_;
  cv::Mat labels_;
  cv::Mat mask_;
  cv::Mat grey_;
  std::vector<RowSpan> spans_;
};

// The Percept as JSON (for `forager detect`, describe() and logs):
//   {"blobs": {"<colour>": [{"x", "y", "area", "bearing", "distance", "tag_id"}...]},
//    "tags": [{"id", "x", "y", "side", "bearing", "distance", "colour"}...],
//    "can_move_forwards", "can_turn_left", "can_turn_right", "gripper_filled"}
// Pixels as in Blob/Tag, bearing in radians.
nlohmann::json PerceptToJson(const Percept& p);

// A synthetic 512x256 RGB picture resembling a SimBot's view: grey floor, blue wall band across
// the top half, two red pucks, a yellow nest, a purple source, a green and a cyan beacon, and a
// blue robot close on the robot's right (image left). What is drawn where: vision.cc. Used by
// the benchmark and the golden test.
cv::Mat MakeSyntheticSimbotView();

// Wall time of one Perceive, milliseconds: `iterations` calls (after 5 warm-up calls) in five
// batches, the best batch's mean; on `image_rgb` (RGB8), or on MakeSyntheticSimbotView() when
// it is empty.
double BenchmarkVisionMs(const VisionParams& params, int iterations = 200,
                         const cv::Mat& image_rgb = cv::Mat());

}  // namespace forager

#endif  // FORAGER_VISION_H_
