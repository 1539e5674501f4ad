// Tests of the spherical camera (plugin/include/forager/spherical_renderer.h) through EGL:
// golden geometry of coloured boxes around a robot, face selection, own-body handling,
// culling, determinism and bad configurations. They need an EGL display: Mesa's surfaceless
// platform (llvmpipe) is enough, no GPU. When none can be created the tests fail, loudly.
#include "forager/spherical_renderer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "forager/egl_context.h"
#include "forager/mujoco_util.h"
#include "forager/scene_config.h"
#include "forager/spherical_map.h"
#include "forager/vision.h"

namespace forager {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Any MuJoCo warning or error fails the test.
void FailOnWarning(const char* msg) { ADD_FAILURE() << "MuJoCo warning: " << msg; }
void AbortOnError(const char* msg) {
  std::fprintf(stderr, "MuJoCo error: %s\n", msg);
  std::abort();
}

// A robot `bot_0` (blue chassis, black orb around its eye at 10 cm, green prop ahead and
// below the eye), turned by `yaw_deg`, at the origin; a red mocap box `target` of half size
// `half` m that tests move around; `extra` goes into the worldbody. No floor unless asked:
// the background stays black, so the target is easy to find.
std::string Scene(double yaw_deg, double half = 0.05, const std::string& extra = "") {
  std::ostringstream xml;
  xml << R"(<mujoco model="camera_test">
  <visual>
    <global offwidth="64" offheight="64"/>
    <quality shadowsize="0" offsamples="0"/>
    <headlight ambient="1 1 1" diffuse="0 0 0" specular="0 0 0"/>
  </visual>
  <worldbody>
    <body name="bot_0" pos="0 0 0" euler="0 0 )"
      << yaw_deg << R"(" >
      <freejoint name="bot_0_root"/>
      <geom name="bot_0_chassis" type="box" size="0.05 0.05 0.03" pos="0 0 0.04" rgba="0 0 1 1"/>
      <geom name="bot_0_orb" type="sphere" size="0.015" pos="0 0 0.1" rgba="0.1 0.1 0.1 1"
            contype="0" conaffinity="0"/>
      <geom name="bot_0_prop" type="box" size="0.01 0.02 0.01" pos="0.07 0 0.06" rgba="0 1 0 1"
            contype="0" conaffinity="0"/>
      <site name="bot_0_eye" pos="0 0 0.1"/>
    </body>
    <body name="target" mocap="true" pos="1 0 0.1">
      <geom name="target" type="box" size=")"
      << half << " " << half << " " << half << R"(" rgba="1 0 0 1" contype="0" conaffinity="0"/>
    </body>
    )" << extra
      << R"(
  </worldbody>
  <option gravity="0 0 0"/>
</mujoco>)";
  return xml.str();
}

Eigen::Vector3d Dir(double az_deg, double el_deg) {
  return Eigen::Vector3d(std::cos(el_deg * kDeg) * std::cos(az_deg * kDeg),
                         std::cos(el_deg * kDeg) * std::sin(az_deg * kDeg),
                         std::sin(el_deg * kDeg));
}

struct ColourPixels {
  int count = 0;
  double col = 0, row = 0;
  int min_row = 1 << 30, max_row = -1;
};

// The pixels of one colour (channel `c` high, the others low); columns unwrapped around
// `near_col` so that a blob across the seam has one centroid.
ColourPixels FindColour(const uint8_t* img, int w, int h, int c, double near_col) {
  ColourPixels b;
  for (int r = 0; r < h; ++r) {
    for (int x = 0; x < w; ++x) {
      const uint8_t* p = img + 3 * (static_cast<size_t>(r) * w + x);
      bool hit = p[c] > 128;
      for (int k = 0; k < 3; ++k) hit = hit && (k == c || p[k] < 64);
      if (!hit) continue;
      double cc = x + 0.5;
      if (cc - near_col > w / 2.0) cc -= w;
      if (near_col - cc > w / 2.0) cc += w;
      b.col += cc, b.row += r + 0.5, ++b.count;
      b.min_row = std::min(b.min_row, r), b.max_row = std::max(b.max_row, r);
    }
  }
  if (b.count) b.col /= b.count, b.row /= b.count;
  return b;
}

class SphericalRendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mju_user_warning = FailOnWarning;
    mju_user_error = AbortOnError;
  }
  void TearDown() override {
    mju_user_warning = nullptr;
    mju_user_error = nullptr;
  }

  // Compiles `xml`, creates the renderer for `robots`; fails the test on any problem.
  void Make(const std::string& xml, const CameraConfig& config,
            const std::vector<std::string>& robots = {"bot_0"}) {
    std::string error;
    m_ = LoadModelFromString(xml, "camera_test", &error, ::testing::TempDir());
    ASSERT_TRUE(m_) << error;
    d_.reset(mj_makeData(m_.get()));
    renderer_ = SphericalRenderer::Create(m_.get(), robots, config, &error);
    ASSERT_TRUE(renderer_) << error;
  }

  // A second renderer of bot_0 in the same model, its faces drawn by mjr_render (the batched
  // renderer's reference); fails the test if it cannot be made.
  void MakeMjrRenderer(std::unique_ptr<SphericalRenderer>* other) {
    CameraConfig mujoco;
    mujoco.batched = false;
    std::string error;
    *other = SphericalRenderer::Create(m_.get(), {"bot_0"}, mujoco, &error);
    ASSERT_TRUE(*other) << error;
  }

  // Puts the target `dist` m from bot_0's eye along (az, el) in the robot's frame, renders.
  void PlaceAndRender(double yaw_deg, double az, double el, double dist = 1.0) {
    const Eigen::Vector3d eye(0, 0, 0.1);
    const Eigen::Vector3d p = eye + dist * Dir(az + yaw_deg, el);
    for (int i = 0; i < 3; ++i) d_->mocap_pos[i] = p[i];
    // Turned to face the eye, so that its outline is the same seen from any direction.
    const double a = (az + yaw_deg) * kDeg, e = -el * kDeg;
    const mjtNum yaw_q[4] = {std::cos(a / 2), 0, 0, std::sin(a / 2)};
    const mjtNum pitch_q[4] = {std::cos(e / 2), 0, std::sin(e / 2), 0};
    mju_mulQuat(d_->mocap_quat, yaw_q, pitch_q);
    mj_forward(m_.get(), d_.get());
    std::string error;
    ASSERT_TRUE(renderer_->Render(m_.get(), d_.get(), &error)) << error;
  }

  ModelPtr m_;
  DataPtr d_;
  std::unique_ptr<SphericalRenderer> renderer_;
};

