// libFuzzer target: the Pi's side of the serial link, ZumoLink::Receive (the decoder and what
// the bridge makes of proximity readings and heartbeats), on arbitrary bytes in arbitrary
// chunks; then encode/decode round trips of wheel, proximity and heartbeat frames built from
// the same bytes.
//
// Checked: proximity counts stay 0..6; the counters agree with the decoder's; a frame encoded
// by one end decodes at the other to the saturated values, with no error.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "forager/bridge/zumo_link.h"
#include "forager/zumo_protocol.h"

namespace {

using namespace forager;

void Check(bool ok) {
  if (!ok) std::abort();
}

void RoundTrips(const uint8_t* p, size_t n) {
  if (n < 9) return;
  const auto i16 = [](const uint8_t* q) {
    return static_cast<int16_t>(static_cast<uint16_t>(q[0] | (q[1] << 8)));
  };
  uint8_t frame[3 * zumo::kMaxFrameSize];
  size_t len = zumo::EncodeWheelSpeeds({i16(p), i16(p + 2)}, p[4], frame);
  const zumo::ProximityMessage prox = {{p[5], p[6], p[7], p[8]}};
  len += zumo::EncodeProximity(prox, static_cast<uint8_t>(p[4] + 1), frame + len);
  len += zumo::EncodeHeartbeat({static_cast<uint32_t>(p[0] << 24 | p[8]), p[1]},
                               static_cast<uint8_t>(p[4] + 2), frame + len);
  zumo::Decoder d;
  int seen = 0;
  d.Feed(frame, len, [&](const zumo::Frame& f) {
    zumo::WheelSpeedsMessage w;
    zumo::ProximityMessage q;
    zumo::HeartbeatMessage h;
    if (zumo::DecodeWheelSpeeds(f, &w)) {
      Check(w.left == zumo::SaturateSpeed(i16(p)) && w.right == zumo::SaturateSpeed(i16(p + 2)));
      Check(f.sequence == p[4]);
    } else if (zumo::DecodeProximity(f, &q)) {
      for (int k = 0; k < 4; ++k) Check(q.counts[k] == zumo::SaturateProximity(p[5 + k]));
    } else {
      Check(zumo::DecodeHeartbeat(f, &h) && h.flags == p[1]);
    }
    ++seen;
  });
  Check(seen == 3 && d.errors() == 0 && d.stats().sequence_gaps == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  bridge::ZumoLink link(bridge::ZumoLinkOptions{});
  // Chunks: [length][bytes]...
  size_t i = 0;
  while (i < size) {
    const size_t len = data[i] < size - i - 1 ? data[i] : size - i - 1;
    ++i;
    link.Receive(data + i, len);
    i += len;
    for (uint8_t c : link.proximity()) Check(c <= zumo::kMaxProximityCount);
    const auto& s = link.decoder_stats();
    Check(link.stats().proximity_received + link.stats().heartbeats_received <= s.frames);
    Check(link.has_proximity() == (link.stats().proximity_received > 0));
  }
  RoundTrips(data, size);
  return 0;
}
