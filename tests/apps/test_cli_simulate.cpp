// `fbsched simulate` and `fbsched explain` end to end: the OpSim database's columns and physical sanity,
// determinism, resume and kill/resume equivalence, overwrite and configuration guards, explain's JSON.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_run.hpp"
#include "common/db_rows.hpp"
#include "common/files.hpp"
#include "common/scratch.hpp"
#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/sky/depth.hpp"

namespace {

using fbsched::test::run;
using fbsched::test::write_temp;

std::string tmp(const std::string& name) {
  const std::string p = fbsched::test::scratch(name);
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(p + ext);
  return p;
}

using fbsched::test::rows;

std::vector<double> column(const std::string& db, const std::string& col) {
  std::vector<double> v;
  for (const auto& r : rows(db, "SELECT " + col + " FROM observations ORDER BY observationId"))
    v.push_back(std::stod(r));
  return v;
}

const char* kColumns[] = {"observationId",
                          "fieldRA",
                          "fieldDec",
                          "observationStartMJD",
                          "visitExposureTime",
                          "band",
                          "filter",
                          "rotSkyPos",
                          "numExposures",
                          "airmass",
                          "seeingFwhm500",
                          "seeingFwhmEff",
                          "seeingFwhmGeom",
                          "skyBrightness",
                          "night",
                          "slewTime",
                          "visitTime",
                          "slewDistance",
                          "fiveSigmaDepth",
                          "altitude",
                          "azimuth",
                          "paraAngle",
                          "cloud",
                          "moonAlt",
                          "sunAlt",
                          "moonAz",
                          "sunAz",
                          "moonRA",
                          "moonDec",
                          "sunRA",
                          "sunDec",
                          "moonDistance",
                          "solarElong",
                          "moonPhase",
                          "observationStartLST",
                          "cummTelAz",
                          "scheduler_note",
                          "target_name",
                          "observation_reason",
                          "science_program"};

TEST(CliSimulate, DatabaseHasEveryColumnAndSaneValues) {
  const std::string db = tmp("sane.db");
  const auto r = run("simulate --nights 2 --seed 3 --explain 3 --out " + db);
  ASSERT_EQ(r.status, 0) << r.out;
  // One name, one figure (issue 27): the summary's open-shutter fraction is the paper's, as the database
  // gives it and as `metrics` prints it.
  const auto osf_at = r.out.find("open-shutter fraction");
  ASSERT_NE(osf_at, std::string::npos) << r.out;
  const double summary_osf = std::stod(r.out.substr(osf_at + 22, 8));
  const double db_osf =
      std::stod(rows(db, "SELECT sum(visitExposureTime) / sum(slewTime + visitTime) FROM observations")[0]);
  EXPECT_NEAR(summary_osf, db_osf, 6e-4);
  const auto m = run("metrics --json " + db);
  ASSERT_EQ(m.status, 0) << m.out;
  EXPECT_NEAR(nlohmann::json::parse(m.out)["open_shutter_fraction"].get<double>(), db_osf, 1e-9);
  const auto cols = rows(db, "SELECT name FROM pragma_table_info('observations')");
  for (const char* c : kColumns) EXPECT_NE(std::find(cols.begin(), cols.end(), c), cols.end()) << c;
  const auto n = rows(db, "SELECT count(*) FROM observations");
  ASSERT_GT(std::stoi(n[0]), 500);
  for (double x : column(db, "airmass")) {
    EXPECT_GE(x, 1.0);
    EXPECT_LE(x, 1.0 / std::sin(20.0 * M_PI / 180) + 1e-9);
  }
  for (double a : column(db, "sunAlt")) EXPECT_LT(a, -11.9);  // no visit in daylight or bright twilight
  for (double s : column(db, "slewTime")) EXPECT_GE(s, 0.0);
  const auto mjd = column(db, "observationStartMJD"), vt = column(db, "visitTime");
  for (std::size_t i = 1; i < mjd.size(); ++i)
    EXPECT_GE(mjd[i], mjd[i - 1] + vt[i - 1] / 86400.0 - 1e-9) << i;
  EXPECT_EQ(rows(db, "SELECT count(*) FROM observations WHERE band != filter")[0], "0");
  // m5 agrees with the recorded sky, seeing, airmass, exposure and cloud through the depth formula, written
  // out here from REFERENCE.md section 4 (rubin_scheduler m5_flat_sed and its constants), not through the
  // project's own function or configuration.
  struct RefBand {
    double cm, dcm_inf, k_atm, m_dark;
  };
  const std::map<std::string, RefBand> ref = {
      {"u", {22.967681, 0.543325, 0.470116, 23.051983}}, {"g", {24.582309, 0.088310, 0.212949, 22.253839}},
      {"r", {24.602134, 0.043438, 0.126369, 21.197579}}, {"i", {24.541152, 0.027510, 0.095764, 20.462795}},
      {"z", {24.371077, 0.018530, 0.068417, 19.606305}}, {"y", {23.840175, 0.016283, 0.171009, 18.601512}}};
  const double cloud_mag_per_unit = 1.1;  // REFERENCE.md section 4: - 1.1 tau_cloud
  int checked = 0;
  for (const auto& line : rows(db,
                               "SELECT band, skyBrightness, seeingFwhmEff, airmass, cloud, fiveSigmaDepth, "
                               "visitExposureTime, numExposures FROM observations LIMIT 200")) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, '|');) f.push_back(x);
    const RefBand& b = ref.at(f[0]);
    const double sky = std::stod(f[1]), fwhm = std::stod(f[2]), x = std::stod(f[3]), cloud = std::stod(f[4]);
    const int nexp = std::stoi(f[7]);
    const double t = std::stod(f[6]) / nexp;  // one snap
    const double tscale = t / 30.0 * std::pow(10.0, -0.4 * (sky - b.m_dark));
    const double dcm = b.dcm_inf - 1.25 * std::log10(1.0 + (std::pow(10.0, 0.8 * b.dcm_inf) - 1.0) / tscale);
    double m5 = b.cm + dcm + 0.50 * (sky - 21.0) + 2.5 * std::log10(0.7 / fwhm) +
                1.25 * std::log10(t / 30.0) - b.k_atm * (x - 1.0) - cloud_mag_per_unit * cloud;
    if (nexp > 1) m5 = 1.25 * std::log10(nexp * std::pow(10.0, 0.8 * m5));
    EXPECT_NEAR(m5, std::stod(f[5]), 1e-6) << line;
    ++checked;
  }
  EXPECT_EQ(checked, 200);
  // Explanations: one per visit; explain gives the contract's JSON.
  EXPECT_EQ(rows(db, "SELECT count(*) FROM explanations")[0], n[0]);
  const auto e = run("explain " + db + " --visit 5 --json");
  ASSERT_EQ(e.status, 0) << e.out;
  const auto j = nlohmann::json::parse(e.out);
  EXPECT_EQ(j["visit"], 5);
  EXPECT_EQ(j["theta"].size(), 6u);  // one per default basis function
  EXPECT_EQ(j["chosen"]["phi"].size(), 6u);
  double cost = 0;
  for (int k = 0; k < 6; ++k) cost += j["theta"][k].get<double>() * j["chosen"]["phi"][k].get<double>();
  EXPECT_NEAR(j["chosen"]["cost"].get<double>(), cost, 1e-5);
  EXPECT_TRUE(j["chosen"]["cell"].is_number());
  EXPECT_TRUE(j["chosen"]["band"].is_string());
  EXPECT_LE(j["candidates"].size(), 3u);
  EXPECT_TRUE(j["excluded"].contains("airmass_horizon"));
  EXPECT_EQ(run("explain " + db + " --visit 999999").status, 1);
}

