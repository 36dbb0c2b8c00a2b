// Objectives (train/objective.hpp) on hand-built episodes, weighted sums and errors; episodes through the
// simulator: the shared conditions cache changes nothing; metric objectives.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fbsched/io/survey_model.hpp"
#include "fbsched/train/objective.hpp"
#include "fbsched/train/trainer.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::train {
namespace {

const io::SurveyModel& model() {
  static const auto m = io::SurveyModel::build(io::Config());
  return *m;
}

EpisodeResult hand_episode() {
  EpisodeResult e;
  for (auto [slew, x] : {std::pair{5.0, 1.1}, std::pair{120.0, 1.3}, std::pair{30.0, 1.0}}) {
    sim::VisitRow v;
    v.slew_s = slew;
    v.airmass = x;
    v.band = 'r';
    e.visits.push_back(v);
  }
  return e;
}

ObjectiveContext ctx() {
  return ObjectiveContext{&model(), objective_params_from(model().config)};
}

TEST(Objective, PapersU1U2AndDiscountedReward) {
  const EpisodeResult e = hand_episode();
  EXPECT_DOUBLE_EQ(make_objective("U1", ctx())->score(e), -(5 + 11 + 120 + 13 + 30 + 10));
  EXPECT_DOUBLE_EQ(make_objective("U2", ctx())->score(e), 3.0);
  // R = -(slew_min + X), gamma 0.9.
  const double r0 = -(5.0 / 60 + 1.1), r1 = -(120.0 / 60 + 1.3), r2 = -(30.0 / 60 + 1.0);
  EXPECT_NEAR(make_objective("discounted_reward", ctx())->score(e), r0 + 0.9 * r1 + 0.81 * r2, 1e-12);
}

TEST(Objective, VolumePerVisitIsOneForAReferenceVisit) {
  // Hand values: a reference visit in r counts 1, one 0.5 mag shallower 10^-0.3, one without a depth 0.
  const double ref_r = model().m5_ref[2];
  EpisodeResult e;
  for (double m5 : {ref_r, ref_r - 0.5, -std::numeric_limits<double>::infinity()}) {
    sim::VisitRow v;
    v.band = 'r';
    v.m5 = m5;
    e.visits.push_back(v);
  }
  EXPECT_NEAR(make_objective("volume_per_visit", ctx())->score(e), (1.0 + std::pow(10.0, -0.3)) / 3.0, 1e-12);
  // Each band against its own reference: g at its reference counts 1 too.
  e.visits.assign(1, e.visits[0]);
  e.visits[0].band = 'g';
  e.visits[0].m5 = model().m5_ref[1];
  EXPECT_NEAR(make_objective("volume_per_visit", ctx())->score(e), 1.0, 1e-12);
  EXPECT_EQ(make_objective("volume_per_visit", ctx())->score(EpisodeResult{}), 0.0);
}

TEST(Objective, WeightedSums) {
  const EpisodeResult e = hand_episode();
  EXPECT_DOUBLE_EQ(make_objective("U2:2, U1:0.5", ctx())->score(e), 6.0 + 0.5 * -189.0);
  EXPECT_DOUBLE_EQ(make_objective("U2:-1", ctx())->score(e), -3.0);
}

TEST(Objective, CappedTermsCountUpToTheirCap) {
  const EpisodeResult e = hand_episode();
  EXPECT_DOUBLE_EQ(make_objective("U2@2.5:2", ctx())->score(e), 5.0);     // min(3, 2.5) x 2
  EXPECT_DOUBLE_EQ(make_objective("U2@10:2, U2", ctx())->score(e), 9.0);  // under the cap: all of it
  EXPECT_THROW(make_objective("U2@x:1", ctx()), Error);
  EXPECT_THROW(make_objective("U2@:1", ctx()), Error);
}

sim::VisitRow visit_at(double ra, double dec, char band, double mjd, int night = 0) {
  sim::VisitRow v;
  v.ra_deg = ra;
  v.dec_deg = dec;
  v.band = band;
  v.mjd = mjd;
  v.night = night;
  v.program = "FBS";
  return v;
}

TEST(Objective, FootprintBalanceAgainstTheTargets) {
  // Every visit in WFD r: all other region-bands are short by their whole target.
  EpisodeResult e;
  for (int k = 0; k < 20; ++k) e.visits.push_back(visit_at(30.0 + 2.5 * k, -30.0, 'r', 61000.0 + 0.001 * k));
  const sky::Footprint& fp = model().footprint;
  double total = 0.0;
  for (int r = 0; r < fp.num_regions(); ++r)
    for (double w : fp.region(r).weights) total += w * fp.num_cells_in(r);
  const int wfd = fp.region_index("WFD");
  const double share = fp.region(wfd).weights[2] * fp.num_cells_in(wfd) / total;
  EXPECT_NEAR(make_objective("footprint_balance", ctx())->score(e), share, 1e-9);
  // Deep drilling visits are not survey visits; with no survey visit the balance is 0.
  EpisodeResult dd;
  dd.visits.push_back(visit_at(30.0, -30.0, 'r', 61000.0));
  dd.visits[0].program = "DD";
  EXPECT_DOUBLE_EQ(make_objective("footprint_balance", ctx())->score(dd), 0.0);
}

TEST(Objective, WfdPairSuccessByHand) {
  // A visited twice 30 minutes apart (paired), B (both in WFD, away from the Galactic plane) once (not): the
  // share of first-visit cells that paired.
  EpisodeResult e;
  e.visits = {visit_at(40.0, -30.0, 'g', 61000.0), visit_at(60.0, -20.0, 'r', 61000.001),
              visit_at(40.0, -30.0, 'r', 61000.0 + 30.0 / 1440)};
  const double fov = 1.75 * M_PI / 180;
  std::vector<int> a, b;
  model().grid.query_disc(40.0 * M_PI / 180, -30.0 * M_PI / 180, fov, a);
  model().grid.query_disc(60.0 * M_PI / 180, -20.0 * M_PI / 180, fov, b);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  const double want = static_cast<double>(a.size()) / static_cast<double>(a.size() + b.size());
  EXPECT_NEAR(make_objective("wfd_pair_success", ctx())->score(e), want, 1e-12);
  // Too soon (10 min < W1): no pair.
  e.visits[2].mjd = 61000.0 + 10.0 / 1440;
  EXPECT_DOUBLE_EQ(make_objective("wfd_pair_success", ctx())->score(e), 0.0);
}

TEST(Objective, ErrorsNameTheProblem) {
  try {
    make_objective("U3", ctx());
    FAIL();
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("unknown objective 'U3'"), std::string::npos);
    EXPECT_NE(std::string(err.what()).find("U2"), std::string::npos);
  }
  EXPECT_THROW(make_objective("U2:abc", ctx()), Error);
  EXPECT_THROW(make_objective("", ctx()), Error);
}

