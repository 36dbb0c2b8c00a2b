#pragma once
// Calibration of the slew basis function's scale s1 by the paper's rule (section 4.2, Table 3): s1 is chosen
// "to ensure that 80% of the observed values of this basis function, for the visited states, in the
// simulations are between 0 and 1", i.e. s1 = 1 / (the 80th percentile of f1 over visited states), f1 in
// minutes. The paper's 0.43 was found on its own simulations; the rule, not the number, carries over.
#include <vector>

#include "fbsched/io/opsim_db.hpp"

namespace fbsched::train {

struct S1Calibration {
  double s1_per_min = 0.0;  // 1 / quantile of the slews
  double quantile_s = 0.0;  // that quantile of slewTime (s)
  double median_s = 0.0;    // the median slew (s), for context
  long visits = 0;          // survey visits used (deep drilling sequences are scripted: left out)
};

// From the visits of a simulated survey; quantile in (0, 1). Throws Error without survey visits.
S1Calibration calibrate_s1(const std::vector<sim::VisitRow>& visits, double quantile = 0.8);

}  // namespace fbsched::train
