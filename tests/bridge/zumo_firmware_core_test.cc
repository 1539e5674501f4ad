#include "forager/zumo_firmware_core.h"

#include <gtest/gtest.h>

#include <vector>

namespace forager::zumo {
namespace {

std::vector<uint8_t> Wheels(int16_t left, int16_t right, uint8_t seq = 0) {
  uint8_t out[kMaxFrameSize];
  return std::vector<uint8_t>(out, out + EncodeWheelSpeeds({left, right}, seq, out));
}

void Feed(FirmwareCore* core, const std::vector<uint8_t>& bytes, uint32_t now_ms) {
  core->Feed(bytes.data(), bytes.size(), now_ms);
}

TEST(ZumoFirmwareCoreTest, StoppedUntilFirstCommand) {
  FirmwareCore core;
  core.Tick(0);
  EXPECT_EQ(core.left_speed(), 0);
  EXPECT_EQ(core.right_speed(), 0);
  EXPECT_TRUE(core.watchdog_tripped());
  EXPECT_EQ(core.watchdog_trips(), 0u);  // never driven, so nothing to trip
}

TEST(ZumoFirmwareCoreTest, WatchdogStopsMotorsWithin250ms) {
  FirmwareCore core;
  Feed(&core, Wheels(200, -100), 1000);
  core.Tick(1000);
  EXPECT_EQ(core.left_speed(), 200);
  EXPECT_EQ(core.right_speed(), -100);
  EXPECT_FALSE(core.watchdog_tripped());
  // Still driving just before the timeout, loop() ticking every 10 ms.
  uint32_t stopped_at = 0;
  for (uint32_t t = 1000; t <= 1500; t += 10) {
    core.Tick(t);
    if (core.left_speed() == 0 && core.right_speed() == 0) {
      stopped_at = t;
      break;
    }
  }
  ASSERT_NE(stopped_at, 0u);
  EXPECT_LE(stopped_at - 1000, 250u);
  EXPECT_EQ(stopped_at - 1000, kWatchdogMs);
  EXPECT_TRUE(core.watchdog_tripped());
  EXPECT_EQ(core.watchdog_trips(), 1u);
  // It stays stopped.
  core.Tick(5000);
  EXPECT_EQ(core.left_speed(), 0);
  EXPECT_EQ(core.watchdog_trips(), 1u);
}

TEST(ZumoFirmwareCoreTest, ResumesOnNewCommand) {
  FirmwareCore core;
  Feed(&core, Wheels(100, 100), 0);
  core.Tick(300);
  ASSERT_TRUE(core.watchdog_tripped());
  Feed(&core, Wheels(-50, 60, 1), 310);
  core.Tick(310);
  EXPECT_FALSE(core.watchdog_tripped());
  EXPECT_EQ(core.left_speed(), -50);
  EXPECT_EQ(core.right_speed(), 60);
}

TEST(ZumoFirmwareCoreTest, CommandsEvery100msKeepDriving) {
  FirmwareCore core;
  for (uint32_t t = 0; t < 2000; t += 10) {
    if (t % 100 == 0) Feed(&core, Wheels(300, 300, static_cast<uint8_t>(t / 100)), t);
    core.Tick(t);
    ASSERT_EQ(core.left_speed(), 300) << "at " << t << " ms";
  }
  EXPECT_EQ(core.watchdog_trips(), 0u);
}

TEST(ZumoFirmwareCoreTest, WatchdogSurvivesMillisWrap) {
  FirmwareCore core;
  const uint32_t t0 = 0xFFFFFFF0u;
  Feed(&core, Wheels(150, 150), t0);
  core.Tick(t0 + 100);  // wrapped around to 0x54
  EXPECT_EQ(core.left_speed(), 150);
  core.Tick(t0 + kWatchdogMs);
  EXPECT_EQ(core.left_speed(), 0);
}

TEST(ZumoFirmwareCoreTest, CorruptCommandDoesNotFeedWatchdog) {
  FirmwareCore core;
  Feed(&core, Wheels(100, 100), 0);
  std::vector<uint8_t> bad = Wheels(400, 400, 1);
  bad[5] ^= 0xFF;
  Feed(&core, bad, 150);
  core.Tick(150);
  EXPECT_EQ(core.left_speed(), 100);  // the bad frame changed nothing
  core.Tick(kWatchdogMs);
  EXPECT_EQ(core.left_speed(), 0);  // and did not extend the deadline
  EXPECT_EQ(core.decoder().stats().bad_crc, 1u);
}

TEST(ZumoFirmwareCoreTest, AnswersHeartbeatWithoutFeedingWatchdog) {
  FirmwareCore core;
  uint8_t out[kMaxFrameSize];
  EXPECT_EQ(core.TakeHeartbeatReply(0, out), 0u);  // nothing asked yet
  Feed(&core, Wheels(100, 100), 0);
  std::vector<uint8_t> beat(out, out + EncodeHeartbeat({1234, 0}, 9, out));
  Feed(&core, beat, 190);
  core.Tick(kWatchdogMs);
  EXPECT_EQ(core.left_speed(), 0);  // heartbeats alone do not keep the wheels turning
  size_t n = core.TakeHeartbeatReply(205, out);
  ASSERT_GT(n, 0u);
  EXPECT_EQ(core.TakeHeartbeatReply(206, out + 0), 0u);  // one reply per heartbeat
  // The reply decodes as a heartbeat carrying the Zumo's clock and the tripped flag.
  uint8_t reply[kMaxFrameSize];
  n = 0;
  FirmwareCore core2;
  Feed(&core2, Wheels(0, 0), 0);
  Feed(&core2, beat, 300);
  core2.Tick(300);
  n = core2.TakeHeartbeatReply(301, reply);
  Decoder d;
  HeartbeatMessage h = {0, 0};
  d.Feed(reply, n, [&h](const Frame& f) { ASSERT_TRUE(DecodeHeartbeat(f, &h)); });
  EXPECT_EQ(h.clock_ms, 301u);
  EXPECT_EQ(h.flags, kFlagWatchdogTripped);
}

std::vector<uint8_t> Beat(uint8_t seq) {
  uint8_t out[kMaxFrameSize];
  return std::vector<uint8_t>(out, out + EncodeHeartbeat({1234, 0}, seq, out));
}

TEST(ZumoFirmwareCoreTest, SequenceNewerWrapsAround) {
  EXPECT_TRUE(SequenceNewer(6, 5));
  EXPECT_FALSE(SequenceNewer(5, 6));
  EXPECT_FALSE(SequenceNewer(5, 5));
  EXPECT_TRUE(SequenceNewer(0, 255));
  EXPECT_TRUE(SequenceNewer(3, 250));
  EXPECT_FALSE(SequenceNewer(250, 3));
  EXPECT_TRUE(SequenceNewer(132, 5));   // 127 ahead
  EXPECT_FALSE(SequenceNewer(133, 5));  // 128 ahead: as far behind as ahead, refused
}

// Issue 17, item 7: after seq 6 (stop), a replayed seq 5 (drive) must not drive again, and
// repeating it every 150 ms must not keep the watchdog fed.
TEST(ZumoFirmwareCoreTest, ReplayedOlderFrameIsRefusedAndFeedsNoWatchdog) {
  FirmwareCore core;
  const std::vector<uint8_t> drive5 = Wheels(300, 300, 5);
  Feed(&core, drive5, 0);
  core.Tick(0);
  ASSERT_EQ(core.left_speed(), 300);
  Feed(&core, Wheels(0, 0, 6), 100);
  core.Tick(100);
  ASSERT_EQ(core.left_speed(), 0);
  for (uint32_t t = 150; t <= 3000; t += 150) {
    Feed(&core, drive5, t);
    for (uint32_t u = t; u < t + 150; u += 10) {
      core.Tick(u);
      ASSERT_EQ(core.left_speed(), 0) << "the replayed frame drove at " << u << " ms";
      ASSERT_EQ(core.right_speed(), 0);
    }
  }
  EXPECT_TRUE(core.watchdog_tripped());
  EXPECT_EQ(core.stale_frames(), 20u);
}

TEST(ZumoFirmwareCoreTest, DuplicatedFrameDoesNotExtendTheWatchdog) {
  FirmwareCore core;
  const std::vector<uint8_t> drive = Wheels(200, 200, 40);
  Feed(&core, drive, 0);
  Feed(&core, drive, 100);  // the same frame again (a duplicating adapter, a replay)
  Feed(&core, drive, 190);
  core.Tick(199);
  EXPECT_EQ(core.left_speed(), 200);
  core.Tick(kWatchdogMs);  // 200 ms after the one accepted frame, not after its copies
  EXPECT_EQ(core.left_speed(), 0);
  EXPECT_TRUE(core.watchdog_tripped());
  EXPECT_EQ(core.stale_frames(), 2u);
}

TEST(ZumoFirmwareCoreTest, SequenceWrapsFrom255To0) {
  FirmwareCore core;
  uint32_t t = 0;
  for (int seq : {253, 254, 255, 0, 1, 2}) {
    Feed(&core, Wheels(static_cast<int16_t>(seq % 100 + 1), 0, static_cast<uint8_t>(seq)), t);
    core.Tick(t);
    EXPECT_EQ(core.left_speed(), seq % 100 + 1) << "seq " << seq << " refused";
    t += 100;
  }
  Feed(&core, Wheels(400, 400, 255), t);  // older than 2 across the wrap
  core.Tick(t);
  EXPECT_EQ(core.left_speed(), 3);
  EXPECT_EQ(core.stale_frames(), 1u);
}

TEST(ZumoFirmwareCoreTest, StaleHeartbeatGetsNoReply) {
  FirmwareCore core;
  uint8_t out[kMaxFrameSize];
  Feed(&core, Wheels(0, 0, 10), 0);
  Feed(&core, Beat(9), 10);
  EXPECT_EQ(core.TakeHeartbeatReply(11, out), 0u);
  Feed(&core, Beat(11), 20);
  EXPECT_GT(core.TakeHeartbeatReply(21, out), 0u);
}

TEST(ZumoFirmwareCoreTest, HistoryForgottenOnlyAfterSilence) {
  FirmwareCore core;
  Feed(&core, Wheels(100, 100, 100), 0);
  // A host started again within the resync time counts from 0: refused, motors stopped by the
  // watchdog; its frames keep the link busy, so the old history stays...
  for (uint32_t t = 100; t <= 2000; t += 100) {
    Feed(&core, Wheels(250, 250, static_cast<uint8_t>(t / 100)), t);
    core.Tick(t);
    ASSERT_NE(core.left_speed(), 250) << "at " << t << " ms";
  }
  // ...until its counter passes the old one (101 is newer than 100).
  Feed(&core, Wheels(250, 250, 101), 2100);
  core.Tick(2100);
  EXPECT_EQ(core.left_speed(), 250);

  // After kSequenceResyncMs of silence any number is taken as the new start.
  FirmwareCore core2;
  Feed(&core2, Wheels(100, 100, 200), 0);
  core2.Tick(kSequenceResyncMs - 1);
  Feed(&core2, Wheels(120, 120, 3), kSequenceResyncMs);
  core2.Tick(kSequenceResyncMs);
  EXPECT_EQ(core2.left_speed(), 120);
  EXPECT_EQ(core2.stale_frames(), 0u);
}

TEST(ZumoFirmwareCoreTest, ProximityFramesEvery50ms) {
  FirmwareCore core;
  EXPECT_TRUE(core.ProximityDue(0));
  EXPECT_FALSE(core.ProximityDue(49));
  EXPECT_TRUE(core.ProximityDue(50));
  uint8_t counts[kNumProximity] = {1, 2, 9, 0};  // 9 is out of range: saturated to 6
  uint8_t out[kMaxFrameSize];
  size_t n = core.EncodeProximityFrame(counts, out);
  Decoder d;
  ProximityMessage m = {{0, 0, 0, 0}};
  d.Feed(out, n, [&m](const Frame& f) { ASSERT_TRUE(DecodeProximity(f, &m)); });
  EXPECT_EQ(m.counts[0], 1);
  EXPECT_EQ(m.counts[2], 6);
  // Sequence numbers count up across frames of every type.
  n = core.EncodeProximityFrame(counts, out);
  EXPECT_EQ(out[3], 1);
}

}  // namespace
}  // namespace forager::zumo
