#include "forager/run_record.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <opencv2/core/version.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "forager/atomic_file.h"
#include "forager/build_info.h"
#include "forager/mujoco_util.h"
#include "forager/sha256.h"
#include "forager/world.h"

namespace forager {
namespace {

namespace fs = std::filesystem;
using ordered_json = nlohmann::ordered_json;

constexpr const char* kStaging = ".partial";

std::string Errno() { return std::strerror(errno); }

bool Exists(const std::string& path) {
  struct stat st {};
  return lstat(path.c_str(), &st) == 0;
}

// Unlinks `path`; a missing file is no error.
bool RemoveFile(const std::string& path, std::string* error) {
  if (unlink(path.c_str()) != 0 && errno != ENOENT) {
    *error = "cannot remove " + path + ": " + Errno();
    return false;
  }
  return true;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The value of attribute `name` in the tag text `tag`, or "".
std::string Attribute(const std::string& tag, const std::string& name) {
  std::regex re("\\b" + name + "\\s*=\\s*\"([^\"]*)\"");
  std::smatch mt;
  return std::regex_search(tag, mt, re) ? mt[1].str() : "";
}

std::string Join(const std::string& dir, const std::string& file) {
  if (file.empty() || file[0] == '/' || dir.empty()) return file;
  return (fs::path(dir) / file).lexically_normal().string();
}

// Collects the files of one MJCF file (and, recursively, of what it includes). MuJoCo 2.2.2
// resolves includes against the main model's folder, assets against the compiler's meshdir or
// texturedir (else assetdir, else the model's folder).
void CollectMjcf(const std::string& path, const std::string& model_dir,
                 std::vector<SceneFile>* out, std::set<std::string>* seen,
                 std::string* meshdir, std::string* texturedir) {
  std::string text = ReadText(path);
  // Comments out: a commented-out <include> reads nothing.
  text = std::regex_replace(text, std::regex("<!--[\\s\\S]*?-->"), "");
  static const std::regex kTag("<\\s*([A-Za-z_]+)\\b([^>]*)>");
  std::vector<std::pair<std::string, std::string>> tags;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kTag); it != std::sregex_iterator();
       ++it) {
    tags.emplace_back((*it)[1].str(), (*it)[2].str());
  }
  for (const auto& [name, attrs] : tags) {
    if (name != "compiler") continue;
    std::string assetdir = Attribute(attrs, "assetdir");
    std::string m = Attribute(attrs, "meshdir"), t = Attribute(attrs, "texturedir");
    if (!assetdir.empty()) {
      if (meshdir->empty()) *meshdir = assetdir;
      if (texturedir->empty()) *texturedir = assetdir;
    }
    if (!m.empty()) *meshdir = m;
    if (!t.empty()) *texturedir = t;
  }
  for (const auto& [name, attrs] : tags) {
    std::string file = Attribute(attrs, "file");
    if (file.empty()) continue;
    if (name == "include") {
      std::string inc = Join(model_dir, file);
      if (seen->insert(inc).second) {
        out->push_back({"include", inc});
        CollectMjcf(inc, model_dir, out, seen, meshdir, texturedir);
      }
      continue;
    }
    const std::string& sub = name == "texture" ? *texturedir : *meshdir;
    std::string asset = Join(sub.empty() ? model_dir : Join(model_dir, sub), file);
    if (seen->insert(asset).second) out->push_back({"asset", asset});
  }
}

ordered_json FileEntry(const std::string& role, const std::string& path) {
  ordered_json e;
  e["role"] = role;
  e["path"] = path;
  std::string hex, error;
  if (Sha256File(path, &hex, &error)) {
    e["sha256"] = hex;
  } else {
    e["sha256"] = nullptr;
    e["error"] = error;
  }
  return e;
}

ordered_json DirtyValue(const char* dirty) {
  if (std::strcmp(dirty, "true") == 0) return true;
  if (std::strcmp(dirty, "false") == 0) return false;
  return nullptr;
}

}  // namespace

