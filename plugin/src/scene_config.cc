#include "forager/scene_config.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <regex>
#include <sstream>

#include "forager/mujoco_util.h"

namespace forager {
namespace {

const char* kPrefix = "forager_";
const char* kPriorityPrefix = "forager_priority_";

std::string Name(const mjModel* m, int adr) { return std::string(m->names + adr); }

std::string Folder(const std::string& path) {
  size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

constexpr int kMaxPixels = 16384;  // a camera image's or cube face's side

// True when v is a whole number in [lo, hi] (so it converts to int).
bool Whole(mjtNum v, int lo, int hi) { return v == std::floor(v) && v >= lo && v <= hi; }

bool ReadPositive(const std::string& key, const mjtNum* v, int size, double* out,
                  std::string* why) {
  if (size != 1 || !(v[0] > 0) || !std::isfinite(v[0])) {
    *why = key + ": expected one number > 0";
    return false;
  }
  *out = v[0];
  return true;
}

// The planar joints of body `b` named `name`: slide `<name>_x`, slide `<name>_y`, hinge
// `<name>_yaw`, in this order and consecutive, so that qpos[adr .. adr + 2] is (x, y, heading).
bool FindPlanarJoints(const mjModel* m, const std::string& name, int b, int* qpos_adr,
                      int* qvel_adr, std::string* problem) {
  static const char* const kSuffix[3] = {"_x", "_y", "_yaw"};
  int first = -1;
  for (int k = 0; k < 3; ++k) {
    const std::string jname = name + kSuffix[k];
    const int j = mj_name2id(m, mjOBJ_JOINT, jname.c_str());
    const int type = k < 2 ? mjJNT_SLIDE : mjJNT_HINGE;
    if (j < 0 || m->jnt_bodyid[j] != b || m->jnt_type[j] != type || (k > 0 && j != first + k)) {
      *problem = "needs planar joints '" + name + "_x', '" + name + "_y' (slides) and '" + name +
                 "_yaw' (hinge), in this order, on its own body (docs/CONVENTIONS.md); '" + jname +
                 "' is " + (j < 0 ? "missing" : "not as required");
      return false;
    }
    if (k == 0) first = j;
  }
  *qpos_adr = m->jnt_qposadr[first];
  *qvel_adr = m->jnt_dofadr[first];
  return true;
}

}  // namespace

const char* RobotKindName(RobotKind kind) {
  switch (kind) {
    case RobotKind::kSimBot:
      return "simbot";
    case RobotKind::kBupimo:
      return "bupimo";
    case RobotKind::kBeacon:
      return "beacon";
  }
  return "?";
}

CameraConfig SceneCameraConfig(const SceneConfig& c) {
  CameraConfig cam;
  cam.width = c.camera_width;
  cam.height = c.camera_height;
  cam.hfov_deg = c.camera_hfov_deg;
  cam.vfov_deg = c.camera_vfov_deg;
  cam.face_size = c.camera_face_size;
  cam.far = c.camera_far;
  cam.mesh_slices = c.camera_mesh_slices;
  cam.mesh_stacks = c.camera_mesh_stacks;
  cam.sighting = c.camera_sighting;
  cam.batched = c.camera_batched;
  if (c.camera_doughnut) {
    cam.projection = Projection::kDoughnut;
    cam.doughnut = c.doughnut;
  }
  return cam;
}

const std::vector<std::string>& KnownSceneKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = {"forager_control_hz",
                                  "forager_camera",
                                  "forager_camera_far",
                                  "forager_profile",
                                  "forager_params",
                                  "forager_operator",
                                  "forager_camera_doughnut",
                                  "forager_camera_tessellation",
                                  "forager_camera_sighting",
                                  "forager_perception",
                                  "forager_camera_renderer",
                                  "forager_beacon_contacts",
                                  "forager_pixy"};
    int n = 0;
    const char* const* rules = RuleKeys(&n);
    k.insert(k.end(), rules, rules + n);
    return k;
  }();
  return keys;
}

bool IsTextSceneKey(const std::string& key) {
  return key == "forager_profile" || key == "forager_params" || key == "forager_operator" ||
         key == "forager_camera_sighting" || key == "forager_perception" ||
         key == "forager_camera_renderer" || key == "forager_beacon_contacts" ||
         key.rfind(kPriorityPrefix, 0) == 0;
}