TEST_F(SphericalRendererTest, ContextIsCreatedHeadless) {
  std::string error;
  auto egl = EglContext::Create(&error);
  ASSERT_TRUE(egl) << error;
  EXPECT_NE(egl->description().find("OpenGL"), std::string::npos) << egl->description();
  std::printf("EGL: %s\n", egl->description().c_str());
}

// A red box at a known azimuth and elevation shows at the expected pixel, within 2 px, on both
// sides (mirrored), at 0, +-90, 180 (the seam) and on face edges (+-45, 135), the robot turned.
class GoldenGeometryTest : public SphericalRendererTest,
                           public ::testing::WithParamInterface<std::tuple<double, double>> {};

TEST_P(GoldenGeometryTest, BoxAppearsAtItsAzimuthAndElevation) {
  const auto [az, el] = GetParam();
  const double yaw = 30;
  ASSERT_NO_FATAL_FAILURE(Make(Scene(yaw, 0.03), CameraConfig{}));
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(yaw, az, el));
  SphericalMapConfig mc;  // the same defaults: 512 x 256, 360 x 60, mirrored
  double want_col, want_row;
  ASSERT_TRUE(DirectionToOutputPixel(mc, Dir(az, el), &want_col, &want_row));
  const ColourPixels b = FindColour(renderer_->Image(0), 512, 256, 0, want_col);
  ASSERT_GT(b.count, 0) << "target not seen";
  EXPECT_NEAR(b.col, want_col, 2.0);
  EXPECT_NEAR(b.row, want_row, 2.0);
  // 6 cm at 1 m is 3.4 degrees: ~4.9 px wide, ~14.7 px tall (more at the face corners).
  EXPECT_GT(b.count, 40);
  EXPECT_LT(b.count, 160);
}

INSTANTIATE_TEST_SUITE_P(AroundTheRobot, GoldenGeometryTest,
                         ::testing::Combine(::testing::Values(0.0, 20.0, -20.0, 45.0, -45.0, 90.0,
                                                              -90.0, 135.0, 180.0),
                                            ::testing::Values(0.0, 14.0, -18.0)));

// Rendered behind the robot, the target straddles the image's seam; the controller's vision
// sees one red blob there, straight behind (bearing +-pi), not two half blobs.
TEST_F(SphericalRendererTest, TheVisionSeesATargetOnTheSeamAsOneBlob) {
  ASSERT_NO_FATAL_FAILURE(Make(Scene(0, 0.05), CameraConfig{}));
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, 180, 0));
  const ColourPixels px = FindColour(renderer_->Image(0), 512, 256, 0, 0);
  ASSERT_GT(px.count, 0);
  ASSERT_LT(std::abs(px.col), 2.0) << "the test needs the target on the seam";
  Vision vision{VisionParams(ProfileKind::kSimbot)};
  const cv::Mat image(256, 512, CV_8UC3, const_cast<uint8_t*>(renderer_->Image(0)));
  Percept p;
  std::string error;
  ASSERT_TRUE(vision.Perceive(image, PixelOrder::kRgb, &p, &error)) << error;
  ASSERT_EQ(p.blobs["puck"].size(), 1u);
  EXPECT_NEAR(std::abs(p.blobs["puck"][0].bearing), kPi, 0.03);
}

TEST_F(SphericalRendererTest, MirroredRightSideOnTheLeft) {
  ASSERT_NO_FATAL_FAILURE(Make(Scene(0), CameraConfig{}));
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, -60, 0));  // on the robot's right
  ColourPixels b = FindColour(renderer_->Image(0), 512, 256, 0, 128);
  ASSERT_GT(b.count, 0);
  EXPECT_LT(b.col, 256);
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, 60, 0));  // on its left
  b = FindColour(renderer_->Image(0), 512, 256, 0, 384);
  ASSERT_GT(b.count, 0);
  EXPECT_GT(b.col, 256);
}

TEST_F(SphericalRendererTest, NoSeamGapAcrossFaceEdges) {
  // A 16 cm box facing the eye from 1 m spans 9.1 degrees: 12.9 x 38.9 output pixels, inside a
  // face (20, 0) as much as across a face edge (+-45, +-135) or the image's seam (180).
  ASSERT_NO_FATAL_FAILURE(Make(Scene(0, 0.08), CameraConfig{}));
  const double span = 2 * std::atan(0.08 / (1 - 0.08)) / kDeg;
  const double want_count = (span * 512 / 360) * (span * 256 / 60);
  for (double az : {20.0, 45.0, -45.0, 135.0, -135.0, 180.0}) {
    ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, az, 0));
    double want_col, want_row;
    ASSERT_TRUE(DirectionToOutputPixel(SphericalMapConfig{}, Dir(az, 0), &want_col, &want_row));
    const ColourPixels edge = FindColour(renderer_->Image(0), 512, 256, 0, want_col);
    // Nearest sampling of 128 px faces quantises each edge to a face pixel (up to 1.3 output
    // pixels at a face's centre): +-25 %. A missing half or a gap at the seam is far more.
    EXPECT_NEAR(edge.count, want_count, 0.25 * want_count) << "azimuth " << az;
    if (std::getenv("FORAGER_TEST_DUMP")) {
      FILE* f = std::fopen((std::string(std::getenv("FORAGER_TEST_DUMP")) + "/az" +
                            std::to_string(static_cast<int>(az)) + ".ppm")
                               .c_str(),
                           "wb");
      std::fprintf(f, "P6 512 256 255\n");
      std::fwrite(renderer_->Image(0), 1, 512 * 256 * 3, f);
      std::fclose(f);
    }
    // Every row of the blob's middle is one unbroken run of columns.
    const uint8_t* img = renderer_->Image(0);
    const int row = static_cast<int>(edge.row);
    int runs = 0;
    for (int x = 0; x < 512; ++x) {
      const bool on = img[3 * (row * 512 + x)] > 128;
      const bool prev = img[3 * (row * 512 + (x + 511) % 512)] > 128;
      runs += on && !prev;
    }
    EXPECT_EQ(runs, 1) << "azimuth " << az;
  }
}

