// The world's puck rules on the thesis scene, with real MuJoCo physics and the real controller
// library (cameras off: these rules do not depend on what the robots see), through the public
// test API (forager/testing.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "forager/testing.h"

namespace forager {
namespace {

using testing::Sim;
using testing::SimOptions;

const std::string kController = std::string(FORAGER_BINARY_DIR) + "/lib/libforager_priority.so";
const std::string kScene = "models/thesis_si.xml";

SimOptions RulesOptions(const std::string& scene) {
  SimOptions o;
  o.scene = scene;
  o.controller = kController;
  o.render = false;
  return o;
}

class WorldRulesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    sim_ = Sim::Open(RulesOptions(kScene), &error);
    ASSERT_TRUE(sim_) << error;
    m_ = sim_->model();
    d_ = sim_->data();
    world_ = &sim_->world();
  }

  void StepTo(double t) { ASSERT_TRUE(sim_->RunTo(t)); }

  int Count(const char* state) const {
    int n = 0;
    for (const char* s : world_->View().puck_states) n += std::strcmp(s, state) == 0;
    return n;
  }

  // Index of the first puck in `state`, or -1.
  int First(const char* state) const {
    const auto states = world_->View().puck_states;
    for (size_t p = 0; p < states.size(); ++p) {
      if (std::strcmp(states[p], state) == 0) return static_cast<int>(p);
    }
    return -1;
  }

  // Puts puck p at (x, y) on the floor, at rest, its state unchanged.
  void Place(int p, double x, double y) {
    ASSERT_TRUE(sim_->MovePuck(world_->config().pucks[p].name, x, y));
  }

  std::unique_ptr<Sim> sim_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  World* world_ = nullptr;
};

TEST_F(WorldRulesTest, ParkedPucksStayOutOfThePhysicsAndLaidOutOnesJoinIt) {
  const WorldView v0 = world_->View();
  ASSERT_EQ(Count("supply"), 3);
  ASSERT_EQ(Count("parked"), 27);
  for (size_t p = 0; p < v0.pucks.size(); ++p) {
    const int g = world_->config().pucks[p].contact_geom;
    const bool parked = std::strcmp(v0.puck_states[p], "parked") == 0;
    EXPECT_EQ(m_->geom_contype[g] == 0 && m_->geom_conaffinity[g] == 0, parked) << p;
  }
  StepTo(5.0);
  // Without contacts a parked puck would fall through the floor; it stays pinned instead.
  const WorldView v1 = world_->View();
  for (size_t p = 0; p < v1.pucks.size(); ++p) {
    if (std::strcmp(v1.puck_states[p], "parked") != 0) continue;
    EXPECT_EQ(v1.pucks[p].x, v0.pucks[p].x) << p;
    EXPECT_EQ(v1.pucks[p].y, v0.pucks[p].y) << p;
    EXPECT_NEAR(d_->xpos[3 * world_->config().pucks[p].body + 2], 0.015, 1e-9) << p;
  }
  // A supply puck lies on the floor under physics: it did not sink either.
  const int s = First("supply");
  EXPECT_NEAR(d_->xpos[3 * world_->config().pucks[s].body + 2], 0.015, 2e-3);
}

// The scene writes its parked pucks without contacts (models/generate.py puck()); one the
// world lays out at the source touches as the pucks in play at the start do, with its hull.
TEST_F(WorldRulesTest, APuckLaidOutFromItsParkingTouchesAsThePucksInPlayDo) {
  const auto& pucks = world_->config().pucks;
  const int first = First("supply");
  ASSERT_GE(first, 0);
  const int hull = pucks[first].contact_geom;
  ASSERT_NE(hull, pucks[first].geom) << "the thesis scene's pucks touch with their hulls";
  const int bits[2] = {m_->geom_contype[hull], m_->geom_conaffinity[hull]};
  ASSERT_NE(bits[0] | bits[1], 0);
  std::vector<int> parked;
  for (size_t p = 0; p < pucks.size(); ++p) {
    if (std::strcmp(world_->View().puck_states[p], "parked") == 0) parked.push_back(p);
  }
  ASSERT_FALSE(parked.empty());
  // Taken away from the source: the world lays out a parked one in its place.
  StepTo(1.0);
  Place(first, 0.0, 0.0);
  StepTo(3.0);
  ASSERT_EQ(world_->taken_from_source(), 1);
  int laid_out = 0;
  for (int p : parked) {
    if (std::strcmp(world_->View().puck_states[p], "supply") != 0) continue;
    ++laid_out;
    EXPECT_EQ(m_->geom_contype[pucks[p].contact_geom], bits[0]) << p;
    EXPECT_EQ(m_->geom_conaffinity[pucks[p].contact_geom], bits[1]) << p;
    EXPECT_EQ(m_->geom_contype[pucks[p].geom] | m_->geom_conaffinity[pucks[p].geom], 0)
        << p << ": its drawn cylinder still touches nothing";
  }
  EXPECT_EQ(laid_out, 1);
}

