#include "options.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "command.h"
#include "forager/run_record.h"

namespace forager::cli {
namespace {

// "" when `text` is a seed, else why not.
std::string SeedProblem(const std::string& text) {
  if (text.empty()) return "empty seed";
  for (char c : text) {
    if (c < '0' || c > '9') {
      return "seed '" + text + "' is not a whole number 0..18446744073709551615";
    }
  }
  errno = 0;
  std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE) return "seed " + text + " is larger than 18446744073709551615";
  return "";
}

}  // namespace

const CLI::Validator& FiniteNumber() {
  static const CLI::Validator v(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        double x = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size()) return "'" + s + "' is not a number";
        if (!std::isfinite(x)) return "'" + s + "' is not a finite number";
        return "";
      },
      "FINITE");
  return v;
}

const CLI::Validator& SeedValue() {
  static const CLI::Validator v([](std::string& s) { return SeedProblem(s); }, "SEED");
  return v;
}

uint64_t ParseSeed(const std::string& flag, const std::string& text) {
  std::string why = SeedProblem(text);
  if (!why.empty()) throw BadInput(flag + ": " + why);
  return std::strtoull(text.c_str(), nullptr, 10);
}

std::map<std::string, std::string> ParseSceneSet(const std::string& flag,
                                                 const std::vector<std::string>& words) {
  std::map<std::string, std::string> set;
  for (const auto& w : words) {
    const size_t eq = w.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw BadInput(flag + " " + w + ": expected KEY=VALUE, e.g. " + flag +
                     " forager_control_hz=20");
    }
    if (!set.emplace(w.substr(0, eq), w.substr(eq + 1)).second) {
      throw BadInput(flag + " " + w.substr(0, eq) + ": given twice");
    }
  }
  return set;
}

void AddPerceptionOption(CLI::App& sub, std::string* perception) {
  sub.add_option("--perception", *perception,
                 "rendered (the thesis' camera, default: the scene's forager_perception) or "
                 "geometric (the same detections from the geoms, no pixels); the same as --set "
                 "forager_perception=VALUE")
      ->check(CLI::IsMember({"rendered", "geometric"}));
}

void ApplyPerception(const std::string& perception, std::vector<std::string>* set) {
  if (perception.empty()) return;
  for (const std::string& w : *set) {
    if (w.rfind("forager_perception=", 0) == 0) {
      throw BadInput("--perception " + perception + " and --set " + w +
                     ": give the perception once");
    }
  }
  set->push_back("forager_perception=" + perception);
}

void CheckOutDir(const std::string& flag, const std::string& dir) {
  std::string error;
  if (!CheckOutputDir(flag, dir, &error)) throw BadInput(error);
}

void CheckOutFile(const std::string& flag, const std::string& path) {
  if (path.empty()) throw BadInput(flag + ": empty file name");
  struct stat st {};
  if (stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    throw BadInput(flag + " " + path + ": is a folder, expected a file name");
  }
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw BadInput(flag + " " + path + ": no folder " + dir);
  }
  if (access(dir.c_str(), W_OK | X_OK) != 0) {
    throw BadInput(flag + " " + path + ": cannot write in " + dir + ": " + std::strerror(errno));
  }
}

}  // namespace forager::cli
