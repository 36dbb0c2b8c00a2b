#pragma once
// SurveyMetrics as JSON with stable keys (the `fbsched metrics --json` contract; also the report's tables).
#include <nlohmann/json.hpp>

#include "fbsched/metrics/metrics.hpp"

namespace fbsched::metrics {

nlohmann::json to_json(const SurveyMetrics& m);
// The bands of a metrics JSON in slot order ("ugrizy" for the LSST, and for metrics written before the
// telescope named its bands).
std::string band_letters(const nlohmann::json& metrics);
// A deep drilling field's visits in a band: the deep drilling visits themselves where the database says which
// they are (observation_reason, under dd_sequences), else every visit centred in the field (dd_visits).
long dd_band_visits(const nlohmann::json& metrics, const std::string& field, const std::string& band);

// The numeric leaves of b - a where both have them (null elsewhere): two surveys compared figure by figure.
nlohmann::json difference(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace fbsched::metrics