TEST_F(WorldRulesTest, ASupplyPuckStuckAtTheWallGoesBackToTheSourceAfter30s) {
  StepTo(1.0);
  const int p = First("supply");
  ASSERT_GE(p, 0);
  // Against the west wall's bar (inner face at x = -2.49), 0.56 m from the source: still in
  // the supply zone, but out of any gripper's reach.
  Place(p, -2.47, 0.30);
  StepTo(30.5);
  EXPECT_EQ(world_->returned_to_source(), 0) << "not before 30 s";
  StepTo(32.0);
  EXPECT_EQ(world_->returned_to_source(), 1);
  EXPECT_EQ(world_->returned_stuck(), 1) << "and why";
  EXPECT_EQ(world_->returned_dropped(), 0);
  EXPECT_EQ(world_->taken_from_source(), 0);
  // Three pucks lie at the source again, none of them at the wall.
  const WorldView v = world_->View();
  int supply = 0;
  for (size_t q = 0; q < v.pucks.size(); ++q) {
    if (std::strcmp(v.puck_states[q], "supply") != 0) continue;
    ++supply;
    EXPECT_LT(std::hypot(v.pucks[q].x - v.source_x, v.pucks[q].y - v.source_y), 0.75) << q;
    EXPECT_GT(v.pucks[q].x, -2.49 + 0.1) << q;
  }
  EXPECT_EQ(supply, 3);
}

TEST_F(WorldRulesTest, ADroppedPuckIsReturnedADepositedOneIsNot) {
  StepTo(1.0);
  const int dropped = First("supply");
  Place(dropped, -1.0, 2.0);  // in the arena, away from every robot: taken, then lying idle
  StepTo(1.3);
  EXPECT_EQ(world_->taken_from_source(), 1);
  EXPECT_STREQ(world_->View().puck_states[dropped], "taken");
  const int deposited = First("supply");
  const WorldView v = world_->View();
  Place(deposited, v.nest_x + 0.1, v.nest_y - 0.25);  // at rest inside the nest zone
  StepTo(3.0);
  EXPECT_STREQ(world_->View().puck_states[deposited], "deposited");
  EXPECT_EQ(world_->deposited(), 1);
  StepTo(40.0);
  EXPECT_EQ(world_->returned_to_source(), 1);
  EXPECT_EQ(world_->returned_dropped(), 1) << "and why";
  EXPECT_EQ(world_->returned_stuck(), 0);
  EXPECT_STREQ(world_->View().puck_states[deposited], "deposited");
  // The dropped puck went back to the stock: one taken fewer, and three at the source.
  EXPECT_EQ(world_->taken_from_source(), 1);  // the deposited one
  EXPECT_EQ(Count("supply"), 3);
  EXPECT_EQ(world_->deposited(), 1);
}

