#include "forager/vision_params.h"

#include <cmath>
#include <initializer_list>
#include <set>
#include <sstream>

#include "forager/json_reader.h"

namespace forager {
namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr int kTag16h5Codes = 30;

ColourRange Colour(const char* name, Hsv lower, Hsv upper, bool blobs = true,
                   std::vector<int> tag_ids = {}) {
  ColourRange c;
  c.name = name;
  c.lower = lower;
  c.upper = upper;
  c.blobs = blobs;
  c.tag_ids = std::move(tag_ids);
  return c;
}

RegionRect Rect(double x, double y, double w, double h) { return RegionRect{x, y, w, h}; }

std::string Num(double d) {
  std::ostringstream s;
  s << d;
  return s.str();
}

// The vision section's value types on top of the one settings reader (forager/json_reader.h).
class Reader : public JsonReader {
 public:
  Reader(const json& j, std::string path, std::string* error)
      : JsonReader(j, "", std::move(path), error) {}

  // [h, s, v] with h in 0..179, s and v in 0..255.
  bool HsvValue(const std::string& key, Hsv* out) {
    const json* v = Find(key);
    if (v == nullptr) return ok();
    if (!v->is_array() || v->size() != 3) return Fail(key, "expected 3 numbers, got " + v->dump());
    int values[3];
    const int max[3] = {179, 255, 255};
    const char* names[3] = {"hue", "saturation", "value"};
    for (int i = 0; i < 3; ++i) {
      const json& e = (*v)[i];
      if (!e.is_number()) return Fail(key, "expected 3 numbers, got " + v->dump());
      const double d = e.get<double>();
      if (d != std::floor(d) || d < 0 || d > max[i]) {
        return Fail(key, std::string(names[i]) + " must be an integer in [0, " +
                             std::to_string(max[i]) + "] (OpenCV 8-bit HSV), got " + e.dump());
      }
      values[i] = static_cast<int>(d);
    }
    *out = Hsv{values[0], values[1], values[2]};
    return true;
  }

  // [x, y, width, height] in fractions of the image.
  bool Region(const std::string& key, RegionRect* out) {
    const json* v = Find(key);
    if (v == nullptr) return ok();
    const std::string expected = "expected 4 numbers [x, y, width, height] (fractions), got ";
    if (!v->is_array() || v->size() != 4) return Fail(key, expected + v->dump());
    double d[4];
    for (int i = 0; i < 4; ++i) {
      if (!(*v)[i].is_number()) return Fail(key, expected + v->dump());
      d[i] = (*v)[i].get<double>();
    }
    *out = RegionRect{d[0], d[1], d[2], d[3]};
    return true;
  }

