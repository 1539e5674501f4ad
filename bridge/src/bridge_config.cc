#include "forager/bridge/bridge_config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

#include "forager/json_reader.h"
#include "forager/text_file.h"
#include "forager/zumo_protocol.h"

namespace forager::bridge {
namespace {

using nlohmann::json;

std::string DirName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
}

std::string Resolve(const std::string& base_dir, const std::string& path) {
  if (path.empty() || path[0] == '/' || base_dir.empty()) return path;
  return base_dir + "/" + path;
}

bool ParseCamera(const json& j, const std::string& source, CameraConfig* c, std::string* error) {
  JsonReader s(j, source, "camera", error);
  return s.IsObject() && s.String("device", &c->device, true) &&
         s.Int("width", &c->width, 1, 8192) && s.Int("height", &c->height, 1, 8192) && s.Finish();
}

bool ParseZumo(const json& j, const std::string& source, ZumoLinkOptions* z, std::string* error) {
  JsonReader s(j, source, "zumo", error);
  if (!s.IsObject() || !s.String("device", &z->device, true) ||
      !s.Int("baud", &z->baud, 1, 4000000) || !s.Int("reconnect_ms", &z->reconnect_ms, 1, 60000) ||
      !s.Int("heartbeat_ms", &z->heartbeat_ms, 10, 60000) ||
      !s.Int("write_timeout_ms", &z->write_timeout_ms, 1, 1000) || !s.Finish()) {
    return false;
  }
  if (z->baud == 1200) {
    return s.Fail("baud", "1200 refused: it resets the Zumo 32U4 into its bootloader");
  }
  if (!IsSupportedBaud(z->baud))
    return s.Fail("baud", "unsupported rate " + std::to_string(z->baud));
  return true;
}

bool ParseServo(const json& j, const std::string& source, ServoConfig* c, std::string* error) {
  JsonReader s(j, source, "servo", error);
  if (!s.IsObject() || !s.Bool("enabled", &c->enabled) || !s.String("i2c_bus", &c->i2c_bus, true) ||
      !s.Int("address", &c->address, 0x03, 0x77) || !s.Int("channel", &c->channel, 0, 15) ||
      !s.Number("frequency_hz", &c->frequency_hz, 24, 1526) ||
      !s.Number("range_deg", &c->range.range_deg, 1, 360) ||
      !s.Number("open_deg", &c->open_deg, 0, 360) ||
      !s.Number("close_deg", &c->close_deg, 0, 360) ||
      !s.Number("min_pulse_us", &c->range.min_pulse_us, 100, 5000) ||
      !s.Number("max_pulse_us", &c->range.max_pulse_us, 100, 5000) || !s.Finish()) {
    return false;
  }
  if (c->open_deg > c->range.range_deg) return s.Fail("open_deg", "exceeds range_deg");
  if (c->close_deg > c->range.range_deg) return s.Fail("close_deg", "exceeds range_deg");
  return true;
}

bool ParsePixy(const json& j, const std::string& source, PixyConfig* c, std::string* error) {
  JsonReader s(j, source, "pixy", error);
  if (!s.IsObject() || !s.String("device", &c->device, true) ||
      !s.Int("baud", &c->baud, 1, 4000000) || !s.Number("max_age_s", &c->max_age_s, 0, 10) ||
      !s.Finish()) {
    return false;
  }
  if (!IsSupportedBaud(c->baud))
    return s.Fail("baud", "unsupported rate " + std::to_string(c->baud));
  return true;
}

bool ParseReplay(const json& j, const std::string& source, ReplayConfig* c, std::string* error) {
  JsonReader s(j, source, "replay", error);
  return s.IsObject() && s.Bool("drive_zumo", &c->drive_zumo) && s.Bool("realtime", &c->realtime) &&
         s.Finish();
}

}  // namespace

bool ValidRobotName(const std::string& name) {
  return !name.empty() && name.find_first_of(",\n\r\"") == std::string::npos;
}

