#include "forager/events.h"

namespace forager {

const char* EventName(Event event) {
  switch (event) {
    case Event::kExperimentStart:
      return "experiment_start";
    case Event::kWanderWithPuck:
      return "wander_with_puck";
    case Event::kWanderWithoutPuck:
      return "wander_without_puck";
    case Event::kApproachNest:
      return "approach_nest";
    case Event::kApproachSource:
      return "approach_source";
    case Event::kPickUp:
      return "pick_up";
    case Event::kDeposit:
      return "deposit";
    case Event::kFollowBeacon:
      return "follow_beacon";
    case Event::kExperimentEnd:
      return "experiment_end";
    case Event::kPuckDeposited:
      return "puck_deposited";
  }
  return "";
}

bool IsBehaviour(Event event) { return event != Event::kPuckDeposited; }

std::optional<Event> ParseEventName(std::string_view name) {
  for (Event e : kAllEvents) {
    if (name == EventName(e)) return e;
  }
  return std::nullopt;
}

bool IsWandering(Event event) {
  return event == Event::kWanderWithPuck || event == Event::kWanderWithoutPuck;
}

bool IsActive(Event event) {
  switch (event) {
    case Event::kFollowBeacon:
    case Event::kApproachNest:
    case Event::kApproachSource:
    case Event::kPickUp:
    case Event::kDeposit:
      return true;
    default:
      return false;
  }
}

}  // namespace forager
