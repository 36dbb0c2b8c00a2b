#pragma once
// The empirical distribution of depth that Phi4 reads (paper Table 3: "the fraction of the sky's pairs in
// the band with a better five-sigma depth"), per band, over the cells at or below the scheduler's airmass
// limit at one time.
#include <span>
#include <vector>

namespace fbsched::sky {

// The ranked cells (at or below airmass_limit) and, per band, the share of them with a finite depth in that
// band that is deeper than each one's (band-major over the ranked cells: band b, ranked cell i at b m + i;
// 1 where the cell's own depth is not finite). Compact, so that a training population's cache of
// snapshots grows by a tenth, not by half. A visit's m5 is a constant of the time and the weather (the
// zenith seeing and the clouds) plus a part of the cell's own (sky, airmass), so the ranking does not
// depend on the weather: it is computed once per sky snapshot from that part, and shared by every weather
// realisation of the snapshot (an ensemble's, a training population's).
struct DepthShare {
  float airmass_limit = 0.0f;
  std::vector<int> ranked;    // the cells, in the sky snapshot's order
  std::vector<float> deeper;  // per band and ranked cell
};

// The ranking's histogram and scratch, kept between calls so that a ranking allocates nothing.
class DepthRanker {
 public:
  static constexpr int kBins = 4096;
  // out[i] = the share of the finite values of m5 deeper than m5[i]: an ECDF in kBins bins between their
  // extremes (values in one bin count as equal). The entries of a non-finite m5 are left as they are.
  void rank(std::span<const float> m5, float* out);

 private:
  std::vector<int> bins_, deeper_;
  std::vector<int> count_ = std::vector<int>(kBins + 1, 0);  // slot 0: the non-finite; bin k in slot k + 1
  std::vector<float> deeper_than_bin_ = std::vector<float>(kBins, 0.0f);
};

}  // namespace fbsched::sky
