// nearest_beacon: a forager controller written outside the forager tree, against
// <forager/controller_abi.h> alone (plus OpenCV for the image and nlohmann_json for the
// parameters). It forages as the thesis' Algorithm 5.4 does (deposit at the nest, go to the
// nest with a puck, pick the nearest puck at the source, go to the source without one), with
// one change: a robot that sees several beacons of its list goes to the NEAREST of them, not
// to the one highest on the list. The list is a set of the beacons it knows; their order does
// not matter. Nearest means the largest in the image: a beacon's marker sits at about the
// camera's height, so its image row hardly changes with range, its size does (1 / range^2).
// Near its beacon it wanders around it, as in the thesis.
//
// Cameras: the SimBot's mirrored 360 x 60 degree equirectangular image ("profile": "simbot",
// the default) or the Bupimo's Bubblescope doughnut ("profile": "bupimo", geometry from the
// host's "vision.geometry", a puck held when the front proximity sensors read 6). Under the
// simulation's geometric perception (no pixels) it takes the host's detections instead
// (forager_observation.percept): the same colours, image positions, areas and flags.
//
// Parameters (params.json next to this file): its own section "nearest_beacon" (every key
// optional, unknown keys refused) and the two keys every forager host sets per robot,
// "behaviour.priorities" and "behaviour.approach"; other sections belong to other controllers
// and are left alone (controller_abi.h, "Versioning").
#include <forager/controller_abi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#define EXPORT extern "C" __attribute__((visibility("default")))

namespace {

using json = nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

// ---- Parameters. ----

struct Params {
  bool bupimo = false;               // "profile": "bupimo"
  bool hsi = true;                   // "behaviour.approach": "hsi" (follow beacons) or "si"
  std::vector<std::string> beacons;  // "behaviour.priorities": the beacons it knows