bool CheckOutputDir(const std::string& flag, const std::string& dir, std::string* error) {
  if (dir.empty()) {
    *error = flag + ": empty folder name (give the results folder, e.g. " + flag + " out/run1)";
    return false;
  }
  // The folder itself, or its nearest existing ancestor, must be a writable folder.
  fs::path p = fs::path(dir).lexically_normal();
  if (p.empty()) p = ".";
  while (true) {
    struct stat st {};
    if (stat(p.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) {
        *error = flag + " " + dir + ": " + p.string() + " exists and is not a folder";
        return false;
      }
      if (access(p.c_str(), W_OK | X_OK) != 0) {
        *error = flag + " " + dir + ": cannot write in " + p.string() + ": " + Errno();
        return false;
      }
      return true;
    }
    if (errno != ENOENT) {
      *error = flag + " " + dir + ": " + p.string() + ": " + Errno();
      return false;
    }
    fs::path parent = p.parent_path();
    if (parent.empty()) parent = ".";
    if (parent == p) {
      *error = flag + " " + dir + ": no existing folder above it";
      return false;
    }
    p = parent;
  }
}

std::unique_ptr<ResultsDir> ResultsDir::Open(const std::string& flag, const std::string& dir,
                                             std::string* error) {
  if (!CheckOutputDir(flag, dir, error)) return nullptr;
  std::unique_ptr<ResultsDir> r(new ResultsDir());
  r->dir_ = dir;
  // Create the folder and its parents, remembering which were new.
  fs::path partial;
  for (const auto& part : fs::path(dir).lexically_normal()) {
    partial /= part;
    if (part.empty() || part == "/") continue;
    if (mkdir(partial.c_str(), 0755) == 0) {
      r->created_.push_back(partial.string());
    } else if (errno != EEXIST) {
      *error = flag + " " + dir + ": cannot create folder " + partial.string() + ": " + Errno();
      r->Abandon();
      return nullptr;
    }
  }
  r->staging_ = dir + "/" + kStaging;
  // A staging folder that another process holds locked is a run under way: refused, or the two
  // would write into one folder. An unlocked one is a killed run's leftovers.
  int old_fd = open(r->staging_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (old_fd >= 0) {
    const bool busy = flock(old_fd, LOCK_EX | LOCK_NB) != 0;
    close(old_fd);
    if (busy) {
      *error = flag + " " + dir + ": another forager is writing its results there (" +
               r->staging_ + " is locked)";
      r->staging_.clear();  // not ours to remove
      r->Abandon();
      return nullptr;
    }
  }
  std::error_code ec;
  fs::remove_all(r->staging_, ec);
  if (ec || mkdir(r->staging_.c_str(), 0755) != 0) {
    *error = flag + " " + dir + ": cannot create " + r->staging_ + ": " +
             (ec ? ec.message() : Errno());
    r->Abandon();
    return nullptr;
  }
  r->lock_fd_ = open(r->staging_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (r->lock_fd_ >= 0) flock(r->lock_fd_, LOCK_EX | LOCK_NB);
  return r;
}

ResultsDir::~ResultsDir() {
  if (!done_) Abandon();
  if (lock_fd_ >= 0) close(lock_fd_);
}

std::string ResultsDir::Staged(const std::string& name) const { return staging_ + "/" + name; }

bool ResultsDir::Commit(std::string* error) {
  const std::string run_json = dir_ + "/run.json";
  if (!Exists(Staged("run.json"))) {
    *error = "internal: no staged run.json in " + staging_;
    return false;
  }
  if (!RemoveFile(run_json, error)) return false;
  for (const char* name : kResultFiles) {
    if (std::strcmp(name, "run.json") == 0) continue;
    const std::string staged = Staged(name), final = dir_ + "/" + name;
    if (Exists(staged)) {
      if (rename(staged.c_str(), final.c_str()) != 0) {
        *error = "cannot move " + staged + " to " + final + ": " + Errno();
        return false;
      }
    } else if (!RemoveFile(final, error)) {
      return false;
    }
  }
  if (rename(Staged("run.json").c_str(), run_json.c_str()) != 0) {
    *error = "cannot move " + Staged("run.json") + " to " + run_json + ": " + Errno();
    return false;
  }
  std::error_code ec;
  fs::remove_all(staging_, ec);
  done_ = true;
  return true;
}

void ResultsDir::Abandon() {
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) rmdir(it->c_str());
  done_ = true;
}

std::vector<SceneFile> SceneFiles(const std::string& scene_path) {
  std::vector<SceneFile> out = {{"scene", scene_path}};
  std::set<std::string> seen = {fs::path(scene_path).lexically_normal().string()};
  std::string meshdir, texturedir;
  CollectMjcf(scene_path, fs::path(scene_path).parent_path().string(), &out, &seen, &meshdir,
              &texturedir);
  return out;
}

ordered_json SettingsJson(const World& w, const mjModel* m) {
  const SceneConfig& c = w.config();
  ordered_json s;
  s["pucks_to_forage"] = w.target();
  s["pucks_total"] = c.rules.pucks_total;
  s["pucks_at_source"] = c.rules.pucks_at_source;
  s["source_radius_m"] = c.rules.source_radius;
  s["nest_radius_m"] = c.rules.nest_radius;
  s["nest_clear_after_s"] = c.rules.nest_clear_after;
  s["control_hz"] = c.control_hz;
  s["timestep_s"] = m->opt.timestep;
  s["camera"] = {{"width", c.camera_width},         {"height", c.camera_height},
                 {"hfov_deg", c.camera_hfov_deg},   {"vfov_deg", c.camera_vfov_deg},
                 {"face_size", c.camera_face_size}, {"far_m", c.camera_far}};
  // The sighting ranges in effect (forager_camera_sighting, after --set), in the key's order
  // (a geom takes the first pattern it matches); empty: every geom is seen up to far_m.
  s["camera"]["sighting"] = ordered_json::array();
  for (const auto& r : c.camera_sighting) {
    s["camera"]["sighting"].push_back({{"pattern", r.pattern}, {"range_m", r.range}});
  }
  s["profile"] = c.profile;
  s["params"] = c.params_path;
  s["scene_set"] = w.options().scene_set;  // --set: the scene's fields given on the command line
  s["robots"] = ordered_json::array();
  for (const auto& r : c.robots) {
    s["robots"].push_back({{"name", r.name}, {"priorities", r.priorities}});
  }
  s["beacons"] = ordered_json::array();
  for (const auto& b : c.beacons) s["beacons"].push_back({{"name", b.name}, {"colour", b.marker_colour}});
  s["beacon_contacts"] = c.beacon_contacts;
  s["beacons_in_play"] = w.beacons_in_play();
  return s;
}

ordered_json ProvenanceJson(const World& w, const RunSpec& spec) {
  ordered_json p;
  p["git_commit"] = BuildGitCommit();
  p["git_dirty"] = DirtyValue(BuildGitDirty());
  p["mujoco_version"] = mj_versionString();
  p["gl_renderer"] = w.renderer_description();
  // The variables that choose how the process renders and how many threads it runs, as the run
  // saw them after the renderer set its defaults (null: unset).
  ordered_json env = ordered_json::object();
  for (const char* var : {"EGL_PLATFORM", "LP_NUM_THREADS", "GALLIUM_DRIVER",
                          "MESA_SHADER_CACHE_DISABLE", "OMP_NUM_THREADS", "OPENCV_FOR_THREADS_NUM"}) {
    const char* value = std::getenv(var);
    env[var] = value != nullptr ? ordered_json(value) : ordered_json(nullptr);
  }
  p["environment"] = env;
  ordered_json files = ordered_json::array();
  for (const SceneFile& f : SceneFiles(spec.scene)) files.push_back(FileEntry(f.role, f.path));
  files.push_back(FileEntry("params", w.config().params_path));
  for (const char* prefix : {"scripted:", "timeline:"}) {
    if (spec.op.rfind(prefix, 0) == 0) {
      files.push_back(FileEntry("operator", spec.op.substr(std::strlen(prefix))));
    }
  }
  files.push_back(FileEntry("controller", w.controller_path()));
  p["scene_sha256"] = files[0]["sha256"];
  p["controller_sha256"] = files.back()["sha256"];
  p["files"] = files;
  return p;
}

ordered_json RunJson(const World& w, const mjModel* m, const RunSpec& spec) {
  ordered_json run;
  run["scene"] = spec.scene;
  run["approach"] = w.options().approach;
  run["perception"] = w.perception();
  run["seed"] = spec.seed;
  run["operator"] = spec.op;
  // What the operator named above plays by, every parameter resolved, so that a run of the
  // default "scripted" says its values too (null: an operator without parameters, or none).
  const BeaconOperator* op = w.beacon_operator();
  const std::string params = op != nullptr ? op->Parameters() : "";
  run["operator_params"] = params.empty() ? ordered_json(nullptr) : ordered_json::parse(params);
  run["max_time_s"] = spec.max_time_s;
  run["trajectory_s"] = spec.trajectory_s;
  run["settings"] = SettingsJson(w, m);
  run["software"] = {{"forager", FORAGER_VERSION},
                     {"mujoco", mj_versionString()},
                     {"opencv", CV_VERSION},
                     {"controller", w.controller_name()},
                     {"controller_path", w.controller_path()},
                     {"controller_abi", FORAGER_CONTROLLER_ABI_VERSION}};
  run["provenance"] = ProvenanceJson(w, spec);
  run["status"] = "running";
  return run;
}

void FinishRunJson(const World& w, const std::string& status, const std::string& failure,
                   bool stopped_by_signal, double wall_s, ordered_json* run) {
  ordered_json& r = *run;
  r["status"] = status;
  if (!failure.empty()) r["error"] = failure;
  if (stopped_by_signal) r["stopped_by"] = "signal";
  r["sim_time_s"] = w.time();
  r["wall_time_s"] = wall_s;
  r["real_time_factor"] = w.time() / std::max(wall_s, 1e-9);
  r["deposited"] = w.deposited();
  r["taken_from_source"] = w.taken_from_source();
  r["returned_to_source"] = w.returned_to_source();
  r["returned_dropped_in_arena"] = w.returned_dropped();
  r["returned_dropped_held"] = w.returned_dropped_held();
  r["returned_dropped_pushed"] = w.returned_dropped_pushed();
  r["returned_stuck_at_wall"] = w.returned_stuck();
  r["mujoco_warnings"] = MujocoWarnings().size();
  // Dormant pucks (WorldOptions::dormant_pucks): how many pucks had joints at the end, and why
  // none or no longer any was dormant if one should have been.
  r["pucks_with_joints"] = w.awake_pucks();
  r["dormant_pucks_problem"] =
      w.dormancy_problem().empty() ? ordered_json(nullptr) : ordered_json(w.dormancy_problem());
  // Where the wall time went, per control tick: over the run, and over its late part (after
  // two thirds of the target was deposited, with the pile of pucks at the nest).
  const auto per_tick = [](const TickTiming& t) {
    const double n = std::max(1, t.ticks);
    return ordered_json{{"physics", t.physics_ms / n},   {"scene_update", t.scene_update_ms / n},
                        {"render", t.render_ms / n},     {"readback", t.readback_ms / n},
                        {"resample", t.resample_ms / n}, {"geometric_sensing", t.sense_ms / n},
                        {"pixy", t.pixy_ms / n},         {"controllers", t.controller_ms / n},
                        {"world_rules", t.rules_ms / n}, {"logging", t.logging_ms / n}};
  };
  r["ms_per_tick"] = per_tick(w.timing());
  const TickTiming late = w.late_timing();
  if (late.ticks > 0) {
    r["ms_per_tick_late"] = per_tick(late);
    r["ms_per_tick_late"]["from_deposits"] = w.late_from_deposits();
    r["ms_per_tick_late"]["ticks"] = late.ticks;
  }
}

void WriteFailedRun(ResultsDir* out, ordered_json* run, const std::string& why) {
  (*run)["status"] = "failed";
  (*run)["error"] = why;
  // Make room first (a full disk), and leave nothing that could mix with the failed record.
  std::error_code ec;
  for (const char* name : kResultFiles) {
    unlink(out->Staged(name).c_str());
    if (std::strcmp(name, "run.json") != 0) unlink((out->dir() + "/" + name).c_str());
  }
  std::string error;
  if (WriteFileAtomic(out->Staged("run.json"), run->dump(2) + "\n", &error)) {
    if (out->Commit(&error)) return;
  }
  // Not even that fits: no record rather than a stale one.
  unlink((out->dir() + "/run.json").c_str());
  out->Abandon();
}

bool WriteRunResults(ResultsDir* out, ordered_json* run, RunMetrics* metrics,
                     std::string* error) {
  std::string why;
  if (!ParseEventsFile(out->Staged("events.csv"), metrics, &why)) {
    (*run)["status"] = "failed";
    (*run)["error"] = "metrics: " + why;
    *error = "metrics: " + why;
    std::string e2;
    if (!WriteFileAtomic(out->Staged("run.json"), run->dump(2) + "\n", &e2) ||
        !out->Commit(&e2)) {
      WriteFailedRun(out, run, *error + "; then " + e2);
    }
    return false;
  }
  if (!WriteFileAtomic(out->Staged("metrics.json"), MetricsToJson(*metrics).dump(2) + "\n", &why) ||
      !WriteFileAtomic(out->Staged("run.json"), run->dump(2) + "\n", &why) || !out->Commit(&why)) {
    *error = why;
    WriteFailedRun(out, run, why);
    return false;
  }
  return true;
}

}  // namespace forager
