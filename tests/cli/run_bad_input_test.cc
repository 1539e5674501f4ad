// `forager run` on bad input: one clear message naming the file and the fault, exit code 2,
// no hang, no MuJoCo log file left behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <string>

#include "../common/mini_scene.h"
#include "../common/process.h"

namespace forager {
namespace {

using testing::ForagerExe;
using testing::MakeTempDir;
using testing::RunProcess;
using testing::WriteFile;

// The mini scene with the settings `forager run` needs; `extra_custom` goes into <custom>.
std::string MiniScene(const std::string& extra_custom = "", bool with_drive = true) {
  return testing::MiniScene(R"(<numeric name="forager_pucks_to_forage" data="1"/>
    <numeric name="forager_pucks_total" data="1"/>
    <numeric name="forager_pucks_at_source" data="1"/>
    <text name="forager_params" data=")" FORAGER_SOURCE_DIR R"(/models/params/simbot.json"/>
    )" + extra_custom,
                            with_drive);
}

class RunBadInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir("badinput");
    ASSERT_EQ(chdir(dir_.c_str()), 0);
  }
  void TearDown() override {
    // No MuJoCo log file anywhere we ran.
    EXPECT_NE(access((dir_ + "/MUJOCO_LOG.TXT").c_str(), F_OK), 0);
    ASSERT_EQ(chdir(FORAGER_SOURCE_DIR), 0);
  }
  testing::ProcessResult Run(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {ForagerExe(), "run"};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.push_back("--out");
    argv.push_back(dir_ + "/out");
    return RunProcess(argv, 60);
  }
  std::string dir_;
};

TEST_F(RunBadInputTest, MissingSceneNamesTheFile) {
  auto r = Run({dir_ + "/nowhere.xml"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nowhere.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
}

TEST_F(RunBadInputTest, MalformedXmlNamesTheFileAndLine) {
  std::string path = dir_ + "/broken.xml";
  WriteFile(path, "<mujoco>\n  <worldbody>\n    <geom type=\"box\" size=\"1 1\"\n</mujoco>\n");
  auto r = Run({path});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("broken.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 3"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
}

TEST_F(RunBadInputTest, UnknownCustomKeyIsNamed) {
  std::string path = dir_ + "/typo.xml";
  WriteFile(path, MiniScene(R"(<numeric name="forager_puks_to_forage" data="3"/>)"));
  auto r = Run({path});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("typo.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("forager_puks_to_forage"), std::string::npos) << r.err;
}

TEST_F(RunBadInputTest, BadCustomValueIsNamed) {
  std::string path = dir_ + "/badvalue.xml";
  WriteFile(path, MiniScene(R"(<numeric name="forager_control_hz" data="-5"/>)"));
  auto r = Run({path});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("forager_control_hz"), std::string::npos) << r.err;

  WriteFile(path, MiniScene(R"(<numeric name="forager_camera_tessellation" data="8 1"/>)"));
  r = Run({path});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("forager_camera_tessellation"), std::string::npos) << r.err;
}

TEST_F(RunBadInputTest, MissingRobotPartIsNamed) {
  std::string path = dir_ + "/nomotor.xml";
  WriteFile(path, MiniScene("", /*with_drive=*/false));
  auto r = Run({path});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nomotor.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("simbot_0_drive"), std::string::npos) << r.err;
}

TEST_F(RunBadInputTest, ADriveOfTheOlderFormIsNamedWithTheRemedy) {
  // Scenes made before the drive became a custom numeric drove the planar joints through
  // MuJoCo velocity actuators: refused, naming the actuator and how to make the scene again.
  std::string scene = MiniScene("", /*with_drive=*/false);
  const std::string end = "</mujoco>";
  scene.insert(scene.rfind(end),
               R"(<actuator><velocity name="simbot_0_drive_x" joint="simbot_0_x" kv="20"/>
  </actuator>
)");
  std::string path = dir_ + "/old_drive.xml";
  WriteFile(path, scene);
  auto r = Run({path});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("old_drive.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'simbot_0_drive_x' is the older form"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("models/generate.py"), std::string::npos) << r.err;
}

TEST_F(RunBadInputTest, AMalformedDriveIsNamed) {
  // The drive numeric needs its six positive numbers (forager/drive.h): too few, or a zero
  // force limit, is refused naming the numeric and what it holds.
  for (const auto& [data, says] :
       {std::pair<std::string, std::string>{"20 0.05 2 0.08 0.3", "has 5 numbers, expected 6"},
        {"20 0.05 0 0.08 0.3 7.5", "number 3 is 0.000000, expected a positive finite value"}}) {
    SCOPED_TRACE(data);
    std::string path = dir_ + "/bad_drive.xml";
    WriteFile(path, MiniScene(R"(<numeric name="simbot_0_drive" data=")" + data + R"("/>)",
                              /*with_drive=*/false));
    auto r = Run({path});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("'simbot_0_drive' " + says), std::string::npos) << r.err;
  }
}

TEST_F(RunBadInputTest, APuckHullOutsideItsPuckIsNamed) {
  // A puck touches with the geom '<puck>_hull' where there is one (docs/CONVENTIONS.md): one
  // in another body would move without its puck, and is refused by name.
  std::string scene = MiniScene("");
  const std::string robot_geom = R"(<site name="simbot_0_eye" pos="0 0 0.03"/>)";
  ASSERT_NE(scene.find(robot_geom), std::string::npos);
  scene.insert(scene.find(robot_geom),
               R"(<geom name="puck_00_hull" type="sphere" size="0.02" group="3"/>)");
  std::string path = dir_ + "/hull.xml";
  WriteFile(path, scene);
  auto r = Run({path});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("hull.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'puck_00_hull' is not in the body of puck 'puck_00'"), std::string::npos)
      << r.err;
}