namespace {

// One of the scene's <custom> fields, or a --set that replaces or adds it.
struct CustomField {
  std::string key;
  bool text = false;
  std::vector<mjtNum> numbers;  // a numeric field's data
  std::string value;            // a text field's data
  bool from_set = false;
};

// The scene's forager_ fields, then `set` applied: numbers separated by spaces for a numeric
// key, the text as it is for a text key.
bool CustomFields(const mjModel* m, const std::map<std::string, std::string>& set,
                  std::vector<CustomField>* out, std::string* why) {
  for (int i = 0; i < m->nnumeric; ++i) {
    CustomField f;
    f.key = Name(m, m->name_numericadr[i]);
    if (f.key.rfind(kPrefix, 0) != 0) continue;  // not ours
    const mjtNum* v = m->numeric_data + m->numeric_adr[i];
    f.numbers.assign(v, v + m->numeric_size[i]);
    out->push_back(std::move(f));
  }
  for (int i = 0; i < m->ntext; ++i) {
    CustomField f;
    f.key = Name(m, m->name_textadr[i]);
    if (f.key.rfind(kPrefix, 0) != 0) continue;
    f.text = true;
    f.value = m->text_data + m->text_adr[i];
    out->push_back(std::move(f));
  }
  const std::vector<std::string>& known = KnownSceneKeys();
  for (const auto& entry : set) {
    // Named copies: a lambda below needs `key`, and C++17 lambdas cannot capture a structured
    // binding (clang refuses it).
    const std::string& key = entry.first;
    const std::string& value = entry.second;
    CustomField f;
    f.key = key;
    f.text = IsTextSceneKey(key);
    f.value = value;
    f.from_set = true;
    if (!f.text && std::find(known.begin(), known.end(), key) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      *why =
          "--set " + key + ": not a scene setting (known: " + list + ", forager_priority_<robot>)";
      return false;
    }
    if (!f.text) {
      std::istringstream in(value);
      std::string word;
      while (in >> word) {
        char* end = nullptr;
        const double x = std::strtod(word.c_str(), &end);
        if (end == word.c_str() || *end != '\0' || !std::isfinite(x)) {
          *why = "--set " + key + "=" + value + ": '" + word + "' is not a number";
          return false;
        }
        f.numbers.push_back(x);
      }
      if (f.numbers.empty()) {
        *why = "--set " + key + "=: a numeric setting needs at least one number";
        return false;
      }
    }
    auto same =
        std::find_if(out->begin(), out->end(), [&](const CustomField& g) { return g.key == key; });
    if (same != out->end()) {
      *same = std::move(f);
    } else {
      out->push_back(std::move(f));
    }
  }
  return true;
}

}  // namespace

