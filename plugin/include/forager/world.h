// The experiment host on the MuJoCo side: one controller per camera robot, the world's rules
// (puck supply, deposits, source removal), the beacons, and the event log.
//
// The world owns world state; the controllers only express intent. Every control tick
// (forager_control_hz of the scene) the world renders all robots' images once, steps every
// controller through the C ABI (controller_loader.h), and holds the wheel commands in the
// drives' servos (forager/drive.h) until the next tick; physics steps in between at the
// model's timestep.
#ifndef FORAGER_WORLD_H_
#define FORAGER_WORLD_H_

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "forager/beacon_keys.h"
#include "forager/controller_abi.h"
#include "forager/controller_loader.h"
#include "forager/events.h"
#include "forager/robot_io.h"
#include "forager/scene_config.h"

namespace forager {

class GeometricSensor;
class PixyCamera;
class SphericalRenderer;

// How a run is set up beyond what the scene says.
struct WorldOptions {
  std::string scene_path;       // for messages and relative paths
  uint64_t seed = 1;            // every random choice of the run derives from it
  int pucks_to_forage = 0;      // > 0 overrides the scene's forager_pucks_to_forage
  double nest_clear_after = -1;  // >= 0 overrides the scene's forager_nest_clear_after
  std::string approach;         // "", "si" or "hsi" ("" = what the scene contains)
  std::string controller_path;  // "" = DefaultControllerPath() (forager/install_paths.h)
  std::string params_path;      // "" = the scene's forager_params
  // Beacon lists by camera robot name, highest first; each replaces the scene's
  // forager_priority_<robot> for that robot (an unknown robot name is refused).
  std::map<std::string, std::vector<std::string>> priorities;
  // Scene <custom> fields replaced or added (`forager run --set KEY=VALUE`; ReadSceneConfig).
  std::map<std::string, std::string> scene_set;
  std::string events_path;      // "" = no event log
  // "" = no operator log; else the operator's decisions (OperatorNote), one CSV row each.
  std::string operator_log_path;
  bool render = true;           // false: no camera (robots see a blank image); for tests
  // false: the cameras draw every face with mjr_render (CameraConfig::batched), the
  // benchmark's baseline for the batched renderer.
  bool batched_faces = true;
  // "" = the scene's forager_perception; "rendered" or "geometric" overrides it (--perception).
  std::string perception;
  // The MJCF text the model was compiled from, when it is not the file at scene_path: the
  // world compiles its reduced models (dormant_pucks) from it.
  std::string scene_xml;
  // Steps a model of the scene in which the parked pucks beyond those that may come into play
  // next have no joints (docs/performance.md, "Dormant pucks"): the same bodies, geoms and
  // runs (identical trajectories and event logs), fewer dofs to step. false: every puck keeps
  // its joints throughout, as the scene writes it.
  bool dormant_pucks = true;
};

// A pose on the floor plane.
struct Pose2 {
  double x = 0, y = 0;  // metres, world frame
  double heading = 0;   // radians, 0 along +x, counter-clockwise
};

// What an operator may know of the arena at one tick.
struct WorldView {
  double time = 0;
  double nest_x = 0, nest_y = 0;
  double source_x = 0, source_y = 0;
  bool source_present = true;
  std::vector<Pose2> beacons;
  std::vector<std::string> beacon_colours;
  std::vector<Pose2> robots;
  std::vector<std::vector<std::string>> robot_priorities;
  std::vector<bool> robot_has_puck;  // a puck rests in the robot's gripper (world's view)
  // Every puck in play or parked: pose and state ("parked", "supply", "taken", "deposited",
  // "cleared").
  std::vector<Pose2> pucks;
  std::vector<const char*> puck_states;
  int deposited = 0;
  int target = 0;
};

// The operator log's header line.
inline constexpr const char* kOperatorLogHeader = "time_s,beacon,decision,robot,detail";

// One decision of an operator, for the run's operator log (operator.csv, docs/CONVENTIONS.md):
// a leg begun or ended, a follower fetched or given up, a beacon taken in hand.
struct OperatorNote {
  double time_s = 0;
  int beacon = -1;       // index into the scene's beacons
  std::string decision;  // a word of the operator's vocabulary, e.g. "to_source"
  int robot = -1;        // the robot it concerns (index into the scene's robots), or -1
  std::string detail;    // free text, e.g. why a leg began
};

// Moves the beacons with the keyboard's commands (beacon_keys.h). Called every control tick.
class BeaconOperator {
 public:
  virtual ~BeaconOperator() = default;
  // Appends (beacon, move) commands to `out`; a beacon without a command keeps its last one.
  virtual void Update(const WorldView& view, std::vector<BeaconKey>* out) = 0;
  // Moves the decisions made since the last call to the end of `out` (the world calls it after
  // every Update). An operator that explains nothing leaves `out` as it is.
  virtual void TakeNotes(std::vector<OperatorNote>* out) { (void)out; }
  // The parameters it plays by, every one resolved (defaults filled in), as the text of a JSON
  // object, for run.json; empty for an operator without parameters.
  virtual std::string Parameters() const { return ""; }
};

// Milliseconds spent in each stage, summed since the last Reset.
struct TickTiming {
  TickTiming& operator-=(const TickTiming& o);
  int ticks = 0;
  int physics_steps = 0;
  double physics_ms = 0;
  double scene_update_ms = 0;
  double render_ms = 0;
  double readback_ms = 0;
  double resample_ms = 0;
  double sense_ms = 0;       // geometric perception (forager/geometric_sensor.h)
  double pixy_ms = 0;        // the Pixy cameras (forager/pixy_camera.h)
  double controller_ms = 0;  // vision + behaviour, through the ABI
  double rules_ms = 0;       // puck supply, deposits, operator
  double logging_ms = 0;
};

class World {
 public:
  // Builds the world for `m`/`d` (which the caller owns and which must outlive it): reads the
  // scene's settings, loads the controller library, creates one controller per camera robot,
  // prepares the renderer, lays out the puck supply. Returns nullptr with a message on failure;
  // with options.scene_set, a message that does not already name them ends with the fields it
  // replaced, since any check of the scene may have failed on one of them. With
  // options.dormant_pucks the world replaces the contents of *m and *d (the pointers stay) by
  // those of the scene with fewer puck joints, in Create and in Step: nq and nv change, every
  // body, geom and robot dof stays where it was.
  static std::unique_ptr<World> Create(mjModel* m, mjData* d, const WorldOptions& options,
                                       std::string* error);
  ~World();

