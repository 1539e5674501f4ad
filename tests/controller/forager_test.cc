// Tests of the priority forager: every branch of Algorithms 5.1 to 5.4 driven by hand-made
// percepts, asserting the wheel command and the emitted events.
#include "forager/forager.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "forager/events.h"

namespace forager {
namespace {

constexpr double kTick = 0.1;  // s, the default 10 Hz control rate

// Fixed numbers (not the defaults, which may be recalibrated), two beacons, green over cyan.
BehaviourParams TestParams() {
  BehaviourParams p;
  p.approach = Approach::kHsi;
  p.priorities = {"green", "cyan"};
  p.forward_speed = 0.15;
  p.backward_speed = 0.15;
  p.turn_speed = 0.10;
  p.hard_turn_speed = 0.10;
  p.hard_turn_ratio = 2.0 / 3.0;
  p.ahead_bearing = 0.20;
  p.wander_hold_ticks = 3;
  p.at_nest_distance = 0.27;
  p.at_source_distance = 0.44;
  p.at_beacon_distance = 0.43;
  p.pick_up_centre_bearing = 0.10;
  p.pick_up_blind_drive_s = 0.5;
  p.pick_up_source_memory_s = 0.3;
  p.pick_up_seat_s = 0.2;
  p.deposit_backup_s = 1.5;
  p.deposit_leave_s = 1.0;
  p.has_puck_source = HasPuckSource::kGripperImage;
  p.pixy_enabled = false;
  return p;
}

Blob At(double bearing, double distance, double area = 50) {
  Blob b;
  b.bearing = bearing;
  b.distance = distance;
  b.area = area;
  return b;
}

// A percept with no detections and free space all round.
Percept Free() { return Percept(); }

Percept Blocked(bool forwards, bool left, bool right, Percept p = Percept()) {
  p.can_move_forwards = !forwards;
  p.can_turn_left = !left;
  p.can_turn_right = !right;
  return p;
}

// Expected wheel speeds of each motion primitive under TestParams().
struct Wheels {
  double left, right;
};
Wheels Expected(Motion m) {
  const BehaviourParams p = TestParams();
  switch (m) {
    case Motion::kStop:
      return {0, 0};
    case Motion::kForwards:
      return {p.forward_speed, p.forward_speed};
    case Motion::kBackwards:
      return {-p.backward_speed, -p.backward_speed};
    case Motion::kTurnLeft:
      return {0, p.turn_speed};
    case Motion::kTurnRight:
      return {p.turn_speed, 0};
    case Motion::kHardTurnLeft:
      return {-p.hard_turn_speed * 2.0 / 3.0, p.hard_turn_speed};
    case Motion::kHardTurnRight:
      return {p.hard_turn_speed, -p.hard_turn_speed * 2.0 / 3.0};
  }
  return {NAN, NAN};
}

#define EXPECT_MOTION(forager, cmd, m)                                             \
  do {                                                                             \
    EXPECT_EQ((forager).last_decision().motion, (m))                               \
        << "got " << MotionName((forager).last_decision().motion) << ", expected " \
        << MotionName(m);                                                          \
    EXPECT_NEAR((cmd).left_mps, Expected(m).left, 1e-12);                          \
    EXPECT_NEAR((cmd).right_mps, Expected(m).right, 1e-12);                        \
  } while (0)

// The single behaviour event of a command that emitted exactly one (after experiment_start).
const EventRecord* BehaviourEvent(const Command& c) {
  for (const EventRecord& e : c.events) {
    if (e.kind != Event::kExperimentStart) return &e;
  }
  return nullptr;
}

// ---- Events ----

TEST(EventsTest, NamesRoundTripAndMirrorTheAbi) {
  EXPECT_STREQ(EventName(Event::kExperimentStart), "experiment_start");
  EXPECT_STREQ(EventName(Event::kWanderWithPuck), "wander_with_puck");
  EXPECT_STREQ(EventName(Event::kWanderWithoutPuck), "wander_without_puck");
  EXPECT_STREQ(EventName(Event::kApproachNest), "approach_nest");
  EXPECT_STREQ(EventName(Event::kApproachSource), "approach_source");
  EXPECT_STREQ(EventName(Event::kPickUp), "pick_up");
  EXPECT_STREQ(EventName(Event::kDeposit), "deposit");
  EXPECT_STREQ(EventName(Event::kFollowBeacon), "follow_beacon");
  EXPECT_STREQ(EventName(Event::kExperimentEnd), "experiment_end");
  int n = 0;
  for (Event e : kAllEvents) {
    if (IsBehaviour(e)) {
      EXPECT_EQ(static_cast<int>(e), n++) << "mirrors forager_event_kind";
    }
    EXPECT_EQ(ParseEventName(EventName(e)), e);
  }
  EXPECT_EQ(n, FORAGER_EVENT_EXPERIMENT_END + 1);
  // The world's own: outside the ABI's kinds, neither wandering nor active.
  EXPECT_STREQ(EventName(Event::kPuckDeposited), "puck_deposited");
  EXPECT_FALSE(IsBehaviour(Event::kPuckDeposited));
  EXPECT_GT(static_cast<int>(Event::kPuckDeposited), FORAGER_EVENT_EXPERIMENT_END);
  EXPECT_FALSE(IsWandering(Event::kPuckDeposited));
  EXPECT_FALSE(IsActive(Event::kPuckDeposited));
  EXPECT_FALSE(ParseEventName("Deposit").has_value());
  EXPECT_FALSE(ParseEventName("").has_value());
  EXPECT_STREQ(EventName(static_cast<Event>(99)), "");
  EXPECT_TRUE(IsWandering(Event::kWanderWithPuck));
  EXPECT_FALSE(IsActive(Event::kWanderWithoutPuck));
  EXPECT_TRUE(IsActive(Event::kFollowBeacon));
  EXPECT_FALSE(IsActive(Event::kExperimentEnd));
  EXPECT_FALSE(IsWandering(Event::kExperimentStart));
}

// ---- Algorithm 5.1: MOVE TO and AVOID COLLISION, through "go to the nest" ----

// Holds a puck and sees the nest (not yet at it) at `bearing`.
Percept NestInView(double bearing, Percept p = Percept()) {
  p.gripper_filled = true;
  p.blobs["nest"] = {At(bearing, 0.40)};
  return p;
}

// Has no puck and sees the source (not yet at it) at `bearing`.
Percept SourceInView(double bearing, Percept p = Percept()) {
  p.blobs["source"] = {At(bearing, 0.48)};
  return p;
}

TEST(MoveToTest, AheadAndFreeMovesForwardsAndEmitsApproachNest) {
  Forager f(TestParams(), 1);
  Command c = f.Step(0, NestInView(0.05), Sensors());
  EXPECT_MOTION(f, c, Motion::kForwards);
  ASSERT_EQ(c.events.size(), 2u);
  EXPECT_EQ(c.events[0].kind, Event::kExperimentStart);
  EXPECT_EQ(c.events[1].kind, Event::kApproachNest);
  EXPECT_EQ(c.events[1].time_s, 0);
  EXPECT_EQ(c.gripper, Gripper::kClose);  // holds a puck
  // The same behaviour on the next tick emits nothing.
  c = f.Step(kTick, NestInView(-0.05), Sensors());
  EXPECT_MOTION(f, c, Motion::kForwards);
  EXPECT_TRUE(c.events.empty());
}

TEST(MoveToTest, RightAndLeftTurnWithOneWheelStopped) {
  Forager f(TestParams(), 1);
  Command c = f.Step(0, NestInView(-0.5), Sensors());  // negative bearing: to the right
  EXPECT_MOTION(f, c, Motion::kTurnRight);
  c = f.Step(kTick, NestInView(0.5), Sensors());
  EXPECT_MOTION(f, c, Motion::kTurnLeft);
  // Just outside the ahead tolerance (0.2 rad) is a turn, just inside is ahead.
  c = f.Step(2 * kTick, NestInView(0.21), Sensors());
  EXPECT_MOTION(f, c, Motion::kTurnLeft);
  c = f.Step(3 * kTick, NestInView(0.19), Sensors());
  EXPECT_MOTION(f, c, Motion::kForwards);
}

TEST(MoveToTest, BlockedDirectionFallsBackToAvoidCollision) {
  Forager f(TestParams(), 1);
  // Ahead but blocked: AVOID COLLISION, right free -> hard turn right.
  Command c = f.Step(0, NestInView(0, Blocked(true, false, false)), Sensors());
  EXPECT_MOTION(f, c, Motion::kHardTurnRight);
  // To the right but the right is blocked: AVOID COLLISION, left free -> hard turn left.
  c = f.Step(kTick, NestInView(-0.5, Blocked(false, false, true)), Sensors());
  EXPECT_MOTION(f, c, Motion::kHardTurnLeft);
  // To the left but the left is blocked: AVOID COLLISION, right free -> hard turn right.
  c = f.Step(2 * kTick, NestInView(0.5, Blocked(false, true, false)), Sensors());
  EXPECT_MOTION(f, c, Motion::kHardTurnRight);
}

TEST(AvoidCollisionTest, BoxedInWithAPuckItStopsOrAfterBoxedWithPuckMaxBacksOutOfIt) {
  // Holding a puck, blocked all round, heading for the nest: line 12 stops it, for good by
  // default.
  const Percept boxed = NestInView(0, Blocked(true, true, true));
  Forager stays(TestParams(), 1);
  double t = 0;
  for (int i = 0; i < 600; ++i, t += kTick) {
    Command c = stays.Step(t, boxed, Sensors());
    ASSERT_EQ(stays.last_decision().motion, Motion::kStop) << "at " << t << " s";
    ASSERT_EQ(c.gripper, Gripper::kClose);
  }
  // With boxed_with_puck_max_s 5: stopped for 5 s, then backwards with the gripper open for
  // deposit_backup_s (1.5 s), whatever it sees meanwhile; then it decides afresh.
  BehaviourParams p = TestParams();
  p.boxed_with_puck_max_s = 5;
  Forager backs(p, 1);
  t = 0;
  for (; t < 5 - 1e-9; t += kTick) {
    backs.Step(t, boxed, Sensors());
    ASSERT_EQ(backs.last_decision().motion, Motion::kStop) << "at " << t << " s";
  }
  for (; t < 6.5 - 1e-9; t += kTick) {
    Command c = backs.Step(t, boxed, Sensors());
    EXPECT_MOTION(backs, c, Motion::kBackwards);
    EXPECT_EQ(c.gripper, Gripper::kOpen) << "at " << t << " s";
  }
  Command c = backs.Step(t, boxed, Sensors());
  EXPECT_MOTION(backs, c, Motion::kStop);  // still boxed: the count starts again
  // A moment unblocked resets the count.
  Forager freed(p, 1);
  t = 0;
  for (int i = 0; i < 45; ++i, t += kTick) freed.Step(t, boxed, Sensors());
  freed.Step(t, NestInView(0), Sensors());
  t += kTick;
  for (int i = 0; i < 45; ++i, t += kTick) {
    freed.Step(t, boxed, Sensors());
    ASSERT_EQ(freed.last_decision().motion, Motion::kStop) << "at " << t << " s";
  }
}

TEST(AvoidCollisionTest, BlockedAheadWithoutAPuckTurnsOnOrAfterBlockedAheadMaxBacksOut) {
  // No puck, the way ahead blocked, the sides free, heading for the source: it turns, for good
  // by default (two Bupimos meshed nose to nose turn so against each other).
  const Percept stuck = SourceInView(0, Blocked(true, false, false));
  Forager turns(TestParams(), 1);
  double t = 0;
  for (int i = 0; i < 600; ++i, t += kTick) {
    turns.Step(t, stuck, Sensors());
    ASSERT_EQ(turns.last_decision().motion, Motion::kHardTurnRight) << "at " << t << " s";
  }
  // With blocked_ahead_max_s 5: turning for 5 s, then backwards with the gripper open for
  // deposit_backup_s (1.5 s); then it decides afresh and the count starts again.
  BehaviourParams p = TestParams();
  p.blocked_ahead_max_s = 5;
  Forager backs(p, 1);
  t = 0;
  for (; t < 5 - 1e-9; t += kTick) {
    backs.Step(t, stuck, Sensors());
    ASSERT_EQ(backs.last_decision().motion, Motion::kHardTurnRight) << "at " << t << " s";
  }
  for (; t < 6.5 - 1e-9; t += kTick) {
    Command c = backs.Step(t, stuck, Sensors());
    EXPECT_MOTION(backs, c, Motion::kBackwards);
    EXPECT_EQ(c.gripper, Gripper::kOpen) << "at " << t << " s";
  }
  const double again = t;
  for (; t < again + 5 - 1e-9; t += kTick) {
    backs.Step(t, stuck, Sensors());
    ASSERT_EQ(backs.last_decision().motion, Motion::kHardTurnRight) << "at " << t << " s";
  }
  backs.Step(t, stuck, Sensors());
  EXPECT_EQ(backs.last_decision().motion, Motion::kBackwards) << "5 s after the last back-out";
  // A moment with the way ahead free resets the count.
  Forager freed(p, 1);
  t = 0;
  for (int i = 0; i < 45; ++i, t += kTick) freed.Step(t, stuck, Sensors());
  freed.Step(t, SourceInView(0), Sensors());
  t += kTick;
  for (int i = 0; i < 45; ++i, t += kTick) {
    freed.Step(t, stuck, Sensors());
    ASSERT_EQ(freed.last_decision().motion, Motion::kHardTurnRight) << "at " << t << " s";
  }
  // Holding a puck, blocked ahead, heading for the nest: the rule is not for it.
  Percept holding = NestInView(0, Blocked(true, false, false));
  holding.gripper_filled = true;
  Forager holder(p, 1);
  t = 0;
  for (int i = 0; i < 100; ++i, t += kTick) {
    holder.Step(t, holding, Sensors());
    ASSERT_EQ(holder.last_decision().motion, Motion::kHardTurnRight) << "at " << t << " s";
  }
}

TEST(AvoidCollisionTest, EveryBranch) {
  Forager f(TestParams(), 1);
  double t = 0;
  // can turn right -> hard turn right (left free too: right wins).
  Command c = f.Step(t += kTick, NestInView(0, Blocked(true, false, false)), Sensors());
  EXPECT_MOTION(f, c, Motion::kHardTurnRight);
  // else can turn left -> hard turn left.
  c = f.Step(t += kTick, NestInView(0, Blocked(true, false, true)), Sensors());
  EXPECT_MOTION(f, c, Motion::kHardTurnLeft);
  // else can move forwards -> forwards (destination to the left, left and right blocked).
  c = f.Step(t += kTick, NestInView(0.5, Blocked(false, true, true)), Sensors());
  EXPECT_MOTION(f, c, Motion::kForwards);
  // else has a puck -> stop.
  c = f.Step(t += kTick, NestInView(0, Blocked(true, true, true)), Sensors());
  EXPECT_MOTION(f, c, Motion::kStop);
  // else (no puck) -> backwards; through "go to the source".
  c = f.Step(t += kTick, SourceInView(0, Blocked(true, true, true)), Sensors());
  EXPECT_MOTION(f, c, Motion::kBackwards);
  ASSERT_NE(BehaviourEvent(c), nullptr);
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kApproachSource);
}

TEST(AvoidCollisionTest, HardTurnUsesTwoThirdsBackwards) {
  BehaviourParams p = TestParams();
  p.hard_turn_speed = 0.3;
  Forager f(p, 1);
  Command c = f.Step(0, NestInView(0, Blocked(true, false, false)), Sensors());
  EXPECT_DOUBLE_EQ(c.left_mps, 0.3);
  EXPECT_DOUBLE_EQ(c.right_mps, -0.2);
}

// ---- Algorithm 5.2: WANDER ----

TEST(WanderTest, KeepsEachDrawForThreeTicks) {
  Forager f(TestParams(), 42);
  Command c = f.Step(0, Free(), Sensors());
  ASSERT_EQ(c.events.size(), 2u);
  EXPECT_EQ(c.events[0].kind, Event::kExperimentStart);
  EXPECT_EQ(c.events[1].kind, Event::kWanderWithoutPuck);
  std::vector<int> draws;
  for (int i = 0; i < 60; ++i) {
    if (i > 0) {
      c = f.Step(i * kTick, Free(), Sensors());
      EXPECT_TRUE(c.events.empty()) << "tick " << i;
    }
    const Decision& d = f.last_decision();
    EXPECT_EQ(d.wander_counter, 2 - i % 3) << "tick " << i;
    if (i % 3 == 0) {
      draws.push_back(d.wander_number);
    } else {
      EXPECT_EQ(d.wander_number, draws.back()) << "tick " << i;
    }
    const Motion want[] = {Motion::kTurnLeft, Motion::kTurnRight, Motion::kForwards};
    ASSERT_GE(d.wander_number, 0);
    ASSERT_LE(d.wander_number, 2);
    EXPECT_MOTION(f, c, want[d.wander_number]);
  }
  // 20 draws from three values: all three show up.
  for (int v = 0; v < 3; ++v) {
    EXPECT_NE(std::count(draws.begin(), draws.end(), v), 0) << v;
  }
}

TEST(WanderTest, HoldLengthIsAParameter) {
  BehaviourParams p = TestParams();
  p.wander_hold_ticks = 5;
  Forager f(p, 3);
  for (int i = 0; i < 20; ++i) {
    f.Step(i * kTick, Free(), Sensors());
    EXPECT_EQ(f.last_decision().wander_counter, 4 - i % 5);
  }
}

TEST(WanderTest, BlockedDirectionAvoidsCollision) {
  // Whatever is drawn, a blocked direction turns into AVOID COLLISION.
  Forager f(TestParams(), 7);
  int seen[3] = {0, 0, 0};
  for (int i = 0; i < 90; ++i) {
    Command c = f.Step(i * kTick, Blocked(true, true, false), Sensors());
    int n = f.last_decision().wander_number;
    ++seen[n];
    // Left and forwards blocked: both avoid -> hard turn right; right is free -> turn right.
    EXPECT_MOTION(f, c, n == 1 ? Motion::kTurnRight : Motion::kHardTurnRight);
  }
  EXPECT_GT(seen[0], 0);
  EXPECT_GT(seen[1], 0);
  EXPECT_GT(seen[2], 0);
}

TEST(WanderTest, WithAndWithoutPuckAreDifferentEvents) {
  Forager f(TestParams(), 1);
  Command c = f.Step(0, Free(), Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kWanderWithoutPuck);
  Percept held;
  held.gripper_filled = true;
  c = f.Step(kTick, held, Sensors());
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kWanderWithPuck);
  EXPECT_DOUBLE_EQ(c.events[0].time_s, kTick);
  EXPECT_EQ(c.gripper, Gripper::kClose);
}

