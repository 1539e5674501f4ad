// forager-bupimo's control loop (ARGoS real-robot style): sense, control, act, sleep to the tick
// rate. What the thesis' main_node did, with the controller library in the middle.
//
// A lost Zumo port pauses the loop: the wheels are commanded to 0 where possible (the Zumo's
// own watchdog stops them within 200 ms otherwise), the controller is not stepped, and every
// tick tries the port again; the loop resumes when it returns. A stop request (SIGINT, SIGTERM)
// or the end of a replay finishes the controller (experiment_end) and stops the wheels. A
// controller step that fails stops the wheels at once and ends the run the same way, with the
// controller's error in failure().
#ifndef FORAGER_BRIDGE_BUPIMO_LOOP_H_
#define FORAGER_BRIDGE_BUPIMO_LOOP_H_

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>

#include "forager/bridge/bupimo_io.h"
#include "forager/controller_loader.h"

namespace forager::bridge {

// events.csv (the simulation's format, docs/CONVENTIONS.md: header time_s,robot,event,detail,
// time %.3f, event = forager_event_name) and commands.csv (header
// time_s,left_mps,right_mps,left_zumo,right_zumo,gripper) in one output directory. Both are
// flushed every row, so a crash loses nothing already decided.
class RunLog {
 public:
  RunLog() = default;
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  // Creates dir if needed and both files with their headers. False with *error naming the file.
  bool Open(const std::string& dir, std::string* error);
  void Event(double time_s, const std::string& robot, const char* event, const char* detail);
  void Command(double time_s, double left_mps, double right_mps, int left_zumo, int right_zumo,
               int gripper);

 private:
  FILE* events_ = nullptr;
  FILE* commands_ = nullptr;
};

struct LoopOptions {
  std::string robot = "bupimo_0";
  double rate_hz = 10;
  double max_speed_mps = kDefaultMaxSpeedMps;
  bool realtime = true;  // sleep to the tick rate (false: replay as fast as possible)
};

class BupimoLoop {
 public:
  // None of the pointers is owned; all outlive the loop. recorder may be null.
  BupimoLoop(BupimoIo* io, const ControllerLibrary* library, ControllerInstance* controller,
             LoopOptions options, RunLog* log, Recorder* recorder);

  // Runs until `stop` becomes true, a replay ends or a controller step fails; then finishes
  // the controller and stops the wheels. Returns 0 on a normal end, 1 when a recording could
  // not be written or the controller failed (failure() says why).
  int Run(const std::atomic<bool>& stop);
  // Why the run ended early: "controller <path>: step failed at <t> s: <its error>"; "" if not.
  const std::string& failure() const { return failure_; }

  // Progress, readable from another thread while Run() runs.
  uint64_t ticks() const { return ticks_.load(); }      // controller steps done
  uint64_t pauses() const { return pauses_.load(); }    // times the loop paused (port lost)
  uint64_t resumes() const { return resumes_.load(); }  // times it resumed
  bool paused() const { return paused_.load(); }

 private:
  void Tick();
  void Pause();
  void LogEvents(const forager_command& cmd);

  BupimoIo* io_;
  const ControllerLibrary* library_;
  ControllerInstance* controller_;
  LoopOptions options_;
  RunLog* log_;
  Recorder* recorder_;
  double last_time_s_ = 0;
  bool recording_failed_ = false;
  std::string last_io_error_;
  std::string failure_;
  std::atomic<uint64_t> ticks_{0};
  std::atomic<uint64_t> pauses_{0};
  std::atomic<uint64_t> resumes_{0};
  std::atomic<bool> paused_{false};
};

}  // namespace forager::bridge

#endif  // FORAGER_BRIDGE_BUPIMO_LOOP_H_
