// libFuzzer target: the reader of a scene's <custom> settings, forager::ReadSceneConfig, on a
// compiled model whose custom fields the input rewrites. The seam is the compiled model, not the
// XML: MuJoCo's own parser turns the XML's text into the numbers and strings of
// mjModel::numeric_data / text_data, and ReadSceneConfig reads those; fuzzing the XML would
// mostly fuzz MuJoCo.
//
// A small scene (two SimBots, a beacon, three pucks, the markers, in the scenes' own form) is
// compiled once, with kNumeric numeric fields of kNumericSize values and kText text fields of
// kTextSize bytes under long placeholder names. Each input then picks, per field, a key (a known forager_ key, a
// priority key for an existing or missing robot, a foreign key, or fuzzed bytes), a size and
// values (fuzzed doubles, whole numbers, NaN, infinities, values past int) or text, writes them
// into the model in place, and reads the settings.
//
// Checked: no crash, no undefined behaviour (the build runs with UBSan: float-to-int overflow
// included), no exception; a refusal has a message naming the scene; accepted settings are in
// range.
#include <fuzzer/FuzzedDataProvider.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "forager/scene_config.h"

namespace {

constexpr int kNumeric = 6;
constexpr int kNumericSize = 8;
constexpr int kText = 4;
constexpr int kTextSize = 64;
constexpr int kNameSize = 48;  // placeholder names: 47 characters and the NUL

void Check(bool ok) {
  if (!ok) std::abort();
}

std::string Placeholder(const char* kind, int i) {
  std::string name = std::string("slot_") + kind + "_" + std::to_string(i) + "_";
  name.resize(kNameSize - 1, 'x');
  return name;
}

std::string SceneXml() {
  std::string custom;
  for (int i = 0; i < kNumeric; ++i) {
    custom += "<numeric name=\"" + Placeholder("n", i) + "\" size=\"" +
              std::to_string(kNumericSize) + "\"/>\n";
  }
  for (int i = 0; i < kText; ++i) {
    custom += "<text name=\"" + Placeholder("t", i) + "\" data=\"" +
              std::string(kTextSize - 1, 'x') + "\"/>\n";
  }
  // Robots, a beacon and pucks in the scenes' form (docs/CONVENTIONS.md): planar joints, the
  // drive numeric and its wheel contact sites; one puck touches with a hull, as the SimBot
  // world's do. With valid bodies the reader goes past the settings to the bodies.
  auto planar = [](const std::string& n) {
    return "<joint name=\"" + n + "_x\" type=\"slide\" axis=\"1 0 0\"/><joint name=\"" + n +
           "_y\" type=\"slide\" axis=\"0 1 0\"/><joint name=\"" + n +
           "_yaw\" type=\"hinge\" axis=\"0 0 1\"/>";
  };
  std::string bodies, drives;
  for (const std::string n : {"simbot_0", "simbot_1", "beacon_0"}) {
    const bool beacon = n[0] == 'b';
    bodies += "<body name=\"" + n + "\" pos=\"" + (beacon ? "0 1" : n == "simbot_0" ? "0 0" : "1 0") +
              " 0.02\">" + planar(n) + "<geom name=\"" + n +
              "_chassis\" type=\"box\" size=\"0.05 0.05 0.015\" mass=\"0.2\"/>" +
              (beacon ? "<geom name=\"beacon_0_marker\" type=\"box\" size=\"0.03 0.03 0.01\" "
                        "pos=\"0 0 0.03\" material=\"beacon_green\" contype=\"0\" conaffinity=\"0\"/>"
                      : "<site name=\"" + n + "_eye\" pos=\"0 0 0.03\"/>") +
              "<site name=\"" + n + "_left_wheel_contact\" pos=\"0 0.04 0\"/><site name=\"" + n +
              "_right_wheel_contact\" pos=\"0 -0.04 0\"/></body>\n";
    drives += "<numeric name=\"" + n + "_drive\" data=\"20 0.05 2 0.08 0.3 7.5\"/>\n";
  }
  for (int p = 0; p < 3; ++p) {
    const std::string n = "puck_0" + std::to_string(p);
    bodies += "<body name=\"" + n + "\" pos=\"0." + std::to_string(p + 3) + " 0.5 0.01\">" +
              planar(n) + "<geom name=\"" + n + "\" type=\"cylinder\" size=\"0.02 0.01\"" +
              (p == 0 ? " contype=\"0\" conaffinity=\"0\"/><geom name=\"" + n +
                            "_hull\" type=\"sphere\" size=\"0.02\" density=\"0\" group=\"3\"/>"
                      : "/>") +
              "</body>\n";
  }
  return "<mujoco model=\"fuzz\">\n<asset><material name=\"beacon_green\" rgba=\"0 1 0 1\"/>"
         "</asset>\n<custom>\n" +
         custom + drives +
         "<numeric name=\"forager_pucks_total\" data=\"3\"/>\n"
         "<numeric name=\"forager_pucks_to_forage\" data=\"3\"/>\n" +
         "</custom>\n<worldbody>\n"
         "<geom name=\"floor\" type=\"plane\" size=\"2 2 0.1\" contype=\"0\" conaffinity=\"0\"/>\n"
         "<geom name=\"nest_marker\" type=\"box\" size=\"0.025 0.025 0.001\" pos=\"-1 0 0\"/>\n"
         "<geom name=\"source_marker\" type=\"box\" size=\"0.025 0.025 0.001\" pos=\"1 0 0\"/>\n" +
         bodies + "</worldbody>\n</mujoco>\n";
}

mjModel* BaseModel() {
  char path[] = "/tmp/forager_fuzz_scene_XXXXXX";
  const int fd = mkstemp(path);
  Check(fd >= 0);
  const std::string xml = SceneXml();
  Check(write(fd, xml.data(), xml.size()) == static_cast<ssize_t>(xml.size()));
  close(fd);
  char error[1000] = "";
  mjModel* m = mj_loadXML(path, nullptr, error, sizeof(error));
  unlink(path);
  if (m == nullptr) {
    std::fprintf(stderr, "fuzz_scene_custom: the base scene does not compile: %s\n", error);
    std::abort();
  }
  // As compiled (placeholder keys only) the scene is one the reader accepts, so an input that
  // leaves the settings valid reaches the robots, beacons and pucks.
  forager::SceneConfig config;
  std::string why;
  if (!forager::ReadSceneConfig(m, "/fuzz/scene.xml", &config, &why) ||
      config.robots.size() != 2 || config.beacons.size() != 1 || config.pucks.size() != 3 ||
      config.pucks[0].contact_geom == config.pucks[0].geom) {
    std::fprintf(stderr, "fuzz_scene_custom: the base scene is not accepted as built: %s\n",
                 why.c_str());
    std::abort();
  }
  return m;
}

const char* const kPriorityKeys[] = {"forager_priority_simbot_0", "forager_priority_simbot_1",
                                     "forager_priority_beacon_0", "forager_priority_simbot_7"};
const double kSpecialValues[] = {std::numeric_limits<double>::quiet_NaN(),
                                 std::numeric_limits<double>::infinity(),
                                 -std::numeric_limits<double>::infinity(),
                                 1e300,
                                 -1e300,
                                 2147483648.0,
                                 -2147483649.0,
                                 4294967296.0,
                                 -0.0,
                                 0.5};

std::string Key(FuzzedDataProvider& in) {
  const std::vector<std::string>& known = forager::KnownSceneKeys();
  switch (in.ConsumeIntegralInRange(0, 5)) {
    case 0:
    case 1:
      return known[in.ConsumeIntegralInRange<size_t>(0, known.size() - 1)];
    case 2:
      return in.PickValueInArray(kPriorityKeys);
    case 3:
      return "not_ours";
    case 4:
      return "forager_" + in.ConsumeRandomLengthString(kNameSize - 10);
    default:
      return in.ConsumeRandomLengthString(kNameSize - 1);
  }
}

double Value(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 4)) {
    case 0:
      return in.ConsumeFloatingPoint<double>();
    case 1:
      return in.ConsumeIntegralInRange(-3, 5000);
    case 2:
      return in.ConsumeFloatingPointInRange(-100.0, 100.0);
    case 3:
      return in.PickValueInArray(kSpecialValues);
    default:
      return std::floor(in.ConsumeFloatingPointInRange(-1e12, 1e12));
  }
}

