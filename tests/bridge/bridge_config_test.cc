// The bridge config, the calibration file, the controller parameter text and the m/s mapping.
#include "forager/bridge/bridge_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "bridge_test_util.h"

namespace forager::bridge {
namespace {

using nlohmann::json;
using testing::TempDir;
using testing::WriteText;

bool Parse(const std::string& text, BridgeConfig* c, std::string* error) {
  return ParseBridgeConfig(text, "bupimo.json", "/etc/forager", c, error);
}

TEST(BridgeConfigTest, DefaultsAndRelativePaths) {
  BridgeConfig c;
  std::string error;
  ASSERT_TRUE(Parse(R"({"params": "params.json", "calibration": "/abs/cal.json"})", &c, &error))
      << error;
  EXPECT_EQ(c.robot, "bupimo_0");
  EXPECT_EQ(c.rate_hz, 10);
  EXPECT_EQ(c.io, "hardware");
  EXPECT_EQ(c.max_speed_mps, 0.65);
  EXPECT_EQ(c.zumo.device, "/dev/serial0");
  EXPECT_EQ(c.zumo.baud, 57600);
  EXPECT_EQ(c.camera.width, 1024);
  EXPECT_EQ(c.camera.height, 768);
  EXPECT_EQ(c.servo.i2c_bus, "/dev/i2c-1");
  EXPECT_EQ(c.servo.address, 0x40);
  EXPECT_EQ(c.servo.frequency_hz, 50);
  EXPECT_TRUE(c.pixy.device.empty());
  EXPECT_EQ(c.params, "/etc/forager/params.json");
  EXPECT_EQ(c.calibration, "/abs/cal.json");
  EXPECT_TRUE(c.controller.empty());
}

TEST(BridgeConfigTest, EveryKeyParses) {
  BridgeConfig c;
  std::string error;
  ASSERT_TRUE(Parse(R"({
    "robot": "bupimo_3", "rate_hz": 8, "seed": 42, "controller": "lib.so", "params": "",
    "calibration": "", "priorities": ["cyan", "green"], "max_speed_mps": 0.5, "io": "replay",
    "camera": {"device": "0", "width": 640, "height": 480},
    "zumo": {"device": "/dev/ttyACM0", "baud": 115200, "reconnect_ms": 100, "heartbeat_ms": 200,
             "write_timeout_ms": 20},
    "servo": {"enabled": false, "i2c_bus": "/dev/i2c-0", "address": 65, "channel": 3,
              "frequency_hz": 60, "open_deg": 100, "close_deg": 10, "min_pulse_us": 1000,
              "max_pulse_us": 2000, "range_deg": 120},
    "pixy": {"device": "/dev/ttyUSB0", "baud": 19200, "max_age_s": 0.5},
    "replay": {"drive_zumo": true, "realtime": false}})",
                    &c, &error))
      << error;
  EXPECT_EQ(c.robot, "bupimo_3");
  EXPECT_EQ(c.seed, 42u);
  EXPECT_EQ(c.controller, "/etc/forager/lib.so");
  EXPECT_EQ(c.priorities, (std::vector<std::string>{"cyan", "green"}));
  EXPECT_EQ(c.zumo.baud, 115200);
  EXPECT_EQ(c.servo.channel, 3);
  EXPECT_EQ(c.servo.range.max_pulse_us, 2000);
  EXPECT_EQ(c.pixy.device, "/dev/ttyUSB0");
  EXPECT_TRUE(c.replay.drive_zumo);
  EXPECT_FALSE(c.replay.realtime);
}

TEST(BridgeConfigTest, ErrorsNameFileAndKey) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {R"({"rate": 10})",
       "bupimo.json: rate: unknown key (known: robot, rate_hz, seed, controller, "
       "params, calibration, max_speed_mps, io, priorities, camera, zumo, "
       "servo, pixy, replay)"},
      {R"({"zumo": {"device": "/dev/ttyACM0", "baud": 1200}})",
       "bupimo.json: zumo.baud: 1200 refused: it resets the Zumo 32U4 into its bootloader"},
      {R"({"zumo": {"buad": 57600}})",
       "bupimo.json: zumo.buad: unknown key (known: device, baud, reconnect_ms, heartbeat_ms, "
       "write_timeout_ms)"},
      {R"({"rate_hz": 2})", "bupimo.json: rate_hz: expected a number in [5, 60], got 2"},
      {R"({"servo": {"channel": 16}})",
       "bupimo.json: servo.channel: expected an integer in [0, 15], got 16"},
      {R"({"servo": {"open_deg": 200}})", "bupimo.json: servo.open_deg: exceeds range_deg"},
      {R"({"io": "sim"})",
       "bupimo.json: io: expected one of \"hardware\", \"replay\", got \"sim\""},
      {R"({"camera": 3})", "bupimo.json: camera: expected an object, got 3"},
      {R"({"priorities": "green"})",
       "bupimo.json: priorities: expected a list of strings, got \"green\""},
      {R"([1, 2])", "bupimo.json: expected an object, got [1,2]"},
      {R"({"robot": "a,b"})",
       "bupimo.json: robot: must be a non-empty name without commas, quotes or newlines"},
      {R"({"seed": 1.5})", "bupimo.json: seed: expected a whole number, got 1.5"},
  };
  for (const Case& k : cases) {
    BridgeConfig c;
    std::string error;
    EXPECT_FALSE(Parse(k.text, &c, &error)) << k.text;
    EXPECT_EQ(error, k.message) << k.text;
  }
  BridgeConfig c;
  std::string error;
  EXPECT_FALSE(Parse("{ nope", &c, &error));
  EXPECT_NE(error.find("bupimo.json: not valid JSON"), std::string::npos) << error;
  EXPECT_FALSE(LoadBridgeConfig("/nonexistent/bupimo.json", &c, &error));
  EXPECT_EQ(error,
            "cannot read bridge config '/nonexistent/bupimo.json': No such file or directory");
}

