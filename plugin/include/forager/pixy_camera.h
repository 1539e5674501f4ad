// The Bupimo's Pixy (CMUcam5) in simulation: a small forward camera at the front of the robot,
// tilted down, that reports the colour blocks of the colour it was taught (thesis 3.1.1: it
// sees the last 15 cm before a puck, the Bubblescope's blind spot). The scene key
// `forager_pixy` (hfov_deg vfov_deg rows signature) puts one at every camera robot's site
// `<robot>_pixy`; the World hands its blocks to the controller as forager_observation's
// pixy_blocks, where the real robot's bridge puts the Pixy's own (bridge/).
//
// What it models, and how:
//  - the view: a pinhole camera at the site, looking along its x axis with its z axis up, of
//    hfov x vfov degrees (the CMUcam5's lens: 75 x 47), drawn by mjr_render from the same
//    scene the robots' cameras see (every geom of groups 0 to 2, the robot's own in view too),
//    `rows` pixels high and as many columns as the fields of view give (its pixels are not
//    square, as the Pixy's 320 x 200 frame over 75 x 47 degrees is not);
//  - the signature: a pixel belongs to it when its colour lies in the HSV box of the colour the
//    Pixy was taught, the controller parameters' puck colour (the same box the vision uses);
//  - the blocks: 8-connected regions of those pixels with at least kMinBlockPixels, each its
//    bounding box, in the Pixy's 320 x 200 frame (x to the robot's right, y down; Pixy
//    firmware reports box centres and sizes), the largest first, at most
//    FORAGER_MAX_PIXY_BLOCKS.
// Not modelled: the Pixy's frame rate (it reports every control tick), its white balance and
// noise, its own minimum block size setting.
//
// Needs the calling thread's EGL context (EglContext::ForThisThread), which the
// SphericalRenderer also uses; thread-compatible.
#ifndef FORAGER_PIXY_CAMERA_H_
#define FORAGER_PIXY_CAMERA_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "forager/controller_abi.h"
#include "forager/scene_config.h"
#include "forager/vision_params.h"

namespace forager {

class EglContext;

struct PixyOptions {
  double hfov_deg = 75;
  double vfov_deg = 47;
  int rows = 100;
  int signature = 1;
  ColourRange colour;  // the taught colour
  double near = 0.01;  // m, clip distances
  double far = 3.0;
};

// The scene's forager_pixy (fields of view, rows, signature) and its cameras' far distance;
// the taught colour is the caller's to set.
PixyOptions PixyOptionsOf(const SceneConfig& c);

class PixyCamera {
 public:
  // Blocks smaller than this many rendered pixels are not reported.
  static constexpr int kMinBlockPixels = 4;

  // One Pixy per site in `sites` (site ids of `m`). nullptr with *error naming the EGL or GL
  // step that failed or the bad option.
  static std::unique_ptr<PixyCamera> Create(const mjModel* m, const std::vector<int>& sites,
                                            const PixyOptions& options, std::string* error);
  ~PixyCamera();
  PixyCamera(const PixyCamera&) = delete;
  PixyCamera& operator=(const PixyCamera&) = delete;

  // Every Pixy's view of `d`'s current state (after mj_forward or mj_step) and its blocks.
  bool Sense(const mjModel* m, mjData* d, std::string* error);

  int num_cameras() const { return static_cast<int>(sites_.size()); }
  // Camera i's blocks of the last Sense, the largest first.
  const std::vector<forager_pixy_block>& blocks(int i) const { return blocks_[i]; }
  // Camera i's last view: columns() x rows() RGB8, row 0 at the top.
  const uint8_t* Image(int i) const { return images_[i].data(); }
  int columns() const { return columns_; }
  int rows() const { return options_.rows; }
  // Wall time of the last Sense (renders, readback, blocks), milliseconds.
  double last_ms() const { return last_ms_; }

 private:
  PixyCamera() = default;
  void FindBlocks(int i);

  PixyOptions options_;
  std::vector<int> sites_;
  int columns_ = 0;
  std::shared_ptr<EglContext> egl_;
  mjvScene scn_;
  mjrContext con_;
  mjvOption opt_;
  mjvCamera cam_;
  bool scene_made_ = false;
  bool context_made_ = false;
  std::vector<uint8_t> strip_;  // every view side by side, as read back (rows bottom-up)
  std::vector<std::vector<uint8_t>> images_;
  std::vector<std::vector<forager_pixy_block>> blocks_;
  double last_ms_ = 0;
};

}  // namespace forager

#endif  // FORAGER_PIXY_CAMERA_H_
