// The wire format of the serial link between the Raspberry Pi (host, forager-bupimo) and the
// Zumo 32U4 (firmware, bridge/firmware/zumo_bridge). This one header is compiled by both ends:
// by g++ on the Pi and by avr-gcc (C++11, no C++ standard library) in the Arduino sketch. It
// therefore uses only the C headers <stdint.h>, <stddef.h> and <string.h>, no exceptions, no
// heap, and only C++11 constexpr.
//
// Frame layout (all multi-byte fields little-endian, encoded byte by byte, never by memcpy of
// a struct):
//
//   offset  size  field
//   0       1     start byte, kStartByte (0xA5)
//   1       1     protocol version, kVersion (1)
//   2       1     message type, a MessageType
//   3       1     sequence number, 0 to 255, +1 per frame sent by that end (one counter for
//                 all its message types), wraps; the Zumo acts only on frames newer than the
//                 last it accepted (SequenceNewer, zumo_firmware_core.h)
//   4       1     payload length N, 0 to kMaxPayload (16)
//   5       N     payload
//   5+N     2     CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, xorout 0) of
//                 bytes 1 .. 4+N (version to the end of the payload), low byte first
//
// Messages:
//
//   type  name          direction     N  payload
//   0x01  kWheelSpeeds  Pi -> Zumo    4  int16 left, int16 right: Zumo32U4Motors units,
//                                        -400 (full reverse) to 400 (full forwards)
//   0x02  kProximity    Zumo -> Pi    4  uint8 left, front-left, front-right, right:
//                                        Zumo32U4ProximitySensors brightness counts, 0 to 6
//   0x03  kHeartbeat    both ways     5  uint32 sender's clock in ms, uint8 flags
//                                        (kFlagWatchdogTripped, from the Zumo)
//
// A receiver resynchronises after garbage by scanning for the next start byte; a frame with a
// bad version, an impossible length or a bad CRC is dropped and counted, and scanning resumes
// one byte after its start byte, so a valid frame hidden behind a false start is still found.
#ifndef FORAGER_ZUMO_PROTOCOL_H_
#define FORAGER_ZUMO_PROTOCOL_H_

#include <stddef.h>
#include <stdint.h>
#include <string.h>

namespace forager {
namespace zumo {

constexpr uint8_t kStartByte = 0xA5;
constexpr uint8_t kVersion = 1;
constexpr size_t kHeaderSize = 5;  // start, version, type, sequence, length
constexpr size_t kCrcSize = 2;
constexpr size_t kMaxPayload = 16;
constexpr size_t kMaxFrameSize = kHeaderSize + kMaxPayload + kCrcSize;  // 23 bytes

// Zumo32U4Motors::setSpeeds range.
constexpr int16_t kMaxMotorSpeed = 400;
// Zumo32U4ProximitySensors with its default six brightness levels: counts 0 to 6.
constexpr uint8_t kMaxProximityCount = 6;
constexpr size_t kNumProximity = 4;

// Bits of HeartbeatMessage::flags.
constexpr uint8_t kFlagWatchdogTripped = 0x01;  // the Zumo stopped its motors for lack of commands

enum MessageType : uint8_t {
  kWheelSpeeds = 0x01,
  kProximity = 0x02,
  kHeartbeat = 0x03,
};

// Payload sizes of the known message types; 0xFF for an unknown type.
inline uint8_t PayloadSize(uint8_t type) {
  return type == kWheelSpeeds ? 4 : type == kProximity ? 4 : type == kHeartbeat ? 5 : 0xFF;
}

struct WheelSpeedsMessage {
  int16_t left;   // -400 to 400, positive drives that side forwards
  int16_t right;  // -400 to 400
};

struct ProximityMessage {
  // Indexed by the ProximityIndex below; brightness counts 0 to 6, larger = closer.
  uint8_t counts[kNumProximity];
};

// Order of ProximityMessage::counts (as countsLeftWithLeftLeds, countsFrontWithLeftLeds,
// countsFrontWithRightLeds, countsRightWithRightLeds of Zumo32U4ProximitySensors).
enum ProximityIndex : uint8_t {
  kProxLeft = 0,
  kProxFrontLeft = 1,
  kProxFrontRight = 2,
  kProxRight = 3,
};

struct HeartbeatMessage {
  uint32_t clock_ms;  // the sender's millis()
  uint8_t flags;      // kFlag* bits
};

// ---- Little-endian field helpers. ----

inline void PutU16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFF);
  p[1] = static_cast<uint8_t>((v >> 8) & 0xFF);
}
inline uint16_t GetU16(const uint8_t* p) {
  return static_cast<uint16_t>(static_cast<uint16_t>(p[0]) | (static_cast<uint16_t>(p[1]) << 8));
}
inline void PutI16(uint8_t* p, int16_t v) { PutU16(p, static_cast<uint16_t>(v)); }
inline int16_t GetI16(const uint8_t* p) {
  // Two's complement reassembly without relying on implementation-defined narrowing.
  uint16_t u = GetU16(p);
  return u >= 0x8000u ? static_cast<int16_t>(-static_cast<int32_t>(0x10000u - u))
                      : static_cast<int16_t>(u);
}
inline void PutU32(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFF);
  p[1] = static_cast<uint8_t>((v >> 8) & 0xFF);
  p[2] = static_cast<uint8_t>((v >> 16) & 0xFF);
  p[3] = static_cast<uint8_t>((v >> 24) & 0xFF);
}
inline uint32_t GetU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

