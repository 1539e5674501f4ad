// Results are never lost, mixed or trusted blindly (issue 17), tested through the real
// `forager` executable on real files:
//  - an empty or unusable --out is bad input (exit 2) for every command that writes;
//  - a refused run leaves an earlier run's results in its folder untouched; a finished one
//    replaces them whole (no file of the old run left beside the new run.json);
//  - a write error during a run (a file size limit, a full tmpfs) ends it as "failed" with the
//    reason, with no temporary or staged file left;
//  - batch resumes must match the recorded settings and scene content; every experiment option
//    of `forager run` is a batch option, recorded and passed on;
//  - `forager report` names a corrupt run.json and leaves it out, refuses to average runs of
//    different settings or provenance unless --pool, and prints each approach's provenance;
//  - run.json's provenance (commit, dirty flag, SHA-256 of every file read, MuJoCo, GL);
//  - out-of-range values (nan, inf, seeds outside 0..2^64-1, forager_control_hz beyond the
//    physics rate) are refused naming the flag or key; SIGHUP ends a run as incomplete;
//  - `forager run --from DIR/run.json` re-runs a recorded run to a byte-identical events.csv,
//    and refuses one from another commit or with changed files unless --ignore-provenance.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/process.h"
#include "forager/sha256.h"

namespace forager {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::ForagerExe;
using testing::MakeTempDir;
using testing::ProcessResult;
using testing::ReadFile;
using testing::RunProcess;
using testing::WriteFile;

// One SimBot, one puck: a complete run in a few seconds of wall time.
const std::string kScene = "models/testing/single_forager.xml";

ProcessResult Forager(const std::vector<std::string>& args, double timeout_s = 280) {
  std::vector<std::string> argv = {ForagerExe()};
  argv.insert(argv.end(), args.begin(), args.end());
  return RunProcess(argv, timeout_s);
}

std::string Describe(const ProcessResult& r) {
  return "exit " + std::to_string(r.exit_code) + "\nstdout:\n" + r.out + "\nstderr:\n" + r.err;
}

json ReadJsonFile(const std::string& path) {
  json j = json::parse(ReadFile(path), nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << path;
  return j;
}

// Every file and folder under `dir`, hidden ones included, relative, sorted.
std::set<std::string> Listing(const std::string& dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    out.insert(fs::relative(it->path(), dir).string());
  }
  return out;
}

std::string Sha(const std::string& path) {
  std::string hex, error;
  EXPECT_TRUE(Sha256File(path, &hex, &error)) << error;
  return hex;
}

// A fake earlier result in `dir`: events.csv, metrics.json, trajectory.csv, run.json complete.
void MakeEarlierResult(const std::string& dir) {
  fs::create_directories(dir);
  WriteFile(dir + "/events.csv",
            "time_s,robot,event,detail\n0.000,simbot_0,experiment_start,\n"
            "1.000,simbot_0,experiment_end,\n");
  WriteFile(dir + "/metrics.json", "{\"earlier\": true}\n");
  WriteFile(dir + "/trajectory.csv", "time_s,kind,name,x,y,heading_rad,state\n");
  WriteFile(dir + "/run.json", "{\"status\": \"complete\", \"earlier\": true}\n");
}

// ---- 1. Empty or unusable --out --------------------------------------------------------------

TEST(ResultsTest, EmptyOrUnusableOutIsBadInputForEveryCommandThatWrites) {
  const std::string cwd = MakeTempDir("results_out");
  const std::string file = cwd + "/a_file";
  WriteFile(file, "x");
  const std::vector<std::vector<std::string>> commands = {
      {"run", kScene, "--max-time", "1", "--out"},
      {"batch", "--scene", kScene, "--runs", "1", "--max-time", "1", "--out"},
      {"report", "results/reproduction", "--out"},
      {"view", kScene, "--out"},
      {"render", kScene, "--robot", "0", "--out"},
      {"marker-texture", "--tag", "0", "--band", "255,255,0", "--out"},
  };
  for (auto args : commands) {
    for (const std::string& bad : {std::string(""), file + "/sub", file}) {
      if (args[0] == "render" || args[0] == "marker-texture") {
        if (bad == file) continue;  // a file is what these write
      }
      auto a = args;
      a.push_back(bad);
      ProcessResult r = Forager(a, 60);
      EXPECT_EQ(r.exit_code, 2) << args[0] << " --out '" << bad << "'\n" << Describe(r);
      EXPECT_NE(r.err.find("--out"), std::string::npos) << args[0] << "\n" << r.err;
    }
  }
  // Nothing was written anywhere we ran: not in the cwd of the tests (the source tree's root
  // holds no results files), not in the folder of the tests.
  EXPECT_FALSE(fs::exists("events.csv"));
  EXPECT_FALSE(fs::exists("run.json"));
  EXPECT_EQ(Listing(cwd), std::set<std::string>{"a_file"});
}

// ---- 2. A refused run leaves earlier results; a finished one replaces them whole -------------

TEST(ResultsTest, RefusedRunLeavesTheEarlierResultsUntouched) {
  const std::string dir = MakeTempDir("results_refused") + "/out";
  MakeEarlierResult(dir);
  const std::set<std::string> before = Listing(dir);
  const std::string run_json = ReadFile(dir + "/run.json");
  const std::string events = ReadFile(dir + "/events.csv");
  const std::vector<std::vector<std::string>> refused = {
      {"run", "models/thesis_hsi.xml", "--operator", "bogus"},
      {"run", "models/thesis_hsi.xml", "--operator", "timeline:/nonexistent/ops.csv"},
      {"run", kScene, "--controller", "/nonexistent/libcontroller.so"},
      {"run", kScene, "--pucks", "99"},
      {"run", "/nonexistent/scene.xml"},
  };
  for (auto args : refused) {
    args.insert(args.end(), {"--max-time", "1", "--out", dir});
    ProcessResult r = Forager(args, 60);
    EXPECT_EQ(r.exit_code, 2) << args[2] << " " << args[3] << "\n" << Describe(r);
    EXPECT_EQ(Listing(dir), before) << "no file added or removed, no staging left";
    EXPECT_EQ(ReadFile(dir + "/run.json"), run_json);
    EXPECT_EQ(ReadFile(dir + "/events.csv"), events);
  }
  // A refused run into a folder it would have created leaves no folder.
  const std::string fresh = MakeTempDir("results_refused_new") + "/a/b";
  ProcessResult r = Forager({"run", kScene, "--pucks", "99", "--out", fresh}, 60);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_FALSE(fs::exists(fresh));
}

TEST(ResultsTest, FinishedRunReplacesTheEarlierResultsWhole) {
  const std::string dir = MakeTempDir("results_replace") + "/out";
  MakeEarlierResult(dir);
  ProcessResult r = Forager({"run", kScene, "--max-time", "1", "--out", dir}, 120);
  ASSERT_EQ(r.exit_code, 3) << Describe(r);
  // The earlier trajectory.csv is gone (this run wrote none); the rest is this run's.
  EXPECT_EQ(Listing(dir),
            (std::set<std::string>{"events.csv", "metrics.json", "operator.csv", "run.json"}));
  // No beacons, no operator: its log is the header alone.
  EXPECT_EQ(ReadFile(dir + "/operator.csv"), "time_s,beacon,decision,robot,detail\n");
  json run = ReadJsonFile(dir + "/run.json");
  EXPECT_EQ(run["status"], "incomplete");
  EXPECT_FALSE(run.contains("earlier"));
  EXPECT_NE(ReadFile(dir + "/metrics.json").find("total_time_min"), std::string::npos);
}

// The scripted operator's decisions go to operator.csv: on the thesis HSI scene beacon 0 sets
// out at once, its fetches name the scene's robots, and it arrives at the source before it
// heads back and beacon 1 sets out (the thesis' alternation); the same run twice gives the
// same log.
TEST(ResultsTest, TheScriptedOperatorsDecisionsAreLoggedWithTheRun) {
  const std::string root = MakeTempDir("results_operator_log");
  for (const char* out : {"a", "b"}) {
    ProcessResult r = Forager({"run", "models/thesis_hsi.xml", "--perception", "geometric",
                               "--max-time", "300", "--quiet", "--out", root + "/" + out},
                              240);
    ASSERT_EQ(r.exit_code, 3) << Describe(r);
  }
  const std::string log = ReadFile(root + "/a/operator.csv");
  EXPECT_EQ(log, ReadFile(root + "/b/operator.csv"));
  // The default operator's parameters are in run.json, every one, with the shipped file's keys.
  const json run = ReadJsonFile(root + "/a/run.json");
  EXPECT_EQ(run["operator"], "scripted");
  const json shipped = ReadJsonFile("models/operator/scripted.json");
  ASSERT_TRUE(run["operator_params"].is_object()) << run.dump(2);
  EXPECT_EQ(run["operator_params"], shipped);
  std::istringstream in(log);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time_s,beacon,decision,robot,detail");
  std::getline(in, line);
  EXPECT_EQ(line, "0.000,beacon_0,to_source,,start");
  std::vector<std::string> order;  // the legs, "beacon decision"
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    if (f.size() == 4) f.push_back("");
    ASSERT_EQ(f.size(), 5u) << line;
    EXPECT_TRUE(f[1] == "beacon_0" || f[1] == "beacon_1") << line;
    if (f[2] == "herd" || f[2] == "herd_end") {
      EXPECT_EQ(f[3].rfind("simbot_", 0), 0u) << line;
    }
    if (f[2].rfind("to_", 0) == 0 || f[2].rfind("at_", 0) == 0) order.push_back(f[1] + " " + f[2]);
  }
  EXPECT_GT(rows, 3);
  ASSERT_GE(order.size(), 3u) << log;
  EXPECT_EQ(order[0], "beacon_0 at_source") << log;
  EXPECT_EQ(order[1], "beacon_0 to_nest") << log;
  EXPECT_EQ(order[2], "beacon_1 to_source") << log;
}

