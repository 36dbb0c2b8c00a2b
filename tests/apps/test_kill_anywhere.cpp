// Kill anywhere (issue 13): SIGKILL a three-night `simulate` at 100 seeded random moments (a fifth of them in
// its first 200 ms, where the database is being created, the rest over the whole run up to and past its last
// commit), then run the same command with --resume; every resumed survey must equal the uninterrupted one,
// row for row, in every table.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.hpp"
#include "common/db_rows.hpp"
#include "common/scratch.hpp"

namespace {

using fbsched::test::rows;
using fbsched::test::run;
using Clock = std::chrono::steady_clock;

const char* const kTables[] = {"SELECT * FROM observations ORDER BY observationId",
                               "SELECT * FROM explanations ORDER BY observationId",
                               "SELECT * FROM nights ORDER BY night",
                               "SELECT * FROM info WHERE Parameter != 'fbsched_version' ORDER BY Parameter"};

// Starts `simulate` on out, kills it after delay_s (if still running); returns whether it was killed.
bool run_and_kill(const std::string& out, double delay_s) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl(FBSCHED_CLI, FBSCHED_CLI, "simulate", "--nights", "3", "--seed", "4", "--quiet", "--resume",
          "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  const bool killed = kill(pid, SIGKILL) == 0;
  int status = 0;
  waitpid(pid, &status, 0);
  return killed && WIFSIGNALED(status);
}

TEST(KillAnywhere, HundredKillsEachResumeToTheUninterruptedSurvey) {
  const std::string dir = fbsched::test::scratch_dir();
  const std::string full = dir + "/full.db";
  const auto t0 = Clock::now();
  ASSERT_EQ(run("simulate --nights 3 --seed 4 --quiet --out " + full).status, 0);
  const double run_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::vector<std::vector<std::string>> want;
  for (const char* q : kTables) want.push_back(rows(full, q));
  ASSERT_GT(want[0].size(), 1000u);

  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> early(0.0, 0.2), anywhere(0.0, run_s);
  int killed = 0, equal = 0;
  for (int i = 0; i < 100; ++i) {
    const std::string out = dir + "/k" + std::to_string(i) + ".db";
    const double delay = i % 5 == 0 ? early(rng) : anywhere(rng);
    killed += run_and_kill(out, delay) ? 1 : 0;
    const auto r = run("simulate --nights 3 --seed 4 --quiet --resume --out " + out);
    ASSERT_EQ(r.status, 0) << "kill " << i << " after " << delay << " s: " << r.out;
    bool same = true;
    for (std::size_t t = 0; t < std::size(kTables); ++t) {
      const auto got = rows(out, kTables[t]);
      EXPECT_EQ(got, want[t]) << "kill " << i << " after " << delay << " s, " << kTables[t];
      same = same && got == want[t];
    }
    equal += same ? 1 : 0;
    // Nothing is left beside the database: no temporary, no lock, no journal.
    for (const char* ext : {"-wal", "-shm", "-journal", ".lock"})
      EXPECT_FALSE(std::filesystem::exists(out + ext)) << out + ext;
    std::filesystem::remove(out);
  }
  std::printf(
      "kill anywhere: %d of 100 kills hit the running process (run %.2f s); %d of 100 resumed equal\n",
      killed, run_s, equal);
  EXPECT_EQ(equal, 100);
  // Many moments fall inside the run; on a busy machine run lengths vary, so a kill may also come after a
  // run has finished, which must be just as fine.
  EXPECT_GE(killed, 25) << "of 100 kills, " << killed << " hit a running process (run " << run_s << " s)";
  std::size_t left = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++left;
  EXPECT_EQ(left, 1u) << "only full.db remains";
}

}  // namespace