TEST_F(SphericalRendererTest, OutputSizeAndFieldOfViewFollowTheConfiguration) {
  CameraConfig c;
  c.width = 300;
  c.height = 90;
  c.hfov_deg = 180;
  c.vfov_deg = 45;
  c.face_size = 96;
  ASSERT_NO_FATAL_FAILURE(Make(Scene(0, 0.03), c));
  EXPECT_EQ(renderer_->width(), 300);
  EXPECT_EQ(renderer_->height(), 90);
  SphericalMapConfig mc;
  mc.width = 300, mc.height = 90, mc.hfov_deg = 180, mc.vfov_deg = 45, mc.face_size = 96;
  for (auto [az, el] : {std::pair{70.0, 10.0}, {-80.0, -15.0}, {0.0, 0.0}}) {
    ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, az, el));
    double want_col, want_row;
    ASSERT_TRUE(DirectionToOutputPixel(mc, Dir(az, el), &want_col, &want_row));
    const ColourPixels b = FindColour(renderer_->Image(0), 300, 90, 0, want_col);
    ASSERT_GT(b.count, 0) << az << " " << el;
    EXPECT_NEAR(b.col, want_col, 2.0);
    EXPECT_NEAR(b.row, want_row, 2.0);
  }
  // Behind the robot is outside a 180-degree field of view: the back face is not drawn.
  EXPECT_FALSE(renderer_->map().RequiredFaces()[static_cast<int>(CubeFace::kBack)]);
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, 180, 0));
  EXPECT_EQ(FindColour(renderer_->Image(0), 300, 90, 0, 0).count, 0);
}

TEST_F(SphericalRendererTest, SixtyDegreesRendersFourFacesPerRobot) {
  ASSERT_NO_FATAL_FAILURE(Make(Scene(0), CameraConfig{}));
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, 0, 0));
  EXPECT_EQ(renderer_->last_timing().faces, 4);
}

TEST_F(SphericalRendererTest, ConfigNeedingTheTopFaceRendersIt) {
  CameraConfig c;
  c.vfov_deg = 150;
  ASSERT_NO_FATAL_FAILURE(Make(Scene(0, 0.03), c));
  ASSERT_TRUE(renderer_->map().RequiredFaces()[static_cast<int>(CubeFace::kUp)]);
  // Straight up is only on the top face; 60 degrees below is on the bottom face.
  SphericalMapConfig mc;
  mc.vfov_deg = 150;
  for (double el : {70.0, 55.0, -60.0}) {
    ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, 30, el));
    EXPECT_EQ(renderer_->last_timing().faces, 6);
    double want_col, want_row;
    ASSERT_TRUE(DirectionToOutputPixel(mc, Dir(30, el), &want_col, &want_row));
    const ColourPixels b = FindColour(renderer_->Image(0), 512, 256, 0, want_col);
    ASSERT_GT(b.count, 0) << "elevation " << el;
    EXPECT_NEAR(b.row, want_row, 2.0) << "elevation " << el;
    // Columns stretch near the pole: only check the column away from it.
    if (std::abs(el) < 65) {
      EXPECT_NEAR(b.col, want_col, 3.0) << "elevation " << el;
    }
  }
}

TEST_F(SphericalRendererTest, SameStateGivesTheSameImage) {
  const std::string extra = R"(
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.5 0.5 0.5 1"/>
    <geom name="post" type="cylinder" size="0.05 0.2" pos="-1 0.5 0.2" rgba="0 1 1 1"/>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>)";
  ASSERT_NO_FATAL_FAILURE(Make(Scene(10, 0.05, extra), CameraConfig{}));
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(10, 40, -5));
  const std::vector<uint8_t> first(renderer_->Image(0), renderer_->Image(0) + 512 * 256 * 3);
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(10, 40, -5));
  const std::vector<uint8_t> second(renderer_->Image(0), renderer_->Image(0) + 512 * 256 * 3);
  EXPECT_TRUE(first == second);
  // A fresh renderer agrees too.
  std::string error;
  auto other = SphericalRenderer::Create(m_.get(), {"bot_0"}, CameraConfig{}, &error);
  ASSERT_TRUE(other) << error;
  ASSERT_TRUE(other->Render(m_.get(), d_.get(), &error)) << error;
  EXPECT_TRUE(std::equal(first.begin(), first.end(), other->Image(0)));
}

TEST_F(SphericalRendererTest, OwnOrbAndChassisHiddenPropVisible) {
  ASSERT_NO_FATAL_FAILURE(Make(Scene(0), CameraConfig{}));
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, 90, 0, 3.0));
  const uint8_t* img = renderer_->Image(0);
  // No blue (chassis) and no orb grey: the eye sits inside the orb, which would fill the image.
  EXPECT_EQ(FindColour(img, 512, 256, 2, 256).count, 0);
  int grey = 0;
  for (size_t i = 0; i < 512 * 256 * 3; i += 3) grey += img[i] > 10 && img[i] == img[i + 1];
  EXPECT_EQ(grey, 0);
  // The prop, 7 cm ahead and 4 cm below the eye: green, centred on the middle column, low.
  const ColourPixels prop = FindColour(img, 512, 256, 1, 256);
  ASSERT_GT(prop.count, 0);
  EXPECT_NEAR(prop.col, 256, 2);
  EXPECT_GT(prop.row, 128 + 40);
  // The target far to the left (mirrored: right half) is still seen.
  EXPECT_GT(FindColour(img, 512, 256, 0, 384).count, 0);
}

TEST_F(SphericalRendererTest, HeldPuckInFrontShowsLowInTheMiddle) {
  // A 3 cm "puck" (not the robot's own geom) just past the prop, 5 cm below the eye.
  ASSERT_NO_FATAL_FAILURE(Make(Scene(0, 0.015), CameraConfig{}));
  const double el = std::atan2(-0.05, 0.11) / kDeg;
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, 0, el, std::hypot(0.05, 0.11)));
  const ColourPixels puck = FindColour(renderer_->Image(0), 512, 256, 0, 256);
  ASSERT_GT(puck.count, 50);
  EXPECT_NEAR(puck.col, 256, 2);
  EXPECT_GT(puck.row, 128 + 64);  // in the lower quarter of the image
}

TEST_F(SphericalRendererTest, OtherRobotsAreSeenWholeAndEachRobotGetsItsOwnImage) {
  const std::string bot1 = R"(
    <body name="bot_1" pos="0.6 0 0">
      <freejoint/>
      <geom name="bot_1_chassis" type="box" size="0.05 0.05 0.03" pos="0 0 0.04" rgba="0 0 1 1"/>
      <geom name="bot_1_orb" type="sphere" size="0.015" pos="0 0 0.1" rgba="0.1 0.1 0.1 1"/>
      <site name="bot_1_eye" pos="0 0 0.1"/>
    </body>)";
  ASSERT_NO_FATAL_FAILURE(Make(Scene(0, 0.05, bot1), CameraConfig{}, {"bot_0", "bot_1"}));
  // The target behind bot_1 as seen from bot_0 (azimuth 0 at 1.5 m), so in front of it too.
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, 0, 0, 1.5));
  EXPECT_EQ(renderer_->last_timing().faces, 8);
  // bot_0 sees bot_1's blue chassis ahead, below the horizon.
  const ColourPixels chassis = FindColour(renderer_->Image(0), 512, 256, 2, 256);
  ASSERT_GT(chassis.count, 0);
  EXPECT_NEAR(chassis.col, 256, 3);
  EXPECT_GT(chassis.row, 128);
  // bot_1 sees bot_0's chassis behind it (columns 0 / 511) and not its own.
  const ColourPixels behind = FindColour(renderer_->Image(1), 512, 256, 2, 0);
  ASSERT_GT(behind.count, 0);
  EXPECT_NEAR(behind.col, 0, 3);
  // bot_1 sees the target ahead, 0.9 m away: bigger than bot_0 sees it from 1.5 m.
  const ColourPixels near_view = FindColour(renderer_->Image(1), 512, 256, 0, 256);
  const ColourPixels far_view = FindColour(renderer_->Image(0), 512, 256, 0, 256);
  EXPECT_GT(near_view.count, far_view.count);
}

