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
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/run_info.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/sim/summary.hpp"
#include "fbsched/sim/survey_output.hpp"
#include "fbsched/train/validate.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/file_lock.hpp"
#include "fbsched/util/limits.hpp"

namespace fbsched::app {
namespace {

struct SimArgs {
  std::string out;
  std::optional<std::string> start;  // given empty is an error, not the default
  std::optional<int> nights;
  std::optional<double> years;
  std::uint64_t seed = 1;
  int explain = 0;
  bool resume = false, force = false, quiet = false, adjust = false;
};

void run_simulate(const GlobalOptions& global, const SimArgs& a) {
  const auto wall0 = std::chrono::steady_clock::now();
  io::Config config = train::load_validated_config(global.config_path);
  auto model = io::SurveyModel::build(config);
  if (a.start) model->start_mjd = astro::parse_time_mjd(*a.start);
  if (a.nights && a.years) throw Error("give --nights or --years, not both");
  constexpr double kMaxYears = limits::kMaxNights / 365.25;
  if (a.nights && !(*a.nights >= 1 && *a.nights <= limits::kMaxNights))
    throw Error(fmt::format("--nights {} is out of range [1, {}]", *a.nights, limits::kMaxNights));
  if (a.years && !(*a.years > 0.0 && *a.years <= kMaxYears))
    throw Error(fmt::format("--years {} is out of range (0, {:g}]", *a.years, kMaxYears));
  // Less than half a night is no survey (1e-9 years ran one night in silence).
  if (a.years && *a.years * 365.25 < 0.5)
    throw Error(fmt::format("--years {:g} is less than one night (give --nights N or at least --years 0.0014)",
                            *a.years));
  const int nights =
      a.nights ? *a.nights : (a.years ? std::max(1, static_cast<int>(std::lround(*a.years * 365.25))) : 365);
  if (a.explain < 0 || a.explain > limits::kMaxExplainTopK)
    throw Error(fmt::format("--explain {} is out of range [0, {}]", a.explain, limits::kMaxExplainTopK));
  limits::check_memory(limits::simulation_bytes(model->grid.size(), nights, a.explain),
                       fmt::format("a {}-night simulation", nights).c_str());
  if (a.out.empty()) throw Error("--out is required");
  if (a.adjust && !a.resume) throw Error("--adjust needs --resume");

  sim::SimParams sp = sim::sim_params_from(config);
  sp.explain_top_k = a.explain;
  sim::Simulator sim(*model, a.seed, sp);
  sim::SurveyOutputOptions oo;
  oo.nights = nights;
  oo.resume = a.resume;
  oo.force = a.force;
  oo.adjust = a.adjust;
  sim::SurveyOutput output(a.out, config, *model, sim, a.seed, oo);
  const int first = output.first_night();
  if (!output.adjusted().empty() && !a.quiet)
    fmt::print(stderr, "adjusted from night {}: {}\n", first, fmt::join(output.adjusted(), ", "));

  const bool tty = isatty(STDERR_FILENO);
  const int every = std::max(1, (nights - first) / 20);
  std::int64_t visits = 0, decisions = 0;
  double decide_s = 0.0;
  {
    for (int n = first; n < nights; ++n) {
      const sim::NightResult r = sim.run_night(n);
      output.write_night(r);
      visits += static_cast<std::int64_t>(r.visits.size());
      decisions += r.decisions;
      decide_s += r.decide_s;
      if (!a.quiet) {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        const int done = n - first + 1, total = nights - first;
        const double eta = el / done * (total - done);
        if (tty) {
          const int width = 30, fill = width * done / total;
          fmt::print(stderr, "\r[{}{}] night {}/{}  {} visits  {:.0f}/night  ETA {:.0f} s   ",
                     std::string(fill, '#'), std::string(width - fill, '.'), n + 1, nights, visits,
                     static_cast<double>(visits) / done, eta);
          if (n + 1 == nights) fmt::print(stderr, "\n");
        } else if (done % every == 0 || n + 1 == nights) {
          fmt::print(stderr, "night {}/{}: {} visits, {:.0f} per night, {:.0f} s elapsed, ETA {:.0f} s\n",
                     n + 1, nights, visits, static_cast<double>(visits) / done, el, eta);
        }
      }
    }
    output.finish();
  }
  const sim::Summary s = sim::summarize(output.db(), *model);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!a.quiet) {
    fmt::print("{}", sim::format_summary(s));
    fmt::print("wall time              {:.1f} s ({} decisions this run, {:.3f} ms each in the scheduler)\n",
               wall, decisions, decisions ? 1e3 * decide_s / decisions : 0.0);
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
