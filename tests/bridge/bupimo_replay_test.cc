// Replay, recording and the control loop, with the real controller library of this build:
// offline runs of forager-bupimo, SIGTERM, and a Zumo port lost and found mid-run.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "bridge_test_util.h"
#include "forager/bridge/bupimo_io.h"
#include "forager/bridge/bupimo_loop.h"
#include "forager/controller_loader.h"
#include "forager/metrics.h"

namespace forager::bridge {
namespace {

using testing::FakeZumo;
using testing::PtyPair;
using testing::ReadLines;
using testing::TempDir;
using testing::WaitFor;

const char kExe[] = FORAGER_BINARY_DIR "/bin/forager-bupimo";
const char kController[] = FORAGER_BINARY_DIR "/lib/libforager_priority.so";

std::string WriteCalibration(const std::string& dir) {
  const std::string path = dir + "/calibration.json";
  testing::WriteText(path, R"({"width": 1024, "height": 768, "cx": 512, "cy": 384,
                              "inner_radius": 100, "outer_radius": 370})");
  return path;
}

TEST(ReplayRobotIoTest, ReadsARecording) {
  TempDir dir("replay");
  testing::MakeRecording(dir.path(), 5);
  ReplayRobotIo io(dir.path(), nullptr, 0.65);
  std::string error;
  ASSERT_TRUE(io.Start(&error)) << error;
  EXPECT_EQ(io.num_ticks(), 5u);
  for (int i = 0; i < 5; ++i) {
    forager_observation obs;
    ASSERT_EQ(io.Read(&obs), IoStatus::kOk) << io.last_error();
    EXPECT_NEAR(obs.time_s, 0.1 * i, 1e-9);
    EXPECT_EQ(obs.image.width, 1024);
    EXPECT_EQ(obs.image.height, 768);
    EXPECT_EQ(obs.image.format, FORAGER_PIXEL_BGR8);
    EXPECT_GE(obs.image.stride, 1024 * 3);
    ASSERT_NE(obs.image.data, nullptr);
    // Recorded Zumo counts [0, f, f, 1] reach the controller in the link's order (left,
    // front-left, front-right, right), as the simulated Bupimo's rangefinders do.
    ASSERT_EQ(obs.num_proximity, 4);
    EXPECT_EQ(obs.proximity[0], 0);
    EXPECT_EQ(obs.proximity[1], i >= 2 ? 6 : 0);
    EXPECT_EQ(obs.proximity[2], i >= 2 ? 6 : 0);
    EXPECT_EQ(obs.proximity[3], 1);
    ASSERT_EQ(obs.num_pixy_blocks, 1);
    EXPECT_EQ(obs.pixy_blocks[0].x, 100 + i);
    EXPECT_EQ(obs.pixy_blocks[0].width, 30);
    EXPECT_EQ(io.Finished(), i == 4);
  }
  forager_observation obs;
  EXPECT_EQ(io.Read(&obs), IoStatus::kNoData);
  EXPECT_TRUE(io.Finished());
  io.Stop();  // nothing to stop offline; must not crash
  forager_command cmd = {};
  EXPECT_EQ(io.Write(cmd), IoStatus::kOk);
}

TEST(ReplayRobotIoTest, BadRecordingsAreNamedByFileAndLine) {
  TempDir dir("badreplay");
  std::string error;
  {
    ReplayRobotIo io(dir.path(), nullptr, 0.65);
    EXPECT_FALSE(io.Start(&error));
    EXPECT_NE(error.find(dir.path() + "/readings.jsonl: cannot open"), std::string::npos);
  }
  const std::string index = dir.path() + "/readings.jsonl";
  const struct {
    const char* line2;
    const char* message;
  } cases[] = {
      {"{\"t\": 0.1}", ":2: frame: required"},
      {"{\"t\": 0.1, \"frame\": \"f.png\", \"proximity\": [1, 2, 3]}", ":2: proximity: must be 4"},
      {"{\"t\": 0.1, \"frame\": \"f.png\", \"proximity\": [1, 2, 3, 9]}",
       ":2: proximity[3]: must be an integer 0 to 6"},
      {"{\"t\": 0.1, \"frame\": \"f.png\", \"pixy\": [[1, 2]]}", ":2: pixy: each block"},
      {"{\"t\": 0.0, \"frame\": \"f.png\"}", ":2: t: goes backwards"},
      {"{\"t\": 0.1, \"frame\": \"f.png\", \"extra\": 1}", ":2: extra: unknown key"},
      {"not json", ":2: not a JSON object"},
  };
  for (const auto& k : cases) {
    testing::WriteText(index,
                       std::string("{\"t\": 0.05, \"frame\": \"f.png\"}\n") + k.line2 + "\n");
    ReplayRobotIo io(dir.path(), nullptr, 0.65);
    EXPECT_FALSE(io.Start(&error)) << k.line2;
    EXPECT_NE(error.find(index + k.message), std::string::npos) << error;
  }
  // A missing frame is a per-tick error naming the file, not a crash.
  testing::WriteText(index, "{\"t\": 0, \"frame\": \"frames/missing.png\"}\n");
  ReplayRobotIo io(dir.path(), nullptr, 0.65);
  ASSERT_TRUE(io.Start(&error)) << error;
  forager_observation obs;
  EXPECT_EQ(io.Read(&obs), IoStatus::kError);
  EXPECT_NE(std::string(io.last_error()).find(dir.path() + "/frames/missing.png"),
            std::string::npos)
      << io.last_error();
}

TEST(RecorderTest, RecordThenReplayRoundTrip) {
  TempDir dir("record");
  const std::string rec = dir.path() + "/rec";
  Recorder recorder;
  std::string error;
  ASSERT_TRUE(recorder.Open(rec, 10, "bupimo_2", &error)) << error;
  std::vector<SensorSnapshot> shots(3);
  for (int i = 0; i < 3; ++i) {
    SensorSnapshot& s = shots[i];
    s.time_s = 0.1 * i + 0.001;
    s.image = cv::Mat(48, 64, CV_8UC3, cv::Scalar(10 * i, 20, 30));
    cv::circle(s.image, cv::Point(10 + i, 20), 5, cv::Scalar(0, 255, 0), cv::FILLED);
    s.has_proximity = i != 1;
    s.zumo_proximity = {static_cast<uint8_t>(i), 1, 2, 3};
    if (i == 2) s.pixy.push_back({2, 160, 100, 12, 14});
    ASSERT_TRUE(recorder.Append(s, &error)) << error;
  }
  EXPECT_EQ(recorder.ticks(), 3u);
  const nlohmann::json meta = nlohmann::json::parse(testing::ReadText(rec + "/recording.json"));
  EXPECT_EQ(meta["format"], "forager-bupimo-recording");
  EXPECT_EQ(meta["version"], 1);
  EXPECT_EQ(meta["robot"], "bupimo_2");

  ReplayRobotIo io(rec, nullptr, 0.65);
  ASSERT_TRUE(io.Start(&error)) << error;
  for (int i = 0; i < 3; ++i) {
    forager_observation obs;
    ASSERT_EQ(io.Read(&obs), IoStatus::kOk) << io.last_error();
    const SensorSnapshot& got = io.snapshot();
    EXPECT_DOUBLE_EQ(got.time_s, shots[i].time_s);
    EXPECT_EQ(cv::norm(got.image, shots[i].image, cv::NORM_INF), 0) << "PNG is lossless";
    EXPECT_EQ(got.has_proximity, shots[i].has_proximity);
    if (got.has_proximity) {
      EXPECT_EQ(got.zumo_proximity, shots[i].zumo_proximity);
    }
    ASSERT_EQ(got.pixy.size(), shots[i].pixy.size());
    if (i == 2) {
      EXPECT_EQ(got.pixy[0].signature, 2);
      EXPECT_EQ(got.pixy[0].height, 14);
    }
  }
}

TEST(BupimoReplayTest, ForagerBupimoReplaysOffline) {
  TempDir dir("run");
  const std::string rec = dir.path() + "/rec";
  const std::string out = dir.path() + "/out";
  testing::MakeRecording(rec, 12);
  // The bundled example config, with the run-specific parts overridden on the command line.
  const pid_t pid = testing::Spawn(
      {kExe, "--config", FORAGER_SOURCE_DIR "/bridge/config/bupimo.json", "--replay", rec, "--fast",
       "--out", out, "--controller", kController, "--calibration", WriteCalibration(dir.path()),
       "--robot", "bupimo_1", "--record", dir.path() + "/again"},
      dir.path() + "/stderr.txt");
  ASSERT_GT(pid, 0);
  ASSERT_EQ(testing::WaitExit(pid, 60), 0) << testing::ReadText(dir.path() + "/stderr.txt");

  const auto events = ReadLines(out + "/events.csv");
  ASSERT_GE(events.size(), 3u);
  EXPECT_EQ(events[0], "time_s,robot,event,detail");
  EXPECT_EQ(events[1].rfind("0.000,bupimo_1,experiment_start,", 0), 0u) << events[1];
  EXPECT_NE(events.back().find(",bupimo_1,experiment_end,"), std::string::npos) << events.back();
  EXPECT_EQ(events.back().rfind("1.100,", 0), 0u) << events.back();  // the last tick's time

  const auto commands = ReadLines(out + "/commands.csv");
  ASSERT_EQ(commands.size(), 13u);  // header + one row per recorded tick
  EXPECT_EQ(commands[0], "time_s,left_mps,right_mps,left_zumo,right_zumo,gripper");
  EXPECT_EQ(commands[1].rfind("0.000,", 0), 0u);

  const nlohmann::json run = nlohmann::json::parse(testing::ReadText(out + "/run.json"));
  EXPECT_EQ(run["io"], "replay");
  EXPECT_EQ(run["params"]["profile"], "bupimo");
  EXPECT_EQ(run["params"]["vision"]["geometry"]["outer_radius"], 370.0);
  EXPECT_EQ(run["params"]["behaviour"]["priorities"], nlohmann::json({"pink"}));
  // --record during a replay writes the same format again.
  EXPECT_EQ(ReadLines(dir.path() + "/again/readings.jsonl").size(), 12u);
}

TEST(BupimoReplayTest, BadConfigExitsWithAClearError) {
  TempDir dir("badcfg");
  const std::string cfg = dir.path() + "/bupimo.json";
  testing::WriteText(cfg, R"({"zumo": {"device": "/dev/ttyACM0", "baud": 1200}})");
  const pid_t pid = testing::Spawn({kExe, "--config", cfg, "--controller", kController},
                                   dir.path() + "/stderr.txt");
  EXPECT_EQ(testing::WaitExit(pid, 30), 2);
  const std::string err = testing::ReadText(dir.path() + "/stderr.txt");
  EXPECT_NE(err.find(cfg + ": zumo.baud: 1200 refused"), std::string::npos) << err;

  // A missing controller library is named too.
  const pid_t pid2 =
      testing::Spawn({kExe, "--replay", dir.path(), "--controller", dir.path() + "/nope.so"},
                     dir.path() + "/stderr2.txt");
  EXPECT_EQ(testing::WaitExit(pid2, 30), 2);
  EXPECT_NE(testing::ReadText(dir.path() + "/stderr2.txt").find(dir.path() + "/nope.so"),
            std::string::npos);
}

TEST(BupimoReplayTest, SigtermStopsTheWheelsFirst) {
  TempDir dir("sigterm");
  const std::string rec = dir.path() + "/rec";
  const std::string out = dir.path() + "/out";
  testing::MakeRecording(rec, 60);  // 6 s at 10 Hz: still running when the signal comes
  PtyPair pty;
  const std::string link = dir.path() + "/ttyZUMO";
  testing::PointSymlink(link, pty.slave_path());
  FakeZumo zumo(pty.master());
  const pid_t pid = testing::Spawn({kExe, "--replay", rec, "--drive-zumo", "--zumo", link, "--out",
                                    out, "--controller", kController},
                                   dir.path() + "/stderr.txt");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(WaitFor([&] { return zumo.num_commands() >= 8; }, 20))
      << testing::ReadText(dir.path() + "/stderr.txt");
  const size_t before = zumo.received().size();
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  EXPECT_EQ(testing::WaitExit(pid, 10), 0) << testing::ReadText(dir.path() + "/stderr.txt");
  // Let the fake read the last bytes.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  zumo.Stop();

  const std::vector<uint8_t> bytes = zumo.received();
  const auto frames = testing::DecodeWheelFrames(bytes);
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.back().left, 0);
  EXPECT_EQ(frames.back().right, 0);
  // The last bytes on the line are exactly a zero-speed wheel frame.
  const std::vector<uint8_t> tail(bytes.end() - 11, bytes.end());
  EXPECT_EQ(tail[0], zumo::kStartByte);
  EXPECT_EQ(tail[2], zumo::kWheelSpeeds);
  EXPECT_EQ(std::vector<uint8_t>(tail.begin() + 5, tail.begin() + 9),
            (std::vector<uint8_t>{0, 0, 0, 0}));
  // The signal handler's own stop frame came after the signal, before the rest...
  const auto after = testing::DecodeWheelFrames(
      std::vector<uint8_t>(bytes.begin() + static_cast<long>(before), bytes.end()));
  const auto stops = std::count_if(after.begin(), after.end(),
                                   [](const auto& m) { return m.left == 0 && m.right == 0; });
  EXPECT_GE(stops, 2) << "the handler's stop frame and the loop's";
  // ...and, numbered by the same counter as every other frame, the firmware took it: not one
  // frame of the run was refused as stale.
  EXPECT_EQ(zumo.stale_frames(), 0u);
  EXPECT_EQ(zumo.left(), 0);
  EXPECT_EQ(zumo.right(), 0);
  const auto events = ReadLines(out + "/events.csv");
  ASSERT_FALSE(events.empty());
  EXPECT_NE(events.back().find(",experiment_end,"), std::string::npos) << events.back();
}

