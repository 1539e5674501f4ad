// What this build of forager was made from, for every result's provenance (run.json
// "provenance"). The values are captured by cmake/BuildInfo.cmake on every build, so they
// follow commits made without reconfiguring.
#ifndef FORAGER_BUILD_INFO_H_
#define FORAGER_BUILD_INFO_H_

namespace forager {

// The git commit (40 hex digits) of the source tree the binary was built from, or "unknown"
// (no git, not a git checkout).
const char* BuildGitCommit();

// "false" when the tree was exactly that commit, "true" when it had changes (tracked files
// modified, or untracked files that git does not ignore), "unknown" without git.
const char* BuildGitDirty();

}  // namespace forager

#endif  // FORAGER_BUILD_INFO_H_