TEST_F(SphericalRendererTest, CullingChangesNothingVisible) {
  // Many boxes all around, some beyond a far of 3 m, with a floor and walls.
  std::ostringstream extra;
  extra << R"(<geom name="floor" type="plane" size="4 4 0.1" rgba="0.5 0.5 0.5 1"/>)";
  for (int i = 0; i < 40; ++i) {
    const double a = i * 0.7, r = 0.3 + 0.07 * i;
    extra << "<geom name=\"b" << i << "\" type=\"box\" size=\"0.03 0.05 0.04\" pos=\""
          << r * std::cos(a) << " " << r * std::sin(a) << " 0.04\" euler=\"0 0 " << a
          << "\" rgba=\"" << (i % 3) / 2.0 << " " << (i % 5) / 4.0 << " 0.7 1\"/>";
  }
  extra << R"(<geom name="wall" type="box" size="0.02 3 0.1" pos="2.5 0 0.1" rgba="1 1 1 1"/>)";
  CameraConfig culled;
  culled.far = 10;
  ASSERT_NO_FATAL_FAILURE(Make(Scene(25, 0.05, extra.str()), culled));
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(25, 100, 5));
  const int drawn = renderer_->last_timing().geoms_drawn;
  const std::vector<uint8_t> with(renderer_->Image(0), renderer_->Image(0) + 512 * 256 * 3);

  CameraConfig plain = culled;
  plain.cull = false;
  std::string error;
  auto unculled = SphericalRenderer::Create(m_.get(), {"bot_0"}, plain, &error);
  ASSERT_TRUE(unculled) << error;
  ASSERT_TRUE(unculled->Render(m_.get(), d_.get(), &error)) << error;
  // Culling left geoms out of faces...
  EXPECT_LT(drawn, unculled->last_timing().geoms_drawn * 0.6);
  // ...but none that shows: the same image, give or take the odd edge pixel.
  int differ = 0;
  for (size_t i = 0; i < with.size(); i += 3) {
    differ += std::memcmp(with.data() + i, unculled->Image(0) + i, 3) != 0;
  }
  EXPECT_LE(differ, 20);
}

TEST_F(SphericalRendererTest, FarGeomsAreLeftOut) {
  CameraConfig c;
  c.far = 3.0;
  ASSERT_NO_FATAL_FAILURE(Make(Scene(0), c));
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, 10, 0, 2.5));
  EXPECT_GT(FindColour(renderer_->Image(0), 512, 256, 0, 270).count, 0);
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, 10, 0, 3.5));
  EXPECT_EQ(FindColour(renderer_->Image(0), 512, 256, 0, 270).count, 0);
}

TEST_F(SphericalRendererTest, BadConfigurationIsRefusedWithAClearMessage) {
  std::string error;
  m_ = LoadModelFromString(Scene(0), "camera_test", &error, ::testing::TempDir());
  ASSERT_TRUE(m_) << error;
  struct Case {
    CameraConfig config;
    std::vector<std::string> robots;
    std::string expect;
  };
  std::vector<Case> cases;
  CameraConfig c;
  c.width = 0;
  cases.push_back({c, {"bot_0"}, "width"});
  c = CameraConfig{};
  c.face_size = 0;
  cases.push_back({c, {"bot_0"}, "face_size"});
  c = CameraConfig{};
  c.hfov_deg = 400;
  cases.push_back({c, {"bot_0"}, "hfov"});
  c = CameraConfig{};
  c.vfov_deg = 180;
  cases.push_back({c, {"bot_0"}, "vfov"});
  c = CameraConfig{};
  c.far = 0;
  cases.push_back({c, {"bot_0"}, "far"});
  c = CameraConfig{};
  c.mesh_stacks = 1;  // MuJoCo draws no sphere or cylinder at one stack
  cases.push_back({c, {"bot_0"}, "tessellation"});
  cases.push_back({CameraConfig{}, {"target"}, "robot 'target' has no eye site 'target_eye'"});
  cases.push_back({CameraConfig{}, {}, "no camera robots"});
  for (const Case& k : cases) {
    error.clear();
    EXPECT_FALSE(SphericalRenderer::Create(m_.get(), k.robots, k.config, &error));
    EXPECT_NE(error.find(k.expect), std::string::npos) << error;
  }
}

// The process's resident size, bytes (/proc/self/statm).
long ResidentBytes() {
  long pages = 0, resident = 0;
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr || std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = -1;
  if (f != nullptr) std::fclose(f);
  return resident * sysconf(_SC_PAGESIZE);
}

// Issue 17: every renderer made, used and destroyed in one process cost 12 kB of resident memory
// for good (llvmpipe's compiled shader code of a GL context per renderer, never given back).
// Renderers now share their thread's context. Judged by the least growth over three stretches
// of 25 cycles after a warm-up, so that one-off steps of the heap (under load, in up to two of
// the stretches) cannot fail it and a leak of more than 4 kB a cycle cannot pass it (a renderer
// leaked whole keeps 2.1 MB a cycle).
TEST_F(SphericalRendererTest, MakingRenderersAgainAndAgainDoesNotGrowTheProcess) {
  const std::string xml =
      Scene(0, 0.05, R"(<geom name="floor" type="plane" size="2 2 0.1" rgba="0.5 0.5 0.5 1"/>)");
  std::string error;
  m_ = LoadModelFromString(xml, "camera_test", &error, ::testing::TempDir());
  ASSERT_TRUE(m_) << error;
  d_.reset(mj_makeData(m_.get()));
  mj_forward(m_.get(), d_.get());
  CameraConfig config;
  config.width = 128;
  config.height = 64;
  config.face_size = 32;
  auto cycle = [&] {
    auto r = SphericalRenderer::Create(m_.get(), {"bot_0"}, config, &error);
    ASSERT_TRUE(r) << error;
    ASSERT_TRUE(r->Render(m_.get(), d_.get(), &error)) << error;
  };
  constexpr int kWarmUp = 10, kStretch = 25, kStretches = 3;
  std::vector<long> resident;
  for (int i = 0; i < kWarmUp + kStretches * kStretch; ++i) {
    if (i >= kWarmUp && (i - kWarmUp) % kStretch == 0) resident.push_back(ResidentBytes());
    cycle();
    if (HasFatalFailure()) return;
  }
  resident.push_back(ResidentBytes());
  long least = 1L << 62;
  std::printf("resident growth over %d cycles:", kStretch);
  for (int k = 0; k < kStretches; ++k) {
    const long grown = resident[k + 1] - resident[k];
    std::printf(" %ld", grown);
    least = std::min(least, grown);
  }
  std::printf(" bytes\n");
  EXPECT_LT(least, 4096L * kStretch)
      << "every renderer cycle keeps about " << least / kStretch << " bytes";
}

