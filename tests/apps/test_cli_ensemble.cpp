// `fbsched ensemble` end to end (issue 16): its summary against realisations run by hand with `simulate`
// and `metrics`, independence from threads and MPI ranks, a comparison of a configuration with itself and
// with a worse one, kill and resume, and its refusals.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "apps/cli_run.hpp"
#include "common/db_rows.hpp"
#include "common/files.hpp"
#include "common/scratch.hpp"

using fbsched::test::run;
using nlohmann::json;

namespace {

using fbsched::test::slurp;

json summary_of(const std::string& dir) {
  return json::parse(slurp(dir + "/summary.json"));
}

const std::string kShort = " --nights 3 --nside 32 --quiet";

}  // namespace

TEST(CliEnsemble, SummaryMeanIsTheMeanOfSimulateRunsAndThreadsDoNotMatter) {
  const std::string d1 = fbsched::test::scratch("ens_t1"), d2 = fbsched::test::scratch("ens_t2");
  auto r = run("ensemble --out " + d1 + " --seeds 4,9 --threads 1 --keep-db" + kShort);
  ASSERT_EQ(r.status, 0) << r.out;
  r = run("ensemble --out " + d2 + " --seeds 4,9 --threads 2" + kShort);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(slurp(d1 + "/summary.json"), slurp(d2 + "/summary.json"));
  EXPECT_EQ(slurp(d1 + "/realisations.csv"), slurp(d2 + "/realisations.csv"));
  EXPECT_TRUE(std::filesystem::exists(d1 + "/db/A_seed4.db"));
  EXPECT_FALSE(std::filesystem::exists(d2 + "/db/A_seed4.db"));  // without --keep-db
  // The same two surveys by hand: the databases are the same and the mean is the mean of their metrics.
  std::vector<json> m;
  for (const char* seed : {"4", "9"}) {
    const std::string db = fbsched::test::scratch(std::string("by_hand_") + seed + ".db");
    ASSERT_EQ(run("simulate --nights 3 --quiet --seed " + std::string(seed) + " --out " + db).status, 0);
    EXPECT_EQ(slurp(db).size(), slurp(d1 + "/db/A_seed" + seed + ".db").size());
    const auto j = run("metrics --nside 32 --json " + db);
    ASSERT_EQ(j.status, 0) << j.out;
    m.push_back(json::parse(j.out));
  }
  const json s = summary_of(d1);
  EXPECT_EQ(s["realisations"], 2);
  EXPECT_EQ(s["seeds"], json::array({4, 9}));
  EXPECT_EQ(s["method"], "student_t");
  auto both = [&](auto get) { return 0.5 * (get(m[0]) + get(m[1])); };
  EXPECT_NEAR(s["figures"]["open_shutter_fraction"]["mean"].get<double>(),
              both([](const json& j) { return j["open_shutter_fraction"].get<double>(); }), 1e-12);
  EXPECT_NEAR(s["figures"]["visits"]["mean"].get<double>(),
              both([](const json& j) { return j["visits"].get<double>(); }), 1e-9);
  EXPECT_NEAR(s["figures"]["regions.WFD.r.coadd_median"]["mean"].get<double>(),
              both([](const json& j) { return j["regions"]["WFD"]["r"]["coadd_median"].get<double>(); }),
              1e-9);
  const double a = m[0]["visits"].get<double>(), b = m[1]["visits"].get<double>();
  EXPECT_NEAR(s["figures"]["visits"]["std"].get<double>(), std::abs(a - b) / std::sqrt(2.0), 1e-9);
  const auto& ci = s["figures"]["visits"]["ci95"];
  EXPECT_LT(ci[0].get<double>(), s["figures"]["visits"]["mean"].get<double>());
  EXPECT_GT(ci[1].get<double>(), s["figures"]["visits"]["mean"].get<double>());
}

// Three realisations on two threads: a thread that finishes a night goes on with another realisation up to a
// night ahead of the slowest (no barrier each night), so the realisations run out of step; each is still
// the survey it is alone.
TEST(CliEnsemble, RealisationsOutOfStepAreTheSurveysTheyAreAlone) {
  const std::string d1 = fbsched::test::scratch("ens_step1"), d2 = fbsched::test::scratch("ens_step2");
  const std::string args = " --seeds 3,5,8 --nights 6 --nside 32 --keep-db --quiet";
  auto r = run("ensemble --out " + d1 + " --threads 1" + args);
  ASSERT_EQ(r.status, 0) << r.out;
  r = run("ensemble --out " + d2 + " --threads 2" + args);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(slurp(d1 + "/realisations.csv"), slurp(d2 + "/realisations.csv"));
  for (const char* seed : {"3", "5", "8"}) {
    const std::string db = std::string("/db/A_seed") + seed + ".db";
    EXPECT_EQ(fbsched::test::rows(
                  d1 + db, "SELECT count(*), sum(observationStartMJD), sum(fieldRA) FROM observations"),
              fbsched::test::rows(
                  d2 + db, "SELECT count(*), sum(observationStartMJD), sum(fieldRA) FROM observations"))
        << seed;
  }
}

