// The footprint-deficit basis functions (issue 12) on hand-built states, against their formulas worked out
// here: footprint = (n - share N) / scale per pair, band_deficit = the region-band's visits per cell behind
// its target density / scale; deep drilling cells count for neither; the incremental totals equal a recount.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "fbsched/sky/rolling.hpp"
#include "fixture.hpp"

namespace fbsched::scheduler {
namespace {

using namespace fbsched::test;

constexpr int kFootprint = 0, kBand = 1;

std::map<std::pair<int, int>, Candidate> evaluate(Scheduler& s, const Fixture& f) {
  const Decision d = s.decide(f.input());
  std::map<std::pair<int, int>, Candidate> out;
  out[{d.explanation.chosen.cell, d.explanation.chosen.band}] = d.explanation.chosen;
  for (const Candidate& c : d.explanation.candidates) out[{c.cell, c.band}] = c;
  return out;
}

void use_deficits(Fixture& f) {
  f.params.basis_functions = {"footprint", "band_deficit"};
  f.params.theta = {1.0, 1.0};
  f.params.constraints = {"loaded_filter"};
  f.params.explain_top_k = 100;
  f.tel.loaded = observatory::kAllBands;
}

TEST(FootprintDeficit, PerPairAndPerRegionBand) {
  Fixture f;
  use_deficits(f);
  // Weights: WFD (cells 0-3) u,y 0.5 and g-z 1; SCP (4) and GP (6) the same; NES (5) g-z 1; cell 7 none.
  const double w_total = 4 * 5 + 5 + 4 + 5;  // 34
  f.visit(0, kR, f.mjd - 0.03);
  f.visit(0, kR, f.mjd - 0.02);
  f.visit(4, kG, f.mjd - 0.01);
  const double n = 3;
  auto s = f.scheduler();
  const auto e = evaluate(*s, f);
  EXPECT_NEAR(e.at({0, kR}).phi[kFootprint], 2 - n / w_total, 1e-5);
  EXPECT_NEAR(e.at({1, kR}).phi[kFootprint], -n / w_total, 1e-5);
  EXPECT_NEAR(e.at({0, kU}).phi[kFootprint], -0.5 * n / w_total, 1e-5);
  EXPECT_NEAR(e.at({4, kG}).phi[kFootprint], 1 - n / w_total, 1e-5);
  EXPECT_NEAR(e.at({5, kU}).phi[kFootprint], 0.0, 1e-6);  // no NES u target
  EXPECT_NEAR(e.at({7, kR}).phi[kFootprint], 0.0, 1e-6);  // outside every region
  // band_deficit, scale 0.1 visits per cell: WFD r has 2 visits against 4/34 of 3 over 4 cells.
  const double scale = f.params.band_deficit_scale_visits;
  EXPECT_NEAR(e.at({1, kR}).phi[kBand], (2 - 4.0 / w_total * n) / (4 * scale), 1e-4);
  EXPECT_FLOAT_EQ(e.at({0, kR}).phi[kBand], e.at({3, kR}).phi[kBand]);  // one value per region-band
  EXPECT_NEAR(e.at({2, kU}).phi[kBand], (0 - 4 * 0.5 / w_total * n) / (4 * scale), 1e-4);
  EXPECT_NEAR(e.at({4, kG}).phi[kBand], (1 - 1.0 / w_total * n) / scale, 1e-4);
  EXPECT_NEAR(e.at({7, kR}).phi[kBand], 0.0, 1e-6);
  // The pull toward a neglected region-band keeps growing with the survey: 30 more WFD r visits.
  for (int k = 0; k < 30; ++k) f.visit(1 + k % 3, kR, f.mjd - 0.001 * (30 - k));
  const auto later = evaluate(*s, f);
  EXPECT_LT(later.at({4, kI}).phi[kBand], e.at({4, kI}).phi[kBand] - 5.0);
  EXPECT_LT(later.at({4, kI}).phi[kFootprint], e.at({4, kI}).phi[kFootprint] - 0.5);
}

TEST(FootprintDeficit, DeepDrillingCellsAreNotSurveyVisits) {
  Fixture f;
  use_deficits(f);
  sky::FootprintSpec spec = f.footprint->spec();
  spec.dd_fields = {{"DD0", 10.0, -30.0}};  // centred on cell 0
  f.footprint = std::make_unique<sky::Footprint>(f.grid, spec);
  ASSERT_EQ(f.footprint->dd_of(0), 0);
  ASSERT_EQ(f.footprint->dd_of(1), sky::Footprint::kNone);
  for (int k = 0; k < 10; ++k) f.visit(0, kR, f.mjd - 0.03 + 0.001 * k);
  f.visit(1, kR, f.mjd - 0.01);
  const double w_total = 34 - 5;  // cell 0's weights leave the shares
  auto s = f.scheduler();
  const auto e = evaluate(*s, f);
  EXPECT_NEAR(e.at({1, kR}).phi[kFootprint], 1 - 1 / w_total, 1e-5);
  EXPECT_NEAR(e.at({2, kR}).phi[kFootprint], -1 / w_total, 1e-5);
  // WFD r: one survey visit against 3/29 of 1, over the three survey cells.
  EXPECT_NEAR(e.at({2, kR}).phi[kBand], (1 - 3.0 / w_total) / (3 * f.params.band_deficit_scale_visits), 1e-4);
}

TEST(FootprintDeficit, IncrementalTotalsEqualARecount) {
  Fixture f;
  use_deficits(f);
  auto kept = f.scheduler();
  std::mt19937 rng(5);
  for (int k = 0; k < 40; ++k) {
    // Visits one at a time (the incremental path) and, now and then, two between decisions (a recount).
    const int steps = k % 7 == 0 ? 2 : 1;
    for (int j = 0; j < steps; ++j)
      f.visit(static_cast<int>(rng() % 8), static_cast<int>(rng() % 6), f.mjd - 0.05 + 0.001 * k);
    auto fresh = f.scheduler();
    const auto a = evaluate(*kept, f), b = evaluate(*fresh, f);
    ASSERT_EQ(a.size(), b.size());
    for (const auto& [key, c] : a) {
      ASSERT_FLOAT_EQ(c.phi[kFootprint], b.at(key).phi[kFootprint]) << k;
      ASSERT_FLOAT_EQ(c.phi[kBand], b.at(key).phi[kBand]) << k;
    }
  }
}

// Rolling: a strip's two halves (RA - Sun RA in [270, 90] deg and the delayed [90, 270]) are a season apart,
// so each is a region-band group of its own (rubin's make_rolling_footprints: a footprint per slice and
// half); in a rolling season the half in its high season is pulled harder than the other half of the same
// strip.
TEST(FootprintDeficit, RollingStripHalvesAreGroupsOfTheirOwn) {
  Fixture f;
  use_deficits(f);
  sky::RollingParams& r = f.params.rolling;
  r.enabled = true;
  r.region = "WFD";
  r.mjd_start = f.night_start - 2.0 * 365.25;  // two years in: season 2, a rolling one (rates 1, 1, U, ...)
  r.sun_ra_start_rad = deg2rad(115.0);         // field 0 (RA 10) in the delayed half, field 2 (RA 30) not
  const sky::RollingTargets targets(f.grid, *f.footprint, r);
  ASSERT_EQ(targets.strip_of(0), targets.strip_of(2));
  ASSERT_TRUE(targets.delayed(0));
  ASSERT_FALSE(targets.delayed(2));
  ASSERT_GT(targets.factor(2, f.night_start), targets.factor(0, f.night_start) + 0.5);  // U = 1.9 against 1
  f.visit(4, kR, f.mjd - 0.01);  // one survey visit elsewhere: the deficits are the targets' shares
  auto s = f.scheduler();
  const auto e = evaluate(*s, f);
  // Each half its own density target: (0 - share N) / (1 cell x scale), the high half's share larger.
  EXPECT_LT(e.at({2, kR}).phi[kBand], e.at({0, kR}).phi[kBand] - 0.1);
}

TEST(FirstBand, NoFilterChangeBeforeTheFirstVisit) {
  Fixture f;
  observatory::TelescopeState t = f.obs->park(0x1F, observatory::kNoBand);
  for (int b = 0; b < 5; ++b) {
    const observatory::Slew s = f.obs->slew(t, deg2rad(60), deg2rad(120), b);
    ASSERT_TRUE(s.reachable());
    EXPECT_EQ(s.filter_s, 0.0) << b;
  }
  EXPECT_FALSE(f.obs->slew(t, deg2rad(60), deg2rad(120), kY).reachable());  // not loaded
  // Once a filter is in, changing it costs the filter change again.
  t.band = kR;
  EXPECT_EQ(f.obs->slew(t, deg2rad(60), deg2rad(120), kG).filter_s, f.obs->params().filter_change_s);
}

}  // namespace
}  // namespace fbsched::scheduler