// ---- Determinism ----

// A pseudo-random but fixed observation sequence.
std::vector<Percept> Observations(int n) {
  std::mt19937 gen(123);
  std::vector<Percept> out;
  for (int i = 0; i < n; ++i) {
    Percept p;
    p.can_move_forwards = gen() % 4 != 0;
    p.can_turn_left = gen() % 4 != 0;
    p.can_turn_right = gen() % 4 != 0;
    p.gripper_filled = (i / 40) % 2 == 1;
    if (gen() % 5 == 0) p.blobs["nest"] = {At((gen() % 100) / 30.0 - 1.6, 0.35)};
    if (gen() % 5 == 0) p.blobs["green"] = {At((gen() % 100) / 30.0 - 1.6, 0.46)};
    out.push_back(p);
  }
  return out;
}

TEST(DeterminismTest, SameSeedSameObservationsSameCommands) {
  const std::vector<Percept> obs = Observations(400);
  Forager a(TestParams(), 2024), b(TestParams(), 2024);
  for (size_t i = 0; i < obs.size(); ++i) {
    Command ca = a.Step(i * kTick, obs[i], Sensors());
    Command cb = b.Step(i * kTick, obs[i], Sensors());
    ASSERT_EQ(ca.left_mps, cb.left_mps) << i;
    ASSERT_EQ(ca.right_mps, cb.right_mps) << i;
    ASSERT_EQ(ca.gripper, cb.gripper) << i;
    ASSERT_EQ(ca.events.size(), cb.events.size()) << i;
    for (size_t k = 0; k < ca.events.size(); ++k) {
      EXPECT_EQ(ca.events[k].kind, cb.events[k].kind);
      EXPECT_EQ(ca.events[k].detail, cb.events[k].detail);
    }
  }
}

