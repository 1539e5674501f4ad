// `forager report`: statistics (mean, sample sd, box-plot numbers) as pure functions, then the
// command on run directories built by hand with known metrics.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../common/process.h"
#include "forager/sha256.h"
#include "report_stats.h"
#include "thesis_results.h"

namespace forager {
namespace {

namespace fs = std::filesystem;
using cli::BoxStats;
using cli::ComputeBoxStats;
using nlohmann::json;
using testing::ForagerExe;
using testing::MakeTempDir;
using testing::ProcessResult;
using testing::ReadFile;
using testing::RunProcess;
using testing::WriteFile;

TEST(ReportStatsTest, MeanSampleSdAndType7Quartiles) {
  BoxStats b = ComputeBoxStats({4, 1, 3, 2});
  EXPECT_DOUBLE_EQ(b.mean, 2.5);
  EXPECT_NEAR(b.sd, std::sqrt(5.0 / 3.0), 1e-12);  // divisor n - 1
  EXPECT_DOUBLE_EQ(b.q1, 1.75);                    // numpy.percentile([1,2,3,4], 25)
  EXPECT_DOUBLE_EQ(b.median, 2.5);
  EXPECT_DOUBLE_EQ(b.q3, 3.25);
  EXPECT_DOUBLE_EQ(b.whisker_low, 1);
  EXPECT_DOUBLE_EQ(b.whisker_high, 4);
  EXPECT_TRUE(b.outliers.empty());

  BoxStats one = ComputeBoxStats({7});
  EXPECT_EQ(one.n, 1);
  EXPECT_TRUE(std::isnan(one.sd));
  EXPECT_DOUBLE_EQ(one.median, 7);
  EXPECT_EQ(ComputeBoxStats({}).n, 0);
}

TEST(ReportStatsTest, WhiskersStopAtTheLastValueWithinOneAndAHalfIqr) {
  // Q1 = 2, Q3 = 4, IQR = 2: fences -1 and 7. 100 and -50 are outliers; 6.5 is not.
  BoxStats b = ComputeBoxStats({1, 2, 3, 4, 100, 6.5, 2, 3, 4, -50, 3});
  EXPECT_DOUBLE_EQ(b.q1, 2);
  EXPECT_DOUBLE_EQ(b.q3, 4);
  EXPECT_DOUBLE_EQ(b.whisker_low, 1);
  EXPECT_DOUBLE_EQ(b.whisker_high, 6.5);
  ASSERT_EQ(b.outliers.size(), 2u);
  EXPECT_DOUBLE_EQ(b.outliers[0], -50);
  EXPECT_DOUBLE_EQ(b.outliers[1], 100);
  EXPECT_DOUBLE_EQ(b.min, -50);
  EXPECT_DOUBLE_EQ(b.max, 100);
}

TEST(ThesisResultsTest, TheOneCopyOfTheThesisNumbers) {
  // SPEC.md section 7.
  EXPECT_DOUBLE_EQ(cli::kThesisSimulation.rows[0].hsi.mean, 30.024);
  EXPECT_DOUBLE_EQ(cli::kThesisSimulation.rows[0].si.mean, 101.785);
  EXPECT_DOUBLE_EQ(cli::kThesisSimulation.rows[4].si.sd, 1.087);
  EXPECT_DOUBLE_EQ(cli::kThesisBupimo.rows[0].hsi.mean, 23.376);
  EXPECT_DOUBLE_EQ(cli::kThesisBupimo.rows[0].si.mean, 52.28);
  EXPECT_STREQ(cli::kMetrics[2].key, "avg_time_per_deposit_min");
}

// ---- The command on hand-made run directories -----------------------------------------------

struct Values {
  double total, deposits, avg_deposit, wandering, active;
};

void MakeRun(const std::string& dir, const std::string& approach, uint64_t seed,
             const std::string& status, const Values* v, bool with_metrics = true,
             const json& extra = json::object()) {
  fs::create_directories(dir);
  json run = {{"scene", "models/thesis_" + approach + ".xml"},
              {"approach", approach},
              {"seed", seed},
              {"status", status},
              {"sim_time_s", v ? v->total * 60 : 12.5},
              {"wall_time_s", 60.0 * seed},
              {"returned_to_source", seed},
              {"returned_dropped_in_arena", seed},
              {"returned_stuck_at_wall", 0},
              {"returned_dropped_held", 0},
              {"returned_dropped_pushed", seed},
              {"ms_per_tick", {{"physics", 1.0}, {"render", 3.0}}},
              {"settings", {{"profile", "simbot"}}}};
  if (status == "failed") run["error"] = "controller crashed at t=3.2";
  run.merge_patch(extra);
  WriteFile(dir + "/run.json", run.dump(2));
  if (v && with_metrics) {
    json robots = json::array();
    robots.push_back({{"robot", "simbot_0"}, {"deposits", v->deposits - 1}});
    robots.push_back({{"robot", "simbot_1"}, {"deposits", v->deposits + 1}});
    json m = {{"units", "minutes"},
              {"total_time_min", v->total},
              {"robots", robots},
              {"swarm",
               {{"robots", 2},
                {"deposits_mean", v->deposits},
                {"avg_time_per_deposit_min", v->avg_deposit},
                {"wandering_time_min", v->wandering},
                {"active_time_min", v->active}}}};
    WriteFile(dir + "/metrics.json", m.dump(2));
  }
}

// summary.csv as metric -> column -> text.
std::map<std::string, std::map<std::string, std::string>> ReadSummary(const std::string& path) {
  std::map<std::string, std::map<std::string, std::string>> out;
  std::istringstream in(ReadFile(path));
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (header.empty()) {
      header = cells;
      continue;
    }
    EXPECT_EQ(cells.size(), header.size()) << line;
    for (size_t i = 0; i < cells.size() && i < header.size(); ++i)
      out[cells[0]][header[i]] = cells[i];
  }
  return out;
}

double D(const std::string& s) { return std::stod(s); }

ProcessResult Forager(const std::vector<std::string>& args,
                      const std::vector<std::string>& env = {}) {
  std::vector<std::string> argv = {ForagerExe()};
  argv.insert(argv.end(), args.begin(), args.end());
  return RunProcess(argv, 120, env);
}

std::string Describe(const ProcessResult& r) {
  return "exit " + std::to_string(r.exit_code) + "\nstdout:\n" + r.out + "\nstderr:\n" + r.err;
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = MakeTempDir("report");
    // With HSI: total 10, 20, 30 (mean 20, sd 10); without: 40, 60 (mean 50, sd 14.142...).
    Values h1{10, 5, 2, 1, 9}, h2{20, 5, 4, 2, 18}, h3{30, 5, 6, 3, 27};
    Values s1{40, 5, 8, 38, 2}, s2{60, 5, 12, 57, 3};
    MakeRun(root_ + "/batch_a/thesis_hsi/run_0", "hsi", 1, "complete", &h1);
    MakeRun(root_ + "/batch_a/thesis_hsi/run_1", "hsi", 2, "complete", &h2);
    MakeRun(root_ + "/batch_b/thesis_hsi/run_2", "hsi", 3, "complete", &h3);
    MakeRun(root_ + "/batch_a/thesis_si/run_0", "si", 4, "complete", &s1);
    MakeRun(root_ + "/batch_b/thesis_si/run_1", "si", 5, "complete", &s2);
    // Not averaged: incomplete, failed, unfinished, complete without metrics.json.
    Values huge{1000, 1, 1000, 1000, 1000};
    MakeRun(root_ + "/batch_a/thesis_si/run_2", "si", 6, "incomplete", &huge);
    MakeRun(root_ + "/batch_a/thesis_si/run_3", "si", 7, "failed", nullptr);
    MakeRun(root_ + "/batch_b/thesis_si/run_4", "si", 8, "running", nullptr);
    MakeRun(root_ + "/batch_b/thesis_hsi/run_5", "hsi", 9, "complete", &huge, false);
    // A copy of an HSI run (same scene and seed) in a third directory: counted once.
    MakeRun(root_ + "/copy/run_x", "hsi", 2, "complete", &h2);
  }
  std::string root_;
};