  // A list of AprilTag 16h5 ids.
  bool TagIds(const std::string& key, std::vector<int>* out) {
    const json* v = Find(key);
    if (v == nullptr) return ok();
    if (!v->is_array()) return Fail(key, "expected a list of tag ids, got " + v->dump());
    std::vector<int> ids;
    for (const json& e : *v) {
      if (!e.is_number_integer() || e.get<int64_t>() < 0 || e.get<int64_t>() >= kTag16h5Codes) {
        return Fail(key, "tag ids are integers in [0, 29] (family 16h5), got " + e.dump());
      }
      ids.push_back(e.get<int>());
    }
    *out = std::move(ids);
    return true;
  }
};

bool ValidName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

bool ParseColour(const json& j, const std::string& path, bool is_new, ColourRange* c,
                 std::string* error) {
  Reader r(j, path, error);
  if (!r.IsObject()) return false;
  if (is_new && (j.find("lower") == j.end() || j.find("upper") == j.end())) {
    *error = path + ": a new colour needs \"lower\" and \"upper\"";
    return false;
  }
  return r.HsvValue("lower", &c->lower) && r.HsvValue("upper", &c->upper) &&
         r.Bool("blobs", &c->blobs) && r.TagIds("tags", &c->tag_ids) &&
         r.Bool("require_tag", &c->require_tag) && r.Finish();
}

bool ParseColours(const json& j, VisionParams* p, std::string* error) {
  const std::string path = "vision.colours";
  if (!j.is_object()) {
    *error = path + ": expected an object of colour name -> {lower, upper, ...}, got " + j.dump();
    return false;
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& name = it.key();
    const std::string cpath = path + "." + name;
    if (!ValidName(name)) {
      *error = cpath + ": colour names use a-z, 0-9 and _ only";
      return false;
    }
    auto existing = p->colours.end();
    for (auto c = p->colours.begin(); c != p->colours.end(); ++c) {
      if (c->name == name) existing = c;
    }
    if (it.value().is_null()) {
      if (existing != p->colours.end()) p->colours.erase(existing);
      continue;
    }
    if (existing != p->colours.end()) {
      if (!ParseColour(it.value(), cpath, false, &*existing, error)) return false;
    } else {
      ColourRange c;
      c.name = name;
      if (!ParseColour(it.value(), cpath, true, &c, error)) return false;
      p->colours.push_back(std::move(c));
    }
  }
  return true;
}

bool ParseGeometry(const json& j, Geometry* g, std::string* error) {
  Reader r(j, "vision.geometry", error);
  if (!r.IsObject()) return false;
  int projection = g->projection == Projection::kDoughnut ? 1 : 0;
  if (!r.Choice("projection", {"equirectangular", "doughnut"}, &projection)) return false;
  g->projection = projection == 1 ? Projection::kDoughnut : Projection::kEquirectangular;
  if (!r.Int("width", &g->width, 1, 1 << 15) || !r.Int("height", &g->height, 1, 1 << 15)) {
    return false;
  }
  const bool equirectangular = g->projection == Projection::kEquirectangular;
  // Keys of the other projection are refused, so that a file cannot silently calibrate nothing.
  for (const char* key : {"hfov_deg"}) {
    if (!equirectangular && j.find(key) != j.end()) {
      return r.Fail(key, "only for the equirectangular projection");
    }
  }
  for (const char* key : {"cx", "cy", "inner_radius", "outer_radius", "mirrored"}) {
    if (equirectangular && j.find(key) != j.end()) {
      return r.Fail(key, "only for the doughnut projection");
    }
  }
  double hfov_deg = g->hfov * 180.0 / kPi;
  if (!r.Number("hfov_deg", &hfov_deg, 0, 360, true)) return false;
  g->hfov = hfov_deg * kPi / 180.0;
  return r.Number("cx", &g->cx, -1e6, 1e6) && r.Number("cy", &g->cy, -1e6, 1e6) &&
         r.Number("inner_radius", &g->inner_radius, 0, 1e6) &&
         r.Number("outer_radius", &g->outer_radius, 0, 1e6, true) &&
         r.Bool("mirrored", &g->mirrored) && r.Finish();
}

bool ParseObstacle(const json& j, ObstacleParams* o, std::string* error) {
  Reader r(j, "vision.obstacle", error);
  return r.IsObject() && r.String("colour", &o->colour) && r.Region("ahead", &o->ahead) &&
         r.Region("left", &o->left) && r.Region("right", &o->right) && r.Finish();
}

bool ParseGripper(const json& j, GripperParams* g, std::string* error) {
  Reader r(j, "vision.gripper", error);
  return r.IsObject() && r.Bool("enabled", &g->enabled) && r.String("colour", &g->colour) &&
         r.Region("region", &g->region) && r.Number("fill", &g->fill, 0, 1, true) && r.Finish();
}

bool ParseTags(const json& j, TagParams* t, std::string* error) {
  Reader r(j, "vision.tags", error);
  return r.IsObject() && r.Bool("enabled", &t->enabled) &&
         r.Number("decimate", &t->decimate, 1, 16) && r.Number("sigma", &t->sigma, 0, 10) &&
         r.Int("max_hamming", &t->max_hamming, 0, 2) &&
         r.Number("min_margin", &t->min_margin, 0, 1e6) &&
         r.Bool("refine_edges", &t->refine_edges) &&
         r.Number("link_factor", &t->link_factor, 0, 1e3, true) && r.Finish();
}

bool ValidRegion(const RegionRect& rr, const std::string& path, std::string* error) {
  constexpr double kEps = 1e-9;
  const bool ok = rr.x >= 0 && rr.y >= 0 && rr.width > 0 && rr.height > 0 &&
                  rr.x + rr.width <= 1 + kEps && rr.y + rr.height <= 1 + kEps;
  if (!ok) {
    *error = path + ": expected x, y >= 0, width, height > 0, x + width <= 1 and y + height <= 1" +
             " (fractions of the image), got [" + Num(rr.x) + ", " + Num(rr.y) + ", " +
             Num(rr.width) + ", " + Num(rr.height) + "]";
  }
  return ok;
}

json HsvJson(const Hsv& c) { return json::array({c.h, c.s, c.v}); }
json RegionJson(const RegionRect& r) { return json::array({r.x, r.y, r.width, r.height}); }

}  // namespace

