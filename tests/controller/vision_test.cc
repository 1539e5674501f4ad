// Tests of the colour vision stage (forager/vision.h, vision_colour.h, profile.h): blob centres
// and areas on synthetic images, the red hue wrap-around, obstacle regions with the simbot
// image's mirroring, the gripper region, the single-pass classifier against the per-colour
// path, the profiles' distance and bearing, image wrapping, and timings.
#include "forager/vision.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <random>

namespace forager {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Pure colours, RGB.
const cv::Scalar kGrey(128, 128, 128);
const cv::Scalar kRed(255, 0, 0);
const cv::Scalar kYellow(255, 255, 0);
const cv::Scalar kBlue(0, 0, 255);
const cv::Scalar kGreen(0, 255, 0);
const cv::Scalar kCyan(0, 255, 255);
const cv::Scalar kPurple(128, 0, 128);

cv::Mat Canvas(int w = 512, int h = 256, cv::Scalar colour = kGrey) {
  return cv::Mat(h, w, CV_8UC3, colour);
}

// An RGB pixel of the given OpenCV HSV.
cv::Vec3b RgbOfHsv(int h, int s, int v) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h, s, v)), rgb;
  cv::cvtColor(hsv, rgb, cv::COLOR_HSV2RGB);
  return rgb.at<cv::Vec3b>(0, 0);
}

Percept PerceiveImage(const cv::Mat& rgb, VisionParams p = VisionParams()) {
  Vision vision(std::move(p));
  Percept out;
  std::string error;
  EXPECT_TRUE(vision.Perceive(rgb, PixelOrder::kRgb, &out, &error)) << error;
  return out;
}

const std::vector<Blob>& BlobsOf(const Percept& p, const std::string& name) {
  static const std::vector<Blob> kNone;
  auto it = p.blobs.find(name);
  return it == p.blobs.end() ? kNone : it->second;
}

// Exact equality of two percepts (same pixels in, same numbers out).
void ExpectSamePercept(const Percept& a, const Percept& b) {
  ASSERT_EQ(a.blobs.size(), b.blobs.size());
  for (const auto& [name, list] : a.blobs) {
    SCOPED_TRACE(name);
    const std::vector<Blob>& other = BlobsOf(b, name);
    ASSERT_EQ(list.size(), other.size());
    for (size_t i = 0; i < list.size(); ++i) {
      EXPECT_EQ(list[i].x, other[i].x);
      EXPECT_EQ(list[i].y, other[i].y);
      EXPECT_EQ(list[i].area, other[i].area);
      EXPECT_EQ(list[i].bearing, other[i].bearing);
      EXPECT_EQ(list[i].distance, other[i].distance);
    }
  }
  EXPECT_EQ(a.can_move_forwards, b.can_move_forwards);
  EXPECT_EQ(a.can_turn_left, b.can_turn_left);
  EXPECT_EQ(a.can_turn_right, b.can_turn_right);
  EXPECT_EQ(a.gripper_filled, b.gripper_filled);
}

VisionParams WithMethod(ColourMethod m, VisionParams p = VisionParams()) {
  p.method = m;
  return p;
}

// ---- Geometry -------------------------------------------------------------------------------

TEST(GeometryTest, SimbotCentreColumnIsAheadAndRightHalfIsTheRobotsLeft) {
  const Geometry g = Geometry::Default(ProfileKind::kSimbot);
  double bearing, distance;
  // Forwards: the boundary between columns 255 and 256 of a 512-wide image.
  g.BearingDistance(255.5, 128, &bearing, &distance);
  EXPECT_NEAR(bearing, 0, 1e-12);
  // Mirrored: the image's right half is the robot's left (positive bearing).
  g.BearingDistance(255.5 + 128, 128, &bearing, &distance);
  EXPECT_NEAR(bearing, kPi / 2, 1e-12);
  g.BearingDistance(255.5 - 128, 128, &bearing, &distance);
  EXPECT_NEAR(bearing, -kPi / 2, 1e-12);
  // One column = 360/512 degrees.
  g.BearingDistance(256.5, 0, &bearing, &distance);
  EXPECT_NEAR(bearing, 2 * kPi / 512, 1e-12);
}

TEST(GeometryTest, SimbotDistanceGrowsUpwardsFromTheBottomEdge) {
  const Geometry g = Geometry::Default(ProfileKind::kSimbot);
  double bearing, d_bottom, d_mid, d_top;
  g.BearingDistance(10, 255.5, &bearing, &d_bottom);
  g.BearingDistance(10, 127.5, &bearing, &d_mid);
  g.BearingDistance(10, -0.5, &bearing, &d_top);
  EXPECT_NEAR(d_bottom, 0, 1e-12);
  EXPECT_NEAR(d_mid, 0.5, 1e-12);
  EXPECT_NEAR(d_top, 1, 1e-12);
}

TEST(GeometryTest, SimbotScalesWithTheImage) {
  const Geometry g = Geometry::Default(ProfileKind::kSimbot).Scaled(256, 128);
  double bearing, distance;
  g.BearingDistance(127.5 + 64, 127.5, &bearing, &distance);
  EXPECT_NEAR(bearing, kPi / 2, 1e-12);
  EXPECT_NEAR(distance, 0, 1e-12);
}

