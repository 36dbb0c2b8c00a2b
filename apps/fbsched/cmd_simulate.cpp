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

// Keys an --adjust may change: the policy (paper: adjustability), i.e. the scheduler and deep drilling
// sections and the footprint's per-band weights. Everything else describes the environment or the
// observatory.
bool policy_key(const std::string& key) {
  return key.rfind("config.scheduler.", 0) == 0 || key.rfind("config.deep_drilling.", 0) == 0 ||
         key == "theta" || key == "basis_functions" || key == "constraints";
}

// Region lists equal but for their weights.
bool only_weights_differ(const std::string& old_text, const std::string& new_text) {
  try {
    const YAML::Node a = YAML::Load(old_text), b = YAML::Load(new_text);
    if (!a.IsSequence() || !b.IsSequence() || a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!a[i].IsMap() || !b[i].IsMap() || a[i].size() != b[i].size()) return false;
      for (const auto& kv : a[i]) {
        const std::string k = kv.first.as<std::string>();
        if (k == "weights") continue;
        if (!b[i][k] || YAML::Dump(b[i][k]) != YAML::Dump(kv.second)) return false;
      }
    }
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

void check_output_directory(const std::string& out) {
  const std::filesystem::path p(out);
  const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  if (!std::filesystem::is_directory(dir))
    throw Error(fmt::format("output directory {} does not exist", dir.string()));
  if (std::filesystem::is_directory(p)) throw Error(fmt::format("--out {} is a directory", out));
  if (::access(dir.c_str(), W_OK) != 0)
    throw Error(fmt::format("output directory {} is not writable", dir.string()));
}

// The temporary name a new database is built under: hidden, beside --out (so the rename is atomic).
std::string partial_path(const std::string& out) {
  const std::filesystem::path p(out);
  return (p.parent_path() / ("." + p.filename().string() + ".partial")).string();
}

// Resume trusts nothing read back (issue 13): the nights are 0..N-1 with the times this configuration
// gives them, every visit belongs to one of them, and the run is not being shortened. Returns the first
// night to simulate.
int check_resumable(const io::OpsimDb& db, const sim::Simulator& sim, int nights) {
  const std::vector<io::NightRow> rows = db.nights();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const io::NightRow& r = rows[i];
    if (r.night != static_cast<int>(i))
      throw Error(fmt::format("cannot resume {}: table nights has night {} where night {} belongs", db.path(),
                              r.night, i));
    const double expected = sim.night_times(r.night).evening_night_mjd;
    if (!(std::fabs(r.start_mjd - expected) < 1.0 / 86400.0))
      throw Error(
          fmt::format("cannot resume {}: night {} starts at MJD {:.6f}, not at {:.6f} as this "
                      "configuration gives",
                      db.path(), r.night, r.start_mjd, expected));
    if (r.end_mjd > sim.night_times(r.night).morning_night_mjd + 1.0 / 86400.0)
      throw Error(fmt::format("cannot resume {}: night {} ends after its morning", db.path(), r.night));
  }
  const int done = static_cast<int>(rows.size());
  if (nights < done)
    throw Error(
        fmt::format("cannot resume {} for {} nights: it already holds {} (a resume never shortens a "
                    "survey)",
                    db.path(), nights, done));
  return done;
}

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
  const auto info = sim::run_info(config, a.seed, model->start_mjd, sim.scheduler());

  if (a.resume && a.force) throw Error("give --resume or --force, not both");
  check_output_directory(a.out);
  // One writer per output for the whole run; then nothing at --out changes until a night is committed.
  const util::FileLock lock(a.out);
  const std::string partial = partial_path(a.out);
  for (const char* ext : {"", "-journal"}) std::filesystem::remove(partial + ext);  // a killed start's
  const bool resume = a.resume && std::filesystem::exists(a.out);
  if (!a.resume && std::filesystem::exists(a.out) && !a.force)
    throw Error(fmt::format("{} exists (use --force to overwrite or --resume to continue)", a.out));

  std::optional<io::OpsimDb> db;
  int first = 0;
  bool in_place = resume;
  if (resume) {
    db.emplace(io::OpsimDb::open(a.out, true));
    // Everything but the survey length must match; with --adjust, the policy may change.
    std::vector<std::string> differ, adjusted;
    std::map<std::string, std::string> old;
    for (auto& [k, v] : db->read_info()) old[k] = v;
    for (const auto& [k, v] : info) {
      if (k == "fbsched_version") continue;
      auto it = old.find(k);
      if (it != old.end() && it->second == v) continue;
      const bool weights =
          k == "config.footprint.regions" && it != old.end() && only_weights_differ(it->second, v);
      if (a.adjust && it != old.end() && (policy_key(k) || weights))
        adjusted.push_back(k);
      else
        differ.push_back(k);
    }
    for (const auto& kv : old) {
      const std::string& k = kv.first;  // (clang 14 cannot capture a structured binding)
      if (k.rfind("config.", 0) == 0 &&
          std::none_of(info.begin(), info.end(), [&](const auto& p) { return p.first == k; }))
        differ.push_back(k);
    }
    if (!differ.empty())
      throw Error(fmt::format(
          "cannot resume {}: it was made with a different configuration ({}){}", a.out,
          fmt::join(differ, ", "),
          a.adjust ? "; --adjust may change only the scheduler, deep_drilling and footprint weights" : ""));
    first = check_resumable(*db, sim, nights);
    // The state of the completed nights, checked (rows, then cells and fields against this grid) before
    // anything is written back.
    {
      std::vector<io::VisitRow> done = db->visits();
      std::vector<io::ExplanationRow> why = db->explanations();
      std::erase_if(done, [&](const io::VisitRow& v) { return v.night >= first; });
      std::unordered_set<std::int64_t> ids;
      for (const io::VisitRow& v : done) ids.insert(v.id);
      std::erase_if(why, [&](const io::ExplanationRow& e) { return !ids.count(e.id); });
      try {
        sim.replay(done, why);
      } catch (const Error& e) {
        throw Error(fmt::format("cannot resume {}: {}", a.out, e.what()));
      }
    }
    if (!adjusted.empty()) {
      std::vector<std::pair<std::string, std::string>> rows;
      for (const std::string& k : adjusted) {
        rows.emplace_back(
            fmt::format("adjust.night.{:06d}.{}", first, k),
            fmt::format("{} -> {}", old[k], std::find_if(info.begin(), info.end(), [&](const auto& p) {
                                              return p.first == k;
                                            })->second));
      }
      for (const auto& kv : info) rows.push_back(kv);  // the configuration in force from now on
      for (const auto& kv : sim::policy_info(first, sim.scheduler())) rows.push_back(kv);
      db->write_info(rows);
      if (!a.quiet) fmt::print(stderr, "adjusted from night {}: {}\n", first, fmt::join(adjusted, ", "));
    }
    db->begin();
    db->truncate_after(first - 1);
    db->commit();
    if (nights > first) db->set_info("survey_nights", std::to_string(nights));
  } else {
    // A new database is built under a temporary name beside --out and renamed into place after its first
    // committed night: a run killed before then leaves --out as it was (absent, or the run --force replaces).
    db.emplace(io::OpsimDb::create(partial, false));
    auto rows = info;
    for (const auto& kv : sim::policy_info(0, sim.scheduler())) rows.push_back(kv);
    rows.emplace_back("survey_nights", std::to_string(nights));
    db->write_info(rows);
  }
  auto discard_partial = [&] {
    if (in_place) return;
    db.reset();
    for (const char* ext : {"", "-journal"}) std::filesystem::remove(partial + ext);
  };

  const bool tty = isatty(STDERR_FILENO);
  const int every = std::max(1, (nights - first) / 20);
  std::int64_t visits = 0, decisions = 0;
  double decide_s = 0.0;
  try {
    for (int n = first; n < nights; ++n) {
      const sim::NightResult r = sim.run_night(n);
      db->write_night(r.visits, r.explanations, r.row);
      if (!in_place) {
        db->close();
        db.reset();
        // A stale WAL beside the old file would be replayed into the new one: it goes first.
        for (const char* ext : {"-wal", "-shm"}) std::filesystem::remove(a.out + ext);
        std::filesystem::rename(partial, a.out);
        in_place = true;
        db.emplace(io::OpsimDb::open(a.out, true));
        db->enable_wal();
      }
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
    db->finish();
  } catch (...) {
    discard_partial();
    throw;
  }
  const sim::Summary s = sim::summarize(*db, *model);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!a.quiet) {
    fmt::print("{}", sim::format_summary(s));
    fmt::print("wall time              {:.1f} s ({} decisions this run, {:.3f} ms each in the scheduler)\n",
               wall, decisions, decisions ? 1e3 * decide_s / decisions : 0.0);
  }
  db->close();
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
