#include "forager/install_paths.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace forager {
namespace {

namespace fs = std::filesystem;

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

}  // namespace

std::string PluginLibraryDir() {
  // The shared object that holds this very function.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&PluginLibraryDir), &info) == 0 || info.dli_fname == nullptr) {
    return ".";
  }
  std::error_code ec;
  fs::path lib = fs::absolute(info.dli_fname, ec);
  if (ec) lib = info.dli_fname;
  return lib.parent_path().lexically_normal().string();
}

std::string DataDir() {
  return (fs::path(PluginLibraryDir()) / ".." / "share" / "forager").lexically_normal().string();
}

std::string DefaultControllerPath() {
  if (const char* env = std::getenv("FORAGER_CONTROLLER"); env != nullptr && *env != '\0') {
    return env;
  }
  return PluginLibraryDir() + "/libforager_priority.so";
}

std::string FindScene(const std::string& path) {
  if (path.empty() || Exists(path)) return path;
  const fs::path p(path);
  if (p.is_absolute()) return path;
  const fs::path data(DataDir());
  for (const fs::path& candidate : {data / p, data / "models" / p}) {
    if (Exists(candidate)) return candidate.lexically_normal().string();
  }
  return path;
}

}  // namespace forager