  // Advances the simulation by one physics step, running a control tick first when one is due.
  // Returns false on a failure (message in *error); the run must then stop.
  bool Step(std::string* error);

  // Runs a control tick if one is due at d->time, then sets the drives' forces for this
  // physics step (qfrc_applied at the robots' planar dofs, forager/drive.h), as Step does
  // before mj_step. For hosts that call mj_step themselves, e.g. through mjcb_control: call it
  // before every step.
  bool ControlIfDue(std::string* error);
  // Puts parked and cleared pucks back on their parking poses, at rest (what Step does after
  // mj_step). Hosts that call mj_step themselves call it every step, e.g. from mjcb_control.
  void HoldParkedPucks() { PinParked(); }
  // Pucks 0 .. awake_pucks() - 1 have their joints in the stepped model; the others are dormant
  // (fixed where they are parked). All of them without dormant pucks.
  int awake_pucks() const { return awake_; }
  // Why no puck is, or is any longer, dormant although WorldOptions::dormant_pucks asks for
  // it ("" when none is or no puck was ever dormant for want of it).
  const std::string& dormancy_problem() const { return wake_error_; }
  // Gives puck `p` (and those before it) its joints if it is dormant, so that its qpos
  // (config().pucks[p].qpos_adr, -1 while dormant) can be set; PlacePuck does it itself.
  void WakePuck(int p);

  // True once the target number of pucks has been deposited.
  bool Done() const { return deposited_ >= target_; }

