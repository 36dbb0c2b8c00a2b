// Stepping a night decision by decision (sim::Simulator::begin_night / next_decision / execute / observe /
// end_night; issue 14's Python stepping and issue 15's service stand on it): the same night as run_night,
// the same answer when asked twice, and a visit observed instead recorded where it was made.
#include <gtest/gtest.h>

#include <cmath>

#include "fbsched/astro/almanac.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sim {
namespace {

const io::SurveyModel& model() {
  static const auto m = io::SurveyModel::build(io::Config());
  return *m;
}

// A night with observing for seed 1 (not downtime, not all cloudy).
int observed_night() {
  Simulator probe(model(), 1, sim_params_from(model().config));
  for (int n = 0;; ++n)
    if (probe.run_night(n).visits.size() > 300) return n;
}

TEST(Stepping, IsRunNightVisitForVisitAndAnswersTwiceTheSame) {
  Simulator a(model(), 1, sim_params_from(model().config));
  const int night = observed_night();
  const NightResult whole = a.run_night(night);

  Simulator b(model(), 1, sim_params_from(model().config));
  ASSERT_TRUE(b.begin_night(night));
  scheduler::Decision d, again;
  int asked = 0;
  while (b.next_decision(d)) {
    // Asking again before acting: the same moment, the same state, the same decision.
    if (asked++ % 50 == 0) {
      ASSERT_TRUE(b.next_decision(again));
      EXPECT_EQ(again.cell, d.cell);
      EXPECT_EQ(again.band, d.band);
      EXPECT_EQ(again.ra_rad, d.ra_rad);
      d = again;
    }
    b.execute(d);
  }
  const NightResult stepped = b.end_night();
  ASSERT_EQ(stepped.visits.size(), whole.visits.size());
  for (std::size_t i = 0; i < whole.visits.size(); ++i) {
    EXPECT_EQ(stepped.visits[i].mjd, whole.visits[i].mjd) << i;
    EXPECT_EQ(stepped.visits[i].ra_deg, whole.visits[i].ra_deg) << i;
    EXPECT_EQ(stepped.visits[i].band, whole.visits[i].band) << i;
  }
  EXPECT_EQ(stepped.row.open_s, whole.row.open_s);
  EXPECT_EQ(stepped.row.status, whole.row.status);
}

TEST(Stepping, AVisitObservedInsteadIsRecordedAndTheNightGoesOnFromIt) {
  Simulator s(model(), 1, sim_params_from(model().config));
  const int night = observed_night();
  ASSERT_TRUE(s.begin_night(night));
  scheduler::Decision d;
  ASSERT_TRUE(s.next_decision(d));
  ASSERT_TRUE(d.ok());
  const double t0 = s.now_mjd();
  const int visits_before = s.feature_state().visits(d.cell, d.band == 1 ? 2 : 1);
  sim::VisitRow v;
  v.ra_deg = d.ra_rad * 180.0 / M_PI;
  v.dec_deg = d.dec_rad * 180.0 / M_PI;
  v.band = d.band == 1 ? 'r' : 'g';
  v.mjd = t0 + 120.0 / 86400.0;
  v.exposure_s = v.visit_s = v.m5 = v.fwhm500 = v.fwhm_eff = v.fwhm_geom = v.sky_mag = v.rot_sky_deg =
      v.cloud = NAN;
  v.nexp = 0;
  v.note = "ToO";
  const sim::VisitRow& row = s.observe(v);
  EXPECT_EQ(row.reason, "observed");
  EXPECT_EQ(row.note, "ToO");
  EXPECT_DOUBLE_EQ(row.mjd, t0 + 120.0 / 86400.0);
  EXPECT_TRUE(std::isfinite(row.m5) && row.m5 > 20.0);  // from the models
  EXPECT_GT(row.airmass, 1.0);
  EXPECT_EQ(s.feature_state().visits(d.cell, d.band == 1 ? 2 : 1), visits_before + 1);
  EXPECT_EQ(s.telescope().band, d.band == 1 ? 2 : 1);
  EXPECT_GT(s.now_mjd(), row.mjd);
  EXPECT_EQ(s.night_so_far().explanations.back().kind, "observed");
  // Time runs one way, and nothing impossible is recorded.
  sim::VisitRow early = v;
  early.mjd = t0;
  EXPECT_THROW(s.observe(early), Error);
  sim::VisitRow below = v;
  below.mjd = NAN;
  below.dec_deg = -v.dec_deg;
  below.ra_deg = std::fmod(v.ra_deg + 180.0, 360.0);
  EXPECT_THROW(s.observe(below), Error);
  sim::VisitRow bad = v;
  bad.mjd = NAN;
  bad.dec_deg = 91.0;
  EXPECT_THROW(s.observe(bad), Error);
  const std::size_t recorded = s.night_so_far().visits.size();
  EXPECT_EQ(recorded, 1u);
  while (s.next_decision(d)) s.execute(d);
  const NightResult r = s.end_night();
  EXPECT_GT(r.visits.size(), 300u);
  EXPECT_EQ(r.visits.front().reason, "observed");
  EXPECT_THROW(s.next_decision(d), Error);  // no night begun
}

// The almanac's nights, computed once by index and shared (issue 29): a second simulation given the same
// cache takes a night from it and adds those it lacks, the times are the almanac's, and a night run on the
// shared cache is the one a simulation with its own runs.
TEST(Stepping, TheAlmanacsNightsAreComputedOnceAndShared) {
  const int night = observed_night();
  auto nights = std::make_shared<NightCache>();
  Simulator a(model(), 1, sim_params_from(model().config));
  a.use_night_cache(nights);
  const NightResult first = a.run_night(night);
  const astro::NightTimes t = a.night_times(night + 1);  // computed ahead, or now
  EXPECT_EQ(nights->size(), 2u);                         // tonight and tomorrow
  const astro::NightTimes want = astro::Almanac(model().site, model().almanac)
                                     .night_containing(a.night_times(night).noon_start_mjd + 0.01);
  EXPECT_EQ(a.night_times(night).sunset_mjd, want.sunset_mjd);
  EXPECT_EQ(a.night_times(night).evening_night_mjd, want.evening_night_mjd);
  EXPECT_EQ(a.night_times(night).morning_twilight18_mjd, want.morning_twilight18_mjd);
  Simulator b(model(), 2, sim_params_from(model().config));
  b.use_night_cache(nights);
  EXPECT_EQ(b.night_times(night + 1).sunrise_mjd, t.sunrise_mjd);
  EXPECT_EQ(nights->size(), 2u);  // taken from the cache
  (void)b.night_times(night + 5);
  EXPECT_EQ(nights->size(), 3u);  // and added to it
  Simulator c(model(), 1, sim_params_from(model().config));
  const NightResult own = c.run_night(night);
  ASSERT_EQ(own.visits.size(), first.visits.size());
  for (std::size_t i = 0; i < own.visits.size(); ++i) EXPECT_EQ(own.visits[i].mjd, first.visits[i].mjd) << i;
}

// Snapshots computed ahead (issue 29: the next one's conditions and constraints, and the conditions of the
// one after it, on the second core) are the snapshots computed when needed: nights with prefetch and
// without give the same visits, bit for bit, including nights whose times jump (clouds closing the dome
// skip snapshots, so the one computed ahead is not the one needed).
TEST(Stepping, SnapshotsComputedAheadAreTheOnesComputedWhenNeeded) {
  SimParams with = sim_params_from(model().config), without = with;
  with.prefetch = true;
  without.prefetch = false;
  Simulator a(model(), 3, with), b(model(), 3, without);
  std::size_t visits = 0;
  int closed = 0;
  for (int night = 0; night < 6; ++night) {
    const NightResult ra = a.run_night(night), rb = b.run_night(night);
    ASSERT_EQ(ra.visits.size(), rb.visits.size()) << "night " << night;
    for (std::size_t i = 0; i < ra.visits.size(); ++i) {
      ASSERT_EQ(ra.visits[i].mjd, rb.visits[i].mjd) << "night " << night << " visit " << i;
      ASSERT_EQ(ra.visits[i].ra_deg, rb.visits[i].ra_deg) << "night " << night << " visit " << i;
      ASSERT_EQ(ra.visits[i].band, rb.visits[i].band) << "night " << night << " visit " << i;
      ASSERT_EQ(ra.visits[i].m5, rb.visits[i].m5) << "night " << night << " visit " << i;
    }
    EXPECT_EQ(ra.row.open_s, rb.row.open_s) << "night " << night;
    visits += ra.visits.size();
    // Time the dome stood closed inside an observed night: the snapshots ahead were skipped over.
    closed +=
        ra.row.status == "observed" && ra.row.open_s < 0.98 * (ra.row.end_mjd - ra.row.start_mjd) * 86400.0;
  }
  EXPECT_GT(visits, 2000u);
  EXPECT_GT(closed, 0) << "no night of seed 3 had its snapshots skipped over by clouds";
}

}  // namespace
}  // namespace fbsched::sim