  // "nearest_beacon" section. Speeds in m/s of wheel surface; bearings in rad (0 ahead,
  // positive to the robot's left); distances are image proxies (0 at the robot, 1 at the
  // horizon: simbot, fraction of the image height above the bottom row; bupimo, fraction of the
  // doughnut's outer radius).
  double forward_speed = 0.15;
  double backward_speed = 0.15;
  double turn_speed = 0.08;            // the driving wheel of a turn; the other stops
  double hard_turn_speed = 0.10;       // the forward wheel of an avoidance turn ...
  double hard_turn_ratio = 2.0 / 3.0;  // ... the other runs this much of it backwards
  double ahead_bearing = 0.15;         // a target within +- this is "ahead"
  double at_nest = 0.30;               // "at" a marker below these distances
  double at_source = 0.44;
  double at_beacon = 0.455;
  double centre_bearing = 0.07;  // a puck within +- this is centred: drive onto it
  double source_memory_s = 2.0;  // a pick-up goes on this long after the source was last seen
  double seat_s = 0.3;           // drive on this long once a puck shows as held
  double blind_drive_s = 0.5;    // and this long at most when a centred puck drops from view
  double backup_s = 1.5;         // deposit: back up, ...
  double leave_s = 1.0;          // ... then turn away
  int wander_hold_ticks = 3;     // Algorithm 5.2
  // Blobs narrower or lower than this many pixels are dropped: a far flat marker seen edge-on
  // is a line of pixels (forager's own vision drops them as contours of area 0). With 2, the
  // flat source marker of the test scenes counts from about 1.5 m, not from 2 m.
  int min_blob_side = 2;
  // Its own rule: the followed beacon changes only for one that looks this many times larger,
  // so two beacons at about the same range do not make the robot dither between them.
  double switch_ratio = 1.2;
};

bool ReadNumber(const json& section, const char* key, double lo, double hi, double* out,
                std::string* error) {
  auto it = section.find(key);
  if (it == section.end()) return true;
  if (!it->is_number() || it->get<double>() < lo || it->get<double>() > hi) {
    *error = std::string("nearest_beacon.") + key + ": expected a number in [" +
             std::to_string(lo) + ", " + std::to_string(hi) + "], got " + it->dump();
    return false;
  }
  *out = it->get<double>();
  return true;
}

bool ParseParams(const char* text, Params* p, std::string* error) {
  const json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object()) {
    *error = "nearest_beacon: the parameters are not a JSON object";
    return false;
  }
  if (auto it = doc.find("profile"); it != doc.end()) {
    if (*it != "simbot" && *it != "bupimo") {
      *error = "profile: expected \"simbot\" or \"bupimo\", got " + it->dump();
      return false;
    }
    p->bupimo = *it == "bupimo";
  }
  if (p->bupimo) {
    // The Bupimo's defaults: slower, its doughnut's distances, no seating (a servo closes).
    p->forward_speed = p->backward_speed = 0.10;
    p->hard_turn_speed = 0.08;
    p->ahead_bearing = 0.25;
    p->at_nest = 0.55;
    p->at_source = 0.60;
    p->at_beacon = 0.55;
    p->centre_bearing = 0.15;
    p->seat_s = 0;
    p->blind_drive_s = 1.0;
  }
  // What the host sets per robot.
  if (auto b = doc.find("behaviour"); b != doc.end() && b->is_object()) {
    if (auto a = b->find("approach"); a != b->end()) {
      if (*a != "si" && *a != "hsi") {
        *error = "behaviour.approach: expected \"si\" or \"hsi\", got " + a->dump();
        return false;
      }
      p->hsi = *a == "hsi";
    }
    if (auto list = b->find("priorities"); list != b->end()) {
      if (!list->is_array()) {
        *error = "behaviour.priorities: expected an array of colour names";
        return false;
      }
      for (const auto& c : *list) {
        if (!c.is_string()) {
          *error = "behaviour.priorities: expected colour names, got " + c.dump();
          return false;
        }
        p->beacons.push_back(c.get<std::string>());
      }
    }
  }
  // Its own section.
  auto own = doc.find("nearest_beacon");
  if (own == doc.end()) return true;
  if (!own->is_object()) {
    *error = "nearest_beacon: expected an object";
    return false;
  }
  static const char* const kKeys[] = {
      "forward_speed",     "backward_speed", "turn_speed",    "hard_turn_speed", "hard_turn_ratio",
      "ahead_bearing",     "at_nest",        "at_source",     "at_beacon",       "centre_bearing",
      "source_memory_s",   "seat_s",         "blind_drive_s", "backup_s",        "leave_s",
      "wander_hold_ticks", "min_blob_side",  "switch_ratio"};
  for (const auto& [key, value] : own->items()) {
    if (std::find_if(std::begin(kKeys), std::end(kKeys),
                     [&k = key](const char* known) { return k == known; }) == std::end(kKeys)) {
      *error = "nearest_beacon." + key + ": unknown key";
      return false;
    }
  }
  double hold = p->wander_hold_ticks, blob = p->min_blob_side;
  const json& s = *own;
  if (!ReadNumber(s, "forward_speed", 0.001, 2, &p->forward_speed, error) ||
      !ReadNumber(s, "backward_speed", 0.001, 2, &p->backward_speed, error) ||
      !ReadNumber(s, "turn_speed", 0.001, 2, &p->turn_speed, error) ||
      !ReadNumber(s, "hard_turn_speed", 0.001, 2, &p->hard_turn_speed, error) ||
      !ReadNumber(s, "hard_turn_ratio", 0, 1, &p->hard_turn_ratio, error) ||
      !ReadNumber(s, "ahead_bearing", 0, kPi, &p->ahead_bearing, error) ||
      !ReadNumber(s, "at_nest", 0, 1, &p->at_nest, error) ||
      !ReadNumber(s, "at_source", 0, 1, &p->at_source, error) ||
      !ReadNumber(s, "at_beacon", 0, 1, &p->at_beacon, error) ||
      !ReadNumber(s, "centre_bearing", 0, kPi, &p->centre_bearing, error) ||
      !ReadNumber(s, "source_memory_s", 0, 60, &p->source_memory_s, error) ||
      !ReadNumber(s, "seat_s", 0, 10, &p->seat_s, error) ||
      !ReadNumber(s, "blind_drive_s", 0, 10, &p->blind_drive_s, error) ||
      !ReadNumber(s, "backup_s", 0, 10, &p->backup_s, error) ||
      !ReadNumber(s, "leave_s", 0, 10, &p->leave_s, error) ||
      !ReadNumber(s, "wander_hold_ticks", 1, 100, &hold, error) ||
      !ReadNumber(s, "min_blob_side", 1, 1000, &blob, error) ||
      !ReadNumber(s, "switch_ratio", 1, 100, &p->switch_ratio, error)) {
    return false;
  }
  p->wander_hold_ticks = static_cast<int>(hold);
  p->min_blob_side = static_cast<int>(blob);
  return true;
}

