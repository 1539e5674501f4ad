// forager batch --scene A.xml [--scene B.xml ...] --runs R --out DIR: many headless runs, each
// one `forager run` child process (its own EGL context), --jobs at a time.
//
// Layout: DIR/<scene stem>/run_<k>/ holds what `forager run` writes there (run.json,
// events.csv, metrics.json) plus the child's stdout.txt and stderr.txt. DIR/batch.json
// (DIR/batch.shard-K-of-N.json with --shard) lists every run of the batch with its status; it
// is rewritten atomically after every run ends, so a batch killed at any moment leaves a valid
// index, and each run's own files are written atomically by `forager run`.
//
// Resuming: the same command again skips every finished run, whose run.json says "complete",
// or "incomplete" at its --max-time (it ran to its limit and was not stopped by a signal: the
// same seed and settings would end it the same way), and redoes (after clearing its directory)
// every other one: stopped early, failed, killed or never started.
// A resume must define the same experiment: DIR's index records the batch's settings (every
// option passed to the runs, and the SHA-256 of every scene file), and a resume with another
// value of any of them, or with a scene file whose content changed, is refused naming the
// difference; so is a complete run made with another seed or other settings (its run.json).
//
// Seeds: see batch_plan.h (a run's seed depends on --seed, the scene's stem and the run index).
//
// Threads: N processes share the machine's cores, so each child runs in one thread:
// LP_NUM_THREADS=0 (llvmpipe rasterises in the calling thread, the renderer's own default; 1
// would start one rasteriser thread beside it), OMP_NUM_THREADS=1, OPENCV_FOR_THREADS_NUM=1
// (OpenCV's parallel_for), OPENBLAS_NUM_THREADS=1 and MKL_NUM_THREADS=1, unless the variable is
// already set in the batch's environment (then the user's value is passed on). Each run.json
// records the values its run saw (provenance.environment). --jobs should not exceed the number
// of cores.
//
// Exit code: 0 every run of this batch (or shard) complete; 3 some incomplete (--max-time), none
// failed; 1 some failed or timed out; 2 bad input (options, or a scene `forager run` refused);
// 128 + signal number when stopped by SIGINT/SIGTERM/SIGHUP (children are sent SIGTERM, so they
// record themselves as incomplete, and are killed 15 s later if still running).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "batch_plan.h"
#include "command.h"
#include "files.h"
#include "forager/sha256.h"
#include "options.h"

extern char** environ;

namespace forager::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using ordered_json = nlohmann::ordered_json;

constexpr double kStopGraceS = 15;  // after SIGTERM to the children, SIGKILL
constexpr size_t kErrorTailBytes = 2000;
// Each child's thread variables, unless the batch's environment sets them.
constexpr std::pair<const char*, const char*> kThreadVars[] = {
    {"LP_NUM_THREADS", "0"},         {"OMP_NUM_THREADS", "1"}, {"OPENCV_FOR_THREADS_NUM", "1"},
    {"OPENBLAS_NUM_THREADS", "1"}, {"MKL_NUM_THREADS", "1"}};

volatile sig_atomic_t g_signal = 0;
void OnSignal(int signo) { g_signal = signo; }

struct BatchArgs {
  std::vector<std::string> scenes;
  int runs = 0;
  int jobs = 1;
  std::string seed_text = "1";
  uint64_t seed = 1;
  std::string out;
  // Passed to every run (`forager run`'s options of the same names): the experiment.
  std::optional<double> max_time;
  std::optional<int> pucks;
  std::optional<double> nest_clear_after;
  std::optional<std::string> approach;
  std::optional<std::string> controller;
  std::optional<std::string> params;
  std::optional<std::string> op;
  std::optional<double> trajectory;
  std::vector<std::string> set;  // --set KEY=VALUE, passed to every run
  std::string perception;        // --perception: a --set of forager_perception
  std::optional<double> timeout;
  std::string shard;
  std::vector<std::string> argv;  // for batch.json
};

struct RunState {
  PlannedRun plan;
  std::string path;  // DIR/<stem>/run_<k>
  // pending, running, complete, incomplete, failed, timeout, interrupted
  std::string status = "pending";
  bool skipped = false;  // finished before this batch started (complete or at --max-time)
  pid_t pid = 0;
  Clock::time_point started;
  bool timed_out = false;
  bool interrupted = false;
  int exit_code = -1;   // the child's exit status
  int term_signal = 0;  // or the signal that ended it
  double wall_s = 0;
  double sim_s = 0;
  std::string error;
};

std::string NowUtc() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::optional<ordered_json> ReadJson(const std::string& path) {
  std::string text;
  if (!ReadWholeFile(path, &text)) return std::nullopt;
  ordered_json j = ordered_json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
}

