#pragma once
// The paper's published results (Tables 5 and 6, config/paper_results.json compiled in) and a survey's
// metrics beside them: `fbsched metrics --paper`, its JSON `paper` key, and the report's tables.
#include <nlohmann/json.hpp>
#include <string_view>

namespace fbsched::metrics {

std::string_view paper_results_text();
const nlohmann::json& paper_results();

// Beside the paper, from the JSON of to_json(): {"source", "table5": {figure: {ours, paper, difference,
// opsim_v4}}, "table6": {region: {band: {ours_median, paper_median, difference, ours_variance,
// paper_variance, opsim_v4_median}}}, "table6_short": cells more than tolerance_mag shallower than the
// paper's median (or with no visit), "table6_cells": cells compared}. difference = ours - paper.
nlohmann::json paper_comparison(const nlohmann::json& metrics, double tolerance_mag = 0.1);

}  // namespace fbsched::metrics
