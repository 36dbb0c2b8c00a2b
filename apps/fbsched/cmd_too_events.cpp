// `fbsched too-events`: target-of-opportunity alerts drawn at the production scheduler's rates (issue 26;
// sim/too_generator.hpp), written as the JSON list too.events reads, so that a study with follow-ups is
// `too: {events: events.json}`.
#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/too_events.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/sim/too_generator.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/files.hpp"

namespace fbsched::app {
namespace {

struct TooEventsArgs {
  std::string out, kinds = "gw,neutrino,solar_system";
  std::optional<std::string> start;
  double years = 10.0, scale = 1.0;
  std::uint64_t seed = 1;
  bool quiet = false;
};

void run_too_events(const GlobalOptions& g, const TooEventsArgs& a) {
  const io::Config config = setup::load_validated_config(g.config_path);
  sim::TooDrawParams p;
  p.seed = a.seed;
  p.start_mjd = a.start ? astro::parse_time_mjd(*a.start) : io::survey_start_from(config);
  p.years = a.years;
  p.scale = a.scale;
  p.site = io::site_from(config);
  p.gw = p.neutrino = p.solar_system = false;
  std::string rest = a.kinds;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string k = rest.substr(0, comma);
    rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
    if (k == "gw")
      p.gw = true;
    else if (k == "neutrino")
      p.neutrino = true;
    else if (k == "solar_system")
      p.solar_system = true;
    else
      throw Error(fmt::format("--kinds: unknown kind '{:.40}' (known: gw, neutrino, solar_system)", k));
  }
  const std::filesystem::path out(a.out);
  const std::filesystem::path dir =
      out.parent_path().empty() ? std::filesystem::path(".") : out.parent_path();
  if (!std::filesystem::is_directory(dir))
    throw Error(fmt::format("output directory {} does not exist", dir.string()));
  const std::vector<sim::DrawnEvent> events = sim::draw_too_events(p);
  const scheduler::TooParams too = io::scheduler_params_from(config).too;
  nlohmann::json list = nlohmann::json::array();
  std::map<std::string, int> by_kind;
  for (const sim::DrawnEvent& e : events) {
    if (std::none_of(too.sequences.begin(), too.sequences.end(),
                     [&](const scheduler::TooSequence& s) { return s.name == e.sequence; }))
      throw Error(fmt::format("event {}: its sequence '{}' is not in the configuration's too.sequences", e.id,
                              e.sequence));
    list.push_back({{"id", e.id},
                    {"kind", e.kind},
                    {"mjd", e.mjd},
                    {"ra_deg", e.ra_deg},
                    {"dec_deg", e.dec_deg},
                    {"radius_deg", e.radius_deg},
                    {"area_deg2", e.area_deg2},
                    {"expiry_days", e.expiry_days},
                    {"sequence", e.sequence}});
    ++by_kind[e.kind];
  }
  const std::string text = list.dump(1) + "\n";
  // What is written must read back as too.events reads it (from the survey's start).
  scheduler::TooParams check = too;
  check.events.clear();
  for (std::size_t k = 0; k < list.size(); ++k)
    check.events.push_back(io::parse_too_event(list[k], check, p.start_mjd, fmt::format("#{}", k)));
  util::write_file_atomically(a.out, text);
  if (a.quiet) return;
  std::string kinds;
  for (const auto& [k, n] : by_kind) kinds += fmt::format("{}{} {}", kinds.empty() ? "" : ", ", n, k);
  fmt::print("{} events from {} over {:g} years (seed {}): {}\nwrote {}\n", events.size(),
             astro::format_iso(p.start_mjd), p.years, p.seed, kinds.empty() ? "none" : kinds, a.out);
}

}  // namespace

void add_too_events_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<TooEventsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "too-events", "Target-of-opportunity alerts at the production scheduler's rates, for too.events");
  cmd->add_option("--seed", args->seed, "Random seed")->check(seed_value());
  cmd->add_option("--years", args->years, "Years from the start to draw alerts in (up to 30)")
      ->check(CLI::Range(0.001, 30.0));
  cmd->add_option("--start", args->start, "First alert time (MJD or ISO date; default: the survey start)");
  cmd->add_option("--scale", args->scale,
                  "rubin's scale of the gravitational-wave counts (1: 3 x each case over O5)")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--kinds", args->kinds, "Comma-separated: gw, neutrino, solar_system (default: all)");
  cmd->add_option("--out", args->out, "The JSON list of events")->required();
  cmd->add_flag("--quiet", args->quiet, "No summary");
  cmd->callback([&global, args] { run_too_events(global, *args); });
}

}  // namespace fbsched::app
