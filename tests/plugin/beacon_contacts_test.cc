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
  int with_movers = 0;         // contacts of beacon_0 with anything that moves, summed over steps
  int with_walls = 0;          // contacts of beacon_0 with what does not move, summed over steps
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
    r.nearest_robot =
        std::min(r.nearest_robot, std::hypot(d->xpos[3 * b0] - d->xpos[3 * robot],
                                             d->xpos[3 * b0 + 1] - d->xpos[3 * robot + 1]));
    for (int c = 0; c < d->ncon; ++c) {
      const int g1 = m->geom_bodyid[d->contact[c].geom1];
      const int g2 = m->geom_bodyid[d->contact[c].geom2];
      for (const auto& [a, other] : {std::pair{g1, g2}, std::pair{g2, g1}}) {
        if (a != b0 && a != b1) continue;
        if (a != b0) continue;
        if (m->body_weldid[other] == 0) {
          ++r.with_walls;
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

// The Bupimo HSI scene's beacons are markers the operator holds and carries (thesis 5.3.2.2),
// and the scene says so (forager_beacon_contacts held, models/generate.py): a Bupimo in the way
// does not stop one that moves, nor does the beacon shove it, and beacon_1 standing in the
// way lets it through too. Its east fence is at 0.94, a block's half-side 5 cm; bupimo_0 faces
// the beacon, the others stand where the scene puts them.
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

TEST(BeaconContactsTest, TheBupimoScenesMovingBeaconsPassOverTheRobots) {
  for (const std::string contacts : {"", "walls"}) {
    DriveSetup carried = BupimoDrive();
    if (!contacts.empty()) carried.options.scene_set = {{"forager_beacon_contacts", contacts}};
    const Drive r = DriveEast(carried);
    EXPECT_NEAR(r.beacon0.x, 0.89, 0.02) << contacts;
    EXPECT_NEAR(r.beacon0.y, -0.7, 0.02) << contacts;
    EXPECT_GT(r.with_walls, 0) << contacts;
    EXPECT_EQ(r.with_movers, 0) << contacts;
    EXPECT_LT(r.nearest_robot, 0.05) << contacts;
    EXPECT_NEAR(r.puck.x, 0.3, 0.005) << contacts;
    EXPECT_NEAR(r.beacon1.x, 0.0, 1e-6) << contacts;
  }
  // The same scene with beacons that touch everything: the Bupimo in the way holds it back.
  DriveSetup all = BupimoDrive();
  all.options.scene_set = {{"forager_beacon_contacts", "all"}};
  const Drive a = DriveEast(all);
  EXPECT_GT(a.with_movers, 0);
  EXPECT_LT(a.beacon0.x, 0.6);
}

// forager_beacon_contacts held: what a Bupimo following a standing beacon meets, and what the
// beacon does when the operator moves it on.
struct Held {
  Pose2 start, stood;           // beacon_0 at the start and after standing
  bool always_held = true;      // beacon_held(0) at every step while it stood
  int touched = 0;              // steps with a contact between beacon_0 and bupimo_0
  double nearest = 1e9;         // beacon_0 to bupimo_0, centre to centre, while it stood
  double nearest_moving = 1e9;  // the same while it moved
  int touched_moving = 0;       // contacts of beacon_0 with what moves, while it moved
  bool held_moving = false;     // beacon_held(0) at some step while it moved
};

// bupimo_0 (green first) faces beacon_0 (green) 30 cm away, renders, follows it for `stand_s`;
// then the operator drives beacon_0 east, through bupimo_0, for 4 s.
Held FollowHeldBeacon(const std::string& contacts, double stand_s) {
  Held r;
  SimOptions o;
  o.scene = "models/bupimo_hsi.xml";
  o.controller = kController;
  o.operator_spec = "none";
  o.scene_set = {{"forager_beacon_contacts", contacts}};
  std::string error;
  auto sim = Sim::Open(o, &error);
  EXPECT_NE(sim, nullptr) << error;
  if (!sim) return r;
  EXPECT_TRUE(sim->Place("beacon_0", {-0.5, -0.7, 0}));
  EXPECT_TRUE(sim->Place("bupimo_0", {-0.2, -0.7, M_PI}));
  sim->PressKey(stand_s, 'w');
  const mjModel* m = sim->model();
  const mjData* d = sim->data();
  const int b0 = mj_name2id(m, mjOBJ_BODY, "beacon_0");
  const int robot = mj_name2id(m, mjOBJ_BODY, "bupimo_0");
  r.start = *sim->Where("beacon_0");
  EXPECT_TRUE(sim->RunTo(stand_s + 4.0, [&] {
    const bool moving = d->time > stand_s + 0.2;
    const bool held = sim->world().beacon_held(0);
    const double gap = std::hypot(d->xpos[3 * b0] - d->xpos[3 * robot],
                                  d->xpos[3 * b0 + 1] - d->xpos[3 * robot + 1]);
    int touching = 0, with_movers = 0;
    for (int c = 0; c < d->ncon; ++c) {
      const int a = m->body_rootid[m->geom_bodyid[d->contact[c].geom1]];
      const int b = m->body_rootid[m->geom_bodyid[d->contact[c].geom2]];
      if (a != b0 && b != b0) continue;
      const int other = a == b0 ? b : a;
      touching += other == robot;
      with_movers += m->body_weldid[other] != 0;
    }
    if (d->time < stand_s) {
      r.always_held = r.always_held && held;
      r.touched += touching > 0;
      r.nearest = std::min(r.nearest, gap);
      r.stood = *sim->Where("beacon_0");
    } else if (moving) {
      r.held_moving = r.held_moving || held;
      r.nearest_moving = std::min(r.nearest_moving, gap);
      r.touched_moving += with_movers;
    }
  }));
  return r;
}

// The Bupimo HSI scene's beacons are held (models/generate.py BUPIMO_BEACON_CONTACTS): its
// follower presses on the standing beacon, which does not give way, then the beacon is carried
// over it. The same follower pushes a beacon that touches everything away (2 mm/s: it is as
// heavy, BUPIMO_BEACON_MASS).
TEST(BeaconContactsTest, AHeldBeaconStopsItsFollowersAndIsCarriedOverThemWhenItMoves) {
  const Held h = FollowHeldBeacon("held", 20.0);
  EXPECT_TRUE(h.always_held);
  EXPECT_GT(h.touched, 1000) << "the follower pressed on it for more than 10 s";
  EXPECT_NEAR(h.stood.x, h.start.x, 1e-9);
  EXPECT_NEAR(h.stood.y, h.start.y, 1e-9);
  EXPECT_NEAR(h.stood.heading, h.start.heading, 1e-9);
  // Arm tips against the block's face at 0.17 m: the contact's softness, 1 mm.
  EXPECT_GT(h.nearest, 0.167);
  EXPECT_FALSE(h.held_moving);
  EXPECT_EQ(h.touched_moving, 0);
  EXPECT_LT(h.nearest_moving, 0.05) << "carried over bupimo_0";

  const Held a = FollowHeldBeacon("all", 20.0);
  EXPECT_GT(a.touched, 1000);
  EXPECT_LT(a.stood.x, a.start.x - 0.02) << "pushed west by its follower";
  EXPECT_FALSE(a.always_held) << "beacon_held is for held beacons only";
  EXPECT_GT(a.touched_moving, 0);
}

// A held beacon set down over a robot stays carried (touching only the walls, so it does not
// shove the robot away) until nothing that moves overlaps it; then it is held where it stands.
TEST(BeaconContactsTest, AHeldBeaconIsSetDownOnlyWhereNothingThatMovesLies) {
  SimOptions o;
  o.scene = "models/bupimo_hsi.xml";
  o.controller = kController;
  o.render = false;
  std::string error;
  auto sim = Sim::Open(o, &error);
  ASSERT_NE(sim, nullptr) << error;
  EXPECT_TRUE(sim->world().beacon_held(0)) << "standing clear at the start";
  EXPECT_TRUE(sim->world().beacon_held(1));
  ASSERT_TRUE(sim->Place("bupimo_0", {0.3, -0.7, M_PI}));
  ASSERT_TRUE(sim->Place("beacon_0", {0.32, -0.7, 0}));
  EXPECT_FALSE(sim->world().beacon_held(0));
  const mjModel* m = sim->model();
  const mjData* d = sim->data();
  const int b0 = mj_name2id(m, mjOBJ_BODY, "beacon_0");
  int with_movers = 0;
  bool held = false;
  ASSERT_TRUE(sim->RunTo(0.5, [&] {
    held = held || sim->world().beacon_held(0);
    for (int c = 0; c < d->ncon; ++c) {
      const int a = m->body_rootid[m->geom_bodyid[d->contact[c].geom1]];
      const int b = m->body_rootid[m->geom_bodyid[d->contact[c].geom2]];
      if (a == b0 || b == b0) with_movers += m->body_weldid[a == b0 ? b : a] != 0;
    }
  }));
  EXPECT_FALSE(held);
  EXPECT_EQ(with_movers, 0);
  ASSERT_TRUE(sim->Place("bupimo_0", {0.3, 0.3, 0}));
  ASSERT_TRUE(sim->RunTo(0.7));
  EXPECT_TRUE(sim->world().beacon_held(0)) << "set down at the next tick once clear";
  const Pose2 at = *sim->Where("beacon_0");
  EXPECT_NEAR(at.x, 0.32, 1e-6);
  EXPECT_NEAR(at.y, -0.7, 1e-6);
}

TEST(BeaconContactsTest, BadValuesAndAClashingContactBitAreRefusedByName) {
  std::string error;
  EXPECT_EQ(Sim::Open(Options("sometimes"), &error), nullptr);
  EXPECT_NE(error.find("forager_beacon_contacts: expected 'all', 'walls' or 'held', found "
                       "'sometimes'"),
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
