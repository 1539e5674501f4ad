// ReadSceneConfig (plugin/src/scene_config.cc) on values that the fuzzer of the scene's
// <custom> reader found (tests/fuzz/fuzz_scene_custom.cc): numbers past int's range were
// converted to int (undefined behaviour) instead of refused.
#include "forager/scene_config.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "../common/mini_scene.h"
#include "forager/mujoco_util.h"
#include "forager/operator.h"
#include "forager/run_record.h"
#include "forager/text_file.h"

namespace forager {
namespace {

// The provenance's file list (run.json provenance.files) names every file the scene reads at
// the path MuJoCo reads it from: assets against the scene's folder, or its texturedir.
TEST(SceneFilesTest, AssetsAreFoundWhereMuJoCoReadsThem) {
  std::vector<SceneFile> files = SceneFiles("models/bupimo_si.xml");
  int assets = 0;
  for (const SceneFile& f : files) {
    EXPECT_TRUE(std::filesystem::exists(f.path)) << f.role << " " << f.path;
    assets += f.role == "asset";
  }
  EXPECT_EQ(assets, 2) << "the nest and source marker textures";
  EXPECT_TRUE(std::any_of(files.begin(), files.end(), [](const SceneFile& f) {
    return f.path == "models/textures/nest_marker.png";
  }));

  const std::string dir = ::testing::TempDir() + "/scene_files_texturedir";
  std::filesystem::create_directories(dir + "/tex");
  std::ofstream(dir + "/tex/a.png") << "not a png";
  std::ofstream(dir + "/s.xml")
      << "<mujoco><compiler texturedir=\"tex\"/><asset>"
         "<texture name=\"a\" type=\"2d\" file=\"a.png\"/></asset></mujoco>";
  files = SceneFiles(dir + "/s.xml");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[1].role, "asset");
  EXPECT_EQ(files[1].path, (std::filesystem::path(dir) / "tex/a.png").lexically_normal().string());
}

// One SimBot, one puck, the markers; `custom` goes into <custom>.
std::string Scene(const std::string& custom) { return testing::MiniScene(custom); }

std::string Read(const std::string& custom) {
  std::string error;
  ModelPtr m = LoadModelFromString(Scene(custom), "scene_config_test", &error);
  EXPECT_TRUE(m) << error;
  if (!m) return error;
  SceneConfig c;
  return ReadSceneConfig(m.get(), "scene.xml", &c, &error) ? "" : error;
}

const char kOneOfEach[] = R"(<numeric name="forager_pucks_total" data="1"/>
    <numeric name="forager_pucks_at_source" data="1"/>)";

TEST(SceneConfigTest, ASmallSceneReads) { EXPECT_EQ(Read(kOneOfEach), ""); }

// tests/fuzz/corpus/fuzz_scene_custom/regress-count-past-int: 1.8e308 as a count.
TEST(SceneConfigTest, CountsPastIntAreRefused) {
  EXPECT_EQ(Read(R"(<numeric name="forager_pucks_to_forage" data="1e300"/>)"),
            "scene.xml: forager_pucks_to_forage: expected one whole number from 1 to 1000000");
  EXPECT_EQ(Read(R"(<numeric name="forager_pucks_total" data="2147483648"/>)"),
            "scene.xml: forager_pucks_total: expected one whole number from 1 to 1000000");
}

TEST(SceneConfigTest, CameraSizesPastIntAreRefused) {
  const std::string why =
      "scene.xml: forager_camera: width, height and face_size must be whole numbers from 1 to "
      "16384";
  EXPECT_EQ(Read(R"(<numeric name="forager_camera" data="1e300 256 360 60 128"/>)"), why);
  EXPECT_EQ(Read(R"(<numeric name="forager_camera" data="512 -256 360 60 128"/>)"), why);
  EXPECT_EQ(Read(R"(<numeric name="forager_camera" data="512 256 360 60 128.5"/>)"), why);
  EXPECT_EQ(Read(std::string(kOneOfEach) +
                 R"(<numeric name="forager_camera" data="512 256 360 60 128"/>)"),
            "");
}

TEST(SceneConfigTest, TessellationPastIntIsRefused) {
  EXPECT_EQ(Read(R"(<numeric name="forager_camera_tessellation" data="1e300 2"/>)"),
            "scene.xml: forager_camera_tessellation: expected 2 whole numbers (slices 3 to 1000, "
            "stacks 2 to 1000)");
}

