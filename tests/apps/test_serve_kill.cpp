// The service killed (issue 15): `fbsched replay` plays three nights through `fbsched serve` while the
// service is SIGKILLed at seeded random moments and restarted on the same database; the client retries, and
// the survey the service recorded equals `fbsched simulate`'s with the same configuration and seed, visit for
// visit: nothing lost, nothing doubled.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include "cli_run.hpp"
#include "common/db_rows.hpp"
#include "common/scratch.hpp"

namespace {

using fbsched::test::rows;
using fbsched::test::run;

pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(FBSCHED_CLI, argv.data());
    _exit(127);
  }
  return pid;
}

TEST(ServeKill, ReplayThroughAServiceKilledAndRestartedIsTheSimulatedSurvey) {
  const std::string dir = fbsched::test::scratch_dir();
  const std::string ref = dir + "/simulated.db", db = dir + "/served.db", token = dir + "/token";
  std::ofstream(token) << "kill-test-token-7\n";
  ASSERT_EQ(run("simulate --nights 3 --seed 5 --quiet --out " + ref).status, 0);
  const int port = 20000 + static_cast<int>(getpid() % 20000);
  const std::string url = "http://127.0.0.1:" + std::to_string(port);
  auto serve = [&] {
    return spawn({FBSCHED_CLI, "serve", "--db", db, "--listen", "127.0.0.1:" + std::to_string(port),
                  "--token-file", token, "--seed", "5", "--quiet"});
  };
  pid_t server = serve();
  const pid_t client = spawn({FBSCHED_CLI, "replay", "--url", url, "--token-file", token, "--nights", "3",
                              "--seed", "5", "--retry-for", "120", "--quiet"});
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> pause_s(0.05, 0.4);
  int kills = 0, client_status = -1;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::duration<double>(pause_s(rng)));
    if (waitpid(client, &client_status, WNOHANG) == client) break;
    if (kills < 30) {
      kill(server, SIGKILL);
      waitpid(server, nullptr, 0);
      ++kills;
      server = serve();
    }
  }
  kill(server, SIGTERM);
  int server_status = 0;
  waitpid(server, &server_status, 0);
  ASSERT_TRUE(WIFEXITED(client_status)) << "the replay client died";
  ASSERT_EQ(WEXITSTATUS(client_status), 0);
  std::printf("service killed and restarted %d times during the replay\n", kills);
  EXPECT_GE(kills, 5) << "the replay ended before the service was killed a few times";
  const char* q =
      "SELECT observationId, observationStartMJD, fieldRA, fieldDec, band, fiveSigmaDepth, slewTime, "
      "night FROM observations ORDER BY observationId";
  const auto want = rows(ref, q), got = rows(db, q);
  EXPECT_GT(want.size(), 1000u);
  ASSERT_EQ(got.size(), want.size()) << kills << " kills";
  for (std::size_t i = 0; i < want.size(); ++i) ASSERT_EQ(got[i], want[i]) << "visit " << i;
}

}  // namespace
