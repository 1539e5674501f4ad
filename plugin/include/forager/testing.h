// In-loop tests of a controller library: the real World (MuJoCo physics, the spherical cameras
// rendered through EGL, the world's puck rules, the beacons) running the controller library a
// test names, through the same loader the robot uses. GoogleTest-friendly: every check returns
// a ::testing::AssertionResult whose failure message says what happened (the robots' poses,
// who holds a puck, the last events), so EXPECT_TRUE(sim->...) reads as the expectation.
//
//   #include <forager/testing.h>
//   using forager::testing::Sim;
//
//   TEST(MyController, PicksUpAtTheSource) {
//     forager::testing::SimOptions o;
//     o.scene = forager::testing::ScenePath("testing/single_forager.xml");
//     o.controller = MY_CONTROLLER_PATH;        // e.g. $<TARGET_FILE:my_controller>
//     o.params = MY_PARAMS_PATH;                // "" = the scene's forager_params
//     std::string error;
//     auto sim = Sim::Open(o, &error);
//     ASSERT_NE(sim, nullptr) << error;
//     ASSERT_TRUE(sim->RunUntil([&] { return sim->HoldsPuck("simbot_0"); }, 120, "a puck"));
//     EXPECT_TRUE(sim->EventsInOrder("simbot_0", {"experiment_start", "pick_up"}));
//     EXPECT_TRUE(sim->NoEventIn("pick_up", sim->Beyond("source", 0.6)));
//   }
//
// Link forager::testing (find_package(forager CONFIG REQUIRED)); it brings forager::plugin,
// MuJoCo and GoogleTest's gtest. Rendering needs EGL: on a machine without a GPU, Mesa's
// llvmpipe (EGL_PLATFORM=surfaceless). A Sim is not thread-safe; tests may run several Sims
// one after another in one process.
#ifndef FORAGER_TESTING_H_
#define FORAGER_TESTING_H_

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "forager/mujoco_util.h"
#include "forager/operator.h"
#include "forager/world.h"

namespace forager::testing {

// The installed scene `name` (relative to the scenes folder, e.g. "thesis_hsi.xml" or
// "testing/single_forager.xml"): DataDir()/models/name (forager/install_paths.h), found from
// where libforager_plugin.so lies, so it is the install's own copy.
std::string ScenePath(const std::string& name);

// The default controller library: $FORAGER_CONTROLLER when set, else the
// libforager_priority.so next to libforager_plugin.so (forager::DefaultControllerPath).
std::string DefaultController();

// How a Sim is set up. What is left empty (or at -1, 0) is the scene's own setting; the beacon
// operator is the exception: "none" unless the test asks for one.
struct SimOptions {
  std::string scene;       // MJCF file (forager::FindScene: a path, or an installed scene)
  std::string scene_xml;   // when not empty: the MJCF text itself; `scene` then names it in
                           // messages and its folder resolves includes and forager_params
  std::string controller;  // controller library; "" = DefaultController()
  std::string params;      // controller parameter file; "" = the scene's forager_params
  // Beacon lists by robot name, highest first, e.g. {{"simbot_0", {"green"}}}; each replaces
  // the scene's forager_priority_<robot> of that robot.
  std::map<std::string, std::vector<std::string>> priorities;
  // Scene <custom> fields replaced or added, as `forager run --set KEY=VALUE` does, e.g.
  // {{"forager_control_hz", "20"}}.
  std::map<std::string, std::string> scene_set;
  uint64_t seed = 1;
  int pucks_to_forage = 0;       // > 0 overrides the scene's forager_pucks_to_forage
  double nest_clear_after = -1;  // >= 0 overrides the scene's forager_nest_clear_after
  std::string approach;          // "si", "hsi" or "" (hsi when the scene has beacons)
  // Who moves the beacons: "none" (they stand still unless the test presses keys), "scene"
  // (the scene's forager_operator), or any `forager run --operator` value ("scripted",
  // "scripted:PARAMS.json", "timeline:FILE"). Keys pressed with PressKey replace it.
  std::string operator_spec = "none";
  bool render = true;       // false: no cameras (robots see a black image); for world rules
  // "" = the scene's forager_perception; "rendered" or "geometric" (forager/geometric_sensor.h).
  std::string perception;
  std::string events_path;  // when not empty, events.csv is written there too
  // false: every puck keeps its joints (WorldOptions::dormant_pucks), e.g. to check that
  // dormant pucks change nothing.
  bool dormant_pucks = true;
};

// An event the controller logged, with where its robot was at that tick.
struct RecordedEvent {
  double time = 0;  // s
  int robot = 0;    // camera robot index
  std::string robot_name;
  std::string event;   // "pick_up", "follow_beacon", ... (events.csv's names)
  std::string detail;  // e.g. the beacon colour
  Pose2 pose;          // the robot's pose when the event was logged
};

// A disc on the floor, or everything outside it.
struct Zone {
  double x = 0, y = 0;   // centre, m
  double radius = 0;     // m
  bool outside = false;  // true: the points farther than radius from the centre
  std::string name;      // for messages, e.g. "beyond 1 m of source"
  std::string error;     // not empty when it was made from an unknown name (checks then fail)
  bool Contains(double px, double py) const;
};

class Sim {
 public:
  // Loads the scene, builds its World with the controller library and parameters, installs
  // the beacon operator. Returns nullptr with a message naming the file or field on failure.
  static std::unique_ptr<Sim> Open(const SimOptions& options, std::string* error);
  ~Sim();