// `forager_camera_renderer`: who draws the cameras' faces, into CameraConfig::batched.
TEST(SceneConfigTest, TheCameraRendererIsReadAndABadOneNamed) {
  std::string error;
  ModelPtr m = LoadModelFromString(Scene(kOneOfEach), "scene_config_test", &error);
  ASSERT_TRUE(m) << error;
  SceneConfig c;
  ASSERT_TRUE(ReadSceneConfig(m.get(), "scene.xml", &c, &error)) << error;
  EXPECT_TRUE(SceneCameraConfig(c).batched) << "the default";
  ASSERT_TRUE(ReadSceneConfig(m.get(), "scene.xml", &c, &error,
                              {{"forager_camera_renderer", "mujoco"}}))
      << error;
  EXPECT_FALSE(SceneCameraConfig(c).batched);
  EXPECT_EQ(Read(std::string(kOneOfEach) +
                 R"(<text name="forager_camera_renderer" data="vulkan"/>)"),
            "scene.xml: forager_camera_renderer: expected 'batched' or 'mujoco', found 'vulkan'");
}

// `forager_camera_sighting`: NAME RANGE pairs; a name must match a geom, a range be > 0.
TEST(SceneConfigTest, SightingRangesAreReadAndBadOnesNamed) {
  std::string error;
  ModelPtr m = LoadModelFromString(
      Scene(std::string(kOneOfEach) +
            R"(<text name="forager_camera_sighting" data="nest_marker 1.5 *_marker 1.75"/>)"),
      "scene_config_test", &error);
  ASSERT_TRUE(m) << error;
  SceneConfig c;
  ASSERT_TRUE(ReadSceneConfig(m.get(), "scene.xml", &c, &error)) << error;
  ASSERT_EQ(c.camera_sighting.size(), 2u);
  EXPECT_EQ(c.camera_sighting[1].pattern, "*_marker");
  EXPECT_DOUBLE_EQ(c.camera_sighting[1].range, 1.75);
  EXPECT_EQ(SceneCameraConfig(c).sighting.size(), 2u);
  EXPECT_TRUE(NameMatchesPattern("beacon_3_marker", "beacon_*_marker"));
  EXPECT_FALSE(NameMatchesPattern("beacon_3_chassis", "beacon_*_marker"));
  const auto with = [&](const std::string& data) {
    return Read(std::string(kOneOfEach) + R"(<text name="forager_camera_sighting" data=")" + data +
                R"("/>)");
  };
  EXPECT_NE(with("nest_markr 1.5").find("no geom is named like 'nest_markr'"), std::string::npos);
  EXPECT_NE(with("nest_marker -1").find("range of 'nest_marker'"), std::string::npos);
  EXPECT_NE(with("nest_marker nan").find("range of 'nest_marker'"), std::string::npos);
  EXPECT_NE(with("nest_marker").find("'nest_marker' has no range"), std::string::npos);
}

// `forager_operator`: an operator's file lies relative to the scene's folder, as
// forager_params does; absolute paths and the words without a file stay as they are.
TEST(SceneConfigTest, AnOperatorsFileIsResolvedAgainstTheScenesFolder) {
  const auto spec = [](const std::string& value, const std::string& scene_path) {
    std::string error;
    ModelPtr m = LoadModelFromString(
        Scene(std::string(kOneOfEach) + R"(<text name="forager_operator" data=")" + value +
              R"("/>)"),
        "scene_config_test", &error);
    EXPECT_TRUE(m) << error;
    SceneConfig c;
    EXPECT_TRUE(m && ReadSceneConfig(m.get(), scene_path, &c, &error)) << error;
    return c.operator_spec;
  };
  EXPECT_EQ(spec("scripted:operator/b.json", "models/x.xml"), "scripted:models/operator/b.json");
  EXPECT_EQ(spec("timeline:t.csv", "/data/s/x.xml"), "timeline:/data/s/t.csv");
  EXPECT_EQ(spec("scripted:/abs/b.json", "models/x.xml"), "scripted:/abs/b.json");
  EXPECT_EQ(spec("scripted", "models/x.xml"), "scripted");
  EXPECT_EQ(spec("none", "models/x.xml"), "none");
  // The Bupimo HSI scene's own operator file is there and reads.
  const std::string scene = std::string(FORAGER_SOURCE_DIR) + "/models/bupimo_hsi.xml";
  std::string error;
  ModelPtr m = LoadModel(scene, &error);
  ASSERT_TRUE(m) << error;
  SceneConfig c;
  ASSERT_TRUE(ReadSceneConfig(m.get(), scene, &c, &error)) << error;
  ASSERT_EQ(c.operator_spec.rfind("scripted:", 0), 0u) << c.operator_spec;
  const std::string path = c.operator_spec.substr(9);
  EXPECT_EQ(path, std::string(FORAGER_SOURCE_DIR) + "/models/operator/bupimo.json");
  std::string text;
  ASSERT_TRUE(ReadTextFile(path, &text, &error)) << error;
  ScriptedOperatorParams p;
  ASSERT_TRUE(ParseScriptedOperatorParams(text, path, &p, &error)) << error;
  EXPECT_DOUBLE_EQ(p.source_stand_off, 0.35);
}