TEST(GeometryTest, BupimoPolarAboutTheDoughnutCentre) {
  Geometry g = Geometry::Default(ProfileKind::kBupimo);
  double bearing, distance;
  // +x axis is forwards.
  g.BearingDistance(g.cx + 185, g.cy, &bearing, &distance);
  EXPECT_NEAR(bearing, 0, 1e-12);
  EXPECT_NEAR(distance, 0.5, 1e-12);
  // Not mirrored: up in the image (smaller y) is the robot's left.
  g.BearingDistance(g.cx, g.cy - 100, &bearing, &distance);
  EXPECT_NEAR(bearing, kPi / 2, 1e-12);
  EXPECT_NEAR(distance, 100 / g.outer_radius, 1e-12);
  g.BearingDistance(g.cx - 50, g.cy, &bearing, &distance);
  EXPECT_NEAR(bearing, kPi, 1e-12);
  g.mirrored = true;
  g.BearingDistance(g.cx, g.cy - 100, &bearing, &distance);
  EXPECT_NEAR(bearing, -kPi / 2, 1e-12);
  // The annulus.
  EXPECT_FALSE(g.Usable(g.cx + 10, g.cy));
  EXPECT_TRUE(g.Usable(g.cx + 200, g.cy));
  EXPECT_FALSE(g.Usable(g.cx + 400, g.cy));
  // Half-size image: the calibration scales.
  const Geometry half = g.Scaled(512, 384);
  EXPECT_NEAR(half.cx, 255.5, 1e-12);
  EXPECT_NEAR(half.outer_radius, 185, 1e-12);
}

// ---- Blobs ----------------------------------------------------------------------------------

TEST(VisionTest, RectangleBlobsHaveExactCentresAndPolygonAreas) {
  cv::Mat img = Canvas();
  // Inclusive pixel corners; contour m00 of a filled w x h rectangle is (w - 1)(h - 1).
  cv::rectangle(img, cv::Point(100, 50), cv::Point(139, 69), kYellow, cv::FILLED);   // 40x20
  cv::rectangle(img, cv::Point(300, 200), cv::Point(309, 209), kGreen, cv::FILLED);  // 10x10
  const Percept p = PerceiveImage(img);
  ASSERT_EQ(BlobsOf(p, "nest").size(), 1u);
  const Blob& nest = BlobsOf(p, "nest")[0];
  EXPECT_NEAR(nest.x, 119.5, 0.5);
  EXPECT_NEAR(nest.y, 59.5, 0.5);
  EXPECT_NEAR(nest.area, 39.0 * 19.0, 1e-9);
  ASSERT_EQ(BlobsOf(p, "green").size(), 1u);
  EXPECT_NEAR(BlobsOf(p, "green")[0].x, 304.5, 0.5);
  EXPECT_NEAR(BlobsOf(p, "green")[0].y, 204.5, 0.5);
  EXPECT_NEAR(BlobsOf(p, "green")[0].area, 81.0, 1e-9);
  // Every colour of interest is listed, empty or not; the obstacle colour is not.
  for (const char* name : {"puck", "nest", "source", "green", "cyan"}) {
    EXPECT_EQ(p.blobs.count(name), 1u) << name;
  }
  EXPECT_EQ(p.blobs.count("obstacle"), 0u);
  EXPECT_TRUE(BlobsOf(p, "puck").empty());
}

// The 360-degree image's first and last columns are neighbours: an object behind the robot,
// cut by the seam, is one blob (both methods), centred on the side holding most of it; objects
// at the two edges in other rows stay apart; a narrower field of view has no seam.
TEST(VisionTest, ABlobOnTheSeamIsOneBlob) {
  cv::Mat img = Canvas();
  cv::rectangle(img, cv::Point(506, 100), cv::Point(511, 119), kGreen, cv::FILLED);  // 6 wide
  cv::rectangle(img, cv::Point(0, 100), cv::Point(9, 119), kGreen, cv::FILLED);      // 10 wide
  cv::rectangle(img, cv::Point(0, 200), cv::Point(7, 209), kCyan, cv::FILLED);        // left only
  cv::rectangle(img, cv::Point(504, 30), cv::Point(511, 39), kCyan, cv::FILLED);      // right only
  for (ColourMethod m : {ColourMethod::kSinglePass, ColourMethod::kPerColour}) {
    SCOPED_TRACE(m == ColourMethod::kSinglePass ? "single pass" : "per colour");
    const Percept p = PerceiveImage(img, WithMethod(m));
    ASSERT_EQ(BlobsOf(p, "green").size(), 1u);
    const Blob& g = BlobsOf(p, "green")[0];
    // Pieces: 5 x 19 about x 508.5 (= -3.5) and 9 x 19 about x 4.5.
    EXPECT_NEAR(g.area, 95.0 + 171.0, 1e-9);
    EXPECT_NEAR(g.x, (95.0 * -3.5 + 171.0 * 4.5) / 266.0, 1e-9);
    EXPECT_NEAR(g.y, 109.5, 1e-9);
    EXPECT_NEAR(std::abs(g.bearing), M_PI, 0.05);  // behind the robot
    EXPECT_EQ(BlobsOf(p, "cyan").size(), 2u);

    // Mostly on the right side: the centre wraps to the image's right end.
    cv::Mat right = Canvas();
    cv::rectangle(right, cv::Point(496, 100), cv::Point(511, 119), kGreen, cv::FILLED);
    cv::rectangle(right, cv::Point(0, 100), cv::Point(2, 119), kGreen, cv::FILLED);
    const Percept q = PerceiveImage(right, WithMethod(m));
    ASSERT_EQ(BlobsOf(q, "green").size(), 1u);
    EXPECT_NEAR(BlobsOf(q, "green")[0].x, (285.0 * 503.5 + 38.0 * (1.0 + 512)) / 323.0, 1e-9);

    VisionParams narrow = WithMethod(m);
    narrow.geometry.hfov = M_PI;
    EXPECT_EQ(BlobsOf(PerceiveImage(img, narrow), "green").size(), 2u);
  }
}