// ---- 3. Write errors end the run as failed, with nothing temporary left ----------------------

// Runs `forager run` under bash with a file size limit of `kib` KiB (SIGXFSZ ignored, as a
// shell's `trap ''` passes it on): write() then fails with EFBIG past the limit, through the
// same code paths as ENOSPC on a full disk. No root needed.
ProcessResult RunWithFileSizeLimit(int kib, const std::vector<std::string>& run_args) {
  std::vector<std::string> argv = {"/bin/bash", "-c",
                                   "ulimit -f " + std::to_string(kib) +
                                       " && trap '' XFSZ && exec \"$@\"",
                                   "bash", ForagerExe(), "run"};
  argv.insert(argv.end(), run_args.begin(), run_args.end());
  return RunProcess(argv, 280);
}

TEST(ResultsTest, EventLogWriteErrorEndsTheRunAsFailedWithNoTemporaryFiles) {
  const std::string dir = MakeTempDir("results_fsize") + "/out";
  MakeEarlierResult(dir);
  // 8 KiB: room for run.json, not for the event log of a few minutes of six robots.
  ProcessResult r = RunWithFileSizeLimit(8, {"models/thesis_si.xml", "--max-time", "1200",
                                             "--quiet", "--out", dir});
  EXPECT_EQ(r.exit_code, 1) << Describe(r);
  EXPECT_NE(r.err.find("event log"), std::string::npos) << r.err;
  EXPECT_EQ(Listing(dir), std::set<std::string>{"run.json"})
      << "a cut log, an earlier run's files, a .tmp or the staging folder left";
  json run = ReadJsonFile(dir + "/run.json");
  EXPECT_EQ(run["status"], "failed");
  EXPECT_NE(run["error"].get<std::string>().find("File too large"), std::string::npos)
      << run.dump(2);
  EXPECT_LT(run["sim_time_s"].get<double>(), 1200);
}