// ---- Vision: colour blobs, obstacle regions, the gripper. ----

// An inclusive box in OpenCV's 8-bit HSV (hue 0..179); lo_h > hi_h wraps through 0 (red).
struct Colour {
  std::string name;
  int lo_h, lo_s, lo_v, hi_h, hi_s, hi_v;
};

// The rendered SimBot arena's colours, and the Bupimo lab's (forager's own defaults).
const std::vector<Colour> kSimbotColours = {
    {"puck", 170, 120, 50, 10, 255, 255},    {"nest", 20, 120, 50, 35, 255, 255},
    {"source", 132, 120, 40, 155, 255, 255}, {"green", 45, 120, 40, 75, 255, 255},
    {"cyan", 82, 120, 40, 98, 255, 255},     {"obstacle", 105, 120, 40, 128, 255, 255}};
const std::vector<Colour> kBupimoColours = {
    {"puck", 40, 150, 40, 80, 238, 255},     {"nest", 20, 120, 50, 35, 255, 255},
    {"source", 132, 120, 40, 155, 255, 255}, {"green", 40, 246, 40, 80, 255, 255},
    {"cyan", 82, 120, 40, 98, 255, 255},     {"pink", 160, 80, 60, 169, 255, 255},
    {"obstacle", 0, 0, 0, 179, 255, 50}};

// x, y, width, height in fractions of the image.
struct Rect {
  double x, y, w, h;
};

struct Blob {
  double bearing = 0;   // rad, positive to the robot's left
  double distance = 1;  // proxy, smaller is closer
  double area = 0;      // pixels
};

struct Seen {
  std::map<std::string, std::vector<Blob>> blobs;  // by colour, nearest first
  bool can_forward = true, can_left = true, can_right = true;
  bool gripper_filled = false;
  const Blob* Nearest(const std::string& colour) const {
    auto it = blobs.find(colour);
    return it == blobs.end() || it->second.empty() ? nullptr : &it->second.front();
  }
  const Blob* Largest(const std::string& colour) const {
    auto it = blobs.find(colour);
    if (it == blobs.end() || it->second.empty()) return nullptr;
    return &*std::max_element(it->second.begin(), it->second.end(),
                              [](const Blob& a, const Blob& b) { return a.area < b.area; });
  }
};

// Where a pixel lies for the robot.
struct Camera {
  bool doughnut = false;
  // Doughnut (in pixels of geometry_w x geometry_h, scaled to the image).
  double geometry_w = 0, geometry_h = 0, cx = 0, cy = 0, inner = 0, outer = 1;
  bool mirrored = false;

  bool Locate(double x, double y, int w, int h, Blob* b) const {
    if (!doughnut) {
      // Mirrored equirectangular, 360 degrees: the right half is the robot's left.
      b->bearing = (x - 0.5 * (w - 1)) / w * 2 * kPi;
      b->distance = (h - 0.5 - y) / h;
      return true;
    }
    const double sx = geometry_w > 0 ? w / geometry_w : 1, sy = geometry_h > 0 ? h / geometry_h : 1;
    const double dx = x - ((cx + 0.5) * sx - 0.5), dy = y - ((cy + 0.5) * sy - 0.5);
    const double r = std::hypot(dx, dy), o = outer * sx;
    if (r < inner * sx || r > o) return false;
    b->bearing = std::atan2(mirrored ? dy : -dy, dx);
    b->distance = r / o;
    return true;
  }
};

cv::Rect ToPixels(const Rect& r, int w, int h) {
  cv::Rect px(static_cast<int>(r.x * w), static_cast<int>(r.y * h),
              std::max(1, static_cast<int>(r.w * w)), std::max(1, static_cast<int>(r.h * h)));
  return px & cv::Rect(0, 0, w, h);
}

// ---- The controller. ----

enum class Behaviour { kNone, kWander, kApproachNest, kApproachSource, kPickUp, kDeposit, kFollow };

struct Controller {
  Params p;
  Camera camera;
  std::mt19937_64 rng;
  std::string error;
  std::string description = "{}";
  cv::Mat hsv, mask, labels, stats, centroids;