TEST(VisionTest, CircleBlobsCentreWithinHalfAPixelAndAreaWithinAFewPercent) {
  struct Disc {
    cv::Point centre;
    int radius;
  };
  const std::vector<Disc> discs = {{{60, 40}, 4}, {{200, 100}, 9}, {{420, 180}, 20}};
  cv::Mat img = Canvas();
  for (const Disc& d : discs) cv::circle(img, d.centre, d.radius, kRed, cv::FILLED, cv::LINE_8);
  const Percept p = PerceiveImage(img);
  const std::vector<Blob>& pucks = BlobsOf(p, "puck");
  ASSERT_EQ(pucks.size(), discs.size());
  // Sorted by area: largest first.
  for (size_t i = 0; i < discs.size(); ++i) {
    const Disc& d = discs[discs.size() - 1 - i];
    SCOPED_TRACE(d.radius);
    EXPECT_NEAR(pucks[i].x, d.centre.x, 0.5);
    EXPECT_NEAR(pucks[i].y, d.centre.y, 0.5);
    // Area is the contour's m00 (thesis 4.5.1): the polygon through the boundary pixels'
    // centres, about a disc of radius r - 0.5 for a drawn disc of radius r.
    const double expected = kPi * (d.radius - 0.5) * (d.radius - 0.5);
    EXPECT_NEAR(pucks[i].area, expected, 0.03 * expected);
  }
  EXPECT_GT(pucks[0].area, pucks[1].area);
  EXPECT_GT(pucks[1].area, pucks[2].area);
}

TEST(VisionTest, EveryColourIsFoundWhereItWasDrawn) {
  cv::Mat img = Canvas();
  const std::vector<std::pair<std::string, cv::Scalar>> colours = {
      {"puck", kRed}, {"nest", kYellow}, {"source", kPurple}, {"green", kGreen}, {"cyan", kCyan}};
  for (size_t i = 0; i < colours.size(); ++i) {
    const int x = 40 + 90 * static_cast<int>(i);
    cv::rectangle(img, cv::Point(x, 100), cv::Point(x + 11, 111), colours[i].second, cv::FILLED);
  }
  const Percept p = PerceiveImage(img);
  for (size_t i = 0; i < colours.size(); ++i) {
    SCOPED_TRACE(colours[i].first);
    ASSERT_EQ(BlobsOf(p, colours[i].first).size(), 1u);
    EXPECT_NEAR(BlobsOf(p, colours[i].first)[0].x, 40 + 90 * i + 5.5, 1e-9);
    EXPECT_NEAR(BlobsOf(p, colours[i].first)[0].y, 105.5, 1e-9);
  }
}

TEST(VisionTest, ShadedColoursStillMatch) {
  // Rendered colours under uniform light keep their hue and saturation; value varies.
  cv::Mat img = Canvas();
  for (int i = 0; i < 5; ++i) {
    const int v = 80 + 40 * i;
    cv::rectangle(img, cv::Point(20 + 100 * i, 20), cv::Point(29 + 100 * i, 29),
                  cv::Scalar(v, 0, 0), cv::FILLED);  // dark to bright red
  }
  EXPECT_EQ(BlobsOf(PerceiveImage(img), "puck").size(), 5u);
}

// The scenes' material colours (models/simbot/simbot_classes.xml, models/bupimo/, the beacons
// of generated scenes) under their headlight (ambient 0.75, diffuse 0.25: each channel times
// 0.75 .. 1.0) fall in exactly the default range meant for them.
TEST(VisionTest, SceneMaterialsUnderTheHeadlightMatchTheirColour) {
  struct Material {
    const char* what;
    double r, g, b;
    const char* simbot;  // colour name expected with the simbot defaults, "" = none
    const char* bupimo;  // the same with the bupimo defaults
  };
  const std::vector<Material> materials = {
      {"puck_red", 1, 0, 0, "puck", ""},
      {"nest_yellow", 1, 1, 0, "nest", "nest"},
      {"source_purple", 0.6, 0, 0.9, "source", "source"},
      {"beacon_green", 0, 1, 0, "green", "green"},
      {"beacon_cyan", 0, 1, 1, "cyan", "cyan"},
      // Generated scenes' beacons (models/generate.py BEACON_COLOURS).
      {"beacon_pink", 1, 0, 0.6, "pink", "pink"},
      {"beacon_orange", 1, 0.5, 0, "orange", "orange"},
      {"simbot_blue / wall_blue_bar", 0, 0, 1, "obstacle", ""},
      {"puck_green (bupimo)", 0.1, 0.7, 0.1, "green", "puck"},
      {"wall_black (bupimo)", 0.05, 0.05, 0.05, "", "obstacle"},
      {"bupimo_black", 0.08, 0.08, 0.08, "", "obstacle"},
      {"floor_grey", 0.6, 0.6, 0.6, "", ""},
      {"wall_white", 0.85, 0.85, 0.85, "", ""},
      {"gripper_grey", 0.35, 0.35, 0.35, "", ""},
      {"wood", 0.72, 0.55, 0.35, "", ""},
  };
  for (ProfileKind kind : {ProfileKind::kSimbot, ProfileKind::kBupimo}) {
    const VisionParams params(kind);
    const ColourClassifier classifier(params.colours);
    for (const Material& m : materials) {
      const std::string want = kind == ProfileKind::kSimbot ? m.simbot : m.bupimo;
      for (double light = 0.75; light <= 1.0001; light += 0.05) {
        SCOPED_TRACE(std::string(m.what) + " light " + std::to_string(light) +
                     (kind == ProfileKind::kSimbot ? " simbot" : " bupimo"));
        uint8_t h, s, v;
        ColourClassifier::RgbToHsv(static_cast<int>(std::lround(255 * m.r * light)),
                                   static_cast<int>(std::lround(255 * m.g * light)),
                                   static_cast<int>(std::lround(255 * m.b * light)), &h, &s, &v);
        const uint16_t label = classifier.Label(h, s, v);
        if (want.empty()) {
          EXPECT_EQ(label, 0) << "hsv " << int(h) << " " << int(s) << " " << int(v);
          continue;
        }
        int k = 0;
        while (params.colours[k].name != want) ++k;
        EXPECT_EQ(label, ColourClassifier::Bit(k))
            << "hsv " << int(h) << " " << int(s) << " " << int(v);
      }
    }
  }
}

