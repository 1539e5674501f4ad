// Tests of `forager render` and `forager bench` (cli/commands/render.cc, bench.cc), run as a
// child process like a user would. They render through EGL (Mesa's surfaceless llvmpipe is
// enough).
#include <gtest/gtest.h>

#include <cctype>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../common/process.h"

namespace forager {
namespace {

const char* kScene = "models/testing/single_forager.xml";

testing::ProcessResult Forager(const std::vector<std::string>& args, double timeout_s = 240) {
  std::vector<std::string> argv = {testing::ForagerExe()};
  argv.insert(argv.end(), args.begin(), args.end());
  return testing::RunProcess(argv, timeout_s, {"EGL_PLATFORM=surfaceless"});
}

TEST(RenderToolTest, WritesTheImageAndTheFaceAtlas) {
  const std::string dir = testing::MakeTempDir("render_tool");
  auto r = Forager(
      {"render", kScene, "--robot", "0", "--time", "0.2", "--out", dir + "/view.png", "--faces"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat view = cv::imread(dir + "/view.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(view.empty()) << r.out;
  EXPECT_EQ(view.cols, 512);
  EXPECT_EQ(view.rows, 256);
  // Not blank: the floor fills the lower half.
  EXPECT_GT(cv::countNonZero(cv::imread(dir + "/view.png", cv::IMREAD_GRAYSCALE)), 512 * 100);
  const cv::Mat faces = cv::imread(dir + "/view_faces.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(faces.empty()) << r.out;
  // Every face of the robots, in a column of texture-array layers or side by side.
  EXPECT_GE(faces.cols, 128);
  EXPECT_GE(faces.cols * faces.rows, 4 * 128 * 100);
  EXPECT_NE(r.out.find("front"), std::string::npos) << r.out;
}

TEST(RenderToolTest, UnknownRobotIsBadInput) {
  const std::string dir = testing::MakeTempDir("render_tool");
  auto r = Forager({"render", kScene, "--robot", "simbot_9", "--out", dir + "/v.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no camera robot 'simbot_9'"), std::string::npos) << r.err;
  r = Forager({"render", dir + "/missing.xml", "--robot", "0", "--out", dir + "/v.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.xml"), std::string::npos) << r.err;
  r = Forager({"render", kScene, "--robot", "0", "--out", dir + "/v.png", "--face-size", "0"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST(BenchToolTest, CameraModePrintsTheSplitBaselineAndRatio) {
  auto r = Forager({"bench", kScene, "--seconds", "0.3", "--robots", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* want :
       {"3 camera robots (2 added)", "optimised", "baseline", "readback", "resample",
        "speed-up over the baseline", "real-time factor", "a pass with nothing drawn"}) {
    EXPECT_NE(r.out.find(want), std::string::npos) << want << "\n" << r.out;
  }
}

// Several counts: each benched, then one table of the cost per robot against the first count.
TEST(BenchToolTest, SeveralRobotCountsPrintHowCostGrows) {
  auto r = Forager({"bench", kScene, "--seconds", "0.2", "--robots", "1,3", "--no-baseline"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 camera robots"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 camera robots (2 added)"), std::string::npos) << r.out;
  const size_t table = r.out.find("cost with the swarm's size");
  ASSERT_NE(table, std::string::npos) << r.out;
  // Rows for 1 and 3 robots, the first at 1.00x of itself, each with its cost per geom drawn.
  std::istringstream rows(r.out.substr(table));
  std::string line;
  std::vector<std::vector<std::string>> cells;
  while (std::getline(rows, line)) {
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.size() == 6 && std::isdigit(static_cast<unsigned char>(w[0][0]))) cells.push_back(w);
  }
  ASSERT_EQ(cells.size(), 2u) << r.out;
  EXPECT_EQ(cells[0][0], "1");
  EXPECT_EQ(cells[1][0], "3");
  EXPECT_EQ(cells[0][4], "1.00x");
  EXPECT_GT(std::stod(cells[1][1]), 0.0);
  EXPECT_GT(std::stod(cells[1][5]), 0.0);
  r = Forager({"bench", kScene, "--robots", "1,3", "--mode", "loop"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("camera only"), std::string::npos) << r.err;
  // The other modes run the scene's own robots: one count is refused too, naming the way to a
  // scene with that many.
  for (const char* mode : {"loop", "agreement", "markers"}) {
    r = Forager({"bench", kScene, "--robots", "8", "--mode", mode, "--seconds", "0.1"});
    EXPECT_EQ(r.exit_code, 2) << mode;
    EXPECT_NE(r.err.find("--robots: for --mode camera only; --mode " + std::string(mode) +
                         " runs the scene's own robots"),
              std::string::npos)
        << r.err;
  }
}

TEST(BenchToolTest, BadModeAndValuesAreBadInput) {
  auto r = Forager({"bench", kScene, "--mode", "nope"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown mode 'nope'"), std::string::npos) << r.err;
  r = Forager({"bench", kScene, "--without", "everything"});
  EXPECT_EQ(r.exit_code, 2);
  r = Forager({"bench", kScene, "--robots", "0"});
  EXPECT_EQ(r.exit_code, 2);
  // A pile as large as the run's target would measure controllers that stand still.
  r = Forager({"bench", "models/thesis_hsi.xml", "--mode", "loop", "--seconds", "0.5",
               "--deposited", "30"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--deposited 30: the run ends at 30 deposits"), std::string::npos) << r.err;
}

// --set changes the scene's settings for the bench as for a run: without the Bupimo scene's
// sighting range its wall markers are seen from every pose to 1.75 m, with it from none beyond
// 0.5 m (the share printed per distance, 0.25 to 1.75 m in the arena). A key that is not a
// scene setting is bad input, named.
TEST(BenchToolTest, SetChangesTheScenesSettingsForTheBench) {
  const auto nest_row = [](const std::string& out) {
    const size_t at = out.find("\n  nest ");
    return at == std::string::npos ? std::string() : out.substr(at + 1, out.find('\n', at + 1) - at);
  };
  const auto count = [](const std::string& row, const std::string& what) {
    int n = 0;
    for (size_t at = row.find(what); at != std::string::npos; at = row.find(what, at + 1)) ++n;
    return n;
  };
  auto r = Forager({"bench", "models/bupimo_si.xml", "--mode", "markers"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string row = nest_row(r.out);
  EXPECT_EQ(count(row, "100%"), 1) << r.out;
  EXPECT_EQ(count(row, " 0%"), 5) << r.out;
  r = Forager({"bench", "models/bupimo_si.xml", "--mode", "markers", "--set",
               "forager_camera_sighting="});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  row = nest_row(r.out);
  EXPECT_EQ(count(row, "100%"), 7) << r.out;
  EXPECT_NE(row.find("(on a wall)"), std::string::npos) << r.out;
  r = Forager({"bench", kScene, "--set", "forager_bogus=1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--set forager_bogus: not a scene setting"), std::string::npos) << r.err;
}

// --mode loop measures the loop with faces drawn by mjr_render first, in the same run, and
// prints the ratio.
TEST(BenchToolTest, TheLoopIsMeasuredAgainstMjrRenderInTheSameRun) {
  auto r = Forager({"bench", "models/thesis_hsi.xml", "--mode", "loop", "--seconds", "0.5",
                    "--warmup", "0.1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const size_t base = r.out.find("baseline, faces drawn by mjr_render");
  const size_t batched = r.out.find("faces drawn by the batched renderer");
  ASSERT_NE(base, std::string::npos) << r.out;
  ASSERT_NE(batched, std::string::npos) << r.out;
  EXPECT_LT(base, batched);
  EXPECT_NE(r.out.find("batched against mjr_render, same scene and run: renders"),
            std::string::npos)
      << r.out;
}

// --mode agreement: geometric perception against the rendered camera along a run, with its
// figures per colour and per span; both perceptions are its own, so --perception is refused.
TEST(BenchToolTest, AgreementModeComparesBothPerceptionsAlongARun) {
  auto r = Forager({"bench", "models/thesis_hsi.xml", "--mode", "agreement", "--seconds", "6",
                    "--every", "2", "--windows", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 3 states of 6 robots.
  EXPECT_NE(r.out.find("18 poses: rendered detections with a geometric partner"),
            std::string::npos)
      << r.out;
  for (const char* want : {"colour", "nest", "0-3", "3-6", "regions", "gripper"}) {
    EXPECT_NE(r.out.find(want), std::string::npos) << want << "\n" << r.out;
  }
  r = Forager({"bench", "models/thesis_hsi.xml", "--mode", "agreement", "--perception",
               "geometric"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("agreement compares both perceptions itself"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace forager