TEST(CliSimulate, SameSeedSameVisits) {
  const std::string a = tmp("a.db"), b = tmp("b.db"), c = tmp("c.db");
  ASSERT_EQ(run("simulate --nights 2 --seed 5 --quiet --out " + a).status, 0);
  ASSERT_EQ(run("simulate --nights 2 --seed 5 --quiet --out " + b).status, 0);
  ASSERT_EQ(run("simulate --nights 2 --seed 6 --quiet --out " + c).status, 0);
  const std::string q = "SELECT * FROM observations ORDER BY observationId";
  EXPECT_EQ(rows(a, q), rows(b, q));
  EXPECT_NE(rows(a, q), rows(c, q));
}

TEST(CliSimulate, ResumeEqualsAnUninterruptedRun) {
  const std::string part = tmp("part.db"), full = tmp("full.db");
  ASSERT_EQ(run("simulate --nights 3 --seed 2 --quiet --out " + part).status, 0);
  ASSERT_EQ(run("simulate --nights 6 --seed 2 --quiet --resume --out " + part).status, 0);
  ASSERT_EQ(run("simulate --nights 6 --seed 2 --quiet --out " + full).status, 0);
  const std::string q = "SELECT * FROM observations ORDER BY observationId";
  EXPECT_EQ(rows(part, q), rows(full, q));
  EXPECT_EQ(rows(part, "SELECT * FROM nights"), rows(full, "SELECT * FROM nights"));
}

