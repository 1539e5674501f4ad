#include "files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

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

}  // namespace forager::cli
