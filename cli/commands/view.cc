// forager view SCENE: the live viewer (plugin/include/forager/viewer.h). Watch the swarm, steer
// the beacons from the keyboard (w a s d q: beacon 1; i j k l o: beacon 2; keypad and arrow
// keys: beacons 3 and 4, forager/beacon_keys.h), record the
// operator's keys as a timeline that `forager run --operator timeline:FILE` replays headless.
//
// The viewer needs GLFW; with -DFORAGER_BUILD_VIEWER=OFF (or without the forager_viewer
// library) this file still builds and `forager view` explains that it is not available.
#include <iostream>

#include "command.h"
#include "options.h"

#include "forager/install_paths.h"
#ifdef FORAGER_HAVE_VIEWER
#include "forager/viewer.h"
#endif

namespace forager::cli {
namespace {

struct ViewArgs {
  std::string scene;
  std::string seed = "1";
  std::string out = "out/view";
  std::string record;
  std::string op;
  double speed = 1;
  std::string screenshot;
  double screenshot_after = 1;
  int robot = 0;
  double max_time = 0;
  int pucks = 0;
  double nest_clear_after = -1;
  std::string approach;
  std::vector<std::string> set;  // --set KEY=VALUE: scene <custom> fields replaced or added
  std::string controller;
  std::string perception;
  bool paused = false;
  bool exit_at_end = false;
  bool trace = false;
  int width = 1280, height = 800;
  std::string title;
};

int View(const ViewArgs& a) {
#ifdef FORAGER_HAVE_VIEWER
  ViewerOptions o;
  o.scene = a.scene;
  o.seed = ParseSeed("--seed", a.seed);
  CheckOutDir("--out", a.out);
  if (!a.screenshot.empty()) CheckOutFile("--screenshot", a.screenshot);
  if (!a.record.empty()) CheckOutFile("--record", a.record);
  o.out = a.out;
  o.record = a.record;
  o.op = a.op;
  o.speed = a.speed;
  o.screenshot = a.screenshot;
  o.screenshot_after = a.screenshot_after;
  o.robot = a.robot;
  o.max_time = a.max_time;
  o.pucks = a.pucks;
  o.nest_clear_after = a.nest_clear_after;
  o.approach = a.approach;
  o.scene_set = ParseSceneSet("--set", a.set);
  o.controller = a.controller;
  o.perception = a.perception;
  o.paused = a.paused;
  o.exit_at_end = a.exit_at_end;
  o.trace = a.trace;
  o.width = a.width;
  o.height = a.height;
  o.title = a.title;
  std::string error;
  switch (RunViewer(o, &error)) {
    case ViewerStatus::kOk:
      return kExitOk;
    case ViewerStatus::kBadInput:
      throw BadInput(error);
    case ViewerStatus::kFailed:
      std::cerr << "forager view: " << error << "\n";
      return kExitFailure;
  }
  return kExitFailure;
#else
  (void)a;
  std::cerr << "forager view: this forager was built without the live viewer "
               "(configure with -DFORAGER_BUILD_VIEWER=ON and GLFW installed)\n";
  return kExitFailure;
#endif
}

Registrar reg(
    "view", "Watch an experiment live and steer the beacons from the keyboard",
    [](CLI::App& sub) -> Action {
      auto a = std::make_shared<ViewArgs>();
      sub.add_option("scene", a->scene, "MJCF scene, e.g. models/thesis_hsi.xml")->required();
      sub.add_option("--seed", a->seed, "Seed of every random choice (as forager run's)")
          ->check(SeedValue())
          ->capture_default_str();
      sub.add_option("--out", a->out,
                     "Results directory: events.csv, metrics.json, run.json (as forager run's)")
          ->capture_default_str();
      sub.add_option("--record", a->record,
                     "Write every applied key press and release to this timeline file "
                     "(time_s,key,action), replayable with forager run --operator timeline:FILE");
      sub.add_option("--operator", a->op,
                     "Beacon operator under the keyboard: scripted, scripted:PARAMS.json, none "
                     "or timeline:FILE (default: the keyboard alone)");
      sub.add_option("--speed", a->speed,
                     "Simulated seconds per wall-clock second (keys + and -); 0 = as fast as "
                     "possible")
          ->check(FiniteNumber())
          ->check(CLI::NonNegativeNumber)
          ->capture_default_str();
      sub.add_flag("--paused", a->paused, "Start paused (Space resumes)");
      sub.add_option("--robot", a->robot, "Camera robot shown in the inset (0-based)")
          ->check(FiniteNumber())
          ->check(CLI::NonNegativeNumber)
          ->capture_default_str();
      sub.add_option("--screenshot", a->screenshot,
                     "Write a PNG of the window after --screenshot-after sim seconds, then exit");
      sub.add_option("--screenshot-after", a->screenshot_after, "Sim seconds before --screenshot")
          ->check(FiniteNumber())
          ->check(CLI::NonNegativeNumber)
          ->capture_default_str();
      sub.add_option("--max-time", a->max_time,
                     "End the experiment at this sim time, as forager run --max-time does")
          ->check(FiniteNumber())
          ->check(CLI::PositiveNumber);
      sub.add_option("--nest-clear-after", a->nest_clear_after,
                     "Seconds after a deposit counts that the puck leaves the arena (as forager "
                     "run's)")
          ->check(FiniteNumber())
          ->check(CLI::NonNegativeNumber);
      sub.add_flag("--exit-at-end", a->exit_at_end, "Close the window when the experiment ends");
      sub.add_option("--pucks", a->pucks,
                     "Pucks to forage (overrides the scene's forager_pucks_to_forage)")
          ->check(CLI::PositiveNumber);
      sub.add_option("--approach", a->approach,
                     "si or hsi (default: hsi if the scene has beacons; si parks them out of play)")
          ->check(CLI::IsMember({"si", "hsi"}));
      sub.add_option("--set", a->set,
                     "KEY=VALUE: replace or add the scene's <custom> field KEY, as forager run's "
                     "--set; repeat for several")
          ->take_all()
          ->allow_extra_args(false);
      sub.add_option("--controller", a->controller,
                     "Controller library (default: build/lib/libforager_priority.so)");
      sub.add_flag("--trace", a->trace,
                   "Print every control tick's beacon and robot poses and every applied key to "
                   "stdout");
      sub.add_option("--width", a->width, "Window width, pixels")
          ->check(CLI::Range(64, 8192))
          ->capture_default_str();
      sub.add_option("--height", a->height, "Window height, pixels")
          ->check(CLI::Range(64, 8192))
          ->capture_default_str();
      sub.add_option("--title", a->title, "Window title (default: forager view: SCENE)");
      AddPerceptionOption(sub, &a->perception);
      return [a]() {
        a->scene = FindScene(a->scene);  // an installed scene from any folder
        return View(*a);
      };
    });

}  // namespace
}  // namespace forager::cli
