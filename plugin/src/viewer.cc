#include "forager/viewer.h"

#include <EGL/egl.h>
#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "forager/atomic_file.h"
#include "forager/keyboard_operator.h"
#include "forager/mujoco_util.h"
#include "forager/operator.h"
#include "forager/run_record.h"
#include "forager/world.h"

namespace forager {
namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

void OnGlfwError(int code, const char* text) {
  std::fprintf(stderr, "forager view: GLFW error 0x%x: %s\n", code, text);
}

// Releases whatever EGL context is current on this thread (the robots' cameras' context, which
// SphericalRenderer::Render makes current). GLVND lets a thread have one window system's context
// current at a time, so this must precede making the window's GLX context current.
void ReleaseEgl() {
  if (eglGetCurrentContext() != EGL_NO_CONTEXT) {
    eglMakeCurrent(eglGetCurrentDisplay(), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
}

// The longest wall time spent advancing the simulation per frame, s: beyond it the viewer
// draws and lets the simulation fall behind real time rather than freezing the window.
constexpr double kStepBudgetS = 1.0 / 30;
constexpr double kMinSpeed = 1.0 / 16, kMaxSpeed = 64;
constexpr int kMaxSceneGeoms = 4000;

// Beacon 1 and 2 as the thesis numbers them are beacons 0 and 1 of beacon_keys.h.
std::string BeaconLabel(int b) { return "beacon " + std::to_string(b + 1); }

std::string KeyList(int beacon) {
  std::string s;
  for (int mv = 0; mv < 5; ++mv) {
    auto k = KeyFor(beacon, static_cast<BeaconMove>(mv));
    if (k) s += KeyLabel(*k) + " ";
  }
  return s;
}

// The timeline character of a GLFW key that may drive a beacon (beacon_keys.h), or 0: letters
// as themselves; beacon 2 on the keypad and beacon 3 on the arrow keys and End, by move (stop,
// forwards, left, backwards, right), their characters from KeyFor.
char BeaconKeyChar(int key) {
  if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z) return static_cast<char>('a' + (key - GLFW_KEY_A));
  static const int kKeys[2][5] = {
      {GLFW_KEY_KP_5, GLFW_KEY_KP_8, GLFW_KEY_KP_4, GLFW_KEY_KP_2, GLFW_KEY_KP_6},
      {GLFW_KEY_END, GLFW_KEY_UP, GLFW_KEY_LEFT, GLFW_KEY_DOWN, GLFW_KEY_RIGHT}};
  for (int b = 0; b < 2; ++b) {
    for (int mv = 0; mv < 5; ++mv) {
      if (kKeys[b][mv] == key) return *KeyFor(2 + b, static_cast<BeaconMove>(mv));
    }
  }
  return 0;
}

// Outline colours for the inset's detections, by colour name (RGB).
cv::Scalar DetectionColour(const std::string& name) {
  static const std::map<std::string, cv::Scalar> kColours = {
      {"puck", {255, 255, 255}}, {"red", {255, 255, 255}},   {"nest", {255, 0, 255}},
      {"yellow", {255, 0, 255}}, {"source", {255, 255, 0}},  {"purple", {255, 255, 0}},
      {"green", {255, 0, 0}},    {"cyan", {255, 128, 0}},    {"blue", {255, 255, 255}},
      {"obstacle", {0, 0, 0}},   {"robot", {255, 255, 255}},
  };
  auto it = kColours.find(name);
  return it != kColours.end() ? it->second : cv::Scalar(255, 255, 255);
}

class Viewer {
 public:
  explicit Viewer(const ViewerOptions& o) : o_(o), speed_(o.speed), paused_(o.paused) {}
  ~Viewer();
  ViewerStatus Run(std::string* error);

 private:
  static Viewer* Self(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }
  ViewerStatus Setup(std::string* error);
  void OnKey(int key, int action, int mods);
  void OnMouseButton();
  void OnCursor(double x, double y);
  void OnScroll(double dy);
  void ResetCamera();
  int NumRobots() const { return static_cast<int>(world_->config().robots.size()); }
  bool Advance(double wall_dt, std::string* error);
  bool CheckEnd();
  void RefreshRobotInfo();
  void Draw();
  void HideParked();
  void LabelBodies();
  void DrawOverlay(const mjrRect& viewport);
  void DrawInset(const mjrRect& viewport);
  bool WriteScreenshot(const mjrRect& viewport, std::string* error);
  void Finish(const std::string& failure);
  std::string ReplayCommand() const;

  ViewerOptions o_;
  ModelPtr m_;
  DataPtr d_;
  // The results folder (run_record.h), declared before world_ so that it outlives the world's
  // open event log; run_ is its run.json.
  std::unique_ptr<ResultsDir> out_;
  nlohmann::ordered_json run_;
  Clock::time_point wall0_;
  std::unique_ptr<World> world_;
  KeyboardOperator* keyboard_ = nullptr;  // owned by world_
  std::string inner_spec_ = "none";
  std::unique_ptr<TimelineRecorder> recorder_;
  bool glfw_ = false;
  GLFWwindow* window_ = nullptr;
  mjvCamera cam_;
  mjvOption opt_;
  mjvScene scn_;
  mjrContext con_;
  bool scene_made_ = false;
  bool context_made_ = false;

  // Mouse.
  bool left_ = false, right_ = false, middle_ = false;
  double last_x_ = 0, last_y_ = 0;

  // Viewer state (wall-clock side only; none of it reaches the simulation).
  double speed_;
  double saved_speed_ = 1;
  bool paused_;
  bool help_ = false;
  bool inset_ = true;
  int labels_ = 0;  // 0: name and behaviour, 1: name only, 2: none
  int robot_ = 0;
  double sim_target_ = 0;
  bool ended_ = false;
  bool finished_ = false;
  std::string end_reason_;
  std::string last_key_ = "-";

  // Per camera robot: the label of its last event, the beacon it follows, whether it holds a
  // puck; and the percept of the inset's robot (from World::Describe).
  std::vector<std::string> last_event_;
  std::vector<std::string> following_;
  std::vector<std::string> behaviour_;
  nlohmann::json inset_percept_;
  int info_tick_ = -1;
  int info_robot_ = -1;
};

Viewer::~Viewer() {
  if (window_ != nullptr) {
    ReleaseEgl();
    glfwMakeContextCurrent(window_);
    if (context_made_) mjr_freeContext(&con_);
    glfwMakeContextCurrent(nullptr);
  }
  if (scene_made_) mjv_freeScene(&scn_);
  // The World (and its EGL context) goes before GLFW.
  world_.reset();
  if (window_ != nullptr) glfwDestroyWindow(window_);
  if (glfw_) glfwTerminate();
}

ViewerStatus Viewer::Setup(std::string* error) {
  InstallMujocoHandlers();
  m_ = LoadModel(o_.scene, error);
  if (!m_) return ViewerStatus::kBadInput;
  d_.reset(mj_makeData(m_.get()));

  // Fail on a missing display before anything is written.
  glfwSetErrorCallback(OnGlfwError);
  if (!glfwInit()) {
    const char* display = std::getenv("DISPLAY");
    *error = std::string("cannot open a window (glfwInit failed; DISPLAY=") +
             (display ? display : "unset") + "): the viewer needs an X display, e.g. Xvfb";
    return ViewerStatus::kFailed;
  }
  glfw_ = true;

  // The experiment, started exactly as `forager run` starts it, into the same kind of results
  // folder (staged in DIR/.partial/ until it ends; a refused start leaves DIR as it was).
  out_ = ResultsDir::Open("--out", o_.out, error);
  if (!out_) return ViewerStatus::kBadInput;
  WorldOptions options;
  options.scene_path = o_.scene;
  options.seed = o_.seed;
  options.pucks_to_forage = o_.pucks;
  options.nest_clear_after = o_.nest_clear_after;
  options.approach = o_.approach;
  options.scene_set = o_.scene_set;
  options.perception = o_.perception;
  options.controller_path = o_.controller;
  options.events_path = out_->Staged("events.csv");
  options.operator_log_path = out_->Staged("operator.csv");
  world_ = World::Create(m_.get(), d_.get(), options, error);
  if (!world_) return ViewerStatus::kBadInput;
  ReleaseEgl();

  if (NumRobots() > 0 && (o_.robot < 0 || o_.robot >= NumRobots())) {
    *error = "--robot: expected 0.." + std::to_string(NumRobots() - 1) + ", found " +
             std::to_string(o_.robot);
    return ViewerStatus::kBadInput;
  }
  robot_ = o_.robot;

  // Beacons: the keyboard, over an optional inner operator (as run.cc picks it).
  inner_spec_ = o_.op.empty() ? "none" : o_.op;
  if (world_->config().beacons.empty()) inner_spec_ = "none";
  std::unique_ptr<BeaconOperator> inner = MakeOperator(inner_spec_, *world_, error);
  if (!inner && !error->empty()) {
    *error = "--operator: " + *error;
    return ViewerStatus::kBadInput;
  }
  auto keyboard = std::make_unique<KeyboardOperator>(std::move(inner));
  keyboard_ = keyboard.get();
  if (!o_.record.empty() && static_cast<int>(world_->config().beacons.size()) > kKeyedBeacons) {
    *error = "--record: " + o_.scene + " has " + std::to_string(world_->config().beacons.size()) +
             " beacons; keys (beacon_keys.h), and so timelines, exist for the first " +
             std::to_string(kKeyedBeacons) + " only";
    return ViewerStatus::kBadInput;
  }
  if (!o_.record.empty()) {
    recorder_ = TimelineRecorder::Open(o_.record, error);
    if (!recorder_) {
      *error = "--record: " + *error;
      return ViewerStatus::kBadInput;
    }
    recorder_->Comment("recorded by forager view " + o_.scene + " --seed " +
                       std::to_string(o_.seed));
  }
  keyboard_->SetAppliedHook([this](const KeyEvent& e, const BeaconKey* k, bool from_keyboard) {
    if (recorder_) recorder_->Write(e);
    if (k && from_keyboard) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "%c: %s %s (t=%.1f s)", e.key, BeaconLabel(k->beacon).c_str(),
                    BeaconMoveName(k->move), e.time_s);
      last_key_ = buf;
    }
    if (o_.trace) {
      std::printf("key %.9f %c %s", e.time_s, e.key, e.press ? "press" : "release");
      if (k) std::printf(" beacon %d %s", k->beacon, BeaconMoveName(k->move));
      std::printf("\n");
      std::fflush(stdout);
    }
  });
  if (o_.trace) {
    keyboard_->SetTickHook([](const WorldView& v) {
      std::printf("tick %.9f", v.time);
      for (size_t b = 0; b < v.beacons.size(); ++b) {
        std::printf(" beacon%zu %.6f %.6f %.6f", b, v.beacons[b].x, v.beacons[b].y,
                    v.beacons[b].heading);
      }
      for (size_t r = 0; r < v.robots.size(); ++r) {
        std::printf(" robot%zu %.6f %.6f %.6f", r, v.robots[r].x, v.robots[r].y,
                    v.robots[r].heading);
      }
      std::printf("\n");
      std::fflush(stdout);
    });
  }
  world_->SetOperator(std::move(keyboard));

