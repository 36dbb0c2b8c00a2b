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
#include "fbsched/metrics/figures.hpp"

namespace fbsched::ensemble {

// The record of one realisation and its figures (metrics/figures.hpp, where the report reads them too).
using metrics::Figures;
using metrics::flatten_figures;
using metrics::headline_figures;
using metrics::Realisation;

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

}  // namespace fbsched::ensemble