  bool started = false, finished = false;
  int32_t last_kind = -1;
  std::string last_detail;
  Behaviour behaviour = Behaviour::kNone;
  double last_at_source = -1e9;
  double held_since = -1;   // the puck first showed as held (seating)
  double blind_since = -1;  // a centred puck dropped from view
  bool puck_was_centred = false;
  double deposit_since = -1;  // the deposit began
  int wander_draw = 2, wander_left = 0;
  std::string followed;  // the beacon followed, "" when none

  const std::vector<Colour>& Colours() const { return p.bupimo ? kBupimoColours : kSimbotColours; }

  bool See(const forager_image& img, Seen* seen) {
    if (img.data == nullptr || img.width <= 0 || img.height <= 0 ||
        (img.format != FORAGER_PIXEL_RGB8 && img.format != FORAGER_PIXEL_BGR8) ||
        img.stride < 3 * img.width) {
      error = "nearest_beacon: needs an RGB8 or BGR8 image, got format " +
              std::to_string(img.format) + " of " + std::to_string(img.width) + "x" +
              std::to_string(img.height);
      return false;
    }
    const int w = img.width, h = img.height;
    const cv::Mat view(h, w, CV_8UC3, const_cast<uint8_t*>(img.data), img.stride);
    cv::cvtColor(view, hsv,
                 img.format == FORAGER_PIXEL_RGB8 ? cv::COLOR_RGB2HSV : cv::COLOR_BGR2HSV);
    for (const Colour& c : Colours()) {
      if (c.lo_h <= c.hi_h) {
        cv::inRange(hsv, cv::Scalar(c.lo_h, c.lo_s, c.lo_v), cv::Scalar(c.hi_h, c.hi_s, c.hi_v),
                    mask);
      } else {
        cv::Mat upper;
        cv::inRange(hsv, cv::Scalar(c.lo_h, c.lo_s, c.lo_v), cv::Scalar(179, c.hi_s, c.hi_v), mask);
        cv::inRange(hsv, cv::Scalar(0, c.lo_s, c.lo_v), cv::Scalar(c.hi_h, c.hi_s, c.hi_v), upper);
        mask |= upper;
      }
      if (c.name == "obstacle") {
        // Thesis 4.5.2: any obstacle pixel in a region near the robot blocks that direction.
        const Rect ahead = p.bupimo ? Rect{0.601, 0.46, 0.05, 0.078} : Rect{0.40, 0.64, 0.20, 0.36};
        const Rect left =
            p.bupimo ? Rect{0.47, 0.2975, 0.06, 0.0664} : Rect{0.60, 0.75, 0.15, 0.25};
        const Rect right =
            p.bupimo ? Rect{0.47, 0.6348, 0.06, 0.0664} : Rect{0.25, 0.75, 0.15, 0.25};
        seen->can_forward = cv::countNonZero(mask(ToPixels(ahead, w, h))) == 0;
        seen->can_left = cv::countNonZero(mask(ToPixels(left, w, h))) == 0;
        seen->can_right = cv::countNonZero(mask(ToPixels(right, w, h))) == 0;
        continue;
      }
      if (c.name == "puck" && !p.bupimo) {
        // A held puck fills the patch between the gripper's arms.
        const cv::Rect g = ToPixels({0.47, 0.72, 0.06, 0.04}, w, h);
        seen->gripper_filled = cv::countNonZero(mask(g)) >= 0.4 * g.area();
      }
      const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
      std::vector<Blob>& out = seen->blobs[c.name];
      for (int k = 1; k < n; ++k) {
        if (stats.at<int>(k, cv::CC_STAT_WIDTH) < p.min_blob_side ||
            stats.at<int>(k, cv::CC_STAT_HEIGHT) < p.min_blob_side) {
          continue;
        }
        Blob b;
        b.area = stats.at<int>(k, cv::CC_STAT_AREA);
        if (camera.Locate(centroids.at<double>(k, 0), centroids.at<double>(k, 1), w, h, &b)) {
          out.push_back(b);
        }
      }
      std::sort(out.begin(), out.end(),
                [](const Blob& a, const Blob& b) { return a.distance < b.distance; });
    }
    return true;
  }

