// `forager view`, the live viewer, driven like a user would: on its own Xvfb display, keys sent
// with xdotool. Checks that each of the ten beacon keys moves its beacon in the commanded
// direction, that a recorded operator timeline replayed headless by `forager run` gives the live
// session's events.csv byte for byte, that --screenshot writes a picture of the arena, and that
// a malformed timeline is reported with its line number.
//
// The tests that need a display start their own Xvfb (-displayfd picks a free display number)
// and fail, not skip, when Xvfb or xdotool is missing (scripts/setup.sh installs both).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/process.h"

namespace forager {
namespace {

using testing::ForagerExe;
using testing::MakeTempDir;
using testing::ProcessResult;
using testing::ReadFile;
using testing::RunProcess;
using testing::WriteFile;

using Clock = std::chrono::steady_clock;

bool OnPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (access((dir + "/" + exe).c_str(), X_OK) == 0) return true;
  }
  return false;
}

// A child process running in the background; its stdout is collected line by line, its stderr
// as text.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
    int out[2], err[2];
    if (pipe(out) != 0 || pipe(err) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], 1);
      dup2(err[1], 2);
      close(out[0]);
      close(err[0]);
      int devnull = open("/dev/null", O_RDONLY);
      dup2(devnull, 0);
      for (const auto& kv : env) putenv(const_cast<char*>(kv.c_str()));
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execvp(args[0], args.data());
      _exit(127);
    }
    close(out[1]);
    close(err[1]);
    reader_ = std::thread([this, o = out[0], e = err[0]]() { Read(o, e); });
  }

  ~Child() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      Wait(10);
    }
    if (reader_.joinable()) reader_.join();
  }

  // Waits until a stdout line at index >= *from satisfies `pred`; returns it and sets *from
  // past it. Returns "" on timeout or when the child's stdout closed.
  std::string WaitLine(const std::function<bool(const std::string&)>& pred, double timeout_s,
                       size_t* from) {
    std::unique_lock<std::mutex> lock(mu_);
    auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (true) {
      for (; *from < lines_.size(); ++*from) {
        if (pred(lines_[*from])) return lines_[(*from)++];
      }
      if (closed_) return "";
      if (cv_.wait_until(lock, deadline) == std::cv_status::timeout) return "";
    }
  }

  size_t LineCount() {
    std::lock_guard<std::mutex> lock(mu_);
    return lines_.size();
  }
  std::vector<std::string> Lines() {
    std::lock_guard<std::mutex> lock(mu_);
    return lines_;
  }
  std::string Err() {
    std::lock_guard<std::mutex> lock(mu_);
    return err_;
  }

  // Waits for the exit (killing it after timeout_s): exit status, or 128 + signal.
  int Wait(double timeout_s) {
    if (reaped_) return status_;
    auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (Clock::now() > deadline) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    reaped_ = true;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (reader_.joinable()) reader_.join();
    return status_;
  }

 private:
  void Read(int out_fd, int err_fd) {
    pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
    std::string partial;
    int open_fds = 2;
    while (open_fds > 0) {
      if (poll(fds, 2, 200) <= 0) continue;
      for (int i = 0; i < 2; ++i) {
        if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP))) continue;
        char buf[8192];
        ssize_t n = read(fds[i].fd, buf, sizeof(buf));
        if (n <= 0) {
          close(fds[i].fd);
          fds[i].fd = -1;
          --open_fds;
          continue;
        }
        std::lock_guard<std::mutex> lock(mu_);
        if (i == 1) {
          err_.append(buf, static_cast<size_t>(n));
          continue;
        }
        partial.append(buf, static_cast<size_t>(n));
        size_t nl;
        while ((nl = partial.find('\n')) != std::string::npos) {
          lines_.push_back(partial.substr(0, nl));
          partial.erase(0, nl + 1);
        }
        cv_.notify_all();
      }
    }
    std::lock_guard<std::mutex> lock(mu_);
    if (!partial.empty()) lines_.push_back(partial);
    closed_ = true;
    cv_.notify_all();
  }

  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = -1;
  std::thread reader_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<std::string> lines_;
  std::string err_;
  bool closed_ = false;
};

