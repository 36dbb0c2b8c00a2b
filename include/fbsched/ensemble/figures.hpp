#pragma once
// An ensemble's figures (issue 16): every number of a realisation's metrics (the `fbsched metrics --json`
// document) by its dotted path, e.g. "open_shutter_fraction", "bands.u.visits", "regions.WFD.r.coadd_median",
// "regions.WFD.pair_fraction_median"; the statistics over realisations; realisations.csv and summary.json.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fbsched/ensemble/stats.hpp"

namespace fbsched::ensemble {

using Figures = std::map<std::string, double>;  // NaN: the realisation does not have it (e.g. no visit)

// The numeric leaves of a metrics document (arrays, i.e. histograms, are left out; null is NaN).
Figures flatten_figures(const nlohmann::json& metrics);

// One simulated survey of the ensemble: a configuration (by its label, "A" or "B") under one weather seed.
struct Realisation {
  std::string label;
  std::uint64_t seed = 0;
  Figures figures;
  double wall_s = 0.0;  // this run's share of the ensemble's wall time (not part of the summary)
  // The fingerprint of the ensemble it belongs to (its manifest: configurations, nights, start, metrics
  // grid), so a record copied from another ensemble is never mixed in on a resume (issue 23).
  std::string ensemble;
  nlohmann::json to_json() const;
  static Realisation from_json(const nlohmann::json& j);
};

struct Configuration {
  std::string label, path, hash;  // path "" for the built-in defaults
};

// The summary document: {"realisations", "seeds", "method", "confidence", "configurations", "figures" (A's),
// "figures_compare" (B's, with a comparison), "compare": {NAME: {"diff_mean", "diff_std", "ci95",
// "significant", "n"}}}. realisations must hold, for every configuration, one record per seed; the result
// does not depend on their order.
nlohmann::json summarize(const std::vector<Configuration>& configurations,
                         const std::vector<std::uint64_t>& seeds,
                         const std::vector<Realisation>& realisations, const StatsOptions& stats,
                         const nlohmann::json& extra = nlohmann::json::object());

// One row per realisation (configuration, seed, then every figure in name order).
std::string realisations_csv(const std::vector<Realisation>& realisations);

// The headline figures of a summary as a text table (means with their intervals, and B - A).
std::string format_summary_table(const nlohmann::json& summary);

// The figures a table or report leads with: Table 5, pairs, gaps, visits per band, Table 6 cells.
std::vector<std::string> headline_figures(const nlohmann::json& figures);

}  // namespace fbsched::ensemble
