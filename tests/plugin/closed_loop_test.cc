// In-loop tests: the real controller library, real MuJoCo physics, real EGL rendering of the
// spherical cameras, on the project's scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../common/process.h"
#include "forager/mujoco_util.h"
#include "forager/operator.h"
#include "forager/world.h"

namespace forager {
namespace {

const std::string kController = std::string(FORAGER_BINARY_DIR) + "/lib/libforager_priority.so";

struct LoggedEvent {
  double time = 0;
  int robot = 0;
  std::string name;
  std::string detail;
  double x = 0, y = 0;  // the robot's position when the event was logged
};

class ClosedLoopTest : public ::testing::Test {
 protected:
  void SetUp() override { InstallMujocoHandlers(); }

  // Loads `scene`, builds its world and records every event with the robot's position.
  void Open(const std::string& scene, uint64_t seed = 1, int pucks = 0,
            const std::string& op = "none") {
    std::string error;
    m_ = LoadModel(scene, &error);
    ASSERT_TRUE(m_) << error;
    d_.reset(mj_makeData(m_.get()));
    WorldOptions o;
    o.scene_path = scene;
    o.seed = seed;
    o.pucks_to_forage = pucks;
    o.controller_path = kController;
    world_ = World::Create(m_.get(), d_.get(), o, &error);
    ASSERT_TRUE(world_) << error;
    auto oper = MakeOperator(op, *world_, &error);
    ASSERT_TRUE(error.empty()) << error;
    world_->SetOperator(std::move(oper));
    world_->SetEventObserver([this](int robot, const forager_event& e) {
      LoggedEvent le;
      le.time = e.time_s;
      le.robot = robot;
      le.name = world_->EventName(e.kind);
      le.detail = e.detail;
      int body = world_->config().robots[robot].body;
      le.x = d_->xpos[3 * body];
      le.y = d_->xpos[3 * body + 1];
      events_.push_back(le);
    });
  }

  // Steps until `done()` or `max_time` simulated seconds; returns whether done() became true.
  template <typename Pred>
  bool RunUntil(Pred done, double max_time) {
    std::string error;
    while (d_->time < max_time) {
      if (done()) return true;
      if (!world_->Step(&error)) {
        ADD_FAILURE() << error;
        return false;
      }
    }
    return done();
  }

  std::vector<LoggedEvent> Named(const std::string& name) const {
    std::vector<LoggedEvent> out;
    for (const auto& e : events_) {
      if (e.name == name) out.push_back(e);
    }
    return out;
  }

