#pragma once
// Axis ticks on round values: steps of 1, 2, 2.5 or 5 times a power of ten (after Heckbert, "Nice numbers for
// graph labels", Graphics Gems, 1990), all inside the data's range, labelled with just the decimals the step
// needs.
#include <string>
#include <vector>

namespace fbsched::report {

struct Ticks {
  double step = 0.0;
  int decimals = 0;
  std::vector<double> values;  // ascending, inside [lo, hi]
  std::string label(double v) const;
};

// At most max_ticks (>= 2) ticks inside [lo, hi], at least two when the range is positive and finite.
Ticks nice_ticks(double lo, double hi, int max_ticks);

}  // namespace fbsched::report
