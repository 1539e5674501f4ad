// Small MuJoCo helpers shared by the CLI, the tests and the viewer: owning pointers, a loader
// that reports instead of aborting, and error/warning handlers that never wait on stdin.
#ifndef FORAGER_MUJOCO_UTIL_H_
#define FORAGER_MUJOCO_UTIL_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

namespace forager {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// True if `name` matches `pattern`, in which one '*' stands for any text (possibly none).
bool NameMatchesPattern(const std::string& name, const std::string& pattern);

// Compiles the MJCF file at `path`. Returns nullptr with a message naming the file (and, for a
// parse error, MuJoCo's line information) on failure.
ModelPtr LoadModel(const std::string& path, std::string* error);

// Same for MJCF text in memory; `name` is used in messages. Relative includes resolve against
// `dir`.
ModelPtr LoadModelFromString(const std::string& xml, const std::string& name, std::string* error,
                             const std::string& dir = ".");

// Compiles `xml` as if it were the text of the file at `path`: its includes and assets
// resolve from that file's folder, and nothing is written (MuJoCo's virtual file system holds
// the text under the file's name). Returns nullptr with a message naming `path` on failure.
ModelPtr CompileAs(const std::string& path, const std::string& xml, std::string* error);

// Installs process-wide handlers: a MuJoCo error prints "MuJoCo error: ..." to stderr and exits
// with status 1 (the default handler would wait on stdin); warnings are printed and counted.
void InstallMujocoHandlers();

// Warnings seen since start (or the last ClearMujocoWarnings), with their text.
const std::vector<std::string>& MujocoWarnings();
void ClearMujocoWarnings();

}  // namespace forager

#endif  // FORAGER_MUJOCO_UTIL_H_