TEST(BridgeConfigTest, CalibrationAndControllerParams) {
  TempDir dir("config");
  const std::string cal = dir.path() + "/calibration.json";
  WriteText(cal, R"({"cx": 500.5, "cy": 390, "inner_radius": 95, "outer_radius": 360})");
  const std::string params = dir.path() + "/params.json";
  WriteText(params, R"({"behaviour": {"forward_speed": 0.12}, "vision": {"min_blob_area": 9}})");
  BridgeConfig c;
  c.calibration = cal;
  c.params = params;
  c.priorities = {"green", "cyan"};
  std::string text, error;
  ASSERT_TRUE(BuildControllerParams(c, &text, &error)) << error;
  const json j = json::parse(text);
  EXPECT_EQ(j["profile"], "bupimo");
  EXPECT_EQ(j["behaviour"]["forward_speed"], 0.12);
  EXPECT_EQ(j["behaviour"]["priorities"], json({"green", "cyan"}));
  EXPECT_EQ(j["vision"]["min_blob_area"], 9);
  EXPECT_EQ(j["vision"]["geometry"], json({{"width", 1024},
                                           {"height", 768},
                                           {"cx", 500.5},
                                           {"cy", 390.0},
                                           {"inner_radius", 95.0},
                                           {"outer_radius", 360.0},
                                           {"mirrored", false}}));

  // Without files: the built-in {"profile": "bupimo"}.
  BridgeConfig plain;
  ASSERT_TRUE(BuildControllerParams(plain, &text, &error)) << error;
  EXPECT_EQ(json::parse(text), json({{"profile", "bupimo"}}));

  // A simbot parameter file is refused.
  WriteText(params, R"({"profile": "simbot"})");
  EXPECT_FALSE(BuildControllerParams(c, &text, &error));
  EXPECT_EQ(error, params + ": profile: forager-bupimo needs \"bupimo\", got \"simbot\"");

  // Calibration errors name the file and key.
  DoughnutCalibration d;
  WriteText(cal, R"({"cx": 1, "cy": 2, "inner_radius": 300, "outer_radius": 200})");
  EXPECT_FALSE(LoadCalibration(cal, &d, &error));
  EXPECT_EQ(error, cal + ": outer_radius: must exceed inner_radius");
  WriteText(cal, R"({"cx": 1, "cy": 2, "outer_radius": 200})");
  EXPECT_FALSE(LoadCalibration(cal, &d, &error));
  EXPECT_EQ(error, cal + ": inner_radius: required");
  WriteText(cal, R"({"cx": 1, "cy": 2, "inner_radius": 3, "outer_radius": 200, "radius": 1})");
  EXPECT_FALSE(LoadCalibration(cal, &d, &error));
  EXPECT_EQ(error, cal +
                       ": radius: unknown key (known: width, height, cx, cy, inner_radius, "
                       "outer_radius, mirrored)");
}

TEST(BridgeConfigTest, MetresPerSecondToZumoUnits) {
  EXPECT_EQ(MpsToZumoSpeed(0.65, 0.65), 400);
  EXPECT_EQ(MpsToZumoSpeed(-0.325, 0.65), -200);
  EXPECT_EQ(MpsToZumoSpeed(0.1, 0.65), 62);   // 61.5 rounds away from zero
  EXPECT_EQ(MpsToZumoSpeed(2.0, 0.65), 400);  // saturated, not rejected
  EXPECT_EQ(MpsToZumoSpeed(-1e12, 0.65), -400);
  EXPECT_EQ(MpsToZumoSpeed(std::numeric_limits<double>::quiet_NaN(), 0.65), 0);
  EXPECT_EQ(MpsToZumoSpeed(std::numeric_limits<double>::infinity(), 0.65), 400);
  EXPECT_EQ(MpsToZumoSpeed(0, 0.65), 0);
}

TEST(BridgeConfigTest, BundledExampleFilesAreValid) {
  BridgeConfig c;
  std::string error;
  ASSERT_TRUE(LoadBridgeConfig(FORAGER_SOURCE_DIR "/bridge/config/bupimo.json", &c, &error))
      << error;
  EXPECT_EQ(c.calibration, FORAGER_SOURCE_DIR "/bridge/config/calibration.json");
  std::string text;
  ASSERT_TRUE(BuildControllerParams(c, &text, &error)) << error;
  EXPECT_EQ(json::parse(text)["vision"]["geometry"]["outer_radius"], 370.0);
}

}  // namespace
}  // namespace forager::bridge
