#include "fbsched/sky/depth_share.hpp"

#include <algorithm>
#include <cmath>

namespace fbsched::sky {

void DepthRanker::rank(std::span<const float> values, float* out) {
  const std::size_t m = values.size();
  const float* m5 = values.data();
  bins_.resize(m);
  int* __restrict bins = bins_.data();
  int* __restrict count = count_.data();
  // The range of the finite values: branch-free, std::min(lo, v) and std::max(hi, v) as selects.
  float lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < m; ++i) {
    const bool finite = std::isfinite(m5[i]);
    lo = finite && m5[i] < lo ? m5[i] : lo;
    hi = finite && hi < m5[i] ? m5[i] : hi;
  }
  if (!(lo <= hi)) return;  // nothing finite: nothing ranked
  if (!(hi > lo)) hi = lo + 1.0f;
  const float scale = kBins / (hi - lo) * (1.0f - 1e-6f);
  for (std::size_t i = 0; i < m; ++i) {
    // A non-finite value is binned at lo (the conversion of a NaN to int would be undefined), then marked -1.
    const bool finite = std::isfinite(m5[i]);
    const int k = static_cast<int>(((finite ? m5[i] : lo) - lo) * scale);
    const int clamped = k < 0 ? 0 : (k >= kBins ? kBins - 1 : k);
    bins[i] = finite ? clamped : -1;
  }
  for (std::size_t i = 0; i < m; ++i) ++count[bins[i] + 1];
  const int total = static_cast<int>(m) - count[0];
  count[0] = 0;
  // deeper / total in float, by a multiply with total's reciprocal in double, the same float bit for bit:
  // for integers 0 <= a <= b < 2^24 the exact quotient is never a float's rounding midpoint and is
  // relatively at least 2^-24 / b away from one, far beyond the double product's error of 2^-52 (test
  // QualityEcdf.ReciprocalMultiplyIsTheFloatDivision). A float division per bin cost ~30 us a ranking.
  // The running sum first (the histogram cleared as it is read), then the quotients, which vectorise.
  const double inv_total = 1.0 / total;
  deeper_.resize(kBins);
  int* __restrict deeper = deeper_.data();
  int running = 0;
  for (int k = kBins - 1; k >= 0; --k) {
    deeper[k] = running;
    running += count[k + 1];
    count[k + 1] = 0;
  }
  float* __restrict dtb = deeper_than_bin_.data();
  for (int k = 0; k < kBins; ++k) dtb[k] = static_cast<float>(deeper[k] * inv_total);
  for (std::size_t i = 0; i < m; ++i)
    if (bins[i] >= 0) out[i] = dtb[bins[i]];
}

}  // namespace fbsched::sky
