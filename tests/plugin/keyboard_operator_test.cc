// The viewer's keyboard operator: queued keys take effect at the next control tick, through the
// same beacon commands as the timeline operator, and their recording replays at the same tick.
#include "forager/keyboard_operator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "forager/operator.h"

namespace forager {
namespace {

WorldView ViewAt(double t) {
  WorldView v;
  v.time = t;
  v.beacons.resize(4);
  v.beacon_colours = {"green", "cyan", "pink", "orange"};
  return v;
}

TEST(KeyboardOperatorTest, KeysTakeEffectAtTheNextTickOnly) {
  KeyboardOperator op;
  std::vector<KeyEvent> applied;
  op.SetAppliedHook([&](const KeyEvent& e, const BeaconKey*, bool keyboard) {
    EXPECT_TRUE(keyboard);
    applied.push_back(e);
  });
  EXPECT_TRUE(op.Press('w'));
  EXPECT_TRUE(op.Release('w'));
  EXPECT_TRUE(op.Press('L'));  // case-insensitive, as ParseBeaconKey
  EXPECT_FALSE(op.Press('x'));
  EXPECT_FALSE(op.Press(' '));
  EXPECT_EQ(op.pending(), 3);

  std::vector<BeaconKey> out;
  op.Update(ViewAt(1.3), &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].beacon, 0);
  EXPECT_EQ(out[0].move, BeaconMove::kForwards);
  EXPECT_EQ(out[1].beacon, 1);
  EXPECT_EQ(out[1].move, BeaconMove::kRight);
  ASSERT_EQ(applied.size(), 3u);
  for (const auto& e : applied) EXPECT_DOUBLE_EQ(e.time_s, 1.3);
  EXPECT_TRUE(applied[0].press);
  EXPECT_FALSE(applied[1].press);
  EXPECT_EQ(applied[2].key, 'l');
  EXPECT_EQ(op.latched(0), BeaconMove::kForwards);
  EXPECT_EQ(op.latched(1), BeaconMove::kRight);

  // Nothing queued: nothing emitted, the latched commands stay.
  out.clear();
  op.Update(ViewAt(1.4), &out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(op.pending(), 0);
}

TEST(KeyboardOperatorTest, EveryKeyGivesItsBeaconCommand) {
  const char* keys = "wasdqijklo84265^<_>.";
  for (const char* k = keys; *k; ++k) {
    KeyboardOperator op;
    ASSERT_TRUE(op.Press(*k));
    std::vector<BeaconKey> out;
    op.Update(ViewAt(0), &out);
    ASSERT_EQ(out.size(), 1u) << *k;
    auto expected = ParseBeaconKey(*k);
    EXPECT_EQ(out[0].beacon, expected->beacon) << *k;
    EXPECT_EQ(out[0].move, expected->move) << *k;
  }
}

// Recorded rows parse back, and a timeline operator replaying them emits the same commands at
// the same ticks, even for tick times that are not short decimals (accumulated timesteps).
TEST(KeyboardOperatorTest, RecordingReplaysAtTheSameTicks) {
  KeyboardOperator live;
  std::string text = std::string(kTimelineHeader) + "\n# a comment\n";
  live.SetAppliedHook(
      [&](const KeyEvent& e, const BeaconKey*, bool) { text += FormatTimelineRow(e) + "\n"; });
  // Tick times as the World reaches them: sums of a 4 ms timestep.
  std::vector<double> ticks;
  double t = 0;
  for (int step = 0; step < 5000; ++step) {
    if (step % 25 == 0) ticks.push_back(t);
    t += 0.004;
  }
  const char* script = "wadsqijklo84265^<_>.";
  std::vector<std::vector<BeaconKey>> live_out(ticks.size());
  for (size_t i = 0; i < ticks.size(); ++i) {
    if (i % 7 == 3) {
      char k = script[(i / 7) % 20];
      live.Press(k);
      live.Release(k);
    }
    live.Update(ViewAt(ticks[i]), &live_out[i]);
  }

  std::vector<KeyEvent> events;
  std::string error;
  ASSERT_TRUE(ParseTimeline(text, "rec.csv", &events, &error)) << error;
  auto replay = MakeTimelineOperator(events);
  for (size_t i = 0; i < ticks.size(); ++i) {
    std::vector<BeaconKey> out;
    replay->Update(ViewAt(ticks[i]), &out);
    ASSERT_EQ(out.size(), live_out[i].size()) << "tick " << i << " t=" << ticks[i];
    for (size_t k = 0; k < out.size(); ++k) {
      EXPECT_EQ(out[k].beacon, live_out[i][k].beacon);
      EXPECT_EQ(out[k].move, live_out[i][k].move);
    }
  }
}

// An inner operator's commands are applied and reported as presses of their keys.
class FixedOperator : public BeaconOperator {
 public:
  void Update(const WorldView& view, std::vector<BeaconKey>* out) override {
    if (view.time == 0) out->push_back({1, BeaconMove::kBackwards});
  }
};

TEST(KeyboardOperatorTest, InnerOperatorRunsFirstAndIsRecorded) {
  KeyboardOperator op(std::make_unique<FixedOperator>());
  std::vector<std::string> rows;
  std::vector<bool> from_keyboard;
  op.SetAppliedHook([&](const KeyEvent& e, const BeaconKey*, bool keyboard) {
    rows.push_back(FormatTimelineRow(e));
    from_keyboard.push_back(keyboard);
  });
  op.Press('o');  // the keyboard overrides: beacon 2 stop, applied after the inner command
  std::vector<BeaconKey> out;
  op.Update(ViewAt(0), &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].move, BeaconMove::kBackwards);
  EXPECT_EQ(out[1].move, BeaconMove::kStop);
  EXPECT_EQ(op.latched(1), BeaconMove::kStop);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], "0.000000000,k,press");
  EXPECT_EQ(rows[1], "0.000000000,o,press");
  EXPECT_EQ(from_keyboard, (std::vector<bool>{false, true}));
}

TEST(KeyboardOperatorTest, TickHookSeesEveryTick) {
  KeyboardOperator op;
  int ticks = 0;
  op.SetTickHook([&](const WorldView&) { ++ticks; });
  std::vector<BeaconKey> out;
  for (int i = 0; i < 5; ++i) op.Update(ViewAt(0.1 * i), &out);
  EXPECT_EQ(ticks, 5);
}

}  // namespace
}  // namespace forager
