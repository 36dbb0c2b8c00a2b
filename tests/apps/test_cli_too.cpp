// Targets of opportunity (issue 26) end to end: events from a file, their follow-up steps at their delays in
// their bands and exposures, recorded with observation_reason too_<sequence> and the event's id; an expired,
// never observable event dropped; a resumed run equal to an uninterrupted one; and the tiling's cover.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <thread>

#include "cli_run.hpp"
#include "common/db_rows.hpp"
#include "fbsched/scheduler/scheduler.hpp"
#include "fbsched/sky/grid.hpp"

namespace fbsched {
namespace {

// Night 1 of the default survey starts at about MJD 60982.00; the two events are up then.
const char* kEvents =
    "[{\"id\": \"S1\", \"mjd\": 60982.04, \"ra_deg\": 320.0, \"dec_deg\": -25.0, \"radius_deg\": 4.0, "
    "\"sequence\": \"gw_case_bc\"},\n"
    " {\"id\": \"SS1\", \"mjd\": 60982.05, \"ra_deg\": 330.0, \"dec_deg\": -10.0, \"radius_deg\": 1.0, "
    "\"sequence\": \"solar_system\"},\n"
    " {\"id\": \"NORTH\", \"mjd\": 60981.0, \"ra_deg\": 100.0, \"dec_deg\": 80.0, \"radius_deg\": 1.0, "
    "\"sequence\": \"solar_system\"}]\n";

class Too : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch("too");
    std::filesystem::create_directories(dir_);
    const std::string events = test::write_temp("too/events.json", kEvents);
    cfg_ = test::write_temp("too/too.yaml", "too: {events: " + events + "}\n");
    const auto r = test::run("--config " + cfg_ + " simulate --nights 4 --quiet --out " + db());
    ASSERT_EQ(r.status, 0) << r.out;
  }
  std::string db() const { return dir_ + "/too.db"; }
  std::string dir_, cfg_;
};

TEST_F(Too, FollowUpsComeAtTheirDelaysInTheirBands) {
  const auto first =
      test::rows(db(), "SELECT min(observationStartMJD) FROM observations WHERE target_name = 'S1'");
  ASSERT_FALSE(first.empty());
  const double t0 = std::stod(first[0]);
  EXPECT_GE(t0, 60982.04);
  EXPECT_LT((t0 - 60982.04) * 1440.0, 10.0);  // within minutes of the alert: it was observable
  for (const std::string& r :
       test::rows(db(),
                  "SELECT band, visitExposureTime, observation_reason, observationStartMJD "
                  "FROM observations WHERE target_name = 'S1'")) {
    const auto bar1 = r.find('|'), bar2 = r.find('|', bar1 + 1), bar3 = r.find('|', bar2 + 1);
    const std::string band = r.substr(0, bar1);
    EXPECT_TRUE(band == "g" || band == "r" || band == "i") << r;
    EXPECT_DOUBLE_EQ(std::stod(r.substr(bar1 + 1, bar2 - bar1 - 1)), 30.0) << r;
    EXPECT_EQ(r.substr(bar2 + 1, bar3 - bar2 - 1), "too_gw_case_bc") << r;
    // After 24 h only r and i (gri x3 then ri x3).
    if (std::stod(r.substr(bar3 + 1)) >= 60982.04 + 1.0) {
      EXPECT_NE(band, "g") << r;
    }
  }
  // The solar-system event: r at its delays, 0, 33 and 66 min after the alert: each visit no earlier, the
  // later two within minutes of it (the first waited for S1's, alerted earlier).
  const auto ss = test::rows(db(),
                             "SELECT observationStartMJD, band FROM observations WHERE target_name = "
                             "'SS1' ORDER BY observationStartMJD");
  ASSERT_EQ(ss.size(), 3u);
  const double delays_min[3] = {0.0, 33.0, 66.0};
  for (std::size_t k = 0; k < ss.size(); ++k) {
    const double after_min = (std::stod(ss[k]) - 60982.05) * 1440.0;
    EXPECT_GE(after_min, delays_min[k] - 1e-6) << k;
    if (k > 0) {
      EXPECT_LT(after_min, delays_min[k] + 5.0) << k;
    }
  }
  for (const std::string& r : ss) EXPECT_EQ(r.substr(r.find('|') + 1), "r");
  // Never observable from Cerro Pachon (dec +80) and past its expiry: dropped, no visit.
  EXPECT_EQ(test::rows(db(), "SELECT count(*) FROM observations WHERE target_name = 'NORTH'")[0], "0");
}