  // Under geometric perception (scene key forager_perception) the host gives its detections
  // instead of pixels: the same blobs (image x, y, area) and flags the vision above computes.
  void SeeDetections(const forager_percept& d, int w, int h, Seen* seen) const {
    seen->can_forward = d.can_move_forwards != 0;
    seen->can_left = d.can_turn_left != 0;
    seen->can_right = d.can_turn_right != 0;
    seen->gripper_filled = d.gripper_filled != 0;
    for (int k = 0; k < d.num_blobs && k < FORAGER_MAX_BLOBS; ++k) {
      const forager_blob& fb = d.blobs[k];
      const std::string name(fb.colour, strnlen(fb.colour, sizeof(fb.colour)));
      Blob b;
      b.area = fb.area;
      if (camera.Locate(fb.x, fb.y, w, h, &b)) seen->blobs[name].push_back(b);
    }
    for (auto& [name, blobs] : seen->blobs) {
      std::sort(blobs.begin(), blobs.end(),
                [](const Blob& a, const Blob& b) { return a.distance < b.distance; });
    }
  }

  // ---- Motions (thesis 5.1.3.1: turns stop one wheel, so a held puck stays). ----
  void Forwards(forager_command* c) const { c->left_mps = c->right_mps = p.forward_speed; }
  void Backwards(forager_command* c) const { c->left_mps = c->right_mps = -p.backward_speed; }
  void Turn(bool left, forager_command* c) const {
    c->left_mps = left ? 0 : p.turn_speed;
    c->right_mps = left ? p.turn_speed : 0;
  }
  void HardTurn(bool left, forager_command* c) const {
    const double back = -p.hard_turn_ratio * p.hard_turn_speed;
    c->left_mps = left ? back : p.hard_turn_speed;
    c->right_mps = left ? p.hard_turn_speed : back;
  }
  // Algorithm 5.1: AVOID COLLISION, then MOVE TO.
  void Avoid(const Seen& s, bool has_puck, forager_command* c) const {
    if (s.can_left) {
      HardTurn(true, c);
    } else if (s.can_right) {
      HardTurn(false, c);
    } else if (!has_puck) {
      Backwards(c);
    }  // boxed in with a puck: stop
  }
  void MoveTo(const Seen& s, double bearing, bool has_puck, forager_command* c) const {
    if (!s.can_forward) {
      Avoid(s, has_puck, c);
    } else if (std::fabs(bearing) <= p.ahead_bearing) {
      Forwards(c);
    } else {
      Turn(bearing > 0, c);
    }
  }
  // Algorithm 5.2: left, right or forwards, drawn every wander_hold_ticks ticks.
  void Wander(const Seen& s, bool has_puck, forager_command* c) {
    if (wander_left <= 0) {
      wander_draw = static_cast<int>(rng() % 3);
      wander_left = p.wander_hold_ticks;
    }
    --wander_left;
    if (!s.can_forward) {
      Avoid(s, has_puck, c);
    } else if (wander_draw == 2) {
      Forwards(c);
    } else {
      Turn(wander_draw == 0, c);
    }
  }

  // The visible beacon of its list to follow: the nearest (largest), keeping the one followed
  // unless another looks switch_ratio times larger.
  const Blob* ChooseBeacon(const Seen& s, std::string* colour) const {
    const Blob* best = nullptr;
    double best_size = 0;
    for (const std::string& name : p.beacons) {
      const Blob* b = s.Largest(name);
      if (b == nullptr) continue;
      const double size = b->area * (name == followed ? p.switch_ratio : 1.0);
      if (best == nullptr || size > best_size) {
        best = b;
        best_size = size;
        *colour = name;
      }
    }
    return best;
  }

  void Label(int32_t kind, const std::string& detail, double t, forager_command* c) {
    if (kind == last_kind && detail == last_detail) return;
    last_kind = kind;
    last_detail = detail;
    forager_event& e = c->events[c->num_events++];
    e.time_s = t;
    e.kind = kind;
    std::snprintf(e.detail, sizeof(e.detail), "%s", detail.c_str());
  }

  bool HasPuck(const forager_observation& obs, const Seen& s) const {
    if (!p.bupimo) return s.gripper_filled;
    // Zumo order: 0 left, 1 front-left, 2 front-right, 3 right; 6 = touching.
    return obs.num_proximity > 2 && obs.proximity[1] >= 5.5 && obs.proximity[2] >= 5.5;
  }

