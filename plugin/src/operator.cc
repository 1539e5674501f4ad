#include "forager/operator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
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

// Every field of ScriptedOperatorParams by its key, in the struct's (and scripted.json's)
// order: number(key, value, positive, max) for the numbers (each must be >= 0, with positive
// > 0, and at most max), flag(key, value) for the booleans, text(key, value) for leave_source
// ("reachable" or "all"). One list for the parser and for Parameters().
template <typename P, typename Number, typename Flag, typename Text>
void VisitScriptedParams(P& p, Number number, Flag flag, Text text) {
  constexpr double kInf = INFINITY;
  number("lane_offset", p.lane_offset, false, kInf);
  number("source_stand_off", p.source_stand_off, false, kInf);
  number("nest_stand_off", p.nest_stand_off, false, kInf);
  number("arrive_radius", p.arrive_radius, true, kInf);
  number("heading_tolerance", p.heading_tolerance, true, kInf);
  number("sight", p.sight, true, kInf);
  number("keep_within", p.keep_within, true, kInf);
  number("lag_share", p.lag_share, false, 1);
  number("herd_until", p.herd_until, true, kInf);
  number("wait_offset", p.wait_offset, false, kInf);
  flag("herd_lagging", p.herd_lagging);
  number("lag_wait_max", p.lag_wait_max, false, kInf);
  number("herd_max", p.herd_max, false, kInf);
  flag("herd_empty_to_nest", p.herd_empty_to_nest);
  flag("return_to_post", p.return_to_post);
  flag("one_beacon_at_a_time", p.one_beacon_at_a_time);
  number("focus_max", p.focus_max, true, kInf);
  flag("legs_first", p.legs_first);
  flag("share_source", p.share_source);
  flag("park_unfollowed", p.park_unfollowed);
  text("leave_source", p.leave_source);
  number("source_reach", p.source_reach, false, kInf);
  number("source_wait_some", p.source_wait_some, false, kInf);
  number("source_wait_max", p.source_wait_max, false, kInf);
  number("nest_wait_max", p.nest_wait_max, false, kInf);
  number("end_game_stand_off", p.end_game_stand_off, false, kInf);
}

// The thesis' strategy (Figure 5.5): each beacon leads the robots that rank its colour first
// from the nest to the source along one lane and back along the other, waiting at each end.
// Each tick every beacon's phase is advanced (a wait ends, a leg begins); then the beacons
// that need driving (a leg, or a follower to herd) are driven: all of them, or with
// one_beacon_at_a_time the one that has needed it longest, the others standing still.
// Any number of beacons: the thesis' alternation of two subswarms at the source becomes
// turns that go round, the beacon that set out least recently (or never) going next.
class ScriptedOperator : public BeaconOperator {
 public:
  explicit ScriptedOperator(const ScriptedOperatorParams& p) : p_(p) {}

