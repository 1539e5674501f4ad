#include "bridge_test_util.h"

#include <errno.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "forager/text_file.h"

extern char** environ;

namespace forager::bridge::testing {

TempDir::TempDir(const std::string& tag) {
  std::string pattern = (std::filesystem::temp_directory_path() / ("forager_" + tag + "_XXXXXX"));
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (mkdtemp(buf.data()) == nullptr) ADD_FAILURE() << "mkdtemp " << pattern;
  path_ = buf.data();
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

PtyPair::PtyPair() {
  master_ = posix_openpt(O_RDWR | O_NOCTTY);
  if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) {
    ADD_FAILURE() << "cannot create a pseudo-terminal: " << std::strerror(errno);
    return;
  }
  const char* name = ptsname(master_);
  slave_path_ = name != nullptr ? name : "";
  // Master and slave share one termios: make it raw so nothing is echoed or translated even
  // before the bridge opens the slave.
  termios tio;
  if (tcgetattr(master_, &tio) == 0) {
    cfmakeraw(&tio);
    tcsetattr(master_, TCSANOW, &tio);
  }
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
}

PtyPair::~PtyPair() { CloseMaster(); }

void PtyPair::CloseMaster() {
  if (master_ >= 0) close(master_);
  master_ = -1;
}

void PointSymlink(const std::string& link, const std::string& target) {
  const std::string tmp = link + ".tmp";
  unlink(tmp.c_str());
  if (symlink(target.c_str(), tmp.c_str()) != 0 || rename(tmp.c_str(), link.c_str()) != 0) {
    ADD_FAILURE() << "cannot point " << link << " at " << target << ": " << std::strerror(errno);
  }
}

namespace {
uint32_t NowMs() {
  return static_cast<uint32_t>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                   std::chrono::steady_clock::now().time_since_epoch())
                                   .count());
}
}  // namespace

FakeZumo::FakeZumo(int master_fd, std::array<uint8_t, 4> proximity)
    : fd_(master_fd), proximity_(proximity), thread_([this] { Run(); }) {}

FakeZumo::~FakeZumo() { Stop(); }

void FakeZumo::Stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void FakeZumo::InjectGarbage(const std::vector<uint8_t>& bytes) {
  std::lock_guard<std::mutex> lock(mu_);
  garbage_.insert(garbage_.end(), bytes.begin(), bytes.end());
}

std::vector<uint8_t> FakeZumo::received() const {
  std::lock_guard<std::mutex> lock(mu_);
  return received_;
}

std::vector<zumo::WheelSpeedsMessage> FakeZumo::commands() const {
  std::lock_guard<std::mutex> lock(mu_);
  return commands_;
}

size_t FakeZumo::num_commands() const {
  std::lock_guard<std::mutex> lock(mu_);
  return commands_.size();
}

void FakeZumo::Run() {
  zumo::FirmwareCore core;
  zumo::Decoder spy;  // a second decoder, to record the commands in order
  uint32_t heartbeats_seen = 0;
  while (!stop_.load()) {
    pollfd p = {fd_, POLLIN, 0};
    poll(&p, 1, 5);
    uint8_t buf[256];
    ssize_t k = read(fd_, buf, sizeof(buf));
    const uint32_t now = NowMs();
    if (k > 0) {
      core.Feed(buf, static_cast<size_t>(k), now);
      std::lock_guard<std::mutex> lock(mu_);
      received_.insert(received_.end(), buf, buf + k);
      spy.Feed(buf, static_cast<size_t>(k), [&](const zumo::Frame& f) {
        zumo::WheelSpeedsMessage m;
        if (zumo::DecodeWheelSpeeds(f, &m)) commands_.push_back(m);
        if (f.type == zumo::kHeartbeat) ++heartbeats_seen;
      });
      heartbeats_.store(heartbeats_seen);
    } else if (k < 0 && errno == EIO) {
      // No slave open (the host closed it): wait for it to come back.
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    core.Tick(now);
    left_.store(core.left_speed());
    stale_.store(core.stale_frames());
    right_.store(core.right_speed());
    uint8_t frame[zumo::kMaxFrameSize];
    size_t n = core.TakeHeartbeatReply(now, frame);
    if (n > 0 && write(fd_, frame, n) < 0) continue;
    if (core.ProximityDue(now)) {
      std::vector<uint8_t> garbage;
      {
        std::lock_guard<std::mutex> lock(mu_);
        garbage.swap(garbage_);
      }
      if (!garbage.empty() && write(fd_, garbage.data(), garbage.size()) < 0) continue;
      n = core.EncodeProximityFrame(proximity_.data(), frame);
      if (write(fd_, frame, n) < 0) continue;
    }
  }
}

bool WaitFor(const std::function<bool()>& done, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

void MakeRecording(const std::string& dir, int n) {
  std::filesystem::create_directories(dir + "/frames");
  std::ofstream readings(dir + "/readings.jsonl");
  for (int i = 0; i < n; ++i) {
    cv::Mat img(768, 1024, CV_8UC3, cv::Scalar(40, 40, 40));
    const cv::Point centre(512, 384);
    cv::circle(img, centre, 370, cv::Scalar(170, 170, 170), cv::FILLED);  // the mirror
    cv::circle(img, centre, 100, cv::Scalar(20, 20, 20), cv::FILLED);     // the robot itself
    // A green puck drifting round the doughnut, a black wall arc.
    const double a = 0.3 * i;
    cv::circle(img,
               centre + cv::Point(static_cast<int>(220 * std::cos(a)),
                                  static_cast<int>(-220 * std::sin(a))),
               18, cv::Scalar(40, 200, 40), cv::FILLED);
    cv::ellipse(img, centre, cv::Size(340, 340), 0, 200, 240, cv::Scalar(0, 0, 0), 30);
    char name[32];
    std::snprintf(name, sizeof(name), "frames/%06d.png", i);
    cv::imwrite(dir + "/" + name, img);
    const int front = i >= n - 3 ? 6 : 0;  // a puck in the gripper at the end
    readings << "{\"t\": " << 0.1 * i << ", \"frame\": \"" << name << "\", \"proximity\": [0, "
             << front << ", " << front << ", 1], \"pixy\": [[1, " << 100 + i
             << ", 150, 30, 20]]}\n";
  }
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// The file's text, "" when it cannot be read (forager::ReadTextFile).
std::string ReadText(const std::string& path) {
  std::string text, error;
  return forager::ReadTextFile(path, &text, &error) ? text : "";
}

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

pid_t Spawn(const std::vector<std::string>& argv, const std::string& stderr_path) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  pid_t pid = -1;
  if (posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

int WaitExit(pid_t pid, double timeout_s) {
  int status = 0;
  const bool done = WaitFor([&] { return waitpid(pid, &status, WNOHANG) == pid; }, timeout_s);
  if (!done) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::vector<zumo::WheelSpeedsMessage> DecodeWheelFrames(const std::vector<uint8_t>& bytes) {
  std::vector<zumo::WheelSpeedsMessage> out;
  zumo::Decoder d;
  d.Feed(bytes.data(), bytes.size(), [&](const zumo::Frame& f) {
    zumo::WheelSpeedsMessage m;
    if (zumo::DecodeWheelSpeeds(f, &m)) out.push_back(m);
  });
  return out;
}

}  // namespace forager::bridge::testing