// `forager_pixy`: four numbers, read into SceneConfig; every camera robot must have the Pixy's
// site, so on the mini scene's SimBot (which has none) it is refused naming the robot and site.
TEST(SceneConfigTest, ThePixyIsReadAndBadValuesNamed) {
  const auto with = [&](const std::string& data) {
    return Read(std::string(kOneOfEach) + R"(<numeric name="forager_pixy" data=")" + data +
                R"("/>)");
  };
  EXPECT_EQ(with("75 47 100 1"),
            "scene.xml: forager_pixy: robot 'simbot_0' lacks the Pixy's site 'simbot_0_pixy'");
  EXPECT_EQ(with("75 47 100"),
            "scene.xml: forager_pixy: expected 4 numbers (hfov_deg vfov_deg rows signature), "
            "found 3");
  EXPECT_NE(with("180 47 100 1").find("fields of view must lie between 0 and 170"),
            std::string::npos);
  EXPECT_NE(with("75 47 100 8").find("signature from 1 to 7"), std::string::npos);
  EXPECT_NE(with("75 47 4.5 1").find("rows must be a whole number from 8 to 800"),
            std::string::npos);

  const std::string scene = std::string(FORAGER_SOURCE_DIR) + "/models/bupimo_si.xml";
  std::string error;
  ModelPtr m = LoadModel(scene, &error);
  ASSERT_TRUE(m) << error;
  SceneConfig c;
  ASSERT_TRUE(ReadSceneConfig(m.get(), scene, &c, &error)) << error;
  ASSERT_TRUE(c.pixy);
  EXPECT_DOUBLE_EQ(c.pixy_hfov_deg, 75);
  EXPECT_DOUBLE_EQ(c.pixy_vfov_deg, 47);
  EXPECT_EQ(c.pixy_rows, 100);
  EXPECT_EQ(c.pixy_signature, 1);
  for (const RobotSpec& r : c.robots) {
    EXPECT_EQ(r.pixy_site, mj_name2id(m.get(), mjOBJ_SITE, (r.name + "_pixy").c_str()));
  }
}

// The world's rules (forager/experiment_rules.h): every key read into SceneConfig::rules, every
// bad value refused naming its key, unknown keys refused by name.
// `set` (forager run --set) replaces a field the scene has, adds one it lacks, and is
// refused by name when the key is unknown or the value bad, the message saying it came from
// --set.
TEST(SceneConfigTest, SetReplacesAndAddsFieldsAndBadOnesAreNamed) {
  std::string error;
  ModelPtr m = LoadModelFromString(Scene(std::string(kOneOfEach) + R"(
        <numeric name="forager_control_hz" data="10"/>
        <text name="forager_operator" data="none"/>)"),
                                   "scene_config_test", &error);
  ASSERT_TRUE(m) << error;
  SceneConfig c;
  ASSERT_TRUE(ReadSceneConfig(m.get(), "scene.xml", &c, &error,
                              {{"forager_control_hz", "20"},
                               {"forager_operator", "scripted"},
                               {"forager_refill_ring", " 0.12  0.45 "}}))
      << error;
  EXPECT_DOUBLE_EQ(c.control_hz, 20);
  EXPECT_EQ(c.operator_spec, "scripted");
  EXPECT_DOUBLE_EQ(c.rules.refill_ring_inner, 0.12);
  EXPECT_DOUBLE_EQ(c.rules.refill_ring_outer, 0.45);
  EXPECT_TRUE(c.camera_sighting.empty());

  struct Case {
    std::map<std::string, std::string> set;
    std::string expect;
  };
  const Case cases[] = {
      {{{"forager_bogus", "1"}}, "scene.xml: --set forager_bogus: not a scene setting"},
      {{{"forager_control_hz", "fast"}}, "scene.xml: --set forager_control_hz=fast: 'fast' is not"},
      {{{"forager_control_hz", ""}}, "--set forager_control_hz=: a numeric setting needs"},
      {{{"forager_control_hz", "-5"}},
       "scene.xml: --set forager_control_hz: expected one number > 0"},
      {{{"forager_profile", "roomba"}}, "scene.xml: --set forager_profile: expected 'simbot'"},
      {{{"forager_refill_ring", "0.4"}}, "--set forager_refill_ring: expected 2 numbers"},
      {{{"forager_refill_ring", "0.1 0.9"}},
       "forager_refill_ring: outer radius 0.9 m exceeds forager_source_radius 0.75 m"},
  };
  for (const Case& k : cases) {
    SceneConfig bad;
    EXPECT_FALSE(ReadSceneConfig(m.get(), "scene.xml", &bad, &error, k.set)) << k.expect;
    EXPECT_NE(error.find(k.expect), std::string::npos) << error;
  }
}

