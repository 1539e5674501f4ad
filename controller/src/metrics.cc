#include "forager/metrics.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "forager/atomic_file.h"
#include "forager/csv.h"
#include "forager/text_file.h"
#include "forager/utf8.h"

namespace forager {
namespace {

constexpr char kHeader[] = "time_s,robot,event,detail";

std::string At(const std::string& name, int line) { return name + ":" + std::to_string(line); }

double Minutes(double s) { return s / 60.0; }

}  // namespace

bool ParseEventsCsv(std::string_view text, const std::string& name, std::vector<EventRow>* out,
                    std::string* error) {
  out->clear();
  bool saw_header = false;
  // Records, not lines: a quoted cell (RFC 4180, as the writers quote a detail holding a comma,
  // a quote or a line break) may span lines.
  CsvReader reader(text);
  std::vector<std::string> f;
  std::string why;
  for (;;) {
    const CsvReader::Status status = reader.Next(&f, &why);
    if (status == CsvReader::Status::kEnd) break;
    if (status == CsvReader::Status::kError) {
      *error = At(name, reader.line()) + ": " + why;
      return false;
    }
    const int line_no = reader.line();
    const std::string_view line = reader.raw();
    if (!saw_header) {
      if (line != kHeader) {
        *error = At(name, line_no) + ": expected the header \"" + kHeader + "\", got \"" +
                 std::string(line) + "\"";
        return false;
      }
      saw_header = true;
      continue;
    }
    if (line.empty()) {
      if (reader.at_end()) break;  // a final empty line
      *error = At(name, line_no) + ": empty line";
      return false;
    }
    // Text, as its JSON forms need it (found by fuzzing: a robot name that is not UTF-8 made
    // the metrics' JSON throw).
    if (!IsUtf8(line)) {
      *error = At(name, line_no) + ": not UTF-8 text";
      return false;
    }
    if (f.size() != 4) {
      *error = At(name, line_no) + ": expected 4 fields (time_s,robot,event,detail), got " +
               std::to_string(f.size()) + " in \"" + std::string(line) + "\"";
      return false;
    }
    EventRow row;
    row.line = line_no;
    std::string time(f[0]);
    char* end = nullptr;
    errno = 0;
    row.time_s = std::strtod(time.c_str(), &end);
    if (time.empty() || end != time.c_str() + time.size() || errno == ERANGE ||
        !std::isfinite(row.time_s)) {
      *error = At(name, line_no) + ": time_s \"" + time + "\" is not a finite number";
      return false;
    }
    if (row.time_s < 0) {
      *error = At(name, line_no) + ": time_s " + time + " is negative";
      return false;
    }
    if (row.time_s > kMaxEventTimeS) {
      *error = At(name, line_no) + ": time_s " + time + " is beyond " +
               std::to_string(static_cast<long>(kMaxEventTimeS)) +
               " s (11.6 days): no run is that long";
      return false;
    }
    row.robot = std::string(f[1]);
    if (row.robot.empty()) {
      *error = At(name, line_no) + ": empty robot name";
      return false;
    }
    std::optional<Event> e = ParseEventName(f[2]);
    if (!e) {
      *error = At(name, line_no) + ": unknown event \"" + std::string(f[2]) + "\"";
      return false;
    }
    row.event = *e;
    row.detail = std::string(f[3]);
    out->push_back(std::move(row));
  }
  if (!saw_header) {
    *error = name + ":1: empty file, expected the header \"" + kHeader + "\"";
    return false;
  }
  return true;
}

bool ComputeMetrics(const std::vector<EventRow>& rows, const std::string& name, RunMetrics* out,
                    std::string* error, const MetricsOptions& options) {
  if (options.horizon_s > 0) {
    double start_s = kMaxEventTimeS;
    for (const EventRow& r : rows) {
      if (r.event == Event::kExperimentStart) start_s = std::min(start_s, r.time_s);
    }
    const double cut_s = start_s + options.horizon_s;
    std::vector<EventRow> cut;
    cut.reserve(rows.size());
    for (const EventRow& r : rows) {
      if (r.time_s <= cut_s) {
        cut.push_back(r);
      } else if (r.event == Event::kExperimentEnd) {
        cut.push_back(r);
        cut.back().time_s = cut_s;
      }
    }
    MetricsOptions whole = options;
    whole.horizon_s = 0;
    return ComputeMetrics(cut, name, out, error, whole);
  }
  // Group the rows by robot, in file order, checking each robot's sequence.
  struct RobotLog {
    std::vector<const EventRow*> rows;
    const EventRow* start = nullptr;
    const EventRow* end = nullptr;
  };
  std::map<std::string, RobotLog> logs;
  bool have_start = false, have_end = false;
  double start_s = 0, end_s = 0;
  for (const EventRow& r : rows) {
    RobotLog& log = logs[r.robot];
    if (log.start == nullptr && r.event != Event::kExperimentStart) {
      // A robot that never started: most likely a misspelt name, which must not count as a
      // robot of its own.
      *error = At(name, r.line) + ": row of " + r.robot +
               ", which has no experiment_start before it (a robot that never started)";
      return false;
    }
    if (!log.rows.empty() && r.time_s < log.rows.back()->time_s) {
      *error = At(name, r.line) + ": time " + std::to_string(r.time_s) + " of " + r.robot +
               " is earlier than its previous row (line " + std::to_string(log.rows.back()->line) +
               ")";
      return false;
    }
    if (log.end != nullptr) {
      *error = At(name, r.line) + ": " + r.robot + " has a row after its experiment_end (line " +
               std::to_string(log.end->line) + ")";
      return false;
    }
    if (r.event == Event::kExperimentStart) {
      if (log.start != nullptr) {
        *error = At(name, r.line) + ": second experiment_start of " + r.robot + " (first on line " +
                 std::to_string(log.start->line) + ")";
        return false;
      }
      log.start = &r;
      start_s = have_start ? std::min(start_s, r.time_s) : r.time_s;
      have_start = true;
    }
    if (r.event == Event::kExperimentEnd) {
      log.end = &r;
      end_s = have_end ? std::max(end_s, r.time_s) : r.time_s;
      have_end = true;
    }
    log.rows.push_back(&r);
  }
  if (!have_start) {
    *error = name + ": no experiment_start row";
    return false;
  }
  if (!have_end) {
    *error = name + ": no experiment_end row";
    return false;
  }
  if (end_s < start_s) {
    *error = name + ": the last experiment_end (" + std::to_string(end_s) +
             " s) is before the first experiment_start (" + std::to_string(start_s) + " s)";
    return false;
  }

  RunMetrics m;
  m.start_s = start_s;
  m.end_s = end_s;
  m.total_time_min = Minutes(end_s - start_s);
  bool world_confirms = false;
  for (const EventRow& r : rows)
    world_confirms = world_confirms || r.event == Event::kPuckDeposited;
  for (const auto& [robot, log] : logs) {
    RobotMetrics rm;
    rm.robot = robot;
    // The robot's behaviour rows (the world's puck_deposited rows are no behaviour change).
    std::vector<const EventRow*> behaviour;
    for (const EventRow* r : log.rows) {
      if (IsBehaviour(r->event)) behaviour.push_back(r);
    }
    double wander_s = 0, active_s = 0, last_controller_deposit_s = 0, last_world_deposit_s = 0;
    bool picked = false;  // a pick_up since the last counted deposit
    for (size_t i = 0; i < behaviour.size(); ++i) {
      const EventRow& r = *behaviour[i];
      // The behaviour lasts until the robot's next one, the last one until the run's end.
      const double until = i + 1 < behaviour.size() ? behaviour[i + 1]->time_s : end_s;
      const double dt = std::max(0.0, until - r.time_s);
      const bool by_beacon = IsWandering(r.event) && !r.detail.empty();
      const bool following = by_beacon && !options.beacon_wandering_is_wandering;
      if (IsWandering(r.event) && !following) wander_s += dt;
      if (IsActive(r.event) || following) active_s += dt;
      if (r.event == Event::kPickUp) picked = true;
      if (r.event == Event::kDeposit && picked) {
        ++rm.controller_deposits;
        last_controller_deposit_s = r.time_s;
        picked = false;
      } else if (r.event == Event::kDeposit) {
        ++rm.repeat_deposits;
      }
    }
    for (const EventRow* r : log.rows) {
      if (r->event != Event::kPuckDeposited) continue;
      ++rm.world_deposits;
      last_world_deposit_s = r->time_s;
    }
    rm.deposits = world_confirms ? rm.world_deposits : rm.controller_deposits;
    const double last_deposit_s = world_confirms ? last_world_deposit_s : last_controller_deposit_s;
    const double robot_start_s = log.start != nullptr ? log.start->time_s : start_s;
    if (rm.deposits > 0) {
      rm.avg_time_per_deposit_min = Minutes(last_deposit_s - robot_start_s) / rm.deposits;
    }
    rm.wandering_time_min = Minutes(wander_s);
    rm.active_time_min = Minutes(active_s);
    m.robots.push_back(std::move(rm));
  }
  std::sort(m.robots.begin(), m.robots.end(), [](const RobotMetrics& a, const RobotMetrics& b) {
    return NaturalLess(a.robot, b.robot);
  });

  // Swarm aggregates: means over robots.
  SwarmMetrics& s = m.swarm;
  s.robots = static_cast<int>(m.robots.size());
  double per_deposit_sum = 0;
  int with_deposits = 0;
  s.deposits_confirmed_by_world = world_confirms;
  for (const RobotMetrics& r : m.robots) {
    s.deposits_total += r.deposits;
    s.world_deposits_total += r.world_deposits;
    s.controller_deposits_total += r.controller_deposits;
    s.repeat_deposits_total += r.repeat_deposits;
    s.wandering_time_min += r.wandering_time_min;
    s.active_time_min += r.active_time_min;
    if (r.avg_time_per_deposit_min) {
      per_deposit_sum += *r.avg_time_per_deposit_min;
      ++with_deposits;
    }
  }
  if (s.robots > 0) {
    s.deposits_mean = static_cast<double>(s.deposits_total) / s.robots;
    s.wandering_time_min /= s.robots;
    s.active_time_min /= s.robots;
  }
  if (s.robots > 1) {
    double ss = 0;
    for (const RobotMetrics& r : m.robots) ss += std::pow(r.deposits - s.deposits_mean, 2);
    s.deposits_sd = std::sqrt(ss / (s.robots - 1));
  }
  if (with_deposits > 0) s.avg_time_per_deposit_min = per_deposit_sum / with_deposits;
  *out = std::move(m);
  return true;
}

bool ParseEventsFile(const std::string& path, RunMetrics* out, std::string* error,
                     const MetricsOptions& options) {
  std::string text;
  if (!ReadTextFile(path, &text, error, "events file")) return false;
  std::vector<EventRow> rows;
  return ParseEventsCsv(text, path, &rows, error) &&
         ComputeMetrics(rows, path, out, error, options);
}

nlohmann::json MetricsToJson(const RunMetrics& m) {
  using nlohmann::json;
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json robots = json::array();
  for (const RobotMetrics& r : m.robots) {
    robots.push_back({{"robot", r.robot},
                      {"deposits", r.deposits},
                      {"world_deposits", r.world_deposits},
                      {"controller_deposits", r.controller_deposits},
                      {"repeat_deposits", r.repeat_deposits},
                      {"avg_time_per_deposit_min", opt(r.avg_time_per_deposit_min)},
                      {"wandering_time_min", r.wandering_time_min},
                      {"active_time_min", r.active_time_min}});
  }
  const SwarmMetrics& s = m.swarm;
  json swarm = {{"robots", s.robots},
                {"deposits_confirmed_by_world", s.deposits_confirmed_by_world},
                {"deposits_total", s.deposits_total},
                {"world_deposits_total", s.world_deposits_total},
                {"controller_deposits_total", s.controller_deposits_total},
                {"repeat_deposits_total", s.repeat_deposits_total},
                {"deposits_mean", s.deposits_mean},
                {"deposits_sd", s.deposits_sd},
                {"avg_time_per_deposit_min", opt(s.avg_time_per_deposit_min)},
                {"wandering_time_min", s.wandering_time_min},
                {"active_time_min", s.active_time_min}};
  return {{"units", "minutes"}, {"start_s", m.start_s},
          {"end_s", m.end_s},   {"total_time_min", m.total_time_min},
          {"robots", robots},   {"swarm", swarm}};
}

bool WriteMetricsJson(const RunMetrics& m, const std::string& path, std::string* error) {
  return WriteFileAtomic(path, MetricsToJson(m).dump(2) + "\n", error);
}

std::string FormatMetricsTable(const RunMetrics& m) {
  auto num = [](double v, int width) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%*.3f", width, v);
    return std::string(buf);
  };
  auto opt = [&](const std::optional<double>& v, int width) {
    return v ? num(*v, width) : std::string(width - 1, ' ') + "-";
  };
  size_t w = 12;
  for (const RobotMetrics& r : m.robots) w = std::max(w, r.robot.size() + 2);
  auto pad = [&](const std::string& s) { return s + std::string(w - s.size(), ' '); };
  std::string out;
  out += "total time: " + num(m.total_time_min, 0) + " min (" + num(m.start_s, 0) + " s to " +
         num(m.end_s, 0) + " s)\n";
  out += pad("robot") + "  deposits  avg/deposit  wandering     active   (minutes)\n";
  for (const RobotMetrics& r : m.robots) {
    out += pad(r.robot) + std::string(10 - std::to_string(r.deposits).size(), ' ') +
           std::to_string(r.deposits) + opt(r.avg_time_per_deposit_min, 13) +
           num(r.wandering_time_min, 11) + num(r.active_time_min, 11) + "\n";
  }
  const SwarmMetrics& s = m.swarm;
  out += pad("swarm mean") + num(s.deposits_mean, 10) + opt(s.avg_time_per_deposit_min, 13) +
         num(s.wandering_time_min, 11) + num(s.active_time_min, 11) + "\n";
  out += "deposits: " + std::to_string(s.deposits_total) + " in all, sd over robots " +
         num(s.deposits_sd, 0) +
         (s.deposits_confirmed_by_world ? " (pucks the world saw reach the nest)" : "") + "\n";
  if (s.deposits_confirmed_by_world && s.controller_deposits_total != s.world_deposits_total) {
    out += "the controllers' own counted deposits: " + std::to_string(s.controller_deposits_total) +
           "\n";
  }
  if (s.repeat_deposits_total > 0) {
    out += "repeat deposits (no pick-up since the last deposit; not counted): " +
           std::to_string(s.repeat_deposits_total) + "\n";
  }
  return out;
}

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      std::string da = a.substr(i, i2 - i), db = b.substr(j, j2 - j);
      da.erase(0, std::min(da.find_first_not_of('0'), da.size()));
      db.erase(0, std::min(db.find_first_not_of('0'), db.size()));
      if (da.size() != db.size()) return da.size() < db.size();
      if (da != db) return da < db;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
  return a < b;  // equal as numbers ("run_01", "run_1"): a strict order all the same
}

}  // namespace forager