// Issue 23: resume reads the observations table by column name. A database whose columns are in another
// order (another tool rewrote it) resumes into the same survey; before, it was read by position and resumed
// silently into a different one.
TEST(CliSimulate, ResumeReadsColumnsByName) {
  const std::string part = tmp("reordered.db"), full = tmp("straight.db");
  ASSERT_EQ(run("simulate --nights 2 --seed 2 --quiet --out " + part).status, 0);
  {
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open(part.c_str(), &h), SQLITE_OK);
    std::vector<std::string> cols = rows(part, "SELECT name FROM pragma_table_info('observations')");
    std::reverse(cols.begin(), cols.end());
    std::string list;
    for (const auto& c : cols) list += (list.empty() ? "" : ", ") + c;
    const std::string sql =
        "CREATE TABLE o2 AS SELECT " + list +
        " FROM observations; DROP TABLE observations; ALTER TABLE o2 RENAME TO observations;";
    char* err = nullptr;
    ASSERT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
    sqlite3_close(h);
  }
  ASSERT_EQ(run("simulate --nights 3 --seed 2 --quiet --resume --out " + part).status, 0);
  ASSERT_EQ(run("simulate --nights 3 --seed 2 --quiet --out " + full).status, 0);
  std::string named;
  for (const auto& c : rows(full, "SELECT name FROM pragma_table_info('observations')"))
    named += (named.empty() ? "" : ", ") + c;
  const std::string q = "SELECT " + named + " FROM observations ORDER BY observationId";
  EXPECT_EQ(rows(part, q), rows(full, q));
}

TEST(CliSimulate, KilledRunResumesToTheSameSurvey) {
  const std::string killed = tmp("killed.db"), full = tmp("whole.db");
  // Enough nights that the kill lands before the end: a night takes ~40 ms in a Release build.
  const std::string args = " simulate --nights 30 --seed 4 --quiet --out ";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(FBSCHED_CLI, FBSCHED_CLI, "simulate", "--nights", "30", "--seed", "4", "--quiet", "--out",
          killed.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it part-way through: once its first night is committed (polling the database), mid-way through the
  // next.
  for (int i = 0; i < 1200; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!std::filesystem::exists(killed)) continue;
    sqlite3* h = nullptr;
    int nights = 0;
    if (sqlite3_open_v2(killed.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
      sqlite3_stmt* st = nullptr;
      if (sqlite3_prepare_v2(h, "SELECT count(*) FROM nights", -1, &st, nullptr) == SQLITE_OK &&
          sqlite3_step(st) == SQLITE_ROW)
        nights = sqlite3_column_int(st, 0);
      sqlite3_finalize(st);
    }
    sqlite3_close(h);
    if (nights >= 1) break;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const auto done = rows(killed, "SELECT count(*) FROM nights");
  ASSERT_FALSE(done.empty());
  EXPECT_LT(std::stoi(done[0]), 30) << "the run finished before it was killed";
  // Only whole nights are in the database.
  EXPECT_EQ(
      rows(killed, "SELECT count(*) FROM observations WHERE night NOT IN (SELECT night FROM nights)")[0],
      "0");
  ASSERT_EQ(run(args + killed + " --resume").status, 0);
  ASSERT_EQ(run(args + full).status, 0);
  const std::string q = "SELECT * FROM observations ORDER BY observationId";
  EXPECT_EQ(rows(killed, q), rows(full, q));
}

TEST(CliSimulate, GuardsOutputAndConfiguration) {
  const std::string db = tmp("guard.db");
  ASSERT_EQ(run("simulate --nights 1 --quiet --out " + db).status, 0);
  auto r = run("simulate --nights 1 --quiet --out " + db);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("exists"), std::string::npos) << r.out;
  EXPECT_EQ(run("simulate --nights 1 --quiet --force --out " + db).status, 0);
  const std::string cfg = write_temp("theta.yaml", "scheduler:\n  theta: [1, 1, 1, 1, 1, 1]\n");
  r = run("--config " + cfg + " simulate --nights 2 --quiet --resume --out " + db);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("config.scheduler.theta"), std::string::npos) << r.out;
  r = run("simulate --nights 2 --seed 9 --quiet --resume --out " + db);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("seed"), std::string::npos) << r.out;
  // Bad input makes no file.
  const std::string none = tmp("none.db");
  EXPECT_EQ(run("simulate --nights 0 --out " + none).status, 1);
  EXPECT_EQ(run("simulate --start 2025-02-30 --out " + none).status, 1);
  EXPECT_FALSE(std::filesystem::exists(none));
  EXPECT_EQ(run("explain /nonexistent.db --visit 1").status, 1);
}