bool ParseBridgeConfig(const std::string& text, const std::string& source,
                       const std::string& base_dir, BridgeConfig* out, std::string* error) {
  json j;
  if (!ParseJsonText(text, source, &j, error)) return false;
  BridgeConfig c;
  c.path = source;
  JsonReader s(j, source, "", error);
  if (!s.IsObject()) return false;
  double seed = 1;
  if (!s.String("robot", &c.robot, true) || !s.Number("rate_hz", &c.rate_hz, 5, 60) ||
      !s.Number("seed", &seed, 0, 9007199254740992.0) ||
      !s.String("controller", &c.controller, true) || !s.String("params", &c.params, true) ||
      !s.String("calibration", &c.calibration, true) ||
      !s.Number("max_speed_mps", &c.max_speed_mps, 0.01, 10)) {
    return false;
  }
  int io = c.io == "replay" ? 1 : 0;
  if (!s.Choice("io", {"hardware", "replay"}, &io)) return false;
  c.io = io == 1 ? "replay" : "hardware";
  if (seed != std::floor(seed)) {
    return s.Fail("seed", "expected a whole number, got " + JsonNumberText(seed));
  }
  c.seed = static_cast<uint64_t>(seed);
  if (!ValidRobotName(c.robot)) return s.Fail("robot", kRobotNameRule);
  if (!s.Strings("priorities", &c.priorities, /*distinct=*/false)) return false;
  if (const json* o = s.Object("camera"); o && !ParseCamera(*o, source, &c.camera, error)) {
    return false;
  }
  if (const json* o = s.Object("zumo"); o && !ParseZumo(*o, source, &c.zumo, error)) {
    return false;
  }
  if (const json* o = s.Object("servo"); o && !ParseServo(*o, source, &c.servo, error)) {
    return false;
  }
  if (const json* o = s.Object("pixy"); o && !ParsePixy(*o, source, &c.pixy, error)) {
    return false;
  }
  if (const json* o = s.Object("replay"); o && !ParseReplay(*o, source, &c.replay, error)) {
    return false;
  }
  if (!s.ok() || !s.Finish()) return false;
  c.controller = Resolve(base_dir, c.controller);
  c.params = Resolve(base_dir, c.params);
  c.calibration = Resolve(base_dir, c.calibration);
  *out = std::move(c);
  return true;
}

bool LoadBridgeConfig(const std::string& path, BridgeConfig* out, std::string* error) {
  std::string text;
  if (!ReadTextFile(path, &text, error, "bridge config")) return false;
  return ParseBridgeConfig(text, path, DirName(path), out, error);
}

bool LoadCalibration(const std::string& path, DoughnutCalibration* out, std::string* error) {
  std::string text;
  if (!ReadTextFile(path, &text, error, "calibration")) return false;
  json j;
  if (!ParseJsonText(text, path, &j, error)) return false;
  DoughnutCalibration c;
  JsonReader s(j, path, "", error);
  if (!s.IsObject() || !s.Required("cx") || !s.Required("cy") || !s.Required("inner_radius") ||
      !s.Required("outer_radius") || !s.Int("width", &c.width, 1, 8192) ||
      !s.Int("height", &c.height, 1, 8192) || !s.Number("cx", &c.cx, -1e5, 1e5) ||
      !s.Number("cy", &c.cy, -1e5, 1e5) || !s.Number("inner_radius", &c.inner_radius, 0, 1e5) ||
      !s.Number("outer_radius", &c.outer_radius, 0, 1e5) || !s.Bool("mirrored", &c.mirrored) ||
      !s.Finish()) {
    return false;
  }
  if (!(c.outer_radius > c.inner_radius)) {
    return s.Fail("outer_radius", "must exceed inner_radius");
  }
  *out = c;
  return true;
}

bool BuildControllerParams(const BridgeConfig& config, std::string* params_text,
                           std::string* error) {
  json params = json::object();
  std::string source = "built-in bupimo parameters";
  if (!config.params.empty()) {
    std::string text;
    if (!ReadTextFile(config.params, &text, error, "controller params")) return false;
    if (!ParseJsonText(text, config.params, &params, error)) return false;
    if (!params.is_object()) {
      *error = config.params + ": expected an object";
      return false;
    }
    source = config.params;
  }
  // The profile: the bridge always runs the Bubblescope doughnut.
  if (auto it = params.find("profile"); it != params.end()) {
    if (!it->is_string() || it->get<std::string>() != "bupimo") {
      *error = source + ": profile: forager-bupimo needs \"bupimo\", got " + it->dump();
      return false;
    }
  } else {
    params["profile"] = "bupimo";
  }
  if (!config.calibration.empty()) {
    DoughnutCalibration cal;
    if (!LoadCalibration(config.calibration, &cal, error)) return false;
    if (params.contains("vision") && !params["vision"].is_object()) {
      *error = source + ": vision: expected an object";
      return false;
    }
    params["vision"]["geometry"] = {{"width", cal.width},
                                    {"height", cal.height},
                                    {"cx", cal.cx},
                                    {"cy", cal.cy},
                                    {"inner_radius", cal.inner_radius},
                                    {"outer_radius", cal.outer_radius},
                                    {"mirrored", cal.mirrored}};
  }
  if (!config.priorities.empty()) {
    if (params.contains("behaviour") && !params["behaviour"].is_object()) {
      *error = source + ": behaviour: expected an object";
      return false;
    }
    params["behaviour"]["priorities"] = config.priorities;
  }
  *params_text = params.dump(2);
  return true;
}

int16_t MpsToZumoSpeed(double mps, double max_speed_mps) {
  if (!std::isfinite(mps) || !(max_speed_mps > 0)) {
    return std::isinf(mps) && max_speed_mps > 0 ? zumo::SaturateSpeed(mps > 0 ? 400 : -400) : 0;
  }
  const double units = std::round(mps / max_speed_mps * zumo::kMaxMotorSpeed);
  return zumo::SaturateSpeed(static_cast<int32_t>(std::clamp(units, -32768.0, 32767.0)));
}

}  // namespace forager::bridge
