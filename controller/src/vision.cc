#include "forager/vision.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "forager/apriltag_detector.h"

namespace forager {
namespace {

int IndexOf(const VisionParams& p, const std::string& name) {
  for (size_t k = 0; k < p.colours.size() && k < static_cast<size_t>(kMaxColours); ++k) {
    if (p.colours[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

// The Percept of a bad image: nothing seen, every direction blocked (the safe reading).
Percept BlockedPercept() {
  Percept p;
  p.can_move_forwards = false;
  p.can_turn_left = false;
  p.can_turn_right = false;
  return p;
}

}  // namespace

bool WrapImage(const forager_image& image, cv::Mat* out, PixelOrder* order, std::string* error) {
  if (image.format != FORAGER_PIXEL_RGB8 && image.format != FORAGER_PIXEL_BGR8) {
    *error = "image: colour vision needs format RGB8 (" + std::to_string(FORAGER_PIXEL_RGB8) +
             ") or BGR8 (" + std::to_string(FORAGER_PIXEL_BGR8) + "), got " +
             std::to_string(image.format);
    return false;
  }
  if (image.width <= 0 || image.height <= 0) {
    *error = "image: expected a positive size, got " + std::to_string(image.width) + "x" +
             std::to_string(image.height);
    return false;
  }
  if (image.data == nullptr) {
    *error = "image: data is NULL";
    return false;
  }
  if (image.stride < image.width * 3) {
    *error = "image: stride " + std::to_string(image.stride) +
             " is smaller than width * 3 = " + std::to_string(image.width * 3);
    return false;
  }
  *out = cv::Mat(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.data),
                 static_cast<size_t>(image.stride));
  *order = image.format == FORAGER_PIXEL_RGB8 ? PixelOrder::kRgb : PixelOrder::kBgr;
  return true;
}

Vision::Vision(VisionParams params) : params_(std::move(params)), classifier_(params_.colours) {
  obstacle_index_ = IndexOf(params_, params_.obstacle.colour);
  gripper_index_ = params_.gripper.enabled ? IndexOf(params_, params_.gripper.colour) : -1;
  if (params_.tags.enabled) tags_ = std::make_unique<TagDetector>(params_.tags);
}

Vision::~Vision() = default;

Percept Vision::Perceive(const cv::Mat& image, PixelOrder order) {
  Percept p;
  std::string error;
  if (!Perceive(image, order, &p, &error)) return BlockedPercept();
  return p;
}

bool Vision::Perceive(const forager_image& image, Percept* out, std::string* error) {
  cv::Mat view;
  PixelOrder order;
  if (!WrapImage(image, &view, &order, error)) {
    *out = BlockedPercept();
    return false;
  }
  return Perceive(view, order, out, error);
}

bool Vision::FromDetections(const forager_percept& in, int width, int height, Percept* out,
                            std::string* error) const {
  *out = BlockedPercept();
  if (width <= 0 || height <= 0) {
    *error = "percept: the image size must be positive, got " + std::to_string(width) + "x" +
             std::to_string(height);
    return false;
  }
  if (in.num_blobs < 0 || in.num_blobs > FORAGER_MAX_BLOBS) {
    *error = "percept: num_blobs must be in [0, " + std::to_string(FORAGER_MAX_BLOBS) +
             "], got " + std::to_string(in.num_blobs);
    return false;
  }
  Percept p;
  for (const ColourRange& c : params_.colours) {
    if (c.blobs) p.blobs[c.name];
  }
  const Geometry geometry = params_.geometry.Scaled(width, height);
  for (int i = 0; i < in.num_blobs; ++i) {
    const forager_blob& b = in.blobs[i];
    const size_t len = strnlen(b.colour, sizeof(b.colour));
    const std::string where = "percept: blob " + std::to_string(i) + ": ";
    if (len == sizeof(b.colour)) {
      *error = where + "colour name is not NUL-terminated";
      return false;
    }
    const std::string colour(b.colour, len);
    const ColourRange* range = params_.FindColour(colour);
    if (range == nullptr) {
      *error = where + "'" + colour + "' is not a colour of the vision parameters";
      return false;
    }
    if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.area)) {
      *error = where + "x, y and area must be finite numbers";
      return false;
    }
    if (!range->blobs || b.area < params_.min_blob_area || !geometry.Usable(b.x, b.y)) continue;
    Blob blob;
    blob.x = b.x;
    blob.y = b.y;
    blob.area = b.area;
    blob.tag_id = b.tag_id;
    geometry.BearingDistance(b.x, b.y, &blob.bearing, &blob.distance);
    p.blobs[colour].push_back(blob);
  }
  for (auto& [name, blobs] : p.blobs) SortBlobs(&blobs);
  p.can_move_forwards = in.can_move_forwards != 0;
  p.can_turn_left = in.can_turn_left != 0;
  p.can_turn_right = in.can_turn_right != 0;
  p.gripper_filled = in.gripper_filled != 0;
  *out = std::move(p);
  return true;
}

bool Vision::Perceive(const cv::Mat& image, PixelOrder order, Percept* out, std::string* error) {
  if (image.empty() || image.type() != CV_8UC3 || image.dims != 2) {
    *error = "image: colour vision needs a non-empty 8-bit 3-channel image (CV_8UC3), got type " +
             std::to_string(image.type()) + " of " + std::to_string(image.cols) + "x" +
             std::to_string(image.rows);
    *out = BlockedPercept();
    return false;
  }
  *out = Percept();
  const Geometry geometry = params_.geometry.Scaled(image.cols, image.rows);

  // Thesis 4.5.1: HSV, then the colours of interest. The single pass converts on the fly.
  if (params_.method == ColourMethod::kSinglePass) {
    classifier_.ClassifyColour(image, order == PixelOrder::kBgr, &labels_, &spans_);
  } else {
    cv::cvtColor(image, hsv_, order == PixelOrder::kRgb ? cv::COLOR_RGB2HSV : cv::COLOR_BGR2HSV);
  }
  DetectColours(image.cols, image.rows, geometry.WrapsColumns(), out);

  // Drop what lies outside the usable image, then distance and bearing (thesis 4.7).
  for (auto& [name, blobs] : out->blobs) {
    std::vector<Blob> kept;
    kept.reserve(blobs.size());
    for (Blob& b : blobs) {
      if (!geometry.Usable(b.x, b.y)) continue;
      geometry.BearingDistance(b.x, b.y, &b.bearing, &b.distance);
      kept.push_back(b);
    }
    blobs.swap(kept);
  }

  if (tags_ != nullptr) DetectTags(image, order, geometry, out);
  return true;
}

void Vision::DetectColours(int width, int height, bool wraps_columns, Percept* out) {
  const cv::Rect ahead = RegionToPixels(params_.obstacle.ahead, width, height);
  const cv::Rect left = RegionToPixels(params_.obstacle.left, width, height);
  const cv::Rect right = RegionToPixels(params_.obstacle.right, width, height);
  const cv::Rect grip = RegionToPixels(params_.gripper.region, width, height);
  const int n = classifier_.size();

  if (params_.method == ColourMethod::kSinglePass) {
    // labels_ holds every colour; only the rows holding a colour are contoured.
    for (int k = 0; k < n; ++k) {
      const ColourRange& c = params_.colours[k];
      if (!c.blobs) continue;
      std::vector<Blob>& blobs = out->blobs[c.name];
      if (spans_[k].empty()) continue;
      MaskFromLabels(labels_, k, spans_[k], &mask_);
      blobs = BlobsOfMask(mask_, params_.min_blob_area, cv::Point(0, spans_[k].first),
                          wraps_columns);
    }
    if (obstacle_index_ >= 0) {
      out->can_move_forwards = CountLabel(labels_, obstacle_index_, ahead) == 0;
      out->can_turn_left = CountLabel(labels_, obstacle_index_, left) == 0;
      out->can_turn_right = CountLabel(labels_, obstacle_index_, right) == 0;
    }
    if (gripper_index_ >= 0 && grip.area() > 0) {
      out->gripper_filled =
          CountLabel(labels_, gripper_index_, grip) >= params_.gripper.fill * grip.area();
    }
    return;
  }

  // Per colour, as the thesis: one threshold per colour of interest.
  for (int k = 0; k < n; ++k) {
    const ColourRange& c = params_.colours[k];
    const bool obstacle = k == obstacle_index_;
    const bool gripper = k == gripper_index_;
    if (!c.blobs && !obstacle && !gripper) continue;
    ThresholdColour(hsv_, c, &mask_);
    if (obstacle) {
      // Thesis 4.5.2: any obstacle pixel in a region blocks that direction.
      auto clear = [&](const cv::Rect& r) {
        return r.area() == 0 || cv::countNonZero(mask_(r)) == 0;
      };
      out->can_move_forwards = clear(ahead);
      out->can_turn_left = clear(left);
      out->can_turn_right = clear(right);
    }
    if (gripper && grip.area() > 0) {
      out->gripper_filled = cv::countNonZero(mask_(grip)) >= params_.gripper.fill * grip.area();
    }
    if (c.blobs) {
      out->blobs[c.name] = BlobsOfMask(mask_, params_.min_blob_area, cv::Point(), wraps_columns);
    }
  }
}

void Vision::DetectTags(const cv::Mat& image, PixelOrder order, const Geometry& geometry,
                        Percept* out) {
  cv::cvtColor(image, grey_, order == PixelOrder::kRgb ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
  std::vector<TagDetection> detections;
  std::string error;
  if (!tags_->Detect(grey_, &detections, &error)) return;  // cannot happen: grey_ is CV_8UC1

  for (const TagDetection& d : detections) {
    if (!geometry.Usable(d.x, d.y)) continue;
    Tag tag;
    tag.id = d.id;
    tag.x = d.x;
    tag.y = d.y;
    tag.side = d.side;
    geometry.BearingDistance(d.x, d.y, &tag.bearing, &tag.distance);

    // Pair the tag with its colour band (see the header's "Markers").
    for (const ColourRange& c : params_.colours) {
      bool listed = false;
      for (int id : c.tag_ids) listed = listed || id == d.id;
      if (!listed) continue;
      tag.colour = c.name;
      std::vector<Blob>& blobs = out->blobs[c.name];
      Blob* nearest = nullptr;
      double nearest_distance = std::numeric_limits<double>::infinity();
      for (Blob& b : blobs) {
        const double dist = std::hypot(b.x - d.x, b.y - d.y);
        const double reach = params_.tags.link_factor * std::max(d.side, std::sqrt(b.area));
        if (b.tag_id < 0 && dist <= reach && dist < nearest_distance) {
          nearest = &b;
          nearest_distance = dist;
        }
      }
      if (nearest != nullptr) {
        nearest->tag_id = d.id;
      } else {
        Blob b;
        b.x = d.x;
        b.y = d.y;
        b.area = d.area;
        b.bearing = tag.bearing;
        b.distance = tag.distance;
        b.tag_id = d.id;
        blobs.push_back(b);
      }
      break;
    }
    out->tags.push_back(tag);
  }

  // Colours that require a tag keep only confirmed blobs; every list stays sorted.
  for (const ColourRange& c : params_.colours) {
    auto it = out->blobs.find(c.name);
    if (it == out->blobs.end()) continue;
    std::vector<Blob>& blobs = it->second;
    if (c.require_tag) {
      std::vector<Blob> kept;
      for (const Blob& b : blobs) {
        if (b.tag_id >= 0) kept.push_back(b);
      }
      blobs.swap(kept);
    }
    SortBlobs(&blobs);
  }
}

nlohmann::json PerceptToJson(const Percept& p) {
  nlohmann::json blobs = nlohmann::json::object();
  for (const auto& [name, list] : p.blobs) {
    nlohmann::json arr = nlohmann::json::array();
    for (const Blob& b : list) {
      arr.push_back({{"x", b.x},
                     {"y", b.y},
                     {"area", b.area},
                     {"bearing", b.bearing},
                     {"distance", b.distance},
                     {"tag_id", b.tag_id}});
    }
    blobs[name] = arr;
  }
  nlohmann::json tags = nlohmann::json::array();
  for (const Tag& t : p.tags) {
    tags.push_back({{"id", t.id},
                    {"x", t.x},
                    {"y", t.y},
                    {"side", t.side},
                    {"bearing", t.bearing},
                    {"distance", t.distance},
                    {"colour", t.colour}});
  }
  return {{"blobs", blobs},
          {"tags", tags},
          {"can_move_forwards", p.can_move_forwards},
          {"can_turn_left", p.can_turn_left},
          {"can_turn_right", p.can_turn_right},
          {"gripper_filled", p.gripper_filled}};
}

cv::Mat MakeSyntheticSimbotView() {
  // RGB, 512x256, hard edges (no anti-aliasing) so that every colour is pure.
  cv::Mat img(256, 512, CV_8UC3, cv::Scalar(128, 128, 128));  // grey floor
  const cv::Scalar blue(0, 0, 255), red(255, 0, 0), crimson(230, 0, 30), yellow(255, 255, 0),
      purple(128, 0, 128), green(0, 255, 0), cyan(0, 255, 255);
  // Wall bars all around, far away: rows 64..95.
  cv::rectangle(img, cv::Point(0, 64), cv::Point(511, 95), blue, cv::FILLED);
  // A robot close by on the robot's right, i.e. in the image's LEFT half (mirrored).
  cv::rectangle(img, cv::Point(150, 170), cv::Point(199, 229), blue, cv::FILLED);
  // Pucks: a pure red one near and slightly left of the robot (image right of centre), and a
  // crimson one (hue 176: tests the hue wrap-around) farther to the right.
  cv::circle(img, cv::Point(300, 180), 8, red, cv::FILLED, cv::LINE_8);
  cv::circle(img, cv::Point(220, 150), 5, crimson, cv::FILLED, cv::LINE_8);
  // Flat markers on the ground, seen from afar: nest (yellow) and source (purple).
  cv::ellipse(img, cv::Point(400, 120), cv::Size(30, 8), 0, 0, 360, yellow, cv::FILLED, cv::LINE_8);
  cv::ellipse(img, cv::Point(80, 110), cv::Size(20, 6), 0, 0, 360, purple, cv::FILLED, cv::LINE_8);
  // Beacons' markers.
  cv::rectangle(img, cv::Point(330, 125), cv::Point(349, 134), green, cv::FILLED);
  cv::rectangle(img, cv::Point(460, 140), cv::Point(475, 149), cyan, cv::FILLED);
  return img;
}

double BenchmarkVisionMs(const VisionParams& params, int iterations, const cv::Mat& image_rgb) {
  const cv::Mat image = image_rgb.empty() ? MakeSyntheticSimbotView() : image_rgb;
  Vision vision(params);
  Percept p;
  std::string error;
  for (int i = 0; i < 5; ++i) vision.Perceive(image, PixelOrder::kRgb, &p, &error);
  // The best of five batches: robust against other processes on a shared machine.
  constexpr int kBatches = 5;
  const int per_batch = std::max(1, iterations / kBatches);
  double best = std::numeric_limits<double>::infinity();
  for (int batch = 0; batch < kBatches; ++batch) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < per_batch; ++i) vision.Perceive(image, PixelOrder::kRgb, &p, &error);
    const std::chrono::duration<double, std::milli> elapsed =
        std::chrono::steady_clock::now() - start;
    best = std::min(best, elapsed.count() / per_batch);
  }
  return best;
}

}  // namespace forager