  bool Step(const forager_observation& obs, forager_command* c) {
    const double t = obs.time_s;
    if (!started) {
      started = true;
      Label(FORAGER_EVENT_EXPERIMENT_START, "", t, c);
    }
    Seen s;
    if (obs.percept != nullptr) {
      SeeDetections(*obs.percept, obs.image.width, obs.image.height, &s);
    } else if (!See(obs.image, &s)) {
      return false;
    }
    bool has_puck = HasPuck(obs, s);
    const Blob* nest = s.Nearest("nest");
    const Blob* source = s.Nearest("source");
    const Blob* puck = s.Nearest("puck");
    if (source != nullptr && source->distance < p.at_source) last_at_source = t;
    std::string colour = followed;
    const Blob* beacon = p.hsi ? ChooseBeacon(s, &colour) : nullptr;

    // A deposit runs to its end: back up, then turn away from the puck it left.
    if (deposit_since >= 0) {
      if (t - deposit_since < p.backup_s) {
        Backwards(c);
      } else if (t - deposit_since < p.backup_s + p.leave_s) {
        HardTurn(true, c);
      } else {
        deposit_since = -1;
      }
      if (deposit_since >= 0) {
        c->gripper = FORAGER_GRIPPER_OPEN;
        return Describe(t, s, has_puck, c);
      }
      has_puck = false;
    }
    // Seating: a puck that just showed as held is driven on a little before any turn.
    if (has_puck && behaviour == Behaviour::kPickUp && p.seat_s > 0) {
      if (held_since < 0) held_since = t;
      if (t - held_since < p.seat_s) {
        Forwards(c);
        c->gripper = FORAGER_GRIPPER_CLOSE;
        return Describe(t, s, has_puck, c);
      }
    }
    if (!has_puck) held_since = -1;

    const bool at_source =
        t - last_at_source <= (behaviour == Behaviour::kPickUp ? p.source_memory_s : 0.0);
    // A centred puck that vanished during a pick-up (under the camera): drive on blind a moment.
    if (behaviour == Behaviour::kPickUp && puck == nullptr && puck_was_centred && blind_since < 0 &&
        p.blind_drive_s > 0) {
      blind_since = t;
    }
    puck_was_centred = false;
    followed.clear();
    if (has_puck && nest != nullptr && nest->distance < p.at_nest) {
      behaviour = Behaviour::kDeposit;
      deposit_since = t;
      Label(FORAGER_EVENT_DEPOSIT, "", t, c);
      Backwards(c);
    } else if (has_puck && nest != nullptr) {
      behaviour = Behaviour::kApproachNest;
      Label(FORAGER_EVENT_APPROACH_NEST, "", t, c);
      MoveTo(s, nest->bearing, true, c);
    } else if (!has_puck && at_source && (puck != nullptr || blind_since >= 0)) {
      behaviour = Behaviour::kPickUp;
      Label(FORAGER_EVENT_PICK_UP, "", t, c);
      if (puck != nullptr && std::fabs(puck->bearing) <= p.centre_bearing) {
        Forwards(c);  // onto the centred puck
        puck_was_centred = true;
        blind_since = -1;
      } else if (puck != nullptr) {
        Turn(puck->bearing > 0, c);
        blind_since = -1;
      } else if (t - blind_since < p.blind_drive_s) {
        Forwards(c);  // the puck slipped under the camera's view
      } else {
        blind_since = -1;
        Wander(s, false, c);
      }
    } else if (!has_puck && source != nullptr) {
      behaviour = Behaviour::kApproachSource;
      Label(FORAGER_EVENT_APPROACH_SOURCE, "", t, c);
      MoveTo(s, source->bearing, false, c);
    } else if (beacon != nullptr) {
      behaviour = Behaviour::kFollow;
      followed = colour;
      Label(FORAGER_EVENT_FOLLOW_BEACON, colour, t, c);
      if (beacon->distance < p.at_beacon) {
        Wander(s, has_puck, c);  // at the beacon: wander around it, still following it
      } else {
        MoveTo(s, beacon->bearing, has_puck, c);
      }
    } else {
      behaviour = Behaviour::kWander;
      Label(has_puck ? FORAGER_EVENT_WANDER_WITH_PUCK : FORAGER_EVENT_WANDER_WITHOUT_PUCK, "", t,
            c);
      Wander(s, has_puck, c);
    }
    if (behaviour != Behaviour::kPickUp) blind_since = -1;
    c->gripper = has_puck ? FORAGER_GRIPPER_CLOSE : FORAGER_GRIPPER_OPEN;
    return Describe(t, s, has_puck, c);
  }