TEST_F(SphericalRendererTest, FaceAtlasHoldsEveryRobotsTile) {
  const std::string bot1 = R"(
    <body name="bot_1" pos="0 1 0">
      <freejoint/>
      <geom name="bot_1_orb" type="sphere" size="0.015" pos="0 0 0.1" rgba="0.1 0.1 0.1 1"/>
      <site name="bot_1_eye" pos="0 0 0.1"/>
    </body>)";
  ASSERT_NO_FATAL_FAILURE(Make(Scene(0, 0.05, bot1), CameraConfig{}, {"bot_0", "bot_1"}));
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(0, 0, 0));
  const std::vector<uint8_t> atlas = renderer_->FaceAtlas();
  ASSERT_EQ(atlas.size(),
            static_cast<size_t>(renderer_->atlas_width()) * renderer_->atlas_height() * 3);
  // The front window of bot_0's tile sees the target in its middle.
  int tx, ty;
  renderer_->AtlasTileOrigin(0, &tx, &ty);
  const FaceWindow& front = renderer_->map().faces()[0];
  ASSERT_EQ(front.face, CubeFace::kFront);
  const int cx = tx + front.tile_x + front.width / 2, cy = ty + front.tile_y + front.height / 2;
  const uint8_t* p = atlas.data() + 3 * (static_cast<size_t>(cy) * renderer_->atlas_width() + cx);
  EXPECT_GT(p[0], 128);
  EXPECT_LT(p[1], 64);
}

// Whether the pixel at (row, col) of 512 x 256 RGB image `a` has its colour within 2 pixels
// of the same place in `b`: a silhouette that moved by a pixel, not a different image.
bool ColourNearby(const uint8_t* a, const uint8_t* b, int row, int col) {
  const uint8_t* px = a + 3 * (static_cast<size_t>(row) * 512 + col);
  for (int dr = -2; dr <= 2; ++dr) {
    for (int dc = -2; dc <= 2; ++dc) {
      const int r = row + dr, c = (col + dc + 512) % 512;
      if (r < 0 || r >= 256) continue;
      if (std::memcmp(px, b + 3 * (static_cast<size_t>(r) * 512 + c), 3) == 0) return true;
    }
  }
  return false;
}

// Both 512 x 256 RGB images perceived by `vision`: the same blobs per colour (counting them
// into *blobs, the largest centre shift into *worst_shift), the same obstacle regions and
// gripper.
void ExpectSamePercepts(Vision* vision, const uint8_t* ia, const uint8_t* ib, int* blobs,
                        double* worst_shift) {
  std::string error;
  Percept pa, pb;
  const cv::Mat ma(256, 512, CV_8UC3, const_cast<uint8_t*>(ia));
  const cv::Mat mb(256, 512, CV_8UC3, const_cast<uint8_t*>(ib));
  ASSERT_TRUE(vision->Perceive(ma, PixelOrder::kRgb, &pa, &error)) << error;
  ASSERT_TRUE(vision->Perceive(mb, PixelOrder::kRgb, &pb, &error)) << error;
  for (const auto& [colour, list] : pb.blobs) {
    const auto it = pa.blobs.find(colour);
    ASSERT_EQ(it == pa.blobs.end() ? 0u : it->second.size(), list.size()) << colour;
    for (size_t k = 0; k < list.size(); ++k, ++*blobs) {
      *worst_shift = std::max({*worst_shift, std::abs(it->second[k].x - list[k].x),
                               std::abs(it->second[k].y - list[k].y)});
    }
  }
  EXPECT_EQ(pa.can_move_forwards, pb.can_move_forwards);
  EXPECT_EQ(pa.can_turn_left, pb.can_turn_left);
  EXPECT_EQ(pa.can_turn_right, pb.can_turn_right);
  EXPECT_EQ(pa.gripper_filled, pb.gripper_filled);
}

// Two renderers of one of the thesis scenes for comparing their images over many poses of the
// swarm: `a` with the scene's own camera configuration, `b` with `change` applied to it.
struct TwoRenderers {
  ModelPtr m;
  DataPtr d;
  SceneConfig sc;
  CameraConfig a_config, b_config;
  std::unique_ptr<SphericalRenderer> a, b;
  uint64_t lcg = 0;

  void Make(const std::string& scene_file, uint64_t seed,
            const std::function<void(CameraConfig*)>& change) {
    const std::string scene = std::string(FORAGER_SOURCE_DIR) + "/models/" + scene_file;
    std::string error;
    m = LoadModel(scene, &error);
    ASSERT_TRUE(m) << error;
    ASSERT_TRUE(ReadSceneConfig(m.get(), scene, &sc, &error)) << error;
    d.reset(mj_makeData(m.get()));
    std::vector<std::string> names;
    for (const RobotSpec& r : sc.robots) names.push_back(r.name);
    a_config = SceneCameraConfig(sc);
    b_config = a_config;
    change(&b_config);
    a = SphericalRenderer::Create(m.get(), names, a_config, &error);
    ASSERT_TRUE(a) << error;
    b = SphericalRenderer::Create(m.get(), names, b_config, &error);
    ASSERT_TRUE(b) << error;
    lcg = seed;
  }
  // Pose 0 is the scene's start; every later one scatters the robots over the 5 m arena, each
  // at a random place and heading (a fixed generator: the same poses on every machine). Then
  // both renderers draw it.
  void PoseAndRender(int pose) {
    const auto uniform = [this](double lo, double hi) {
      lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
      return lo + (hi - lo) * static_cast<double>(lcg >> 11) / 9007199254740992.0;
    };
    if (pose > 0) {
      for (const RobotSpec& r : sc.robots) {
        d->qpos[r.qpos_adr] = uniform(-2.3, 2.3);
        d->qpos[r.qpos_adr + 1] = uniform(-2.3, 2.3);
        d->qpos[r.qpos_adr + 2] = uniform(-kPi, kPi);
      }
    }
    mj_forward(m.get(), d.get());
    std::string error;
    ASSERT_TRUE(a->Render(m.get(), d.get(), &error)) << error;
    ASSERT_TRUE(b->Render(m.get(), d.get(), &error)) << error;
  }
};

