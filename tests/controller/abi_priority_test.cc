// Loads the built libforager_priority.so through controller_abi.h and the loader alone, as a
// host does: no header of the controller's internals is included here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "forager/controller_abi.h"
#include "forager/controller_loader.h"

namespace forager {
namespace {

const char kLibrary[] = FORAGER_BINARY_DIR "/lib/libforager_priority.so";

std::unique_ptr<ControllerLibrary> Open() {
  std::string error;
  auto lib = ControllerLibrary::Open(kLibrary, &error);
  EXPECT_NE(lib, nullptr) << error;
  return lib;
}

// A 512x256 RGB picture of grey floor, in a buffer whose rows are padded to `stride` bytes
// (the padding is filled with 0xAB so that a reader ignoring the stride sees garbage).
std::vector<uint8_t> GreyImage(int width, int height, int stride) {
  std::vector<uint8_t> buf(static_cast<size_t>(stride) * height, 0xAB);
  for (int y = 0; y < height; ++y) {
    std::memset(&buf[static_cast<size_t>(y) * stride], 150, static_cast<size_t>(width) * 3);
  }
  return buf;
}

forager_observation Observation(double t, const std::vector<uint8_t>& buf, int width, int height,
                                int stride, int format) {
  forager_observation obs;
  std::memset(&obs, 0, sizeof(obs));
  obs.time_s = t;
  obs.image.data = buf.data();
  obs.image.width = width;
  obs.image.height = height;
  obs.image.stride = stride;
  obs.image.format = format;
  return obs;
}

TEST(AbiTest, NameVersionAndEventNames) {
  auto lib = Open();
  ASSERT_NE(lib, nullptr);
  EXPECT_EQ(lib->name(), "priority_forager");
  EXPECT_EQ(lib->abi_version(), FORAGER_CONTROLLER_ABI_VERSION);
  EXPECT_STREQ(lib->EventName(FORAGER_EVENT_EXPERIMENT_START), "experiment_start");
  EXPECT_STREQ(lib->EventName(FORAGER_EVENT_FOLLOW_BEACON), "follow_beacon");
  EXPECT_STREQ(lib->EventName(FORAGER_EVENT_EXPERIMENT_END), "experiment_end");
  EXPECT_STREQ(lib->EventName(-1), "");
  EXPECT_STREQ(lib->EventName(9), "");
}

TEST(AbiTest, InvalidParamsAreRefusedNamingTheKey) {
  auto lib = Open();
  ASSERT_NE(lib, nullptr);
  std::string error;
  EXPECT_EQ(lib->Create(R"({"behaviour": {"forward_sped": 0.1}})", 1, &error), nullptr);
  EXPECT_NE(error.find("behaviour.forward_sped"), std::string::npos) << error;
  EXPECT_EQ(lib->Create("{not json", 1, &error), nullptr);
  EXPECT_NE(error.find("params: not valid JSON"), std::string::npos) << error;
  EXPECT_EQ(lib->Create(R"({"behaviour": {"priorities": ["green", 7]}})", 1, &error), nullptr);
  EXPECT_NE(error.find("behaviour.priorities[1]"), std::string::npos) << error;
}

TEST(AbiTest, StepsOnAPaddedRgbImage) {
  auto lib = Open();
  ASSERT_NE(lib, nullptr);
  std::string error;
  auto ctrl =
      lib->Create(R"({"profile": "simbot", "behaviour": {"priorities": ["cyan"]}})", 7, &error);
  ASSERT_NE(ctrl, nullptr) << error;
  EXPECT_NE(ctrl->Describe().find("{"), std::string::npos);

  const int w = 512, h = 256, stride = w * 3 + 64;
  std::vector<uint8_t> img = GreyImage(w, h, stride);
  forager_observation obs = Observation(0.0, img, w, h, stride, FORAGER_PIXEL_RGB8);
  forager_command cmd;
  ASSERT_TRUE(ctrl->Step(obs, &cmd, &error)) << error;
  ASSERT_GE(cmd.num_events, 2);
  EXPECT_EQ(cmd.events[0].kind, FORAGER_EVENT_EXPERIMENT_START);
  EXPECT_EQ(cmd.events[0].time_s, 0.0);
  // Nothing in view, no puck: wandering without a puck, a thesis motion.
  EXPECT_EQ(cmd.events[1].kind, FORAGER_EVENT_WANDER_WITHOUT_PUCK);
  EXPECT_STREQ(cmd.events[1].detail, "");
  EXPECT_TRUE(cmd.left_mps > 0 || cmd.right_mps > 0) << cmd.left_mps << " " << cmd.right_mps;
  EXPECT_EQ(cmd.gripper, FORAGER_GRIPPER_OPEN);

  const std::string d = ctrl->Describe();
  EXPECT_NE(d.find("\"behaviour\":\"wander\""), std::string::npos) << d;
  EXPECT_NE(d.find("\"percept\""), std::string::npos) << d;

  // The next ticks emit no event while the behaviour holds.
  obs.time_s = 0.1;
  ASSERT_TRUE(ctrl->Step(obs, &cmd, &error)) << error;
  EXPECT_EQ(cmd.num_events, 0);

  // BGR works too.
  obs.image.format = FORAGER_PIXEL_BGR8;
  obs.time_s = 0.2;
  ASSERT_TRUE(ctrl->Step(obs, &cmd, &error)) << error;

  ctrl->Finish(12.0, &cmd);
  ASSERT_EQ(cmd.num_events, 1);
  EXPECT_EQ(cmd.events[0].kind, FORAGER_EVENT_EXPERIMENT_END);
  EXPECT_EQ(cmd.events[0].time_s, 12.0);
  EXPECT_EQ(cmd.left_mps, 0);
  EXPECT_EQ(cmd.right_mps, 0);
}

TEST(AbiTest, BadImagesAreRefusedWithAMessage) {
  auto lib = Open();
  ASSERT_NE(lib, nullptr);
  std::string error;
  auto ctrl = lib->Create("{}", 1, &error);
  ASSERT_NE(ctrl, nullptr) << error;
  const int w = 64, h = 32;
  std::vector<uint8_t> img = GreyImage(w, h, w * 3);
  forager_command cmd;

  forager_observation obs = Observation(0.0, img, w, h, w * 3, FORAGER_PIXEL_GRAY8);
  EXPECT_FALSE(ctrl->Step(obs, &cmd, &error));
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(cmd.left_mps, 0);
  EXPECT_EQ(cmd.right_mps, 0);
  EXPECT_EQ(cmd.num_events, 0);

  obs = Observation(0.0, img, w, h, w * 3, 42);
  error.clear();
  EXPECT_FALSE(ctrl->Step(obs, &cmd, &error));
  EXPECT_FALSE(error.empty());

  obs = Observation(0.0, img, w, h, w * 3 - 1, FORAGER_PIXEL_RGB8);  // stride too small
  error.clear();
  EXPECT_FALSE(ctrl->Step(obs, &cmd, &error));
  EXPECT_FALSE(error.empty());

  obs = Observation(0.0, img, w, h, w * 3, FORAGER_PIXEL_RGB8);
  obs.image.data = nullptr;
  error.clear();
  EXPECT_FALSE(ctrl->Step(obs, &cmd, &error));
  EXPECT_FALSE(error.empty());

  // A good image afterwards works, and the refused ones emitted no experiment_start.
  obs = Observation(1.0, img, w, h, w * 3, FORAGER_PIXEL_RGB8);
  ASSERT_TRUE(ctrl->Step(obs, &cmd, &error)) << error;
  ASSERT_GE(cmd.num_events, 1);
  EXPECT_EQ(cmd.events[0].kind, FORAGER_EVENT_EXPERIMENT_START);
  EXPECT_EQ(cmd.events[0].time_s, 1.0);
}

// Geometric perception (controller_abi.h, observation.percept): the host's detections replace
// the vision stage, there are no pixels, and the behaviours act on them as on a seen image.
forager_blob Blob(const char* colour, double x, double y, double area) {
  forager_blob b;
  std::memset(&b, 0, sizeof(b));
  std::snprintf(b.colour, sizeof(b.colour), "%s", colour);
  b.x = x;
  b.y = y;
  b.area = area;
  b.tag_id = -1;
  return b;
}

forager_observation PerceptObservation(double t, const forager_percept* p) {
  forager_observation obs;
  std::memset(&obs, 0, sizeof(obs));
  obs.time_s = t;
  obs.image.width = 512;  // the size the detections refer to; no data
  obs.image.height = 256;
  obs.percept = p;
  return obs;
}

TEST(AbiTest, HostDetectionsReplaceTheImage) {
  auto lib = Open();
  ASSERT_NE(lib, nullptr);
  std::string error;
  auto ctrl = lib->Create(R"({"profile": "simbot", "behaviour": {"approach": "hsi",
                              "priorities": ["cyan"]}})", 7, &error);
  ASSERT_NE(ctrl, nullptr) << error;
  forager_percept p;
  std::memset(&p, 0, sizeof(p));
  p.can_move_forwards = p.can_turn_left = p.can_turn_right = 1;
  // A cyan beacon far to the robot's left (mirrored image: right of the centre column).
  p.blobs[p.num_blobs++] = Blob("cyan", 383.5, 132, 300);
  // A puck, but no source in view: no pick-up licence, so it follows the beacon.
  p.blobs[p.num_blobs++] = Blob("puck", 255.5, 200, 120);
  forager_observation obs = PerceptObservation(0, &p);
  forager_command cmd;
  ASSERT_TRUE(ctrl->Step(obs, &cmd, &error)) << error;
  ASSERT_GE(cmd.num_events, 2);
  EXPECT_EQ(cmd.events[1].kind, FORAGER_EVENT_FOLLOW_BEACON);
  EXPECT_STREQ(cmd.events[1].detail, "cyan");
  // Turning towards its left: the right wheel faster.
  EXPECT_GT(cmd.right_mps, cmd.left_mps);
  const std::string d = ctrl->Describe();
  // The percept got bearings from the controller's own geometry: x 383.5 is +90 degrees.
  EXPECT_NE(d.find("\"bearing\":1.57"), std::string::npos) << d;

