#include "fbsched/io/survey_output.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <unordered_set>

#include "fbsched/io/run_info.hpp"
#include "fbsched/io/too_events.hpp"
#include "fbsched/sim/record_rules.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::io {
namespace {

// Keys an adjusted resume may change: the policy (paper: adjustability), i.e. the scheduler and deep
// drilling sections and the footprint's per-band weights. Everything else describes the environment or the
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
    // A key with a null value is an optional limit not given (the schema's ~): the same as no key.
    auto value = [](const YAML::Node& m, const std::string& k) {
      const YAML::Node v = m[k];
      return v && !v.IsNull() ? YAML::Dump(v) : std::string();
    };
    for (std::size_t i = 0; i < a.size(); ++i) {
      const YAML::Node ai = a[i], bi = b[i];
      if (!ai.IsMap() || !bi.IsMap()) return false;
      for (const YAML::Node& m : {ai, bi})
        for (const auto& kv : m) {
          const std::string k = kv.first.as<std::string>();
          if (k != "weights" && value(ai, k) != value(bi, k)) return false;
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

// The temporary name a new database is built under: hidden, beside the output (so the rename is atomic).
std::string partial_path(const std::string& out) {
  const std::filesystem::path p(out);
  return (p.parent_path() / fmt::format(".{}.partial", p.filename().string())).string();
}

// Resume trusts nothing read back (issue 13): the nights are 0..N-1 with the times this configuration
// gives them, every visit belongs to one of them, and the run is not being shortened. Returns the first
// night to simulate.
int check_resumable(const io::OpsimDb& db, const sim::Simulator& sim, int nights) {
  const std::vector<sim::NightRow> rows = db.nights();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const sim::NightRow& r = rows[i];
    if (r.night != static_cast<int>(i))
      throw Error(fmt::format("cannot resume {}: table nights has night {} where night {} belongs", db.path(),
                              r.night, i));
    const double expected = sim.night_times(r.night).evening_night_mjd;
    const bool both_none = std::isnan(r.start_mjd) && std::isnan(expected);  // no astronomical night
    if (!both_none && !(std::fabs(r.start_mjd - expected) < 1.0 / 86400.0))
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

}  // namespace

SurveyOutput::SurveyOutput(const std::string& out, const io::Config& config, const sim::SurveyModel& model,
                           sim::Simulator& sim, std::uint64_t seed, const SurveyOutputOptions& o)
    : out_(out), partial_(partial_path(out)) {
  if (out.empty()) throw Error("--out is required");
  if (o.adjust && !o.resume) throw Error("--adjust needs --resume");
  if (o.resume && o.force) throw Error("give --resume or --force, not both");
  // The survey's nights inside the dates a database holds (a start in the year 1000 was simulated and then
  // refused by its own reader).
  if (!(model.start_mjd >= sim::kMinMjd && model.start_mjd + o.nights <= sim::kMaxMjd))
    throw Error(
        fmt::format("the survey start MJD {:.1f} is outside the supported dates (MJD {:g} to {:g}, "
                    "1585 to 2406)",
                    model.start_mjd, sim::kMinMjd, sim::kMaxMjd - o.nights));
  const auto info = run_info(config, seed, model.start_mjd, sim.scheduler());
  check_output_directory(out);
  // One writer per output for the whole run; then nothing at the output changes until a night is committed.
  lock_.emplace(out);
  for (const char* ext : {"", "-journal"}) std::filesystem::remove(partial_ + ext);  // a killed start's
  const bool resume = o.resume && std::filesystem::exists(out);
  if (!o.resume && std::filesystem::exists(out) && !o.force)
    throw Error(fmt::format("{} exists (use --force to overwrite or --resume to continue)", out));
  if (!resume) {
    // A new database is built under a temporary name beside the output and renamed into place after its
    // first committed night: a run killed before then leaves the output as it was (absent, or the run
    // --force replaces).
    db_.emplace(io::OpsimDb::create(partial_, false));
    auto rows = info;
    for (const auto& kv : policy_info(0, sim.scheduler())) rows.push_back(kv);
    rows.emplace_back("survey_nights", std::to_string(o.nights));
    db_->write_info(rows);
    if (o.place_now) place();
    return;
  }
  in_place_ = true;
  // A resume that fails (a truncated or damaged database) leaves no -wal or -shm files it made (issue 23).
  bool had_side_files = false;
  for (const char* ext : {"-wal", "-shm"}) had_side_files |= std::filesystem::exists(out + ext);
  try {
    resume_existing(out, sim, o, info);
  } catch (...) {
    db_.reset();
    if (!had_side_files) {
      std::error_code ec;
      for (const char* ext : {"-wal", "-shm"}) std::filesystem::remove(out + ext, ec);
    }
    throw;
  }
}

void SurveyOutput::resume_existing(const std::string& out, sim::Simulator& sim, const SurveyOutputOptions& o,
                                   const std::vector<std::pair<std::string, std::string>>& info) {
  db_.emplace(io::OpsimDb::open(out, true));
  // Everything but the survey length must match; with adjust, the policy may change.
  std::vector<std::string> differ;
  std::map<std::string, std::string> old;
  for (auto& [k, v] : db_->read_info()) old[k] = v;
  for (const auto& [k, v] : info) {
    // config_yaml is the same configuration as the config.* rows, whole (for report and metrics): they
    // carry the check.
    if (k == "fbsched_version" || k == "config_yaml") continue;
    auto it = old.find(k);
    if (it != old.end() && it->second == v) continue;
    const bool weights =
        k == "config.footprint.regions" && it != old.end() && only_weights_differ(it->second, v);
    if (o.adjust && it != old.end() && (policy_key(k) || weights))
      adjusted_.push_back(k);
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
        "cannot resume {}: it was made with a different configuration ({}){}", out, fmt::join(differ, ", "),
        o.adjust ? "; --adjust may change only the scheduler, deep_drilling and footprint weights" : ""));
  first_ = check_resumable(*db_, sim, o.nights);
  // Targets of opportunity received while the survey ran (the service, Python), before the visits that
  // follow them up are replayed, in the order they were received.
  for (const sim::TooEventRow& row : db_->too_events()) {
    if (row.source == "file") continue;
    try {
      nlohmann::json j = nlohmann::json::parse(row.definition);
      scheduler::TooEvent ev = parse_too_event(j, sim.scheduler().params().too, -INFINITY, row.id);
      ev.source = row.source;
      sim.add_too_event(std::move(ev));
    } catch (const std::exception& e) {
      throw Error(fmt::format("cannot resume {}: table too_events: {}", out, e.what()));
    }
  }
  // The state of the completed nights, checked (rows, then cells and fields against this grid) before
  // anything is written back.
  {
    std::vector<sim::VisitRow> done = db_->visits();
    std::vector<sim::ExplanationRow> why = db_->explanations();
    if (!o.keep_partial_night) std::erase_if(done, [&](const sim::VisitRow& v) { return v.night >= first_; });
    std::unordered_set<std::int64_t> ids;
    for (const sim::VisitRow& v : done) ids.insert(v.id);
    std::erase_if(why, [&](const sim::ExplanationRow& e) { return !ids.count(e.id); });
    try {
      sim.replay(done, why);
    } catch (const Error& e) {
      throw Error(fmt::format("cannot resume {}: {}", out, e.what()));
    }
  }
  if (!adjusted_.empty()) {
    std::vector<std::pair<std::string, std::string>> rows;
    for (const std::string& k : adjusted_) {
      rows.emplace_back(
          fmt::format("adjust.night.{:06d}.{}", first_, k),
          fmt::format("{} -> {}", old[k], std::find_if(info.begin(), info.end(), [&](const auto& p) {
                                            return p.first == k;
                                          })->second));
    }
    for (const auto& kv : info) rows.push_back(kv);  // the configuration in force from now on
    for (const auto& kv : policy_info(first_, sim.scheduler())) rows.push_back(kv);
    db_->write_info(rows);
  }
  if (!o.keep_partial_night) {
    db_->begin();
    db_->truncate_after(first_ - 1);
    db_->commit();
  }
  if (o.nights > first_) db_->set_info("survey_nights", std::to_string(o.nights));
}

SurveyOutput::~SurveyOutput() {
  if (in_place_) return;
  db_.reset();
  std::error_code ec;
  for (const char* ext : {"", "-journal"}) std::filesystem::remove(partial_ + ext, ec);
}

void SurveyOutput::write_night(const sim::NightResult& r) {
  db_->write_night(r.visits, r.explanations, r.row, r.too_events);
  if (!in_place_) place();
}

void SurveyOutput::place() {
  db_->close();
  db_.reset();
  // A stale WAL beside the old file would be replayed into the new one: it goes first.
  for (const char* ext : {"-wal", "-shm"}) std::filesystem::remove(out_ + ext);
  std::filesystem::rename(partial_, out_);
  in_place_ = true;
  db_.emplace(io::OpsimDb::open(out_, true));
  db_->enable_wal();
}

void SurveyOutput::write_too_events(const std::vector<sim::TooEventRow>& rows) {
  db_->write_too_events(rows);
}

void SurveyOutput::finish() {
  db_->finish();
}

sim::SurveyRun::StoreFactory database_store(std::string out, const Config& config,
                                            const sim::SurveyModel& model, std::uint64_t seed,
                                            SurveyOutputOptions options) {
  return [out = std::move(out), &config, &model, seed, options](sim::Simulator& sim) {
    return std::make_unique<SurveyOutput>(out, config, model, sim, seed, options);
  };
}

}  // namespace fbsched::io
