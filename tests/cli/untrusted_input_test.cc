// What reaches forager from outside is untrusted (issue 17, items 11 and 13): controller
// libraries that break the ABI's promises (small C libraries built in the test tree,
// tests/controller/hostile/, loaded by `forager run` through the real loader) and an image
// whose header declares more pixels than forager decodes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../common/process.h"

namespace forager {
namespace {

using testing::ForagerExe;
using testing::MakeTempDir;
using testing::ReadFile;
using testing::RunProcess;
using testing::WriteFile;

const std::string kScene = FORAGER_SOURCE_DIR "/models/testing/single_forager.xml";

std::string Hostile(const std::string& name) {
  return FORAGER_BINARY_DIR "/tests/hostile/libhostile_" + name + ".so";
}

testing::ProcessResult RunWith(const std::string& library, const std::string& out) {
  return RunProcess({ForagerExe(), "run", kScene, "--controller", library, "--pucks", "1",
                     "--max-time", "2", "--out", out},
                    300);
}

// Was: SIGSEGV, run.json left "running".
TEST(UntrustedControllerTest, NullLastErrorFailsTheRunNamingTheLibrary) {
  const std::string out = MakeTempDir("hostile_last_error");
  const auto r = RunWith(Hostile("null_last_error"), out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string why = "controller library " + Hostile("null_last_error") +
                          ": step failed and forager_controller_last_error() returned NULL";
  EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
  const nlohmann::json run = nlohmann::json::parse(ReadFile(out + "/run.json"));
  EXPECT_EQ(run["status"], "failed");
  EXPECT_NE(run["error"].get<std::string>().find(why), std::string::npos) << run.dump(2);
}

// Was: exit 1 with no word of the library.
TEST(UntrustedControllerTest, NullNameIsBadInputNamingTheLibrary) {
  const auto r = RunWith(Hostile("null_name"), MakeTempDir("hostile_name"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("controller library " + Hostile("null_name") +
                       ": forager_controller_name() returned NULL"),
            std::string::npos)
      << r.err;
}

// A library built for another ABI version: bad input, both versions named (controller_abi.h).
TEST(UntrustedControllerTest, AnotherAbiVersionIsBadInputNamingBothVersions) {
  const auto r = RunWith(Hostile("next_abi"), MakeTempDir("hostile_abi"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("controller library " + Hostile("next_abi") +
                       ": built for controller ABI version 3, this host speaks version 2"),
            std::string::npos)
      << r.err;
}

// Was: the create() error read past its buffer.
TEST(UntrustedControllerTest, UnterminatedCreateErrorIsBounded) {
  const auto r = RunWith(Hostile("unterminated_error"), MakeTempDir("hostile_create"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(std::string(1024, 'x')), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(std::string(1025, 'x')), std::string::npos) << "read past the buffer";
}

// Was: the detail went into events.csv bare, breaking its rows.
TEST(UntrustedControllerTest, DetailsAreQuotedAndMetricsReadThemBack) {
  const std::string out = MakeTempDir("hostile_detail");
  const auto r = RunWith(Hostile("detail"), out);
  EXPECT_EQ(r.exit_code, 3) << r.err;  // --max-time ends it incomplete
  const std::string events = ReadFile(out + "/events.csv");
  EXPECT_NE(events.find(",follow_beacon,\"green, \"\"the\"\" one\nnext,line\"\n"),
            std::string::npos)
      << events;
  EXPECT_NE(events.find(",wander_without_puck," + std::string(31, 'z') + "\n"), std::string::npos)
      << events;
  EXPECT_NE(events.find(",approach_source,caf\xc3\xa9 ??.\n"), std::string::npos) << events;
  const auto m = RunProcess({ForagerExe(), "metrics", out + "/events.csv"});
  EXPECT_EQ(m.exit_code, 0) << m.err;
}

TEST(UntrustedImageTest, DetectBoundsTheImageBeforeDecoding) {
  const std::string dir = MakeTempDir("big_png");
  // A PNG header declaring 20000 x 20000 pixels (1.2 GB as BGR); no data needs to follow.
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x4e\x20\0\0\x4e\x20\x08\x02\0\0\0\0\0\0\0",
                  33);
  WriteFile(dir + "/big.png", png);
  const auto r = RunProcess({ForagerExe(), "detect", dir + "/big.png"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/big.png: 20000 x 20000 pixels, more than the 4096 x 4096"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace forager