// forager_nest_clear_after: a counted deposit leaves the arena after that many seconds (out of
// the physics, never laid out again); the count stays. Without it (above) deposits stay.
// Thesis 5.3.1.1: when a puck is taken "another puck simply takes its place": refills go to the
// places of the scene's first supply pucks (on the arena's side of the source marker), never
// behind the marker, and wait while a place is occupied.
TEST_F(WorldRulesTest, RefillsTakeThePlacesOfTheFirstPucks) {
  StepTo(0.5);
  const WorldView v0 = world_->View();
  std::vector<std::pair<double, double>> places;
  for (size_t p = 0; p < v0.pucks.size(); ++p) {
    if (std::strcmp(v0.puck_states[p], "supply") == 0)
      places.push_back({v0.pucks[p].x, v0.pucks[p].y});
  }
  ASSERT_EQ(places.size(), 3u);
  for (const auto& [x, y] : places) EXPECT_GT(x, v0.source_x) << "the arena's side";
  // Take pucks away one by one (to the middle of the arena); each time the free place refills.
  for (int round = 0; round < 8; ++round) {
    const int p = First("supply");
    ASSERT_GE(p, 0);
    world_->PlacePuck(p, -0.5 + 0.1 * round, 1.5);
    StepTo(d_->time + 0.3);
    const WorldView v = world_->View();
    int supply = 0;
    for (size_t q = 0; q < v.pucks.size(); ++q) {
      if (std::strcmp(v.puck_states[q], "supply") != 0) continue;
      ++supply;
      EXPECT_GT(v.pucks[q].x, v.source_x) << "never behind the source marker";
      double nearest = 1e9;
      for (const auto& [x, y] : places)
        nearest = std::min(nearest, std::hypot(v.pucks[q].x - x, v.pucks[q].y - y));
      EXPECT_LT(nearest, 0.005) << "on a first puck's place";
    }
    EXPECT_EQ(supply, 3) << round;
  }
  EXPECT_EQ(world_->refills(), 8);
  // A robot standing on a free place holds its refill back until it leaves.
  const int p = First("supply");
  const Pose2 on{world_->View().pucks[p].x, world_->View().pucks[p].y, 0};
  world_->PlacePuck(p, 1.0, 1.5);
  world_->PlaceRobot(0, on);
  StepTo(d_->time + 0.3);
  EXPECT_EQ(Count("supply"), 2);
  EXPECT_EQ(world_->refills(), 8);
  world_->PlaceRobot(0, Pose2{0.0, -1.5, 0});
  StepTo(d_->time + 0.3);
  EXPECT_EQ(Count("supply"), 3);
  EXPECT_EQ(world_->refills(), 9);
}

// The operator's view of who holds a puck: a puck just picked at the source is still `supply`
// (within the supply zone) but it is in the gripper, so the robot holds one.
TEST_F(WorldRulesTest, APuckJustPickedAtTheSourceIsHeld) {
  StepTo(0.5);
  const int p = First("supply");
  ASSERT_GE(p, 0);
  const WorldView v0 = world_->View();
  const Pose2 at{v0.source_x + 0.3, v0.source_y, 0};  // facing +x, inside the supply zone
  world_->PlaceRobot(0, at);
  // Between the gripper's cuboids, its state unchanged (supply).
  ASSERT_TRUE(sim_->MovePuck(world_->config().pucks[p].name, at.x + 0.09, at.y));
  ASSERT_STREQ(world_->View().puck_states[p], "supply");
  EXPECT_TRUE(world_->View().robot_has_puck[0]);
  world_->PlaceRobot(0, Pose2{at.x, at.y + 0.5, 0});
  EXPECT_FALSE(world_->View().robot_has_puck[0]);
}

