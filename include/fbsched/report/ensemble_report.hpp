#pragma once
// The report of an ensemble (issue 16): `fbsched report --ensemble DIR --out R` writes R/index.html with the
// headline figures' means and 95 percent intervals (and B - A when the ensemble compared two
// configurations), the co-added depth per region and band with error bars beside the paper's values, the
// paired differences, and each headline figure's distribution over the realisations.
#include <string>
#include <vector>

namespace fbsched::report {

// Reads DIR/summary.json and the realisation records; returns the files written.
std::vector<std::string> write_ensemble_report(const std::string& ensemble_dir, const std::string& out_dir);

}  // namespace fbsched::report
