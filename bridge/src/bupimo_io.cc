#include "forager/bridge/bupimo_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "forager/image_header.h"
#include "forager/json_reader.h"
#include "forager/zumo_protocol.h"

namespace forager::bridge {
namespace {

using nlohmann::json;

constexpr double kProximityMaxAgeS = 0.5;  // older Zumo readings count as none
constexpr double kInf = INFINITY;

// The controller gets the Zumo's four counts in the link's order (left, front-left,
// front-right, right: zumo_protocol.h), the same order as the simulated Bupimo's rangefinders
// bupimo_<i>_proximity_0..3.
void FillProximity(bool has, const std::array<uint8_t, 4>& z, forager_observation* obs) {
  obs->num_proximity = has ? 4 : 0;
  for (int k = 0; k < 4; ++k) obs->proximity[k] = has ? z[k] : 0;
}

bool MakeDir(const std::string& path, std::string* error) {
  if (mkdir(path.c_str(), 0755) == 0 || errno == EEXIST) return true;
  *error = "directory " + path + ": " + std::strerror(errno);
  return false;
}

}  // namespace

void FillObservation(const SensorSnapshot& s, forager_observation* obs) {
  *obs = forager_observation();
  obs->time_s = s.time_s;
  obs->image.data = s.image.empty() ? nullptr : s.image.data;
  obs->image.width = s.image.cols;
  obs->image.height = s.image.rows;
  obs->image.stride = static_cast<int32_t>(s.image.step[0]);
  obs->image.format = FORAGER_PIXEL_BGR8;
  FillProximity(s.has_proximity, s.zumo_proximity, obs);
  obs->num_pixy_blocks =
      static_cast<int32_t>(std::min<size_t>(s.pixy.size(), FORAGER_MAX_PIXY_BLOCKS));
  for (int i = 0; i < obs->num_pixy_blocks; ++i) obs->pixy_blocks[i] = s.pixy[i];
}

// ---- HardwareRobotIo ----

HardwareRobotIo::HardwareRobotIo(const BridgeConfig& config)
    : config_(config), zumo_(config.zumo) {}

bool HardwareRobotIo::OpenCamera(std::string* error) {
  const std::string& dev = config_.camera.device;
  // A bare number is a camera index (0 = /dev/video0), anything else a device path.
  const bool index =
      !dev.empty() && dev.size() <= 3 && dev.find_first_not_of("0123456789") == std::string::npos;
  const bool ok =
      index ? camera_.open(std::atoi(dev.c_str()), cv::CAP_V4L2) : camera_.open(dev, cv::CAP_V4L2);
  if (!ok || !camera_.isOpened()) {
    *error = "camera " + dev + ": cannot open through V4L2 (is the camera enabled and the " +
             "bcm2835-v4l2 driver loaded?)";
    return false;
  }
  camera_.set(cv::CAP_PROP_FRAME_WIDTH, config_.camera.width);
  camera_.set(cv::CAP_PROP_FRAME_HEIGHT, config_.camera.height);
  camera_.set(cv::CAP_PROP_BUFFERSIZE, 1);  // the newest frame, not a queue of stale ones
  return true;
}

bool HardwareRobotIo::Start(std::string* error) {
  start_ = std::chrono::steady_clock::now();
  if (!zumo_.Open(error)) return false;
  zumo_.StopWheels();
  if (!OpenCamera(error)) return false;
  if (config_.servo.enabled) {
    if (!servo_.Open(config_.servo.i2c_bus, config_.servo.address, config_.servo.frequency_hz,
                     error)) {
      return false;
    }
  }
  if (!config_.pixy.device.empty() && !pixy_.Open(config_.pixy.device, config_.pixy.baud, error)) {
    return false;
  }
  return true;
}

IoStatus HardwareRobotIo::Read(forager_observation* obs) {
  if (!zumo_.EnsureConnected()) {
    last_error_ = "Zumo link: " + zumo_.last_error();
    return IoStatus::kLost;
  }
  if (zumo_.Poll(0) == IoStatus::kLost) {
    last_error_ = "Zumo link: " + zumo_.last_error();
    return IoStatus::kLost;
  }
  // The camera read blocks until the next frame: it paces the loop below the tick rate.
  cv::Mat frame;
  if (!camera_.read(frame) || frame.empty()) {
    last_error_ = "camera " + config_.camera.device + ": no frame";
    // After a run of failures, reopen the device (a loose ribbon cable, a driver reset).
    if (++camera_failures_ % 20 == 0) {
      camera_.release();
      std::string ignored;
      OpenCamera(&ignored);
    }
    return IoStatus::kNoData;
  }
  camera_failures_ = 0;
  if (zumo_.Poll(0) == IoStatus::kLost) {
    last_error_ = "Zumo link: " + zumo_.last_error();
    return IoStatus::kLost;
  }
  SensorSnapshot& s = snapshot_;
  s.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  s.image = frame;
  // Aged by its own arrival: heartbeats keep the link alive but say nothing of the sensors.
  s.has_proximity = zumo_.ProximityFresh(kProximityMaxAgeS);
  s.zumo_proximity = zumo_.proximity();
  s.pixy.clear();
  if (pixy_.is_open()) {
    std::string error;
    if (pixy_.Poll(config_.pixy.max_age_s, &s.pixy, &error) == IoStatus::kLost) {
      // A lost Pixy is not fatal: the controller carries on with the Bubblescope alone.
      last_error_ = error;
      std::string ignored;
      pixy_.Open(config_.pixy.device, config_.pixy.baud, &ignored);
    }
  }
  FillObservation(s, obs);
  return IoStatus::kOk;
}

IoStatus HardwareRobotIo::Write(const forager_command& cmd) {
  IoStatus status = IoStatus::kOk;
  if (cmd.gripper != FORAGER_GRIPPER_KEEP && cmd.gripper != gripper_ && servo_.is_open()) {
    const double deg =
        cmd.gripper == FORAGER_GRIPPER_OPEN ? config_.servo.open_deg : config_.servo.close_deg;
    std::string error;
    if (servo_.SetPulseUs(config_.servo.channel, AngleToPulseUs(deg, config_.servo.range),
                          &error) == IoStatus::kOk) {
      gripper_ = cmd.gripper;
    } else {
      last_error_ = error;
      status = IoStatus::kError;
    }
  }
  const IoStatus s = zumo_.SendWheels(MpsToZumoSpeed(cmd.left_mps, config_.max_speed_mps),
                                      MpsToZumoSpeed(cmd.right_mps, config_.max_speed_mps));
  if (s != IoStatus::kOk) {
    last_error_ = "Zumo link: " + zumo_.last_error();
    return s;
  }
  return status;
}

void HardwareRobotIo::Stop() { zumo_.StopWheels(); }

// ---- ReplayRobotIo ----

ReplayRobotIo::ReplayRobotIo(std::string dir, const ZumoLinkOptions* zumo, double max_speed_mps)
    : dir_(std::move(dir)),
      zumo_(zumo != nullptr ? std::make_unique<ZumoLink>(*zumo) : nullptr),
      max_speed_mps_(max_speed_mps) {}

bool ReplayRobotIo::Start(std::string* error) {
  const std::string index = dir_ + "/readings.jsonl";
  std::ifstream in(index);
  if (!in) {
    *error = "replay " + index + ": cannot open (a recording has readings.jsonl and frames/)";
    return false;
  }
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string source = index + ":" + std::to_string(line_no);
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      *error = source + ": not a JSON object";
      return false;
    }
    JsonReader r(j, source, "", error);
    Tick t;
    if (!r.Has("t") || !j["t"].is_number()) return r.Fail("t", "required, a number (seconds)");
    if (!r.Number("t", &t.time_s, -kInf, kInf)) return false;
    if (!ticks_.empty() && t.time_s < ticks_.back().time_s) return r.Fail("t", "goes backwards");
    if (!r.Has("frame") || !r.String("frame", &t.frame)) {
      *error = source + ": frame: required, the PNG's path relative to the recording";
      return false;
    }
    if (const json* p = r.Find("proximity"); p != nullptr && !p->is_null()) {
      if (!p->is_array() || p->size() != 4) {
        return r.Fail("proximity", "must be 4 counts (left, front-left, front-right, right)");
      }
      for (size_t i = 0; i < 4; ++i) {
        if (!(*p)[i].is_number_integer() || (*p)[i].get<int64_t>() < 0 ||
            (*p)[i].get<int64_t>() > 6) {
          return r.Fail("proximity[" + std::to_string(i) + "]", "must be an integer 0 to 6");
        }
        t.proximity[i] = static_cast<uint8_t>((*p)[i].get<int>());
      }
      t.has_proximity = true;
    }
    if (const json* p = r.Find("pixy"); p != nullptr) {
      if (!p->is_array()) {
        return r.Fail("pixy", "must be an array of [signature, x, y, width, height]");
      }
      for (const json& b : *p) {
        if (!b.is_array() || b.size() != 5 || !std::all_of(b.begin(), b.end(), [](const json& v) {
              return v.is_number_integer() && v.get<int64_t>() >= INT32_MIN &&
                     v.get<int64_t>() <= INT32_MAX;
            })) {
          return r.Fail("pixy", "each block must be [signature, x, y, width, height] integers");
        }
        forager_pixy_block blk;
        blk.signature = b[0].get<int32_t>();
        blk.x = b[1].get<int32_t>();
        blk.y = b[2].get<int32_t>();
        blk.width = b[3].get<int32_t>();
        blk.height = b[4].get<int32_t>();
        t.pixy.push_back(blk);
      }
    }
    if (!r.Finish()) return false;
    ticks_.push_back(std::move(t));
  }
  if (ticks_.empty()) {
    *error = "replay " + index + ": no readings";
    return false;
  }
  // Every frame that is there is bounded before any is decoded (a missing one is a per-tick
  // error when its turn comes).
  for (const Tick& t : ticks_) {
    const std::string path = dir_ + "/" + t.frame;
    struct stat st;
    if (stat(path.c_str(), &st) != 0) continue;
    if (std::string why; !CheckImageBeforeDecoding(path, &why)) {
      *error = "replay " + why;
      return false;
    }
  }
  if (zumo_ != nullptr) {
    if (!zumo_->Open(error)) return false;
    zumo_->StopWheels();
  }
  return true;
}

