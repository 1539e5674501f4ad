#include "forager/world.h"

#include <mujoco/mjxmacro.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <type_traits>

#include "forager/csv.h"
#include "forager/drive.h"
#include "forager/geometric_sensor.h"
#include "forager/install_paths.h"
#include "forager/mujoco_util.h"
#include "forager/params.h"
#include "forager/pixy_camera.h"
#include "forager/spherical_renderer.h"
#include "forager/text_file.h"

namespace forager {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// SplitMix64: derives independent per-robot seeds from the run's seed.
uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The world's rules are the scene's (forager/experiment_rules.h); only how the world keeps its
// books is fixed here.
// A puck that starts in play is parked this far south of its start when it leaves play, m.
constexpr double kParkingOffset = 1000.0;

// The simulated robot's I/O: reads the rendered image, the time and the rangefinders from
// MuJoCo; writes wheel speeds (m/s) for the drive's servos (forager/drive.h).
class SimRobotIo : public RobotIo {
 public:
  // `wheels` (left, right, m/s) is where the World keeps this robot's command for the drive,
  // which follows it every physics step (World::ApplyDrives).
  // `percept`, when set, gives the geometric sensor's detections instead of an image.
  // `pixy`, when set, gives the robot's Pixy blocks.
  SimRobotIo(const mjModel* m, mjData* d, const RobotSpec& spec, double proximity_reach,
             std::function<forager_image()> image, std::array<double, 2>* wheels,
             std::function<const forager_percept*()> percept = nullptr,
             std::function<const std::vector<forager_pixy_block>&()> pixy = nullptr)
      : m_(m),
        d_(d),
        spec_(spec),
        reach_(proximity_reach),
        image_(std::move(image)),
        percept_(std::move(percept)),
        pixy_(std::move(pixy)),
        wheels_(wheels) {}

  IoStatus Read(forager_observation* obs) override {
    *obs = forager_observation{};
    obs->time_s = d_->time;
    obs->image = image_();
    if (percept_) {
      // No pixels: the image keeps only the size the detections refer to (controller_abi.h).
      obs->percept = percept_();
      obs->image.data = nullptr;
      obs->image.stride = 0;
      obs->image.format = 0;
    }
    obs->num_proximity = static_cast<int32_t>(
        std::min<size_t>(spec_.proximity_sensors.size(), FORAGER_MAX_PROXIMITY));
    for (int k = 0; k < obs->num_proximity; ++k) {
      // Rangefinder distance (m, -1 when nothing in range) -> a Zumo-like count, 0 (nothing)
      // to 6 (touching), over the sensors' reach (forager_proximity_reach).
      double dist = d_->sensordata[m_->sensor_adr[spec_.proximity_sensors[k]]];
      obs->proximity[k] = dist < 0 ? 0.0 : std::clamp(6.0 * (1.0 - dist / reach_), 0.0, 6.0);
    }
    if (pixy_) {
      const std::vector<forager_pixy_block>& blocks = pixy_();
      obs->num_pixy_blocks =
          static_cast<int32_t>(std::min<size_t>(blocks.size(), FORAGER_MAX_PIXY_BLOCKS));
      std::copy(blocks.begin(), blocks.begin() + obs->num_pixy_blocks, obs->pixy_blocks);
    }
    return IoStatus::kOk;
  }

  IoStatus Write(const forager_command& cmd) override {
    *wheels_ = {cmd.left_mps, cmd.right_mps};
    if (spec_.gripper_servo >= 0 && cmd.gripper != FORAGER_GRIPPER_KEEP) {
      // The servo's ctrlrange runs from open (low end) to closed (high end).
      const mjtNum* range = m_->actuator_ctrlrange + 2 * spec_.gripper_servo;
      d_->ctrl[spec_.gripper_servo] = cmd.gripper == FORAGER_GRIPPER_CLOSE ? range[1] : range[0];
    }
    return IoStatus::kOk;
  }

  void Stop() override { *wheels_ = {0, 0}; }

  const char* last_error() const override { return ""; }

