// Beacon operators: who presses the beacon keys in a run.
//
//  - "none": nobody; the beacons stand still.
//  - "timeline:FILE": replays a recorded key timeline (CSV `time_s,key,action`, one row per key
//    event, action `press` or `release`; a press latches that beacon's command, as in the
//    thesis' keyPublisher; a release changes nothing).
//  - "scripted": a stand-in for the thesis' human operator playing the strategy of thesis
//    Figure 5.5 (see ScriptedOperatorParams and the README's "scripted operator" section).
//  - "scripted:FILE": the same with parameters from a JSON object whose keys are the field
//    names of ScriptedOperatorParams (models/operator/scripted.json holds the defaults); a
//    missing key keeps its default, an unknown key or a bad value is refused by name.
#ifndef FORAGER_OPERATOR_H_
#define FORAGER_OPERATOR_H_

#include <memory>
#include <string>
#include <vector>

#include "forager/world.h"

namespace forager {

// One row of a timeline file.
struct KeyEvent {
  double time_s = 0;
  char key = 0;
  bool press = true;
};

// Parses timeline CSV text; `name` is used in messages ("ops.csv:7: ..."). Returns false on the
// first malformed line.
bool ParseTimeline(const std::string& text, const std::string& name, std::vector<KeyEvent>* out,
                   std::string* error);

// The timeline header line.
inline constexpr const char* kTimelineHeader = "time_s,key,action";

// Parameters of the scripted operator. Lengths in metres, times in seconds. The defaults play
// a practised operator (thesis 5.2.2, 5.3.1.2 and 6.5): one beacon driven at a time, lagging
// followers herded, every wait bounded. models/operator/patient.json is the other end: both
// beacons driven at once, waiting for every lagging follower and for every follower to hold
// a puck. models/operator/crowd.json is for subswarms too large to keep within reach: paced by
// half the crowd (lag_share), no one fetched, every beacon driven at once.
struct ScriptedOperatorParams {
  double lane_offset = 0.7;      // the two paths run this far either side of the nest-source line
  double source_stand_off = 0.6; // waits this far short of the source marker (its robots then
                                 // see it within the 1 m a flat marker is reliably seen from)
  double nest_stand_off = 0.35;  // the same at the nest marker: closer, since the holders
                                 // around a beacon hide the 1 cm nest marker from each other
  double arrive_radius = 0.15;   // a waypoint is reached within this distance
  double heading_tolerance = 0.35;  // rad; beyond it the beacon turns on the spot
  double sight = 1.5;            // a follower farther than this has lost its beacon
  double keep_within = 1.0;      // while leading, a follower farther than this lags behind
  double lag_share = 0;          // in [0, 1]: while leading, the subswarm lags once this
                                 // share of its kept followers (and at least one) is beyond
                                 // keep_within; 0: any one follower. Above 0 the one fetched
                                 // or waited for is the farthest. For crowds too large to
                                 // keep within reach.
  double herd_until = 0.8;       // herding a follower ends this close to it
  double wait_offset = 0.3;      // beacon 0 waits this far to the +v side of the line, 1 to -v;
                                 // 2 and 3 as 0 and 1 but this much farther from the marker,
                                 // 4 and 5 twice as far, ...
  bool herd_lagging = true;      // herd a lagging follower (true) or stand and wait for it
  double lag_wait_max = 20;      // waiting for laggers ends after this long in one leg
  double herd_max = 30;          // herding one follower ends after this long in one leg: it is left
                                 // behind until the beacon's next leg
  bool herd_empty_to_nest = false;  // on the way to the nest, also herd followers without a puck
  bool return_to_post = true;    // pushed or herded off its waiting place, a beacon drives back
  bool one_beacon_at_a_time = true; // the operator drives one beacon, the others stand still
                                    // (thesis 6.5); false: every beacon moves at once
  double focus_max = 1e9;        // with one_beacon_at_a_time: the beacon in hand is driven for
                                 // at most this long while another needs driving, then that one
  bool legs_first = false;       // with one_beacon_at_a_time: a beacon that needs to lead its
                                 // subswarm (a leg under way) takes the operator from one that
                                 // only fetches a follower or goes back to its post
  bool share_source = false;     // a beacon may lead its subswarm to the source while another
                                 // subswarm is there (false: it lingers at the nest meanwhile,
                                 // thesis 5.3.1.2)
  bool park_unfollowed = false;  // a beacon whose colour no robot ranks first is never driven:
                                 // it stands where the run starts it and takes no turn at the
                                 // source, still in play (robots that rank it lower and see no
                                 // beacon above it go to it); false: it leads its legs like the
                                 // others
  // When a beacon leaves the source: "reachable" once some follower holds a puck and no
  // follower without one is within source_reach of a puck still at the source; "all" once
  // every follower holds one. Either way also once some hold a puck and source_wait_some has
  // passed, or after source_wait_max.
  std::string leave_source = "reachable";
  double source_reach = 1.0;     // a follower this close to a supply puck can get it
  double source_wait_some = 60;  // leaves the source this long after arriving if some hold a puck
  double source_wait_max = 120;  // leaves the source after this long even if none holds a puck
  double nest_wait_max = 90;     // leaves the nest after this long even if some still hold one
  double end_game_stand_off = 0.15;  // the source empty and followers still holding pucks
                                     // after nest_wait_max at the nest: the beacon waits this
                                     // close to the nest marker instead (on its post's side)
};

// Makes the operator named by `spec` for `world`. Returns nullptr and sets *error on a bad
// spec or a bad timeline file; returns nullptr with *error empty for "none".
std::unique_ptr<BeaconOperator> MakeOperator(const std::string& spec, const World& world,
                                             std::string* error);

std::unique_ptr<BeaconOperator> MakeScriptedOperator(const ScriptedOperatorParams& params);

// Reads ScriptedOperatorParams from JSON text (see "scripted:FILE" above); `name` names the
// file in messages. Returns false with *error naming the key on a bad document.
bool ParseScriptedOperatorParams(const std::string& text, const std::string& name,
                                 ScriptedOperatorParams* out, std::string* error);
std::unique_ptr<BeaconOperator> MakeTimelineOperator(std::vector<KeyEvent> events);

}  // namespace forager

#endif  // FORAGER_OPERATOR_H_