IoStatus ReplayRobotIo::Read(forager_observation* obs) {
  if (zumo_ != nullptr) {
    if (!zumo_->EnsureConnected() || zumo_->Poll(0) == IoStatus::kLost) {
      last_error_ = "Zumo link: " + zumo_->last_error();
      return IoStatus::kLost;
    }
  }
  if (Finished()) return IoStatus::kNoData;
  const Tick& t = ticks_[next_++];
  const std::string path = dir_ + "/" + t.frame;
  if (std::string why; !CheckImageBeforeDecoding(path, &why)) {
    last_error_ = "replay " + why;
    return IoStatus::kError;
  }
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) {
    last_error_ = "replay " + path + ": cannot read the frame (missing or not an image)";
    return IoStatus::kError;
  }
  snapshot_.time_s = t.time_s;
  snapshot_.image = image;
  snapshot_.has_proximity = t.has_proximity;
  snapshot_.zumo_proximity = t.proximity;
  snapshot_.pixy = t.pixy;
  FillObservation(snapshot_, obs);
  return IoStatus::kOk;
}

IoStatus ReplayRobotIo::Write(const forager_command& cmd) {
  if (zumo_ == nullptr) return IoStatus::kOk;
  const IoStatus s = zumo_->SendWheels(MpsToZumoSpeed(cmd.left_mps, max_speed_mps_),
                                       MpsToZumoSpeed(cmd.right_mps, max_speed_mps_));
  if (s != IoStatus::kOk) last_error_ = "Zumo link: " + zumo_->last_error();
  return s;
}