// Writes a NUL-terminated name into a placeholder's room (the names buffer keeps its layout).
void SetName(mjModel* m, int adr, const std::string& name) {
  std::memset(m->names + adr, 0, kNameSize);
  std::memcpy(m->names + adr, name.data(), std::min<size_t>(name.size(), kNameSize - 1));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static mjModel* m = BaseModel();
  FuzzedDataProvider in(data, size);
  for (int i = 0; i < kNumeric; ++i) {
    SetName(m, m->name_numericadr[i], in.ConsumeBool() ? Key(in) : Placeholder("n", i));
    m->numeric_size[i] = in.ConsumeIntegralInRange(0, kNumericSize);
    for (int k = 0; k < kNumericSize; ++k) {
      m->numeric_data[m->numeric_adr[i] + k] = k < m->numeric_size[i] ? Value(in) : 0;
    }
  }
  for (int i = 0; i < kText; ++i) {
    SetName(m, m->name_textadr[i], in.ConsumeBool() ? Key(in) : Placeholder("t", i));
    char* text = m->text_data + m->text_adr[i];
    std::memset(text, 0, kTextSize);
    const std::string value = in.ConsumeRandomLengthString(kTextSize - 1);
    std::memcpy(text, value.data(), std::min<size_t>(value.size(), kTextSize - 1));
  }
  forager::SceneConfig config;
  std::string error;
  bool ok = false;
  try {
    ok = forager::ReadSceneConfig(m, "/fuzz/scene.xml", &config, &error);
  } catch (...) {
    std::abort();  // the reader must report, not throw
  }
  if (!ok) {
    Check(error.rfind("/fuzz/scene.xml: ", 0) == 0);
    return 0;
  }
  Check(config.rules.pucks_to_forage >= 1 && config.rules.pucks_total >= 1 && config.rules.pucks_at_source >= 1);
  Check(config.rules.pucks_at_source <= config.rules.pucks_total);
  Check(config.control_hz > 0 && std::isfinite(config.control_hz));
  Check(config.rules.source_radius > 0 && config.rules.nest_radius > 0 && config.camera_far > 0);
  Check(config.rules.nest_clear_after >= 0 && std::isfinite(config.rules.nest_clear_after));
  Check(config.camera_mesh_slices >= 3 && config.camera_mesh_stacks >= 2);
  Check(config.robots.size() == 2 && config.beacons.size() == 1);
  return 0;
}