TEST(DeterminismTest, DifferentSeedsGiveDifferentWanderSequences) {
  auto draws = [](uint64_t seed) {
    Forager f(TestParams(), seed);
    std::vector<int> out;
    for (int i = 0; i < 90; i += 1) {
      f.Step(i * kTick, Free(), Sensors());
      if (i % 3 == 0) out.push_back(f.last_decision().wander_number);
    }
    return out;
  };
  EXPECT_EQ(draws(5), draws(5));
  EXPECT_NE(draws(5), draws(6));
  EXPECT_NE(draws(1), draws(2));
}

// ---- Depositing ----

Percept AtNest(bool has_puck) {
  Percept p;
  p.gripper_filled = has_puck;
  p.blobs["nest"] = {At(0.0, 0.10)};
  return p;
}

TEST(DepositTest, BacksUpForOnePointFiveSecondsThenAvoidsCollisionThenMovesOn) {
  Forager f(TestParams(), 1);
  Command c = f.Step(0, AtNest(true), Sensors());
  ASSERT_EQ(c.events.size(), 2u);
  EXPECT_EQ(c.events[1].kind, Event::kDeposit);
  EXPECT_EQ(c.gripper, Gripper::kOpen);
  EXPECT_MOTION(f, c, Motion::kBackwards);
  // Backing up: ticks 0.0 .. 1.4 s (15 ticks of 0.1 s = 1.5 s), whatever is seen; the puck
  // leaves the gripper on the first tick.
  for (int i = 1; i < 15; ++i) {
    c = f.Step(i * kTick, AtNest(false), Sensors());
    EXPECT_MOTION(f, c, Motion::kBackwards);
    EXPECT_TRUE(c.events.empty()) << i;
    EXPECT_EQ(c.gripper, Gripper::kOpen);
  }
  // Leaving: AVOID COLLISION from 1.5 s for deposit_leave_s = 1 s.
  for (int i = 15; i < 25; ++i) {
    c = f.Step(i * kTick, AtNest(false), Sensors());
    EXPECT_MOTION(f, c, Motion::kHardTurnRight);
    EXPECT_EQ(f.last_decision().behaviour, Behaviour::kDeposit);
    EXPECT_TRUE(c.events.empty()) << i;
  }
  c = f.Step(25 * kTick, Blocked(false, false, true, AtNest(false)), Sensors());
  EXPECT_EQ(f.last_decision().behaviour, Behaviour::kWander);
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kWanderWithoutPuck);
  EXPECT_DOUBLE_EQ(c.events[0].time_s, 2.5);
}

