#include "fbsched/io/survey_so_far.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <map>

#include "fbsched/io/too_events.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::io {

std::vector<scheduler::TooEvent> received_too_events(const OpsimDb& db, const scheduler::TooParams& too) {
  std::vector<scheduler::TooEvent> out;
  scheduler::TooParams seen = too;
  for (const sim::TooEventRow& row : db.too_events()) {
    if (row.source == "file") continue;
    try {
      scheduler::TooEvent e = parse_too_event(nlohmann::json::parse(row.definition), seen, -INFINITY, row.id);
      e.source = row.source;
      seen.events.push_back(e);
      out.push_back(std::move(e));
    } catch (const std::exception& x) {
      throw Error(fmt::format("{}: table too_events: {}", db.path(), x.what()));
    }
  }
  return out;
}

SurveySoFar read_survey_so_far(const std::string& path, const Config& config,
                               const scheduler::TooParams& too) {
  const OpsimDb db = OpsimDb::open(path, false);
  std::map<std::string, std::string> info;
  for (auto& [k, v] : db.read_info()) info[k] = v;
  if (!info.count("start_mjd") || !info.count("seed"))
    throw Error(
        fmt::format("{} is not a survey database fbsched wrote (no start_mjd or seed in its info)", path));
  // The configuration it was made with, key by key.
  std::vector<std::string> differ;
  std::map<std::string, std::string> mine;
  for (const auto& [k, v] : config.flatten()) mine["config." + k] = v;
  for (const auto& [k, v] : mine) {
    auto it = info.find(k);
    if (it == info.end() || it->second != v) differ.push_back(k);
  }
  for (const auto& [k, v] : info)
    if (k.rfind("config.", 0) == 0 && !mine.count(k)) differ.push_back(k);
  if (!differ.empty()) {
    if (differ.size() > 5) differ.resize(5), differ.push_back("...");
    throw Error(fmt::format("{} was made with another configuration ({}): give its --config", path,
                            fmt::join(differ, ", ")));
  }
  SurveySoFar s;
  const std::string& start = info["start_mjd"];
  s.start_mjd = std::strtod(start.c_str(), nullptr);
  if (!std::isfinite(s.start_mjd))
    throw Error(fmt::format("{}: info start_mjd '{:.20}' is not a date", path, start));
  const std::string& seed = info["seed"];
  if (std::from_chars(seed.data(), seed.data() + seed.size(), s.seed).ec != std::errc())
    throw Error(fmt::format("{}: info seed '{:.20}' is not a seed", path, seed));
  s.visits = db.visits();
  s.explanations = db.explanations();
  s.received = received_too_events(db, too);
  return s;
}

}  // namespace fbsched::io