TEST(CliEnsemble, MpiRanksGiveTheSameSummary) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not found";
  const std::string d1 = fbsched::test::scratch("ens_r1"), d2 = fbsched::test::scratch("ens_r2");
  ASSERT_EQ(run("ensemble --out " + d1 + " --seeds 1..3 --threads 1" + kShort).status, 0);
  const std::string cmd = "mpirun --allow-run-as-root --oversubscribe -np 2 " + std::string(FBSCHED_CLI) +
                          " ensemble --out " + d2 + " --seeds 1..3 --threads 1" + kShort +
                          " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(slurp(d1 + "/summary.json"), slurp(d2 + "/summary.json"));
}

TEST(CliEnsemble, ItselfDiffersByZeroAndAStricterAirmassLimitIsFlagged) {
  const std::string same = fbsched::test::scratch("ens_same"), worse = fbsched::test::scratch("ens_worse");
  const std::string a = fbsched::test::write_temp("a.yaml", "scheduler:\n  airmass_max: 1.5\n");
  const std::string b = fbsched::test::write_temp("b.yaml", "scheduler:\n  airmass_max: 1.15\n");
  auto r = run("ensemble --config " + a + " --compare " + a + " --out " + same + " --seeds 1..3" + kShort);
  ASSERT_EQ(r.status, 0) << r.out;
  const json s = summary_of(same);
  int figures = 0;
  for (auto it = s["compare"].begin(); it != s["compare"].end(); ++it) {
    if (it.value()["n"].get<int>() == 0) continue;
    ++figures;
    EXPECT_EQ(it.value()["diff_mean"].get<double>(), 0.0) << it.key();
    EXPECT_FALSE(it.value()["significant"].get<bool>()) << it.key();
  }
  EXPECT_GT(figures, 50);
  r = run("ensemble --config " + a + " --compare " + b + " --out " + worse + " --seeds 1..3" + kShort);
  ASSERT_EQ(r.status, 0) << r.out;
  const json w = summary_of(worse);
  const json& am = w["compare"]["median_airmass"];
  // Its interval excludes 0 (B observes nearer the zenith); over 3 seeds and ~190 figures the
  // false-discovery-rate correction does not call it significant (its q-value is above 0.05).
  EXPECT_TRUE(am["significant_uncorrected"].get<bool>()) << am.dump();
  EXPECT_LT(am["ci95"][1].get<double>(), 0.0) << am.dump();
  EXPECT_LT(am["p_value"].get<double>(), 0.05) << am.dump();
  EXPECT_GE(am["q_value"].get<double>(), am["p_value"].get<double>()) << am.dump();
  EXPECT_EQ(am["significant"].get<bool>(), am["q_value"].get<double>() <= 0.05) << am.dump();
  EXPECT_EQ(w["comparison_correction"]["method"], "benjamini_hochberg");
  EXPECT_EQ(w["configurations"]["B"]["config"], b);
  // Its report: the table with B - A, p and q (the airmass row shaded: significant before the correction).
  const std::string rep = fbsched::test::scratch("ens_report");
  r = run("report --ensemble " + worse + " --out " + rep);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string html = slurp(rep + "/index.html");
  EXPECT_NE(html.find("<th>B - A</th>"), std::string::npos);
  EXPECT_NE(html.find("<th>q</th>"), std::string::npos);
  EXPECT_TRUE(html.find("class=\"sigu\"") != std::string::npos ||
              html.find("class=\"sig\"") != std::string::npos);
  // A short ensemble is not set beside the paper's ten-year values (issue 28): no paper column, and a word.
  EXPECT_EQ(html.find("<th>paper"), std::string::npos);
  EXPECT_NE(html.find("so they are not shown beside it"), std::string::npos);
  EXPECT_NE(html.find("overflow-x:auto"), std::string::npos);  // the wide table scrolls within the page
  for (const char* png : {"depth_intervals.png", "depth_differences.png", "dist_open_shutter_fraction.png",
                          "dist_regions_WFD_pair_fraction_median.png"}) {
    EXPECT_GT(std::filesystem::file_size(rep + "/" + png), 2000u) << png;
    EXPECT_NE(html.find(png), std::string::npos) << png;
  }
}