// Why a dropped puck was returned: a gripper held it (the puck nearest the prop in a robot's
// gripper region) and the robot lost it, or it was never held, only pushed: here ahead of the
// puck the robot holds, in the same gripper region (what a robot carrying a puck does to a
// second one at the source).
TEST_F(WorldRulesTest, AReturnedPuckSaysWhetherAGripperHeldIt) {
  StepTo(0.5);
  const int held = First("supply");
  ASSERT_GE(held, 0);
  const std::string held_name = world_->config().pucks[held].name;
  std::string ahead_name;
  for (size_t p = 0; p < world_->config().pucks.size(); ++p) {
    if (std::strcmp(world_->View().puck_states[p], "supply") == 0 && static_cast<int>(p) != held) {
      ahead_name = world_->config().pucks[p].name;
      break;
    }
  }
  ASSERT_FALSE(ahead_name.empty());
  const Pose2 at{0.0, -1.5, 0};  // facing +x, in the open
  world_->PlaceRobot(0, at);
  ASSERT_TRUE(sim_->MovePuck(held_name, at.x + 0.09, at.y));   // seated against the prop
  ASSERT_TRUE(sim_->MovePuck(ahead_name, at.x + 0.131, at.y));  // touching it, in front
  StepTo(d_->time + 0.25);
  EXPECT_EQ(world_->taken_from_source(), 2) << "both left the supply zone";
  // The robot goes; the seated puck is carried on to the nest, the one ahead is left lying.
  world_->PlaceRobot(0, Pose2{1.5, 1.5, 0});
  const WorldView v = world_->View();
  ASSERT_TRUE(sim_->MovePuck(held_name, v.nest_x + 0.1, v.nest_y - 0.25));
  StepTo(d_->time + 31.0);
  EXPECT_EQ(world_->deposited(), 1);
  EXPECT_EQ(world_->returned_dropped(), 1);
  EXPECT_EQ(world_->returned_dropped_pushed(), 1) << "never held: pushed ahead of the held one";
  EXPECT_EQ(world_->returned_dropped_held(), 0);
  // A puck seated alone in a gripper and left in the arena: held, then lost.
  const int alone = First("supply");
  ASSERT_GE(alone, 0);
  world_->PlaceRobot(0, at);
  ASSERT_TRUE(sim_->MovePuck(world_->config().pucks[alone].name, at.x + 0.09, at.y));
  StepTo(d_->time + 0.25);
  world_->PlaceRobot(0, Pose2{1.5, 1.5, 0});
  StepTo(d_->time + 31.0);
  EXPECT_EQ(world_->returned_dropped(), 2);
  EXPECT_EQ(world_->returned_dropped_held(), 1);
  EXPECT_EQ(world_->returned_dropped_pushed(), 1);
  // A free puck at the gripper's mouth, in its region but not wholly inside it (against the
  // tips): brushed, not held.
  const int brushed = First("supply");
  ASSERT_GE(brushed, 0);
  world_->PlaceRobot(0, at);
  ASSERT_TRUE(sim_->MovePuck(world_->config().pucks[brushed].name, at.x + 0.131, at.y + 0.03));
  StepTo(d_->time + 0.25);
  world_->PlaceRobot(0, Pose2{1.5, 1.5, 0});
  StepTo(d_->time + 31.0);
  EXPECT_EQ(world_->returned_dropped(), 3);
  EXPECT_EQ(world_->returned_dropped_held(), 1);
  EXPECT_EQ(world_->returned_dropped_pushed(), 2);
}

// forager_refill_ring (set as `forager run --set` does): refills land at random free spots
// between the two distances of the source marker, on every side of it, wall side included.
TEST(WorldRulesRingTest, RingRefillsLandInTheRingOnEverySide) {
  SimOptions o = RulesOptions(kScene);
  o.scene_set = {{"forager_refill_ring", "0.12 0.45"}};
  std::string error;
  auto sim = Sim::Open(o, &error);
  ASSERT_TRUE(sim) << error;
  World& world = sim->world();
  ASSERT_TRUE(sim->RunTo(0.5));
  int behind = 0;
  for (int round = 0; round < 12; ++round) {
    const WorldView before = world.View();
    int p = -1;
    for (size_t q = 0; q < before.puck_states.size() && p < 0; ++q) {
      if (std::strcmp(before.puck_states[q], "supply") == 0) p = static_cast<int>(q);
    }
    ASSERT_GE(p, 0);
    world.PlacePuck(p, -0.6 + 0.1 * round, 1.5);
    ASSERT_TRUE(sim->RunTo(sim->data()->time + 0.3));
    const WorldView v = world.View();
    int supply = 0;
    for (size_t q = 0; q < v.pucks.size(); ++q) {
      if (std::strcmp(v.puck_states[q], "supply") != 0) continue;
      ++supply;
      const double r = std::hypot(v.pucks[q].x - v.source_x, v.pucks[q].y - v.source_y);
      EXPECT_GT(r, 0.12 - 0.01);
      EXPECT_LT(r, 0.45 + 0.01);
    }
    EXPECT_EQ(supply, 3) << round;
    for (size_t q = 0; q < v.pucks.size(); ++q) {
      if (std::strcmp(v.puck_states[q], "supply") == 0 && v.pucks[q].x < v.source_x) ++behind;
    }
  }
  EXPECT_EQ(world.refills(), 12);
  EXPECT_GT(behind, 0) << "some refills behind the marker, on the wall side";
  // A bad ring is refused by name, as from the command line.
  o.scene_set = {{"forager_refill_ring", "0.5 0.1"}};
  EXPECT_FALSE(Sim::Open(o, &error));
  EXPECT_NE(error.find("--set forager_refill_ring: expected 2 numbers"), std::string::npos)
      << error;
  // A field that passes the reader but fails a later check (the world's: more pucks to forage
  // than the source holds) still says that --set gave it.
  o.scene_set = {{"forager_pucks_to_forage", "99"}};
  EXPECT_FALSE(Sim::Open(o, &error));
  EXPECT_NE(error.find("99 pucks to forage"), std::string::npos) << error;
  EXPECT_NE(error.find("--set: forager_pucks_to_forage=99"), std::string::npos) << error;
}

