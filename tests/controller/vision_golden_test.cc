// Golden-file tests of the vision stage: every tests/controller/testdata/*.expected.json names
// an image and the detections expected in it, with explicit tolerances. Outputs and expectations
// are sorted (by y, then x) before they are compared.
//
// An expectation file:
//   {"image": "synthetic_simbot_view.png",     // next to the .json; read with imread (BGR)
//    "profile": "simbot",                      // optional, default simbot
//    "params": {...},                          // optional "vision" section on top of it
//    "tolerance_px": 0.5,                      // centre tolerance, pixels
//    "area_tolerance": 0.03,                   // relative area tolerance
//    "blobs": {"puck": [{"x": 300, "y": 180, "area": 177}, ...], ...},  // every listed colour
//                                              // must match in count; unlisted ones are free
//    "tags": [{"id": 3, "x": 10, "y": 20}],    // optional; compared when present
//    "can_move_forwards": true, "can_turn_left": true, "can_turn_right": false,
//    "gripper_filled": false}
//
// synthetic_simbot_view.png is MakeSyntheticSimbotView() (forager/vision.h) written as PNG;
// FORAGER_WRITE_GOLDEN=1 rewrites it. Its expectations were written from the drawing (centres
// exact by symmetry; areas as the contour polygon through the boundary pixel centres), not
// copied from the detector's output. A rendered simbot_view.png from the thesis scene can be
// dropped in with its own .expected.json and is picked up automatically.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "forager/vision.h"

namespace forager {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path TestData() { return fs::path(FORAGER_SOURCE_DIR) / "tests/controller/testdata"; }

std::vector<fs::path> ExpectationFiles() {
  std::vector<fs::path> files;
  if (!fs::is_directory(TestData())) return files;
  for (const fs::directory_entry& e : fs::directory_iterator(TestData())) {
    const std::string name = e.path().filename().string();
    if (name.size() > 14 && name.substr(name.size() - 14) == ".expected.json") {
      files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

struct Point {
  double x, y, area;
};

std::vector<Point> SortedByPosition(std::vector<Point> v) {
  std::sort(v.begin(), v.end(),
            [](const Point& a, const Point& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  return v;
}

TEST(VisionGoldenTest, SyntheticImageMatchesItsGenerator) {
  const fs::path png = TestData() / "synthetic_simbot_view.png";
  cv::Mat rgb = MakeSyntheticSimbotView();
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  const char* write = std::getenv("FORAGER_WRITE_GOLDEN");
  if (write != nullptr && std::string(write) == "1") {
    ASSERT_TRUE(cv::imwrite(png.string(), bgr)) << png;
  }
  const cv::Mat stored = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(stored.empty()) << "missing " << png << " (FORAGER_WRITE_GOLDEN=1 writes it)";
  ASSERT_EQ(stored.size(), bgr.size());
  EXPECT_EQ(cv::norm(stored, bgr, cv::NORM_INF), 0) << "regenerate with FORAGER_WRITE_GOLDEN=1";
}

TEST(VisionGoldenTest, EveryExpectationFileMatches) {
  const std::vector<fs::path> files = ExpectationFiles();
  // Never pass silently: at least our own synthetic view is there.
  ASSERT_FALSE(files.empty()) << "no *.expected.json in " << TestData();
  bool has_synthetic = false;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    has_synthetic |= file.filename() == "synthetic_simbot_view.expected.json";
    std::ifstream in(file);
    const json expected = json::parse(in);

    // Parameters: the profile's defaults, then the file's own section.
    VisionParams params(ProfileKind::kSimbot);
    std::string error;
    json section = expected.value("params", json::object());
    if (expected.contains("profile")) section["profile"] = expected["profile"];
    ASSERT_TRUE(ParseVisionParams(section, &params, &error)) << error;

    const fs::path image_path = file.parent_path() / expected.at("image").get<std::string>();
    const cv::Mat image = cv::imread(image_path.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << "cannot read " << image_path;
    for (ColourMethod method : {ColourMethod::kSinglePass, ColourMethod::kPerColour}) {
      params.method = method;
      Vision vision(params);
      Percept p;
      ASSERT_TRUE(vision.Perceive(image, PixelOrder::kBgr, &p, &error)) << error;

      const double tol = expected.value("tolerance_px", 0.5);
      const double area_tol = expected.value("area_tolerance", 0.03);
      for (const auto& [colour, list] : expected.at("blobs").items()) {
        SCOPED_TRACE(colour);
        std::vector<Point> want, got;
        for (const json& b : list) {
          want.push_back(
              {b.at("x").get<double>(), b.at("y").get<double>(), b.at("area").get<double>()});
        }
        auto it = p.blobs.find(colour);
        if (it != p.blobs.end()) {
          for (const Blob& b : it->second) got.push_back({b.x, b.y, b.area});
        }
        want = SortedByPosition(want);
        got = SortedByPosition(got);
        ASSERT_EQ(got.size(), want.size());
        // Columns of a 360-degree image are compared round the circle (x = -0.5 is x = 511.5).
        const bool wraps = params.geometry.Scaled(image.cols, image.rows).WrapsColumns();
        for (size_t i = 0; i < want.size(); ++i) {
          const double dx = got[i].x - want[i].x;
          EXPECT_NEAR(wraps ? std::remainder(dx, image.cols) : dx, 0, tol)
              << "blob " << i << ": x " << got[i].x << ", expected " << want[i].x;
          EXPECT_NEAR(got[i].y, want[i].y, tol) << "blob " << i;
          EXPECT_NEAR(got[i].area, want[i].area, area_tol * want[i].area) << "blob " << i;
        }
      }
      if (expected.contains("tags")) {
        std::vector<Point> want, got;
        for (const json& t : expected["tags"]) {
          want.push_back(
              {t.at("x").get<double>(), t.at("y").get<double>(), t.at("id").get<double>()});
        }
        for (const Tag& t : p.tags) got.push_back({t.x, t.y, static_cast<double>(t.id)});
        want = SortedByPosition(want);
        got = SortedByPosition(got);
        ASSERT_EQ(got.size(), want.size());
        for (size_t i = 0; i < want.size(); ++i) {
          EXPECT_EQ(got[i].area, want[i].area) << "tag id";
          EXPECT_NEAR(got[i].x, want[i].x, tol);
          EXPECT_NEAR(got[i].y, want[i].y, tol);
        }
      }
      for (const char* flag :
           {"can_move_forwards", "can_turn_left", "can_turn_right", "gripper_filled"}) {
        if (!expected.contains(flag)) continue;
        const bool value = std::string(flag) == "can_move_forwards" ? p.can_move_forwards
                           : std::string(flag) == "can_turn_left"   ? p.can_turn_left
                           : std::string(flag) == "can_turn_right"  ? p.can_turn_right
                                                                    : p.gripper_filled;
        EXPECT_EQ(value, expected[flag].get<bool>()) << flag;
      }
    }
  }
  EXPECT_TRUE(has_synthetic);
}

}  // namespace
}  // namespace forager