TEST_F(Too, AResumedRunEqualsTheUninterruptedOne) {
  const std::string b = dir_ + "/b.db";
  ASSERT_EQ(test::run("--config " + cfg_ + " simulate --nights 2 --quiet --out " + b).status, 0);
  ASSERT_EQ(test::run("--config " + cfg_ + " simulate --nights 4 --quiet --resume --out " + b).status, 0);
  const std::string q = "SELECT * FROM observations ORDER BY observationId";
  EXPECT_EQ(test::rows(db(), q), test::rows(b, q));
}

// Killed at ten seeded random moments and resumed each time, a run with events ends as the uninterrupted
// one: its visits (follow-ups included) and its events' table, row for row.
TEST_F(Too, KilledAnywhereAndResumedEqualsTheUninterruptedOne) {
  const std::string b = dir_ + "/killed.db";
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> when(0.0, 1.5);
  int killed = 0;
  for (int k = 0; k < 10; ++k) {
    const pid_t pid = fork();
    if (pid == 0) {
      execl(FBSCHED_CLI, FBSCHED_CLI, "--config", cfg_.c_str(), "simulate", "--nights", "4", "--quiet",
            "--resume", "--out", b.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    killed += kill(pid, SIGKILL) == 0;
    int status = 0;
    waitpid(pid, &status, 0);
  }
  EXPECT_GT(killed, 0);
  ASSERT_EQ(test::run("--config " + cfg_ + " simulate --nights 4 --quiet --resume --out " + b).status, 0);
  for (const char* q : {"SELECT * FROM observations ORDER BY observationId",
                        "SELECT * FROM too_events ORDER BY id", "SELECT * FROM nights ORDER BY night"})
    EXPECT_EQ(test::rows(db(), q), test::rows(b, q)) << q;
}

// The greedy cover: every cell whose centre lies in the disc is in some tile's field of view, with few tiles:
// at most 2.5 times the disc's area over a field's (the best covering of a plane by discs needs 1.21 times,
// and the disc's edge and the cells' granularity add to it) plus 3.
TEST(TooTiles, CoverTheDiscWithFewPointings) {
  const sky::SkyGrid grid = sky::SkyGrid::healpix(32);
  for (double radius : {0.5, 3.0, 8.0}) {
    scheduler::TooEvent e;
    e.ra_deg = 200.0;
    e.dec_deg = -40.0;
    e.radius_deg = radius;
    const std::vector<int> tiles = scheduler::too_tiles_for(grid, e, 1.75);
    ASSERT_FALSE(tiles.empty());
    std::vector<int> target;
    grid.query_disc(astro::deg2rad(e.ra_deg), astro::deg2rad(e.dec_deg), astro::deg2rad(radius), target);
    for (int c : target) {
      bool covered = false;
      for (int t : tiles)
        covered = covered || astro::separation(grid.ra_rad(t), grid.dec_rad(t), grid.ra_rad(c),
                                               grid.dec_rad(c)) <= astro::deg2rad(1.75) + 1e-9;
      EXPECT_TRUE(covered) << "radius " << radius << " cell " << c;
    }
    const double area = 2.0 * M_PI * (1.0 - std::cos(astro::deg2rad(radius)));
    const double fov = 2.0 * M_PI * (1.0 - std::cos(astro::deg2rad(1.75)));
    EXPECT_LE(static_cast<double>(tiles.size()), 2.5 * area / fov + 3.0) << radius;
  }
}

}  // namespace
}  // namespace fbsched