TEST_F(ReportTest, MeanSdRatioAndThesisColumnsInSummaryCsv) {
  ProcessResult r = Forager(
      {"report", root_ + "/batch_a", root_ + "/batch_b", root_ + "/copy", "--out", root_ + "/rep"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  auto s = ReadSummary(root_ + "/rep/summary.csv");
  auto& total = s["total_time_min"];
  EXPECT_EQ(total["hsi_n"], "3");
  EXPECT_DOUBLE_EQ(D(total["hsi_mean"]), 20);
  EXPECT_NEAR(D(total["hsi_sd"]), 10, 1e-9);
  EXPECT_EQ(total["si_n"], "2");
  EXPECT_DOUBLE_EQ(D(total["si_mean"]), 50);
  EXPECT_NEAR(D(total["si_sd"]), std::sqrt(200.0), 1e-6);
  EXPECT_NEAR(D(total["ratio_hsi_si"]), 0.4, 1e-9);
  EXPECT_NEAR(D(total["thesis_hsi_mean"]), 30.024, 1e-12);
  EXPECT_NEAR(D(total["thesis_si_sd"]), 10.672, 1e-12);
  EXPECT_NEAR(D(total["thesis_ratio_hsi_si"]), 30.024 / 101.785, 1e-8);

  EXPECT_DOUBLE_EQ(D(s["avg_time_per_deposit_min"]["hsi_mean"]), 4);
  EXPECT_DOUBLE_EQ(D(s["wandering_time_min"]["si_mean"]), 47.5);
  EXPECT_NEAR(D(s["active_time_min"]["ratio_hsi_si"]), 18 / 2.5, 1e-9);
  EXPECT_DOUBLE_EQ(D(s["deposits_per_robot"]["hsi_mean"]), 5);
  EXPECT_DOUBLE_EQ(D(s["deposits_per_robot"]["hsi_sd"]), 0);
  // Over robots: 4, 6 in each of three HSI runs: sd = sqrt(6 / 5).
  EXPECT_EQ(s["deposits_per_robot_over_robots"]["hsi_n"], "6");
  EXPECT_NEAR(D(s["deposits_per_robot_over_robots"]["hsi_sd"]), std::sqrt(1.2), 1e-9);

  std::string md = ReadFile(root_ + "/rep/report.md");
  // Counted and listed, never averaged.
  EXPECT_NE(md.find("| si | thesis_si.xml | 5 | 2 | 1 | 1 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| hsi | thesis_hsi.xml | 4 | 3 | 0 | 1 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("thesis_si/run_3"), std::string::npos);
  EXPECT_NE(md.find("controller crashed at t=3.2"), std::string::npos);
  EXPECT_NE(md.find("metrics.json"), std::string::npos) << "why run_5 counts as failed";
  EXPECT_NE(md.find("1 duplicate run directory"), std::string::npos) << md;
  EXPECT_NE(md.find("1.5 IQR"), std::string::npos) << "the box-plot rule is stated";
  EXPECT_NE(md.find("30.024 ± 3.539"), std::string::npos);
  EXPECT_NE(md.find("20.000 ± 10.000 (n=3)"), std::string::npos) << md;
  EXPECT_NE(r.out.find("1 duplicates counted once"), std::string::npos) << r.out;
  // What the averaged runs cost and lost (seeds 1, 2, 3: 1, 2, 3 min and pucks; physics 1 of 4
  // ms).
  EXPECT_NE(md.find("| With HSI | 3 | 1.000 / 2.000 / 3.000 | 1.000 / 2.000 / 3.000 | 1.000 / "
                    "2.000 / 3.000 | 0.000 / 0.000 / 0.000 | 1.000 / 2.000 / 3.000 | 0.000 / "
                    "0.000 / 0.000 | 1.000 / 1.000 / 1.000 | 0.250 / 0.250 / 0.250 |"),
            std::string::npos)
      << md;

  std::string runs = ReadFile(root_ + "/rep/runs.csv");
  EXPECT_NE(runs.find("thesis_si/run_3,models/thesis_si.xml,si,7,failed,no,"), std::string::npos)
      << runs;
  EXPECT_NE(runs.find("thesis_si/run_4,models/thesis_si.xml,si,8,running,no,"), std::string::npos)
      << runs;
  EXPECT_NE(runs.find("duplicate of"), std::string::npos) << runs;

  std::string box = ReadFile(root_ + "/rep/boxstats.csv");
  EXPECT_NE(box.find("hsi,total_time_min,3,20,10,10,15,20,25,30,10,30,\n"), std::string::npos)
      << box;
}

TEST_F(ReportTest, BoxPlotsAsPngAndSvgThroughGnuplot) {
  if (RunProcess({"/bin/sh", "-c", "command -v gnuplot"}, 10).exit_code != 0) {
    GTEST_SKIP() << "gnuplot not installed (scripts/setup.sh installs gnuplot-nox)";
  }
  ProcessResult r = Forager({"report", root_, "--out", root_ + "/rep"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  for (const auto& m : cli::kMetrics) {
    for (const char* ext : {".png", ".svg", ".gp"}) {
      std::string p = root_ + "/rep/plots/" + m.key + ext;
      ASSERT_TRUE(fs::exists(p)) << p << "\n" << ReadFile(root_ + "/rep/plots/gnuplot.log");
      EXPECT_GT(fs::file_size(p), 200u) << p;
    }
  }
  EXPECT_EQ(ReadFile(root_ + "/rep/plots/total_time_min.png").substr(1, 3), "PNG");
  EXPECT_NE(ReadFile(root_ + "/rep/plots/total_time_min.svg").find("<svg"), std::string::npos);
  EXPECT_NE(ReadFile(root_ + "/rep/report.md").find("![Total time](plots/total_time_min.png)"),
            std::string::npos);
  // The plots' log is this report's: a report made again over it does not add to it.
  const std::string log = ReadFile(root_ + "/rep/plots/gnuplot.log");
  r = Forager({"report", root_, "--out", root_ + "/rep"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(ReadFile(root_ + "/rep/plots/gnuplot.log"), log);
}

TEST_F(ReportTest, WithoutGnuplotTheTablesAreStillWritten) {
  ProcessResult r =
      Forager({"report", root_, "--out", root_ + "/rep"}, {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_TRUE(fs::exists(root_ + "/rep/summary.csv"));
  EXPECT_TRUE(fs::exists(root_ + "/rep/plots/total_time_min.gp"));
  EXPECT_NE(ReadFile(root_ + "/rep/report.md").find("Plots not (all) drawn"), std::string::npos);
  EXPECT_NE(r.err.find("/nonexistent/gnuplot"), std::string::npos) << r.err;
}

TEST_F(ReportTest, SingleRunDirectoryAndBupimoReference) {
  ProcessResult r = Forager({"report", root_ + "/batch_a/thesis_hsi/run_0", "--out",
                             root_ + "/rep1", "--reference", "bupimo"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  auto s = ReadSummary(root_ + "/rep1/summary.csv");
  EXPECT_EQ(s["total_time_min"]["hsi_n"], "1");
  EXPECT_EQ(s["total_time_min"]["hsi_sd"], "") << "no sd from one run";
  EXPECT_NEAR(D(s["total_time_min"]["thesis_hsi_mean"]), 23.376, 1e-12);
}

// --horizon MIN: every run that went on MIN minutes is averaged over its first MIN, finished
// or not (its events.csv read again and cut there); one that stopped earlier is not.
TEST(ReportHorizonTest, RunsThatReachedTheHorizonAreAveragedOverItsFirstMinutes) {
  const std::string root = MakeTempDir("report_horizon");
  // HSI: complete at 90 s, one deposit at 60 s; the horizon (2 min) changes nothing.
  Values h{1.5, 1, 1, 0.5, 1};
  MakeRun(root + "/hsi/run_0", "hsi", 1, "complete", &h);
  WriteFile(root + "/hsi/run_0/events.csv",
            "time_s,robot,event,detail\n0,simbot_0,experiment_start,\n"
            "0,simbot_0,wander_without_puck,\n10,simbot_0,approach_source,\n"
            "20,simbot_0,pick_up,\n30,simbot_0,approach_nest,\n60,simbot_0,deposit,\n"
            "63,simbot_0,wander_without_puck,\n90,simbot_0,experiment_end,\n");
  // SI: stopped at its 300 s limit with deposits at 100 and 250 s. Over 120 s: one deposit,
  // wandering [0,50] + [103,120] = 67 s, active 53 s, total 2 min.
  Values limit{5, 1, 1, 1, 1};
  MakeRun(root + "/si/run_0", "si", 2, "incomplete", &limit);
  WriteFile(root + "/si/run_0/events.csv",
            "time_s,robot,event,detail\n0,simbot_0,experiment_start,\n"
            "0,simbot_0,wander_without_puck,\n50,simbot_0,approach_source,\n"
            "60,simbot_0,pick_up,\n70,simbot_0,approach_nest,\n100,simbot_0,deposit,\n"
            "103,simbot_0,wander_without_puck,\n200,simbot_0,approach_source,\n"
            "210,simbot_0,pick_up,\n220,simbot_0,approach_nest,\n250,simbot_0,deposit,\n"
            "253,simbot_0,wander_without_puck,\n300,simbot_0,experiment_end,\n");
  // SI: stopped at 60 s without finishing: short of the horizon, not averaged.
  Values early{1, 0, 1, 1, 0};
  MakeRun(root + "/si/run_1", "si", 3, "incomplete", &early);
  WriteFile(root + "/si/run_1/events.csv",
            "time_s,robot,event,detail\n0,simbot_0,experiment_start,\n"
            "0,simbot_0,wander_without_puck,\n60,simbot_0,experiment_end,\n");

  ProcessResult r = Forager({"report", root + "/hsi", root + "/si", "--out", root + "/rep",
                             "--horizon", "2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  auto s = ReadSummary(root + "/rep/summary.csv");
  EXPECT_EQ(s["total_time_min"]["hsi_n"], "1");
  EXPECT_DOUBLE_EQ(D(s["total_time_min"]["hsi_mean"]), 1.5);
  EXPECT_EQ(s["total_time_min"]["si_n"], "1");
  EXPECT_DOUBLE_EQ(D(s["total_time_min"]["si_mean"]), 2.0);
  EXPECT_DOUBLE_EQ(D(s["deposits_per_robot"]["si_mean"]), 1);
  EXPECT_NEAR(D(s["wandering_time_min"]["si_mean"]), 67.0 / 60, 1e-9);
  EXPECT_NEAR(D(s["active_time_min"]["si_mean"]), 53.0 / 60, 1e-9);
  EXPECT_NEAR(D(s["avg_time_per_deposit_min"]["si_mean"]), 100.0 / 60, 1e-9);
  const std::string md = ReadFile(root + "/rep/report.md");
  EXPECT_NE(md.find("`--horizon 2`"), std::string::npos) << md;
  EXPECT_NE(md.find("incomplete before the horizon (not averaged)"), std::string::npos) << md;
  const std::string runs = ReadFile(root + "/rep/runs.csv");
  EXPECT_NE(runs.find("si/run_0,models/thesis_si.xml,si,2,incomplete,yes,"), std::string::npos)
      << runs;
  EXPECT_NE(runs.find("si/run_1,models/thesis_si.xml,si,3,incomplete,no,"), std::string::npos)
      << runs;

  // Grouped, the table over the groups says so too.
  r = Forager({"report", root + "/hsi", root + "/si", "--out", root + "/rep_g", "--group-by",
               "scene", "--horizon", "2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string groups = ReadFile(root + "/rep_g/groups.md");
  EXPECT_NE(groups.find("--group-by scene --horizon 2`"), std::string::npos) << groups;
  EXPECT_NE(groups.find("over each run's first 2 minutes"), std::string::npos) << groups;

  // Without it the incomplete runs are not averaged; a horizon that is not a positive finite
  // number is refused.
  r = Forager({"report", root + "/hsi", root + "/si", "--out", root + "/rep0"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(ReadSummary(root + "/rep0/summary.csv")["total_time_min"]["si_n"], "0");
  for (const char* bad : {"0", "-5", "nan", "inf"}) {
    r = Forager({"report", root + "/hsi", "--out", root + "/rep_bad", "--horizon", bad});
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << Describe(r);
    EXPECT_NE(r.err.find("--horizon"), std::string::npos) << r.err;
  }
}

TEST(ReportBadInputTest, NoRunsOrNoDirectoryExitsTwoNamingIt) {
  std::string root = MakeTempDir("report_bad");
  fs::create_directories(root + "/nothing/here");
  ProcessResult r = Forager({"report", root + "/nothing"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find(root + "/nothing: no run.json"), std::string::npos) << r.err;
  r = Forager({"report", root + "/absent"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find(root + "/absent"), std::string::npos) << r.err;
  r = Forager({"report", root, "--reference", "vrep"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
}

// ---- --group-by: one report per group, a table and line plots over the groups ----------------

// A run of a swarm of `robots` robots and `beacons` beacons under `perception`, as run.json
// writes them.
json Swarm(int robots, int beacons, const std::string& perception, const std::string& commit) {
  json r = json::array(), b = json::array();
  for (int i = 0; i < robots; ++i) r.push_back({{"name", "simbot_" + std::to_string(i)}});
  for (int i = 0; i < beacons; ++i) b.push_back({{"name", "beacon_" + std::to_string(i)}});
  return {{"scene", "scale_" + std::to_string(robots) + ".xml"},
          {"perception", perception},
          {"settings", {{"profile", "simbot"}, {"robots", r}, {"beacons", b},
                        {"pucks_total", robots * 2}}},
          {"provenance", {{"git_commit", commit}, {"git_dirty", false}}}};
}

TEST(ReportGroupByTest, OneReportPerGroupAndLinePlotsAgainstTheFirstKey) {
  const std::string root = MakeTempDir("report_group");
  const json g2 = Swarm(2, 2, "geometric", "abc"), g4 = Swarm(4, 2, "geometric", "abc"),
             r2 = Swarm(2, 2, "rendered", "abc");
  Values h10{10, 5, 2, 1, 9}, h20{20, 5, 4, 2, 18}, s30{30, 5, 6, 3, 27}, s50{50, 5, 10, 5, 45},
      h40{40, 5, 8, 4, 36}, s60{60, 5, 12, 6, 54}, s80{80, 5, 16, 8, 72}, h12{12, 5, 2, 1, 11};
  MakeRun(root + "/a/hsi/run_0", "hsi", 1, "complete", &h10, true, g2);
  MakeRun(root + "/a/hsi/run_1", "hsi", 2, "complete", &h20, true, g2);
  MakeRun(root + "/a/si/run_0", "si", 1, "complete", &s30, true, g2);
  MakeRun(root + "/a/si/run_1", "si", 2, "complete", &s50, true, g2);
  MakeRun(root + "/b/hsi/run_0", "hsi", 1, "complete", &h40, true, g4);
  MakeRun(root + "/b/si/run_0", "si", 1, "complete", &s60, true, g4);
  MakeRun(root + "/b/si/run_1", "si", 2, "complete", &s80, true, g4);
  MakeRun(root + "/c/hsi/run_0", "hsi", 1, "complete", &h12, true, r2);
  fs::create_directories(root + "/c/broken");
  WriteFile(root + "/c/broken/run.json", "{ not json");

  ProcessResult r = Forager({"report", root + "/a", root + "/b", root + "/c", "--group-by",
                             "robots,perception", "--out", root + "/rep"},
                            {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("8 runs found in 3 groups by robots,perception; 1 corrupt"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("broken/run.json"), std::string::npos) << r.err;

  // Each group is a full report of its own runs.
  auto a = ReadSummary(root + "/rep/robots=2_perception=geometric/summary.csv");
  EXPECT_EQ(a["total_time_min"]["hsi_n"], "2");
  EXPECT_DOUBLE_EQ(D(a["total_time_min"]["hsi_mean"]), 15);
  EXPECT_DOUBLE_EQ(D(a["total_time_min"]["si_mean"]), 40);
  auto b = ReadSummary(root + "/rep/robots=4_perception=geometric/summary.csv");
  EXPECT_EQ(b["total_time_min"]["hsi_n"], "1");
  EXPECT_DOUBLE_EQ(D(b["total_time_min"]["si_mean"]), 70);
  auto c = ReadSummary(root + "/rep/robots=2_perception=rendered/summary.csv");
  EXPECT_EQ(c["total_time_min"]["si_n"], "0");
  EXPECT_NE(ReadFile(root + "/rep/robots=4_perception=geometric/report.md")
                .find("The runs of the group **robots=4, perception=geometric**"),
            std::string::npos);

  // The table over the groups, numbers before words, each value's group in order.
  const std::string csv = ReadFile(root + "/rep/groups.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "robots,perception,metric,unit,hsi_n,hsi_mean,hsi_sd,si_n,si_mean,si_sd,"
            "ratio_hsi_si,report");
  const size_t first = csv.find("2,geometric,total_time_min,min,2,15,7.07106781187,2,40,"
                                "14.1421356237,0.375,robots=2_perception=geometric\n");
  const size_t second = csv.find("2,rendered,total_time_min,min,1,12,,0,,,,");
  const size_t third = csv.find("4,geometric,total_time_min,min,1,40,,2,70,14.1421356237,");
  EXPECT_NE(first, std::string::npos) << csv;
  EXPECT_NE(third, std::string::npos) << csv;
  EXPECT_LT(first, second);
  EXPECT_LT(second, third);
  const std::string md = ReadFile(root + "/rep/groups.md");
  EXPECT_NE(md.find("| 4 | geometric | 40.000 ± – (n=1) | 70.000 ± 14.142 (n=2) | 0.571 | 1, 2 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("1 corrupt run.json file left out"), std::string::npos) << md;

  // The line plot: one line per approach and perception, x the robots, error bars the sd.
  const std::string gp = ReadFile(root + "/rep/plots/total_time_min.gp");
  EXPECT_NE(gp.find("2 15 7.07106781187 2\n4 40 0 1\nEOD"), std::string::npos) << gp;
  EXPECT_NE(gp.find("2 40 14.1421356237 2\n4 70 14.1421356237 2\nEOD"), std::string::npos)
      << gp;
  EXPECT_NE(gp.find("2 12 0 1\nEOD"), std::string::npos) << gp;
  EXPECT_NE(gp.find("with yerrorlines"), std::string::npos);
  EXPECT_NE(gp.find("title \"With HSI, perception=rendered\""), std::string::npos) << gp;
  EXPECT_EQ(gp.find("Without HSI, perception=rendered"), std::string::npos)
      << "no line for an approach without runs";
  EXPECT_NE(gp.find("set xlabel \"robots\""), std::string::npos);

  // A first key of words: one category each along x, in order (perception alone would mix
  // the 2- and 4-robot runs, refused as any mix is).
  r = Forager({"report", root + "/a", root + "/b", root + "/c", "--group-by", "perception",
               "--out", root + "/rep3"},
              {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("in the group perception=geometric, the hsi runs differ in "
                       "settings.pucks_total"),
            std::string::npos)
      << r.err;
  r = Forager({"report", root + "/a", root + "/b", root + "/c", "--group-by", "perception,robots",
               "--out", root + "/rep3"},
              {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string words = ReadFile(root + "/rep3/plots/total_time_min.gp");
  EXPECT_NE(words.find("set xtics (\"geometric\" 1, \"rendered\" 2)"), std::string::npos) << words;
  EXPECT_EQ(words.find("logscale"), std::string::npos) << words;
  EXPECT_NE(words.find("1 15 7.07106781187 2\n2 12 0 1\nEOD"), std::string::npos) << words;
  EXPECT_NE(words.find("title \"With HSI, robots=2\""), std::string::npos) << words;

  // A key with one value in every group names no line: the plot's title states it once.
  r = Forager({"report", root + "/a", root + "/b", root + "/c", "--group-by",
               "robots,perception,profile", "--out", root + "/rep4"},
              {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string same = ReadFile(root + "/rep4/plots/total_time_min.gp");
  EXPECT_NE(same.find("title \"With HSI, perception=rendered\""), std::string::npos) << same;
  EXPECT_EQ(same.find(", profile="), std::string::npos) << same;
  EXPECT_NE(same.find("(mean and sd over runs)\\nprofile=simbot in every line\""),
            std::string::npos)
      << same;

  if (RunProcess({"/bin/sh", "-c", "command -v gnuplot"}, 10).exit_code == 0) {
    r = Forager({"report", root + "/a", root + "/b", "--group-by", "robots", "--out",
                 root + "/rep2"});
    ASSERT_EQ(r.exit_code, 0) << Describe(r);
    EXPECT_EQ(ReadFile(root + "/rep2/plots/total_time_min.png").substr(1, 3), "PNG")
        << ReadFile(root + "/rep2/plots/gnuplot.log");
    EXPECT_TRUE(fs::exists(root + "/rep2/robots=4/plots/total_time_min.png")) << "box plots too";
  }
}

TEST(ReportGroupByTest, BeaconContactsSplitsRunsAndRunsBeforeTheKeyHadAll) {
  // Runs that predate settings.beacon_contacts had beacons that touch everything.
  const std::string root = MakeTempDir("report_group_contacts");
  const json before = Swarm(2, 2, "geometric", "abc");
  json walls = before;
  walls["settings"]["beacon_contacts"] = "walls";
  json all = before;
  all["settings"]["beacon_contacts"] = "all";
  Values h10{10, 5, 2, 1, 9}, h20{20, 5, 4, 2, 18}, h30{30, 5, 6, 3, 27}, s40{40, 5, 8, 4, 36};
  MakeRun(root + "/old/hsi/run_0", "hsi", 1, "complete", &h10, true, before);
  MakeRun(root + "/old/si/run_0", "si", 1, "complete", &s40, true, before);
  MakeRun(root + "/all/hsi/run_0", "hsi", 2, "complete", &h20, true, all);
  MakeRun(root + "/walls/hsi/run_0", "hsi", 1, "complete", &h30, true, walls);
  ProcessResult r = Forager({"report", root + "/old", root + "/all", root + "/walls",
                             "--group-by", "beacon_contacts", "--pool", "--out", root + "/rep"},
                            {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("4 runs found in 2 groups by beacon_contacts"), std::string::npos) << r.out;
  auto a = ReadSummary(root + "/rep/beacon_contacts=all/summary.csv");
  EXPECT_EQ(a["total_time_min"]["hsi_n"], "2");
  EXPECT_DOUBLE_EQ(D(a["total_time_min"]["hsi_mean"]), 15);
  auto w = ReadSummary(root + "/rep/beacon_contacts=walls/summary.csv");
  EXPECT_EQ(w["total_time_min"]["hsi_n"], "1");
  EXPECT_DOUBLE_EQ(D(w["total_time_min"]["hsi_mean"]), 30);
  EXPECT_EQ(w["total_time_min"]["si_n"], "0");
  // Names with underscores are drawn as written: gnuplot's enhanced text would make
  // "beacon_contacts" a subscript.
  const std::string gp = ReadFile(root + "/rep/plots/total_time_min.gp");
  EXPECT_NE(gp.find("set xlabel \"beacon_contacts\""), std::string::npos) << gp;
  // Two lines (HSI and SI, against beacon_contacts), their key below the plot: 600 + 2 x 20
  // pixels high.
  EXPECT_NE(gp.find("pngcairo size 800,640 noenhanced"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set key below"), std::string::npos) << gp;
  EXPECT_EQ(gp.find(" enhanced"), std::string::npos) << gp;
  const std::string box = ReadFile(root + "/rep/beacon_contacts=walls/plots/total_time_min.gp");
  EXPECT_NE(box.find("noenhanced"), std::string::npos) << box;
  EXPECT_EQ(box.find(" enhanced"), std::string::npos) << box;
}

TEST(ReportGroupByTest, OperatorSplitsRunsByTheParameterFilesName) {
  // The configuration keeps only "scripted" of "scripted:FILE" (and the file's SHA-256), so
  // the facet is what tells the operators' runs apart by name.
  const std::string root = MakeTempDir("report_group_operator");
  const json swarm = Swarm(2, 2, "geometric", "abc");
  auto with = [&](const std::string& op, const std::string& sha) {
    json j = swarm;
    j["operator"] = op;
    if (!sha.empty()) {
      j["provenance"]["files"] =
          json::array({{{"role", "operator"}, {"path", "x"}, {"sha256", sha}}});
    }
    return j;
  };
  Values h10{10, 5, 2, 1, 9}, h20{20, 5, 4, 2, 18}, h30{30, 5, 6, 3, 27};
  MakeRun(root + "/default/hsi/run_0", "hsi", 1, "complete", &h10, true, with("scripted", ""));
  MakeRun(root + "/crowd/hsi/run_0", "hsi", 1, "complete", &h20, true,
          with("scripted:models/operator/crowd.json", "aa"));
  MakeRun(root + "/crowd/hsi/run_1", "hsi", 2, "complete", &h30, true,
          with("scripted:/elsewhere/crowd.json", "aa"));
  ProcessResult r = Forager({"report", root + "/default", root + "/crowd", "--group-by", "operator",
                             "--out", root + "/rep"},
                            {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("3 runs found in 2 groups by operator"), std::string::npos) << r.out;
  auto d = ReadSummary(root + "/rep/operator=scripted/summary.csv");
  EXPECT_EQ(d["total_time_min"]["hsi_n"], "1");
  auto c = ReadSummary(root + "/rep/operator=scripted_crowd/summary.csv");
  EXPECT_EQ(c["total_time_min"]["hsi_n"], "2");
  EXPECT_DOUBLE_EQ(D(c["total_time_min"]["hsi_mean"]), 25);
  // Two files of one name but different contents in one group are a mix, refused by name.
  MakeRun(root + "/crowd/hsi/run_2", "hsi", 3, "complete", &h30, true,
          with("scripted:crowd.json", "bb"));
  r = Forager({"report", root + "/default", root + "/crowd", "--group-by", "operator", "--out",
               root + "/rep2"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("in the group operator=scripted:crowd, the hsi runs differ in "
                       "provenance.sha256.operator"),
            std::string::npos)
      << r.err;
}

// An SI run with its beacons out of play had no operator acting in it: under --group-by
// operator it is the SI control of every operator's group, where an SI run that recorded no
// beacons_in_play (made while SI drove the beacons) stays in its own operator's group.
TEST(ReportGroupByTest, SiRunsWithoutBeaconsInPlayAreTheControlOfEveryOperator) {
  const std::string root = MakeTempDir("report_group_operator_free");
  const json swarm = Swarm(2, 2, "geometric", "abc");
  auto with = [&](const std::string& op, bool parked) {
    json j = swarm;
    j["operator"] = op;
    if (parked) j["settings"]["beacons_in_play"] = false;
    return j;
  };
  Values h10{10, 5, 2, 1, 9}, h20{20, 5, 4, 2, 18}, s40{40, 5, 8, 4, 36}, s60{60, 5, 12, 6, 54},
      s80{80, 5, 16, 8, 72};
  MakeRun(root + "/default/hsi/run_0", "hsi", 1, "complete", &h10, true, with("scripted", false));
  MakeRun(root + "/crowd/hsi/run_0", "hsi", 1, "complete", &h20, true,
          with("scripted:models/operator/crowd.json", false));
  MakeRun(root + "/default/si/run_0", "si", 1, "complete", &s40, true, with("scripted", true));
  MakeRun(root + "/default/si/run_1", "si", 2, "complete", &s60, true, with("scripted", true));
  ProcessResult r = Forager({"report", root + "/default", root + "/crowd", "--group-by", "operator",
                             "--out", root + "/rep"},
                            {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("4 runs found in 2 groups by operator"), std::string::npos) << r.out;
  for (const char* group : {"operator=scripted", "operator=scripted_crowd"}) {
    auto g = ReadSummary(root + "/rep/" + group + "/summary.csv");
    EXPECT_EQ(g["total_time_min"]["si_n"], "2") << group;
    EXPECT_DOUBLE_EQ(D(g["total_time_min"]["si_mean"]), 50) << group;
  }
  EXPECT_NE(ReadFile(root + "/rep/groups.md").find("2 such runs, counted in 4 group places"),
            std::string::npos);
  // Without the key (SI runs made while SI drove the beacons): the operator's group only.
  MakeRun(root + "/old/si/run_0", "si", 3, "complete", &s80, true, with("scripted", false));
  r = Forager({"report", root + "/old", root + "/crowd", "--group-by", "operator", "--out",
               root + "/rep_old"},
              {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(ReadSummary(root + "/rep_old/operator=scripted/summary.csv")["total_time_min"]["si_n"],
            "1");
  EXPECT_EQ(
      ReadSummary(root + "/rep_old/operator=scripted_crowd/summary.csv")["total_time_min"]["si_n"],
      "0");
  // With only SI runs no operator has a group: they keep their own.
  r = Forager({"report", root + "/default/si", "--group-by", "operator", "--out", root + "/rep_si"},
              {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(ReadSummary(root + "/rep_si/operator=scripted/summary.csv")["total_time_min"]["si_n"],
            "2");
}

// --group-by priorities labels each run by its robots' priority lists (the generator's split,
// round-robin and same come out as three labels, the same at every swarm size), and an SI run
// with its beacons out of play is the SI control of every priority lists' group.
TEST(ReportGroupByTest, PriorityListsAreAGroupKeyWithTheSiRunsShared) {
  const std::string root = MakeTempDir("report_group_priorities");
  const auto with = [](const std::vector<std::vector<std::string>>& lists, bool parked) {
    json j = Swarm(static_cast<int>(lists.size()), 2, "geometric", "abc");
    for (size_t i = 0; i < lists.size(); ++i) j["settings"]["robots"][i]["priorities"] = lists[i];
    if (parked) j["settings"]["beacons_in_play"] = false;
    return j;
  };
  const std::vector<std::string> gc{"green", "cyan"}, cg{"cyan", "green"};
  const json split = with({gc, gc, cg, cg}, false), round_robin = with({gc, cg, gc, cg}, false),
             same = with({gc, gc, gc, gc}, false);
  Values h10{10, 5, 2, 1, 9}, h20{20, 5, 4, 2, 18}, h30{30, 5, 6, 3, 27}, s40{40, 5, 8, 4, 36},
      s60{60, 5, 12, 6, 54};
  MakeRun(root + "/split/hsi/run_0", "hsi", 1, "complete", &h10, true, split);
  MakeRun(root + "/rr/hsi/run_0", "hsi", 1, "complete", &h20, true, round_robin);
  MakeRun(root + "/same/hsi/run_0", "hsi", 1, "complete", &h30, true, same);
  MakeRun(root + "/split/si/run_0", "si", 1, "complete", &s40, true, with({gc, gc, cg, cg}, true));
  MakeRun(root + "/split/si/run_1", "si", 2, "complete", &s60, true, with({gc, gc, cg, cg}, true));
  ProcessResult r = Forager({"report", root + "/split", root + "/rr", root + "/same", "--group-by",
                             "robots,priorities", "--out", root + "/rep"},
                            {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("5 runs found in 3 groups by robots,priorities"), std::string::npos)
      << r.out;
  const std::string md = ReadFile(root + "/rep/groups.md");
  for (const char* label : {"| green>cyan 1/2, cyan>green 1/2 |",
                            "| (green>cyan, cyan>green) repeated |", "| green>cyan all |"}) {
    EXPECT_NE(md.find(label), std::string::npos) << label << "\n" << md;
  }
  EXPECT_NE(md.find("2 such runs, counted in 6 group places"), std::string::npos) << md;
  int groups = 0;
  for (const auto& e : fs::directory_iterator(root + "/rep")) {
    if (!e.is_directory() || e.path().filename() == "plots") continue;
    ++groups;
    auto g = ReadSummary(e.path().string() + "/summary.csv");
    EXPECT_EQ(g["total_time_min"]["hsi_n"], "1") << e.path();
    EXPECT_EQ(g["total_time_min"]["si_n"], "2") << e.path();
    EXPECT_DOUBLE_EQ(D(g["total_time_min"]["si_mean"]), 50) << e.path();
  }
  EXPECT_EQ(groups, 3);
  // The HSI runs of two priority lists are two experiments: pooled under robots alone they are
  // refused by name.
  r = Forager({"report", root + "/split/hsi", root + "/same/hsi", "--group-by", "robots", "--out",
               root + "/rep_mixed"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("settings.robots"), std::string::npos) << r.err;
}

// --group-by sighting labels a run by its sighting ranges in the key's order (a geom takes the
// first pattern it matches): from run.json's settings.camera.sighting, else (runs that predate
// it) from a --set of forager_camera_sighting, else from the scene file's key while the scene is
// the file the run read. The three ways to one list make one label; the same ranges in another
// order are another; a scene changed since leaves the run without one (absent).
TEST(ReportGroupByTest, SightingRangesAreAGroupKeyReadFromRunJsonOrTheScene) {
  const std::string root = MakeTempDir("report_group_sighting");
  const std::string scene = root + "/scene.xml", changed = root + "/changed.xml";
  // data before name, single quotes, over two lines: MJCF as a person may write it.
  WriteFile(scene,
            "<mujoco>\n  <custom>\n    <text data='nest_marker 1.5 beacon_*_marker 1.75'\n"
            "          name='forager_camera_sighting'/>\n  </custom>\n</mujoco>\n");
  WriteFile(changed, ReadFile(scene));
  std::string scene_sha, changed_sha, error;
  ASSERT_TRUE(Sha256File(scene, &scene_sha, &error)) << error;
  ASSERT_TRUE(Sha256File(changed, &changed_sha, &error)) << error;
  WriteFile(changed, "<mujoco/>\n");
  const auto base = [] { return Swarm(2, 2, "geometric", "abc"); };
  const auto ranges = [](const std::vector<std::pair<std::string, double>>& list) {
    json a = json::array();
    for (const auto& [pattern, range] : list)
      a.push_back({{"pattern", pattern}, {"range_m", range}});
    return a;
  };
  json recorded = base(), set = base(), from_scene = base(), stale = base(), none = base(),
       reversed = base();
  recorded["settings"]["camera"]["sighting"] =
      ranges({{"nest_marker", 1.5}, {"beacon_*_marker", 1.75}});
  reversed["settings"]["camera"]["sighting"] =
      ranges({{"beacon_*_marker", 1.75}, {"nest_marker", 1.5}});
  set["settings"]["scene_set"]["forager_camera_sighting"] = "nest_marker 1.50 beacon_*_marker 1.75";
  from_scene["provenance"]["files"] = {{{"role", "scene"}, {"path", scene}, {"sha256", scene_sha}}};
  stale["provenance"]["files"] = {{{"role", "scene"}, {"path", changed}, {"sha256", changed_sha}}};
  none["settings"]["camera"]["sighting"] = json::array();
  Values h10{10, 5, 2, 1, 9}, h20{20, 5, 4, 2, 18}, h30{30, 5, 6, 3, 27}, h40{40, 5, 8, 4, 36},
      h50{50, 5, 10, 5, 50}, h60{60, 5, 12, 6, 54};
  MakeRun(root + "/runs/run_0", "hsi", 1, "complete", &h10, true, recorded);
  MakeRun(root + "/runs/run_1", "hsi", 2, "complete", &h20, true, set);
  MakeRun(root + "/runs/run_2", "hsi", 3, "complete", &h30, true, from_scene);
  MakeRun(root + "/runs/run_3", "hsi", 4, "complete", &h40, true, stale);
  MakeRun(root + "/runs/run_4", "hsi", 5, "complete", &h50, true, none);
  MakeRun(root + "/runs/run_5", "hsi", 6, "complete", &h60, true, reversed);
  ProcessResult r = Forager(
      {"report", root + "/runs", "--group-by", "sighting", "--pool", "--out", root + "/rep"},
      {"FORAGER_GNUPLOT=/nonexistent/gnuplot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("6 runs found in 4 groups by sighting"), std::string::npos) << r.out;
  const std::string md = ReadFile(root + "/rep/groups.md");
  for (const char* label :
       {"| nest_marker 1.5, beacon_*_marker 1.75 |", "| beacon_*_marker 1.75, nest_marker 1.5 |",
        "| none |", "| absent |"}) {
    EXPECT_NE(md.find(label), std::string::npos) << label << "\n" << md;
  }
  const std::map<std::string, std::pair<std::string, double>> expected = {
      {"sighting=nest_marker_1.5__beacon___marker_1.75", {"3", 20}},
      {"sighting=beacon___marker_1.75__nest_marker_1.5", {"1", 60}},
      {"sighting=none", {"1", 50}},
      {"sighting=absent", {"1", 40}},  // the stale scene
  };
  for (const auto& [folder, n_mean] : expected) {
    ASSERT_TRUE(fs::exists(root + "/rep/" + folder + "/summary.csv")) << folder;
    const auto g = ReadSummary(root + "/rep/" + folder + "/summary.csv");
    EXPECT_EQ(g.at("total_time_min").at("hsi_n"), n_mean.first) << folder;
    EXPECT_DOUBLE_EQ(D(g.at("total_time_min").at("hsi_mean")), n_mean.second) << folder;
  }
}

TEST(ReportGroupByTest, UnknownKeysAndMixedGroupsAreRefusedByName) {
  const std::string root = MakeTempDir("report_group_bad");
  Values v{10, 5, 2, 1, 9};
  MakeRun(root + "/x/run_0", "hsi", 1, "complete", &v, true, Swarm(2, 2, "geometric", "abc"));
  MakeRun(root + "/x/run_1", "hsi", 2, "complete", &v, true, Swarm(2, 2, "geometric", "def"));
  MakeRun(root + "/x/run_2", "hsi", 3, "complete", &v, true, Swarm(4, 2, "geometric", "abc"));
  ProcessResult r = Forager({"report", root + "/x", "--group-by", "robots,arena_side"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("no run has 'arena_side'"), std::string::npos) << r.err;
  r = Forager({"report", root + "/x", "--group-by", "approach"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  r = Forager({"report", root + "/x", "--group-by", "robots,,beacons"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  // Two commits among the 2-robot runs: refused naming the group, unless --pool.
  r = Forager({"report", root + "/x", "--group-by", "robots", "--out", root + "/rep"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("in the group robots=2, the hsi runs differ in provenance.git_commit"),
            std::string::npos)
      << r.err;
  r = Forager({"report", root + "/x", "--group-by", "pucks_total", "--pool", "--out",
               root + "/rep"});
  EXPECT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_TRUE(fs::exists(root + "/rep/pucks_total=4/summary.csv"));
  EXPECT_TRUE(fs::exists(root + "/rep/pucks_total=8/summary.csv"));
}

}  // namespace
}  // namespace forager