  last_event_.assign(NumRobots(), "-");
  following_.assign(NumRobots(), "");
  behaviour_.assign(NumRobots(), "-");
  world_->SetEventObserver([this](int robot, const forager_event& e) {
    if (robot < 0 || robot >= static_cast<int>(last_event_.size())) return;
    std::string detail(e.detail, strnlen(e.detail, FORAGER_EVENT_DETAIL_SIZE));
    last_event_[robot] = world_->EventName(e.kind);
    if (!detail.empty()) last_event_[robot] += " " + detail;
  });

  // The window and its own GL context (GLX through GLFW; the EGL context is released above).
  glfwWindowHint(GLFW_SAMPLES, 0);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  std::string title = o_.title.empty() ? "forager view: " + o_.scene : o_.title;
  window_ = glfwCreateWindow(o_.width, o_.height, title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    *error = "cannot create a " + std::to_string(o_.width) + "x" + std::to_string(o_.height) +
             " OpenGL window (glfwCreateWindow failed)";
    return ViewerStatus::kFailed;
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(0);
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
    Self(w)->OnKey(key, action, mods);
  });
  glfwSetMouseButtonCallback(window_,
                             [](GLFWwindow* w, int, int, int) { Self(w)->OnMouseButton(); });
  glfwSetCursorPosCallback(window_,
                           [](GLFWwindow* w, double x, double y) { Self(w)->OnCursor(x, y); });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) { Self(w)->OnScroll(dy); });

  mjv_defaultCamera(&cam_);
  mjv_defaultOption(&opt_);
  mjv_defaultScene(&scn_);
  mjr_defaultContext(&con_);
  mjv_makeScene(m_.get(), &scn_, kMaxSceneGeoms);
  scene_made_ = true;
  mjr_makeContext(m_.get(), &con_, mjFONTSCALE_150);
  context_made_ = true;
  mjr_setBuffer(mjFB_WINDOW, &con_);
  if (con_.currentBuffer != mjFB_WINDOW) {
    *error = "the window's OpenGL context has no default framebuffer (mjr_setBuffer)";
    return ViewerStatus::kFailed;
  }
  ResetCamera();
  sim_target_ = d_->time;
  // run.json, first version (staged): the run is under way. The same record as forager run's,
  // with the viewer's operator and recording.
  RunSpec spec;
  spec.scene = o_.scene;
  spec.seed = o_.seed;
  spec.op = inner_spec_;
  spec.max_time_s = o_.max_time;
  run_ = RunJson(*world_, m_.get(), spec);
  run_["operator"] = inner_spec_ == "none" ? "keyboard" : inner_spec_ + "+keyboard";
  run_["record"] = o_.record;
  if (!WriteFileAtomic(out_->Staged("run.json"), run_.dump(2) + "\n", error)) {
    return ViewerStatus::kFailed;
  }
  wall0_ = Clock::now();
  return ViewerStatus::kOk;
}