  // Ends the experiment: every controller logs experiment_end, wheels stop, log flushed.
  void Finish();

  void SetOperator(std::unique_ptr<BeaconOperator> op) { operator_ = std::move(op); }
  const BeaconOperator* beacon_operator() const { return operator_.get(); }  // nullptr: none
  // Called for every event as it is logged (robot index, event), e.g. by tests and viewers.
  using EventObserver = std::function<void(int robot, const forager_event& event)>;
  void SetEventObserver(EventObserver observer) { observer_ = std::move(observer); }
  const std::string& robot_name(int i) const { return config_.robots[i].name; }
  // The name of an event kind: the controller library's, or the world's own (forager/events.h).
  const char* EventName(int32_t kind) const {
    return kind == static_cast<int32_t>(Event::kPuckDeposited)
               ? forager::EventName(Event::kPuckDeposited)
               : library_->EventName(kind);
  }
  // Latches a beacon command (what a key press does); none while the beacons are out of play.
  void CommandBeacon(int beacon, BeaconMove move);
  // False under --approach si on a scene with beacons: the thesis' swarm alone has no beacons,
  // so the world parks them out of play at the start (kParkingOffset south of where the scene
  // puts them, touching nothing), drives none and runs no operator. True otherwise.
  bool beacons_in_play() const { return beacons_in_play_; }
  // Under `forager_beacon_contacts held`: whether beacon `b` is held now (standing where the
  // operator set it down, touching everything, pinned there); false while it is carried (it
  // moves, or stands over something that moves, touching only the walls) and in other modes.
  bool beacon_held(int b) const {
    return b >= 0 && b < static_cast<int>(beacon_held_.size()) && beacon_held_[b];
  }

  const SceneConfig& config() const { return config_; }
  const WorldOptions& options() const { return options_; }
  int deposited() const { return deposited_; }
  int target() const { return target_; }
  int taken_from_source() const { return taken_; }
  // Pucks laid out at the source after the first ones, so far.
  int refills() const { return refills_; }
  // Pucks put back into the source's stock (see ReturnIdlePucks), so far, and why: dropped in
  // the arena (taken from the source, lying idle outside the nest) or stuck at a wall (a supply
  // puck pushed against a wall inside the supply zone).
  int returned_to_source() const { return returned_dropped_ + returned_stuck_; }
  int returned_dropped() const { return returned_dropped_; }
  int returned_stuck() const { return returned_stuck_; }
  // The dropped ones split by whether a gripper ever held the puck since it came into play:
  // held (seated: the puck nearest the prop in some robot's gripper region, its disc wholly
  // inside the region, then lost by that robot) or pushed (never held: pushed out of the source and along, e.g. ahead of the puck a
  // robot holds, which puts it in that robot's gripper region too, in front of the held one).
  int returned_dropped_held() const { return returned_dropped_held_; }
  int returned_dropped_pushed() const { return returned_dropped_ - returned_dropped_held_; }
  double time() const { return d_->time; }
  std::string controller_name() const { return library_->name(); }
  std::string controller_path() const { return library_->path(); }
  const TickTiming& timing() const { return timing_; }
  // The same, summed only over the ticks since the run's deposits first reached two thirds of
  // its target (late in a run, with the pile of deposited pucks at the nest); empty before.
  TickTiming late_timing() const;
  int late_from_deposits() const { return (2 * target_ + 2) / 3; }
  void ResetTiming() { timing_ = TickTiming(); }
  WorldView View() const;
  // Puts puck `p` in play at (x, y), at rest, whatever its state: it becomes `taken` (one of
  // the source's stock, as if a robot had brought it there), so the world's rules apply to it
  // from the next tick (a puck placed at rest in the nest zone is deposited 0.5 s later). For
  // tests and benchmarks; call between steps.
  void PlacePuck(int p, double x, double y);
  // Puts camera robot `i` (or beacon `i` when `beacon`) at `pose`, at rest.
  void PlaceRobot(int i, const Pose2& pose, bool beacon = false);
  // The latest image of camera robot `i` (RGB8; black under geometric perception), and what
  // its controller last described.
  forager_image Image(int i) const;
  // "rendered" or "geometric": how the robots sense (WorldOptions::perception, else the scene).
  const std::string& perception() const { return perception_; }
  // Robot i's detections of the last tick under geometric perception; nullptr when rendered.
  const forager_percept* GeometricPercept(int i) const;
  // Robot i's Pixy blocks of the last tick (the scene's forager_pixy, rendered worlds); empty
  // without a Pixy.
  const std::vector<forager_pixy_block>& PixyBlocks(int i) const;
  std::string Describe(int i) const { return controllers_[i]->Describe(); }
  // Rows written to the event log so far.
  int events_written() const { return events_written_; }
  // Why writing the event log failed (e.g. a full disk), "" while it has not; Step() then
  // fails with this message.
  const std::string& log_error() const { return log_error_; }
  // The robots' cameras' EGL and GL renderer, e.g. "... Mesa 22.3.6, llvmpipe"; "none" when
  // the world renders nothing.
  std::string renderer_description() const;

