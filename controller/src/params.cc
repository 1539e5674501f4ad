#include "forager/params.h"

#include <cmath>
#include <set>

#include "forager/controller_abi.h"
#include "forager/json_reader.h"

namespace forager {
namespace {

using nlohmann::json;

constexpr double kInf = INFINITY;

}  // namespace

const char* ApproachName(Approach approach) { return approach == Approach::kSi ? "si" : "hsi"; }

const char* HasPuckSourceName(HasPuckSource source) {
  return source == HasPuckSource::kGripperImage ? "gripper_image" : "proximity";
}

bool ParseBehaviourParams(const nlohmann::json& j, BehaviourParams* out, std::string* error) {
  if (!j.is_object()) {
    *error = "behaviour: expected an object, got " + j.dump();
    return false;
  }
  BehaviourParams p = *out;
  JsonReader s(j, "", "behaviour", error);

  int approach = static_cast<int>(p.approach);
  s.Choice("approach", {"si", "hsi"}, &approach);
  p.approach = static_cast<Approach>(approach);
  s.Strings("priorities", &p.priorities);

  s.String("puck_colour", &p.puck_colour);
  s.String("nest_colour", &p.nest_colour);
  s.String("source_colour", &p.source_colour);

  s.Number("forward_speed", &p.forward_speed, 0, 2, true);
  s.Number("backward_speed", &p.backward_speed, 0, 2, true);
  s.Number("turn_speed", &p.turn_speed, 0, 2, true);
  s.Number("hard_turn_speed", &p.hard_turn_speed, 0, 2, true);
  s.Number("hard_turn_ratio", &p.hard_turn_ratio, 0, 1);

  s.Number("ahead_bearing", &p.ahead_bearing, 0, M_PI, true);
  s.Int("wander_hold_ticks", &p.wander_hold_ticks, 1, 1000);

  s.Number("at_nest_distance", &p.at_nest_distance, 0, kInf, true);
  s.Number("at_source_distance", &p.at_source_distance, 0, kInf, true);
  s.Number("at_beacon_distance", &p.at_beacon_distance, 0, kInf, true);

  s.Number("pick_up_centre_bearing", &p.pick_up_centre_bearing, 0, M_PI, true);
  s.Number("pick_up_blind_drive_s", &p.pick_up_blind_drive_s, 0, 60);
  s.Number("pick_up_source_memory_s", &p.pick_up_source_memory_s, 0, 60);
  s.Number("pick_up_seat_s", &p.pick_up_seat_s, 0, 60);
  s.Number("deposit_backup_s", &p.deposit_backup_s, 0, 60);
  s.Number("deposit_leave_s", &p.deposit_leave_s, 0, 60);
  s.Number("boxed_with_puck_max_s", &p.boxed_with_puck_max_s, 0, 3600);
  s.Number("blocked_ahead_max_s", &p.blocked_ahead_max_s, 0, 3600);

  int source = static_cast<int>(p.has_puck_source);
  s.Choice("has_puck_source", {"gripper_image", "proximity"}, &source);
  p.has_puck_source = static_cast<HasPuckSource>(source);
  s.Ints("proximity_indices", &p.proximity_indices, 0, FORAGER_MAX_PROXIMITY - 1);
  s.Number("proximity_threshold", &p.proximity_threshold, -kInf, kInf);

  s.Bool("pixy_enabled", &p.pixy_enabled);
  s.Int("pixy_puck_signature", &p.pixy_puck_signature, 1, 7);
  s.Number("pixy_frame_width", &p.pixy_frame_width, 0, 10000, true);
  s.Number("pixy_centre_tolerance", &p.pixy_centre_tolerance, 0, 10000, true);
  if (!s.Finish()) return false;

  // Cross-key checks.
  if (p.has_puck_source == HasPuckSource::kProximity && p.proximity_indices.empty()) {
    return s.Fail("proximity_indices", "must not be empty when has_puck_source is \"proximity\"");
  }
  for (const std::string& c : p.priorities) {
    if (c == p.puck_colour || c == p.nest_colour || c == p.source_colour) {
      return s.Fail("priorities", "\"" + c + "\" is the puck, nest or source colour");
    }
  }
  *out = std::move(p);
  return true;
}

BehaviourParams DefaultBehaviourParams(ProfileKind kind) {
  BehaviourParams p;
  if (kind == ProfileKind::kBupimo) {
    // Bupimo: 188 cm arena, slow Pi vision; markers seen from about 50 cm (thesis 5.3.2).
    p.forward_speed = 0.10;
    p.backward_speed = 0.10;
    p.turn_speed = 0.08;
    p.hard_turn_speed = 0.08;
    p.ahead_bearing = 0.25;
    p.at_nest_distance = 0.55;
    p.at_source_distance = 0.60;
    p.at_beacon_distance = 0.55;
    p.pick_up_centre_bearing = 0.15;
    p.pick_up_blind_drive_s = 0;  // the Pixy covers the blind spot
    p.pick_up_seat_s = 0;         // the servo closes on the puck
    p.has_puck_source = HasPuckSource::kProximity;
    p.pixy_enabled = true;
  }
  return p;
}

bool ParseControllerParams(std::string_view json_text, ControllerParams* out, std::string* error) {
  json j;
  if (!ParseJsonText(json_text, "params", &j, error)) return false;
  if (!j.is_object()) {
    *error = "params: expected a JSON object at the top level, got " + j.dump();
    return false;
  }
  JsonReader s(j, "", "", error);
  int profile = 0;
  s.Choice("profile", {"simbot", "bupimo"}, &profile);
  const json* vision = s.Object("vision");
  if (!s.ok()) return false;
  const json* behaviour = s.Object("behaviour");
  if (!s.ok() || !s.Finish()) return false;

  const ProfileKind kind = profile == 0 ? ProfileKind::kSimbot : ProfileKind::kBupimo;
  ControllerParams p;
  p.profile = ProfileName(kind);
  p.vision = DefaultVisionParams(kind);
  p.behaviour = DefaultBehaviourParams(kind);
  if (vision != nullptr && !ParseVisionParams(*vision, &p.vision, error)) return false;
  if (p.vision.profile() != kind) {
    *error = std::string("vision.profile: \"") + ProfileName(p.vision.profile()) +
             "\" differs from the top-level profile \"" + p.profile + "\"";
    return false;
  }
  if (behaviour != nullptr && !ParseBehaviourParams(*behaviour, &p.behaviour, error)) {
    return false;
  }

  // Every colour the behaviour reacts to must be reported by the vision stage.
  auto check_colour = [&](const std::string& key, const std::string& name) {
    const ColourRange* c = p.vision.FindColour(name);
    if (c != nullptr && c->blobs) return true;
    *error =
        "behaviour." + key + ": colour \"" + name + "\" is not a blob colour of vision.colours";
    return false;
  };
  if (!check_colour("puck_colour", p.behaviour.puck_colour) ||
      !check_colour("nest_colour", p.behaviour.nest_colour) ||
      !check_colour("source_colour", p.behaviour.source_colour)) {
    return false;
  }
  for (size_t i = 0; i < p.behaviour.priorities.size(); ++i) {
    if (!check_colour("priorities[" + std::to_string(i) + "]", p.behaviour.priorities[i])) {
      return false;
    }
  }
  *out = std::move(p);
  return true;
}

}  // namespace forager
