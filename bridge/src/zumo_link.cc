#include "forager/bridge/zumo_link.h"

#include "forager/bridge/emergency_stop.h"

namespace forager::bridge {

bool ZumoLink::Open(std::string* error) {
  last_attempt_ = Clock::now();
  if (!port_.Open(options_.device, options_.baud, error)) {
    last_error_ = *error;
    return false;
  }
  decoder_.Reset();
  has_proximity_ = false;
  proximity_time_ = Clock::time_point::min();
  stop_fd_ = port_.fd();
  SetEmergencyStopFd(stop_fd_);
  return true;
}

void ZumoLink::Close() {
  // The port may already be closed (SerialPort closes itself on a loss): clear what was
  // registered, not what is open.
  ClearEmergencyStopFd(stop_fd_);
  stop_fd_ = -1;
  port_.Close();
}

bool ZumoLink::EnsureConnected() {
  if (port_.is_open()) return true;
  const auto now = Clock::now();
  if (last_attempt_ != Clock::time_point::min() &&
      now - last_attempt_ < std::chrono::milliseconds(options_.reconnect_ms)) {
    return false;
  }
  std::string error;
  if (!Open(&error)) return false;
  ++stats_.reconnects;
  // Stop first: whatever the Zumo last heard is stale.
  StopWheels();
  return true;
}

void ZumoLink::MarkLost() {
  Close();
  ++stats_.losses;
  last_attempt_ = Clock::now();
}

IoStatus ZumoLink::Send(const uint8_t* frame, size_t n) {
  if (!port_.is_open()) return IoStatus::kLost;
  IoStatus s = port_.Write(frame, n, options_.write_timeout_ms, &last_error_);
  if (s == IoStatus::kLost) MarkLost();
  return s;
}

IoStatus ZumoLink::SendWheels(int16_t left, int16_t right) {
  uint8_t frame[zumo::kMaxFrameSize];
  size_t n = zumo::EncodeWheelSpeeds({left, right}, NextZumoSequence(), frame);
  IoStatus s = Send(frame, n);
  if (s != IoStatus::kOk) return s;
  ++stats_.wheel_frames_sent;
  const auto now = Clock::now();
  if (last_heartbeat_ == Clock::time_point::min() ||
      now - last_heartbeat_ >= std::chrono::milliseconds(options_.heartbeat_ms)) {
    const uint32_t ms = static_cast<uint32_t>(
        std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count());
    n = zumo::EncodeHeartbeat({ms, 0}, NextZumoSequence(), frame);
    s = Send(frame, n);
    if (s != IoStatus::kOk) return s;
    last_heartbeat_ = now;
    ++stats_.heartbeats_sent;
  }
  return IoStatus::kOk;
}

void ZumoLink::StopWheels() {
  if (!port_.is_open()) return;
  uint8_t frame[zumo::kMaxFrameSize];
  size_t n = zumo::EncodeWheelSpeeds({0, 0}, NextZumoSequence(), frame);
  if (Send(frame, n) == IoStatus::kOk) ++stats_.wheel_frames_sent;
}

IoStatus ZumoLink::Poll(int timeout_ms) {
  if (!port_.is_open()) return IoStatus::kLost;
  uint8_t buf[256];
  int wait = timeout_ms;
  for (;;) {
    size_t got = 0;
    IoStatus s = port_.Read(buf, sizeof(buf), wait, &got, &last_error_);
    if (s == IoStatus::kLost) {
      MarkLost();
      return s;
    }
    if (s != IoStatus::kOk) return s;
    if (got == 0) return IoStatus::kOk;
    Receive(buf, got);
    wait = 0;  // drain what is there, then return
  }
}

void ZumoLink::Receive(const uint8_t* data, size_t n) {
  decoder_.Feed(data, n, [this](const zumo::Frame& f) {
    last_rx_ = Clock::now();
    zumo::ProximityMessage prox;
    zumo::HeartbeatMessage beat;
    if (zumo::DecodeProximity(f, &prox)) {
      for (size_t i = 0; i < zumo::kNumProximity; ++i) proximity_[i] = prox.counts[i];
      has_proximity_ = true;
      proximity_time_ = last_rx_;
      ++stats_.proximity_received;
    } else if (zumo::DecodeHeartbeat(f, &beat)) {
      zumo_tripped_ = (beat.flags & zumo::kFlagWatchdogTripped) != 0;
      ++stats_.heartbeats_received;
    }
  });
}

bool ZumoLink::ProximityFresh(double max_age_s, Clock::time_point now) const {
  if (!has_proximity_ || proximity_time_ == Clock::time_point::min()) return false;
  return std::chrono::duration<double>(now - proximity_time_).count() < max_age_s;
}

double ZumoLink::seconds_since_rx() const {
  if (last_rx_ == Clock::time_point::min()) return 1e9;
  return std::chrono::duration<double>(Clock::now() - last_rx_).count();
}

}  // namespace forager::bridge