TEST(CliEnsemble, KilledAndResumedGivesTheSameSummary) {
  const std::string whole = fbsched::test::scratch("ens_whole"),
                    killed = fbsched::test::scratch("ens_killed");
  ASSERT_EQ(run("ensemble --out " + whole + " --seeds 1..2 --nights 4 --nside 32 --quiet").status, 0);
  // Killed while the nights run (after the first night's databases are in place).
  const pid_t pid = fork();
  if (pid == 0) {
    execl(FBSCHED_CLI, FBSCHED_CLI, "ensemble", "--out", killed.c_str(), "--seeds", "1..2", "--nights", "4",
          "--nside", "32", "--quiet", "--threads", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 600 && !std::filesystem::exists(killed + "/db/A_seed2.db"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_FALSE(std::filesystem::exists(killed + "/summary.json"));
  // The same command without --resume refuses to touch it; with --resume it finishes.
  auto r = run("ensemble --out " + killed + " --seeds 1..2 --nights 4 --nside 32 --quiet");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("give --resume"), std::string::npos) << r.out;
  r = run("ensemble --out " + killed + " --seeds 1..2 --nights 4 --nside 32 --resume");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(slurp(killed + "/summary.json"), slurp(whole + "/summary.json"));
  // Adding seeds keeps the finished ones.
  r = run("ensemble --out " + killed + " --seeds 1..3 --nights 4 --nside 32 --resume");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("A seed 1: finished before, kept"), std::string::npos) << r.out;
  EXPECT_EQ(summary_of(killed)["realisations"], 3);
  // Another length is another ensemble.
  r = run("ensemble --out " + killed + " --seeds 1..2 --nights 5 --nside 32 --resume");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("its nights was 4"), std::string::npos) << r.out;
}

TEST(CliEnsemble, ProgressAndTable) {
  const std::string d = fbsched::test::scratch("ens_progress");
  const auto r = run("ensemble --out " + d + " --realisations 2 --nights 2 --nside 32");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("night 2/2: 2 realisations running"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ETA"), std::string::npos);
  EXPECT_NE(r.out.find("A seed 2: "), std::string::npos);
  EXPECT_NE(r.out.find("regions.WFD.pair_fraction_median"), std::string::npos);
  EXPECT_NE(r.out.find("2 realisations (seeds [1,2]), student_t"), std::string::npos);
  // The default survey is the paper's kind: every realisation comparable.
  EXPECT_EQ(summary_of(d)["figures"]["paper_comparable"]["mean"].get<double>(), 1.0);
}

// An ensemble of config/baseline.yaml (another footprint, rolling) is not set beside the paper's values,
// whatever its length, and its report says why.
TEST(CliEnsemble, TheBaselinesEnsembleIsNotSetBesideThePaper) {
  const std::string d = fbsched::test::scratch("ens_baseline");
  auto r = run("--config " + std::string(FBSCHED_SOURCE_DIR) + "/config/baseline.yaml ensemble --out " + d +
               " --seeds 1..2 --nights 2 --nside 16 --quiet");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(summary_of(d)["figures"]["paper_comparable"]["mean"].get<double>(), 0.0);
  const std::string rep = fbsched::test::scratch("ens_baseline_report");
  r = run("report --ensemble " + d + " --out " + rep);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string html = slurp(rep + "/index.html");
  EXPECT_EQ(html.find("<th>paper"), std::string::npos);
  EXPECT_NE(html.find("describe an LSST survey of its own footprint"), std::string::npos);
  EXPECT_NE(html.find("of another footprint, are not drawn"), std::string::npos);
}

// Issue 23: a realisation record from another ensemble (another configuration) copied into a killed one is
// refused on --resume, never mixed into its summary.
TEST(CliEnsemble, ARecordFromAnotherEnsembleIsRefusedOnResume) {
  namespace fs = std::filesystem;
  const std::string dir = fbsched::test::scratch_dir();
  std::ofstream(dir + "/strict.yaml") << "scheduler: {airmass_max: 1.3}\n";
  ASSERT_EQ(run("ensemble --out " + dir + "/a --seeds 1..2 --nights 1 --nside 16 --quiet").status, 0);
  ASSERT_EQ(run("--config " + dir + "/strict.yaml ensemble --out " + dir +
                "/b --seeds 1..2 --nights 1 --nside 16 --quiet")
                .status,
            0);
  std::vector<fs::path> records;
  for (const auto& e : fs::directory_iterator(dir + "/a/realisations")) records.push_back(e.path());
  ASSERT_EQ(records.size(), 2u);
  const fs::path foreign = fs::path(dir) / "b" / "realisations" / records[1].filename();
  ASSERT_TRUE(fs::exists(foreign));
  fs::copy_file(foreign, records[1], fs::copy_options::overwrite_existing);
  const auto r = run("ensemble --out " + dir + "/a --seeds 1..2 --nights 1 --nside 16 --quiet --resume");
  EXPECT_NE(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("is the record of another ensemble"), std::string::npos) << r.out;
}