// One Xvfb for the test program, started on first use on a display number it picks itself.
class Xvfb {
 public:
  static Xvfb& Get() {
    static Xvfb* x = new Xvfb();
    return *x;
  }
  static void Stop() {
    Xvfb& x = Get();
    if (x.pid_ > 0) {
      kill(x.pid_, SIGTERM);
      waitpid(x.pid_, nullptr, 0);
      x.pid_ = -1;
    }
  }
  const std::string& display() const { return display_; }
  const std::string& error() const { return error_; }

 private:
  Xvfb() {
    if (!OnPath("Xvfb")) {
      error_ =
          "Xvfb not found on PATH: the viewer tests need it (Debian package xvfb; "
          "scripts/setup.sh installs it)";
      return;
    }
    int fd[2];
    if (pipe(fd) != 0) {
      error_ = "pipe failed";
      return;
    }
    pid_ = fork();
    if (pid_ == 0) {
      close(fd[0]);
      int devnull = open("/dev/null", O_RDWR);
      dup2(devnull, 0);
      dup2(devnull, 1);
      dup2(devnull, 2);
      std::string fdstr = std::to_string(fd[1]);
      execlp("Xvfb", "Xvfb", "-displayfd", fdstr.c_str(), "-screen", "0", "1280x800x24",
             "-nolisten", "tcp", "-noreset", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fd[1]);
    // Xvfb writes the display number it chose, then a newline, once it accepts clients.
    std::string number;
    auto deadline = Clock::now() + std::chrono::seconds(30);
    pollfd p = {fd[0], POLLIN, 0};
    while (Clock::now() < deadline && number.find('\n') == std::string::npos) {
      if (poll(&p, 1, 200) <= 0) continue;
      char c[32];
      ssize_t n = read(fd[0], c, sizeof(c));
      if (n <= 0) break;
      number.append(c, static_cast<size_t>(n));
    }
    close(fd[0]);
    while (!number.empty() && (number.back() == '\n' || number.back() == ' ')) number.pop_back();
    if (number.empty()) {
      error_ = "Xvfb did not start (no display number from -displayfd within 30 s)";
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
      return;
    }
    display_ = ":" + number;
  }

  pid_t pid_ = -1;
  std::string display_;
  std::string error_;
};

class XvfbCleanup : public ::testing::Environment {
 public:
  void TearDown() override { Xvfb::Stop(); }
};
const auto* const kXvfbCleanup = ::testing::AddGlobalTestEnvironment(new XvfbCleanup);

// One parsed `--trace` tick line: "tick T beacon0 x y h beacon1 x y h robot0 x y h ...".
struct Tick {
  double t = -1;
  std::string t_text;
  struct Pose {
    double x = 0, y = 0, h = 0;
  };
  std::vector<Pose> beacons;
  std::vector<Pose> robots;
};

bool ParseTick(const std::string& line, Tick* tick) {
  if (line.rfind("tick ", 0) != 0) return false;
  std::stringstream ss(line.substr(5));
  ss >> tick->t_text;
  tick->t = std::stod(tick->t_text);
  tick->beacons.clear();
  tick->robots.clear();
  std::string name;
  Tick::Pose p;
  while (ss >> name >> p.x >> p.y >> p.h) {
    (name.rfind("robot", 0) == 0 ? tick->robots : tick->beacons).push_back(p);
  }
  return true;
}

// The nearest robot's distance from `beacon`, at either end of an interval.
double NearestRobot(const Tick& a, const Tick& b, int beacon) {
  double d = 1e9;
  for (const Tick* k : {&a, &b}) {
    const Tick::Pose& q = k->beacons[static_cast<size_t>(beacon)];
    for (const Tick::Pose& r : k->robots) d = std::min(d, std::hypot(r.x - q.x, r.y - q.y));
  }
  return d;
}

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

class ViewTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir("view");
    ASSERT_TRUE(Xvfb::Get().error().empty()) << Xvfb::Get().error();
    ASSERT_TRUE(OnPath("xdotool"))
        << "xdotool not found on PATH: the viewer tests need it (Debian package xdotool; "
           "scripts/setup.sh installs it)";
    env_ = {"DISPLAY=" + Xvfb::Get().display(), "EGL_PLATFORM=surfaceless"};
  }

  std::vector<std::string> ViewArgs(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {ForagerExe(), "view"};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }

  ProcessResult Xdotool(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {"/usr/bin/xdotool"};
    if (!OnPath("xdotool")) argv[0] = "xdotool";
    argv.insert(argv.end(), args.begin(), args.end());
    return RunProcess(argv, 20, env_);
  }

  // The id of the window titled `title`, focused for keyboard input; "" if it never appears.
  std::string FocusWindow(const std::string& title) {
    auto deadline = Clock::now() + std::chrono::seconds(60);
    while (Clock::now() < deadline) {
      ProcessResult r = Xdotool({"search", "--name", title});
      std::string id = r.out.substr(0, r.out.find('\n'));
      if (r.exit_code == 0 && !id.empty()) {
        Xdotool({"windowfocus", id});
        return id;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return "";
  }

  // Presses and releases `key` in the focused window and waits for the viewer to apply it at a
  // control tick; returns that tick's time text ("" on timeout).
  std::string SendKey(Child* v, const std::string& window, char key, size_t* cursor) {
    std::string prefix = "key ";
    auto is_press = [&](const std::string& l) {
      return l.rfind(prefix, 0) == 0 &&
             l.find(std::string(" ") + key + " press") != std::string::npos;
    };
    for (int attempt = 0; attempt < 3; ++attempt) {
      Xdotool({"windowfocus", window});
      Xdotool({"key", std::string(1, key)});
      std::string line = v->WaitLine(is_press, 5, cursor);
      if (!line.empty()) {
        std::stringstream ss(line.substr(prefix.size()));
        std::string t;
        ss >> t;
        return t;
      }
    }
    return "";
  }

  // The first tick at or after time `t` (waits for it); t < 0 fails.
  Tick WaitTick(Child* v, double t, size_t* cursor, double timeout_s = 60) {
    Tick tick;
    std::string line = v->WaitLine(
        [&](const std::string& l) {
          Tick k;
          return ParseTick(l, &k) && k.t >= t - 1e-12;
        },
        timeout_s, cursor);
    if (!line.empty()) ParseTick(line, &tick);
    return tick;
  }

  // The tick line whose time prints as `t_text` (the tick a key was applied at).
  Tick TickAt(Child* v, const std::string& t_text) {
    for (const std::string& l : v->Lines()) {
      Tick k;
      if (ParseTick(l, &k) && k.t_text == t_text) return k;
    }
    return Tick();
  }

  // Replays `ops` headless with `forager run` (and `extra` arguments) to `out` and expects the
  // same events.csv as `live_out`'s, byte for byte.
  void ExpectReplayIdentical(const std::string& scene, const std::string& seed,
                             const std::string& ops, const std::string& live_out,
                             const std::string& out, const std::vector<std::string>& extra = {}) {
    nlohmann::json run = nlohmann::json::parse(ReadFile(live_out + "/run.json"));
    double end = run["sim_time_s"].get<double>();
    char end_text[64];
    std::snprintf(end_text, sizeof(end_text), "%.17g", end);
    std::vector<std::string> argv = {
        ForagerExe(),      "run",        scene,    "--seed", seed, "--operator",
        "timeline:" + ops, "--max-time", end_text, "--out",  out,  "--quiet"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    ProcessResult r = RunProcess(argv, 300, {"EGL_PLATFORM=surfaceless"});
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.exit_code << "\n" << r.err;
    std::string live = ReadFile(live_out + "/events.csv");
    std::string replay = ReadFile(out + "/events.csv");
    EXPECT_GT(live.size(), 30u);
    EXPECT_EQ(live, replay) << "live " << live_out << "/events.csv differs from the replay " << out
                            << "/events.csv";
  }

  std::string dir_;
  std::vector<std::string> env_;
};

// The ten keys of thesis 5.3.1.2, each moving its beacon as commanded; then Esc quits, and the
// recorded timeline replays headless to the same events.
TEST_F(ViewTest, EachKeyMovesItsBeaconAndTheRecordingReplays) {
  const std::string title = "forager-view-test-keys";
  const std::string scene = "models/testing/split.xml";
  // HSI with empty priority lists: the beacons are in play, no robot follows them (under si the
  // world parks them out of play).
  const std::vector<std::string> unfollowed = {"--set", "forager_priority_simbot_0=", "--set",
                                               "forager_priority_simbot_1="};
  std::vector<std::string> args = {scene,   "--seed",  "5",   "--trace", "--speed",
                                   "0",     "--record", dir_ + "/ops.csv", "--out", dir_ + "/live",
                                   "--title", title,   "--width", "800",  "--height", "600"};
  args.insert(args.end(), unfollowed.begin(), unfollowed.end());
  Child v(ViewArgs(args), env_);
  size_t cursor = 0;
  ASSERT_GE(WaitTick(&v, 0, &cursor, 120).t, 0) << v.Err();
  std::string window = FocusWindow(title);
  ASSERT_FALSE(window.empty()) << "no window titled " << title;

  struct Case {
    char key;
    int beacon;
    const char* move;
  };
  const Case cases[] = {{'w', 0, "forwards"},  {'s', 0, "backwards"}, {'a', 0, "left"},
                        {'d', 0, "right"},     {'q', 0, "stop"},      {'i', 1, "forwards"},
                        {'k', 1, "backwards"}, {'j', 1, "left"},      {'l', 1, "right"},
                        {'o', 1, "stop"}};
  // The robots must not touch the beacons: following them (HSI), split.xml's robots reach
  // theirs in about 8 s and then circle it at 0.16-0.23 m, bumping it. So the swarm runs SI
  // (the beacons are in the arena and the keys drive them, the robots ignore them), and a key's
  // move is judged over a second in which no robot came within kClear of either beacon; a key
  // whose second was not clear (a wandering robot passing) is pressed again.
  constexpr double kClear = 0.3;  // m between centres: beacon and robot radii plus 0.1 m
  constexpr int kTries = 6;
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string("key ") + c.key + " (beacon " + std::to_string(c.beacon + 1) + " " +
                 c.move + ")");
    bool stop = std::string(c.move) == "stop";
    Tick a, b;
    double clear = 0;
    for (int attempt = 0; attempt < kTries; ++attempt) {
      std::string t_text = SendKey(&v, window, c.key, &cursor);
      ASSERT_FALSE(t_text.empty()) << "the viewer never applied the key\n" << v.Err();
      double t = std::stod(t_text);
      // A stop is measured once the beacon has come to rest.
      a = stop ? WaitTick(&v, t + 0.3, &cursor) : TickAt(&v, t_text);
      b = WaitTick(&v, a.t + 1.0, &cursor);
      ASSERT_GE(a.t, 0);
      ASSERT_GE(b.t, 0) << v.Err();
      ASSERT_EQ(a.beacons.size(), 2u);
      ASSERT_EQ(b.beacons.size(), 2u);
      ASSERT_EQ(a.robots.size(), 2u);
      clear = std::min(NearestRobot(a, b, 0), NearestRobot(a, b, 1));
      if (clear >= kClear) break;
    }
    ASSERT_GE(clear, kClear) << "a robot stayed by a beacon through " << kTries << " presses";
    const Tick::Pose& p0 = a.beacons[c.beacon];
    const Tick::Pose& p1 = b.beacons[c.beacon];
    double dx = p1.x - p0.x, dy = p1.y - p0.y;
    double along = dx * std::cos(p0.h) + dy * std::sin(p0.h);
    double dist = std::hypot(dx, dy);
    double turn = WrapAngle(p1.h - p0.h);
    std::string where = "from (" + std::to_string(p0.x) + ", " + std::to_string(p0.y) + ", " +
                        std::to_string(p0.h) + ") at t=" + std::to_string(a.t) + " to (" +
                        std::to_string(p1.x) + ", " + std::to_string(p1.y) + ", " +
                        std::to_string(p1.h) + ") at t=" + std::to_string(b.t);
    std::string move = c.move;
    // Straight on: a turn under 20 degrees.
    if (move == "forwards") {
      EXPECT_GT(along, 0.08) << where;
      EXPECT_LT(std::fabs(turn), 0.35) << where;
    } else if (move == "backwards") {
      EXPECT_LT(along, -0.08) << where;
      EXPECT_LT(std::fabs(turn), 0.35) << where;
    } else if (move == "left") {
      EXPECT_GT(turn, 0.3) << where;  // counter-clockwise
      EXPECT_LT(dist, 0.05) << where;
    } else if (move == "right") {
      EXPECT_LT(turn, -0.3) << where;  // clockwise
      EXPECT_LT(dist, 0.05) << where;
    } else {
      EXPECT_LT(dist, 0.01) << where;
      EXPECT_LT(std::fabs(turn), 0.02) << where;
    }
    // The other beacon is stopped (never commanded yet, or stopped by q) and stays put.
    const Tick::Pose& o0 = a.beacons[1 - c.beacon];
    const Tick::Pose& o1 = b.beacons[1 - c.beacon];
    EXPECT_LT(std::hypot(o1.x - o0.x, o1.y - o0.y), 0.02) << "the other beacon moved";
  }

  // Esc quits; the experiment is finished and saved.
  Xdotool({"windowfocus", window});
  Xdotool({"key", "Escape"});
  ASSERT_EQ(v.Wait(120), 0) << v.Err();

  // Every press and release was recorded, at the tick it was applied.
  std::vector<std::string> rows;
  {
    std::stringstream ss(ReadFile(dir_ + "/ops.csv"));
    std::string line;
    std::getline(ss, line);
    EXPECT_EQ(line, "time_s,key,action");
    while (std::getline(ss, line)) {
      if (!line.empty() && line[0] != '#') rows.push_back(line);
    }
  }
  int presses = 0, releases = 0;
  for (const auto& r : rows) {
    presses += r.find(",press") != std::string::npos;
    releases += r.find(",release") != std::string::npos;
  }
  EXPECT_GE(presses, 10);
  EXPECT_GE(releases, 10);

  ExpectReplayIdentical(scene, "5", dir_ + "/ops.csv", dir_ + "/live", dir_ + "/replay",
                        unfollowed);

  // The replay command the viewer printed and kept in run.json, run by a shell as written, its
  // --set words included, gives the same events too.
  nlohmann::json run = nlohmann::json::parse(ReadFile(dir_ + "/live/run.json"));
  std::string cmd = run["replay"].get<std::string>();
  ASSERT_EQ(cmd.rfind("forager run ", 0), 0u) << cmd;
  EXPECT_NE(cmd.find(" --set forager_priority_simbot_0= --set forager_priority_simbot_1="),
            std::string::npos)
      << cmd;
  cmd = "'" + ForagerExe() + "'" + cmd.substr(std::string("forager").size()) + " --out '" + dir_ +
        "/printed' --quiet";
  ProcessResult r = RunProcess({"/bin/sh", "-c", cmd}, 300, {"EGL_PLATFORM=surfaceless"});
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.exit_code << "\n" << cmd << "\n" << r.err;
  EXPECT_EQ(ReadFile(dir_ + "/live/events.csv"), ReadFile(dir_ + "/printed/events.csv")) << cmd;
}

