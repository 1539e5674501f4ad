// libforager_priority.so: the priority forager (vision + behaviours) behind the C ABI of
// controller_abi.h. Only the ABI's functions are exported (abi_priority.map); no exception
// crosses the C boundary.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "forager/controller_abi.h"
#include "forager/events.h"
#include "forager/forager.h"
#include "forager/params.h"
#include "forager/vision.h"

#define FORAGER_EXPORT extern "C" __attribute__((visibility("default")))

struct forager_controller {
  forager_controller(const forager::ControllerParams& p, uint64_t seed)
      : params(p), vision(p.vision), forager(p, seed) {}

  forager::ControllerParams params;
  forager::Vision vision;
  forager::Forager forager;
  forager::Percept percept;  // of the last step
  forager::Command command;  // of the last step
  bool stepped = false;
  std::string last_error;
  std::string description;
};

namespace {

void WriteMessage(const std::string& message, char* out, size_t size) {
  if (out == nullptr || size == 0) return;
  std::snprintf(out, size, "%s", message.c_str());
}

void StopCommand(forager_command* out) {
  std::memset(out, 0, sizeof(*out));
  out->gripper = FORAGER_GRIPPER_KEEP;
}

void ToAbi(const forager::Command& c, forager_command* out) {
  StopCommand(out);
  out->left_mps = c.left_mps;
  out->right_mps = c.right_mps;
  out->gripper = static_cast<int32_t>(c.gripper);
  const size_t n = std::min<size_t>(c.events.size(), FORAGER_MAX_EVENTS_PER_STEP);
  for (size_t i = 0; i < n; ++i) {
    forager_event& e = out->events[i];
    e.time_s = c.events[i].time_s;
    e.kind = static_cast<int32_t>(c.events[i].kind);
    std::snprintf(e.detail, sizeof(e.detail), "%s", c.events[i].detail.c_str());
  }
  out->num_events = static_cast<int32_t>(n);
}

forager::Sensors ToSensors(const forager_observation& obs) {
  forager::Sensors s;
  const int np = std::clamp<int32_t>(obs.num_proximity, 0, FORAGER_MAX_PROXIMITY);
  s.proximity.assign(obs.proximity, obs.proximity + np);
  const int nb = std::clamp<int32_t>(obs.num_pixy_blocks, 0, FORAGER_MAX_PIXY_BLOCKS);
  for (int i = 0; i < nb; ++i) {
    const forager_pixy_block& b = obs.pixy_blocks[i];
    s.pixy_blocks.push_back({b.signature, b.x, b.y, b.width, b.height});
  }
  return s;
}

const char* GripperName(forager::Gripper g) {
  switch (g) {
    case forager::Gripper::kOpen:
      return "open";
    case forager::Gripper::kClose:
      return "close";
    default:
      return "keep";
  }
}

std::string Describe(const forager_controller& c) {
  const forager::Decision& d = c.forager.last_decision();
  nlohmann::json events = nlohmann::json::array();
  for (const forager::EventRecord& e : c.command.events) {
    events.push_back(
        {{"time_s", e.time_s}, {"event", forager::EventName(e.kind)}, {"detail", e.detail}});
  }
  nlohmann::json j = {
      {"controller", "priority_forager"},
      {"profile", c.params.profile},
      {"approach", forager::ApproachName(c.params.behaviour.approach)},
      {"priorities", c.params.behaviour.priorities},
      {"time_s", d.time_s},
      {"behaviour", forager::BehaviourName(d.behaviour)},
      {"motion", forager::MotionName(d.motion)},
      {"has_puck", d.has_puck},
      {"sees_nest", d.sees_nest},
      {"at_nest", d.at_nest},
      {"sees_source", d.sees_source},
      {"at_source", d.at_source},
      {"sees_puck", d.sees_puck},
      {"beacon", d.beacon},
      {"at_beacon", d.at_beacon},
      {"target_bearing", d.target_bearing},
      {"wander_number", d.wander_number},
      {"wander_counter", d.wander_counter},
      {"command",
       {{"left_mps", c.command.left_mps},
        {"right_mps", c.command.right_mps},
        {"gripper", GripperName(c.command.gripper)}}},
      {"events", events},
      {"percept", c.stepped ? forager::PerceptToJson(c.percept) : nlohmann::json::object()},
  };
  return j.dump();
}

}  // namespace

FORAGER_EXPORT int32_t forager_controller_abi_version(void) {
  return FORAGER_CONTROLLER_ABI_VERSION;
}

FORAGER_EXPORT const char* forager_controller_name(void) { return "priority_forager"; }

FORAGER_EXPORT forager_controller* forager_controller_create(const char* params_json, uint64_t seed,
                                                             char* error, size_t error_size) {
  if (params_json == nullptr) {
    WriteMessage("params: NULL parameter text", error, error_size);
    return nullptr;
  }
  try {
    forager::ControllerParams params;
    std::string message;
    if (!forager::ParseControllerParams(params_json, &params, &message)) {
      WriteMessage(message, error, error_size);
      return nullptr;
    }
    return new forager_controller(params, seed);
  } catch (const std::exception& e) {
    WriteMessage(std::string("priority_forager: create failed: ") + e.what(), error, error_size);
  } catch (...) {
    WriteMessage("priority_forager: create failed", error, error_size);
  }
  return nullptr;
}

FORAGER_EXPORT int32_t forager_controller_step(forager_controller* c,
                                               const forager_observation* obs,
                                               forager_command* out) {
  StopCommand(out);
  try {
    if (!std::isfinite(obs->time_s)) {
      c->last_error = "observation: time_s is not a finite number";
      return 1;
    }
    std::string message;
    if (obs->percept != nullptr) {
      // The host sensed without pixels (geometric perception): its detections replace the
      // vision stage; the behaviours are the same.
      if (!c->vision.FromDetections(*obs->percept, obs->image.width, obs->image.height,
                                    &c->percept, &message)) {
        c->last_error = "observation: " + message;
        return 1;
      }
    } else if (!c->vision.Perceive(obs->image, &c->percept, &message)) {
      c->last_error = "observation: image refused: " + message;
      return 1;
    }
    c->command = c->forager.Step(obs->time_s, c->percept, ToSensors(*obs));
    c->stepped = true;
    c->last_error.clear();
    ToAbi(c->command, out);
    return 0;
  } catch (const std::exception& e) {
    c->last_error = std::string("step failed: ") + e.what();
  } catch (...) {
    c->last_error = "step failed";
  }
  StopCommand(out);
  return 1;
}

FORAGER_EXPORT void forager_controller_finish(forager_controller* c, double time_s,
                                              forager_command* out) {
  StopCommand(out);
  try {
    c->command = c->forager.Finish(time_s);
    ToAbi(c->command, out);
  } catch (...) {
    c->last_error = "finish failed";
  }
}

FORAGER_EXPORT const char* forager_controller_describe(forager_controller* c) {
  try {
    c->description = Describe(*c);
  } catch (...) {
    c->description = "{}";
  }
  return c->description.c_str();
}

FORAGER_EXPORT const char* forager_controller_last_error(forager_controller* c) {
  return c->last_error.c_str();
}

FORAGER_EXPORT void forager_controller_destroy(forager_controller* c) { delete c; }

FORAGER_EXPORT const char* forager_event_name(int32_t kind) {
  if (kind < FORAGER_EVENT_EXPERIMENT_START || kind > FORAGER_EVENT_EXPERIMENT_END) return "";
  return forager::EventName(static_cast<forager::Event>(kind));
}
