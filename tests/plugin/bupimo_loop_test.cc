// The Bupimo in the loop (issue 9): the real controller library in its "bupimo" profile, real
// MuJoCo physics, the Bubblescope simulated as a doughnut image through real EGL rendering,
// and real libapriltag decoding the wall markers' 16h5 tags in that image.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../common/process.h"
#include "forager/mujoco_util.h"
#include "forager/operator.h"
#include "forager/params.h"
#include "forager/scene_config.h"
#include "forager/spherical_renderer.h"
#include "forager/testing.h"
#include "forager/text_file.h"
#include "forager/vision.h"
#include "forager/world.h"

namespace forager {
namespace {

constexpr double kPi = 3.14159265358979323846;
const std::string kController = std::string(FORAGER_BINARY_DIR) + "/lib/libforager_priority.so";

// The file's text, "" when it cannot be read (forager::ReadTextFile).
std::string ReadText(const std::string& path) {
  std::string text, error;
  return ReadTextFile(path, &text, &error) ? text : "";
}

// One Bupimo near the source (models/testing/bupimo_forager.xml): it picks a puck at the
// source and deposits it at the nest, the events in the thesis' order, within 300 s. Through
// the public test API (forager/testing.h), as a lab's Bupimo controller test would run. Its
// Pixy (forager/pixy_camera.h) reports the puck it goes for before it picks it up.
TEST(BupimoLoopTest, OneBupimoPicksAtTheSourceAndDepositsAtTheNest) {
  testing::SimOptions o;
  o.scene = "models/testing/bupimo_forager.xml";
  o.seed = 1;
  o.controller = kController;
  std::string error;
  auto sim = testing::Sim::Open(o, &error);
  ASSERT_TRUE(sim) << error;
  World* world = &sim->world();
  const mjModel* m = sim->model();
  const mjData* d = sim->data();
  ASSERT_EQ(world->config().robots.size(), 1u);
  ASSERT_TRUE(world->config().camera_doughnut);
  const int body = world->config().robots[0].body;
  const auto t0 = std::chrono::steady_clock::now();
  // FORAGER_TEST_TRACE=S prints the robot's pose, drive targets and proximity every S seconds.
  const bool trace = std::getenv("FORAGER_TEST_TRACE") != nullptr;
  double next_trace = 0;
  double first_pixy_block = -1;  // s
  const ::testing::AssertionResult done = sim->RunUntil(
      [&] {
        if (first_pixy_block < 0 && !world->PixyBlocks(0).empty()) first_pixy_block = d->time;
        if (trace && d->time >= next_trace) {
          next_trace += std::atof(std::getenv("FORAGER_TEST_TRACE"));
          const auto& r = world->config().robots[0];
          const mjtNum* f = d->qfrc_applied + r.drive.dof_adr;
          std::printf("t %6.1f pos (%.3f, %.3f) heading %.0f deg, drive %.2f %.2f %.3f, proximity",
                      d->time, d->xpos[3 * body], d->xpos[3 * body + 1],
                      std::atan2(d->xmat[9 * body + 3], d->xmat[9 * body]) * 180 / kPi, f[0],
                      f[1], f[2]);
          for (int s : r.proximity_sensors) std::printf(" %.3f", d->sensordata[m->sensor_adr[s]]);
          std::printf("\n");
        }
        return world->Done();
      },
      300.0, "one puck deposited");
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("bupimo_forager: %s at t = %.1f s sim, %.1f s wall, %zu events\n",
              world->Done() ? "deposited" : "NOT deposited", d->time, wall_s,
              sim->events().size());
  ASSERT_TRUE(done);
  sim->Finish();
  EXPECT_EQ(world->deposited(), 1);

  // In order: start, pick up, approach the nest, deposit, end.
  EXPECT_TRUE(sim->EventsInOrder(
      "bupimo_0", {"experiment_start", "pick_up", "approach_nest", "deposit", "experiment_end"}));
  ASSERT_FALSE(sim->events().empty());
  EXPECT_EQ(sim->events().front().event, "experiment_start");
  EXPECT_EQ(sim->events().back().event, "experiment_end");
  // Picked at the source (west wall, x = -0.94), deposited at the nest (east wall, x = 0.94).
  EXPECT_TRUE(sim->NoEventIn("pick_up", sim->Beyond("source", 0.7)));
  EXPECT_TRUE(sim->NoEventIn("deposit", sim->Beyond("nest", 0.6)));
  double pick_up = -1;
  for (const auto& e : sim->events()) {
    if (e.event == "pick_up" && pick_up < 0) pick_up = e.time;
  }
  EXPECT_GE(first_pixy_block, 0) << "the Pixy never reported a block";
  EXPECT_LE(first_pixy_block, pick_up);
}

// Two Bupimos locked nose to nose (docs/reproduction.md, "The Bupimo scenes"): the poses of
// the HSI scene's run 0 (batch seed 1, seed 7349581256179958, held beacons, no back-out) at
// 300 s, when bupimo_2 and bupimo_3 had stood so since 118 s, each one's gripper arm in the
// other's mouth. With the scene's own parameters (models/params/bupimo.json:
// blocked_ahead_max_s 10) the pair parts; with the back-out off (the pseudocode) it revolves
// together for the whole time, which is what the test's second half holds, so that the first
// cannot pass by the pair parting on its own.
TEST(BupimoLoopTest, TheBupimoScenesParametersPartTwoLockedBupimos) {
  struct Placed {
    const char* name;
    Pose2 pose;
  };
  const Placed poses[] = {
      {"bupimo_0", {-0.5799, -0.4662, 1.7364}}, {"bupimo_1", {-0.3347, -0.2454, 2.1408}},
      {"bupimo_2", {0.0538, -0.6997, -0.1968}}, {"bupimo_3", {0.2333, -0.7205, 2.7037}},
      {"beacon_0", {-0.5993, -0.2973, 1.7373}}, {"beacon_1", {0.6141, 0.2908, -1.5459}}};
  const std::string dir = testing::MakeTempDir("lock");
  const std::string no_backout = dir + "/bupimo_no_backout.json";
  {
    nlohmann::ordered_json p = nlohmann::ordered_json::parse(ReadText("models/params/bupimo.json"));
    ASSERT_EQ(p["behaviour"]["blocked_ahead_max_s"], 10) << "the scene's parameters changed";
    p["behaviour"]["blocked_ahead_max_s"] = 0;
    testing::WriteFile(no_backout, p.dump(2));
  }
  // The pair's distance, closest and farthest, over 20 s from the placed poses.
  const auto run = [&](const std::string& params, double* nearest, double* farthest) {
    testing::SimOptions o;
    o.scene = "models/bupimo_hsi.xml";
    o.controller = kController;
    o.params = params;
    std::string error;
    auto sim = testing::Sim::Open(o, &error);
    ASSERT_TRUE(sim) << error;
    for (const Placed& p : poses) ASSERT_TRUE(sim->Place(p.name, p.pose));
    *nearest = 1e9;
    *farthest = 0;
    for (double t = 0.5; t <= 20; t += 0.5) {
      ASSERT_TRUE(sim->RunTo(t));
      const double d = sim->Distance("bupimo_2", "bupimo_3");
      *nearest = std::min(*nearest, d);
      *farthest = std::max(*farthest, d);
    }
  };
  double nearest = 0, farthest = 0;
  run("", &nearest, &farthest);
  std::printf("scene's parameters: bupimo_2 to bupimo_3 %.3f to %.3f m over 20 s\n", nearest,
              farthest);
  EXPECT_GT(farthest, 0.3) << "the locked pair did not part";
  run(no_backout, &nearest, &farthest);
  std::printf("no back-out: bupimo_2 to bupimo_3 %.3f to %.3f m over 20 s\n", nearest, farthest);
  EXPECT_LT(farthest, 0.25) << "the pair parted without the back-out: the poses no longer lock";
}

// Renders bupimo_0's doughnut in the Bupimo scene with the robot placed `range` metres (eye to
// wall) in front of a wall marker, facing it, and runs the controller's vision (bupimo.json,
// the scene's geometry) on it. The camera draws the markers at every range here: what is tested
// is the optic and the tag (thesis 4.4.4.1), not the experiment's sighting range of the markers
// (about 50 cm, 5.3.2.1; the scene's forager_camera_sighting, MarkerSweepTest).
class BupimoTagTest : public ::testing::Test {
 protected:
  void SetUp() override {
    InstallMujocoHandlers();
    std::string error;
    m_ = LoadModel(kScene, &error);
    ASSERT_TRUE(m_) << error;
    d_.reset(mj_makeData(m_.get()));
    ASSERT_TRUE(ReadSceneConfig(m_.get(), kScene, &sc_, &error)) << error;
    ASSERT_TRUE(sc_.camera_doughnut);
    std::vector<std::string> names;
    for (const auto& r : sc_.robots) names.push_back(r.name);
    CameraConfig camera = SceneCameraConfig(sc_);
    ASSERT_FALSE(camera.sighting.empty()) << kScene << " has no sighting range";
    camera.sighting.clear();
    renderer_ = SphericalRenderer::Create(m_.get(), names, camera, &error);
    ASSERT_TRUE(renderer_) << error;
    ControllerParams params;
    ASSERT_TRUE(ParseControllerParams(ReadText(sc_.params_path), &params, &error)) << error;
    // The geometry the simulation hands the controller (World: the scene's doughnut).
    const SphericalMap& map = renderer_->map();
    params.vision.geometry = CameraGeometry(map.config(), ProfileKind::kBupimo);
    vision_ = std::make_unique<Vision>(params.vision);
  }

