// The one atomic file writer of the project: every result file (run.json, metrics.json,
// batch.json, reports, the viewer's outputs) is written through it, so a killed process or a
// full disk leaves either the old file or the complete new one, never half of one, and never a
// temporary file.
#ifndef FORAGER_ATOMIC_FILE_H_
#define FORAGER_ATOMIC_FILE_H_

#include <string>

namespace forager {

// Writes `text` to `path` atomically: into `path` + ".tmp" beside it, in full, fsync'd, then
// renamed over `path`. On any failure (open, a short or failed write such as ENOSPC or EFBIG,
// fsync, close, rename) the temporary file is removed, `path` is left as it was, and false is
// returned with a message naming the path and the system's reason.
bool WriteFileAtomic(const std::string& path, const std::string& text, std::string* error);

}  // namespace forager

#endif  // FORAGER_ATOMIC_FILE_H_