std::string Hostile(const std::string& name) {
  return FORAGER_BINARY_DIR "/tests/hostile/libhostile_" + name + ".so";
}

// Issue 17, item 9: a controller step that fails stops the wheels and ends the run with the
// controller's error; what the library wrote into the command (0.6 m/s here) never reaches the
// Zumo. Both a library with a message and one whose last_error() is NULL.
TEST(BupimoReplayTest, AFailingControllerStepStopsTheWheelsAndEndsTheRun) {
  for (const char* name : {"step_fails", "null_last_error"}) {
    SCOPED_TRACE(name);
    TempDir dir("stepfail");
    const std::string rec = dir.path() + "/rec";
    const std::string out = dir.path() + "/out";
    testing::MakeRecording(rec, 10);
    PtyPair pty;
    FakeZumo zumo(pty.master());
    const pid_t pid =
        testing::Spawn({kExe, "--replay", rec, "--drive-zumo", "--zumo", pty.slave_path(), "--out",
                        out, "--controller", Hostile(name)},
                       dir.path() + "/stderr.txt");
    ASSERT_GT(pid, 0);
    EXPECT_EQ(testing::WaitExit(pid, 30), 1);
    const std::string err = testing::ReadText(dir.path() + "/stderr.txt");
    const std::string why = std::string(name) == "step_fails"
                                ? "hostile: the camera is upside down"
                                : "controller library " + Hostile(name) +
                                      ": step failed and forager_controller_last_error() "
                                      "returned NULL";
    EXPECT_NE(err.find("controller " + Hostile(name) + ": step failed at 0.200 s: " + why),
              std::string::npos)
        << err;
    ASSERT_TRUE(WaitFor([&] { return zumo.num_commands() >= 4; }, 5));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    zumo.Stop();
    const auto cmds = zumo.commands();
    const int16_t cruise = MpsToZumoSpeed(0.05, kDefaultMaxSpeedMps);
    for (const auto& c : cmds) {
      EXPECT_LE(c.left, cruise) << "the failed step's command reached the Zumo";
      EXPECT_LE(c.right, cruise);
    }
    EXPECT_EQ(cmds.back().left, 0);
    EXPECT_EQ(cmds.back().right, 0);
    EXPECT_EQ(zumo.left(), 0);
    // Two good ticks, then the failed one logged as a stop; the run ends there.
    const auto commands = ReadLines(out + "/commands.csv");
    ASSERT_EQ(commands.size(), 4u);
    EXPECT_EQ(commands[3], "0.200,0.0000,0.0000,0,0,keep");
    const auto events = ReadLines(out + "/events.csv");
    ASSERT_FALSE(events.empty());
    EXPECT_NE(events.back().find(",experiment_end,"), std::string::npos) << events.back();
  }
}

