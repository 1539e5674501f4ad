// forager report DIR... [--out REPORT_DIR]: the thesis' Tables 6.1-6.5 (or 6.6-6.10) and box
// plots from any set of run directories.
//
// Every DIR is scanned recursively for run.json files (batch directories, shard directories,
// single run directories alike; hidden folders such as a run's .partial/ staging are skipped).
// Each run is grouped by its run.json "approach" (si or hsi). A run.json that cannot be read
// (not JSON, a field of the wrong type) is corrupt: named on stderr with its path, listed, and
// left out; the other runs are reported.
//
// Never mixed silently: the complete runs of one approach must agree in every setting that
// defines the experiment and in their provenance (run.json "settings" less file paths, the
// operator, the build's commit and dirty flag, MuJoCo version, GL renderer, the SHA-256 of
// every file the run read). Otherwise the report is refused (exit 2) naming the first
// difference and two runs that show it, unless --pool asks to average them together (the
// report then lists the differences). The header gives each approach's provenance.
// A run counts in the statistics only when its run.json says "complete" and its metrics.json
// is readable; its five values are the swarm means of metrics.json (written by `forager run`
// from events.csv through forager/metrics.h). Incomplete, failed and unfinished ("running":
// killed, or still going) runs are counted and listed, never averaged; with --horizon MIN,
// every complete or incomplete run that went on MIN minutes is averaged over its first MIN,
// its values computed again from its events.csv (forager/metrics.h, MetricsOptions::horizon_s).
// Two run directories with the same scene file name, approach, seed and configuration (a run
// merged twice, e.g. from an overlapping copy) are reported and counted once: a complete one
// is kept over a non-complete one, then the first path in sorted order.
//
// Outputs in REPORT_DIR (default: DIR/report for the first DIR):
//   report.md     the tables against the thesis, the box plots, the lists of runs left out;
//   summary.csv   one row per metric: n, mean and sample sd per approach, our HSI/SI ratio of
//                 the means, the thesis' means and sds and its ratio (no paths, no times: the
//                 same runs give the same file however they were split or merged);
//   boxstats.csv  one row per (approach, metric): the box-plot numbers;
//   runs.csv      one row per run found, with its status and whether it was averaged;
//   plots/<metric>.{gp,png,svg}  gnuplot script (data inline) and its output.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "command.h"
#include "files.h"
#include "forager/metrics.h"
#include "options.h"
#include "report_stats.h"
#include "thesis_results.h"

namespace forager::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kApproaches[] = {"hsi", "si"};  // the thesis' table order
constexpr double kGnuplotTimeoutS = 60;

struct ReportArgs {
  std::vector<std::string> dirs;
  std::string out;
  std::string reference = "auto";
  bool pool = false;
  std::string beacon_wandering = "wandering";  // or "active" (MetricsOptions)
  std::string group_by;  // comma-separated facets (RunRecord::facets); empty: one report
  double horizon_min = 0;  // > 0: metrics over each run's first horizon_min (MetricsOptions)
};

struct RunRecord {
  std::string dir;
  std::string scene;
  std::string scene_name;  // file name of the scene
  std::string approach;
  std::optional<uint64_t> seed;
  std::string status;  // complete, incomplete, failed, running
  std::string error;
  std::string profile;
  double sim_time_s = 0;
  // From run.json: wall time, pucks the world put back at the source (all, dropped in the
  // arena, stuck at a wall; the dropped ones held by a gripper before or only pushed), physics
  // and whole-tick ms (sum of ms_per_tick).
  std::optional<double> wall_time_s, returned, returned_dropped, returned_wall, returned_held,
      returned_pushed, physics_ms, tick_ms;
  std::array<std::optional<double>, kMetricCount> values;
  std::vector<double> robot_deposits;
  std::string note;  // why it was not averaged
  bool used = false;
  // With --horizon: the run went on to the horizon (finished or not), and its values are
  // those of its first horizon minutes.
  bool at_horizon = false;
  // What defines the run's experiment and where it came from, flattened ("settings.pucks_total"
  // -> "30"): runs of one approach are averaged only when these agree (or with --pool).
  std::map<std::string, std::string> config;
  std::string config_key;  // config, joined: equal keys, equal configurations
  // What --group-by can split on besides config: "robots" and "beacons" (how many the run's
  // settings list), "perception" (rendered when run.json predates the key), "beacon_contacts"
  // (all when it predates that key), "scene" (file name), "operator" (run.json's operator with
  // a file named by its stem: "scripted:crowd" for scripted:models/operator/crowd.json),
  // "priorities" (the robots' priority lists, PrioritiesLabel), "sighting" (SightingLabel).
  std::map<std::string, std::string> facets;
  // An SI run whose beacons were out of play (run.json settings.beacons_in_play false): no
  // operator acted in it and no robot followed a beacon, so under --group-by operator or
  // priorities it is the SI control of every group that its other keys match.
  bool operator_free = false;
};

// The robots' priority lists (settings.robots[].priorities) in robot order, each as
// "green>cyan", in words that do not depend on the swarm's size, so that a line plot joins the
// sizes: a sequence that repeats a shorter one as "(green>cyan, cyan>green) repeated", else its
// runs of equal lists with their shares of the swarm ("green>cyan 1/2, cyan>green 1/2"; one
// list for all: "green>cyan all"); "none" where no robot has a list, nullopt without robots.
std::optional<std::string> PrioritiesLabel(const json& robots) {
  if (!robots.is_array() || robots.empty()) return std::nullopt;
  std::vector<std::string> lists;
  bool any = false;
  for (const auto& r : robots) {
    std::string l;
    if (r.is_object() && r.contains("priorities") && r["priorities"].is_array()) {
      for (const auto& c : r["priorities"]) {
        l += (l.empty() ? "" : ">") + (c.is_string() ? c.get<std::string>() : c.dump());
      }
    }
    any = any || !l.empty();
    lists.push_back(l.empty() ? "-" : l);
  }
  if (!any) return std::string("none");
  const size_t n = lists.size();
  size_t period = n;
  for (size_t p = 1; p < n && period == n; ++p) {
    if (n % p != 0) continue;
    bool repeats = true;
    for (size_t i = p; i < n && repeats; ++i) repeats = lists[i] == lists[i - p];
    if (repeats) period = p;
  }
  std::string label;
  if (period > 1 && period < n) {
    for (size_t i = 0; i < period; ++i) label += (i ? ", " : "(") + lists[i];
    return label + ") repeated";
  }
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && lists[j] == lists[i]) ++j;
    const size_t g = std::gcd(j - i, n);
    const std::string share =
        j - i == n ? "all" : std::to_string((j - i) / g) + "/" + std::to_string(n / g);
    label += (label.empty() ? "" : ", ") + lists[i] + " " + share;
    i = j;
  }
  return label;
}

// Flattens `j` into `out` as "a.b.c" -> JSON text of the leaf.
void Flatten(const json& j, const std::string& prefix, std::map<std::string, std::string>* out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      Flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    }
  } else {
    (*out)[prefix] = j.dump();
  }
}

// The configuration of a run (see RunRecord::config): file paths left out (the same files on
// another machine or checkout are the same experiment), their contents kept as SHA-256.
std::map<std::string, std::string> ConfigOf(const json& run) {
  json c = json::object();
  auto settings = run.find("settings");
  if (settings != run.end() && settings->is_object()) {
    c["settings"] = *settings;
    c["settings"].erase("params");  // a path; its content is in the provenance
  }
  std::string op = run.value("operator", "");
  c["operator"] = op.substr(0, op.find(':'));
  auto prov = run.find("provenance");
  if (prov == run.end() || !prov->is_object()) {
    c["provenance"] = "none (run.json without provenance)";
  } else {
    json p = json::object();
    for (const char* key : {"git_commit", "git_dirty", "mujoco_version", "gl_renderer"}) {
      p[key] = prov->contains(key) ? (*prov)[key] : json(nullptr);
    }
    auto files = prov->find("files");
    if (files != prov->end() && files->is_array()) {
      std::map<std::string, int> seen;
      for (const auto& f : *files) {
        if (!f.is_object()) continue;
        std::string role = f.value("role", "file");
        std::string name = role + (seen[role]++ ? "_" + std::to_string(seen[role]) : "");
        p["sha256"][name] = f.contains("sha256") ? f["sha256"] : json(nullptr);
      }
    }
    c["provenance"] = p;
  }
  std::map<std::string, std::string> out;
  Flatten(c, "", &out);
  return out;
}

std::string Short(const std::string& v) {
  // A sha256 in quotes is long; 12 digits name it.
  if (v.size() == 66 && v.front() == '"' && v.back() == '"') return v.substr(1, 12) + "...";
  return v;
}

// The first key where two configurations differ, with both values ("absent" when missing).
std::optional<std::tuple<std::string, std::string, std::string>> FirstDifference(
    const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b) {
  std::set<std::string> keys;
  for (const auto& [k, v] : a) keys.insert(k);
  for (const auto& [k, v] : b) keys.insert(k);
  for (const auto& k : keys) {
    auto x = a.find(k), y = b.find(k);
    std::string vx = x == a.end() ? "absent" : x->second, vy = y == b.end() ? "absent" : y->second;
    if (vx != vy) return std::make_tuple(k, Short(vx), Short(vy));
  }
  return std::nullopt;
}

