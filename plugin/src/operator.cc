#include "forager/operator.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "forager/json_reader.h"
#include "forager/text_file.h"

namespace forager {
namespace {

struct Vec {
  double x = 0, y = 0;
};
Vec operator+(Vec a, Vec b) { return {a.x + b.x, a.y + b.y}; }
Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y}; }
Vec operator*(double s, Vec a) { return {s * a.x, s * a.y}; }
double Norm(Vec a) { return std::hypot(a.x, a.y); }
double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// Replays key presses at their recorded sim time.
class TimelineOperator : public BeaconOperator {
 public:
  explicit TimelineOperator(std::vector<KeyEvent> events) : events_(std::move(events)) {}

  void Update(const WorldView& view, std::vector<BeaconKey>* out) override {
    while (next_ < events_.size() && events_[next_].time_s <= view.time + 1e-9) {
      const KeyEvent& e = events_[next_++];
      if (!e.press) continue;
      if (auto k = ParseBeaconKey(e.key)) out->push_back(*k);
    }
  }

 private:
  std::vector<KeyEvent> events_;
  size_t next_ = 0;
};

// The thesis' strategy (Figure 5.5): each beacon leads the robots that rank its colour first
// from the nest to the source along one lane and back along the other, waiting at each end.
class ScriptedOperator : public BeaconOperator {
 public:
  explicit ScriptedOperator(const ScriptedOperatorParams& p) : p_(p) {}

  void Update(const WorldView& view, std::vector<BeaconKey>* out) override {
    if (beacons_.empty()) Init(view);
    for (size_t b = 0; b < beacons_.size(); ++b) {
      BeaconMove move = Decide(view, b);
      if (move != beacons_[b].last_move) {
        out->push_back({static_cast<int>(b), move});
        beacons_[b].last_move = move;
      }
    }
  }

 private:
  enum class Phase { kHold, kToSource, kAtSource, kToNest, kAtNest };

  struct BeaconState {
    Phase phase = Phase::kHold;
    std::vector<Vec> path;
    size_t waypoint = 0;
    double phase_since = 0;
    int herding = -1;  // robot being herded, or -1
    BeaconMove last_move = BeaconMove::kStop;
    std::vector<int> followers;  // robots ranking this beacon's colour first
  };

  void Init(const WorldView& view) {
    nest_ = {view.nest_x, view.nest_y};
    source_ = {view.source_x, view.source_y};
    Vec d = source_ - nest_;
    double len = std::max(Norm(d), 1e-6);
    u_ = {d.x / len, d.y / len};
    v_ = {-u_.y, u_.x};
    beacons_.resize(view.beacons.size());
    for (size_t b = 0; b < view.beacons.size(); ++b) {
      for (size_t r = 0; r < view.robot_priorities.size(); ++r) {
        const auto& pr = view.robot_priorities[r];
        if (!pr.empty() && pr[0] == view.beacon_colours[b]) {
          beacons_[b].followers.push_back(static_cast<int>(r));
        }
      }
    }
    // Beacon 0 leaves at once; the others hold at the nest until it reaches the source.
    if (!beacons_.empty()) StartLeg(0, Phase::kToSource, view.time);
  }

  // Waypoints of a leg: out along lane +v, back along lane -v (thesis Figure 5.5 (a)); each
  // beacon waits at its own side of the nest-source line so that the two never meet there.
  std::vector<Vec> Path(size_t b, Phase phase) const {
    double lane = p_.lane_offset;
    double side = (b % 2 == 0 ? 1.0 : -1.0) * p_.wait_offset;
    const double ns = p_.nest_stand_off, ss = p_.source_stand_off;
    if (phase == Phase::kToSource) {
      return {nest_ + ns * u_ + lane * v_, source_ - ss * u_ + lane * v_,
              source_ - ss * u_ + side * v_};
    }
    return {source_ - ss * u_ - lane * v_, nest_ + ns * u_ - lane * v_,
            nest_ + ns * u_ + side * v_};
  }

  void StartLeg(size_t b, Phase phase, double now) {
    beacons_[b].phase = phase;
    beacons_[b].path = Path(b, phase);
    beacons_[b].waypoint = 0;
    beacons_[b].phase_since = now;
  }

