// Command-line value checks shared by every subcommand: finite numbers, seeds, output paths.
// A failed check is bad input (exit 2) with a message naming the flag.
#ifndef FORAGER_CLI_OPTIONS_H_
#define FORAGER_CLI_OPTIONS_H_

#include <CLI/CLI.hpp>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace forager::cli {

// Refuses nan, inf and anything that is not a number (add before range checks such as
// CLI::PositiveNumber, which let nan through).
const CLI::Validator& FiniteNumber();

// A seed: a whole number 0 .. 18446744073709551615 written in decimal digits only (no sign:
// "-1" is refused rather than wrapped, 18446744073709551616 rather than saturated).
const CLI::Validator& SeedValue();

// Parses a seed as SeedValue() checks it; throws BadInput naming `flag` otherwise.
uint64_t ParseSeed(const std::string& flag, const std::string& text);

// Throws BadInput unless `dir` can be a results folder (forager::CheckOutputDir).
void CheckOutDir(const std::string& flag, const std::string& dir);

// Throws BadInput unless `path` can be written as a file: not empty, not a folder, its folder
// existing and writable.
void CheckOutFile(const std::string& flag, const std::string& path);

// `--set KEY=VALUE` words into a map; throws BadInput naming `flag` for a word without '=', an
// empty key or a key given twice. The values are checked where the scene is read
// (forager::ReadSceneConfig).
std::map<std::string, std::string> ParseSceneSet(const std::string& flag,
                                                 const std::vector<std::string>& words);

// `--perception rendered|geometric` (run, batch, view, bench): the scene's forager_perception
// for this run, i.e. `--set forager_perception=VALUE`, so that run.json, batch resume and
// `run --from` carry it like any --set. Adds the option to `sub`, writing into *perception.
void AddPerceptionOption(CLI::App& sub, std::string* perception);
// Appends "forager_perception=VALUE" to *set when `perception` is given; throws BadInput when
// --set names forager_perception too.
void ApplyPerception(const std::string& perception, std::vector<std::string>* set);

}  // namespace forager::cli

#endif  // FORAGER_CLI_OPTIONS_H_