// The thesis scenes' floor is filled in after the readback instead of drawn in every face
// (CameraConfig::ground_as_background): the same images, but for pixels within 4 rows (1 deg)
// of the horizon, and the same percepts, over many poses of the swarm.
TEST(SphericalRendererGroundTest, FillingTheGroundInGivesTheSameImagesAndPercepts) {
  mju_user_warning = FailOnWarning;
  mju_user_error = AbortOnError;
  TwoRenderers t;
  ASSERT_NO_FATAL_FAILURE(
      t.Make("thesis_hsi.xml", 7, [](CameraConfig* c) { c->ground_as_background = false; }));
  ASSERT_TRUE(t.a_config.ground_as_background) << "the default";
  const std::unique_ptr<SphericalRenderer>& a = t.a;
  const std::unique_ptr<SphericalRenderer>& b = t.b;
  Vision vision{VisionParams(ProfileKind::kSimbot)};
  int poses = 0, differ = 0, off_horizon = 0, silhouette = 0, blobs = 0;
  double worst_shift = 0;
  for (int pose = 0; pose < 12; ++pose) {
    ASSERT_NO_FATAL_FAILURE(t.PoseAndRender(pose));
    EXPECT_EQ(a->last_timing().faces_ground_filled, a->last_timing().faces);
    EXPECT_EQ(b->last_timing().faces_ground_filled, 0);
    EXPECT_LT(a->last_timing().geoms_drawn, b->last_timing().geoms_drawn);
    for (int i = 0; i < a->num_robots(); ++i, ++poses) {
      const uint8_t* ia = a->Image(i);
      const uint8_t* ib = b->Image(i);
      for (int row = 0; row < 256; ++row) {
        for (int col = 0; col < 512; ++col) {
          const size_t k = 3 * (static_cast<size_t>(row) * 512 + col);
          if (std::memcmp(ia + k, ib + k, 3) == 0) continue;
          ++differ;
          if (std::abs(row - 127.5) <= 4) continue;
          // Away from the horizon only a geom's silhouette may differ: where the drawn floor
          // and an edge-on side face of a box meet at one pixel, either may win the depth test.
          // The filled-in image then shows the geom, whose colour the drawn image has within 2
          // pixels of the same place.
          (ColourNearby(ia, ib, row, col) ? silhouette : off_horizon) += 1;
        }
      }
      ASSERT_NO_FATAL_FAILURE(ExpectSamePercepts(&vision, ia, ib, &blobs, &worst_shift));
    }
  }
  // Near the horizon they differ where the drawn floor's huge quads, clipped by the far plane,
  // leave the odd pixel uncovered.
  std::printf(
      "%d images: %d pixels differ (%.4f %%): %d silhouette pixels of geoms, %d others "
      "farther than 4 rows from the horizon; %d blobs, largest centre shift %.3f px\n",
      poses, differ, 100.0 * differ / (poses * 512.0 * 256.0), silhouette, off_horizon, blobs,
      worst_shift);
  EXPECT_EQ(off_horizon, 0);
  EXPECT_LT(silhouette, poses * 2);
  EXPECT_LT(differ, poses * 512 * 0.5);  // at most half a row's worth per image
  EXPECT_LE(worst_shift, 1.0);
  EXPECT_GT(blobs, 20) << "the poses must show something";
  mju_user_warning = nullptr;
  mju_user_error = nullptr;
}

// A ground that is not one uniform colour (here specular under a light from above) is drawn,
// not filled in: the same image either way, and no face filled.
TEST_F(SphericalRendererTest, AShinyGroundIsDrawnNotFilledIn) {
  const std::string extra = R"(
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.5 0.5 0.5 1"/>
    <geom name="post" type="cylinder" size="0.05 0.2" pos="-1 0.5 0.2" rgba="0 1 1 1"/>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>)";
  ASSERT_NO_FATAL_FAILURE(Make(Scene(10, 0.05, extra), CameraConfig{}));
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(10, 40, -5));
  EXPECT_EQ(renderer_->last_timing().faces_ground_filled, 0);
  const std::vector<uint8_t> image(renderer_->Image(0), renderer_->Image(0) + 512 * 256 * 3);
  CameraConfig drawn;
  drawn.ground_as_background = false;
  std::string error;
  auto other = SphericalRenderer::Create(m_.get(), {"bot_0"}, drawn, &error);
  ASSERT_TRUE(other) << error;
  ASSERT_TRUE(other->Render(m_.get(), d_.get(), &error)) << error;
  EXPECT_TRUE(std::equal(image.begin(), image.end(), other->Image(0)));
}

// draw_geoms = false (the benchmark's fixed cost of a pass) draws nothing: without a ground
// plane every pixel is the clear colour, where the normal render shows the target.
TEST_F(SphericalRendererTest, WithoutGeomsEveryFaceIsEmpty) {
  const std::string extra = R"(
    <geom name="post" type="cylinder" size="0.05 0.2" pos="-1 0.5 0.2" rgba="0 1 1 1"/>)";
  ASSERT_NO_FATAL_FAILURE(Make(Scene(10, 0.05, extra), CameraConfig{}));
  CameraConfig empty;
  empty.draw_geoms = false;
  std::string error;
  auto other = SphericalRenderer::Create(m_.get(), {"bot_0"}, empty, &error);
  ASSERT_TRUE(other) << error;
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(10, 40, -5));
  ASSERT_TRUE(other->Render(m_.get(), d_.get(), &error)) << error;
  const uint8_t* full = renderer_->Image(0);
  const uint8_t* bare = other->Image(0);
  std::set<std::array<uint8_t, 3>> full_colours, bare_colours;
  for (int i = 0; i < 512 * 256; ++i) {
    full_colours.insert({full[3 * i], full[3 * i + 1], full[3 * i + 2]});
    bare_colours.insert({bare[3 * i], bare[3 * i + 1], bare[3 * i + 2]});
  }
  EXPECT_EQ(bare_colours.size(), 1u) << "an empty pass is one colour";
  EXPECT_GT(full_colours.size(), 1u) << "the normal render shows the target";
}