// Issue 17, item 11: a detail with commas, quotes and a line break is quoted in events.csv and
// the metrics parser reads it back.
TEST(BupimoReplayTest, DetailsAreQuotedAndReadBack) {
  TempDir dir("detail");
  const std::string rec = dir.path() + "/rec";
  const std::string out = dir.path() + "/out";
  testing::MakeRecording(rec, 5);
  const pid_t pid = testing::Spawn(
      {kExe, "--replay", rec, "--fast", "--out", out, "--controller", Hostile("detail")},
      dir.path() + "/stderr.txt");
  ASSERT_EQ(testing::WaitExit(pid, 30), 0) << testing::ReadText(dir.path() + "/stderr.txt");
  std::vector<EventRow> rows;
  std::string error;
  ASSERT_TRUE(ParseEventsCsv(testing::ReadText(out + "/events.csv"), "events.csv", &rows, &error))
      << error;
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[1].event, Event::kFollowBeacon);
  EXPECT_EQ(rows[1].detail, "green, \"the\" one\nnext,line");
  EXPECT_EQ(rows[2].detail, std::string(FORAGER_EVENT_DETAIL_SIZE - 1, 'z'));
  EXPECT_EQ(rows[3].detail, "caf\xc3\xa9 ??.");
  RunMetrics m;
  EXPECT_TRUE(ComputeMetrics(rows, "events.csv", &m, &error)) << error;
}

