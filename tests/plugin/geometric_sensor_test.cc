// Geometric perception (forager/geometric_sensor.h) against the rendered camera and the
// controller's vision, on states of real runs of the thesis scenes: the same robot poses seen
// both ways, detection by detection and region by region.
#include "forager/geometric_sensor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "../../plugin/src/fast_atan.h"
#include "../../plugin/src/row_search.h"
#include "../common/process.h"
#include "forager/params.h"
#include "forager/perception_agreement.h"
#include "forager/scene_config.h"
#include "forager/spherical_renderer.h"
#include "forager/testing.h"
#include "forager/text_file.h"
#include "forager/vision.h"

namespace forager {
namespace {

using testing::Sim;
using testing::SimOptions;

const std::string kController = std::string(FORAGER_BINARY_DIR) + "/lib/libforager_priority.so";

ControllerParams SceneParams(const SceneConfig& c) {
  std::string text, why;
  EXPECT_TRUE(ReadTextFile(c.params_path, &text, &why)) << why;
  ControllerParams p;
  EXPECT_TRUE(ParseControllerParams(text, &p, &why)) << why;
  return p;
}

using Agreement = PerceptionAgreement;

// Runs `scene` with the rendered camera (the thesis' path) for `seconds`, and every `every_s`
// renders every robot's image with a renderer of its own, perceives it with the controller's
// vision, senses the same state geometrically and compares (forager/perception_agreement.h).
void MeasureAgreement(const std::string& scene, double seconds, double every_s, Agreement* a) {
  SimOptions o;
  o.scene = scene;
  o.controller = kController;
  o.operator_spec = "scene";
  std::string error;
  auto sim = Sim::Open(o, &error);
  ASSERT_TRUE(sim) << error;
  auto probe = AgreementProbe::Create(sim->model(), sim->world().config(), &error);
  ASSERT_TRUE(probe) << error;
  double next = every_s;
  std::string failure;
  ASSERT_TRUE(sim->RunTo(seconds, [&] {
    if (sim->data()->time < next || !failure.empty()) return;
    next += every_s;
    mj_forward(sim->model(), sim->data());
    if (!probe->Measure(sim->model(), sim->data(), a, &error)) failure = error;
  }));
  ASSERT_TRUE(failure.empty()) << failure;
}

TEST(GeometricSensorTest, AgreesWithTheRenderedCameraOnTheThesisScenes) {
  Agreement a;
  MeasureAgreement("models/thesis_hsi.xml", 120, 2.0, &a);
  MeasureAgreement("models/thesis_si.xml", 120, 2.0, &a);
  std::printf("geometric against rendered: %s\n", a.Summary().c_str());
  EXPECT_GE(a.poses, 600);
  EXPECT_GE(a.Rate(a.all.rendered_matched, a.all.rendered), 0.95) << a.Summary() << a.misses;
  EXPECT_GE(a.Rate(a.all.geometric_matched, a.all.geometric), 0.95) << a.Summary() << a.misses;
  EXPECT_GE(a.Rate(a.regions_agree, a.poses), 0.95) << a.Summary();
  EXPECT_GE(a.Rate(a.gripper_agree, a.poses), 0.95) << a.Summary();
}

// The same on a scale study scene (scripts/scale_study.sh's 12 robots: a 7.1 m arena at 0.24
// robots per m^2, 20 pucks, 6 at the source): farther markers, more robots in view.
TEST(GeometricSensorTest, AgreesWithTheRenderedCameraOnAScaleScene) {
  const std::string dir = testing::MakeTempDir("agreement_scale");
  const std::string scene = dir + "/scale_12.xml";
  const auto g = testing::RunProcess(
      {"/usr/bin/env", "python3", std::string(FORAGER_SOURCE_DIR) + "/models/generate.py", "scene",
       "--robots", "12", "--beacons", "2", "--density", "0.24", "--pucks", "20", "--at-source",
       "6", "--out", scene});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  Agreement a;
  MeasureAgreement(scene, 120, 2.0, &a);
  std::printf("geometric against rendered, 12 robots: %s\n", a.Summary().c_str());
  EXPECT_GE(a.poses, 700);
  EXPECT_GE(a.Rate(a.all.rendered_matched, a.all.rendered), 0.95) << a.Summary() << a.misses;
  EXPECT_GE(a.Rate(a.all.geometric_matched, a.all.geometric), 0.95) << a.Summary() << a.misses;
  EXPECT_GE(a.Rate(a.regions_agree, a.poses), 0.95) << a.Summary();
  EXPECT_GE(a.Rate(a.gripper_agree, a.poses), 0.95) << a.Summary();
}

// The column loop's group searches give what std::lower_bound and std::upper_bound give on a
// decreasing column, for every number of groups up to two columns of rows, values between, on
// and beyond the column's, with the sensor's guess, and with guesses that are far off, zero,
// negative or huge; and for infinite values.
TEST(GeometricSensorTest, RowSearchesAreTheStandardOnes) {
  uint64_t lcg = 3;
  const auto next = [&lcg](int n) {
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<int>((lcg >> 33) % static_cast<uint64_t>(n));
  };
  const double inf = std::numeric_limits<double>::infinity();
  int checked = 0;
  for (int n = 1; n <= 512; ++n) {
    for (int trial = 0; trial < 40; ++trial) {
      // Decreasing, steps of 0.01 to 0.2 apart: uneven as well as even spacing.
      std::vector<double> te(n);
      te[0] = next(41) / 10.0 - 2.0;
      for (int i = 1; i < n; ++i) te[i] = te[i - 1] - (trial % 2 ? 0.05 : (1 + next(20)) / 100.0);
      const double spread = te[0] - te[n - 1];
      const double good = n > 1 ? (n - 1) / spread : 0;
      const double inv_steps[] = {good, 0, -good, good * 3.7, good / 5.3, 1e12};
      const double v = trial % 3 == 0   ? te[next(n)]
                       : trial % 7 == 1 ? (trial % 2 ? inf : -inf)
                                        : te[0] + 0.3 - next(1000) * (spread + 0.6) / 1000;
      const int lower = static_cast<int>(
          std::lower_bound(te.begin(), te.end(), v, std::greater<double>()) - te.begin());
      const int upper = static_cast<int>(
          std::upper_bound(te.begin(), te.end(), v, std::greater<double>()) - te.begin());
      for (const double inv_step : inv_steps) {
        ASSERT_EQ(FirstGroupBy<true>(te.data(), n, inv_step, v), lower)
            << "n " << n << " v " << v << " inv_step " << inv_step;
        ASSERT_EQ(FirstGroupBy<false>(te.data(), n, inv_step, v), upper)
            << "n " << n << " v " << v << " inv_step " << inv_step;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 512 * 40 * 6);
}

// The column ranges are widened by ten times the bound (kAzimuthSlack): a larger error would
// let a range miss a column the exact atan2 gives.
TEST(GeometricSensorTest, FastAtan2IsWithinItsBound) {
  constexpr double kPi = 3.14159265358979323846;
  double worst = 0;
  int checked = 0;
  for (int i = 0; i <= 400000; ++i) {
    const double t = -kPi + 2 * kPi * i / 400000.0;
    for (const double scale : {1e-7, 1.0, 3e5}) {
      const double y = scale * std::sin(t), x = scale * std::cos(t);
      double err = std::abs(FastAtan2(y, x) - std::atan2(y, x));
      err = std::min(err, std::abs(err - 2 * kPi));  // +pi and -pi are one direction
      worst = std::max(worst, err);
      ++checked;
    }
  }
  // The axes and the diagonals, where the polynomial's branches meet.
  for (const double x : {-1.0, 0.0, 1.0}) {
    for (const double y : {-1.0, 0.0, 1.0}) {
      if (x == 0 && y == 0) continue;
      worst = std::max(worst, std::abs(FastAtan2(y, x) - std::atan2(y, x)));
    }
  }
  EXPECT_EQ(FastAtan2(0, 0), 0);
  EXPECT_EQ(checked, 3 * 400001);
  EXPECT_LE(worst, kFastAtan2MaxError);
  EXPECT_GT(worst, 0);  // an approximation: a copy of std::atan2 would need no slack
  std::printf("FastAtan2: largest error %.3g rad over %d directions (bound %.3g)\n", worst,
              checked, kFastAtan2MaxError);
}

// The vision's colour boxes decide what each geom is, as they decide what each pixel is.
TEST(GeometricSensorTest, GeomsTakeTheVisionsColours) {
  SimOptions o;
  o.scene = "models/thesis_hsi.xml";
  o.controller = kController;
  o.render = false;
  std::string error;
  auto sim = Sim::Open(o, &error);
  ASSERT_TRUE(sim) << error;
  const SceneConfig& c = sim->world().config();
  const ControllerParams params = SceneParams(c);
  std::vector<std::string> names;
  for (const auto& r : c.robots) names.push_back(r.name);
  auto sensor =
      GeometricSensor::Create(sim->model(), names, SceneCameraConfig(c), params.vision, &error);
  ASSERT_TRUE(sensor) << error;
  const auto colours_of = [&](const char* geom) {
    const int g = mj_name2id(sim->model(), mjOBJ_GEOM, geom);
    EXPECT_GE(g, 0) << geom;
    std::vector<std::string> names_of;
    for (size_t k = 0; k < params.vision.colours.size(); ++k) {
      if (g >= 0 && (sensor->geom_colours(g) >> k & 1u)) {
        names_of.push_back(params.vision.colours[k].name);
      }
    }
    return names_of;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(colours_of("puck_00"), V({"puck"}));
  EXPECT_EQ(colours_of("nest_marker"), V({"nest"}));
  EXPECT_EQ(colours_of("source_marker"), V({"source"}));
  EXPECT_EQ(colours_of("beacon_0_marker"), V({"green"}));
  EXPECT_EQ(colours_of("beacon_1_marker"), V({"cyan"}));
  EXPECT_EQ(colours_of("simbot_0_chassis"), V({"obstacle"}));
  EXPECT_EQ(colours_of("bar_east"), V({"obstacle"}));
  EXPECT_EQ(colours_of("wall_east"), V());
  EXPECT_EQ(colours_of("simbot_0_prop"), V());
  EXPECT_EQ(colours_of("floor"), V());
}

// A Sim of `scene` with geometric perception.
std::unique_ptr<Sim> OpenGeometric(const std::string& scene) {
  SimOptions o;
  o.scene = scene;
  o.controller = kController;
  o.perception = "geometric";
  std::string error;
  auto sim = Sim::Open(o, &error);
  EXPECT_TRUE(sim) << error;
  return sim;
}

// Under geometric perception the whole loop still forages: the same events in the same order
// as the rendered camera's single-forager test (closed_loop_test.cc).
TEST(GeometricSensorTest, SingleForagerForagesWithoutPixels) {
  auto sim = OpenGeometric("models/testing/single_forager.xml");
  ASSERT_TRUE(sim);
  EXPECT_EQ(sim->world().perception(), "geometric");
  EXPECT_EQ(sim->world().renderer_description(), "none (geometric perception)");
  ASSERT_TRUE(sim->RunUntil([&] { return sim->world().Done(); }, 300.0, "one puck deposited"));
  sim->Finish();
  EXPECT_TRUE(sim->EventsInOrder(
      "simbot_0", {"experiment_start", "pick_up", "approach_nest", "deposit", "experiment_end"}));
  EXPECT_EQ(sim->deposited(), 1);
}

// Priority beacons work without pixels: testing/split.xml's two robots each stay with the
// beacon it ranks first (thesis Figure 5.2), judged over 20-60 s as closed_loop_test.cc does.
TEST(GeometricSensorTest, BeaconsSplitTheSwarmWithoutPixels) {
  auto sim = OpenGeometric("models/testing/split.xml");
  ASSERT_TRUE(sim);
  double own[2] = {0, 0}, other[2] = {0, 0};
  int samples = 0;
  ASSERT_TRUE(sim->RunTo(60.0, [&] {
    if (sim->data()->time < 20.0) return;
    const WorldView v = sim->View();
    for (int r = 0; r < 2; ++r) {
      own[r] += std::hypot(v.robots[r].x - v.beacons[r].x, v.robots[r].y - v.beacons[r].y);
      other[r] += std::hypot(v.robots[r].x - v.beacons[1 - r].x,
                             v.robots[r].y - v.beacons[1 - r].y);
    }
    ++samples;
  }));
  ASSERT_GT(samples, 0);
  for (int r = 0; r < 2; ++r) {
    EXPECT_LT(own[r], other[r]) << "simbot_" << r << "\n" << sim->Report();
    EXPECT_LT(own[r] / samples, 0.6) << "simbot_" << r << "\n" << sim->Report();
  }
  EXPECT_FALSE(sim->Events("", "follow_beacon").empty()) << sim->Report();
}

// Whether two percepts are the same, field by field.
bool SamePercept(const forager_percept& a, const forager_percept& b) {
  bool same = a.can_move_forwards == b.can_move_forwards && a.can_turn_left == b.can_turn_left &&
              a.can_turn_right == b.can_turn_right && a.gripper_filled == b.gripper_filled &&
              a.num_blobs == b.num_blobs;
  for (int k = 0; same && k < b.num_blobs; ++k) {
    same = std::strcmp(a.blobs[k].colour, b.blobs[k].colour) == 0 && a.blobs[k].x == b.blobs[k].x &&
           a.blobs[k].y == b.blobs[k].y && a.blobs[k].area == b.blobs[k].area;
  }
  return same;
}

// What the culled (a) and the exhaustive (b) percept hold, for a failure's message.
std::string DescribePercepts(const forager_percept& a, const forager_percept& b) {
  const auto one = [](const forager_percept& p) {
    return std::to_string(p.num_blobs) + " blobs, regions " + std::to_string(p.can_move_forwards) +
           std::to_string(p.can_turn_left) + std::to_string(p.can_turn_right) + ", gripper " +
           std::to_string(p.gripper_filled);
  };
  return "culled " + one(a) + "; exhaustive " + one(b);
}

// Both sensors of one scene: the culled one and the exhaustive reference.
struct SensorPair {
  std::unique_ptr<Sim> sim;
  std::vector<std::string> names;
  std::unique_ptr<GeometricSensor> culled, exhaustive;
};

SensorPair OpenSensorPair(const std::string& scene) {
  SensorPair s;
  s.sim = OpenGeometric(scene);
  if (!s.sim) return s;
  const SceneConfig& c = s.sim->world().config();
  for (const RobotSpec& r : c.robots) s.names.push_back(r.name);
  const CameraConfig cam = SceneCameraConfig(c);
  const ControllerParams params = SceneParams(c);
  std::string error;
  s.culled = GeometricSensor::Create(s.sim->model(), s.names, cam, params.vision, &error);
  EXPECT_TRUE(s.culled) << error;
  s.exhaustive = GeometricSensor::Create(s.sim->model(), s.names, cam, params.vision, &error);
  EXPECT_TRUE(s.exhaustive) << error;
  if (s.exhaustive) s.exhaustive->set_exhaustive(true);
  return s;
}

// Senses the current state with both; counts the percepts, the exhaustive one's blobs and
// blocked regions, and the robots whose percepts differ (the first described in *first).
void CompareOnce(SensorPair& s, const std::string& when, int* percepts, int* blobs, int* blocked,
                 int* differ, std::string* first) {
  mj_forward(s.sim->model(), s.sim->data());
  s.culled->Sense(s.sim->model(), s.sim->data());
  s.exhaustive->Sense(s.sim->model(), s.sim->data());
  for (int i = 0; i < s.culled->num_robots(); ++i) {
    const forager_percept& a = s.culled->percept(i);
    const forager_percept& b = s.exhaustive->percept(i);
    ++*percepts;
    *blobs += b.num_blobs;
    *blocked += !b.can_move_forwards + !b.can_turn_left + !b.can_turn_right;
    if (!SamePercept(a, b) && (*differ)++ == 0) {
      *first = s.names[i] + " " + when + ": " + DescribePercepts(a, b);
    }
  }
}

// What the sensor skips (geoms that cannot hide a target; region colours outside the regions'
// rows; bodies too far to matter, judged as a whole; prisms of geoms that did not move)
// changes nothing it reports: on states of real runs, a crowded 48-robot scene packed round
// the nest among them, every robot's percept equals the exhaustive sensor's, which makes every
// prism afresh and traces every geom in range over every column and row it spans.
void ExpectCulledEqualsExhaustive(const std::string& scene, double seconds, double every_s,
                                  int* percepts, int* blobs, int* blocked) {
  SensorPair s = OpenSensorPair(scene);
  ASSERT_TRUE(s.sim && s.culled && s.exhaustive);
  int differ = 0;
  std::string first;
  double next = every_s;
  ASSERT_TRUE(s.sim->RunTo(seconds, [&] {
    if (s.sim->data()->time < next) return;
    next += every_s;
    CompareOnce(s, "at t=" + std::to_string(s.sim->data()->time), percepts, blobs, blocked, &differ,
                &first);
  }));
  EXPECT_EQ(differ, 0) << scene << ": first difference: " << first;
}

// A scene of the scale study's kind, 48 robots packed round the nest.
std::string MakeCrowdScene(const std::string& tag) {
  const std::string dir = testing::MakeTempDir(tag);
  const std::string scene = dir + "/scale_48.xml";
  const auto g = testing::RunProcess(
      {"/usr/bin/env", "python3", std::string(FORAGER_SOURCE_DIR) + "/models/generate.py", "scene",
       "--robots", "48", "--beacons", "2", "--density", "0.24", "--pucks", "80", "--at-source",
       "24", "--start", "nest", "--out", scene});
  EXPECT_EQ(g.exit_code, 0) << g.err;
  return scene;
}

TEST(GeometricSensorTest, CullingChangesNoPercept) {
  int percepts = 0, blobs = 0, blocked = 0;
  ExpectCulledEqualsExhaustive("models/thesis_hsi.xml", 60, 1.0, &percepts, &blobs, &blocked);
  const std::string scene = MakeCrowdScene("culling_crowd");
  ExpectCulledEqualsExhaustive(scene, 30, 1.0, &percepts, &blobs, &blocked);
  std::printf("culled = exhaustive: %d percepts, %d blobs, %d blocked regions\n", percepts, blobs,
              blocked);
  // Enough of what the culling could get wrong for the comparison to mean something.
  EXPECT_EQ(percepts, 6 * 60 + 48 * 30);  // every camera robot every second
  EXPECT_GE(blobs, 2000);
  EXPECT_GE(blocked, 1000);
}

// The same on poses no run would reach: the 48 robots thrown at random round the nest, at any
// heading, overlapping one another or not, so that bodies stand at every distance and
// bearing from every eye, also just at the edges of the bodies' bounds.
TEST(GeometricSensorTest, CullingChangesNoPerceptInRandomCrowds) {
  SensorPair s = OpenSensorPair(MakeCrowdScene("culling_random"));
  ASSERT_TRUE(s.sim && s.culled && s.exhaustive);
  const mjModel* m = s.sim->model();
  mjData* d = s.sim->data();
  std::vector<std::array<int, 3>> adr;  // per robot: the qpos of its x, y and yaw joints
  for (const std::string& name : s.names) {
    std::array<int, 3> a{};
    const char* suffix[3] = {"_x", "_y", "_yaw"};
    for (int k = 0; k < 3; ++k) {
      const int j = mj_name2id(m, mjOBJ_JOINT, (name + suffix[k]).c_str());
      ASSERT_GE(j, 0) << name << suffix[k];
      a[k] = m->jnt_qposadr[j];
    }
    adr.push_back(a);
  }
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> offset(-1.2, 1.2), yaw(-3.2, 3.2);
  int percepts = 0, blobs = 0, blocked = 0, differ = 0;
  std::string first;
  const int trials = 60;
  for (int t = 0; t < trials; ++t) {
    for (const auto& a : adr) {
      d->qpos[a[0]] = m->qpos0[a[0]] + offset(rng);
      d->qpos[a[1]] = m->qpos0[a[1]] + offset(rng);
      d->qpos[a[2]] = m->qpos0[a[2]] + yaw(rng);
    }
    CompareOnce(s, "in random crowd " + std::to_string(t), &percepts, &blobs, &blocked, &differ,
                &first);
  }
  std::printf("culled = exhaustive in random crowds: %d percepts, %d blobs, %d blocked regions\n",
              percepts, blobs, blocked);
  EXPECT_EQ(differ, 0) << "first difference: " << first;
  EXPECT_EQ(percepts, 48 * trials);
  EXPECT_GE(blobs, 1000);
  EXPECT_GE(blocked, 1000);
}

// What it does not model is refused by name: the Bupimo's doughnut camera (and its tags), and
// a perception that does not exist.
TEST(GeometricSensorTest, WhatItDoesNotModelIsRefused) {
  SimOptions o;
  o.scene = "models/bupimo_si.xml";
  o.controller = kController;
  o.perception = "geometric";
  std::string error;
  EXPECT_FALSE(Sim::Open(o, &error));
  EXPECT_NE(error.find("forager_perception geometric"), std::string::npos) << error;
  EXPECT_NE(error.find("doughnut"), std::string::npos) << error;

  o.scene = "models/thesis_si.xml";
  o.perception = "";
  o.scene_set = {{"forager_perception", "sonar"}};
  error.clear();
  EXPECT_FALSE(Sim::Open(o, &error));
  EXPECT_NE(error.find("forager_perception: expected 'rendered' or 'geometric', found 'sonar'"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace forager
