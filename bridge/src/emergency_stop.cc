#include "forager/bridge/emergency_stop.h"

#include <errno.h>
#include <signal.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>

#include "forager/zumo_protocol.h"

namespace forager::bridge {
namespace {

std::atomic<int> g_stop_fd{-1};
std::atomic<bool> g_stop_requested{false};
std::atomic<uint8_t> g_zumo_sequence{0};
static_assert(std::atomic<uint8_t>::is_always_lock_free, "the signal handler needs it");

void OnStopSignal(int /*signum*/) {
  const int saved_errno = errno;
  const int fd = g_stop_fd.load();
  if (fd >= 0) {
    uint8_t frame[zumo::kMaxFrameSize];
    const size_t n = zumo::EncodeWheelSpeeds({0, 0}, NextZumoSequence(), frame);
    ssize_t ignored = write(fd, frame, n);
    (void)ignored;
  }
  g_stop_requested.store(true);
  errno = saved_errno;
}

}  // namespace

void SetEmergencyStopFd(int fd) { g_stop_fd.store(fd); }

void ClearEmergencyStopFd(int fd) {
  if (fd < 0) return;
  g_stop_fd.compare_exchange_strong(fd, -1);
}

std::atomic<bool>& StopRequested() { return g_stop_requested; }

uint8_t NextZumoSequence() { return g_zumo_sequence.fetch_add(1); }

void InstallStopSignalHandlers() {
  struct sigaction sa = {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking camera read returns early
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

}  // namespace forager::bridge
