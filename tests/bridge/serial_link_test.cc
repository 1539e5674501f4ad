// The host's serial port and Zumo link over real pseudo-terminals, against the firmware core
// running on the pty's other side.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <memory>
#include <thread>

#include "bridge_test_util.h"
#include "forager/bridge/bupimo_io.h"
#include "forager/bridge/serial_port.h"
#include "forager/bridge/zumo_link.h"

namespace forager::bridge {
namespace {

using testing::FakeZumo;
using testing::PtyPair;
using testing::TempDir;
using testing::WaitFor;

ZumoLinkOptions Options(const std::string& device) {
  ZumoLinkOptions o;
  o.device = device;
  o.baud = 57600;
  o.reconnect_ms = 20;
  o.heartbeat_ms = 50;
  return o;
}

TEST(SerialPortTest, Refuses1200BaudNamingTheDevice) {
  PtyPair pty;
  SerialPort port;
  std::string error;
  EXPECT_FALSE(port.Open(pty.slave_path(), 1200, &error));
  EXPECT_FALSE(port.is_open());
  EXPECT_NE(error.find(pty.slave_path()), std::string::npos) << error;
  EXPECT_NE(error.find("1200 baud refused"), std::string::npos) << error;
  EXPECT_NE(error.find("bootloader"), std::string::npos) << error;
  EXPECT_FALSE(IsSupportedBaud(1200));
  EXPECT_TRUE(IsSupportedBaud(57600));
}

TEST(SerialPortTest, MissingDeviceIsNamed) {
  SerialPort port;
  std::string error;
  EXPECT_FALSE(port.Open("/dev/ttyNOSUCHZUMO", 57600, &error));
  EXPECT_EQ(error, "serial device /dev/ttyNOSUCHZUMO: No such file or directory");
}

TEST(SerialPortTest, RefusesNonTerminalAndOddBaud) {
  TempDir dir("serial");
  const std::string file = dir.path() + "/plain";
  testing::WriteText(file, "x");
  SerialPort port;
  std::string error;
  EXPECT_FALSE(port.Open(file, 57600, &error));
  EXPECT_NE(error.find("not a terminal"), std::string::npos) << error;
  EXPECT_NE(error.find(file), std::string::npos) << error;
  PtyPair pty;
  EXPECT_FALSE(port.Open(pty.slave_path(), 12345, &error));
  EXPECT_NE(error.find("unsupported baud rate 12345"), std::string::npos) << error;
}

TEST(SerialPortTest, RawBytesBothWays) {
  PtyPair pty;
  SerialPort port;
  std::string error;
  ASSERT_TRUE(port.Open(pty.slave_path(), 115200, &error)) << error;
  // Bytes a cooked terminal would mangle: CR, LF, ^C, ^D, XOFF, 0xFF, NUL.
  const uint8_t raw[] = {'\r', '\n', 0x03, 0x04, 0x13, 0xFF, 0x00, 0xA5};
  ASSERT_EQ(port.Write(raw, sizeof(raw), 50, &error), IoStatus::kOk) << error;
  uint8_t got[16];
  ASSERT_TRUE(WaitFor([&] { return read(pty.master(), got, sizeof(got)) == sizeof(raw); }, 2));
  EXPECT_EQ(0, std::memcmp(got, raw, sizeof(raw)));
  ASSERT_EQ(write(pty.master(), raw, sizeof(raw)), static_cast<ssize_t>(sizeof(raw)));
  size_t n = 0;
  ASSERT_EQ(port.Read(got, sizeof(got), 1000, &n, &error), IoStatus::kOk) << error;
  EXPECT_EQ(n, sizeof(raw));
  EXPECT_EQ(0, std::memcmp(got, raw, sizeof(raw)));
  // A closed peer is a lost port, not an error.
  pty.CloseMaster();
  EXPECT_EQ(port.Read(got, sizeof(got), 100, &n, &error), IoStatus::kLost);
  EXPECT_FALSE(port.is_open());
  EXPECT_NE(error.find("lost"), std::string::npos) << error;
}

TEST(ZumoLinkTest, WheelsDownProximityAndHeartbeatsUp) {
  PtyPair pty;
  FakeZumo zumo(pty.master(), {0, 3, 6, 1});
  ZumoLink link(Options(pty.slave_path()));
  std::string error;
  ASSERT_TRUE(link.Open(&error)) << error;
  // The host drives at 10 Hz-like intervals; the "Zumo" applies the speeds.
  ASSERT_TRUE(WaitFor(
      [&] {
        EXPECT_EQ(link.SendWheels(250, -500), IoStatus::kOk);  // -500 saturates to -400
        link.Poll(10);
        return zumo.left() == 250 && zumo.right() == -400 && link.has_proximity() &&
               link.stats().heartbeats_received > 0;
      },
      3));
  EXPECT_EQ(link.proximity()[zumo::kProxLeft], 0);
  EXPECT_EQ(link.proximity()[zumo::kProxFrontLeft], 3);
  EXPECT_EQ(link.proximity()[zumo::kProxFrontRight], 6);
  EXPECT_EQ(link.proximity()[zumo::kProxRight], 1);
  EXPECT_GT(zumo.host_heartbeats(), 0u);
  EXPECT_FALSE(link.zumo_watchdog_tripped());
  EXPECT_LT(link.seconds_since_rx(), 1.0);
  EXPECT_EQ(link.decoder_stats().bad_crc, 0u);

  // Stop sending: the firmware watchdog stops the motors (200 ms; the exact bound is checked on
  // a simulated clock in zumo_firmware_core_test, here real threads add scheduling slack).
  const auto silent_since = std::chrono::steady_clock::now();
  ASSERT_TRUE(WaitFor([&] { return zumo.left() == 0 && zumo.right() == 0; }, 2));
  const double stopped_after =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - silent_since).count();
  EXPECT_GE(stopped_after, 0.15);
  EXPECT_LE(stopped_after, 0.25 + 0.5);
}

TEST(ZumoLinkTest, GarbageOnTheLineIsReportedAndSurvived) {
  PtyPair pty;
  FakeZumo zumo(pty.master(), {1, 1, 1, 1});
  ZumoLink link(Options(pty.slave_path()));
  std::string error;
  ASSERT_TRUE(link.Open(&error)) << error;
  // Noise, a false start byte with a valid version, and a frame with a broken CRC.
  std::vector<uint8_t> noise = {0x00, 0xFF, 0x13, zumo::kStartByte, zumo::kVersion, 0x02, 0x09};
  uint8_t frame[zumo::kMaxFrameSize];
  const zumo::ProximityMessage bad = {{5, 5, 5, 5}};
  size_t n = zumo::EncodeProximity(bad, 1, frame);
  frame[n - 1] ^= 0x55;
  // Byte by byte: vector::insert of the array trips a GCC 12 -Warray-bounds false positive.
  for (size_t i = 0; i < n; ++i) noise.push_back(frame[i]);
  zumo.InjectGarbage(noise);
  const uint64_t before = link.stats().proximity_received;
  ASSERT_TRUE(WaitFor(
      [&] {
        link.Poll(10);
        return link.decoder_stats().bad_crc + link.decoder_stats().bad_length > 0 &&
               link.stats().proximity_received > before + 2;
      },
      3));
  EXPECT_GT(link.decoder_stats().garbage_bytes, 0u);
  EXPECT_EQ(link.proximity()[0], 1);  // the corrupted 5s never got through
  // And the link still works downwards.
  ASSERT_TRUE(WaitFor(
      [&] {
        link.SendWheels(-120, 120);
        return zumo.left() == -120 && zumo.right() == 120;
      },
      2));
}

// Issue 17, item 8: a proximity reading is aged by its own arrival. Heartbeats that keep coming
// (the Zumo alive, its sensor reports lost) must not keep an old reading "fresh".
TEST(ZumoLinkTest, ProximityIsAgedByItsOwnArrivalNotByHeartbeats) {
  using Clock = ZumoLink::Clock;
  PtyPair pty;
  ZumoLink link(Options(pty.slave_path()));
  std::string error;
  ASSERT_TRUE(link.Open(&error)) << error;
  uint8_t frame[zumo::kMaxFrameSize];
  const zumo::ProximityMessage prox = {{0, 6, 6, 0}};
  size_t n = zumo::EncodeProximity(prox, 1, frame);
  ASSERT_EQ(write(pty.master(), frame, n), static_cast<ssize_t>(n));
  ASSERT_TRUE(WaitFor(
      [&] {
        link.Poll(10);
        return link.has_proximity();
      },
      2));
  const Clock::time_point arrived = link.proximity_time();
  ASSERT_NE(arrived, Clock::time_point::min());
  // Then only heartbeats, every 100 ms for 0.8 s: longer than the 0.5 s a reading stays fresh.
  for (uint8_t i = 0; i < 8; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    n = zumo::EncodeHeartbeat({1000u + i, 0}, static_cast<uint8_t>(2 + i), frame);
    ASSERT_EQ(write(pty.master(), frame, n), static_cast<ssize_t>(n));
    ASSERT_TRUE(WaitFor(
        [&] {
          link.Poll(10);
          return link.stats().heartbeats_received == i + 1u;
        },
        2));
  }
  EXPECT_EQ(link.proximity_time(), arrived) << "a heartbeat refreshed the proximity reading";
  const double age = std::chrono::duration<double>(Clock::now() - arrived).count();
  EXPECT_GE(age, 0.8);
  EXPECT_LT(link.seconds_since_rx(), age);  // the link itself is alive
  EXPECT_TRUE(link.ProximityFresh(0.5, arrived + std::chrono::milliseconds(400)));
  EXPECT_FALSE(link.ProximityFresh(0.5, arrived + std::chrono::milliseconds(500)));
  EXPECT_FALSE(link.ProximityFresh(0.5)) << "an 0.8 s old reading counted as fresh";
  // A new reading is fresh again.
  n = zumo::EncodeProximity(prox, 10, frame);
  ASSERT_EQ(write(pty.master(), frame, n), static_cast<ssize_t>(n));
  ASSERT_TRUE(WaitFor(
      [&] {
        link.Poll(10);
        return link.proximity_time() > arrived;
      },
      2));
  EXPECT_TRUE(link.ProximityFresh(0.5, link.proximity_time()));
}

TEST(ZumoLinkTest, LostPortThenReconnectAtTheSamePath) {
  TempDir dir("relink");
  const std::string device = dir.path() + "/ttyZUMO";  // what udev would call /dev/zumo
  auto pty1 = std::make_unique<PtyPair>();
  testing::PointSymlink(device, pty1->slave_path());
  auto zumo1 = std::make_unique<FakeZumo>(pty1->master());
  ZumoLink link(Options(device));
  std::string error;
  ASSERT_TRUE(link.Open(&error)) << error;
  ASSERT_TRUE(WaitFor(
      [&] { return link.SendWheels(100, 100) == IoStatus::kOk && zumo1->left() == 100; }, 2));

  // Unplug: the peer disappears and so does its name, as udev removes /dev/zumo. (A dangling
  // link would point at a /dev/pts number that the next pty of any process, e.g. a test
  // running beside this one, is given: the link could reconnect to that.)
  zumo1.reset();
  pty1.reset();
  ASSERT_EQ(unlink(device.c_str()), 0);
  ASSERT_TRUE(WaitFor(
      [&] {
        link.SendWheels(100, 100);
        link.Poll(5);
        return !link.connected();
      },
      2));
  EXPECT_EQ(link.stats().losses, 1u);
  EXPECT_NE(link.last_error().find(device), std::string::npos) << link.last_error();
  EXPECT_EQ(link.SendWheels(100, 100), IoStatus::kLost);
  EXPECT_FALSE(link.EnsureConnected());  // nothing there yet

  // Plug back in: a new pty appears under the same name.
  PtyPair pty2;
  FakeZumo zumo2(pty2.master());
  testing::PointSymlink(device, pty2.slave_path());
  ASSERT_TRUE(WaitFor([&] { return link.EnsureConnected(); }, 2));
  EXPECT_EQ(link.stats().reconnects, 1u);
  ASSERT_TRUE(WaitFor([&] { return zumo2.num_commands() > 0; }, 2));
  // The first thing the returned Zumo hears is "stop".
  const zumo::WheelSpeedsMessage first = zumo2.commands().front();
  EXPECT_EQ(first.left, 0);
  EXPECT_EQ(first.right, 0);
  ASSERT_TRUE(WaitFor(
      [&] {
        return link.SendWheels(-80, 90) == IoStatus::kOk && zumo2.left() == -80 &&
               zumo2.right() == 90;
      },
      2));
}

TEST(HardwareRobotIoTest, StartNamesTheFailingDevice) {
  BridgeConfig config;
  config.zumo.device = "/dev/ttyNOSUCHZUMO";
  std::string error;
  {
    HardwareRobotIo io(config);
    EXPECT_FALSE(io.Start(&error));
    EXPECT_EQ(error, "serial device /dev/ttyNOSUCHZUMO: No such file or directory");
  }
  // With a Zumo on a pty, the next device in line is the camera.
  PtyPair pty;
  FakeZumo zumo(pty.master());
  config.zumo.device = pty.slave_path();
  config.camera.device = "/dev/nosuchvideo";
  {
    HardwareRobotIo io(config);
    EXPECT_FALSE(io.Start(&error));
    EXPECT_NE(error.find("camera /dev/nosuchvideo: cannot open"), std::string::npos) << error;
  }
  // The Zumo heard "stop" as soon as the link opened.
  ASSERT_TRUE(WaitFor([&] { return zumo.num_commands() > 0; }, 2));
  EXPECT_EQ(zumo.commands().front().left, 0);
}

}  // namespace
}  // namespace forager::bridge
