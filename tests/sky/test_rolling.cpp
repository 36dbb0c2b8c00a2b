// Rolling cadence targets (issue 25) against rubin_scheduler's definitions (utils/footprints.py), computed
// by hand: StepSlopes' cumulative rise, the season rates of each strip, strips of equal area, and the same
// ten-year total for every strip.
#include <gtest/gtest.h>

#include <cmath>

#include "fbsched/io/model_config.hpp"
#include "fbsched/sky/rolling.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sky {
namespace {

TEST(Rolling, StepSlopesRisesInTheSecondHalfOfEachSeason) {
  const std::vector<double> steps = {1.0, 1.0, 1.9, 0.1, 1.0};
  const double P = 365.25;
  EXPECT_DOUBLE_EQ(RollingTargets::step_slopes(steps, -1.0, P), 0.0);
  EXPECT_DOUBLE_EQ(RollingTargets::step_slopes(steps, 0.25 * P, P), 0.0);   // first half: flat
  EXPECT_DOUBLE_EQ(RollingTargets::step_slopes(steps, 0.75 * P, P), 0.5);   // half of steps[1]
  EXPECT_DOUBLE_EQ(RollingTargets::step_slopes(steps, 1.0 * P, P), 1.0);    // plateau: steps[1]
  EXPECT_DOUBLE_EQ(RollingTargets::step_slopes(steps, 1.75 * P, P), 1.95);  // + half of steps[2] = 1.9
  EXPECT_DOUBLE_EQ(RollingTargets::step_slopes(steps, 2.0 * P, P), 2.9);
  EXPECT_DOUBLE_EQ(RollingTargets::step_slopes(steps, 3.0 * P, P), 3.0);  // a low season adds 0.1
  EXPECT_DOUBLE_EQ(RollingTargets::step_slopes(steps, 9.0 * P, P), 4.0);  // past the list: flat
}

class RollingOnTheDefaultFootprint : public ::testing::Test {
 protected:
  sky::SkyGrid grid = sky::SkyGrid::healpix(32);
  sky::Footprint fp{grid, io::footprint_from(io::Config())};
  RollingParams params() const {
    RollingParams p;
    p.enabled = true;
    p.mjd_start = 60000.0;
    p.sun_ra_start_rad = 0.0;
    return p;
  }
};

TEST_F(RollingOnTheDefaultFootprint, RatesPerStripAsRubinWritesThem) {
  const RollingTargets r(grid, fp, params());
  // nslice 2, strength 0.9: D = 0.1, U = 2 - 0.1 = 1.9; [1, 1] then [U, D, 1] x 3 then [1] x 6.
  const std::vector<double> a = {1, 1, 1.9, 0.1, 1, 1.9, 0.1, 1, 1.9, 0.1, 1, 1, 1, 1, 1, 1, 1};
  const std::vector<double> b = {1, 1, 0.1, 1.9, 1, 0.1, 1.9, 1, 0.1, 1.9, 1, 1, 1, 1, 1, 1, 1};
  ASSERT_EQ(r.rates(0, false).size(), a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(r.rates(0, false)[k], a[k], 1e-12) << k;
    EXPECT_NEAR(r.rates(1, false)[k], b[k], 1e-12) << k;
  }
  // The delayed half swaps the first and last of each cycle: [1, D, U] and [1, U, D].
  EXPECT_NEAR(r.rates(0, true)[2], 1.0, 1e-12);
  EXPECT_NEAR(r.rates(0, true)[4], 1.9, 1e-12);
  EXPECT_NEAR(r.rates(1, true)[3], 1.9, 1e-12);
}

TEST_F(RollingOnTheDefaultFootprint, StripsOfEqualAreaAndOneCellByHand) {
  const RollingTargets r(grid, fp, params());
  int strip[2] = {0, 0}, rolling = 0, none = 0;
  for (int c = 0; c < grid.size(); ++c) {
    const int s = r.strip_of(c);
    if (s >= 0) {
      ++strip[s];
      ++rolling;
      EXPECT_EQ(fp.region(fp.region_of(c)).name, "WFD");
    } else {
      ++none;
    }
  }
  EXPECT_GT(rolling, 1000);
  EXPECT_NEAR(strip[0], strip[1], 0.02 * rolling);
  // A cell at RA 180 deg (antisolar at the start: sun RA 0): phase (-pi + 0 + pi/2) mod 2 pi = 3 pi / 2, so
  // 0.75 of a period; delayed (RA within 90 deg of the antisolar point).
  const int c = grid.cell_at(astro::kPi, -0.5);
  ASSERT_GE(r.strip_of(c), 0);
  EXPECT_TRUE(r.delayed(c));
  const double phase = std::fmod(-grid.ra_rad(c) + 0.5 * astro::kPi + 2 * astro::kPi, 2 * astro::kPi) /
                       (2 * astro::kPi) * 365.25;
  const std::vector<double>& rates = r.rates(r.strip_of(c), true);
  for (double years : {0.0, 0.5, 1.0, 2.3, 4.7, 9.9}) {
    const double mjd = 60000.0 + years * 365.25;
    EXPECT_NEAR(r.factor(c, mjd), RollingTargets::step_slopes(rates, mjd - 60000.0 + phase, 365.25), 1e-12);
  }
  // A cell outside the rolling region rises by one a year (StepLine).
  const int scp = grid.cell_at(0.0, -1.45);
  EXPECT_EQ(r.strip_of(scp), -1);
  EXPECT_NEAR(r.factor(scp, 60000.0 + 3 * 365.25) - r.factor(scp, 60000.0 + 2 * 365.25), 1.0, 1e-9);
}

TEST_F(RollingOnTheDefaultFootprint, EveryStripEndsTheCyclesWithTheSameTarget) {
  const RollingTargets r(grid, fp, params());
  // After the two uniform seasons and three full cycles (11 seasons), every strip has risen by 11.
  for (int s = 0; s < 2; ++s)
    for (bool delayed : {false, true}) {
      double sum = 0.0;
      for (int k = 1; k <= 11; ++k) sum += r.rates(s, delayed)[k];
      EXPECT_NEAR(sum + r.rates(s, delayed)[0] - 1.0, 11.0, 1e-9) << s << delayed;
    }
  // In a high season a strip's target rises 1.9 times a uniform season's, in a low one 0.1 times.
  EXPECT_NEAR(r.rates(0, false)[2] / 1.0, 1.9, 1e-12);
  EXPECT_NEAR(r.rates(0, false)[3] / 1.0, 0.1, 1e-12);
}

TEST(Rolling, RefusesNonsense) {
  RollingParams p;
  p.enabled = true;
  p.strength = 1.5;
  EXPECT_THROW(p.validate(), Error);
  p.strength = 0.9;
  p.nslice = 0;
  EXPECT_THROW(p.validate(), Error);
  const sky::SkyGrid grid = sky::SkyGrid::healpix(8);
  const sky::Footprint fp(grid, io::footprint_from(io::Config()));
  p.nslice = 2;
  p.region = "NOPE";
  EXPECT_THROW(RollingTargets(grid, fp, p), Error);
}

}  // namespace
}  // namespace fbsched::sky
