#pragma once
// Two surveys side by side (issue 17): `fbsched report A.db --compare B.db --out DIR` writes DIR/index.html
// with both surveys' Table 5 and Table 6 and their differences (B - A), the pair fractions, difference maps
// of the co-added depth per band on one colour scale, and the two alt/az densities side by side; and
// DIR/compare.json with both metrics documents and their difference figure by figure.
#include <string>
#include <vector>

#include "fbsched/io/visit_table_reader.hpp"
#include "fbsched/metrics/metrics.hpp"

namespace fbsched::report {

std::vector<std::string> write_compare_report(const std::string& a_db, const std::string& b_db,
                                              const std::string& out_dir,
                                              const metrics::MetricsParams& params,
                                              const io::ReadOptions& read = {});

}  // namespace fbsched::report
