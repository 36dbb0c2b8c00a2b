// Issue 15's measurement: POST /v1/next latency (p50, p99) and requests per second at nside 32 with 1, 8 and
// 64 concurrent keep-alive clients against an in-process `fbsched serve` on loopback, and the service's
// resident memory over the run (once a minute on long levels). Usage: build/bench/serve_latency
// [SECONDS_PER_LEVEL] [CLIENTS,...] (default 10 s and 1,8,64). Every
// client asks about "now" on a clock ten times faster than the wall (so the service recomputes a conditions
// snapshot every 30 s) with a telescope position of its own.
#include <fmt/format.h>
#include <httplib.h>
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/ops/http_server.hpp"
#include "fbsched/ops/service.hpp"
#include "fbsched/sim/simulator.hpp"

namespace {

// Latencies in logarithmic buckets 1 percent wide from 1 us to 100 s: constant memory whatever the run's
// length (a vector of every latency grew by ~40 MB an hour at these rates and was mistaken for the service's
// memory), quantiles good to 1 percent.
class LatencyHistogram {
 public:
  static constexpr double kMinMs = 1e-3, kStep = 1.01;
  LatencyHistogram() : counts_(static_cast<std::size_t>(std::log(1e8) / std::log(kStep)) + 2, 0) {}
  void add(double ms) {
    const double b = ms <= kMinMs ? 0.0 : std::log(ms / kMinMs) / std::log(kStep) + 1.0;
    ++counts_[std::min(counts_.size() - 1, static_cast<std::size_t>(b))];
    ++n_;
    max_ms_ = std::max(max_ms_, ms);
  }
  void merge(const LatencyHistogram& o) {
    for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += o.counts_[i];
    n_ += o.n_;
    max_ms_ = std::max(max_ms_, o.max_ms_);
  }
  long count() const { return n_; }
  double max_ms() const { return max_ms_; }
  // The upper edge of the bucket holding the p-quantile.
  double quantile_ms(double p) const {
    const long rank = std::min<long>(n_ - 1, static_cast<long>(p * static_cast<double>(n_)));
    long seen = 0;
    for (std::size_t i = 0; i < counts_.size(); ++i)
      if ((seen += counts_[i]) > rank) return kMinMs * std::pow(kStep, static_cast<double>(i));
    return max_ms_;
  }

