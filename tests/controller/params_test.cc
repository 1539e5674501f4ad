// Tests of the controller parameter parser: defaults, the shipped files, and refusals that name
// the key.
#include "forager/params.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "forager/text_file.h"

namespace forager {
namespace {

// The file's text, "" when it cannot be read (forager::ReadTextFile).
std::string ReadFile(const std::string& path) {
  std::string text, error;
  return ReadTextFile(path, &text, &error) ? text : "";
}

TEST(ParamsTest, EmptyObjectGivesTheSimbotDefaults) {
  ControllerParams p;
  std::string error;
  ASSERT_TRUE(ParseControllerParams("{}", &p, &error)) << error;
  EXPECT_EQ(p.profile, "simbot");
  EXPECT_EQ(p.vision.profile(), ProfileKind::kSimbot);
  const BehaviourParams d;
  EXPECT_EQ(p.behaviour.forward_speed, d.forward_speed);
  EXPECT_EQ(p.behaviour.has_puck_source, HasPuckSource::kGripperImage);
  EXPECT_EQ(p.behaviour.approach, Approach::kHsi);
  EXPECT_TRUE(p.behaviour.priorities.empty());
  EXPECT_DOUBLE_EQ(p.behaviour.hard_turn_ratio, 2.0 / 3.0);
  EXPECT_EQ(p.behaviour.wander_hold_ticks, 3);
  EXPECT_DOUBLE_EQ(p.behaviour.deposit_backup_s, 1.5);
}

TEST(ParamsTest, BupimoProfileDefaults) {
  ControllerParams p;
  std::string error;
  ASSERT_TRUE(ParseControllerParams(R"({"profile": "bupimo"})", &p, &error)) << error;
  EXPECT_EQ(p.profile, "bupimo");
  EXPECT_EQ(p.vision.profile(), ProfileKind::kBupimo);
  EXPECT_EQ(p.behaviour.has_puck_source, HasPuckSource::kProximity);
  EXPECT_TRUE(p.behaviour.pixy_enabled);
}

TEST(ParamsTest, EveryBehaviourKeyIsRead) {
  const char* text = R"({"profile": "simbot", "behaviour": {
      "approach": "si", "priorities": ["cyan", "green"],
      "puck_colour": "puck", "nest_colour": "nest", "source_colour": "source",
      "forward_speed": 0.2, "backward_speed": 0.12, "turn_speed": 0.09,
      "hard_turn_speed": 0.11, "hard_turn_ratio": 0.5, "ahead_bearing": 0.3,
      "wander_hold_ticks": 4, "at_nest_distance": 0.31, "at_source_distance": 0.45,
      "at_beacon_distance": 0.46, "pick_up_centre_bearing": 0.08,
      "pick_up_blind_drive_s": 0.7, "deposit_backup_s": 2.0, "deposit_leave_s": 0.5,
      "boxed_with_puck_max_s": 20, "blocked_ahead_max_s": 12, "has_puck_source": "proximity", "proximity_indices": [0, 5],
      "proximity_threshold": 4.5, "pixy_enabled": true, "pixy_puck_signature": 3,
      "pixy_frame_width": 316, "pixy_centre_tolerance": 12}})";
  ControllerParams p;
  std::string error;
  ASSERT_TRUE(ParseControllerParams(text, &p, &error)) << error;
  const BehaviourParams& b = p.behaviour;
  EXPECT_EQ(b.approach, Approach::kSi);
  EXPECT_EQ(b.priorities, (std::vector<std::string>{"cyan", "green"}));
  EXPECT_EQ(b.forward_speed, 0.2);
  EXPECT_EQ(b.backward_speed, 0.12);
  EXPECT_EQ(b.turn_speed, 0.09);
  EXPECT_EQ(b.hard_turn_speed, 0.11);
  EXPECT_EQ(b.hard_turn_ratio, 0.5);
  EXPECT_EQ(b.ahead_bearing, 0.3);
  EXPECT_EQ(b.wander_hold_ticks, 4);
  EXPECT_EQ(b.at_nest_distance, 0.31);
  EXPECT_EQ(b.at_source_distance, 0.45);
  EXPECT_EQ(b.at_beacon_distance, 0.46);
  EXPECT_EQ(b.pick_up_centre_bearing, 0.08);
  EXPECT_EQ(b.pick_up_blind_drive_s, 0.7);
  EXPECT_EQ(b.deposit_backup_s, 2.0);
  EXPECT_EQ(b.deposit_leave_s, 0.5);
  EXPECT_EQ(b.boxed_with_puck_max_s, 20);
  EXPECT_EQ(b.blocked_ahead_max_s, 12);
  EXPECT_EQ(b.has_puck_source, HasPuckSource::kProximity);
  EXPECT_EQ(b.proximity_indices, (std::vector<int>{0, 5}));
  EXPECT_EQ(b.proximity_threshold, 4.5);
  EXPECT_TRUE(b.pixy_enabled);
  EXPECT_EQ(b.pixy_puck_signature, 3);
  EXPECT_EQ(b.pixy_frame_width, 316);
  EXPECT_EQ(b.pixy_centre_tolerance, 12);
}