std::string Num(double v, const char* fmt = "%.12g") {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

std::string Opt(const std::optional<double>& v, const char* fmt = "%.12g") {
  return v ? Num(*v, fmt) : "";
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string MdCell(std::string s) {
  for (auto& c : s) {
    if (c == '|' || c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

std::optional<json> ReadJson(const std::string& path, std::string* why) {
  std::string text;
  if (!ReadWholeFile(path, &text)) {
    *why = path + ": cannot read";
    return std::nullopt;
  }
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    *why = path + ": not a JSON object";
    return std::nullopt;
  }
  return j;
}

std::optional<double> NumberAt(const json& obj, const char* key) {
  auto it = obj.find(key);
  if (it == obj.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

RunRecord ReadRunFields(const fs::path& run_json, RunRecord r, const MetricsOptions& options);

std::optional<double> AsNumber(const std::string& s);

// Sighting ranges (pattern, metres) as a group label, "none" for none.
std::string SightingLabelOfPairs(const std::vector<std::pair<std::string, std::string>>& pairs) {
  std::string label;
  for (const auto& [name, range] : pairs) {
    // A range as a number where it is one, so that "1.50" and 1.5 read alike.
    const std::optional<double> v = AsNumber(range);
    label += (label.empty() ? "" : ", ") + name + (range.empty() ? "" : " ") +
             (v ? Num(*v, "%g") : range);
  }
  return label.empty() ? "none" : label;
}

std::string SightingLabelOfText(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::pair<std::string, std::string>> pairs;
  std::string name, range;
  while (in >> name) {
    if (!(in >> range)) range.clear();
    pairs.emplace_back(name, range);
  }
  return SightingLabelOfPairs(pairs);
}

// What one scene file says of forager_camera_sighting.
struct SightingKey {
  // kUnknown: the file changed since the run, is unreadable, or names the key in a form not
  // read here.
  enum Kind { kNotNamed, kUnknown, kValue } kind;
  std::string value;  // the key's text (kValue)
};

SightingKey SightingKeyOfMjcf(const std::string& text) {
  static const std::regex tag(
      R"re(<text\b[^>]*\bname\s*=\s*["']forager_camera_sighting["'][^>]*>)re");
  static const std::regex data(R"re(\bdata\s*=\s*(?:"([^"]*)"|'([^']*)'))re");
  std::smatch t, d;
  if (!std::regex_search(text, t, tag)) {
    const bool named = text.find("forager_camera_sighting") != std::string::npos;
    return {named ? SightingKey::kUnknown : SightingKey::kNotNamed, ""};
  }
  const std::string element = t.str();
  if (!std::regex_search(element, d, data)) return {SightingKey::kUnknown, ""};
  return {SightingKey::kValue, d[1].matched ? d[1].str() : d[2].str()};
}

// The robots' sighting ranges as a group label: "nest_marker 1.5, source_marker 1.5,
// beacon_*_marker 1.75" (geom name pattern and metres in the key's order, which matters: a geom
// takes the first pattern it matches), "none" for none. From run.json's settings.camera.sighting;
// for a run that predates it, from its --set of forager_camera_sighting, else from that key in
// the scene file or one it includes, each still the file the run read (its recorded SHA-256);
// nullopt when none of these tells.
std::optional<std::string> SightingLabel(const json& run) {
  const json* settings = run.contains("settings") ? &run["settings"] : nullptr;
  if (settings != nullptr && settings->is_object()) {
    const auto cam = settings->find("camera");
    if (cam != settings->end() && cam->is_object() && cam->contains("sighting") &&
        (*cam)["sighting"].is_array()) {
      std::vector<std::pair<std::string, std::string>> pairs;
      for (const auto& r : (*cam)["sighting"]) {
        if (!r.is_object()) return std::nullopt;
        const auto range = r.find("range_m");
        pairs.emplace_back(r.value("pattern", ""), range == r.end()     ? ""
                                                   : range->is_number() ? Num(range->get<double>())
                                                   : range->is_string() ? range->get<std::string>()
                                                                        : range->dump());
      }
      return SightingLabelOfPairs(pairs);
    }
    const auto set = settings->find("scene_set");
    if (set != settings->end() && set->is_object() && set->contains("forager_camera_sighting") &&
        (*set)["forager_camera_sighting"].is_string()) {
      return SightingLabelOfText((*set)["forager_camera_sighting"].get<std::string>());
    }
  }
  const json* prov = run.contains("provenance") ? &run["provenance"] : nullptr;
  if (prov == nullptr || !prov->is_object() || !prov->contains("files") ||
      !(*prov)["files"].is_array()) {
    return std::nullopt;
  }
  // Scene files are shared by many runs: each (path, SHA-256) is read once per report.
  static std::map<std::pair<std::string, std::string>, SightingKey> cache;
  bool any_scene = false;
  for (const auto& f : (*prov)["files"]) {
    if (!f.is_object()) continue;
    const std::string role = f.value("role", "");
    if (role != "scene" && role != "include") continue;
    any_scene = any_scene || role == "scene";
    const std::string path = f.value("path", "");
    const std::string sha = f.contains("sha256") && f["sha256"].is_string() ? f["sha256"] : "";
    const auto key = std::make_pair(path, sha);
    auto hit = cache.find(key);
    if (hit == cache.end()) {
      const nlohmann::ordered_json only = {
          {"files", nlohmann::ordered_json::array({nlohmann::ordered_json::parse(f.dump())})}};
      std::string text;
      const bool as_read =
          !sha.empty() && ChangedProvenanceFiles(only).empty() && ReadWholeFile(path, &text);
      hit = cache
                .emplace(key,
                         as_read ? SightingKeyOfMjcf(text) : SightingKey{SightingKey::kUnknown, ""})
                .first;
    }
    if (hit->second.kind == SightingKey::kNotNamed) continue;
    if (hit->second.kind == SightingKey::kUnknown) return std::nullopt;
    return SightingLabelOfText(hit->second.value);
  }
  return any_scene ? std::optional<std::string>("none") : std::nullopt;
}

// Reads one run; a run.json that is not JSON or has a field of the wrong type gives status
// "corrupt" with the reason, never an exception. With options other than the defaults the
// metrics are computed again from the run's events.csv.
RunRecord ReadRun(const fs::path& run_json, const MetricsOptions& options) {
  RunRecord r;
  r.dir = run_json.parent_path().lexically_normal().string();
  try {
    return ReadRunFields(run_json, r, options);
  } catch (const json::exception& e) {
    RunRecord bad;
    bad.dir = r.dir;
    bad.status = "corrupt";
    bad.error = run_json.string() + ": corrupt: " + e.what();
    return bad;
  }
}

RunRecord ReadRunFields(const fs::path& run_json, RunRecord r, const MetricsOptions& options) {
  std::string why;
  auto run = ReadJson(run_json.string(), &why);
  if (!run) {
    r.status = "corrupt";
    r.error = why;
    return r;
  }
  r.config = ConfigOf(*run);
  for (const auto& [k, v] : r.config) r.config_key += k + "=" + v + "\n";
  r.scene = run->value("scene", "");
  r.scene_name = fs::path(r.scene).filename().string();
  r.approach = run->value("approach", "");
  r.facets["scene"] = r.scene_name;
  r.facets["perception"] = run->value("perception", "rendered");
  if (std::string op = run->value("operator", ""); !op.empty()) {
    // The file's contents are in the configuration (its SHA-256); its name labels the group.
    if (const size_t colon = op.find(':'); colon != std::string::npos) {
      op = op.substr(0, colon + 1) + fs::path(op.substr(colon + 1)).stem().string();
    }
    r.facets["operator"] = op;
  }
  if (auto sighting = SightingLabel(*run)) r.facets["sighting"] = *sighting;
  if (const auto st = run->find("settings"); st != run->end() && st->is_object()) {
    for (const char* list : {"robots", "beacons"}) {
      auto it = st->find(list);
      if (it != st->end() && it->is_array()) r.facets[list] = std::to_string(it->size());
    }
    if (const auto robots = st->find("robots"); robots != st->end()) {
      if (auto label = PrioritiesLabel(*robots)) r.facets["priorities"] = *label;
    }
    // Beacons touched everything before runs recorded the setting.
    r.facets["beacon_contacts"] = st->value("beacon_contacts", "all");
    const auto in_play = st->find("beacons_in_play");
    r.operator_free = in_play != st->end() && in_play->is_boolean() && !in_play->get<bool>();
  }
  auto seed = run->find("seed");
  if (seed != run->end() && seed->is_number_unsigned()) r.seed = seed->get<uint64_t>();
  if (seed != run->end() && seed->is_number_integer() && seed->get<int64_t>() >= 0) {
    r.seed = static_cast<uint64_t>(seed->get<int64_t>());
  }
  r.status = run->value("status", "");
  if (run->contains("error") && (*run)["error"].is_string()) r.error = (*run)["error"];
  r.sim_time_s = NumberAt(*run, "sim_time_s").value_or(0);
  r.wall_time_s = NumberAt(*run, "wall_time_s");
  r.returned = NumberAt(*run, "returned_to_source");
  r.returned_dropped = NumberAt(*run, "returned_dropped_in_arena");
  r.returned_wall = NumberAt(*run, "returned_stuck_at_wall");
  r.returned_held = NumberAt(*run, "returned_dropped_held");
  r.returned_pushed = NumberAt(*run, "returned_dropped_pushed");
  auto split = run->find("ms_per_tick");
  if (split != run->end() && split->is_object()) {
    r.physics_ms = NumberAt(*split, "physics");
    double sum = 0;
    for (const auto& [part, ms] : split->items()) sum += ms.is_number() ? ms.get<double>() : 0;
    r.tick_ms = sum;
  }
  auto settings = run->find("settings");
  if (settings != run->end() && settings->is_object()) r.profile = settings->value("profile", "");
  if (r.status != "complete" && r.status != "incomplete" && r.status != "failed" &&
      r.status != "running") {
    r.error = "run.json status '" + r.status + "' is none of complete/incomplete/failed/running" +
              (r.error.empty() ? "" : "; " + r.error);
    r.status = "failed";
  }
  if (options.horizon_s > 0 && (r.status == "complete" || r.status == "incomplete")) {
    // Every run that reached the horizon, finished or not, over its first horizon seconds.
    if (r.status == "incomplete" && r.sim_time_s < options.horizon_s - 1e-6) return r;
    RunMetrics cut;
    if (!ParseEventsFile(r.dir + "/events.csv", &cut, &why, options)) {
      r.status = "failed";
      r.error = why;
      return r;
    }
    r.at_horizon = true;
    r.values[static_cast<int>(MetricId::kTotalTime)] = cut.total_time_min;
    r.values[static_cast<int>(MetricId::kDepositsPerRobot)] = cut.swarm.deposits_mean;
    r.values[static_cast<int>(MetricId::kAvgTimePerDeposit)] = cut.swarm.avg_time_per_deposit_min;
    r.values[static_cast<int>(MetricId::kWanderingTime)] = cut.swarm.wandering_time_min;
    r.values[static_cast<int>(MetricId::kActiveTime)] = cut.swarm.active_time_min;
    for (const RobotMetrics& rm : cut.robots) r.robot_deposits.push_back(rm.deposits);
    return r;
  }
  if (r.status != "complete") return r;

  auto metrics = ReadJson(r.dir + "/metrics.json", &why);
  if (!metrics || !metrics->contains("swarm") || !(*metrics)["swarm"].is_object()) {
    r.status = "failed";
    r.error = "run.json says complete but " +
              (metrics ? r.dir + "/metrics.json has no \"swarm\" object" : why);
    return r;
  }
  const json& swarm = (*metrics)["swarm"];
  r.values[static_cast<int>(MetricId::kTotalTime)] = NumberAt(*metrics, "total_time_min");
  r.values[static_cast<int>(MetricId::kDepositsPerRobot)] = NumberAt(swarm, "deposits_mean");
  r.values[static_cast<int>(MetricId::kAvgTimePerDeposit)] =
      NumberAt(swarm, "avg_time_per_deposit_min");
  r.values[static_cast<int>(MetricId::kWanderingTime)] = NumberAt(swarm, "wandering_time_min");
  r.values[static_cast<int>(MetricId::kActiveTime)] = NumberAt(swarm, "active_time_min");
  if (!r.values[0] || !r.values[1] || !r.values[3] || !r.values[4]) {
    r.status = "failed";
    r.error = r.dir + "/metrics.json lacks total_time_min or a swarm metric";
    return r;
  }
  if (!options.beacon_wandering_is_wandering) {
    RunMetrics again;
    if (!ParseEventsFile(r.dir + "/events.csv", &again, &why, options)) {
      r.status = "failed";
      r.error = why;
      return r;
    }
    r.values[static_cast<int>(MetricId::kWanderingTime)] = again.swarm.wandering_time_min;
    r.values[static_cast<int>(MetricId::kActiveTime)] = again.swarm.active_time_min;
  }
  auto robots = metrics->find("robots");
  if (robots != metrics->end() && robots->is_array()) {
    for (const auto& rb : *robots) {
      if (rb.is_object() && rb.contains("deposits") && rb["deposits"].is_number()) {
        r.robot_deposits.push_back(rb["deposits"].get<double>());
      }
    }
  }
  return r;
}

// One approach's numbers.
struct Group {
  std::vector<const RunRecord*> runs;  // all runs of this approach after de-duplication
  std::map<std::string, int> status_counts;
  std::set<std::string> scenes;
  std::array<BoxStats, kMetricCount> stats;
  BoxStats pooled_deposits;  // over every robot of every averaged run
};

struct Ratio {
  std::optional<double> ours;
  double thesis = 0;
};

// Three decimals, "–" for NaN; "mean ± sd (n=N)" of a report's cells, "–" without runs.
std::string F3(double v) { return std::isfinite(v) ? Num(v, "%.3f") : std::string("–"); }

std::string MeanSd(const BoxStats& b) {
  if (b.n == 0) return "–";
  return F3(b.mean) + " ± " + (b.n >= 2 ? F3(b.sd) : std::string("–")) + " (n=" +
         std::to_string(b.n) + ")";
}

std::optional<double> RatioOf(const BoxStats& hsi, const BoxStats& si) {
  if (hsi.n == 0 || si.n == 0 || si.mean == 0) return std::nullopt;
  return hsi.mean / si.mean;
}

// Runs gnuplot on `script` in `dir`; returns "" on success, else why not.
std::string RunGnuplot(const std::string& dir, const std::string& script) {
  const char* exe = std::getenv("FORAGER_GNUPLOT");
  std::string gnuplot = exe != nullptr && *exe != '\0' ? exe : "gnuplot";
  std::string log = dir + "/gnuplot.log";
  pid_t pid = fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(126);
    // Appended: a report runs gnuplot once per plot and starts the log afresh.
    FILE* f = std::freopen("gnuplot.log", "a", stdout);
    if (f == nullptr) _exit(126);
    dup2(fileno(stdout), 2);
    std::freopen("/dev/null", "r", stdin);
    execlp(gnuplot.c_str(), gnuplot.c_str(), script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(kGnuplotTimeoutS);
  int status = 0;
  while (true) {
    pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return gnuplot + " took over 60 s on " + script + "; killed";
    }
    usleep(20000);
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    return "cannot execute '" + gnuplot + "' (install gnuplot-nox: scripts/setup.sh)";
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return gnuplot + " failed on " + script + "; see " + log;
  }
  return "";
}

std::string ApproachLabel(const std::string& a) { return a == "hsi" ? "With HSI" : "Without HSI"; }

std::string GnuplotScript(const MetricInfo& m, const std::map<std::string, Group>& groups) {
  std::ostringstream box, outliers, xtics;
  int x = 0;
  for (const char* a : kApproaches) {
    ++x;
    auto it = groups.find(a);
    const BoxStats* b = it == groups.end() ? nullptr : &it->second.stats[static_cast<int>(m.id)];
    xtics << (x > 1 ? ", " : "") << "\"" << ApproachLabel(a) << " (n=" << (b ? b->n : 0) << ")\" "
          << x;
    if (b == nullptr || b->n == 0) continue;
    box << x << " " << Num(b->whisker_low) << " " << Num(b->q1) << " " << Num(b->median) << " "
        << Num(b->q3) << " " << Num(b->whisker_high) << "\n";
    for (double o : b->outliers) outliers << x << " " << Num(o) << "\n";
  }
  std::string unit = std::string(m.unit) == "min" ? "minutes" : "pucks per robot";
  std::ostringstream s;
  s << "# forager report: box plot of " << m.label << " (" << m.key << ").\n"
    << "# Box Q1..Q3 (type-7 quantiles), line at the median, whiskers to the most extreme\n"
    << "# values within 1.5 IQR of the box, points beyond them: outliers (see report.md).\n"
    << "# Rerun with: gnuplot " << m.key << ".gp\n"
    << "$box << EOD\n# x whisker_low q1 median q3 whisker_high\n"
    << box.str() << "EOD\n";
  bool have_outliers = !outliers.str().empty();
  if (have_outliers) s << "$outliers << EOD\n" << outliers.str() << "EOD\n";
  s << "set title \"" << m.label << "\"\n"
    << "set ylabel \"" << unit << "\"\n"
    << "set xrange [0.4:2.6]\n"
    << "set xtics (" << xtics.str() << ")\n"
    << "set offsets 0, 0, graph 0.05, graph 0.05\n"
    << "set grid ytics\n"
    << "set key off\n"
    << "set boxwidth 0.45\n"
    << "set style fill solid 0.3 border -1\n"
    << "set bars 2\n";
  std::string plot =
      "plot $box using 1:3:2:6:5 with candlesticks whiskerbars 0.5 lc rgb \"#4477aa\" lw 1.5, \\\n"
      "     $box using 1:4:4:4:4 with candlesticks lc rgb \"black\" lw 2.5";
  if (have_outliers) {
    plot += ", \\\n     $outliers using 1:2 with points pt 6 ps 1.3 lc rgb \"#cc3311\"";
  }
  s << "set terminal pngcairo size 800,600 noenhanced font \",12\"\n"
    << "set output \"" << m.key << ".png\"\n"
    << plot << "\n"
    << "set terminal svg size 800,600 dynamic noenhanced font \"Arial,12\"\n"
    << "set output \"" << m.key << ".svg\"\n"
    << "replot\n"
    << "unset output\n";
  return s.str();
}

// The distinct provenances of an approach's averaged runs (`averaged`) or of its other runs,
// each with how many runs have it.
std::map<std::vector<std::string>, int> DistinctProvenance(const Group& g, bool averaged) {
  std::map<std::vector<std::string>, int> distinct;
  for (const RunRecord* r : g.runs) {
    if (r->used != averaged) continue;
    auto get = [&](const char* key) {
      auto v = r->config.find(key);
      if (v == r->config.end()) return std::string("–");
      std::string t = v->second;
      if (t.size() >= 2 && t.front() == '"') t = t.substr(1, t.size() - 2);
      return t;
    };
    std::string commit = get("provenance.git_commit");
    if (commit.size() > 12) commit = commit.substr(0, 12);
    std::string dirty = get("provenance.git_dirty");
    auto sha = [&](const char* role) {
      std::string v = get((std::string("provenance.sha256.") + role).c_str());
      return v.size() > 12 ? v.substr(0, 12) : v;
    };
    if (r->config.count("provenance")) {  // a run.json without provenance
      distinct[{"none recorded", "–", "–", "–", "–", "–"}]++;
      continue;
    }
    distinct[{commit + (dirty == "true"    ? " (dirty)"
                        : dirty == "false" ? ""
                                           : " (?)"),
              get("provenance.mujoco_version"), get("provenance.gl_renderer"), sha("scene"),
              sha("controller"), sha("params")}]++;
  }
  return distinct;
}

// One Markdown row per distinct provenance and approach, with its count of runs: of the
// averaged runs (one row per approach unless --pool mixed several), or, with `unaveraged`, of
// the runs found but not averaged whose provenance none of that approach's averaged runs has
// (e.g. an unfinished run of another build), so that every build a folder holds is named.
std::vector<std::string> ProvenanceRows(const std::map<std::string, Group>& groups,
                                        bool unaveraged = false) {
  std::vector<std::string> rows;
  for (const char* ap : kApproaches) {
    auto it = groups.find(ap);
    if (it == groups.end()) continue;
    const auto averaged = DistinctProvenance(it->second, true);
    for (const auto& [cols, n] : unaveraged ? DistinctProvenance(it->second, false) : averaged) {
      if (unaveraged && averaged.count(cols)) continue;
      std::string row = std::string("| ") + ap;
      for (const auto& c : cols) row += " | " + MdCell(c);
      rows.push_back(row + " | " + std::to_string(n) + " |");
    }
  }
  return rows;
}

MetricsOptions MetricsOptionsOf(const ReportArgs& a) {
  MetricsOptions o;
  o.beacon_wandering_is_wandering = a.beacon_wandering == "wandering";
  o.horizon_s = a.horizon_min * 60;
  return o;
}

// Every run.json under the DIRs, read, in a stable order: approach, scene, then directory with
// run_2 before run_10.
std::vector<RunRecord> CollectRuns(const ReportArgs& a) {
  // Find every run.json.
  std::vector<fs::path> found;
  std::set<std::string> seen_paths;
  for (const auto& d : a.dirs) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) throw BadInput(d + ": no such directory");
    std::vector<fs::path> here;
    fs::path own = fs::path(d) / "run.json";
    if (fs::is_regular_file(own, ec)) here.push_back(own);
    for (auto it =
             fs::recursive_directory_iterator(d, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      // Hidden folders (a run's .partial/ staging while it runs or after a kill) hold no result.
      const std::string name = it->path().filename().string();
      if (!name.empty() && name[0] == '.' && it->is_directory(ec)) {
        it.disable_recursion_pending();
        continue;
      }
      if (it->path().filename() == "run.json" && it->is_regular_file(ec) && it.depth() > 0) {
        here.push_back(it->path());
      }
    }
    if (ec) throw BadInput(d + ": cannot scan: " + ec.message());
    if (here.empty()) throw BadInput(d + ": no run.json found under it (no runs to report)");
    for (const auto& p : here) {
      // The same directory given twice (or nested in another DIR): once.
      std::string canon = fs::weakly_canonical(p, ec).string();
      if (seen_paths.insert(ec ? p.string() : canon).second) found.push_back(p);
    }
  }
  std::vector<RunRecord> all;
  const MetricsOptions metrics_options = MetricsOptionsOf(a);
  for (const auto& p : found) all.push_back(ReadRun(p, metrics_options));
  std::sort(all.begin(), all.end(), [](const RunRecord& x, const RunRecord& y) {
    if (x.approach != y.approach) return x.approach < y.approach;
    if (x.scene_name != y.scene_name) return x.scene_name < y.scene_name;
    return NaturalLess(x.dir, y.dir);
  });
  return all;
}

// What one report found, for the table and line plots of --group-by.
struct ReportNumbers {
  std::map<std::string, std::array<BoxStats, kMetricCount>> stats;  // by approach
  std::map<std::string, int> found;                                 // runs by approach
};

// The report of `all` in `out` (report.md, summary.csv, boxstats.csv, runs.csv, plots/). `group`
// names the --group-by group these runs are ("" for a plain report); `console`: print the
// summary on stdout.
ReportNumbers WriteReport(const ReportArgs& a, std::vector<RunRecord> all, const std::string& out,
                          const std::string& group, bool console) {
  const MetricsOptions metrics_options = MetricsOptionsOf(a);

  // Duplicates: same scene file name, approach and seed.
  std::vector<std::pair<const RunRecord*, const RunRecord*>> duplicates;  // (dropped, kept)
  {
    std::map<std::tuple<std::string, std::string, uint64_t, std::string>, RunRecord*> by_key;
    for (auto& r : all) {
      if (!r.seed || r.scene_name.empty()) continue;
      auto key = std::make_tuple(r.scene_name, r.approach, *r.seed, r.config_key);
      auto [it, inserted] = by_key.emplace(key, &r);
      if (inserted) continue;
      RunRecord* kept = it->second;
      if (r.status == "complete" && kept->status != "complete") {
        kept->note = "duplicate of " + r.dir;
        it->second = &r;
      } else {
        r.note = "duplicate of " + kept->dir;
      }
    }
    for (auto& r : all) {
      if (r.note.rfind("duplicate of ", 0) == 0) {
        const RunRecord* kept =
            by_key[std::make_tuple(r.scene_name, r.approach, *r.seed, r.config_key)];
        duplicates.emplace_back(&r, kept);
      }
    }
  }

  // Corrupt run.json files: named, listed, left out.
  std::vector<const RunRecord*> corrupt;
  for (auto& r : all) {
    if (r.status != "corrupt") continue;
    r.note = "corrupt run.json (left out)";
    corrupt.push_back(&r);
    std::fprintf(stderr, "forager report: %s (left out)\n", r.error.c_str());
  }

  std::map<std::string, Group> groups;
  std::vector<const RunRecord*> unknown_approach;
  std::vector<std::string> profiles;
  for (auto& r : all) {
    if (!r.note.empty()) continue;  // duplicate or corrupt
    if (r.approach != "si" && r.approach != "hsi") {
      r.note = "approach '" + r.approach + "' is neither si nor hsi";
      unknown_approach.push_back(&r);
      continue;
    }
    Group& g = groups[r.approach];
    g.runs.push_back(&r);
    g.status_counts[r.status]++;
    if (!r.scene_name.empty()) g.scenes.insert(r.scene_name);
    if (r.status == "complete" || r.at_horizon) {
      r.used = true;
      profiles.push_back(r.profile);
    } else {
      r.note = r.status + (metrics_options.horizon_s > 0 && r.status == "incomplete"
                               ? " before the horizon (not averaged)"
                               : " (not averaged)");
    }
  }
  // One configuration per approach, or --pool.
  std::vector<std::string> pooled_differences, pooled_keys;
  for (auto& [name, g] : groups) {
    const RunRecord* first = nullptr;
    for (const RunRecord* r : g.runs) {
      if (!r->used) continue;
      if (first == nullptr) {
        first = r;
        continue;
      }
      auto diff = FirstDifference(first->config, r->config);
      if (!diff) continue;
      const auto& [key, a_value, b_value] = *diff;
      std::string line = "the " + name + " runs differ in " + key + ": " + a_value + " in " +
                         first->dir + ", " + b_value + " in " + r->dir;
      if (!a.pool) {
        throw BadInput((group.empty() ? "" : "in the group " + group + ", ") + line +
                       "; report them separately, or pass --pool to average them "
                       "together");
      }
      // One line per distinct difference, with its first example.
      const std::string what = key + a_value + b_value;
      if (std::find(pooled_keys.begin(), pooled_keys.end(), what) == pooled_keys.end()) {
        pooled_keys.push_back(what);
        pooled_differences.push_back(line);
      }
    }
  }

  for (auto& [name, g] : groups) {
    for (const MetricInfo& m : kMetrics) {
      std::vector<double> v;
      for (const RunRecord* r : g.runs) {
        if (r->used && r->values[static_cast<int>(m.id)]) {
          v.push_back(*r->values[static_cast<int>(m.id)]);
        }
      }
      g.stats[static_cast<int>(m.id)] = ComputeBoxStats(v);
    }
    std::vector<double> robots;
    for (const RunRecord* r : g.runs) {
      if (r->used) robots.insert(robots.end(), r->robot_deposits.begin(), r->robot_deposits.end());
    }
    g.pooled_deposits = ComputeBoxStats(robots);
  }

  std::string reference = a.reference;
  if (reference == "auto") {
    bool all_bupimo =
        !profiles.empty() && std::all_of(profiles.begin(), profiles.end(),
                                         [](const std::string& p) { return p == "bupimo"; });
    reference = all_bupimo ? "bupimo" : "simulation";
  }
  const ThesisTables& thesis = reference == "bupimo" ? kThesisBupimo : kThesisSimulation;

  std::string error;
  std::string plots = out + "/plots";
  if (!MakeDirs(plots, &error)) throw BadInput("--out: " + error);
  std::remove((plots + "/gnuplot.log").c_str());  // this report's plots' log only

  static const BoxStats kEmpty;
  auto stats_of = [&](const char* approach, int i) -> const BoxStats& {
    auto it = groups.find(approach);
    return it == groups.end() ? kEmpty : it->second.stats[i];
  };

  // summary.csv
  {
    std::ostringstream s;
    s << "metric,unit,hsi_n,hsi_mean,hsi_sd,si_n,si_mean,si_sd,ratio_hsi_si,"
         "thesis_hsi_mean,thesis_hsi_sd,thesis_si_mean,thesis_si_sd,thesis_ratio_hsi_si\n";
    auto row = [&](const std::string& key, const char* unit, const BoxStats& h, const BoxStats& si,
                   const ThesisRow& t) {
      s << key << "," << unit << "," << h.n << "," << (h.n ? Num(h.mean) : "") << ","
        << (h.n >= 2 ? Num(h.sd) : "") << "," << si.n << "," << (si.n ? Num(si.mean) : "") << ","
        << (si.n >= 2 ? Num(si.sd) : "") << "," << Opt(RatioOf(h, si)) << "," << Num(t.hsi.mean)
        << "," << Num(t.hsi.sd) << "," << Num(t.si.mean) << "," << Num(t.si.sd) << ","
        << Num(t.hsi.mean / t.si.mean) << "\n";
    };
    for (int i = 0; i < kMetricCount; ++i) {
      row(kMetrics[i].key, kMetrics[i].unit, stats_of("hsi", i), stats_of("si", i), thesis.rows[i]);
    }
    auto pooled = [&](const char* approach) -> const BoxStats& {
      auto it = groups.find(approach);
      return it == groups.end() ? kEmpty : it->second.pooled_deposits;
    };
    row("deposits_per_robot_over_robots", "pucks", pooled("hsi"), pooled("si"),
        thesis.rows[static_cast<int>(MetricId::kDepositsPerRobot)]);
    if (!WriteFileAtomic(out + "/summary.csv", s.str(), &error)) throw std::runtime_error(error);
  }

  // boxstats.csv
  {
    std::ostringstream s;
    s << "approach,metric,n,mean,sd,min,q1,median,q3,max,whisker_low,whisker_high,outliers\n";
    for (const char* ap : kApproaches) {
      for (int i = 0; i < kMetricCount; ++i) {
        const BoxStats& b = stats_of(ap, i);
        if (b.n == 0) continue;
        std::string outl;
        for (double o : b.outliers) outl += (outl.empty() ? "" : " ") + Num(o);
        s << ap << "," << kMetrics[i].key << "," << b.n << "," << Num(b.mean) << "," << Num(b.sd)
          << "," << Num(b.min) << "," << Num(b.q1) << "," << Num(b.median) << "," << Num(b.q3)
          << "," << Num(b.max) << "," << Num(b.whisker_low) << "," << Num(b.whisker_high) << ","
          << outl << "\n";
      }
    }
    if (!WriteFileAtomic(out + "/boxstats.csv", s.str(), &error)) throw std::runtime_error(error);
  }

  // runs.csv
  {
    std::ostringstream s;
    s << "dir,scene,approach,seed,status,averaged,note,sim_time_s";
    for (const MetricInfo& m : kMetrics) s << "," << m.key;
    s << ",wall_time_s,returned_to_source,returned_dropped_in_arena,returned_stuck_at_wall,"
         "returned_dropped_held,returned_dropped_pushed,physics_ms_per_tick,ms_per_tick,error\n";
    for (const auto& r : all) {
      s << CsvField(r.dir) << "," << CsvField(r.scene) << "," << CsvField(r.approach) << ","
        << (r.seed ? std::to_string(*r.seed) : "") << "," << r.status << ","
        << (r.used ? "yes" : "no") << "," << CsvField(r.note) << "," << Num(r.sim_time_s);
      for (int i = 0; i < kMetricCount; ++i) s << "," << Opt(r.values[i]);
      for (const auto& v : {r.wall_time_s, r.returned, r.returned_dropped, r.returned_wall,
                            r.returned_held, r.returned_pushed, r.physics_ms, r.tick_ms}) {
        s << "," << Opt(v);
      }
      s << "," << CsvField(r.error) << "\n";
    }
    if (!WriteFileAtomic(out + "/runs.csv", s.str(), &error)) throw std::runtime_error(error);
  }

  // Plots.
  std::vector<std::string> plot_problems;
  bool any_used = false;
  for (const auto& [name, g] : groups) any_used = any_used || g.stats[0].n > 0;
  if (any_used) {
    for (const MetricInfo& m : kMetrics) {
      std::string script = std::string(m.key) + ".gp";
      if (!WriteFileAtomic(plots + "/" + script, GnuplotScript(m, groups), &error)) {
        throw std::runtime_error(error);
      }
      std::string why = RunGnuplot(plots, script);
      if (!why.empty()) {
        plot_problems.push_back(why);
        if (why.rfind("cannot execute", 0) == 0) break;  // no gnuplot: the same for every plot
      }
    }
  }

  // report.md
  std::ostringstream md;
  const auto f3 = F3;
  const auto mean_sd = MeanSd;
  md << "# Foraging report: with and without HSI\n\n";
  md << "Made by `forager report` from " << all.size() << " run director"
     << (all.size() == 1 ? "y" : "ies") << " found under:";
  for (const auto& d : a.dirs) md << " `" << d << "`";
  md << ".\n\n";
  if (!group.empty()) {
    md << "The runs of the group **" << MdCell(group) << "** (`--group-by " << a.group_by
       << "`); the other groups are in the folders beside this one (`../groups.md`).\n\n";
  }
  md << "Each run's values are its swarm means (per robot) from metrics.json, in minutes except "
        "deposits. Only complete runs are averaged; sd is the sample standard deviation "
        "(n - 1) over runs.\n\n";
  if (metrics_options.horizon_s > 0) {
    md << "`--horizon " << Num(a.horizon_min) << "`: each run's values are those of "
       << "its first " << Num(a.horizon_min) << " simulated minutes, computed again "
       << "from its events.csv; every run that went on that long is averaged, finished or not "
          "(a run cut there has that total time, and its deposits are those made by then), so "
          "that swarms too slow to finish compare by what they did in the same time. Runs that "
          "stopped earlier without finishing are not averaged.\n\n";
  }
  if (!metrics_options.beacon_wandering_is_wandering) {
    md << "`--beacon-wandering active`: wandering round a reached beacon counts as active "
          "following, not as wandering (computed again from each run's events.csv).\n\n";
  }

  md << "## Provenance\n\n| approach | commit (dirty) | MuJoCo | GL renderer | scene sha256 | "
        "controller sha256 | params sha256 | runs |\n| --- | --- | --- | --- | --- | --- | --- | "
        "--- |\n";
  for (const auto& row : ProvenanceRows(groups)) md << row << "\n";
  md << "\n";
  if (const auto others = ProvenanceRows(groups, true); !others.empty()) {
    md << "Runs found but not averaged, of a provenance none of their approach's averaged runs "
          "has:\n\n| approach | commit (dirty) | MuJoCo | GL renderer | scene sha256 | "
          "controller sha256 | params sha256 | runs |\n| --- | --- | --- | --- | --- | --- | --- "
          "| --- |\n";
    for (const auto& row : others) md << row << "\n";
    md << "\n";
  }
  if (!pooled_differences.empty()) {
    md << "**Pooled (--pool):** runs of different configurations are averaged together:\n\n";
    for (const auto& d : pooled_differences) md << "- " << MdCell(d) << "\n";
    md << "\n";
  }
  if (!corrupt.empty()) {
    md << corrupt.size() << " corrupt run.json file" << (corrupt.size() == 1 ? "" : "s")
       << " left out (listed below).\n\n";
  }
  md << "## Runs\n\n| approach | scenes | found | complete (averaged) | incomplete | failed | "
        "unfinished (running or killed) |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const char* ap : kApproaches) {
    auto it = groups.find(ap);
    if (it == groups.end()) {
      md << "| " << ap << " | – | 0 | 0 | 0 | 0 | 0 |\n";
      continue;
    }
    const Group& g = it->second;
    std::string scenes;
    for (const auto& s : g.scenes) scenes += (scenes.empty() ? "" : ", ") + s;
    auto count = [&](const char* st) {
      auto c = g.status_counts.find(st);
      return c == g.status_counts.end() ? 0 : c->second;
    };
    md << "| " << ap << " | " << MdCell(scenes) << " | " << g.runs.size() << " | "
       << count("complete") << " | " << count("incomplete") << " | " << count("failed") << " | "
       << count("running") << " |\n";
  }
  md << "\n";
  if (!duplicates.empty()) {
    md << duplicates.size() << " duplicate run director" << (duplicates.size() == 1 ? "y" : "ies")
       << " (same scene, approach and seed) counted once: see below.\n\n";
  }
  for (const auto& [name, g] : groups) {
    if (g.scenes.size() > 1) {
      md << "**Warning:** the " << name << " runs come from " << g.scenes.size()
         << " different scenes; they are averaged together.\n\n";
    }
  }

  md << "## Results against the thesis\n\n"
     << "Reference: " << thesis.source << ". Ratio = mean with HSI / mean without HSI.\n\n"
     << "| metric | ours with HSI | ours without HSI | ours HSI/SI | thesis with HSI | "
        "thesis without HSI | thesis HSI/SI |\n"
     << "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (int i = 0; i < kMetricCount; ++i) {
    const BoxStats& h = stats_of("hsi", i);
    const BoxStats& s = stats_of("si", i);
    const ThesisRow& t = thesis.rows[i];
    auto r = RatioOf(h, s);
    md << "| " << kMetrics[i].label << " (" << kMetrics[i].unit << ") | " << mean_sd(h) << " | "
       << mean_sd(s) << " | " << (r ? f3(*r) : "–") << " | " << f3(t.hsi.mean) << " ± "
       << f3(t.hsi.sd) << " | " << f3(t.si.mean) << " ± " << f3(t.si.sd) << " | "
       << f3(t.hsi.mean / t.si.mean) << " |\n";
  }
  {
    auto pooled = [&](const char* ap) {
      auto it = groups.find(ap);
      return it == groups.end() ? kEmpty : it->second.pooled_deposits;
    };
    const ThesisRow& t = thesis.rows[static_cast<int>(MetricId::kDepositsPerRobot)];
    md << "| Deposits per robot, over robots (pucks) | " << mean_sd(pooled("hsi")) << " | "
       << mean_sd(pooled("si")) << " | "
       << (RatioOf(pooled("hsi"), pooled("si")) ? f3(*RatioOf(pooled("hsi"), pooled("si"))) : "–")
       << " | " << f3(t.hsi.mean) << " ± " << f3(t.hsi.sd) << " | " << f3(t.si.mean) << " ± "
       << f3(t.si.sd) << " | " << f3(t.hsi.mean / t.si.mean) << " |\n";
  }
  md << "\nA complete run's mean deposits per robot is about pucks / robots (above it when a "
        "dropped puck was picked up and delivered again), so its sd over runs is small; the "
        "thesis' ± for deposits (Tables 6.2, 6.7) is most likely the spread over robots, which "
        "the last row gives (n = robots of all averaged runs).\n\n";
  {
    const BoxStats& h = stats_of("hsi", 0);
    const BoxStats& s = stats_of("si", 0);
    const ThesisRow& t = thesis.rows[0];
    md << "**How close:** ";
    if (h.n > 0 && s.n > 0 && h.mean > 0) {
      md << "our runs without HSI took " << f3(s.mean / h.mean)
         << " times as long as with HSI (total time, means); the thesis' took "
         << f3(t.si.mean / t.hsi.mean) << " times as long. Our total times are "
         << f3(h.mean / t.hsi.mean) << " (with HSI) and " << f3(s.mean / t.si.mean)
         << " (without) times the thesis' minutes.\n\n";
    } else {
      md << "not computable: it needs complete runs of both approaches.\n\n";
    }
  }

  // What the averaged runs cost and the pucks they lost (issue 14's figures), from run.json.
  md << "## Cost and lost pucks\n\n"
     << "Per averaged run, from its run.json: wall time, pucks the world put back at the source "
        "(all; dropped in the arena, and of those: held by a gripper before, or never held, "
        "only pushed, e.g. ahead of the puck a robot holds; stuck at a wall) and physics' share "
        "of the tick (ms_per_tick). min / mean / max over runs (– where run.json predates a "
        "field).\n\n"
     << "| approach | n | wall time (min) | returned | dropped in the arena | of them held | "
        "of them pushed | stuck at a wall | physics ms per tick | physics share |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const char* ap : kApproaches) {
    std::vector<const RunRecord*> used;
    for (const auto& r : all) {
      if (r.used && r.approach == ap) used.push_back(&r);
    }
    if (used.empty()) continue;
    auto range = [&](auto get, double scale) {
      double lo = INFINITY, hi = -INFINITY, sum = 0;
      int n = 0;
      for (const RunRecord* r : used) {
        const std::optional<double> v = get(*r);
        if (!v) continue;
        lo = std::min(lo, *v * scale);
        hi = std::max(hi, *v * scale);
        sum += *v * scale;
        ++n;
      }
      if (n == 0) return std::string("–");
      return f3(lo) + " / " + f3(sum / n) + " / " + f3(hi);
    };
    md << "| " << ApproachLabel(ap) << " | " << used.size() << " | "
       << range([](const RunRecord& r) { return r.wall_time_s; }, 1.0 / 60) << " | "
       << range([](const RunRecord& r) { return r.returned; }, 1) << " | "
       << range([](const RunRecord& r) { return r.returned_dropped; }, 1) << " | "
       << range([](const RunRecord& r) { return r.returned_held; }, 1) << " | "
       << range([](const RunRecord& r) { return r.returned_pushed; }, 1) << " | "
       << range([](const RunRecord& r) { return r.returned_wall; }, 1) << " | "
       << range([](const RunRecord& r) { return r.physics_ms; }, 1) << " | "
       << range(
              [](const RunRecord& r) -> std::optional<double> {
                if (!r.physics_ms || !r.tick_ms || *r.tick_ms <= 0) return std::nullopt;
                return *r.physics_ms / *r.tick_ms;
              },
              1)
       << " |\n";
  }
  md << "\n";

  md << "## Box plots\n\n"
     << "Rule: the box spans the first to the third quartile (Q1..Q3, quantiles by linear "
        "interpolation between order statistics: R's type 7, numpy's default), the line in it "
        "is the median, the whiskers reach the most extreme values within 1.5 IQR of the box "
        "(lowest value >= Q1 - 1.5 IQR, highest <= Q3 + 1.5 IQR), and values beyond the "
        "whiskers are drawn as free points (outliers). The thesis' caption (Figure 6.1) says "
        "the whiskers are the highest and lowest values and the free points beyond them are "
        "outliers: the same picture with the outliers set aside, i.e. whiskers = highest and "
        "lowest non-outlier values. Without outliers the whiskers are the minimum and maximum. "
        "Numbers: boxstats.csv.\n\n";
  if (!any_used) {
    md << "No complete run: no plots.\n\n";
  } else if (!plot_problems.empty()) {
    md << "Plots not (all) drawn: " << MdCell(plot_problems.front())
       << ". The gnuplot scripts are in plots/.\n\n";
  }
  if (any_used) {
    for (const MetricInfo& m : kMetrics) {
      md << "### " << m.label << "\n\n![" << m.label << "](plots/" << m.key << ".png)\n\n"
         << "| approach | n | min | Q1 | median | Q3 | max | whiskers | outliers |\n"
         << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
      for (const char* ap : kApproaches) {
        const BoxStats& b = stats_of(ap, static_cast<int>(m.id));
        if (b.n == 0) continue;
        std::string outl;
        for (double o : b.outliers) outl += (outl.empty() ? "" : ", ") + f3(o);
        md << "| " << ApproachLabel(ap) << " | " << b.n << " | " << f3(b.min) << " | " << f3(b.q1)
           << " | " << f3(b.median) << " | " << f3(b.q3) << " | " << f3(b.max) << " | "
           << f3(b.whisker_low) << " .. " << f3(b.whisker_high) << " | "
           << (outl.empty() ? "none" : outl) << " |\n";
      }
      md << "\n";
    }
  }

  md << "## Runs not averaged\n\n";
  bool any_left_out = false;
  for (const auto& r : all) {
    if (r.used) continue;
    if (!any_left_out) {
      md << "| run directory | approach | seed | status | why | error |\n"
            "| --- | --- | --- | --- | --- | --- |\n";
    }
    any_left_out = true;
    std::string err = r.error.size() > 300 ? "..." + r.error.substr(r.error.size() - 300) : r.error;
    md << "| `" << MdCell(r.dir) << "` | " << MdCell(r.approach) << " | "
       << (r.seed ? std::to_string(*r.seed) : "–") << " | " << r.status << " | " << MdCell(r.note)
       << " | " << MdCell(err) << " |\n";
  }
  if (!any_left_out) md << "None: every run found is complete and averaged.\n";
  md << "\nFiles: summary.csv (the table above), boxstats.csv (box-plot numbers), runs.csv "
        "(every run found), plots/ (gnuplot scripts, PNG, SVG).\n";
  if (!WriteFileAtomic(out + "/report.md", md.str(), &error)) throw std::runtime_error(error);

  ReportNumbers numbers;
  for (const auto& [name, g] : groups) {
    numbers.stats[name] = g.stats;
    numbers.found[name] = static_cast<int>(g.runs.size());
  }
  if (!console) return numbers;

  // Console summary.
  std::printf("%zu runs found", all.size());
  for (const char* ap : kApproaches) {
    auto it = groups.find(ap);
    int complete = 0, total = 0;
    if (it != groups.end()) {
      total = static_cast<int>(it->second.runs.size());
      auto c = it->second.status_counts.find("complete");
      complete = c == it->second.status_counts.end() ? 0 : c->second;
    }
    std::printf("; %s: %d complete of %d", ap, complete, total);
  }
  if (!duplicates.empty()) std::printf("; %zu duplicates counted once", duplicates.size());
  if (!unknown_approach.empty()) std::printf("; %zu of unknown approach", unknown_approach.size());
  if (!corrupt.empty()) std::printf("; %zu corrupt, left out", corrupt.size());
  std::printf(
      "\nprovenance (approach | commit | MuJoCo | GL renderer | scene | controller | "
      "params | runs):");
  for (const auto& row : ProvenanceRows(groups)) std::printf("\n  %s", row.c_str());
  if (const auto others = ProvenanceRows(groups, true); !others.empty()) {
    std::printf("\nprovenance of runs not averaged, none of their approach's averaged runs':");
    for (const auto& row : others) std::printf("\n  %s", row.c_str());
  }
  for (const auto& d : pooled_differences) std::printf("\npooled (--pool): %s", d.c_str());
  std::printf("\n%-26s %22s %22s %8s %8s\n", "metric", "with HSI", "without HSI", "HSI/SI",
              "thesis");
  for (int i = 0; i < kMetricCount; ++i) {
    const BoxStats& h = stats_of("hsi", i);
    const BoxStats& s = stats_of("si", i);
    auto r = RatioOf(h, s);
    auto ms = [&](const BoxStats& b) {
      return b.n == 0 ? std::string("-") : f3(b.mean) + " +- " + (b.n > 1 ? f3(b.sd) : "-");
    };
    std::printf("%-26s %22s %22s %8s %8s\n", kMetrics[i].label, ms(h).c_str(), ms(s).c_str(),
                r ? f3(*r).c_str() : "-",
                f3(thesis.rows[i].hsi.mean / thesis.rows[i].si.mean).c_str());
  }
  for (const auto& p : plot_problems)
    std::fprintf(stderr, "forager report: plots: %s\n", p.c_str());
  std::printf("report in %s/report.md\n", out.c_str());
  return numbers;
}

// ---- --group-by ----------------------------------------------------------------------------

// The value of `key` for run `r`: one of its facets, else a key of its configuration (with or
// without the "settings." prefix: pucks_total, camera.width), JSON strings without their quotes;
// nullopt when the run has no such key.
std::optional<std::string> FacetOf(const RunRecord& r, const std::string& key) {
  auto f = r.facets.find(key);
  if (f != r.facets.end()) return f->second;
  for (const std::string& k : {key, "settings." + key}) {
    auto c = r.config.find(k);
    if (c == r.config.end()) continue;
    std::string v = c->second;
    if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
    return v;
  }
  return std::nullopt;
}

std::optional<double> AsNumber(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Group values in order: numbers by value before words, words alphabetically.
bool ValueLess(const std::string& x, const std::string& y) {
  auto a = AsNumber(x), b = AsNumber(y);
  if (a && b) return *a < *b;
  if (a || b) return a.has_value();
  return x < y;
}

struct ValuesLess {
  bool operator()(const std::vector<std::string>& x, const std::vector<std::string>& y) const {
    return std::lexicographical_compare(x.begin(), x.end(), y.begin(), y.end(), ValueLess);
  }
};

std::string Joined(const std::vector<std::string>& keys, const std::vector<std::string>& values,
                   size_t from, const char* separator) {
  std::string s;
  for (size_t i = from; i < keys.size(); ++i) {
    s += (s.empty() ? "" : separator) + keys[i] + "=" + values[i];
  }
  return s;
}

// "robots,beacons,perception".
std::string CommaJoined(const std::vector<std::string>& keys) {
  std::string s;
  for (const auto& k : keys) s += (s.empty() ? "" : ",") + k;
  return s;
}

// A group's folder: "robots=6_beacons=2_perception=geometric", any character of a value but
// letters, digits and ".-" (in a key too) replaced by '_'.
std::string GroupFolder(const std::vector<std::string>& keys,
                        const std::vector<std::string>& values) {
  auto clean = [](std::string t) {
    for (char& c : t) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
    }
    return t;
  };
  std::string s;
  for (size_t i = 0; i < keys.size(); ++i) {
    s += (i ? "_" : "") + clean(keys[i]) + "=" + clean(values[i]);
  }
  return s;
}

std::vector<std::string> GroupKeys(const std::string& list) {
  std::vector<std::string> keys;
  std::stringstream ss(list);
  std::string k;
  while (std::getline(ss, k, ',')) {
    k.erase(0, k.find_first_not_of(" \t"));
    k.erase(k.find_last_not_of(" \t") + 1);
    if (k.empty()) throw BadInput("--group-by: an empty name in '" + list + "'");
    if (k == "approach") {
      throw BadInput("--group-by: every group is split by approach already; name other keys");
    }
    if (std::find(keys.begin(), keys.end(), k) != keys.end()) {
      throw BadInput("--group-by: '" + k + "' given twice in '" + list + "'");
    }
    keys.push_back(k);
  }
  if (keys.empty()) throw BadInput("--group-by: no key given");
  return keys;
}

struct ReportGroup {
  std::vector<std::string> values;  // one per key
  std::string folder;               // relative to the report
  ReportNumbers numbers;
};

// The line plot of metric `m` against the first key: one line per approach and combination of
// the other keys, mean with the sample sd as error bars.
std::string LinePlotScript(const MetricInfo& m, const std::vector<std::string>& keys,
                           const std::vector<ReportGroup>& groups) {
  // The x values: numbers when every group's first value is one, else categories 1..n.
  bool numeric = true;
  std::vector<std::string> xs;
  for (const auto& g : groups) {
    numeric = numeric && AsNumber(g.values[0]).has_value();
    if (std::find(xs.begin(), xs.end(), g.values[0]) == xs.end()) xs.push_back(g.values[0]);
  }
  std::sort(xs.begin(), xs.end(), ValueLess);
  auto x_of = [&](const std::string& v) {
    return numeric ? *AsNumber(v)
                   : static_cast<double>(std::find(xs.begin(), xs.end(), v) - xs.begin() + 1);
  };
  double lo = x_of(xs.front()), hi = x_of(xs.back());
  const bool log_x = numeric && lo > 0 && hi / lo >= 4;

  // The other keys that have one value in every group name no line: a line is one approach
  // and combination of the keys that differ, titled by them, and the plot's title states the
  // others once (long titles push the key off the plot).
  std::vector<bool> varies(keys.size(), false);
  std::string same;
  for (size_t i = 1; i < keys.size(); ++i) {
    for (const auto& g : groups) varies[i] = varies[i] || g.values[i] != groups[0].values[i];
    if (!varies[i]) same += (same.empty() ? "" : ", ") + keys[i] + "=" + groups[0].values[i];
  }
  auto label = [&](const ReportGroup& g) {
    std::string l;
    for (size_t i = 1; i < keys.size(); ++i) {
      if (varies[i]) l += (l.empty() ? "" : ", ") + keys[i] + "=" + g.values[i];
    }
    return l;
  };
  struct Series {
    std::string approach, label;
    int colour;
    std::ostringstream data;
    int points = 0;
  };
  std::vector<std::string> labels;
  for (const auto& g : groups) {
    const std::string l = label(g);
    if (std::find(labels.begin(), labels.end(), l) == labels.end()) labels.push_back(l);
  }
  std::vector<std::unique_ptr<Series>> series;
  for (size_t c = 0; c < labels.size(); ++c) {
    for (const char* ap : kApproaches) {
      auto s = std::make_unique<Series>();
      s->approach = ap;
      s->label = labels[c];
      s->colour = static_cast<int>(c);
      series.push_back(std::move(s));
    }
  }
  for (const auto& g : groups) {  // groups are sorted, so each series' x ascend
    const std::string l = label(g);
    for (auto& s : series) {
      if (s->label != l) continue;
      auto st = g.numbers.stats.find(s->approach);
      if (st == g.numbers.stats.end()) continue;
      const BoxStats& b = st->second[static_cast<int>(m.id)];
      if (b.n == 0) continue;
      s->data << Num(x_of(g.values[0])) << " " << Num(b.mean) << " " << (b.n >= 2 ? Num(b.sd) : "0")
              << " " << b.n << "\n";
      ++s->points;
    }
  }
  static const char* kColours[] = {"#4477aa", "#ee6677", "#228833", "#ccbb44",
                                   "#66ccee", "#aa3377", "#bbbbbb", "#000000"};
  std::ostringstream s;
  const std::string key_list = CommaJoined(keys);
  s << "# forager report --group-by " << key_list << ": " << m.label << " (" << m.key
    << ") against " << keys[0] << ".\n"
    << "# Each line: one approach" << (keys.size() > 1 ? " and combination of the other keys" : "")
    << "; points: the mean over the group's complete runs, error bars: the sample sd (none for\n"
    << "# n = 1). Lines are shifted a little along x so that their error bars stay apart.\n"
    << "# Data: x mean sd n. Rerun with: gnuplot " << m.key << ".gp\n";
  int drawn = 0;
  for (size_t i = 0; i < series.size(); ++i) {
    if (series[i]->points == 0) continue;
    s << "$s" << i << " << EOD\n" << series[i]->data.str() << "EOD\n";
    ++drawn;
  }
  std::string unit = std::string(m.unit) == "min" ? "minutes" : "pucks per robot";
  s << "set title \"" << m.label << " against " << keys[0] << " (mean and sd over runs)"
    << (same.empty() ? "" : "\\n" + same + " in every line") << "\"\n"
    << "set xlabel \"" << keys[0] << "\"\n"
    << "set ylabel \"" << unit << "\"\n"
    << "set grid\n"
    << "set key below left Left reverse\n"
    << "set bars 1.5\n";
  std::ostringstream tics;
  for (size_t i = 0; i < xs.size(); ++i) {
    tics << (i ? ", " : "") << "\"" << xs[i] << "\" " << Num(x_of(xs[i]));
  }
  if (xs.size() <= 16) s << "set xtics (" << tics.str() << ")\n";
  if (log_x) {
    s << "set logscale x 2\n"
      << "set xrange [" << Num(lo / 1.25) << ":" << Num(hi * 1.25) << "]\n";
  } else {
    const double pad = hi > lo ? (hi - lo) * 0.08 : 0.5;
    s << "set xrange [" << Num(lo - pad) << ":" << Num(hi + pad) << "]\n";
  }
  s << "set offsets 0, 0, graph 0.05, graph 0.05\n";
  std::ostringstream plot;
  int k = 0;
  for (size_t i = 0; i < series.size(); ++i) {
    const Series& se = *series[i];
    if (se.points == 0) continue;
    const double shift = k - (drawn - 1) / 2.0;
    std::string x = log_x ? "($1*" + Num(std::pow(1.03, shift)) + ")"
                          : "($1+" + Num(shift * (hi > lo ? (hi - lo) * 0.01 : 0.04)) + ")";
    std::string title = ApproachLabel(se.approach) + (se.label.empty() ? "" : ", " + se.label);
    plot << (k ? ", \\\n     " : "plot ") << "$s" << i << " using " << x
         << ":2:3 with yerrorlines lw 1.5 lc rgb \"" << kColours[se.colour % 8] << "\" dt "
         << (se.approach == "hsi" ? 1 : 2) << " pt " << (se.approach == "hsi" ? 7 : 5)
         << " title \"" << title << "\"";
    ++k;
  }
  if (drawn == 0) plot << "plot NaN notitle";
  // The key below the plot, one line each: the canvas grows with them.
  const std::string size = "800," + std::to_string(600 + 20 * drawn);
  s << "set terminal pngcairo size " << size << " noenhanced font \",12\"\n"
    << "set output \"" << m.key << ".png\"\n"
    << plot.str() << "\n"
    << "set terminal svg size " << size << " dynamic noenhanced font \"Arial,12\"\n"
    << "set output \"" << m.key << ".svg\"\n"
    << "replot\n"
    << "unset output\n";
  return s.str();
}

// --group-by: one full report per group (every combination of the keys' values that a run has)
// in OUT/<group>/, and over the groups OUT/groups.md, OUT/groups.csv and line plots of each
// metric against the first key (OUT/plots/).
void GroupedReport(const ReportArgs& a, std::vector<RunRecord> all, const std::string& out) {
  const std::vector<std::string> keys = GroupKeys(a.group_by);
  std::vector<std::string> corrupt;
  for (const auto& k : keys) {
    bool any = false;
    for (const auto& r : all) any = any || (r.status != "corrupt" && FacetOf(r, k).has_value());
    if (!any) {
      throw BadInput(
          "--group-by: no run has '" + k +
          "' (a run's robots, beacons, perception, beacon_contacts, operator, priorities, "
          "sighting, scene, or a key of its run.json "
          "settings such as pucks_total or camera.width)");
    }
  }
  std::map<std::vector<std::string>, std::vector<RunRecord>, ValuesLess> by_values;
  // Under an operator or priorities key, runs in which no operator acted and no robot followed
  // a beacon (RunRecord::operator_free) join every group that matches their other keys, and
  // their own only where none does.
  std::vector<bool> beacons_only(keys.size(), false);
  for (size_t k = 0; k < keys.size(); ++k) {
    beacons_only[k] = keys[k] == "operator" || keys[k] == "priorities";
  }
  const bool any_beacons_only =
      std::find(beacons_only.begin(), beacons_only.end(), true) != beacons_only.end();
  std::vector<std::pair<std::vector<std::string>, RunRecord>> shared;
  size_t runs_found = 0;
  for (auto& r : all) {
    if (r.status == "corrupt") {
      std::fprintf(stderr, "forager report: %s (left out)\n", r.error.c_str());
      corrupt.push_back(r.error);
      continue;
    }
    ++runs_found;
    std::vector<std::string> values;
    for (const auto& k : keys) values.push_back(FacetOf(r, k).value_or("absent"));
    if (any_beacons_only && r.operator_free) {
      shared.emplace_back(std::move(values), std::move(r));
    } else {
      by_values[values].push_back(std::move(r));
    }
  }
  size_t shared_joins = 0;
  std::vector<std::vector<std::string>> regular;  // the groups of the runs an operator acted in
  for (const auto& [group, runs] : by_values) regular.push_back(group);
  for (auto& [values, r] : shared) {
    std::vector<std::vector<std::string>> matches;
    for (const auto& group : regular) {
      bool same = true;
      for (size_t k = 0; k < keys.size() && same; ++k) {
        same = beacons_only[k] || group[k] == values[k];
      }
      if (same) matches.push_back(group);
    }
    if (matches.empty()) {
      by_values[values].push_back(std::move(r));
      continue;
    }
    shared_joins += matches.size();
    for (const auto& group : matches) by_values[group].push_back(r);
  }
  std::string error;
  const std::string plots = out + "/plots";
  if (!MakeDirs(plots, &error)) throw BadInput("--out: " + error);
  std::remove((plots + "/gnuplot.log").c_str());

  std::vector<ReportGroup> groups;
  for (auto& [values, runs] : by_values) {
    ReportGroup g;
    g.values = values;
    g.folder = GroupFolder(keys, values);
    g.numbers = WriteReport(a, std::move(runs), out + "/" + g.folder,
                            Joined(keys, values, 0, ", "), false);
    groups.push_back(std::move(g));
  }

  auto stats = [](const ReportGroup& g, const char* ap, int i) {
    static const BoxStats kNone;
    auto it = g.numbers.stats.find(ap);
    return it == g.numbers.stats.end() ? kNone : it->second[i];
  };
  auto found = [](const ReportGroup& g, const char* ap) {
    auto it = g.numbers.found.find(ap);
    return it == g.numbers.found.end() ? 0 : it->second;
  };

  // groups.csv
  {
    std::ostringstream s;
    for (const auto& k : keys) s << CsvField(k) << ",";
    s << "metric,unit,hsi_n,hsi_mean,hsi_sd,si_n,si_mean,si_sd,ratio_hsi_si,report\n";
    for (const auto& g : groups) {
      for (int i = 0; i < kMetricCount; ++i) {
        const BoxStats &h = stats(g, "hsi", i), &si = stats(g, "si", i);
        for (const auto& v : g.values) s << CsvField(v) << ",";
        s << kMetrics[i].key << "," << kMetrics[i].unit << "," << h.n << ","
          << (h.n ? Num(h.mean) : "") << "," << (h.n >= 2 ? Num(h.sd) : "") << "," << si.n << ","
          << (si.n ? Num(si.mean) : "") << "," << (si.n >= 2 ? Num(si.sd) : "") << ","
          << Opt(RatioOf(h, si)) << "," << CsvField(g.folder) << "\n";
      }
    }
    if (!WriteFileAtomic(out + "/groups.csv", s.str(), &error)) throw std::runtime_error(error);
  }

  // Line plots.
  std::vector<std::string> plot_problems;
  for (const MetricInfo& m : kMetrics) {
    const std::string script = std::string(m.key) + ".gp";
    if (!WriteFileAtomic(plots + "/" + script, LinePlotScript(m, keys, groups), &error)) {
      throw std::runtime_error(error);
    }
    std::string why = RunGnuplot(plots, script);
    if (!why.empty()) {
      plot_problems.push_back(why);
      if (why.rfind("cannot execute", 0) == 0) break;
    }
  }

  // groups.md
  const auto f3 = F3;
  const auto mean_sd = MeanSd;
  const std::string key_list = CommaJoined(keys);
  std::ostringstream md;
  md << "# Foraging report by " << key_list << "\n\n"
     << "Made by `forager report --group-by " << key_list
     << (a.horizon_min > 0 ? " --horizon " + Num(a.horizon_min) : std::string()) << "` from "
     << runs_found << " run directories found under:";
  for (const auto& d : a.dirs) md << " `" << d << "`";
  md << ".\n\n"
     << "The runs fall into " << groups.size() << " group" << (groups.size() == 1 ? "" : "s")
     << " by their " << key_list
     << "; each group has a full report of its own (provenance, runs, the thesis' tables, box "
        "plots) in the folder named in the last column. Here: each metric's mean ± sample sd "
     << (a.horizon_min > 0
             ? "over each run's first " + Num(a.horizon_min) +
                   " minutes (n = runs that went on that long, finished or not)"
             : std::string("(n = complete runs)"))
     << " per group and approach, and a line plot against "
     << keys[0] << " (one line per approach"
     << (keys.size() > 1 ? " and combination of the other keys" : "")
     << "; error bars: the sample sd). Numbers: groups.csv.\n\n";
  if (shared_joins > 0) {
    md << "SI runs with the beacons out of play (`settings.beacons_in_play` false: no operator "
          "acted in them, no robot followed a beacon) are the SI runs of every operator's and "
          "priority lists' group with their other keys: "
       << shared.size() << " such run" << (shared.size() == 1 ? "" : "s") << ", counted in "
       << shared_joins << " group places.\n\n";
  }
  if (!corrupt.empty()) {
    md << corrupt.size() << " corrupt run.json file" << (corrupt.size() == 1 ? "" : "s")
       << " left out:\n\n";
    for (const auto& c : corrupt) md << "- " << MdCell(c) << "\n";
    md << "\n";
  }
  if (!plot_problems.empty()) {
    md << "Plots not (all) drawn: " << MdCell(plot_problems.front())
       << ". The gnuplot scripts are in plots/.\n\n";
  }
  for (int i = 0; i < kMetricCount; ++i) {
    const MetricInfo& m = kMetrics[i];
    md << "## " << m.label << " (" << m.unit << ")\n\n";
    md << "|";
    for (const auto& k : keys) md << " " << MdCell(k) << " |";
    md << " with HSI | without HSI | HSI/SI | runs found (HSI, SI) | report |\n|";
    for (size_t k = 0; k < keys.size() + 5; ++k) md << " --- |";
    md << "\n";
    for (const auto& g : groups) {
      const BoxStats &h = stats(g, "hsi", i), &si = stats(g, "si", i);
      auto r = RatioOf(h, si);
      md << "|";
      for (const auto& v : g.values) md << " " << MdCell(v) << " |";
      md << " " << mean_sd(h) << " | " << mean_sd(si) << " | " << (r ? f3(*r) : "–") << " | "
         << found(g, "hsi") << ", " << found(g, "si") << " | [" << MdCell(g.folder) << "]("
         << g.folder << "/report.md) |\n";
    }
    md << "\n![" << m.label << " against " << keys[0] << "](plots/" << m.key << ".png)\n\n";
  }
  if (!WriteFileAtomic(out + "/groups.md", md.str(), &error)) throw std::runtime_error(error);

  // Console: the total time of each group.
  std::printf("%zu runs found in %zu groups by %s", runs_found, groups.size(), key_list.c_str());
  if (!corrupt.empty()) std::printf("; %zu corrupt, left out", corrupt.size());
  std::printf("\ntotal time (min), mean +- sd (n):\n");
  for (const auto& g : groups) {
    const BoxStats &h = stats(g, "hsi", 0), &si = stats(g, "si", 0);
    auto ms = [&](const BoxStats& b) {
      return b.n == 0 ? std::string("-")
                      : f3(b.mean) + " +- " + (b.n > 1 ? f3(b.sd) : "-") + " (" +
                            std::to_string(b.n) + ")";
    };
    auto r = RatioOf(h, si);
    std::printf("  %-44s HSI %-24s SI %-24s HSI/SI %s\n", Joined(keys, g.values, 0, ", ").c_str(),
                ms(h).c_str(), ms(si).c_str(), r ? f3(*r).c_str() : "-");
  }
  for (const auto& p : plot_problems) std::fprintf(stderr, "forager report: plots: %s\n", p.c_str());
  std::printf("report in %s/groups.md\n", out.c_str());
}

int Report(const ReportArgs& a) {
  if (a.reference != "auto" && a.reference != "simulation" && a.reference != "bupimo") {
    throw BadInput("--reference must be auto, simulation or bupimo, got '" + a.reference + "'");
  }
  std::vector<RunRecord> all = CollectRuns(a);
  const std::string out = a.out.empty() ? (fs::path(a.dirs[0]) / "report").string() : a.out;
  if (a.group_by.empty()) {
    WriteReport(a, std::move(all), out, "", true);
  } else {
    GroupedReport(a, std::move(all), out);
  }
  return kExitOk;
}

Registrar reg(
    "report",
    "Merge run directories (batches, shards, single runs) into the thesis' tables, "
    "box plots and a comparison with its numbers",
    [](CLI::App& sub) -> Action {
      auto a = std::make_shared<ReportArgs>();
      sub.add_option("dirs", a->dirs, "Directories to scan recursively for run.json")->required();
      sub.add_option("--out", a->out, "Report directory (default: FIRST_DIR/report)");
      sub.add_option("--reference", a->reference,
                     "Thesis numbers to compare with: simulation (Tables 6.1-6.5), "
                     "bupimo (6.6-6.10) or auto (bupimo when every run is)")
          ->capture_default_str();
      sub.add_option("--beacon-wandering", a->beacon_wandering,
                     "Wandering round a reached beacon counts as wandering (the thesis, "
                     "default) or active (following; computed again from events.csv)")
          ->check(CLI::IsMember({"wandering", "active"}))
          ->capture_default_str();
      sub.add_option("--group-by", a->group_by,
                     "Comma-separated keys (robots, beacons, perception, beacon_contacts, "
                     "operator, priorities, sighting, scene, or a run.json settings key such as "
                     "pucks_total): one "
                     "report per combination of their values in OUT/<group>/, and "
                     "OUT/groups.md with line plots against the first");
      sub.add_option("--horizon", a->horizon_min,
                     "Minutes: every run's metrics over its first MIN simulated minutes (from "
                     "events.csv), averaging every run that went on that long, finished or not")
          ->check(FiniteNumber() & CLI::PositiveNumber);
      sub.add_flag("--pool", a->pool,
                   "Average runs of one approach even when their settings or provenance differ "
                   "(the report lists the differences); without it such a mix is refused");
      CLI::App* app = &sub;
      return [a, app]() {
        if (app->count("--out") > 0) CheckOutDir("--out", a->out);
        return Report(*a);
      };
    });

}  // namespace
}  // namespace forager::cli