 private:
  std::vector<long> counts_;
  long n_ = 0;
  double max_ms_ = 0.0;
};

// Bytes the program holds from malloc (all arenas when run with MALLOC_ARENA_MAX=1; otherwise the main
// arena's): flat while RSS grows means fragmentation or thread caches, not a leak.
long heap_in_use_kb() {
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<long>((mi.uordblks + mi.hblkhd) / 1024);
}

long rss_kb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fbsched;
  using Clock = std::chrono::steady_clock;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines as they come
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  // Client counts, e.g. "1,8,64" (default) or "8" for a long memory run.
  std::vector<int> levels;
  for (std::string rest = argc > 2 ? argv[2] : "1,8,64"; !rest.empty();) {
    const auto comma = rest.find(',');
    levels.push_back(std::stoi(rest.substr(0, comma)));
    rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
  }
  const std::string dir = std::filesystem::temp_directory_path() / fmt::format("serve_bench_{}", getpid());
  std::filesystem::create_directories(dir);
  const io::Config config;
  // A night with the dome open for its first hours, as the night loop sees it.
  double t0 = NAN, t1 = NAN;
  {
    const auto model = io::SurveyModel::build(config);
    sim::Simulator s(*model, 1, io::sim_params_from(config));
    for (int n = 0; std::isnan(t0); ++n) {
      if (s.begin_night(n) && s.advance()) {
        t0 = s.now_mjd();
        t1 = std::min(s.night_end_mjd(), t0 + 2.0 / 24.0);
      }
      s.end_night();
    }
  }
  ops::Service service(config, 1, dir + "/bench.db", NAN);
  ops::ServerOptions so;
  so.port = 0;
  so.log = false;
  so.threads = 72;
  if (levels.size() == 1 && levels[0] == 0) {
    // Level 0: the service alone, asked in a loop without HTTP, for where memory goes.
    const auto start = Clock::now();
    long k = 0;
    for (double el = 0.0, next_print = 60.0; el < seconds; ++k) {
      const double mjd = std::min(t1, t0 + 10.0 * el / 86400.0);
      const nlohmann::json body = {
          {"mjd", mjd},
          {"telescope", {{"alt_deg", 40.0 + (k % 40)}, {"az_deg", std::fmod(37.0 * k, 360.0)}}}};
      (void)service.next(body);
      el = std::chrono::duration<double>(Clock::now() - start).count();
      if (el >= next_print) {
        std::printf("  %8.0f s  %ld requests  RSS %ld kB  heap in use %ld kB\n", el, k, rss_kb(),
                    heap_in_use_kb());
        next_print += 60.0;
      }
    }
    std::filesystem::remove_all(dir);
    return 0;
  }
  ops::HttpServer server(service, so);
  server.bind();
  std::thread serving([&] { server.serve(); });
  const long rss0 = rss_kb();
  std::printf("service RSS at start %ld kB; each level %.0f s\n", rss0, seconds);
  std::printf("%8s %10s %10s %10s %12s %10s\n", "clients", "p50 ms", "p99 ms", "max ms", "requests/s",
              "RSS kB");
  for (int clients : levels) {
    std::vector<LatencyHistogram> lat(clients);
    std::atomic<bool> stop{false};
    std::atomic<long> failures{0};
    std::vector<std::thread> threads;
    const auto start = Clock::now();
    for (int c = 0; c < clients; ++c)
      threads.emplace_back([&, c] {
        httplib::Client cli("127.0.0.1", server.port());
        cli.set_keep_alive(true);
        cli.set_tcp_nodelay(true);
        for (long k = 0; !stop; ++k) {
          // "Now" on a clock running 10 times faster than the wall (a new conditions snapshot every 30 s of
          // wall time, ten times the real rate), each client a telescope somewhere else on the sky.
          const double sky_s = 10.0 * std::chrono::duration<double>(Clock::now() - start).count();
          const double mjd = std::min(t1, t0 + sky_s / 86400.0);
          const nlohmann::json body = {
              {"mjd", mjd},
              {"telescope", {{"alt_deg", 40.0 + (c % 40)}, {"az_deg", std::fmod(37.0 * c + k, 360.0)}}}};
          const auto q0 = Clock::now();
          const auto r = cli.Post("/v1/next", body.dump(), "application/json");
          const double ms = std::chrono::duration<double, std::milli>(Clock::now() - q0).count();
          if (!r || r->status != 200) {
            if (failures++ < 3)
              std::fprintf(stderr, "  client %d: %s\n", c,
                           r ? fmt::format("HTTP {} {}", r->status, r->body).c_str()
                             : httplib::to_string(r.error()).c_str());
          }
          lat[c].add(ms);
        }
      });
    // The service's memory once a minute during the level (flat: nothing grows with requests).
    for (double waited = 0.0; waited < seconds;) {
      const double dt = std::min(60.0, seconds - waited);
      std::this_thread::sleep_for(std::chrono::duration<double>(dt));
      waited += dt;
      if (seconds > 60.0)
        std::printf("  %8.0f s  RSS %ld kB  heap in use %ld kB\n", waited, rss_kb(), heap_in_use_kb());
    }
    stop = true;
    for (auto& t : threads) t.join();
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    LatencyHistogram all;
    for (const auto& h : lat) all.merge(h);
    std::printf("%8d %10.3f %10.3f %10.3f %12.0f %10ld%s\n", clients, all.quantile_ms(0.5),
                all.quantile_ms(0.99), all.max_ms(), static_cast<double>(all.count()) / wall, rss_kb(),
                failures ? fmt::format("  ({} failed)", failures.load()).c_str() : "");
  }
  server.stop();
  serving.join();
  std::filesystem::remove_all(dir);
  return 0;
}