// True when sequence number `seq` is newer than `last`, with wrap-around: `seq` is 1 to 127
// steps ahead of `last` modulo 256 (so 0 is newer than 255, and 5 is not newer than 6 or 5).
inline bool SequenceNewer(uint8_t seq, uint8_t last) {
  const uint8_t ahead = static_cast<uint8_t>(seq - last);
  return ahead != 0 && ahead < 128;
}

// Saturates a motor speed to -400 to 400 (inputs beyond the range are clamped, not rejected).
inline int16_t SaturateSpeed(int32_t speed) {
  return speed > kMaxMotorSpeed    ? kMaxMotorSpeed
         : speed < -kMaxMotorSpeed ? static_cast<int16_t>(-kMaxMotorSpeed)
                                   : static_cast<int16_t>(speed);
}

// Saturates a proximity count to 0 to 6.
inline uint8_t SaturateProximity(int32_t count) {
  return count < 0                    ? 0
         : count > kMaxProximityCount ? kMaxProximityCount
                                      : static_cast<uint8_t>(count);
}

// CRC-16/CCITT-FALSE, bitwise (no table: 512 bytes of RAM matter on the 32U4). Pass the
// previous value as `crc` to continue a running CRC. Check value: "123456789" -> 0x29B1.
inline uint16_t Crc16(const uint8_t* data, size_t n, uint16_t crc = 0xFFFF) {
  for (size_t i = 0; i < n; ++i) {
    crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(data[i]) << 8));
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000u) ? static_cast<uint16_t>((crc << 1) ^ 0x1021u)
                            : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

// ---- Encoding. Each Encode* writes one whole frame into out (at least kMaxFrameSize bytes)
// and returns its size in bytes. ----

// Frames an arbitrary payload (len <= kMaxPayload; longer payloads are truncated).
inline size_t EncodeFrame(uint8_t type, uint8_t sequence, const uint8_t* payload, size_t len,
                          uint8_t* out) {
  if (len > kMaxPayload) len = kMaxPayload;
  out[0] = kStartByte;
  out[1] = kVersion;
  out[2] = type;
  out[3] = sequence;
  out[4] = static_cast<uint8_t>(len);
  if (len > 0) memcpy(out + kHeaderSize, payload, len);  // bytes, not a struct
  PutU16(out + kHeaderSize + len, Crc16(out + 1, kHeaderSize - 1 + len));
  return kHeaderSize + len + kCrcSize;
}

// Speeds are saturated to -400 to 400 before encoding.
inline size_t EncodeWheelSpeeds(const WheelSpeedsMessage& m, uint8_t sequence, uint8_t* out) {
  uint8_t p[4];
  PutI16(p, SaturateSpeed(m.left));
  PutI16(p + 2, SaturateSpeed(m.right));
  return EncodeFrame(kWheelSpeeds, sequence, p, sizeof(p), out);
}

// Counts are saturated to 0 to 6 before encoding.
inline size_t EncodeProximity(const ProximityMessage& m, uint8_t sequence, uint8_t* out) {
  uint8_t p[kNumProximity];
  for (size_t i = 0; i < kNumProximity; ++i) p[i] = SaturateProximity(m.counts[i]);
  return EncodeFrame(kProximity, sequence, p, sizeof(p), out);
}

inline size_t EncodeHeartbeat(const HeartbeatMessage& m, uint8_t sequence, uint8_t* out) {
  uint8_t p[5];
  PutU32(p, m.clock_ms);
  p[4] = m.flags;
  return EncodeFrame(kHeartbeat, sequence, p, sizeof(p), out);
}

// ---- Decoding. ----

// One validated frame (CRC, version and length checked).
struct Frame {
  uint8_t type;
  uint8_t sequence;
  uint8_t length;
  uint8_t payload[kMaxPayload];
};

// Payload decoders: return false when the frame is not of that type or has the wrong length.
// Decoded speeds are saturated to -400 to 400 and counts to 0 to 6.
inline bool DecodeWheelSpeeds(const Frame& f, WheelSpeedsMessage* m) {
  if (f.type != kWheelSpeeds || f.length != 4) return false;
  m->left = SaturateSpeed(GetI16(f.payload));
  m->right = SaturateSpeed(GetI16(f.payload + 2));
  return true;
}
inline bool DecodeProximity(const Frame& f, ProximityMessage* m) {
  if (f.type != kProximity || f.length != kNumProximity) return false;
  for (size_t i = 0; i < kNumProximity; ++i) m->counts[i] = SaturateProximity(f.payload[i]);
  return true;
}
inline bool DecodeHeartbeat(const Frame& f, HeartbeatMessage* m) {
  if (f.type != kHeartbeat || f.length != 5) return false;
  m->clock_ms = GetU32(f.payload);
  m->flags = f.payload[4];
  return true;
}