TEST(CliSimulate, AdjustChangesThePolicyFromTheNextNight) {
  const std::string db = tmp("adjust.db");
  ASSERT_EQ(run("simulate --nights 2 --seed 1 --quiet --out " + db).status, 0);
  const std::string policy =
      write_temp("policy.yaml",
                 "scheduler:\n  theta: [1.0, 10.0, 0.5, 8.0, 1.0, 1.0]\nfootprint:\n  regions:\n"
                 "    - {name: SCP, dec_min_deg: -90.0, dec_max_deg: -62.0, abs_gal_lat_max_deg: 90.0, "
                 "abs_ecl_lat_max_deg: 90.0,\n"
                 "       weights: [0.2, 0.2, 0.2, 0.2, 0.2, 0.2]}\n"
                 "    - {name: GP, dec_min_deg: -90.0, dec_max_deg: 10.0, abs_gal_lat_max_deg: 10.0, "
                 "abs_ecl_lat_max_deg: 90.0,\n"
                 "       weights: [0.093, 0.26, 0.26, 0.26, 0.26, 0.093]}\n"
                 "    - {name: WFD, dec_min_deg: -62.0, dec_max_deg: 2.0, abs_gal_lat_max_deg: 90.0, "
                 "abs_ecl_lat_max_deg: 90.0,\n"
                 "       weights: [0.35, 0.4, 1.0, 1.0, 0.9, 0.9]}\n"
                 "    - {name: NES, dec_min_deg: 2.0, dec_max_deg: 90.0, abs_gal_lat_max_deg: 90.0, "
                 "abs_ecl_lat_max_deg: 10.0,\n"
                 "       weights: [0.0, 0.255, 0.33, 0.33, 0.23, 0.0]}\n");
  // Without --adjust the changed policy is refused; with it, recorded and used from night 2.
  EXPECT_EQ(run("--config " + policy + " simulate --nights 4 --quiet --resume --out " + db).status, 1);
  const auto r = run("--config " + policy + " simulate --nights 4 --quiet --resume --adjust --out " + db);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(
      rows(db, "SELECT count(*) FROM info WHERE Parameter = 'adjust.night.000002.config.scheduler.theta'")[0],
      "1");
  EXPECT_EQ(
      rows(db,
           "SELECT count(*) FROM info WHERE Parameter = 'adjust.night.000002.config.footprint.regions'")[0],
      "1");
  EXPECT_EQ(rows(db, "SELECT max(night) FROM observations")[0], "3");
  const auto first = rows(db, "SELECT min(observationId) FROM observations WHERE night = 0")[0];
  const auto later = rows(db, "SELECT min(observationId) FROM observations WHERE night = 3")[0];
  const auto j0 = nlohmann::json::parse(run("explain " + db + " --visit " + first + " --json").out);
  const auto j3 = nlohmann::json::parse(run("explain " + db + " --visit " + later + " --json").out);
  EXPECT_DOUBLE_EQ(j0["theta"][2].get<double>(), fbsched::io::Config()["scheduler"].numbers("theta", 6)[2]);
  EXPECT_DOUBLE_EQ(j3["theta"][2].get<double>(), 0.5);
  // The environment and the observatory cannot be adjusted.
  const std::string site = write_temp("site.yaml", "site:\n  height_m: 100\n");
  const auto bad = run("--config " + site + " simulate --nights 5 --quiet --resume --adjust --out " + db);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("config.site.height_m"), std::string::npos) << bad.out;
}