// A puck that comes to rest in the nest is logged by the world as puck_deposited, credited to
// the robot that last held it.
TEST(WorldRulesDepositTest, TheWorldLogsEachDepositForTheRobotThatBroughtThePuck) {
  InstallMujocoHandlers();
  std::string error;
  ModelPtr m = LoadModel(kScene, &error);
  ASSERT_TRUE(m) << error;
  DataPtr d(mj_makeData(m.get()));
  const std::string log = ::testing::TempDir() + "/world_deposit_events.csv";
  WorldOptions o;
  o.scene_path = kScene;
  o.controller_path = kController;
  o.render = false;
  o.events_path = log;
  auto world = World::Create(m.get(), d.get(), o, &error);
  ASSERT_TRUE(world) << error;
  std::vector<std::pair<int, std::string>> credited;
  world->SetEventObserver([&](int robot, const forager_event& e) {
    if (std::strcmp(world->EventName(e.kind), "puck_deposited") == 0) {
      credited.push_back({robot, e.detail});
    }
  });
  const auto step_to = [&](double t) {
    while (d->time < t) ASSERT_TRUE(world->Step(&error)) << error;
  };
  step_to(0.5);
  // simbot_4 holds a supply puck in its gripper a moment (the world sees who holds what at
  // each tick), then the puck lies at rest in the nest zone, away from every gripper.
  const WorldView v = world->View();
  int p = -1;
  for (size_t k = 0; k < v.puck_states.size() && p < 0; ++k) {
    if (std::strcmp(v.puck_states[k], "supply") == 0) p = static_cast<int>(k);
  }
  ASSERT_GE(p, 0);
  const Pose2 robot{0.0, -1.0, 0.0};
  world->PlaceRobot(4, robot);
  world->PlacePuck(p, robot.x + 0.091, robot.y);
  step_to(d->time + 0.25);
  ASSERT_TRUE(world->View().robot_has_puck[4]);
  world->PlaceRobot(4, Pose2{0.0, -2.0, 0.0});
  world->PlacePuck(p, v.nest_x - 0.1, v.nest_y - 0.2);
  step_to(d->time + 1.5);
  EXPECT_EQ(world->deposited(), 1);
  ASSERT_EQ(credited.size(), 1u);
  EXPECT_EQ(credited[0].first, 4);
  EXPECT_EQ(credited[0].second, world->config().pucks[p].name);
  world->Finish();
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find(",simbot_4,puck_deposited," + world->config().pucks[p].name),
            std::string::npos)
      << text.str().substr(0, 2000);
}

