#include "fbsched/report/flags.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "fbsched/metrics/metrics_json.hpp"
#include "fbsched/sky/bands.hpp"

namespace fbsched::report {

std::vector<std::string> survey_flags(const nlohmann::json& m, int nights, std::size_t skipped_rows) {
  std::vector<std::string> flags;
  auto number = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
  if (m.value("visits", 0L) == 0) {
    flags.push_back("The survey has no visits.");
    return flags;
  }
  // The survey's own bands (its footprint's weights; issue 27): a telescope without u is not told it
  // has no u visit. Older metrics without the list: the six LSST bands.
  const bool paper = m.value("paper_comparable", true);
  const std::string letters = metrics::band_letters(m);
  for (char b : letters) {
    const std::string k(1, b);
    if (m.contains("survey_bands") &&
        std::find(m["survey_bands"].begin(), m["survey_bands"].end(), k) == m["survey_bands"].end())
      continue;
    if (m["bands"][k].value("visits", 0L) == 0) flags.push_back(fmt::format("No visit in {}.", b));
  }
  // Bands a region should have and lacks: the footprint gives the region a target weight in the band and
  // no cell of it has a visit there, over a lunation or more (u and y come in dark and bright time).
  if (nights >= 28)
    for (auto r = m["regions"].begin(); r != m["regions"].end(); ++r) {
      if (r.key() == "DD") continue;
      std::string missing;
      for (char b : letters) {
        const auto& x = r.value()[std::string(1, b)];
        if (x.value("target_weight", 0.0) > 0.0 && x.value("cells_visited", 1) == 0)
          missing += (missing.empty() ? "" : ", ") + std::string(1, b);
      }
      if (!missing.empty())
        flags.push_back(
            fmt::format("{} has no visit in {}, though its footprint weights ask for it.", r.key(), missing));
    }
  const double osf = number(m["open_shutter_fraction"]), airmass = number(m["median_airmass"]);
  if (osf < 0.6)
    flags.push_back(fmt::format("The open-shutter fraction is {:.3f}, below 0.6{}.", osf,
                                paper ? " (the paper's is 0.705)" : ""));
  // High airmass against the survey's own horizon: 60 percent of the way from zenith to the scheduler's
  // airmass limit (1.3 for the LSST's 1.5).
  {
    const nlohmann::json reach = m.value("reach", nlohmann::json::object());
    const double limit = number(reach.value("airmass_max", nlohmann::json()));
    const double high = std::isfinite(limit) ? 1.0 + 0.6 * (limit - 1.0) : 1.3;
    if (airmass > high)
      flags.push_back(fmt::format(
          "The median airmass is {:.3f}, above {:.2f} (60% of the way to the "
          "scheduler's limit {:.2f}){}.",
          airmass, high, std::isfinite(limit) ? limit : 1.5, paper ? "; the paper's is 1.10" : ""));
  }
  if (m["regions"].contains("WFD")) {
    const double pairs = number(m["regions"]["WFD"]["pair_fraction_median"]);
    if (pairs < 0.3 && nights >= 30)
      flags.push_back(
          fmt::format("Only {:.2f} of WFD g/r/i visits have a pair in the window (median per cell).", pairs));
  }
  // Cells of a region that can never be observed: they never rise above the scheduler's airmass horizon
  // at this site (NES north of about +18 deg from Cerro Pachon at airmass 1.5), whatever the survey's length.
  for (auto r = m["regions"].begin(); r != m["regions"].end(); ++r) {
    const int cells = r.value().value("cells", 0), never = r.value().value("cells_never_observable", 0);
    if (cells > 0 && never > 0) {
      const auto& dec = r.value()["never_observable_dec_deg"];
      const nlohmann::json reach = m.value("reach", nlohmann::json::object());
      const double lat = number(reach.value("site_lat_deg", nlohmann::json())),
                   airmass = number(reach.value("airmass_max", nlohmann::json()));
      flags.push_back(fmt::format(
          "{:.0f}% of {} ({} of {} cells, Dec {:+.0f} to {:+.0f} deg) can never be observed: it never rises "
          "above the scheduler's airmass limit{}.",
          100.0 * never / cells, r.key(), never, cells, number(dec[0]), number(dec[1]),
          std::isfinite(lat) && std::isfinite(airmass)
              ? fmt::format(" (airmass {:g}, altitude {:.1f} deg) from latitude {:+.1f} deg", airmass,
                            std::asin(1.0 / airmass) * 180.0 / 3.14159265358979323846, lat)
              : std::string(" at this site")));
    }
  }
  // A footprint region whose cells are partly never visited over a year or more, beyond those that can
  // never be observed: the survey leaves part of its own footprint out.
  if (nights >= 365)
    for (auto r = m["regions"].begin(); r != m["regions"].end(); ++r) {
      if (r.key() == "DD") continue;
      const int cells = r.value().value("cells", 0), visited = r.value().value("cells_visited", cells),
                reachable = cells - r.value().value("cells_never_observable", 0);
      if (reachable > 0 && visited < 0.9 * reachable)
        flags.push_back(
            fmt::format("{:.0f}% of the observable part of {} ({} of {} cells) was never visited.",
                        100.0 * (reachable - visited) / reachable, r.key(), reachable - visited, reachable));
    }
  // Deep drilling fields short of their sequences: a band of a field's sequences never begun over a year or
  // more, or the sequences begun delivering under 80 percent of their visits (cut short by the field
  // setting, the night ending or the weather) over a lunation or more.
  std::map<std::string, std::vector<std::string>> unasked_by_bands;  // bands -> fields
  if (m.contains("dd_visits"))
    for (auto f = m["dd_visits"].begin(); f != m["dd_visits"].end(); ++f) {
      const nlohmann::json seq = m.contains("dd_sequences")
                                     ? m["dd_sequences"].value(f.key(), nlohmann::json::object())
                                     : nlohmann::json::object();
      if (nights >= 365 && f.value().value("total", 0L) == 0) {
        flags.push_back(fmt::format("Deep drilling field {} has no visit.", f.key()));
        continue;
      }
      std::string missing, unasked, short_of;
      for (char c : letters) {
        const std::string b(1, c);
        const auto& q = seq.value(b, nlohmann::json::object());
        const long visits = metrics::dd_band_visits(m, f.key(), b);
        const int per = q.value("visits_per_sequence", -1), begun = q.value("nights", 0);
        // A band the survey observes and the field never gets over a year: its sequences ask for it and it
        // never fitted, or they do not ask for it (said apart: a choice of the configuration, still one a
        // reader should see). per -1: not known (another scheduler's database).
        const bool observed = m["bands"].value(b, nlohmann::json::object()).value("visits", 0L) > 0;
        if (nights >= 365 && observed && visits == 0) {
          std::string& list = per != 0 ? missing : unasked;
          list += (list.empty() ? "" : ", ") + b;
        }
        if (nights >= 28 && per > 0 && begun > 0) {
          const double share = static_cast<double>(visits) / (static_cast<double>(begun) * per);
          if (share < 0.8)
            short_of += fmt::format("{}{} {} of {} ({:.0f}%)", short_of.empty() ? "" : ", ", b, visits,
                                    static_cast<long>(begun) * per, 100.0 * share);
        }
      }
      if (!missing.empty())
        flags.push_back(fmt::format("Deep drilling field {} has no visit in {}.", f.key(), missing));
      if (!unasked.empty()) unasked_by_bands[unasked].push_back(f.key());
      if (!short_of.empty())
        flags.push_back(fmt::format(
            "Deep drilling field {} is short of its sequences: visits taken of those its sequences begun "
            "ask for: {}.",
            f.key(), short_of));
    }
  // Bands no field's sequences take, said once for the fields that share them.
  for (const auto& [bands, fields] : unasked_by_bands)
    flags.push_back(
        fields.size() == 1
            ? fmt::format("Deep drilling field {} has no deep drilling visit in {}: its sequences "
                          "(deep_drilling) take none.",
                          fields[0], bands)
            : fmt::format("Deep drilling fields {} have no deep drilling visit in {}: their "
                          "sequences (deep_drilling) take none.",
                          fmt::join(fields, ", "), bands));
  if (skipped_rows > 0)
    flags.push_back(fmt::format("{} rows of the database were skipped as bad.", skipped_rows));
  return flags;
}

}  // namespace fbsched::report
