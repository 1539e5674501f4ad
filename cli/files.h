// File helpers for the CLI's outputs. Writes go through the one atomic writer,
// forager/atomic_file.h (temporary file, fsync, rename), so a
// killed process leaves either the old file or the complete new one, never half of it.
#ifndef FORAGER_CLI_FILES_H_
#define FORAGER_CLI_FILES_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "forager/atomic_file.h"  // WriteFileAtomic: the one atomic writer

namespace forager::cli {

// Reads a whole file (forager::ReadTextFile, the one reader). Returns false when it cannot be
// read.
bool ReadWholeFile(const std::string& path, std::string* text);

// Creates `dir` and its parents. Returns false with a message on failure.
bool MakeDirs(const std::string& dir, std::string* error);

// The files a run.json's provenance lists ("files": [{role, path, sha256}]) whose content is
// no longer what the run read: one line each, "<role> <path> has changed (sha256 <12 hex>...
// recorded, <12 hex>... now)", "unreadable" for a file that cannot be read. Entries without a
// path are skipped; an empty result means every listed file is unchanged.
std::vector<std::string> ChangedProvenanceFiles(const nlohmann::ordered_json& provenance);

}  // namespace forager::cli

#endif  // FORAGER_CLI_FILES_H_
