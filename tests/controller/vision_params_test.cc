// Tests of the "vision" parameter section (forager/vision_params.h): defaults, overrides,
// merging of colours by name, round trip, and refusal of bad input with the key path named.
#include "forager/vision_params.h"

#include <gtest/gtest.h>

namespace forager {
namespace {

using nlohmann::json;

// Parses `text` on top of the simbot defaults; returns the error ("" on success).
std::string ParseError(const std::string& text, VisionParams* out = nullptr) {
  VisionParams p;
  std::string error;
  const bool ok = ParseVisionParams(json::parse(text), &p, &error);
  if (ok && out != nullptr) *out = p;
  return ok ? "" : error;
}

TEST(VisionParamsTest, DefaultsAreValid) {
  for (ProfileKind kind : {ProfileKind::kSimbot, ProfileKind::kBupimo}) {
    const VisionParams p(kind);
    std::string error;
    EXPECT_TRUE(ValidateVisionParams(p, &error)) << error;
    EXPECT_NE(p.FindColour("puck"), nullptr);
    EXPECT_NE(p.FindColour(p.obstacle.colour), nullptr);
    EXPECT_EQ(p.profile(), kind);
  }
  const VisionParams simbot;
  EXPECT_EQ(simbot.profile(), ProfileKind::kSimbot);
  EXPECT_EQ(simbot.geometry.width, 512);
  EXPECT_EQ(simbot.geometry.height, 256);
  EXPECT_TRUE(simbot.FindColour("puck")->WrapsHue());  // red
  EXPECT_FALSE(simbot.FindColour("obstacle")->blobs);
  EXPECT_FALSE(simbot.tags.enabled);
  EXPECT_TRUE(simbot.gripper.enabled);
  const VisionParams bupimo(ProfileKind::kBupimo);
  EXPECT_TRUE(bupimo.tags.enabled);
  EXPECT_FALSE(bupimo.gripper.enabled);
}

TEST(VisionParamsTest, EmptySectionKeepsTheDefaults) {
  VisionParams p;
  ASSERT_EQ(ParseError("{}", &p), "");
  EXPECT_EQ(json(VisionParamsToJson(p)), json(VisionParamsToJson(VisionParams())));
}

TEST(VisionParamsTest, OverridesAndMergesColoursByName) {
  VisionParams p;
  ASSERT_EQ(ParseError(R"({
      "method": "per_colour",
      "min_blob_area": 4,
      "colours": {
        "puck": {"lower": [0, 100, 100], "upper": [8, 255, 255]},
        "nest": {"blobs": false},
        "cyan": null,
        "violet": {"lower": [10, 100, 100], "upper": [20, 255, 255], "tags": [3, 4]}
      },
      "obstacle": {"ahead": [0.4, 0.8, 0.2, 0.2]},
      "gripper": {"fill": 0.75},
      "tags": {"enabled": true, "decimate": 2}
    })",
                       &p),
            "");
  EXPECT_EQ(p.method, ColourMethod::kPerColour);
  EXPECT_EQ(p.min_blob_area, 4);
  ASSERT_NE(p.FindColour("puck"), nullptr);
  EXPECT_EQ(p.FindColour("puck")->lower.h, 0);
  EXPECT_FALSE(p.FindColour("puck")->WrapsHue());
  // A partial entry keeps the other fields.
  EXPECT_FALSE(p.FindColour("nest")->blobs);
  EXPECT_EQ(p.FindColour("nest")->lower.h, VisionParams().FindColour("nest")->lower.h);
  EXPECT_EQ(p.FindColour("cyan"), nullptr);
  ASSERT_NE(p.FindColour("violet"), nullptr);
  EXPECT_EQ(p.FindColour("violet")->tag_ids, (std::vector<int>{3, 4}));
  EXPECT_DOUBLE_EQ(p.obstacle.ahead.x, 0.4);
  EXPECT_DOUBLE_EQ(p.obstacle.left.x, VisionParams().obstacle.left.x);
  EXPECT_DOUBLE_EQ(p.gripper.fill, 0.75);
  EXPECT_TRUE(p.tags.enabled);
  EXPECT_DOUBLE_EQ(p.tags.decimate, 2);
}