TEST(DepositTest, LeaveUsesAvoidCollision) {
  Forager f(TestParams(), 1);
  f.Step(0, AtNest(true), Sensors());
  Command c = f.Step(1.5, Blocked(false, false, true, AtNest(false)), Sensors());
  EXPECT_MOTION(f, c, Motion::kHardTurnLeft);  // right blocked
  c = f.Step(1.6, Blocked(true, true, true, AtNest(false)), Sensors());
  EXPECT_MOTION(f, c, Motion::kBackwards);  // boxed in without a puck
}

TEST(DepositTest, ConsecutiveDepositsAreEachLogged) {
  BehaviourParams p = TestParams();
  p.deposit_backup_s = 0.2;
  p.deposit_leave_s = 0.1;
  Forager f(p, 1);
  Command c = f.Step(0, AtNest(true), Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kDeposit);
  c = f.Step(0.1, AtNest(true), Sensors());
  EXPECT_TRUE(c.events.empty());
  c = f.Step(0.2, AtNest(true), Sensors());
  EXPECT_TRUE(c.events.empty());
  // The puck is still in the gripper at the end: a second deposit, logged again.
  c = f.Step(0.3, AtNest(true), Sensors());
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kDeposit);
}

TEST(DepositTest, RefusedAwayFromTheNest) {
  Forager f(TestParams(), 1);
  // Holding a puck, nest seen but beyond at_nest_distance (0.27): go to it, do not deposit.
  Percept p;
  p.gripper_filled = true;
  p.blobs["nest"] = {At(0.0, 0.28)};
  Command c = f.Step(0, p, Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kApproachNest);
  EXPECT_MOTION(f, c, Motion::kForwards);
  // Holding a puck at the source: no deposit either, it wanders with its puck.
  Percept q;
  q.gripper_filled = true;
  q.blobs["source"] = {At(0.0, 0.1)};
  c = f.Step(kTick, q, Sensors());
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kWanderWithPuck);
  // Without a puck, being at the nest is nothing special.
  c = f.Step(2 * kTick, AtNest(false), Sensors());
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kWanderWithoutPuck);
}

