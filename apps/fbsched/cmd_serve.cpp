// `fbsched serve` and `fbsched replay` (issue 15): the next-visit service a telescope asks, and a client that
// plays the telescope through it from the simulator's models.
#include <fmt/format.h>
#include <pthread.h>
#include <sys/stat.h>

#include <cmath>
#include <csignal>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/ops/http_server.hpp"
#include "fbsched/ops/replay.hpp"
#include "fbsched/ops/service.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::app {
namespace {

// A token others can read is no secret: said on stderr (as ssh says of a shared key), not refused.
void warn_if_shared(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && (st.st_mode & (S_IRGRP | S_IROTH)))
    std::fprintf(stderr, "fbsched: warning: --token-file %s is readable by other users (chmod 600 %s)\n",
                 path.c_str(), path.c_str());
}

struct ServeArgs {
  std::string db, listen = "127.0.0.1:8080", token_file;
  std::optional<std::string> start;
  std::uint64_t seed = 1;
  int threads = 256;
  bool quiet = false;
};

void run_serve(const GlobalOptions& g, const ServeArgs& a) {
  const io::Config config = setup::load_validated_config(g.config_path);
  ops::ServerOptions so;
  ops::parse_listen(a.listen, so.host, so.port);
  if (!a.token_file.empty()) {
    so.token = ops::read_token_file(a.token_file);
    warn_if_shared(a.token_file);
  }
  if (a.threads < 1 || a.threads > 4096)
    throw Error(fmt::format("--threads {} is out of range [1, 4096]", a.threads));
  so.threads = a.threads;
  so.log = !a.quiet;
  const double start = a.start ? astro::parse_time_mjd(*a.start) : NAN;
  // SIGINT and SIGTERM stop the server cleanly (the database is committed visit by visit): blocked here,
  // before any thread starts, and waited for by one thread.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  // Bound before the database is created or opened: a port in use or a foreign address leaves nothing.
  ops::HttpServer server(so);
  server.bind();
  ops::Service service(config, a.seed, a.db, start);
  server.attach(service);
  std::fprintf(stderr, "fbsched serve: http://%s:%d  survey %s  (writes %s)\n", so.host.c_str(),
               server.port(), a.db.c_str(),
               so.token.empty() ? "disabled: no --token-file" : "need the bearer token");
  std::thread watcher([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    server.stop();
  });
  server.serve();
  pthread_kill(watcher.native_handle(), SIGTERM);
  watcher.join();
}

struct ReplayArgs {
  std::string url = "http://127.0.0.1:8080", token_file;
  std::optional<std::string> start;
  int nights = 1;
  std::uint64_t seed = 1;
  double retry_s = 120.0;
  bool quiet = false;
};

void run_replay(const GlobalOptions& g, const ReplayArgs& a) {
  const io::Config config = setup::load_validated_config(g.config_path);
  ops::ReplayOptions o;
  o.url = a.url;
  if (!a.token_file.empty()) {
    o.token = ops::read_token_file(a.token_file);
    warn_if_shared(a.token_file);
  }
  if (a.nights < 1 || a.nights > 36525)
    throw Error(fmt::format("--nights {} is out of range [1, 36525]", a.nights));
  o.nights = a.nights;
  o.seed = a.seed;
  o.retry_for_s = a.retry_s;
  if (a.start) o.start_mjd = astro::parse_time_mjd(*a.start);
  const ops::ReplayStats s = ops::replay(config, o, [&](int night, long visits) {
    if (!a.quiet) std::fprintf(stderr, "night %d/%d: %ld visits reported\n", night + 1, a.nights, visits);
  });
  if (!a.quiet)
    fmt::print("{} visits reported in {} requests ({} retried, {} already stored) in {:.1f} s\n", s.visits,
               s.requests, s.retries, s.duplicates, s.wall_s);
}

}  // namespace

void add_serve_command(CLI::App& app, const GlobalOptions& global) {
  auto a = std::make_shared<ServeArgs>();
  CLI::App* cmd =
      app.add_subcommand("serve", "The next-visit service: HTTP/JSON for a telescope's control system");
  cmd->add_option("--db", a->db, "Survey database (created, or resumed when it exists)")->required();
  cmd->add_option("--start", a->start, "Survey start (MJD or ISO date; default: the configuration's)");
  cmd->add_option("--listen", a->listen, "host:port to listen on (default 127.0.0.1:8080, loopback only)");
  cmd->add_option("--token-file", a->token_file,
                  "File whose first line is the bearer token writes need (without it writes are refused)");
  cmd->add_option("--seed", a->seed, "Seed of the weather models (as simulate's)")->check(seed_value());
  cmd->add_option("--threads", a->threads, "Connections served at once (default 256; beyond it 503)");
  cmd->add_flag("--quiet", a->quiet, "No request log");
  cmd->callback([&global, a] { run_serve(global, *a); });

  auto r = std::make_shared<ReplayArgs>();
  CLI::App* rc = app.add_subcommand(
      "replay", "Play telescope and weather from the simulator's models through a running service");
  rc->add_option("--url", r->url, "The service (default http://127.0.0.1:8080)");
  rc->add_option("--token-file", r->token_file, "File whose first line is the service's bearer token");
  rc->add_option("--nights", r->nights, "Nights to play (default 1)");
  rc->add_option("--start", r->start, "Survey start (MJD or ISO date; default: the configuration's)");
  rc->add_option("--seed", r->seed, "Weather seed (the service's)")->check(seed_value());
  rc->add_option("--retry-for", r->retry_s, "Seconds to keep retrying an unanswered request (default 120)")
      ->check(CLI::Range(0.0, 86400.0));
  rc->add_flag("--quiet", r->quiet, "No progress");
  rc->callback([&global, r] { run_replay(global, *r); });
}

}  // namespace fbsched::app