TEST(VisionTest, RedHueWrapsAroundZero) {
  cv::Mat img = Canvas();
  // Hues 175 and 3 are red (range 170..10 wraps through 179/0); hue 15 (orange) is not.
  img(cv::Rect(50, 50, 10, 10)).setTo(RgbOfHsv(175, 255, 255));
  img(cv::Rect(150, 50, 10, 10)).setTo(RgbOfHsv(3, 255, 255));
  img(cv::Rect(250, 50, 10, 10)).setTo(RgbOfHsv(15, 255, 255));
  for (ColourMethod m : {ColourMethod::kPerColour, ColourMethod::kSinglePass}) {
    const Percept p = PerceiveImage(img, WithMethod(m));
    const std::vector<Blob>& pucks = BlobsOf(p, "puck");
    ASSERT_EQ(pucks.size(), 2u);
    std::vector<double> xs = {pucks[0].x, pucks[1].x};
    std::sort(xs.begin(), xs.end());
    EXPECT_NEAR(xs[0], 54.5, 1e-9);
    EXPECT_NEAR(xs[1], 154.5, 1e-9);
  }
  // The range test itself.
  ColourRange red;
  red.lower = {170, 100, 50};
  red.upper = {10, 255, 255};
  EXPECT_TRUE(red.WrapsHue());
  EXPECT_TRUE(red.Contains(179, 200, 200));
  EXPECT_TRUE(red.Contains(0, 200, 200));
  EXPECT_TRUE(red.Contains(10, 200, 200));
  EXPECT_FALSE(red.Contains(11, 200, 200));
  EXPECT_FALSE(red.Contains(169, 200, 200));
  EXPECT_FALSE(red.Contains(0, 99, 200));
}

TEST(VisionTest, GreyFloorAndWhiteAreNoColour) {
  cv::Mat img = Canvas(512, 256, cv::Scalar(200, 200, 200));
  cv::rectangle(img, cv::Point(0, 0), cv::Point(100, 100), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, cv::Point(200, 0), cv::Point(300, 100), cv::Scalar(20, 20, 20), cv::FILLED);
  const Percept p = PerceiveImage(img);
  for (const auto& [name, blobs] : p.blobs) EXPECT_TRUE(blobs.empty()) << name;
  EXPECT_TRUE(p.can_move_forwards && p.can_turn_left && p.can_turn_right);
}

TEST(VisionTest, MinBlobAreaDropsSpecks) {
  cv::Mat img = Canvas();
  img(cv::Rect(10, 10, 1, 1)).setTo(cv::Vec3b(255, 0, 0));  // area 0
  img(cv::Rect(30, 10, 2, 2)).setTo(cv::Vec3b(255, 0, 0));  // area 1
  img(cv::Rect(50, 10, 5, 5)).setTo(cv::Vec3b(255, 0, 0));  // area 16
  VisionParams p;
  EXPECT_EQ(BlobsOf(PerceiveImage(img, p), "puck").size(), 2u);  // default min 1
  p.min_blob_area = 10;
  EXPECT_EQ(BlobsOf(PerceiveImage(img, p), "puck").size(), 1u);
  p.min_blob_area = 0;
  EXPECT_EQ(BlobsOf(PerceiveImage(img, p), "puck").size(), 3u);
}

TEST(VisionTest, BlobsCarryProfileBearingAndDistance) {
  cv::Mat img = Canvas();
  // A puck right ahead (centred on the forward line) near the bottom, one 90 deg to the left.
  cv::rectangle(img, cv::Point(250, 230), cv::Point(261, 241), kRed, cv::FILLED);
  cv::rectangle(img, cv::Point(378, 100), cv::Point(389, 111), kRed, cv::FILLED);
  const Percept p = PerceiveImage(img);
  const std::vector<Blob>& pucks = BlobsOf(p, "puck");
  ASSERT_EQ(pucks.size(), 2u);
  const Blob& near = pucks[0].y > pucks[1].y ? pucks[0] : pucks[1];
  const Blob& left = pucks[0].y > pucks[1].y ? pucks[1] : pucks[0];
  EXPECT_NEAR(near.bearing, 0, 1e-9);
  EXPECT_NEAR(near.distance, (256 - 0.5 - 235.5) / 256, 1e-9);
  EXPECT_NEAR(left.bearing, (383.5 - 255.5) / 512 * 2 * kPi, 1e-9);
  EXPECT_NEAR(left.bearing, kPi / 2, 1e-9);
  EXPECT_LT(near.distance, left.distance);
}