bool ColourRange::Contains(int h, int s, int v) const {
  if (s < lower.s || s > upper.s || v < lower.v || v > upper.v) return false;
  if (WrapsHue()) return h >= lower.h || h <= upper.h;
  return h >= lower.h && h <= upper.h;
}

VisionParams::VisionParams() : VisionParams(ProfileKind::kSimbot) {}

VisionParams::VisionParams(ProfileKind kind) : geometry(Geometry::Default(kind)) {
  if (kind == ProfileKind::kSimbot) {
    // Pure rendered colours under uniform light: saturation stays high, value follows shading.
    colours = {
        Colour("puck", {170, 120, 50}, {10, 255, 255}),     // red, hue wraps through 0
        Colour("nest", {20, 120, 50}, {35, 255, 255}),      // yellow (hue 30)
        Colour("source", {132, 120, 40}, {155, 255, 255}),  // purple (0.6, 0, 0.9): hue 140
        Colour("green", {45, 120, 40}, {75, 255, 255}),     // beacon (hue 60)
        Colour("cyan", {82, 120, 40}, {98, 255, 255}),      // beacon (hue 90)
        Colour("obstacle", {105, 120, 40}, {128, 255, 255}, false),  // blue (hue 120)
        // Beacons of generated scenes (models/generate.py scene), in the hue gaps the colours
        // above leave: pink (1, 0, 0.6) hue 162, 7 from the source and 8 from the puck range;
        // orange (1, 0.5, 0) hue 15, 5 from the puck and the nest. Rendered materials keep
        // their hue within 1 under the headlight (models/README.md, "Colours"). Orange needs
        // saturation 200: the Bupimo blocks' wood has hue 16 at saturation 131.
        Colour("pink", {157, 120, 40}, {168, 255, 255}),
        Colour("orange", {12, 200, 50}, {18, 255, 255}),
    };
    // Close to the robot = low in the image (thesis Figure 4.12). The image is mirrored: the
    // robot's right is left of the centre column x = 0.5. The SimBot's own gripper covers
    // x 0.41..0.59 from row 0.66 down (measured in the rendered scene), so "ahead" starts
    // just above its tip: a wall straight ahead (blue bar 0..5 cm, eye at 5.5 cm) enters it
    // about 0.37 m from the eye, still short of a nest 25 cm from its wall; the side regions
    // see the bottom quarter, a wall within about 0.2 m.
    obstacle.ahead = Rect(0.40, 0.64, 0.20, 0.36);  // +-36 degrees
    obstacle.right = Rect(0.25, 0.75, 0.15, 0.25);  // 36..90 degrees to the right
    obstacle.left = Rect(0.60, 0.75, 0.15, 0.25);   // 36..90 degrees to the left
    // A held puck shows between the gripper's arms, rows 0.71..0.77 (models/params/simbot.json).
    gripper.enabled = true;
    gripper.region = Rect(0.47, 0.72, 0.06, 0.04);
    gripper.fill = 0.4;
    tags.enabled = false;
  } else {
    // The project's Bupimo arena (models/bupimo/): green pucks, black walls and robots, the
    // SimBot's nest, source and beacon colours, each marker also carrying a tag (thesis 4.6,
    // 5.3.2). Puck green (0.1, 0.7, 0.1) and beacon green (0, 1, 0) share a hue; saturation
    // tells them apart (about 219 against 255). Real camera images need calibrated ranges.
    colours = {
        Colour("puck", {40, 150, 40}, {80, 238, 255}),                 // green, S ~219
        Colour("nest", {20, 120, 50}, {35, 255, 255}, true, {0}),      // yellow + tag 0
        Colour("source", {132, 120, 40}, {155, 255, 255}, true, {1}),  // purple + tag 1
        Colour("green", {40, 246, 40}, {80, 255, 255}, true, {2}),     // beacon + tag 2
        Colour("cyan", {82, 120, 40}, {98, 255, 255}, true, {3}),      // beacon + tag 3
        Colour("pink", {160, 80, 60}, {169, 255, 255}, true, {4}),     // hand-held beacon + tag 4
        Colour("obstacle", {0, 0, 0}, {179, 255, 50}, false),          // black walls and robots
        Colour("orange", {12, 200, 60}, {18, 255, 255}, true, {5}),    // beacon + tag 5 (not wood)
    };
    // Doughnut centred in the image, x axis forwards: ahead is right of the centre, the
    // robot's left above it (not mirrored), just outside the inner radius (thesis Figure 4.13).
    obstacle.ahead = Rect(0.60, 0.44, 0.08, 0.12);
    obstacle.left = Rect(0.44, 0.30, 0.12, 0.08);
    obstacle.right = Rect(0.44, 0.62, 0.12, 0.08);
    gripper.enabled = false;  // the Bupimo's proximity sensors tell it holds a puck
    gripper.region = Rect(0.60, 0.47, 0.04, 0.06);
    gripper.fill = 0.5;
    tags.enabled = true;
  }
}

