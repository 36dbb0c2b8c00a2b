#pragma once
// Running an ensemble (issue 16): every configuration under every weather seed, each realisation into its own
// survey database (the one `simulate` writes), then its metrics. The realisations advance night by night
// together, spread over the threads, and the realisations of one configuration share the part of every
// conditions snapshot that does not depend on the weather (sim::SkyCache: the frame, Sun, Moon, each cell's
// place and sky brightness), so N realisations cost much less than N runs. Each realisation's result is
// the same as a lone `fbsched simulate` with its seed, bit for bit, whatever the threads or ranks.
// Recovery: finished realisations are kept as records (DIR/realisations/), unfinished ones continue from
// their databases (DIR/db/); a kill loses at most the night in progress.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/ensemble/figures.hpp"
#include "fbsched/io/config.hpp"

namespace fbsched::ensemble {

struct Strategy {
  std::string label;        // "A", "B"
  std::string config_path;  // "" for the defaults
  io::Config config;
};

struct RunOptions {
  std::string out_dir;
  std::vector<std::uint64_t> seeds;
  int nights = 365;
  std::optional<double> start_mjd;
  int threads = 1;
  int metrics_nside = 64;
  bool keep_db = false;
  bool resume = false;
  // Progress lines (nights, then one per finished realisation); none when null.
  std::function<void(const std::string&)> progress;
};

class Runner {
 public:
  // Checks the output directory: a new one is created; one holding an ensemble needs resume, and then the
  // same configurations, nights, start and metrics grid (seeds may be added). Throws Error naming the
  // problem.
  Runner(std::vector<Strategy> strategies, RunOptions options, bool primary = true);

  const std::vector<Configuration>& configurations() const { return configurations_; }
  // The realisations, in (configuration, seed) order: index i = configuration * seeds + seed index.
  int size() const { return static_cast<int>(strategies_.size() * o_.seeds.size()); }
  // Runs realisations i with i % ranks == rank (those finished before are read back, not rerun) and returns
  // their records.
  std::vector<Realisation> run(int rank = 0, int ranks = 1);
  // The manifest's extra summary keys (nights, start, metrics grid).
  nlohmann::json manifest() const;
  // A hash of the manifest: what a realisation record must carry to be resumed into this ensemble.
  std::string fingerprint() const;
  // After run(): the sky snapshots computed, and the most one configuration's cache held at once (the
  // snapshots before the slowest realisation's night are dropped, so a night or two of them).
  std::uint64_t sky_snapshots_computed() const { return sky_computed_; }
  std::size_t sky_snapshots_held_max() const { return sky_held_max_; }

 private:
  std::string record_path(const Strategy& s, std::uint64_t seed) const;
  std::string db_path(const Strategy& s, std::uint64_t seed) const;
  std::vector<Strategy> strategies_;
  RunOptions o_;
  std::vector<Configuration> configurations_;
  double start_mjd_ = 0.0;
  std::uint64_t sky_computed_ = 0;
  std::size_t sky_held_max_ = 0;
};

}  // namespace fbsched::ensemble
