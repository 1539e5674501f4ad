// The live viewer (`forager view`): a GLFW window that shows the arena while the experiment
// runs, with a mouse-driven free camera, and lets a human steer the BeaconBots from the keyboard
// (thesis 3.2 and 5.3.1.2: w a s d q beacon 1, i j k l o beacon 2; beyond the thesis the
// keypad's 8 4 2 6 5 beacon 3, the arrow keys and End beacon 4: beacon_keys.h).
//
// The experiment is started exactly as `forager run` starts it (same WorldOptions, same seed);
// the keyboard is a BeaconOperator (keyboard_operator.h) whose key presses take effect at the
// next control tick. Wall-clock time (speed, pause, frame rate) only decides how much simulated
// time is computed per frame, never what happens in it, so a recorded key timeline replayed
// headless gives the same events.csv.
//
// OpenGL contexts: the window has its own GLX context (GLFW); the robots' cameras render in the
// SphericalRenderer's own surfaceless EGL context, which it makes current in Render(). With
// GLVND one thread may have only one current context of one window system at a time, so the
// viewer releases the window's context before it advances the World, releases whatever EGL
// context the World left current afterwards, and makes the window's context current again
// before drawing. The robots' images are therefore rendered exactly as in a headless run.
#ifndef FORAGER_VIEWER_H_
#define FORAGER_VIEWER_H_

#include <cstdint>
#include <map>
#include <string>

namespace forager {

struct ViewerOptions {
  // The experiment, as `forager run` takes it.
  std::string scene;
  uint64_t seed = 1;
  int pucks = 0;                 // > 0 overrides the scene's forager_pucks_to_forage
  double nest_clear_after = -1;  // >= 0 overrides the scene's forager_nest_clear_after
  std::string approach;          // "", "si" or "hsi"
  // Scene <custom> fields replaced or added, as `forager run --set KEY=VALUE` does.
  std::map<std::string, std::string> scene_set;
  std::string perception;        // "", "rendered" or "geometric" (WorldOptions::perception)
  std::string controller;        // "" = default controller library
  std::string out = "out/view";  // events.csv, metrics.json, run.json (as forager run's)
  double max_time = 0;           // > 0: the experiment ends at this sim time, as run's --max-time
  // Beacons: "" = the keyboard only; scripted | none | timeline:FILE run under the keyboard.
  std::string op;
  std::string record;  // "" or a timeline file to record every applied key event into

  // The window.
  double speed = 1;     // sim seconds per wall second; 0 = as fast as possible
  bool paused = false;  // start paused
  int robot = 0;        // camera robot shown in the inset
  int width = 1280, height = 800;
  std::string screenshot;  // "" or a PNG written after screenshot_after sim seconds, then exit
  double screenshot_after = 1;
  bool exit_at_end = false;  // close the window when the experiment ends
  bool trace = false;        // print every tick's beacon poses and every applied key to stdout
  std::string title;         // window title ("" = "forager view: SCENE")
};

// Exit status of RunViewer.
enum class ViewerStatus { kOk = 0, kFailed = 1, kBadInput = 2 };

// Runs the viewer until the window is closed (Esc, or the window manager), the experiment ends
// with exit_at_end, a screenshot is written, or SIGINT/SIGTERM/SIGHUP. On every way out it finishes
// the experiment (World::Finish) and writes its outputs. On failure returns kBadInput (bad scene,
// option or file) or kFailed (no display, GL failure, unstable physics) with a message.
ViewerStatus RunViewer(const ViewerOptions& options, std::string* error);

}  // namespace forager

#endif  // FORAGER_VIEWER_H_
