// The public in-loop test API itself (forager/testing.h): setting a scene up, scripting the
// beacons, reading the world, and what its failures say. Cameras are off where what is checked
// does not depend on what the robots see.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../common/process.h"
#include "forager/testing.h"

namespace forager {
namespace {

using testing::Sim;
using testing::SimOptions;

// split.xml: simbot_0 at (0, -0.15) facing north, simbot_1 at (0, 0.15) facing south, beacon_0
// (green) at (0, 0.9) and beacon_1 (cyan) at (0, -0.9), both facing +x; 3 pucks at the source.
SimOptions Split(bool render = false) {
  SimOptions o;
  o.scene = testing::ScenePath("testing/split.xml");
  o.render = render;
  return o;
}

std::unique_ptr<Sim> Open(const SimOptions& o) {
  std::string error;
  auto sim = Sim::Open(o, &error);
  EXPECT_NE(sim, nullptr) << error;
  return sim;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(TestingApiTest, ScenesAreFoundInTheInstallLayout) {
  // The build tree has the install's layout: <libdir>/../share/forager/models.
  EXPECT_EQ(testing::ScenePath("thesis_hsi.xml"),
            std::string(FORAGER_BINARY_DIR) + "/share/forager/models/thesis_hsi.xml");
  SimOptions o = Split();
  o.scene = "testing/split.xml";  // not a file here (the source root): an installed scene
  auto sim = Open(o);
  ASSERT_NE(sim, nullptr);
  EXPECT_EQ(sim->world().config().robots.size(), 2u);
}

TEST(TestingApiTest, KeysAtGivenTimesMoveTheBeacons) {
  auto sim = Open(Split());
  ASSERT_NE(sim, nullptr);
  const Pose2 b0 = *sim->Where("beacon_0"), b1 = *sim->Where("beacon_1");
  sim->PressKey(0.5, 'w');  // beacon 0 forwards (+x) at 0.15 m/s ...
  sim->PressKey(2.5, 'q');  // ... for 2 s, then stop
  ASSERT_TRUE(sim->RunTo(4.0));
  const Pose2 moved = *sim->Where("beacon_0");
  EXPECT_NEAR(moved.x - b0.x, 0.30, 0.05);
  EXPECT_NEAR(moved.y, b0.y, 0.02);
  EXPECT_NEAR(sim->Where("beacon_1")->x, b1.x, 0.01) << "beacon_1 got no key";
  // A timeline file: beacon 1 turns left on the spot for 1 s, its wheels at -+0.075 m/s on an
  // 8 cm track: 1.875 rad; times are absolute.
  const std::string dir = testing::MakeTempDir("timeline");
  testing::WriteFile(dir + "/ops.csv",
                     "time_s,key,action\n4.5,j,press\n4.6,j,release\n"
                     "5.5,o,press\n");
  ASSERT_TRUE(sim->LoadTimeline(dir + "/ops.csv"));
  ASSERT_TRUE(sim->RunTo(7.0));
  const Pose2 turned = *sim->Where("beacon_1");
  EXPECT_NEAR(turned.heading - b1.heading, 1.875, 0.1) << sim->Report();
  EXPECT_NEAR(std::hypot(turned.x - b1.x, turned.y - b1.y), 0, 0.03) << "turned on the spot";
  EXPECT_NEAR(sim->Where("beacon_0")->x, moved.x, 0.01) << "beacon_0 stays stopped";
  EXPECT_FALSE(sim->LoadTimeline(dir + "/missing.csv"));
}

TEST(TestingApiTest, PlacesAndReadsPosesAndPucks) {
  auto sim = Open(Split());
  ASSERT_NE(sim, nullptr);
  ASSERT_TRUE(sim->Place("simbot_0", {1.0, -0.5, M_PI / 2}));
  ASSERT_TRUE(sim->Place("beacon_1", {1.0, 0.5, 0}));
  const Pose2 p = *sim->Where("simbot_0");
  EXPECT_NEAR(p.x, 1.0, 1e-9);
  EXPECT_NEAR(p.y, -0.5, 1e-9);
  EXPECT_NEAR(p.heading, M_PI / 2, 1e-5);  // the body's frame from the model's 6-digit quat
  EXPECT_NEAR(sim->Distance("simbot_0", "beacon_1"), 1.0, 1e-9);
  EXPECT_NEAR(sim->Where("nest")->x, 2.25, 1e-6);
  EXPECT_NEAR(sim->Where("source")->x, -2.0, 1e-6);
  EXPECT_TRUE(sim->Where("simbot_0_eye").has_value()) << "a site";
  EXPECT_TRUE(sim->Where("wall_north").has_value()) << "a geom";
  EXPECT_FALSE(sim->Where("no_such_thing").has_value());
  const ::testing::AssertionResult bad = sim->Place("simbot_9", {0, 0, 0});
  EXPECT_FALSE(bad);
  EXPECT_TRUE(Contains(bad.message(), "'simbot_9' is no robot, beacon or puck")) << bad.message();

  // A puck in simbot_0's gripper (9.5 cm ahead of its centre, between the arms): the world
  // sees it held; MovePuck keeps a supply puck's state, Place puts it in play as taken.
  EXPECT_FALSE(sim->HoldsPuck("simbot_0"));
  ASSERT_TRUE(sim->Place("puck_00", {1.0, -0.5 + 0.095, 0}));
  EXPECT_TRUE(sim->HoldsPuck("simbot_0")) << sim->Report();
  EXPECT_STREQ(sim->View().puck_states[0], "taken");
  ASSERT_TRUE(sim->MovePuck("puck_01", -2.1, 0.2));
  EXPECT_STREQ(sim->View().puck_states[1], "supply");
  EXPECT_NEAR(sim->Where("puck_01")->y, 0.2, 1e-9);
}

TEST(TestingApiTest, PrioritiesAndParametersAreTheTestsChoice) {
  SimOptions o = Split();
  o.priorities = {{"simbot_0", {"cyan"}}};
  o.params = testing::ScenePath("params/simbot.json");
  auto sim = Open(o);
  ASSERT_NE(sim, nullptr);
  EXPECT_EQ(sim->world().config().robots[0].priorities, std::vector<std::string>({"cyan"}));
  EXPECT_EQ(sim->world().config().robots[1].priorities, std::vector<std::string>({"cyan", "green"}))
      << "the scene's list";
  // What the controller was given: its describe() names its list.
  ASSERT_TRUE(sim->RunTo(0.2));
  EXPECT_TRUE(Contains(sim->world().Describe(0), "\"priorities\":[\"cyan\"]"))
      << sim->world().Describe(0);

  std::string error;
  o.priorities = {{"simbot_7", {"green"}}};
  EXPECT_EQ(Sim::Open(o, &error), nullptr);
  EXPECT_TRUE(Contains(error, "priorities for 'simbot_7': no such camera robot")) << error;
  o.priorities.clear();
  o.params = "/nonexistent/params.json";
  EXPECT_EQ(Sim::Open(o, &error), nullptr);
  EXPECT_TRUE(Contains(error, "/nonexistent/params.json")) << error;
  o.params.clear();
  o.controller = "/nonexistent/libmine.so";
  EXPECT_EQ(Sim::Open(o, &error), nullptr);
  EXPECT_EQ(error, "controller library /nonexistent/libmine.so: no such file");
}

TEST(TestingApiTest, FailuresSayWhatHappened) {
  auto sim = Open(Split());
  ASSERT_NE(sim, nullptr);
  const testing::Zone start1 = sim->Within("simbot_1", 0.05);  // where simbot_1 starts
  const ::testing::AssertionResult timeout =
      sim->RunUntil([] { return false; }, 1.0, "the impossible");
  ASSERT_FALSE(timeout);
  const std::string m = timeout.message();
  EXPECT_TRUE(Contains(m, "not the impossible by t=1.0 s")) << m;
  EXPECT_TRUE(Contains(m, "simbot_0 at (")) << m;
  EXPECT_TRUE(Contains(m, "beacon_1 (cyan) at (")) << m;
  EXPECT_TRUE(Contains(m, "no puck")) << m;
  EXPECT_TRUE(Contains(m, "simbot_1 experiment_start")) << m;

  const auto order = sim->EventsInOrder("simbot_0", {"experiment_start", "deposit"});
  ASSERT_FALSE(order);
  EXPECT_TRUE(Contains(order.message(), "experiment_start (seen), deposit")) << order.message();
  EXPECT_TRUE(Contains(order.message(), "missing from 'deposit' on")) << order.message();
  EXPECT_TRUE(sim->EventsInOrder("simbot_0", {"experiment_start"}));

  const auto zone = sim->NoEventIn("experiment_start", start1);
  ASSERT_FALSE(zone);
  EXPECT_TRUE(Contains(zone.message(), "1 experiment_start event(s) within 0.05 m of simbot_1"))
      << zone.message();
  EXPECT_TRUE(sim->NoEventIn("experiment_start", start1, "simbot_0"));
  EXPECT_FALSE(sim->NoEventIn("pick_up", sim->Within("no_such_thing", 1)));

  const auto far = sim->ReachesWithin("simbot_0", "nest", 0.1, 2.0);
  ASSERT_FALSE(far);
  EXPECT_TRUE(Contains(far.message(), "not simbot_0 within 0.10 m of nest by t=2.0 s"))
      << far.message();
  EXPECT_TRUE(Contains(far.message(), "closest: ")) << far.message();
}

}  // namespace
}  // namespace forager