  // Places bupimo_0 facing the nest (east) or the source (west) marker, `range` m from its wall
  // (eye to wall face), `lateral` m to the side and turned `yaw_off` rad; renders; perceives.
  Percept Look(bool nest, double range, double lateral = 0, double yaw_off = 0,
               const std::string& png = "") {
    mj_resetData(m_.get(), d_.get());
    const RobotSpec& r = sc_.robots[0];
    const double wall_x = nest ? 0.94 : -0.94;
    const double yaw = (nest ? 0.0 : kPi) + yaw_off;
    double* q = d_->qpos + r.qpos_adr;
    q[0] = wall_x + (nest ? -range : range);
    q[1] = lateral;
    q[2] = yaw;  // planar joints: x, y, heading
    mj_forward(m_.get(), d_.get());
    std::string error;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_TRUE(renderer_->Render(m_.get(), d_.get(), &error)) << error;
    render_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                     .count();
    cv::Mat img(renderer_->height(), renderer_->width(), CV_8UC3,
                const_cast<uint8_t*>(renderer_->Image(0)));
    if (!png.empty()) {
      cv::Mat bgr;
      cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
      cv::imwrite(png, bgr);
    }
    Percept p;
    EXPECT_TRUE(vision_->Perceive(img, PixelOrder::kRgb, &p, &error)) << error;
    return p;
  }

