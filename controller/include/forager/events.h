// The event vocabulary of thesis section 6.2: the one set of names that the controller emits,
// the run host writes into events.csv, and the metrics parser reads back.
//
// Each behaviour Event mirrors one forager_event_kind of controller_abi.h with the same numeric
// value, so converting between them is a static_cast. kPuckDeposited is the world's own: the
// simulation logs it when a puck comes to rest in the nest (forager/experiment_rules.h),
// crediting the robot that last held it; no controller emits it (its value lies outside
// forager_event_kind's), and it is no behaviour (it starts and ends no wandering or active
// time).
#ifndef FORAGER_EVENTS_H_
#define FORAGER_EVENTS_H_

#include <optional>
#include <string>
#include <string_view>

#include "forager/controller_abi.h"

namespace forager {

enum class Event : int {
  kExperimentStart = FORAGER_EVENT_EXPERIMENT_START,
  kWanderWithPuck = FORAGER_EVENT_WANDER_WITH_PUCK,
  kWanderWithoutPuck = FORAGER_EVENT_WANDER_WITHOUT_PUCK,
  kApproachNest = FORAGER_EVENT_APPROACH_NEST,
  kApproachSource = FORAGER_EVENT_APPROACH_SOURCE,
  kPickUp = FORAGER_EVENT_PICK_UP,
  kDeposit = FORAGER_EVENT_DEPOSIT,
  kFollowBeacon = FORAGER_EVENT_FOLLOW_BEACON,
  kExperimentEnd = FORAGER_EVENT_EXPERIMENT_END,
  kPuckDeposited = 100,
};

// Every event, in numeric order.
inline constexpr Event kAllEvents[] = {
    Event::kExperimentStart, Event::kWanderWithPuck, Event::kWanderWithoutPuck,
    Event::kApproachNest,    Event::kApproachSource, Event::kPickUp,
    Event::kDeposit,         Event::kFollowBeacon,   Event::kExperimentEnd,
    Event::kPuckDeposited,
};

// True for the events a robot's behaviour changes log (all but the world's kPuckDeposited).
bool IsBehaviour(Event event);

// The canonical string form ("experiment_start", "wander_with_puck", ...). Never NULL; "" for
// a value outside the enum.
const char* EventName(Event event);

// The inverse of EventName; nullopt for any other string (case-sensitive, no trimming).
std::optional<Event> ParseEventName(std::string_view name);

// Metric classes of thesis 6.2.
// Wandering: wander_with_puck, wander_without_puck.
bool IsWandering(Event event);
// Active: follow_beacon, approach_nest, approach_source, pick_up, deposit.
bool IsActive(Event event);

// One behaviour change as the controller reports it.
struct EventRecord {
  double time_s = 0;  // the tick's time, seconds since the experiment started
  Event kind = Event::kExperimentStart;
  std::string detail;  // e.g. the followed beacon's colour; may be empty
};

}  // namespace forager

#endif  // FORAGER_EVENTS_H_
