#pragma once
// SurveyMetrics as JSON with stable keys (the `fbsched metrics --json` contract; also the report's tables).
#include <nlohmann/json.hpp>

#include "fbsched/metrics/metrics.hpp"

namespace fbsched::metrics {

nlohmann::json to_json(const SurveyMetrics& m);

}  // namespace fbsched::metrics
