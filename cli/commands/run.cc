// forager run SCENE: one headless experiment, results in --out DIR. SCENE is a path, or the
// name of an installed scene (forager::FindScene: `thesis_hsi.xml` finds
// <prefix>/share/forager/models/thesis_hsi.xml from any folder).
//
// DIR/run.json is written first with status "running" and rewritten last with "complete" or
// "incomplete"; every file is written atomically except events.csv, which grows tick by tick
// and is only meaningful once run.json says the run ended. So a killed run leaves a directory
// whose run.json reads "running": incomplete, never a half-written result that reads complete.
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core/version.hpp>

#include "command.h"
#include "files.h"
#include "forager/install_paths.h"
#include "forager/metrics.h"
#include "forager/mujoco_util.h"
#include "forager/operator.h"
#include "forager/world.h"

namespace forager::cli {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct RunArgs {
  std::string scene;
  uint64_t seed = 1;
  double max_time = 4 * 3600;  // simulated seconds
  std::string out = "out/run";
  int pucks = 0;
  double nest_clear_after = -1;  // < 0: the scene's
  std::string approach;
  std::string controller;
  std::string params;
  std::string op;
  bool quiet = false;
  double trajectory_s = 0;  // > 0: write DIR/trajectory.csv every this many simulated seconds
};

// DIR/trajectory.csv: where every robot, beacon and puck in play is, one row each per sample.
// `state` is "puck" for a robot holding one, the puck's state for a puck.
constexpr const char* kTrajectoryHeader = "time_s,kind,name,x,y,heading_rad,state";

void WriteTrajectory(std::FILE* f, const World& w) {
  const WorldView v = w.View();
  const SceneConfig& c = w.config();
  for (size_t i = 0; i < v.robots.size(); ++i) {
    std::fprintf(f, "%.3f,robot,%s,%.4f,%.4f,%.4f,%s\n", v.time, c.robots[i].name.c_str(),
                 v.robots[i].x, v.robots[i].y, v.robots[i].heading,
                 v.robot_has_puck[i] ? "puck" : "");
  }
  for (size_t b = 0; b < v.beacons.size(); ++b) {
    std::fprintf(f, "%.3f,beacon,%s,%.4f,%.4f,%.4f,%s\n", v.time, c.beacons[b].name.c_str(),
                 v.beacons[b].x, v.beacons[b].y, v.beacons[b].heading,
                 v.beacon_colours[b].c_str());
  }
  for (size_t p = 0; p < v.pucks.size(); ++p) {
    const char* state = v.puck_states[p];
    if (std::strcmp(state, "parked") == 0 || std::strcmp(state, "cleared") == 0) continue;
    std::fprintf(f, "%.3f,puck,%s,%.4f,%.4f,%.4f,%s\n", v.time, c.pucks[p].name.c_str(),
                 v.pucks[p].x, v.pucks[p].y, v.pucks[p].heading, v.puck_states[p]);
  }
  std::fflush(f);
}

nlohmann::ordered_json SettingsJson(const World& w) {
  const SceneConfig& c = w.config();
  nlohmann::ordered_json s;
  s["pucks_to_forage"] = w.target();
  s["pucks_total"] = c.pucks_total;
  s["pucks_at_source"] = c.pucks_at_source;
  s["source_radius_m"] = c.source_radius;
  s["nest_radius_m"] = c.nest_radius;
  s["nest_clear_after_s"] = c.nest_clear_after;
  s["control_hz"] = c.control_hz;
  s["timestep_s"] = 0;  // filled by the caller
  s["camera"] = {{"width", c.camera_width},         {"height", c.camera_height},
                 {"hfov_deg", c.camera_hfov_deg},   {"vfov_deg", c.camera_vfov_deg},
                 {"face_size", c.camera_face_size}, {"far_m", c.camera_far}};
  s["profile"] = c.profile;
  s["params"] = c.params_path;
  s["robots"] = nlohmann::ordered_json::array();
  for (const auto& r : c.robots) {
    s["robots"].push_back({{"name", r.name}, {"priorities", r.priorities}});
  }
  s["beacons"] = nlohmann::ordered_json::array();
  for (const auto& b : c.beacons) s["beacons"].push_back({{"name", b.name}, {"colour", b.marker_colour}});
  return s;
}

int Run(const RunArgs& a) {
  InstallMujocoHandlers();
  std::string error;
  ModelPtr m = LoadModel(a.scene, &error);
  if (!m) throw BadInput(error);
  DataPtr d(mj_makeData(m.get()));

  if (!MakeDirs(a.out, &error)) throw BadInput("--out: " + error);
  WorldOptions options;
  options.scene_path = a.scene;
  options.seed = a.seed;
  options.pucks_to_forage = a.pucks;
  options.nest_clear_after = a.nest_clear_after;
  options.approach = a.approach;
  options.controller_path = a.controller;
  options.params_path = a.params;
  options.events_path = a.out + "/events.csv";
  auto world = World::Create(m.get(), d.get(), options, &error);
  if (!world) throw BadInput(error);

  std::string op_spec = a.op.empty() ? world->config().operator_spec : a.op;
  if (world->config().beacons.empty()) op_spec = "none";
  std::unique_ptr<BeaconOperator> op = MakeOperator(op_spec, *world, &error);
  if (!op && !error.empty()) throw BadInput("--operator: " + error);
  world->SetOperator(std::move(op));

  // run.json, first version: the run is under way.
  nlohmann::ordered_json run;
  run["scene"] = a.scene;
  run["approach"] = world->options().approach;
  run["seed"] = a.seed;
  run["operator"] = op_spec;
  run["max_time_s"] = a.max_time;
  nlohmann::ordered_json settings = SettingsJson(*world);
  settings["timestep_s"] = m->opt.timestep;
  run["settings"] = settings;
  run["software"] = {{"forager", FORAGER_VERSION},
                     {"mujoco", mj_versionString()},
                     {"opencv", CV_VERSION},
                     {"controller", world->controller_name()},
                     {"controller_path", world->controller_path()},
                     {"controller_abi", FORAGER_CONTROLLER_ABI_VERSION}};
  run["status"] = "running";
  if (!WriteFileAtomic(a.out + "/run.json", run.dump(2) + "\n", &error)) throw BadInput(error);

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  auto wall0 = std::chrono::steady_clock::now();
  double next_report = 60;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> trajectory(nullptr, std::fclose);
  double next_sample = 0;
  if (a.trajectory_s > 0) {
    const std::string path = a.out + "/trajectory.csv";
    trajectory.reset(std::fopen(path.c_str(), "w"));
    if (!trajectory) throw BadInput("--trajectory: cannot write " + path);
    std::fprintf(trajectory.get(), "%s\n", kTrajectoryHeader);
  }
  std::string failure;
  double last_sample = -1;
  while (!world->Done() && world->time() < a.max_time && !g_stop) {
    if (trajectory && world->time() + 1e-9 >= next_sample && next_sample < a.max_time - 1e-6) {
      WriteTrajectory(trajectory.get(), *world);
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
  if (trajectory && world->time() > last_sample + 1e-6) WriteTrajectory(trajectory.get(), *world);
  world->Finish();
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  std::string status = !failure.empty() ? "failed"
                       : world->Done()  ? "complete"
                                        : "incomplete";
  run["status"] = status;
  if (!failure.empty()) run["error"] = failure;
  if (g_stop) run["stopped_by"] = "signal";
  run["sim_time_s"] = world->time();
  run["wall_time_s"] = wall;
  run["real_time_factor"] = world->time() / std::max(wall, 1e-9);
  run["deposited"] = world->deposited();
  run["taken_from_source"] = world->taken_from_source();
  run["returned_to_source"] = world->returned_to_source();
  run["returned_dropped_in_arena"] = world->returned_dropped();
  run["returned_stuck_at_wall"] = world->returned_stuck();
  run["mujoco_warnings"] = MujocoWarnings().size();
  {
    // Where the wall time went, per control tick.
    const TickTiming& t = world->timing();
    double n = std::max(1, t.ticks);
    run["ms_per_tick"] = {{"physics", t.physics_ms / n},         {"scene_update", t.scene_update_ms / n},
                          {"render", t.render_ms / n},           {"readback", t.readback_ms / n},
                          {"resample", t.resample_ms / n},       {"controllers", t.controller_ms / n},
                          {"world_rules", t.rules_ms / n},       {"logging", t.logging_ms / n}};
  }

  // Metrics from the log alone, exactly as `forager metrics` computes them.
  RunMetrics metrics;
  if (!ParseEventsFile(a.out + "/events.csv", &metrics, &error)) {
    run["status"] = "failed";
    run["error"] = "metrics: " + error;
    WriteFileAtomic(a.out + "/run.json", run.dump(2) + "\n", &error);
    std::cerr << "forager run: metrics: " << error << "\n";
    return kExitFailure;
  }
  if (!WriteFileAtomic(a.out + "/metrics.json", MetricsToJson(metrics).dump(2) + "\n", &error) ||
      !WriteFileAtomic(a.out + "/run.json", run.dump(2) + "\n", &error)) {
    std::cerr << "forager run: " << error << "\n";
    return kExitFailure;
  }

  if (!a.quiet) {
    std::printf("%s: %s (%s, seed %llu), %d/%d pucks deposited in %.2f min sim time, "
                "%.1f s wall (%.1fx real time)\n",
                a.scene.c_str(), status.c_str(), world->options().approach.c_str(),
                static_cast<unsigned long long>(a.seed), world->deposited(), world->target(),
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

Registrar reg("run", "Run one headless experiment on a scene and write its results",
              [](CLI::App& sub) -> Action {
                auto a = std::make_shared<RunArgs>();
                sub.add_option("scene", a->scene, "MJCF scene, e.g. models/thesis_hsi.xml")
                    ->required();
                sub.add_option("--seed", a->seed, "Seed of every random choice")
                    ->capture_default_str();
                sub.add_option("--trajectory", a->trajectory_s,
                               "Also write DIR/trajectory.csv (robots, beacons, pucks in play) "
                               "every this many simulated seconds")
                    ->check(CLI::PositiveNumber);
                sub.add_option("--max-time", a->max_time,
                               "Stop (status incomplete, exit 3) after this many simulated "
                               "seconds")
                    ->check(CLI::PositiveNumber)
                    ->capture_default_str();
                sub.add_option("--out", a->out, "Results directory")->capture_default_str();
                sub.add_option("--pucks", a->pucks,
                               "Pucks to forage (overrides the scene's forager_pucks_to_forage)")
                    ->check(CLI::PositiveNumber);
                sub.add_option("--nest-clear-after", a->nest_clear_after,
                               "Seconds after a deposit counts that the puck leaves the arena; 0: "
                               "it stays (overrides the scene's forager_nest_clear_after)")
                    ->check(CLI::NonNegativeNumber);
                sub.add_option("--approach", a->approach,
                               "si (Algorithm 5.3) or hsi (5.4); default: hsi if the scene has "
                               "beacons")
                    ->check(CLI::IsMember({"si", "hsi"}));
                sub.add_option("--controller", a->controller,
                               "Controller library (default: $FORAGER_CONTROLLER, else the "
                               "libforager_priority.so next to libforager_plugin.so)");
                sub.add_option("--params", a->params,
                               "Controller parameter file (default: the scene's forager_params)");
                sub.add_option("--operator", a->op,
                               "Beacon operator: scripted, scripted:PARAMS.json, none or "
                               "timeline:FILE (default: the scene's forager_operator)");
                sub.add_flag("--quiet", a->quiet, "Print nothing but errors");
                return [a]() {
                  a->scene = FindScene(a->scene);  // an installed scene from any folder
                  return Run(*a);
                };
              });

}  // namespace
}  // namespace forager::cli