TEST(CliSimulate, TenNightsResumedToTwentyEqualTwenty) {
  const std::string part = tmp("ten.db"), full = tmp("twenty.db");
  ASSERT_EQ(run("simulate --nights 10 --quiet --out " + part).status, 0);
  ASSERT_EQ(run("simulate --nights 20 --quiet --resume --out " + part).status, 0);
  ASSERT_EQ(run("simulate --nights 20 --quiet --out " + full).status, 0);
  const std::string q = "SELECT * FROM observations ORDER BY observationId";
  EXPECT_EQ(rows(part, q), rows(full, q));
  EXPECT_EQ(rows(part, "SELECT * FROM explanations"), rows(full, "SELECT * FROM explanations"));
}

}  // namespace

namespace {

TEST(CliMetrics, JsonContractAndComparison) {
  const std::string a = tmp("m1.db"), b = tmp("m2.db");
  ASSERT_EQ(run("simulate --nights 2 --seed 1 --quiet --out " + a).status, 0);
  ASSERT_EQ(run("simulate --nights 2 --seed 2 --quiet --out " + b).status, 0);
  const auto r = run("metrics " + a + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["visits"].get<long>(), std::stol(rows(a, "SELECT count(*) FROM observations")[0]));
  for (const char* k : {"open_shutter_fraction", "median_airmass"}) EXPECT_TRUE(j[k].is_number()) << k;
  for (const char* k : {"visits", "median_throughput", "coadd_median", "coadd_variance"})
    EXPECT_FALSE(j["bands"]["r"][k].is_null()) << k;
  for (const char* k : {"coadd_median", "coadd_variance", "visits_median"})
    EXPECT_TRUE(j["regions"]["WFD"]["r"].contains(k));
  EXPECT_TRUE(j["regions"]["WFD"]["pair_fraction_median"].is_number());
  const auto cmp = run("metrics " + a + " " + b + " --json");
  ASSERT_EQ(cmp.status, 0) << cmp.out;
  const auto c = nlohmann::json::parse(cmp.out);
  EXPECT_NEAR(
      c["difference"]["visits"].get<double>(),
      c["runs"][1]["metrics"]["visits"].get<double>() - c["runs"][0]["metrics"]["visits"].get<double>(),
      1e-9);
  const auto text = run("metrics " + a + " " + b);
  EXPECT_NE(text.out.find("difference"), std::string::npos);
  EXPECT_NE(text.out.find("Table 6"), std::string::npos);
  EXPECT_EQ(run("metrics /nonexistent.db").status, 1);
  EXPECT_EQ(run("metrics " + a + " --nside 3").status, 1);
  // Issue 28: the pair figures say their window (MAF's 15-90 min), the survey its span; two surveys of
  // different lengths are compared with a warning, same lengths without.
  EXPECT_EQ(j["pairs"]["window_min"], nlohmann::json::array({15.0, 90.0}));
  EXPECT_EQ(j["nights"].get<int>(), 2);
  EXPECT_NE(text.out.find("same-night pairs 15-90 min"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("differ for that reason alone"), std::string::npos);
  const std::string longer = tmp("m3.db"), cmp_dir = tmp("cmp");
  ASSERT_EQ(run("simulate --nights 14 --seed 1 --quiet --out " + longer).status, 0);
  EXPECT_NE(run("metrics " + a + " " + longer).out.find("span 2 and 14 nights"), std::string::npos);
  const auto page = run("report " + a + " --compare " + longer + " --out " + cmp_dir);
  ASSERT_EQ(page.status, 0) << page.out;
  std::ifstream html(cmp_dir + "/index.html");
  const std::string body((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(body.find("Different lengths:"), std::string::npos);
}

}  // namespace

namespace {

// A file-size limit (ulimit -f, SIGXFSZ ignored) makes writes fail as on a full disk.
fbsched::test::CliRun run_with_file_limit(int blocks, const std::string& args) {
  const std::string cmd = "sh -c 'ulimit -f " + std::to_string(blocks) + "; trap \"\" XFSZ; exec " +
                          std::string(FBSCHED_CLI) + " " + args + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

TEST(CliSimulate, FullDiskIsAOneLineErrorAndLosesNothing) {
  const std::string dir = fbsched::test::scratch_dir();
  // Full before the first night commits: an error, and nothing at --out (the temporary is removed).
  auto r = run_with_file_limit(200, "simulate --nights 3 --quiet --out " + dir + "/a.db");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("disk I/O error"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "nothing left behind";
  // Full later: an error (never exit 0 with the WAL unmerged), and the committed nights resume.
  r = run_with_file_limit(2000, "simulate --nights 4 --quiet --out " + dir + "/b.db");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  ASSERT_TRUE(std::filesystem::exists(dir + "/b.db"));
  ASSERT_EQ(run("simulate --nights 4 --quiet --resume --out " + dir + "/b.db").status, 0);
  ASSERT_EQ(run("simulate --nights 4 --quiet --out " + dir + "/whole.db").status, 0);
  const std::string q = "SELECT * FROM observations ORDER BY observationId";
  EXPECT_EQ(rows(dir + "/b.db", q), rows(dir + "/whole.db", q));
}

}  // namespace

namespace {

TEST(CliSimulate, ASecondWriterIsRefusedWhileTheFirstRuns) {
  const std::string dir = fbsched::test::scratch_dir(), out = dir + "/one.db";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(FBSCHED_CLI, FBSCHED_CLI, "simulate", "--nights", "20", "--quiet", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 200 && !std::filesystem::exists(out + ".lock"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(std::filesystem::exists(out + ".lock"));
  // Even with --force, and with --resume: one writer at a time, and the holder is named.
  for (const char* extra : {"--force", "--resume"}) {
    const auto r = run(std::string("simulate --nights 2 --quiet ") + extra + " --out " + out);
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_NE(r.out.find("in use by another fbsched run (process " + std::to_string(pid)), std::string::npos)
        << r.out;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(rows(out, "SELECT count(*) FROM nights")[0], "20");
  EXPECT_FALSE(std::filesystem::exists(out + ".lock"));
}

}  // namespace

namespace {

TEST(CliSimulate, MountLimitsHoldWithNoConstraintsAtAll) {
  // Physical limits hold whatever the policy: with every constraint removed a visit once landed at 86.586
  // deg, above the mount's 86.5 (the field rose past the limit during the slew and the exposure).
  const std::string cfg = write_temp("noconstraints.yaml", "scheduler: {constraints: []}\n");
  const std::string db = tmp("free.db");
  ASSERT_EQ(run("--config " + cfg + " simulate --nights 2 --quiet --out " + db).status, 0);
  const auto r = rows(db, "SELECT count(*), min(altitude) >= 20.0, max(altitude) <= 86.5 FROM observations");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NE(r[0].rfind("0|", 0), 0u) << "no visits";
  EXPECT_EQ(r[0].substr(r[0].find('|')), "|1|1") << r[0];
}

}  // namespace

namespace fbsched {
namespace {

// Issue 25: the baseline footprint written as a HEALPix map (FITS) and read back through footprint.map
// schedules the same survey as the rules it was made from.
TEST(CliFootprint, AMapOfTheRulesSchedulesTheSameSurvey) {
  const std::string dir = test::scratch("footprint_map");
  std::filesystem::create_directories(dir);
  const std::string rules = std::string(FBSCHED_SOURCE_DIR) + "/config/footprint_baseline.yaml";
  const auto f = test::run("--config " + rules + " footprint --out " + dir + "/fp.fits");
  ASSERT_EQ(f.status, 0) << f.out;
  EXPECT_NE(f.out.find("WFD"), std::string::npos);
  // The same file with footprint.map added: the rules name the regions, the map gives the weights.
  std::string text = test::slurp(rules);
  const std::string key = "footprint:\n  regions:";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "footprint:\n  map: " + dir + "/fp.fits\n  regions:");
  const std::string map_cfg = test::write_temp("footprint_map/map.yaml", text);
  ASSERT_EQ(test::run("--config " + rules + " simulate --nights 2 --quiet --out " + dir + "/a.db").status, 0);
  const auto b = test::run("--config " + map_cfg + " simulate --nights 2 --quiet --out " + dir + "/b.db");
  ASSERT_EQ(b.status, 0) << b.out;
  EXPECT_GT(std::stoi(test::rows(dir + "/a.db", "SELECT count(*) FROM observations")[0]), 100);
  EXPECT_EQ(test::rows(dir + "/a.db", "SELECT * FROM observations"),
            test::rows(dir + "/b.db", "SELECT * FROM observations"));
}

}  // namespace
}  // namespace fbsched