bool ReadSceneConfig(const mjModel* m, const std::string& scene_path, SceneConfig* out,
                     std::string* error, const std::map<std::string, std::string>& set) {
  SceneConfig c;
  std::string why;
  auto fail = [&](const std::string& what) {
    *error = scene_path + ": " + what;
    return false;
  };
  std::map<std::string, std::string> priority_texts;
  std::vector<CustomField> fields;
  if (!CustomFields(m, set, &fields, &why)) return fail(why);
  // A field's message says when the value came from --set.
  auto from = [](const CustomField& f) { return f.from_set ? std::string("--set ") : ""; };

  // Numeric custom fields.
  for (const CustomField& f : fields) {
    if (f.text) continue;
    const std::string& key = f.key;
    const mjtNum* v = f.numbers.data();
    int n = static_cast<int>(f.numbers.size());
    bool ok = true;
    bool rule = false;  // a world rule (forager/experiment_rules.h)
    const bool rule_ok = ReadRuleKey(key, v, n, &c.rules, &rule, &why);
    if (rule) {
      ok = rule_ok;
    } else if (key == "forager_control_hz") {
      ok = ReadPositive(key, v, n, &c.control_hz, &why);
      // At most one control tick per physics step (World::ControlIfDue): faster would silently
      // run at the physics rate (docs/CONVENTIONS.md).
      if (ok && c.control_hz * m->opt.timestep > 1 + 1e-9) {
        ok = false;
        std::ostringstream msg;
        msg << key << ": " << c.control_hz << " Hz is more than one tick per physics step "
            << "(timestep " << m->opt.timestep << " s: at most " << 1 / m->opt.timestep << " Hz)";
        why = msg.str();
      }
    } else if (key == "forager_camera_far") {
      ok = ReadPositive(key, v, n, &c.camera_far, &why);
    } else if (key == "forager_camera") {
      if (n != 5) {
        ok = false;
        why = key + ": expected 5 numbers (width height hfov_deg vfov_deg face_size), found " +
              std::to_string(n);
      } else if (!Whole(v[0], 1, kMaxPixels) || !Whole(v[1], 1, kMaxPixels) ||
                 !Whole(v[4], 1, kMaxPixels)) {
        ok = false;
        why = key + ": width, height and face_size must be whole numbers from 1 to " +
              std::to_string(kMaxPixels);
      } else {
        c.camera_width = static_cast<int>(v[0]);
        c.camera_height = static_cast<int>(v[1]);
        c.camera_hfov_deg = v[2];
        c.camera_vfov_deg = v[3];
        c.camera_face_size = static_cast<int>(v[4]);
      }
    } else if (key == "forager_camera_tessellation") {
      if (n != 2 || !Whole(v[0], 3, 1000) || !Whole(v[1], 2, 1000)) {
        ok = false;
        why = key + ": expected 2 whole numbers (slices 3 to 1000, stacks 2 to 1000)";
      } else {
        c.camera_mesh_slices = static_cast<int>(v[0]);
        c.camera_mesh_stacks = static_cast<int>(v[1]);
      }
    } else if (key == "forager_camera_doughnut") {
      if (n != 6) {
        ok = false;
        why = key +
              ": expected 6 numbers (cx cy inner_radius outer_radius elev_inner_deg "
              "elev_outer_deg), found " +
              std::to_string(n);
      } else {
        c.camera_doughnut = true;
        c.doughnut.cx = v[0];
        c.doughnut.cy = v[1];
        c.doughnut.inner_radius = v[2];
        c.doughnut.outer_radius = v[3];
        c.doughnut.elev_inner_deg = v[4];
        c.doughnut.elev_outer_deg = v[5];
      }
    } else if (key == "forager_pixy") {
      if (n != 4) {
        ok = false;
        why = key + ": expected 4 numbers (hfov_deg vfov_deg rows signature), found " +
              std::to_string(n);
      } else if (!(v[0] > 0 && v[0] < 170) || !(v[1] > 0 && v[1] < 170)) {
        ok = false;
        why = key + ": the fields of view must lie between 0 and 170 degrees";
      } else if (!Whole(v[2], 8, 800) || !Whole(v[3], 1, 7)) {
        ok = false;
        why = key + ": rows must be a whole number from 8 to 800, signature from 1 to 7";
      } else {
        c.pixy = true;
        c.pixy_hfov_deg = v[0];
        c.pixy_vfov_deg = v[1];
        c.pixy_rows = static_cast<int>(v[2]);
        c.pixy_signature = static_cast<int>(v[3]);
      }
    } else {
      ok = false;
      why = "unknown numeric custom field '" + key + "' (known: see docs/CONVENTIONS.md)";
    }
    if (!ok) return fail(from(f) + why);
  }

  // Text custom fields.
  std::string params_rel = "params/simbot.json";
  for (const CustomField& f : fields) {
    if (!f.text) continue;
    const std::string& key = f.key;
    const std::string& value = f.value;
    auto fail = [&](const std::string& what) {
      *error = scene_path + ": " + from(f) + what;
      return false;
    };
    if (key == "forager_profile") {
      if (value != "simbot" && value != "bupimo") {
        return fail(key + ": expected 'simbot' or 'bupimo', found '" + value + "'");
      }
      c.profile = value;
    } else if (key == "forager_params") {
      params_rel = value;
    } else if (key == "forager_operator") {
      c.operator_spec = value;
    } else if (key == "forager_camera_renderer") {
      if (value != "batched" && value != "mujoco") {
        return fail(key + ": expected 'batched' or 'mujoco', found '" + value + "'");
      }
      c.camera_batched = value == "batched";
    } else if (key == "forager_perception") {
      if (value != "rendered" && value != "geometric") {
        return fail(key + ": expected 'rendered' or 'geometric', found '" + value + "'");
      }
      c.perception = value;
    } else if (key == "forager_beacon_contacts") {
      if (value != "all" && value != "walls" && value != "held") {
        return fail(key + ": expected 'all', 'walls' or 'held', found '" + value + "'");
      }
      c.beacon_contacts = value;
    } else if (key == "forager_camera_sighting") {
      // "NAME RANGE NAME RANGE ...": geoms whose name matches NAME (one '*' stands for any
      // text) are drawn by the robots' cameras only within RANGE m of the eye.
      std::istringstream in(value);
      std::string name, range_text;
      while (in >> name) {
        if (!(in >> range_text)) {
          return fail(key + ": '" + name + "' has no range (expected NAME RANGE pairs)");
        }
        char* end = nullptr;
        const double range = std::strtod(range_text.c_str(), &end);
        if (end == range_text.c_str() || *end != '\0' || !(range > 0) || !std::isfinite(range)) {
          return fail(key + ": range of '" + name + "' must be a number of metres > 0, found '" +
                      range_text + "'");
        }
        bool matched = false;
        for (int g = 0; g < m->ngeom && !matched; ++g) {
          matched = NameMatchesPattern(Name(m, m->name_geomadr[g]), name);
        }
        if (!matched) return fail(key + ": no geom is named like '" + name + "'");
        c.camera_sighting.push_back({name, range});
      }
    } else if (key.rfind(kPriorityPrefix, 0) == 0) {
      priority_texts[key.substr(std::string(kPriorityPrefix).size())] = value;
    } else {
      return fail("unknown text custom field '" + key + "' (known: see docs/CONVENTIONS.md)");
    }
  }
  if (c.camera_doughnut) {
    SphericalMapConfig mc;
    const CameraConfig cam = SceneCameraConfig(c);
    mc.projection = cam.projection;
    mc.width = cam.width;
    mc.height = cam.height;
    mc.face_size = cam.face_size;
    mc.doughnut = cam.doughnut;
    const std::string problem = ValidateSphericalMapConfig(mc);
    if (!problem.empty()) {
      std::ostringstream msg;
      const DoughnutGeometry& g = c.doughnut;
      msg << "forager_camera_doughnut (" << g.cx << " " << g.cy << " " << g.inner_radius << " "
          << g.outer_radius << " " << g.elev_inner_deg << " " << g.elev_outer_deg
          << "): " << problem;
      return fail(msg.str());
    }
  }
  c.params_path = params_rel.empty() || params_rel[0] == '/'
                      ? params_rel
                      : Folder(scene_path) + "/" + params_rel;
  // An operator's file, as the parameter file, lies relative to the scene's folder.
  for (const char* prefix : {"scripted:", "timeline:"}) {
    const size_t n = std::strlen(prefix);
    if (c.operator_spec.compare(0, n, prefix) == 0 && c.operator_spec.size() > n &&
        c.operator_spec[n] != '/') {
      c.operator_spec = prefix + Folder(scene_path) + "/" + c.operator_spec.substr(n);
    }
  }
  if (c.rules.refill_ring_outer > c.rules.source_radius) {
    std::ostringstream msg;
    msg << "forager_refill_ring: outer radius " << c.rules.refill_ring_outer
        << " m exceeds forager_source_radius " << c.rules.source_radius
        << " m (a refill there would leave the supply zone at once)";
    return fail(msg.str());
  }
  if (c.rules.pucks_at_source > c.rules.pucks_total) {
    return fail("forager_pucks_at_source (" + std::to_string(c.rules.pucks_at_source) +
                ") exceeds forager_pucks_total (" + std::to_string(c.rules.pucks_total) + ")");
  }

  // Robots and pucks by body name.
  static const std::regex robot_re("^(simbot|bupimo|beacon)_([0-9]+)$");
  static const std::regex puck_re("^puck_([0-9]+)$");
  for (int b = 1; b < m->nbody; ++b) {
    std::string name = Name(m, m->name_bodyadr[b]);
    std::smatch match;
    if (std::regex_match(name, match, robot_re)) {
      RobotSpec r;
      r.name = name;
      r.kind = match[1] == "simbot"   ? RobotKind::kSimBot
               : match[1] == "bupimo" ? RobotKind::kBupimo
                                      : RobotKind::kBeacon;
      r.index = std::stoi(match[2]);
      r.body = b;
      std::string problem;
      if (!FindPlanarJoints(m, name, b, &r.qpos_adr, &r.qvel_adr, &problem)) {
        return fail("robot '" + name + "' " + problem);
      }
      if (!FindDrive(m, name, r.qpos_adr, r.qvel_adr, &r.drive, &problem)) return fail(problem);
      if (r.kind != RobotKind::kBeacon) {
        r.eye_site = mj_name2id(m, mjOBJ_SITE, (name + "_eye").c_str());
        if (r.eye_site < 0)
          return fail("robot '" + name + "' lacks camera site '" + name + "_eye'");
        if (c.pixy) {
          r.pixy_site = mj_name2id(m, mjOBJ_SITE, (name + "_pixy").c_str());
          if (r.pixy_site < 0) {
            return fail("forager_pixy: robot '" + name + "' lacks the Pixy's site '" + name +
                        "_pixy'");
          }
        }
      }
      if (r.kind == RobotKind::kBupimo) {
        r.gripper_servo = mj_name2id(m, mjOBJ_ACTUATOR, (name + "_gripper_servo").c_str());
        if (r.gripper_servo < 0) {
          return fail("robot '" + name + "' lacks actuator '" + name + "_gripper_servo'");
        }
        for (int k = 0;; ++k) {
          int s = mj_name2id(m, mjOBJ_SENSOR, (name + "_proximity_" + std::to_string(k)).c_str());
          if (s < 0) break;
          r.proximity_sensors.push_back(s);
        }
      }
      if (r.kind == RobotKind::kBeacon) {
        int marker = mj_name2id(m, mjOBJ_GEOM, (name + "_marker").c_str());
        if (marker < 0) return fail("beacon '" + name + "' lacks geom '" + name + "_marker'");
        int mat = m->geom_matid[marker];
        std::string mat_name = mat >= 0 ? Name(m, m->name_matadr[mat]) : "";
        r.marker_colour = mat_name.rfind("beacon_", 0) == 0 ? mat_name.substr(7) : mat_name;
        c.beacons.push_back(r);
      } else {
        c.robots.push_back(r);
      }
      continue;
    }
    if (std::regex_match(name, match, puck_re)) {
      PuckSpec p;
      p.name = name;
      p.body = b;
      p.geom = mj_name2id(m, mjOBJ_GEOM, name.c_str());
      if (p.geom < 0) return fail("puck '" + name + "' needs a geom '" + name + "'");
      p.contact_geom = mj_name2id(m, mjOBJ_GEOM, (name + "_hull").c_str());
      if (p.contact_geom < 0) {
        p.contact_geom = p.geom;
      } else if (m->geom_bodyid[p.contact_geom] != b) {
        return fail("geom '" + name + "_hull' is not in the body of puck '" + name + "'");
      }
      std::string problem;
      if (!FindPlanarJoints(m, name, b, &p.qpos_adr, &p.qvel_adr, &problem)) {
        return fail("puck '" + name + "' " + problem);
      }
      c.pucks.push_back(p);
    }
  }
  auto by_index = [](const RobotSpec& a, const RobotSpec& b) { return a.index < b.index; };
  std::sort(c.robots.begin(), c.robots.end(), by_index);
  std::sort(c.beacons.begin(), c.beacons.end(), by_index);
  std::sort(c.pucks.begin(), c.pucks.end(),
            [](const PuckSpec& a, const PuckSpec& b) { return a.name < b.name; });
  if (c.robots.empty()) return fail("no camera robot (body named simbot_<i> or bupimo_<i>)");

  // Priority lists name existing robots.
  for (const auto& [robot, text] : priority_texts) {
    auto it = std::find_if(c.robots.begin(), c.robots.end(),
                           [&name = robot](const RobotSpec& r) { return r.name == name; });
    if (it == c.robots.end()) {
      return fail("custom field 'forager_priority_" + robot + "' names no camera robot");
    }
    it->priorities = SplitList(text);
    // A colour no beacon carries would leave the robot following nothing there: most likely a
    // misspelt colour or a beacon left out of the scene.
    for (const std::string& colour : it->priorities) {
      const bool carried = std::any_of(c.beacons.begin(), c.beacons.end(), [&](const RobotSpec& b) {
        return b.marker_colour == colour;
      });
      if (!carried) {
        std::string carried_by;
        for (const RobotSpec& b : c.beacons) {
          carried_by += (carried_by.empty() ? "" : ", ") + b.marker_colour;
        }
        return fail("custom field 'forager_priority_" + robot + "' names colour '" + colour +
                    "', which no beacon carries (beacons: " +
                    (carried_by.empty() ? "none" : carried_by) + ")");
      }
    }
  }

  // Markers.
  c.nest_geom = mj_name2id(m, mjOBJ_GEOM, "nest_marker");
  c.source_geom = mj_name2id(m, mjOBJ_GEOM, "source_marker");
  if (c.nest_geom < 0) return fail("no geom named 'nest_marker'");
  if (c.source_geom < 0) return fail("no geom named 'source_marker'");
  if (static_cast<int>(c.pucks.size()) < c.rules.pucks_total) {
    return fail("forager_pucks_total is " + std::to_string(c.rules.pucks_total) +
                " but the scene has " + std::to_string(c.pucks.size()) + " puck bodies");
  }
  *out = std::move(c);
  return true;
}

}  // namespace forager