TEST(WorldRulesClearTest, ADepositedPuckLeavesTheArenaAfterTheClearTime) {
  std::ifstream in(kScene);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string anchor = "<custom>";
  ASSERT_NE(xml.find(anchor), std::string::npos);
  xml.insert(xml.find(anchor) + anchor.size(),
             R"(<numeric name="forager_nest_clear_after" data="2"/>)");
  SimOptions o = RulesOptions(kScene);
  o.scene_xml = xml;  // thesis_si + clear, read as if it were models/thesis_si.xml
  std::string error;
  auto sim = Sim::Open(o, &error);
  ASSERT_TRUE(sim) << error;
  World* world = &sim->world();
  mjModel* m = sim->model();
  mjData* d = sim->data();
  ASSERT_DOUBLE_EQ(world->config().rules.nest_clear_after, 2.0);
  auto step_to = [&](double t) { ASSERT_TRUE(sim->RunTo(t)); };
  step_to(1.0);
  const auto states = world->View().puck_states;
  int p = -1;
  for (size_t k = 0; k < states.size() && p < 0; ++k) {
    if (std::strcmp(states[k], "supply") == 0) p = static_cast<int>(k);
  }
  ASSERT_GE(p, 0);
  const PuckSpec& ps = world->config().pucks[p];
  const WorldView v = world->View();
  ASSERT_TRUE(sim->MovePuck(ps.name, v.nest_x + 0.1, v.nest_y - 0.25));
  step_to(2.0);
  ASSERT_STREQ(world->View().puck_states[p], "deposited");
  EXPECT_EQ(world->deposited(), 1);
  EXPECT_NE(m->geom_contype[ps.contact_geom], 0);
  step_to(4.0);  // counted at about 1.5 s; cleared 2 s later
  EXPECT_STREQ(world->View().puck_states[p], "cleared");
  EXPECT_EQ(world->deposited(), 1);
  EXPECT_EQ(m->geom_contype[ps.contact_geom], 0);
  EXPECT_EQ(m->geom_conaffinity[ps.contact_geom], 0);
  const double dist_from_nest =
      std::hypot(d->xpos[3 * ps.body] - v.nest_x, d->xpos[3 * ps.body + 1] - v.nest_y);
  EXPECT_GT(dist_from_nest, 2.0) << "a cleared puck is off the arena";
  step_to(60.0);
  EXPECT_STREQ(world->View().puck_states[p], "cleared");  // never laid out again
  EXPECT_EQ(world->deposited(), 1);
}

TEST(WorldRulesSourceTest, APuckReturnedAfterTheSourceRanOutPutsTheSourceBack) {
  // single_forager: 3 pucks in all, all at the source. Take all three (the marker goes), then
  // let one lie idle away from the nest: it returns, and the source comes back with it.
  std::string error;
  auto sim = Sim::Open(RulesOptions("models/testing/single_forager.xml"), &error);
  ASSERT_TRUE(sim) << error;
  World* world = &sim->world();
  mjModel* m = sim->model();
  ASSERT_EQ(world->config().rules.pucks_total, 3);
  const int marker = world->config().source_geom;
  const double marker_z = m->geom_pos[3 * marker + 2];
  auto step_to = [&](double t) { ASSERT_TRUE(sim->RunTo(t)); };
  step_to(0.5);
  // Out of the supply zone, far from the nest and the robot, spread along the north wall's
  // side of the arena but not at it.
  const double spots[3][2] = {{-0.5, 0.85}, {-0.3, 0.85}, {-0.1, 0.85}};
  for (int p = 0; p < 3; ++p) {
    ASSERT_TRUE(sim->MovePuck(world->config().pucks[p].name, spots[p][0], spots[p][1]));
  }
  step_to(1.0);
  EXPECT_EQ(world->taken_from_source(), 3);
  EXPECT_FALSE(world->View().source_present);
  EXPECT_LT(m->geom_pos[3 * marker + 2], -1) << "the marker left the arena";
  step_to(32.0);
  EXPECT_GE(world->returned_to_source(), 1);
  EXPECT_TRUE(world->View().source_present);
  EXPECT_EQ(m->geom_pos[3 * marker + 2], marker_z) << "the marker is back";
  EXPECT_LT(world->taken_from_source(), 3);
}

}  // namespace
}  // namespace forager