TEST(ParamsTest, ShippedParameterFilesParse) {
  for (const char* name : {"simbot", "bupimo"}) {
    const std::string path = std::string(FORAGER_SOURCE_DIR) + "/models/params/" + name + ".json";
    const std::string text = ReadFile(path);
    ASSERT_FALSE(text.empty()) << path;
    ControllerParams p;
    std::string error;
    ASSERT_TRUE(ParseControllerParams(text, &p, &error)) << path << ": " << error;
    EXPECT_EQ(p.profile, name);
    // The files spell out the built-in defaults of their profile.
    const BehaviourParams d =
        DefaultBehaviourParams(p.profile == "simbot" ? ProfileKind::kSimbot : ProfileKind::kBupimo);
    const BehaviourParams& b = p.behaviour;
    EXPECT_EQ(b.forward_speed, d.forward_speed) << path;
    EXPECT_EQ(b.turn_speed, d.turn_speed) << path;
    EXPECT_EQ(b.hard_turn_speed, d.hard_turn_speed) << path;
    EXPECT_EQ(b.at_nest_distance, d.at_nest_distance) << path;
    EXPECT_EQ(b.at_source_distance, d.at_source_distance) << path;
    EXPECT_EQ(b.at_beacon_distance, d.at_beacon_distance) << path;
    EXPECT_EQ(b.has_puck_source, d.has_puck_source) << path;
    EXPECT_EQ(b.pixy_enabled, d.pixy_enabled) << path;
  }
}

struct BadCase {
  const char* json;
  const char* expected;  // a prefix of the error
};

TEST(ParamsTest, RefusalsNameTheKey) {
  const BadCase cases[] = {
      {"", "params: not valid JSON"},
      {"{\"behaviour\": {", "params: not valid JSON"},
      {"[1, 2]", "params: expected a JSON object"},
      {R"({"behavior": {}})", "behavior: unknown key"},
      {R"({"profile": "roomba"})", "profile: expected one of \"simbot\", \"bupimo\""},
      {R"({"behaviour": 3})", "behaviour: expected an object"},
      {R"({"vision": []})", "vision: expected an object"},
      {R"({"behaviour": {"forwrd_speed": 0.1}})", "behaviour.forwrd_speed: unknown key"},
      {R"({"behaviour": {"forward_speed": -0.1}})", "behaviour.forward_speed: expected a number"},
      {R"({"behaviour": {"forward_speed": 0}})", "behaviour.forward_speed: expected a number"},
      {R"({"behaviour": {"forward_speed": "fast"}})", "behaviour.forward_speed: expected a number"},
      {R"({"behaviour": {"hard_turn_ratio": 1.5}})", "behaviour.hard_turn_ratio"},
      {R"({"behaviour": {"wander_hold_ticks": 2.5}})",
       "behaviour.wander_hold_ticks: expected an integer"},
      {R"({"behaviour": {"wander_hold_ticks": 0}})", "behaviour.wander_hold_ticks"},
      {R"({"behaviour": {"approach": "HSI"}})", "behaviour.approach: expected one of"},
      {R"({"behaviour": {"priorities": "green"}})", "behaviour.priorities: expected a list"},
      {R"({"behaviour": {"priorities": ["green", 3]}})", "behaviour.priorities[1]"},
      {R"({"behaviour": {"priorities": ["green", "green"]}})",
       "behaviour.priorities[1]: duplicate"},
      {R"({"behaviour": {"priorities": ["magenta"]}})",
       "behaviour.priorities[0]: colour \"magenta\" is not a blob colour"},
      {R"({"behaviour": {"priorities": ["puck"]}})", "behaviour.priorities: \"puck\" is the"},
      {R"({"behaviour": {"puck_colour": "obstacle"}})",
       "behaviour.puck_colour: colour \"obstacle\" is not a blob colour"},
      {R"({"behaviour": {"nest_colour": ""}})", "behaviour.nest_colour: expected a non-empty"},
      {R"({"behaviour": {"has_puck_source": "proximity", "proximity_indices": []}})",
       "behaviour.proximity_indices: must not be empty"},
      {R"({"behaviour": {"proximity_indices": [8]}})", "behaviour.proximity_indices[0]"},
      {R"({"behaviour": {"pixy_puck_signature": 9}})", "behaviour.pixy_puck_signature"},
      {R"({"behaviour": {"pixy_enabled": 1}})", "behaviour.pixy_enabled: expected true or false"},
      {R"({"vision": {"no_such_key": 1}})", "vision.no_such_key"},
      {R"({"profile": "simbot", "vision": {"profile": "bupimo"}})", "vision.profile"},
  };
  for (const BadCase& c : cases) {
    ControllerParams p;
    std::string error;
    EXPECT_FALSE(ParseControllerParams(c.json, &p, &error)) << c.json;
    EXPECT_EQ(error.rfind(c.expected, 0), 0u)
        << "input: " << c.json << "\nerror: " << error << "\nexpected prefix: " << c.expected;
  }
}

TEST(ParamsTest, OutputUntouchedOnFailure) {
  ControllerParams p;
  p.behaviour.forward_speed = 0.42;
  std::string error;
  EXPECT_FALSE(ParseControllerParams(R"({"behaviour": {"turn_speed": -1}})", &p, &error));
  EXPECT_EQ(p.behaviour.forward_speed, 0.42);
}

}  // namespace
}  // namespace forager
