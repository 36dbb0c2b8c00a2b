#pragma once
// What looks wrong in a survey, in words, for the top of its report (issue 17): a band or region without
// visits, a region-band cell the paper observes and this survey does not, a low open-shutter fraction, a high
// median airmass, few pairs, rows skipped as bad.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fbsched::report {

// metrics: the document of metrics::to_json; nights: the survey's length.
std::vector<std::string> survey_flags(const nlohmann::json& metrics, int nights, std::size_t skipped_rows);

}  // namespace fbsched::report
