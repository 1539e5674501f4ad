#include "files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "forager/sha256.h"
#include "forager/text_file.h"

namespace forager::cli {

bool ReadWholeFile(const std::string& path, std::string* text) {
  std::string ignored;
  return ReadTextFile(path, text, &ignored);
}

bool MakeDirs(const std::string& dir, std::string* error) {
  std::string partial;
  std::stringstream ss(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') partial = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    partial += part + "/";
    if (mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) {
      *error = "cannot create directory " + partial + ": " + std::strerror(errno);
      return false;
    }
  }
  return true;
}

std::vector<std::string> ChangedProvenanceFiles(const nlohmann::ordered_json& provenance) {
  std::vector<std::string> changed;
  auto files = provenance.find("files");
  if (files == provenance.end() || !files->is_array()) return changed;
  for (const auto& f : *files) {
    if (!f.is_object() || !f.contains("path") || !f["path"].is_string()) continue;
    const std::string file = f["path"];
    const auto sha = f.find("sha256");
    const std::string recorded = sha != f.end() && sha->is_string() ? sha->get<std::string>() : "";
    std::string now, error;
    if (!Sha256File(file, &now, &error)) now = "unreadable";
    if (now == recorded) continue;
    const auto role = f.find("role");
    changed.push_back((role != f.end() && role->is_string() ? role->get<std::string>() : "file") +
                      " " + file + " has changed (sha256 " + recorded.substr(0, 12) +
                      "... recorded, " + now.substr(0, 12) + "... now)");
  }
  return changed;
}

}  // namespace forager::cli
