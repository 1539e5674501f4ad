// forager-bupimo's own configuration (a JSON file; every key is optional and has the default
// written below; unknown keys are refused, every error names the file and the key path), the
// doughnut calibration file, and the controller parameter text built from both.
//
// See bridge/README.md for the table `key | default | meaning` and a complete example.
#ifndef FORAGER_BRIDGE_BRIDGE_CONFIG_H_
#define FORAGER_BRIDGE_BRIDGE_CONFIG_H_

#include <cstdint>
#include <string>
#include <vector>

#include "forager/bridge/pca9685.h"
#include "forager/bridge/zumo_link.h"

namespace forager::bridge {

// Wheel surface speed at Zumo32U4Motors speed 400 (full PWM), m/s. Default 0.65: Pololu rates
// the Zumo 32U4 with 75:1 HP micro metal gearmotors at about 65 cm/s at full speed on fresh
// batteries (an assumption here, not a measurement on the thesis' robots: calibrate by timing a
// straight run at speed 400 and set "max_speed_mps").
constexpr double kDefaultMaxSpeedMps = 0.65;

struct CameraConfig {
  std::string device = "/dev/video0";  // V4L2 device (Pi camera with bcm2835-v4l2 / libcamera)
  int width = 1024;                    // pixels, the thesis' capture size
  int height = 768;
};

struct ServoConfig {
  bool enabled = true;
  std::string i2c_bus = "/dev/i2c-1";
  int address = 0x40;        // the Adafruit PWM/Servo HAT's default
  int channel = 0;           // HAT channel 0 to 15
  double frequency_hz = 50;  // servo frame rate; prescale 121
  double open_deg = 120;     // gripper open
  double close_deg = 40;     // gripper closed over a puck
  ServoRange range;          // pulse width at 0 degrees and at range_deg
};

struct PixyConfig {
  std::string device;      // serial device of the Pixy's UART; "" = no Pixy
  int baud = 19200;        // PixyMon's default UART rate
  double max_age_s = 0.2;  // blocks older than this count as none
};

struct ReplayConfig {
  // Also send the replayed commands to the Zumo ("zumo.device"): a bench test of the real
  // wheels with recorded sensors. Off by default: a replay touches no hardware.
  bool drive_zumo = false;
  // Pace the replay at rate_hz; false runs it as fast as the controller goes.
  bool realtime = true;
};

// The rule for a robot name (the "robot" column of events.csv, written bare): non-empty, no
// commas, quotes, carriage returns or newlines. The config's "robot" and --robot both use it.
inline constexpr char kRobotNameRule[] =
    "must be a non-empty name without commas, quotes or newlines";
bool ValidRobotName(const std::string& name);

struct BridgeConfig {
  std::string path;                // the file it was read from ("" for built-in defaults)
  std::string robot = "bupimo_0";  // the "robot" column of events.csv
  double rate_hz = 10;      // control ticks per second, 5 to 60 (the Zumo watchdog is 200 ms)
  uint64_t seed = 1;        // the controller's seed
  std::string controller;   // controller library; "" = ControllerLibrary::DefaultPath()
  std::string params;       // controller parameter file; "" = {"profile": "bupimo"}
  std::string calibration;  // doughnut calibration file; "" = the controller's defaults
  std::vector<std::string> priorities;  // beacon colours, highest first; empty = params' own
  double max_speed_mps = kDefaultMaxSpeedMps;
  std::string io = "hardware";  // "hardware" or "replay" (--replay DIR sets it)
  CameraConfig camera;
  ZumoLinkOptions zumo;
  ServoConfig servo;
  PixyConfig pixy;
  ReplayConfig replay;
};

// Reads and validates a config file. Relative paths in it (controller, params, calibration)
// are resolved against the file's directory. False with *error ("FILE: key.path: why").
bool LoadBridgeConfig(const std::string& path, BridgeConfig* out, std::string* error);
// The same from JSON text; relative paths resolved against base_dir; `source` names the text
// in messages.
bool ParseBridgeConfig(const std::string& text, const std::string& source,
                       const std::string& base_dir, BridgeConfig* out, std::string* error);

// The Bubblescope doughnut in the camera image (thesis 4.7): centre and radii in pixels of a
// width x height image. Its JSON keys are those of the controller's "vision.geometry" section
// for the bupimo profile: width, height, cx, cy, inner_radius, outer_radius, mirrored.
struct DoughnutCalibration {
  int width = 1024;
  int height = 768;
  double cx = 511.5;
  double cy = 383.5;
  double inner_radius = 100;  // the robot's own reflection ends here
  double outer_radius = 370;  // the mirror's edge
  bool mirrored = false;
};

// Reads a calibration file; cx, cy, inner_radius and outer_radius are required,
// 0 <= inner_radius < outer_radius. False with *error naming the file and key.
bool LoadCalibration(const std::string& path, DoughnutCalibration* out, std::string* error);

// The controller's parameter text: the params file (or {"profile": "bupimo"}), with the profile
// checked to be "bupimo" (set when absent), vision.geometry replaced by the calibration (when
// the config names one) and behaviour.priorities by the config's (when given).
bool BuildControllerParams(const BridgeConfig& config, std::string* params_text,
                           std::string* error);

// Controller wheel speed (m/s) to Zumo32U4Motors units: round(mps / max_speed_mps * 400),
// saturated to -400 to 400; NaN gives 0.
int16_t MpsToZumoSpeed(double mps, double max_speed_mps);

}  // namespace forager::bridge

#endif  // FORAGER_BRIDGE_BRIDGE_CONFIG_H_
