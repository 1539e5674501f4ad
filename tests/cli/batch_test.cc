// `forager batch`: the run plan (shards, seeds) as pure functions, then real tiny batches on
// models/testing/single_forager.xml (one SimBot, one puck: a run is a few seconds of wall time):
// resume, redo of incomplete runs, --max-time, --timeout, shards merged by `forager report`,
// SIGKILL and SIGTERM of the batch, bad input.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "../common/process.h"
#include "batch_plan.h"

namespace forager {
namespace {

namespace fs = std::filesystem;
using cli::DeriveSeed;
using cli::ParseShard;
using cli::PlannedRun;
using cli::PlanRuns;
using cli::Range;
using cli::ShardRange;
using nlohmann::json;
using testing::ForagerExe;
using testing::MakeTempDir;
using testing::ProcessResult;
using testing::ReadFile;
using testing::RunProcess;

const std::string kScene = "models/testing/single_forager.xml";

// ---- Pure functions --------------------------------------------------------------------------

TEST(ShardRangeTest, SlicesAreDisjointCoverEverythingAndDifferByAtMostOne) {
  for (int total = 0; total <= 61; ++total) {
    for (int shards = 1; shards <= 13; ++shards) {
      int expected_begin = 0;
      int min_size = total + 1, max_size = -1;
      for (int k = 0; k < shards; ++k) {
        Range r = ShardRange(total, k, shards);
        ASSERT_EQ(r.begin, expected_begin) << total << " " << k << "/" << shards;
        ASSERT_LE(r.begin, r.end);
        expected_begin = r.end;
        min_size = std::min(min_size, r.size());
        max_size = std::max(max_size, r.size());
      }
      EXPECT_EQ(expected_begin, total) << "union is the whole list: " << total << "/" << shards;
      EXPECT_LE(max_size - min_size, 1) << total << " over " << shards;
    }
  }
  // The thesis' sweep: 2 scenes x 15 runs over 4 hosts.
  EXPECT_EQ(ShardRange(30, 0, 4).size(), 7);
  EXPECT_EQ(ShardRange(30, 3, 4).end, 30);
}

TEST(ParseShardTest, AcceptsKOverNAndRefusesTheRest) {
  int k = -1, n = -1;
  std::string error;
  ASSERT_TRUE(ParseShard("0/2", &k, &n, &error)) << error;
  EXPECT_EQ(k, 0);
  EXPECT_EQ(n, 2);
  ASSERT_TRUE(ParseShard("14/15", &k, &n, &error));
  EXPECT_EQ(k, 14);
  for (const char* bad : {"3/2", "2/2", "1/0", "-1/2", "1", "a/b", "1/2/3", "", "/2", "1/"}) {
    error.clear();
    EXPECT_FALSE(ParseShard(bad, &k, &n, &error)) << bad;
    EXPECT_NE(error.find("--shard"), std::string::npos) << error;
  }
  ParseShard("3/2", &k, &n, &error);
  EXPECT_NE(error.find("0..1"), std::string::npos) << error;
}

TEST(SeedTest, DeterministicDistinctAndJsonExact) {
  EXPECT_EQ(DeriveSeed(7, "thesis_si", 3), DeriveSeed(7, "thesis_si", 3));
  // Pinned: a change to the derivation changes every batch's seeds; it must be deliberate
  // (update batch_plan.h's comment and the README too).
  EXPECT_EQ(cli::SplitMix64(0), 0xE220A8397B1DCDAFull);  // SplitMix64's published first output
  std::set<uint64_t> seen;
  for (uint64_t base : {0ull, 1ull, 2ull, 42ull, 0xFFFFFFFFFFFFFFFFull}) {
    for (const char* stem : {"thesis_si", "thesis_hsi", "single_forager", "bupimo_si"}) {
      for (int k = 0; k < 500; ++k) {
        uint64_t s = DeriveSeed(base, stem, k);
        EXPECT_LT(s, 1ull << 53);
        EXPECT_TRUE(seen.insert(s).second) << base << " " << stem << " " << k;
      }
    }
  }
}

TEST(PlanRunsTest, RunMajorOrderSeedsIndependentOfSceneOrder) {
  std::vector<PlannedRun> ab, ba;
  std::string error;
  ASSERT_TRUE(PlanRuns({"models/thesis_si.xml", "models/thesis_hsi.xml"}, 3, 5, &ab, &error));
  ASSERT_TRUE(PlanRuns({"models/thesis_hsi.xml", "models/thesis_si.xml"}, 2, 5, &ba, &error));
  ASSERT_EQ(ab.size(), 6u);
  EXPECT_EQ(ab[0].dir, "thesis_si/run_0");
  EXPECT_EQ(ab[1].dir, "thesis_hsi/run_0");
  EXPECT_EQ(ab[2].dir, "thesis_si/run_1");
  std::map<std::string, uint64_t> seeds;
  for (const auto& r : ab) seeds[r.dir] = r.seed;
  for (const auto& r : ba) EXPECT_EQ(seeds[r.dir], r.seed) << r.dir;
  EXPECT_EQ(ab[0].seed, DeriveSeed(5, "thesis_si", 0));

  EXPECT_FALSE(PlanRuns({"a/x.xml", "b/x.xml"}, 1, 1, &ab, &error));
  EXPECT_NE(error.find("a/x.xml"), std::string::npos) << error;
  EXPECT_NE(error.find("b/x.xml"), std::string::npos) << error;
}

// ---- Real batches ----------------------------------------------------------------------------

ProcessResult Forager(const std::vector<std::string>& args, double timeout_s = 280) {
  std::vector<std::string> argv = {ForagerExe()};
  argv.insert(argv.end(), args.begin(), args.end());
  return RunProcess(argv, timeout_s);
}

std::vector<std::string> BatchArgs(const std::string& out, int runs, int jobs = 2) {
  return {
      "batch",  "--scene", kScene,  "--runs", std::to_string(runs), "--jobs", std::to_string(jobs),
      "--seed", "11",      "--out", out};
}

json ReadJsonFile(const std::string& path) {
  std::string text = ReadFile(path);
  json j = json::parse(text, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << path << ": " << text;
  return j;
}

std::map<std::string, std::string> Statuses(const std::string& batch_json) {
  std::map<std::string, std::string> s;
  json j = ReadJsonFile(batch_json);
  if (!j.is_object()) return s;
  for (const auto& r : j["runs"]) s[r["dir"].get<std::string>()] = r["status"];
  return s;
}

std::string Describe(const ProcessResult& r) {
  return "exit " + std::to_string(r.exit_code) + "\nstdout:\n" + r.out + "\nstderr:\n" + r.err;
}

// Content of a complete run's run.json: a rerun rewrites it with another wall time.
std::string RunJson(const std::string& batch, int k) {
  return ReadFile(batch + "/single_forager/run_" + std::to_string(k) + "/run.json");
}

// Each run renders in its own thread only: llvmpipe rasterises in the calling thread
// (LP_NUM_THREADS=0, not a rasteriser thread beside it), one OpenCV thread; a value the batch's
// environment sets is passed on. The run's run.json records what it saw.
TEST(BatchTest, EachRunGetsOneThreadUnlessTheEnvironmentSaysOtherwise) {
  const auto expect_env = [](const std::string& dir, const char* var, const std::string& want) {
    json rj = ReadJsonFile(dir + "/single_forager/run_0/run.json");
    ASSERT_TRUE(rj["provenance"]["environment"].contains(var)) << rj["provenance"].dump(1);
    EXPECT_EQ(rj["provenance"]["environment"][var], want) << var;
  };
  const char* outer_lp = std::getenv("LP_NUM_THREADS");
  const char* outer_cv = std::getenv("OPENCV_FOR_THREADS_NUM");
  std::string dir = MakeTempDir("batch_threads") + "/b";
  ProcessResult r = Forager(BatchArgs(dir, 1, 1));
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  expect_env(dir, "LP_NUM_THREADS", outer_lp != nullptr ? outer_lp : "0");
  expect_env(dir, "OPENCV_FOR_THREADS_NUM", outer_cv != nullptr ? outer_cv : "1");

  dir = MakeTempDir("batch_threads_set") + "/b";
  std::vector<std::string> argv = {ForagerExe()};
  for (const auto& a : BatchArgs(dir, 1, 1)) argv.push_back(a);
  r = RunProcess(argv, 280, {"LP_NUM_THREADS=2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  expect_env(dir, "LP_NUM_THREADS", "2");
}

TEST(BatchTest, TinyBatchCompletesThenResumesSkippingCompleteRuns) {
  std::string dir = MakeTempDir("batch_tiny") + "/b";
  ProcessResult r = Forager(BatchArgs(dir, 3));
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  auto st = Statuses(dir + "/batch.json");
  ASSERT_EQ(st.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    std::string run = "single_forager/run_" + std::to_string(k);
    EXPECT_EQ(st[run], "complete") << run;
    json rj = ReadJsonFile(dir + "/" + run + "/run.json");
    EXPECT_EQ(rj["status"], "complete");
    EXPECT_EQ(rj["seed"].get<uint64_t>(), DeriveSeed(11, "single_forager", k));
    EXPECT_TRUE(fs::exists(dir + "/" + run + "/metrics.json"));
    EXPECT_TRUE(fs::exists(dir + "/" + run + "/stdout.txt"));
    EXPECT_TRUE(fs::exists(dir + "/" + run + "/stderr.txt"));
    // The child's own summary went to its stdout.txt, not to the batch's.
    EXPECT_NE(ReadFile(dir + "/" + run + "/stdout.txt").find("complete"), std::string::npos);
  }
  EXPECT_NE(r.out.find("3 runs in "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("runs/hour"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sim-min per wall-min"), std::string::npos) << r.out;
  // Not a terminal: one line per run.
  EXPECT_NE(r.err.find("[3/3] single_forager/run_"), std::string::npos) << r.err;

  std::string before[3] = {RunJson(dir, 0), RunJson(dir, 1), RunJson(dir, 2)};
  auto t0 = std::chrono::steady_clock::now();
  r = Forager(BatchArgs(dir, 3));
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("0 runs in "), std::string::npos) << r.out;
  EXPECT_LT(wall, 10.0) << "a resume with nothing to do starts no run";
  for (int k = 0; k < 3; ++k) EXPECT_EQ(RunJson(dir, k), before[k]) << k;
  json bj = ReadJsonFile(dir + "/batch.json");
  EXPECT_EQ(bj["counts"]["complete"], 3);
  EXPECT_EQ(bj["runs"][0]["skipped"], true);

  // Lose one run's run.json, mark another incomplete: only those two are redone.
  fs::remove(dir + "/single_forager/run_1/run.json");
  json two = ReadJsonFile(dir + "/single_forager/run_2/run.json");
  two["status"] = "incomplete";
  testing::WriteFile(dir + "/single_forager/run_2/run.json", two.dump(2));
  testing::WriteFile(dir + "/single_forager/run_2/stale.txt", "left over");
  r = Forager(BatchArgs(dir, 3));
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("2 runs in "), std::string::npos) << r.out;
  EXPECT_EQ(RunJson(dir, 0), before[0]);
  EXPECT_EQ(ReadJsonFile(dir + "/single_forager/run_1/run.json")["status"], "complete");
  EXPECT_EQ(ReadJsonFile(dir + "/single_forager/run_2/run.json")["status"], "complete");
  EXPECT_FALSE(fs::exists(dir + "/single_forager/run_2/stale.txt")) << "a redone run starts clean";
  // Same seed, same log.
  EXPECT_EQ(ReadFile(dir + "/single_forager/run_2/events.csv").size() > 0, true);

  // More runs later: the first three stay, only the new ones run.
  r = Forager(BatchArgs(dir, 4));
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("1 runs in "), std::string::npos) << r.out;
  EXPECT_EQ(RunJson(dir, 0), before[0]);

  // Another --seed on the same directory is refused, not silently mixed.
  auto args = BatchArgs(dir, 4);
  args[8] = "12";
  r = Forager(args);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("seed"), std::string::npos) << r.err;
}

// --nest-clear-after reaches every run (run.json settings, batch.json), and complete runs made
// with another value (or none) are refused rather than mixed into the batch.
TEST(BatchTest, NestClearAfterReachesEveryRunAndAnotherValueIsRefused) {
  std::string dir = MakeTempDir("batch_clear") + "/b";
  auto args = BatchArgs(dir, 2);
  args.insert(args.end(), {"--nest-clear-after", "4"});
  ProcessResult r = Forager(args);
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  for (int k = 0; k < 2; ++k) {
    json rj = ReadJsonFile(dir + "/single_forager/run_" + std::to_string(k) + "/run.json");
    EXPECT_EQ(rj["settings"]["nest_clear_after_s"].get<double>(), 4.0) << k;
  }
  EXPECT_EQ(ReadJsonFile(dir + "/batch.json")["settings"]["nest_clear_after_s"].get<double>(), 4.0);
  args.back() = "6";
  r = Forager(args);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("--nest-clear-after"), std::string::npos) << r.err;
}

// --params reaches every run (run.json settings.params, its sha256 in the provenance); a resume
// after the file's content changed is refused naming the file, not mixed into the batch.
TEST(BatchTest, ParamsReachEveryRunAndAnEditedFileIsRefusedOnResume) {
  std::string tmp = MakeTempDir("batch_params");
  std::string dir = tmp + "/b", params = tmp + "/mine.json";
  testing::WriteFile(params, ReadFile("models/params/simbot.json"));
  auto args = BatchArgs(dir, 2);
  args.insert(args.end(), {"--params", params});
  ProcessResult r = Forager(args);
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  for (int k = 0; k < 2; ++k) {
    json rj = ReadJsonFile(dir + "/single_forager/run_" + std::to_string(k) + "/run.json");
    EXPECT_EQ(rj["settings"]["params"], params) << k;
    bool listed = false;
    for (const auto& f : rj["provenance"]["files"]) listed |= f["path"] == params;
    EXPECT_TRUE(listed) << rj["provenance"].dump();
  }
  EXPECT_EQ(ReadJsonFile(dir + "/batch.json")["settings"]["params"], params);
  testing::WriteFile(params, ReadFile("models/params/simbot.json") + "\n");
  r = Forager(args);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find(params + " has changed"), std::string::npos) << r.err;
}

// --set reaches every run and batch.json; a resume with another --set is refused by name.
TEST(BatchTest, SceneSetReachesEveryRunAndAnotherOneIsRefusedOnResume) {
  std::string dir = MakeTempDir("batch_set") + "/b";
  auto args = BatchArgs(dir, 2);
  args.insert(args.end(),
              {"--set", "forager_control_hz=20", "--set", "forager_refill_ring=0.1 0.4"});
  ProcessResult r = Forager(args);
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const json want = {{"forager_control_hz", "20"}, {"forager_refill_ring", "0.1 0.4"}};
  for (int k = 0; k < 2; ++k) {
    json rj = ReadJsonFile(dir + "/single_forager/run_" + std::to_string(k) + "/run.json");
    EXPECT_EQ(rj["settings"]["scene_set"], want) << k;
    EXPECT_EQ(rj["settings"]["control_hz"], 20.0) << k;
  }
  EXPECT_EQ(ReadJsonFile(dir + "/batch.json")["settings"]["scene_set"], want);
  args = BatchArgs(dir, 2);
  args.insert(args.end(), {"--set", "forager_control_hz=10"});
  r = Forager(args);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("this batch was made with --set"), std::string::npos) << r.err;
  // An index from before --set (no scene_set) had none: a resume with one is refused too.
  json index = ReadJsonFile(dir + "/batch.json");
  index["settings"].erase("scene_set");
  testing::WriteFile(dir + "/batch.json", index.dump(2));
  r = Forager(args);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("this batch was made with --set {}"), std::string::npos) << r.err;
  // Without any index, each complete run's own scene_set must match.
  fs::remove(dir + "/batch.json");
  r = Forager(args);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("complete run with --set {\"forager_control_hz\":\"20\""),
            std::string::npos)
      << r.err;
  // A malformed --set is refused before any run.
  r = Forager({"batch", "--scene", kScene, "--runs", "1", "--out", dir + "2", "--set", "hz"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("--set hz: expected KEY=VALUE"), std::string::npos) << r.err;
}