TEST_F(RunBadInputTest, PucksThatTouchNothingAreNamed) {
  // Pucks the scene writes with contype and conaffinity 0 are out of play there; if none
  // touches, the world has no contact bits to give a puck it lays out, and says so.
  std::string scene = MiniScene("");
  const std::string puck = R"(<geom name="puck_00" type="cylinder" size="0.02 0.01"/>)";
  ASSERT_NE(scene.find(puck), std::string::npos);
  scene.replace(scene.find(puck), puck.size(),
                R"(<geom name="puck_00" type="cylinder" size="0.02 0.01" contype="0"
                     conaffinity="0"/>)");
  std::string path = dir_ + "/untouchable.xml";
  WriteFile(path, scene);
  auto r = Run({path});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("untouchable.xml: no puck touches anything"), std::string::npos) << r.err;
}

TEST_F(RunBadInputTest, ARobotWithoutPlanarJointsIsNamed) {
  // Robots move in the plane (docs/CONVENTIONS.md): a free-jointed robot is refused by name.
  std::string scene = MiniScene();
  const std::string planar =
      R"(<joint name="simbot_0_x" type="slide" axis="1 0 0"/>
      <joint name="simbot_0_y" type="slide" axis="0 1 0"/>
      <joint name="simbot_0_yaw" type="hinge" axis="0 0 1"/>)";
  ASSERT_NE(scene.find(planar), std::string::npos);
  scene.replace(scene.find(planar), planar.size(), R"(<freejoint name="simbot_0_root"/>)");
  std::string path = dir_ + "/free.xml";
  WriteFile(path, scene);
  auto r = Run({path});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("free.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("simbot_0_x"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("planar"), std::string::npos) << r.err;
}

TEST_F(RunBadInputTest, AWorldWithoutWallsOrFirstSupplyPucksIsNamed) {
  // The world's rules need the arena's walls (stuck-at-a-wall) and the first supply pucks'
  // places (refills): no silent fallback.
  std::string scene = MiniScene();
  for (const char* side : {"east", "west", "north", "south"}) {
    const std::string wall = std::string("<geom name=\"wall_") + side + "\"";
    const size_t at = scene.find(wall);
    ASSERT_NE(at, std::string::npos) << wall;
    scene.erase(at, scene.find("/>", at) + 2 - at);
  }
  WriteFile(dir_ + "/nowalls.xml", scene);
  auto r = Run({dir_ + "/nowalls.xml"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nowalls.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wall_east"), std::string::npos) << r.err;
  std::string far = MiniScene();
  const std::string puck = "<body name=\"puck_00\" pos=\"0.6 0 0.01\">";
  ASSERT_NE(far.find(puck), std::string::npos);
  far.replace(far.find(puck), puck.size(), "<body name=\"puck_00\" pos=\"-0.6 0 0.01\">");
  WriteFile(dir_ + "/nosupply.xml", far);
  r = Run({dir_ + "/nosupply.xml"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("forager_pucks_at_source is 1 but the scene lays out 0"),
            std::string::npos)
      << r.err;
}

TEST_F(RunBadInputTest, BadCliValuesExitTwo) {
  std::string scene = std::string(FORAGER_SOURCE_DIR) + "/models/thesis_si.xml";
  for (const auto& args : std::vector<std::vector<std::string>>{
           {scene, "--seed", "abc"},
           {scene, "--max-time", "-1"},
           {scene, "--approach", "sometimes"},
           {scene, "--pucks", "0"},
           {scene, "--nest-clear-after", "-2"},
           {scene, "--no-such-flag"}}) {
    auto r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << args[1] << " " << args[2 % args.size()] << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << args[1];
  }
}

TEST_F(RunBadInputTest, MissingControllerLibraryIsNamed) {
  std::string path = dir_ + "/ok.xml";
  WriteFile(path, MiniScene());
  auto r = Run({path, "--controller", dir_ + "/libnone.so"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("libnone.so"), std::string::npos) << r.err;
}

TEST_F(RunBadInputTest, MissingOrBadOperatorFilesAreNamed) {
  const std::string scene = std::string(FORAGER_SOURCE_DIR) + "/models/thesis_hsi.xml";
  auto r = Run({scene, "--operator", "scripted:" + dir_ + "/none.json"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot read operator parameter file '" + dir_ + "/none.json'"),
            std::string::npos)
      << r.err;
  WriteFile(dir_ + "/op.json", "{\"lane_offset\": 0.5, \"speed\": 2}\n");
  r = Run({scene, "--operator", "scripted:" + dir_ + "/op.json"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("op.json: speed: unknown key"), std::string::npos) << r.err;
  r = Run({scene, "--operator", "timeline:" + dir_ + "/none.csv"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot read timeline file '" + dir_ + "/none.csv'"), std::string::npos)
      << r.err;
}

TEST_F(RunBadInputTest, TooManyPucksRequested) {
  std::string path = dir_ + "/ok.xml";
  WriteFile(path, MiniScene());
  auto r = Run({path, "--pucks", "5"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("5 pucks"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace forager
