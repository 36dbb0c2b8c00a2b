// `fbsched ensemble`: one configuration (or two, paired by seed) under many weather realisations, with each
// figure's mean, spread and 95 percent interval, and the paired difference B - A (issue 16).
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "commands.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/ensemble/figures.hpp"
#include "fbsched/ensemble/runner.hpp"
#include "fbsched/ensemble/stats.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/train/parallel.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/files.hpp"
#include "fbsched/util/limits.hpp"
#include "fbsched/util/mpi.hpp"

namespace fbsched::app {
namespace {

struct EnsembleArgs {
  std::string out, compare, seeds, ci = "student_t";
  std::optional<int> realisations, nights;
  std::optional<double> years;
  std::optional<std::string> start;
  int threads = 0, nside = 64;
  bool keep_db = false, resume = false, quiet = false;
};

std::uint64_t parse_seed(const std::string& t) {
  if (t.empty() || t.size() > 19 || t.find_first_not_of("0123456789") != std::string::npos ||
      (t.size() == 19 && t > "9223372036854775807"))
    throw Error(fmt::format("--seeds: '{}' is not a seed (an integer from 0 to 9223372036854775807)", t));
  return std::stoull(t);
}

// "1..16", "1,2,7" or a mix ("1..4,9"); each seed once.
std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    const std::size_t dots = item.find("..");
    if (dots == std::string::npos) {
      out.push_back(parse_seed(item));
    } else {
      const std::uint64_t a = parse_seed(item.substr(0, dots)), b = parse_seed(item.substr(dots + 2));
      if (b < a) throw Error(fmt::format("--seeds: the range '{}' is empty", item));
      if (b - a >= static_cast<std::uint64_t>(limits::kMaxRealisations))
        throw Error(
            fmt::format("--seeds: the range '{}' holds more than {} seeds", item, limits::kMaxRealisations));
      for (std::uint64_t s = a; s <= b; ++s) out.push_back(s);
    }
    pos = comma + 1;
  }
  if (static_cast<int>(out.size()) > limits::kMaxRealisations)
    throw Error(fmt::format("--seeds: {} seeds is more than {}", out.size(), limits::kMaxRealisations));
  std::vector<std::uint64_t> sorted = out;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw Error(
        fmt::format("--seeds: seed {} is given twice", *std::adjacent_find(sorted.begin(), sorted.end())));
  return out;
}

// Memory per realisation in progress at nside 32 (simulator, feature state, database connection), with a
// margin: 16 one-year realisations peaked at 258 MB in all (bench/ensemble_bench.sh), models and sky
// snapshots shared.
constexpr std::size_t kRealisationBytes = 32u << 20;

