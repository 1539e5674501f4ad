// In-loop tests: the real controller library, real MuJoCo physics, real EGL rendering of the
// spherical cameras, on the project's scenes, through the public test API (forager/testing.h),
// as a lab's own tests use it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../common/process.h"
#include "forager/metrics.h"
#include "forager/testing.h"

namespace forager {
namespace {

using testing::Sim;
using testing::SimOptions;

const std::string kController = std::string(FORAGER_BINARY_DIR) + "/lib/libforager_priority.so";

// The scene (an installed one by name: the build tree has the install's layout) with the
// default controller, fails the test when it does not open.
std::unique_ptr<Sim> Open(const std::string& scene, uint64_t seed = 1, int pucks = 0,
                          const std::string& op = "none", const std::string& events_path = "") {
  SimOptions o;
  o.scene = testing::ScenePath(scene);
  o.seed = seed;
  o.pucks_to_forage = pucks;
  o.operator_spec = op;
  o.events_path = events_path;
  std::string error;
  auto sim = Sim::Open(o, &error);
  EXPECT_NE(sim, nullptr) << error;
  return sim;
}

double Dist(double x0, double y0, double x1, double y1) { return std::hypot(x1 - x0, y1 - y0); }

// Two robots split between two beacons: runs to 60 s and, from 20 s on, sums each robot's
// distance to its own beacon (index mine[r]) and to the other's (index theirs[r]), and keeps
// the farthest it strayed from its own. Judged over the orbit, not at one instant of it.
struct SplitDistances {
  double own[2] = {0, 0}, other[2] = {0, 0}, farthest[2] = {0, 0};
  int samples = 0;
};
bool MeasureSplit(Sim* sim, const int mine[2], const int theirs[2], SplitDistances* d) {
  return sim->RunTo(60.0, [&] {
    if (sim->time() < 20.0) return;
    const WorldView v = sim->View();
    for (int r = 0; r < 2; ++r) {
      const auto& bot = v.robots[r];
      const auto& own_b = v.beacons[mine[r]];
      const auto& other_b = v.beacons[theirs[r]];
      const double own = Dist(bot.x, bot.y, own_b.x, own_b.y);
      d->own[r] += own;
      d->other[r] += Dist(bot.x, bot.y, other_b.x, other_b.y);
      d->farthest[r] = std::max(d->farthest[r], own);
    }
    ++d->samples;
  });
}

// Robot r stayed with its own beacon: nearer it than the other on average, within 0.6 m on
// average, never farther than 1 m.
void ExpectWithItsBeacon(const SplitDistances& d, int r, const Sim& sim) {
  EXPECT_LT(d.own[r], d.other[r]) << "closer to the other beacon on average\n" << sim.Report();
  EXPECT_LT(d.own[r] / d.samples, 0.6) << "mean distance to its beacon, m\n" << sim.Report();
  EXPECT_LT(d.farthest[r], 1.0) << "strayed from its beacon, m\n" << sim.Report();
}

TEST(ClosedLoopTest, TheDefaultControllerIsTheBuildsOwn) {
  if (std::getenv("FORAGER_CONTROLLER") != nullptr) GTEST_SKIP() << "FORAGER_CONTROLLER is set";
  EXPECT_EQ(testing::DefaultController(), kController);
  auto sim = Open("testing/single_forager.xml");
  ASSERT_NE(sim, nullptr);
  EXPECT_EQ(sim->world().controller_path(), kController);
}

TEST(ClosedLoopTest, SingleForagerPicksAPuckAndDepositsItAtTheNest) {
  auto sim = Open("testing/single_forager.xml");
  ASSERT_NE(sim, nullptr);
  ASSERT_TRUE(sim->RunUntil([&] { return sim->world().Done(); }, 300.0, "one puck deposited"));
  sim->Finish();
  // In order: start, pick up (the robot starts within "at the source" range of it), approach
  // the nest, deposit, end.
  EXPECT_TRUE(sim->EventsInOrder(
      "simbot_0", {"experiment_start", "pick_up", "approach_nest", "deposit", "experiment_end"}));
  EXPECT_EQ(sim->deposited(), 1);
  ASSERT_FALSE(sim->events().empty());
  EXPECT_EQ(sim->events().front().event, "experiment_start");
  EXPECT_EQ(sim->events().back().event, "experiment_end");
}

TEST(ClosedLoopTest, ReversedPrioritiesSplitTheSwarmBetweenTwoBeacons) {
  // Thesis Figure 5.2: simbot_0 ranks green first and starts nearer cyan; simbot_1 the reverse.
  // Each reaches its beacon in about 15 s and then circles it (at the beacon it wanders, sees
  // the beacon again, comes back): judged on the distances over the last 40 s, not at one
  // instant of that orbit.
  auto sim = Open("testing/split.xml");
  ASSERT_NE(sim, nullptr);
  SplitDistances d;
  const int mine[2] = {0, 1}, theirs[2] = {1, 0};
  ASSERT_TRUE(MeasureSplit(sim.get(), mine, theirs, &d));
  const WorldView v = sim->View();
  ASSERT_EQ(v.beacons.size(), 2u);
  ASSERT_EQ(v.beacon_colours[0], "green");
  ASSERT_GT(d.samples, 0);
  for (int r = 0; r < 2; ++r) {
    SCOPED_TRACE("simbot_" + std::to_string(r) + " and beacon_" + std::to_string(r));
    ExpectWithItsBeacon(d, r, *sim);
  }
  EXPECT_FALSE(sim->Events("", "follow_beacon").empty()) << sim->Report();
}

// The same split with the beacon colours beyond the thesis' (models/README.md, "Beacon
// colours of generated scenes"), on a scene made by `generate.py scene`: rendered by the
// cameras and classified by the vision, pink and orange lead the robots that rank them first.
TEST(ClosedLoopTest, NewBeaconColoursSplitTheSwarmToo) {
  const std::string dir = testing::MakeTempDir("new_colours");
  const std::string scene = dir + "/four_beacons.xml";
  const auto g = testing::RunProcess(
      {"/usr/bin/env", "python3", std::string(FORAGER_SOURCE_DIR) + "/models/generate.py", "scene",
       "--robots", "2", "--beacons", "4", "--pucks", "3", "--operator", "none", "--out", scene});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  SimOptions o;
  o.scene = scene;
  o.priorities = {{"simbot_0", {"pink", "orange"}}, {"simbot_1", {"orange", "pink"}}};
  std::string error;
  auto sim = Sim::Open(o, &error);
  ASSERT_NE(sim, nullptr) << error;
  ASSERT_EQ(sim->View().beacon_colours,
            std::vector<std::string>({"green", "cyan", "pink", "orange"}));
  // testing/split's layout: simbot_0 ranks pink (north) first and starts nearer orange
  // (south), simbot_1 the reverse; green and cyan stand out of sight (3.2 m away).
  ASSERT_TRUE(sim->Place("simbot_0", {-0.15, -0.15, M_PI / 2}));
  ASSERT_TRUE(sim->Place("simbot_1", {0.15, 0.15, -M_PI / 2}));
  ASSERT_TRUE(sim->Place("beacon_2", {0.0, 0.9, 0.0}));
  ASSERT_TRUE(sim->Place("beacon_3", {0.0, -0.9, 0.0}));
  ASSERT_TRUE(sim->Place("beacon_0", {-2.2, 2.2, 0.0}));
  ASSERT_TRUE(sim->Place("beacon_1", {-2.2, -2.2, 0.0}));
  SplitDistances d;
  const int mine[2] = {2, 3}, theirs[2] = {3, 2};
  ASSERT_TRUE(MeasureSplit(sim.get(), mine, theirs, &d));
  ASSERT_GT(d.samples, 0);
  const char* colour[2] = {"pink", "orange"};
  for (int r = 0; r < 2; ++r) {
    SCOPED_TRACE("simbot_" + std::to_string(r) + " and its " + colour[r] + " beacon");
    ExpectWithItsBeacon(d, r, *sim);
    int followed = 0;
    for (const auto& e : sim->Events("simbot_" + std::to_string(r), "follow_beacon")) {
      followed += e.detail == colour[r];
      EXPECT_TRUE(e.detail == "pink" || e.detail == "orange") << e.detail << " at " << e.time;
    }
    EXPECT_GT(followed, 0) << sim->Report();
  }
}

// The thesis scenes run to completion with a small puck target, and no robot ever picks up away
// from a source or deposits away from the nest.
void ExpectRulesHeld(const Sim& sim) {
  EXPECT_TRUE(sim.NoEventIn("pick_up", sim.Beyond("source", 1.0)));
  EXPECT_TRUE(sim.NoEventIn("deposit", sim.Beyond("nest", 0.8)));
}

// The run's events.csv through the metrics parser (forager/metrics.h, as forager run writes
// metrics.json): its deposits are the world's confirmed ones, per robot and in all.
RunMetrics ExpectMetricsMatchTheWorld(Sim* sim, const std::string& events_path) {
  sim->Finish();
  RunMetrics m;
  std::string error;
  EXPECT_TRUE(ParseEventsFile(events_path, &m, &error)) << error;
  EXPECT_TRUE(m.swarm.deposits_confirmed_by_world);
  EXPECT_EQ(m.swarm.deposits_total, sim->deposited());
  EXPECT_EQ(m.swarm.world_deposits_total, sim->deposited());
  for (const RobotMetrics& r : m.robots) {
    int confirmed = 0;
    for (const auto& e : sim->events())
      confirmed += e.robot_name == r.robot && e.event == "puck_deposited";
    EXPECT_EQ(r.deposits, confirmed) << r.robot;
  }
  return m;
}

TEST(ClosedLoopTest, ThesisSiSceneForagesThreePucks) {
  const std::string events = testing::MakeTempDir("si3") + "/events.csv";
  auto sim = Open("thesis_si.xml", 1, 3, "none", events);
  ASSERT_NE(sim, nullptr);
  ASSERT_TRUE(sim->RunUntil([&] { return sim->world().Done(); }, 3600.0, "3 pucks deposited"));
  ExpectRulesHeld(*sim);
  EXPECT_GE(sim->Events("", "deposit").size(), 3u);
  const RunMetrics m = ExpectMetricsMatchTheWorld(sim.get(), events);
  EXPECT_EQ(m.swarm.deposits_total, 3);
  EXPECT_GT(m.swarm.wandering_time_min, 0);
}

// Thesis 6.5: a robot that reached its beacon wanders round it, and that is wandering time.
TEST(ClosedLoopTest, ThesisHsiSceneWithScriptedOperatorForagesThreePucks) {
  const std::string events = testing::MakeTempDir("hsi3") + "/events.csv";
  auto sim = Open("thesis_hsi.xml", 1, 3, "scripted", events);
  ASSERT_NE(sim, nullptr);
  ASSERT_TRUE(sim->RunUntil([&] { return sim->world().Done(); }, 3600.0, "3 pucks deposited"));
  ExpectRulesHeld(*sim);
  EXPECT_FALSE(sim->Events("", "follow_beacon").empty()) << sim->Report();
  // Wandering by a beacon: a wander row whose detail is the colour of a beacon the robot ranks.
  int by_beacon = 0;
  const WorldView v = sim->View();
  for (const auto& e : sim->events()) {
    if (e.event.rfind("wander_", 0) != 0 || e.detail.empty()) continue;
    ++by_beacon;
    const auto& ranks = v.robot_priorities[static_cast<size_t>(e.robot)];
    EXPECT_NE(std::find(ranks.begin(), ranks.end(), e.detail), ranks.end()) << e.detail;
  }
  EXPECT_GT(by_beacon, 0) << sim->Report();
  const RunMetrics m = ExpectMetricsMatchTheWorld(sim.get(), events);
  EXPECT_EQ(m.swarm.deposits_total, 3);
  // Counted as wandering, not as active following: the same log read the other way has less.
  MetricsOptions following;
  following.beacon_wandering_is_wandering = false;
  RunMetrics f;
  std::string error;
  ASSERT_TRUE(ParseEventsFile(events, &f, &error, following)) << error;
  EXPECT_GT(m.swarm.wandering_time_min, f.swarm.wandering_time_min + 0.05);
}

// Same seed -> byte-identical events.csv; another seed -> a different one (the CLI, as a user
// runs it).
TEST(ClosedLoopCliTest, SameSeedSameLogOtherSeedOtherLog) {
  std::string dir = testing::MakeTempDir("seed");
  auto run = [&](int seed, const std::string& out, bool trajectory = false) {
    // The HSI scene: its robots' ways depend on the seed within seconds (in the SI scene they
    // may only wander, unseen by anything, for the 40 s, which logs nothing after the start).
    std::vector<std::string> argv = {testing::ForagerExe(),
                                     "run",
                                     "models/thesis_hsi.xml",
                                     "--seed",
                                     std::to_string(seed),
                                     "--max-time",
                                     "40",
                                     "--out",
                                     out,
                                     "--controller",
                                     kController,
                                     "--quiet"};
    if (trajectory) argv.insert(argv.end(), {"--trajectory", "5"});
    auto r = testing::RunProcess(argv, 300);
    EXPECT_EQ(r.exit_code, 3) << r.err;  // incomplete: stopped by --max-time
    return testing::ReadFile(out + "/events.csv");
  };
  std::string a = run(7, dir + "/a", true);
  std::string b = run(7, dir + "/b");  // writing the trajectory changes nothing of the run
  std::string c = run(8, dir + "/c");
  ASSERT_GT(a.size(), 100u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  std::string run_json = testing::ReadFile(dir + "/a/run.json");
  EXPECT_NE(run_json.find("\"status\": \"incomplete\""), std::string::npos) << run_json;
  EXPECT_NE(run_json.find("\"nest_clear_after_s\": 0"), std::string::npos) << run_json;
  // --nest-clear-after overrides the scene's (0) and is recorded with the settings.
  auto cleared = testing::RunProcess(
      {testing::ForagerExe(), "run", "models/thesis_si.xml", "--max-time", "2", "--out",
       dir + "/clear", "--controller", kController, "--quiet", "--nest-clear-after", "3.5"},
      300);
  EXPECT_EQ(cleared.exit_code, 3) << cleared.err;
  const std::string clear_json = testing::ReadFile(dir + "/clear/run.json");
  EXPECT_NE(clear_json.find("\"nest_clear_after_s\": 3.5"), std::string::npos) << clear_json;

  // The trajectory: samples at 0, 5, ..., 35 s and at the run's end (40 s); six robots each,
  // the three supply pucks at the source; no parked puck.
  std::istringstream traj(testing::ReadFile(dir + "/a/trajectory.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(traj, line));
  EXPECT_EQ(line, "time_s,kind,name,x,y,heading_rad,state");
  int robots = 0, pucks = 0;
  std::vector<double> times;
  while (std::getline(traj, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (line.back() == ',') f.push_back("");
    ASSERT_EQ(f.size(), 7u) << line;
    double t = std::stod(f[0]);
    if (times.empty() || times.back() != t) times.push_back(t);
    if (f[1] == "robot") ++robots;
    if (f[1] == "puck") {
      ++pucks;
      EXPECT_NE(f[6], "parked") << line;
      if (f[6] == "supply") {
        EXPECT_LT(Dist(std::stod(f[3]), std::stod(f[4]), -2.0, 0.0), 0.75) << line;
      }
    }
  }
  ASSERT_EQ(times.size(), 9u);
  for (size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(times[k], 5.0 * k, 0.01);
  EXPECT_EQ(robots, 6 * 9);
  EXPECT_GE(pucks, 3 * 9);
}

}  // namespace
}  // namespace forager
