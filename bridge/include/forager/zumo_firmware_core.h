// The Zumo 32U4 side of the serial link, free of Arduino calls so that the host's unit tests run
// the very logic the sketch runs (bridge/firmware/zumo_bridge/zumo_bridge.ino).
//
// Feed it the received bytes and the time, tick it every loop() pass, and apply
// left_speed()/right_speed() to Zumo32U4Motors::setSpeeds. The watchdog sets both speeds to 0
// when no fresh kWheelSpeeds frame arrived for kWatchdogMs; the next fresh command resumes
// driving. Heartbeats do not feed the motor watchdog (a host that only says "alive" must not
// keep the wheels turning); the core answers each fresh host heartbeat with its own.
//
// Stale frames: the host numbers every frame it sends with one counter (zumo_protocol.h). A
// frame, of any type, whose sequence number is not newer than the last accepted one
// (SequenceNewer: 1 to 127 ahead, modulo 256) is a replayed or duplicated old frame: it is
// dropped and counted (stale_frames()), changes no speed, feeds no watchdog and gets no
// heartbeat reply. The history is forgotten, and the next frame taken as it comes, only when no
// valid frame at all (stale ones included) arrived for kSequenceResyncMs: the first frame after
// power-on, or a host that starts again after a pause. A stream of stale frames therefore never
// reopens the door; a host restarted within kSequenceResyncMs is ignored (motors stopped by the
// watchdog) until its counter passes the old one, at most 128 frames.
//
// Like zumo_protocol.h this compiles with avr-gcc (C++11, no C++ standard library, no heap).
// Times are millis() values; differences are taken in uint32_t so the 49.7-day wrap is safe.
#ifndef FORAGER_ZUMO_FIRMWARE_CORE_H_
#define FORAGER_ZUMO_FIRMWARE_CORE_H_

#include <stddef.h>
#include <stdint.h>

// Included by a path relative to this file, not "forager/...", so that the Arduino build, which
// sees this directory through the sketch's src/forager link, finds it without include flags.
#include "zumo_protocol.h"

namespace forager {
namespace zumo {

// The motors stop this long after the last valid wheel command: 200 ms, inside the 250 ms the
// bridge promises, leaving 50 ms for the loop() pass that notices it.
constexpr uint32_t kWatchdogMs = 200;
// The firmware sends proximity readings at this period.
constexpr uint32_t kProximityPeriodMs = 50;
// After this long without any valid frame from the host the sequence history is forgotten.
constexpr uint32_t kSequenceResyncMs = 1000;

class FirmwareCore {
 public:
  FirmwareCore() = default;

  // Feeds received bytes; now_ms is millis() at reception.
  void Feed(const uint8_t* data, size_t n, uint32_t now_ms) {
    for (size_t i = 0; i < n; ++i) Feed(data[i], now_ms);
  }
  void Feed(uint8_t byte, uint32_t now_ms) {
    decoder_.Feed(byte, [this, now_ms](const Frame& f) { Handle(f, now_ms); });
  }

  // Runs the watchdog. Call once per loop() pass, before reading the speeds.
  void Tick(uint32_t now_ms) {
    if (!has_command_ || static_cast<uint32_t>(now_ms - last_command_ms_) >= kWatchdogMs) {
      if (has_command_ && !tripped_) ++watchdog_trips_;
      left_ = 0;
      right_ = 0;
      tripped_ = true;
    }
  }

  // Motor speeds to apply now, -400 to 400.
  int16_t left_speed() const { return left_; }
  int16_t right_speed() const { return right_; }
  // True while the motors are stopped because commands stopped arriving (also before the first).
  bool watchdog_tripped() const { return tripped_; }
  uint32_t watchdog_trips() const { return watchdog_trips_; }
  // Valid frames dropped because their sequence number was not newer than the last accepted.
  uint32_t stale_frames() const { return stale_frames_; }
  const Decoder& decoder() const { return decoder_; }

  // Encodes a proximity frame (counts saturated to 0 to 6) into out (kMaxFrameSize bytes);
  // returns its size.
  size_t EncodeProximityFrame(const uint8_t counts[kNumProximity], uint8_t* out) {
    ProximityMessage m;
    for (size_t i = 0; i < kNumProximity; ++i) m.counts[i] = counts[i];
    return EncodeProximity(m, tx_sequence_++, out);
  }

  // If a host heartbeat is waiting for an answer, encodes the reply into out (kMaxFrameSize
  // bytes) and returns its size; otherwise returns 0.
  size_t TakeHeartbeatReply(uint32_t now_ms, uint8_t* out) {
    if (!heartbeat_pending_) return 0;
    heartbeat_pending_ = false;
    HeartbeatMessage m;
    m.clock_ms = now_ms;
    m.flags = tripped_ ? kFlagWatchdogTripped : 0;
    return EncodeHeartbeat(m, tx_sequence_++, out);
  }

  // True when the proximity sensors are due to be read and sent (every kProximityPeriodMs);
  // marks them sent.
  bool ProximityDue(uint32_t now_ms) {
    if (has_sent_proximity_ &&
        static_cast<uint32_t>(now_ms - last_proximity_ms_) < kProximityPeriodMs) {
      return false;
    }
    has_sent_proximity_ = true;
    last_proximity_ms_ = now_ms;
    return true;
  }

 private:
  // True when f is newer than the last accepted frame (or the history is forgotten); records
  // the arrival of every valid frame, stale ones included, for the resync rule.
  bool Fresh(const Frame& f, uint32_t now_ms) {
    const bool forgotten =
        !has_rx_sequence_ || static_cast<uint32_t>(now_ms - last_rx_ms_) >= kSequenceResyncMs;
    last_rx_ms_ = now_ms;
    if (!forgotten && !SequenceNewer(f.sequence, last_rx_sequence_)) {
      ++stale_frames_;
      return false;
    }
    has_rx_sequence_ = true;
    last_rx_sequence_ = f.sequence;
    return true;
  }

  void Handle(const Frame& f, uint32_t now_ms) {
    if (!Fresh(f, now_ms)) return;
    WheelSpeedsMessage speeds;
    HeartbeatMessage beat;
    if (DecodeWheelSpeeds(f, &speeds)) {
      left_ = speeds.left;
      right_ = speeds.right;
      has_command_ = true;
      last_command_ms_ = now_ms;
      tripped_ = false;
    } else if (DecodeHeartbeat(f, &beat)) {
      heartbeat_pending_ = true;
    }
  }

  Decoder decoder_;
  int16_t left_ = 0;
  int16_t right_ = 0;
  bool has_command_ = false;
  bool tripped_ = true;
  uint32_t last_command_ms_ = 0;
  uint32_t watchdog_trips_ = 0;
  bool heartbeat_pending_ = false;
  bool has_sent_proximity_ = false;
  uint32_t last_proximity_ms_ = 0;
  uint8_t tx_sequence_ = 0;
  bool has_rx_sequence_ = false;
  uint8_t last_rx_sequence_ = 0;
  uint32_t last_rx_ms_ = 0;
  uint32_t stale_frames_ = 0;
};

}  // namespace zumo
}  // namespace forager

#endif  // FORAGER_ZUMO_FIRMWARE_CORE_H_
