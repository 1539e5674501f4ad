// The Pi's end of the Zumo 32U4 serial link (what the thesis' zumo_comms_node did): sends wheel
// speeds and heartbeats, receives proximity readings and heartbeat replies, notices a lost port
// and reopens it when it comes back (a USB adapter re-plugged, a symlink re-pointed).
//
// Not thread-safe; one owner (the bridge loop) calls it.
#ifndef FORAGER_BRIDGE_ZUMO_LINK_H_
#define FORAGER_BRIDGE_ZUMO_LINK_H_

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "forager/bridge/serial_port.h"
#include "forager/robot_io.h"
#include "forager/zumo_protocol.h"

namespace forager::bridge {

struct ZumoLinkOptions {
  std::string device = "/dev/serial0";  // the Pi's UART (PL011 with Bluetooth moved off it)
  int baud = 57600;                     // must match kBridgeBaud in zumo_bridge.ino; never 1200
  int reconnect_ms = 500;               // a lost port is retried this often, ms
  int heartbeat_ms = 500;               // a heartbeat goes down this often, ms
  int write_timeout_ms = 50;            // a write waits at most this long for buffer room, ms
};

// Counters for logs and tests.
struct ZumoLinkStats {
  uint64_t wheel_frames_sent = 0;
  uint64_t heartbeats_sent = 0;
  uint64_t heartbeats_received = 0;
  uint64_t proximity_received = 0;
  uint64_t losses = 0;      // times the port was lost
  uint64_t reconnects = 0;  // times it was reopened after a loss
};

class ZumoLink {
 public:
  using Clock = std::chrono::steady_clock;

  explicit ZumoLink(ZumoLinkOptions options) : options_(std::move(options)) {}
  ~ZumoLink() { Close(); }
  ZumoLink(const ZumoLink&) = delete;
  ZumoLink& operator=(const ZumoLink&) = delete;

  // First open. Fails (false, *error naming the device) on a missing device, a refused baud
  // (1200) or a device that is not a terminal; a robot that starts without its Zumo link is
  // misconfigured, so unlike a later loss this is not retried.
  bool Open(std::string* error);
  void Close();
  bool connected() const { return port_.is_open(); }

  // While disconnected, tries to reopen the port (at most every reconnect_ms). Returns true when
  // connected (already or now).
  bool EnsureConnected();

  // Sends wheel speeds, -400 to 400 (saturated), and a heartbeat when one is due. kLost when
  // the port went away (it is closed; EnsureConnected reopens it).
  IoStatus SendWheels(int16_t left, int16_t right);

  // Reads and decodes what has arrived, waiting at most timeout_ms for the first byte.
  IoStatus Poll(int timeout_ms);
  // Decodes bytes from the Zumo as Poll does with what it reads (for Poll, and for the fuzzer
  // of the host side, tests/fuzz/fuzz_zumo_host.cc).
  void Receive(const uint8_t* data, size_t n);

  // Best effort: writes a zero-speed frame if the port is open; never blocks for long.
  void StopWheels();

  // The latest proximity counts (left, front-left, front-right, right; 0 to 6) and whether any
  // arrived since the port was (re)opened.
  const std::array<uint8_t, zumo::kNumProximity>& proximity() const { return proximity_; }
  bool has_proximity() const { return has_proximity_; }
  // When the latest proximity reading arrived (its own arrival: heartbeats and other frames do
  // not refresh it); Clock::time_point::min() when none has since the port was (re)opened.
  Clock::time_point proximity_time() const { return proximity_time_; }
  // True when a proximity reading arrived since the port was (re)opened and is younger than
  // max_age_s at `now`.
  bool ProximityFresh(double max_age_s, Clock::time_point now = Clock::now()) const;
  // Time since the last valid frame of any type from the Zumo (a large value if none yet).
  double seconds_since_rx() const;
  // True when the Zumo's last heartbeat said its watchdog holds the motors.
  bool zumo_watchdog_tripped() const { return zumo_tripped_; }

  const zumo::DecoderStats& decoder_stats() const { return decoder_.stats(); }
  const ZumoLinkStats& stats() const { return stats_; }
  const std::string& last_error() const { return last_error_; }
  const ZumoLinkOptions& options() const { return options_; }
  int fd() const { return port_.fd(); }

 private:
  IoStatus Send(const uint8_t* frame, size_t n);
  void MarkLost();

  ZumoLinkOptions options_;
  SerialPort port_;
  int stop_fd_ = -1;  // the descriptor registered with the signal handler (emergency_stop.h)
  zumo::Decoder decoder_;
  std::array<uint8_t, zumo::kNumProximity> proximity_ = {0, 0, 0, 0};
  bool has_proximity_ = false;
  bool zumo_tripped_ = false;
  Clock::time_point last_rx_ = Clock::time_point::min();
  Clock::time_point proximity_time_ = Clock::time_point::min();
  Clock::time_point last_heartbeat_ = Clock::time_point::min();
  Clock::time_point last_attempt_ = Clock::time_point::min();
  ZumoLinkStats stats_;
  std::string last_error_;
};

}  // namespace forager::bridge

#endif  // FORAGER_BRIDGE_ZUMO_LINK_H_
