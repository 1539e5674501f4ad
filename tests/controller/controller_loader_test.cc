// The loader against controller libraries that break the ABI's promises (issue 17, item 11):
// small C libraries built in the test tree (hostile/hostile_controller.c), opened with dlopen
// through ControllerLibrary exactly as the hosts open theirs.
#include "forager/controller_loader.h"

#include <gtest/gtest.h>

#include <string>

namespace forager {
namespace {

std::string Hostile(const std::string& name) {
  return FORAGER_BINARY_DIR "/tests/hostile/libhostile_" + name + ".so";
}

std::unique_ptr<ControllerLibrary> OpenOk(const std::string& name) {
  std::string error;
  auto lib = ControllerLibrary::Open(Hostile(name), &error);
  EXPECT_NE(lib, nullptr) << error;
  return lib;
}

// A library that opens, and an instance of it; the test fails when either does not come.
struct Opened {
  std::unique_ptr<ControllerLibrary> lib;
  std::unique_ptr<ControllerInstance> instance;
};
Opened OpenAndCreate(const std::string& name) {
  Opened o;
  std::string error;
  o.lib = ControllerLibrary::Open(Hostile(name), &error);
  EXPECT_NE(o.lib, nullptr) << error;
  if (o.lib != nullptr) o.instance = o.lib->Create("{}", 1, &error);
  EXPECT_NE(o.instance, nullptr) << error;
  return o;
}

forager_observation Observation(double t) {
  forager_observation obs = forager_observation();
  obs.time_s = t;
  return obs;
}

// Steps `c` n times; returns the last command and whether every step succeeded.
bool StepTimes(ControllerInstance* c, int n, forager_command* cmd, std::string* error) {
  for (int i = 0; i < n; ++i) {
    if (!c->Step(Observation(0.1 * i), cmd, error)) return false;
  }
  return true;
}

// The versioning rule of controller_abi.h: a library built for another ABI version is refused
// with both versions named, before any other symbol is looked up (this one lacks describe()).
TEST(ControllerLoaderTest, ALibraryOfAnotherAbiVersionIsRefusedNamingBothVersions) {
  std::string error;
  EXPECT_EQ(ControllerLibrary::Open(Hostile("next_abi"), &error), nullptr);
  EXPECT_EQ(error, "controller library " + Hostile("next_abi") +
                       ": built for controller ABI version " +
                       std::to_string(FORAGER_CONTROLLER_ABI_VERSION + 1) +
                       ", this host speaks version " +
                       std::to_string(FORAGER_CONTROLLER_ABI_VERSION) +
                       " (rebuild it against this host's forager/controller_abi.h)");
}

TEST(ControllerLoaderTest, NullNameIsRefusedNamingTheLibrary) {
  std::string error;
  EXPECT_EQ(ControllerLibrary::Open(Hostile("null_name"), &error), nullptr);
  EXPECT_EQ(error, "controller library " + Hostile("null_name") +
                       ": forager_controller_name() returned NULL (the ABI wants a short "
                       "static name)");
}

TEST(ControllerLoaderTest, EventNameOutsideTheVocabularyIsRefused) {
  std::string error;
  EXPECT_EQ(ControllerLibrary::Open(Hostile("bad_event_name"), &error), nullptr);
  EXPECT_NE(error.find(Hostile("bad_event_name")), std::string::npos) << error;
  EXPECT_NE(error.find("forager_event_name(6) returned \"deposit,\"now\"\""), std::string::npos)
      << error;
}

TEST(ControllerLoaderTest, UnterminatedCreateErrorIsReadWithinItsBuffer) {
  auto lib = OpenOk("unterminated_error");
  ASSERT_NE(lib, nullptr);
  std::string error;
  EXPECT_EQ(lib->Create("{}", 1, &error), nullptr);
  // Every byte of the buffer it was given, not one beyond.
  EXPECT_EQ(error, std::string(ControllerLibrary::kMaxMessageBytes, 'x'));
}

TEST(ControllerLoaderTest, NullLastErrorIsAnErrorNamingTheLibrary) {
  Opened o = OpenAndCreate("null_last_error");
  ASSERT_NE(o.instance, nullptr);
  ControllerInstance* c = o.instance.get();
  std::string error;
  forager_command cmd;
  EXPECT_FALSE(StepTimes(c, 3, &cmd, &error));
  EXPECT_EQ(error, "controller library " + Hostile("null_last_error") +
                       ": step failed and forager_controller_last_error() returned NULL");
  // What the library wrote (0.6 m/s, 1000 events) is not what the host gets.
  EXPECT_EQ(cmd.left_mps, 0);
  EXPECT_EQ(cmd.right_mps, 0);
  EXPECT_EQ(cmd.gripper, FORAGER_GRIPPER_KEEP);
  EXPECT_EQ(cmd.num_events, 0);
}

TEST(ControllerLoaderTest, FailedStepGivesItsMessageAndAStoppedCommand) {
  Opened o = OpenAndCreate("step_fails");
  ASSERT_NE(o.instance, nullptr);
  ControllerInstance* c = o.instance.get();
  std::string error;
  forager_command cmd;
  ASSERT_TRUE(StepTimes(c, 2, &cmd, &error)) << error;
  EXPECT_EQ(cmd.left_mps, 0.05);
  EXPECT_FALSE(c->Step(Observation(0.2), &cmd, &error));
  EXPECT_EQ(error, "hostile: the camera is upside down");
  EXPECT_EQ(cmd.left_mps, 0);
  EXPECT_EQ(cmd.num_events, 0);
}

TEST(ControllerLoaderTest, NanWheelSpeedIsAStepError) {
  Opened o = OpenAndCreate("nan_speed");
  ASSERT_NE(o.instance, nullptr);
  ControllerInstance* c = o.instance.get();
  std::string error;
  forager_command cmd;
  EXPECT_FALSE(StepTimes(c, 3, &cmd, &error));
  EXPECT_EQ(error, "controller library " + Hostile("nan_speed") +
                       ": step returned a wheel speed that is not finite");
  EXPECT_EQ(cmd.left_mps, 0);
}

TEST(ControllerLoaderTest, DetailsAreTerminatedAndNullDescribeIsEmpty) {
  Opened o = OpenAndCreate("detail");
  ASSERT_NE(o.instance, nullptr);
  ControllerInstance* c = o.instance.get();
  std::string error;
  forager_command cmd;
  ASSERT_TRUE(StepTimes(c, 2, &cmd, &error)) << error;
  ASSERT_EQ(cmd.num_events, 3);
  EXPECT_STREQ(cmd.events[0].detail, "green, \"the\" one\nnext,line");  // kept as it is
  // 32 bytes without a NUL: cut to 31, terminated.
  EXPECT_EQ(std::string(cmd.events[1].detail), std::string(FORAGER_EVENT_DETAIL_SIZE - 1, 'z'));
  // Bytes that are not UTF-8 become '?', the rest stays (found by fuzzing the events.csv
  // reader: such text made the metrics' JSON throw).
  EXPECT_STREQ(cmd.events[2].detail, "caf\xc3\xa9 ??.");
  EXPECT_EQ(c->Describe(), "{}");
  EXPECT_STREQ(o.lib->EventName(FORAGER_EVENT_FOLLOW_BEACON), "follow_beacon");
  EXPECT_STREQ(o.lib->EventName(99), "");
  EXPECT_STREQ(o.lib->EventName(-1), "");
}

TEST(ControllerLoaderTest, TheProjectsOwnControllerPassesEveryCheck) {
  std::string error;
  auto lib = ControllerLibrary::Open(FORAGER_BINARY_DIR "/lib/libforager_priority.so", &error);
  ASSERT_NE(lib, nullptr) << error;
  EXPECT_EQ(lib->name(), "priority_forager");
}

}  // namespace
}  // namespace forager
