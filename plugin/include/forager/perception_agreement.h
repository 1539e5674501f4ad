// How well geometric perception (forager/geometric_sensor.h) agrees with the rendered camera
// and the controller's vision on the same states: the measure behind the agreement tests and
// `forager bench --mode agreement`. A detection of one path has a partner when the other path
// has a blob of the same colour within 2 image columns (round the 360-degree seam) and 2 rows;
// the obstacle regions agree when all three flags do; the gripper when its flag does.
#ifndef FORAGER_PERCEPTION_AGREEMENT_H_
#define FORAGER_PERCEPTION_AGREEMENT_H_

#include <mujoco/mujoco.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "forager/percept.h"
#include "forager/scene_config.h"

namespace forager {

class GeometricSensor;
class SphericalRenderer;
class Vision;

// Agreement figures summed over poses (one pose: one robot at one moment).
struct PerceptionAgreement {
  struct Count {
    int rendered = 0;           // detections of the rendered path
    int rendered_matched = 0;   // ... with a geometric partner
    int geometric = 0;          // detections of the geometric path
    int geometric_matched = 0;  // ... with a rendered partner
    // Of the unmatched rendered detections, the vision's distance estimate summed (profile
    // units), to tell misses near the sighting range from misses close by.
    double unmatched_distance = 0;
    double matched_distance = 0;
  };
  int poses = 0;
  int regions_agree = 0;  // poses whose three obstacle flags agree
  int gripper_agree = 0;  // poses whose gripper flag agrees
  Count all;
  std::map<std::string, Count> by_colour;
  std::string misses;  // the first few unmatched detections, with the other path's blobs

  // One pose: the rendered path's percept and the geometric one's, of a `width`-pixel image;
  // `who` names the pose in `misses`.
  void Add(const Percept& rendered, const Percept& geometric, int width, const std::string& who);
  static double Rate(int part, int whole) { return whole == 0 ? 1.0 : double(part) / whole; }
  // One line: poses, both partner rates, regions, gripper; then each colour's matched/total.
  std::string Summary() const;
};

// Renders and senses the camera robots of a scene on demand, with a renderer, a sensor and a
// vision of its own (the controllers' parameter file), so that a running experiment is not
// disturbed.
class AgreementProbe {
 public:
  static std::unique_ptr<AgreementProbe> Create(const mjModel* m, const SceneConfig& config,
                                                std::string* error);
  ~AgreementProbe();
  // Every robot of the current state of `d` (positions up to date): rendered and perceived,
  // sensed geometrically, compared into *a (each pose named "<robot> t=<time>" in misses).
  bool Measure(const mjModel* m, mjData* d, PerceptionAgreement* a, std::string* error);

 private:
  AgreementProbe() = default;
  std::vector<std::string> names_;
  int width_ = 0, height_ = 0;
  std::unique_ptr<SphericalRenderer> renderer_;
  std::unique_ptr<GeometricSensor> sensor_;
  std::unique_ptr<Vision> vision_;
};

}  // namespace forager

#endif  // FORAGER_PERCEPTION_AGREEMENT_H_
