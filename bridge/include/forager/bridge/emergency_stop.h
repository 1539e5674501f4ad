// SIGINT / SIGTERM handling for forager-bupimo: the wheels stop FIRST, from inside the signal
// handler, by writing a zero-speed frame straight to the Zumo's serial descriptor (encoding is
// plain arithmetic and write(2) is async-signal-safe); then the loop sees the stop flag, lets
// the controller finish (experiment_end) and stops the wheels again through the normal path.
//
// The Zumo acts only on frames newer than the last it accepted (zumo_firmware_core.h), so the
// handler's frame takes the next number of the one counter every frame to the Zumo takes
// (NextZumoSequence): it is newer than every frame sent before it, and a drive frame that the
// loop had numbered but not yet written when the signal came is older, hence refused.
#ifndef FORAGER_BRIDGE_EMERGENCY_STOP_H_
#define FORAGER_BRIDGE_EMERGENCY_STOP_H_

#include <atomic>

namespace forager::bridge {

// The descriptor the handler writes the stop frame to; -1 for none. ZumoLink keeps it current.
void SetEmergencyStopFd(int fd);
// Clears it if it is still `fd` (a closing port must not leave a stale descriptor behind).
void ClearEmergencyStopFd(int fd);

// The sequence number of the next frame to the Zumo (the Pi's one counter, zumo_protocol.h),
// shared by ZumoLink and the signal handler. Lock-free, async-signal-safe.
uint8_t NextZumoSequence();

// Installs handlers for SIGINT and SIGTERM that stop the wheels and set the flag returned by
// StopRequested(). Safe to call more than once.
void InstallStopSignalHandlers();

// The flag the handlers set (the loop polls it; tests may set it too).
std::atomic<bool>& StopRequested();

}  // namespace forager::bridge

#endif  // FORAGER_BRIDGE_EMERGENCY_STOP_H_