  static const Tag* FindTag(const Percept& p, int id) {
    for (const Tag& t : p.tags) {
      if (t.id == id) return &t;
    }
    return nullptr;
  }

  const std::string kScene = "models/bupimo_si.xml";
  ModelPtr m_;
  DataPtr d_;
  SceneConfig sc_;
  std::unique_ptr<SphericalRenderer> renderer_;
  std::unique_ptr<Vision> vision_;
  double render_ms_ = 0;
};

// From about 40 cm facing the nest marker, its tag (16h5 id 0) is decoded in the doughnut, at
// the true bearing (straight ahead), and the nest colour blob is confirmed by it.
TEST_F(BupimoTagTest, NestMarkerTagIsDetectedFrom40cm) {
  const char* dump = std::getenv("FORAGER_TEST_DUMP");
  const Percept p = Look(true, 0.40, 0, 0, dump ? std::string(dump) + "/nest_40cm.png" : "");
  const Tag* tag = FindTag(p, 0);
  ASSERT_NE(tag, nullptr) << PerceptToJson(p).dump();
  EXPECT_EQ(tag->colour, "nest");
  EXPECT_NEAR(tag->bearing, 0.0, 2.0 * kPi / 180) << "bearing " << tag->bearing;
  EXPECT_TRUE(tag->x > renderer_->map().config().doughnut.cx) << "ahead is the image's +x";
  // The source marker is 1.5 m behind: if its tag is decoded at all, it is behind.
  if (const Tag* source = FindTag(p, 1)) {
    EXPECT_GT(std::fabs(source->bearing), 170 * kPi / 180) << source->bearing;
    EXPECT_EQ(source->colour, "source");
  }
  ASSERT_FALSE(p.blobs.at("nest").empty());
  EXPECT_EQ(p.blobs.at("nest")[0].tag_id, 0);
  std::printf("render of the doughnut (first call excluded: this is the only call): %.1f ms\n",
              render_ms_);
}

// Off to one side and turned, the bearing still matches the geometry: the tag at the robot's
// left appears at a positive bearing equal to the true direction to the marker.
TEST_F(BupimoTagTest, TagBearingIsTheTrueDirection) {
  // 40 cm out, 10 cm to the south of the nest marker, facing 20 degrees south of east: the
  // marker lies atan(0.10 / 0.40) = 14.0 degrees north of east, 34.0 degrees to the left.
  const Percept p = Look(true, 0.40, -0.10, -20 * kPi / 180);
  const Tag* tag = FindTag(p, 0);
  ASSERT_NE(tag, nullptr) << PerceptToJson(p).dump();
  const double want = std::atan2(0.10, 0.40) + 20 * kPi / 180;
  EXPECT_NEAR(tag->bearing, want, 2.0 * kPi / 180);
}

// The thesis measured 16h5 tags from 15 to 75 cm (4.6). Both markers are decoded, with their
// own ids, at every range from kNearCm to 75 cm in 5 cm steps (range: eye to wall), and no
// other id is ever decoded. The sweep goes on to 200 cm and prints where decoding holds, for
// the README. At 15 cm the doughnut bends the tag so much that one bit is read wrong: the
// bupimo parameters correct one bit error (16h5's ids are 5 bits apart).
constexpr int kNearCm = 15;
TEST_F(BupimoTagTest, BothMarkerTagsAreDecodedFrom15To75cm) {
  for (bool nest : {true, false}) {
    std::string seen;
    for (int cm = 10; cm <= 200; cm += 5) {
      const Percept p = Look(nest, cm / 100.0);
      const Tag* tag = FindTag(p, nest ? 0 : 1);
      seen += tag ? "+" : ".";
      for (const Tag& t : p.tags) {
        EXPECT_TRUE(t.id == 0 || t.id == 1) << "spurious tag id " << t.id << " at " << cm << " cm";
      }
      if (cm < kNearCm || cm > 75) continue;
      EXPECT_NE(tag, nullptr) << (nest ? "nest" : "source") << " at " << cm << " cm: "
                              << PerceptToJson(p).dump();
      if (tag) {
        EXPECT_EQ(tag->colour, nest ? "nest" : "source");
        EXPECT_NEAR(tag->bearing, 0.0, 2.0 * kPi / 180) << cm << " cm";
      }
    }
    std::printf("%s tag decoded at 10, 15, ..., 200 cm: %s\n", nest ? "nest" : "source",
                seen.c_str());
  }
}

// The batched renderer draws the Bupimo scene's textured markers (2D textures on boxes,
// plugin/src/batched_faces.h) as mjr_render does: bupimo_0 before each marker at 15 to 75 cm,
// to the side and turned, with the other robots (their transparent Bubblescopes too) scattered
// over the arena. The doughnuts agree but for the odd pixel by a level or two (a few more on
// silhouettes), no face falls back to mjr_render, and the controller's vision finds the same
// tags, blobs and obstacle regions in both.
TEST_F(BupimoTagTest, TheBatchedFacesGiveMuJoCosImagesAndTags) {
  ASSERT_TRUE(renderer_->batched()) << renderer_->batched_note();
  std::vector<std::string> names;
  for (const auto& r : sc_.robots) names.push_back(r.name);
  CameraConfig camera = SceneCameraConfig(sc_);
  camera.sighting.clear();
  camera.batched = false;
  std::string error;
  auto mujoco = SphericalRenderer::Create(m_.get(), names, camera, &error);
  ASSERT_TRUE(mujoco) << error;
  uint64_t lcg = 3;
  const auto uniform = [&lcg](double lo, double hi) {
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(lcg >> 11) / 9007199254740992.0;
  };
  const int pixels = renderer_->width() * renderer_->height();
  int images = 0, differ = 0, beyond_two = 0, max_level = 0, tags = 0, blobs = 0;
  double worst_shift = 0;
  for (int pose = 0; pose < 16; ++pose) {
    SCOPED_TRACE("pose " + std::to_string(pose));
    mj_resetData(m_.get(), d_.get());
    for (size_t i = 1; i < sc_.robots.size(); ++i) {
      double* q = d_->qpos + sc_.robots[i].qpos_adr;
      q[0] = uniform(-0.8, 0.8);
      q[1] = uniform(-0.8, 0.8);
      q[2] = uniform(-kPi, kPi);
    }
    const bool nest = pose % 2 == 0;
    double* q = d_->qpos + sc_.robots[0].qpos_adr;
    q[0] = (nest ? 0.94 : -0.94) + (nest ? -1 : 1) * uniform(0.15, 0.75);
    q[1] = uniform(-0.25, 0.25);
    q[2] = (nest ? 0.0 : kPi) + uniform(-0.5, 0.5);
    mj_forward(m_.get(), d_.get());
    ASSERT_TRUE(renderer_->Render(m_.get(), d_.get(), &error)) << error;
    ASSERT_TRUE(mujoco->Render(m_.get(), d_.get(), &error)) << error;
    EXPECT_EQ(renderer_->last_timing().faces_batched, renderer_->last_timing().faces)
        << renderer_->batched_fallback();
    EXPECT_EQ(mujoco->last_timing().faces_batched, 0);
    for (int i = 0; i < renderer_->num_robots(); ++i, ++images) {
      const uint8_t* a = renderer_->Image(i);
      const uint8_t* b = mujoco->Image(i);
      for (int k = 0; k < pixels; ++k) {
        int level = 0;
        for (int c = 0; c < 3; ++c) level = std::max(level, std::abs(a[3 * k + c] - b[3 * k + c]));
        if (level == 0) continue;
        ++differ;
        max_level = std::max(max_level, level);
        beyond_two += level > 2;
      }
      Percept pa, pb;
      cv::Mat ia(renderer_->height(), renderer_->width(), CV_8UC3, const_cast<uint8_t*>(a));
      cv::Mat ib(renderer_->height(), renderer_->width(), CV_8UC3, const_cast<uint8_t*>(b));
      ASSERT_TRUE(vision_->Perceive(ia, PixelOrder::kRgb, &pa, &error)) << error;
      ASSERT_TRUE(vision_->Perceive(ib, PixelOrder::kRgb, &pb, &error)) << error;
      ASSERT_EQ(pa.tags.size(), pb.tags.size()) << "robot " << i;
      for (size_t t = 0; t < pa.tags.size(); ++t, ++tags) {
        EXPECT_EQ(pa.tags[t].id, pb.tags[t].id);
        worst_shift = std::max(
            worst_shift, std::hypot(pa.tags[t].x - pb.tags[t].x, pa.tags[t].y - pb.tags[t].y));
      }
      for (const auto& [colour, list] : pb.blobs) {
        const auto it = pa.blobs.find(colour);
        const size_t na = it == pa.blobs.end() ? 0 : it->second.size();
        ASSERT_EQ(na, list.size()) << "robot " << i << ", " << colour << " blobs";
        for (size_t k = 0; k < list.size(); ++k, ++blobs) {
          worst_shift = std::max(
              worst_shift, std::hypot(it->second[k].x - list[k].x, it->second[k].y - list[k].y));
          EXPECT_EQ(it->second[k].tag_id, list[k].tag_id) << colour;
        }
      }
      EXPECT_EQ(pa.can_move_forwards, pb.can_move_forwards);
      EXPECT_EQ(pa.can_turn_left, pb.can_turn_left);
      EXPECT_EQ(pa.can_turn_right, pb.can_turn_right);
    }
  }
  std::printf(
      "bupimo doughnuts: %d images, %d pixels differ (%.4f %%), %d by more than 2 levels (at "
      "most %d); %d tags, %d blobs, largest centre shift %.3f px\n",
      images, differ, 100.0 * differ / (static_cast<double>(images) * pixels), beyond_two,
      max_level, tags, blobs, worst_shift);
  EXPECT_GE(tags, 16) << "every pose faces a marker";
  EXPECT_LT(differ, images * pixels / 1000);
  EXPECT_LT(beyond_two, 4 * images);
  EXPECT_LE(worst_shift, 1.0);
}

// The committed marker textures are what `forager marker-texture` writes from libapriltag's
// 16h5 family (nest: id 0 over yellow; source: id 1 over purple).
TEST(BupimoMarkerTextureTest, CommittedTexturesMatchTheGenerator) {
  const std::string dir = testing::MakeTempDir("marker");
  struct Want {
    const char* file;
    int id;
    const char* band;
  };
  for (const Want& w : {Want{"nest_marker.png", 0, "255,255,0"},
                        Want{"source_marker.png", 1, "153,0,230"}}) {
    const std::string out = dir + "/" + w.file;
    auto r = testing::RunProcess({testing::ForagerExe(), "marker-texture", "--tag",
                                  std::to_string(w.id), "--band", w.band, "--out", out},
                                 60);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const cv::Mat made = cv::imread(out, cv::IMREAD_COLOR);
    const cv::Mat committed = cv::imread(std::string("models/textures/") + w.file, cv::IMREAD_COLOR);
    ASSERT_FALSE(committed.empty()) << w.file;
    ASSERT_EQ(made.size(), committed.size());
    EXPECT_EQ(cv::norm(made, committed, cv::NORM_INF), 0) << w.file << " is stale";
  }
}

}  // namespace
}  // namespace forager