  // --- Setting the scene up (between runs; each pose at rest). ---
  // Puts a robot ("simbot_0", "bupimo_0"), a beacon ("beacon_1") or a puck ("puck_03") at
  // `pose`. A puck is put in play there as World::PlacePuck does (state "taken": the world's
  // deposit and return rules apply to it from the next tick; its heading is ignored). Returns
  // false (and the test fails) for an unknown name.
  ::testing::AssertionResult Place(const std::string& name, const Pose2& pose);
  // Moves puck `name` to (x, y) without changing its state (a supply puck stays supply, a
  // parked one parked and pinned): the world's rules judge it where it now lies.
  ::testing::AssertionResult MovePuck(const std::string& name, double x, double y);
  // Scripts the beacons: key `key` (beacon_keys.h: w a s d q for beacon 0, i j k l o for
  // beacon 1, 8 4 2 6 5 for beacon 2, ^ < _ > . for beacon 3) is pressed at simulated time `time_s`, as a timeline file would; the command
  // latches until the next key of that beacon. Replaces the operator of SimOptions.
  void PressKey(double time_s, char key);
  // The same for every row of a timeline file (`time_s,key,action`, operator.h).
  ::testing::AssertionResult LoadTimeline(const std::string& path);

  // --- Running. ---
  // Steps the physics (control ticks when due) until `done()` holds, checked before every
  // physics step, or until simulated time `max_time_s`. Fails, with the report, on a time-out
  // (`what` names what was awaited) or when the World fails (e.g. the controller refused a
  // step).
  ::testing::AssertionResult RunUntil(const std::function<bool()>& done, double max_time_s,
                                      const std::string& what = "");
  // Steps until simulated time `time_s`, calling `each_step` (when given) before every physics
  // step and once at the end, e.g. to sample distances; fails only when the World fails.
  ::testing::AssertionResult RunTo(double time_s, const std::function<void()>& each_step = nullptr);
  // Ends the experiment: every controller logs experiment_end (World::Finish).
  void Finish();

  // --- Reading. ---
  double time() const;
  int deposited() const;
  // Every event so far, in order; or those of one robot and/or one name ("" = any).
  const std::vector<RecordedEvent>& events() const { return events_; }
  std::vector<RecordedEvent> Events(const std::string& robot, const std::string& event = "") const;
  // The pose of a robot, beacon or puck, of "nest" or "source" (their markers), or of any
  // named MuJoCo site, geom or body; nothing for an unknown name.
  std::optional<Pose2> Where(const std::string& name) const;
  // Distance on the floor between two named things (Where), m; +inf if either is unknown.
  double Distance(const std::string& a, const std::string& b) const;
  // Whether the world sees a puck in camera robot `robot`'s gripper.
  bool HoldsPuck(const std::string& robot) const;
  // What happened, for failure messages: time, deposits, every robot's and beacon's pose, who
  // holds a puck, each robot's last event, then the last `last_events` events.
  std::string Report(size_t last_events = 12) const;

  // --- Expectations (each a ::testing::AssertionResult with the report on failure). ---
  // `robot` logged `sequence` in this order, other events between them allowed.
  ::testing::AssertionResult EventsInOrder(const std::string& robot,
                                           const std::vector<std::string>& sequence) const;
  // Runs until `robot` is within `distance_m` of `target` (Where), at most until simulated
  // time `by_time_s`; fails with the closest approach and the report.
  ::testing::AssertionResult ReachesWithin(const std::string& robot, const std::string& target,
                                           double distance_m, double by_time_s);
  // No event named `event` (of `robot`, or of any robot for "") was logged inside `zone`.
  ::testing::AssertionResult NoEventIn(const std::string& event, const Zone& zone,
                                       const std::string& robot = "") const;
  // Zones around a named thing (Where): the disc of `radius_m` about it, or all beyond it.
  Zone Within(const std::string& name, double radius_m) const;
  Zone Beyond(const std::string& name, double radius_m) const;

  // --- The world underneath, for what the helpers do not cover. ---
  World& world() { return *world_; }
  const World& world() const { return *world_; }
  WorldView View() const { return world_->View(); }
  mjModel* model() const { return m_.get(); }
  mjData* data() const { return d_.get(); }
  // Camera robot or beacon index by name, -1 if none.
  int RobotIndex(const std::string& name) const;
  int BeaconIndex(const std::string& name) const;
  int PuckIndex(const std::string& name) const;

 private:
  Sim() = default;
  ::testing::AssertionResult Failure(const std::string& what) const;
  void RecordEvent(int robot, const forager_event& e);
  void InstallKeys();

  SimOptions options_;
  ModelPtr m_;
  DataPtr d_;
  std::unique_ptr<World> world_;
  std::vector<RecordedEvent> events_;
  std::vector<KeyEvent> keys_;
  bool keys_changed_ = false;
};

}  // namespace forager::testing

#endif  // FORAGER_TESTING_H_
