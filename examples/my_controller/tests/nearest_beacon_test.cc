// In-loop tests of the nearest_beacon controller: the installed forager's real simulation
// (MuJoCo physics, the SimBots' spherical cameras rendered through EGL, the world's puck rules)
// running the library this project builds, through forager/testing.h.
#include <forager/testing.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

using forager::testing::ScenePath;
using forager::testing::Sim;
using forager::testing::SimOptions;

// The installed scene `scene` with this project's controller and parameter file.
std::unique_ptr<Sim> Open(const std::string& scene,
                          std::map<std::string, std::vector<std::string>> priorities = {}) {
  SimOptions o;
  o.scene = ScenePath(scene);
  o.controller = MY_CONTROLLER;
  o.params = MY_PARAMS;
  o.priorities = std::move(priorities);
  std::string error;
  auto sim = Sim::Open(o, &error);
  EXPECT_NE(sim, nullptr) << error;
  return sim;
}

// testing/single_forager.xml: one SimBot at (0.2, 0) facing the source at (-0.5, 0), three
// pucks next to the source, the nest at (0.75, 0), a 2 m arena.
TEST(NearestBeaconTest, PicksUpAPuckAtTheSource) {
  auto sim = Open("testing/single_forager.xml");
  ASSERT_NE(sim, nullptr);
  EXPECT_EQ(sim->world().controller_name(), "nearest_beacon");
  ASSERT_TRUE(sim->RunUntil([&] { return sim->HoldsPuck("simbot_0"); }, 120, "holding a puck"));
  EXPECT_LT(sim->Distance("simbot_0", "source"), 0.6) << sim->Report();
  EXPECT_TRUE(sim->EventsInOrder("simbot_0", {"experiment_start", "pick_up"}));
  // It went for pucks only where it saw the source close (about 0.85 m, its at_source).
  EXPECT_TRUE(sim->NoEventIn("pick_up", sim->Beyond("source", 0.9)));
}

// Geometric perception: no pixels, the host's detections (forager_observation.percept).
TEST(NearestBeaconTest, ForagesOnTheHostsDetectionsWithoutPixels) {
  SimOptions o;
  o.scene = ScenePath("testing/single_forager.xml");
  o.controller = MY_CONTROLLER;
  o.params = MY_PARAMS;
  o.perception = "geometric";
  std::string error;
  auto sim = Sim::Open(o, &error);
  ASSERT_NE(sim, nullptr) << error;
  ASSERT_TRUE(sim->RunUntil([&] { return sim->deposited() >= 1; }, 240, "a puck deposited"));
  EXPECT_TRUE(sim->EventsInOrder("simbot_0", {"pick_up", "approach_nest", "deposit"}));
  EXPECT_TRUE(sim->NoEventIn("pick_up", sim->Beyond("source", 0.9)));
  EXPECT_TRUE(sim->NoEventIn("deposit", sim->Beyond("nest", 0.5)));
}

TEST(NearestBeaconTest, DepositsAPuckAtTheNest) {
  auto sim = Open("testing/single_forager.xml");
  ASSERT_NE(sim, nullptr);
  // Facing the nest 0.55 m ahead, a puck in its gripper (9.5 cm ahead of its centre).
  ASSERT_TRUE(sim->Place("simbot_0", {0.2, 0.0, 0.0}));
  ASSERT_TRUE(sim->Place("puck_00", {0.295, 0.0, 0.0}));
  ASSERT_TRUE(sim->HoldsPuck("simbot_0")) << sim->Report();
  ASSERT_TRUE(sim->RunUntil([&] { return sim->deposited() >= 1; }, 120, "a puck deposited"));
  EXPECT_TRUE(sim->EventsInOrder("simbot_0", {"approach_nest", "deposit"}));
  EXPECT_LT(sim->Distance("puck_00", "nest"), 0.35) << sim->Report();
  EXPECT_TRUE(sim->NoEventIn("deposit", sim->Beyond("nest", 0.5)));
  // It backs away and leaves the puck there.
  ASSERT_TRUE(sim->RunTo(sim->time() + 3));
  EXPECT_FALSE(sim->HoldsPuck("simbot_0")) << sim->Report();
}