  bool Describe(double t, const Seen& s, bool has_puck, const forager_command* c) {
    static const char* const kNames[] = {"none",    "wander",  "approach_nest", "approach_source",
                                         "pick_up", "deposit", "follow_beacon"};
    json d = {{"controller", "nearest_beacon"},
              {"time_s", t},
              {"behaviour", kNames[static_cast<int>(behaviour)]},
              {"has_puck", has_puck},
              {"beacon", followed},
              {"beacons_known", p.beacons},
              {"can_forward", s.can_forward},
              {"left_mps", c->left_mps},
              {"right_mps", c->right_mps}};
    // What it sees: per colour, each blob's bearing (rad), distance (proxy) and area (pixels).
    d["seen"] = json::object();
    for (const auto& [name, blobs] : s.blobs) {
      for (const Blob& b : blobs) d["seen"][name].push_back({b.bearing, b.distance, b.area});
    }
    description = d.dump();
    return true;
  }
};

}  // namespace

// ---- The ABI (controller_abi.h). ----

EXPORT int32_t forager_controller_abi_version(void) { return FORAGER_CONTROLLER_ABI_VERSION; }

EXPORT const char* forager_controller_name(void) { return "nearest_beacon"; }

EXPORT forager_controller* forager_controller_create(const char* params_json, uint64_t seed,
                                                     char* error, size_t error_size) {
  auto* c = new Controller();
  std::string why;
  json doc = json::parse(params_json, nullptr, false);
  if (!ParseParams(params_json, &c->p, &why)) {
    std::snprintf(error, error_size, "%s", why.c_str());
    delete c;
    return nullptr;
  }
  // The doughnut's geometry, from the host (vision.geometry), when the profile is bupimo.
  if (c->p.bupimo) {
    c->camera.doughnut = true;
    const json g = doc.is_object() && doc.contains("vision") && doc["vision"].is_object()
                       ? doc["vision"].value("geometry", json::object())
                       : json::object();
    c->camera.geometry_w = g.value("width", 1024.0);
    c->camera.geometry_h = g.value("height", 768.0);
    c->camera.cx = g.value("cx", c->camera.geometry_w / 2 - 0.5);
    c->camera.cy = g.value("cy", c->camera.geometry_h / 2 - 0.5);
    c->camera.outer = g.value("outer_radius", c->camera.geometry_h / 2);
    c->camera.inner = g.value("inner_radius", 0.27 * c->camera.outer);
    c->camera.mirrored = g.value("mirrored", false);
  }
  c->rng.seed(seed);
  return reinterpret_cast<forager_controller*>(c);
}

EXPORT int32_t forager_controller_step(forager_controller* handle, const forager_observation* obs,
                                       forager_command* out) {
  auto* c = reinterpret_cast<Controller*>(handle);
  *out = forager_command();
  if (!c->Step(*obs, out)) {
    *out = forager_command();
    return 1;
  }
  return 0;
}

EXPORT void forager_controller_finish(forager_controller* handle, double time_s,
                                      forager_command* out) {
  auto* c = reinterpret_cast<Controller*>(handle);
  *out = forager_command();
  if (c->finished) return;
  c->finished = true;
  if (!c->started) {
    c->started = true;
    c->Label(FORAGER_EVENT_EXPERIMENT_START, "", time_s, out);
  }
  c->Label(FORAGER_EVENT_EXPERIMENT_END, "", time_s, out);
}

EXPORT const char* forager_controller_describe(forager_controller* handle) {
  return reinterpret_cast<Controller*>(handle)->description.c_str();
}

EXPORT const char* forager_controller_last_error(forager_controller* handle) {
  return reinterpret_cast<Controller*>(handle)->error.c_str();
}

EXPORT void forager_controller_destroy(forager_controller* handle) {
  delete reinterpret_cast<Controller*>(handle);
}

EXPORT const char* forager_event_name(int32_t kind) {
  static const char* const kNames[] = {
      "experiment_start", "wander_with_puck", "wander_without_puck",
      "approach_nest",    "approach_source",  "pick_up",
      "deposit",          "follow_beacon",    "experiment_end"};
  return kind >= 0 && kind <= FORAGER_EVENT_EXPERIMENT_END ? kNames[kind] : "";
}
