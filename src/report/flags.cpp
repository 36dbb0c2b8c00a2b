#include "fbsched/report/flags.hpp"

#include <fmt/format.h>

#include "fbsched/metrics/paper.hpp"
#include "fbsched/sky/bands.hpp"

namespace fbsched::report {

std::vector<std::string> survey_flags(const nlohmann::json& m, int nights, std::size_t skipped_rows) {
  std::vector<std::string> flags;
  auto number = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
  if (m.value("visits", 0L) == 0) {
    flags.push_back("The survey has no visits.");
    return flags;
  }
  for (char b : sky::kBandNames) {
    const auto& x = m["bands"][std::string(1, b)];
    if (x.value("visits", 0L) == 0) flags.push_back(fmt::format("No visit in {}.", b));
  }
  // Region-band cells the paper's survey observes (its Table 6) and this one does not.
  const auto& t6 = metrics::paper_results()["table6"]["modified_feature_based"];
  for (auto r = t6.begin(); r != t6.end(); ++r) {
    if (!m["regions"].contains(r.key())) continue;
    for (auto b = r.value().begin(); b != r.value().end(); ++b)
      if (!std::isfinite(number(m["regions"][r.key()][b.key()]["coadd_median"])))
        flags.push_back(
            fmt::format("{} has no visit in {} (the paper's survey observes it).", r.key(), b.key()));
  }
  const double osf = number(m["open_shutter_fraction"]), airmass = number(m["median_airmass"]);
  if (osf < 0.6)
    flags.push_back(
        fmt::format("The open-shutter fraction is {:.3f}, below 0.6 (the paper's is 0.705).", osf));
  if (airmass > 1.3)
    flags.push_back(fmt::format("The median airmass is {:.3f}, above 1.3 (the paper's is 1.10).", airmass));
  if (m["regions"].contains("WFD")) {
    const double pairs = number(m["regions"]["WFD"]["pair_fraction_median"]);
    if (pairs < 0.3 && nights >= 30)
      flags.push_back(
          fmt::format("Only {:.2f} of WFD g/r/i visits have a pair in the window (median per cell).", pairs));
  }
  // A footprint region whose cells are partly never visited over a year or more (NES north of about +18 deg
  // never rises above the airmass limit): the survey leaves part of its own footprint out.
  if (nights >= 365)
    for (auto r = m["regions"].begin(); r != m["regions"].end(); ++r) {
      if (r.key() == "DD") continue;
      const int cells = r.value().value("cells", 0), visited = r.value().value("cells_visited", cells);
      if (cells > 0 && visited < 0.9 * cells)
        flags.push_back(fmt::format("{:.0f}% of {} ({} of {} cells) was never visited.",
                                    100.0 * (cells - visited) / cells, r.key(), cells - visited, cells));
    }
  // Deep drilling fields without a band over a year or more (their sequences lack it, or it never fits).
  if (nights >= 365 && m.contains("dd_visits"))
    for (auto f = m["dd_visits"].begin(); f != m["dd_visits"].end(); ++f) {
      if (f.value().value("total", 0L) == 0) {
        flags.push_back(fmt::format("Deep drilling field {} has no visit.", f.key()));
        continue;
      }
      std::string missing;
      for (char b : sky::kBandNames)
        if (f.value().value(std::string(1, b), 0L) == 0)
          missing += (missing.empty() ? "" : ", ") + std::string(1, b);
      if (!missing.empty())
        flags.push_back(fmt::format("Deep drilling field {} has no visit in {}.", f.key(), missing));
    }
  if (skipped_rows > 0)
    flags.push_back(fmt::format("{} rows of the database were skipped as bad.", skipped_rows));
  return flags;
}

}  // namespace fbsched::report