// testing/split.xml: simbot_0 at (-0.15, -0.15) facing north, simbot_1 at (0.15, 0.15) facing
// south; the green beacon_0 stands at (0, 0.9), the cyan beacon_1 at (0, -0.9), 1.8 m apart;
// nest and source lie beyond the markers' 1.5 m sighting range. Judged on the mean distances
// over the last 40 of 60 s, since a robot at its beacon wanders around it: within 0.8 m of its
// beacon on average, and less than half as far from it as from the other.
::testing::AssertionResult EndAtBeacons(Sim* sim, const int goal[2]) {
  double own[2] = {0, 0};    // summed distance of simbot_k to the beacon it should be at
  double other[2] = {0, 0};  // ... and to the other one
  int samples = 0;
  auto r = sim->RunTo(60, [&] {
    if (sim->time() < 20) return;
    const forager::WorldView v = sim->View();
    for (int k = 0; k < 2; ++k) {
      const auto& bot = v.robots[k];
      const auto& mine = v.beacons[goal[k]];
      const auto& theirs = v.beacons[1 - goal[k]];
      own[k] += std::hypot(bot.x - mine.x, bot.y - mine.y);
      other[k] += std::hypot(bot.x - theirs.x, bot.y - theirs.y);
    }
    ++samples;
  });
  if (!r) return r;
  std::string wrong;
  for (int k = 0; k < 2; ++k) {
    const double mean_own = own[k] / samples, mean_other = other[k] / samples;
    if (mean_own >= 0.8 || 2 * mean_own >= mean_other) {
      wrong += "simbot_" + std::to_string(k) + ": mean distance " + std::to_string(mean_own) +
               " m to beacon_" + std::to_string(goal[k]) + ", " + std::to_string(mean_other) +
               " m to the other\n";
    }
  }
  if (wrong.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << wrong << sim->Report();
}

TEST(NearestBeaconTest, TwoRobotsWithDifferentListsEndAtDifferentBeacons) {
  // Each knows one beacon, the one it does NOT start nearer.
  auto sim = Open("testing/split.xml", {{"simbot_0", {"green"}}, {"simbot_1", {"cyan"}}});
  ASSERT_NE(sim, nullptr);
  EXPECT_TRUE(sim->ReachesWithin("simbot_0", "beacon_0", 0.5, 40));
  const int goal[2] = {0, 1};  // simbot_0 at beacon_0 (green), simbot_1 at beacon_1 (cyan)
  EXPECT_TRUE(EndAtBeacons(sim.get(), goal));
  const auto first0 = sim->Events("simbot_0", "follow_beacon");
  const auto first1 = sim->Events("simbot_1", "follow_beacon");
  ASSERT_FALSE(first0.empty() || first1.empty()) << sim->Report();
  EXPECT_EQ(first0.front().detail, "green");
  EXPECT_EQ(first1.front().detail, "cyan");
}

TEST(NearestBeaconTest, KnowingBothBeaconsEachRobotGoesToTheNearerOne) {
  // The scene's lists: simbot_0 "green,cyan", simbot_1 "cyan,green". The priority forager
  // sends each to the first of its list (thesis Figure 5.2); this controller sends each to the
  // beacon it sees nearer: simbot_0, put 0.4 m from cyan (1.4 m from green), to cyan;
  // simbot_1, 0.4 m from green, to green. (From the scene's start, 0.76 m against 1.06 m, both
  // beacons' markers show on the same image row: the image's distance cannot tell them apart.)
  auto sim = Open("testing/split.xml");
  ASSERT_NE(sim, nullptr);
  ASSERT_TRUE(sim->Place("simbot_0", {-0.15, -0.5, 1.5708}));
  ASSERT_TRUE(sim->Place("simbot_1", {0.15, 0.5, -1.5708}));
  const int goal[2] = {1, 0};
  EXPECT_TRUE(EndAtBeacons(sim.get(), goal));
}

}  // namespace