  // Steers toward `target` with the keyboard's moves; true once there.
  bool Steer(const Pose2& pose, Vec target, BeaconMove* move) const {
    Vec to = target - Vec{pose.x, pose.y};
    if (Norm(to) < p_.arrive_radius) {
      *move = BeaconMove::kStop;
      return true;
    }
    double err = WrapAngle(std::atan2(to.y, to.x) - pose.heading);
    if (err > p_.heading_tolerance) {
      *move = BeaconMove::kLeft;
    } else if (err < -p_.heading_tolerance) {
      *move = BeaconMove::kRight;
    } else {
      *move = BeaconMove::kForwards;
    }
    return false;
  }

  double Dist(const Pose2& a, const Pose2& b) const { return std::hypot(a.x - b.x, a.y - b.y); }

  BeaconMove Decide(const WorldView& view, size_t b) {
    BeaconState& s = beacons_[b];
    const Pose2& me = view.beacons[b];
    BeaconMove move = BeaconMove::kStop;

    // Herding: fetch a follower that lost sight of the beacon, then resume.
    if (s.herding < 0 && s.phase != Phase::kHold) {
      for (int r : s.followers) {
        if (Dist(view.robots[r], me) > p_.sight) {
          s.herding = r;
          break;
        }
      }
    }
    if (s.herding >= 0) {
      const Pose2& lost = view.robots[s.herding];
      if (Dist(lost, me) < p_.herd_until) {
        s.herding = -1;
      } else {
        Steer(me, {lost.x, lost.y}, &move);
        return move;
      }
    }

    auto all = [&](bool want_puck) {
      for (int r : s.followers) {
        if (view.robot_has_puck[r] != want_puck) return false;
      }
      return true;
    };
    auto some = [&](bool want_puck) {
      for (int r : s.followers) {
        if (view.robot_has_puck[r] == want_puck) return true;
      }
      return false;
    };
    double waited = view.time - s.phase_since;
    switch (s.phase) {
      case Phase::kHold:
        // Beacon 1 and up linger at the nest with their subswarm while beacon 0's goes to the
        // source (thesis 5.3.1.2), and set out when beacon 0 heads back.
        if (beacons_[0].phase == Phase::kToNest || beacons_[0].phase == Phase::kAtNest) {
          StartLeg(b, view.source_present ? Phase::kToSource : Phase::kHold, view.time);
        }
        return BeaconMove::kStop;
      case Phase::kToSource:
      case Phase::kToNest: {
        // Keep within sight of the subswarm: wait for a follower that lags behind.
        for (int r : s.followers) {
          double dr = Dist(view.robots[r], me);
          if (dr > p_.keep_within && dr <= p_.sight) return BeaconMove::kStop;
        }
        if (Steer(me, s.path[s.waypoint], &move)) {
          if (++s.waypoint >= s.path.size()) {
            s.phase = s.phase == Phase::kToSource ? Phase::kAtSource : Phase::kAtNest;
            s.phase_since = view.time;
          }
        }
        return move;
      }
      case Phase::kAtSource:
        // Back to the nest once every follower holds a puck, or once some do and the rest had
        // source_wait_some to find one, or after source_wait_max in any case.
        if (all(true) || (some(true) && waited > p_.source_wait_some) ||
            waited > p_.source_wait_max || !view.source_present) {
          StartLeg(b, Phase::kToNest, view.time);
        }
        return BeaconMove::kStop;
      case Phase::kAtNest:
        if (view.source_present && (all(false) || waited > p_.nest_wait_max)) {
          StartLeg(b, Phase::kToSource, view.time);
        }
        return BeaconMove::kStop;
    }
    return BeaconMove::kStop;
  }

  ScriptedOperatorParams p_;
  Vec nest_, source_, u_, v_;
  std::vector<BeaconState> beacons_;
};

}  // namespace

