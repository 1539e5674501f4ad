// Parameters of the priority forager: one JSON object with a "profile", a "vision" section
// (parsed by the vision stage, forager/vision_params.h) and a "behaviour" section (parsed here).
// Every key, its default and its meaning: controller/README.md. Unknown keys are refused and
// every bad value is reported by its key path ("behaviour.forward_speed: ...").
#ifndef FORAGER_PARAMS_H_
#define FORAGER_PARAMS_H_

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "forager/controller_abi.h"
#include "forager/profile.h"
#include "forager/vision_params.h"

namespace forager {

// Which approach of thesis 5.2 the robot runs.
enum class Approach {
  kSi,   // Algorithm 5.3: swarm intelligence only
  kHsi,  // Algorithm 5.4: priority-based human-swarm interaction (beacons)
};

// How the robot knows that it holds a puck (thesis 5.1.3.3).
enum class HasPuckSource {
  kGripperImage,  // SimBot: the gripper region of its own image is filled with puck colour
  kProximity,     // Bupimo: the Zumo's proximity readings pass a threshold
};

// Behaviour parameters. Distances are the Percept's image-plane proxy (forager/percept.h),
// bearings radians (positive to the robot's left), speeds metres per second of wheel surface.
struct BehaviourParams {
  Approach approach = Approach::kHsi;
  // Beacon colour names, highest priority first; any number. Empty: HSI behaves as SI.
  std::vector<std::string> priorities;

  // Colour names, as in the vision section, of the things the forager reacts to. Pattern
  // markers (colour band + AprilTag) are combined into their colour's blobs by the vision stage.
  std::string puck_colour = "puck";
  std::string nest_colour = "nest";
  std::string source_colour = "source";

  // Wheel speeds (m/s). Turn: one wheel stopped, the other at turn_speed. Hard turn: one wheel
  // at hard_turn_speed, the other at -hard_turn_ratio * hard_turn_speed (thesis 5.1.3.1).
  double forward_speed = 0.15;
  double backward_speed = 0.15;
  double turn_speed = 0.08;
  double hard_turn_speed = 0.10;
  double hard_turn_ratio = 2.0 / 3.0;

  // MOVE TO: a destination within +-ahead_bearing (rad) of straight ahead is "ahead".
  double ahead_bearing = 0.15;
  // Algorithm 5.2: a drawn wander direction is kept for this many ticks.
  int wander_hold_ticks = 3;

  // "At" thresholds (distance proxy): at a marker when its distance is below the threshold.
  double at_nest_distance = 0.30;
  double at_source_distance = 0.44;
  double at_beacon_distance = 0.455;

  // Pick-up: the nearest puck counts as centred within +-pick_up_centre_bearing (rad).
  double pick_up_centre_bearing = 0.07;
  // Pick-up: after a centred puck drops out of sight (below the camera), keep driving forwards
  // for at most this long (s) while no puck is held yet. 0 disables.
  double pick_up_blind_drive_s = 0.5;
  // Pick-up: a pick-up under way goes on while the source marker has been "at" within this
  // long (s), although it is not seen now. The puck being approached lies between the robot
  // and the flat source marker and hides it; without this memory the robot drops the pick-up
  // every other tick (measured in thesis_hsi, where a beacon then pulls it away). 0: literal
  // Algorithm 5.3 (at the source on this very tick).
  double pick_up_source_memory_s = 2.0;
  // Pick-up: once the puck is first seen held, drive on forwards this long (s) to seat it
  // against the prop. The SimBot's gripper is passive: the image shows a puck as held while it
  // still sits 2-3 cm out in the gripper's mouth, where the next turn (towards a beacon, under
  // HSI) loses it. 0: none (the Bupimo's servo closes on the puck instead).
  double pick_up_seat_s = 0.3;

  // Deposit: back up for deposit_backup_s, then AVOID COLLISION for deposit_leave_s.
  double deposit_backup_s = 1.5;
  double deposit_leave_s = 1.0;

  // A robot holding a puck whose three obstacle regions are all blocked stops (Algorithm 5.1,
  // line 12), and in a corner nothing unblocks it. > 0: once it has stood so this long (s), it
  // backs up for deposit_backup_s, gripper open, as a robot without a puck does (line 14),
  // leaving the puck. 0 (the default): it stays stopped, as the pseudocode has it; the thesis'
  // prose (5.1.3: "If it cannot move forwards or turn left or right, then it moves
  // backwards") makes no exception for a puck.
  double boxed_with_puck_max_s = 0;
  // A robot without a puck whose forward region stays blocked while its turns are free keeps
  // turning (Algorithms 5.1 and 5.2), and when what blocks it holds its turns too (two
  // Bupimos nose to nose, each one's gripper arm in the other's mouth) nothing in the
  // pseudocode frees it. > 0: once its forward region has been blocked so long (s) without a
  // break, it backs up for deposit_backup_s, gripper open, as line 14 backs up a robot blocked
  // all round; 0 (the default): it turns on, as the pseudocode has it.
  double blocked_ahead_max_s = 0;

  // Has-puck detection.
  HasPuckSource has_puck_source = HasPuckSource::kGripperImage;
  // kProximity: holds a puck when every reading listed in proximity_indices is >=
  // proximity_threshold. Indices into Sensors::proximity, whose order on the Bupimo is the Zumo
  // link's (bridge/include/forager/zumo_protocol.h): 0 left, 1 front-left, 2 front-right,
  // 3 right. Zumo counts are integers 0..6, so 5.5 means "6": the puck sits in the gripper.
  std::vector<int> proximity_indices = {1, 2};
  double proximity_threshold = 5.5;

  // Bupimo's Pixy camera (front, tilted down) for the last centimetres of a puck approach.
  bool pixy_enabled = false;
  int pixy_puck_signature = 1;
  double pixy_frame_width = FORAGER_PIXY_FRAME_WIDTH;  // pixels; the centre column is half of it
  double pixy_centre_tolerance = 20;                   // pixels either side of the centre column
};

// The built-in behaviour defaults of a profile: the struct's initialisers are the simbot's;
// bupimo differs in speeds, thresholds, has-puck source (proximity) and the Pixy (on).
BehaviourParams DefaultBehaviourParams(ProfileKind kind);

struct ControllerParams {
  std::string profile = "simbot";  // "simbot" or "bupimo"
  VisionParams vision;
  BehaviourParams behaviour;
};

// Parses the "behaviour" section. Returns false and sets *error ("behaviour.<key>: <why>") on
// an unknown key or a bad value; *out is then unspecified.
bool ParseBehaviourParams(const nlohmann::json& j, BehaviourParams* out, std::string* error);

// Parses a whole parameter text: a JSON object with the optional keys "profile" (default
// "simbot"; selects the built-in defaults of both sections), "vision" (ParseVisionParams) and
// "behaviour" (ParseBehaviourParams), each applied over the profile's defaults. Also checks that
// every colour the behaviour names is a blob colour of the vision section. Returns false and
// sets *error, naming the key path, on failure.
bool ParseControllerParams(std::string_view json_text, ControllerParams* out, std::string* error);

// The name of an approach ("si", "hsi") and of a has-puck source ("gripper_image",
// "proximity"), as they appear in the JSON.
const char* ApproachName(Approach approach);
const char* HasPuckSourceName(HasPuckSource source);

}  // namespace forager

#endif  // FORAGER_PARAMS_H_