 private:
  const mjModel* m_;
  mjData* d_;
  RobotSpec spec_;
  double reach_;
  std::function<forager_image()> image_;
  std::function<const forager_percept*()> percept_;
  std::function<const std::vector<forager_pixy_block>&()> pixy_;
  std::array<double, 2>* wheels_;
};

Pose2 BodyPose(const mjData* d, int body) {
  Pose2 p;
  p.x = d->xpos[3 * body];
  p.y = d->xpos[3 * body + 1];
  // Heading of the body's x axis projected on the floor.
  p.heading = std::atan2(d->xmat[9 * body + 3], d->xmat[9 * body]);
  return p;
}

// `forager_beacon_contacts walls`: every beacon touches only what never moves (the walls and
// their fences, whatever the scene makes them of), through a contact bit of its own: the
// static geoms gain it in contype, the beacons' geoms keep it alone in conaffinity (so beacons
// do not meet each other either). MuJoCo pairs two geoms when either's contype meets the
// other's conaffinity, so nothing that moves can meet a beacon as long as no scene geom uses
// the bit; one that does is refused by name.
constexpr int kStaticContactBit = 1 << 30;

// The vision parameters of the controllers' parameter file: its profile and vision section,
// as the first robot's controller got them (the other sections are the controller's own).
bool VisionSection(const nlohmann::ordered_json& params, VisionParams* out, std::string* why) {
  nlohmann::ordered_json vision_only = nlohmann::ordered_json::object();
  if (params.contains("profile")) vision_only["profile"] = params["profile"];
  if (params.contains("vision")) vision_only["vision"] = params["vision"];
  ControllerParams cp;
  if (!ParseControllerParams(vision_only.dump(), &cp, why)) return false;
  *out = cp.vision;
  return true;
}

// Per body of `m`: the index of the beacon whose body it is or lies below, else -1.
std::vector<int> BeaconBodies(const mjModel* m, const SceneConfig& c) {
  std::vector<int> beacon(m->nbody, -1);
  for (size_t i = 0; i < c.beacons.size(); ++i) beacon[c.beacons[i].body] = static_cast<int>(i);
  for (int b = 1; b < m->nbody; ++b) {
    if (beacon[b] < 0) beacon[b] = beacon[m->body_parentid[b]];
  }
  return beacon;
}

bool BeaconsTouchOnlyWalls(mjModel* m, const SceneConfig& c, const std::string& scene,
                           std::string* error) {
  const std::vector<int> beacon = BeaconBodies(m, c);
  for (int g = 0; g < m->ngeom; ++g) {
    int& type = m->geom_contype[g];
    int& affinity = m->geom_conaffinity[g];
    if ((type | affinity) & kStaticContactBit) {
      const char* name = mj_id2name(m, mjOBJ_GEOM, g);
      *error = scene + ": forager_beacon_contacts walls: geom " +
               (name != nullptr ? std::string("'") + name + "'" : "#" + std::to_string(g)) +
               " uses contact bit 30 (contype/conaffinity 0x40000000), which keeps the beacons "
               "to the walls";
      return false;
    }
    if (!(type | affinity)) continue;
    const int body = m->geom_bodyid[g];
    if (m->body_weldid[body] == 0) {
      type |= kStaticContactBit;
    } else if (beacon[body] >= 0) {
      type = 0;
      affinity = kStaticContactBit;
    }
  }
  return true;
}

// ---- Dormant pucks (World::SetAwake) ----

// The scene's text with the planar joints of pucks `from` on deleted: each puck's body element
// `<body name="NAME" ...> ... </body>` (no body inside it) loses its three `<joint .../>`
// elements. False when the text is not laid out so.
bool WithoutPuckJoints(const std::string& text, const mjModel* m,
                       const std::vector<PuckSpec>& pucks, int from, std::string* out) {
  *out = text;
  for (int p = static_cast<int>(pucks.size()) - 1; p >= from; --p) {
    const char* name = mj_id2name(m, mjOBJ_BODY, pucks[p].body);
    if (name == nullptr) return false;
    const std::string open = std::string("<body name=\"") + name + "\"";
    const size_t begin = out->find(open);
    if (begin == std::string::npos || out->find(open, begin + 1) != std::string::npos) {
      return false;
    }
    const size_t end = out->find("</body>", begin);
    if (end == std::string::npos || out->find("<body", begin + 1) < end) return false;
    std::string body = out->substr(begin, end - begin);
    int removed = 0;
    for (size_t j = body.find("<joint"); j != std::string::npos; j = body.find("<joint", j)) {
      const size_t close = body.find("/>", j);
      const size_t next = body.find('<', j + 1);
      if (close == std::string::npos || next < close) return false;  // not <joint .../>
      body.erase(j, close + 2 - j);
      ++removed;
    }
    if (removed != 3) return false;
    out->replace(begin, end - begin, body);
  }
  return true;
}

// The fields of `from` that the run changes at run time (contact bits, the source marker's
// place, options) or that are the same in both, copied into the model that replaces it: every
// geom array but the names' addresses (the names buffer lacks the dormant joints' names), the
// custom data, options and visual settings.
void CopyModelEdits(const mjModel* from, mjModel* to) {
#define X(type, name, nr, nc)                                                               \
  if ((std::strcmp(#nr, "ngeom") == 0 || std::strcmp(#nr, "nnumericdata") == 0 ||           \
       std::strcmp(#nr, "ntextdata") == 0) &&                                               \
      std::strncmp(#name, "name_", 5) != 0) {                                               \
    std::memcpy(to->name, from->name, sizeof(type) * static_cast<size_t>(from->nr) * (nc)); \
  }
  {MJMODEL_POINTERS_PREAMBLE(from) MJMODEL_POINTERS}
#undef X
  to->opt = from->opt;
  to->vis = from->vis;
}

// The state and every result of the last step of `from`, copied into `to`, the data of a
// model whose dofs begin with all of `from`'s or are all among its first: arrays of bodies,
// geoms, sites, contacts, constraint rows, ... whole; arrays of dofs and joints for the dofs
// and joints the two share, the rest of `to`'s left at their initial state (a dormant puck's
// dofs are at rest on their reference pose, as a parked puck is). What the next step computes
// anew is copied too, so that whatever reads the data before it sees what it saw before.
void CopyData(const mjModel* mf, const mjData* from, const mjModel* mt, mjData* to) {
  const auto shared_rows = [](const char* nr) {
    return std::strcmp(nr, "nq") == 0 || std::strcmp(nr, "nv") == 0 || std::strcmp(nr, "njnt") == 0;
  };
#define X(type, name, nr, nc)                                                                \
  {                                                                                          \
    size_t rows_f, rows_t, cols_f, cols_t;                                                   \
    {                                                                                        \
      MJDATA_POINTERS_PREAMBLE(mf)                                                           \
      rows_f = static_cast<size_t>(mf->nr);                                                  \
      cols_f = static_cast<size_t>(nc);                                                      \
      (void)nv;                                                                              \
      (void)njmax;                                                                           \
    }                                                                                        \
    {                                                                                        \
      MJDATA_POINTERS_PREAMBLE(mt)                                                           \
      rows_t = static_cast<size_t>(mt->nr);                                                  \
      cols_t = static_cast<size_t>(nc);                                                      \
      (void)nv;                                                                              \
      (void)njmax;                                                                           \
    }                                                                                        \
    if (cols_f == cols_t) {                                                                  \
      if (shared_rows(#nr) && std::is_same_v<type, mjtNum>) {                                \
        std::memcpy(to->name, from->name, sizeof(type) * std::min(rows_f, rows_t) * cols_f); \
      } else if (!shared_rows(#nr) && rows_f == rows_t) {                                    \
        std::memcpy(to->name, from->name, sizeof(type) * rows_f * cols_f);                   \
      }                                                                                      \
    }                                                                                        \
  }
  MJDATA_POINTERS
#undef X
  to->maxuse_stack = from->maxuse_stack;
  to->maxuse_con = from->maxuse_con;
  to->maxuse_efc = from->maxuse_efc;
  to->solver_iter = from->solver_iter;
  to->solver_nnz = from->solver_nnz;
  to->ne = from->ne;
  to->nf = from->nf;
  to->nefc = from->nefc;
  to->ncon = from->ncon;
  to->time = from->time;
  std::copy(std::begin(from->warning), std::end(from->warning), std::begin(to->warning));
  std::copy(std::begin(from->timer), std::end(from->timer), std::begin(to->timer));
  std::copy(std::begin(from->solver), std::end(from->solver), std::begin(to->solver));
  std::copy(std::begin(from->solver_fwdinv), std::end(from->solver_fwdinv),
            std::begin(to->solver_fwdinv));
  std::copy(std::begin(from->energy), std::end(from->energy), std::begin(to->energy));
}

}  // namespace

TickTiming& TickTiming::operator-=(const TickTiming& o) {
  ticks -= o.ticks;
  physics_steps -= o.physics_steps;
  physics_ms -= o.physics_ms;
  scene_update_ms -= o.scene_update_ms;
  render_ms -= o.render_ms;
  readback_ms -= o.readback_ms;
  resample_ms -= o.resample_ms;
  sense_ms -= o.sense_ms;
  pixy_ms -= o.pixy_ms;
  controller_ms -= o.controller_ms;
  rules_ms -= o.rules_ms;
  logging_ms -= o.logging_ms;
  return *this;
}

World::World(mjModel* m, mjData* d) : m_(m), d_(d) {}

TickTiming World::late_timing() const {
  if (!late_) return TickTiming();
  TickTiming t = timing_;
  t -= timing_at_late_;
  return t;
}

void World::PlacePuck(int p, double x, double y) {
  WakePuck(p);
  if (config_.pucks[p].qpos_adr < 0) return;  // dormant and could not be woken (stderr says why)
  const PuckSpec& ps = config_.pucks[p];
  if (puck_state_[p] == PuckState::kParked || puck_state_[p] == PuckState::kCleared) {
    m_->geom_contype[ps.contact_geom] = puck_contact_bits_[p][0];
    m_->geom_conaffinity[ps.contact_geom] = puck_contact_bits_[p][1];
  }
  if (puck_state_[p] != PuckState::kTaken && puck_state_[p] != PuckState::kDeposited) ++taken_;
  if (puck_state_[p] == PuckState::kDeposited) --deposited_;
  puck_state_[p] = PuckState::kTaken;
  puck_seated_[p] = 0;
  puck_rest_since_[p] = -1;
  puck_deposited_at_[p] = -1;
  puck_idle_since_[p] = -1;
  mjtNum* q = d_->qpos + ps.qpos_adr;
  q[0] = x;
  q[1] = y;
  q[2] = 0;
  std::fill(d_->qvel + ps.qvel_adr, d_->qvel + ps.qvel_adr + 3, 0.0);
  mj_forward(m_, d_);
}

void World::PlaceRobot(int i, const Pose2& pose, bool beacon) {
  const RobotSpec& r = beacon ? config_.beacons[i] : config_.robots[i];
  mjtNum* q = d_->qpos + r.qpos_adr;
  q[0] = pose.x;
  q[1] = pose.y;
  q[2] = pose.heading;
  std::fill(d_->qvel + r.qvel_adr, d_->qvel + r.qvel_adr + 3, 0.0);
  mj_forward(m_, d_);
  if (beacon && beacons_in_play_ && i < static_cast<int>(beacon_held_.size())) {
    // Carried to its new place and set down there if it fits.
    SetBeaconHeld(i, false);
    UpdateHeldBeacons();
  }
}

void World::ParkBeacons() {
  for (const RobotSpec& b : config_.beacons) {
    d_->qpos[b.qpos_adr + 1] -= kParkingOffset;
    std::fill(d_->qvel + b.qvel_adr, d_->qvel + b.qvel_adr + 3, 0.0);
  }
  const std::vector<int> beacon = BeaconBodies(m_, config_);
  for (int g = 0; g < m_->ngeom; ++g) {
    if (beacon[m_->geom_bodyid[g]] >= 0) m_->geom_contype[g] = m_->geom_conaffinity[g] = 0;
  }
}

World::~World() {
  if (events_ != nullptr) std::fclose(events_);
  if (operator_log_ != nullptr) std::fclose(operator_log_);
}

std::unique_ptr<World> World::Create(mjModel* m, mjData* d, const WorldOptions& options,
                                     std::string* error) {
  std::unique_ptr<World> w = CreateUnchecked(m, d, options, error);
  if (!w && !options.scene_set.empty() && error->find("--set") == std::string::npos) {
    std::string fields;
    for (const auto& [key, value] : options.scene_set) {
      fields += (fields.empty() ? "" : ", ") + key + "=" + value;
    }
    *error += " (with the scene's fields given by --set: " + fields + ")";
  }
  return w;
}

std::unique_ptr<World> World::CreateUnchecked(mjModel* m, mjData* d, const WorldOptions& options,
                                              std::string* error) {
  std::unique_ptr<World> w(new World(m, d));
  w->options_ = options;
  if (!ReadSceneConfig(m, options.scene_path, &w->config_, error, options.scene_set)) {
    return nullptr;
  }
  SceneConfig& c = w->config_;
  w->rng_.seed(SplitMix64(options.seed));
  w->target_ = options.pucks_to_forage > 0 ? options.pucks_to_forage : c.rules.pucks_to_forage;
  if (options.nest_clear_after >= 0) c.rules.nest_clear_after = options.nest_clear_after;
  if (!options.params_path.empty()) c.params_path = options.params_path;
  for (const auto& [name, list] : options.priorities) {
    auto it = std::find_if(c.robots.begin(), c.robots.end(),
                           [&n = name](const RobotSpec& r) { return r.name == n; });
    if (it == c.robots.end()) {
      *error = options.scene_path + ": priorities for '" + name + "': no such camera robot";
      return nullptr;
    }
    it->priorities = list;
  }
  if (w->target_ > c.rules.pucks_total) {
    *error = options.scene_path + ": " + std::to_string(w->target_) +
             " pucks to forage, but the source holds only " + std::to_string(c.rules.pucks_total);
    return nullptr;
  }

  // Approach: Algorithm 5.3 (si) or 5.4 (hsi).
  std::string approach = options.approach;
  if (approach.empty()) approach = c.beacons.empty() ? "si" : "hsi";
  if (approach != "si" && approach != "hsi") {
    *error = "--approach: expected 'si' or 'hsi', found '" + approach + "'";
    return nullptr;
  }
  if (approach == "hsi" && c.beacons.empty()) {
    *error = options.scene_path + ": --approach hsi needs a scene with beacons (beacon_<i>)";
    return nullptr;
  }
  w->options_.approach = approach;
  w->beacons_in_play_ = approach == "hsi";

  // Controller library and parameters.
  std::string lib_path =
      options.controller_path.empty() ? DefaultControllerPath() : options.controller_path;
  w->library_ = ControllerLibrary::Open(lib_path, error);
  if (!w->library_) return nullptr;
  std::string params_text;
  if (std::string why; !ReadTextFile(c.params_path, &params_text, &why)) {
    *error = options.params_path.empty() ? options.scene_path + ": forager_params: " + why
                                         : "params: " + why;
    return nullptr;
  }
  nlohmann::ordered_json params;
  try {
    params = nlohmann::ordered_json::parse(params_text);
  } catch (const nlohmann::json::exception& e) {
    *error = c.params_path + ": not valid JSON: " + e.what();
    return nullptr;
  }
  for (size_t i = 0; i < c.robots.size(); ++i) {
    const RobotSpec& r = c.robots[i];
    nlohmann::ordered_json p = params;
    p["behaviour"]["approach"] = approach;
    p["behaviour"]["priorities"] = r.priorities;
    if (c.camera_doughnut) {
      // The controller measures bearings and distances in the doughnut the scene renders (one
      // source of truth, as forager-bupimo's calibration file is on the robot).
      p["vision"]["geometry"] = {{"projection", "doughnut"},
                                 {"width", c.camera_width},
                                 {"height", c.camera_height},
                                 {"cx", c.doughnut.cx},
                                 {"cy", c.doughnut.cy},
                                 {"inner_radius", c.doughnut.inner_radius},
                                 {"outer_radius", c.doughnut.outer_radius},
                                 {"mirrored", c.doughnut.mirrored}};
    }
    uint64_t seed = SplitMix64(options.seed ^ SplitMix64(i + 1));
    auto ctrl = w->library_->Create(p.dump(), seed, error);
    if (!ctrl) {
      *error = c.params_path + " (robot " + r.name + "): " + *error;
      return nullptr;
    }
    w->controllers_.push_back(std::move(ctrl));
  }

  // Perception: the rendered camera (the thesis) or the geometric sensor.
  w->perception_ = options.perception.empty() ? c.perception : options.perception;
  if (w->perception_ != "rendered" && w->perception_ != "geometric") {
    *error = "--perception: expected 'rendered' or 'geometric', found '" + w->perception_ + "'";
    return nullptr;
  }
  const bool geometric = w->perception_ == "geometric";
  if (geometric) {
    // The sensor sees with the controllers' own vision parameters (colours, regions).
    VisionParams vision;
    std::string why;
    if (!VisionSection(params, &vision, &why)) {
      *error = c.params_path + ": geometric perception reads its vision section: " + why;
      return nullptr;
    }
    std::vector<std::string> names;
    for (const auto& r : c.robots) names.push_back(r.name);
    w->sensor_ = GeometricSensor::Create(m, names, SceneCameraConfig(c), vision, error);
    if (!w->sensor_) {
      *error = options.scene_path + ": forager_perception geometric: " + *error;
      return nullptr;
    }
  }

  // Cameras.
  if (options.render && !geometric) {
    std::vector<std::string> names;
    for (const auto& r : c.robots) names.push_back(r.name);
    CameraConfig cam = SceneCameraConfig(c);
    cam.batched = cam.batched && options.batched_faces;
    w->renderer_ = SphericalRenderer::Create(m, names, cam, error);
    if (!w->renderer_) {
      *error = options.scene_path + ": camera: " + *error;
      return nullptr;
    }
  } else {
    w->blank_image_.assign(static_cast<size_t>(c.camera_width) * c.camera_height * 3, 0);
  }
  // The Pixy cameras, taught the colour the controllers take for a puck (its vision colour of
  // behaviour.puck_colour).
  if (options.render && !geometric && c.pixy) {
    VisionParams vision;
    std::string why;
    if (!VisionSection(params, &vision, &why)) {
      *error = c.params_path + ": the Pixy reads its vision section: " + why;
      return nullptr;
    }
    std::string puck = "puck";
    if (params.contains("behaviour") && params["behaviour"].contains("puck_colour") &&
        params["behaviour"]["puck_colour"].is_string()) {
      puck = params["behaviour"]["puck_colour"].get<std::string>();
    }
    PixyOptions po = PixyOptionsOf(c);
    const auto taught = std::find_if(vision.colours.begin(), vision.colours.end(),
                                     [&](const ColourRange& k) { return k.name == puck; });
    if (taught == vision.colours.end()) {
      *error = c.params_path + ": forager_pixy: the vision has no colour '" + puck +
               "' (behaviour.puck_colour) to teach the Pixy";
      return nullptr;
    }
    po.colour = *taught;
    std::vector<int> sites;
    for (const auto& r : c.robots) sites.push_back(r.pixy_site);
    w->pixy_ = PixyCamera::Create(m, sites, po, error);
    if (!w->pixy_) {
      *error = options.scene_path + ": forager_pixy: " + *error;
      return nullptr;
    }
  }
  w->wheels_.assign(c.robots.size(), {0.0, 0.0});
  w->beacon_wheels_.assign(c.beacons.size(), {0.0, 0.0});
  for (size_t i = 0; i < c.robots.size(); ++i) {
    World* self = w.get();
    std::function<const forager_percept*()> percept;
    if (geometric) percept = [self, i]() { return self->GeometricPercept(static_cast<int>(i)); };
    std::function<const std::vector<forager_pixy_block>&()> pixy;
    if (w->pixy_) {
      pixy = [self, i]() -> const std::vector<forager_pixy_block>& {
        return self->PixyBlocks(static_cast<int>(i));
      };
    }
    w->ios_.push_back(std::make_unique<SimRobotIo>(
        m, d, c.robots[i], c.rules.proximity_reach, [self, i]() { return self->Image(i); },
        &w->wheels_[i], std::move(percept), std::move(pixy)));
  }

  // Markers and the puck supply.
  mj_forward(m, d);
  w->nest_x_ = d->geom_xpos[3 * c.nest_geom];
  w->nest_y_ = d->geom_xpos[3 * c.nest_geom + 1];
  w->source_x_ = d->geom_xpos[3 * c.source_geom];
  w->source_y_ = d->geom_xpos[3 * c.source_geom + 1];
  // The arena's inner extent, from its walls and bars (the stuck-at-a-wall rule), its centre at
  // the world's origin.
  for (int g = 0; g < m->ngeom; ++g) {
    std::string name = m->names + m->name_geomadr[g];
    if (name.rfind("bar_", 0) != 0 && name.rfind("wall_", 0) != 0) continue;
    const mjtNum* pos = d->geom_xpos + 3 * g;
    const mjtNum* size = m->geom_size + 3 * g;
    auto ends = [&](const char* s) {
      size_t n = std::strlen(s);
      return name.size() >= n && name.compare(name.size() - n, n, s) == 0;
    };
    if (ends("east") || ends("west")) {
      w->arena_half_x_ = std::min(w->arena_half_x_, std::fabs(pos[0]) - size[0]);
    } else if (ends("north") || ends("south")) {
      w->arena_half_y_ = std::min(w->arena_half_y_, std::fabs(pos[1]) - size[1]);
    }
  }
  if (w->arena_half_x_ > 1e8 || w->arena_half_y_ > 1e8) {
    *error = options.scene_path +
             ": the world's rules need the arena's walls: geoms named wall_east, wall_west, "
             "wall_north and wall_south (or bar_*) round the origin (docs/CONVENTIONS.md)";
    return nullptr;
  }
  w->puck_state_.assign(c.pucks.size(), PuckState::kParked);
  w->puck_holder_.assign(c.pucks.size(), -1);
  w->puck_seated_.assign(c.pucks.size(), 0);
  w->puck_rest_since_.assign(c.pucks.size(), -1);
  w->puck_deposited_at_.assign(c.pucks.size(), -1);
  w->puck_idle_since_.assign(c.pucks.size(), -1);
  int in_zone = 0;
  for (size_t p = 0; p < c.pucks.size(); ++p) {
    const mjtNum* pos = d->xpos + 3 * c.pucks[p].body;
    double dist = std::hypot(pos[0] - w->source_x_, pos[1] - w->source_y_);
    if (dist <= c.rules.source_radius && in_zone < c.rules.pucks_at_source &&
        static_cast<int>(p) < c.rules.pucks_total) {
      w->puck_state_[p] = PuckState::kSupply;
      w->supply_slots_.push_back({pos[0], pos[1]});
      ++in_zone;
    }
  }
  if (in_zone < std::min(c.rules.pucks_at_source, c.rules.pucks_total)) {
    *error = options.scene_path + ": forager_pucks_at_source is " +
             std::to_string(c.rules.pucks_at_source) + " but the scene lays out " +
             std::to_string(in_zone) + " pucks within forager_source_radius of the source; their " +
             "places are where refills go (docs/CONVENTIONS.md)";
    return nullptr;
  }
  for (size_t p = 0; p < c.pucks.size(); ++p) {
    const PuckSpec& ps = c.pucks[p];
    // A parked puck stays where the scene parks it; one that starts in play is parked, when it
    // is returned (ReturnIdlePucks) or cleared, kParkingOffset south of where it started, far
    // beyond every camera's far distance.
    std::array<mjtNum, 3> q;
    std::copy(d->qpos + ps.qpos_adr, d->qpos + ps.qpos_adr + 3, q.begin());
    if (w->puck_state_[p] != PuckState::kParked) q[1] -= kParkingOffset;
    w->parked_qpos_.push_back(q);
    w->puck_contact_bits_.push_back(
        {m->geom_contype[ps.contact_geom], m->geom_conaffinity[ps.contact_geom]});
    if (w->puck_state_[p] == PuckState::kParked) {
      m->geom_contype[ps.contact_geom] = 0;
      m->geom_conaffinity[ps.contact_geom] = 0;
    }
  }
  // A puck the scene writes out of play touches nothing there (models/generate.py puck()); in
  // play it touches as the first puck the scene gives contacts.
  const auto touching = std::find_if(w->puck_contact_bits_.begin(), w->puck_contact_bits_.end(),
                                     [](const std::array<int, 2>& b) { return b[0] | b[1]; });
  if (touching == w->puck_contact_bits_.end() && !c.pucks.empty()) {
    *error = options.scene_path + ": no puck touches anything (contype and conaffinity 0 on " +
             "every puck's contact geom), so none could be foraged";
    return nullptr;
  }
  for (auto& bits : w->puck_contact_bits_) {
    if (!(bits[0] | bits[1])) bits = *touching;
  }
  if (c.beacon_contacts == "held") {
    // Each beacon's contact geoms with the scene's bits, before they become the walls' ones.
    const std::vector<int> beacon = BeaconBodies(m, c);
    w->held_geoms_.resize(c.beacons.size());
    w->geom_beacon_.assign(m->ngeom, -1);
    for (int g = 0; g < m->ngeom; ++g) {
      const int b = beacon[m->geom_bodyid[g]];
      if (b < 0 || !(m->geom_contype[g] | m->geom_conaffinity[g])) continue;
      w->held_geoms_[b].push_back({g, m->geom_contype[g], m->geom_conaffinity[g]});
      w->geom_beacon_[g] = b;
    }
    w->beacon_held_.assign(c.beacons.size(), 0);
    w->held_qpos_.resize(c.beacons.size());
  }
  if (c.beacon_contacts != "all" && !BeaconsTouchOnlyWalls(m, c, options.scene_path, error)) {
    return nullptr;
  }
  w->RefillSource();
  if (!w->beacons_in_play_) w->ParkBeacons();
  mj_forward(m, d);

  w->beacon_moves_.assign(c.beacons.size(), BeaconMove::kStop);
  w->UpdateHeldBeacons();
  w->tick_period_ = 1.0 / c.control_hz;
  w->next_tick_ = d->time;
  w->InitDormancy();  // last use of the host's model as the scene wrote it

  if (!options.events_path.empty()) {
    w->events_ = std::fopen(options.events_path.c_str(), "w");
    if (w->events_ == nullptr) {
      *error = "cannot write event log '" + options.events_path + "'";
      return nullptr;
    }
    std::fputs("time_s,robot,event,detail\n", w->events_);
  }
  if (!options.operator_log_path.empty()) {
    w->operator_log_ = std::fopen(options.operator_log_path.c_str(), "w");
    if (w->operator_log_ == nullptr) {
      *error = "cannot write operator log '" + options.operator_log_path + "'";
      return nullptr;
    }
    std::fprintf(w->operator_log_, "%s\n", kOperatorLogHeader);
  }
  return w;
}

forager_image World::Image(int i) const {
  forager_image img{};
  img.width = config_.camera_width;
  img.height = config_.camera_height;
  img.stride = img.width * 3;
  img.format = FORAGER_PIXEL_RGB8;
  img.data = renderer_ ? renderer_->Image(i) : blank_image_.data();
  return img;
}

const forager_percept* World::GeometricPercept(int i) const {
  return sensor_ ? &sensor_->percept(i) : nullptr;
}

const std::vector<forager_pixy_block>& World::PixyBlocks(int i) const {
  static const std::vector<forager_pixy_block> kNone;
  return pixy_ ? pixy_->blocks(i) : kNone;
}

void World::CommandBeacon(int beacon, BeaconMove move) {
  if (beacons_in_play_ && beacon >= 0 && beacon < static_cast<int>(beacon_moves_.size())) {
    beacon_moves_[beacon] = move;
  }
}

void World::SetBeaconHeld(int b, bool held) {
  for (const BeaconGeom& g : held_geoms_[b]) {
    m_->geom_contype[g.geom] = held ? g.contype : 0;
    m_->geom_conaffinity[g.geom] = held ? g.conaffinity : kStaticContactBit;
  }
  beacon_held_[b] = held;
  if (held) {
    const mjtNum* q = d_->qpos + config_.beacons[b].qpos_adr;
    held_qpos_[b] = {q[0], q[1], q[2]};
  }
}

void World::UpdateHeldBeacons() {
  if (held_geoms_.empty() || !beacons_in_play_) return;
  std::vector<char> trying(held_geoms_.size(), 0);
  bool any = false;
  for (size_t b = 0; b < held_geoms_.size(); ++b) {
    const bool stands = beacon_moves_[b] == BeaconMove::kStop;
    if (!stands && beacon_held_[b]) SetBeaconHeld(static_cast<int>(b), false);
    if (stands && !beacon_held_[b]) {
      SetBeaconHeld(static_cast<int>(b), true);
      trying[b] = 1;
      any = true;
    }
  }
  if (!any) return;
  // The poses after the last step (mjData's geom poses are those before it); the next step
  // computes the same again, so this changes nothing else.
  mj_kinematics(m_, d_);
  mj_collision(m_, d_);
  std::vector<char> overlaps(held_geoms_.size(), 0);
  for (int c = 0; c < d_->ncon; ++c) {
    const int g1 = d_->contact[c].geom1, g2 = d_->contact[c].geom2;
    for (const auto& [mine, other] : {std::pair{g1, g2}, std::pair{g2, g1}}) {
      const int b = geom_beacon_[mine];
      if (b >= 0 && m_->body_weldid[m_->geom_bodyid[other]] != 0) overlaps[b] = 1;
    }
  }
  bool refused = false;
  for (size_t b = 0; b < held_geoms_.size(); ++b) {
    if (trying[b] && overlaps[b]) {
      SetBeaconHeld(static_cast<int>(b), false);
      refused = true;
    }
  }
  // The contacts in mjData are then those of the bits in force, as after a step.
  if (refused) mj_collision(m_, d_);
}

void World::PinHeldBeacons() {
  for (size_t b = 0; b < beacon_held_.size(); ++b) {
    if (!beacon_held_[b]) continue;
    const RobotSpec& r = config_.beacons[b];
    std::copy(held_qpos_[b].begin(), held_qpos_[b].end(), d_->qpos + r.qpos_adr);
    std::fill(d_->qvel + r.qvel_adr, d_->qvel + r.qvel_adr + 3, 0.0);
  }
}

void World::ApplyBeaconMoves() {
  for (size_t b = 0; b < config_.beacons.size(); ++b) {
    double left = 0, right = 0;
    switch (beacon_moves_[b]) {
      case BeaconMove::kStop:
        break;
      case BeaconMove::kForwards:
        left = right = config_.rules.beacon_speed;
        break;
      case BeaconMove::kBackwards:
        left = right = -config_.rules.beacon_speed;
        break;
      case BeaconMove::kLeft:  // turn on the spot
        left = -0.5 * config_.rules.beacon_speed;
        right = 0.5 * config_.rules.beacon_speed;
        break;
      case BeaconMove::kRight:
        left = 0.5 * config_.rules.beacon_speed;
        right = -0.5 * config_.rules.beacon_speed;
        break;
    }
    beacon_wheels_[b] = {left, right};
  }
}

WorldView World::View() const {
  WorldView v;
  v.time = d_->time;
  v.nest_x = nest_x_;
  v.nest_y = nest_y_;
  v.source_x = source_x_;
  v.source_y = source_y_;
  v.source_present = source_present_;
  for (const auto& b : config_.beacons) {
    v.beacons.push_back(BodyPose(d_, b.body));
    v.beacon_colours.push_back(b.marker_colour);
  }
  for (size_t i = 0; i < config_.robots.size(); ++i) {
    v.robots.push_back(BodyPose(d_, config_.robots[i].body));
    v.robot_priorities.push_back(config_.robots[i].priorities);
    // A puck in the gripper that is still in play: just picked (still `supply` within the
    // source zone) or carried (`taken`); a deposited one pushed into it does not count.
    bool held = false;
    for (size_t p = 0; p < config_.pucks.size() && !held; ++p) {
      held = (puck_state_[p] == PuckState::kTaken || puck_state_[p] == PuckState::kSupply) &&
             PuckInGripper(p, i);
    }
    v.robot_has_puck.push_back(held);
  }
  static const char* const kStateNames[] = {"parked", "supply", "taken", "deposited", "cleared"};
  for (size_t p = 0; p < config_.pucks.size(); ++p) {
    v.pucks.push_back(BodyPose(d_, config_.pucks[p].body));
    v.puck_states.push_back(kStateNames[static_cast<int>(puck_state_[p])]);
  }
  v.deposited = deposited_;
  v.target = target_;
  return v;
}

bool World::PuckInGripper(int puck, int robot) const {
  return !std::isnan(GripperDepth(puck, robot));
}

double World::GripperDepth(int puck, int robot) const {
  // The puck's centre in the robot's frame lies between the gripper cuboids, in front of the
  // chassis.
  const RobotSpec& r = config_.robots[robot];
  const mjtNum* rp = d_->xpos + 3 * r.body;
  const mjtNum* rm = d_->xmat + 9 * r.body;
  const mjtNum* pp = d_->xpos + 3 * config_.pucks[puck].body;
  double dx = pp[0] - rp[0], dy = pp[1] - rp[1];
  double fwd = dx * rm[0] + dy * rm[3];
  double side = dx * rm[1] + dy * rm[4];
  const ExperimentRules& z = config_.rules;
  const bool inside =
      fwd > z.gripper_from && fwd < z.gripper_to && std::fabs(side) < z.gripper_half_width;
  return inside ? fwd : std::nan("");
}

bool World::ClearForRefill(int p, double x, double y) const {
  for (int b = 1; b < m_->nbody; ++b) {
    // Robots and pucks: the bodies that move (not the static scenery, not their parts).
    if (m_->body_parentid[b] != 0 || m_->body_jntnum[b] == 0 || b == config_.pucks[p].body) {
      continue;
    }
    const mjtNum* q = d_->xpos + 3 * b;
    if (std::hypot(q[0] - x, q[1] - y) <= config_.rules.refill_clearance) return false;
  }
  return true;
}

// forager_refill_ring: puck `p` at a random free spot of the ring round the source (uniform
// by area, rejection sampling from the run's seed). False when 200 tries found none free.
bool World::RefillInRing(int p) {
  const SceneConfig& c = config_;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double r0 = c.rules.refill_ring_inner, r1 = c.rules.refill_ring_outer;
  for (int attempt = 0; attempt < 200; ++attempt) {
    const double r = std::sqrt(r0 * r0 + (r1 * r1 - r0 * r0) * unit(rng_));
    const double a = 2 * M_PI * unit(rng_);
    const double x = source_x_ + r * std::cos(a), y = source_y_ + r * std::sin(a);
    const bool clear = std::fabs(x) < arena_half_x_ - c.rules.refill_clearance &&
                       std::fabs(y) < arena_half_y_ - c.rules.refill_clearance &&
                       ClearForRefill(p, x, y);
    if (clear) {
      PlaceSupplyPuck(p, x, y);
      return true;
    }
  }
  return false;
}

void World::PlaceSupplyPuck(int next, double x, double y) {
  WakePuck(next);
  const PuckSpec& p = config_.pucks[next];
  if (p.qpos_adr < 0) return;  // dormant and could not be woken (stderr says why)
  mjtNum* qpos = d_->qpos + p.qpos_adr;
  qpos[0] = x;
  qpos[1] = y;
  qpos[2] = 0;
  for (int k = 0; k < 3; ++k) d_->qvel[p.qvel_adr + k] = 0;
  m_->geom_contype[p.contact_geom] = puck_contact_bits_[next][0];
  m_->geom_conaffinity[p.contact_geom] = puck_contact_bits_[next][1];
  puck_state_[next] = PuckState::kSupply;
  puck_holder_[next] = -1;
  puck_seated_[next] = 0;
  ++refills_;
  mj_kinematics(m_, d_);  // the next refill's check sees this puck where it now lies
}

void World::RefillSource() {
  const SceneConfig& c = config_;
  auto count = [&](PuckState s) {
    return static_cast<int>(std::count(puck_state_.begin(), puck_state_.end(), s));
  };
  // "Another puck simply takes its place" (thesis 5.3.1.1): a parked puck goes to a place of
  // the scene's first supply pucks once nothing lies near it (a robot standing there, the puck
  // just taken still in its gripper); until then the refill waits.
  while (count(PuckState::kSupply) < c.rules.pucks_at_source &&
         taken_ + count(PuckState::kSupply) < c.rules.pucks_total) {
    // The next parked puck, in name order.
    int next = -1;
    for (size_t p = 0; p < puck_state_.size(); ++p) {
      if (puck_state_[p] == PuckState::kParked) {
        next = static_cast<int>(p);
        break;
      }
    }
    if (next < 0) return;
    WakePuck(next);
    if (c.pucks[next].qpos_adr < 0) return;  // dormant and could not be woken (stderr says why)
    if (c.rules.refill_ring_outer > 0) {
      if (!RefillInRing(next)) return;
      continue;
    }
    int slot = -1;
    for (size_t k = 0; k < supply_slots_.size() && slot < 0; ++k) {
      if (ClearForRefill(next, supply_slots_[k][0], supply_slots_[k][1])) {
        slot = static_cast<int>(k);
      }
    }
    if (slot < 0) return;
    PlaceSupplyPuck(next, supply_slots_[slot][0], supply_slots_[slot][1]);
  }
}

void World::HoldAtParking(int p) {
  const PuckSpec& ps = config_.pucks[p];
  if (ps.qpos_adr < 0) return;  // dormant: fixed where it is parked
  std::copy(parked_qpos_[p].begin(), parked_qpos_[p].end(), d_->qpos + ps.qpos_adr);
  std::fill(d_->qvel + ps.qvel_adr, d_->qvel + ps.qvel_adr + 3, 0.0);
}

void World::PinParked() {
  for (size_t p = 0; p < puck_state_.size(); ++p) {
    if (puck_state_[p] == PuckState::kParked || puck_state_[p] == PuckState::kCleared) {
      HoldAtParking(static_cast<int>(p));
    }
  }
}

void World::InitDormancy() {
  const int n = static_cast<int>(config_.pucks.size());
  awake_ = n;
  if (!options_.dormant_pucks || n == 0) return;
  // The pucks must be the scene's last dofs, in order, three each.
  nonpuck_nv_ = m_->nv - 3 * n;
  const int nonpuck_nq = m_->nq - 3 * n;
  for (int p = 0; p < n; ++p) {
    if (config_.pucks[p].qvel_adr != nonpuck_nv_ + 3 * p ||
        config_.pucks[p].qpos_adr != nonpuck_nq + 3 * p) {
      wake_error_ = "the pucks' joints are not the scene's last, in the pucks' order";
      return;
    }
  }
  // The text the host compiled; SetAwake checks that what it compiles is the host's model.
  if (!options_.scene_xml.empty()) {
    scene_text_ = options_.scene_xml;
  } else if (!ReadTextFile(options_.scene_path, &scene_text_, &wake_error_, "scene")) {
    return;
  }
  inertia_nv_ = m_->stat.meaninertia * m_->nv;
  dormancy_ = true;
  std::string error;
  // Awake: every puck in play, and any parked one not on its reference pose at rest (a
  // dormant puck's body stands where the scene puts it).
  int k = 0;
  for (int p = 0; p < n; ++p) {
    const PuckSpec& ps = config_.pucks[p];
    const bool at_reference =
        std::equal(parked_qpos_[p].begin(), parked_qpos_[p].end(), m_->qpos0 + ps.qpos_adr) &&
        std::equal(parked_qpos_[p].begin(), parked_qpos_[p].end(), d_->qpos + ps.qpos_adr);
    if (puck_state_[p] != PuckState::kParked || !at_reference) k = p + 1;
  }
  if (!SetAwake(k, &error)) wake_error_ = error;
}

bool World::SetAwake(int k, std::string* error) {
  const int n = static_cast<int>(config_.pucks.size());
  if (!dormancy_) return true;
  // As many more as keep the dof count a multiple of 4: MuJoCo's dot products sum four
  // interleaved partial sums and a tail, and with a tail of other terms than the full model's
  // the sums, and so the runs, would differ in the last bits.
  int awake = std::min(std::max(k, 0), n);
  while (awake < n && (nonpuck_nv_ + 3 * awake) % 4 != 0) ++awake;
  if (awake == awake_) return true;
  std::string xml = scene_text_;
  if (awake < n && !WithoutPuckJoints(scene_text_, m_, config_.pucks, awake, &xml)) {
    *error = options_.scene_path + ": its pucks' bodies are not laid out as " +
             "<body name=...> with three <joint .../> each, so they cannot be made dormant";
    dormancy_ = false;
    return false;
  }
  ModelPtr next = CompileAs(options_.scene_path, xml, error);
  if (!next) {
    dormancy_ = false;
    return false;
  }
  if (next->nv != nonpuck_nv_ + 3 * awake || next->nbody != m_->nbody || next->ngeom != m_->ngeom ||
      next->nsite != m_->nsite || next->ncam != m_->ncam || next->nlight != m_->nlight ||
      next->nu != m_->nu || next->na != m_->na || next->nmocap != m_->nmocap ||
      next->nconmax != m_->nconmax || next->njmax != m_->njmax ||
      next->nuserdata != m_->nuserdata || next->nsensordata != m_->nsensordata ||
      std::memcmp(next->body_pos, m_->body_pos, sizeof(mjtNum) * 3 * m_->nbody) != 0 ||
      std::memcmp(next->geom_size, m_->geom_size, sizeof(mjtNum) * 3 * m_->ngeom) != 0 ||
      std::memcmp(next->qpos0, m_->qpos0, sizeof(mjtNum) * std::min(next->nq, m_->nq)) != 0 ||
      std::memcmp(next->dof_damping, m_->dof_damping,
                  sizeof(mjtNum) * std::min(next->nv, m_->nv)) != 0) {
    *error = options_.scene_path + ": its text without the joints of pucks " +
             std::to_string(awake) + " on does not compile to the model run with fewer dofs";
    dormancy_ = false;
    return false;
  }
  CopyModelEdits(m_, next.get());
  // The solver compares its cost and gradient, divided by meaninertia * nv, with its
  // tolerances: the same product as the full model's keeps its decisions the same.
  double inertia = inertia_nv_ / next->nv;
  for (int i = 0; i < 64 && inertia * next->nv != inertia_nv_; ++i) {
    inertia = std::nextafter(inertia, inertia * next->nv < inertia_nv_ ? 1e300 : -1e300);
  }
  next->stat.meaninertia = inertia;
  DataPtr data(mj_makeData(next.get()));
  CopyData(m_, d_, next.get(), data.get());
  // The host's structs take the new contents; the old ones go with `next` and `data`.
  std::swap(*m_, *next);
  std::swap(*d_, *data);
  awake_ = awake;
  for (int p = 0; p < n; ++p) {
    PuckSpec& ps = config_.pucks[p];
    if (p >= awake) {
      ps.qpos_adr = ps.qvel_adr = -1;
      continue;
    }
    const int j = mj_name2id(m_, mjOBJ_JOINT, (ps.name + "_x").c_str());
    ps.qpos_adr = m_->jnt_qposadr[j];
    ps.qvel_adr = m_->jnt_dofadr[j];
  }
  return true;
}

void World::WakePuck(int puck) {
  if (!dormancy_ || puck < awake_) return;
  std::string error;
  if (SetAwake(puck + 1, &error)) return;
  // Carry on with every puck awake.
  std::fprintf(stderr, "forager: %s; every puck keeps its joints from here on\n", error.c_str());
  wake_error_ = error;
  dormancy_ = true;
  const int n = static_cast<int>(config_.pucks.size());
  if (!SetAwake(n, &error)) wake_error_ += "; " + error;
  dormancy_ = false;
}

void World::RemoveSource() {
  // The source marker leaves the arena: moved far below the floor, so no camera sees it.
  source_marker_z_ = m_->geom_pos[3 * config_.source_geom + 2];
  m_->geom_pos[3 * config_.source_geom + 2] = -10;
  source_present_ = false;
}

void World::RestoreSource() {
  m_->geom_pos[3 * config_.source_geom + 2] = source_marker_z_;
  source_present_ = true;
}

void World::UpdatePucks() {
  const SceneConfig& c = config_;
  // Who holds a puck: a deposit is credited to the robot whose gripper region it was in last
  // (the highest-numbered one, when several); seated, for the returned pucks' why: the puck
  // nearest the prop of those in a gripper region, if its disc lies wholly inside the region
  // (not a free puck brushed by the gripper's tips).
  for (size_t r = 0; r < c.robots.size(); ++r) {
    int nearest = -1;
    double nearest_depth = 0;
    for (size_t p = 0; p < c.pucks.size(); ++p) {
      if (puck_state_[p] != PuckState::kSupply && puck_state_[p] != PuckState::kTaken) continue;
      const double depth = GripperDepth(p, r);
      if (std::isnan(depth)) continue;
      puck_holder_[p] = static_cast<int>(r);
      if (nearest < 0 || depth < nearest_depth)
        nearest = static_cast<int>(p), nearest_depth = depth;
    }
    if (nearest >= 0 &&
        nearest_depth + m_->geom_size[3 * c.pucks[nearest].geom] < c.rules.gripper_to) {
      puck_seated_[nearest] = 1;
    }
  }
  for (size_t p = 0; p < c.pucks.size(); ++p) {
    const mjtNum* pos = d_->xpos + 3 * c.pucks[p].body;
    if (puck_state_[p] == PuckState::kSupply) {
      // Taken once it has left the supply zone.
      if (std::hypot(pos[0] - source_x_, pos[1] - source_y_) > c.rules.source_radius) {
        puck_state_[p] = PuckState::kTaken;
        ++taken_;
      }
    } else if (puck_state_[p] == PuckState::kTaken) {
      // Deposited once it rests in the nest zone, in no gripper.
      const mjtNum* v = d_->qvel + c.pucks[p].qvel_adr;
      bool resting = std::hypot(v[0], v[1]) < c.rules.rest_speed;
      bool in_nest = std::hypot(pos[0] - nest_x_, pos[1] - nest_y_) < c.rules.nest_radius;
      bool held = false;
      for (size_t r = 0; r < c.robots.size() && !held; ++r) held = PuckInGripper(p, r);
      if (resting && in_nest && !held) {
        if (puck_rest_since_[p] < 0) puck_rest_since_[p] = d_->time;
        if (d_->time - puck_rest_since_[p] >= c.rules.deposit_rest) {
          puck_state_[p] = PuckState::kDeposited;
          puck_deposited_at_[p] = d_->time;
          ++deposited_;
          // Credited to the robot that last held it; one pushed in without ever being held, to
          // the robot nearest to it.
          int credit = puck_holder_[p];
          double nearest = 1e30;
          for (size_t r = 0; r < c.robots.size() && puck_holder_[p] < 0; ++r) {
            const mjtNum* q = d_->xpos + 3 * c.robots[r].body;
            const double dist = std::hypot(q[0] - pos[0], q[1] - pos[1]);
            if (dist < nearest) nearest = dist, credit = static_cast<int>(r);
          }
          WriteWorldEvent(credit, Event::kPuckDeposited, c.pucks[p].name);
          if (!late_ && deposited_ >= late_from_deposits()) {
            late_ = true;
            timing_at_late_ = timing_;
          }
        }
      } else {
        puck_rest_since_[p] = -1;
      }
    }
  }
  ReturnIdlePucks();
  ClearDepositedPucks();
  // A puck returned after the source ran out puts the source back, with its marker.
  if (!source_present_ && taken_ < c.rules.pucks_total) RestoreSource();
  RefillSource();
  if (source_present_ && taken_ >= c.rules.pucks_total) RemoveSource();
}

void World::ClearDepositedPucks() {
  const SceneConfig& c = config_;
  if (!(c.rules.nest_clear_after > 0)) return;
  for (size_t p = 0; p < c.pucks.size(); ++p) {
    if (puck_state_[p] != PuckState::kDeposited) continue;
    if (d_->time - puck_deposited_at_[p] < c.rules.nest_clear_after) continue;
    bool held = false;
    for (size_t r = 0; r < c.robots.size() && !held; ++r) held = PuckInGripper(p, r);
    if (held) continue;  // pushed into a gripper again: cleared once it lies free
    // Out of the arena and the physics, pinned on its parking pose; never laid out again.
    puck_state_[p] = PuckState::kCleared;
    const PuckSpec& ps = c.pucks[p];
    HoldAtParking(static_cast<int>(p));
    m_->geom_contype[ps.contact_geom] = 0;
    m_->geom_conaffinity[ps.contact_geom] = 0;
  }
}

void World::ReturnIdlePucks() {
  const SceneConfig& c = config_;
  for (size_t p = 0; p < c.pucks.size(); ++p) {
    const PuckState state = puck_state_[p];
    if (state != PuckState::kTaken && state != PuckState::kSupply) {
      puck_idle_since_[p] = -1;
      continue;
    }
    const mjtNum* pos = d_->xpos + 3 * c.pucks[p].body;
    const mjtNum* v = d_->qvel + c.pucks[p].qvel_adr;
    bool idle = std::hypot(v[0], v[1]) < c.rules.rest_speed;
    for (size_t r = 0; r < c.robots.size() && idle; ++r) idle = !PuckInGripper(p, r);
    if (idle && state == PuckState::kTaken) {
      idle = std::hypot(pos[0] - nest_x_, pos[1] - nest_y_) >= c.rules.nest_radius;
    } else if (idle) {
      idle = std::fabs(pos[0]) > arena_half_x_ - c.rules.stuck_at_wall ||
             std::fabs(pos[1]) > arena_half_y_ - c.rules.stuck_at_wall;
    }
    if (!idle) {
      puck_idle_since_[p] = -1;
      continue;
    }
    if (puck_idle_since_[p] < 0) puck_idle_since_[p] = d_->time;
    if (d_->time - puck_idle_since_[p] < c.rules.return_after) continue;
    // Back to its parking spot, out of the physics, to be laid out again by RefillSource.
    if (state == PuckState::kTaken) {
      --taken_;
      ++returned_dropped_;
      returned_dropped_held_ += puck_seated_[p] ? 1 : 0;
    } else {
      ++returned_stuck_;
    }
    puck_state_[p] = PuckState::kParked;
    puck_seated_[p] = 0;
    puck_idle_since_[p] = -1;
    puck_rest_since_[p] = -1;
    const PuckSpec& ps = c.pucks[p];
    HoldAtParking(static_cast<int>(p));
    m_->geom_contype[ps.contact_geom] = 0;
    m_->geom_conaffinity[ps.contact_geom] = 0;
  }
}

void World::WriteEvents(int robot, const forager_command& cmd) {
  for (int k = 0; k < cmd.num_events && k < FORAGER_MAX_EVENTS_PER_STEP; ++k) {
    const forager_event& e = cmd.events[k];
    if (observer_) observer_(robot, e);
    if (events_ == nullptr) continue;
    // Every cell RFC 4180-quoted when it must be: the detail is the controller's own text.
    std::string detail(e.detail, strnlen(e.detail, FORAGER_EVENT_DETAIL_SIZE));
    std::fprintf(events_, "%.3f,%s,%s,%s\n", e.time_s, CsvCell(config_.robots[robot].name).c_str(),
                 CsvCell(library_->EventName(e.kind)).c_str(), CsvCell(detail).c_str());
    ++events_written_;
  }
}

void World::WriteWorldEvent(int robot, Event event, const std::string& detail) {
  forager_event e{};
  e.time_s = d_->time;
  e.kind = static_cast<int32_t>(event);
  std::snprintf(e.detail, sizeof(e.detail), "%s", detail.c_str());
  if (observer_) observer_(robot, e);
  if (events_ == nullptr) return;
  std::fprintf(events_, "%.3f,%s,%s,%s\n", e.time_s, CsvCell(config_.robots[robot].name).c_str(),
               EventName(e.kind), CsvCell(detail).c_str());
  ++events_written_;
}

bool World::ControlTick(std::string* error) {
  auto t0 = Clock::now();
  // World rules first, so that controllers see the refilled source.
  UpdatePucks();
  if (operator_ && beacons_in_play_) {
    std::vector<BeaconKey> keys;
    operator_->Update(View(), &keys);
    for (const auto& k : keys) CommandBeacon(k.beacon, k.move);
    WriteOperatorNotes();  // taken every tick, logged or not, so that none pile up
  }
  ApplyBeaconMoves();
  timing_.rules_ms += MsSince(t0);

  // Render every robot's image once.
  if (renderer_) {
    if (!renderer_->Render(m_, d_, error)) return false;
    const RenderTiming& rt = renderer_->last_timing();
    timing_.scene_update_ms += rt.scene_update_ms;
    timing_.render_ms += rt.render_ms;
    timing_.readback_ms += rt.readback_ms;
    timing_.resample_ms += rt.resample_ms;
  }
  if (sensor_) {
    sensor_->Sense(m_, d_);
    timing_.sense_ms += sensor_->last_ms();
  }
  if (pixy_) {
    if (!pixy_->Sense(m_, d_, error)) return false;
    timing_.pixy_ms += pixy_->last_ms();
  }

  // Sense, control, act, per robot.
  for (size_t i = 0; i < controllers_.size(); ++i) {
    forager_observation obs;
    ios_[i]->Read(&obs);
    forager_command cmd{};
    auto tc = Clock::now();
    if (!controllers_[i]->Step(obs, &cmd, error)) {
      *error = "controller of " + config_.robots[i].name + ": " + *error;
      return false;
    }
    timing_.controller_ms += MsSince(tc);
    ios_[i]->Write(cmd);
    auto tl = Clock::now();
    WriteEvents(static_cast<int>(i), cmd);
    timing_.logging_ms += MsSince(tl);
  }
  // Last, so that this tick's images and rules saw the poses every tick sees.
  auto th = Clock::now();
  UpdateHeldBeacons();
  timing_.rules_ms += MsSince(th);
  auto tl = Clock::now();
  if (!CheckLog(error)) return false;
  timing_.logging_ms += MsSince(tl);
  ++timing_.ticks;
  return true;
}

void World::WriteOperatorNotes() {
  std::vector<OperatorNote> notes;
  operator_->TakeNotes(&notes);
  if (operator_log_ == nullptr) return;
  for (const OperatorNote& n : notes) {
    const bool beacon = n.beacon >= 0 && n.beacon < static_cast<int>(config_.beacons.size());
    const bool robot = n.robot >= 0 && n.robot < static_cast<int>(config_.robots.size());
    std::fprintf(
        operator_log_, "%.3f,%s,%s,%s,%s\n", n.time_s,
        beacon ? CsvCell(config_.beacons[n.beacon].name).c_str() : "", CsvCell(n.decision).c_str(),
        robot ? CsvCell(config_.robots[n.robot].name).c_str() : "", CsvCell(n.detail).c_str());
  }
}

bool World::CheckLog(std::string* error) {
  if (!log_error_.empty()) return false;
  if (events_ != nullptr && (std::fflush(events_) != 0 || std::ferror(events_) != 0)) {
    log_error_ = "cannot write event log " + options_.events_path + ": " + std::strerror(errno);
  } else if (operator_log_ != nullptr &&
             (std::fflush(operator_log_) != 0 || std::ferror(operator_log_) != 0)) {
    log_error_ =
        "cannot write operator log " + options_.operator_log_path + ": " + std::strerror(errno);
  }
  if (log_error_.empty()) return true;
  *error = log_error_;
  return false;
}

std::string World::renderer_description() const {
  if (sensor_) return "none (geometric perception)";
  if (!renderer_) return "none";
  // Which renderer drew the faces: the batched one, or mjr_render and why.
  std::string faces = "faces batched";
  if (!renderer_->batched()) {
    faces = "faces by mjr_render" +
            (renderer_->batched_note().empty() ? "" : " (" + renderer_->batched_note() + ")");
  } else if (!renderer_->batched_fallback().empty()) {
    faces = "faces by mjr_render (" + renderer_->batched_fallback() + ")";
  }
  return renderer_->context_description() + "; " + faces;
}

bool World::ControlIfDue(std::string* error) {
  if (d_->time + 1e-9 >= next_tick_) {
    if (!ControlTick(error)) return false;
    next_tick_ += tick_period_;
  }
  ApplyDrives();
  return true;
}

void World::ApplyDrives() {
  for (size_t i = 0; i < config_.robots.size(); ++i) {
    ApplyDrive(m_, d_, config_.robots[i].drive, wheels_[i][0], wheels_[i][1]);
  }
  for (size_t b = 0; b < config_.beacons.size(); ++b) {
    ApplyDrive(m_, d_, config_.beacons[b].drive, beacon_wheels_[b][0], beacon_wheels_[b][1]);
  }
}

bool World::Step(std::string* error) {
  if (!ControlIfDue(error)) return false;
  auto t0 = Clock::now();
  mj_step(m_, d_);
  PinParked();
  PinHeldBeacons();
  timing_.physics_ms += MsSince(t0);
  ++timing_.physics_steps;
  if (d_->warning[mjWARN_BADQACC].number > 0) {
    *error = options_.scene_path + ": physics became unstable at t=" + std::to_string(d_->time);
    return false;
  }
  return true;
}

void World::Finish() {
  if (finished_) return;
  finished_ = true;
  for (size_t i = 0; i < controllers_.size(); ++i) {
    forager_command cmd{};
    controllers_[i]->Finish(d_->time, &cmd);
    ios_[i]->Stop();
    WriteEvents(static_cast<int>(i), cmd);
  }
  std::string error;
  CheckLog(&error);
  if (events_ != nullptr) {
    if (std::fclose(events_) != 0 && log_error_.empty()) {
      log_error_ = "cannot write event log " + options_.events_path + ": " + std::strerror(errno);
    }
    events_ = nullptr;
  }
  if (operator_log_ != nullptr) {
    if (std::fclose(operator_log_) != 0 && log_error_.empty()) {
      log_error_ =
          "cannot write operator log " + options_.operator_log_path + ": " + std::strerror(errno);
    }
    operator_log_ = nullptr;
  }
}

}  // namespace forager