// ---- Picking up ----

Percept AtSourceWithPucks(std::vector<Blob> pucks) {
  Percept p;
  p.blobs["source"] = {At(1.0, 0.30)};
  p.blobs["puck"] = std::move(pucks);
  return p;
}

TEST(PickUpTest, SteersToTheNearestPuckThenDrivesOntoIt) {
  Forager f(TestParams(), 1);
  // Two pucks: the nearer (smaller distance) is to the left, the larger one to the right.
  Command c = f.Step(0, AtSourceWithPucks({At(-0.6, 0.35, 200), At(0.6, 0.20, 40)}), Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kPickUp);
  EXPECT_MOTION(f, c, Motion::kTurnLeft);
  EXPECT_EQ(c.gripper, Gripper::kOpen);
  c = f.Step(kTick, AtSourceWithPucks({At(-0.6, 0.35), At(-0.3, 0.20)}), Sensors());
  EXPECT_MOTION(f, c, Motion::kTurnRight);
  // Centred within pick_up_centre_bearing (0.1 rad; not the 0.2 of MOVE TO): forwards.
  c = f.Step(2 * kTick, AtSourceWithPucks({At(0.15, 0.2)}), Sensors());
  EXPECT_MOTION(f, c, Motion::kTurnLeft);
  c = f.Step(3 * kTick, AtSourceWithPucks({At(0.05, 0.2)}), Sensors());
  EXPECT_MOTION(f, c, Motion::kForwards);
  EXPECT_TRUE(c.events.empty());
  // The puck is in the gripper: seated for pick_up_seat_s (0.2 s), then the pick-up is over
  // and the robot looks for the nest.
  Percept held = AtSourceWithPucks({At(0.0, 0.02)});
  held.gripper_filled = true;
  for (int i = 4; i <= 5; ++i) {
    c = f.Step(i * kTick, held, Sensors());
    EXPECT_MOTION(f, c, Motion::kForwards);
    EXPECT_TRUE(c.events.empty());
  }
  c = f.Step(6 * kTick, held, Sensors());
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kWanderWithPuck);
  EXPECT_EQ(c.gripper, Gripper::kClose);
}

