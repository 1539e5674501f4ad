// Experiment settings and robot layout read from a compiled MuJoCo model.
//
// A scene file fully describes an experiment: its `<custom>` numeric and text fields (keys in
// docs/CONVENTIONS.md, all prefixed `forager_`) hold the settings, and the names of its bodies,
// actuators and sites (same page) tell which robots, pucks and markers it has. ReadSceneConfig
// validates all of it and names the first problem it finds.
#ifndef FORAGER_SCENE_CONFIG_H_
#define FORAGER_SCENE_CONFIG_H_

#include <mujoco/mujoco.h>

#include <map>
#include <string>
#include <vector>

#include "forager/drive.h"
#include "forager/experiment_rules.h"
#include "forager/spherical_renderer.h"

namespace forager {

enum class RobotKind { kSimBot, kBupimo, kBeacon };

const char* RobotKindName(RobotKind kind);

// One robot's handles in the model.
struct RobotSpec {
  std::string name;  // body name, e.g. "simbot_3"
  RobotKind kind = RobotKind::kSimBot;
  int index = 0;          // the <i> of the name
  int body = -1;          // body id
  int qpos_adr = -1;      // address of the planar joints' 3 qpos: x, y (m), heading (rad)
  int qvel_adr = -1;      // address of their 3 dofs
  DriveSpec drive;        // the drive's servos and track (forager/drive.h)
  int gripper_servo = -1;  // Bupimo only, else -1
  int eye_site = -1;       // camera robots only, else -1
  int pixy_site = -1;      // `<robot>_pixy`, with the scene's forager_pixy only, else -1
  std::vector<int> proximity_sensors;  // Bupimo rangefinders, sensor ids
  std::vector<std::string> priorities;  // beacon colours, highest first (camera robots)
  std::string marker_colour;            // beacons only: "green", "cyan", ...
};

struct PuckSpec {
  std::string name;
  int body = -1;
  int geom = -1;          // the drawn geom, named as the puck
  int contact_geom = -1;  // what touches: '<name>_hull' where the scene has one, else geom
  int qpos_adr = -1;  // planar joints, as RobotSpec's
  int qvel_adr = -1;
};

struct SceneConfig {
  // Settings (<custom> fields), defaults as in docs/CONVENTIONS.md.
  ExperimentRules rules;  // the world's rules (forager/experiment_rules.h)
  double control_hz = 10;
  int camera_width = 512;
  int camera_height = 256;
  double camera_hfov_deg = 360;
  double camera_vfov_deg = 60;
  int camera_face_size = 128;
  double camera_far = 3.0;  // m
  // `forager_camera_sighting`: geoms drawn only within a range (CameraConfig::sighting).
  std::vector<SightingRange> camera_sighting;
  int camera_mesh_slices = 8;  // `forager_camera_tessellation`: see CameraConfig
  int camera_mesh_stacks = 2;
  // `forager_camera_renderer`: "batched" (true) or "mujoco" (CameraConfig::batched).
  bool camera_batched = true;
  // `forager_camera_doughnut` (cx cy inner_radius outer_radius elev_inner elev_outer): when
  // present the image is the Bupimo's doughnut instead of equirectangular (pixels in the
  // controller's convention, degrees); hfov and vfov of `forager_camera` are then unused.
  bool camera_doughnut = false;
  DoughnutGeometry doughnut;
  // `forager_pixy` (hfov_deg vfov_deg rows signature): when present every camera robot has a
  // Pixy camera at its site `<robot>_pixy` (forager/pixy_camera.h); absent, none.
  bool pixy = false;
  double pixy_hfov_deg = 75;
  double pixy_vfov_deg = 47;
  int pixy_rows = 100;     // rendered; blocks are reported in the Pixy's 320 x 200 frame
  int pixy_signature = 1;  // the signature the Pixy was taught the puck colour as
  std::string profile = "simbot";
  std::string params_path;  // absolute, resolved against the scene's folder
  // `forager_operator`: scripted, scripted:FILE, none or timeline:FILE; a relative FILE is
  // resolved against the scene's folder, as forager_params is.
  std::string operator_spec = "scripted";
  // `forager_perception`: "rendered" (the thesis' camera: images rendered and perceived by the
  // controller's vision) or "geometric" (forager/geometric_sensor.h: the same detections
  // computed from the geoms, no pixels).
  std::string perception = "rendered";
  // `forager_beacon_contacts`: "all" (the thesis' BeaconBot is a SimBot without gripper and
  // camera, so it touches robots, pucks and walls), "walls" (the beacons touch only what
  // does not move, the walls: they pass through robots and pucks as a marker carried over the
  // swarm would, while the robots still see them and their bodies) or "held" (a marker in the
  // operator's hand: carried as "walls" while it moves, set down where nothing that moves
  // overlaps it, then it touches everything and stays where it was set down, whatever pushes
  // it, until the operator moves it again; World::beacon_held()).
  std::string beacon_contacts = "all";

  // Layout.
  std::vector<RobotSpec> robots;   // camera robots (SimBots, Bupimos), by index
  std::vector<RobotSpec> beacons;  // BeaconBots, by index
  std::vector<PuckSpec> pucks;     // by index
  int nest_geom = -1;
  int source_geom = -1;
};

// Reads and validates the settings and layout of `m`, compiled from `scene_path` (used for
// messages and to resolve relative paths). Returns false with a message naming the scene and
// the field, body or actuator at fault. `set` replaces or adds <custom> fields as if the scene
// said them (`forager run --set KEY=VALUE`): numbers separated by spaces for a numeric key, the
// text as it is for a text key (`IsTextSceneKey`); an unknown key is refused.
bool ReadSceneConfig(const mjModel* m, const std::string& scene_path, SceneConfig* out,
                     std::string* error, const std::map<std::string, std::string>& set = {});

// Whether `key` is a text <custom> field (forager_profile, forager_params, forager_operator,
// forager_camera_sighting, forager_perception, forager_camera_renderer,
// forager_beacon_contacts, forager_priority_<robot>); the other keys are
// numeric.
bool IsTextSceneKey(const std::string& key);

// The camera of every camera robot as the scene's `forager_camera`, `forager_camera_far` and
// `forager_camera_doughnut` describe it (renderer defaults for everything else).
CameraConfig SceneCameraConfig(const SceneConfig& config);

// The settings' keys known to ReadSceneConfig, for documentation and tests.
const std::vector<std::string>& KnownSceneKeys();

}  // namespace forager

#endif  // FORAGER_SCENE_CONFIG_H_