std::string FileTail(const std::string& path, size_t bytes) {
  std::string text;
  if (!ReadWholeFile(path, &text)) return "";
  if (text.size() > bytes) text = "..." + text.substr(text.size() - bytes);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

std::string LastLine(const std::string& text) {
  size_t nl = text.find_last_of('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

// The latest "t=  12.0 min" progress line of a running child's stderr, in seconds.
double LatestSimTime(const std::string& stderr_path) {
  int fd = open(stderr_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char buf[1024];
  off_t size = lseek(fd, 0, SEEK_END);
  off_t from = size > static_cast<off_t>(sizeof(buf) - 1) ? size - (sizeof(buf) - 1) : 0;
  ssize_t n = pread(fd, buf, sizeof(buf) - 1, from);
  close(fd);
  if (n <= 0) return 0;
  buf[n] = '\0';
  const char* last = nullptr;
  for (const char* p = buf; (p = std::strstr(p, "t=")) != nullptr; p += 2) last = p;
  if (last == nullptr) return 0;
  return std::atof(last + 2) * 60;
}

std::string FormatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  long t = std::lround(s);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else if (t >= 60) {
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%lds", t);
  }
  return buf;
}

class Batch {
 public:
  explicit Batch(const BatchArgs& a) : a_(a) {}
  int Run();

 private:
  void Validate();
  void LockDir();
  ordered_json Settings() const;
  void CheckResume();
  void LoadExisting();
  void Launch(RunState& r);
  void Reap(RunState& r, int wait_status);
  void RecordFailureInRunJson(RunState& r, const std::string& status, const std::string& why);
  void WriteBatchJson();
  void Progress(bool force);
  void Say(const std::string& line);
  void StopChildren();
  int Running() const;

  BatchArgs a_;
  int shard_ = 0;
  int shards_ = 1;
  std::string index_name_ = "batch.json";
  std::vector<RunState> runs_;  // this shard's slice
  std::vector<std::string> env_;
  std::set<int> bad_scenes_;
  std::string bad_scene_message_;
  bool tty_ = false;
  Clock::time_point t0_;
  Clock::time_point last_bar_;
  int to_run_ = 0;    // runs this invocation has to do
  int finished_ = 0;  // of those, ended (any status)
  double finished_sim_s_ = 0;
  std::string started_utc_;
  std::vector<std::string> scene_sha256_;  // per --scene
};

std::string Number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

void Batch::Validate() {
  a_.seed = ParseSeed("--seed", a_.seed_text);
  CheckOutDir("--out", a_.out);
  if (a_.runs < 1) throw BadInput("--runs must be at least 1, got " + std::to_string(a_.runs));
  if (a_.jobs < 1) throw BadInput("--jobs must be at least 1, got " + std::to_string(a_.jobs));
  if (a_.timeout && !(*a_.timeout > 0)) throw BadInput("--timeout must be a positive number");
  if (a_.max_time && !(*a_.max_time > 0)) throw BadInput("--max-time must be a positive number");
  if (a_.pucks && *a_.pucks < 1) throw BadInput("--pucks must be at least 1");
  if (a_.out.empty()) throw BadInput("--out: empty directory name");
  ParseSceneSet("--set", a_.set);  // the values themselves are checked by each run
  for (const auto& s : a_.scenes) {
    struct stat st {};
    if (stat(s.c_str(), &st) != 0) {
      throw BadInput("--scene " + s + ": " + std::strerror(errno));
    }
    if (!S_ISREG(st.st_mode) || access(s.c_str(), R_OK) != 0) {
      throw BadInput("--scene " + s + ": not a readable file");
    }
    std::string hex, error;
    if (!Sha256File(s, &hex, &error)) throw BadInput("--scene " + error);
    scene_sha256_.push_back(hex);
  }
  if (!a_.shard.empty()) {
    std::string error;
    if (!ParseShard(a_.shard, &shard_, &shards_, &error)) throw BadInput(error);
    index_name_ =
        "batch.shard-" + std::to_string(shard_) + "-of-" + std::to_string(shards_) + ".json";
  }
}

void Batch::LockDir() {
  std::string error;
  if (!MakeDirs(a_.out, &error)) throw BadInput("--out: " + error);
  // One batch (or shard) per directory at a time; the lock goes with the process, even on
  // SIGKILL.
  std::string lock = a_.out + "/." + index_name_ + ".lock";
  int fd = open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw BadInput("--out: cannot open " + lock + ": " + std::strerror(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    throw BadInput("--out " + a_.out + ": another forager batch is working there (" + lock +
                   " is locked)");
  }
  // fd stays open (and locked) until the process exits.
}

// What defines this batch's experiment, as batch.json records it ("settings"): every option
// passed to the runs (null: not given, the scene's or forager run's default) and each scene's
// content.
ordered_json Batch::Settings() const {
  const auto opt = [](const auto& v) { return v ? ordered_json(*v) : ordered_json(nullptr); };
  ordered_json s;
  s["max_time_s"] = opt(a_.max_time);
  s["pucks"] = opt(a_.pucks);
  s["nest_clear_after_s"] = opt(a_.nest_clear_after);
  s["approach"] = opt(a_.approach);
  s["operator"] = opt(a_.op);
  s["controller"] = opt(a_.controller);
  s["params"] = opt(a_.params);
  s["trajectory_s"] = opt(a_.trajectory);
  s["scene_set"] = ParseSceneSet("--set", a_.set);
  s["scenes"] = ordered_json::array();
  for (size_t i = 0; i < a_.scenes.size(); ++i) {
    s["scenes"].push_back(
        {{"path", a_.scenes[i]}, {"stem", SceneStem(a_.scenes[i])}, {"sha256", scene_sha256_[i]}});
  }
  return s;
}

// A resume must define the same experiment as the batch.json it finds: refused otherwise,
// naming the first setting that differs.
void Batch::CheckResume() {
  const std::string index = a_.out + "/" + index_name_;
  std::string text;
  if (!ReadWholeFile(index, &text)) return;  // a new batch
  ordered_json old = ordered_json::parse(text, nullptr, false);
  if (old.is_discarded() || !old.is_object()) {
    throw BadInput(index +
                   ": not a JSON object; cannot tell what this batch was (remove it, or "
                   "use another --out)");
  }
  const std::string advice = "; resume with the batch's own options, or use another --out";
  ordered_json now = Settings();
  // Older indexes kept a few settings at the top level and no "settings": those are compared.
  ordered_json recorded = old.contains("settings") && old["settings"].is_object()
                              ? old["settings"]
                              : ordered_json::object();
  if (recorded.empty()) {
    for (const char* key : {"max_time_s", "pucks", "nest_clear_after_s"}) {
      if (old.contains(key)) recorded[key] = old[key];
    }
  }
  static const std::pair<const char*, const char*> kFlags[] = {
      {"max_time_s", "--max-time"},
      {"pucks", "--pucks"},
      {"nest_clear_after_s", "--nest-clear-after"},
      {"approach", "--approach"},
      {"operator", "--operator"},
      {"controller", "--controller"},
      {"params", "--params"},
      {"trajectory_s", "--trajectory"},
      {"scene_set", "--set"}};
  const auto show = [](const ordered_json& v) {
    return v.is_null() ? std::string("not given") : v.dump();
  };
  // An index written before --set existed had none.
  if (!recorded.empty() && !recorded.contains("scene_set")) {
    recorded["scene_set"] = ordered_json::object();
  }
  for (const auto& [key, flag] : kFlags) {
    if (!recorded.contains(key)) continue;
    const ordered_json& was = recorded[key];
    const ordered_json& is = now[key];
    bool same =
        was == is || (was.is_number() && is.is_number() && was.get<double>() == is.get<double>());
    if (!same) {
      throw BadInput(index + ": this batch was made with " + flag + " " + show(was) +
                     ", this command has " + flag + " " + show(is) + advice);
    }
  }
  if (recorded.contains("scenes") && recorded["scenes"].is_array()) {
    for (const auto& sc : recorded["scenes"]) {
      if (!sc.is_object()) continue;
      const std::string stem = sc.value("stem", "");
      for (size_t i = 0; i < a_.scenes.size(); ++i) {
        if (SceneStem(a_.scenes[i]) != stem) continue;
        const std::string sha = sc.value("sha256", "");
        if (!sha.empty() && sha != scene_sha256_[i]) {
          throw BadInput(index + ": the scene " + stem + " of this batch (" + sc.value("path", "") +
                         ", sha256 " + sha.substr(0, 12) + "...) is not --scene " + a_.scenes[i] +
                         " (sha256 " + scene_sha256_[i].substr(0, 12) +
                         "...): another file or changed" + advice);
        }
      }
    }
  }
}

void Batch::LoadExisting() {
  for (auto& r : runs_) {
    auto run = ReadJson(r.path + "/run.json");
    if (!run) continue;
    const std::string status = run->value("status", "");
    // A number of run.json, -1 when absent or not a number.
    const auto number = [&](const char* key) {
      auto it = run->find(key);
      return it != run->end() && it->is_number() ? it->get<double>() : -1.0;
    };
    const bool at_limit = status == "incomplete" && !run->contains("stopped_by") &&
                          number("max_time_s") > 0 &&
                          number("sim_time_s") >= number("max_time_s") - 1e-6;
    if (status != "complete" && !at_limit) continue;
    const std::string kind = at_limit ? "run ended at its --max-time" : "complete run";
    uint64_t seed = run->value("seed", uint64_t{0});
    if (seed != r.plan.seed) {
      throw BadInput(r.path + "/run.json: " + kind + " with seed " + std::to_string(seed) +
                     ", but this batch gives it seed " + std::to_string(r.plan.seed) +
                     " (another --seed?); use another --out or remove that directory");
    }
    // A setting of the complete run (run.json "settings"), or `missing` when absent.
    const auto setting = [&](const char* key, double missing) {
      auto settings = run->find("settings");
      if (settings == run->end() || !settings->is_object()) return missing;
      return settings->value(key, missing);
    };
    if (a_.pucks) {
      const int pucks = static_cast<int>(setting("pucks_to_forage", -1));
      if (pucks != *a_.pucks) {
        throw BadInput(r.path + "/run.json: " + kind + " with " + std::to_string(pucks) +
                       " pucks to forage, but --pucks is " + std::to_string(*a_.pucks) +
                       "; use another --out or remove that directory");
      }
    }
    if (a_.nest_clear_after) {
      const double clear = setting("nest_clear_after_s", -1);
      if (clear != *a_.nest_clear_after) {
        throw BadInput(r.path + "/run.json: " + kind + " with nest_clear_after_s " +
                       std::to_string(clear) + ", but --nest-clear-after is " +
                       std::to_string(*a_.nest_clear_after) +
                       "; use another --out or remove that directory");
      }
    }
    const auto refuse = [&](const std::string& what) {
      throw BadInput(r.path + "/run.json: " + kind + " " + what +
                     "; use another --out or remove that directory");
    };
    const auto text_at = [&](const char* key) {
      auto it = run->find(key);
      return it != run->end() && it->is_string() ? it->get<std::string>() : std::string();
    };
    if (a_.approach && text_at("approach") != *a_.approach) {
      refuse("with approach '" + text_at("approach") + "', but --approach is " + *a_.approach);
    }
    if (a_.op && text_at("operator") != *a_.op) {
      refuse("with operator '" + text_at("operator") + "', but --operator is " + *a_.op);
    }
    if (a_.trajectory) {
      auto it = run->find("trajectory_s");
      double t = it != run->end() && it->is_number() ? it->get<double>() : 0;
      if (t != *a_.trajectory) {
        refuse("with trajectory_s " + Number(t) + ", but --trajectory is " +
               Number(*a_.trajectory));
      }
    }
    {
      // --set: the run's settings.scene_set ({} when it has none) must be this batch's.
      ordered_json want = ordered_json::object(), had = ordered_json::object();
      for (const auto& [key, value] : ParseSceneSet("--set", a_.set)) want[key] = value;
      auto settings = run->find("settings");
      if (settings != run->end() && settings->is_object() && settings->contains("scene_set")) {
        had = (*settings)["scene_set"];
      }
      if (had != want) refuse("with --set " + had.dump() + ", but this batch has " + want.dump());
    }
    if (a_.max_time) {
      const double t = number("max_time_s");
      if (t != *a_.max_time) {
        refuse("with max_time_s " + Number(t) + ", but --max-time is " + Number(*a_.max_time));
      }
    }
    auto prov = run->find("provenance");
    if (prov != run->end() && prov->is_object()) {
      auto sha = prov->find("scene_sha256");
      const std::string& want = scene_sha256_[static_cast<size_t>(r.plan.scene_index)];
      if (sha != prov->end() && sha->is_string() && *sha != want) {
        refuse("of a scene with sha256 " + sha->get<std::string>().substr(0, 12) +
               "..., but --scene " + r.plan.scene + " has sha256 " + want.substr(0, 12) + "...");
      }
      auto lib = prov->find("controller_sha256");
      if (a_.controller && lib != prov->end() && lib->is_string()) {
        std::string hex, error;
        if (Sha256File(*a_.controller, &hex, &error) && hex != *lib) {
          refuse("made with another controller library (sha256 " +
                 lib->get<std::string>().substr(0, 12) + "...) than --controller " +
                 *a_.controller + " (sha256 " + hex.substr(0, 12) + "...)");
        }
      }
      // Every file the run read (includes, parameters, operator file) must be unchanged.
      const std::vector<std::string> changed = ChangedProvenanceFiles(*prov);
      if (!changed.empty()) refuse("whose " + changed.front());
    }
    r.status = status;
    r.skipped = true;
    r.sim_s = run->value("sim_time_s", 0.0);
    r.wall_s = run->value("wall_time_s", 0.0);
  }
}

int Batch::Running() const {
  int n = 0;
  for (const auto& r : runs_) n += r.status == "running";
  return n;
}

void Batch::Launch(RunState& r) {
  std::error_code ec;
  fs::remove_all(r.path, ec);
  if (ec) throw std::runtime_error("cannot clear " + r.path + ": " + ec.message());
  std::string error;
  if (!MakeDirs(r.path, &error)) throw std::runtime_error(error);

  std::vector<std::string> args = {
      "forager", "run", r.plan.scene, "--seed", std::to_string(r.plan.seed), "--out", r.path};
  if (a_.max_time) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.17g", *a_.max_time);
    args.insert(args.end(), {"--max-time", buf});
  }
  if (a_.pucks) args.insert(args.end(), {"--pucks", std::to_string(*a_.pucks)});
  if (a_.nest_clear_after)
    args.insert(args.end(), {"--nest-clear-after", Number(*a_.nest_clear_after)});
  if (a_.approach) args.insert(args.end(), {"--approach", *a_.approach});
  if (a_.controller) args.insert(args.end(), {"--controller", *a_.controller});
  if (a_.params) args.insert(args.end(), {"--params", *a_.params});
  if (a_.op) args.insert(args.end(), {"--operator", *a_.op});
  if (a_.trajectory) args.insert(args.end(), {"--trajectory", Number(*a_.trajectory)});
  for (const auto& kv : a_.set) args.insert(args.end(), {"--set", kv});
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (auto& s : env_) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::string out_path = r.path + "/stdout.txt";
  std::string err_path = r.path + "/stderr.txt";

  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Child: own process group (a --timeout kill takes everything it started), dies with the
    // batch (a SIGKILLed batch leaves no orphan writing into a directory the rerun clears).
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    signal(SIGPIPE, SIG_DFL);  // ignored in the batch; an ignored signal survives exec
    int in = open("/dev/null", O_RDONLY);
    int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) _exit(127);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    execve("/proc/self/exe", argv.data(), envp.data());
    const char msg[] = "forager batch: cannot execute /proc/self/exe\n";
    ssize_t ignored = write(2, msg, sizeof(msg) - 1);
    (void)ignored;
    _exit(127);
  }
  setpgid(pid, pid);  // also here, so that the group exists before any kill
  r.pid = pid;
  r.started = Clock::now();
  r.status = "running";
  r.timed_out = false;
  r.interrupted = false;
}

void Batch::RecordFailureInRunJson(RunState& r, const std::string& status, const std::string& why) {
  // The run's own record must not keep saying "running" (or be missing) once the batch knows
  // it ended: rewrite it with the outcome, keeping whatever `forager run` wrote.
  std::string path = r.path + "/run.json";
  auto run = ReadJson(path);
  ordered_json j = run ? *run : ordered_json::object();
  if (!run) {
    j["scene"] = r.plan.scene;
    j["seed"] = r.plan.seed;
  }
  j["status"] = status;
  j["error"] = why;
  j["batch"] = {{"status", r.status},
                {"exit_code", r.exit_code},
                {"signal", r.term_signal},
                {"wall_time_s", r.wall_s}};
  std::string error;
  if (!WriteFileAtomic(path, j.dump(2) + "\n", &error)) Say("forager batch: " + error);
}

void Batch::Reap(RunState& r, int wait_status) {
  r.pid = 0;
  r.wall_s = std::chrono::duration<double>(Clock::now() - r.started).count();
  // What a killed child was still writing (forager run stages its results there).
  std::error_code staging_ec;
  fs::remove_all(r.path + "/.partial", staging_ec);
  if (WIFEXITED(wait_status)) {
    r.exit_code = WEXITSTATUS(wait_status);
  } else if (WIFSIGNALED(wait_status)) {
    r.term_signal = WTERMSIG(wait_status);
  }
  auto run = ReadJson(r.path + "/run.json");
  std::string run_status = run ? run->value("status", "") : "";
  if (run) r.sim_s = run->value("sim_time_s", 0.0);
  std::string err_tail = FileTail(r.path + "/stderr.txt", kErrorTailBytes);

  if (r.timed_out) {
    r.status = "timeout";
    char why[160];
    std::snprintf(why, sizeof(why), "killed by forager batch after --timeout %g s wall",
                  *a_.timeout);
    r.error = std::string(why) + (err_tail.empty() ? "" : "; its stderr: " + err_tail);
    if (r.sim_s == 0) r.sim_s = LatestSimTime(r.path + "/stderr.txt");
    RecordFailureInRunJson(r, "failed", r.error);
  } else if (r.exit_code == 0 && run_status == "complete") {
    r.status = "complete";
  } else if (r.interrupted) {
    r.status = "interrupted";
    r.error = "stopped by a signal to forager batch";
    if (run_status != "incomplete") RecordFailureInRunJson(r, "incomplete", r.error);
  } else if (r.exit_code == 3 && run_status == "incomplete") {
    r.status = "incomplete";
  } else {
    r.status = "failed";
    std::string how = r.term_signal != 0 ? "killed by signal " + std::to_string(r.term_signal) +
                                               " (" + strsignal(r.term_signal) + ")"
                                         : "exit code " + std::to_string(r.exit_code);
    r.error = how + (err_tail.empty() ? "" : ": " + err_tail);
    if (run_status != "failed") RecordFailureInRunJson(r, "failed", r.error);
    if (r.exit_code == kExitBadInput && !bad_scenes_.count(r.plan.scene_index)) {
      // `forager run` refused the scene or an option: every other run of it would too.
      bad_scenes_.insert(r.plan.scene_index);
      bad_scene_message_ += r.plan.scene + ": forager run refused it: " + LastLine(err_tail) + "\n";
    }
  }
  ++finished_;
  finished_sim_s_ += r.sim_s;

  char line[512];
  std::snprintf(line, sizeof(line), "[%d/%d] %s (seed %llu): %s in %.1f s wall, %.2f sim-min",
                finished_, to_run_, r.plan.dir.c_str(),
                static_cast<unsigned long long>(r.plan.seed), r.status.c_str(), r.wall_s,
                r.sim_s / 60);
  std::string msg = line;
  if (r.status != "complete" && r.status != "incomplete" && !r.error.empty()) {
    msg += " -- " + (r.status == "timeout" ? r.error.substr(0, r.error.find("; its stderr"))
                                           : LastLine(r.error));
  }
  Say(msg);
  WriteBatchJson();
}

void Batch::WriteBatchJson() {
  ordered_json j;
  j["format"] = "forager-batch/1";
  j["command"] = a_.argv;
  j["started_utc"] = started_utc_;
  j["updated_utc"] = NowUtc();
  j["seed"] = a_.seed;
  j["seed_derivation"] =
      "seed = SplitMix64(SplitMix64(S ^ FNV1a64(scene stem)) + run index) >> 11 (cli/batch_plan.h)";
  j["runs_per_scene"] = a_.runs;
  j["jobs"] = a_.jobs;
  j["settings"] = Settings();
  j["timeout_s"] = a_.timeout ? ordered_json(*a_.timeout) : ordered_json(nullptr);
  j["shard"] = a_.shard.empty() ? ordered_json(nullptr)
                                : ordered_json({{"index", shard_}, {"count", shards_}});
  ordered_json counts;
  for (const char* s :
       {"complete", "incomplete", "failed", "timeout", "interrupted", "running", "pending"}) {
    counts[s] = 0;
  }
  for (const auto& r : runs_) counts[r.status] = counts[r.status].get<int>() + 1;
  j["counts"] = counts;
  j["runs"] = ordered_json::array();
  for (const auto& r : runs_) {
    ordered_json e;
    e["scene"] = r.plan.scene;
    e["stem"] = r.plan.stem;
    e["run"] = r.plan.run_index;
    e["seed"] = r.plan.seed;
    e["dir"] = r.plan.dir;
    e["status"] = r.status;
    if (r.skipped) e["skipped"] = true;  // finished before this invocation
    if (r.status == "running") e["pid"] = r.pid;
    if (r.status != "pending" && r.status != "running") {
      e["wall_time_s"] = r.wall_s;
      e["sim_time_s"] = r.sim_s;
    }
    if (!r.skipped && r.status != "pending" && r.status != "running") {
      e["exit_code"] = r.exit_code;
      if (r.term_signal != 0) e["signal"] = r.term_signal;
    }
    if (!r.error.empty()) e["error"] = r.error;
    j["runs"].push_back(std::move(e));
  }
  std::string error;
  if (!WriteFileAtomic(a_.out + "/" + index_name_, j.dump(2) + "\n", &error)) {
    Say("forager batch: " + error);
  }
}

void Batch::Say(const std::string& line) {
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s\n", line.c_str());
    Progress(true);
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void Batch::Progress(bool force) {
  if (!tty_) return;
  auto now = Clock::now();
  if (!force && now - last_bar_ < std::chrono::milliseconds(500)) return;
  last_bar_ = now;
  int done = 0, failed = 0, running = 0;
  double sim_s = finished_sim_s_;
  for (const auto& r : runs_) {
    if (r.skipped) continue;
    if (r.status == "running") {
      ++running;
      sim_s += LatestSimTime(r.path + "/stderr.txt");
    } else if (r.status != "pending") {
      ++done;
      if (r.status == "failed" || r.status == "timeout") ++failed;
    }
  }
  double wall = std::chrono::duration<double>(now - t0_).count();
  double rate = wall > 0 ? sim_s / wall : 0;  // sim-min per wall-min
  double eta = done > 0 ? wall / done * (to_run_ - done) : NAN;
  constexpr int kWidth = 24;
  int filled = to_run_ > 0 ? done * kWidth / to_run_ : kWidth;
  std::string bar(static_cast<size_t>(filled), '#');
  bar += std::string(static_cast<size_t>(kWidth - filled), '-');
  std::fprintf(stderr,
               "\r\033[K[%s] %d/%d done  %d failed  %d running  |  %.2f sim-min/wall-min  |  "
               "ETA %s",
               bar.c_str(), done, to_run_, failed, running, rate, FormatDuration(eta).c_str());
  std::fflush(stderr);
}

void Batch::StopChildren() {
  for (auto& r : runs_) {
    if (r.status == "running" && r.pid > 0) {
      r.interrupted = true;
      kill(-r.pid, SIGTERM);
    }
  }
  auto deadline = Clock::now() + std::chrono::duration<double>(kStopGraceS);
  bool killed = false;
  while (Running() > 0) {
    int ws = 0;
    pid_t pid = waitpid(-1, &ws, WNOHANG);
    if (pid > 0) {
      for (auto& r : runs_) {
        if (r.pid == pid) Reap(r, ws);
      }
      continue;
    }
    if (!killed && Clock::now() > deadline) {
      for (auto& r : runs_) {
        if (r.status == "running" && r.pid > 0) kill(-r.pid, SIGKILL);
      }
      killed = true;
    }
    poll(nullptr, 0, 50);
  }
}

int Batch::Run() {
  Validate();
  std::vector<PlannedRun> plan;
  std::string error;
  if (!PlanRuns(a_.scenes, a_.runs, a_.seed, &plan, &error)) throw BadInput(error);
  LockDir();
  CheckResume();
  Range slice = ShardRange(static_cast<int>(plan.size()), shard_, shards_);
  for (int i = slice.begin; i < slice.end; ++i) {
    RunState r;
    r.plan = plan[static_cast<size_t>(i)];
    r.path = a_.out + "/" + r.plan.dir;
    runs_.push_back(std::move(r));
  }
  LoadExisting();

  for (char** e = environ; *e != nullptr; ++e) env_.emplace_back(*e);
  for (const auto& [var, value] : kThreadVars) {
    if (std::getenv(var) == nullptr) env_.push_back(std::string(var) + "=" + value);
  }

  tty_ = isatty(STDERR_FILENO) == 1;
  started_utc_ = NowUtc();
  t0_ = Clock::now();
  for (const auto& r : runs_) to_run_ += !r.skipped;
  int skipped = static_cast<int>(runs_.size()) - to_run_;
  {
    char line[512];
    std::snprintf(line, sizeof(line),
                  "forager batch: %zu runs (%zu scenes x %d)%s, %d already done, %d to run, "
                  "%d at a time, in %s",
                  plan.size(), a_.scenes.size(), a_.runs,
                  a_.shard.empty()
                      ? ""
                      : (", shard " + a_.shard + ": " + std::to_string(runs_.size())).c_str(),
                  skipped, to_run_, a_.jobs, a_.out.c_str());
    std::fprintf(stderr, "%s\n", line);
  }
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (cores > 0 && a_.jobs > cores) {
    std::fprintf(stderr,
                 "forager batch: note: --jobs %d on %ld cores; runs will share cores and each "
                 "take longer\n",
                 a_.jobs, cores);
  }
  WriteBatchJson();

  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a closed log pipe must not kill the batch (and its runs)

  size_t next = 0;
  while (!g_signal) {
    // Start runs up to --jobs.
    while (Running() < a_.jobs && next < runs_.size()) {
      RunState& r = runs_[next++];
      if (r.status != "pending") continue;
      if (bad_scenes_.count(r.plan.scene_index)) continue;
      Launch(r);
      WriteBatchJson();
    }
    if (Running() == 0) break;
    int ws = 0;
    pid_t pid = waitpid(-1, &ws, WNOHANG);
    if (pid > 0) {
      for (auto& r : runs_) {
        if (r.pid == pid && r.status == "running") Reap(r, ws);
      }
      continue;
    }
    if (a_.timeout) {
      for (auto& r : runs_) {
        if (r.status == "running" && !r.timed_out &&
            std::chrono::duration<double>(Clock::now() - r.started).count() > *a_.timeout) {
          r.timed_out = true;
          kill(-r.pid, SIGKILL);
        }
      }
    }
    Progress(false);
    poll(nullptr, 0, 100);
  }
  int stopped_by = g_signal;
  if (stopped_by) {
    Say(std::string("forager batch: ") + strsignal(stopped_by) +
        ": stopping the running runs (they record themselves as incomplete)");
    StopChildren();
  }
  WriteBatchJson();
  if (tty_) std::fprintf(stderr, "\r\033[K");

  double wall = std::chrono::duration<double>(Clock::now() - t0_).count();
  int counts[5] = {0, 0, 0, 0, 0};  // complete, incomplete, failed+timeout, interrupted, pending
  for (const auto& r : runs_) {
    if (r.status == "complete")
      ++counts[0];
    else if (r.status == "incomplete")
      ++counts[1];
    else if (r.status == "failed" || r.status == "timeout")
      ++counts[2];
    else if (r.status == "interrupted")
      ++counts[3];
    else
      ++counts[4];
  }
  std::printf(
      "batch %s: %d complete (%d already before), %d incomplete, %d failed, "
      "%d interrupted, %d not run; index %s/%s\n",
      a_.out.c_str(), counts[0], skipped, counts[1], counts[2], counts[3], counts[4],
      a_.out.c_str(), index_name_.c_str());
  double hours = wall / 3600;
  std::printf("%d runs in %.1f s wall: %.2f runs/hour, %.3f sim-min per wall-min\n", finished_,
              wall, hours > 0 ? finished_ / hours : 0.0, wall > 0 ? finished_sim_s_ / wall : 0.0);
  std::fflush(stdout);

  if (stopped_by) return 128 + stopped_by;
  if (!bad_scenes_.empty()) {
    std::fprintf(stderr, "forager batch: %s", bad_scene_message_.c_str());
    return kExitBadInput;
  }
  if (counts[2] > 0) return kExitFailure;
  if (counts[1] > 0) return 3;
  return kExitOk;
}

Registrar reg(
    "batch", "Run many experiments (each a `forager run` child process) in parallel, resumably",
    [](CLI::App& sub) -> Action {
      auto a = std::make_shared<BatchArgs>();
      sub.add_option("--scene", a->scenes,
                     "MJCF scene; repeat for several (runs go to DIR/<scene stem>/run_<k>/)")
          ->required();
      sub.add_option("--runs", a->runs, "Runs per scene")->required();
      sub.add_option("--jobs", a->jobs, "Runs at a time (at most the number of cores)")
          ->capture_default_str();
      sub.add_option("--seed", a->seed_text,
                     "Base seed S; run k of scene X gets SplitMix64(SplitMix64(S ^ "
                     "FNV1a64(X's stem)) + k) >> 11")
          ->check(SeedValue())
          ->capture_default_str();
      sub.add_option("--out", a->out, "Batch directory")->required();
      sub.add_option("--max-time", a->max_time,
                     "Passed to every run: stop it (incomplete) after this many simulated s")
          ->check(FiniteNumber());
      sub.add_option("--pucks", a->pucks, "Passed to every run: pucks to forage");
      sub.add_option("--nest-clear-after", a->nest_clear_after,
                     "Passed to every run: seconds after a deposit that the puck leaves the arena")
          ->check(FiniteNumber())
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--approach", a->approach, "Passed to every run: si (beacons parked out of play) or hsi")
          ->check(CLI::IsMember({"si", "hsi"}));
      sub.add_option("--controller", a->controller, "Passed to every run: the controller library");
      sub.add_option("--params", a->params,
                     "Passed to every run: the controller parameter file (default: each "
                     "scene's forager_params)");
      sub.add_option("--operator", a->op,
                     "Passed to every run: scripted, scripted:PARAMS.json, none or timeline:FILE");
      sub.add_option("--trajectory", a->trajectory,
                     "Passed to every run: write trajectory.csv every this many simulated s")
          ->check(FiniteNumber())
          ->check(CLI::PositiveNumber);
      sub.add_option("--set", a->set,
                     "Passed to every run: KEY=VALUE, the scene's <custom> field KEY replaced "
                     "or added; repeat for several")
          ->take_all()
          ->allow_extra_args(false);
      AddPerceptionOption(sub, &a->perception);
      sub.add_option("--timeout", a->timeout,
                     "Kill a run (recorded as failed: timeout) after this many wall seconds")
          ->check(FiniteNumber());
      sub.add_option("--shard", a->shard,
                     "K/N: do only the K-th (from 0) of N equal slices of the (scene, run) "
                     "list, e.g. K=$SLURM_ARRAY_TASK_ID");
      return [a]() {
        ApplyPerception(a->perception, &a->set);
        a->argv.clear();
        std::string cmdline;
        if (ReadWholeFile("/proc/self/cmdline", &cmdline)) {
          size_t begin = 0;
          for (size_t i = 0; i < cmdline.size(); ++i) {
            if (cmdline[i] == '\0') {
              a->argv.push_back(cmdline.substr(begin, i - begin));
              begin = i + 1;
            }
          }
        }
        return Batch(*a).Run();
      };
    });

}  // namespace
}  // namespace forager::cli