TEST(PickUpTest, RefusedAwayFromASource) {
  Forager f(TestParams(), 1);
  // A puck but no source in view: ignored, the robot wanders.
  Percept p;
  p.blobs["puck"] = {At(0.0, 0.2)};
  Command c = f.Step(0, p, Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kWanderWithoutPuck);
  // A source beyond at_source_distance (0.44): go to the source, not to the puck.
  p.blobs["source"] = {At(-0.5, 0.45)};
  c = f.Step(kTick, p, Sensors());
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kApproachSource);
  EXPECT_MOTION(f, c, Motion::kTurnRight);
  // Inside it: pick up.
  p.blobs["source"] = {At(-0.5, 0.43)};
  c = f.Step(2 * kTick, p, Sensors());
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kPickUp);
  EXPECT_MOTION(f, c, Motion::kForwards);
}

TEST(PickUpTest, AtASourceWithoutAPuckInViewGoesToTheSource) {
  // Algorithm 5.3: line 14 ("can see a source and no puck -> go to the source") comes before
  // line 22, so a robot at a source that sees no puck approaches the source marker.
  Forager f(TestParams(), 1);
  Command c = f.Step(0, AtSourceWithPucks({}), Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kApproachSource);
  EXPECT_MOTION(f, c, Motion::kTurnLeft);  // source at bearing 1.0
}

TEST(PickUpTest, BlindDriveWhenACentredPuckDropsOutOfSight) {
  Forager f(TestParams(), 1);
  f.Step(0, AtSourceWithPucks({At(0.0, 0.05)}), Sensors());
  EXPECT_EQ(f.last_decision().behaviour, Behaviour::kPickUp);
  // The puck went below the camera: forwards for up to 0.5 s, still pick_up, no new event.
  for (int i = 1; i <= 5; ++i) {
    Command c = f.Step(i * kTick, AtSourceWithPucks({}), Sensors());
    EXPECT_EQ(f.last_decision().behaviour, Behaviour::kPickUp) << i;
    EXPECT_MOTION(f, c, Motion::kForwards);
    EXPECT_TRUE(c.events.empty());
  }
  Command c = f.Step(6 * kTick, AtSourceWithPucks({}), Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kApproachSource);
}

TEST(PickUpTest, APickUpOutlivesTheSourceHiddenForUpToItsMemory) {
  Forager f(TestParams(), 1);
  // At the source, an uncentred puck ahead to the left, a beacon in view.
  Percept at = AtSourceWithPucks({At(0.5, 0.1)});
  at.blobs["green"] = {At(-2.0, 0.6)};
  f.Step(0, at, Sensors());
  EXPECT_EQ(f.last_decision().behaviour, Behaviour::kPickUp);
  // The puck hides the source marker: the pick-up goes on for 0.3 s (3 ticks).
  Percept hidden = at;
  hidden.blobs.erase("source");
  for (int i = 1; i <= 3; ++i) {
    Command c = f.Step(i * kTick, hidden, Sensors());
    EXPECT_EQ(f.last_decision().behaviour, Behaviour::kPickUp) << i;
    EXPECT_MOTION(f, c, Motion::kTurnLeft);
  }
  // Beyond it the robot follows the beacon, as Algorithm 5.4 says without a source.
  f.Step(4 * kTick, hidden, Sensors());
  EXPECT_EQ(f.last_decision().behaviour, Behaviour::kFollowBeacon);
  // The memory licenses only a pick-up under way, never a new one.
  f.Step(5 * kTick, hidden, Sensors());
  EXPECT_EQ(f.last_decision().behaviour, Behaviour::kFollowBeacon);
  // With the memory off, the first hidden tick ends the pick-up.
  BehaviourParams literal = TestParams();
  literal.pick_up_source_memory_s = 0;
  Forager g(literal, 1);
  g.Step(0, at, Sensors());
  g.Step(kTick, hidden, Sensors());
  EXPECT_EQ(g.last_decision().behaviour, Behaviour::kFollowBeacon);
}

TEST(PickUpTest, AFreshlyHeldPuckIsSeatedBeforeAnyTurn) {
  Forager f(TestParams(), 1);
  // A beacon far to the right; a centred puck at the source.
  Percept p = AtSourceWithPucks({At(0.0, 0.1)});
  p.blobs["green"] = {At(-2.0, 0.6)};
  f.Step(0, p, Sensors());
  EXPECT_EQ(f.last_decision().behaviour, Behaviour::kPickUp);
  // The puck shows as held: 0.2 s (2 ticks) more forwards, still pick_up, no event.
  p.gripper_filled = true;
  for (int i = 1; i <= 2; ++i) {
    Command c = f.Step(i * kTick, p, Sensors());
    EXPECT_EQ(f.last_decision().behaviour, Behaviour::kPickUp) << i;
    EXPECT_MOTION(f, c, Motion::kForwards);
    EXPECT_TRUE(c.events.empty());
  }
  // Then the holder turns towards its beacon (no nest in view).
  Command c = f.Step(3 * kTick, p, Sensors());
  EXPECT_EQ(f.last_decision().behaviour, Behaviour::kFollowBeacon);
  EXPECT_MOTION(f, c, Motion::kTurnRight);
  // A puck that shows as held outside a pick-up (pushed in while wandering) is not seated.
  Forager g(TestParams(), 1);
  g.Step(0, p, Sensors());
  EXPECT_EQ(g.last_decision().behaviour, Behaviour::kFollowBeacon);
}

TEST(PickUpTest, NoBlindDriveForAnUncentredPuck) {
  Forager f(TestParams(), 1);
  f.Step(0, AtSourceWithPucks({At(0.5, 0.05)}), Sensors());
  f.Step(kTick, AtSourceWithPucks({}), Sensors());
  EXPECT_EQ(f.last_decision().behaviour, Behaviour::kApproachSource);
}