TEST(VisionParamsTest, ProfileResetsToThatProfilesDefaults) {
  VisionParams p;
  ASSERT_EQ(
      ParseError(R"({"profile": "bupimo", "geometry": {"cx": 500, "outer_radius": 300}})", &p), "");
  EXPECT_EQ(p.profile(), ProfileKind::kBupimo);
  EXPECT_DOUBLE_EQ(p.geometry.cx, 500);
  EXPECT_DOUBLE_EQ(p.geometry.outer_radius, 300);
  EXPECT_EQ(p.geometry.width, 1024);
  // The bupimo puck is green.
  EXPECT_EQ(p.FindColour("puck")->lower.h,
            VisionParams(ProfileKind::kBupimo).FindColour("puck")->lower.h);
  // Without "profile", the section applies on top of what *out already holds.
  VisionParams q(ProfileKind::kBupimo);
  std::string error;
  ASSERT_TRUE(ParseVisionParams(json::parse(R"({"min_blob_area": 2})"), &q, &error)) << error;
  EXPECT_EQ(q.profile(), ProfileKind::kBupimo);
}

TEST(VisionParamsTest, ASimulatedBupimoCanUseTheSphericalImage) {
  VisionParams p;
  ASSERT_EQ(ParseError(R"({"profile": "bupimo", "geometry": {"projection": "equirectangular",
                           "width": 1024, "height": 768, "hfov_deg": 360}})",
                       &p),
            "");
  EXPECT_EQ(p.profile(), ProfileKind::kBupimo);
  EXPECT_EQ(p.geometry.projection, Projection::kEquirectangular);
  double bearing, distance;
  p.geometry.BearingDistance(511.5, 767.5, &bearing, &distance);
  EXPECT_NEAR(bearing, 0, 1e-12);
  EXPECT_NEAR(distance, 0, 1e-12);
  EXPECT_EQ(VisionParams(ProfileKind::kBupimo).geometry.projection, Projection::kDoughnut);
}

TEST(VisionParamsTest, RoundTrip) {
  for (ProfileKind kind : {ProfileKind::kSimbot, ProfileKind::kBupimo}) {
    VisionParams p(kind);
    p.colours.erase(p.colours.begin() + 1);
    p.min_blob_area = 3;
    p.geometry.width = 640;
    const json j = VisionParamsToJson(p);
    VisionParams q;  // simbot; "profile" in j switches when needed
    std::string error;
    ASSERT_TRUE(ParseVisionParams(j, &q, &error)) << error << "\n" << j.dump(2);
    EXPECT_EQ(VisionParamsToJson(q), j);
  }
}

struct BadCase {
  const char* text;
  const char* expected;  // a substring of the error
};

