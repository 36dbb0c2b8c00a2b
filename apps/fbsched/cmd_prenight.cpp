// `fbsched prenight`: tonight's forecast from a survey's state (issue 26; sim/prenight.hpp): N weather
// realisations of the night, summarised as a text table, JSON, or a report page.
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "commands.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/io/survey_so_far.hpp"
#include "fbsched/report/prenight_page.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/sim/prenight.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/parallel.hpp"

namespace fbsched::app {
namespace {

struct PrenightArgs {
  std::string db, night, out;
  int realisations = 8, threads = 0;
  bool json = false;
};

void run_prenight(const GlobalOptions& g, const PrenightArgs& a) {
  const io::Config config = setup::load_validated_config(g.config_path);
  auto model = io::SurveyModel::build(config);
  const io::SurveySoFar so_far = io::read_survey_so_far(a.db, config, model->scheduler.too);
  model->start_mjd = so_far.start_mjd;
  sim::SimParams sp = io::sim_params_from(config);
  sp.start_mjd = so_far.start_mjd;
  const sim::Simulator clock(*model, so_far.seed, sp);
  sim::PrenightOptions o;
  o.night = sim::prenight_night(clock, model->site, a.night);
  if (o.night < 0)
    throw Error(fmt::format("--night {}: before the survey's first night ({})", a.night,
                            astro::format_iso(clock.night_times(0).evening_night_mjd)));
  for (int k = 1; k <= a.realisations; ++k) o.seeds.push_back(static_cast<std::uint64_t>(k));
  o.threads = a.threads > 0 ? a.threads : util::hardware_threads();
  const sim::PrenightForecast f =
      sim::prenight(*model, sp, so_far.visits, so_far.explanations, so_far.received, o);
  const nlohmann::json j = sim::prenight_json(f);
  if (!a.out.empty()) report::write_prenight_page(a.out, j);
  if (a.json) {
    fmt::print("{}\n", j.dump(1));
    return;
  }
  fmt::print("night {}: {} to {} UTC, {} realisations\n", f.night, j["start_utc"].get<std::string>(),
             j["end_utc"].get<std::string>(), f.runs.size());
  fmt::print("visits median {:.0f} (10-90%: {:.0f} to {:.0f}), filter changes median {:.0f}\n",
             f.visits_median, f.visits_p10, f.visits_p90, f.filter_changes_median);
  fmt::print("hour (UTC)  ");
  for (char b : f.band_names.list("")) fmt::print("{:>6}", b);
  fmt::print("   expected visits (probability of any)\n");
  for (const auto& h : j["hours"]) {
    fmt::print("{:>10}  ", h["start_utc"].get<std::string>());
    for (char b : f.band_names.list("")) {
      const std::string k(1, b);
      fmt::print("{:>6}", h["expected_visits"][k].get<double>() >= 0.05
                              ? fmt::format("{:.0f}", h["expected_visits"][k].get<double>())
                              : std::string("."));
    }
    fmt::print("\n");
  }
  for (const sim::PendingFollowUp& p : f.pending)
    fmt::print("follow-up {} ({}): {} of {} visits so far, {:.1f} expected tonight; {}\n", p.id, p.sequence,
               p.visits_so_far, p.visits_planned, p.expected_tonight, p.outlook);
  if (!a.out.empty()) fmt::print("wrote {}/index.html\n", a.out);
}

}  // namespace

void add_prenight_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<PrenightArgs>();
  CLI::App* cmd =
      app.add_subcommand("prenight", "Tonight's forecast from a survey's state under weather realisations");
  cmd->add_option("--db", args->db, "The survey database (made with --config)")->required();
  cmd->add_option("--night", args->night,
                  "The night: its index, or a date (the night beginning that evening)")
      ->required();
  cmd->add_option("--realisations", args->realisations, "Weather realisations (seeds 1..N, up to 256)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--threads", args->threads, "Threads (default: all cores)")->check(CLI::Range(1, 256));
  cmd->add_option("--out", args->out,
                  "Write the forecast page (index.html, prenight.json) into this directory");
  cmd->add_flag("--json", args->json, "The forecast as JSON");
  cmd->callback([&global, args] { run_prenight(global, *args); });
}

}  // namespace fbsched::app
