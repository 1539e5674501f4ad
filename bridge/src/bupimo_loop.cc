#include "forager/bridge/bupimo_loop.h"

#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "forager/csv.h"

namespace forager::bridge {
namespace {

const char* GripperName(int gripper) {
  return gripper == FORAGER_GRIPPER_OPEN    ? "open"
         : gripper == FORAGER_GRIPPER_CLOSE ? "close"
                                            : "keep";
}

}  // namespace

// ---- RunLog ----

RunLog::~RunLog() {
  if (events_ != nullptr) std::fclose(events_);
  if (commands_ != nullptr) std::fclose(commands_);
}

bool RunLog::Open(const std::string& dir, std::string* error) {
  if (mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
    *error = "output directory " + dir + ": " + std::strerror(errno);
    return false;
  }
  const std::string events = dir + "/events.csv";
  const std::string commands = dir + "/commands.csv";
  events_ = std::fopen(events.c_str(), "w");
  if (events_ == nullptr) {
    *error = events + ": " + std::strerror(errno);
    return false;
  }
  commands_ = std::fopen(commands.c_str(), "w");
  if (commands_ == nullptr) {
    *error = commands + ": " + std::strerror(errno);
    return false;
  }
  std::fputs("time_s,robot,event,detail\n", events_);
  std::fputs("time_s,left_mps,right_mps,left_zumo,right_zumo,gripper\n", commands_);
  std::fflush(events_);
  std::fflush(commands_);
  return true;
}

void RunLog::Event(double time_s, const std::string& robot, const char* event, const char* detail) {
  if (events_ == nullptr) return;
  // RFC 4180 cells, as the simulation writes them: the detail is the controller's own text.
  std::fprintf(events_, "%.3f,%s,%s,%s\n", time_s, CsvCell(robot).c_str(), CsvCell(event).c_str(),
               CsvCell(detail != nullptr ? detail : "").c_str());
  std::fflush(events_);
}

void RunLog::Command(double time_s, double left_mps, double right_mps, int left_zumo,
                     int right_zumo, int gripper) {
  if (commands_ == nullptr) return;
  std::fprintf(commands_, "%.3f,%.4f,%.4f,%d,%d,%s\n", time_s, left_mps, right_mps, left_zumo,
               right_zumo, GripperName(gripper));
  std::fflush(commands_);
}

// ---- BupimoLoop ----

BupimoLoop::BupimoLoop(BupimoIo* io, const ControllerLibrary* library,
                       ControllerInstance* controller, LoopOptions options, RunLog* log,
                       Recorder* recorder)
    : io_(io),
      library_(library),
      controller_(controller),
      options_(std::move(options)),
      log_(log),
      recorder_(recorder) {}

void BupimoLoop::LogEvents(const forager_command& cmd) {
  const int n = std::min<int>(cmd.num_events, FORAGER_MAX_EVENTS_PER_STEP);
  for (int i = 0; i < n; ++i) {
    const forager_event& e = cmd.events[i];
    char detail[FORAGER_EVENT_DETAIL_SIZE + 1];
    std::memcpy(detail, e.detail, FORAGER_EVENT_DETAIL_SIZE);
    detail[FORAGER_EVENT_DETAIL_SIZE] = '\0';
    log_->Event(e.time_s, options_.robot, library_->EventName(e.kind), detail);
  }
}

void BupimoLoop::Pause() {
  if (!paused_.load()) {
    paused_.store(true);
    pauses_.fetch_add(1);
    std::fprintf(stderr, "forager-bupimo: %s; wheels stopped, loop paused until the port returns\n",
                 io_->last_error());
  }
  io_->Stop();
}

void BupimoLoop::Tick() {
  // Sense.
  forager_observation obs;
  const IoStatus read = io_->Read(&obs);
  if (read == IoStatus::kLost) {
    Pause();
    return;
  }
  if (paused_.load() && read != IoStatus::kLost) {
    paused_.store(false);
    resumes_.fetch_add(1);
    std::fprintf(stderr, "forager-bupimo: Zumo link back; loop resumed\n");
  }
  if (read != IoStatus::kOk) {
    // No frame this tick: keep the wheels safe, say why once per distinct message.
    if (read == IoStatus::kError && last_io_error_ != io_->last_error()) {
      last_io_error_ = io_->last_error();
      std::fprintf(stderr, "forager-bupimo: %s\n", last_io_error_.c_str());
    }
    if (!io_->Finished()) io_->Stop();
    return;
  }
  last_time_s_ = obs.time_s;
  if (recorder_ != nullptr && !recording_failed_) {
    std::string error;
    if (!recorder_->Append(io_->snapshot(), &error)) {
      recording_failed_ = true;
      std::fprintf(stderr, "forager-bupimo: %s; recording stopped\n", error.c_str());
    }
  }

  // Control. A failing step stops the wheels and ends the run with the controller's error:
  // nothing it wrote into the command is acted on.
  forager_command cmd = forager_command();
  std::string error;
  if (!controller_->Step(obs, &cmd, &error)) {
    io_->Stop();
    log_->Command(obs.time_s, 0, 0, 0, 0, FORAGER_GRIPPER_KEEP);
    char at[32];
    std::snprintf(at, sizeof(at), "%.3f", obs.time_s);
    failure_ = "controller " + library_->path() + ": step failed at " + at + " s: " + error;
    return;
  }
  LogEvents(cmd);

  // Act.
  const IoStatus wrote = io_->Write(cmd);
  log_->Command(obs.time_s, cmd.left_mps, cmd.right_mps,
                MpsToZumoSpeed(cmd.left_mps, options_.max_speed_mps),
                MpsToZumoSpeed(cmd.right_mps, options_.max_speed_mps), cmd.gripper);
  ticks_.fetch_add(1);
  if (wrote == IoStatus::kLost) Pause();
}

int BupimoLoop::Run(const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options_.rate_hz));
  auto deadline = Clock::now();
  while (!stop.load() && !io_->Finished() && failure_.empty()) {
    Tick();
    // Sleep to the tick rate; an overrun starts the next tick at once and re-bases the clock.
    if (options_.realtime || paused_.load()) {
      deadline += period;
      const auto now = Clock::now();
      if (deadline < now) {
        deadline = now;
      } else {
        while (!stop.load() && Clock::now() < deadline) {
          std::this_thread::sleep_for(
              std::min<Clock::duration>(deadline - Clock::now(), std::chrono::milliseconds(20)));
        }
      }
    }
  }
  // Finish: experiment_end, then the wheels stop (the stop frame is the last thing sent).
  forager_command cmd = forager_command();
  controller_->Finish(last_time_s_, &cmd);
  LogEvents(cmd);
  io_->Stop();
  return recording_failed_ || !failure_.empty() ? 1 : 0;
}

}  // namespace forager::bridge