TEST(ResultsTest, TrajectoryWriteErrorEndsTheRunAsFailedToo) {
  const std::string dir = MakeTempDir("results_fsize_traj") + "/out";
  ProcessResult r = RunWithFileSizeLimit(
      16, {"models/thesis_si.xml", "--max-time", "1200", "--trajectory", "0.1", "--quiet",
           "--out", dir});
  EXPECT_EQ(r.exit_code, 1) << Describe(r);
  EXPECT_NE(r.err.find("trajectory.csv"), std::string::npos) << r.err;
  EXPECT_EQ(Listing(dir), std::set<std::string>{"run.json"});
  EXPECT_EQ(ReadJsonFile(dir + "/run.json")["status"], "failed");
}

// A real full disk: a 64 KiB tmpfs in a private mount namespace (unshare; as root, or as any
// user where user namespaces are allowed). Everything is checked inside that namespace, which
// the tmpfs does not outlive: the script prints the exit code, the files left and run.json.
TEST(ResultsTest, FullDiskEndsTheRunAsFailedWithNoTemporaryFiles) {
  const std::string mnt = MakeTempDir("results_tmpfs");
  const std::string dir = mnt + "/out";
  const std::string script =
      "mount -t tmpfs -o size=64k tmpfs \"$1\" || exit 97\n"
      "shift\n"
      "\"$@\" > /dev/null 2> \"$TMPDIR_ERR\"; echo \"rc=$?\"\n"
      "echo files:; (cd \"$OUT\" && find . -mindepth 1 | sort)\n"
      "echo run.json:; cat \"$OUT/run.json\"\n";
  std::vector<std::string> args = {"/usr/bin/unshare", "-m", "/bin/bash", "-c", script, "bash",
                                   mnt, ForagerExe(), "run", "models/thesis_si.xml",
                                   "--max-time", "1200", "--trajectory", "0.05", "--quiet",
                                   "--out", dir};
  std::vector<std::string> unshare_root = args;
  ProcessResult r = RunProcess(args, 280, {"OUT=" + dir, "TMPDIR_ERR=/dev/null"});
  if (r.exit_code != 0 || r.out.find("rc=") == std::string::npos) {
    // Not root: try a user namespace (unshare -r maps us to root in it).
    unshare_root.insert(unshare_root.begin() + 1, "-r");
    r = RunProcess(unshare_root, 280, {"OUT=" + dir, "TMPDIR_ERR=/dev/null"});
  }
  if (r.exit_code != 0 || r.out.find("rc=") == std::string::npos) {
    GTEST_SKIP() << "cannot mount a small tmpfs here (no root and no user namespaces); the "
                    "file-size-limit tests cover the same write-error paths. "
                 << Describe(r);
  }
  EXPECT_NE(r.out.find("rc=1\n"), std::string::npos) << r.out;
  const size_t files = r.out.find("files:\n"), rj = r.out.find("run.json:\n");
  ASSERT_NE(files, std::string::npos);
  ASSERT_NE(rj, std::string::npos);
  EXPECT_EQ(r.out.substr(files + 7, rj - files - 7), "./run.json\n")
      << "only the failed run.json may be left:\n" << r.out;
  json run = json::parse(r.out.substr(rj + 10), nullptr, false);
  ASSERT_FALSE(run.is_discarded()) << r.out;
  EXPECT_EQ(run["status"], "failed");
  EXPECT_NE(run["error"].get<std::string>().find("No space left on device"), std::string::npos)
      << run.dump(2);
}

// ---- 4 and 6. Batches: every experiment option passed on, recorded, and resumes matched ------