void Viewer::ResetCamera() {
  cam_.type = mjCAMERA_FREE;
  for (int k = 0; k < 3; ++k) cam_.lookat[k] = m_->stat.center[k];
  cam_.lookat[2] = 0;
  // The whole floor in view from above and a little to the south: +x (the nest side of the
  // thesis arena) to the right, as the thesis' top views (Figures 5.7, 5.8).
  double fovy = m_->vis.global.fovy * M_PI / 180;
  cam_.distance = std::min(0.8 * m_->stat.extent / std::tan(0.5 * fovy),
                           0.8 * m_->vis.map.zfar * m_->stat.extent);
  cam_.azimuth = 90;
  cam_.elevation = -75;
}

void Viewer::OnKey(int key, int action, int mods) {
  if (action == GLFW_REPEAT) return;  // a held key is one press and one release
  if (char c = BeaconKeyChar(key); c != 0) {
    if (ParseBeaconKey(c)) {
      if (action == GLFW_PRESS) {
        keyboard_->Press(c);
      } else {
        keyboard_->Release(c);
      }
      return;
    }
  }
  if (action != GLFW_PRESS) return;
  int n = NumRobots();
  switch (key) {
    case GLFW_KEY_ESCAPE:
      glfwSetWindowShouldClose(window_, GLFW_TRUE);
      break;
    case GLFW_KEY_SPACE:
      paused_ = !paused_;
      break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
      if (speed_ > 0) speed_ = std::min(kMaxSpeed, speed_ * 2);
      break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
      if (speed_ > 0) speed_ = std::max(kMinSpeed, speed_ / 2);
      break;
    case GLFW_KEY_F:
      if (speed_ > 0) {
        saved_speed_ = speed_;
        speed_ = 0;
      } else {
        speed_ = saved_speed_ > 0 ? saved_speed_ : 1;
      }
      break;
    case GLFW_KEY_F1:
    case GLFW_KEY_H:
      help_ = !help_;
      break;
    case GLFW_KEY_TAB:
      if (n > 0) robot_ = (robot_ + ((mods & GLFW_MOD_SHIFT) ? n - 1 : 1)) % n;
      inset_ = true;
      break;
    case GLFW_KEY_0:
      inset_ = !inset_;
      break;
    case GLFW_KEY_R:
      ResetCamera();
      break;
    case GLFW_KEY_N:
      labels_ = (labels_ + 1) % 3;
      break;
    default:
      if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9 && key - GLFW_KEY_1 < n) {
        robot_ = key - GLFW_KEY_1;
        inset_ = true;
      }
      break;
  }
}

