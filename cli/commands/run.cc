// forager run SCENE: one headless experiment, results in --out DIR. SCENE is a path, or the
// name of an installed scene (forager::FindScene: `thesis_hsi.xml` finds
// <prefix>/share/forager/models/thesis_hsi.xml from any folder).
//
// Nothing in DIR is touched until every input has been checked (options, scene, controller,
// operator). The run then writes into DIR/.partial/ (its run.json says "running" there), and
// at the end its files replace DIR's (forager/run_record.h: run.json last), so a refused or
// killed run leaves DIR's earlier results as they were and a finished one never mixes with
// them. A write error (a full disk) ends the run as "failed" with the reason, leaving DIR with
// that run.json alone and no temporary file.
//
// forager run --from DIR/run.json --out NEW re-runs a recorded run from its run.json alone.
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.h"
#include "files.h"
#include "forager/build_info.h"
#include "forager/install_paths.h"
#include "forager/metrics.h"
#include "forager/mujoco_util.h"
#include "forager/operator.h"
#include "forager/run_record.h"
#include "forager/sha256.h"
#include "forager/world.h"
#include "options.h"

namespace forager::cli {
namespace {

using ordered_json = nlohmann::ordered_json;

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct RunArgs {
  std::string scene;
  std::string seed = "1";
  double max_time = 4 * 3600;  // simulated seconds
  std::string out = "out/run";
  int pucks = 0;
  double nest_clear_after = -1;  // < 0: the scene's
  std::string approach;
  std::string controller;
  std::string params;
  std::string op;
  std::vector<std::string> set;  // --set KEY=VALUE: scene <custom> fields replaced or added
  std::string perception;        // --perception: a --set of forager_perception
  bool quiet = false;
  double trajectory_s = 0;  // > 0: write DIR/trajectory.csv every this many simulated seconds
  std::string from;         // a run.json to re-run
  bool ignore_provenance = false;
};

// DIR/trajectory.csv: where every robot, beacon and puck in play is, one row each per sample.
// `state` is "puck" for a robot holding one, the puck's state for a puck.
constexpr const char* kTrajectoryHeader = "time_s,kind,name,x,y,heading_rad,state";

// Returns false when the rows could not be written (then errno says why).
bool WriteTrajectory(std::FILE* f, const World& w) {
  const WorldView v = w.View();
  const SceneConfig& c = w.config();
  for (size_t i = 0; i < v.robots.size(); ++i) {
    std::fprintf(f, "%.3f,robot,%s,%.4f,%.4f,%.4f,%s\n", v.time, c.robots[i].name.c_str(),
                 v.robots[i].x, v.robots[i].y, v.robots[i].heading,
                 v.robot_has_puck[i] ? "puck" : "");
  }
  for (size_t b = 0; b < v.beacons.size() && w.beacons_in_play(); ++b) {
    std::fprintf(f, "%.3f,beacon,%s,%.4f,%.4f,%.4f,%s\n", v.time, c.beacons[b].name.c_str(),
                 v.beacons[b].x, v.beacons[b].y, v.beacons[b].heading, v.beacon_colours[b].c_str());
  }
  for (size_t p = 0; p < v.pucks.size(); ++p) {
    const char* state = v.puck_states[p];
    if (std::strcmp(state, "parked") == 0 || std::strcmp(state, "cleared") == 0) continue;
    std::fprintf(f, "%.3f,puck,%s,%.4f,%.4f,%.4f,%s\n", v.time, c.pucks[p].name.c_str(),
                 v.pucks[p].x, v.pucks[p].y, v.pucks[p].heading, v.puck_states[p]);
  }
  return std::fflush(f) == 0 && std::ferror(f) == 0;
}

// A field of a run.json given to --from, or BadInput naming the file and the field.
const ordered_json& Field(const ordered_json& j, const std::string& path, const char* key,
                          const char* kind) {
  auto it = j.find(key);
  bool ok = it != j.end() && (std::strcmp(kind, "string") == 0   ? it->is_string()
                              : std::strcmp(kind, "number") == 0 ? it->is_number()
                              : std::strcmp(kind, "seed") == 0   ? it->is_number_unsigned()
                                                                 : it->is_object());
  if (!ok) throw BadInput("--from " + path + ": field \"" + key + "\" missing or not a " + kind);
  return *it;
}

// Fills `a` from the run.json at a.from: scene, seed and every setting the run was made with.
// Refuses a run.json of another build (commit) or whose files (scene, includes, parameters,
// operator file, controller) have changed since, unless --ignore-provenance.
void LoadFrom(RunArgs* a) {
  const std::string& path = a->from;
  std::string text;
  if (!ReadWholeFile(path, &text)) throw BadInput("--from " + path + ": cannot read");
  ordered_json j = ordered_json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw BadInput("--from " + path + ": not a JSON object");
  const ordered_json& settings = Field(j, path, "settings", "object");
  const ordered_json& software = Field(j, path, "software", "object");
  a->scene = Field(j, path, "scene", "string").get<std::string>();
  a->seed = std::to_string(Field(j, path, "seed", "seed").get<uint64_t>());
  a->max_time = Field(j, path, "max_time_s", "number").get<double>();
  a->approach = Field(j, path, "approach", "string").get<std::string>();
  a->op = Field(j, path, "operator", "string").get<std::string>();
  const std::string keyboard = "keyboard";
  if (a->op.size() >= keyboard.size() &&
      a->op.compare(a->op.size() - keyboard.size(), keyboard.size(), keyboard) == 0) {
    throw BadInput("--from " + path + ": a viewer session (operator '" + a->op +
                   "'): its keys are not in run.json; replay it with the command in its "
                   "\"replay\" field");
  }
  a->pucks = Field(settings, path, "pucks_to_forage", "number").get<int>();
  a->nest_clear_after = Field(settings, path, "nest_clear_after_s", "number").get<double>();
  a->controller = Field(software, path, "controller_path", "string").get<std::string>();
  a->params = Field(settings, path, "params", "string").get<std::string>();
  auto set = settings.find("scene_set");
  if (set != settings.end() && !set->is_object()) {
    throw BadInput("--from " + path + ": settings.scene_set: expected an object");
  }
  if (set != settings.end()) {
    for (const auto& [key, value] : set->items()) {
      if (!value.is_string())
        throw BadInput("--from " + path + ": settings.scene_set." + key + ": expected a string");
      a->set.push_back(key + "=" + value.get<std::string>());
    }
  }
  auto traj = j.find("trajectory_s");
  a->trajectory_s = traj != j.end() && traj->is_number() ? traj->get<double>() : 0;

  // Provenance: the same build and the same files, or an explicit go-ahead.
  std::vector<std::string> differences;
  auto prov = j.find("provenance");
  if (prov == j.end() || !prov->is_object()) {
    differences.push_back("it has no provenance (written by an older forager)");
  } else {
    std::string commit = prov->value("git_commit", "");
    if (commit != BuildGitCommit()) {
      differences.push_back("it was made at commit " + commit + ", this forager is built from " +
                            BuildGitCommit());
    }
    for (const std::string& changed : ChangedProvenanceFiles(*prov)) {
      differences.push_back("its " + changed);
    }
  }
  if (differences.empty()) return;
  std::string all;
  for (const auto& d : differences) all += (all.empty() ? "" : "; ") + d;
  if (!a->ignore_provenance) {
    throw BadInput("--from " + path + ": cannot reproduce this run: " + all +
                   " (--ignore-provenance re-runs it anyway)");
  }
  std::fprintf(stderr, "forager run: --from %s: --ignore-provenance: %s\n", path.c_str(),
               all.c_str());
}

int Run(RunArgs a) {
  if (!a.from.empty()) LoadFrom(&a);
  if (a.scene.empty()) throw BadInput("give a SCENE (or --from RUN.json)");
  const uint64_t seed = ParseSeed("--seed", a.seed);
  CheckOutDir("--out", a.out);
  InstallMujocoHandlers();
  std::string error;
  ModelPtr m = LoadModel(a.scene, &error);
  if (!m) throw BadInput(error);
  DataPtr d(mj_makeData(m.get()));

  // Every check of the inputs is done or done below before a result is replaced: the run
  // writes into DIR/.partial/, which the ResultsDir removes again if anything is refused.
  std::unique_ptr<ResultsDir> out = ResultsDir::Open("--out", a.out, &error);
  if (!out) throw BadInput(error);
  WorldOptions options;
  options.scene_path = a.scene;
  options.seed = seed;
  options.pucks_to_forage = a.pucks;
  options.nest_clear_after = a.nest_clear_after;
  options.approach = a.approach;
  options.controller_path = a.controller;
  options.params_path = a.params;
  options.scene_set = ParseSceneSet("--set", a.set);
  options.events_path = out->Staged("events.csv");
  options.operator_log_path = out->Staged("operator.csv");
  auto world = World::Create(m.get(), d.get(), options, &error);
  if (!world) throw BadInput(error);

  std::string op_spec = a.op.empty() ? world->config().operator_spec : a.op;
  if (world->config().beacons.empty()) op_spec = "none";
  std::unique_ptr<BeaconOperator> op = MakeOperator(op_spec, *world, &error);
  if (!op && !error.empty()) throw BadInput("--operator: " + error);
  world->SetOperator(std::move(op));

  // run.json, first version: the run is under way.
  RunSpec spec;
  spec.scene = a.scene;
  spec.seed = seed;
  spec.op = op_spec;
  spec.max_time_s = a.max_time;
  spec.trajectory_s = a.trajectory_s;
  ordered_json run = RunJson(*world, m.get(), spec);
  if (!a.from.empty()) run["from"] = a.from;
  if (!WriteFileAtomic(out->Staged("run.json"), run.dump(2) + "\n", &error)) {
    std::cerr << "forager run: " << error << "\n";
    return kExitFailure;  // nothing replaced: DIR keeps what it had
  }

  // SIGINT, SIGTERM and SIGHUP (a closed terminal) end the run as incomplete. A file size limit
  // is a write error like a full disk, not a reason to die without a record.
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGHUP, OnSignal);
  std::signal(SIGXFSZ, SIG_IGN);
  auto wall0 = std::chrono::steady_clock::now();
  double next_report = 60;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> trajectory(nullptr, std::fclose);
  double next_sample = 0;
  std::string failure;
  bool write_failed = false;
  const std::string trajectory_path = out->Staged("trajectory.csv");
  if (a.trajectory_s > 0) {
    trajectory.reset(std::fopen(trajectory_path.c_str(), "w"));
    if (!trajectory || std::fprintf(trajectory.get(), "%s\n", kTrajectoryHeader) < 0) {
      failure = "cannot write " + trajectory_path + ": " + std::strerror(errno);
      write_failed = true;
    }
  }
  auto sample = [&]() {
    if (!WriteTrajectory(trajectory.get(), *world)) {
      failure = "cannot write " + trajectory_path + ": " + std::strerror(errno);
      write_failed = true;
    }
  };
  double last_sample = -1;
  while (!write_failed && !world->Done() && world->time() < a.max_time && !g_stop) {
    if (trajectory && world->time() + 1e-9 >= next_sample && next_sample < a.max_time - 1e-6) {
      sample();
      if (write_failed) break;
      last_sample = world->time();
      next_sample += a.trajectory_s;
    }
    if (!world->Step(&failure)) break;
    if (!a.quiet && world->time() >= next_report) {
      double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      std::fprintf(stderr, "  t=%6.1f min  deposited %d/%d  taken %d  (%.1fx real time)\n",
                   world->time() / 60, world->deposited(), world->target(),
                   world->taken_from_source(), world->time() / std::max(wall, 1e-9));
      next_report += 60;
    }
  }
  // The trajectory ends with the run's last state.
  if (trajectory && !write_failed && world->time() > last_sample + 1e-6) sample();
  if (trajectory && std::fclose(trajectory.release()) != 0 && !write_failed) {
    failure = "cannot write " + trajectory_path + ": " + std::strerror(errno);
    write_failed = true;
  }
  world->Finish();
  if (!world->log_error().empty()) {
    if (!write_failed) failure = world->log_error();
    write_failed = true;
  }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  std::string status = !failure.empty() ? "failed" : world->Done() ? "complete" : "incomplete";
  FinishRunJson(*world, status, failure, g_stop != 0, wall, &run);
  if (write_failed) {
    // A cut log is no result: DIR gets the failed run.json alone, no temporary file.
    WriteFailedRun(out.get(), &run, failure);
    std::cerr << "forager run: " << failure << " (run recorded as failed in " << a.out
              << "/run.json)\n";
    return kExitFailure;
  }
  // Metrics from the log alone, exactly as `forager metrics` computes them.
  RunMetrics metrics;
  if (!WriteRunResults(out.get(), &run, &metrics, &error)) {
    std::cerr << "forager run: " << error << "\n";
    return kExitFailure;
  }

