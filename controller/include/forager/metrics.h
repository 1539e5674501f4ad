// The thesis' five metrics (section 6.1) computed from an events.csv log (section 6.2).
//
// events.csv (docs/CONVENTIONS.md): header `time_s,robot,event,detail`, one row per behaviour
// change, `event` one of the names of forager/events.h. Per run:
//  - total time: the last experiment_end minus the first experiment_start;
//  - per robot, deposits: the number of its deposit rows;
//  - per robot, average time per deposit: (time of its last deposit - its experiment_start)
//    / deposits, i.e. the mean interval start -> 1st deposit -> 2nd -> ...; none without a
//    deposit;
//  - per robot, wandering time: the sum, over its wander_with_puck / wander_without_puck rows,
//    of the time to its next row;
//  - per robot, active time: the same over follow_beacon, approach_nest, approach_source,
//    pick_up and deposit rows.
// A robot's last behaviour lasts until its experiment_end, or the run's when it has none.
// All results in minutes. Swarm aggregates are means over the robots in the log.
#ifndef FORAGER_METRICS_H_
#define FORAGER_METRICS_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "forager/events.h"

namespace forager {

// One data row of events.csv.
struct EventRow {
  int line = 0;  // 1-based line number in the file (the header is line 1)
  double time_s = 0;
  std::string robot;
  Event event = Event::kExperimentStart;
  std::string detail;
};

struct RobotMetrics {
  std::string robot;
  // Deposits: the pucks the world saw come to rest in the nest that this robot brought there
  // (puck_deposited rows, credited to the robot that last held the puck), when the log has
  // them (a simulated run); otherwise (a real robot's log) the controller's counted deposits.
  int deposits = 0;
  int world_deposits = 0;  // puck_deposited rows of this robot
  // The controller's own deposit events (thesis 6.2 counts these): a deposit counts when a
  // pick_up of the robot comes after its previous counted deposit (or the start). A deposit
  // without one is a puck already lying in the nest pushed into the gripper and left again; it
  // is active time but delivers nothing, and is counted in repeat_deposits instead.
  int controller_deposits = 0;
  int repeat_deposits = 0;
  std::optional<double> avg_time_per_deposit_min;  // none when deposits == 0
  double wandering_time_min = 0;
  double active_time_min = 0;
};

struct SwarmMetrics {
  int robots = 0;
  // Whether `deposits` are the world's confirmed ones (the log holds puck_deposited rows).
  bool deposits_confirmed_by_world = false;
  int deposits_total = 0;
  int world_deposits_total = 0;
  int controller_deposits_total = 0;
  int repeat_deposits_total = 0;  // not in controller_deposits_total (see RobotMetrics)
  double deposits_mean = 0;  // per robot
  double deposits_sd = 0;    // sample standard deviation over robots (0 for one robot)
  // Mean over the robots with at least one deposit; none if no robot deposited.
  std::optional<double> avg_time_per_deposit_min;
  double wandering_time_min = 0;  // mean per robot
  double active_time_min = 0;     // mean per robot
};

struct RunMetrics {
  double start_s = 0;  // first experiment_start
  double end_s = 0;    // last experiment_end
  double total_time_min = 0;
  std::vector<RobotMetrics> robots;  // in natural order of names (simbot_2 before simbot_10)
  SwarmMetrics swarm;
};
using Metrics = RunMetrics;

// The latest time_s an events.csv row may have: 1e6 s (11.6 days), far beyond any run; a
// larger one is a corrupt file, not an experiment.
inline constexpr double kMaxEventTimeS = 1e6;

// Parses the text of an events.csv. `name` (e.g. the path) prefixes error messages:
// "<name>:<line>: <why>". Cells are RFC 4180 (forager/csv.h): a quoted cell may hold commas,
// quotes and line breaks, as the writers quote a controller's detail text. Refuses a wrong
// header, a row that is not UTF-8, a row without exactly four fields, a malformed quoted cell,
// a bad or non-finite, negative or absurd (> kMaxEventTimeS) time, an empty robot, an unknown
// event name. A final empty line is allowed; CRLF line ends are accepted. EventRow::line is
// the row's first line.
bool ParseEventsCsv(std::string_view text, const std::string& name, std::vector<EventRow>* out,
                    std::string* error);

// Computes the metrics of one run. Refuses (naming the line) a robot's row earlier than its
// previous row, a row after the robot's experiment_end, a row of a robot before its
// experiment_start (a robot that never started, e.g. a misspelt name), a second
// experiment_start or experiment_end of a robot, and a log without experiment_start or
// experiment_end rows.
// How the metrics read the log where the reading is a choice.
struct MetricsOptions {
  // A wander row with a detail (the colour of the beacon the robot reached and wanders round,
  // Algorithm 5.4) is wandering, as the thesis counts it (6.5: its HSI swarm wandered 5.3
  // min); false counts it as active following instead, to measure what the choice changes
  // (`forager report --beacon-wandering active`).
  bool beacon_wandering_is_wandering = true;
  // When positive, the metrics of the log's first horizon_s seconds (from its first
  // experiment_start): later rows are left out and every robot still running then ends there,
  // as if the experiment had stopped (`forager report --horizon`), so that swarms too slow to
  // finish compare by what they did in the same time. The total time of a run cut so is the
  // horizon; a log that ends before it is read whole.
  double horizon_s = 0;
};

bool ComputeMetrics(const std::vector<EventRow>& rows, const std::string& name, RunMetrics* out,
                    std::string* error, const MetricsOptions& options = {});

// Reads and parses the events.csv at `path`, then computes its metrics; errors name the path
// and line.
bool ParseEventsFile(const std::string& path, RunMetrics* out, std::string* error,
                     const MetricsOptions& options = {});

// The JSON form (documented in controller/README.md, "metrics.json"):
//   {"units": "minutes", "start_s", "end_s", "total_time_min",
//    "robots": [{"robot", "deposits", "repeat_deposits",
//                "avg_time_per_deposit_min" (number or null),
//                "wandering_time_min", "active_time_min"}, ...],
//    "swarm": {"robots", "deposits_total", "repeat_deposits_total", "deposits_mean",
//              "deposits_sd",
//              "avg_time_per_deposit_min" (number or null), "wandering_time_min",
//              "active_time_min"}}
nlohmann::json MetricsToJson(const RunMetrics& m);

// Writes MetricsToJson(m), indented, to `path` (through a temporary file renamed into place).
bool WriteMetricsJson(const RunMetrics& m, const std::string& path, std::string* error);

// A plain-text table of the metrics, for the CLI.
std::string FormatMetricsTable(const RunMetrics& m);

// Natural order of names: digit runs compare as numbers ("simbot_2" < "simbot_10",
// "run_2" < "run_10"); a strict weak order, usable with std::sort.
bool NaturalLess(const std::string& a, const std::string& b);

}  // namespace forager

#endif  // FORAGER_METRICS_H_
