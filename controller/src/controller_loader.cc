#include "forager/controller_loader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "forager/utf8.h"

namespace forager {
namespace {

constexpr size_t kMaxDescribeBytes = size_t{1} << 20;
constexpr size_t kMaxEventNameBytes = 64;

// A copy of text from a library: at most max_bytes (a missing NUL terminator is no overrun),
// control characters (other than newline and tab when keep_lines) as spaces, bytes that are
// not UTF-8 as '?'. NULL gives "".
std::string ForeignText(const char* text, size_t max_bytes, bool keep_lines = false) {
  if (text == nullptr) return "";
  const size_t n = strnlen(text, max_bytes);
  const auto* s = reinterpret_cast<const unsigned char*>(text);
  std::string out;
  out.reserve(n);
  for (size_t i = 0; i < n;) {
    const size_t len = Utf8SequenceLength(std::string_view(text + i, n - i));
    if (len == 0) {
      out += '?';
      ++i;
    } else if (len == 1 && (s[i] < 0x20 || s[i] == 0x7F)) {
      out += keep_lines && (s[i] == '\n' || s[i] == '\t') ? static_cast<char>(s[i]) : ' ';
      ++i;
    } else {
      out.append(text + i, len);
      i += len;
    }
  }
  return out;
}

bool ValidEventName(const std::string& name) {
  if (name.empty() || name.size() > kMaxEventNameBytes) return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

// Checks the events of a command from the library: their count, kinds and times, and that
// each detail is NUL-terminated (one that is not is cut to FORAGER_EVENT_DETAIL_SIZE - 1
// bytes). Returns "" or what is wrong.
std::string CheckEvents(forager_command* c) {
  if (c->num_events < 0 || c->num_events > FORAGER_MAX_EVENTS_PER_STEP) {
    return "num_events " + std::to_string(c->num_events) + " (0 to " +
           std::to_string(FORAGER_MAX_EVENTS_PER_STEP) + ")";
  }
  for (int i = 0; i < c->num_events; ++i) {
    forager_event& e = c->events[i];
    const std::string at = "event " + std::to_string(i);
    if (e.kind < FORAGER_EVENT_EXPERIMENT_START || e.kind > FORAGER_EVENT_EXPERIMENT_END) {
      return at + ": unknown kind " + std::to_string(e.kind);
    }
    if (!std::isfinite(e.time_s)) return at + ": time is not finite";
    if (strnlen(e.detail, FORAGER_EVENT_DETAIL_SIZE) == FORAGER_EVENT_DETAIL_SIZE) {
      e.detail[FORAGER_EVENT_DETAIL_SIZE - 1] = '\0';
    }
    // Bytes that are not UTF-8 become '?': the detail goes into logs that are read back as
    // text. Commas, quotes and line breaks stay; the CSV writers quote them.
    const std::string clean = ToUtf8(e.detail);
    std::memcpy(e.detail, clean.c_str(), clean.size() + 1);  // never longer: one byte each
  }
  return "";
}

template <typename Fn>
bool Resolve(void* handle, const char* symbol, const std::string& path, Fn* fn,
             std::string* error) {
  dlerror();
  void* p = dlsym(handle, symbol);
  if (p == nullptr) {
    *error = "controller library " + path + ": missing symbol " + symbol;
    return false;
  }
  *fn = reinterpret_cast<Fn>(p);
  return true;
}

}  // namespace

std::unique_ptr<ControllerLibrary> ControllerLibrary::Open(const std::string& path,
                                                           std::string* error) {
  if (access(path.c_str(), R_OK) != 0) {
    *error = "controller library " + path + ": no such file";
    return nullptr;
  }
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    *error = "controller library " + path + ": " + (why ? why : "dlopen failed");
    return nullptr;
  }
  std::unique_ptr<ControllerLibrary> lib(new ControllerLibrary());
  lib->path_ = path;
  lib->handle_ = handle;
  // The version first: a library built for another ABI may not have this one's functions, and
  // its author needs to hear which versions differ, not which symbol is missing.
  if (!Resolve(handle, "forager_controller_abi_version", path, &lib->version_fn_, error)) {
    return nullptr;
  }
  const int32_t version = lib->version_fn_();
  if (version != FORAGER_CONTROLLER_ABI_VERSION) {
    *error = "controller library " + path + ": built for controller ABI version " +
             std::to_string(version) + ", this host speaks version " +
             std::to_string(FORAGER_CONTROLLER_ABI_VERSION) +
             " (rebuild it against this host's forager/controller_abi.h)";
    return nullptr;
  }
  // Then every other function of the ABI, before calling any.
  bool ok = Resolve(handle, "forager_controller_name", path, &lib->name_fn_, error) &&
            Resolve(handle, "forager_controller_create", path, &lib->create_fn_, error) &&
            Resolve(handle, "forager_controller_step", path, &lib->step_fn_, error) &&
            Resolve(handle, "forager_controller_finish", path, &lib->finish_fn_, error) &&
            Resolve(handle, "forager_controller_describe", path, &lib->describe_fn_, error) &&
            Resolve(handle, "forager_controller_last_error", path, &lib->last_error_fn_,
                    error) &&
            Resolve(handle, "forager_controller_destroy", path, &lib->destroy_fn_, error) &&
            Resolve(handle, "forager_event_name", path, &lib->event_name_fn_, error);
  if (!ok) return nullptr;
  // Its name and event names, read once and checked: they go into every log and run.json.
  const char* name = lib->name_fn_();
  if (name == nullptr || *name == '\0') {
    *error = "controller library " + path + ": forager_controller_name() returned " +
             (name == nullptr ? "NULL" : "\"\"") + " (the ABI wants a short static name)";
    return nullptr;
  }
  lib->name_ = ForeignText(name, kMaxMessageBytes);
  for (int32_t k = FORAGER_EVENT_EXPERIMENT_START; k <= FORAGER_EVENT_EXPERIMENT_END; ++k) {
    const char* event = lib->event_name_fn_(k);
    std::string text = ForeignText(event, kMaxEventNameBytes + 1);
    if (event == nullptr || !ValidEventName(text)) {
      *error = "controller library " + path + ": forager_event_name(" + std::to_string(k) +
               ") returned " + (event == nullptr ? "NULL" : "\"" + text + "\"") +
               " (expected a name of a-z, 0-9 and _, at most " +
               std::to_string(kMaxEventNameBytes) + " bytes)";
      return nullptr;
    }
    lib->event_names_[k] = std::move(text);
  }
  return lib;
}

const char* ControllerLibrary::EventName(int32_t kind) const {
  if (kind < FORAGER_EVENT_EXPERIMENT_START || kind > FORAGER_EVENT_EXPERIMENT_END) return "";
  return event_names_[kind].c_str();
}

std::string ControllerLibrary::DefaultPath() {
  if (const char* env = std::getenv("FORAGER_CONTROLLER"); env != nullptr && *env != '\0') {
    return env;
  }
  std::vector<char> buf(4096);
  ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  std::string exe = n > 0 ? std::string(buf.data(), static_cast<size_t>(n)) : std::string();
  std::string dir = exe.substr(0, exe.find_last_of('/'));
  return dir + "/../lib/libforager_priority.so";
}

ControllerLibrary::~ControllerLibrary() {
  if (handle_ != nullptr) dlclose(handle_);
}

std::unique_ptr<ControllerInstance> ControllerLibrary::Create(const std::string& params_json,
                                                              uint64_t seed,
                                                              std::string* error) const {
  // The message is read within the buffer handed over, whether or not it was terminated.
  char message[kMaxMessageBytes] = {0};
  forager_controller* c = create_fn_(params_json.c_str(), seed, message, sizeof(message));
  if (c == nullptr) {
    const std::string text = ForeignText(message, sizeof(message));
    *error = !text.empty() ? text
                           : "controller library " + path_ + " refused its parameters (no message)";
    return nullptr;
  }
  return std::unique_ptr<ControllerInstance>(new ControllerInstance(this, c));
}

ControllerInstance::~ControllerInstance() { lib_->destroy_fn_(c_); }

bool ControllerInstance::Step(const forager_observation& obs, forager_command* out,
                              std::string* error) {
  *out = forager_command();
  const int32_t rc = lib_->step_fn_(c_, &obs, out);
  std::string broken;
  if (rc == 0) {
    if (!std::isfinite(out->left_mps) || !std::isfinite(out->right_mps)) {
      broken = "a wheel speed that is not finite";
    } else if (out->gripper < FORAGER_GRIPPER_KEEP || out->gripper > FORAGER_GRIPPER_CLOSE) {
      broken = "gripper " + std::to_string(out->gripper) + " (0 to 2)";
    } else {
      broken = CheckEvents(out);
    }
    if (broken.empty()) return true;
    *error = "controller library " + lib_->path_ + ": step returned " + broken;
  } else {
    const char* message = lib_->last_error_fn_(c_);
    const std::string text = ForeignText(message, ControllerLibrary::kMaxMessageBytes);
    *error = !text.empty() ? text
             : message == nullptr
                 ? "controller library " + lib_->path_ +
                       ": step failed and forager_controller_last_error() returned NULL"
                 : "controller library " + lib_->path_ + ": step failed (no message)";
  }
  *out = forager_command();  // stopped: whatever the library left there is not acted on
  return false;
}

void ControllerInstance::Finish(double time_s, forager_command* out) {
  *out = forager_command();
  lib_->finish_fn_(c_, time_s, out);
  out->left_mps = 0;
  out->right_mps = 0;
  if (out->gripper < FORAGER_GRIPPER_KEEP || out->gripper > FORAGER_GRIPPER_CLOSE) {
    out->gripper = FORAGER_GRIPPER_KEEP;
  }
  if (out->num_events < 0 || out->num_events > FORAGER_MAX_EVENTS_PER_STEP) out->num_events = 0;
  // Keep the valid events, in order.
  int kept = 0;
  for (int i = 0; i < out->num_events; ++i) {
    forager_command one = forager_command();
    one.num_events = 1;
    one.events[0] = out->events[i];
    if (CheckEvents(&one).empty()) out->events[kept++] = one.events[0];
  }
  out->num_events = kept;
}

std::string ControllerInstance::Describe() const {
  const char* text = lib_->describe_fn_(c_);
  return text == nullptr ? "{}" : ForeignText(text, kMaxDescribeBytes, /*keep_lines=*/true);
}

}  // namespace forager
