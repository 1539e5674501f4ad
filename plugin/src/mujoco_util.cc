#include "forager/mujoco_util.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <regex>

namespace forager {

bool NameMatchesPattern(const std::string& name, const std::string& pattern) {
  const size_t star = pattern.find('*');
  if (star == std::string::npos) return name == pattern;
  const std::string head = pattern.substr(0, star), tail = pattern.substr(star + 1);
  return name.size() >= head.size() + tail.size() && name.compare(0, head.size(), head) == 0 &&
         name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
}

namespace {

std::mutex g_mutex;
std::vector<std::string> g_warnings;

void OnError(const char* msg) {
  std::fprintf(stderr, "MuJoCo error: %s\n", msg);
  std::fflush(stderr);
  std::_Exit(1);
}

void OnWarning(const char* msg) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_warnings.emplace_back(msg);
  std::fprintf(stderr, "MuJoCo warning: %s\n", msg);
}

// MuJoCo's compiler messages span lines and spell tinyxml's "Line number=N"; make them one
// line that says "line N" so that the caller's "FILE: message" reads as a location.
std::string OneLine(const char* msg) {
  std::string s = std::regex_replace(std::string(msg), std::regex("Line number=([0-9]+)"),
                                     "line $1");
  s = std::regex_replace(s, std::regex("\\s*\n\\s*"), "; ");
  while (!s.empty() && (s.back() == ' ' || s.back() == ';')) s.pop_back();
  return s;
}

}  // namespace

void InstallMujocoHandlers() {
  mju_user_error = OnError;
  mju_user_warning = OnWarning;
}

const std::vector<std::string>& MujocoWarnings() { return g_warnings; }

void ClearMujocoWarnings() {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_warnings.clear();
}

ModelPtr LoadModel(const std::string& path, std::string* error) {
  if (access(path.c_str(), R_OK) != 0) {
    *error = path + ": no such file or not readable";
    return nullptr;
  }
  char buf[1024] = {0};
  mjModel* m = mj_loadXML(path.c_str(), nullptr, buf, sizeof(buf));
  if (m == nullptr) {
    *error = path + ": " + (buf[0] ? OneLine(buf) : "MuJoCo could not compile the model");
    return nullptr;
  }
  return ModelPtr(m);
}

namespace {

// Compiles `xml` as if it were the text of the file at `path`, without writing it: MuJoCo's
// loader looks every file up in the VFS first, by its name without the folder, so the main
// file is found there and its includes and assets on disk beside it. Messages name `label`.
ModelPtr CompileText(const std::string& path, const std::string& xml, const std::string& label,
                     std::string* error) {
  const size_t slash = path.find_last_of('/');
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, base.c_str(), static_cast<int>(xml.size())) != 0) {
    *error = label + ": cannot hold the model's text in MuJoCo's virtual file system";
    return nullptr;
  }
  const int f = mj_findFileVFS(&vfs, base.c_str());
  std::memcpy(vfs.filedata[f], xml.data(), xml.size());
  char buf[1024] = {0};
  mjModel* m = mj_loadXML(path.c_str(), &vfs, buf, sizeof(buf));
  mj_deleteVFS(&vfs);
  if (m == nullptr) {
    *error = label + ": " + (buf[0] ? OneLine(buf) : "MuJoCo could not compile the model");
    return nullptr;
  }
  return ModelPtr(m);
}

}  // namespace

ModelPtr LoadModelFromString(const std::string& xml, const std::string& name, std::string* error,
                             const std::string& dir) {
  return CompileText(dir + "/.forager_inline.xml", xml, name, error);
}

ModelPtr CompileAs(const std::string& path, const std::string& xml, std::string* error) {
  return CompileText(path, xml, path, error);
}

}  // namespace forager