TEST(VisionTest, BgrInputGivesTheSameDetections) {
  const cv::Mat rgb = MakeSyntheticSimbotView();
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  Vision vision{VisionParams()};
  Percept a, b;
  std::string error;
  ASSERT_TRUE(vision.Perceive(rgb, PixelOrder::kRgb, &a, &error));
  ASSERT_TRUE(vision.Perceive(bgr, PixelOrder::kBgr, &b, &error));
  ExpectSamePercept(a, b);
  // Reading RGB as BGR swaps red and blue: the blue wall band becomes the largest "puck".
  Percept c;
  ASSERT_TRUE(vision.Perceive(rgb, PixelOrder::kBgr, &c, &error));
  ASSERT_FALSE(BlobsOf(c, "puck").empty());
  EXPECT_GT(BlobsOf(c, "puck")[0].area, 10000);
}

// ---- Obstacle regions and gripper ------------------------------------------------------------

struct RegionCase {
  const char* name;
  int x;  // column of a single blue pixel in the bottom rows of a 512x256 simbot image
  bool forwards, left, right;
};

TEST(VisionTest, OneObstaclePixelBlocksItsRegionWithTheMirroring) {
  const std::vector<RegionCase> cases = {
      {"ahead", 256, false, true, true},
      // Image left of centre = robot's RIGHT (mirrored).
      {"image left", 180, true, true, false},
      {"image right", 330, true, false, true},
      {"behind", 20, true, true, true},
  };
  for (ColourMethod m : {ColourMethod::kPerColour, ColourMethod::kSinglePass}) {
    for (const RegionCase& c : cases) {
      SCOPED_TRACE(std::string(c.name) + (m == ColourMethod::kPerColour ? " per colour" : ""));
      cv::Mat img = Canvas();
      img.at<cv::Vec3b>(240, c.x) = cv::Vec3b(0, 0, 255);
      const Percept p = PerceiveImage(img, WithMethod(m));
      EXPECT_EQ(p.can_move_forwards, c.forwards);
      EXPECT_EQ(p.can_turn_left, c.left);
      EXPECT_EQ(p.can_turn_right, c.right);
    }
  }
}

TEST(VisionTest, ObstaclesFarAwayDoNotBlock) {
  cv::Mat img = Canvas();
  cv::rectangle(img, cv::Point(0, 60), cv::Point(511, 100), kBlue, cv::FILLED);  // far walls
  const Percept p = PerceiveImage(img);
  EXPECT_TRUE(p.can_move_forwards);
  EXPECT_TRUE(p.can_turn_left);
  EXPECT_TRUE(p.can_turn_right);
  // A wall filling the lower image blocks every direction.
  cv::rectangle(img, cv::Point(0, 150), cv::Point(511, 255), kBlue, cv::FILLED);
  const Percept q = PerceiveImage(img);
  EXPECT_FALSE(q.can_move_forwards);
  EXPECT_FALSE(q.can_turn_left);
  EXPECT_FALSE(q.can_turn_right);
}

TEST(VisionTest, RegionsComeFromParamsInFractions) {
  VisionParams params;
  params.obstacle.ahead = {0.0, 0.0, 0.1, 0.1};  // top-left corner only
  cv::Mat img = Canvas();
  img.at<cv::Vec3b>(5, 5) = cv::Vec3b(0, 0, 255);
  EXPECT_FALSE(PerceiveImage(img, params).can_move_forwards);
  EXPECT_TRUE(PerceiveImage(Canvas(), params).can_move_forwards);
  EXPECT_EQ(RegionToPixels({0.25, 0.5, 0.5, 0.25}, 512, 256), cv::Rect(128, 128, 256, 64));
  EXPECT_EQ(RegionToPixels({0.999, 0.999, 0.0001, 0.0001}, 512, 256), cv::Rect(511, 255, 1, 1));
}

TEST(VisionTest, GripperRegionFilledByAHeldPuck) {
  const VisionParams params;
  const cv::Rect grip = RegionToPixels(params.gripper.region, 512, 256);
  ASSERT_GT(grip.area(), 0);
  // A held puck shows in the lower centre, between the gripper's arms.
  cv::Mat held = Canvas();
  cv::circle(held, cv::Point(256, 189), 18, kRed, cv::FILLED, cv::LINE_8);
  // A puck in front but not yet in the gripper.
  cv::Mat ahead = Canvas();
  cv::circle(ahead, cv::Point(256, 160), 8, kRed, cv::FILLED, cv::LINE_8);
  // Partly filled: under the fill threshold.
  cv::Mat partly = Canvas();
  partly(cv::Rect(grip.x, grip.y, grip.width / 4, grip.height)).setTo(cv::Vec3b(255, 0, 0));
  for (ColourMethod m : {ColourMethod::kPerColour, ColourMethod::kSinglePass}) {
    EXPECT_TRUE(PerceiveImage(held, WithMethod(m)).gripper_filled);
    EXPECT_FALSE(PerceiveImage(ahead, WithMethod(m)).gripper_filled);
    EXPECT_FALSE(PerceiveImage(partly, WithMethod(m)).gripper_filled);
    EXPECT_FALSE(PerceiveImage(Canvas(), WithMethod(m)).gripper_filled);
  }
  VisionParams off;
  off.gripper.enabled = false;
  EXPECT_FALSE(PerceiveImage(held, off).gripper_filled);
}