namespace forager {
namespace {

// The same run with the parked pucks' joints (WorldOptions::dormant_pucks false) and without
// the dormant ones' (the default): every event at the same time with the robot at the same
// pose, bit for bit, and every robot and puck where it was, while pucks wake as they are laid
// out at the source (geometric perception: the robots forage, so refills come every minute).
void ExpectDormantPucksChangeNothing(const std::string& scene, double seconds, int start_dofs) {
  std::unique_ptr<testing::Sim> runs[2];
  int awake_at_start[2] = {0, 0}, dofs_at_start[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    testing::SimOptions o;
    o.scene = scene;
    o.controller = kController;
    o.perception = "geometric";
    o.operator_spec = "scene";
    o.dormant_pucks = k == 1;
    std::string error;
    runs[k] = testing::Sim::Open(o, &error);
    ASSERT_TRUE(runs[k]) << error;
    awake_at_start[k] = runs[k]->world().awake_pucks();
    dofs_at_start[k] = runs[k]->model()->nv;
    ASSERT_TRUE(runs[k]->RunTo(seconds));
  }
  const World& full = runs[0]->world();
  const World& dormant = runs[1]->world();
  const int pucks = static_cast<int>(full.config().pucks.size());
  EXPECT_EQ(awake_at_start[0], pucks);
  EXPECT_EQ(dofs_at_start[1], start_dofs) << scene;
  EXPECT_LT(awake_at_start[1], pucks);
  EXPECT_GT(dormant.awake_pucks(), awake_at_start[1]) << "no puck woke: the check is weak";
  std::printf(
      "%s, %.0f s: %d of %d pucks awake at the start (%d dofs, against %d), %d at the "
      "end; %d deposits, %zu events\n",
      scene.c_str(), seconds, awake_at_start[1], pucks, dofs_at_start[1], dofs_at_start[0],
      dormant.awake_pucks(), dormant.deposited(), runs[1]->events().size());
  EXPECT_GE(full.deposited(), 3) << "too little happened for the check to mean much";
  EXPECT_EQ(full.deposited(), dormant.deposited());
  const auto& a = runs[0]->events();
  const auto& b = runs[1]->events();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const bool same = a[i].time == b[i].time && a[i].robot == b[i].robot &&
                      a[i].event == b[i].event && a[i].detail == b[i].detail &&
                      a[i].pose.x == b[i].pose.x && a[i].pose.y == b[i].pose.y &&
                      a[i].pose.heading == b[i].pose.heading;
    ASSERT_TRUE(same) << "event " << i << " differs: " << a[i].time << " " << a[i].robot_name << " "
                      << a[i].event << " against " << b[i].time << " " << b[i].robot_name << " "
                      << b[i].event;
  }
  // The model that replaced the host's names what the scene names.
  const mjModel* mf = runs[0]->model();
  const mjModel* md = runs[1]->model();
  ASSERT_EQ(mf->ngeom, md->ngeom);
  for (int g = 0; g < mf->ngeom; ++g) {
    const char* nf = mj_id2name(mf, mjOBJ_GEOM, g);
    const char* nd = mj_id2name(md, mjOBJ_GEOM, g);
    ASSERT_EQ(nf == nullptr, nd == nullptr) << g;
    if (nf != nullptr) {
      ASSERT_STREQ(nf, nd) << g;
    }
  }
  for (const PuckSpec& p : dormant.config().pucks) {
    EXPECT_EQ(mj_name2id(md, mjOBJ_GEOM, p.name.c_str()), p.geom) << p.name;
  }
  const WorldView va = full.View(), vb = dormant.View();
  for (size_t r = 0; r < va.robots.size(); ++r) {
    EXPECT_EQ(va.robots[r].x, vb.robots[r].x) << r;
    EXPECT_EQ(va.robots[r].y, vb.robots[r].y) << r;
    EXPECT_EQ(va.robots[r].heading, vb.robots[r].heading) << r;
  }
  for (size_t p = 0; p < va.pucks.size(); ++p) {
    EXPECT_EQ(va.pucks[p].x, vb.pucks[p].x) << p;
    EXPECT_EQ(va.pucks[p].y, vb.pucks[p].y) << p;
    EXPECT_STREQ(va.puck_states[p], vb.puck_states[p]) << p;
  }
}

TEST(WorldDormantTest, DormantPucksChangeNothingOnTheThesisScenes) {
  // 8 robots and 3 pucks in play on the HSI scene: 24 + 9 dofs, rounded up to 36 (4 pucks).
  ExpectDormantPucksChangeNothing("models/thesis_hsi.xml", 600, 36);
  // 6 robots: 18 + 9, rounded up to 36 (6 pucks).
  ExpectDormantPucksChangeNothing("models/thesis_si.xml", 600, 36);
}

}  // namespace
}  // namespace forager