 private:
  static std::unique_ptr<World> CreateUnchecked(mjModel* m, mjData* d,
                                                const WorldOptions& options, std::string* error);
  World(mjModel* m, mjData* d);
  bool ControlTick(std::string* error);
  void UpdatePucks();
  void RefillSource();
  // Takes every beacon out of play (see beacons_in_play()).
  void ParkBeacons();
  // Whether (x, y) lies farther than the refill clearance from every robot and puck but `puck`.
  bool ClearForRefill(int puck, double x, double y) const;
  bool RefillInRing(int puck);
  void PlaceSupplyPuck(int puck, double x, double y);
  void RemoveSource();
  void RestoreSource();  // after RemoveSource, when a returned puck refills the source
  double source_marker_z_ = 0;
  void ApplyBeaconMoves();
  // forager_beacon_contacts held: each tick, a beacon that moves is carried; one that stands
  // is held if it overlaps nothing that moves with the contacts it had in the scene (MuJoCo's
  // collision on the current poses), else it stays carried and is tried again next tick.
  void UpdateHeldBeacons();
  void SetBeaconHeld(int b, bool held);
  void PinHeldBeacons();  // after each step: a held beacon stays where it was set down
  struct BeaconGeom {
    int geom, contype, conaffinity;  // the scene's bits, which a held beacon has
  };
  std::vector<std::vector<BeaconGeom>> held_geoms_;  // per beacon; empty unless held mode
  std::vector<int> geom_beacon_;                     // per geom: its beacon, or -1
  std::vector<char> beacon_held_;
  std::vector<std::array<mjtNum, 3>> held_qpos_;  // where each held beacon was set down
  // The drives follow the wheel commands every physics step (forager/drive.h).
  void ApplyDrives();
  std::vector<std::array<double, 2>> wheels_;         // robots' (left, right), m/s
  std::vector<std::array<double, 2>> beacon_wheels_;  // beacons' (left, right), m/s
  void WriteEvents(int robot, const forager_command& cmd);
  bool PuckInGripper(int puck, int robot) const;
  // The puck's centre's distance ahead of the robot's centre when it lies in the gripper
  // region, else NaN.
  double GripperDepth(int puck, int robot) const;

  mjModel* m_;
  mjData* d_;
  WorldOptions options_;
  SceneConfig config_;
  std::unique_ptr<ControllerLibrary> library_;
  std::vector<std::unique_ptr<ControllerInstance>> controllers_;
  std::vector<std::unique_ptr<RobotIo>> ios_;
  std::unique_ptr<SphericalRenderer> renderer_;
  std::unique_ptr<GeometricSensor> sensor_;  // geometric perception, instead of renderer_
  std::unique_ptr<PixyCamera> pixy_;         // forager_pixy, beside renderer_
  std::string perception_ = "rendered";
  std::vector<uint8_t> blank_image_;
  std::unique_ptr<BeaconOperator> operator_;
  bool beacons_in_play_ = true;
  EventObserver observer_;
  std::vector<BeaconMove> beacon_moves_;
  std::mt19937_64 rng_;

