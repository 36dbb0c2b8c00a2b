#pragma once
// A survey's figures (issue 16): every number of its metrics document (the `fbsched metrics --json`
// document) by its dotted path, e.g. "open_shutter_fraction", "bands.u.visits", "regions.WFD.r.coadd_median";
// and the record of one realisation of an ensemble, as the ensemble writes it and the report reads it.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fbsched::metrics {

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

// The figures a table or report leads with: Table 5, pairs, gaps, visits per band, Table 6 cells.
std::vector<std::string> headline_figures(const nlohmann::json& figures);

}  // namespace fbsched::metrics