TEST(VisionParamsTest, BadInputNamesTheKey) {
  const std::vector<BadCase> cases = {
      {R"({"colour": {}})", "vision.colour: unknown key"},
      {R"({"colours": {"puck": {"lower": [1, 2], "upper": [3, 4, 5]}}})",
       "vision.colours.puck.lower: expected 3 numbers"},
      {R"({"colours": {"puck": {"lower": "red"}}})", "vision.colours.puck.lower: expected 3"},
      {R"({"colours": {"puck": {"upper": [180, 255, 255]}}})",
       "vision.colours.puck.upper: hue must be an integer in [0, 179]"},
      {R"({"colours": {"puck": {"upper": [10, 256, 255]}}})",
       "vision.colours.puck.upper: saturation"},
      {R"({"colours": {"puck": {"upper": [10.5, 255, 255]}}})", "vision.colours.puck.upper"},
      {R"({"colours": {"puck": {"lower": [0, 0, 0], "uper": [1, 1, 1]}}})",
       "vision.colours.puck.uper: unknown key"},
      {R"({"colours": {"violet": {"lower": [150, 50, 50]}}})",
       "vision.colours.violet: a new colour needs \"lower\" and \"upper\""},
      {R"({"colours": {"Pink!": {"lower": [1, 1, 1], "upper": [2, 2, 2]}}})",
       "vision.colours.Pink!: colour names"},
      {R"({"colours": {"puck": {"lower": [0, 200, 0], "upper": [10, 100, 255]}}})",
       "vision.colours.puck: lower saturation"},
      {R"({"colours": {"puck": {"tags": [30]}}})", "vision.colours.puck.tags: tag ids"},
      {R"({"colours": {"puck": {"tags": [1]}, "nest": {"tags": [1]}}})", "belongs to two"},
      {R"({"colours": {"puck": {"require_tag": true}}})", "vision.colours.puck.require_tag"},
      {R"({"colours": {"puck": {"blobs": 1}}})", "vision.colours.puck.blobs: expected true"},
      {R"({"colours": []})", "vision.colours: expected an object"},
      {R"({"colours": {"obstacle": null}})", "vision.obstacle.colour: no colour named"},
      {R"({"obstacle": {"colour": "wall"}})", "vision.obstacle.colour: no colour named \"wall\""},
      {R"({"obstacle": {"ahead": [0.5, 0.5, 0.6, 0.1]}})", "vision.obstacle.ahead: expected x"},
      {R"({"obstacle": {"left": [0, 0, 1]}})", "vision.obstacle.left: expected 4 numbers"},
      {R"({"obstacle": {"rigth": [0, 0, 1, 1]}})", "vision.obstacle.rigth: unknown key"},
      {R"({"gripper": {"fill": 0}})", "vision.gripper.fill: expected a number in (0, 1]"},
      {R"({"gripper": {"colour": "ball"}})", "vision.gripper.colour: no colour named"},
      {R"({"gripper": []})", "vision.gripper: expected an object"},
      {R"({"tags": {"max_hamming": 3}})", "vision.tags.max_hamming: expected an integer in [0, 2]"},
      {R"({"tags": {"decimate": 0.5}})", "vision.tags.decimate"},
      {R"({"tags": {"enabled": "yes"}})", "vision.tags.enabled: expected true or false"},
      {R"({"profile": "epuck"})", "vision.profile: expected one of \"simbot\", \"bupimo\""},
      {R"({"method": "fast"})", "vision.method: expected one of"},
      {R"({"min_blob_area": -1})", "vision.min_blob_area"},
      {R"({"geometry": {"width": 0}})", "vision.geometry.width"},
      {R"({"geometry": {"hfov_deg": 400}})", "vision.geometry.hfov_deg"},
      {R"({"geometry": {"cx": 3}})", "vision.geometry.cx: only for the doughnut projection"},
      {R"({"profile": "bupimo", "geometry": {"hfov_deg": 90}})",
       "vision.geometry.hfov_deg: only for the equirectangular projection"},
      {R"({"geometry": {"projection": "fisheye"}})", "vision.geometry.projection: expected one"},
      {R"({"profile": "bupimo", "geometry": {"inner_radius": 400}})",
       "vision.geometry.outer_radius: must exceed inner_radius"},
      {R"([1, 2])", "vision: expected an object"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.text);
    VisionParams p;
    const json before = VisionParamsToJson(p);
    std::string error;
    EXPECT_FALSE(ParseVisionParams(json::parse(c.text), &p, &error));
    EXPECT_NE(error.find(c.expected), std::string::npos) << "error: " << error;
    // A failed parse leaves *out unchanged.
    EXPECT_EQ(VisionParamsToJson(p), before);
  }
}

}  // namespace
}  // namespace forager