TEST(BatchTest, MaxTimeRunIsIncompleteAndReportListsItWithoutAveraging) {
  std::string dir = MakeTempDir("batch_maxtime") + "/b";
  auto args = BatchArgs(dir, 1, 1);
  args.insert(args.end(), {"--max-time", "1"});
  ProcessResult r = Forager(args);
  ASSERT_EQ(r.exit_code, 3) << Describe(r);
  EXPECT_EQ(Statuses(dir + "/batch.json")["single_forager/run_0"], "incomplete");

  r = Forager({"report", dir, "--out", dir + "/rep"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  std::string runs = ReadFile(dir + "/rep/runs.csv");
  EXPECT_NE(runs.find(",incomplete,no,"), std::string::npos) << runs;
  std::string summary = ReadFile(dir + "/rep/summary.csv");
  // si_n = 0: nothing averaged.
  EXPECT_NE(summary.find("total_time_min,min,0,,,0,,,"), std::string::npos) << summary;
  std::string md = ReadFile(dir + "/rep/report.md");
  EXPECT_NE(md.find("single_forager/run_0"), std::string::npos) << md;
  EXPECT_NE(md.find("incomplete"), std::string::npos);

  // A run that ended at its --max-time is finished: a resume (e.g. one that adds runs to the
  // set) leaves it as it is, still incomplete.
  const std::string run0 = dir + "/single_forager/run_0/run.json";
  const std::string before = ReadFile(run0);
  r = Forager(args);
  ASSERT_EQ(r.exit_code, 3) << Describe(r);
  EXPECT_NE(r.out.find("0 runs in "), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("1 already done, 0 to run"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(run0), before);
  json bj = ReadJsonFile(dir + "/batch.json");
  EXPECT_EQ(bj["runs"][0]["status"], "incomplete");
  EXPECT_EQ(bj["runs"][0]["skipped"], true);
  // One stopped by a signal before its limit is redone, and so is one that stopped early.
  for (const char* how : {"signal", "early"}) {
    SCOPED_TRACE(how);
    json rj = json::parse(before);
    if (std::string(how) == "signal") {
      rj["stopped_by"] = "signal";
    } else {
      rj["sim_time_s"] = 0.5;
    }
    testing::WriteFile(run0, rj.dump(2));
    r = Forager(args);
    ASSERT_EQ(r.exit_code, 3) << Describe(r);
    EXPECT_NE(r.out.find("1 runs in "), std::string::npos) << r.out;
    json again = ReadJsonFile(run0);
    EXPECT_FALSE(again.contains("stopped_by"));
    EXPECT_GE(again["sim_time_s"].get<double>(), 1.0 - 1e-6);
    EXPECT_EQ(again["status"], "incomplete");
  }
}

TEST(BatchTest, TimedOutRunIsRecordedAsFailedWithItsStderrAndTheBatchGoesOn) {
  // The thesis scene's 30 pucks take minutes of wall time, far beyond the 0.5 s allowed (the
  // single-forager scene can finish within it).
  std::string dir = MakeTempDir("batch_timeout") + "/b";
  std::vector<std::string> args = {"batch",  "--scene", "models/thesis_si.xml", "--runs", "2",
                                   "--jobs", "2",       "--seed",               "11",     "--out",
                                   dir,      "--timeout", "0.5"};
  ProcessResult r = Forager(args);
  ASSERT_EQ(r.exit_code, 1) << Describe(r);
  json bj = ReadJsonFile(dir + "/batch.json");
  ASSERT_EQ(bj["runs"].size(), 2u);
  for (const auto& run : bj["runs"]) {
    EXPECT_EQ(run["status"], "timeout");
    EXPECT_NE(run["error"].get<std::string>().find("--timeout"), std::string::npos);
    json rj = ReadJsonFile(dir + "/" + run["dir"].get<std::string>() + "/run.json");
    EXPECT_EQ(rj["status"], "failed") << "the run's own record no longer says running";
  }
  EXPECT_NE(r.out.find("2 failed"), std::string::npos) << r.out;
}

TEST(BatchTest, ShardsMergedByReportEqualTheUnshardedBatch) {
  std::string root = MakeTempDir("batch_shards");
  ProcessResult r = Forager(BatchArgs(root + "/all", 3));
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  for (int k = 0; k < 2; ++k) {
    auto args = BatchArgs(root + "/shard" + std::to_string(k), 3, 1);
    args.insert(args.end(), {"--shard", std::to_string(k) + "/2"});
    r = Forager(args);
    ASSERT_EQ(r.exit_code, 0) << Describe(r);
    std::string index =
        root + "/shard" + std::to_string(k) + "/batch.shard-" + std::to_string(k) + "-of-2.json";
    ASSERT_TRUE(fs::exists(index)) << index;
  }
  EXPECT_EQ(Statuses(root + "/shard0/batch.shard-0-of-2.json").size(), 1u);
  EXPECT_EQ(Statuses(root + "/shard1/batch.shard-1-of-2.json").size(), 2u);

  r = Forager({"report", root + "/all", "--out", root + "/rep_all"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  r = Forager({"report", root + "/shard0", root + "/shard1", "--out", root + "/rep_shards"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  std::string all = ReadFile(root + "/rep_all/summary.csv");
  EXPECT_EQ(ReadFile(root + "/rep_shards/summary.csv"), all);
  EXPECT_NE(all.find("total_time_min,min,0,,,3,"), std::string::npos) << all;
  EXPECT_EQ(ReadFile(root + "/rep_shards/boxstats.csv"), ReadFile(root + "/rep_all/boxstats.csv"));

  // Merging the shards with the unsharded batch: every run twice, counted once.
  r = Forager(
      {"report", root + "/all", root + "/shard0", root + "/shard1", "--out", root + "/rep_dup"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(ReadFile(root + "/rep_dup/summary.csv"), all);
  EXPECT_NE(r.out.find("3 duplicates counted once"), std::string::npos) << r.out;
  EXPECT_NE(ReadFile(root + "/rep_dup/report.md").find("3 duplicate run directories"),
            std::string::npos);
}

TEST(BatchTest, BadInputExitsTwoNamingTheFault) {
  std::string dir = MakeTempDir("batch_bad");
  struct Case {
    std::vector<std::string> args;
    std::string must_name;
  };
  std::vector<Case> cases = {
      {{"batch", "--scene", kScene, "--runs", "2", "--out", dir + "/a", "--shard", "3/2"},
       "--shard"},
      {{"batch", "--scene", kScene, "--runs", "0", "--out", dir + "/b"}, "--runs"},
      {{"batch", "--scene", "models/no_such_scene.xml", "--runs", "1", "--out", dir + "/c"},
       "models/no_such_scene.xml"},
      {{"batch", "--scene", kScene, "--runs", "1", "--jobs", "0", "--out", dir + "/d"}, "--jobs"},
      {{"report", dir + "/empty"}, dir + "/empty"},
      {{"report", dir + "/missing"}, dir + "/missing"},
  };
  fs::create_directories(dir + "/empty/sub");
  for (const auto& c : cases) {
    ProcessResult r = Forager(c.args, 30);
    EXPECT_EQ(r.exit_code, 2) << c.must_name << "\n" << Describe(r);
    EXPECT_NE(r.err.find(c.must_name), std::string::npos) << Describe(r);
  }
  // A scene `forager run` refuses: exit 2 naming the scene, and its other runs are not tried.
  testing::WriteFile(dir + "/broken.xml", "<mujoco><worldbody></mujoco>");
  ProcessResult r = Forager(
      {"batch", "--scene", dir + "/broken.xml", "--runs", "3", "--jobs", "1", "--out", dir + "/e"},
      60);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("broken.xml"), std::string::npos) << Describe(r);
  EXPECT_NE(r.out.find("1 runs in "), std::string::npos) << r.out;
}

// Starts `forager ARGS` in the background with stdout and stderr to files; returns its pid.
pid_t Spawn(const std::vector<std::string>& args, const std::string& log) {
  pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::freopen(log.c_str(), "w", stdout);
    if (f == nullptr) _exit(127);
    dup2(fileno(stdout), 2);
    std::vector<std::string> all = {ForagerExe()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Waits until `pred` holds, at most `timeout_s`.
template <typename Pred>
bool WaitFor(Pred pred, double timeout_s) {
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

int CountStatus(const std::string& batch_json, const std::string& status) {
  std::string text = ReadFile(batch_json);
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) return -1;
  int n = 0;
  for (const auto& r : j["runs"]) n += r["status"] == status;
  return n;
}

TEST(BatchTest, SigkillMidwayLosesNoFinishedRunAndTheRerunCompletesTheRest) {
  std::string dir = MakeTempDir("batch_kill") + "/b";
  pid_t pid = Spawn(BatchArgs(dir, 4, 1), dir + ".log");
  std::string index = dir + "/batch.json";
  // Wait until one run finished and the next is under way, then kill -9 the batch.
  pid_t child = 0;
  bool ready = WaitFor(
      [&] {
        json j = json::parse(ReadFile(index), nullptr, false);
        if (j.is_discarded()) return false;
        int complete = 0;
        child = 0;
        for (const auto& run : j["runs"]) {
          complete += run["status"] == "complete";
          if (run["status"] == "running") child = run["pid"].get<pid_t>();
        }
        return complete >= 1 && child > 0;
      },
      240);
  kill(pid, SIGKILL);
  int ws = 0;
  waitpid(pid, &ws, 0);
  ASSERT_TRUE(ready) << ReadFile(dir + ".log");
  // The running child died with the batch (it does not go on writing into a directory the rerun
  // will clear). It may linger as a zombie where nothing reaps orphans, but it runs no more.
  EXPECT_TRUE(WaitFor(
      [&] {
        std::string stat = ReadFile("/proc/" + std::to_string(child) + "/stat");
        size_t paren = stat.rfind(')');
        return stat.empty() || (paren != std::string::npos && stat.substr(paren + 2, 1) == "Z");
      },
      10))
      << "forager run " << child << " outlived its batch";

  // What is finished is what the run directories say (a run may have ended after the last
  // batch.json was written).
  std::vector<std::string> finished;
  std::map<std::string, std::string> kept;
  for (int k = 0; k < 4; ++k) {
    std::string run = "single_forager/run_" + std::to_string(k);
    json rj = json::parse(ReadFile(dir + "/" + run + "/run.json"), nullptr, false);
    if (!rj.is_discarded() && rj["status"] == "complete") {
      finished.push_back(run);
      kept[run] = ReadFile(dir + "/" + run + "/run.json");
    }
  }
  ASSERT_GE(finished.size(), 1u);

  ProcessResult r = Forager(BatchArgs(dir, 4, 2));
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find(std::to_string(4 - finished.size()) + " runs in "), std::string::npos)
      << r.out;
  for (const auto& [run, text] : kept) {
    EXPECT_EQ(ReadFile(dir + "/" + run + "/run.json"), text) << run << " was rerun";
  }
  EXPECT_EQ(CountStatus(index, "complete"), 4);
}

TEST(BatchTest, SigtermStopsTheChildrenRecordsAndExitsNonZero) {
  std::string dir = MakeTempDir("batch_term") + "/b";
  pid_t pid = Spawn(BatchArgs(dir, 4, 2), dir + ".log");
  std::string index = dir + "/batch.json";
  ASSERT_TRUE(WaitFor([&] { return CountStatus(index, "running") == 2; }, 60))
      << ReadFile(dir + ".log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  int ws = 0;
  ASSERT_TRUE(WaitFor([&] { return waitpid(pid, &ws, WNOHANG) == pid; }, 30));
  ASSERT_TRUE(WIFEXITED(ws));
  EXPECT_EQ(WEXITSTATUS(ws), 128 + SIGTERM) << ReadFile(dir + ".log");
  EXPECT_EQ(CountStatus(index, "running"), 0);
  EXPECT_GE(CountStatus(index, "interrupted") + CountStatus(index, "complete"), 2);
  for (const auto& [run, status] : Statuses(index)) {
    if (status != "interrupted") continue;
    EXPECT_EQ(ReadJsonFile(dir + "/" + run + "/run.json")["status"], "incomplete") << run;
  }
  // And the rerun finishes the batch.
  ProcessResult r = Forager(BatchArgs(dir, 4, 2));
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(CountStatus(index, "complete"), 4);
}

}  // namespace
}  // namespace forager