  // Blocked regions reach the behaviours too: everything blocked, it backs off or turns hard.
  p.num_blobs = 0;
  p.can_move_forwards = p.can_turn_left = p.can_turn_right = 0;
  obs.time_s = 0.1;
  ASSERT_TRUE(ctrl->Step(obs, &cmd, &error)) << error;
  EXPECT_FALSE(cmd.left_mps > 0 && cmd.right_mps > 0) << cmd.left_mps << " " << cmd.right_mps;
}

TEST(AbiTest, BadHostDetectionsAreRefusedNamingTheBlob) {
  auto lib = Open();
  ASSERT_NE(lib, nullptr);
  std::string error;
  auto ctrl = lib->Create("{}", 1, &error);
  ASSERT_NE(ctrl, nullptr) << error;
  forager_percept p;
  std::memset(&p, 0, sizeof(p));
  forager_command cmd;
  p.num_blobs = 1;
  p.blobs[0] = Blob("magenta", 10, 10, 5);
  forager_observation obs = PerceptObservation(0, &p);
  EXPECT_FALSE(ctrl->Step(obs, &cmd, &error));
  EXPECT_NE(error.find("blob 0: 'magenta' is not a colour of the vision parameters"),
            std::string::npos)
      << error;
  EXPECT_EQ(cmd.left_mps, 0);
  p.blobs[0] = Blob("puck", std::nan(""), 10, 5);
  EXPECT_FALSE(ctrl->Step(obs, &cmd, &error));
  EXPECT_NE(error.find("finite"), std::string::npos) << error;
  p.num_blobs = FORAGER_MAX_BLOBS + 1;
  EXPECT_FALSE(ctrl->Step(obs, &cmd, &error));
  EXPECT_NE(error.find("num_blobs"), std::string::npos) << error;
  p.num_blobs = 1;
  std::memset(p.blobs[0].colour, 'x', sizeof(p.blobs[0].colour));
  EXPECT_FALSE(ctrl->Step(obs, &cmd, &error));
  EXPECT_NE(error.find("not NUL-terminated"), std::string::npos) << error;
}

TEST(AbiTest, SameSeedSameCommands) {
  auto lib = Open();
  ASSERT_NE(lib, nullptr);
  std::string error;
  auto a = lib->Create("{}", 99, &error);
  auto b = lib->Create("{}", 99, &error);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  const int w = 128, h = 64;
  std::vector<uint8_t> img = GreyImage(w, h, w * 3);
  for (int i = 0; i < 30; ++i) {
    forager_observation obs = Observation(i * 0.1, img, w, h, w * 3, FORAGER_PIXEL_RGB8);
    forager_command ca, cb;
    ASSERT_TRUE(a->Step(obs, &ca, &error)) << error;
    ASSERT_TRUE(b->Step(obs, &cb, &error)) << error;
    EXPECT_EQ(ca.left_mps, cb.left_mps) << i;
    EXPECT_EQ(ca.right_mps, cb.right_mps) << i;
  }
}

}  // namespace
}  // namespace forager
