// Tonight's forecast (issue 26): `fbsched prenight` from a survey database: reproducible; each realisation
// is the night an ensemble of the same seeds simulates (so its median is the ensemble's); with the survey's
// own seed it is the night the survey itself would have had; a page and JSON; bad input refused in one line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_run.hpp"
#include "common/db_rows.hpp"

namespace fbsched {
namespace {

// The visits column of an ensemble's realisations.csv, by seed.
std::map<int, long> ensemble_visits(const std::string& csv) {
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string x; std::getline(ss, x, ',');) out.push_back(x);
    return out;
  };
  const std::vector<std::string> h = split(header);
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  std::map<int, long> out;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    out[std::stoi(f.at(col("seed")))] = std::stol(f.at(col("visits")));
  }
  return out;
}

TEST(Prenight, ReproducibleAndEachRealisationIsTheEnsemblesNight) {
  const std::string dir = test::scratch("prenight");
  std::filesystem::create_directories(dir);
  const std::string db = dir + "/s.db";
  ASSERT_EQ(test::run("simulate --nights 1 --seed 1 --quiet --out " + db).status, 0);
  const auto a = test::run("prenight --db " + db + " --night 0 --realisations 3 --json");
  ASSERT_EQ(a.status, 0) << a.out;
  const auto b = test::run("prenight --db " + db + " --night 0 --realisations 3 --json --threads 1");
  EXPECT_EQ(a.out, b.out);  // the same forecast, whatever the threads
  const nlohmann::json f = nlohmann::json::parse(a.out);
  ASSERT_EQ(f["runs"].size(), 3u);
  // Night 0 has no history: each realisation is night 0 of the one-night ensemble's same seed.
  ASSERT_EQ(test::run("ensemble --out " + dir + "/e --nights 1 --realisations 3 --quiet").status, 0);
  const std::map<int, long> e = ensemble_visits(dir + "/e/realisations.csv");
  std::vector<long> mine, theirs;
  for (const auto& r : f["runs"]) {
    const int seed = r["seed"];
    EXPECT_EQ(r["visits"].get<long>(), e.at(seed)) << seed;
    mine.push_back(r["visits"]);
    theirs.push_back(e.at(seed));
  }
  std::sort(mine.begin(), mine.end());
  std::sort(theirs.begin(), theirs.end());
  EXPECT_DOUBLE_EQ(f["visits"]["median"].get<double>(), static_cast<double>(theirs[1]));
  // Night 1 from the survey so far, with the survey's own weather (seed 1): the two-night survey's night 1.
  const std::string db2 = dir + "/s2.db";
  ASSERT_EQ(test::run("simulate --nights 2 --seed 1 --quiet --out " + db2).status, 0);
  const auto c = test::run("prenight --db " + db + " --night 1 --realisations 1 --json");
  ASSERT_EQ(c.status, 0) << c.out;
  EXPECT_EQ(std::to_string(nlohmann::json::parse(c.out)["runs"][0]["visits"].get<long>()),
            test::rows(db2, "SELECT count(*) FROM observations WHERE night = 1")[0]);
  // Hours cover the night, and the expected visits add up to the mean.
  double expected = 0.0;
  for (const auto& h : f["hours"])
    for (const auto& [band, v] : h["expected_visits"].items()) expected += v.get<double>();
  double mean = 0.0;
  for (const auto& r : f["runs"]) mean += r["visits"].get<double>() / 3.0;
  EXPECT_NEAR(expected, mean, 1e-6);
  // The page, and a read that changes nothing.
  const std::string before = test::rows(db, "SELECT count(*) FROM observations")[0];
  const auto p =
      test::run("prenight --db " + db + " --night 2025-11-02 --realisations 2 --out " + dir + "/page");
  ASSERT_EQ(p.status, 0) << p.out;
  std::ifstream page(dir + "/page/index.html");
  const std::string html((std::istreambuf_iterator<char>(page)), {});
  EXPECT_NE(html.find("Timeline"), std::string::npos);
  EXPECT_NE(html.find("Follow-ups pending"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir + "/page/prenight.json"));
  EXPECT_EQ(test::rows(db, "SELECT count(*) FROM observations")[0], before);
}

TEST(Prenight, BadInputIsRefusedInOneLine) {
  const std::string dir = test::scratch("prenight_bad");
  std::filesystem::create_directories(dir);
  const std::string db = dir + "/s.db";
  ASSERT_EQ(test::run("simulate --nights 1 --quiet --out " + db).status, 0);
  const std::string other = test::write_temp("prenight_bad/o.yaml", "scheduler: {airmass_max: 1.4}\n");
  struct Case {
    std::string args, message;
  };
  for (const Case& k :
       {Case{"--config " + other + " prenight --db " + db + " --night 0",
             "was made with another configuration (config.scheduler.airmass_max)"},
        Case{"prenight --db " + db + " --night 2020-01-01", "before the survey's first night"},
        Case{"prenight --db " + db + " --night soon", "not a night index or a date"},
        Case{"prenight --db " + dir + "/none.db --night 0", "no such database"},
        Case{"prenight --db " + db + " --night 0 --realisations 0", "--realisations"}}) {
    const auto r = test::run(k.args);
    EXPECT_NE(r.status, 0) << k.args;
    EXPECT_NE(r.out.find(k.message), std::string::npos) << k.args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
}

}  // namespace
}  // namespace fbsched
