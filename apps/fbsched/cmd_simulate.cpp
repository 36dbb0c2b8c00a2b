// `fbsched simulate`: run a survey into an OpSim database, night by night, resumable (issue 5).
#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <unordered_set>

#include "commands.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/run_info.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/io/survey_output.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/sim/summary.hpp"
#include "fbsched/sim/survey_run.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/file_lock.hpp"
#include "fbsched/util/limits.hpp"

namespace fbsched::app {
namespace {

struct SimArgs {
  std::string out;
  std::optional<std::string> start;  // given empty is an error, not the default
  std::optional<long long> nights;
  std::optional<double> years;
  std::uint64_t seed = 1;
  int explain = 0;
  bool resume = false, force = false, quiet = false, adjust = false;
};

void run_simulate(const GlobalOptions& global, const SimArgs& a) {
  const auto wall0 = std::chrono::steady_clock::now();
  io::Config config = setup::load_validated_config(global.config_path);
  auto model = io::SurveyModel::build(config);
  sim::RunOptions ro;
  ro.nights = sim::RunOptions::nights_from(a.nights, a.years, "--");
  ro.seed = a.seed;
  ro.explain_top_k = a.explain;
  if (a.start) ro.start_mjd = astro::parse_time_mjd(*a.start);
  ro.background_store = true;  // the database written on the second core while the next night runs
  if (const std::string e = ro.validate("--"); !e.empty()) throw Error(e);
  if (a.out.empty()) throw Error("--out is required");
  if (a.adjust && !a.resume) throw Error("--adjust needs --resume");
  io::SurveyOutputOptions oo;
  oo.nights = ro.nights;
  oo.resume = a.resume;
  oo.force = a.force;
  oo.adjust = a.adjust;
  sim::SurveyRun run(*model, io::sim_params_from(config), ro,
                     io::database_store(a.out, config, *model, a.seed, oo));
  auto& output = dynamic_cast<io::SurveyOutput&>(*run.store());
  if (!output.adjusted().empty() && !a.quiet)
    fmt::print(stderr, "adjusted from night {}: {}\n", run.first_night(), fmt::join(output.adjusted(), ", "));

  const bool tty = isatty(STDERR_FILENO);
  const int nights = ro.nights, every = std::max(1, (nights - run.first_night()) / 20);
  run.run([&](const sim::RunProgress& p) {
    if (a.quiet) return;
    const int done = p.night - p.first_night + 1, total = nights - p.first_night;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double eta = el / done * (total - done);
    if (tty) {
      const int width = 30, fill = width * done / total;
      fmt::print(stderr, "\r[{}{}] night {}/{}  {} visits  {:.0f}/night  ETA {:.0f} s   ",
                 std::string(fill, '#'), std::string(width - fill, '.'), p.night + 1, nights, p.visits,
                 static_cast<double>(p.visits) / done, eta);
      if (p.night + 1 == nights) fmt::print(stderr, "\n");
    } else if (done % every == 0 || p.night + 1 == nights) {
      fmt::print(stderr, "night {}/{}: {} visits, {:.0f} per night, {:.0f} s elapsed, ETA {:.0f} s\n",
                 p.night + 1, nights, p.visits, static_cast<double>(p.visits) / done, el, eta);
    }
  });
  const sim::Summary s = run.summary();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!a.quiet) {
    fmt::print("{}", sim::format_summary(s));
    fmt::print("wall time              {:.1f} s ({} decisions this run, {:.3f} ms each in the scheduler)\n",
               wall, run.decisions(), run.decisions() ? 1e3 * run.decide_s() / run.decisions() : 0.0);
  }
  output.db().close();
}

}  // namespace

void add_simulate_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate a survey into an OpSim SQLite database");
  cmd->add_option("--out", args->out, "Output database")->required();
  cmd->add_option("--start", args->start, "Survey start (MJD or ISO date; default: the configuration's)");
  cmd->add_option("--nights", args->nights,
                  fmt::format("Survey length in nights, 1 to {} (default 365)", limits::kMaxNights));
  cmd->add_option("--years", args->years,
                  fmt::format("Survey length in years, up to {:g}", limits::kMaxNights / 365.25));
  cmd->add_option("--seed", args->seed, "Random seed (weather, dithering), a non-negative integer")
      ->check(seed_value());
  cmd->add_option(
      "--explain", args->explain,
      fmt::format("Keep the top K candidates of every decision (0 to {})", limits::kMaxExplainTopK));
  cmd->add_flag(
      "--resume", args->resume,
      "Continue the run in --out from its last completed night (or start it if --out does not exist)");
  cmd->add_flag("--force", args->force,
                "Replace an existing --out (once the new run's first night is committed)");
  cmd->add_flag(
      "--adjust", args->adjust,
      "With --resume: continue with a changed policy (scheduler, deep_drilling, footprint weights)");
  cmd->add_flag("--quiet", args->quiet, "No progress or summary");
  cmd->callback([&global, args] { run_simulate(global, *args); });
}

}  // namespace fbsched::app
