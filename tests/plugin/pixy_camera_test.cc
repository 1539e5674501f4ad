// The simulated Pixy (forager/pixy_camera.h) on the Bupimo test scene, through real EGL
// rendering: a puck ahead is one block of the taught signature where its bearing puts it in
// the Pixy's 320 x 200 frame, and a puck in the Bubblescope's blind spot (thesis 3.1.1: the
// last 15 cm before a puck), which the doughnut camera's vision cannot see, the Pixy sees.
#include "forager/pixy_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "forager/mujoco_util.h"
#include "forager/params.h"
#include "forager/scene_config.h"
#include "forager/spherical_renderer.h"
#include "forager/text_file.h"
#include "forager/vision.h"

namespace forager {
namespace {

class PixyCameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    InstallMujocoHandlers();
    std::string error;
    m_ = LoadModel(kScene, &error);
    ASSERT_TRUE(m_) << error;
    d_.reset(mj_makeData(m_.get()));
    ASSERT_TRUE(ReadSceneConfig(m_.get(), kScene, &sc_, &error)) << error;
    ASSERT_TRUE(sc_.pixy) << kScene << " has no forager_pixy";
    ASSERT_EQ(sc_.robots.size(), 1u);
    ASSERT_GE(sc_.robots[0].pixy_site, 0);
    ASSERT_EQ(sc_.pucks.size(), 2u);
    std::string text;
    ASSERT_TRUE(ReadTextFile(sc_.params_path, &text, &error)) << error;
    ASSERT_TRUE(ParseControllerParams(text, &params_, &error)) << error;
    PixyOptions o = PixyOptionsOf(sc_);
    for (const ColourRange& c : params_.vision.colours) {
      if (c.name == params_.behaviour.puck_colour) o.colour = c;
    }
    ASSERT_EQ(o.colour.name, params_.behaviour.puck_colour);
    pixy_ = PixyCamera::Create(m_.get(), {sc_.robots[0].pixy_site}, o, &error);
    ASSERT_TRUE(pixy_) << error;
  }

  // bupimo_0 at the arena's centre facing east (+x); puck 0 at (x, y) m from the robot's centre
  // in its own frame (x ahead, y to its left), puck 1 out of sight; the Pixy's view.
  const std::vector<forager_pixy_block>& Look(double x, double y, bool puck = true) {
    mj_resetData(m_.get(), d_.get());
    double* q = d_->qpos + sc_.robots[0].qpos_adr;
    q[0] = 0;
    q[1] = 0;
    q[2] = 0;
    double* p0 = d_->qpos + sc_.pucks[0].qpos_adr;
    p0[0] = puck ? x : 0;
    p0[1] = puck ? y : -50;
    double* p1 = d_->qpos + sc_.pucks[1].qpos_adr;
    p1[0] = 1;
    p1[1] = -50;
    mj_forward(m_.get(), d_.get());
    std::string error;
    EXPECT_TRUE(pixy_->Sense(m_.get(), d_.get(), &error)) << error;
    if (const char* dir = std::getenv("FORAGER_TEST_DUMP")) {
      cv::Mat rgb(pixy_->rows(), pixy_->columns(), CV_8UC3, const_cast<uint8_t*>(pixy_->Image(0)));
      cv::Mat bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      cv::imwrite(std::string(dir) + "/pixy_" + std::to_string(static_cast<int>(x * 100)) + "_" +
                      std::to_string(static_cast<int>(y * 100)) + ".png",
                  bgr);
    }
    return pixy_->blocks(0);
  }

  const std::string kScene = "models/testing/bupimo_forager.xml";
  ModelPtr m_;
  DataPtr d_;
  SceneConfig sc_;
  ControllerParams params_;
  std::unique_ptr<PixyCamera> pixy_;
};