  if (!a.quiet) {
    std::printf(
        "%s: %s (%s, seed %llu), %d/%d pucks deposited in %.2f min sim time, "
        "%.1f s wall (%.1fx real time)\n",
        a.scene.c_str(), status.c_str(), world->options().approach.c_str(),
        static_cast<unsigned long long>(seed), world->deposited(), world->target(),
        world->time() / 60, wall, world->time() / std::max(wall, 1e-9));
    std::printf("%s", FormatMetricsTable(metrics).c_str());
    std::printf("results in %s/\n", a.out.c_str());
  }
  if (!failure.empty()) {
    std::cerr << "forager run: " << failure << "\n";
    return kExitFailure;
  }
  return status == "complete" ? kExitOk : 3;
}

// The options that define an experiment, which --from takes from the run.json instead.
constexpr const char* kExperimentOptions[] = {
    "scene",      "--seed",       "--max-time", "--pucks",    "--nest-clear-after",
    "--approach", "--controller", "--params",   "--operator", "--trajectory",
    "--set",      "--perception"};

Registrar reg("run", "Run one headless experiment on a scene and write its results",
              [](CLI::App& sub) -> Action {
                auto a = std::make_shared<RunArgs>();
                sub.add_option("scene", a->scene, "MJCF scene, e.g. models/thesis_hsi.xml");
                sub.add_option("--seed", a->seed, "Seed of every random choice (0..2^64-1)")
                    ->check(SeedValue())
                    ->capture_default_str();
                sub.add_option("--trajectory", a->trajectory_s,
                               "Also write DIR/trajectory.csv (robots, beacons, pucks in play) "
                               "every this many simulated seconds")
                    ->check(FiniteNumber())
                    ->check(CLI::PositiveNumber);
                sub.add_option("--max-time", a->max_time,
                               "Stop (status incomplete, exit 3) after this many simulated "
                               "seconds")
                    ->check(FiniteNumber())
                    ->check(CLI::PositiveNumber)
                    ->capture_default_str();
                sub.add_option("--out", a->out, "Results directory")->capture_default_str();
                sub.add_option("--pucks", a->pucks,
                               "Pucks to forage (overrides the scene's forager_pucks_to_forage)")
                    ->check(CLI::PositiveNumber);
                sub.add_option("--nest-clear-after", a->nest_clear_after,
                               "Seconds after a deposit counts that the puck leaves the arena; 0: "
                               "it stays (overrides the scene's forager_nest_clear_after)")
                    ->check(FiniteNumber())
                    ->check(CLI::NonNegativeNumber);
                sub.add_option("--approach", a->approach,
                               "si (Algorithm 5.3; the scene's beacons parked out of play) or "
                               "hsi (5.4); default: hsi if the scene has beacons")
                    ->check(CLI::IsMember({"si", "hsi"}));
                sub.add_option("--controller", a->controller,
                               "Controller library (default: $FORAGER_CONTROLLER, else the "
                               "libforager_priority.so next to libforager_plugin.so)");
                sub.add_option("--params", a->params,
                               "Controller parameter file (default: the scene's forager_params)");
                sub.add_option("--operator", a->op,
                               "Beacon operator: scripted, scripted:PARAMS.json, none or "
                               "timeline:FILE (default: the scene's forager_operator)");
                sub.add_option("--set", a->set,
                               "KEY=VALUE: replace or add the scene's <custom> field KEY "
                               "(docs/CONVENTIONS.md), e.g. --set forager_control_hz=20; "
                               "repeat for several")
                    ->take_all()
                    ->allow_extra_args(false);
                AddPerceptionOption(sub, &a->perception);
                sub.add_option("--from", a->from,
                               "Re-run the run recorded in this run.json (scene, seed, every "
                               "setting); refused when it is from another commit or its files "
                               "changed");
                sub.add_flag("--ignore-provenance", a->ignore_provenance,
                             "With --from: re-run even when the commit or a file's sha256 "
                             "differs (says which)");
                sub.add_flag("--quiet", a->quiet, "Print nothing but errors");
                CLI::App* app = &sub;
                return [a, app]() {
                  if (!a->from.empty()) {
                    for (const char* name : kExperimentOptions) {
                      if (app->count(name) > 0) {
                        throw BadInput(std::string("--from takes every setting from the "
                                                   "run.json; do not give ") +
                                       (name[0] == '-' ? name : "a SCENE") + " with it");
                      }
                    }
                  } else if (a->ignore_provenance) {
                    throw BadInput("--ignore-provenance goes with --from");
                  }
                  ApplyPerception(a->perception, &a->set);
                  a->scene = FindScene(a->scene);  // an installed scene from any folder
                  return Run(*a);
                };
              });

}  // namespace
}  // namespace forager::cli
