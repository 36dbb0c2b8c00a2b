// The alive-cell refresh against a plain reference on random masks: every code path (all cells alive with
// one code, a shorter list with one code, several codes) drops exactly the dead cells and counts each code.
#include <gtest/gtest.h>

#include <random>

#include "fbsched/scheduler/alive_cells.hpp"

namespace fbsched::scheduler {
namespace {

struct Reference {
  std::vector<int> alive;
  std::vector<int> counts;
};

Reference reference(const std::vector<std::uint8_t>& ex, int n, int bands, std::vector<int> alive, int lo,
                    int hi, std::vector<int> counts) {
  Reference r;
  for (int c : alive) {
    bool any = false;
    for (int b = 0; b < bands; ++b) {
      const std::uint8_t v = ex[static_cast<std::size_t>(b) * n + c];
      any = any || v == 0;
      if (v > lo && v <= hi) ++counts[v - 1];
    }
    if (any) r.alive.push_back(c);
  }
  r.counts = std::move(counts);
  return r;
}

// A random mask: up to 700 cells, 1-6 bands, 1-12 codes, a random share of the pairs excluded; alive is
// every cell or about three quarters of them.
struct RandomMask {
  int n, bands, codes;
  std::vector<std::uint8_t> ex;
  std::vector<int> alive;
};
RandomMask random_mask(std::mt19937_64& rng, bool all) {
  RandomMask r;
  r.n = 1 + static_cast<int>(rng() % 700);
  r.bands = 1 + static_cast<int>(rng() % 6);
  r.codes = 1 + static_cast<int>(rng() % 12);
  const double p_excluded = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  r.ex.assign(static_cast<std::size_t>(r.n) * r.bands, 0);
  for (auto& v : r.ex)
    if (std::uniform_real_distribution<double>(0.0, 1.0)(rng) < p_excluded)
      v = static_cast<std::uint8_t>(1 + rng() % r.codes);
  for (int c = 0; c < r.n; ++c)
    if (all || rng() % 4 != 0) r.alive.push_back(c);
  return r;
}

TEST(AliveCells, MatchesReferenceOnRandomMasks) {
  std::mt19937_64 rng(12);
  AliveCells kernel;
  for (int trial = 0; trial < 300; ++trial) {
    auto [n, bands, codes, ex, alive] = random_mask(rng, trial % 3 == 0);
    const int lo = static_cast<int>(rng() % codes);
    const int hi = trial % 2 == 0 ? lo + 1 : lo + static_cast<int>(rng() % (codes - lo + 1));
    std::vector<int> counts(codes, 7);
    const Reference want = reference(ex, n, bands, alive, lo, hi, counts);
    kernel.refresh(ex, n, bands, alive, lo, hi, counts);
    ASSERT_EQ(alive, want.alive) << "trial " << trial;
    ASSERT_EQ(counts, want.counts) << "trial " << trial << " codes (" << lo << ", " << hi << "]";
  }
}

// collect() is refresh() and then the feasible pairs of the cells left, band-major: on random masks, for
// no code, one code and several.
TEST(AliveCells, CollectIsRefreshThenTheFeasiblePairs) {
  std::mt19937_64 rng(29);
  AliveCells kernel;
  for (int trial = 0; trial < 300; ++trial) {
    auto [n, bands, codes, ex, alive] = random_mask(rng, trial % 3 == 0);
    const int lo = static_cast<int>(rng() % codes);
    const int kind = trial % 3;  // no code, one code, several
    const int hi = kind == 0 ? lo : (kind == 1 ? lo + 1 : lo + static_cast<int>(rng() % (codes - lo + 1)));
    std::vector<int> counts(codes, 3);
    const Reference want = reference(ex, n, bands, alive, lo, hi, counts);
    std::vector<int> want_pairs;
    for (int b = 0; b < bands; ++b)
      for (int c : want.alive)
        if (ex[static_cast<std::size_t>(b) * n + c] == 0) want_pairs.push_back(b * n + c);
    std::vector<int> pairs = {-1, -2};  // stale contents are replaced
    kernel.collect(ex, n, bands, alive, lo, hi, counts, pairs);
    ASSERT_EQ(alive, want.alive) << "trial " << trial;
    ASSERT_EQ(counts, want.counts) << "trial " << trial << " codes (" << lo << ", " << hi << "]";
    ASSERT_EQ(pairs, want_pairs) << "trial " << trial;
  }
}

TEST(AliveCells, EveryPairExcludedLeavesNoCell) {
  AliveCells kernel;
  const int n = 50;
  std::vector<std::uint8_t> ex(n * 6, 2);
  std::vector<int> alive(n);
  for (int c = 0; c < n; ++c) alive[c] = c;
  std::vector<int> counts(3, 0);
  kernel.refresh(ex, n, 6, alive, 1, 2, counts);
  EXPECT_TRUE(alive.empty());
  EXPECT_EQ(counts, (std::vector<int>{0, n * 6, 0}));
}

TEST(AliveCells, RejectsInconsistentArguments) {
  AliveCells kernel;
  std::vector<std::uint8_t> ex(10, 0);
  std::vector<int> alive = {0, 1};
  std::vector<int> counts(2, 0);
  EXPECT_THROW(kernel.refresh(ex, 10, 6, alive, 0, 1, counts), std::exception);  // mask too short
  EXPECT_THROW(kernel.refresh(ex, 10, 1, alive, 0, 3, counts), std::exception);  // counts too short
}

}  // namespace
}  // namespace fbsched::scheduler
