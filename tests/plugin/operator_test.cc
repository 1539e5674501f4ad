// Operator timelines and beacon keys.
#include "forager/operator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "forager/beacon_keys.h"
#include "forager/text_file.h"

namespace forager {
namespace {

TEST(BeaconKeysTest, ThesisKeysMapToBeaconsAndMoves) {
  // Thesis 5.3.1.2: w a s d q and i j k l o.
  const char* keys0 = "wasdq";
  const char* keys1 = "ijklo";
  const BeaconMove moves[] = {BeaconMove::kForwards, BeaconMove::kLeft, BeaconMove::kBackwards,
                              BeaconMove::kRight, BeaconMove::kStop};
  for (int i = 0; i < 5; ++i) {
    auto k0 = ParseBeaconKey(keys0[i]);
    auto k1 = ParseBeaconKey(keys1[i]);
    ASSERT_TRUE(k0 && k1);
    EXPECT_EQ(k0->beacon, 0);
    EXPECT_EQ(k1->beacon, 1);
    EXPECT_EQ(k0->move, moves[i]);
    EXPECT_EQ(k1->move, moves[i]);
    EXPECT_EQ(KeyFor(0, moves[i]), keys0[i]);
    EXPECT_EQ(KeyFor(1, moves[i]), keys1[i]);
  }
  EXPECT_FALSE(ParseBeaconKey('x'));
  EXPECT_FALSE(KeyFor(2, BeaconMove::kStop));
}

TEST(TimelineTest, ParsesPressAndRelease) {
  std::vector<KeyEvent> ev;
  std::string error;
  ASSERT_TRUE(ParseTimeline("time_s,key,action\n0.5,w,press\n1.25,w,release\n2,j,press\n",
                            "ops.csv", &ev, &error))
      << error;
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_DOUBLE_EQ(ev[1].time_s, 1.25);
  EXPECT_EQ(ev[1].key, 'w');
  EXPECT_FALSE(ev[1].press);
  EXPECT_EQ(ev[2].key, 'j');
}

TEST(TimelineTest, MalformedLinesAreReportedWithTheirLineNumber) {
  struct Case {
    std::string text;
    std::string expect;
  };
  const Case cases[] = {
      {"time,key\n", "ops.csv:1: expected the header"},
      {"time_s,key,action\n0.5,w,press\nabc,w,press\n", "ops.csv:3: time_s"},
      {"time_s,key,action\n0.5,x,press\n", "ops.csv:2: key"},
      {"time_s,key,action\n0.5,w,hold\n", "ops.csv:2: action"},
      {"time_s,key,action\n0.5,w\n", "ops.csv:2: expected 3 fields"},
      {"time_s,key,action\n2,w,press\n1,w,press\n", "ops.csv:3: time_s goes backwards"},
      {"", "ops.csv: empty file"},
  };
  for (const auto& c : cases) {
    std::vector<KeyEvent> ev;
    std::string error;
    EXPECT_FALSE(ParseTimeline(c.text, "ops.csv", &ev, &error)) << c.text;
    EXPECT_EQ(error.rfind(c.expect, 0), 0u) << "got: " << error;
  }
}

TEST(TimelineTest, TimelineOperatorPressesAtTheRecordedTime) {
  auto op = MakeTimelineOperator({{0.5, 'w', true}, {0.7, 'w', false}, {1.0, 'l', true}});
  WorldView view;
  std::vector<BeaconKey> keys;
  view.time = 0.4;
  op->Update(view, &keys);
  EXPECT_TRUE(keys.empty());
  view.time = 0.5;
  op->Update(view, &keys);
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_EQ(keys[0].beacon, 0);
  EXPECT_EQ(keys[0].move, BeaconMove::kForwards);
  keys.clear();
  view.time = 2.0;
  op->Update(view, &keys);
  ASSERT_EQ(keys.size(), 1u);  // the release changes nothing; then 'l'
  EXPECT_EQ(keys[0].beacon, 1);
  EXPECT_EQ(keys[0].move, BeaconMove::kRight);
}


// An arena like the thesis': nest at x=-2, source at x=+2, beacon 0 green, beacon 1 cyan;
// robots 0,1 rank green first, robots 2,3 cyan first.
WorldView ScriptedView() {
  WorldView v;
  v.nest_x = -2;
  v.source_x = 2;
  v.beacons = {{-1.5, 0.3, 0}, {-1.5, -0.3, 0}};
  v.beacon_colours = {"green", "cyan"};
  v.robots = {{-1.7, 0.3, 0}, {-1.7, 0.4, 0}, {-1.7, -0.3, 0}, {-1.7, -0.4, 0}};
  v.robot_priorities = {{"green", "cyan"}, {"green", "cyan"}, {"cyan", "green"},
                        {"cyan", "green"}};
  v.robot_has_puck = {false, false, false, false};
  return v;
}

BeaconMove LastMove(const std::vector<BeaconKey>& keys, int beacon, BeaconMove if_none) {
  BeaconMove m = if_none;
  for (const auto& k : keys) {
    if (k.beacon == beacon) m = k.move;
  }
  return m;
}

TEST(ScriptedOperatorTest, FirstBeaconLeadsOutAlongItsLaneSecondHolds) {
  auto op = MakeScriptedOperator(ScriptedOperatorParams());
  WorldView v = ScriptedView();
  std::vector<BeaconKey> keys;
  op->Update(v, &keys);
  // Beacon 0 heads for its first waypoint (nest + 0.35 u + 0.7 v = (-1.65, 0.7)): to its left.
  EXPECT_EQ(LastMove(keys, 0, BeaconMove::kStop), BeaconMove::kLeft);
  EXPECT_EQ(LastMove(keys, 1, BeaconMove::kStop), BeaconMove::kStop);
  // Facing the waypoint, it drives forwards; only changes are sent, like key presses.
  keys.clear();
  v.beacons[0].heading = std::atan2(0.7 - 0.3, -1.65 + 1.5);
  op->Update(v, &keys);
  EXPECT_EQ(LastMove(keys, 0, BeaconMove::kStop), BeaconMove::kForwards);
  keys.clear();
  op->Update(v, &keys);
  EXPECT_TRUE(keys.empty());
}

TEST(ScriptedOperatorTest, WaitsForALaggingFollowerAndHerdsALostOne) {
  auto op = MakeScriptedOperator(ScriptedOperatorParams());
  WorldView v = ScriptedView();
  v.beacons[0].heading = std::atan2(0.4, -0.15);
  std::vector<BeaconKey> keys;
  op->Update(v, &keys);
  EXPECT_EQ(LastMove(keys, 0, BeaconMove::kStop), BeaconMove::kForwards);
  // A follower 1.2 m behind (within sight, beyond keep_within): the beacon stops.
  v.robots[1] = {-2.7, 0.3, 0};
  keys.clear();
  op->Update(v, &keys);
  EXPECT_EQ(LastMove(keys, 0, BeaconMove::kForwards), BeaconMove::kStop);
  // A follower 2 m away has lost the beacon: the beacon turns back towards it.
  v.robots[1] = {-3.0, 1.2, 0};
  keys.clear();
  op->Update(v, &keys);
  EXPECT_EQ(LastMove(keys, 0, BeaconMove::kStop), BeaconMove::kLeft);
}

// The file's text, "" when it cannot be read (forager::ReadTextFile).
std::string ReadFile(const std::string& path) {
  std::string text, error;
  return ReadTextFile(path, &text, &error) ? text : "";
}

TEST(ScriptedOperatorParamsTest, TheShippedFileHoldsTheDefaults) {
  const std::string path = std::string(FORAGER_SOURCE_DIR) + "/models/operator/scripted.json";
  const std::string text = ReadFile(path);
  ASSERT_FALSE(text.empty()) << path;
  ScriptedOperatorParams p;
  p.lane_offset = p.source_stand_off = p.nest_stand_off = p.wait_offset = -1;
  std::string error;
  ASSERT_TRUE(ParseScriptedOperatorParams(text, path, &p, &error)) << error;
  const ScriptedOperatorParams d;
  EXPECT_EQ(p.lane_offset, d.lane_offset);
  EXPECT_EQ(p.source_stand_off, d.source_stand_off);
  EXPECT_EQ(p.nest_stand_off, d.nest_stand_off);
  EXPECT_EQ(p.arrive_radius, d.arrive_radius);
  EXPECT_EQ(p.heading_tolerance, d.heading_tolerance);
  EXPECT_EQ(p.sight, d.sight);
  EXPECT_EQ(p.keep_within, d.keep_within);
  EXPECT_EQ(p.herd_until, d.herd_until);
  EXPECT_EQ(p.wait_offset, d.wait_offset);
  EXPECT_EQ(p.source_wait_some, d.source_wait_some);
  EXPECT_EQ(p.source_wait_max, d.source_wait_max);
  EXPECT_EQ(p.nest_wait_max, d.nest_wait_max);
}

TEST(ScriptedOperatorParamsTest, AMissingKeyKeepsItsDefaultABadOneIsNamed) {
  ScriptedOperatorParams p;
  std::string error;
  ASSERT_TRUE(ParseScriptedOperatorParams(R"({"nest_stand_off": 0.4})", "op.json", &p, &error));
  EXPECT_EQ(p.nest_stand_off, 0.4);
  EXPECT_EQ(p.source_stand_off, ScriptedOperatorParams().source_stand_off);

  EXPECT_FALSE(ParseScriptedOperatorParams(R"({"stand_off": 0.4})", "op.json", &p, &error));
  EXPECT_NE(error.find("op.json: stand_off: unknown key"), std::string::npos) << error;
  EXPECT_NE(error.find("nest_stand_off"), std::string::npos) << error;  // lists the known keys
  EXPECT_FALSE(ParseScriptedOperatorParams(R"({"sight": 0})", "op.json", &p, &error));
  EXPECT_NE(error.find("op.json: sight: expected a number > 0, got 0"), std::string::npos) << error;
  EXPECT_FALSE(ParseScriptedOperatorParams(R"({"lane_offset": "far"})", "op.json", &p, &error));
  EXPECT_NE(error.find("op.json: lane_offset: expected a number"), std::string::npos) << error;
  EXPECT_FALSE(ParseScriptedOperatorParams("[1, 2]", "op.json", &p, &error));
  EXPECT_NE(error.find("op.json: expected an object"), std::string::npos) << error;
  EXPECT_FALSE(ParseScriptedOperatorParams("{\"sight\": ", "op.json", &p, &error));
  EXPECT_NE(error.find("op.json: not valid JSON"), std::string::npos) << error;
  // A failed parse leaves the parameters as they were.
  EXPECT_EQ(p.nest_stand_off, 0.4);
}

}  // namespace
}  // namespace forager
