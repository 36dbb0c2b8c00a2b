#pragma once
// Tonight's forecast (sim::prenight_json) as a report page (a timeline hour by hour and band by band, the
// expected visits by region and band, each realisation, and the follow-ups pending).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fbsched/sim/prenight.hpp"

namespace fbsched::report {

// index.html (and prenight.json) in out_dir, written as every report page is (PageFiles); the files written.
std::vector<std::string> write_prenight_page(const std::string& out_dir, const nlohmann::json& forecast);

}  // namespace fbsched::report