TEST(SceneConfigTest, TheWorldsRulesAreReadAndBadValuesNamed) {
  std::string error;
  ModelPtr m = LoadModelFromString(Scene(std::string(kOneOfEach) + R"(
        <numeric name="forager_refill_clearance" data="0.2"/>
        <numeric name="forager_rest_speed" data="0.02"/>
        <numeric name="forager_deposit_rest" data="1"/>
        <numeric name="forager_return_after" data="45"/>
        <numeric name="forager_stuck_at_wall" data="0.05"/>
        <numeric name="forager_nest_clear_after" data="5"/>
        <numeric name="forager_beacon_speed" data="0.1"/>
        <numeric name="forager_gripper_zone" data="0.05 0.13 0.03"/>
        <numeric name="forager_proximity_reach" data="0.25"/>
        <numeric name="forager_refill_ring" data="0.1 0.4"/>)"),
                                   "scene_config_test", &error);
  ASSERT_TRUE(m) << error;
  SceneConfig c;
  ASSERT_TRUE(ReadSceneConfig(m.get(), "scene.xml", &c, &error)) << error;
  const ExperimentRules& r = c.rules;
  EXPECT_DOUBLE_EQ(r.refill_clearance, 0.2);
  EXPECT_DOUBLE_EQ(r.rest_speed, 0.02);
  EXPECT_DOUBLE_EQ(r.deposit_rest, 1);
  EXPECT_DOUBLE_EQ(r.return_after, 45);
  EXPECT_DOUBLE_EQ(r.stuck_at_wall, 0.05);
  EXPECT_DOUBLE_EQ(r.nest_clear_after, 5);
  EXPECT_DOUBLE_EQ(r.beacon_speed, 0.1);
  EXPECT_DOUBLE_EQ(r.gripper_from, 0.05);
  EXPECT_DOUBLE_EQ(r.gripper_to, 0.13);
  EXPECT_DOUBLE_EQ(r.gripper_half_width, 0.03);
  EXPECT_DOUBLE_EQ(r.proximity_reach, 0.25);
  EXPECT_DOUBLE_EQ(r.refill_ring_inner, 0.1);
  EXPECT_DOUBLE_EQ(r.refill_ring_outer, 0.4);
  int n = 0;
  const char* const* keys = RuleKeys(&n);
  for (int k = 0; k < n; ++k) {
    const std::string key = keys[k];
    EXPECT_NE(std::find(KnownSceneKeys().begin(), KnownSceneKeys().end(), key),
              KnownSceneKeys().end())
        << key;
    if (key == "forager_pucks_total" || key == "forager_pucks_at_source")
      continue;  // in kOneOfEach
    for (const char* bad : {"-1", "nan", "1 2 3 4"}) {
      const std::string why =
          Read(std::string(kOneOfEach) + "<numeric name=\"" + key + "\" data=\"" + bad + "\"/>");
      EXPECT_NE(why.find(key), std::string::npos) << key << " = " << bad << ": " << why;
    }
  }
  EXPECT_NE(Read(std::string(kOneOfEach) + R"(<numeric name="forager_retun_after" data="5"/>)")
                .find("forager_retun_after"),
            std::string::npos);
}

}  // namespace
}  // namespace forager