// ---- Single pass == per colour --------------------------------------------------------------

TEST(VisionTest, ClassifierLabelsEqualPerColourMasks) {
  const VisionParams params;
  const ColourClassifier classifier(params.colours);
  std::mt19937 rng(7);
  cv::Mat hsv(64, 97, CV_8UC3);  // odd width: no SIMD-friendly sizes
  for (int y = 0; y < hsv.rows; ++y) {
    for (int x = 0; x < hsv.cols; ++x) {
      hsv.at<cv::Vec3b>(y, x) = cv::Vec3b(rng() % 180, rng() % 256, rng() % 256);
    }
  }
  cv::Mat labels;
  std::vector<RowSpan> spans;
  classifier.Classify(hsv, &labels, &spans);
  for (size_t k = 0; k < params.colours.size(); ++k) {
    cv::Mat mask, from_labels;
    ThresholdColour(hsv, params.colours[k], &mask);
    MaskFromLabels(labels, static_cast<int>(k), RowSpan{0, hsv.rows - 1}, &from_labels);
    EXPECT_EQ(cv::countNonZero(mask != from_labels), 0) << params.colours[k].name;
    EXPECT_GT(cv::countNonZero(mask), 0) << params.colours[k].name;
  }
}

TEST(VisionTest, FusedRgbToHsvIsBitExactForAllColours) {
  // Every 24-bit colour once: a 4096x4096 image.
  cv::Mat rgb(4096, 4096, CV_8UC3);
  for (int y = 0; y < rgb.rows; ++y) {
    cv::Vec3b* row = rgb.ptr<cv::Vec3b>(y);
    for (int x = 0; x < rgb.cols; ++x) {
      const uint32_t c = static_cast<uint32_t>(y) * 4096 + x;
      row[x] = cv::Vec3b(c >> 16, (c >> 8) & 255, c & 255);
    }
  }
  cv::Mat hsv;
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
  int64_t mismatches = 0;
  for (int y = 0; y < rgb.rows; ++y) {
    const cv::Vec3b* in = rgb.ptr<cv::Vec3b>(y);
    const cv::Vec3b* ref = hsv.ptr<cv::Vec3b>(y);
    for (int x = 0; x < rgb.cols; ++x) {
      uint8_t h, s, v;
      ColourClassifier::RgbToHsv(in[x][0], in[x][1], in[x][2], &h, &s, &v);
      if (h != ref[x][0] || s != ref[x][1] || v != ref[x][2]) {
        if (mismatches++ < 5) {
          ADD_FAILURE() << "rgb " << cv::Mat(in[x]).t() << ": got " << int(h) << " " << int(s)
                        << " " << int(v) << ", cvtColor " << cv::Mat(ref[x]).t();
        }
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
  // And the labels of both classifier entry points, for RGB and for BGR input.
  for (ProfileKind kind : {ProfileKind::kSimbot, ProfileKind::kBupimo}) {
    const ColourClassifier classifier(VisionParams(kind).colours);
    cv::Mat from_hsv, fused, bgr, hsv_bgr;
    std::vector<RowSpan> spans_hsv, spans_fused;
    classifier.Classify(hsv, &from_hsv, &spans_hsv);
    classifier.ClassifyColour(rgb, false, &fused, &spans_fused);
    EXPECT_EQ(cv::countNonZero(from_hsv != fused), 0);
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    classifier.ClassifyColour(bgr, true, &fused, &spans_fused);
    EXPECT_EQ(cv::countNonZero(from_hsv != fused), 0);
    for (int k = 0; k < classifier.size(); ++k) {
      EXPECT_EQ(spans_hsv[k].first, spans_fused[k].first);
      EXPECT_EQ(spans_hsv[k].last, spans_fused[k].last);
    }
  }
}

// Rendered images are mostly runs of one colour, which the fused classifier labels eight
// pixels at a time: runs of every length from 1 to 40 (breaks at every offset from a group of
// eight), single odd pixels inside runs, a width that is no multiple of eight, and a view into
// a wider image (rows not contiguous, bytes beyond each row's end that must not be read as its
// own), in RGB and BGR order, against the labels of the HSV image.
TEST(VisionTest, FusedClassifierLabelsRunsOfOneColourAsEveryPixel) {
  std::mt19937 rng(7);
  const cv::Vec3b palette[] = {cv::Vec3b(255, 0, 0),   cv::Vec3b(230, 0, 30),
                               cv::Vec3b(0, 0, 255),   cv::Vec3b(255, 255, 0),
                               cv::Vec3b(128, 0, 128), cv::Vec3b(0, 255, 0),
                               cv::Vec3b(0, 255, 255), cv::Vec3b(128, 128, 128),
                               cv::Vec3b(0, 0, 0),     cv::Vec3b(191, 64, 64)};
  cv::Mat wide(64, 517 + 11, CV_8UC3);
  for (int y = 0; y < wide.rows; ++y) {
    cv::Vec3b* row = wide.ptr<cv::Vec3b>(y);
    for (int x = 0; x < wide.cols;) {
      const cv::Vec3b c = palette[rng() % 10];
      const int len = 1 + static_cast<int>(rng() % 40);
      for (int i = 0; i < len && x < wide.cols; ++i, ++x) row[x] = c;
      if (rng() % 4 == 0 && x < wide.cols) row[x++] = palette[rng() % 10];  // an odd pixel
    }
  }
  // The view: 517 columns from column 5 (the 6 columns either side differ from its edges).
  const cv::Mat rgb = wide(cv::Rect(5, 0, 517, wide.rows));
  for (ProfileKind kind : {ProfileKind::kSimbot, ProfileKind::kBupimo}) {
    const ColourClassifier classifier(VisionParams(kind).colours);
    cv::Mat hsv, from_hsv, fused, bgr_wide;
    std::vector<RowSpan> spans_hsv, spans_fused;
    cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
    classifier.Classify(hsv, &from_hsv, &spans_hsv);
    classifier.ClassifyColour(rgb, false, &fused, &spans_fused);
    EXPECT_EQ(cv::countNonZero(from_hsv != fused), 0);
    cv::cvtColor(wide, bgr_wide, cv::COLOR_RGB2BGR);
    classifier.ClassifyColour(bgr_wide(cv::Rect(5, 0, 517, wide.rows)), true, &fused,
                              &spans_fused);
    EXPECT_EQ(cv::countNonZero(from_hsv != fused), 0);
    EXPECT_GT(cv::countNonZero(from_hsv), rgb.total() / 4);  // colours of interest are there
    for (int k = 0; k < classifier.size(); ++k) {
      EXPECT_EQ(spans_hsv[k].first, spans_fused[k].first);
      EXPECT_EQ(spans_hsv[k].last, spans_fused[k].last);
    }
  }
}

TEST(VisionTest, SinglePassEqualsPerColourOnRandomImages) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE(trial);
    cv::Mat img(256, 512, CV_8UC3);
    if (trial < 3) {
      // Pixel noise: thousands of tiny blobs of every colour.
      cv::randu(img, cv::Scalar(0, 0, 0), cv::Scalar(256, 256, 256));
    } else {
      // Random pure-coloured shapes, overlapping, on grey.
      img.setTo(kGrey);
      const cv::Scalar palette[] = {kRed, kYellow, kBlue, kGreen, kCyan, kPurple};
      for (int i = 0; i < 60; ++i) {
        const cv::Point c(rng() % 512, rng() % 256);
        const cv::Scalar colour = palette[rng() % 6];
        if (rng() % 2) {
          cv::circle(img, c, 1 + rng() % 25, colour, cv::FILLED, cv::LINE_8);
        } else {
          cv::rectangle(img, c, c + cv::Point(rng() % 40, rng() % 40), colour, cv::FILLED);
        }
      }
    }
    VisionParams params;
    params.min_blob_area = 0;  // keep every speck
    const Percept a = PerceiveImage(img, WithMethod(ColourMethod::kPerColour, params));
    const Percept b = PerceiveImage(img, WithMethod(ColourMethod::kSinglePass, params));
    ExpectSamePercept(a, b);
  }
}

TEST(VisionTest, SinglePassEqualsPerColourOnTheSyntheticView) {
  const cv::Mat img = MakeSyntheticSimbotView();
  ExpectSamePercept(PerceiveImage(img, WithMethod(ColourMethod::kPerColour)),
                    PerceiveImage(img, WithMethod(ColourMethod::kSinglePass)));
  ExpectSamePercept(
      PerceiveImage(img, WithMethod(ColourMethod::kPerColour, VisionParams(ProfileKind::kBupimo))),
      PerceiveImage(img,
                    WithMethod(ColourMethod::kSinglePass, VisionParams(ProfileKind::kBupimo))));
}

// ---- Bupimo profile ------------------------------------------------------------------------

TEST(VisionTest, BupimoDoughnutBlobsAndObstacles) {
  VisionParams params(ProfileKind::kBupimo);
  params.tags.enabled = false;
  const Geometry& g = params.geometry;
  cv::Mat img = Canvas(g.width, g.height, cv::Scalar(200, 200, 200));
  // A green puck straight ahead (+x) at half the outer radius, one to the left (up).
  const cv::Scalar puck_green(25, 178, 25);  // the scene's (0.1, 0.7, 0.1)
  cv::circle(img, cv::Point(static_cast<int>(g.cx + 185.5), 383), 10, puck_green, cv::FILLED);
  cv::circle(img, cv::Point(511, static_cast<int>(g.cy - 250.5)), 10, puck_green, cv::FILLED);
  // A green speck inside the inner radius (the robot itself): ignored.
  cv::circle(img, cv::Point(520, 383), 5, puck_green, cv::FILLED);
  // A beacon's pure green marker: the same hue, told apart by its saturation.
  cv::rectangle(img, cv::Rect(700, 200, 12, 8), kGreen, cv::FILLED);
  // Black obstacle close on the left (above the centre, just outside the inner radius).
  const cv::Rect left = RegionToPixels(params.obstacle.left, g.width, g.height);
  img(cv::Rect(left.x + 5, left.y + 5, 4, 4)).setTo(cv::Vec3b(0, 0, 0));
  const Percept p = PerceiveImage(img, params);
  const std::vector<Blob>& pucks = BlobsOf(p, "puck");
  ASSERT_EQ(pucks.size(), 2u);
  const Blob& ahead = pucks[0].x > pucks[1].x ? pucks[0] : pucks[1];
  const Blob& left_puck = pucks[0].x > pucks[1].x ? pucks[1] : pucks[0];
  EXPECT_NEAR(ahead.bearing, 0, 0.01);
  EXPECT_NEAR(ahead.distance, 0.5, 0.01);
  EXPECT_NEAR(left_puck.bearing, kPi / 2, 0.01);
  ASSERT_EQ(BlobsOf(p, "green").size(), 1u);
  EXPECT_NEAR(BlobsOf(p, "green")[0].x, 705.5, 1e-9);
  EXPECT_TRUE(p.can_move_forwards);
  EXPECT_FALSE(p.can_turn_left);
  EXPECT_TRUE(p.can_turn_right);
  EXPECT_FALSE(p.gripper_filled);  // the Bupimo uses its proximity sensors
}

// ---- Image plumbing -------------------------------------------------------------------------

TEST(VisionTest, WrapImageIsZeroCopyAndChecksTheFormat) {
  std::vector<uint8_t> pixels(40 * 16, 0);  // 10x16 RGB with stride 40 (10 * 3 + 10 padding)
  forager_image image{pixels.data(), 10, 16, 40, FORAGER_PIXEL_BGR8};
  cv::Mat view;
  PixelOrder order;
  std::string error;
  ASSERT_TRUE(WrapImage(image, &view, &order, &error)) << error;
  EXPECT_EQ(view.data, pixels.data());
  EXPECT_EQ(view.step[0], 40u);
  EXPECT_EQ(view.cols, 10);
  EXPECT_EQ(order, PixelOrder::kBgr);
  image.stride = 29;
  EXPECT_FALSE(WrapImage(image, &view, &order, &error));
  EXPECT_NE(error.find("stride"), std::string::npos) << error;
  image.stride = 40;
  image.format = FORAGER_PIXEL_GRAY8;
  EXPECT_FALSE(WrapImage(image, &view, &order, &error));
  EXPECT_NE(error.find("format"), std::string::npos) << error;
  image.format = FORAGER_PIXEL_RGB8;
  image.data = nullptr;
  EXPECT_FALSE(WrapImage(image, &view, &order, &error));
  image.data = pixels.data();
  image.width = 0;
  EXPECT_FALSE(WrapImage(image, &view, &order, &error));
}

TEST(VisionTest, PerceiveAHostImageWithPadding) {
  const cv::Mat rgb = MakeSyntheticSimbotView();
  const int stride = rgb.cols * 3 + 64;
  std::vector<uint8_t> pixels(static_cast<size_t>(stride) * rgb.rows, 77);
  for (int y = 0; y < rgb.rows; ++y) {
    std::memcpy(pixels.data() + static_cast<size_t>(y) * stride, rgb.ptr(y), rgb.cols * 3);
  }
  const forager_image image{pixels.data(), rgb.cols, rgb.rows, stride, FORAGER_PIXEL_RGB8};
  Vision vision{VisionParams()};
  Percept a, b;
  std::string error;
  ASSERT_TRUE(vision.Perceive(image, &a, &error)) << error;
  ASSERT_TRUE(vision.Perceive(rgb, PixelOrder::kRgb, &b, &error));
  ExpectSamePercept(a, b);
}

TEST(VisionTest, BadImagesAreRefusedAndBlockEverything) {
  Vision vision{VisionParams()};
  Percept p;
  std::string error;
  EXPECT_FALSE(vision.Perceive(cv::Mat(), PixelOrder::kRgb, &p, &error));
  EXPECT_FALSE(
      vision.Perceive(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), PixelOrder::kRgb, &p, &error));
  EXPECT_NE(error.find("CV_8UC3"), std::string::npos) << error;
  EXPECT_FALSE(p.can_move_forwards || p.can_turn_left || p.can_turn_right);
  const Percept q = vision.Perceive(cv::Mat(10, 10, CV_32FC3));
  EXPECT_FALSE(q.can_move_forwards);
}

