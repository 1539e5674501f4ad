// Tests of the metrics parser: a hand-written log whose answers are worked out by hand below,
// and malformed input refused with its line number.
#include "forager/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "forager/csv.h"

namespace forager {
namespace {

// Two robots, 240 s. Worked out by hand (s, then minutes):
//  simbot_0: wandering [0,30] 30 + [50,90] 40 + [103,200] 97 + [233,240] 7 = 174 s = 2.9 min;
//            active [30,45] 15 + [45,50] 5 + [90,100] 10 + [100,103] 3 + [200,210] 10
//            + [210,215] 5 + [215,230] 15 + [230,233] 3 = 66 s = 1.1 min (174 + 66 = 240);
//            deposits at 100 and 230: 2, average (230 - 0) / 2 = 115 s = 1.916667 min.
//  simbot_1: wandering [0,60] = 60 s = 1.0 min; active [60,120] 60 + [120,130] 10
//            + [130,140] 10 + [140,160] 20 + [160,163] 3 + [163,240] 77 = 180 s = 3.0 min;
//            one deposit at 160: average 160 s = 2.666667 min.
//  total time 240 s = 4 min; swarm means: deposits 1.5 (total 3, sample sd sqrt(0.5) =
//  0.707107), average per deposit (1.916667 + 2.666667) / 2 = 2.291667, wandering
//  (2.9 + 1.0) / 2 = 1.95, active (1.1 + 3.0) / 2 = 2.05.
constexpr char kLog[] =
    "time_s,robot,event,detail\n"
    "0.000,simbot_0,experiment_start,\n"
    "0.000,simbot_1,experiment_start,\n"
    "0.000,simbot_0,wander_without_puck,\n"
    "0.000,simbot_1,wander_without_puck,\n"
    "30.000,simbot_0,approach_source,\n"
    "45.000,simbot_0,pick_up,\n"
    "50.000,simbot_0,wander_with_puck,\n"
    "60.000,simbot_1,follow_beacon,green\n"
    "90.000,simbot_0,approach_nest,\n"
    "100.000,simbot_0,deposit,\n"
    "103.000,simbot_0,wander_without_puck,\n"
    "120.000,simbot_1,approach_source,\n"
    "130.000,simbot_1,pick_up,\n"
    "140.000,simbot_1,approach_nest,\n"
    "160.000,simbot_1,deposit,\n"
    "163.000,simbot_1,follow_beacon,cyan\n"
    "200.000,simbot_0,approach_source,\n"
    "210.000,simbot_0,pick_up,\n"
    "215.000,simbot_0,approach_nest,\n"
    "230.000,simbot_0,deposit,\n"
    "233.000,simbot_0,wander_without_puck,\n"
    "240.000,simbot_0,experiment_end,\n"
    "240.000,simbot_1,experiment_end,\n";

bool Compute(const std::string& text, RunMetrics* m, std::string* error) {
  std::vector<EventRow> rows;
  return ParseEventsCsv(text, "events.csv", &rows, error) &&
         ComputeMetrics(rows, "events.csv", m, error);
}

TEST(MetricsTest, HandWorkedLog) {
  RunMetrics m;
  std::string error;
  ASSERT_TRUE(Compute(kLog, &m, &error)) << error;
  EXPECT_DOUBLE_EQ(m.start_s, 0);
  EXPECT_DOUBLE_EQ(m.end_s, 240);
  EXPECT_DOUBLE_EQ(m.total_time_min, 4.0);
  ASSERT_EQ(m.robots.size(), 2u);
  const RobotMetrics& r0 = m.robots[0];
  EXPECT_EQ(r0.robot, "simbot_0");
  EXPECT_EQ(r0.deposits, 2);
  ASSERT_TRUE(r0.avg_time_per_deposit_min.has_value());
  EXPECT_NEAR(*r0.avg_time_per_deposit_min, 115.0 / 60, 1e-12);
  EXPECT_NEAR(r0.wandering_time_min, 2.9, 1e-12);
  EXPECT_NEAR(r0.active_time_min, 1.1, 1e-12);
  const RobotMetrics& r1 = m.robots[1];
  EXPECT_EQ(r1.robot, "simbot_1");
  EXPECT_EQ(r1.deposits, 1);
  EXPECT_NEAR(*r1.avg_time_per_deposit_min, 160.0 / 60, 1e-12);
  EXPECT_NEAR(r1.wandering_time_min, 1.0, 1e-12);
  EXPECT_NEAR(r1.active_time_min, 3.0, 1e-12);
  // Total = wandering + active, per robot.
  for (const RobotMetrics& r : m.robots) {
    EXPECT_NEAR(r.wandering_time_min + r.active_time_min, m.total_time_min, 1e-12);
  }
  EXPECT_EQ(m.swarm.robots, 2);
  EXPECT_EQ(m.swarm.deposits_total, 3);
  EXPECT_DOUBLE_EQ(m.swarm.deposits_mean, 1.5);
  EXPECT_NEAR(m.swarm.deposits_sd, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(*m.swarm.avg_time_per_deposit_min, (115.0 + 160.0) / 2 / 60, 1e-12);
  EXPECT_NEAR(m.swarm.wandering_time_min, 1.95, 1e-12);
  EXPECT_NEAR(m.swarm.active_time_min, 2.05, 1e-12);
}

// Wandering round a reached beacon (a wander row with the beacon's colour) is wandering; with
// beacon_wandering_is_wandering false it is active following instead, nothing else changes.
TEST(MetricsTest, WanderingByABeaconIsWanderingUnlessToldOtherwise) {
  const std::string log =
      "time_s,robot,event,detail\n"
      "0.000,simbot_0,experiment_start,\n"
      "0.000,simbot_0,wander_without_puck,\n"        // 30 s plain wandering
      "30.000,simbot_0,follow_beacon,green\n"        // 30 s following
      "60.000,simbot_0,wander_without_puck,green\n"  // 60 s round the beacon
      "120.000,simbot_0,experiment_end,\n";
  std::vector<EventRow> rows;
  std::string error;
  ASSERT_TRUE(ParseEventsCsv(log, "events.csv", &rows, &error)) << error;
  RunMetrics m;
  ASSERT_TRUE(ComputeMetrics(rows, "events.csv", &m, &error)) << error;
  EXPECT_NEAR(m.robots[0].wandering_time_min, 1.5, 1e-12);
  EXPECT_NEAR(m.robots[0].active_time_min, 0.5, 1e-12);
  MetricsOptions following;
  following.beacon_wandering_is_wandering = false;
  RunMetrics f;
  ASSERT_TRUE(ComputeMetrics(rows, "events.csv", &f, &error, following)) << error;
  EXPECT_NEAR(f.robots[0].wandering_time_min, 0.5, 1e-12);
  EXPECT_NEAR(f.robots[0].active_time_min, 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(f.total_time_min, m.total_time_min);
}

// With a horizon the metrics are those of the log's first horizon_s seconds, every robot
// ending there. kLog cut at 150 s, worked out by hand:
//  simbot_0: wandering [0,30] 30 + [50,90] 40 + [103,150] 47 = 117 s = 1.95 min; active
//            15 + 5 + 10 + 3 = 33 s = 0.55 min; one deposit (100 s): average 100 s.
//  simbot_1: wandering [0,60] 60 s = 1.0 min; active [60,150] 90 s = 1.5 min; its deposit at
//            160 s is beyond the horizon: none, no average.
//  total 150 s = 2.5 min; deposits mean 0.5; average per deposit 100 s (simbot_0 alone).
// A horizon beyond the log's end changes nothing.
TEST(MetricsTest, AHorizonCutsTheLogAndEndsEveryRobotThere) {
  std::vector<EventRow> rows;
  std::string error;
  ASSERT_TRUE(ParseEventsCsv(kLog, "events.csv", &rows, &error)) << error;
  MetricsOptions at150;
  at150.horizon_s = 150;
  RunMetrics m;
  ASSERT_TRUE(ComputeMetrics(rows, "events.csv", &m, &error, at150)) << error;
  EXPECT_DOUBLE_EQ(m.end_s, 150);
  EXPECT_DOUBLE_EQ(m.total_time_min, 2.5);
  ASSERT_EQ(m.robots.size(), 2u);
  EXPECT_EQ(m.robots[0].deposits, 1);
  EXPECT_NEAR(*m.robots[0].avg_time_per_deposit_min, 100.0 / 60, 1e-12);
  EXPECT_NEAR(m.robots[0].wandering_time_min, 1.95, 1e-12);
  EXPECT_NEAR(m.robots[0].active_time_min, 0.55, 1e-12);
  EXPECT_EQ(m.robots[1].deposits, 0);
  EXPECT_FALSE(m.robots[1].avg_time_per_deposit_min.has_value());
  EXPECT_NEAR(m.robots[1].wandering_time_min, 1.0, 1e-12);
  EXPECT_NEAR(m.robots[1].active_time_min, 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(m.swarm.deposits_mean, 0.5);
  EXPECT_NEAR(*m.swarm.avg_time_per_deposit_min, 100.0 / 60, 1e-12);

  RunMetrics whole, beyond;
  MetricsOptions at300;
  at300.horizon_s = 300;
  ASSERT_TRUE(ComputeMetrics(rows, "events.csv", &whole, &error)) << error;
  ASSERT_TRUE(ComputeMetrics(rows, "events.csv", &beyond, &error, at300)) << error;
  EXPECT_EQ(MetricsToJson(beyond).dump(), MetricsToJson(whole).dump());
}

TEST(MetricsTest, ADepositCountsOnlyAfterAPickUp) {
  // simbot_0 picks up once and deposits three times (the puck it left in the nest, pushed
  // into its gripper again): one deposit, two repeats. simbot_1 deposits without ever
  // picking up: none. Repeats stay active time.
  RunMetrics m;
  std::string error;
  ASSERT_TRUE(
      Compute("time_s,robot,event,detail\n"
              "0,simbot_0,experiment_start,\n0,simbot_1,experiment_start,\n"
              "0,simbot_0,pick_up,\n0,simbot_1,wander_with_puck,\n"
              "30,simbot_0,deposit,\n40,simbot_0,deposit,\n50,simbot_0,deposit,\n"
              "60,simbot_1,deposit,\n"
              "120,simbot_0,experiment_end,\n120,simbot_1,experiment_end,\n",
              &m, &error))
      << error;
  ASSERT_EQ(m.robots.size(), 2u);
  EXPECT_EQ(m.robots[0].deposits, 1);
  EXPECT_EQ(m.robots[0].repeat_deposits, 2);
  EXPECT_NEAR(*m.robots[0].avg_time_per_deposit_min, 0.5, 1e-12);  // 30 s for one deposit
  EXPECT_NEAR(m.robots[0].active_time_min, 2.0, 1e-12);
  EXPECT_EQ(m.robots[1].deposits, 0);
  EXPECT_EQ(m.robots[1].repeat_deposits, 1);
  EXPECT_FALSE(m.robots[1].avg_time_per_deposit_min.has_value());
  EXPECT_EQ(m.swarm.deposits_total, 1);
  EXPECT_EQ(m.swarm.repeat_deposits_total, 3);
  EXPECT_EQ(MetricsToJson(m)["swarm"]["repeat_deposits_total"], 3);
  EXPECT_NE(FormatMetricsTable(m).find("repeat deposits (no pick-up since the last deposit; "
                                       "not counted): 3"),
            std::string::npos)
      << FormatMetricsTable(m);
}

// The world's puck_deposited rows (a simulated run) are the deposits: the pucks that reached
// the nest, credited to the robot that last held each; they end no behaviour, so wandering and
// active time are those of the log without them. The controllers' own count stays beside.
TEST(MetricsTest, TheWorldsConfirmedDepositsAreTheDeposits) {
  std::string log = kLog;
  // simbot_0's two deposits are confirmed a little after its deposit events; simbot_1's
  // deposit at 160 never reached the nest (dropped on the way), but simbot_0 pushed a puck in
  // at 236 (credited to it: it last held that one).
  const auto insert_before = [&](const std::string& row, const std::string& line) {
    const size_t at = log.find(row);
    ASSERT_NE(at, std::string::npos) << row;
    log.insert(at, line);
  };
  insert_before("103.000,simbot_0,wander_without_puck,",
                "101.500,simbot_0,puck_deposited,puck_03\n");
  insert_before("233.000,simbot_0,wander_without_puck,",
                "231.500,simbot_0,puck_deposited,puck_07\n");
  insert_before("240.000,simbot_0,experiment_end,", "236.000,simbot_0,puck_deposited,puck_11\n");
  RunMetrics m;
  std::string error;
  ASSERT_TRUE(Compute(log, &m, &error)) << error;
  ASSERT_EQ(m.robots.size(), 2u);
  EXPECT_TRUE(m.swarm.deposits_confirmed_by_world);
  EXPECT_EQ(m.robots[0].deposits, 3);
  EXPECT_EQ(m.robots[0].world_deposits, 3);
  EXPECT_EQ(m.robots[0].controller_deposits, 2);
  EXPECT_NEAR(*m.robots[0].avg_time_per_deposit_min, 236.0 / 3 / 60, 1e-12);
  EXPECT_EQ(m.robots[1].deposits, 0);
  EXPECT_EQ(m.robots[1].controller_deposits, 1);
  EXPECT_FALSE(m.robots[1].avg_time_per_deposit_min.has_value());
  // The same wandering and active time as without the world's rows (HandWorkedLog).
  EXPECT_NEAR(m.robots[0].wandering_time_min, 2.9, 1e-12);
  EXPECT_NEAR(m.robots[0].active_time_min, 1.1, 1e-12);
  EXPECT_EQ(m.swarm.deposits_total, 3);
  EXPECT_EQ(m.swarm.world_deposits_total, 3);
  EXPECT_EQ(m.swarm.controller_deposits_total, 3);
  EXPECT_EQ(MetricsToJson(m)["swarm"]["deposits_confirmed_by_world"], true);
  EXPECT_EQ(MetricsToJson(m)["robots"][0]["controller_deposits"], 2);
  // Without world rows (a real robot's log) the controllers' count is the deposits.
  RunMetrics plain;
  ASSERT_TRUE(Compute(kLog, &plain, &error)) << error;
  EXPECT_FALSE(plain.swarm.deposits_confirmed_by_world);
  EXPECT_EQ(plain.swarm.deposits_total, plain.swarm.controller_deposits_total);
}

TEST(MetricsTest, JsonShape) {
  RunMetrics m;
  std::string error;
  ASSERT_TRUE(Compute(kLog, &m, &error)) << error;
  nlohmann::json j = MetricsToJson(m);
  EXPECT_EQ(j["units"], "minutes");
  EXPECT_DOUBLE_EQ(j["total_time_min"].get<double>(), 4.0);
  EXPECT_EQ(j["robots"].size(), 2u);
  EXPECT_EQ(j["robots"][1]["robot"], "simbot_1");
  EXPECT_EQ(j["robots"][0]["deposits"], 2);
  EXPECT_NEAR(j["swarm"]["active_time_min"].get<double>(), 2.05, 1e-12);
  EXPECT_EQ(j["swarm"]["deposits_total"], 3);

  // A robot without deposits has null averages.
  ASSERT_TRUE(
      Compute("time_s,robot,event,detail\n0,a,experiment_start,\n"
              "0,a,wander_without_puck,\n60,a,experiment_end,\n",
              &m, &error))
      << error;
  j = MetricsToJson(m);
  EXPECT_TRUE(j["robots"][0]["avg_time_per_deposit_min"].is_null());
  EXPECT_TRUE(j["swarm"]["avg_time_per_deposit_min"].is_null());
  EXPECT_DOUBLE_EQ(j["robots"][0]["wandering_time_min"].get<double>(), 1.0);

  // Written to a file and read back.
  const std::string path = ::testing::TempDir() + "/metrics_test.json";
  ASSERT_TRUE(WriteMetricsJson(m, path, &error)) << error;
  std::ifstream in(path);
  nlohmann::json back = nlohmann::json::parse(in);
  EXPECT_EQ(back, j);
  std::remove(path.c_str());
  EXPECT_NE(FormatMetricsTable(m).find("total time: 1.000 min"), std::string::npos)
      << FormatMetricsTable(m);
}

TEST(MetricsTest, RobotsInNaturalOrderAndLastBehaviourRunsToTheRunEnd) {
  RunMetrics m;
  std::string error;
  // simbot_10 has no experiment_end of its own: its wander lasts to the run's end (120 s).
  ASSERT_TRUE(
      Compute("time_s,robot,event,detail\r\n"
              "0,simbot_10,experiment_start,\r\n"
              "0,simbot_2,experiment_start,\r\n"
              "0,simbot_10,wander_with_puck,\r\n"
              "0,simbot_2,approach_nest,\r\n"
              "120,simbot_2,experiment_end,\r\n",
              &m, &error))
      << error;
  ASSERT_EQ(m.robots.size(), 2u);
  EXPECT_EQ(m.robots[0].robot, "simbot_2");
  EXPECT_EQ(m.robots[1].robot, "simbot_10");
  EXPECT_DOUBLE_EQ(m.robots[1].wandering_time_min, 2.0);
  EXPECT_DOUBLE_EQ(m.robots[0].active_time_min, 2.0);
}

struct BadCase {
  const char* text;
  const char* expected;  // a substring of the error
};

TEST(MetricsTest, MalformedInputNamesTheLine) {
  const BadCase cases[] = {
      {"", "events.csv:1: empty file"},
      {"time,robot,event\n", "events.csv:1: expected the header"},
      {"time_s,robot,event,detail\n0,a,experiment_start,\n0,a,deposit\n",
       "events.csv:3: expected 4 fields"},
      {"time_s,robot,event,detail\n0,a,experiment_start,\nabc,a,deposit,\n",
       "events.csv:3: time_s \"abc\""},
      {"time_s,robot,event,detail\n0,a,experiment_start,\n1.5x,a,deposit,\n",
       "events.csv:3: time_s"},
      {"time_s,robot,event,detail\n0,a,experiment_start,\nnan,a,deposit,\n",
       "events.csv:3: time_s"},
      {"time_s,robot,event,detail\n0,a,experiment_start,\n1,a,depositt,\n",
       "events.csv:3: unknown event \"depositt\""},
      {"time_s,robot,event,detail\n0,,experiment_start,\n", "events.csv:2: empty robot"},
      {"time_s,robot,event,detail\n0,a,experiment_start,\n\n1,a,experiment_end,\n",
       "events.csv:3: empty line"},
      {"time_s,robot,event,detail\n0,a,experiment_start,\n5,a,deposit,\n4,a,deposit,\n",
       "events.csv:4: time 4.000000 of a is earlier"},
      {"time_s,robot,event,detail\n0,a,experiment_start,\n5,a,experiment_end,\n6,a,deposit,\n",
       "events.csv:4: a has a row after its experiment_end"},
      {"time_s,robot,event,detail\n0,a,experiment_start,\n0,a,experiment_start,\n",
       "events.csv:3: second experiment_start"},
      {"time_s,robot,event,detail\n0,a,wander_with_puck,\n5,a,experiment_end,\n",
       "no experiment_start"},
      {"time_s,robot,event,detail\n0,a,experiment_start,\n", "no experiment_end"},
      // Out of range and robots that never started (issue 17, item 12).
      {"time_s,robot,event,detail\n0,a,experiment_start,\n-1,a,deposit,\n",
       "events.csv:3: time_s -1 is negative"},
      {"time_s,robot,event,detail\n0,a,experiment_start,\n1e300,a,deposit,\n",
       "events.csv:3: time_s 1e300 is beyond 1000000 s"},
      {"time_s,robot,event,detail\n0,a,experiment_start,\n1,a_typo,pick_up,\n"
       "2,a,experiment_end,\n",
       "events.csv:3: row of a_typo, which has no experiment_start before it"},
  };
  for (const BadCase& c : cases) {
    RunMetrics m;
    std::string error;
    EXPECT_FALSE(Compute(c.text, &m, &error)) << c.text;
    EXPECT_NE(error.find(c.expected), std::string::npos)
        << "input:\n"
        << c.text << "\nerror: " << error << "\nexpected: " << c.expected;
  }
}

// Issue 17, item 11: a controller's detail text reaches events.csv RFC 4180-quoted (the
// writers use CsvCell) and the parser reads it back exactly; line numbers stay those of the
// file, a quoted line break included.
TEST(MetricsTest, QuotedDetailsReadBackExactly) {
  const std::string detail = "green, \"the\" one\nnext,line";
  const std::string text =
      "time_s,robot,event,detail\n"
      "0.000,a,experiment_start,\n"
      "1.000,a,follow_beacon," +
      CsvCell(detail) +
      "\n"
      "2.000,a,wander_without_puck,\n"
      "3.000,a,experiment_end,\n";
  std::vector<EventRow> rows;
  std::string error;
  ASSERT_TRUE(ParseEventsCsv(text, "events.csv", &rows, &error)) << error;
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].detail, detail);
  EXPECT_EQ(rows[1].event, Event::kFollowBeacon);
  EXPECT_EQ(rows[2].line, 5);  // the quoted line break took line 4
  RunMetrics m;
  ASSERT_TRUE(ComputeMetrics(rows, "events.csv", &m, &error)) << error;
  // A broken quote is refused with its line.
  EXPECT_FALSE(ParseEventsCsv("time_s,robot,event,detail\n0,a,experiment_start,\"open\n", "e.csv",
                              &rows, &error));
  EXPECT_EQ(error, "e.csv:3: a quoted field opened on line 2 is never closed");
}

// Found by fuzzing (tests/fuzz/corpus/fuzz_events_csv/regress-robot-not-utf8): a robot name
// that is not UTF-8 was accepted, and writing the metrics' JSON then threw.
TEST(MetricsTest, TextThatIsNotUtf8IsRefusedWithItsLine) {
  std::vector<EventRow> rows;
  std::string error;
  EXPECT_FALSE(
      ParseEventsCsv("time_s,robot,event,detail\n0,a,experiment_start,\n"
                     "1,simb\xff\xffot_0,experiment_end,\n",
                     "events.csv", &rows, &error));
  EXPECT_EQ(error, "events.csv:3: not UTF-8 text");
  EXPECT_TRUE(
      ParseEventsCsv("time_s,robot,event,detail\n0,r\xc3\xb6"
                     "bot,experiment_start,\n",
                     "events.csv", &rows, &error))
      << error;
}

TEST(MetricsTest, FileErrorsNameThePath) {
  RunMetrics m;
  std::string error;
  EXPECT_FALSE(ParseEventsFile("/nonexistent/events.csv", &m, &error));
  EXPECT_NE(error.find("/nonexistent/events.csv"), std::string::npos) << error;
  const std::string path = ::testing::TempDir() + "/metrics_bad_events.csv";
  {
    std::ofstream f(path);
    f << "time_s,robot,event,detail\n0,a,experiment_start,\n1,a,fly,\n";
  }
  EXPECT_FALSE(ParseEventsFile(path, &m, &error));
  EXPECT_NE(error.find(path + ":3: unknown event \"fly\""), std::string::npos) << error;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace forager