const ColourRange* VisionParams::FindColour(const std::string& name) const {
  for (const ColourRange& c : colours) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

VisionParams DefaultVisionParams(ProfileKind kind) { return VisionParams(kind); }

bool ValidateVisionParams(const VisionParams& p, std::string* error) {
  if (p.colours.size() > static_cast<size_t>(kMaxColours)) {
    *error = "vision.colours: at most " + std::to_string(kMaxColours) + " colours, got " +
             std::to_string(p.colours.size());
    return false;
  }
  std::set<std::string> names;
  std::set<int> ids;
  for (const ColourRange& c : p.colours) {
    const std::string path = "vision.colours." + c.name;
    if (!ValidName(c.name)) {
      *error = path + ": colour names use a-z, 0-9 and _ only";
      return false;
    }
    if (!names.insert(c.name).second) {
      *error = path + ": defined twice";
      return false;
    }
    const Hsv lo = c.lower;
    const Hsv hi = c.upper;
    if (lo.h < 0 || lo.h > 179 || hi.h < 0 || hi.h > 179 || lo.s < 0 || hi.s > 255 || lo.v < 0 ||
        hi.v > 255) {
      *error = path + ": HSV bounds out of range (hue 0..179, saturation and value 0..255)";
      return false;
    }
    if (lo.s > hi.s || lo.v > hi.v) {
      *error = path + ": lower saturation and value must not exceed upper ones (only the hue " +
               "may wrap)";
      return false;
    }
    for (int id : c.tag_ids) {
      if (id < 0 || id >= kTag16h5Codes) {
        *error = path + ".tags: tag ids are in [0, 29] (family 16h5), got " + std::to_string(id);
        return false;
      }
      if (!ids.insert(id).second) {
        *error = path + ".tags: tag id " + std::to_string(id) + " belongs to two colours";
        return false;
      }
    }
    if (c.require_tag && c.tag_ids.empty()) {
      *error = path + ".require_tag: the colour has no tags";
      return false;
    }
  }
  if (p.FindColour(p.obstacle.colour) == nullptr) {
    *error =
        "vision.obstacle.colour: no colour named \"" + p.obstacle.colour + "\" in vision.colours";
    return false;
  }
  if (!ValidRegion(p.obstacle.ahead, "vision.obstacle.ahead", error) ||
      !ValidRegion(p.obstacle.left, "vision.obstacle.left", error) ||
      !ValidRegion(p.obstacle.right, "vision.obstacle.right", error)) {
    return false;
  }
  if (p.gripper.enabled) {
    if (p.FindColour(p.gripper.colour) == nullptr) {
      *error =
          "vision.gripper.colour: no colour named \"" + p.gripper.colour + "\" in vision.colours";
      return false;
    }
    if (!ValidRegion(p.gripper.region, "vision.gripper.region", error)) return false;
  }
  if (!(p.gripper.fill > 0 && p.gripper.fill <= 1)) {
    *error = "vision.gripper.fill: expected a number in (0, 1]";
    return false;
  }
  const Geometry& g = p.geometry;
  if (g.width <= 0 || g.height <= 0) {
    *error = "vision.geometry: width and height must be positive";
    return false;
  }
  if (g.projection == Projection::kDoughnut && !(g.outer_radius > g.inner_radius)) {
    *error = "vision.geometry.outer_radius: must exceed inner_radius (" + Num(g.inner_radius) +
             "), got " + Num(g.outer_radius);
    return false;
  }
  if (!(p.min_blob_area >= 0)) {
    *error = "vision.min_blob_area: expected a number >= 0";
    return false;
  }
  return true;
}

bool ParseVisionParams(const nlohmann::json& j, VisionParams* out, std::string* error) {
  Reader r(j, "vision", error);
  if (!r.IsObject()) return false;
  VisionParams p = *out;

  // The profile first: it picks the defaults everything else is applied to.
  int profile = p.profile() == ProfileKind::kBupimo ? 1 : 0;
  if (j.find("profile") != j.end()) {
    if (!r.Choice("profile", {"simbot", "bupimo"}, &profile)) return false;
    p = VisionParams(profile == 1 ? ProfileKind::kBupimo : ProfileKind::kSimbot);
  } else {
    r.Find("profile");
  }
  int method = p.method == ColourMethod::kPerColour ? 1 : 0;
  if (!r.Choice("method", {"single_pass", "per_colour"}, &method)) return false;
  p.method = method == 1 ? ColourMethod::kPerColour : ColourMethod::kSinglePass;
  if (!r.Number("min_blob_area", &p.min_blob_area, 0, 1e9)) return false;

  if (const json* g = r.Object("geometry"); g != nullptr) {
    if (!ParseGeometry(*g, &p.geometry, error)) return false;
  }
  if (!r.ok()) return false;
  if (const json* c = r.Find("colours"); c != nullptr) {
    if (!ParseColours(*c, &p, error)) return false;
  }
  if (const json* o = r.Object("obstacle"); o != nullptr) {
    if (!ParseObstacle(*o, &p.obstacle, error)) return false;
  }
  if (!r.ok()) return false;
  if (const json* g = r.Object("gripper"); g != nullptr) {
    if (!ParseGripper(*g, &p.gripper, error)) return false;
  }
  if (!r.ok()) return false;
  if (const json* t = r.Object("tags"); t != nullptr) {
    if (!ParseTags(*t, &p.tags, error)) return false;
  }
  if (!r.ok()) return false;
  if (!r.Finish()) return false;
  if (!ValidateVisionParams(p, error)) return false;
  *out = std::move(p);
  return true;
}

nlohmann::json VisionParamsToJson(const VisionParams& p) {
  json j;
  j["profile"] = ProfileName(p.profile());
  j["method"] = p.method == ColourMethod::kPerColour ? "per_colour" : "single_pass";
  j["min_blob_area"] = p.min_blob_area;
  const Geometry& g = p.geometry;
  json geometry = {
      {"projection", ProjectionName(g.projection)}, {"width", g.width}, {"height", g.height}};
  if (g.projection == Projection::kEquirectangular) {
    geometry["hfov_deg"] = g.hfov * 180.0 / kPi;
  } else {
    geometry["cx"] = g.cx;
    geometry["cy"] = g.cy;
    geometry["inner_radius"] = g.inner_radius;
    geometry["outer_radius"] = g.outer_radius;
    geometry["mirrored"] = g.mirrored;
  }
  j["geometry"] = geometry;
  json colours = json::object();
  for (const ColourRange& c : p.colours) {
    colours[c.name] = {{"lower", HsvJson(c.lower)},
                       {"upper", HsvJson(c.upper)},
                       {"blobs", c.blobs},
                       {"tags", c.tag_ids},
                       {"require_tag", c.require_tag}};
  }
  // Colours the defaults have but p lacks are removed explicitly, so the text reproduces p.
  for (const ColourRange& c : VisionParams(p.profile()).colours) {
    if (p.FindColour(c.name) == nullptr) colours[c.name] = nullptr;
  }
  j["colours"] = colours;
  j["obstacle"] = {{"colour", p.obstacle.colour},
                   {"ahead", RegionJson(p.obstacle.ahead)},
                   {"left", RegionJson(p.obstacle.left)},
                   {"right", RegionJson(p.obstacle.right)}};
  j["gripper"] = {{"enabled", p.gripper.enabled},
                  {"colour", p.gripper.colour},
                  {"region", RegionJson(p.gripper.region)},
                  {"fill", p.gripper.fill}};
  j["tags"] = {{"enabled", p.tags.enabled},
               {"decimate", p.tags.decimate},
               {"sigma", p.tags.sigma},
               {"max_hamming", p.tags.max_hamming},
               {"min_margin", p.tags.min_margin},
               {"refine_edges", p.tags.refine_edges},
               {"link_factor", p.tags.link_factor}};
  return j;
}

}  // namespace forager