// A session on the thesis arena with the scripted operator under the keyboard, ending itself at
// --max-time, keys pressed while it runs: the recording holds the scripted operator's commands
// and the keys, and its headless replay gives the same events.csv.
TEST_F(ViewTest, ScriptedAndKeyboardSessionReplaysToTheSameEvents) {
  const std::string title = "forager-view-test-replay";
  const std::string scene = "models/thesis_hsi.xml";
  Child v(ViewArgs({scene,
                    "--seed",
                    "11",
                    "--operator",
                    "scripted",
                    "--trace",
                    "--speed",
                    "2",
                    "--max-time",
                    "30",
                    "--exit-at-end",
                    "--record",
                    dir_ + "/ops.csv",
                    "--out",
                    dir_ + "/live",
                    "--title",
                    title,
                    "--width",
                    "640",
                    "--height",
                    "480"}),
          env_);
  size_t cursor = 0;
  ASSERT_GE(WaitTick(&v, 0, &cursor, 120).t, 0) << v.Err();
  std::string window = FocusWindow(title);
  ASSERT_FALSE(window.empty());
  // Keys once the scripted operator has led for a while.
  ASSERT_GE(WaitTick(&v, 4.0, &cursor).t, 0);
  int applied = 0;
  for (char key : std::string("jiqlko")) {
    if (SendKey(&v, window, key, &cursor).empty()) break;  // the session has ended
    ++applied;
  }
  EXPECT_GE(applied, 2);
  ASSERT_EQ(v.Wait(300), 0) << v.Err();
  nlohmann::json run = nlohmann::json::parse(ReadFile(dir_ + "/live/run.json"));
  EXPECT_GE(run["sim_time_s"].get<double>(), 30.0);
  EXPECT_LT(run["sim_time_s"].get<double>(), 30.01);
  EXPECT_EQ(run["operator"], "scripted+keyboard");
  // The scripted operator's first command (beacon 1 sets off at once) is in the recording.
  EXPECT_NE(ReadFile(dir_ + "/ops.csv").find("\n0.000000000,"), std::string::npos);
  ExpectReplayIdentical(scene, "11", dir_ + "/ops.csv", dir_ + "/live", dir_ + "/replay");
}