namespace fbsched::scheduler {
namespace {

// scheduler.footprint_measure = depth: a cell's visits count at the band's mean depth per visit, so of two
// cells with the same number of visits the one whose visits were shallower is further behind; over the
// band the counted visits still sum to its visits, and with "visits" the two cells are alike. The band's
// visits-per-flux ratio is recounted when a night begins (so a resumed survey agrees with an unbroken one).
TEST(FootprintDeficit, ByDepthPullsTheShallowCellHarder) {
  for (const bool by_depth : {true, false}) {
    Fixture f;
    use_deficits(f);
    f.params.footprint_by_depth = by_depth;
    const int cells[1] = {0}, other[1] = {1};
    // Cell 0: two reference-depth visits (flux 1 each); cell 1: two visits 0.75 mag shallower (flux 0.25).
    for (int k = 0; k < 2; ++k) {
      f.state->add_visit(f.mjd - 0.03 + 0.001 * k, kR, f.m5_best[kR], cells, 0);
      f.state->add_visit(f.mjd - 0.02 + 0.001 * k, kR, f.m5_best[kR] - 0.75, other, 1);
    }
    f.state->start_night(1, f.night_start + 1.0);  // the ratio is taken at a night's start
    auto s = f.scheduler();
    const auto e = evaluate(*s, f);
    const double n = 4, w_total = 34;
    if (by_depth) {
      // Visits per unit flux in WFD r: 4 visits over 2 + 2 g, with g = 10^(0.8 x -0.75).
      const double g = std::pow(10.0, -0.6), ratio = 4.0 / (2.0 + 2.0 * g);
      EXPECT_NEAR(e.at({0, kR}).phi[kFootprint], 2.0 * ratio - n / w_total, 1e-4);
      EXPECT_NEAR(e.at({1, kR}).phi[kFootprint], 2.0 * g * ratio - n / w_total, 1e-4);
      EXPECT_NEAR(e.at({0, kR}).phi[kFootprint] + e.at({1, kR}).phi[kFootprint], 4.0 - 2 * n / w_total, 1e-4);
    } else {
      EXPECT_NEAR(e.at({0, kR}).phi[kFootprint], 2.0 - n / w_total, 1e-5);
      EXPECT_FLOAT_EQ(e.at({0, kR}).phi[kFootprint], e.at({1, kR}).phi[kFootprint]);
    }
    // The band balance (band_deficit) counts visits either way.
    EXPECT_FLOAT_EQ(e.at({0, kR}).phi[kBand], e.at({1, kR}).phi[kBand]);
  }
}

}  // namespace
}  // namespace fbsched::scheduler