  void Update(const WorldView& view, std::vector<BeaconKey>* out) override {
    if (beacons_.empty()) Init(view);
    dt_ = last_time_ < 0 ? 0 : std::max(0.0, view.time - last_time_);
    last_time_ = view.time;
    for (size_t b = 0; b < beacons_.size(); ++b) AdvanceWait(view, b);
    SetOut(view);
    for (size_t b = 0; b < beacons_.size(); ++b) {
      BeaconState& s = beacons_[b];
      bool needs = NeedsDriving(view, b);
      if (needs && s.needs_since < 0) s.needs_since = view.time;
      if (!needs) s.needs_since = -1;
      const bool off = OffPost(view, b);
      if (off != s.off_post) Note(view.time, b, off ? "off_post" : "on_post", -1, Where(view, b));
      s.off_post = off;
    }
    if (p_.one_beacon_at_a_time) {
      // The beacon in hand keeps the operator's attention while it needs driving, for at most
      // focus_max while another one needs it too, and with legs_first only until another
      // beacon needs leading while this one only fetches or goes back to its post; then the
      // one that has needed it longest (with legs_first, of those leading if any).
      auto needs = [&](int b) {
        return b >= 0 && beacons_[static_cast<size_t>(b)].needs_since >= 0;
      };
      auto leading = [&](int b) {
        return needs(b) && Leading(beacons_[static_cast<size_t>(b)].phase);
      };
      const int n = static_cast<int>(beacons_.size());
      const bool expired = focus_ >= 0 && view.time - focus_since_ > p_.focus_max;
      bool other_leads = false;
      for (int b = 0; b < n; ++b) other_leads |= b != focus_ && leading(b);
      const bool preempt = p_.legs_first && needs(focus_) && !leading(focus_) && other_leads;
      if (!needs(focus_) || expired || preempt) {
        const int was = focus_;
        auto candidate = [&](int b) { return needs(b) && !(expired && b == was); };
        bool legs_only = false;
        for (int b = 0; b < n; ++b) legs_only |= p_.legs_first && candidate(b) && leading(b);
        focus_ = -1;
        for (int b = 0; b < n; ++b) {
          if (!candidate(b) || (legs_only && !leading(b))) continue;
          if (focus_ < 0 || beacons_[static_cast<size_t>(b)].needs_since <
                                beacons_[static_cast<size_t>(focus_)].needs_since) {
            focus_ = b;
          }
        }
        // No other beacon needs driving: the one in hand stays there.
        if (focus_ < 0 && expired && needs(was)) focus_ = was;
        if (focus_ >= 0 && focus_ != was) {
          Note(view.time, static_cast<size_t>(focus_), "focus", -1,
               expired   ? "focus_max"
               : preempt ? "legs_first"
                         : "");
          focus_since_ = view.time;
        } else if (focus_ < 0 && was >= 0) {
          Note(view.time, static_cast<size_t>(was), "released");  // none needs driving
        }
      }
    }
    for (size_t b = 0; b < beacons_.size(); ++b) {
      bool driven = beacons_[b].needs_since >= 0 &&
                    (!p_.one_beacon_at_a_time || focus_ == static_cast<int>(b));
      BeaconMove move = driven ? Drive(view, b) : BeaconMove::kStop;
      if (move != beacons_[b].last_move) {
        out->push_back({static_cast<int>(b), move});
        beacons_[b].last_move = move;
      }
    }
  }

  void TakeNotes(std::vector<OperatorNote>* out) override {
    out->insert(out->end(), std::make_move_iterator(notes_.begin()),
                std::make_move_iterator(notes_.end()));
    notes_.clear();
  }

  std::string Parameters() const override {
    nlohmann::ordered_json j;
    VisitScriptedParams(
        p_, [&](const char* key, double value, bool, double) { j[key] = value; },
        [&](const char* key, bool value) { j[key] = value; },
        [&](const char* key, const std::string& value) { j[key] = value; });
    return j.dump();
  }

 private:
  enum class Phase { kHold, kToSource, kAtSource, kToNest, kAtNest };

  static const char* PhaseWord(Phase p) {
    switch (p) {
      case Phase::kHold:
        return "hold";
      case Phase::kToSource:
        return "to_source";
      case Phase::kAtSource:
        return "at_source";
      case Phase::kToNest:
        return "to_nest";
      case Phase::kAtNest:
        return "at_nest";
    }
    return "";
  }

  void Note(double t, size_t b, const char* decision, int robot = -1, std::string detail = "") {
    notes_.push_back({t, static_cast<int>(b), decision, robot, std::move(detail)});
  }

