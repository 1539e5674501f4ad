// libFuzzer target: the Zumo's side of the serial link, zumo::FirmwareCore (its frame decoder,
// the stale-frame rule and the motor watchdog), on arbitrary bytes arriving at arbitrary
// times. The input is chunks: [delay, 4 ms units][length][length bytes] ...
//
// Checked after every chunk against a reference written from the rules in
// zumo_firmware_core.h (a frame is fresh when its sequence number is 1 to 127 ahead of the last
// accepted one, or when no valid frame came for kSequenceResyncMs; only fresh wheel frames set
// the speeds and feed the watchdog; the motors stop kWatchdogMs after the last one): the same
// speeds, within -400..400, and every heartbeat reply one valid frame.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "forager/zumo_firmware_core.h"

namespace {

using namespace forager::zumo;

void Check(bool ok) {
  if (!ok) std::abort();
}

struct Reference {
  bool has_rx = false;
  uint8_t last_seq = 0;
  uint32_t last_rx = 0;
  bool has_cmd = false;
  uint32_t last_cmd = 0;
  int16_t left = 0, right = 0;

  void OnFrame(const Frame& f, uint32_t now) {
    const bool forgotten = !has_rx || now - last_rx >= kSequenceResyncMs;
    last_rx = now;
    const unsigned ahead = static_cast<uint8_t>(f.sequence - last_seq);
    if (!forgotten && (ahead == 0 || ahead >= 128)) return;
    has_rx = true;
    last_seq = f.sequence;
    WheelSpeedsMessage w;
    if (DecodeWheelSpeeds(f, &w)) {
      has_cmd = true;
      last_cmd = now;
      left = w.left;
      right = w.right;
    }
  }
  bool Driving(uint32_t now) const { return has_cmd && now - last_cmd < kWatchdogMs; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FirmwareCore core;
  Decoder spy;
  Reference ref;
  uint32_t now = 0xFFFFF000u;  // close to the millis() wrap
  size_t i = 0;
  while (i + 1 < size) {
    now += static_cast<uint32_t>(data[i++]) * 4;
    const size_t len = data[i] < size - i - 1 ? data[i] : size - i - 1;
    ++i;
    core.Feed(data + i, len, now);
    spy.Feed(data + i, len, [&](const Frame& f) { ref.OnFrame(f, now); });
    i += len;
    core.Tick(now);
    const bool driving = ref.Driving(now);
    Check(core.left_speed() == (driving ? ref.left : 0));
    Check(core.right_speed() == (driving ? ref.right : 0));
    Check(core.watchdog_tripped() == !driving);
    Check(core.left_speed() >= -kMaxMotorSpeed && core.left_speed() <= kMaxMotorSpeed);
    Check(core.right_speed() >= -kMaxMotorSpeed && core.right_speed() <= kMaxMotorSpeed);
    uint8_t out[kMaxFrameSize];
    const size_t n = core.TakeHeartbeatReply(now, out);
    if (n > 0) {
      Decoder d;
      int frames = 0;
      d.Feed(out, n, [&frames](const Frame& f) { frames += f.type == kHeartbeat; });
      Check(frames == 1 && d.errors() == 0);
    }
  }
  return 0;
}
