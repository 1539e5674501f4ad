// Loads a controller shared library through the C ABI alone (controller_abi.h) and wraps its
// handles in RAII types. Both hosts, the MuJoCo plugin and forager-bupimo, use only this.
//
// A controller library is someone else's code, so everything that comes back across the ABI
// is checked here, once, for both hosts: strings are copied with a bound (NULL, missing NUL
// terminators, control characters and bytes that are not UTF-8 cannot reach a log, a JSON
// file or a terminal), event names must be the ABI's vocabulary, and every command a step
// returns is validated (finite wheel speeds, a known gripper request, 0 to
// FORAGER_MAX_EVENTS_PER_STEP events of known kinds with finite times, NUL-terminated details).
// A violation is an error naming the library. What cannot be checked from outside: a library
// that crashes or never returns takes its host with it.
#ifndef FORAGER_CONTROLLER_LOADER_H_
#define FORAGER_CONTROLLER_LOADER_H_

#include <cstdint>
#include <memory>
#include <string>

#include "forager/controller_abi.h"

namespace forager {

class ControllerInstance;

// One dlopen()ed controller library. Outlives every instance created from it.
class ControllerLibrary {
 public:
  // Opens the library at `path`, checks its ABI version (before looking up anything else),
  // resolves every other ABI function and reads its name and event names. Returns nullptr and
  // writes a message naming the path and the problem (missing file, missing symbol, "built for
  // controller ABI version N, this host speaks version 1", a NULL or unusable name, an event
  // name that is not the ABI's) into *error on failure.
  static std::unique_ptr<ControllerLibrary> Open(const std::string& path, std::string* error);

  // The library that this build installs next to the forager executable
  // (<exe dir>/../lib/libforager_priority.so), or $FORAGER_CONTROLLER when set.
  static std::string DefaultPath();

  ~ControllerLibrary();
  ControllerLibrary(const ControllerLibrary&) = delete;
  ControllerLibrary& operator=(const ControllerLibrary&) = delete;

  // Creates one instance; nullptr with *error set (the controller's own message, at most
  // kMaxMessageBytes, read within the buffer it was given) on failure.
  std::unique_ptr<ControllerInstance> Create(const std::string& params_json, uint64_t seed,
                                             std::string* error) const;

  const std::string& path() const { return path_; }
  // The library's forager_controller_name, as read (and checked) by Open.
  const std::string& name() const { return name_; }
  int32_t abi_version() const { return version_fn_(); }
  // The library's string form of an event kind, as read (and checked) by Open; "" for a kind
  // outside the ABI's vocabulary. Never NULL.
  const char* EventName(int32_t kind) const;

  // Longest message or name kept from the library, bytes.
  static constexpr size_t kMaxMessageBytes = 1024;

 private:
  friend class ControllerInstance;
  ControllerLibrary() = default;

  std::string path_;
  std::string name_;
  std::string event_names_[FORAGER_EVENT_EXPERIMENT_END + 1];
  void* handle_ = nullptr;
  int32_t (*version_fn_)() = nullptr;
  const char* (*name_fn_)() = nullptr;
  forager_controller* (*create_fn_)(const char*, uint64_t, char*, size_t) = nullptr;
  int32_t (*step_fn_)(forager_controller*, const forager_observation*, forager_command*) = nullptr;
  void (*finish_fn_)(forager_controller*, double, forager_command*) = nullptr;
  const char* (*describe_fn_)(forager_controller*) = nullptr;
  const char* (*last_error_fn_)(forager_controller*) = nullptr;
  void (*destroy_fn_)(forager_controller*) = nullptr;
  const char* (*event_name_fn_)(int32_t) = nullptr;
};

// One controller handle (one robot).
class ControllerInstance {
 public:
  ~ControllerInstance();
  ControllerInstance(const ControllerInstance&) = delete;
  ControllerInstance& operator=(const ControllerInstance&) = delete;

  // Returns false on a refused observation or a command that breaks the ABI's rules; out is
  // then a stopped command (zero speeds, gripper kept, no events), whatever the library wrote,
  // and *error says why (the controller's message, or one naming the library).
  bool Step(const forager_observation& obs, forager_command* out, std::string* error);
  // Ends the experiment. out gets zero speeds and the library's valid events (experiment_end);
  // events that break the rules are dropped.
  void Finish(double time_s, forager_command* out);
  // The library's description (JSON text), "{}" when it returns NULL.
  std::string Describe() const;

 private:
  friend class ControllerLibrary;
  ControllerInstance(const ControllerLibrary* lib, forager_controller* c) : lib_(lib), c_(c) {}
  const ControllerLibrary* lib_;
  forager_controller* c_;
};

}  // namespace forager

#endif  // FORAGER_CONTROLLER_LOADER_H_