// ---- Algorithms 5.3 / 5.4: beacons ----

Percept Beacons(std::map<std::string, Blob> beacons, Percept p = Percept()) {
  for (auto& [colour, blob] : beacons) p.blobs[colour] = {blob};
  return p;
}

TEST(BeaconTest, FollowsTheVisibleBeaconHighestOnItsList) {
  Forager f(TestParams(), 1);  // {green, cyan}
  Command c = f.Step(0, Beacons({{"green", At(0.8, 0.47)}, {"cyan", At(-0.8, 0.46)}}), Sensors());
  const EventRecord* e = BehaviourEvent(c);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->kind, Event::kFollowBeacon);
  EXPECT_EQ(e->detail, "green");
  EXPECT_EQ(f.last_decision().beacon, "green");
  EXPECT_MOTION(f, c, Motion::kTurnLeft);  // green is to the left

  BehaviourParams reversed = TestParams();
  reversed.priorities = {"cyan", "green"};
  Forager g(reversed, 1);
  c = g.Step(0, Beacons({{"green", At(0.8, 0.47)}, {"cyan", At(-0.8, 0.46)}}), Sensors());
  e = BehaviourEvent(c);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->kind, Event::kFollowBeacon);
  EXPECT_EQ(e->detail, "cyan");
  EXPECT_MOTION(g, c, Motion::kTurnRight);  // cyan is to the right
}

// Algorithm 5.4 and thesis 6.5: a robot close enough to its beacon wanders around it, and the
// log says wandering (with the beacon's colour), not following.
TEST(BeaconTest, WanderingByItsBeaconIsLoggedAsWandering) {
  BehaviourParams p = TestParams();
  Forager f(p, 1);  // {green, cyan}
  const double near = 0.9 * p.at_beacon_distance, far = 1.5 * p.at_beacon_distance;
  Command c = f.Step(0, Beacons({{"green", At(0.2, far)}}), Sensors());
  ASSERT_NE(BehaviourEvent(c), nullptr);
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kFollowBeacon);
  c = f.Step(kTick, Beacons({{"green", At(0.2, near)}}), Sensors());
  ASSERT_NE(BehaviourEvent(c), nullptr);
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kWanderWithoutPuck);
  EXPECT_EQ(BehaviourEvent(c)->detail, "green");
  EXPECT_EQ(f.last_decision().behaviour, Behaviour::kWander);
  EXPECT_TRUE(f.last_decision().at_beacon);
  EXPECT_FALSE(IsActive(BehaviourEvent(c)->kind)) << "wandering is not active time";
  // Still there next tick: no new event; away again: following.
  c = f.Step(2 * kTick, Beacons({{"green", At(-0.3, near)}}), Sensors());
  EXPECT_EQ(BehaviourEvent(c), nullptr);
  c = f.Step(3 * kTick, Beacons({{"green", At(0.2, far)}}), Sensors());
  ASSERT_NE(BehaviourEvent(c), nullptr);
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kFollowBeacon);
}

TEST(BeaconTest, ThreeColoursAndSwitchingEmitsANewEvent) {
  BehaviourParams p = TestParams();
  p.priorities = {"green", "cyan", "magenta"};
  Forager f(p, 1);
  Command c = f.Step(0, Beacons({{"magenta", At(0.0, 0.47)}}), Sensors());
  EXPECT_EQ(BehaviourEvent(c)->detail, "magenta");
  EXPECT_MOTION(f, c, Motion::kForwards);
  c = f.Step(kTick, Beacons({{"magenta", At(0.0, 0.47)}, {"cyan", At(0.5, 0.47)}}), Sensors());
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kFollowBeacon);
  EXPECT_EQ(c.events[0].detail, "cyan");
  c = f.Step(2 * kTick, Beacons({{"magenta", At(0.0, 0.47)}, {"cyan", At(0.5, 0.47)}}), Sensors());
  EXPECT_TRUE(c.events.empty());
  c = f.Step(3 * kTick, Beacons({{"green", At(-0.5, 0.47)}, {"cyan", At(0.5, 0.47)}}), Sensors());
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].detail, "green");
  EXPECT_MOTION(f, c, Motion::kTurnRight);
  // An unknown colour is no beacon.
  Forager g(p, 1);
  c = g.Step(0, Beacons({{"orange", At(0.0, 0.47)}}), Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kWanderWithoutPuck);
}

TEST(BeaconTest, AtTheBeaconWandersAroundIt) {
  Forager f(TestParams(), 9);
  f.Step(0, Beacons({{"green", At(0.0, 0.47)}}), Sensors());
  // Closer than at_beacon_distance (0.43): Algorithm 5.2 around it, logged once as wandering.
  for (int i = 1; i < 10; ++i) {
    Command c = f.Step(i * kTick, Beacons({{"green", At(2.0, 0.40)}}), Sensors());
    EXPECT_EQ(c.events.size(), i == 1 ? 1u : 0u) << i;
    const Decision& d = f.last_decision();
    EXPECT_EQ(d.behaviour, Behaviour::kWander);
    EXPECT_TRUE(d.at_beacon);
    EXPECT_EQ(d.beacon, "green");
    const Motion want[] = {Motion::kTurnLeft, Motion::kTurnRight, Motion::kForwards};
    EXPECT_MOTION(f, c, want[d.wander_number]);
  }
}