// The viewer with the scripted operator alone (no key pressed) is the headless run: same
// seed, same operator, same end time, byte-identical event logs.
TEST_F(ViewTest, ScriptedViewEqualsTheHeadlessRun) {
  const std::string scene = "models/thesis_hsi.xml";
  Child v(ViewArgs({scene, "--seed", "7", "--operator", "scripted", "--speed", "0", "--max-time",
                    "20", "--exit-at-end", "--out", dir_ + "/live", "--title",
                    "forager-view-test-equal", "--width", "320", "--height", "240"}),
          env_);
  ASSERT_EQ(v.Wait(300), 0) << v.Err();
  ProcessResult r = RunProcess({ForagerExe(), "run", scene, "--seed", "7", "--operator", "scripted",
                                "--max-time", "20", "--out", dir_ + "/headless", "--quiet"},
                               300, {"EGL_PLATFORM=surfaceless"});
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.exit_code << "\n" << r.err;
  const std::string live = ReadFile(dir_ + "/live/events.csv");
  EXPECT_GT(live.size(), 30u);
  EXPECT_EQ(live, ReadFile(dir_ + "/headless/events.csv"))
      << "forager view's events differ from forager run's (" << dir_ << ")";
  // One run.json writer: the same settings and provenance, and the same metrics.json.
  nlohmann::json lj = nlohmann::json::parse(ReadFile(dir_ + "/live/run.json"));
  nlohmann::json hj = nlohmann::json::parse(ReadFile(dir_ + "/headless/run.json"));
  EXPECT_EQ(lj["settings"], hj["settings"]);
  EXPECT_EQ(lj["provenance"], hj["provenance"]);
  EXPECT_EQ(lj["status"], hj["status"]);
  EXPECT_EQ(ReadFile(dir_ + "/live/metrics.json"), ReadFile(dir_ + "/headless/metrics.json"));
}