void run_ensemble(const GlobalOptions& global, const EnsembleArgs& a, const util::MpiSession& mpi) {
  const auto wall0 = std::chrono::steady_clock::now();
  const bool root = mpi.rank() == 0;
  if (a.out.empty()) throw Error("--out is required");
  if (!a.seeds.empty() && a.realisations) throw Error("give --seeds or --realisations, not both");
  if (a.nights && a.years) throw Error("give --nights or --years, not both");
  std::vector<std::uint64_t> seeds;
  if (!a.seeds.empty()) {
    seeds = parse_seeds(a.seeds);
  } else {
    const int n = a.realisations.value_or(16);
    if (n < 1 || n > limits::kMaxRealisations)
      throw Error(fmt::format("--realisations {} is out of range [1, {}]", n, limits::kMaxRealisations));
    for (int s = 1; s <= n; ++s) seeds.push_back(static_cast<std::uint64_t>(s));
  }
  constexpr double kMaxYears = limits::kMaxNights / 365.25;
  if (a.nights && !(*a.nights >= 1 && *a.nights <= limits::kMaxNights))
    throw Error(fmt::format("--nights {} is out of range [1, {}]", *a.nights, limits::kMaxNights));
  if (a.years && !(*a.years > 0.0 && *a.years <= kMaxYears))
    throw Error(fmt::format("--years {} is out of range (0, {:g}]", *a.years, kMaxYears));
  // Less than half a night is no survey (1e-9 years ran one night in silence).
  if (a.years && *a.years * 365.25 < 0.5)
    throw Error(fmt::format(
        "--years {:g} is less than one night (give --nights N or at least --years 0.0014)", *a.years));
  const int threads = a.threads > 0 ? a.threads : util::hardware_threads();
  if (threads > 256) throw Error(fmt::format("--threads {} is out of range [1, 256]", threads));

  std::vector<ensemble::Strategy> strategies;
  strategies.push_back({"A", global.config_path, setup::load_validated_config(global.config_path)});
  if (!a.compare.empty()) {
    if (!std::filesystem::is_regular_file(a.compare))
      throw Error(fmt::format("--compare {}: no such file", a.compare));
    strategies.push_back({"B", a.compare, setup::load_validated_config(a.compare)});
  }
  for (const auto& s : strategies) (void)io::metrics_params_from(s.config, a.nside);  // checks --nside now
  ensemble::RunOptions o;
  o.out_dir = a.out;
  o.seeds = seeds;
  o.nights =
      a.nights ? *a.nights : (a.years ? std::max(1, static_cast<int>(std::lround(*a.years * 365.25))) : 365);
  if (a.start) o.start_mjd = astro::parse_time_mjd(*a.start);
  o.threads = threads;
  o.metrics_nside = a.nside;
  o.keep_db = a.keep_db;
  o.resume = a.resume;
  ensemble::StatsOptions stats;
  stats.method = ensemble::ci_method_from(a.ci);
  const std::string prefix = mpi.active() ? fmt::format("[rank {}] ", mpi.rank()) : "";
  if (!a.quiet)
    o.progress = [prefix](const std::string& line) { fmt::print(stderr, "{}{}\n", prefix, line); };

  const std::size_t runs = strategies.size() * seeds.size();
  // Memory: every realisation this rank runs is in memory at once (they advance night by night together).
  const std::size_t mine =
      (runs + static_cast<std::size_t>(mpi.size()) - 1) / static_cast<std::size_t>(mpi.size());
  limits::check_memory(mine * kRealisationBytes,
                       fmt::format("an ensemble of {} realisations per rank", mine).c_str());
  // The first rank checks and prepares the directory before any rank writes into it.
  std::optional<ensemble::Runner> runner;
  if (root) runner.emplace(strategies, o, true);
  mpi.barrier();
  if (!root) runner.emplace(strategies, o, false);
  if (root && !a.quiet)
    fmt::print(stderr, "ensemble: {} configuration{} x {} seeds, {} nights, {} thread{}{}\n",
               strategies.size(), strategies.size() > 1 ? "s" : "", seeds.size(), o.nights, threads,
               threads > 1 ? "s" : "", mpi.active() ? fmt::format(" on each of {} ranks", mpi.size()) : "");
  const std::vector<ensemble::Realisation> local = runner->run(mpi.rank(), mpi.size());
  nlohmann::json mine_json = nlohmann::json::array();
  for (const auto& r : local) mine_json.push_back(r.to_json());
  const std::vector<std::string> gathered = mpi.gather_texts(mine_json.dump());
  if (!root) return;
  std::vector<ensemble::Realisation> all;
  for (const auto& text : gathered)
    for (const auto& j : nlohmann::json::parse(text)) all.push_back(ensemble::Realisation::from_json(j));
  nlohmann::json extra = runner->manifest();
  extra.erase("configurations");
  const nlohmann::json summary = ensemble::summarize(runner->configurations(), seeds, all, stats, extra);
  namespace fs = std::filesystem;
  util::write_file_atomically((fs::path(a.out) / "summary.json").string(), summary.dump(2) + "\n");
  util::write_file_atomically((fs::path(a.out) / "realisations.csv").string(),
                              ensemble::realisations_csv(all));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!a.quiet) {
    fmt::print("{}", ensemble::format_summary_table(summary));
    fmt::print(
        "wall time {:.1f} s; summary in {}/summary.json, one row per realisation in {}/realisations.csv\n",
        wall, a.out, a.out);
  }
}

}  // namespace

void add_ensemble_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<EnsembleArgs>();
  CLI::App* cmd = app.add_subcommand(
      "ensemble",
      "Run a configuration (and --compare another) under many weather seeds; figures with 95% intervals");
  cmd->add_option("--out", args->out, "Output directory (summary.json, realisations.csv)")->required();
  cmd->add_option("--compare", args->compare,
                  "A second configuration B, run under the same seeds (paired B - A)");
  cmd->add_option("--seeds", args->seeds,
                  "Weather seeds: a range 1..16, a list 1,2,7, or both (default 1..16)");
  cmd->add_option("--realisations", args->realisations, "Seeds 1..N");
  cmd->add_option("--nights", args->nights, "Survey length in nights (default 365)");
  cmd->add_option("--years", args->years, "Survey length in years");
  cmd->add_option("--start", args->start, "Survey start (MJD or ISO date; default: the configuration's)");
  cmd->add_option("--threads", args->threads, "Threads, 1 to 256 (default: all hardware threads)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--nside", args->nside, "Metrics evaluation grid, as fbsched metrics (default 64)");
  cmd->add_option("--ci", args->ci, "Interval method: student_t (default) or bootstrap");
  cmd->add_flag("--keep-db", args->keep_db, "Keep each realisation's survey database (DIR/db/)");
  cmd->add_flag("--resume", args->resume,
                "Continue an ensemble in --out: keep finished realisations, resume the rest");
  cmd->add_flag("--quiet", args->quiet, "No progress or table");
  cmd->callback([&global, args] {
    util::MpiSession mpi;
    try {
      run_ensemble(global, *args, mpi);
    } catch (const std::exception& e) {
      if (!mpi.active()) throw;
      // One rank's error would leave the others waiting in a collective.
      if (mpi.rank() == 0) std::fprintf(stderr, "fbsched: error: %s\n", e.what());
      mpi.abort(1);
    }
  });
}

}  // namespace fbsched::app