TEST(ResultsTest, BatchPassesEveryExperimentOptionAndRecordsIt) {
  const std::string dir = MakeTempDir("results_batch_opts") + "/b";
  const std::string lib = fs::absolute(std::string(FORAGER_BINARY_DIR) +
                                       "/lib/libforager_priority.so").lexically_normal().string();
  ProcessResult r = Forager({"batch", "--scene", "models/thesis_hsi.xml", "--runs", "1", "--out",
                             dir, "--max-time", "1", "--pucks", "2", "--nest-clear-after", "3",
                             "--approach", "si", "--operator", "none", "--controller", lib,
                             "--trajectory", "0.5"});
  ASSERT_EQ(r.exit_code, 3) << Describe(r);  // --max-time 1: incomplete
  json run = ReadJsonFile(dir + "/thesis_hsi/run_0/run.json");
  EXPECT_EQ(run["approach"], "si");
  EXPECT_EQ(run["operator"], "none");
  EXPECT_TRUE(run["operator_params"].is_null()) << run.dump(2);
  EXPECT_EQ(run["software"]["controller_path"], lib);
  EXPECT_EQ(run["trajectory_s"].get<double>(), 0.5);
  EXPECT_EQ(run["settings"]["pucks_to_forage"], 2);
  EXPECT_EQ(run["settings"]["nest_clear_after_s"].get<double>(), 3.0);
  // SI on a scene with beacons: the beacons out of play, and out of the trajectory.
  EXPECT_EQ(run["settings"]["beacons"].size(), 2u);
  EXPECT_EQ(run["settings"]["beacons_in_play"], false);
  const std::string trajectory = ReadFile(dir + "/thesis_hsi/run_0/trajectory.csv");
  EXPECT_NE(trajectory.find(",robot,simbot_0,"), std::string::npos) << trajectory;
  EXPECT_EQ(trajectory.find(",beacon,"), std::string::npos) << trajectory;
  EXPECT_EQ(ReadFile(dir + "/thesis_hsi/run_0/operator.csv"),
            "time_s,beacon,decision,robot,detail\n");
  json settings = ReadJsonFile(dir + "/batch.json")["settings"];
  EXPECT_EQ(settings["approach"], "si");
  EXPECT_EQ(settings["operator"], "none");
  EXPECT_EQ(settings["controller"], lib);
  EXPECT_EQ(settings["trajectory_s"].get<double>(), 0.5);
  EXPECT_EQ(settings["pucks"], 2);
  EXPECT_EQ(settings["max_time_s"].get<double>(), 1.0);
  EXPECT_EQ(settings["scenes"][0]["sha256"], Sha("models/thesis_hsi.xml"));
}

// --perception is the scene's forager_perception for the run: recorded in run.json (and so
// carried by resume and --from as the --set it is), given once.
TEST(ResultsTest, PerceptionIsRecordedAndGivenOnce) {
  const std::string dir = MakeTempDir("results_perception") + "/b";
  ProcessResult r = Forager({"batch", "--scene", kScene, "--runs", "1", "--out", dir,
                             "--perception", "geometric"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  json run = ReadJsonFile(dir + "/single_forager/run_0/run.json");
  EXPECT_EQ(run["perception"], "geometric");
  EXPECT_EQ(run["settings"]["scene_set"]["forager_perception"], "geometric");
  EXPECT_EQ(run["provenance"]["gl_renderer"], "none (geometric perception)");
  EXPECT_EQ(ReadJsonFile(dir + "/single_forager/run_0/metrics.json")["swarm"]["deposits_total"],
            1);
  const std::string again = MakeTempDir("results_perception_from") + "/r";
  r = Forager({"run", "--from", dir + "/single_forager/run_0/run.json", "--out", again});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(ReadJsonFile(again + "/run.json")["perception"], "geometric");
  EXPECT_EQ(ReadFile(again + "/events.csv"), ReadFile(dir + "/single_forager/run_0/events.csv"));

  r = Forager({"run", kScene, "--perception", "geometric", "--set",
               "forager_perception=rendered", "--out", again});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("give the perception once"), std::string::npos) << Describe(r);
  r = Forager({"run", kScene, "--perception", "pixels", "--out", again});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  r = Forager({"bench", "--mode", "camera", "--perception", "geometric"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("--perception: for --mode loop only"), std::string::npos) << Describe(r);
}

TEST(ResultsTest, BatchResumeWithOtherSettingsOrAnotherSceneIsRefusedNamingTheDifference) {
  const std::string root = MakeTempDir("results_batch_resume");
  const std::string dir = root + "/b";
  const std::string scene_dir = root + "/scenes/testing";
  fs::create_directories(scene_dir);
  // A copy of the scene beside the models (its include and parameter paths are relative).
  fs::create_directories(root + "/scenes/simbot");
  fs::create_directories(root + "/scenes/params");
  fs::copy_file("models/simbot/simbot_classes.xml", root + "/scenes/simbot/simbot_classes.xml");
  fs::copy_file("models/params/simbot.json", root + "/scenes/params/simbot.json");
  const std::string scene = scene_dir + "/single_forager.xml";
  fs::copy_file(kScene, scene);
  const std::vector<std::string> base = {"batch", "--scene", scene, "--runs", "1", "--seed", "11",
                                         "--out", dir};
  auto with_pucks = base;
  with_pucks.insert(with_pucks.end(), {"--pucks", "1"});
  ProcessResult r = Forager(with_pucks);
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string run_json = ReadFile(dir + "/single_forager/run_0/run.json");

  // Without --pucks: refused, naming --pucks and both values.
  r = Forager(base);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("--pucks 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--pucks not given"), std::string::npos) << r.err;
  // Another operator, approach, trajectory: each refused by name.
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--operator", "none"}, {"--approach", "si"},
        {"--trajectory", "1"}, {"--max-time", "60"}}) {
    auto args = with_pucks;
    args.insert(args.end(), extra.begin(), extra.end());
    r = Forager(args);
    EXPECT_EQ(r.exit_code, 2) << extra[0] << "\n" << Describe(r);
    EXPECT_NE(r.err.find(extra[0]), std::string::npos) << r.err;
  }
  // The same file name with other content: refused, naming the scene and its sha256.
  {
    std::ofstream f(scene, std::ios::app);
    f << "<!-- edited -->\n";
  }
  r = Forager(with_pucks);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("sha256"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("single_forager"), std::string::npos) << r.err;
  // Nothing of the finished run was touched by the refused resumes.
  EXPECT_EQ(ReadFile(dir + "/single_forager/run_0/run.json"), run_json);
}