TEST(BeaconTest, NestAndSourceComeFirst) {
  Forager f(TestParams(), 1);
  // Holding a puck and seeing the nest: the nest wins over a beacon.
  Percept p = Beacons({{"green", At(0.8, 0.47)}}, NestInView(-0.8));
  Command c = f.Step(0, p, Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kApproachNest);
  // Without a puck and seeing a source: the source wins.
  c = f.Step(kTick, Beacons({{"green", At(0.8, 0.47)}}, SourceInView(-0.8)), Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kApproachSource);
  // Holding a puck and seeing only a source: the beacon is followed.
  Percept q = Beacons({{"green", At(0.8, 0.47)}}, SourceInView(-0.8));
  q.gripper_filled = true;
  c = f.Step(2 * kTick, q, Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kFollowBeacon);
  // Without a puck and seeing only the nest: the beacon is followed.
  Percept r = Beacons({{"cyan", At(0.8, 0.47)}});
  r.blobs["nest"] = {At(-0.8, 0.40)};
  c = f.Step(3 * kTick, r, Sensors());
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kFollowBeacon);
  EXPECT_EQ(c.events[0].detail, "cyan");
}

TEST(BeaconTest, SiIgnoresBeaconsAndHsiWithoutPrioritiesBehavesAsSi) {
  BehaviourParams si = TestParams();
  si.approach = Approach::kSi;
  Forager f(si, 1);
  Command c = f.Step(0, Beacons({{"green", At(0.8, 0.47)}}), Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kWanderWithoutPuck);

  BehaviourParams empty = TestParams();
  empty.priorities.clear();
  Forager g(empty, 1);
  c = g.Step(0, Beacons({{"green", At(0.8, 0.47)}}), Sensors());
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kWanderWithoutPuck);
}

// ---- Start, finish ----

TEST(LifecycleTest, FinishEmitsExperimentEndOnceAndStops) {
  Forager f(TestParams(), 1);
  f.Step(0, Free(), Sensors());
  Command c = f.Finish(12.5);
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kExperimentEnd);
  EXPECT_DOUBLE_EQ(c.events[0].time_s, 12.5);
  EXPECT_EQ(c.left_mps, 0);
  EXPECT_EQ(c.right_mps, 0);
  EXPECT_TRUE(f.Finish(13).events.empty());
  c = f.Step(13, Free(), Sensors());
  EXPECT_TRUE(c.events.empty());
  EXPECT_EQ(c.left_mps, 0);
  EXPECT_EQ(f.last_decision().behaviour, Behaviour::kFinished);
}

TEST(LifecycleTest, FinishWithoutAStepStillLogsAStart) {
  Forager f(TestParams(), 1);
  Command c = f.Finish(3);
  ASSERT_EQ(c.events.size(), 2u);
  EXPECT_EQ(c.events[0].kind, Event::kExperimentStart);
  EXPECT_EQ(c.events[1].kind, Event::kExperimentEnd);
}

// ---- Bupimo: proximity and Pixy ----

BehaviourParams BupimoParams() {
  BehaviourParams p = DefaultBehaviourParams(ProfileKind::kBupimo);
  p.priorities = {"pink"};
  return p;
}

TEST(BupimoTest, HasPuckFromProximity) {
  Forager f(BupimoParams(), 1);
  Percept p;
  p.gripper_filled = true;  // ignored on the Bupimo
  Sensors s;
  s.proximity = {6, 6, 5, 6};  // front-left 6, front-right 5: not both >= 5.5
  Command c = f.Step(0, p, s);
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kWanderWithoutPuck);
  EXPECT_EQ(c.gripper, Gripper::kOpen);
  s.proximity = {0, 6, 6, 1};
  c = f.Step(kTick, p, s);
  ASSERT_EQ(c.events.size(), 1u);
  EXPECT_EQ(c.events[0].kind, Event::kWanderWithPuck);
  EXPECT_EQ(c.gripper, Gripper::kClose);
  // Too few readings: no puck.
  s.proximity = {6, 6};  // index 2 missing
  f.Step(2 * kTick, p, s);
  EXPECT_FALSE(f.last_decision().has_puck);
}

TEST(BupimoTest, PixyCentresThePuckForTheLastCentimetres) {
  const BehaviourParams bp = BupimoParams();
  Forager f(bp, 1);
  Percept p;
  p.blobs["source"] = {At(0.0, 0.3)};
  p.blobs["puck"] = {At(0.0, 0.2)};  // the Pi camera says ahead ...
  Sensors s;
  PixyBlock b;
  b.signature = bp.pixy_puck_signature;
  b.x = 40;  // ... but the Pixy sees it on the left of its frame
  b.width = b.height = 30;
  PixyBlock other = b;
  other.signature = 5;  // another signature, to the right: ignored
  other.x = 300;
  s.pixy_blocks = {other, b};
  Command c = f.Step(0, p, s);
  EXPECT_EQ(BehaviourEvent(c)->kind, Event::kPickUp);
  EXPECT_EQ(f.last_decision().motion, Motion::kTurnLeft);
  EXPECT_DOUBLE_EQ(c.right_mps, bp.turn_speed);
  s.pixy_blocks[1].x = 290;
  f.Step(kTick, p, s);
  EXPECT_EQ(f.last_decision().motion, Motion::kTurnRight);
  s.pixy_blocks[1].x = 165;
  f.Step(2 * kTick, p, s);
  EXPECT_EQ(f.last_decision().motion, Motion::kForwards);
  // The puck has left the Pi camera's view (blind spot): the Pixy alone keeps the pick-up on.
  p.blobs.erase("puck");
  f.Step(3 * kTick, p, s);
  EXPECT_EQ(f.last_decision().behaviour, Behaviour::kPickUp);
  EXPECT_EQ(f.last_decision().motion, Motion::kForwards);
}

}  // namespace
}  // namespace forager
