#include "forager/perception_agreement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "forager/geometric_sensor.h"
#include "forager/params.h"
#include "forager/spherical_renderer.h"
#include "forager/text_file.h"
#include "forager/vision.h"

namespace forager {
namespace {

// Whether `b` has a partner in `others` within 2 columns (round the seam) and 2 rows.
bool HasPartner(const Blob& b, const std::vector<Blob>& others, int width) {
  for (const Blob& o : others) {
    double dx = std::abs(o.x - b.x);
    dx = std::min(dx, width - dx);
    if (dx <= 2.0 && std::abs(o.y - b.y) <= 2.0) return true;
  }
  return false;
}

}  // namespace

void PerceptionAgreement::Add(const Percept& rendered, const Percept& geometric, int width,
                              const std::string& who) {
  ++poses;
  const std::vector<Blob> none;
  for (const auto& [colour, blobs] : rendered.blobs) {
    const auto it = geometric.blobs.find(colour);
    const std::vector<Blob>& other = it == geometric.blobs.end() ? none : it->second;
    Count& c = by_colour[colour];
    for (const Blob& b : blobs) {
      ++all.rendered;
      ++c.rendered;
      if (HasPartner(b, other, width)) {
        ++all.rendered_matched;
        ++c.rendered_matched;
        all.matched_distance += b.distance;
        c.matched_distance += b.distance;
        continue;
      }
      all.unmatched_distance += b.distance;
      c.unmatched_distance += b.distance;
      if (misses.size() < 1500) {
        char s[200];
        std::snprintf(s, sizeof(s), "\n  %s: rendered %s at (%.1f, %.1f) area %.1f unmatched",
                      who.c_str(), colour.c_str(), b.x, b.y, b.area);
        misses += s;
        for (const Blob& o : other) {
          std::snprintf(s, sizeof(s), " [geometric (%.1f, %.1f) area %.1f]", o.x, o.y, o.area);
          misses += s;
        }
      }
    }
  }
  for (const auto& [colour, blobs] : geometric.blobs) {
    const auto it = rendered.blobs.find(colour);
    const std::vector<Blob>& other = it == rendered.blobs.end() ? none : it->second;
    Count& c = by_colour[colour];
    for (const Blob& b : blobs) {
      ++all.geometric;
      ++c.geometric;
      if (HasPartner(b, other, width)) {
        ++all.geometric_matched;
        ++c.geometric_matched;
      } else if (misses.size() < 3000) {
        char s[200];
        std::snprintf(s, sizeof(s), "\n  %s: geometric %s at (%.1f, %.1f) area %.1f unmatched",
                      who.c_str(), colour.c_str(), b.x, b.y, b.area);
        misses += s;
      }
    }
  }
  regions_agree += rendered.can_move_forwards == geometric.can_move_forwards &&
                   rendered.can_turn_left == geometric.can_turn_left &&
                   rendered.can_turn_right == geometric.can_turn_right;
  gripper_agree += rendered.gripper_filled == geometric.gripper_filled;
}

std::string PerceptionAgreement::Summary() const {
  char s[512];
  std::snprintf(s, sizeof(s),
                "%d poses: rendered detections with a geometric partner %d/%d (%.1f %%), "
                "geometric with a rendered partner %d/%d (%.1f %%), obstacle regions agree "
                "%d/%d (%.1f %%), gripper agrees %d/%d (%.1f %%)",
                poses, all.rendered_matched, all.rendered, 100 * Rate(all.rendered_matched, all.rendered),
                all.geometric_matched, all.geometric,
                100 * Rate(all.geometric_matched, all.geometric), regions_agree, poses,
                100 * Rate(regions_agree, poses), gripper_agree, poses,
                100 * Rate(gripper_agree, poses));
  std::string out = s;
  for (const auto& [colour, n] : by_colour) {
    if (n.rendered == 0 && n.geometric == 0) continue;
    out += "; " + colour + " " + std::to_string(n.rendered_matched) + "/" +
           std::to_string(n.rendered);
  }
  return out;
}

AgreementProbe::~AgreementProbe() = default;

std::unique_ptr<AgreementProbe> AgreementProbe::Create(const mjModel* m, const SceneConfig& c,
                                                       std::string* error) {
  std::unique_ptr<AgreementProbe> p(new AgreementProbe());
  std::string text;
  ControllerParams params;
  if (!ReadTextFile(c.params_path, &text, error) ||
      !ParseControllerParams(text, &params, error)) {
    *error = c.params_path + ": " + *error;
    return nullptr;
  }
  for (const RobotSpec& r : c.robots) p->names_.push_back(r.name);
  const CameraConfig cam = SceneCameraConfig(c);
  p->width_ = cam.width;
  p->height_ = cam.height;
  p->renderer_ = SphericalRenderer::Create(m, p->names_, cam, error);
  if (!p->renderer_) return nullptr;
  p->sensor_ = GeometricSensor::Create(m, p->names_, cam, params.vision, error);
  if (!p->sensor_) return nullptr;
  p->vision_ = std::make_unique<Vision>(params.vision);
  return p;
}

bool AgreementProbe::Measure(const mjModel* m, mjData* d, PerceptionAgreement* a,
                             std::string* error) {
  if (!renderer_->Render(m, d, error)) return false;
  sensor_->Sense(m, d);
  for (size_t i = 0; i < names_.size(); ++i) {
    const forager_image img{renderer_->Image(static_cast<int>(i)), width_, height_, width_ * 3,
                            FORAGER_PIXEL_RGB8};
    Percept rendered, geometric;
    if (!vision_->Perceive(img, &rendered, error) ||
        !vision_->FromDetections(sensor_->percept(static_cast<int>(i)), width_, height_,
                                 &geometric, error)) {
      return false;
    }
    char who[96];
    std::snprintf(who, sizeof(who), "%s t=%.1f", names_[i].c_str(), d->time);
    a->Add(rendered, geometric, width_, who);
  }
  return true;
}

}  // namespace forager