void Viewer::OnMouseButton() {
  left_ = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  right_ = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  middle_ = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
  glfwGetCursorPos(window_, &last_x_, &last_y_);
}

void Viewer::OnCursor(double x, double y) {
  double dx = x - last_x_, dy = y - last_y_;
  last_x_ = x;
  last_y_ = y;
  if (!left_ && !right_ && !middle_) return;
  int width = 0, height = 0;
  glfwGetWindowSize(window_, &width, &height);
  if (height <= 0) return;
  bool shift = glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
               glfwGetKey(window_, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  mjtMouse action;
  if (right_) {
    action = shift ? mjMOUSE_MOVE_H : mjMOUSE_MOVE_V;
  } else if (left_) {
    action = shift ? mjMOUSE_ROTATE_H : mjMOUSE_ROTATE_V;
  } else {
    action = mjMOUSE_ZOOM;
  }
  // The camera only: the viewer never perturbs a body (that would change the experiment).
  mjv_moveCamera(m_.get(), action, dx / height, dy / height, &scn_, &cam_);
}

void Viewer::OnScroll(double dy) {
  mjv_moveCamera(m_.get(), mjMOUSE_ZOOM, 0, -0.05 * dy, &scn_, &cam_);
}

// The same end conditions as `forager run`'s loop, checked after every step.
bool Viewer::CheckEnd() {
  if (ended_) return true;
  if (world_->Done()) {
    ended_ = true;
    end_reason_ = "complete";
  } else if (o_.max_time > 0 && world_->time() >= o_.max_time) {
    ended_ = true;
    end_reason_ = "max time";
  }
  return ended_;
}

bool Viewer::Advance(double wall_dt, std::string* error) {
  if (CheckEnd() || paused_) {
    sim_target_ = d_->time;
    return true;
  }
  if (speed_ > 0) sim_target_ += wall_dt * speed_;
  // The window's context goes away while the World renders the robots' cameras in its own.
  glfwMakeContextCurrent(nullptr);
  auto t0 = Clock::now();
  bool ok = true;
  while (speed_ <= 0 || d_->time < sim_target_) {
    if (!world_->Step(error)) {
      ok = false;
      break;
    }
    if (CheckEnd()) break;
    if (std::chrono::duration<double>(Clock::now() - t0).count() > kStepBudgetS) {
      sim_target_ = d_->time;  // fall behind real time instead of catching up later
      break;
    }
  }
  ReleaseEgl();
  glfwMakeContextCurrent(window_);
  return ok;
}

void Viewer::RefreshRobotInfo() {
  int ticks = world_->timing().ticks;
  if (ticks == info_tick_ && robot_ == info_robot_) return;
  info_tick_ = ticks;
  info_robot_ = robot_;
  for (int i = 0; i < NumRobots(); ++i) {
    try {
      nlohmann::json j = nlohmann::json::parse(world_->Describe(i));
      behaviour_[i] = j.value("behaviour", std::string("-"));
      following_[i] = j.contains("beacon") && j["beacon"].is_string()
                          ? j["beacon"].get<std::string>()
                          : std::string();
      if (j.value("has_puck", false)) behaviour_[i] += ", puck";
      if (i == robot_) inset_percept_ = j.value("percept", nlohmann::json::object());
    } catch (const nlohmann::json::exception&) {
      behaviour_[i] = "?";
      if (i == robot_) inset_percept_ = nlohmann::json::object();
    }
  }
}

// Leaves out what the World parked below the floor (pucks out of play, the removed source).
void Viewer::HideParked() {
  int kept = 0;
  for (int g = 0; g < scn_.ngeom; ++g) {
    if (scn_.geoms[g].pos[2] < -0.2f) continue;
    if (kept != g) scn_.geoms[kept] = scn_.geoms[g];
    ++kept;
  }
  scn_.ngeom = kept;
}

// Labels each robot's and beacon's first geom in the 3D view (mjr_render draws geom labels).
void Viewer::LabelBodies() {
  if (labels_ == 2) return;
  const SceneConfig& c = world_->config();
  std::map<int, std::string> labels;  // root body -> label
  for (int i = 0; i < NumRobots(); ++i) {
    std::string s = c.robots[i].name;
    if (labels_ == 0) s += ": " + behaviour_[i];
    if (labels_ == 0 && !following_[i].empty()) s += " -> " + following_[i];
    labels[m_->body_rootid[c.robots[i].body]] = s;
  }
  for (size_t b = 0; b < c.beacons.size(); ++b) {
    labels[m_->body_rootid[c.beacons[b].body]] =
        BeaconLabel(static_cast<int>(b)) + " (" + c.beacons[b].marker_colour + ")" +
        (labels_ == 0 ? std::string(": ") + BeaconMoveName(keyboard_->latched(static_cast<int>(b)))
                      : std::string());
  }
  std::set<int> done;
  for (int g = 0; g < scn_.ngeom; ++g) {
    mjvGeom& geom = scn_.geoms[g];
    if (geom.objtype != mjOBJ_GEOM || geom.objid < 0) continue;
    int root = m_->body_rootid[m_->geom_bodyid[geom.objid]];
    auto it = labels.find(root);
    if (it == labels.end() || done.count(root)) continue;
    done.insert(root);
    std::snprintf(geom.label, sizeof(geom.label), "%s", it->second.c_str());
  }
}

void Viewer::DrawOverlay(const mjrRect& viewport) {
  const SceneConfig& c = world_->config();
  std::ostringstream titles, values;
  char buf[128];
  std::snprintf(buf, sizeof(buf), "%.1f s (%d:%04.1f)", world_->time(),
                static_cast<int>(world_->time() / 60), std::fmod(world_->time(), 60.0));
  titles << "Sim time\n";
  values << buf << "\n";
  titles << "Speed\n";
  if (ended_) {
    values << "experiment over (" << end_reason_ << ")\n";
  } else if (paused_) {
    values << "paused\n";
  } else if (speed_ <= 0) {
    values << "as fast as possible\n";
  } else {
    std::snprintf(buf, sizeof(buf), "%gx real time", speed_);
    values << buf << "\n";
  }
  titles << "Deposited\n";
  values << world_->deposited() << " / " << world_->target() << " (taken "
         << world_->taken_from_source() << ")\n";
  for (size_t b = 0; b < c.beacons.size(); ++b) {
    titles << BeaconLabel(static_cast<int>(b)) << " (" << c.beacons[b].marker_colour << ")\n";
    values << BeaconMoveName(keyboard_->latched(static_cast<int>(b))) << "   [" << KeyList(b)
           << "]\n";
  }
  if (!c.beacons.empty()) {
    titles << "Last key\n";
    values << last_key_ << "\n";
  }
  if (inner_spec_ != "none") {
    titles << "Operator\n";
    values << inner_spec_ << " + keyboard\n";
  }
  if (recorder_) {
    titles << "Recording\n";
    values << o_.record << " (" << recorder_->rows() << " rows)\n";
  }
  titles << "Help";
  values << "F1 or h";
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, titles.str().c_str(), values.str().c_str(),
              &con_);

  // Each robot's behaviour (its last event) and the beacon it follows.
  std::ostringstream rt, rv;
  rt << "Robot";
  rv << "last event | behaviour | follows";
  for (int i = 0; i < NumRobots(); ++i) {
    rt << "\n" << (i == robot_ && inset_ ? "> " : "") << c.robots[i].name;
    rv << "\n"
       << last_event_[i] << " | " << behaviour_[i] << " | "
       << (following_[i].empty() ? "-" : following_[i]);
  }
  mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, rt.str().c_str(), rv.str().c_str(),
              &con_);

  if (help_) {
    std::ostringstream ht, hv;
    for (int b = 0; b < static_cast<int>(c.beacons.size()) && b < kKeyedBeacons; ++b) {
      for (int mv = 0; mv < 5; ++mv) {
        ht << KeyLabel(*KeyFor(b, static_cast<BeaconMove>(mv))) << "\n";
        hv << BeaconLabel(b) << " " << BeaconMoveName(static_cast<BeaconMove>(mv)) << "\n";
      }
    }
    ht << "Space\n+ / -\nf\n1..9\nTab / Shift+Tab\n0\nLeft drag\nShift+Left drag\n"
          "Right drag\nShift+Right drag\nScroll, middle drag\nr\nn\nF1 or h\nEsc";
    hv << "pause / resume\nfaster / slower\nas fast as possible (toggle)\n"
          "show robot 1..9's camera\nnext / previous robot's camera\ncamera inset on/off\n"
          "orbit (vertical axis)\norbit (horizontal axis)\npan\npan (horizontal plane)\n"
          "zoom\nreset the view\nlabels: full / names / off\nthis help\nquit (the experiment is "
          "finished and saved)";
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, viewport, ht.str().c_str(), hv.str().c_str(),
                &con_);
  }
}