TEST_F(PixyCameraTest, APuckAheadIsOneBlockAtTheFrameCentre) {
  // Columns follow the fields of view: 100 rows x tan(37.5) / tan(23.5) = 176.
  EXPECT_EQ(pixy_->columns(), 176);
  for (double ahead : {0.12, 0.2, 0.3}) {
    const auto& blocks = Look(ahead, 0);
    ASSERT_EQ(blocks.size(), 1u) << ahead << " m";
    EXPECT_EQ(blocks[0].signature, params_.behaviour.pixy_puck_signature);
    EXPECT_NEAR(blocks[0].x, FORAGER_PIXY_FRAME_WIDTH / 2, 4) << ahead << " m";
    EXPECT_GT(blocks[0].width, 0);
    EXPECT_GT(blocks[0].height, 0);
  }
  // Nearer, lower in the frame and larger.
  const forager_pixy_block near = Look(0.12, 0)[0];
  const forager_pixy_block far = Look(0.3, 0)[0];
  EXPECT_GT(near.y, far.y);
  EXPECT_GT(near.width, far.width);
}

TEST_F(PixyCameraTest, ThePuckShowsOnItsOwnSideOfTheFrame) {
  // x grows to the robot's right (the Pixy looks forwards, not mirrored): a puck to the left
  // is left of the centre, where the controller's PickUp turns left for it.
  const auto left = Look(0.2, 0.06);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_LT(left[0].x, FORAGER_PIXY_FRAME_WIDTH / 2 - params_.behaviour.pixy_centre_tolerance);
  const auto right = Look(0.2, -0.06);
  ASSERT_EQ(right.size(), 1u);
  EXPECT_GT(right[0].x, FORAGER_PIXY_FRAME_WIDTH / 2 + params_.behaviour.pixy_centre_tolerance);
  // Beyond the fields of view: nothing.
  EXPECT_TRUE(Look(0.1, 0.3).empty());
  EXPECT_TRUE(Look(0, 0, /*puck=*/false).empty());
}

// 9 cm ahead of the robot's centre (its far edge 11 cm: the doughnut sees the floor from 14 cm
// out and a puck's top from about 12 cm) the puck lies in the Bubblescope's blind spot: the
// Bupimo's own vision finds no puck in its doughnut image, and the Pixy a centred block. At
// 35 cm both see it.
TEST_F(PixyCameraTest, ItSeesThePuckInTheBubblescopesBlindSpot) {
  std::string error;
  auto renderer =
      SphericalRenderer::Create(m_.get(), {sc_.robots[0].name}, SceneCameraConfig(sc_), &error);
  ASSERT_TRUE(renderer) << error;
  VisionParams vp = params_.vision;
  vp.geometry = CameraGeometry(renderer->map().config(), ProfileKind::kBupimo);
  Vision vision(vp);
  const auto blocks = Look(0.09, 0);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_NEAR(blocks[0].x, FORAGER_PIXY_FRAME_WIDTH / 2, 4);
  ASSERT_TRUE(renderer->Render(m_.get(), d_.get(), &error)) << error;
  const cv::Mat img(renderer->height(), renderer->width(), CV_8UC3,
                    const_cast<uint8_t*>(renderer->Image(0)));
  Percept p;
  ASSERT_TRUE(vision.Perceive(img, PixelOrder::kRgb, &p, &error)) << error;
  const auto pucks = [&](const Percept& p) {
    const auto it = p.blobs.find(params_.behaviour.puck_colour);
    return it == p.blobs.end() ? size_t{0} : it->second.size();
  };
  EXPECT_EQ(pucks(p), 0u) << PerceptToJson(p).dump();
  Look(0.35, 0);
  ASSERT_TRUE(renderer->Render(m_.get(), d_.get(), &error)) << error;
  ASSERT_TRUE(vision.Perceive(img, PixelOrder::kRgb, &p, &error)) << error;
  EXPECT_EQ(pucks(p), 1u) << PerceptToJson(p).dump();
  EXPECT_EQ(pixy_->blocks(0).size(), 1u);
}

}  // namespace
}  // namespace forager