TEST(Objective, UserObjectivesRegisterByName) {
  register_objective("three", [](const ObjectiveContext&) {
    struct Three final : Objective {
      std::string name() const override { return "three"; }
      double score(const EpisodeResult&) const override { return 3.0; }
    };
    return std::make_unique<Three>();
  });
  EXPECT_DOUBLE_EQ(make_objective("three:2,U2", ctx())->score(hand_episode()), 9.0);
}

TEST(Episode, SharedConditionsChangeNothingAndRunsRepeat) {
  const std::vector<Episode> eps = {{model().start_mjd, 2, 0.0, 3}};
  const EpisodeRunner shared(model(), model().scheduler, eps, true),
      own(model(), model().scheduler, eps, false);
  const std::vector<double> theta = model().scheduler.theta;
  const EpisodeResult a = shared.run(0, theta), b = shared.run(0, theta), c = own.run(0, theta);
  ASSERT_GT(a.visits.size(), 100u);
  ASSERT_EQ(a.visits.size(), c.visits.size());
  ASSERT_EQ(a.visits.size(), b.visits.size());
  for (std::size_t i = 0; i < a.visits.size(); ++i) {
    EXPECT_EQ(a.visits[i].mjd, c.visits[i].mjd);
    EXPECT_EQ(a.visits[i].ra_deg, c.visits[i].ra_deg);
    EXPECT_EQ(a.visits[i].band, c.visits[i].band);
    EXPECT_EQ(a.visits[i].mjd, b.visits[i].mjd);
  }
  EXPECT_EQ(a.phi.size(), a.visits.size());
  // Another theta, other decisions.
  std::vector<double> t2 = theta;
  t2[1] = 0.0;
  const EpisodeResult d = shared.run(0, t2);
  bool differs = d.visits.size() != a.visits.size();
  for (std::size_t i = 0; !differs && i < a.visits.size(); ++i)
    differs = a.visits[i].ra_deg != d.visits[i].ra_deg;
  EXPECT_TRUE(differs);
}

TEST(Episode, HoursCutTheFirstNight) {
  const std::vector<Episode> eps = {{model().start_mjd, 2, 2.0, 1}};
  const EpisodeRunner r(model(), model().scheduler, eps);
  const EpisodeResult e = r.run(0, model().scheduler.theta);
  ASSERT_FALSE(e.visits.empty());
  const double first = e.visits.front().mjd;
  for (const sim::VisitRow& v : e.visits) EXPECT_LE(v.mjd, first + 2.0 / 24.0 + 1e-3);
  EXPECT_LT(e.visits.size(), 260u);  // ~2 h at ~40 s a visit
}

TEST(Episode, MetricObjectivesOnASimulatedNight) {
  const ThetaObjective cov(model(), {{model().start_mjd, 1, 0.0, 1}}, "wfd_coverage");
  const double c = cov(model().scheduler.theta);
  EXPECT_GT(c, 0.0);
  EXPECT_LT(c, 1.0);
  const ThetaObjective uni(model(), {{model().start_mjd, 1, 0.0, 1}}, "wfd_depth_uniformity");
  EXPECT_LE(uni(model().scheduler.theta), 0.0);
  const ThetaObjective pairs(model(), {{model().start_mjd, 1, 0.0, 1}}, "wfd_pair_fraction");
  const double pf = pairs(model().scheduler.theta);
  EXPECT_GE(pf, 0.0);
  EXPECT_LE(pf, 1.0);
}

TEST(Training, EpisodesFromTheConfiguration) {
  const io::Config c = io::Config::from_text(
      "train:\n  episodes:\n    start: '2026-01-05'\n    nights: 4\n    seeds: [3, 4]\n", "t");
  const std::vector<Episode> e = episodes_from(c["train"]["episodes"], 0.0);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[1].seed, 4u);
  EXPECT_EQ(e[0].nights, 4);
  EXPECT_NEAR(e[0].start_mjd, 61045.0, 1e-9);
  const DeParams p = de_params_from(c, 5);
  EXPECT_EQ(p.lower[0], 1.0);
  EXPECT_EQ(p.upper[0], 1.0);
  EXPECT_EQ(p.lower[1], 0.0);
  EXPECT_EQ(p.upper[4], 10.0);
}

}  // namespace
}  // namespace fbsched::train