// Faces drawn into layers of a texture array (CameraConfig::layered) give exactly the images of
// faces drawn into one framebuffer, frame after frame as things move.
TEST_F(SphericalRendererTest, LayeredFacesGiveTheImagesOfOneFramebuffer) {
  const std::string extra = R"(
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.5 0.5 0.5 1"/>
    <geom name="post" type="cylinder" size="0.05 0.2" pos="-1 0.5 0.2" rgba="0 1 1 1"/>)";
  CameraConfig layered;
  ASSERT_TRUE(layered.layered) << "the default";
  ASSERT_NO_FATAL_FAILURE(Make(Scene(10, 0.05, extra), layered));
  ASSERT_TRUE(renderer_->layered()) << "llvmpipe has texture arrays";
  CameraConfig single;
  single.layered = false;
  std::string error;
  auto other = SphericalRenderer::Create(m_.get(), {"bot_0"}, single, &error);
  ASSERT_TRUE(other) << error;
  EXPECT_FALSE(other->layered());
  for (double az : {40.0, 120.0, -100.0, 175.0}) {
    ASSERT_NO_FATAL_FAILURE(PlaceAndRender(10, az, -5));
    ASSERT_TRUE(other->Render(m_.get(), d_.get(), &error)) << error;
    EXPECT_TRUE(
        std::equal(renderer_->Image(0), renderer_->Image(0) + 512 * 256 * 3, other->Image(0)))
        << "target at " << az << " deg";
  }
}


// The batched renderer (CameraConfig::batched, plugin/src/batched_faces.h) draws the thesis
// scenes as mjr_render does: over the start and many scattered poses of the swarm, the images
// agree but for the odd pixel on a silhouette or a shading step of one level, and the percepts
// (blobs, obstacle regions, gripper) are the same.
class BatchedFacesTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BatchedFacesTest, GiveMuJoCosImagesAndPercepts) {
  mju_user_warning = FailOnWarning;
  mju_user_error = AbortOnError;
  TwoRenderers t;
  ASSERT_NO_FATAL_FAILURE(t.Make(GetParam(), 11, [](CameraConfig* c) { c->batched = false; }));
  ASSERT_TRUE(t.a_config.batched) << "the default";
  const std::unique_ptr<SphericalRenderer>& a = t.a;
  const std::unique_ptr<SphericalRenderer>& b = t.b;
  ASSERT_TRUE(a->batched()) << a->batched_note();
  EXPECT_FALSE(b->batched());
  Vision vision{VisionParams(ProfileKind::kSimbot)};
  int images = 0, differ = 0, far_off = 0, blobs = 0, max_level = 0;
  double worst_shift = 0;
  for (int pose = 0; pose < 12; ++pose) {
    ASSERT_NO_FATAL_FAILURE(t.PoseAndRender(pose));
    EXPECT_EQ(a->last_timing().faces_batched, a->last_timing().faces) << a->batched_fallback();
    EXPECT_EQ(b->last_timing().faces_batched, 0);
    EXPECT_EQ(a->last_timing().geoms_drawn, b->last_timing().geoms_drawn);
    for (int i = 0; i < a->num_robots(); ++i, ++images) {
      const uint8_t* ia = a->Image(i);
      const uint8_t* ib = b->Image(i);
      for (int k = 0; k < 512 * 256; ++k) {
        if (std::memcmp(ia + 3 * k, ib + 3 * k, 3) == 0) continue;
        ++differ;
        int level = 0;
        for (int c = 0; c < 3; ++c) level = std::max(level, std::abs(ia[3 * k + c] - ib[3 * k + c]));
        if (level <= 2) {
          max_level = std::max(max_level, level);
          continue;
        }
        // Otherwise only on a silhouette: the colour is within 2 pixels in the other image.
        if (!ColourNearby(ia, ib, k / 512, k % 512)) ++far_off;
      }
      ASSERT_NO_FATAL_FAILURE(ExpectSamePercepts(&vision, ia, ib, &blobs, &worst_shift));
    }
  }
  std::printf(
      "%s: %d images, %d pixels differ (%.4f %%), by at most %d levels but %d off a "
      "silhouette; %d blobs, largest centre shift %.3f px\n",
      GetParam().c_str(), images, differ, 100.0 * differ / (images * 512.0 * 256.0), max_level,
      far_off, blobs, worst_shift);
  EXPECT_EQ(far_off, 0);
  EXPECT_LT(differ, images * 512 * 0.5);
  EXPECT_LE(worst_shift, 1.0);
  EXPECT_GT(blobs, 20) << "the poses must show something";
  mju_user_warning = nullptr;
  mju_user_error = nullptr;
}

INSTANTIATE_TEST_SUITE_P(ThesisScenes, BatchedFacesTest,
                         ::testing::Values("thesis_hsi.xml", "thesis_si.xml"));

// The batched renderer's whole lighting model (a directional light with specular colour beside
// the headlight, MuJoCo's default materials' specular 0.5 and shininess 0.5) and every shape it
// draws (box, cylinder, sphere, ellipsoid, a ground plane) against mjr_render, the target
// moved round the robot: the same images but for a level of rounding in the highlights here
// and there (pow on another path than Mesa's fixed function).
TEST_F(SphericalRendererTest, BatchedFacesLightEveryShapeAsMjrRender) {
  const std::string extra = R"(
    <light name="sun" directional="true" pos="0 0 3" dir="0.3 0.2 -1" diffuse="0.6 0.6 0.6"
           specular="0.5 0.5 0.5" ambient="0.1 0.1 0.1"/>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.5 0.5 0.5 1"/>
    <geom name="post" type="cylinder" size="0.05 0.2" pos="-1 0.5 0.2" rgba="0 1 1 1"/>
    <geom name="ball" type="sphere" size="0.08" pos="0.6 -0.9 0.15" rgba="1 1 0 1"/>
    <geom name="egg" type="ellipsoid" size="0.05 0.12 0.07" pos="-0.4 -0.8 0.1"
          euler="0.3 0.2 0.5" rgba="1 0.5 0 1"/>
    <geom name="crate" type="box" size="0.1 0.06 0.08" pos="0.9 0.7 0.08" euler="0 0 0.6"
          rgba="0.6 0.2 0.8 1"/>)";
  CameraConfig batched;
  ASSERT_NO_FATAL_FAILURE(Make(Scene(10, 0.05, extra), batched));
  ASSERT_TRUE(renderer_->batched()) << renderer_->batched_note();
  std::unique_ptr<SphericalRenderer> other;
  ASSERT_NO_FATAL_FAILURE(MakeMjrRenderer(&other));
  std::string error;
  int differ = 0, beyond_two = 0, max_level = 0, lit = 0;
  for (double az : {40.0, 120.0, -100.0, 175.0, -20.0}) {
    ASSERT_NO_FATAL_FAILURE(PlaceAndRender(10, az, -5));
    EXPECT_EQ(renderer_->last_timing().faces_batched, renderer_->last_timing().faces)
        << renderer_->batched_fallback();
    ASSERT_TRUE(other->Render(m_.get(), d_.get(), &error)) << error;
    EXPECT_EQ(other->last_timing().faces_batched, 0);
    const uint8_t* a = renderer_->Image(0);
    const uint8_t* b = other->Image(0);
    for (int k = 0; k < 512 * 256 * 3; ++k) {
      const int level = std::abs(a[k] - b[k]);
      differ += level > 0;
      beyond_two += level > 2;
      max_level = std::max(max_level, level);
      lit += b[k] > 0;
    }
  }
  std::printf("%d channel values differ, %d by more than 2 levels, at most %d\n", differ,
              beyond_two, max_level);
  EXPECT_GT(lit, 5 * 512 * 256) << "the scene must be lit";
  EXPECT_EQ(beyond_two, 0);
  EXPECT_LE(max_level, 2);
  EXPECT_LT(differ, 5 * 512 * 256 * 3 / 5000) << "at most 0.02 % of channel values differ";
}

