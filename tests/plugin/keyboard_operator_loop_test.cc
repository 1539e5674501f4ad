// The viewer's keyboard operator in the loop: a session's recorded timeline replays it, on a
// generated 4-beacon scene with real MuJoCo physics and the real controller library (geometric
// perception: the operator and the timeline, not the cameras, are under test).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>

#include "../common/process.h"
#include "forager/keyboard_operator.h"
#include "forager/operator.h"
#include "forager/testing.h"

namespace forager {
namespace {

using testing::Sim;
using testing::SimOptions;

// The viewer's operator on a 4-beacon scene: the scripted operator under the keyboard
// (forager::KeyboardOperator, as `forager view --operator scripted`) reports each command it
// gives as a press of that beacon's key (forager/beacon_keys.h: beacons 2 and 3 on the keypad
// and the arrow keys), so the recorded timeline replays the session: the same events and the
// same beacon poses at the same seed.
TEST(KeyboardOperatorLoopTest, AFourBeaconSessionsRecordingReplaysIt) {
  const std::string dir = testing::MakeTempDir("four_beacon_replay");
  const std::string scene = dir + "/four_beacons.xml";
  const auto g = testing::RunProcess(
      {"/usr/bin/env", "python3", std::string(FORAGER_SOURCE_DIR) + "/models/generate.py", "scene",
       "--robots", "8", "--beacons", "4", "--density", "0.8", "--pucks", "4", "--out", scene});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  // Every beacon moving at once, so that, once beacon 0 heads back
  // from the source (operator.h), beacons 1 to 3 set out together, within the four minutes.
  {
    std::ofstream params(dir + "/all_at_once.json");
    params << "{\"one_beacon_at_a_time\": false, \"share_source\": true}\n";
  }
  SimOptions o;
  o.scene = scene;
  o.seed = 3;
  o.perception = "geometric";
  std::string error;
  auto live = Sim::Open(o, &error);
  ASSERT_NE(live, nullptr) << error;
  auto inner = MakeOperator("scripted:" + dir + "/all_at_once.json", live->world(), &error);
  ASSERT_NE(inner, nullptr) << error;
  auto keyboard = std::make_unique<KeyboardOperator>(std::move(inner));
  std::string timeline = std::string(kTimelineHeader) + "\n";
  std::set<int> moved;
  keyboard->SetAppliedHook([&](const KeyEvent& e, const BeaconKey* k, bool) {
    timeline += FormatTimelineRow(e) + "\n";
    if (k != nullptr && k->move != BeaconMove::kStop) moved.insert(k->beacon);
  });
  live->world().SetOperator(std::move(keyboard));
  ASSERT_TRUE(live->RunTo(240.0));
  EXPECT_EQ(moved, (std::set<int>{0, 1, 2, 3})) << timeline;
  const std::string path = dir + "/session.csv";
  {
    std::ofstream out(path);
    out << timeline;
  }

  auto replay = Sim::Open(o, &error);
  ASSERT_NE(replay, nullptr) << error;
  ASSERT_TRUE(replay->LoadTimeline(path));
  ASSERT_TRUE(replay->RunTo(240.0));
  const WorldView a = live->View(), b = replay->View();
  ASSERT_EQ(a.beacons.size(), 4u);
  for (size_t i = 0; i < a.beacons.size(); ++i) {
    EXPECT_EQ(a.beacons[i].x, b.beacons[i].x) << "beacon_" << i;
    EXPECT_EQ(a.beacons[i].y, b.beacons[i].y) << "beacon_" << i;
  }
  ASSERT_EQ(live->events().size(), replay->events().size());
  for (size_t i = 0; i < live->events().size(); ++i) {
    const auto &x = live->events()[i], &y = replay->events()[i];
    ASSERT_TRUE(x.time == y.time && x.robot == y.robot && x.event == y.event &&
                x.detail == y.detail)
        << "event " << i << ": " << x.time << " " << x.robot_name << " " << x.event << " against "
        << y.time << " " << y.robot_name << " " << y.event;
  }
}

}  // namespace
}  // namespace forager
