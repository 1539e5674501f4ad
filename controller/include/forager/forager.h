// The priority forager: the behaviours of thesis 5.1.3 and 5.2 (Algorithms 5.1 to 5.4).
//
// Data in, data out: every tick the host hands in what vision saw (Percept) and what the other
// sensors read (Sensors); the forager returns wheel speeds, a gripper request and the
// behaviour changes of that tick. No clock, no I/O, no globals; every random choice comes from
// the seed given at construction, so the same seed and the same observations give the same
// commands. Step() never throws.
#ifndef FORAGER_FORAGER_H_
#define FORAGER_FORAGER_H_

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "forager/events.h"
#include "forager/params.h"
#include "forager/percept.h"

namespace forager {

// One colour block from the Pixy camera, in its own 320x200 frame (x grows to the robot's
// right: the Pixy looks forwards and is not mirrored).
struct PixyBlock {
  int signature = 0;  // 1..7
  int x = 0;          // centre, pixels
  int y = 0;
  int width = 0;
  int height = 0;
};

// Readings other than the image at one tick.
struct Sensors {
  std::vector<double> proximity;       // larger = closer (Zumo: 0 to 6); empty on a SimBot
  std::vector<PixyBlock> pixy_blocks;  // empty when the robot has no Pixy
};

enum class Gripper { kKeep = 0, kOpen = 1, kClose = 2 };  // values of forager_gripper

// The motion primitives of thesis 5.1.3.1.
enum class Motion {
  kStop,
  kForwards,       // both wheels at forward_speed
  kBackwards,      // both wheels at -backward_speed
  kTurnLeft,       // left wheel stopped, right at turn_speed
  kTurnRight,      // right wheel stopped, left at turn_speed
  kHardTurnLeft,   // right at hard_turn_speed, left at -hard_turn_ratio * it
  kHardTurnRight,  // left at hard_turn_speed, right at -hard_turn_ratio * it
};

// The behaviours a tick can be in; each maps to one event of the vocabulary.
enum class Behaviour {
  kNone,            // before the first step
  kWander,          // wander_with_puck / wander_without_puck
  kApproachNest,    // approach_nest
  kApproachSource,  // approach_source
  kPickUp,          // pick_up
  kDeposit,         // deposit (backing up, then leaving)
  kFollowBeacon,    // follow_beacon, detail = colour (going to it or wandering around it)
  kFinished,        // after Finish()
};

const char* MotionName(Motion motion);
const char* BehaviourName(Behaviour behaviour);

struct Command {
  double left_mps = 0;
  double right_mps = 0;
  Gripper gripper = Gripper::kKeep;
  std::vector<EventRecord> events;  // behaviour changes of this tick, in order
};

// What the last step saw and decided, for describe() and tests.
struct Decision {
  double time_s = 0;
  Behaviour behaviour = Behaviour::kNone;
  Motion motion = Motion::kStop;
  bool has_puck = false;
  bool sees_nest = false, at_nest = false;
  bool sees_source = false, at_source = false;
  bool sees_puck = false;
  std::string beacon;  // the followed beacon colour; "" if none
  bool at_beacon = false;
  double target_bearing = 0;  // bearing steered to this tick (rad), 0 if none
  int wander_number = -1;     // Algorithm 5.2's randomNumber: 0 left, 1 right, 2 forwards
  int wander_counter = 0;     // ticks left of the current draw
};

class Forager {
 public:
  Forager(const BehaviourParams& params, uint64_t seed);
  Forager(const ControllerParams& params, uint64_t seed) : Forager(params.behaviour, seed) {}

  // One control tick at `time_s` (seconds since the experiment started, non-decreasing).
  // The first call also emits experiment_start.
  Command Step(double time_s, const Percept& percept, const Sensors& sensors);

  // Ends the experiment: stops the wheels and emits experiment_end (once).
  Command Finish(double time_s);

  const Decision& last_decision() const { return decision_; }
  const BehaviourParams& params() const { return p_; }

 private:
  // A marker or beacon as the behaviours see it.
  struct Sighting {
    bool seen = false;
    double bearing = 0;
    double distance = 0;
  };

  // Algorithm 5.1.
  Motion AvoidCollision() const;
  Motion MoveTo(double bearing, double ahead_tolerance) const;
  // Algorithm 5.2.
  Motion Wander();
  // Verbs of Algorithms 5.3 / 5.4, one per behaviour.
  Motion Deposit(double time_s);
  Motion GoTo(const Sighting& target);
  Motion PickUp(double time_s, const Sighting& puck, bool pixy_sees_puck, int pixy_x);
  Motion FollowBeacon(const Sighting& beacon);

  bool HasPuck(const Percept& percept, const Sensors& sensors) const;
  Sighting Marker(const Percept& percept, const std::string& colour) const;
  Sighting NearestBlob(const Percept& percept, const std::string& colour) const;
  // Records this tick's behaviour; emits its event when the label (event, detail) changed, or
  // always when `always` is set.
  void SetBehaviour(double time_s, Behaviour behaviour, Event event, const std::string& detail,
                    bool always, Command* out);
  void SetWheels(Motion motion, Command* out) const;

  BehaviourParams p_;
  std::mt19937_64 rng_;

  bool started_ = false;
  bool finished_ = false;
  // The label of the last emitted event, to emit only on a change.
  bool have_label_ = false;
  Event label_event_ = Event::kExperimentStart;
  std::string label_detail_;

  // Per-tick obstacle flags and has-puck (copied from the observation).
  bool can_forwards_ = true, can_left_ = true, can_right_ = true;
  bool has_puck_ = false;

  // Algorithm 5.2 state.
  int wander_number_ = 0;
  int wander_counter_ = 0;

  // Deposit state: a deposit runs to its end once started.
  bool depositing_ = false;
  double deposit_start_s_ = 0;

  // Boxed in with a puck (boxed_with_puck_max_s): since when, and the back-out's end.
  double boxed_since_s_ = -1;
  double blocked_ahead_since_s_ = -1;  // blocked_ahead_max_s: since when, without a puck
  double back_out_until_s_ = -1e9;

  // Pick-up: when a centred puck was last seen, for the blind drive.
  bool pick_up_centred_ = false;
  double pick_up_last_seen_s_ = -1;
  double at_source_last_s_ = -1e9;  // last tick at which the robot was at a source
  bool had_puck_ = false;           // has_puck_ of the previous tick
  double seat_until_s_ = -1e9;      // a pick-up seats its puck until then

  Decision decision_;
};

}  // namespace forager

#endif  // FORAGER_FORAGER_H_
