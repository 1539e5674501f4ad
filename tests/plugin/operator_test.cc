// Operator timelines and beacon keys.
#include "forager/operator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "forager/beacon_keys.h"
#include "forager/text_file.h"

namespace forager {
namespace {

TEST(BeaconKeysTest, ThesisKeysMapToBeaconsAndMoves) {
  // Thesis 5.3.1.2: w a s d q and i j k l o; beacons 2 and 3 (ours): the keypad's 8 4 2 6 5
  // and the arrow keys with End, written ^ < _ > . in a timeline.
  const char* keys[kKeyedBeacons] = {"wasdq", "ijklo", "84265", "^<_>."};
  const BeaconMove moves[] = {BeaconMove::kForwards, BeaconMove::kLeft, BeaconMove::kBackwards,
                              BeaconMove::kRight, BeaconMove::kStop};
  for (int b = 0; b < kKeyedBeacons; ++b) {
    for (int i = 0; i < 5; ++i) {
      auto k = ParseBeaconKey(keys[b][i]);
      ASSERT_TRUE(k) << keys[b][i];
      EXPECT_EQ(k->beacon, b);
      EXPECT_EQ(k->move, moves[i]);
      EXPECT_EQ(KeyFor(b, moves[i]), keys[b][i]);
    }
  }
  EXPECT_FALSE(ParseBeaconKey('x'));
  EXPECT_FALSE(ParseBeaconKey('1')) << "the top row's digits choose cameras";
  EXPECT_FALSE(KeyFor(kKeyedBeacons, BeaconMove::kStop));
  EXPECT_EQ(KeyLabel('8'), "Keypad 8");
  EXPECT_EQ(KeyLabel('_'), "Down");
  EXPECT_EQ(KeyLabel('w'), "w");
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
  v.robot_priorities = {{"green", "cyan"}, {"green", "cyan"}, {"cyan", "green"}, {"cyan", "green"}};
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

ScriptedOperatorParams Shipped(const std::string& name) {
  ScriptedOperatorParams p;
  std::string error;
  const std::string path = std::string(FORAGER_SOURCE_DIR) + "/models/operator/" + name;
  std::string text;
  EXPECT_TRUE(ReadTextFile(path, &text, &error)) << error;
  EXPECT_TRUE(ParseScriptedOperatorParams(text, path, &p, &error)) << error;
  return p;
}

ScriptedOperatorParams Patient() { return Shipped("patient.json"); }

TEST(ScriptedOperatorTest, HerdsALaggingFollowerAndALostOne) {
  auto op = MakeScriptedOperator(ScriptedOperatorParams());
  WorldView v = ScriptedView();
  v.beacons[0].heading = std::atan2(0.4, -0.15);
  std::vector<BeaconKey> keys;
  op->Update(v, &keys);
  EXPECT_EQ(LastMove(keys, 0, BeaconMove::kStop), BeaconMove::kForwards);
  // A follower 1.2 m behind (within sight, beyond keep_within): the beacon turns back to it.
  v.robots[1] = {-2.7, 0.3, 0};
  v.time = 0.1;
  keys.clear();
  op->Update(v, &keys);
  EXPECT_EQ(LastMove(keys, 0, BeaconMove::kForwards), BeaconMove::kLeft);
}

TEST(ScriptedOperatorTest, PatientWaitsForALaggingFollowerAndHerdsALostOne) {
  auto op = MakeScriptedOperator(Patient());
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

TEST(ScriptedOperatorTest, WithALagShareTheSubswarmLagsOnlyOnceThatShareOfItLags) {
  // Beacon 0 leads four followers of its own (robots 0, 1, 4 and 5) and waits for laggers;
  // `share` lags once half of them are beyond keep_within, `each` once any one is.
  auto params = [](double lag_share, bool herd) {
    ScriptedOperatorParams p;
    p.herd_lagging = herd;
    p.lag_wait_max = 1e9;
    p.lag_share = lag_share;
    return p;
  };
  auto share = MakeScriptedOperator(params(0.5, false));
  auto each = MakeScriptedOperator(params(0, false));
  auto herd = MakeScriptedOperator(params(0.5, true));
  WorldView v = ScriptedView();
  v.robots.push_back({-1.6, 0.4, 0});
  v.robots.push_back({-1.6, 0.2, 0});
  v.robot_priorities.push_back({"green", "cyan"});
  v.robot_priorities.push_back({"green", "cyan"});
  v.robot_has_puck.assign(6, false);
  v.beacons[0].heading = std::atan2(0.4, -0.15);
  auto move = [&](BeaconOperator* op, BeaconMove before) {
    std::vector<BeaconKey> keys;
    op->Update(v, &keys);
    return LastMove(keys, 0, before);
  };
  for (auto* op : {share.get(), each.get(), herd.get()}) {
    ASSERT_EQ(move(op, BeaconMove::kStop), BeaconMove::kForwards);
  }
  // One of four 1.2 m behind: `each` stops for it, `share` and `herd` lead on.
  v.robots[1] = {-2.7, 0.3, 0};
  v.time = 0.1;
  EXPECT_EQ(move(each.get(), BeaconMove::kForwards), BeaconMove::kStop);
  EXPECT_EQ(move(share.get(), BeaconMove::kForwards), BeaconMove::kForwards);
  EXPECT_EQ(move(herd.get(), BeaconMove::kForwards), BeaconMove::kForwards);
  // A second one, robot 0, 1.05 m away to its right (listed before robot 1): half lags.
  // `share` stands; `herd` turns back to the farthest, robot 1, to its left.
  v.robots[0] = {-0.45, 0.3, 0};
  v.time = 0.2;
  EXPECT_EQ(move(share.get(), BeaconMove::kForwards), BeaconMove::kStop);
  EXPECT_EQ(move(herd.get(), BeaconMove::kForwards), BeaconMove::kLeft);
}

// A toy arena for the operator alone: beacons move with their latched key commands at
// 0.15 m/s (turning at 1 rad/s). Robots drive at 0.15 m/s: one without a puck that is within
// 1 m of a supply puck (the thesis' 100 cm sighting of the source) drives to the nearest and
// takes it after 5 s there; one holding a puck within 1 m of the nest drives to it and
// deposits it 0.3 m from its centre; otherwise a robot within 1.5 m of its beacon drives
// toward it until 0.25 m away. Robots listed in `frozen` never move. Ticks of 0.1 s, as the
// control rate. ScriptedView's two beacons, or `beacons` of them with two followers each.
struct ToyArena {
  WorldView v = ScriptedView();
  std::vector<BeaconMove> moves;
  std::vector<double> near_puck_since;
  std::vector<int> frozen;
  int deposits = 0;
  int both_moving_ticks = 0;     // ticks with two or more beacons commanded to move
  int both_at_source_ticks = 0;  // ticks with two or more beacons within 1 m of the source
  // When beacon 0 first arrived within 1 m of the source, and when it first left it again.
  double b0_at_source = -1, b0_left_source = -1;
  std::vector<int> source_visits;  // the beacons in the order they came within 1 m of it
  std::vector<int> deposits_by;    // deposits per beacon's subswarm
  std::vector<bool> was_at_source;
  bool holders_deposit = true;  // false: a robot holding a puck stays with its beacon (the
                                // thesis scenes' holders round a post beyond their depositing
                                // distance of the nest)
  bool source_runs_out = false;  // true: the source is gone once its last puck is taken
  double robot_speed = 0.15;     // m/s of every robot (the beacons drive at 0.15)
  // The least distance between two beacons standing still (above 0.15 m two 10 cm chassis never
  // touch; both on one post: 0).
  double closest_waiting = INFINITY;
  // The operator's log, and where each note's beacon stood when it was made.
  std::vector<OperatorNote> notes;
  std::vector<Pose2> note_pose;

  explicit ToyArena(int supply, int beacons = 2) {
    if (beacons != 2) {
      const char* colours[] = {"green", "cyan", "pink", "orange"};
      v.beacons.clear();
      v.beacon_colours.clear();
      v.robots.clear();
      v.robot_priorities.clear();
      for (int b = 0; b < beacons; ++b) {
        // Beacon b by the nest on its own side, 2 and 3 behind 0 and 1; its followers behind it.
        const double x = -1.5 + 0.3 * (b / 2), y = b % 2 == 0 ? 0.3 : -0.3;
        v.beacons.push_back({x, y, 0});
        v.beacon_colours.push_back(colours[b]);
        for (double dy : {0.0, 0.1}) {
          v.robots.push_back({x - 0.2, y + (y > 0 ? dy : -dy), 0});
          std::vector<std::string> list = {colours[b]};
          for (int o = 0; o < beacons; ++o) {
            if (o != b) list.push_back(colours[o]);
          }
          v.robot_priorities.push_back(list);
        }
      }
      v.robot_has_puck.assign(v.robots.size(), false);
    }
    moves.assign(v.beacons.size(), BeaconMove::kStop);
    near_puck_since.assign(v.robots.size(), -1);
    deposits_by.assign(v.beacons.size(), 0);
    was_at_source.assign(v.beacons.size(), false);
    for (int k = 0; k < supply; ++k) {
      // A 0.25 m square of pucks on the source's nest side, 5 across.
      v.pucks.push_back({1.8 + 0.05 * (k % 5), -0.1 + 0.05 * ((k / 5) % 5), 0});
      v.puck_states.push_back("supply");
    }
  }

  static bool Moving(BeaconMove m) { return m != BeaconMove::kStop; }

  // Beacon 0's follower 1 never moves, 0.6 m behind the nest marker.
  void FreezeFollower1() {
    frozen = {1};
    v.robots[1] = {-2.6, -0.5, 0};
  }

  void Run(BeaconOperator* op, double seconds) {
    std::vector<BeaconKey> keys;
    const double dt = 0.1;
    for (int tick = 0; tick * dt < seconds; ++tick) {
      keys.clear();
      op->Update(v, &keys);
      const size_t noted = notes.size();
      op->TakeNotes(&notes);
      for (size_t i = noted; i < notes.size(); ++i) {
        note_pose.push_back(v.beacons.at(static_cast<size_t>(notes[i].beacon)));
      }
      for (const auto& k : keys) moves[static_cast<size_t>(k.beacon)] = k.move;
      both_moving_ticks += std::count_if(moves.begin(), moves.end(), Moving) >= 2;
      for (size_t a = 0; a < v.beacons.size(); ++a) {
        for (size_t b = a + 1; b < v.beacons.size(); ++b) {
          if (Moving(moves[a]) || Moving(moves[b]) || v.time < 1) continue;
          closest_waiting = std::min(closest_waiting, std::hypot(v.beacons[a].x - v.beacons[b].x,
                                                                 v.beacons[a].y - v.beacons[b].y));
        }
      }
      for (size_t b = 0; b < v.beacons.size(); ++b) {
        Pose2& p = v.beacons[b];
        if (moves[b] == BeaconMove::kForwards) {
          p.x += 0.15 * dt * std::cos(p.heading);
          p.y += 0.15 * dt * std::sin(p.heading);
        }
        if (moves[b] == BeaconMove::kLeft) p.heading += 1.0 * dt;
        if (moves[b] == BeaconMove::kRight) p.heading -= 1.0 * dt;
      }
      auto to_source = [&](const Pose2& p) { return std::hypot(p.x - 2, p.y); };
      int at_source = 0;
      for (size_t b = 0; b < v.beacons.size(); ++b) {
        const bool there = to_source(v.beacons[b]) < 1.0;
        at_source += there;
        if (there && !was_at_source[b]) source_visits.push_back(static_cast<int>(b));
        was_at_source[b] = there;
      }
      both_at_source_ticks += at_source >= 2;
      if (b0_at_source < 0 && to_source(v.beacons[0]) < 1.0) b0_at_source = v.time;
      if (b0_at_source >= 0 && b0_left_source < 0 && to_source(v.beacons[0]) > 1.0) {
        b0_left_source = v.time;
      }
      for (size_t r = 0; r < v.robots.size(); ++r) Robot(r, dt);
      v.time += dt;
    }
  }

  void Robot(size_t r, double dt) {
    Pose2& me = v.robots[r];
    if (std::find(frozen.begin(), frozen.end(), static_cast<int>(r)) != frozen.end()) return;
    auto drive_to = [&](double x, double y, double stop) {
      const double d = std::hypot(x - me.x, y - me.y);
      if (d <= stop) return;
      me.x += robot_speed * dt * (x - me.x) / d;
      me.y += robot_speed * dt * (y - me.y) / d;
    };
    if (v.robot_has_puck[r] && !holders_deposit) {
      const Pose2& b = v.beacons[BeaconOf(r)];
      drive_to(b.x, b.y, 0.25);
      return;
    }
    if (v.robot_has_puck[r]) {
      const double to_nest = std::hypot(me.x + 2, me.y);
      if (to_nest < 0.3) {
        v.robot_has_puck[r] = false;
        ++deposits;
        ++deposits_by[BeaconOf(r)];
      } else if (to_nest < 1.0) {
        drive_to(-2, 0, 0);
        return;
      }
    } else {
      int nearest = -1;
      double nearest_d = 1.0;
      for (size_t k = 0; k < v.pucks.size(); ++k) {
        const double d = std::hypot(v.pucks[k].x - me.x, v.pucks[k].y - me.y);
        if (std::string(v.puck_states[k]) == "supply" && d < nearest_d) {
          nearest = static_cast<int>(k);
          nearest_d = d;
        }
      }
      if (nearest >= 0) {
        const Pose2& puck = v.pucks[static_cast<size_t>(nearest)];
        drive_to(puck.x, puck.y, 0.1);
        if (nearest_d <= 0.1) Pick(r, nearest);
        return;
      }
      near_puck_since[r] = -1;
    }
    const Pose2& b = v.beacons[BeaconOf(r)];
    if (std::hypot(b.x - me.x, b.y - me.y) <= 1.5) drive_to(b.x, b.y, 0.25);
  }

  // The beacon robot r ranks first (the toy robots follow only it).
  size_t BeaconOf(size_t r) const {
    const auto& c = v.beacon_colours;
    return static_cast<size_t>(std::find(c.begin(), c.end(), v.robot_priorities[r][0]) - c.begin());
  }

  void Pick(size_t r, int puck) {
    if (near_puck_since[r] < 0) near_puck_since[r] = v.time;
    if (v.time - near_puck_since[r] >= 5) {
      v.puck_states[static_cast<size_t>(puck)] = "taken";
      v.robot_has_puck[r] = true;
      // With source_runs_out the source is gone once its last puck is taken
      // (World::RemoveSource).
      if (source_runs_out) {
        v.source_present = std::any_of(v.puck_states.begin(), v.puck_states.end(),
                                       [](const char* s) { return std::string(s) == "supply"; });
      }
      near_puck_since[r] = -1;
    }
  }
};

TEST(ScriptedOperatorTest, DrivesOneBeaconAtATimeAndOneSubswarmUsesTheSource) {
  ToyArena arena(100);
  auto op = MakeScriptedOperator(ScriptedOperatorParams());
  arena.Run(op.get(), 1200);
  EXPECT_EQ(arena.both_moving_ticks, 0);
  EXPECT_EQ(arena.both_at_source_ticks, 0);
  EXPECT_GE(arena.deposits, 12) << "both subswarms keep foraging";

  // Patient: both beacons driven at once at times.
  ToyArena patient(100);
  auto op2 = MakeScriptedOperator(Patient());
  patient.Run(op2.get(), 1200);
  EXPECT_GT(patient.both_moving_ticks, 0);
  EXPECT_GE(patient.deposits, 12);
}

// The thesis' alternation with 3 and 4 beacons: one subswarm per beacon, turns at the source
// go round (0, 1, 2, [3,] 0, ...), one beacon driven and one at the source at a time, every
// subswarm deposits, and each beacon waits at a post of its own (never two on one spot).
TEST(ScriptedOperatorTest, ThreeOrFourBeaconsTakeTheirTurnsAtTheSourceInOrder) {
  for (int beacons : {3, 4}) {
    SCOPED_TRACE(std::to_string(beacons) + " beacons");
    ToyArena arena(100, beacons);
    auto op = MakeScriptedOperator(ScriptedOperatorParams());
    arena.Run(op.get(), 600.0 * beacons);
    EXPECT_EQ(arena.both_moving_ticks, 0);
    EXPECT_EQ(arena.both_at_source_ticks, 0);
    ASSERT_GE(arena.source_visits.size(), static_cast<size_t>(2 * beacons));
    for (size_t i = 0; i < arena.source_visits.size(); ++i) {
      EXPECT_EQ(arena.source_visits[i], static_cast<int>(i % beacons)) << "visit " << i;
    }
    for (int b = 0; b < beacons; ++b) EXPECT_GE(arena.deposits_by[b], 2) << "beacon " << b;
    EXPECT_GT(arena.closest_waiting, 0.15) << "two beacons waited on one spot";
  }
}

TEST(ScriptedOperatorTest, AFollowerThatNeverComesStallsOnlyThePatientOperator) {
  // Robot 1 (beacon 0's) never moves, 0.6 m behind the nest marker: beacon 0 leaves it
  // behind, lagging and then lost.
  ToyArena arena(100);
  arena.FreezeFollower1();
  auto op = MakeScriptedOperator(ScriptedOperatorParams());
  arena.Run(op.get(), 1200);
  EXPECT_GE(arena.deposits, 8) << "herding it times out, and the rest go on";

  ToyArena patient(100);
  patient.FreezeFollower1();
  auto op2 = MakeScriptedOperator(Patient());
  patient.Run(op2.get(), 1200);
  EXPECT_EQ(patient.deposits, 0) << "beacon 0 waits for it forever, beacon 1 holds";
  EXPECT_LT(patient.b0_at_source, 0);
}

// The operator's log (a run's operator.csv): every leg of every beacon in the order of the
// thesis' cycle, each arrival made where the beacon stands and said with its position, each
// leg's reason, every fetch with its end; here a follower that never comes is fetched and then
// left behind.
TEST(ScriptedOperatorTest, ItsLogTellsEveryLegWhereItEndedAndEveryFetch) {
  ToyArena arena(100);
  arena.FreezeFollower1();
  auto op = MakeScriptedOperator(ScriptedOperatorParams());
  arena.Run(op.get(), 1200);
  ASSERT_FALSE(arena.notes.empty());
  EXPECT_EQ(arena.notes[0].decision, "to_source");
  EXPECT_EQ(arena.notes[0].beacon, 0);
  EXPECT_EQ(arena.notes[0].detail, "start");
  EXPECT_EQ(arena.notes[0].time_s, 0);

  const std::vector<std::string> cycle = {"to_source", "at_source", "to_nest", "at_nest"};
  const std::set<std::string> to_nest_why = {"done", "source_wait_some", "source_wait_max",
                                             "source_empty", "end_game"};
  const std::set<std::string> to_source_why = {"start", "turn", "delivered", "nest_wait_max"};
  std::vector<size_t> legs(2, 0);
  std::vector<int> herding(2, -1);
  int fetched_1 = 0, left_1 = 0, focused = -1, released = 0;
  double b0_first_back = -1, b1_first_out = -1, b0_first_arrival = -1;
  double last_time = 0;
  for (size_t i = 0; i < arena.notes.size(); ++i) {
    const OperatorNote& n = arena.notes[i];
    const Pose2& at = arena.note_pose[i];
    SCOPED_TRACE("note " + std::to_string(i) + " at " + std::to_string(n.time_s) + " s: beacon " +
                 std::to_string(n.beacon) + " " + n.decision + " " + n.detail);
    ASSERT_TRUE(n.beacon == 0 || n.beacon == 1);
    EXPECT_GE(n.time_s, last_time);
    last_time = n.time_s;
    const size_t b = static_cast<size_t>(n.beacon);
    const std::string& d = n.decision;
    if (std::find(cycle.begin(), cycle.end(), d) != cycle.end()) {
      EXPECT_EQ(d, cycle[legs[b] % 4]);
      ++legs[b];
    }
    if (d == "at_source" || d == "at_nest") {
      const double mx = d == "at_source" ? 2 : -2;
      EXPECT_LT(std::hypot(at.x - mx, at.y), 1.0) << "arrived away from the marker";
      double x = NAN, y = NAN;
      std::istringstream(n.detail) >> x >> y;
      EXPECT_NEAR(x, at.x, 0.006);
      EXPECT_NEAR(y, at.y, 0.006);
      if (b == 0 && d == "at_source" && b0_first_arrival < 0) b0_first_arrival = n.time_s;
    }
    if (d == "to_nest") {
      EXPECT_EQ(to_nest_why.count(n.detail), 1u);
    }
    if (d == "to_source") {
      EXPECT_EQ(to_source_why.count(n.detail), 1u);
    }
    if (d == "to_nest" && b == 0 && b0_first_back < 0) b0_first_back = n.time_s;
    if (d == "to_source" && b == 1 && b1_first_out < 0) b1_first_out = n.time_s;
    if (d == "focus") {
      EXPECT_NE(focused, n.beacon) << "taken in hand twice";
      focused = n.beacon;
    }
    if (d == "released") {
      EXPECT_EQ(focused, n.beacon) << "put down by a beacon not in hand";
      focused = -1;
      ++released;
    }
    if (d == "herd") {
      EXPECT_EQ(herding[b], -1) << "a fetch began before the last one ended";
      EXPECT_TRUE(n.detail == "lost" || n.detail == "lagging");
      herding[b] = n.robot;
      fetched_1 += n.robot == 1;
    }
    if (d == "herd_end") {
      EXPECT_EQ(n.robot, herding[b]);
      herding[b] = -1;
      left_1 += n.robot == 1 && n.detail == "left_behind";
    }
  }
  EXPECT_GE(legs[0], 8u) << "two round trips";
  EXPECT_GE(legs[1], 8u);
  // The thesis' alternation: beacon 1 sets out when beacon 0 heads back.
  EXPECT_GE(b1_first_out, b0_first_back);
  EXPECT_GT(b1_first_out, 0);
  // The toy's own account of beacon 0's first arrival within 1 m of the source agrees.
  EXPECT_GE(b0_first_arrival, arena.b0_at_source);
  EXPECT_GT(fetched_1, 0);
  EXPECT_GT(left_1, 0) << "the frozen follower is given up (herd_max)";
  EXPECT_GT(released, 0) << "waits with no beacon to drive";
}

// One beacon at a time, a beacon that always needs driving keeps the operator's attention for
// good, and the other one stands where it is (the 24-robot scale runs: one beacon fetching its
// lost followers at the nest for 55 min while the other stood at the source with its
// holders). Here beacon 1's follower 3 is moved far off after 600 s and never moves again, and
// fetching it never ends (herd_until 1 cm, no herd_max): with focus_max the operator still
// turns to beacon 0 in slices, with legs_first whenever beacon 0 has a leg to lead and beacon 1
// is fetching at its post, and beacon 0's subswarm goes on depositing.
TEST(ScriptedOperatorTest, FocusMaxAndLegsFirstTurnTheOperatorToABeaconThatWaitsForIt) {
  auto run = [](double focus_max, bool legs_first = false) {
    ToyArena arena(100);
    ScriptedOperatorParams p;
    p.herd_max = 1e9;
    p.herd_until = 0.01;
    p.focus_max = focus_max;
    p.legs_first = legs_first;
    auto op = MakeScriptedOperator(p);
    arena.Run(op.get(), 600);
    arena.frozen = {3};
    arena.v.robots[3] = {0, -2.5, 0};
    arena.v.robot_has_puck[3] = false;
    const int before = arena.deposits_by[0];
    arena.Run(op.get(), 2400);
    return std::make_pair(arena, arena.deposits_by[0] - before);
  };
  auto [starved, starved_deposits] = run(1e9);
  auto [shared, shared_deposits] = run(120);
  EXPECT_EQ(starved.both_moving_ticks, 0);
  EXPECT_EQ(shared.both_moving_ticks, 0) << "still one beacon at a time";
  EXPECT_LE(starved_deposits, 2) << "beacon 0 is left standing";
  EXPECT_GE(shared_deposits, starved_deposits + 4);
  // Hand-overs of the operator for `why`.
  auto handovers = [](const ToyArena& a, const std::string& why) {
    return std::count_if(a.notes.begin(), a.notes.end(), [&](const OperatorNote& n) {
      return n.decision == "focus" && n.detail == why;
    });
  };
  const auto handed = handovers(shared, "focus_max");
  EXPECT_GT(handed, 4);
  auto [legs, legs_deposits] = run(1e9, true);
  const auto preempted = handovers(legs, "legs_first");
  EXPECT_EQ(legs.both_moving_ticks, 0);
  EXPECT_GE(legs_deposits, starved_deposits + 4);
  EXPECT_GT(preempted, 4);
  std::cout << "deposits by beacon 0's subswarm after 600 s: " << starved_deposits
            << " without focus_max, " << shared_deposits << " with 120 s (" << handed
            << " hand-overs), " << legs_deposits << " with legs_first (" << preempted
            << " hand-overs)\n";
}

TEST(ScriptedOperatorTest, TheCrowdOperatorLeavesTheLostBehindAndDrivesEveryBeacon) {
  // The same frozen follower, over 3000 s: the default operator fetches it (beacon 0 comes
  // within herd_until of it) and goes on without it after 30 s a leg; models/operator/
  // crowd.json never turns back for it, but stands for it (half of beacon 0's two followers
  // lag) until its 900 s of waiting in the first leg are spent, then goes on. It drives both
  // beacons at once.
  auto run = [](const ScriptedOperatorParams& p, double* closest) {
    ToyArena arena(100);
    arena.FreezeFollower1();
    auto op = MakeScriptedOperator(p);
    *closest = INFINITY;
    for (int tick = 0; tick < 30000; ++tick) {
      arena.Run(op.get(), 0.1);
      const Pose2 &b = arena.v.beacons[0], &r = arena.v.robots[1];
      *closest = std::min(*closest, std::hypot(b.x - r.x, b.y - r.y));
    }
    return arena;
  };
  double scripted_closest = 0, crowd_closest = 0;
  ToyArena scripted = run(ScriptedOperatorParams(), &scripted_closest);
  ToyArena crowd = run(Shipped("crowd.json"), &crowd_closest);
  EXPECT_LT(scripted_closest, ScriptedOperatorParams().herd_until + 0.05);
  EXPECT_GT(crowd_closest, 0.9) << "the nearest its return lane passes the frozen follower";
  EXPECT_GE(scripted.deposits, 8);
  EXPECT_GE(crowd.deposits, 8);
  EXPECT_LT(scripted.b0_at_source, 100);
  EXPECT_GT(crowd.b0_at_source, 900) << "stood for the lagging half first";
  EXPECT_EQ(scripted.both_moving_ticks, 0);
  EXPECT_GT(crowd.both_moving_ticks, 0);
  EXPECT_EQ(crowd.both_at_source_ticks, 0) << "one subswarm at the source at a time";
}

// Every robot ranks cyan (beacon 1) first, none green (beacon 0): by default beacon 0 still
// leads its legs and takes its turns at the source; with park_unfollowed it never moves, is
// logged as parked, and beacon 1 sets out at once and has the source to itself.
TEST(ScriptedOperatorTest, ParkUnfollowedLeavesABeaconNoOneRanksFirstOutOfTheTurns) {
  auto run = [](bool park) {
    ToyArena arena(100);
    for (auto& list : arena.v.robot_priorities) list = {"cyan", "green"};
    ScriptedOperatorParams p;
    p.park_unfollowed = park;
    auto op = MakeScriptedOperator(p);
    arena.Run(op.get(), 1200);
    return arena;
  };
  const ToyArena driven = run(false), parked = run(true);
  const Pose2 start = ScriptedView().beacons[0];
  EXPECT_GE(std::count(driven.source_visits.begin(), driven.source_visits.end(), 0), 2);
  EXPECT_GT(std::hypot(driven.v.beacons[0].x - start.x, driven.v.beacons[0].y - start.y), 0.1);

  EXPECT_EQ(std::count(parked.source_visits.begin(), parked.source_visits.end(), 0), 0);
  EXPECT_EQ(parked.v.beacons[0].x, start.x);
  EXPECT_EQ(parked.v.beacons[0].y, start.y);
  EXPECT_EQ(parked.v.beacons[0].heading, start.heading);
  EXPECT_GT(std::count(parked.source_visits.begin(), parked.source_visits.end(), 1),
            std::count(driven.source_visits.begin(), driven.source_visits.end(), 1))
      << "beacon 1 goes again as soon as its subswarm has delivered";
  EXPECT_GT(parked.deposits_by[1], driven.deposits_by[1]);
  ASSERT_GE(parked.notes.size(), 2u);
  EXPECT_EQ(parked.notes[0].beacon, 0);
  EXPECT_EQ(parked.notes[0].decision, "parked");
  EXPECT_EQ(parked.notes[0].detail, "unfollowed");
  EXPECT_EQ(parked.notes[1].beacon, 1);
  EXPECT_EQ(parked.notes[1].decision, "to_source");
  EXPECT_EQ(parked.notes[1].detail, "start");
  for (const OperatorNote& n : driven.notes) EXPECT_NE(n.decision, "parked");

  // Three beacons, no robot ranking green (beacon 0) first: beacon 1 leads, and beacon 2 takes
  // its turn when beacon 1 heads back (the lead beacon, not beacon 0, starts the turns).
  ToyArena three(100, 3);
  for (auto& list : three.v.robot_priorities) {
    if (list[0] == "green") list = {"cyan", "green", "pink"};
  }
  ScriptedOperatorParams p;
  p.park_unfollowed = true;
  auto op = MakeScriptedOperator(p);
  three.Run(op.get(), 1800);
  EXPECT_EQ(std::count(three.source_visits.begin(), three.source_visits.end(), 0), 0);
  EXPECT_GE(std::count(three.source_visits.begin(), three.source_visits.end(), 2), 2);
  bool turn = false;
  for (const OperatorNote& n : three.notes) {
    turn = turn || (n.beacon == 2 && n.decision == "to_source" && n.detail == "turn");
  }
  EXPECT_TRUE(turn) << "beacon 2 never set out on its turn";
  EXPECT_GE(three.deposits_by[2], 2);

  // With every beacon followed, park_unfollowed changes nothing.
  ToyArena a(100), b(100);
  auto op_a = MakeScriptedOperator(ScriptedOperatorParams());
  auto op_b = MakeScriptedOperator(p);
  a.Run(op_a.get(), 600);
  b.Run(op_b.get(), 600);
  ASSERT_EQ(a.notes.size(), b.notes.size());
  for (size_t i = 0; i < a.notes.size(); ++i) {
    EXPECT_EQ(a.notes[i].time_s, b.notes[i].time_s) << i;
    EXPECT_EQ(a.notes[i].decision, b.notes[i].decision) << i;
  }
  EXPECT_EQ(a.deposits, b.deposits);

  std::cout << "beacon 1's source visits and deposits in 1200 s: "
            << std::count(driven.source_visits.begin(), driven.source_visits.end(), 1) << ", "
            << driven.deposits_by[1] << " with beacon 0 driven; "
            << std::count(parked.source_visits.begin(), parked.source_visits.end(), 1) << ", "
            << parked.deposits_by[1] << " with it parked\n";
}

TEST(ScriptedOperatorTest, LeavesTheSourceOnceTheFollowersThatCanGetAPuckHaveOne) {
  // One puck at the source for two followers: once one has it, the other cannot get one.
  ToyArena arena(1);
  auto op = MakeScriptedOperator(ScriptedOperatorParams());
  arena.Run(op.get(), 400);
  ASSERT_GE(arena.b0_at_source, 0);
  ASSERT_GE(arena.b0_left_source, 0);
  EXPECT_LT(arena.b0_left_source - arena.b0_at_source, ScriptedOperatorParams().source_wait_some)
      << "left with one of two loaded, before the 60 s of patience";

  // Patient: waits for every follower, so with one puck it stays source_wait_some.
  ToyArena patient(1);
  auto op2 = MakeScriptedOperator(Patient());
  patient.Run(op2.get(), 400);
  ASSERT_GE(patient.b0_at_source, 0);
  ASSERT_GE(patient.b0_left_source, 0);
  EXPECT_GT(patient.b0_left_source - patient.b0_at_source, Patient().source_wait_some);
}

// The file's text, "" when it cannot be read (forager::ReadTextFile).
std::string ReadFile(const std::string& path) {
  std::string text, error;
  return ReadTextFile(path, &text, &error) ? text : "";
}

// The end game: the source's last pucks taken, followers holding them stay with their beacon
// round its post at the nest (0.46 m from the marker) and never deposit from there. After
// nest_wait_max the operator moves the beacon up to the marker (end_game_stand_off), where the
// holders come within depositing distance; without it they circled the post for good (a
// thesis HSI run ended at its 4 h limit so, with 29 of 30 pucks).
TEST(ScriptedOperatorTest, WithTheSourceEmptyABeaconBringsItsHoldersToTheNest) {
  // Beacon 0's distance from the nest after 400 s.
  auto run = [](const ScriptedOperatorParams& p) {
    ToyArena arena(2);
    arena.holders_deposit = false;
    arena.source_runs_out = true;
    auto op = MakeScriptedOperator(p);
    arena.Run(op.get(), 400);
    EXPECT_FALSE(arena.v.source_present) << "beacon 0's followers took both pucks";
    EXPECT_EQ(arena.v.robot_has_puck, std::vector<bool>({true, true, false, false}));
    return std::hypot(arena.v.beacons[0].x + 2, arena.v.beacons[0].y);
  };
  ScriptedOperatorParams never;
  never.nest_wait_max = 1e6;
  EXPECT_NEAR(run(never), std::hypot(0.35, 0.3), 0.15) << "without the end game: at its post";
  EXPECT_NEAR(run(ScriptedOperatorParams()), ScriptedOperatorParams().end_game_stand_off, 0.15)
      << "beside the marker";
}

// Every field of ScriptedOperatorParams equal.
void ExpectSameParams(const ScriptedOperatorParams& a, const ScriptedOperatorParams& b) {
  EXPECT_EQ(a.lane_offset, b.lane_offset);
  EXPECT_EQ(a.source_stand_off, b.source_stand_off);
  EXPECT_EQ(a.nest_stand_off, b.nest_stand_off);
  EXPECT_EQ(a.arrive_radius, b.arrive_radius);
  EXPECT_EQ(a.heading_tolerance, b.heading_tolerance);
  EXPECT_EQ(a.sight, b.sight);
  EXPECT_EQ(a.keep_within, b.keep_within);
  EXPECT_EQ(a.lag_share, b.lag_share);
  EXPECT_EQ(a.herd_until, b.herd_until);
  EXPECT_EQ(a.wait_offset, b.wait_offset);
  EXPECT_EQ(a.source_wait_some, b.source_wait_some);
  EXPECT_EQ(a.source_wait_max, b.source_wait_max);
  EXPECT_EQ(a.nest_wait_max, b.nest_wait_max);
  EXPECT_EQ(a.herd_lagging, b.herd_lagging);
  EXPECT_EQ(a.lag_wait_max, b.lag_wait_max);
  EXPECT_EQ(a.herd_max, b.herd_max);
  EXPECT_EQ(a.herd_empty_to_nest, b.herd_empty_to_nest);
  EXPECT_EQ(a.return_to_post, b.return_to_post);
  EXPECT_EQ(a.one_beacon_at_a_time, b.one_beacon_at_a_time);
  EXPECT_EQ(a.share_source, b.share_source);
  EXPECT_EQ(a.leave_source, b.leave_source);
  EXPECT_EQ(a.source_reach, b.source_reach);
  EXPECT_EQ(a.end_game_stand_off, b.end_game_stand_off);
  EXPECT_EQ(a.focus_max, b.focus_max);
  EXPECT_EQ(a.legs_first, b.legs_first);
  EXPECT_EQ(a.park_unfollowed, b.park_unfollowed);
}

TEST(ScriptedOperatorParamsTest, ParametersNameEveryFieldAndReadBackAsTheSame) {
  // Every field away from its default: Parameters() (what run.json records) must carry each
  // one, under the key that scripted:FILE reads it by.
  ScriptedOperatorParams p;
  p.lane_offset = 0.5, p.source_stand_off = 0.4, p.nest_stand_off = 0.25, p.arrive_radius = 0.2;
  p.heading_tolerance = 0.3, p.sight = 2, p.keep_within = 1.25, p.lag_share = 0.5;
  p.herd_until = 0.7, p.wait_offset = 0.2, p.herd_lagging = false, p.lag_wait_max = 10;
  p.herd_max = 15, p.herd_empty_to_nest = true, p.return_to_post = false;
  p.one_beacon_at_a_time = false, p.focus_max = 300, p.legs_first = true, p.share_source = true;
  p.park_unfollowed = true;
  p.leave_source = "all", p.source_reach = 0.75, p.source_wait_some = 30;
  p.source_wait_max = 90, p.nest_wait_max = 45, p.end_game_stand_off = 0.1;
  const std::string text = MakeScriptedOperator(p)->Parameters();
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
  const nlohmann::ordered_json shipped = nlohmann::ordered_json::parse(
      ReadFile(std::string(FORAGER_SOURCE_DIR) + "/models/operator/scripted.json"));
  std::vector<std::string> keys, shipped_keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  for (auto it = shipped.begin(); it != shipped.end(); ++it) shipped_keys.push_back(it.key());
  EXPECT_EQ(keys, shipped_keys) << text;
  ScriptedOperatorParams back;
  std::string error;
  ASSERT_TRUE(ParseScriptedOperatorParams(text, "parameters", &back, &error)) << error;
  ExpectSameParams(back, p);
  EXPECT_EQ(MakeTimelineOperator({})->Parameters(), "") << "a timeline has no parameters";
}

TEST(ScriptedOperatorParamsTest, TheShippedFileHoldsTheDefaults) {
  const std::string path = std::string(FORAGER_SOURCE_DIR) + "/models/operator/scripted.json";
  const std::string text = ReadFile(path);
  ASSERT_FALSE(text.empty()) << path;
  ScriptedOperatorParams p;
  p.lane_offset = p.source_stand_off = p.nest_stand_off = p.wait_offset = -1;
  p.lag_wait_max = p.herd_max = p.source_reach = p.end_game_stand_off = p.focus_max = -1;
  p.lag_share = 0.5;
  p.herd_lagging = !p.herd_lagging;  // the file must set every one of them
  p.herd_empty_to_nest = !p.herd_empty_to_nest;
  p.return_to_post = !p.return_to_post;
  p.one_beacon_at_a_time = !p.one_beacon_at_a_time;
  p.legs_first = !p.legs_first;
  p.share_source = !p.share_source;
  p.park_unfollowed = !p.park_unfollowed;
  p.leave_source = "all";
  std::string error;
  ASSERT_TRUE(ParseScriptedOperatorParams(text, path, &p, &error)) << error;
  ExpectSameParams(p, ScriptedOperatorParams());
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
  EXPECT_FALSE(ParseScriptedOperatorParams(R"({"lag_share": 1.5})", "op.json", &p, &error));
  EXPECT_NE(error.find("op.json: lag_share: expected a number"), std::string::npos) << error;
  EXPECT_NE(error.find("1.5"), std::string::npos) << error;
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