// ---- 5 and provenance: report ----------------------------------------------------------------

// A complete run with metrics, as a batch leaves it; `settings` and `provenance` as given.
void MakeCompleteRun(const std::string& dir, const std::string& approach, uint64_t seed,
                     const json& settings, double total_min) {
  fs::create_directories(dir);
  json run = {{"scene", "models/thesis_" + approach + ".xml"},
              {"approach", approach},
              {"seed", seed},
              {"operator", "scripted"},
              {"status", "complete"},
              {"sim_time_s", total_min * 60},
              {"settings", settings}};
  WriteFile(dir + "/run.json", run.dump(2));
  json m = {{"units", "minutes"},
            {"total_time_min", total_min},
            {"robots", json::array({{{"robot", "simbot_0"}, {"deposits", 5}}})},
            {"swarm",
             {{"robots", 1},
              {"deposits_mean", 5},
              {"avg_time_per_deposit_min", total_min / 5},
              {"wandering_time_min", 1},
              {"active_time_min", total_min - 1}}}};
  WriteFile(dir + "/metrics.json", m.dump(2));
}

TEST(ResultsTest, ReportNamesACorruptRunJsonAndReportsTheRest) {
  const std::string root = MakeTempDir("results_corrupt");
  const json settings = {{"profile", "simbot"}, {"pucks_to_forage", 30}};
  MakeCompleteRun(root + "/runs/run_0", "si", 1, settings, 40);
  MakeCompleteRun(root + "/runs/run_1", "si", 2, settings, 60);
  fs::create_directories(root + "/runs/run_2");
  fs::create_directories(root + "/runs/run_3");
  WriteFile(root + "/runs/run_2/run.json",
            R"({"scene": 5, "approach": "si", "seed": 3, "status": "complete"})");
  WriteFile(root + "/runs/run_3/run.json", "{\"scene\": ");
  // A staging folder of a run under way holds no result.
  fs::create_directories(root + "/runs/run_4/.partial");
  WriteFile(root + "/runs/run_4/.partial/run.json", R"({"status": "running"})");
  ProcessResult r = Forager({"report", root + "/runs", "--out", root + "/report"},
                            120);
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.err.find(root + "/runs/run_2/run.json: corrupt"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(root + "/runs/run_3/run.json"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("si: 2 complete of 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 corrupt, left out"), std::string::npos) << r.out;
  const std::string runs = ReadFile(root + "/report/runs.csv");
  EXPECT_NE(runs.find("run_2,,,,corrupt,no"), std::string::npos) << runs;
  EXPECT_EQ(runs.find(".partial"), std::string::npos) << runs;
}

TEST(ResultsTest, ReportRefusesToAverageRunsOfOtherSettingsOrProvenanceUnlessPooled) {
  const std::string root = MakeTempDir("results_mix");
  const json stay = {{"profile", "simbot"}, {"nest_clear_after_s", 0}};
  const json clear = {{"profile", "simbot"}, {"nest_clear_after_s", 5}};
  // The same seeds in both folders, as two batches that differ in one setting.
  for (int k = 0; k < 2; ++k) {
    MakeCompleteRun(root + "/stay/thesis_si/run_" + std::to_string(k), "si", k + 1, stay, 60);
    MakeCompleteRun(root + "/clear/thesis_si/run_" + std::to_string(k), "si", k + 1, clear, 26);
  }
  ProcessResult r = Forager({"report", root + "/stay", root + "/clear", "--out", root + "/r"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("settings.nest_clear_after_s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--pool"), std::string::npos) << r.err;
  // Pooled on request: all four averaged (none dropped as a "duplicate"), the mix listed.
  r = Forager({"report", root + "/stay", root + "/clear", "--out", root + "/r", "--pool"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("si: 4 complete of 4"), std::string::npos) << r.out;
  EXPECT_NE(ReadFile(root + "/r/report.md").find("Pooled (--pool)"), std::string::npos);
  // Provenance differs (another build): refused the same way.
  const std::string other = MakeTempDir("results_mix_prov");
  json with_prov = stay;
  MakeCompleteRun(other + "/a/run_0", "si", 1, stay, 60);
  MakeCompleteRun(other + "/b/run_0", "si", 1, stay, 60);
  for (const char* sub : {"a", "b"}) {
    json run = ReadJsonFile(other + "/" + sub + "/run_0/run.json");
    run["provenance"] = {{"git_commit", std::string(sub) == "a" ? "aaaa" : "bbbb"},
                         {"git_dirty", false},
                         {"mujoco_version", "2.2.2"},
                         {"gl_renderer", "llvmpipe"},
                         {"files", json::array()}};
    WriteFile(other + "/" + sub + "/run_0/run.json", run.dump(2));
  }
  r = Forager({"report", other, "--out", other + "/r"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("provenance.git_commit"), std::string::npos) << r.err;
}

TEST(ResultsTest, ReportNamesTheBuildOfRunsNotAveragedWhenNoAveragedRunShares) {
  const std::string root = MakeTempDir("results_unaveraged");
  const json settings = {{"profile", "simbot"}};
  // Runs 0 and 1 complete and run 2 unfinished by build aaaa; run 3 unfinished by build bbbb.
  for (int k = 0; k < 4; ++k) {
    const std::string dir = root + "/runs/run_" + std::to_string(k);
    MakeCompleteRun(dir, "hsi", k + 1, settings, 40 + k);
    json run = ReadJsonFile(dir + "/run.json");
    if (k >= 2) run["status"] = "incomplete";
    run["provenance"] = {{"git_commit", k == 3 ? "bbbb" : "aaaa"},
                         {"git_dirty", false},
                         {"mujoco_version", "2.2.2"},
                         {"gl_renderer", "llvmpipe"},
                         {"files", json::array()}};
    WriteFile(dir + "/run.json", run.dump(2));
  }
  ProcessResult r = Forager({"report", root + "/runs", "--out", root + "/r"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("hsi: 2 complete of 4"), std::string::npos) << r.out;
  const std::string md = ReadFile(root + "/r/report.md");
  const size_t table = md.find("## Provenance");
  const size_t others = md.find("Runs found but not averaged, of a provenance");
  ASSERT_NE(table, std::string::npos) << md;
  ASSERT_NE(others, std::string::npos) << md;
  // The averaged runs' row counts the two complete runs only; the unfinished run of build aaaa
  // is not listed again, the one of build bbbb is.
  const std::string averaged = md.substr(table, others - table);
  const std::string rest = md.substr(others, md.find("## Runs") - others);
  EXPECT_NE(averaged.find("| hsi | aaaa | 2.2.2 | llvmpipe | – | – | – | 2 |"), std::string::npos)
      << averaged;
  EXPECT_EQ(averaged.find("bbbb"), std::string::npos) << averaged;
  EXPECT_NE(rest.find("| hsi | bbbb | 2.2.2 | llvmpipe | – | – | – | 1 |"), std::string::npos)
      << rest;
  EXPECT_EQ(rest.find("aaaa"), std::string::npos) << rest;
  EXPECT_NE(r.out.find("provenance of runs not averaged"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| hsi | bbbb |"), std::string::npos) << r.out;
  // Without runs of another build, no such table.
  fs::remove_all(root + "/runs/run_3");
  r = Forager({"report", root + "/runs", "--out", root + "/r"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(ReadFile(root + "/r/report.md").find("Runs found but not averaged"), std::string::npos);
}

TEST(ResultsTest, RunJsonRecordsProvenanceAndReportPrintsIt) {
  const std::string dir = MakeTempDir("results_prov") + "/out";
  ProcessResult r = Forager({"run", kScene, "--seed", "5", "--max-time", "300", "--out", dir});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  json run = ReadJsonFile(dir + "/run.json");
  ASSERT_TRUE(run.contains("provenance")) << run.dump(2);
  const json& p = run["provenance"];
  const std::string commit = p["git_commit"];
  EXPECT_TRUE(commit == "unknown" || (commit.size() == 40 &&
                                      commit.find_first_not_of("0123456789abcdef") ==
                                          std::string::npos))
      << commit;
  EXPECT_TRUE(p["git_dirty"].is_boolean() || p["git_dirty"].is_null());
  EXPECT_EQ(p["mujoco_version"], "2.2.2");
  EXPECT_NE(p["gl_renderer"].get<std::string>(), "none");
  EXPECT_FALSE(p["gl_renderer"].get<std::string>().empty());
  // Every file the run read, with its content's hash.
  std::map<std::string, std::string> by_role;
  for (const auto& f : p["files"]) {
    const std::string path = f["path"];
    EXPECT_EQ(f["sha256"], Sha(path)) << path;
    by_role[f["role"].get<std::string>()] = path;
  }
  EXPECT_EQ(by_role["scene"], kScene);
  EXPECT_EQ(by_role["include"], "models/simbot/simbot_classes.xml");
  EXPECT_EQ(fs::path(by_role["params"]).filename(), "simbot.json");
  EXPECT_EQ(fs::path(by_role["controller"]).filename(), "libforager_priority.so");
  EXPECT_EQ(p["scene_sha256"], Sha(kScene));
  EXPECT_EQ(p["controller_sha256"], Sha(by_role["controller"]));
  // That the commit follows commits made without reconfiguring: BuildInfoTest.
  r = Forager({"report", dir, "--out", dir + "/../report"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find(commit.substr(0, 12)), std::string::npos) << r.out;
  const std::string md = ReadFile(dir + "/../report/report.md");
  EXPECT_NE(md.find("## Provenance"), std::string::npos);
  EXPECT_NE(md.find(p["scene_sha256"].get<std::string>().substr(0, 12)), std::string::npos) << md;
}

// ---- Inputs out of range (item 12) -----------------------------------------------------------

TEST(ResultsTest, OutOfRangeValuesAreRefusedNamingTheFlag) {
  const std::string dir = MakeTempDir("results_range") + "/out";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"run", kScene, "--max-time", "nan"}, "--max-time"},
      {{"run", kScene, "--max-time", "inf"}, "--max-time"},
      {{"run", kScene, "--trajectory", "nan"}, "--trajectory"},
      {{"run", kScene, "--nest-clear-after", "nan"}, "--nest-clear-after"},
      {{"run", kScene, "--nest-clear-after", "-inf"}, "--nest-clear-after"},
      {{"run", kScene, "--seed", "-1"}, "--seed"},
      {{"run", kScene, "--seed", "18446744073709551616"}, "--seed"},
      {{"run", kScene, "--seed", "1e3"}, "--seed"},
      {{"batch", "--scene", kScene, "--runs", "1", "--seed", "-1"}, "--seed"},
      {{"batch", "--scene", kScene, "--runs", "1", "--max-time", "nan"}, "--max-time"},
      {{"view", kScene, "--seed", "18446744073709551616"}, "--seed"},
      {{"view", kScene, "--max-time", "nan"}, "--max-time"},
  };
  for (auto [args, flag] : cases) {
    args.insert(args.end(), {"--out", dir});
    ProcessResult r = Forager(args, 60);
    EXPECT_EQ(r.exit_code, 2) << args[0] << " " << flag << "\n" << Describe(r);
    EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << "nothing written for a refused value";
  }
  // The largest seed is a seed.
  ProcessResult r = Forager({"run", kScene, "--seed", "18446744073709551615", "--max-time",
                             "0.5", "--out", dir});
  EXPECT_EQ(r.exit_code, 3) << Describe(r);
  EXPECT_EQ(ReadJsonFile(dir + "/run.json")["seed"].get<uint64_t>(), 18446744073709551615ull);
}

TEST(ResultsTest, ControlRateAboveThePhysicsRateIsRefused) {
  const std::string root = MakeTempDir("results_hz");
  fs::create_directories(root + "/testing");
  fs::create_directories(root + "/simbot");
  fs::create_directories(root + "/params");
  fs::copy_file("models/simbot/simbot_classes.xml", root + "/simbot/simbot_classes.xml");
  fs::copy_file("models/params/simbot.json", root + "/params/simbot.json");
  std::string xml = ReadFile(kScene);
  const std::string key = "<numeric name=\"forager_control_hz\" data=\"10\"/>";
  ASSERT_NE(xml.find(key), std::string::npos);
  // timestep 0.01 s: 100 Hz is one tick per step, 101 Hz more.
  for (const char* hz : {"101", "1e6"}) {
    std::string bad = xml;
    bad.replace(bad.find(key), key.size(),
                std::string("<numeric name=\"forager_control_hz\" data=\"") + hz + "\"/>");
    WriteFile(root + "/testing/scene.xml", bad);
    ProcessResult r = Forager({"run", root + "/testing/scene.xml", "--out", root + "/out"}, 60);
    EXPECT_EQ(r.exit_code, 2) << hz << "\n" << Describe(r);
    EXPECT_NE(r.err.find("forager_control_hz"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("at most 100"), std::string::npos) << r.err;
  }
}

TEST(ResultsTest, SighupEndsTheRunAsIncompleteAndASecondRunIntoItsFolderIsRefused) {
  const std::string dir = MakeTempDir("results_hup") + "/out";
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl(ForagerExe().c_str(), "forager", "run", "models/thesis_si.xml", "--max-time", "3600",
          "--out", dir.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait (bounded) until the run is under way: its staged log has rows.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    std::string events = ReadFile(dir + "/.partial/events.csv");
    if (std::count(events.begin(), events.end(), '\n') > 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  // Meanwhile a second run into the same folder is refused: two runs never share one.
  ProcessResult second = Forager({"run", kScene, "--max-time", "1", "--out", dir}, 60);
  EXPECT_EQ(second.exit_code, 2) << Describe(second);
  EXPECT_NE(second.err.find("another forager is writing"), std::string::npos) << second.err;
  ASSERT_EQ(kill(pid, SIGHUP), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 3);
  json run = ReadJsonFile(dir + "/run.json");
  EXPECT_EQ(run["status"], "incomplete");
  EXPECT_EQ(run["stopped_by"], "signal");
  EXPECT_TRUE(fs::exists(dir + "/metrics.json"));
}

// ---- --from: a recorded run re-run from its run.json alone (issue 16) ------------------------

TEST(ResultsTest, FromRunJsonReproducesTheEventLogByteForByte) {
  const std::string root = MakeTempDir("results_from");
  ProcessResult r = Forager({"run", "models/thesis_hsi.xml", "--seed", "7", "--pucks", "2",
                             "--max-time", "4", "--nest-clear-after", "2", "--trajectory", "1",
                             "--set", "forager_control_hz=20", "--out", root + "/a"});
  ASSERT_EQ(r.exit_code, 3) << Describe(r);
  EXPECT_EQ(ReadJsonFile(root + "/a/run.json")["settings"]["control_hz"], 20.0);
  EXPECT_EQ(ReadJsonFile(root + "/a/run.json")["settings"]["scene_set"],
            json({{"forager_control_hz", "20"}}));
  r = Forager({"run", "--from", root + "/a/run.json", "--out", root + "/b"});
  ASSERT_EQ(r.exit_code, 3) << Describe(r);
  const std::string a = ReadFile(root + "/a/events.csv");
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 8);
  EXPECT_EQ(ReadFile(root + "/b/events.csv"), a);
  EXPECT_EQ(ReadFile(root + "/b/trajectory.csv"), ReadFile(root + "/a/trajectory.csv"));
  json b = ReadJsonFile(root + "/b/run.json");
  EXPECT_EQ(b["from"], root + "/a/run.json");
  EXPECT_EQ(b["settings"], ReadJsonFile(root + "/a/run.json")["settings"]);

  // With an experiment option: refused (every setting comes from the run.json).
  r = Forager({"run", "--from", root + "/a/run.json", "--seed", "8", "--out", root + "/c"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;

  // From another commit: refused naming it, unless --ignore-provenance.
  json other = ReadJsonFile(root + "/a/run.json");
  other["provenance"]["git_commit"] = "0123456789abcdef0123456789abcdef01234567";
  WriteFile(root + "/other.json", other.dump(2));
  r = Forager({"run", "--from", root + "/other.json", "--out", root + "/c"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("commit 0123456789abcdef"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root + "/c"));
  r = Forager({"run", "--from", root + "/other.json", "--ignore-provenance", "--out",
               root + "/c"});
  EXPECT_EQ(r.exit_code, 3) << Describe(r);
  EXPECT_EQ(ReadFile(root + "/c/events.csv"), a);

  // A viewer session's run.json: its keys are not in it, so it is refused with the way to
  // replay it instead.
  json viewer = ReadJsonFile(root + "/a/run.json");
  viewer["operator"] = "scripted+keyboard";
  WriteFile(root + "/viewer.json", viewer.dump(2));
  r = Forager({"run", "--from", root + "/viewer.json", "--out", root + "/v"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("\"replay\""), std::string::npos) << r.err;

  // The scene's content changed: refused naming the scene.
  json changed = ReadJsonFile(root + "/a/run.json");
  changed["provenance"]["files"][0]["sha256"] = std::string(64, '0');
  WriteFile(root + "/changed.json", changed.dump(2));
  r = Forager({"run", "--from", root + "/changed.json", "--out", root + "/d"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("scene models/thesis_hsi.xml has changed"), std::string::npos) << r.err;
}


// ---- The build's commit, captured on every build (cmake/BuildInfo.cmake) ---------------------

// Runs cmake/BuildInfo.cmake on `repo`, writing `header`; returns the header's text.
std::string BuildInfo(const std::string& repo, const std::string& header) {
  ProcessResult r = RunProcess({FORAGER_CMAKE_COMMAND, "-DSOURCE_DIR=" + repo, "-DOUTPUT=" + header,
                                "-P", std::string(FORAGER_SOURCE_DIR) + "/cmake/BuildInfo.cmake"});
  EXPECT_EQ(r.exit_code, 0) << Describe(r);
  return ReadFile(header);
}

ProcessResult Git(const std::string& repo, std::vector<std::string> args) {
  args.insert(args.begin(), {"/usr/bin/git", "-C", repo, "-c", "user.name=t", "-c",
                             "user.email=t@t", "-c", "commit.gpgsign=false"});
  return RunProcess(args);
}

TEST(BuildInfoTest, CommitAndDirtyFollowTheTreeWithoutReconfiguringAndUnchangedValuesKeepTheFile) {
  if (access("/usr/bin/git", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/git";
  const std::string root = MakeTempDir("build_info");
  const std::string repo = root + "/repo", header = root + "/build_info.h";
  fs::create_directories(repo);
  ASSERT_EQ(Git(repo, {"init", "-q"}).exit_code, 0);
  WriteFile(repo + "/a.txt", "one\n");
  ASSERT_EQ(Git(repo, {"add", "a.txt"}).exit_code, 0);
  ASSERT_EQ(Git(repo, {"commit", "-q", "-m", "one"}).exit_code, 0);
  std::string first = Git(repo, {"rev-parse", "HEAD"}).out;
  first.pop_back();
  std::string h = BuildInfo(repo, header);
  EXPECT_NE(h.find("FORAGER_GIT_COMMIT \"" + first + "\""), std::string::npos) << h;
  EXPECT_NE(h.find("FORAGER_GIT_DIRTY \"false\""), std::string::npos) << h;
  // Same tree again: the file is not rewritten (nothing recompiles).
  struct stat before {};
  ASSERT_EQ(stat(header.c_str(), &before), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  BuildInfo(repo, header);
  struct stat after {};
  ASSERT_EQ(stat(header.c_str(), &after), 0);
  EXPECT_EQ(before.st_mtim.tv_nsec, after.st_mtim.tv_nsec);
  EXPECT_EQ(before.st_mtim.tv_sec, after.st_mtim.tv_sec);
  // A change: dirty. A commit: the new commit, clean.
  WriteFile(repo + "/a.txt", "two\n");
  EXPECT_NE(BuildInfo(repo, header).find("FORAGER_GIT_DIRTY \"true\""), std::string::npos);
  ASSERT_EQ(Git(repo, {"commit", "-q", "-am", "two"}).exit_code, 0);
  std::string second = Git(repo, {"rev-parse", "HEAD"}).out;
  second.pop_back();
  ASSERT_NE(first, second);
  h = BuildInfo(repo, header);
  EXPECT_NE(h.find("FORAGER_GIT_COMMIT \"" + second + "\""), std::string::npos) << h;
  EXPECT_NE(h.find("FORAGER_GIT_DIRTY \"false\""), std::string::npos) << h;
  // Not a git checkout: unknown, not a wrong commit.
  fs::create_directories(root + "/plain");
  h = BuildInfo(root + "/plain", header);
  EXPECT_NE(h.find("FORAGER_GIT_COMMIT \"unknown\""), std::string::npos) << h;
}

}  // namespace
}  // namespace forager