// A viewer run that forages its pucks is a complete result: run.json with the settings,
// metrics.json, and `forager report` averages it.
TEST_F(ViewTest, FinishedViewerRunIsACompleteResultThatReportCounts) {
  Child v(ViewArgs({"models/testing/single_forager.xml", "--seed", "5", "--speed", "0",
                    "--max-time", "300", "--exit-at-end", "--out", dir_ + "/live/run_0", "--title",
                    "forager-view-test-complete", "--width", "320", "--height", "240"}),
          env_);
  ASSERT_EQ(v.Wait(300), 0) << v.Err();
  nlohmann::json run = nlohmann::json::parse(ReadFile(dir_ + "/live/run_0/run.json"));
  EXPECT_EQ(run["status"], "complete") << run.dump(2);
  EXPECT_EQ(run["settings"]["pucks_to_forage"], 1);
  EXPECT_TRUE(run.contains("provenance"));
  EXPECT_NE(ReadFile(dir_ + "/live/run_0/metrics.json").find("total_time_min"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/live/run_0/.partial"));
  ProcessResult r =
      RunProcess({ForagerExe(), "report", dir_ + "/live", "--out", dir_ + "/rep"}, 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("si: 1 complete of 1"), std::string::npos) << r.out;
}

// --screenshot: a PNG of the window with the arena in it, then exit 0.
TEST_F(ViewTest, ScreenshotShowsTheArena) {
  std::string png = dir_ + "/shot.png";
  ProcessResult r =
      RunProcess(ViewArgs({"models/thesis_hsi.xml", "--screenshot", png, "--screenshot-after",
                           "0.5", "--out", dir_ + "/out", "--width", "1024", "--height", "640"}),
                 300, env_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << png;
  EXPECT_EQ(img.cols, 1024);
  EXPECT_EQ(img.rows, 640);
  std::set<int> colours;
  int blue = 0, grey = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      cv::Vec3b p = img.at<cv::Vec3b>(y, x);  // BGR
      colours.insert((p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3));
      if (p[0] > 120 && p[0] > p[2] + 60 && p[0] > p[1] + 30) ++blue;
      if (std::abs(p[0] - p[1]) < 12 && std::abs(p[1] - p[2]) < 12 && p[1] > 60 && p[1] < 200) {
        ++grey;
      }
    }
  }
  EXPECT_GE(colours.size(), 50u) << "the screenshot is (nearly) blank";
  // The grey floor fills much of the view; the blue bars and robots show.
  EXPECT_GT(grey, img.rows * img.cols / 5);
  EXPECT_GT(blue, 200);
}

// A malformed timeline is reported with its file and line number, exit 2, by run and by view.
TEST(ViewTimelineTest, MalformedTimelineNamesItsLine) {
  std::string dir = MakeTempDir("badtimeline");
  std::string bad = dir + "/bad.csv";
  WriteFile(bad, "time_s,key,action\n0.5,w,press\n1.0,x,press\n");
  ProcessResult r = RunProcess({ForagerExe(), "run", "models/testing/split.xml", "--operator",
                                "timeline:" + bad, "--max-time", "1", "--out", dir + "/out"},
                               120, {"EGL_PLATFORM=surfaceless"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.csv:3:"), std::string::npos) << r.err;
}

TEST_F(ViewTest, ViewReportsAMalformedTimelineToo) {
  std::string bad = dir_ + "/bad.csv";
  WriteFile(bad, "time_s,key,action\n0.5,w,press\n-1,w,press\n");
  ProcessResult r = RunProcess(ViewArgs({"models/testing/split.xml", "--operator",
                                         "timeline:" + bad, "--out", dir_ + "/out"}),
                               120, env_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.csv:3:"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace forager
