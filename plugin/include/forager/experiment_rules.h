// The experiment's rules as the world applies them (thesis 5.3.1; ours where the thesis is
// silent): the puck supply and its refills, what counts as a deposit, the return of lost
// pucks, the clearing of the nest, the beacons' speed, the gripper's zone, the proximity
// sensors' reach. Every value is a scene `<custom>` numeric key (docs/CONVENTIONS.md, "The
// world's rules") with the default given here; ReadRuleKey reads and checks one.
#ifndef FORAGER_EXPERIMENT_RULES_H_
#define FORAGER_EXPERIMENT_RULES_H_

#include <mujoco/mujoco.h>

#include <string>

namespace forager {

struct ExperimentRules {
  // The run ends when this many pucks have been deposited (`forager_pucks_to_forage`).
  int pucks_to_forage = 30;
  // Supply (thesis 5.3.1.1): the source holds `forager_pucks_total` pucks, of which at most
  // `forager_pucks_at_source` lie in play within `forager_source_radius` (m) of it; when one is
  // taken "another puck simply takes its place": the scene's first supply pucks mark the
  // places (slots), and a slot is refilled once nothing lies within `forager_refill_clearance`
  // (m) of it.
  int pucks_total = 30;
  int pucks_at_source = 3;
  double source_radius = 0.75;
  double refill_clearance = 0.12;
  // `forager_refill_ring` (inner outer, m): 0 0 refills the slots as above; otherwise a refill
  // lands at a random free spot (the run's seed) between these distances of the source marker,
  // on every side of it, wall side included: the alternative reading, kept to measure what the
  // choice changes (README, "What each decision changes").
  double refill_ring_inner = 0, refill_ring_outer = 0;
  // Deposit: a taken puck at rest (speed below `forager_rest_speed`, m/s) for
  // `forager_deposit_rest` (s) within `forager_nest_radius` (m) of the nest marker, in no
  // gripper. The world logs it (puck_deposited), crediting the robot that last held it.
  double nest_radius = 0.35;
  double rest_speed = 0.01;
  double deposit_rest = 0.5;
  // Return (ours): a taken puck idle outside the nest, or a supply puck idle within
  // `forager_stuck_at_wall` (m) of a wall, for `forager_return_after` (s), goes back to the
  // source's stock, as the experimenter would put it back.
  double return_after = 30;
  double stuck_at_wall = 0.06;
  // Nest clearing (ours): a deposited puck leaves the arena this many seconds after its deposit
  // counted (`forager_nest_clear_after`); 0: deposited pucks stay.
  double nest_clear_after = 0;
  // The BeaconBots' wheel speed for the operator's key commands, m/s (`forager_beacon_speed`;
  // the SimBot's cruising speed: the same body and motors).
  double beacon_speed = 0.15;
  // A puck is in a robot's gripper when its centre lies, in the robot's frame, ahead between
  // these distances and within this half width, m (`forager_gripper_zone`: x_from x_to
  // half_width; the SimBot's gripper cuboids run from 0.05 to 0.12 m, 2.2 cm apart each side).
  double gripper_from = 0.04, gripper_to = 0.14, gripper_half_width = 0.045;
  // The reach of a robot's proximity sensors, m (`forager_proximity_reach`): a rangefinder
  // distance d becomes the Zumo-like count 6 (1 - d / reach).
  double proximity_reach = 0.3;
};

// Reads the rule key `key` (values v[0..n)) into *rules. Returns false when `key` is not a rule
// key (*known false) or its values are bad (*known true, *why names the key and what it
// expects).
bool ReadRuleKey(const std::string& key, const mjtNum* v, int n, ExperimentRules* rules,
                 bool* known, std::string* why);

// Every rule key, for KnownSceneKeys and the docs' test.
const char* const* RuleKeys(int* count);

}  // namespace forager

#endif  // FORAGER_EXPERIMENT_RULES_H_
