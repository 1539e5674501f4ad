#include "forager/testing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "forager/install_paths.h"

namespace forager::testing {
namespace {

std::string Fixed(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string PoseText(const Pose2& p) {
  return "(" + Fixed(p.x) + ", " + Fixed(p.y) + ") heading " + Fixed(p.heading * 180.0 / M_PI, 0) +
         " deg";
}

std::string EventText(const RecordedEvent& e) {
  std::string s = "t=" + Fixed(e.time, 1) + " " + e.robot_name + " " + e.event;
  if (!e.detail.empty()) s += " (" + e.detail + ")";
  return s + " at (" + Fixed(e.pose.x) + ", " + Fixed(e.pose.y) + ")";
}

// A frame's pose on the floor: its position, and the heading of its x axis.
Pose2 FramePose(const mjtNum* pos, const mjtNum* mat) {
  return Pose2{pos[0], pos[1], std::atan2(mat[3], mat[0])};
}

}  // namespace

std::string ScenePath(const std::string& name) { return DataDir() + "/models/" + name; }

std::string DefaultController() { return DefaultControllerPath(); }

bool Zone::Contains(double px, double py) const {
  const bool in = std::hypot(px - x, py - y) <= radius;
  return outside ? !in : in;
}

std::unique_ptr<Sim> Sim::Open(const SimOptions& options, std::string* error) {
  InstallMujocoHandlers();
  std::unique_ptr<Sim> sim(new Sim());
  sim->options_ = options;
  SimOptions& o = sim->options_;
  if (o.scene_xml.empty()) {
    o.scene = FindScene(o.scene);
    sim->m_ = LoadModel(o.scene, error);
  } else {
    const size_t slash = o.scene.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : o.scene.substr(0, slash);
    sim->m_ = LoadModelFromString(o.scene_xml, o.scene, error, dir);
  }
  if (!sim->m_) return nullptr;
  sim->d_.reset(mj_makeData(sim->m_.get()));

  WorldOptions w;
  w.scene_path = o.scene;
  w.seed = o.seed;
  w.pucks_to_forage = o.pucks_to_forage;
  w.nest_clear_after = o.nest_clear_after;
  w.approach = o.approach;
  w.controller_path = o.controller.empty() ? DefaultController() : o.controller;
  w.params_path = o.params;
  w.priorities = o.priorities;
  w.scene_set = o.scene_set;
  w.events_path = o.events_path;
  w.render = o.render;
  w.perception = o.perception;
  w.scene_xml = o.scene_xml;
  w.dormant_pucks = o.dormant_pucks;
  sim->world_ = World::Create(sim->m_.get(), sim->d_.get(), w, error);
  if (!sim->world_) return nullptr;

  const std::string spec =
      o.operator_spec == "scene" ? sim->world_->config().operator_spec : o.operator_spec;
  std::unique_ptr<BeaconOperator> op;
  if (!sim->world_->config().beacons.empty()) {
    op = MakeOperator(spec, *sim->world_, error);
    if (!op && !error->empty()) {
      *error = "operator: " + *error;
      return nullptr;
    }
  }
  sim->world_->SetOperator(std::move(op));
  Sim* self = sim.get();
  sim->world_->SetEventObserver(
      [self](int robot, const forager_event& e) { self->RecordEvent(robot, e); });
  return sim;
}

Sim::~Sim() = default;

void Sim::RecordEvent(int robot, const forager_event& e) {
  RecordedEvent r;
  r.time = e.time_s;
  r.robot = robot;
  r.robot_name = world_->robot_name(robot);
  r.event = world_->EventName(e.kind);
  r.detail = std::string(e.detail, strnlen(e.detail, FORAGER_EVENT_DETAIL_SIZE));
  const int body = world_->config().robots[robot].body;
  r.pose = FramePose(d_->xpos + 3 * body, d_->xmat + 9 * body);
  events_.push_back(std::move(r));
}

int Sim::RobotIndex(const std::string& name) const {
  const auto& robots = world_->config().robots;
  for (size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Sim::BeaconIndex(const std::string& name) const {
  const auto& beacons = world_->config().beacons;
  for (size_t i = 0; i < beacons.size(); ++i) {
    if (beacons[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Sim::PuckIndex(const std::string& name) const {
  const auto& pucks = world_->config().pucks;
  for (size_t i = 0; i < pucks.size(); ++i) {
    if (pucks[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

::testing::AssertionResult Sim::Place(const std::string& name, const Pose2& pose) {
  if (int i = RobotIndex(name); i >= 0) {
    world_->PlaceRobot(i, pose);
  } else if (int b = BeaconIndex(name); b >= 0) {
    if (!world_->beacons_in_play()) {
      return ::testing::AssertionFailure()
             << "Place: beacon '" << name << "' is out of play under approach si";
    }
    world_->PlaceRobot(b, pose, /*beacon=*/true);
  } else if (int p = PuckIndex(name); p >= 0) {
    world_->PlacePuck(p, pose.x, pose.y);
  } else {
    return ::testing::AssertionFailure()
           << "Place: '" << name << "' is no robot, beacon or puck of " << options_.scene;
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult Sim::MovePuck(const std::string& name, double x, double y) {
  const int p = PuckIndex(name);
  if (p < 0) {
    return ::testing::AssertionFailure()
           << "MovePuck: '" << name << "' is no puck of " << options_.scene;
  }
  world_->WakePuck(p);
  const PuckSpec& ps = world_->config().pucks[p];
  if (ps.qpos_adr < 0) {
    return ::testing::AssertionFailure() << "MovePuck: '" << name << "' is dormant";
  }
  mjtNum* q = d_->qpos + ps.qpos_adr;
  q[0] = x;
  q[1] = y;
  q[2] = 0;
  std::fill(d_->qvel + ps.qvel_adr, d_->qvel + ps.qvel_adr + 3, 0.0);
  mj_forward(m_.get(), d_.get());
  return ::testing::AssertionSuccess();
}

void Sim::PressKey(double time_s, char key) {
  keys_.push_back({time_s, key, true});
  keys_changed_ = true;
}

::testing::AssertionResult Sim::LoadTimeline(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return ::testing::AssertionFailure() << "timeline file " << path << ": cannot read it";
  std::ostringstream text;
  text << in.rdbuf();
  std::string error;
  std::vector<KeyEvent> rows;
  if (!ParseTimeline(text.str(), path, &rows, &error)) {
    return ::testing::AssertionFailure() << error;
  }
  keys_.insert(keys_.end(), rows.begin(), rows.end());
  keys_changed_ = true;
  return ::testing::AssertionSuccess();
}

void Sim::InstallKeys() {
  if (!keys_changed_) return;
  keys_changed_ = false;
  // A fresh timeline of every key so far: presses already due latch again at once, in order,
  // which leaves each beacon with the command it has now.
  std::vector<KeyEvent> sorted = keys_;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const KeyEvent& a, const KeyEvent& b) { return a.time_s < b.time_s; });
  world_->SetOperator(MakeTimelineOperator(std::move(sorted)));
}

::testing::AssertionResult Sim::RunUntil(const std::function<bool()>& done, double max_time_s,
                                         const std::string& what) {
  InstallKeys();
  std::string error;
  while (d_->time < max_time_s) {
    if (done()) return ::testing::AssertionSuccess();
    if (!world_->Step(&error)) return Failure("the world failed: " + error);
  }
  if (done()) return ::testing::AssertionSuccess();
  return Failure("not " + (what.empty() ? std::string("done") : what) +
                 " by t=" + Fixed(max_time_s, 1) + " s");
}

::testing::AssertionResult Sim::RunTo(double time_s, const std::function<void()>& each_step) {
  InstallKeys();
  std::string error;
  while (d_->time < time_s) {
    if (each_step) each_step();
    if (!world_->Step(&error)) return Failure("the world failed: " + error);
  }
  if (each_step) each_step();
  return ::testing::AssertionSuccess();
}

void Sim::Finish() { world_->Finish(); }

double Sim::time() const { return d_->time; }

int Sim::deposited() const { return world_->deposited(); }

std::vector<RecordedEvent> Sim::Events(const std::string& robot, const std::string& event) const {
  std::vector<RecordedEvent> out;
  for (const auto& e : events_) {
    if ((robot.empty() || e.robot_name == robot) && (event.empty() || e.event == event)) {
      out.push_back(e);
    }
  }
  return out;
}

std::optional<Pose2> Sim::Where(const std::string& name) const {
  const WorldView v = world_->View();
  if (name == "nest") return Pose2{v.nest_x, v.nest_y, 0};
  if (name == "source") return Pose2{v.source_x, v.source_y, 0};
  if (int i = RobotIndex(name); i >= 0) return v.robots[i];
  if (int b = BeaconIndex(name); b >= 0) return v.beacons[b];
  if (int p = PuckIndex(name); p >= 0) return v.pucks[p];
  const mjModel* m = m_.get();
  const mjData* d = d_.get();
  if (int s = mj_name2id(m, mjOBJ_SITE, name.c_str()); s >= 0) {
    return FramePose(d->site_xpos + 3 * s, d->site_xmat + 9 * s);
  }
  if (int g = mj_name2id(m, mjOBJ_GEOM, name.c_str()); g >= 0) {
    return FramePose(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g);
  }
  if (int b = mj_name2id(m, mjOBJ_BODY, name.c_str()); b >= 0) {
    return FramePose(d->xpos + 3 * b, d->xmat + 9 * b);
  }
  return std::nullopt;
}

double Sim::Distance(const std::string& a, const std::string& b) const {
  const auto pa = Where(a), pb = Where(b);
  if (!pa || !pb) return std::numeric_limits<double>::infinity();
  return std::hypot(pa->x - pb->x, pa->y - pb->y);
}

bool Sim::HoldsPuck(const std::string& robot) const {
  const int i = RobotIndex(robot);
  return i >= 0 && world_->View().robot_has_puck[i];
}

std::string Sim::Report(size_t last_events) const {
  const WorldView v = world_->View();
  const SceneConfig& c = world_->config();
  std::ostringstream out;
  out << "at t=" << Fixed(v.time, 1) << " s in " << options_.scene << " (controller "
      << world_->controller_path() << "): " << v.deposited << "/" << v.target
      << " pucks deposited, " << world_->taken_from_source() << " taken from the source\n";
  out << "  nest at (" << Fixed(v.nest_x) << ", " << Fixed(v.nest_y) << "), source at ("
      << Fixed(v.source_x) << ", " << Fixed(v.source_y) << ")"
      << (v.source_present ? "" : " (removed)") << "\n";
  for (size_t i = 0; i < v.robots.size(); ++i) {
    out << "  " << c.robots[i].name << " at " << PoseText(v.robots[i])
        << (v.robot_has_puck[i] ? ", holds a puck" : ", no puck");
    for (auto it = events_.rbegin(); it != events_.rend(); ++it) {
      if (it->robot != static_cast<int>(i)) continue;
      out << ", last event " << it->event << (it->detail.empty() ? "" : " (" + it->detail + ")")
          << " at t=" << Fixed(it->time, 1);
      break;
    }
    out << "\n";
  }
  for (size_t b = 0; b < v.beacons.size(); ++b) {
    out << "  " << c.beacons[b].name << " (" << v.beacon_colours[b] << ") at "
        << PoseText(v.beacons[b]) << "\n";
  }
  // Pucks in play (not parked or cleared), the first few.
  int listed = 0, in_play = 0;
  std::string pucks;
  for (size_t p = 0; p < v.pucks.size(); ++p) {
    const std::string state = v.puck_states[p];
    if (state == "parked" || state == "cleared") continue;
    ++in_play;
    if (listed++ < 8) {
      pucks += " " + c.pucks[p].name + " " + state + " (" + Fixed(v.pucks[p].x) + ", " +
               Fixed(v.pucks[p].y) + ")";
    }
  }
  out << "  pucks in play: " << in_play << (in_play ? ":" : "") << pucks
      << (in_play > listed ? " ..." : "") << "\n";
  const size_t first = events_.size() > last_events ? events_.size() - last_events : 0;
  out << "  events: " << events_.size() << " in all";
  if (events_.empty()) out << " (none logged)";
  if (first > 0) out << ", the last " << last_events;
  out << "\n";
  for (size_t k = first; k < events_.size(); ++k) out << "    " << EventText(events_[k]) << "\n";
  return out.str();
}

::testing::AssertionResult Sim::Failure(const std::string& what) const {
  return ::testing::AssertionFailure() << what << "\n" << Report();
}

::testing::AssertionResult Sim::EventsInOrder(const std::string& robot,
                                              const std::vector<std::string>& sequence) const {
  if (RobotIndex(robot) < 0) return Failure("EventsInOrder: no camera robot '" + robot + "'");
  size_t next = 0;
  for (const auto& e : events_) {
    if (next < sequence.size() && e.robot_name == robot && e.event == sequence[next]) ++next;
  }
  if (next == sequence.size()) return ::testing::AssertionSuccess();
  std::string want, seen;
  for (size_t k = 0; k < sequence.size(); ++k) {
    want += (k ? ", " : "") + sequence[k] + (k < next ? " (seen)" : "");
  }
  const std::vector<RecordedEvent> own = Events(robot);
  for (const auto& e : own) seen += "\n    " + EventText(e);
  return Failure(robot + " did not log, in order: " + want + "; missing from '" + sequence[next] +
                 "' on. Its " + std::to_string(own.size()) + " events:" + seen);
}

::testing::AssertionResult Sim::ReachesWithin(const std::string& robot, const std::string& target,
                                              double distance_m, double by_time_s) {
  if (RobotIndex(robot) < 0) return Failure("ReachesWithin: no camera robot '" + robot + "'");
  if (!Where(target)) return Failure("ReachesWithin: nothing named '" + target + "'");
  double closest = std::numeric_limits<double>::infinity(), closest_at = 0;
  auto near = [&] {
    const double dist = Distance(robot, target);
    if (dist < closest) {
      closest = dist;
      closest_at = d_->time;
    }
    return dist <= distance_m;
  };
  ::testing::AssertionResult r =
      RunUntil(near, by_time_s, robot + " within " + Fixed(distance_m) + " m of " + target);
  if (r) return r;
  return ::testing::AssertionFailure() << r.message() << "  closest: " << Fixed(closest, 3)
                                       << " m at t=" << Fixed(closest_at, 1) << " s\n";
}

::testing::AssertionResult Sim::NoEventIn(const std::string& event, const Zone& zone,
                                          const std::string& robot) const {
  if (!zone.error.empty()) return Failure("NoEventIn: zone " + zone.name + ": " + zone.error);
  std::string found;
  int n = 0;
  for (const auto& e : events_) {
    if (e.event != event || (!robot.empty() && e.robot_name != robot)) continue;
    if (!zone.Contains(e.pose.x, e.pose.y)) continue;
    ++n;
    found += "\n    " + EventText(e);
  }
  if (n == 0) return ::testing::AssertionSuccess();
  return Failure(std::to_string(n) + " " + event + " event(s)" +
                 (robot.empty() ? "" : " of " + robot) + " " + zone.name + ":" + found);
}

Zone Sim::Within(const std::string& name, double radius_m) const {
  Zone z;
  if (auto p = Where(name)) {
    z.x = p->x;
    z.y = p->y;
  } else {
    z.error = "nothing named '" + name + "'";
  }
  z.radius = radius_m;
  z.name = "within " + Fixed(radius_m) + " m of " + name;
  return z;
}

Zone Sim::Beyond(const std::string& name, double radius_m) const {
  Zone z = Within(name, radius_m);
  z.outside = true;
  z.name = "beyond " + Fixed(radius_m) + " m of " + name;
  return z;
}

}  // namespace forager::testing
