// The ensemble's runner (src/ensemble/runner.cpp): the realisations advance out of step, at most a night
// apart, so the sky snapshots they share are dropped behind the slowest and never pile up.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/scratch.hpp"
#include "fbsched/ensemble/runner.hpp"
#include "fbsched/io/config.hpp"

namespace fbsched::ensemble {
namespace {

// Three default realisations of 6 nights on 2 threads: the cache holds the nights the realisations are on
// (the slowest's and at most the next), not the whole survey's. Were nothing dropped, it would hold every
// snapshot computed.
TEST(EnsembleRunner, TheSharedSkyHoldsOnlyTheNightsUnderWay) {
  RunOptions o;
  o.out_dir = test::scratch("ensemble_sky");
  o.seeds = {3, 5, 8};
  o.nights = 6;
  o.threads = 2;
  o.metrics_nside = 16;
  Runner runner({Strategy{"A", "", io::Config()}}, o);
  const std::vector<Realisation> records = runner.run();
  ASSERT_EQ(records.size(), 3u);
  // Each realisation asks for each snapshot time of its nights: one shared computation each, 6 nights'.
  EXPECT_GT(runner.sky_snapshots_computed(), 6u * 50u);
  EXPECT_GT(runner.sky_snapshots_held_max(), 0u);
  // Two nights of six at most are under way at once: a third of the snapshots, with room for the nights'
  // different lengths.
  EXPECT_LE(static_cast<double>(runner.sky_snapshots_held_max()),
            0.5 * static_cast<double>(runner.sky_snapshots_computed()));
}

}  // namespace
}  // namespace fbsched::ensemble