  // Puck states: parked (out of play), supply (near the source), free (taken or deposited).
  // kCleared: deposited and then taken out of the arena (forager_nest_clear_after).
  enum class PuckState { kParked, kSupply, kTaken, kDeposited, kCleared };
  std::vector<PuckState> puck_state_;
  std::vector<int> puck_holder_;  // the robot whose gripper last held the puck, or -1
  std::vector<char> puck_seated_;  // seated in a gripper since it came into play
  std::vector<std::array<double, 2>> supply_slots_;  // the scene's first supply pucks' places
  int refills_ = 0;
  // Logs one of the world's own events (puck_deposited) for robot `robot`.
  void WriteWorldEvent(int robot, Event event, const std::string& detail);
  std::vector<double> puck_rest_since_;  // time the puck came to rest in the nest, or -1
  std::vector<double> puck_deposited_at_;  // time its deposit counted, or -1
  void ClearDepositedPucks();
  // Parked pucks are out of the physics: no contacts, and pinned where they lie (PinParked)
  // until RefillSource brings them into play with their own contype and conaffinity again.
  // Otherwise every parked puck's floor contacts cost solver time each step for nothing.
  std::vector<std::array<mjtNum, 3>> parked_qpos_;  // x, y, heading
  std::vector<std::array<int, 2>> puck_contact_bits_;  // contype, conaffinity from the model
  void PinParked();
  void HoldAtParking(int puck);  // puts it on its parking pose, at rest
  // Dormant pucks (WorldOptions::dormant_pucks). The host's mjModel and mjData are replaced in
  // place (their contents swapped with those of a model compiled from the scene's text with
  // fewer puck joints, and its data carrying the state over), so the host's pointers stay
  // valid. The awake pucks are always pucks 0 .. awake_ - 1, the scene's last dofs, so every
  // other dof keeps its address.
  void InitDormancy();
  // Makes pucks 0 .. k - 1 (and as many more as keep the dof count a multiple of 4) awake, or
  // all of them; on failure every puck is woken and dormancy ends, the message in wake_error_.
  bool SetAwake(int k, std::string* error);
  bool dormancy_ = false;
  int awake_ = 0;
  int nonpuck_nv_ = 0;
  double inertia_nv_ = 0;  // the full model's stat.meaninertia * nv: the solver's scale
  std::string scene_text_;
  std::string wake_error_;
  // Lost and stuck pucks go back to the source's stock, as the experimenter would put them
  // back: a taken puck lying idle outside the nest (dropped on the way), or a supply puck
  // lying idle against a wall (pushed where no gripper can reach it), for kReturnAfter.
  void ReturnIdlePucks();
  std::vector<double> puck_idle_since_;  // time the puck came to lie idle so, or -1
  int returned_dropped_ = 0;
  int returned_dropped_held_ = 0;
  int returned_stuck_ = 0;
  int taken_ = 0;
  int deposited_ = 0;
  int target_ = 0;
  bool source_present_ = true;
  double source_x_ = 0, source_y_ = 0, nest_x_ = 0, nest_y_ = 0;
  double arena_half_x_ = 1e9, arena_half_y_ = 1e9;  // inner extent of the walls, m

  double next_tick_ = 0;
  double tick_period_ = 0.1;
  bool finished_ = false;
  FILE* events_ = nullptr;
  FILE* operator_log_ = nullptr;  // options_.operator_log_path
  int events_written_ = 0;
  std::string log_error_;
  bool CheckLog(std::string* error);  // after a flush: records and reports a write error
  void WriteOperatorNotes();           // takes the operator's notes of this tick; logs them if open
  TickTiming timing_;
  TickTiming timing_at_late_;  // timing_ when deposits reached late_from_deposits()
  bool late_ = false;
};

}  // namespace forager

#endif  // FORAGER_WORLD_H_
