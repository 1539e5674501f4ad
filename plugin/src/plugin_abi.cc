// The C entry point of plugin.h over forager::World.
#include "forager/plugin.h"

#include <cstring>
#include <string>

#include "forager/world.h"

struct forager_plugin {
  std::unique_ptr<forager::World> world;
  std::string last_error;
};

namespace {

forager_plugin* g_installed = nullptr;

void CopyError(const std::string& message, char* error, size_t error_size) {
  if (error == nullptr || error_size == 0) return;
  std::strncpy(error, message.c_str(), error_size - 1);
  error[error_size - 1] = '\0';
}

// Runs inside the host's mj_step (from mj_forward, before actuation and integration): parked
// and cleared pucks are put back on their parking poses at rest, as World::Step does after its
// mj_step, so the host's step moves them by one step's fall at most (none in x and y), and
// the next one puts them back.
void ControlCallback(const mjModel*, mjData*) {
  if (g_installed == nullptr) return;
  g_installed->world->HoldParkedPucks();
  std::string error;
  if (!g_installed->world->ControlIfDue(&error)) {
    g_installed->last_error = error;
    mju_warning_s("forager: %s", error.c_str());
  }
}

}  // namespace

extern "C" {

int32_t forager_plugin_abi_version(void) { return FORAGER_PLUGIN_ABI_VERSION; }

forager_plugin* forager_plugin_attach(mjModel* m, mjData* d, const char* scene_path,
                                      uint64_t seed, const char* events_path, char* error,
                                      size_t error_size) {
  forager::WorldOptions options;
  options.scene_path = scene_path != nullptr ? scene_path : "(scene)";
  options.seed = seed;
  options.events_path = events_path != nullptr ? events_path : "";
  // m and d are the host's, and so are their sizes: every puck keeps its joints.
  options.dormant_pucks = false;
  std::string message;
  auto world = forager::World::Create(m, d, options, &message);
  if (!world) {
    CopyError(message, error, error_size);
    return nullptr;
  }
  auto* p = new forager_plugin;
  p->world = std::move(world);
  return p;
}

int32_t forager_plugin_step(forager_plugin* p, char* error, size_t error_size) {
  std::string message;
  if (!p->world->Step(&message)) {
    CopyError(message, error, error_size);
    return 1;
  }
  return 0;
}

void forager_plugin_install_control(forager_plugin* p) {
  g_installed = p;
  mjcb_control = ControlCallback;
}

int32_t forager_plugin_done(const forager_plugin* p) { return p->world->Done() ? 1 : 0; }

int32_t forager_plugin_deposited(const forager_plugin* p) { return p->world->deposited(); }

int32_t forager_plugin_key(forager_plugin* p, char key) {
  auto k = forager::ParseBeaconKey(key);
  if (!k) return -1;
  p->world->CommandBeacon(k->beacon, k->move);
  return 0;
}

void forager_plugin_detach(forager_plugin* p) {
  if (p == nullptr) return;
  if (g_installed == p) {
    mjcb_control = nullptr;
    g_installed = nullptr;
  }
  p->world->Finish();
  delete p;
}

}  // extern "C"
