// Compiles the Zumo sketch itself against host stand-ins of the Arduino and Zumo32U4 APIs
// (fake_arduino/) and runs its setup()/loop() against a simulated clock and serial port.
#include <gtest/gtest.h>

#include <vector>

#include "zumo_bridge.ino"  // NOLINT: the sketch under test

namespace {

using forager::zumo::Decoder;
using forager::zumo::Frame;

void SendWheels(int16_t left, int16_t right, uint8_t seq) {
  uint8_t out[forager::zumo::kMaxFrameSize];
  size_t n = forager::zumo::EncodeWheelSpeeds({left, right}, seq, out);
  Serial1.rx.insert(Serial1.rx.end(), out, out + n);
}

TEST(ZumoSketchTest, DrivesReportsAndStopsOnSilence) {
  fake_arduino::now_ms = 0;
  setup();
  EXPECT_EQ(Serial1.baud(), 57600u);
  EXPECT_TRUE(Zumo32U4ProximitySensors::initialised_);
  Zumo32U4ProximitySensors::counts_[1] = 5;

  SendWheels(250, -250, 0);
  loop();
  EXPECT_EQ(Zumo32U4Motors::left_, 250);
  EXPECT_EQ(Zumo32U4Motors::right_, -250);
  EXPECT_FALSE(fake_arduino::red_led);

  // 300 ms of loop() passes every 5 ms without a command: stopped, red LED on.
  for (int i = 0; i < 60; ++i) {
    fake_arduino::now_ms += 5;
    loop();
  }
  EXPECT_EQ(Zumo32U4Motors::left_, 0);
  EXPECT_EQ(Zumo32U4Motors::right_, 0);
  EXPECT_TRUE(fake_arduino::red_led);

  // Proximity frames went up the line, about one per 50 ms.
  Decoder d;
  int prox_frames = 0;
  d.Feed(Serial1.tx.data(), Serial1.tx.size(), [&](const Frame& f) {
    forager::zumo::ProximityMessage m;
    ASSERT_TRUE(forager::zumo::DecodeProximity(f, &m));
    EXPECT_EQ(m.counts[forager::zumo::kProxFrontLeft], 5);
    ++prox_frames;
  });
  EXPECT_EQ(prox_frames, 7);  // at 0, 50, ..., 300 ms
  EXPECT_EQ(d.errors(), 0u);

  // The same frame replayed: the sketch keeps the motors stopped (stale sequence number)...
  SendWheels(250, -250, 0);
  fake_arduino::now_ms += 5;
  loop();
  EXPECT_EQ(Zumo32U4Motors::left_, 0);
  EXPECT_TRUE(fake_arduino::red_led);
  // ...and drives on the next fresh one.
  SendWheels(100, 100, 1);
  fake_arduino::now_ms += 5;
  loop();
  EXPECT_EQ(Zumo32U4Motors::left_, 100);
}

}  // namespace
