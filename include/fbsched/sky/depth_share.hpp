#pragma once
// The empirical distribution of depth that Phi4 reads (paper Table 3: "the fraction of the sky's pairs in
// the band with a better five-sigma depth"), per band, over the cells at or below the scheduler's airmass
// limit at one time.
#include <span>
#include <vector>

#include "fbsched/sky/bands.hpp"

namespace fbsched::sky {

// Per band and cell (band-major, as the scheduler's pairs: band b, cell c at b n + c): the share of the
// ranked cells (at or below airmass_limit, with a finite depth) whose depth in that band is deeper; 1 for a
// cell not ranked. A visit's m5 is a constant of the time and the
// weather (the zenith seeing and the clouds) plus a part of the cell's own (sky, airmass), so the ranking
// does not depend on the weather: the table is computed once per sky snapshot from that part, and shared
// by every weather realisation of the snapshot (an ensemble's, a training population's).
struct DepthShare {
  float airmass_limit = 0.0f;
  std::vector<float> deeper;  // per pair
  std::vector<int> ranked;    // the cells the last ranking wrote (the rest are 1)
};

// The ranking's histogram and scratch, kept between calls so that a ranking allocates nothing.
class DepthRanker {
 public:
  static constexpr int kBins = 4096;
  // out_row[cells[i]] = the share of the finite values among m5[0 .. cells.size()) deeper than m5[i]: an
  // ECDF in kBins bins between their extremes (values in one bin count as equal). Entries of a non-finite
  // m5, and every entry not in cells, are left as they are.
  void rank(std::span<const int> cells, const float* m5, float* out_row);

 private:
  std::vector<int> bins_, deeper_;
  std::vector<int> count_ = std::vector<int>(kBins + 1, 0);  // slot 0: the non-finite; bin k in slot k + 1
  std::vector<float> deeper_than_bin_ = std::vector<float>(kBins, 0.0f);
};

}  // namespace fbsched::sky