  // The beacon's position, for the log.
  static std::string Where(const WorldView& view, size_t b) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.2f %.2f", view.beacons[b].x, view.beacons[b].y);
    return buf;
  }

  struct BeaconState {
    Phase phase = Phase::kHold;
    std::vector<Vec> path;
    size_t waypoint = 0;
    double phase_since = 0;
    double needs_since = -1;       // since when it needs driving; -1: it does not
    int herding = -1;              // robot being herded, or -1
    std::map<int, double> herded;  // time spent herding each follower in this leg
    double lag_waited = 0;         // time stood waiting for laggers in this leg
    std::vector<int> left_behind;  // given up for this leg (herd_max)
    BeaconMove last_move = BeaconMove::kStop;
    bool off_post = false;       // OffPost at the last tick (for the log)
    bool waiting = false;        // stood waiting for a lagger at the last tick (for the log)
    std::vector<int> followers;  // robots ranking this beacon's colour first
    bool parked = false;         // out of the cycle (park_unfollowed): never driven
    bool ready = false;          // ready to set out for the source this tick (AdvanceWait)
    const char* ready_why = "";  // and why (for the log)
    double set_out = -INFINITY;  // when it last set out for the source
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
    // With park_unfollowed a beacon without followers is out of the cycle for the whole run.
    lead_ = -1;
    for (size_t b = 0; b < beacons_.size(); ++b) {
      beacons_[b].parked = p_.park_unfollowed && beacons_[b].followers.empty();
      if (beacons_[b].parked) Note(view.time, b, "parked", -1, "unfollowed");
      if (!beacons_[b].parked && lead_ < 0) lead_ = static_cast<int>(b);
    }
    // The lead beacon (beacon 0 unless parked) leaves at once; the others hold at the nest until
    // it heads back.
    if (lead_ >= 0) StartLeg(static_cast<size_t>(lead_), Phase::kToSource, view.time, "start");
  }

  // Waypoints of a leg: out along lane +v, back along lane -v (thesis Figure 5.5 (a)); each
  // beacon waits at its own side of the nest-source line so that the two never meet there.
  std::vector<Vec> Path(size_t b, Phase phase) const {
    double lane = p_.lane_offset;
    double side = (b % 2 == 0 ? 1.0 : -1.0) * p_.wait_offset;
    // Beacons 2 and 3 wait wait_offset farther from the marker than 0 and 1, 4 and 5 twice as
    // far, ...: every beacon has a post of its own, none in a lane.
    const double behind = static_cast<double>(b / 2) * p_.wait_offset;
    const double ns = p_.nest_stand_off, ss = p_.source_stand_off;
    if (phase == Phase::kToSource) {
      return {nest_ + ns * u_ + lane * v_, source_ - ss * u_ + lane * v_,
              source_ - (ss + behind) * u_ + side * v_};
    }
    return {source_ - ss * u_ - lane * v_, nest_ + ns * u_ - lane * v_,
            nest_ + (ns + behind) * u_ + side * v_};
  }

  // `why` goes to the log: what ended the wait before the leg.
  void StartLeg(size_t b, Phase phase, double now, std::string why) {
    BeaconState& s = beacons_[b];
    // (Holding on while the source stays empty restarts kHold every tick: logged once.)
    if (phase != Phase::kHold || s.phase != Phase::kHold) {
      if (s.herding >= 0) Note(now, b, "herd_end", s.herding, "leg_ended");
      Note(now, b, PhaseWord(phase), -1, std::move(why));
    }
    s.phase = phase;
    if (phase == Phase::kToSource) s.set_out = now;
    s.path = Path(b, phase);
    s.waypoint = 0;
    s.phase_since = now;
    s.lag_waited = 0;
    s.herding = -1;
    s.herded.clear();
    s.left_behind.clear();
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

  static bool Leading(Phase p) { return p == Phase::kToSource || p == Phase::kToNest; }

  // Followers the beacon keeps with it now: on the way to the nest those with a puck (unless
  // herd_empty_to_nest), otherwise all; less those left behind in this leg.
  bool Keeps(const WorldView& view, const BeaconState& s, int r) const {
    if (std::find(s.left_behind.begin(), s.left_behind.end(), r) != s.left_behind.end()) {
      return false;
    }
    return s.phase != Phase::kToNest || p_.herd_empty_to_nest || view.robot_has_puck[r];
  }

  // The follower to fetch or wait for: one lost beyond sight first; while leading, one lagging
  // beyond keep_within (with lag_share > 0, the farthest once that share of the kept followers
  // lies beyond keep_within). -1: none.
  int ToHerd(const WorldView& view, size_t b) const {
    const BeaconState& s = beacons_[b];
    if (s.phase == Phase::kHold) return -1;
    const Pose2& me = view.beacons[b];
    for (int r : s.followers) {
      if (Keeps(view, s, r) && Dist(view.robots[r], me) > p_.sight) return r;
    }
    if (!Leading(s.phase)) return -1;
    if (p_.lag_share <= 0) {
      for (int r : s.followers) {
        if (Keeps(view, s, r) && Dist(view.robots[r], me) > p_.keep_within) return r;
      }
      return -1;
    }
    int kept = 0, beyond = 0, farthest = -1;
    double farthest_d = p_.keep_within;
    for (int r : s.followers) {
      if (!Keeps(view, s, r)) continue;
      ++kept;
      const double d = Dist(view.robots[r], me);
      if (d <= p_.keep_within) continue;
      ++beyond;
      if (d > farthest_d) farthest_d = d, farthest = r;
    }
    const double needed = std::max(1.0, std::ceil(p_.lag_share * kept - 1e-9));
    return beyond >= needed ? farthest : -1;
  }

  // Waiting at the source or the nest but pushed or herded off its post (the leg's last
  // waypoint).
  bool OffPost(const WorldView& view, size_t b) const {
    const BeaconState& s = beacons_[b];
    if (!p_.return_to_post || (s.phase != Phase::kAtSource && s.phase != Phase::kAtNest) ||
        s.path.empty()) {
      return false;
    }
    const Vec post = s.path.back();
    return Norm(post - Vec{view.beacons[b].x, view.beacons[b].y}) > 2 * p_.arrive_radius;
  }

  bool NeedsDriving(const WorldView& view, size_t b) const {
    const BeaconState& s = beacons_[b];
    return Leading(s.phase) || s.herding >= 0 || ToHerd(view, b) >= 0 || OffPost(view, b);
  }

  const BeaconState& Lead() const { return beacons_[static_cast<size_t>(lead_)]; }

  // Ends the waits at the source and the nest: the operator's decisions that need no driving.
  void AdvanceWait(const WorldView& view, size_t b) {
    BeaconState& s = beacons_[b];
    auto count = [&](bool with_puck) {
      int n = 0;
      for (int r : s.followers) n += view.robot_has_puck[r] == with_puck;
      return n;
    };
    // A parked beacon never sets out; the operator finishes herding first.
    if (s.parked || s.herding >= 0) return;
    const int holders = count(true), empty = count(false);
    double waited = view.time - s.phase_since;
    auto other_at_source = [&]() {
      for (size_t o = 0; o < beacons_.size(); ++o) {
        if (o != b &&
            (beacons_[o].phase == Phase::kToSource || beacons_[o].phase == Phase::kAtSource)) {
          return true;
        }
      }
      return false;
    };
    switch (s.phase) {
      case Phase::kHold:
        // The other beacons linger at the nest with their subswarm while the lead beacon's goes
        // to the source (thesis 5.3.1.2), and set out when it heads back (and, unless
        // share_source, no other beacon is on its way to or at the source).
        // (Some beacon is not parked, this one, so lead_ >= 0.)
        if ((Lead().phase == Phase::kToNest || Lead().phase == Phase::kAtNest) &&
            (p_.share_source || !view.source_present || !other_at_source())) {
          if (view.source_present) {
            s.ready = true;
            s.ready_why = "turn";
          } else {
            StartLeg(b, Phase::kHold, view.time, "source_empty");
          }
        }
        break;
      case Phase::kAtSource: {
        bool done = p_.leave_source == "all" ? empty == 0 : holders > 0 && !AnyCanGetAPuck(view, s);
        const char* why = done                                          ? "done"
                          : holders > 0 && waited > p_.source_wait_some ? "source_wait_some"
                          : waited > p_.source_wait_max                 ? "source_wait_max"
                          : !view.source_present                        ? "source_empty"
                                                                        : nullptr;
        if (why) StartLeg(b, Phase::kToNest, view.time, why);
        break;
      }
      case Phase::kAtNest:
        if (view.source_present && (holders == 0 || waited > p_.nest_wait_max) &&
            (p_.share_source || !other_at_source())) {
          s.ready = true;
          s.ready_why = holders == 0 ? "delivered" : "nest_wait_max";
        } else if (!view.source_present && holders > 0 && waited > p_.nest_wait_max) {
          // The end game: the source is empty and followers still hold pucks that they have
          // not delivered from round the post (they stay with their beacon, and its post may lie
          // beyond their depositing distance of the nest). The operator moves the beacon up to
          // the nest marker, so that they circle it there; otherwise they would circle the
          // post for good.
          StartLeg(b, Phase::kToNest, view.time, "end_game");
          Vec to_post = s.path.back() - nest_;
          const double len = std::max(Norm(to_post), 1e-6);
          s.path = {nest_ + (p_.end_game_stand_off / len) * to_post};
        }
        break;
      default:
        break;
    }
  }

  // Sends the beacons that AdvanceWait found ready to the source: with share_source all of
  // them, otherwise the one whose turn it is, the one that set out least recently (never
  // before: the lowest index first). With two beacons this is the thesis' alternation.
  void SetOut(const WorldView& view) {
    int next = -1;
    for (size_t b = 0; b < beacons_.size(); ++b) {
      if (!beacons_[b].ready) continue;
      beacons_[b].ready = false;
      if (p_.share_source) {
        StartLeg(b, Phase::kToSource, view.time, beacons_[b].ready_why);
      } else if (next < 0 || beacons_[b].set_out < beacons_[static_cast<size_t>(next)].set_out) {
        next = static_cast<int>(b);
      }
    }
    if (next >= 0) {
      StartLeg(static_cast<size_t>(next), Phase::kToSource, view.time,
               beacons_[static_cast<size_t>(next)].ready_why);
    }
  }

  // Whether a follower without a puck is within source_reach of a puck still at the source.
  bool AnyCanGetAPuck(const WorldView& view, const BeaconState& s) const {
    for (int r : s.followers) {
      if (view.robot_has_puck[r]) continue;
      for (size_t k = 0; k < view.pucks.size(); ++k) {
        if (std::string(view.puck_states[k]) == "supply" &&
            Dist(view.robots[r], view.pucks[k]) <= p_.source_reach) {
          return true;
        }
      }
    }
    return false;
  }

  // The move of a beacon being driven: herd a follower, else follow the leg's path.
  BeaconMove Drive(const WorldView& view, size_t b) {
    BeaconState& s = beacons_[b];
    const Pose2& me = view.beacons[b];
    BeaconMove move = BeaconMove::kStop;
    const bool was_waiting = s.waiting;
    s.waiting = false;

    if (s.herding < 0) {
      int r = ToHerd(view, b);
      if (r >= 0) {
        const bool lost = Dist(view.robots[r], me) > p_.sight;
        if (lost || p_.herd_lagging) {
          s.herding = r;
          Note(view.time, b, "herd", r, lost ? "lost" : "lagging");
        } else if (s.lag_waited < p_.lag_wait_max) {
          // Stand and wait for a follower that lags behind but still sees the beacon.
          s.lag_waited += dt_;
          s.waiting = true;
          if (!was_waiting) Note(view.time, b, "wait_lag", r);
          return BeaconMove::kStop;
        }
      }
    }
    if (s.herding >= 0) {
      const Pose2& lost = view.robots[s.herding];
      if (Dist(lost, me) < p_.herd_until || !Keeps(view, s, s.herding)) {
        Note(view.time, b, "herd_end", s.herding,
             Dist(lost, me) < p_.herd_until ? "reached" : "not_kept");
        s.herding = -1;
      } else if ((s.herded[s.herding] += dt_) > p_.herd_max) {
        // Summed over the leg: one that cannot come would otherwise be fetched again and again.
        Note(view.time, b, "herd_end", s.herding, "left_behind");
        s.left_behind.push_back(s.herding);
        s.herding = -1;
      } else {
        Steer(me, {lost.x, lost.y}, &move);
        return move;
      }
    }
    if (!Leading(s.phase)) {
      if (OffPost(view, b)) Steer(me, s.path.back(), &move);
      return move;
    }
    if (Steer(me, s.path[s.waypoint], &move)) {
      if (++s.waypoint >= s.path.size()) {
        // The wait belongs to the leg: who was given up stays given up until the next one.
        s.phase = s.phase == Phase::kToSource ? Phase::kAtSource : Phase::kAtNest;
        s.phase_since = view.time;
        Note(view.time, b, PhaseWord(s.phase), -1, Where(view, b));
      }
    }
    return move;
  }

  ScriptedOperatorParams p_;
  Vec nest_, source_, u_, v_;
  std::vector<BeaconState> beacons_;
  int lead_ = 0;                     // the first beacon to set out: 0 unless parked
  int focus_ = -1;                   // the beacon being driven (one_beacon_at_a_time)
  double focus_since_ = 0;           // since when
  std::vector<OperatorNote> notes_;  // decisions since the last TakeNotes
  double last_time_ = -1, dt_ = 0;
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
  VisitScriptedParams(
      p,
      [&](const char* key, double& value, bool positive, double max) {
        r.Number(key, &value, 0, max, /*min_open=*/positive);
      },
      [&](const char* key, bool& value) { r.Bool(key, &value); },
      [&](const char* key, std::string& value) {
        int leave = value == "all" ? 1 : 0;
        if (r.Choice(key, {"reachable", "all"}, &leave)) value = leave == 1 ? "all" : "reachable";
      });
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