// Textured boxes (a 2D texture with texrepeat, and with texuniform) and transparent geoms (a
// cylinder in front of a sphere, both in front of an opaque wall) drawn by the batched
// renderer against mjr_render, round the robot: the same images but where a texel's edge falls
// a rounding step apart (the texture coordinates are interpolated from other clip
// coordinates), and no face falls back to mjr_render.
TEST_F(SphericalRendererTest, BatchedFacesDrawTexturedAndTransparentGeomsAsMjrRender) {
  const std::string extra = R"(
    <light name="sun" directional="true" pos="0 0 3" dir="0.3 0.2 -1" diffuse="0.5 0.5 0.5"
           specular="0 0 0" ambient="0.1 0.1 0.1"/>
    <geom name="panel" type="box" size="0.2 0.15 0.01" pos="0.9 0.7 0.15" xyaxes="0 -1 0 0 0 1"
          material="tiles"/>
    <geom name="slab" type="box" size="0.3 0.1 0.15" pos="-0.9 -0.4 0.1" euler="0 0 0.4"
          material="metres"/>
    <geom name="glass" type="cylinder" size="0.08 0.12" pos="0.6 -0.6 0.1"
          rgba="0.6 0.7 0.8 0.35"/>
    <geom name="bubble" type="sphere" size="0.1" pos="0.9 -0.9 0.12" rgba="1 0.5 0 0.5"/>
    <geom name="wall" type="box" size="0.05 0.6 0.2" pos="1.3 -0.8 0.2" euler="0 0 -0.7"
          rgba="0.2 0.8 0.2 1"/>)";
  std::string xml = Scene(10, 0.05, extra);
  const std::string assets = R"(<asset>
    <texture name="checker" type="2d" builtin="checker" width="64" height="64" rgb1="1 1 1"
             rgb2="0.1 0.2 0.6"/>
    <material name="tiles" texture="checker" texrepeat="2 3"/>
    <material name="metres" texture="checker" texrepeat="4 4" texuniform="true"/>
  </asset>
  <worldbody>)";
  xml.replace(xml.find("<worldbody>"), std::string("<worldbody>").size(), assets);
  ASSERT_NO_FATAL_FAILURE(Make(xml, CameraConfig{}));
  ASSERT_TRUE(renderer_->batched()) << renderer_->batched_note();
  std::unique_ptr<SphericalRenderer> other;
  ASSERT_NO_FATAL_FAILURE(MakeMjrRenderer(&other));
  std::string error;
  constexpr int kValues = 512 * 256 * 3;
  int differ = 0, beyond_two = 0, white = 0, blue = 0, images = 0;
  for (double az : {100.0, 175.0, -120.0}) {
    ASSERT_NO_FATAL_FAILURE(PlaceAndRender(10, az, -5));
    EXPECT_EQ(renderer_->last_timing().faces_batched, renderer_->last_timing().faces)
        << renderer_->batched_fallback();
    ASSERT_TRUE(other->Render(m_.get(), d_.get(), &error)) << error;
    EXPECT_EQ(other->last_timing().faces_batched, 0);
    ++images;
    const uint8_t* a = renderer_->Image(0);
    const uint8_t* b = other->Image(0);
    for (int k = 0; k < kValues; ++k) {
      const int level = std::abs(a[k] - b[k]);
      differ += level > 0;
      beyond_two += level > 2;
    }
    for (int k = 0; k < kValues; k += 3) {
      white += b[k] > 200 && b[k + 1] > 200 && b[k + 2] > 200;
      blue += b[k + 2] > 2 * b[k] + 20 && b[k + 2] > b[k + 1] + 20;
    }
  }
  std::printf("%d channel values differ, %d by more than 2 levels; %d white and %d blue pixels\n",
              differ, beyond_two, white, blue);
  EXPECT_GT(white, 500) << "the checker textures must show";
  EXPECT_GT(blue, 500);
  EXPECT_LT(beyond_two, images * kValues / 20000) << "at most 0.005 % of channel values";
  EXPECT_LT(differ, images * kValues / 2000) << "at most 0.05 % of channel values";
}

// A frame with something the batched renderer does not draw (here a capsule; a cube texture
// likewise) is drawn by mjr_render, whose images it then is exactly; the renderer says why.
TEST_F(SphericalRendererTest, AFrameTheBatchedRendererCannotDrawIsDrawnByMjrRender) {
  const std::string extra = R"(
    <geom name="pill" type="capsule" size="0.04 0.1" pos="-1 0.5 0.2" rgba="0 1 1 1"/>)";
  ASSERT_NO_FATAL_FAILURE(Make(Scene(10, 0.05, extra), CameraConfig{}));
  ASSERT_TRUE(renderer_->batched());
  std::unique_ptr<SphericalRenderer> other;
  ASSERT_NO_FATAL_FAILURE(MakeMjrRenderer(&other));
  std::string error;
  ASSERT_NO_FATAL_FAILURE(PlaceAndRender(10, 40, -5));
  ASSERT_TRUE(other->Render(m_.get(), d_.get(), &error)) << error;
  EXPECT_EQ(renderer_->last_timing().faces_batched, 0);
  EXPECT_NE(renderer_->batched_fallback().find("type 3"), std::string::npos)
      << renderer_->batched_fallback();
  EXPECT_TRUE(std::equal(renderer_->Image(0), renderer_->Image(0) + 512 * 256 * 3, other->Image(0)));
}

}  // namespace
}  // namespace forager
