// Whole-file reads, the one copy that the controller, the plugin, the CLI and the bridge use.
#ifndef FORAGER_TEXT_FILE_H_
#define FORAGER_TEXT_FILE_H_

#include <string>

namespace forager {

// Reads the whole file at `path` (bytes as they are). False when it cannot be read, with
// *error = "cannot read <what> '<path>': <reason>" (e.g. "No such file or directory", "Is a
// directory"); `what` names the file's role ("bridge config", "timeline file"), "" for none.
bool ReadTextFile(const std::string& path, std::string* text, std::string* error,
                  const std::string& what = "");

}  // namespace forager

#endif  // FORAGER_TEXT_FILE_H_