void ReplayRobotIo::Stop() {
  if (zumo_ != nullptr) zumo_->StopWheels();
}

// ---- Recorder ----

Recorder::~Recorder() {
  if (readings_ != nullptr) std::fclose(readings_);
}

bool Recorder::Open(const std::string& dir, double rate_hz, const std::string& robot,
                    std::string* error) {
  dir_ = dir;
  if (!MakeDir(dir, error) || !MakeDir(dir + "/frames", error)) return false;
  {
    std::ofstream meta(dir + "/recording.json");
    meta << json{{"format", "forager-bupimo-recording"},
                 {"version", 1},
                 {"rate_hz", rate_hz},
                 {"robot", robot}}
                .dump(2)
         << "\n";
    if (!meta) {
      *error = "recording " + dir + "/recording.json: cannot write";
      return false;
    }
  }
  readings_ = std::fopen((dir + "/readings.jsonl").c_str(), "w");
  if (readings_ == nullptr) {
    *error = "recording " + dir + "/readings.jsonl: " + std::strerror(errno);
    return false;
  }
  return true;
}

bool Recorder::Append(const SensorSnapshot& s, std::string* error) {
  char name[32];
  std::snprintf(name, sizeof(name), "frames/%06zu.png", ticks_);
  const std::string path = dir_ + "/" + name;
  if (!cv::imwrite(path, s.image)) {
    *error = "recording " + path + ": cannot write";
    return false;
  }
  json line = {{"t", s.time_s}, {"frame", name}};
  line["proximity"] = s.has_proximity ? json(s.zumo_proximity) : json(nullptr);
  json pixy = json::array();
  for (const forager_pixy_block& b : s.pixy) {
    pixy.push_back({b.signature, b.x, b.y, b.width, b.height});
  }
  line["pixy"] = pixy;
  const std::string text = line.dump() + "\n";
  if (std::fwrite(text.data(), 1, text.size(), readings_) != text.size() ||
      std::fflush(readings_) != 0) {
    *error = "recording " + dir_ + "/readings.jsonl: write failed";
    return false;
  }
  ++ticks_;
  return true;
}

}  // namespace forager::bridge