// Issue 17, item 13: a frame whose PNG header declares 20000 x 20000 pixels (1.2 GB as BGR, a
// Pi 3 has 1 GB) is refused before anything is decoded.
TEST(BupimoReplayTest, AnOversizedFrameIsRefusedBeforeDecoding) {
  TempDir dir("bigframe");
  const std::string rec = dir.path() + "/rec";
  testing::MakeRecording(rec, 3);
  const std::string frame = rec + "/frames/000001.png";
  testing::WriteText(
      frame,
      std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x4e\x20\0\0\x4e\x20\x08\x02\0\0\0\0\0\0\0",
                  33));
  const pid_t pid = testing::Spawn(
      {kExe, "--replay", rec, "--fast", "--out", dir.path() + "/out", "--controller", kController},
      dir.path() + "/stderr.txt");
  EXPECT_EQ(testing::WaitExit(pid, 30), 2);
  const std::string err = testing::ReadText(dir.path() + "/stderr.txt");
  EXPECT_NE(err.find("replay " + frame + ": 20000 x 20000 pixels, more than the 4096 x 4096"),
            std::string::npos)
      << err;
}

// Issue 17, item 10: --robot follows the config's rule, and every command-line error is bad
// input (exit 2) with one message, not CLI11's 105 to 109.
TEST(BupimoReplayTest, CommandLineErrorsExit2WithAMessage) {
  TempDir dir("cli");
  const std::string rec = dir.path() + "/rec";
  testing::MakeRecording(rec, 2);
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::string rule = "must be a non-empty name without commas, quotes or newlines";
  const Case cases[] = {
      {{"--robot", "bupimo,1"}, "--robot: " + rule + ", got \"bupimo,1\""},
      {{"--robot", "say\"hi"}, "--robot: " + rule},
      {{"--robot", "two\nlines"}, "--robot: " + rule},
      {{"--robot", ""}, "--robot: " + rule},
      {{"--no-such-option"}, "--no-such-option"},
      {{"--seed", "-3"}, "--seed"},
      {{"--seed", "many"}, "--seed"},
      {{"--config", dir.path() + "/none.json"}, dir.path() + "/none.json"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv = {
        kExe, "--replay", rec, "--fast", "--out", dir.path() + "/out", "--controller", kController};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const pid_t pid = testing::Spawn(argv, dir.path() + "/stderr.txt");
    EXPECT_EQ(testing::WaitExit(pid, 30), 2) << c.args[0];
    const std::string err = testing::ReadText(dir.path() + "/stderr.txt");
    EXPECT_EQ(err.rfind("forager-bupimo: ", 0), 0u) << err;
    EXPECT_NE(err.find(c.message), std::string::npos) << err;
  }
  // --help is not an error.
  const pid_t pid = testing::Spawn({kExe, "--help"}, dir.path() + "/stderr.txt");
  EXPECT_EQ(testing::WaitExit(pid, 30), 0);
}

TEST(BupimoLoopTest, LostPortPausesTheLoopAndItResumesWhenThePortReturns) {
  std::string error;
  auto library = ControllerLibrary::Open(kController, &error);
  ASSERT_NE(library, nullptr) << error;
  auto controller = library->Create(R"({"profile": "bupimo"})", 7, &error);
  ASSERT_NE(controller, nullptr) << error;

  TempDir dir("pause");
  testing::MakeRecording(dir.path() + "/rec", 400);
  const std::string link = dir.path() + "/ttyZUMO";
  auto pty1 = std::make_unique<PtyPair>();
  testing::PointSymlink(link, pty1->slave_path());
  auto zumo1 = std::make_unique<FakeZumo>(pty1->master());

  ZumoLinkOptions zopt;
  zopt.device = link;
  zopt.reconnect_ms = 20;
  ReplayRobotIo io(dir.path() + "/rec", &zopt, 0.65);
  ASSERT_TRUE(io.Start(&error)) << error;
  RunLog log;
  ASSERT_TRUE(log.Open(dir.path() + "/out", &error)) << error;
  LoopOptions options;
  options.rate_hz = 40;
  BupimoLoop loop(&io, library.get(), controller.get(), options, &log, nullptr);
  std::atomic<bool> stop{false};
  std::thread runner([&] { loop.Run(stop); });

  ASSERT_TRUE(WaitFor([&] { return zumo1->num_commands() >= 5; }, 10));
  // Unplug: the peer and its name disappear (ZumoLinkTest.LostPortThenReconnectAtTheSamePath
  // says why the name goes too).
  zumo1.reset();
  pty1.reset();
  ASSERT_EQ(unlink(link.c_str()), 0);
  ASSERT_TRUE(WaitFor([&] { return loop.paused(); }, 5));
  EXPECT_EQ(loop.pauses(), 1u);
  const uint64_t ticks = loop.ticks();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(loop.ticks(), ticks) << "the controller must not run while the port is gone";
  EXPECT_TRUE(loop.paused());

  // Plug back in at the same path.
  PtyPair pty2;
  FakeZumo zumo2(pty2.master());
  testing::PointSymlink(link, pty2.slave_path());
  ASSERT_TRUE(WaitFor([&] { return loop.resumes() == 1 && zumo2.num_commands() >= 5; }, 5));
  EXPECT_FALSE(loop.paused());
  EXPECT_GT(loop.ticks(), ticks);
  EXPECT_EQ(zumo2.commands().front().left, 0);  // a reconnect starts with "stop"
  EXPECT_EQ(zumo2.commands().front().right, 0);

  stop.store(true);
  runner.join();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto cmds = zumo2.commands();
  ASSERT_FALSE(cmds.empty());
  EXPECT_EQ(cmds.back().left, 0);
  EXPECT_EQ(cmds.back().right, 0);
  ASSERT_NE(io.zumo(), nullptr);
  EXPECT_EQ(io.zumo()->stats().losses, 1u);
  EXPECT_EQ(io.zumo()->stats().reconnects, 1u);
}

}  // namespace
}  // namespace forager::bridge
