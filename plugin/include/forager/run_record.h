// The one writer of a run's results, shared by `forager run` and `forager view`:
//
//  - ResultsDir: a results folder that is replaced, never mixed. Everything a run writes goes
//    first into DIR/.partial/ (run.json says "running" there while the run is under way); at
//    the end Commit() moves the new files over the old ones, run.json last, and removes result
//    files of an earlier run that this one did not write. A refused or killed run leaves DIR's
//    earlier results as they were; a failed one leaves a run.json that says "failed" and why.
//  - the run.json record: experiment, settings, software and provenance (RunJson), then the
//    outcome (FinishRunJson), and the metrics.json computed from the log (WriteRunResults).
//
// Fields are documented in docs/CONVENTIONS.md ("run.json").
#ifndef FORAGER_RUN_RECORD_H_
#define FORAGER_RUN_RECORD_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "forager/metrics.h"

namespace forager {

class World;

// The result files of a run, as they appear in its folder.
inline constexpr const char* kResultFiles[] = {"events.csv", "operator.csv", "metrics.json",
                                               "trajectory.csv", "run.json"};

// Checks, without creating or changing anything, that `dir` can be a results folder: not
// empty, not an existing file or other non-folder, and the folder itself (when it exists) or its
// nearest existing ancestor writable. Returns false with "<flag>: <why>" otherwise.
bool CheckOutputDir(const std::string& flag, const std::string& dir, std::string* error);

class ResultsDir {
 public:
  // Creates `dir` (and its parents) if needed and a fresh staging folder DIR/.partial (a stale
  // one from a killed run is removed first), held locked (flock) while this object lives.
  // Returns nullptr with a message naming `flag` and the folder on failure, and when another
  // process holds DIR/.partial locked (a run under way writing there).
  static std::unique_ptr<ResultsDir> Open(const std::string& flag, const std::string& dir,
                                          std::string* error);
  // Without a Commit(): Abandon().
  ~ResultsDir();
  ResultsDir(const ResultsDir&) = delete;
  ResultsDir& operator=(const ResultsDir&) = delete;

  const std::string& dir() const { return dir_; }
  // Where the file `name` is written during the run: DIR/.partial/name.
  std::string Staged(const std::string& name) const;

  // Replaces DIR's results by the staged ones: DIR/run.json is removed first (so no moment
  // reads as a finished run with mixed files), every staged file is renamed over its namesake,
  // every result file of kResultFiles that was not staged is removed, run.json is renamed
  // last, the staging folder removed. Returns false with a message on failure.
  bool Commit(std::string* error);

  // Removes the staging folder and its files; DIR keeps whatever it held before Open(), and
  // DIR itself is removed again when Open() created it and it is empty.
  void Abandon();

 private:
  ResultsDir() = default;
  std::string dir_;
  std::string staging_;
  std::vector<std::string> created_;  // folders Open() created, deepest last
  int lock_fd_ = -1;                  // DIR/.partial, flock()ed
  bool done_ = false;
};

// What defines a run beyond the scene's own settings, as `forager run` takes it.
struct RunSpec {
  std::string scene;
  uint64_t seed = 1;
  std::string op;         // the operator spec in effect (after the scene's default)
  double max_time_s = 0;  // 0: none (viewer)
  double trajectory_s = 0;
};

// The first run.json of a run: scene, approach, seed, operator, max_time_s, trajectory_s,
// settings (every experiment setting in effect), software, provenance (git commit and dirty
// flag of the build, MuJoCo version, GL renderer, SHA-256 of the scene, of every file it
// includes or reads, of the parameter and operator files and of the controller library),
// status "running".
nlohmann::ordered_json RunJson(const World& world, const mjModel* m, const RunSpec& spec);

// The settings object of run.json (`settings`): every setting of the scene in effect.
nlohmann::ordered_json SettingsJson(const World& world, const mjModel* m);

// The provenance object of run.json (`provenance`).
nlohmann::ordered_json ProvenanceJson(const World& world, const RunSpec& spec);

// The files a scene reads, with their role: the scene itself ("scene"), every `<include
// file>` ("include", recursively) and every asset `file=` ("asset", resolved through the
// compiler's meshdir, texturedir and assetdir); paths as MuJoCo resolves them.
struct SceneFile {
  std::string role;
  std::string path;
};
std::vector<SceneFile> SceneFiles(const std::string& scene_path);

// Records the outcome in `run`: status, error (when failed), stopped_by (signal), sim and wall
// time, real-time factor, pucks deposited, taken and returned, MuJoCo warnings, where a tick's
// time went.
void FinishRunJson(const World& world, const std::string& status, const std::string& failure,
                   bool stopped_by_signal, double wall_s, nlohmann::ordered_json* run);

// Ends a run's results: computes the metrics from the staged events.csv (exactly as `forager
// metrics` does), writes the staged metrics.json and run.json, then commits `out`. When the
// metrics cannot be computed the run is recorded as failed with the reason. Returns false with
// a message when the run failed here or the files could not be written (then no staged or
// temporary file is left, and run.json says failed when it could be written).
bool WriteRunResults(ResultsDir* out, nlohmann::ordered_json* run, RunMetrics* metrics,
                     std::string* error);

// Writes `run` (its status set to "failed" with `why`) as DIR/run.json alone: for a run that
// could not write its results (e.g. a full disk). Staged files are removed first, to make
// room; earlier result files in DIR are removed, so nothing mixes with the failed record.
void WriteFailedRun(ResultsDir* out, nlohmann::ordered_json* run, const std::string& why);

}  // namespace forager

#endif  // FORAGER_RUN_RECORD_H_