bool ParseTimeline(const std::string& text, const std::string& name, std::vector<KeyEvent>* out,
                   std::string* error) {
  std::stringstream ss(text);
  std::string line;
  int line_no = 0;
  out->clear();
  while (std::getline(ss, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      if (line != kTimelineHeader) {
        *error = name + ":1: expected the header '" + std::string(kTimelineHeader) + "', found '" +
                 line + "'";
        return false;
      }
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    auto where = [&]() { return name + ":" + std::to_string(line_no) + ": "; };
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string field;
    while (std::getline(ls, field, ',')) f.push_back(field);
    if (f.size() != 3) {
      *error = where() + "expected 3 fields time_s,key,action, found " + std::to_string(f.size());
      return false;
    }
    KeyEvent e;
    try {
      size_t used = 0;
      e.time_s = std::stod(f[0], &used);
      if (used != f[0].size() || !(e.time_s >= 0)) throw std::invalid_argument("");
    } catch (const std::exception&) {
      *error = where() + "time_s: expected a number >= 0, found '" + f[0] + "'";
      return false;
    }
    if (f[1].size() != 1 || !ParseBeaconKey(f[1][0])) {
      *error = where() + "key: expected one of w a s d q i j k l o, found '" + f[1] + "'";
      return false;
    }
    e.key = f[1][0];
    if (f[2] != "press" && f[2] != "release") {
      *error = where() + "action: expected press or release, found '" + f[2] + "'";
      return false;
    }
    e.press = f[2] == "press";
    if (!out->empty() && e.time_s < out->back().time_s) {
      *error = where() + "time_s goes backwards";
      return false;
    }
    out->push_back(e);
  }
  if (line_no == 0) {
    *error = name + ": empty file (expected the header '" + std::string(kTimelineHeader) + "')";
    return false;
  }
  return true;
}

bool ParseScriptedOperatorParams(const std::string& text, const std::string& name,
                                 ScriptedOperatorParams* out, std::string* error) {
  nlohmann::json doc;
  if (!ParseJsonText(text, name, &doc, error)) return false;
  JsonReader r(doc, name, "", error);
  if (!r.IsObject()) return false;
  ScriptedOperatorParams p = *out;
  // Every field, its place, and whether it must be > 0 (all must be >= 0).
  constexpr double kInf = INFINITY;
  struct Field {
    const char* key;
    double* value;
    bool positive;
  };
  const Field fields[] = {
      {"lane_offset", &p.lane_offset, false},
      {"source_stand_off", &p.source_stand_off, false},
      {"nest_stand_off", &p.nest_stand_off, false},
      {"arrive_radius", &p.arrive_radius, true},
      {"heading_tolerance", &p.heading_tolerance, true},
      {"sight", &p.sight, true},
      {"keep_within", &p.keep_within, true},
      {"herd_until", &p.herd_until, true},
      {"wait_offset", &p.wait_offset, false},
      {"source_wait_some", &p.source_wait_some, false},
      {"source_wait_max", &p.source_wait_max, false},
      {"nest_wait_max", &p.nest_wait_max, false},
  };
  for (const Field& f : fields) r.Number(f.key, f.value, 0, kInf, /*min_open=*/f.positive);
  if (!r.Finish()) return false;
  *out = p;
  return true;
}

std::unique_ptr<BeaconOperator> MakeScriptedOperator(const ScriptedOperatorParams& params) {
  return std::make_unique<ScriptedOperator>(params);
}

std::unique_ptr<BeaconOperator> MakeTimelineOperator(std::vector<KeyEvent> events) {
  return std::make_unique<TimelineOperator>(std::move(events));
}

namespace {

}  // namespace

std::unique_ptr<BeaconOperator> MakeOperator(const std::string& spec, const World& world,
                                             std::string* error) {
  error->clear();
  if (spec == "none") return nullptr;
  if (spec == "scripted") return MakeScriptedOperator(ScriptedOperatorParams());
  const std::string scripted = "scripted:";
  if (spec.rfind(scripted, 0) == 0) {
    const std::string path = spec.substr(scripted.size());
    std::string text;
    if (!ReadTextFile(path, &text, error, "operator parameter file")) return nullptr;
    ScriptedOperatorParams params;
    if (!ParseScriptedOperatorParams(text, path, &params, error)) return nullptr;
    return MakeScriptedOperator(params);
  }
  const std::string prefix = "timeline:";
  if (spec.rfind(prefix, 0) == 0) {
    const std::string path = spec.substr(prefix.size());
    std::string text;
    if (!ReadTextFile(path, &text, error, "timeline file")) return nullptr;
    std::vector<KeyEvent> events;
    if (!ParseTimeline(text, path, &events, error)) return nullptr;
    return MakeTimelineOperator(std::move(events));
  }
  (void)world;
  *error = "expected scripted, scripted:FILE, none or timeline:FILE, found '" + spec + "'";
  return nullptr;
}

}  // namespace forager
