// The survey's science, not its plumbing (issue 12): a default 30-night run observes in every loaded filter
// at close to its target share of the WFD visits, and visits GP, SCP and NES at close to their target
// densities relative to WFD, with the paper's efficiency and pairs. Before issue 12 the same run had no u or
// y visit, r and z 97 percent of WFD visits, and NES and SCP almost empty.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/sim/summary.hpp"

namespace fbsched::sim {
namespace {

struct SurveyRun {
  std::unique_ptr<io::SurveyModel> model;
  std::vector<sim::VisitRow> visits;
  std::vector<sim::NightRow> nights;
  Summary summary;
};

const SurveyRun& thirty_nights() {
  static const SurveyRun run = [] {
    SurveyRun r;
    r.model = io::SurveyModel::build(io::Config());
    SimParams p = sim_params_from(r.model->config);
    p.explanations = false;
    Simulator s(*r.model, 1, p);
    for (int night = 0; night < 30; ++night) {
      NightResult n = s.run_night(night);
      r.nights.push_back(n.row);
      for (auto& v : n.visits) r.visits.push_back(std::move(v));
    }
    r.summary = summarize(r.visits, r.nights, *r.model);
    return r;
  }();
  return run;
}

TEST(SurveyBalance, EveryFilterNearItsShareOfWfd) {
  const Summary& s = thirty_nights().summary;
  const int wfd = s.region("WFD");
  ASSERT_GE(wfd, 0);
  for (int b = 0; b < sky::kNumBands; ++b) {
    const double share = 100.0 * s.band_share(wfd, b), target = 100.0 * s.band_share_target(wfd, b);
    EXPECT_GT(s.band_visits[b], 500) << sky::kBandNames[b];
    EXPECT_NEAR(share, target, 3.0) << "WFD share of " << sky::kBandNames[b] << " (percent)";
  }
}

TEST(SurveyBalance, OtherRegionsNearTheirDensityRelativeToWfd) {
  const Summary& s = thirty_nights().summary;
  for (const char* name : {"GP", "SCP", "NES"}) {
    const int r = s.region(name);
    ASSERT_GE(r, 0) << name;
    for (int b = 0; b < sky::kNumBands; ++b) {
      const double target = s.density_ratio_target(r, b);
      if (!(target > 0.0)) continue;  // no target (NES u, y)
      const double ratio = s.density_ratio(r, b);
      EXPECT_GT(ratio, 0.5 * target) << name << " " << sky::kBandNames[b];
      EXPECT_LT(ratio, 2.0 * target) << name << " " << sky::kBandNames[b];
    }
    // r, the band the weights are scaled to, tighter. (Over 30 November nights the regions' visibility is
    // not the year's: GP gets 1.5 times its r density here and 0.8 over a year; the yearly balance is in
    // bench/simulate_year.sh.)
    const double r_ratio = s.density_ratio(r, 2) / s.density_ratio_target(r, 2);
    EXPECT_GT(r_ratio, 0.6) << name;
    EXPECT_LT(r_ratio, 1.7) << name;
  }
}

TEST(SurveyBalance, EfficiencyAndPairs) {
  const Summary& s = thirty_nights().summary;
  EXPECT_GE(s.open_shutter_fraction, 0.69);
  EXPECT_LE(s.median_airmass, 1.2);
  EXPECT_GE(s.wfd_pair_success(), 0.45);
  EXPECT_GE(s.footprint_balance(), 0.95);
}

TEST(SurveyBalance, FirstFilterOfANightIsThePolicysChoice) {
  // The camera starts each night with the filter the policy picks: no filter change on the first visit, and
  // not the same band every night.
  const SurveyRun& run = thirty_nights();
  std::set<char> first_bands;
  int night = -1;
  for (const sim::VisitRow& v : run.visits) {
    if (v.night == night) continue;
    night = v.night;
    first_bands.insert(v.band);
    if (v.program != "DD") {
      EXPECT_LT(v.slew_s, run.model->observatory.params().filter_change_s) << night;
    }
  }
  EXPECT_GE(first_bands.size(), 2u);
}

}  // namespace
}  // namespace fbsched::sim

namespace fbsched::sim {
namespace {

TEST(SimParams, FirstBandFromTheConfiguration) {
  EXPECT_EQ(sim_params_from(io::Config()).first_band, observatory::kNoBand);
  EXPECT_EQ(sim_params_from(io::Config::from_text("sim: {first_band: r}\n", "t")).first_band, 2);
  EXPECT_THROW(sim_params_from(io::Config::from_text("sim: {first_band: q}\n", "t")), std::exception);
}

}  // namespace
}  // namespace fbsched::sim

namespace fbsched::sim {
namespace {

// Hand-made summaries: the density line compares in r, or (a telescope without r) in the band WFD has most
// visits in, by its name; it never reads the slot r would take when that slot holds another band.
Summary two_regions(const std::vector<std::string>& names) {
  Summary s;
  s.band_names = sky::BandNames::from(names);
  s.region_names = {"WFD", "SMC"};
  s.region_cells = {100, 10};
  s.region_band_visits.assign(2, {});
  s.region_weights.assign(2, {});
  for (const std::string& n : names) {
    const int b = s.band_names.index(n);
    s.band_visits[b] = 1;
    s.region_weights[0][b] = s.region_weights[1][b] = 1.0;
  }
  return s;
}

TEST(SummaryText, DensityInRWhenTheTelescopeHasIt) {
  Summary s = two_regions({"g", "r", "i"});
  s.region_band_visits[0][2] = 1000;  // WFD r: 10 a cell
  s.region_band_visits[1][2] = 50;    // SMC r: 5 a cell
  const std::string text = format_summary(s);
  EXPECT_NE(text.find("density vs WFD (r)     SMC 0.50/1.00"), std::string::npos) << text;
}

TEST(SummaryText, DensityInTheMostObservedBandWithoutR) {
  Summary s = two_regions({"B", "V", "R", "I"});
  const int v = s.band_names.index("V"), i = s.band_names.index("I");
  s.region_band_visits[0][v] = 2000;  // WFD V: 20 a cell
  s.region_band_visits[1][v] = 100;   // SMC V: 10 a cell
  s.region_band_visits[0][i] = 500;
  s.region_band_visits[1][i] = 500;
  const std::string text = format_summary(s);
  EXPECT_NE(text.find("density vs WFD (V)     SMC 0.50/1.00"), std::string::npos) << text;
  EXPECT_EQ(text.find("(r)"), std::string::npos) << text;
}

}  // namespace
}  // namespace fbsched::sim
