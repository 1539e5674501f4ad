#include "forager/forager.h"

#include <algorithm>
#include <cmath>

namespace forager {
namespace {

// Slack for comparing accumulated tick times against durations.
constexpr double kTimeEpsilon = 1e-9;

}  // namespace

const char* MotionName(Motion motion) {
  switch (motion) {
    case Motion::kStop:
      return "stop";
    case Motion::kForwards:
      return "forwards";
    case Motion::kBackwards:
      return "backwards";
    case Motion::kTurnLeft:
      return "turn_left";
    case Motion::kTurnRight:
      return "turn_right";
    case Motion::kHardTurnLeft:
      return "hard_turn_left";
    case Motion::kHardTurnRight:
      return "hard_turn_right";
  }
  return "";
}

const char* BehaviourName(Behaviour behaviour) {
  switch (behaviour) {
    case Behaviour::kNone:
      return "none";
    case Behaviour::kWander:
      return "wander";
    case Behaviour::kApproachNest:
      return "approach_nest";
    case Behaviour::kApproachSource:
      return "approach_source";
    case Behaviour::kPickUp:
      return "pick_up";
    case Behaviour::kDeposit:
      return "deposit";
    case Behaviour::kFollowBeacon:
      return "follow_beacon";
    case Behaviour::kFinished:
      return "finished";
  }
  return "";
}

Forager::Forager(const BehaviourParams& params, uint64_t seed) : p_(params), rng_(seed) {}

// ---- Algorithm 5.1 ----

Motion Forager::AvoidCollision() const {
  if (can_right_) return Motion::kHardTurnRight;
  if (can_left_) return Motion::kHardTurnLeft;
  if (can_forwards_) return Motion::kForwards;
  if (has_puck_) return Motion::kStop;
  return Motion::kBackwards;
}

Motion Forager::MoveTo(double bearing, double ahead_tolerance) const {
  // Ahead.
  if (std::fabs(bearing) <= ahead_tolerance) {
    return can_forwards_ ? Motion::kForwards : AvoidCollision();
  }
  // To the right (negative bearing) or to the left.
  if (bearing < 0) return can_right_ ? Motion::kTurnRight : AvoidCollision();
  return can_left_ ? Motion::kTurnLeft : AvoidCollision();
}

// ---- Algorithm 5.2 ----

Motion Forager::Wander() {
  // Draw a direction and keep it for wander_hold_ticks ticks. The pseudocode's draw tick issues
  // no command of its own; here the draw and the first tick of its hold coincide.
  if (wander_counter_ <= 0) {
    wander_number_ = static_cast<int>(rng_() % 3);
    wander_counter_ = p_.wander_hold_ticks;
  }
  --wander_counter_;
  switch (wander_number_) {
    case 0:
      return can_left_ ? Motion::kTurnLeft : AvoidCollision();
    case 1:
      return can_right_ ? Motion::kTurnRight : AvoidCollision();
    default:
      return can_forwards_ ? Motion::kForwards : AvoidCollision();
  }
}

// ---- Verbs of Algorithms 5.3 and 5.4 ----

Motion Forager::Deposit(double time_s) {
  // Back up for deposit_backup_s, then steer away with AVOID COLLISION (thesis 5.1.3.3).
  if (time_s - deposit_start_s_ < p_.deposit_backup_s - kTimeEpsilon) return Motion::kBackwards;
  return AvoidCollision();
}

Motion Forager::GoTo(const Sighting& target) {
  decision_.target_bearing = target.bearing;
  return MoveTo(target.bearing, p_.ahead_bearing);
}

Motion Forager::PickUp(double time_s, const Sighting& puck, bool pixy_sees_puck, int pixy_x) {
  // Centre the nearest puck, then drive forwards until the puck is held. The Pixy, where
  // there is one and it sees the puck, takes over for the last centimetres.
  double bearing = puck.bearing;
  double tolerance = p_.pick_up_centre_bearing;
  if (pixy_sees_puck) {
    bearing = p_.pixy_frame_width / 2 - pixy_x;  // pixels, positive = puck to the left
    tolerance = p_.pixy_centre_tolerance;
  }
  decision_.target_bearing = pixy_sees_puck ? 0 : bearing;
  pick_up_centred_ = std::fabs(bearing) <= tolerance;
  pick_up_last_seen_s_ = time_s;
  return MoveTo(bearing, tolerance);
}

Motion Forager::FollowBeacon(const Sighting& beacon) {
  // Go to the beacon; once at it, wander around it.
  decision_.at_beacon = beacon.distance < p_.at_beacon_distance;
  if (decision_.at_beacon) return Wander();
  return GoTo(beacon);
}

// ---- Perception helpers ----

bool Forager::HasPuck(const Percept& percept, const Sensors& sensors) const {
  if (p_.has_puck_source == HasPuckSource::kGripperImage) return percept.gripper_filled;
  for (int i : p_.proximity_indices) {
    if (i >= static_cast<int>(sensors.proximity.size())) return false;
    if (!(sensors.proximity[i] >= p_.proximity_threshold)) return false;
  }
  return !p_.proximity_indices.empty();
}

Forager::Sighting Forager::Marker(const Percept& percept, const std::string& colour) const {
  // A marker is its colour's largest blob (vision has already merged pattern markers' tags).
  Sighting s;
  auto it = percept.blobs.find(colour);
  if (it != percept.blobs.end() && !it->second.empty()) {
    const Blob* best = &it->second.front();
    for (const Blob& b : it->second) {
      if (b.area > best->area) best = &b;
    }
    s = {true, best->bearing, best->distance};
  }
  return s;
}

Forager::Sighting Forager::NearestBlob(const Percept& percept, const std::string& colour) const {
  Sighting s;
  auto it = percept.blobs.find(colour);
  if (it == percept.blobs.end()) return s;
  for (const Blob& b : it->second) {
    if (!s.seen || b.distance < s.distance) s = {true, b.bearing, b.distance};
  }
  return s;
}

void Forager::SetBehaviour(double time_s, Behaviour behaviour, Event event,
                           const std::string& detail, bool always, Command* out) {
  decision_.behaviour = behaviour;
  if (have_label_ && event == label_event_ && detail == label_detail_ && !always) return;
  have_label_ = true;
  label_event_ = event;
  label_detail_ = detail;
  out->events.push_back({time_s, event, detail});
}

void Forager::SetWheels(Motion motion, Command* out) const {
  double l = 0, r = 0;
  switch (motion) {
    case Motion::kStop:
      break;
    case Motion::kForwards:
      l = r = p_.forward_speed;
      break;
    case Motion::kBackwards:
      l = r = -p_.backward_speed;
      break;
    case Motion::kTurnLeft:
      r = p_.turn_speed;
      break;
    case Motion::kTurnRight:
      l = p_.turn_speed;
      break;
    case Motion::kHardTurnLeft:
      r = p_.hard_turn_speed;
      l = -p_.hard_turn_ratio * p_.hard_turn_speed;
      break;
    case Motion::kHardTurnRight:
      l = p_.hard_turn_speed;
      r = -p_.hard_turn_ratio * p_.hard_turn_speed;
      break;
  }
  out->left_mps = l;
  out->right_mps = r;
}

// ---- The tick ----

Command Forager::Step(double time_s, const Percept& percept, const Sensors& sensors) {
  Command out;
  if (finished_) {
    out.gripper = Gripper::kKeep;
    return out;
  }
  if (!started_) {
    started_ = true;
    out.events.push_back({time_s, Event::kExperimentStart, ""});
  }
  const Behaviour previous = decision_.behaviour;
  decision_ = Decision();
  decision_.time_s = time_s;

  // Sense.
  can_forwards_ = percept.can_move_forwards;
  can_left_ = percept.can_turn_left;
  can_right_ = percept.can_turn_right;
  had_puck_ = has_puck_;
  has_puck_ = HasPuck(percept, sensors);
  if (has_puck_ && !had_puck_ && previous == Behaviour::kPickUp) {
    seat_until_s_ = time_s + p_.pick_up_seat_s;
  }
  // Boxed in with a puck, AVOID COLLISION stops it (line 12); with boxed_with_puck_max_s it
  // gives the puck up after that long and backs out.
  const bool boxed = has_puck_ && !can_forwards_ && !can_left_ && !can_right_;
  if (!boxed) {
    boxed_since_s_ = -1;
  } else if (boxed_since_s_ < 0) {
    boxed_since_s_ = time_s;
  }
  if (boxed && p_.boxed_with_puck_max_s > 0 &&
      time_s - boxed_since_s_ >= p_.boxed_with_puck_max_s - kTimeEpsilon) {
    back_out_until_s_ = time_s + p_.deposit_backup_s;
    boxed_since_s_ = -1;
  }
  // Blocked ahead without a puck (blocked_ahead_max_s): the same back-out, counted afresh
  // after each one and whenever the way ahead clears or a puck is held.
  const bool blocked_ahead = !has_puck_ && !can_forwards_;
  if (!blocked_ahead || time_s < back_out_until_s_ - kTimeEpsilon) {
    blocked_ahead_since_s_ = -1;
  } else if (blocked_ahead_since_s_ < 0) {
    blocked_ahead_since_s_ = time_s;
  }
  if (blocked_ahead && p_.blocked_ahead_max_s > 0 && blocked_ahead_since_s_ >= 0 &&
      time_s - blocked_ahead_since_s_ >= p_.blocked_ahead_max_s - kTimeEpsilon) {
    back_out_until_s_ = time_s + p_.deposit_backup_s;
    blocked_ahead_since_s_ = -1;
  }
  const bool backing_out = time_s < back_out_until_s_ - kTimeEpsilon;
  const Sighting nest = Marker(percept, p_.nest_colour);
  const Sighting source = Marker(percept, p_.source_colour);
  const Sighting puck = NearestBlob(percept, p_.puck_colour);
  bool pixy_puck = false;
  int pixy_x = 0, pixy_area = -1;
  if (p_.pixy_enabled) {
    for (const PixyBlock& b : sensors.pixy_blocks) {
      if (b.signature != p_.pixy_puck_signature || b.width * b.height <= pixy_area) continue;
      pixy_puck = true;
      pixy_x = b.x;
      pixy_area = b.width * b.height;
    }
  }
  const bool at_nest = nest.seen && nest.distance < p_.at_nest_distance;
  const bool at_source = source.seen && source.distance < p_.at_source_distance;
  if (at_source) at_source_last_s_ = time_s;
  // A pick-up under way keeps its licence while the puck hides the source for a moment.
  const bool source_licence =
      at_source || (previous == Behaviour::kPickUp &&
                    time_s - at_source_last_s_ <= p_.pick_up_source_memory_s + kTimeEpsilon);
  const bool sees_puck = puck.seen || pixy_puck;
  Sighting beacon;
  std::string beacon_colour;
  if (p_.approach == Approach::kHsi) {
    for (const std::string& colour : p_.priorities) {
      beacon = Marker(percept, colour);
      if (beacon.seen) {
        beacon_colour = colour;
        break;
      }
    }
  }

  // Decide: Algorithm 5.3, with the beacon branch of Algorithm 5.4 when HSI is on.
  Motion motion = Motion::kStop;
  const Event wander_event = has_puck_ ? Event::kWanderWithPuck : Event::kWanderWithoutPuck;
  if (depositing_ &&
      time_s - deposit_start_s_ >= p_.deposit_backup_s + p_.deposit_leave_s - kTimeEpsilon) {
    depositing_ = false;
  }
  if (backing_out) {
    // Giving up the puck it was boxed in with: backwards, the gripper open (a wander, as the
    // avoidance it replaces was).
    motion = Motion::kBackwards;
    SetBehaviour(time_s, Behaviour::kWander, wander_event, "", false, &out);
  } else if (depositing_) {
    // A deposit, once started, runs to its end.
    motion = Deposit(time_s);
    SetBehaviour(time_s, Behaviour::kDeposit, Event::kDeposit, "", false, &out);
  } else if (has_puck_ && previous == Behaviour::kPickUp && time_s < seat_until_s_ - kTimeEpsilon) {
    // The puck just entered the gripper: drive on to seat it before turning anywhere.
    motion = can_forwards_ ? Motion::kForwards : AvoidCollision();
    SetBehaviour(time_s, Behaviour::kPickUp, Event::kPickUp, "", false, &out);
  } else if (has_puck_ && at_nest) {
    // A new deposit is always logged, even right after another one: deposits are counted.
    depositing_ = true;
    deposit_start_s_ = time_s;
    motion = Deposit(time_s);
    SetBehaviour(time_s, Behaviour::kDeposit, Event::kDeposit, "", true, &out);
  } else if (has_puck_ && nest.seen) {
    motion = GoTo(nest);
    SetBehaviour(time_s, Behaviour::kApproachNest, Event::kApproachNest, "", false, &out);
  } else if (source_licence && !has_puck_ && sees_puck) {
    motion = PickUp(time_s, puck, pixy_puck, pixy_x);
    SetBehaviour(time_s, Behaviour::kPickUp, Event::kPickUp, "", false, &out);
  } else if (previous == Behaviour::kPickUp && !has_puck_ && pick_up_centred_ &&
             time_s - pick_up_last_seen_s_ <= p_.pick_up_blind_drive_s + kTimeEpsilon) {
    // The centred puck went below the camera: keep driving onto it for a moment.
    motion = can_forwards_ ? Motion::kForwards : AvoidCollision();
    SetBehaviour(time_s, Behaviour::kPickUp, Event::kPickUp, "", false, &out);
  } else if (source.seen && !has_puck_) {
    motion = GoTo(source);
    SetBehaviour(time_s, Behaviour::kApproachSource, Event::kApproachSource, "", false, &out);
  } else if (beacon.seen) {
    // Algorithm 5.4 lines 18-26 (only reached under HSI with a known beacon in view).
    motion = FollowBeacon(beacon);
    decision_.beacon = beacon_colour;
    if (decision_.at_beacon) {
      // Close enough, it wanders around its beacon (Algorithm 5.4), and that is wandering
      // (thesis 6.5: "the wander behaviour is triggered for agents close enough to the
      // beacon"): logged as such, with the beacon's colour.
      SetBehaviour(time_s, Behaviour::kWander, wander_event, beacon_colour, false, &out);
    } else {
      SetBehaviour(time_s, Behaviour::kFollowBeacon, Event::kFollowBeacon, beacon_colour, false,
                   &out);
    }
  } else {
    // Every remaining case of Algorithm 5.3 lines 18-25 is a wander.
    motion = Wander();
    SetBehaviour(time_s, Behaviour::kWander, wander_event, "", false, &out);
  }
  if (decision_.behaviour != Behaviour::kPickUp) pick_up_centred_ = false;

  // Act.
  SetWheels(motion, &out);
  if (decision_.behaviour == Behaviour::kDeposit || backing_out) {
    out.gripper = Gripper::kOpen;
  } else {
    out.gripper = has_puck_ ? Gripper::kClose : Gripper::kOpen;
  }

  decision_.motion = motion;
  decision_.has_puck = has_puck_;
  decision_.sees_nest = nest.seen;
  decision_.at_nest = at_nest;
  decision_.sees_source = source.seen;
  decision_.at_source = at_source;
  decision_.sees_puck = sees_puck;
  decision_.wander_number = wander_number_;
  decision_.wander_counter = wander_counter_;
  return out;
}

Command Forager::Finish(double time_s) {
  Command out;
  if (finished_) return out;
  if (!started_) {
    started_ = true;
    out.events.push_back({time_s, Event::kExperimentStart, ""});
  }
  finished_ = true;
  decision_ = Decision();
  decision_.time_s = time_s;
  decision_.behaviour = Behaviour::kFinished;
  out.events.push_back({time_s, Event::kExperimentEnd, ""});
  return out;
}

}  // namespace forager
