// Test doubles for the bridge tests: real pseudo-terminals, a "Zumo" that runs the firmware core
// on the pty's master side in a thread, recordings drawn with OpenCV, child processes.
#ifndef FORAGER_TESTS_BRIDGE_BRIDGE_TEST_UTIL_H_
#define FORAGER_TESTS_BRIDGE_BRIDGE_TEST_UTIL_H_

#include <sys/types.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "forager/zumo_firmware_core.h"

namespace forager::bridge::testing {

// A fresh temporary directory (removed with its contents on destruction).
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A pseudo-terminal pair (posix_openpt / grantpt / unlockpt / ptsname), raw mode. The bridge
// opens slave_path() as it would /dev/serial0; the test talks through master().
class PtyPair {
 public:
  PtyPair();  // fails the test (ADD_FAILURE) when no pty can be made
  ~PtyPair();
  int master() const { return master_; }
  const std::string& slave_path() const { return slave_path_; }
  void CloseMaster();

 private:
  int master_ = -1;
  std::string slave_path_;
};

// Points `link` at `target`, atomically replacing what it pointed at (a USB serial device
// re-appearing under the same udev name).
void PointSymlink(const std::string& link, const std::string& target);

// Runs zumo::FirmwareCore on a pty master in a thread: decodes the host's frames, "drives"
// motors, answers heartbeats and sends proximity frames every 50 ms. Optionally sends garbage.
class FakeZumo {
 public:
  explicit FakeZumo(int master_fd, std::array<uint8_t, 4> proximity = {0, 3, 6, 1});
  ~FakeZumo();  // stops the thread
  void Stop();

  // Bytes to send up the line before the next proximity frame (line noise).
  void InjectGarbage(const std::vector<uint8_t>& bytes);

  // Everything the host sent, and the wheel commands decoded from it, in order.
  std::vector<uint8_t> received() const;
  std::vector<zumo::WheelSpeedsMessage> commands() const;
  size_t num_commands() const;
  // The motor speeds the firmware applies now.
  int16_t left() const { return left_.load(); }
  int16_t right() const { return right_.load(); }
  uint32_t host_heartbeats() const { return heartbeats_.load(); }
  // Host frames the firmware core dropped as stale (sequence number not newer).
  uint32_t stale_frames() const { return stale_.load(); }

 private:
  void Run();

  int fd_;
  std::array<uint8_t, 4> proximity_;
  std::atomic<bool> stop_{false};
  std::atomic<int16_t> left_{0};
  std::atomic<int16_t> right_{0};
  std::atomic<uint32_t> heartbeats_{0};
  std::atomic<uint32_t> stale_{0};
  mutable std::mutex mu_;
  std::vector<uint8_t> received_;
  std::vector<zumo::WheelSpeedsMessage> commands_;
  std::vector<uint8_t> garbage_;
  std::thread thread_;
};

// Polls `done` every 5 ms for at most timeout_s; returns its last value.
bool WaitFor(const std::function<bool()>& done, double timeout_s);

// Writes a recording of n ticks at 10 Hz into dir: 1024x768 doughnut-like frames drawn with
// OpenCV (a grey annulus, a green puck, a black wall arc), proximity and Pixy readings.
void MakeRecording(const std::string& dir, int n);

// Writes a text file.
void WriteText(const std::string& path, const std::string& text);
std::string ReadText(const std::string& path);
std::vector<std::string> ReadLines(const std::string& path);

// A child process.
pid_t Spawn(const std::vector<std::string>& argv, const std::string& stderr_path);
// Waits at most timeout_s; returns the exit code, 128 + signal, or -1 on timeout (then kills).
int WaitExit(pid_t pid, double timeout_s);

// The wheel-speed frames in a byte stream, in order.
std::vector<zumo::WheelSpeedsMessage> DecodeWheelFrames(const std::vector<uint8_t>& bytes);

}  // namespace forager::bridge::testing

#endif  // FORAGER_TESTS_BRIDGE_BRIDGE_TEST_UTIL_H_