  ModelPtr m_;
  DataPtr d_;
  std::unique_ptr<World> world_;
  std::vector<LoggedEvent> events_;
};

double Dist(double x0, double y0, double x1, double y1) { return std::hypot(x1 - x0, y1 - y0); }

TEST_F(ClosedLoopTest, SingleForagerPicksAPuckAndDepositsItAtTheNest) {
  Open("models/testing/single_forager.xml");
  ASSERT_TRUE(RunUntil([&] { return world_->Done(); }, 300.0))
      << "no deposit within 300 s; events: " << events_.size();
  world_->Finish();
  // In order: start, pick up (the robot starts within "at the source" range of it), approach
  // the nest, deposit, end.
  std::vector<std::string> want = {"experiment_start", "pick_up", "approach_nest", "deposit",
                                   "experiment_end"};
  size_t next = 0;
  for (const auto& e : events_) {
    if (next < want.size() && e.name == want[next]) ++next;
  }
  EXPECT_EQ(next, want.size()) << "events out of order";
  EXPECT_EQ(world_->deposited(), 1);
  EXPECT_EQ(events_.front().name, "experiment_start");
  EXPECT_EQ(events_.back().name, "experiment_end");
}

TEST_F(ClosedLoopTest, ReversedPrioritiesSplitTheSwarmBetweenTwoBeacons) {
  // Thesis Figure 5.2: simbot_0 ranks green first and starts nearer cyan; simbot_1 the reverse.
  // Each reaches its beacon in about 15 s and then circles it (at the beacon it wanders, sees
  // the beacon again, comes back): judged on the distances over the last 40 s, not at one
  // instant of that orbit.
  Open("models/testing/split.xml");
  double own[2] = {0, 0}, other[2] = {0, 0}, farthest[2] = {0, 0};
  int samples = 0;
  ASSERT_FALSE(RunUntil(
      [&] {
        if (d_->time < 20.0) return false;
        const WorldView v = world_->View();
        for (int r = 0; r < 2; ++r) {
          const auto& bot = v.robots[r];
          const double mine = Dist(bot.x, bot.y, v.beacons[r].x, v.beacons[r].y);
          own[r] += mine;
          other[r] += Dist(bot.x, bot.y, v.beacons[1 - r].x, v.beacons[1 - r].y);
          farthest[r] = std::max(farthest[r], mine);
        }
        ++samples;
        return false;
      },
      60.0));
  const WorldView v = world_->View();
  ASSERT_EQ(v.beacons.size(), 2u);
  ASSERT_EQ(v.beacon_colours[0], "green");
  ASSERT_GT(samples, 0);
  for (int r = 0; r < 2; ++r) {
    SCOPED_TRACE("simbot_" + std::to_string(r) + " and beacon_" + std::to_string(r));
    EXPECT_LT(own[r], other[r]) << "closer to the other beacon on average";
    EXPECT_LT(own[r] / samples, 0.6) << "mean distance to its beacon, m";
    EXPECT_LT(farthest[r], 1.0) << "strayed from its beacon, m";
  }
  EXPECT_FALSE(Named("follow_beacon").empty());
}

// The thesis scenes run to completion with a small puck target, and no robot ever picks up away
// from a source or deposits away from the nest.
void ExpectRulesHeld(const std::vector<LoggedEvent>& pick_ups,
                     const std::vector<LoggedEvent>& deposits, const WorldView& v) {
  for (const auto& e : pick_ups) {
    EXPECT_LT(Dist(e.x, e.y, v.source_x, v.source_y), 1.0)
        << "pick-up away from the source at t=" << e.time;
  }
  for (const auto& e : deposits) {
    EXPECT_LT(Dist(e.x, e.y, v.nest_x, v.nest_y), 0.8)
        << "deposit away from the nest at t=" << e.time;
  }
}

TEST_F(ClosedLoopTest, ThesisSiSceneForagesThreePucks) {
  Open("models/thesis_si.xml", 1, 3);
  ASSERT_TRUE(RunUntil([&] { return world_->Done(); }, 3600.0))
      << world_->deposited() << " deposited in an hour";
  ExpectRulesHeld(Named("pick_up"), Named("deposit"), world_->View());
  EXPECT_GE(Named("deposit").size(), 3u);
}

TEST_F(ClosedLoopTest, ThesisHsiSceneWithScriptedOperatorForagesThreePucks) {
  Open("models/thesis_hsi.xml", 1, 3, "scripted");
  ASSERT_TRUE(RunUntil([&] { return world_->Done(); }, 3600.0))
      << world_->deposited() << " deposited in an hour";
  ExpectRulesHeld(Named("pick_up"), Named("deposit"), world_->View());
  EXPECT_FALSE(Named("follow_beacon").empty());
}

// Same seed -> byte-identical events.csv; another seed -> a different one (the CLI, as a user
// runs it).
TEST(ClosedLoopCliTest, SameSeedSameLogOtherSeedOtherLog) {
  std::string dir = testing::MakeTempDir("seed");
  auto run = [&](int seed, const std::string& out, bool trajectory = false) {
    // The HSI scene: its robots' ways depend on the seed within seconds (in the SI scene they
    // may only wander, unseen by anything, for the 40 s, which logs nothing after the start).
    std::vector<std::string> argv = {testing::ForagerExe(), "run", "models/thesis_hsi.xml",
                                     "--seed", std::to_string(seed), "--max-time", "40",
                                     "--out", out, "--controller", kController, "--quiet"};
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