void Viewer::DrawInset(const mjrRect& viewport) {
  if (!inset_ || help_ || NumRobots() == 0 || world_->timing().ticks == 0) return;
  forager_image im = world_->Image(robot_);
  if (im.data == nullptr || im.width <= 0 || im.height <= 0) return;
  cv::Mat img =
      cv::Mat(im.height, im.width, CV_8UC3, const_cast<uint8_t*>(im.data), im.stride).clone();
  // Detections: blob centres with a circle of the blob's area, tags as boxes.
  const nlohmann::json& p = inset_percept_;
  if (p.contains("blobs") && p["blobs"].is_object()) {
    for (auto it = p["blobs"].begin(); it != p["blobs"].end(); ++it) {
      if (!it->is_array()) continue;
      cv::Scalar colour = DetectionColour(it.key());
      for (const auto& b : *it) {
        cv::Point c(static_cast<int>(std::lround(b.value("x", 0.0))),
                    static_cast<int>(std::lround(b.value("y", 0.0))));
        int r = std::max(3, static_cast<int>(std::sqrt(b.value("area", 0.0) / M_PI)) + 2);
        cv::circle(img, c, r, colour, 1, cv::LINE_AA);
        cv::drawMarker(img, c, colour, cv::MARKER_CROSS, 6, 1);
        cv::putText(img, it.key(), c + cv::Point(r + 2, -r), cv::FONT_HERSHEY_PLAIN, 0.8, colour, 1,
                    cv::LINE_AA);
      }
    }
  }
  if (p.contains("tags") && p["tags"].is_array()) {
    for (const auto& t : p["tags"]) {
      double half = 0.5 * t.value("side", 8.0) + 2;
      cv::Point2d c(t.value("x", 0.0), t.value("y", 0.0));
      cv::rectangle(img, cv::Point(static_cast<int>(c.x - half), static_cast<int>(c.y - half)),
                    cv::Point(static_cast<int>(c.x + half), static_cast<int>(c.y + half)),
                    cv::Scalar(255, 0, 255), 1);
      cv::putText(img, "tag " + std::to_string(t.value("id", -1)),
                  cv::Point(static_cast<int>(c.x + half + 2), static_cast<int>(c.y)),
                  cv::FONT_HERSHEY_PLAIN, 0.8, cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
    }
  }
  cv::putText(img, world_->robot_name(robot_) + " camera", cv::Point(4, 14), cv::FONT_HERSHEY_PLAIN,
              1.0, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  // At most 45% of the window's width, never upscaled.
  double scale = std::min(1.0, 0.45 * viewport.width / img.cols);
  if (scale < 1.0) {
    cv::resize(img, img, cv::Size(), scale, scale, cv::INTER_AREA);
  }
  cv::flip(img, img, 0);  // GL's rows run bottom up
  if (!img.isContinuous()) img = img.clone();
  const int margin = 8;
  mjrRect rect = {viewport.width - img.cols - margin, margin, img.cols, img.rows};
  mjrRect border = {rect.left - 2, rect.bottom - 2, rect.width + 4, rect.height + 4};
  mjr_rectangle(border, 1, 1, 1, 1);
  mjr_drawPixels(img.data, nullptr, rect, &con_);
}

void Viewer::Draw() {
  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(window_, &fbw, &fbh);
  mjrRect viewport = {0, 0, fbw, fbh};
  RefreshRobotInfo();
  mjv_updateScene(m_.get(), d_.get(), &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  HideParked();
  LabelBodies();
  mjr_render(viewport, &scn_, &con_);
  DrawInset(viewport);
  DrawOverlay(viewport);
}

bool Viewer::WriteScreenshot(const mjrRect& viewport, std::string* error) {
  std::vector<unsigned char> rgb(static_cast<size_t>(viewport.width) * viewport.height * 3);
  mjr_readPixels(rgb.data(), nullptr, viewport, &con_);
  cv::Mat img(viewport.height, viewport.width, CV_8UC3, rgb.data());
  cv::Mat out;
  cv::flip(img, out, 0);
  cv::cvtColor(out, out, cv::COLOR_RGB2BGR);
  bool ok = false;
  try {
    ok = cv::imwrite(o_.screenshot, out);
  } catch (const cv::Exception& e) {
    *error = "--screenshot: " + std::string(e.what());
    return false;
  }
  if (!ok) *error = "--screenshot: cannot write '" + o_.screenshot + "'";
  return ok;
}

// `word` as one shell word: as it is when it holds only characters no shell treats specially,
// else in single quotes.
std::string ShellWord(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                          "0123456789_.,:/+=@%-") == std::string::npos;
  if (plain) return word;
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string Viewer::ReplayCommand() const {
  char t[64];
  std::snprintf(t, sizeof(t), "%.17g", world_->time());
  std::string cmd = "forager run " + o_.scene + " --seed " + std::to_string(o_.seed);
  if (o_.pucks > 0) cmd += " --pucks " + std::to_string(o_.pucks);
  if (o_.nest_clear_after >= 0) {
    char c[64];
    std::snprintf(c, sizeof(c), "%.17g", o_.nest_clear_after);
    cmd += std::string(" --nest-clear-after ") + c;
  }
  if (!o_.approach.empty()) cmd += " --approach " + o_.approach;
  for (const auto& [key, value] : o_.scene_set) cmd += " --set " + ShellWord(key + "=" + value);
  if (!o_.perception.empty()) cmd += " --perception " + o_.perception;
  if (!o_.controller.empty()) cmd += " --controller " + o_.controller;
  if (!o_.record.empty()) cmd += " --operator timeline:" + o_.record;
  cmd += std::string(" --max-time ") + t;
  return cmd;
}

void Viewer::Finish(const std::string& failure) {
  if (finished_ || !world_) return;
  finished_ = true;
  world_->Finish();
  std::string replay = ReplayCommand();
  if (recorder_) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "session ended at t=%.17g s", world_->time());
    recorder_->Comment(buf);
    recorder_->Comment("replay: " + replay);
  }
  std::string status = !failure.empty() ? "failed" : world_->Done() ? "complete" : "incomplete";
  const double wall = std::chrono::duration<double>(Clock::now() - wall0_).count();
  std::string why = failure.empty() ? world_->log_error() : failure;
  if (!world_->log_error().empty()) status = "failed";
  FinishRunJson(*world_, status, why, g_stop != 0, wall, &run_);
  run_["replay"] = replay;
  // The same results as forager run's: metrics.json from the log, run.json last.
  RunMetrics metrics;
  std::string error;
  if (!world_->log_error().empty()) {
    WriteFailedRun(out_.get(), &run_, why);
    std::fprintf(stderr, "forager view: %s\n", why.c_str());
  } else if (!WriteRunResults(out_.get(), &run_, &metrics, &error)) {
    std::fprintf(stderr, "forager view: %s\n", error.c_str());
  }
  status = run_["status"].get<std::string>();
  std::printf("%s: %s, %d/%d pucks deposited in %.2f min sim time; results in %s/\n",
              o_.scene.c_str(), status.c_str(), world_->deposited(), world_->target(),
              world_->time() / 60, o_.out.c_str());
  if (recorder_) std::printf("replay headless: %s --out DIR\n", replay.c_str());
  std::fflush(stdout);
}

ViewerStatus Viewer::Run(std::string* error) {
  ViewerStatus s = Setup(error);
  if (s != ViewerStatus::kOk) return s;
  auto old_int = std::signal(SIGINT, OnSignal);
  auto old_term = std::signal(SIGTERM, OnSignal);
  auto old_hup = std::signal(SIGHUP, OnSignal);  // a closed terminal ends it as SIGINT does
  auto last = Clock::now();
  std::string failure;
  while (!glfwWindowShouldClose(window_) && !g_stop) {
    if (ended_ || paused_) {
      glfwWaitEventsTimeout(0.05);
    } else {
      glfwPollEvents();
    }
    auto now = Clock::now();
    double wall_dt = std::min(0.25, std::chrono::duration<double>(now - last).count());
    last = now;
    if (!Advance(wall_dt, &failure)) break;
    Draw();
    if (!o_.screenshot.empty() && (world_->time() >= o_.screenshot_after || ended_)) {
      int fbw = 0, fbh = 0;
      glfwGetFramebufferSize(window_, &fbw, &fbh);
      if (!WriteScreenshot({0, 0, fbw, fbh}, &failure)) break;
      std::printf("screenshot %s at t=%.3f s\n", o_.screenshot.c_str(), world_->time());
      break;
    }
    glfwSwapBuffers(window_);
    if (ended_ && !finished_) Finish("");
    if (ended_ && o_.exit_at_end) break;
  }
  Finish(failure);
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  std::signal(SIGHUP, old_hup);
  if (!failure.empty()) {
    *error = failure;
    return ViewerStatus::kFailed;
  }
  return ViewerStatus::kOk;
}

}  // namespace

ViewerStatus RunViewer(const ViewerOptions& options, std::string* error) {
  g_stop = 0;
  Viewer viewer(options);
  return viewer.Run(error);
}

}  // namespace forager
