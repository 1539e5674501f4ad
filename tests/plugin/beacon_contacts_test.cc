// forager_beacon_contacts, through the public test API (forager/testing.h) with real MuJoCo
// physics: "all" (the thesis' BeaconBot, a SimBot without gripper and camera) touches what it
// meets; "walls" passes through pucks, robots and other beacons and stops at the walls.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "forager/testing.h"

namespace forager {
namespace {

using testing::Sim;
using testing::SimOptions;

const std::string kController = std::string(FORAGER_BINARY_DIR) + "/lib/libforager_priority.so";
// split.xml: beacon_0 at (0, 0.9) facing +x, the east fence at x = 2.49.
const std::string kScene = "models/testing/split.xml";

SimOptions Options(const std::string& contacts) {
  SimOptions o;
  o.scene = kScene;
  o.controller = kController;
  o.render = false;
  o.scene_set = {{"forager_beacon_contacts", contacts}};
  return o;
}

// What beacon_0 met driving east to the east wall through `robot` (facing it), beacon_1 and
// `puck`, which the caller places in its way.
struct Drive {
  Pose2 beacon0, beacon1, puck;
  double nearest_robot = 1e9;  // beacon_0's closest approach to the robot, centre to centre, m
  int with_movers = 0;  // contacts of a beacon with anything that moves, summed over steps
  int with_walls = 0;   // contacts of beacon_0 with what does not move, summed over steps
};

struct DriveSetup {
  SimOptions options;
  std::vector<std::pair<std::string, Pose2>> place;  // before the drive
  std::string robot, puck;
  double until_s = 19.0;
};

Drive DriveEast(const DriveSetup& setup) {
  Drive r;
  std::string error;
  auto sim = Sim::Open(setup.options, &error);
  EXPECT_NE(sim, nullptr) << error;
  if (!sim) return r;
  for (const auto& [name, pose] : setup.place) EXPECT_TRUE(sim->Place(name, pose));
  sim->PressKey(0.1, 'w');
  const mjModel* m = sim->model();
  const mjData* d = sim->data();
  const int b0 = mj_name2id(m, mjOBJ_BODY, "beacon_0");
  const int b1 = mj_name2id(m, mjOBJ_BODY, "beacon_1");
  const int robot = mj_name2id(m, mjOBJ_BODY, setup.robot.c_str());
  EXPECT_TRUE(sim->RunTo(setup.until_s, [&] {
    r.nearest_robot = std::min(r.nearest_robot, std::hypot(d->xpos[3 * b0] - d->xpos[3 * robot],
                                                           d->xpos[3 * b0 + 1] - d->xpos[3 * robot + 1]));
    for (int c = 0; c < d->ncon; ++c) {
      const int g1 = m->geom_bodyid[d->contact[c].geom1];
      const int g2 = m->geom_bodyid[d->contact[c].geom2];
      for (const auto& [a, other] : {std::pair{g1, g2}, std::pair{g2, g1}}) {
        if (a != b0 && a != b1) continue;
        if (m->body_weldid[other] == 0) {
          r.with_walls += a == b0;
        } else {
          ++r.with_movers;
        }
      }
    }
  }));
  r.beacon0 = *sim->Where("beacon_0");
  r.beacon1 = *sim->Where("beacon_1");
  r.puck = *sim->Where(setup.puck);
  return r;
}

// split.xml: simbot_0 (its controller blind: it wanders), beacon_1 and puck_00 stand in the way.
Drive DriveEast(const std::string& contacts) {
  return DriveEast(
      {Options(contacts),
       {{"simbot_0", {0.25, 0.9, M_PI}}, {"beacon_1", {0.6, 0.9, 0}}, {"puck_00", {1.2, 0.9, 0}}},
       "simbot_0",
       "puck_00"});
}

TEST(BeaconContactsTest, WallsBeaconsPassThroughWhatMovesAndStopAtTheWall) {
  const Drive r = DriveEast("walls");
  // 0.15 m/s for 18.9 s would be 2.8 m: the fence stops it with its 5 cm half-side at 2.49.
  EXPECT_NEAR(r.beacon0.x, 2.44, 0.02);
  EXPECT_NEAR(r.beacon0.y, 0.9, 0.02);
  EXPECT_GT(r.with_walls, 0);
  EXPECT_EQ(r.with_movers, 0);
  // Their 10 cm chassis overlapped: beacon_0 went through the robot.
  EXPECT_LT(r.nearest_robot, 0.05);
  EXPECT_NEAR(r.beacon1.x, 0.6, 0.005) << "beacon_0 went through beacon_1";
  EXPECT_NEAR(r.puck.x, 1.2, 0.005) << "and through the puck";
  EXPECT_NEAR(r.puck.y, 0.9, 0.005);
}

TEST(BeaconContactsTest, AllBeaconsPushWhatTheyMeetAsTheThesisBeaconBot) {
  const Drive r = DriveEast("all");
  EXPECT_GT(r.with_movers, 0);
  EXPECT_GT(r.nearest_robot, 0.09) << "the robot and beacon_0 never overlap";
  // The robot in its way (its drive holding it) keeps beacon_0 far from the wall.
  EXPECT_LT(r.beacon0.x, 2.0);
}

// The Bupimo HSI scene's beacons are markers the operator carries (thesis 5.3.2.2), and the
// scene says so (forager_beacon_contacts walls, models/generate.py): a Bupimo in the way does
// not stop one, and followers round it cannot pin it. Its east fence is at 0.94, a block's
// half-side 5 cm; bupimo_0 faces the beacon, the others stand where the scene puts them.
DriveSetup BupimoDrive() {
  SimOptions o;
  o.scene = "models/bupimo_hsi.xml";
  o.controller = kController;
  o.render = false;
  o.operator_spec = "none";
  return {o,
          {{"beacon_0", {-0.5, -0.7, 0}},
           {"bupimo_0", {-0.25, -0.7, M_PI}},
           {"beacon_1", {0.0, -0.7, 0}},
           {"puck_00", {0.3, -0.7, 0}}},
          "bupimo_0",
          "puck_00",
          12.0};
}

TEST(BeaconContactsTest, TheBupimoScenesCarriedBeaconsPassThroughTheRobots) {
  const Drive r = DriveEast(BupimoDrive());
  EXPECT_NEAR(r.beacon0.x, 0.89, 0.02);
  EXPECT_NEAR(r.beacon0.y, -0.7, 0.02);
  EXPECT_GT(r.with_walls, 0);
  EXPECT_EQ(r.with_movers, 0);
  EXPECT_LT(r.nearest_robot, 0.05);
  EXPECT_NEAR(r.puck.x, 0.3, 0.005);
  // The same scene with beacons that touch everything: the Bupimo in the way holds it back.
  DriveSetup all = BupimoDrive();
  all.options.scene_set = {{"forager_beacon_contacts", "all"}};
  const Drive a = DriveEast(all);
  EXPECT_GT(a.with_movers, 0);
  EXPECT_LT(a.beacon0.x, 0.6);
}

TEST(BeaconContactsTest, BadValuesAndAClashingContactBitAreRefusedByName) {
  std::string error;
  EXPECT_EQ(Sim::Open(Options("sometimes"), &error), nullptr);
  EXPECT_NE(error.find("forager_beacon_contacts: expected 'all' or 'walls', found 'sometimes'"),
            std::string::npos)
      << error;
  // A scene geom already using the bit that keeps the beacons to the walls.
  std::ifstream in(kScene);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string at = "name=\"fence_east\" class=\"fence\"";
  ASSERT_NE(xml.find(at), std::string::npos);
  xml.replace(xml.find(at), at.size(), at + " conaffinity=\"1073741825\"");
  SimOptions o = Options("walls");
  o.scene_xml = xml;
  error.clear();
  EXPECT_EQ(Sim::Open(o, &error), nullptr);
  EXPECT_NE(error.find("geom 'fence_east' uses contact bit 30"), std::string::npos) << error;
  // The same scene with the thesis' beacons is fine.
  o.scene_set.clear();
  error.clear();
  EXPECT_NE(Sim::Open(o, &error), nullptr) << error;
}

// The thesis' swarm alone has no beacons: under approach si on a scene with beacons the world
// parks them out of play (touching nothing) and neither an operator nor keys move them; under
// hsi the same operator drives them on the same scene.
TEST(BeaconContactsTest, UnderSiTheBeaconsAreOutOfPlayAndNothingMovesThem) {
  auto open = [](const std::string& approach) {
    SimOptions o;
    o.scene = "models/thesis_hsi.xml";
    o.controller = kController;
    o.render = false;
    o.approach = approach;
    o.operator_spec = "scripted";
    std::string error;
    auto sim = Sim::Open(o, &error);
    EXPECT_NE(sim, nullptr) << error;
    return sim;
  };
  auto hsi = open("hsi");
  auto si = open("si");
  ASSERT_TRUE(hsi && si);
  for (const std::string b : {"beacon_0", "beacon_1"}) {
    const Pose2 start = *hsi->Where(b);
    const Pose2 parked = *si->Where(b);
    EXPECT_DOUBLE_EQ(parked.x, start.x) << b;
    EXPECT_DOUBLE_EQ(parked.y, start.y - 1000.0) << b;
    EXPECT_DOUBLE_EQ(parked.heading, start.heading) << b;
  }
  EXPECT_FALSE(si->Place("beacon_0", {0, 0, 0}));
  si->PressKey(1.0, 'w');
  si->PressKey(1.0, 'i');

  const mjModel* m = si->model();
  const mjData* d = si->data();
  const int b0 = mj_name2id(m, mjOBJ_BODY, "beacon_0");
  const int b1 = mj_name2id(m, mjOBJ_BODY, "beacon_1");
  int contacts = 0;
  const Pose2 parked0 = *si->Where("beacon_0");
  ASSERT_TRUE(si->RunTo(60.0, [&] {
    for (int c = 0; c < d->ncon; ++c) {
      for (int g : {d->contact[c].geom1, d->contact[c].geom2}) {
        const int body = m->body_rootid[m->geom_bodyid[g]];
        contacts += body == b0 || body == b1;
      }
    }
  }));
  EXPECT_EQ(contacts, 0);
  const Pose2 still = *si->Where("beacon_0");
  EXPECT_DOUBLE_EQ(still.x, parked0.x);
  EXPECT_DOUBLE_EQ(still.y, parked0.y);
  EXPECT_DOUBLE_EQ(still.heading, parked0.heading);

  const Pose2 from = *hsi->Where("beacon_0");
  ASSERT_TRUE(hsi->RunTo(60.0));
  const Pose2 to = *hsi->Where("beacon_0");
  EXPECT_GT(std::hypot(to.x - from.x, to.y - from.y), 0.3) << "the scripted operator drove nothing";
}

}  // namespace
}  // namespace forager