// Counters of what a Decoder has seen since construction (or ResetStats).
struct DecoderStats {
  uint32_t frames;         // valid frames delivered
  uint32_t garbage_bytes;  // bytes skipped while looking for a start byte
  uint32_t bad_crc;        // frames dropped for a CRC mismatch
  uint32_t bad_version;    // frames dropped for a version other than kVersion
  uint32_t bad_length;     // length > kMaxPayload, or not the size of a known type
  uint32_t unknown_type;   // valid CRC but a type this version does not know (dropped)
  uint32_t sequence_gaps;  // frames missing between consecutive sequence numbers
};

// Why the most recent frame was dropped (for logs); kNone until one is. Skipped garbage bytes
// are only counted (DecoderStats::garbage_bytes): they follow every dropped frame.
enum DecodeError : uint8_t {
  kNone = 0,
  kBadCrc,
  kBadVersion,
  kBadLength,
  kUnknownType,
};

// Incremental decoder: feed it bytes as they arrive, in any chunking; it calls back once per
// valid frame. It never allocates; its buffer holds at most one frame.
class Decoder {
 public:
  Decoder() { Reset(); }

  // Forgets buffered bytes and the sequence history (for a reopened port); keeps the stats.
  void Reset() {
    n_ = 0;
    have_sequence_ = false;
  }
  void ResetStats() { memset(&stats_, 0, sizeof(stats_)); }

  // Feeds one byte; calls on_frame(const Frame&) for each frame it completes (usually 0 or 1,
  // more when a rejected false start uncovered buffered frames).
  template <typename OnFrame>
  void Feed(uint8_t byte, OnFrame&& on_frame) {
    buf_[n_++] = byte;
    Process(on_frame);
  }

  template <typename OnFrame>
  void Feed(const uint8_t* data, size_t n, OnFrame&& on_frame) {
    for (size_t i = 0; i < n; ++i) Feed(data[i], on_frame);
  }

  const DecoderStats& stats() const { return stats_; }
  DecodeError last_error() const { return last_error_; }
  // Sum of every error counter: a quick "did anything go wrong" for logs.
  uint32_t errors() const {
    return stats_.garbage_bytes + stats_.bad_crc + stats_.bad_version + stats_.bad_length +
           stats_.unknown_type;
  }

 private:
  // Drops the first k buffered bytes.
  void Drop(size_t k) {
    if (k >= n_) {
      n_ = 0;
      return;
    }
    memmove(buf_, buf_ + k, n_ - k);
    n_ -= k;
  }

  // Rejects the frame candidate at buf_[0]: rescan from the byte after its start byte.
  void Reject(DecodeError why) {
    last_error_ = why;
    Drop(1);
  }

  template <typename OnFrame>
  void Process(OnFrame& on_frame) {
    while (n_ > 0) {
      // Skip to a start byte.
      if (buf_[0] != kStartByte) {
        size_t k = 1;
        while (k < n_ && buf_[k] != kStartByte) ++k;
        stats_.garbage_bytes += static_cast<uint32_t>(k);
        Drop(k);
        continue;
      }
      if (n_ >= 2 && buf_[1] != kVersion) {
        ++stats_.bad_version;
        Reject(kBadVersion);
        continue;
      }
      if (n_ >= kHeaderSize) {
        const uint8_t expected = PayloadSize(buf_[2]);
        if (buf_[4] > kMaxPayload || (expected != 0xFF && buf_[4] != expected)) {
          ++stats_.bad_length;
          Reject(kBadLength);
          continue;
        }
      }
      if (n_ < kHeaderSize) return;  // need more bytes
      const size_t len = buf_[4];
      const size_t total = kHeaderSize + len + kCrcSize;
      if (n_ < total) return;  // need more bytes
      const uint16_t crc = Crc16(buf_ + 1, kHeaderSize - 1 + len);
      if (GetU16(buf_ + kHeaderSize + len) != crc) {
        ++stats_.bad_crc;
        Reject(kBadCrc);
        continue;
      }
      // A valid frame.
      Frame f;
      f.type = buf_[2];
      f.sequence = buf_[3];
      f.length = static_cast<uint8_t>(len);
      memcpy(f.payload, buf_ + kHeaderSize, len);
      Drop(total);
      if (have_sequence_) {
        stats_.sequence_gaps += static_cast<uint8_t>(f.sequence - last_sequence_ - 1);
      }
      have_sequence_ = true;
      last_sequence_ = f.sequence;
      if (PayloadSize(f.type) == 0xFF) {
        ++stats_.unknown_type;
        last_error_ = kUnknownType;
        continue;
      }
      ++stats_.frames;
      on_frame(static_cast<const Frame&>(f));
    }
  }

  uint8_t buf_[kMaxFrameSize];
  size_t n_ = 0;
  bool have_sequence_ = false;
  uint8_t last_sequence_ = 0;
  DecoderStats stats_ = DecoderStats();
  DecodeError last_error_ = kNone;
};

}  // namespace zumo
}  // namespace forager

#endif  // FORAGER_ZUMO_PROTOCOL_H_