TEST(VisionTest, PerceptToJsonListsEverything) {
  const Percept p = PerceiveImage(MakeSyntheticSimbotView());
  const nlohmann::json j = PerceptToJson(p);
  EXPECT_TRUE(j.at("blobs").at("puck").is_array());
  EXPECT_EQ(j.at("blobs").at("puck").size(), BlobsOf(p, "puck").size());
  EXPECT_EQ(j.at("can_turn_right").get<bool>(), p.can_turn_right);
  EXPECT_TRUE(j.at("tags").is_array());
}

// ---- Timing ---------------------------------------------------------------------------------

TEST(VisionTest, TimingOfBothMethods) {
  VisionParams params;
  params.method = ColourMethod::kPerColour;
  const double per_colour = BenchmarkVisionMs(params, 200);
  params.method = ColourMethod::kSinglePass;
  const double single_pass = BenchmarkVisionMs(params, 200);
  cv::Mat noise(256, 512, CV_8UC3);
  cv::randu(noise, cv::Scalar(0, 0, 0), cv::Scalar(256, 256, 256));
  params.method = ColourMethod::kPerColour;
  const double per_colour_noise = BenchmarkVisionMs(params, 20, noise);
  params.method = ColourMethod::kSinglePass;
  const double single_pass_noise = BenchmarkVisionMs(params, 20, noise);
  std::printf("Perceive 512x256 synthetic view: per colour %.3f ms, single pass %.3f ms\n",
              per_colour, single_pass);
  std::printf("Perceive 512x256 pixel noise:    per colour %.3f ms, single pass %.3f ms\n",
              per_colour_noise, single_pass_noise);
  RecordProperty("per_colour_ms", std::to_string(per_colour));
  RecordProperty("single_pass_ms", std::to_string(single_pass));
  // A loose sanity bound (shared CI machines are slow); the target is < 1 ms.
  EXPECT_LT(single_pass, 20.0);
}

}  // namespace
}  // namespace forager
