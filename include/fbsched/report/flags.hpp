#pragma once
// What looks wrong in a survey, in words, for the top of its report (issues 17 and 28), judged against the
// survey's own configuration: a band without visits, a band a region's footprint weights ask for and the
// region lacks, cells of a region that never rise above the airmass limit, the part of a region never
// visited, deep drilling fields without a band of their sequences or short of the visits their sequences
// take, a low open-shutter fraction, a high median airmass, few pairs, rows skipped as bad.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fbsched::report {

// metrics: the document of metrics::to_json; nights: the survey's length.
std::vector<std::string> survey_flags(const nlohmann::json& metrics, int nights, std::size_t skipped_rows);

}  // namespace fbsched::report
