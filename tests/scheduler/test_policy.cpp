// The linear policy: argmin of sum theta_k Phi_k, homogeneity in theta, pairs, tie-breaking, determinism,
// explanations, deep drilling interruptions, dithering and pair tracking.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fbsched/io/survey_model.hpp"
#include "fixture.hpp"

namespace fbsched::scheduler {
namespace {

using namespace fbsched::test;

// A night stepped decision by decision from 60981.05 for 0.35 d (about 8 h): its conditions, feature state,
// telescope and time. observe() carries out a decision: the slew, the telescope's arrival and the visit in
// the feature state (every cell in the field of view), then the time moves to the visit's end.
struct SteppedNight {
  static constexpr double kStart = 60981.05, kEnd = kStart + 0.35;
  const io::SurveyModel& model;
  sky::Conditions cond;
  FeatureState fs;
  observatory::TelescopeState tel;
  double t = kStart;

  explicit SteppedNight(const io::SurveyModel& m)
      : model(m),
        fs(m.grid.size(), m.m5_ref, m.footprint.num_dd_fields()),
        tel(m.observatory.park(0x1F, kR)) {
    fs.start_night(0, kStart);
  }
  DecisionInput input() {
    model.conditions.compute(t, 0.7, 0.0, cond);
    return DecisionInput{&cond, &fs, tel, t, kEnd, true};
  }
  void observe(const Decision& d) {
    const observatory::Slew s =
        model.observatory.slew(tel, cond.alt_rad[d.cell], cond.az_rad[d.cell], d.band);
    tel = model.observatory.arrive(tel, s, cond.alt_rad[d.cell], cond.az_rad[d.cell], d.band);
    std::vector<int> fov;
    model.grid.query_disc(d.ra_rad, d.dec_rad, astro::deg2rad(1.75), fov);
    fs.add_visit(t, d.band, cond.m5[d.band][d.cell], fov, d.cell);
    t += (s.slew_s + model.observatory.visit_time_s(d.band)) / 86400.0;
  }
};

TEST(Policy, ChoosesTheArgminAndExplainsIt) {
  Fixture f;
  f.params.explain_top_k = 100;
  const Decision d = f.scheduler()->decide(f.input());
  ASSERT_TRUE(d.ok());
  const Explanation& e = d.explanation;
  ASSERT_GT(e.candidates.size(), 5u);
  EXPECT_EQ(e.feasible, static_cast<int>(e.candidates.size()) + 1);
  double cost = 0.0;
  for (std::size_t k = 0; k < f.params.theta.size(); ++k) cost += f.params.theta[k] * e.chosen.phi[k];
  EXPECT_NEAR(e.chosen.cost, cost, 1e-6);  // theta is applied in float
  for (const Candidate& c : e.candidates) EXPECT_GE(c.cost, e.chosen.cost);
  for (std::size_t i = 1; i < e.candidates.size(); ++i)
    EXPECT_GE(e.candidates[i].cost, e.candidates[i - 1].cost);
  EXPECT_EQ(d.cell, e.chosen.cell);
  EXPECT_EQ(d.band, e.chosen.band);
  EXPECT_EQ(d.kind, DecisionKind::survey);
  // The excluded counts and the feasible pairs account for every pair.
  int total = e.feasible;
  for (int x : e.excluded) total += x;
  EXPECT_EQ(total, 8 * sky::kNumBands);
}

// The snapshot constraints prepared ahead (the simulator does it on its prefetch core) and adopted give the
// decision, the exclusions and the counts of a scheduler that computes them itself; and they are what the
// decision uses: adopted from other conditions under the same id, they change it.
TEST(Policy, ASnapshotPreparedAheadIsTheOneComputedInPlace) {
  Fixture f;
  f.params.explain_top_k = 100;
  DecisionInput in = f.input();
  in.snapshot_id = 7;
  auto plain = f.scheduler();
  const Decision want = plain->decide(in);
  ASSERT_TRUE(want.ok());
  auto ahead = f.scheduler();
  Scheduler::SnapshotCache prepared;
  ahead->prepare_snapshot(in, prepared);
  EXPECT_EQ(prepared.id, 7u);
  ahead->adopt_snapshot(prepared);
  const Decision got = ahead->decide(in);
  EXPECT_EQ(got.cell, want.cell);
  EXPECT_EQ(got.band, want.band);
  EXPECT_EQ(got.explanation.excluded, want.explanation.excluded);
  EXPECT_EQ(got.explanation.feasible, want.explanation.feasible);
  EXPECT_TRUE(std::ranges::equal(ahead->last_excluded(), plain->last_excluded()));
  // Prepared from conditions where only the WFD fields are above the horizon, under the id of the real ones.
  sky::Conditions low = f.cond;
  for (int c = 4; c < f.grid.size(); ++c) low.airmass[c] = 9.0f;
  DecisionInput other = in;
  other.conditions = &low;
  auto poisoned = f.scheduler();
  poisoned->prepare_snapshot(other, prepared);
  poisoned->adopt_snapshot(prepared);
  const Decision fooled = poisoned->decide(in);
  EXPECT_GT(fooled.explanation.excluded[0], want.explanation.excluded[0]);
  // The quality basis function's table is built ahead too: prepared from conditions whose m5 differs from
  // cell to cell (every m5 is the same in the real ones, so each Phi4 is 0 there), it is the one used.
  const auto quality_phi_max = [](const Decision& d) {
    float q = d.explanation.chosen.phi[3];
    for (const Candidate& c : d.explanation.candidates) q = std::max(q, c.phi[3]);
    return q;
  };
  ASSERT_EQ(f.params.basis_functions[3], "quality");
  EXPECT_EQ(quality_phi_max(want), 0.0f);
  sky::Conditions spread = f.cond;
  for (int b = 0; b < sky::kNumBands; ++b)
    for (int c = 0; c < f.grid.size(); ++c) spread.m5[b][c] -= 0.1f * static_cast<float>(c);
  DecisionInput deeper = in;
  deeper.conditions = &spread;
  auto ranked = f.scheduler();
  ranked->prepare_snapshot(deeper, prepared);
  ranked->adopt_snapshot(prepared);
  EXPECT_GT(quality_phi_max(ranked->decide(in)), 0.0f);
  // A prepared result for other loaded filters is not used: the decision computes its own.
  auto mismatch = f.scheduler();
  DecisionInput fewer = other;
  fewer.telescope.loaded = 0x0F;
  mismatch->prepare_snapshot(fewer, prepared);
  mismatch->adopt_snapshot(prepared);
  EXPECT_EQ(mismatch->decide(in).explanation.excluded, want.explanation.excluded);
}

// Up to max decisions of a stepped night by two schedulers of one model, each given the same input and the
// first one's choice observed: both must take the same cell and band, and then check(i, da, db) compares
// what else the test asks. Stops at the night's end, at the first decision without a choice, or at the first
// fatal failure (in check too).
template <typename Check>
void decide_side_by_side(const io::SurveyModel& model, Scheduler& a, Scheduler& b, int max, Check check) {
  SteppedNight night(model);
  for (int i = 0; i < max && night.t < SteppedNight::kEnd; ++i) {
    const DecisionInput in = night.input();
    const Decision da = a.decide(in), db = b.decide(in);
    ASSERT_EQ(da.ok(), db.ok());
    if (!da.ok()) return;
    ASSERT_EQ(da.cell, db.cell) << "decision " << i;
    ASSERT_EQ(da.band, db.band) << "decision " << i;
    check(i, da, db);
    if (::testing::Test::HasFatalFailure()) return;
    night.observe(da);
  }
}

TEST(Policy, ScalingThetaChangesNoDecision) {
  auto model = io::SurveyModel::build(io::Config());
  for (double scale : {0.1, 3.0, 1000.0}) {
    SchedulerParams p = model->scheduler;
    p.dither = false;
    SchedulerParams q = p;
    for (double& t : q.theta) t *= scale;
    Scheduler a(model->grid, model->footprint, model->observatory, p, model->site.latitude_deg, model->m5_ref,
                1);
    Scheduler b(model->grid, model->footprint, model->observatory, q, model->site.latitude_deg, model->m5_ref,
                1);
    SCOPED_TRACE(scale);
    decide_side_by_side(*model, a, b, 60, [](int, const Decision&, const Decision&) {});
  }
}

// The configurations the policy-pass tests step through: the defaults (footprint by depth), the paper's basis
// functions (coverage) and config/baseline.yaml (colour pairs, rolling, footprint by visits, region-band
// strips).
const std::array<std::string, 3> kPolicyConfigs = {"", "config/theta_paper_de.yaml", "config/baseline.yaml"};

std::unique_ptr<io::SurveyModel> policy_model(const std::string& file) {
  return io::SurveyModel::build(
      file.empty() ? io::Config() : io::Config::from_file(std::string(FBSCHED_SOURCE_DIR) + "/" + file));
}

// A scheduler of the model for its policy's decisions (no deep drilling interruptions) that explains top_k
// other candidates; keep_phi: the pass over every pair, one basis function at a time.
std::unique_ptr<Scheduler> policy_scheduler(const io::SurveyModel& model, int top_k, bool keep_phi) {
  SchedulerParams p = model.scheduler;
  p.explain_top_k = top_k;
  p.deep_drilling.enabled = false;
  auto s = std::make_unique<Scheduler>(model.grid, model.footprint, model.observatory, p,
                                       model.site.latitude_deg, model.m5_ref, 1);
  s->keep_phi(keep_phi);
  return s;
}

// The fused policy pass (every built-in basis function, issue 29) sums the same costs as one basis function
// at a time over every pair, bit for bit, and explains the same candidates with the same Phi: over 400
// decisions with their visits of the default (footprint by depth), the paper's basis functions (coverage)
// and config/baseline.yaml (colour pairs, rolling, footprint by visits, region-band strips).
TEST(Policy, TheFusedPassIsOneBasisFunctionAtATime) {
  for (const std::string& file : kPolicyConfigs) {
    SCOPED_TRACE(file.empty() ? "defaults" : file);
    const auto model = policy_model(file);
    const auto fused_ptr = policy_scheduler(*model, 5, false), plain_ptr = policy_scheduler(*model, 5, true);
    Scheduler &fused = *fused_ptr, &plain = *plain_ptr;
    int evaluated = 0;
    decide_side_by_side(*model, fused, plain, 400, [&](int i, const Decision& da, const Decision& db) {
      ASSERT_EQ(fused.last_evaluated(), plain.last_evaluated());
      if (fused.last_evaluated()) {
        ++evaluated;
        EXPECT_TRUE(fused.last_phi().empty());  // the fused pass keeps no Phi
        ASSERT_EQ(plain.last_phi().size(),
                  plain.last_pairs().size() * model->scheduler.basis_functions.size());
        ASSERT_TRUE(std::ranges::equal(fused.last_cost(), plain.last_cost())) << "decision " << i;
        EXPECT_EQ(da.explanation.chosen.phi, db.explanation.chosen.phi);
        EXPECT_EQ(da.explanation.chosen.cost, db.explanation.chosen.cost);
        ASSERT_EQ(da.explanation.candidates.size(), db.explanation.candidates.size());
        for (std::size_t k = 0; k < da.explanation.candidates.size(); ++k) {
          EXPECT_EQ(da.explanation.candidates[k].cell, db.explanation.candidates[k].cell);
          EXPECT_EQ(da.explanation.candidates[k].phi, db.explanation.candidates[k].phi);
        }
      }
    });
    if (HasFatalFailure()) return;
    EXPECT_GT(evaluated, 200);
  }
}

// The fused pass band by band (issue 29): a band whose lower bound cannot beat the best pair so far is
// skipped, and the choice is the full pass's, with the same chosen Phi and cost, over 400 decisions with
// their visits of each configuration; every pair costed is costed bit for bit as in the full pass, and every
// skipped pair costs more in the full pass than the chosen one. It fails if no band is ever skipped.
TEST(Policy, SkippedBandsLeaveTheChoiceOfTheFullPass) {
  for (const std::string& file : kPolicyConfigs) {
    SCOPED_TRACE(file.empty() ? "defaults" : file);
    const auto model = policy_model(file);
    const auto by_band_ptr = policy_scheduler(*model, 0, false),
               plain_ptr = policy_scheduler(*model, 0, true);
    Scheduler &by_band = *by_band_ptr, &plain = *plain_ptr;
    int evaluated = 0;
    decide_side_by_side(*model, by_band, plain, 400, [&](int i, const Decision& da, const Decision& db) {
      if (by_band.last_evaluated()) {
        ++evaluated;
        EXPECT_EQ(da.explanation.chosen.phi, db.explanation.chosen.phi);
        EXPECT_EQ(da.explanation.chosen.cost, db.explanation.chosen.cost);
        const auto ca = by_band.last_cost(), cb = plain.last_cost();
        ASSERT_EQ(ca.size(), cb.size());
        const float chosen = *std::min_element(cb.begin(), cb.end());
        for (std::size_t j = 0; j < ca.size(); ++j) {
          if (std::isinf(ca[j]) && !std::isinf(cb[j]))
            ASSERT_GT(cb[j], chosen) << "decision " << i << ", pair " << j;
          else
            ASSERT_EQ(std::bit_cast<std::uint32_t>(ca[j]), std::bit_cast<std::uint32_t>(cb[j]))
                << "decision " << i << ", pair " << j;
        }
      }
    });
    if (HasFatalFailure()) return;
    EXPECT_GT(evaluated, 200);
    EXPECT_GT(by_band.bands_skipped(), 100u);
    EXPECT_EQ(plain.bands_skipped(), 0u);
  }
}

TEST(Policy, SecondVisitPreferredInsideTheWindow) {
  // Two WFD fields identical but for their history: field 0 visited 30 min ago (inside [15, 60]), field 1
  // never.
  Fixture f;
  f.cond.ha_rad.assign(8, 0.0f);
  f.cond.az_rad[0] = f.cond.az_rad[1];
  f.visit(0, kR, f.mjd - 30.0 / 1440);
  f.visit(7, kG, f.mjd - 1.0 / 1440);
  f.params.constraints = io::scheduler_params_from(io::Config()).constraints;
  f.params.explain_top_k = 100;
  // The short-term terms only (coverage would prefer the unvisited field, as it should).
  f.params.basis_functions = {"slew", "revisit", "meridian"};
  f.params.theta = {1.0, 0.84, 3.04};
  const Decision d = f.scheduler()->decide(f.input());
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.cell, 0);
  EXPECT_FLOAT_EQ(d.explanation.chosen.phi[1], 0.0f);  // Phi2 of a due second visit
  // ... and it is infeasible outside the window.
  Fixture g;
  g.visit(0, kR, g.mjd - 70.0 / 1440);
  g.visit(7, kG, g.mjd - 1.0 / 1440);
  g.params.constraints = io::scheduler_params_from(io::Config()).constraints;
  const Decision e = g.scheduler()->decide(g.input());
  EXPECT_NE(e.cell, 0);
}

TEST(Policy, TiesGoToTheLowestPairIndex) {
  Fixture f;
  f.params.basis_functions = {"meridian"};
  f.params.theta = {1.0};
  f.cond.ha_rad.assign(8, 0.0f);
  f.params.constraints = {"loaded_filter"};
  const Decision d = f.scheduler()->decide(f.input());
  EXPECT_EQ(d.cell, 0);
  EXPECT_EQ(d.band, kU);
}

TEST(Policy, Deterministic) {
  auto run = [] {
    Fixture f;
    f.params.dither = true;
    auto s = f.scheduler(42);
    std::vector<std::tuple<int, int, double, double>> seq;
    for (int i = 0; i < 20; ++i) {
      const Decision d = s->decide(f.input());
      if (!d.ok()) break;
      seq.emplace_back(d.cell, d.band, d.ra_rad, d.dec_rad);
      f.visit(d.cell, d.band, f.mjd);
      f.mjd += 40.0 / 86400;
    }
    return seq;
  };
  const auto a = run();
  EXPECT_GT(a.size(), 5u);
  EXPECT_EQ(a, run());
}

TEST(Policy, DitherStaysInsideItsRadius) {
  Fixture f;
  f.params.dither = true;
  f.params.dither_radius_deg = 0.7;
  f.params.constraints = {"loaded_filter", "not_last_field"};
  auto s = f.scheduler(7);
  double largest = 0.0;
  for (int i = 0; i < 40; ++i) {
    const Decision d = s->decide(f.input());
    ASSERT_TRUE(d.ok());
    const double sep = astro::separation(d.ra_rad, d.dec_rad, f.grid.ra_rad(d.cell), f.grid.dec_rad(d.cell));
    EXPECT_LE(sep, deg2rad(0.7) + 1e-9);
    largest = std::max(largest, sep);
    f.visit(d.cell, d.band, f.mjd);
    f.mjd += 40.0 / 86400;
  }
  EXPECT_GT(largest, deg2rad(0.2));  // the offsets are real
}

TEST(Policy, DitherIsPerNightAndCell) {
  // One offset per cell and night (rubin's per-night dithers): a pair's two visits cover the same cells; the
  // next night moves it.
  Fixture f;
  f.params.dither = true;
  f.params.constraints = {"loaded_filter"};
  f.params.basis_functions = {"meridian"};  // always cell 0 (HA 0)
  f.params.theta = {1.0};
  auto s = f.scheduler(7);
  const Decision a = s->decide(f.input());
  f.visit(5, kG, f.mjd - 0.01);  // another cell's visit changes nothing for cell a
  f.mjd += 0.01;
  const Decision b = s->decide(f.input());
  ASSERT_EQ(a.cell, b.cell);
  EXPECT_EQ(a.ra_rad, b.ra_rad);
  EXPECT_EQ(a.dec_rad, b.dec_rad);
  f.state->start_night(1, f.night_start + 1.0);
  f.mjd += 1.0;
  const Decision c = s->decide(f.input());
  ASSERT_EQ(a.cell, c.cell);
  EXPECT_NE(a.ra_rad, c.ra_rad);
}

TEST(Policy, PairTrackingSchedulesTheDueSecondVisit) {
  Fixture f;
  f.params.pair_tracking = true;
  f.params.pair_tracking_gap_min = 33.0;
  f.params.basis_functions = {"meridian"};  // left to itself the policy would take field 0 (HA 0)
  f.params.theta = {1.0};
  f.visit(3, kR, f.mjd - 35.0 / 1440);
  f.visit(2, kR, f.mjd - 20.0 / 1440);  // not yet due
  f.visit(7, kG, f.mjd - 1.0 / 1440);
  const Decision d = f.scheduler()->decide(f.input());
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.kind, DecisionKind::pair);
  EXPECT_EQ(d.cell, 3);
  f.params.pair_tracking = false;
  EXPECT_EQ(f.scheduler()->decide(f.input()).cell, 0);
}

// With colour pairs a run of seconds, once begun, goes on with the seconds in the beam's band inside the pair
// window (the second half of rubin's blob), not only those past the tracker's gap.
TEST(Policy, ARunOfColourSecondsGoesOnInsideThePairWindow) {
  auto decide = [](bool run_under_way) {
    Fixture f;
    f.params.pair_tracking = true;
    f.params.pair_tracking_gap_min = 33.0;
    f.params.pair_partner_weight[kG][kR] = 1.0f;
    f.params.basis_functions = {"meridian"};  // left to itself the policy would take field 0 (HA 0)
    f.params.theta = {1.0};
    f.tel.band = kR;
    if (run_under_way) f.visit(5, kG, f.mjd - 40.0 / 1440);
    f.visit(3, kG, f.mjd - 20.0 / 1440);  // inside the window [15, 60] min, younger than the gap
    if (run_under_way)
      f.visit(5, kR, f.mjd - 1.0 / 1440);  // the last visit a second, in r
    else
      f.visit(7, kR, f.mjd - 1.0 / 1440);  // the last visit a first
    return f.scheduler()->decide(f.input());
  };
  const Decision on = decide(true);
  EXPECT_EQ(on.kind, DecisionKind::pair);
  EXPECT_EQ(on.cell, 3);
  EXPECT_EQ(on.band, kR);
  const Decision off = decide(false);
  EXPECT_NE(off.kind, DecisionKind::pair);
  EXPECT_EQ(off.cell, 0);
}

// A run of seconds under way takes the nearest second due in the beam's band (the run's path), not the
// oldest, unless the oldest is pressed: half way from the tracker's gap to the window's end (now or never).
TEST(Policy, ARunOfSecondsTakesTheNearestDueSecondUnlessTheOldestIsPressed) {
  auto decide = [](double oldest_age_min) {
    Fixture f;
    f.params.pair_tracking = true;
    f.params.pair_tracking_gap_min = 33.0;
    f.params.pair_partner_weight[kG][kR] = 1.0f;
    f.params.basis_functions = {"meridian"};
    f.params.theta = {1.0};
    f.tel.band = kR;
    f.tel.az_rad = deg2rad(106);  // at field 3 (fields at azimuth 100 + 2c, all at altitude 60)
    f.tel.cumaz_rad = f.tel.az_rad;
    f.visit(5, kG, f.mjd - 58.0 / 1440);
    f.visit(1, kG, f.mjd - oldest_age_min / 1440);  // the oldest first visit, 12 deg away
    f.visit(3, kG, f.mjd - 30.0 / 1440);            // younger, where the telescope is
    f.visit(5, kR, f.mjd - 1.0 / 1440);             // the last visit a second, in r: a run under way
    return f.scheduler()->decide(f.input());
  };
  const Decision run = decide(40.0);
  EXPECT_EQ(run.kind, DecisionKind::pair);
  EXPECT_EQ(run.cell, 3);
  EXPECT_EQ(run.band, kR);
  const Decision urgent = decide(50.0);  // pressed: past (33 + 60) / 2 min
  EXPECT_EQ(urgent.kind, DecisionKind::pair);
  EXPECT_EQ(urgent.cell, 1);
}

// One deep drilling field, centred on field 2, and a state that counts it.
void one_dd_field(Fixture& f) {
  sky::FootprintSpec spec = f.footprint->spec();
  spec.dd_fields = {{"TEST", 30.0, -30.0}};
  f.footprint = std::make_unique<sky::Footprint>(f.grid, spec);
  f.state = std::make_unique<FeatureState>(8, f.m5_best, 1);
}

TEST(Policy, DeepDrillingInterruptsThenThePolicyResumes) {
  Fixture f;
  one_dd_field(f);
  f.state->start_night(5, f.night_start);
  f.params.deep_drilling.enabled = true;
  f.params.deep_drilling.sequence = {{kG, 2}, {kR, 1}, {kY, 3}};  // y is not loaded: skipped
  auto s = f.scheduler();
  std::vector<std::pair<int, int>> seq;
  for (int i = 0; i < 4; ++i) {
    const Decision d = s->decide(f.input());
    ASSERT_TRUE(d.ok());
    seq.emplace_back(d.kind == DecisionKind::deep_drilling ? d.dd_field : -1, d.band);
    const int cells[1] = {d.cell};
    f.state->add_visit(f.mjd, d.band, f.m5_best[d.band], cells, d.cell,
                       d.kind == DecisionKind::deep_drilling ? d.dd_field : -1);
    f.mjd += 40.0 / 86400;
  }
  EXPECT_EQ(seq[0], std::make_pair(0, kG));
  EXPECT_EQ(seq[1], std::make_pair(0, kG));
  EXPECT_EQ(seq[2], std::make_pair(0, kR));
  EXPECT_EQ(seq[3].first, -1);  // done: the policy resumes
  // Not due again until the cadence has passed.
  f.state->start_night(6, f.night_start + 1);
  f.params.deep_drilling.cadence_nights = 3;
  EXPECT_NE(f.scheduler()->decide(f.input()).kind, DecisionKind::deep_drilling);
  f.state->start_night(8, f.night_start + 3);
  EXPECT_EQ(f.scheduler()->decide(f.input()).kind, DecisionKind::deep_drilling);
  // Badly placed (airmass above the DD limit): no interruption.
  f.cond.airmass[2] = 1.45f;
  EXPECT_NE(f.scheduler()->decide(f.input()).kind, DecisionKind::deep_drilling);
}

// rubin's fields take several sequences of one or two bands, each on its own cadence (lsst_ddf_gen.py); with
// wait_for_band a due sequence waits for one of its bands in the beam unless the field is about to set.
TEST(Policy, DeepDrillingSequencesWaitForTheirBandAndKeepTheirOwnCadence) {
  Fixture f;
  one_dd_field(f);  // hour angle +1 h
  f.state->start_night(0, f.night_start);
  DeepDrillingParams& dd = f.params.deep_drilling;
  dd.enabled = true;
  dd.wait_for_band = true;
  DDFieldPlan plan;
  plan.sequences = {{{{kU, 2}}, 2}, {{{kG, 1}, {kI, 1}}, 1}};
  dd.fields = {plan};
  auto step = [&](int beam) {
    f.tel.band = beam;
    const Decision d = f.scheduler()->decide(f.input());
    EXPECT_TRUE(d.ok());
    if (d.kind == DecisionKind::deep_drilling) {
      const int cells[1] = {d.cell};
      f.state->add_visit(f.mjd, d.band, f.m5_best[d.band], cells, d.cell, 0);
      f.mjd += 40.0 / 86400;
      return d.band;
    }
    return -1;
  };
  // r in the beam: neither sequence has it, and the field stays well placed for hours: both wait.
  EXPECT_EQ(step(kR), -1);
  // i in the beam: the g + i sequence starts with i and is finished in g; then u waits again.
  EXPECT_EQ(step(kI), kI);
  EXPECT_EQ(step(kI), kG);
  EXPECT_EQ(step(kG), -1);
  // About to pass airmass_max (1.4 at dec -30: hour angle 3.45 h at Cerro Pachon): u starts in any band.
  f.cond.ha_rad[2] = static_cast<float>(deg2rad(15.0 * 3.0));
  EXPECT_EQ(step(kG), kU);
  EXPECT_EQ(step(kU), kU);
  EXPECT_EQ(step(kU), -1);  // both done tonight
  // The next night: g + i (every night) is due, u (every second night) is not.
  f.cond.ha_rad[2] = static_cast<float>(deg2rad(15.0));
  // (a survey visit elsewhere first: the field last visited is never a new sequence's start)
  f.state->start_night(1, f.night_start + 1);
  f.visit(0, kR, f.mjd);
  EXPECT_EQ(step(kU), -1);
  EXPECT_EQ(step(kG), kG);
  EXPECT_EQ(step(kG), kI);
  f.state->start_night(2, f.night_start + 2);
  f.visit(0, kR, f.mjd);
  EXPECT_EQ(step(kU), kU);
  // Without waiting, a due sequence starts in its listed order whatever the beam.
  dd.wait_for_band = false;
  f.state->start_night(4, f.night_start + 4);
  f.visit(0, kR, f.mjd);
  EXPECT_EQ(step(kR), kU);
}

// rubin's even_odd (lsst_ddf_gen.py): g + i on even nights, r + z on odd ones, whatever their cadence says.
TEST(Policy, DeepDrillingSequencesKeepTheirNightParity) {
  Fixture f;
  one_dd_field(f);
  DeepDrillingParams& dd = f.params.deep_drilling;
  dd.enabled = true;
  DDFieldPlan plan;
  plan.sequences = {{{{kG, 1}, {kI, 1}}, 1, 0}, {{{kR, 1}, {kZ, 1}}, 1, 1}};
  dd.fields = {plan};
  // The bands each night's deep drilling takes, until the policy resumes.
  auto night = [&](int index) {
    f.state->start_night(index, f.night_start + index);
    f.visit(0, kR, f.mjd);  // the field last visited is never a new sequence's start
    std::string bands;
    for (int i = 0; i < 6; ++i) {
      const Decision d = f.scheduler()->decide(f.input());
      if (d.kind != DecisionKind::deep_drilling) break;
      bands += "ugrizy"[d.band];
      const int cells[1] = {d.cell};
      f.state->add_visit(f.mjd, d.band, f.m5_best[d.band], cells, d.cell, 0);
      f.mjd += 40.0 / 86400;
    }
    return bands;
  };
  EXPECT_EQ(night(0), "gi");
  EXPECT_EQ(night(1), "rz");
  EXPECT_EQ(night(2), "gi");
  EXPECT_EQ(night(5), "rz");
  // Without a parity both are due every night.
  dd.fields[0].sequences[0].night_parity = -1;
  dd.fields[0].sequences[1].night_parity = -1;
  EXPECT_EQ(night(6), "girz");
}

TEST(Policy, PairsInAllRegionsOption) {
  Fixture f;
  f.visit(4, kR, f.mjd - 30.0 / 1440);  // SCP, visited once
  f.visit(7, kG, f.mjd - 1.0 / 1440);
  f.params.constraints = {"night_cap", "pair_window"};
  f.params.explain_top_k = 100;
  auto feasible_scp = [&] {
    const Decision d = f.scheduler()->decide(f.input());
    bool found = d.explanation.chosen.cell == 4;
    for (const Candidate& c : d.explanation.candidates) found |= c.cell == 4;
    return found;
  };
  EXPECT_FALSE(feasible_scp());  // cap 1
  f.params.pairs_in_all_regions = true;
  EXPECT_TRUE(feasible_scp());  // cap raised to 2, and 30 min is inside the window
}

}  // namespace
}  // namespace fbsched::scheduler

namespace {

// The default model, its conditions at t0 (dark time, Moon up, seeing 0.7", clear) and its scheduler
// parameters with deep drilling off (policy decisions only): the set-up of the snapshot tests below.
struct DarkTime {
  std::unique_ptr<fbsched::io::SurveyModel> model = fbsched::io::SurveyModel::build(fbsched::io::Config());
  double t0 = 60981.10;
  fbsched::sky::Conditions cond;
  fbsched::scheduler::SchedulerParams p;
  DarkTime() {
    model->conditions.compute(t0, 0.7, 0.0, cond, static_cast<float>(model->scheduler.airmass_max));
    p = model->scheduler;
    p.deep_drilling.enabled = false;
  }
};

// The snapshot constraints' result, reused by the decisions of one conditions snapshot, gives the decisions
// and exclusion counts of a scheduler that recomputes everything.
TEST(Policy, SnapshotReuseChangesNoDecision) {
  DarkTime dark;
  const auto& model = dark.model;
  const double t0 = dark.t0;
  fbsched::sky::Conditions& cond = dark.cond;
  const fbsched::scheduler::SchedulerParams& p = dark.p;
  fbsched::scheduler::Scheduler reuse(model->grid, model->footprint, model->observatory, p,
                                      model->site.latitude_deg, model->m5_ref, 1);
  fbsched::scheduler::Scheduler fresh(model->grid, model->footprint, model->observatory, p,
                                      model->site.latitude_deg, model->m5_ref, 1);
  fbsched::scheduler::FeatureState state(model->grid.size(), model->m5_ref, model->footprint.num_dd_fields());
  state.start_night(0, t0 - 0.05);
  fbsched::observatory::TelescopeState tel = model->observatory.park(0x1F, 2);
  double t = t0;
  std::vector<int> fov;
  for (int i = 0; i < 12; ++i) {
    const fbsched::scheduler::DecisionInput a{&cond, &state, tel, t, t0 + 0.3, true, 42};
    const fbsched::scheduler::DecisionInput b{&cond, &state, tel, t, t0 + 0.3, true, 0};
    const fbsched::scheduler::Decision da = reuse.decide(a), db = fresh.decide(b);
    ASSERT_EQ(da.kind, fbsched::scheduler::DecisionKind::survey);
    EXPECT_EQ(da.cell, db.cell) << i;
    EXPECT_EQ(da.band, db.band) << i;
    EXPECT_EQ(da.explanation.excluded, db.explanation.excluded) << i;
    EXPECT_EQ(da.explanation.feasible, db.explanation.feasible) << i;
    // Take the visit: the state changes, the conditions do not.
    fov.clear();
    model->grid.query_disc(da.ra_rad, da.dec_rad, fbsched::astro::deg2rad(1.75), fov);
    t += 40.0 / 86400.0;
    state.add_visit(t, da.band, cond.m5[da.band][da.cell], fov, da.cell, da.dd_field);
    tel.band = da.band;
  }
}

}  // namespace

namespace {

// Issue 13: a caller that refills one Conditions object in place at the same time (the operations
// service's case) must get decisions from the new values. The quality basis function once cached by the
// object's address and time and kept the old ones.
TEST(Policy, ConditionsRefilledInPlaceAreNeverStale) {
  DarkTime dark;
  const auto& model = dark.model;
  const double t0 = dark.t0;
  fbsched::sky::Conditions& cond = dark.cond;
  // Measured conditions that differ cell by cell (a patchy sky): the ranking of m5 within each band changes.
  fbsched::sky::Conditions other = cond;
  for (int b = 0; b < fbsched::sky::kNumBands; ++b)
    for (int c = 0; c < other.size(); ++c) other.m5[b][c] -= 0.3f * static_cast<float>((c * 7919) % 11);
  const fbsched::scheduler::SchedulerParams& p = dark.p;
  fbsched::scheduler::Scheduler kept(model->grid, model->footprint, model->observatory, p,
                                     model->site.latitude_deg, model->m5_ref, 1);
  fbsched::scheduler::FeatureState state(model->grid.size(), model->m5_ref, model->footprint.num_dd_fields());
  state.start_night(0, t0 - 0.05);
  const fbsched::observatory::TelescopeState tel = model->observatory.park(0x1F, 2);
  // Warm the scheduler's caches on the first conditions, then refill the same object (same time, same
  // address) and compare with a scheduler that never saw the first.
  (void)kept.decide({&cond, &state, tel, t0, t0 + 0.3, true, 0});
  cond = other;
  const fbsched::scheduler::Decision a = kept.decide({&cond, &state, tel, t0, t0 + 0.3, true, 0});
  fbsched::scheduler::Scheduler fresh(model->grid, model->footprint, model->observatory, p,
                                      model->site.latitude_deg, model->m5_ref, 1);
  const fbsched::scheduler::Decision b = fresh.decide({&other, &state, tel, t0, t0 + 0.3, true, 0});
  EXPECT_EQ(a.cell, b.cell);
  EXPECT_EQ(a.band, b.band);
  EXPECT_EQ(a.explanation.chosen.phi, b.explanation.chosen.phi);
}

// The argmin as the policy's scan finds it: the first strictly lower cost wins.
std::size_t scan_argmin(const std::vector<float>& c) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c[i] < c[best]) best = i;
  return best;
}

// m costs drawn from a few distinct values (many ties) among signed zeros, NaNs, infinities and numbers.
std::vector<float> awkward_costs(std::mt19937& rng, std::size_t m) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<float> values = {0.0f, -0.0f, 1.0f, -1.0f, 2.5f, -2.5f, nan, inf, -inf, 1e-30f};
  const int distinct = 1 + static_cast<int>(rng() % values.size());
  std::vector<float> c(m);
  for (float& v : c) v = values[rng() % distinct];
  return c;
}

// The argmin's two-pass form (issue 29) against the scan it replaces, over random costs with many ties (a
// few distinct values), signed zeros, NaNs (first or not) and infinities, at every length around its 8 lanes.
TEST(Policy, TheArgminIsTheFirstStrictlyLowestAsTheScanFindsIt) {
  std::mt19937 rng(29);
  int with_nan_first = 0, ties = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const std::size_t m = 1 + rng() % 40;
    const std::vector<float> c = awkward_costs(rng, m);
    const std::size_t want = scan_argmin(c), got = fbsched::scheduler::first_argmin(c.data(), m);
    ASSERT_EQ(got, want) << "trial " << trial << " m " << m;
    with_nan_first += std::isnan(c[0]);
    ties += std::count(c.begin(), c.end(), c[want]) > 1;
  }
  EXPECT_GT(with_nan_first, 100);  // the cases that matter were drawn
  EXPECT_GT(ties, 1000);
  EXPECT_EQ(fbsched::scheduler::first_argmin(nullptr, 0), 0u);
}

// The band-by-band pass's argmin (issue 29): from each range's lowest cost, the scan's index, over the same
// random costs cut into up to six ranges (empty ones included), as fused_pass_by_band cuts its pairs by band.
TEST(Policy, TheArgminByRangeIsTheScansFromEachRangesLowest) {
  std::mt19937 rng(31);
  int empty_ranges = 0, all_nan_ranges = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const std::size_t m = 1 + rng() % 60;
    const std::vector<float> c = awkward_costs(rng, m);
    std::vector<std::size_t> cut = {0, m};
    for (int k = 0; k < 5; ++k) cut.push_back(rng() % (m + 1));
    std::sort(cut.begin(), cut.end());
    std::vector<float> low(cut.size() - 1);
    for (std::size_t r = 0; r + 1 < cut.size(); ++r) {
      low[r] = fbsched::scheduler::lowest_cost(c.data() + cut[r], cut[r + 1] - cut[r]);
      empty_ranges += cut[r + 1] == cut[r];
      all_nan_ranges += cut[r + 1] > cut[r] && std::all_of(c.begin() + cut[r], c.begin() + cut[r + 1],
                                                           [](float v) { return std::isnan(v); });
    }
    ASSERT_EQ(fbsched::scheduler::first_argmin_by_range(c.data(), cut, low), scan_argmin(c))
        << "trial " << trial << " m " << m;
  }
  EXPECT_GT(empty_ranges, 1000);
  EXPECT_GT(all_nan_ranges, 100);
  const std::vector<std::size_t> two = {0, 1, 2};
  const std::vector<float> one = {0.0f};
  EXPECT_THROW(fbsched::scheduler::first_argmin_by_range(nullptr, two, one), std::exception);
}

}  // namespace

namespace {

// dither_mode spin (issue 25): a cell is observed at its centre on the night's turned grid, and the slew the
// policy weighs (f1) is the move to that pointing, not to the cell's centre up to spin_reach_deg away (the
// centre was costed before, and a run of neighbours on the turned grid was not the run of shortest moves).
TEST(Policy, SpinPointingsAreWhereTheSlewIsCostedTo) {
  DarkTime dark;
  const auto& model = dark.model;
  const double t0 = dark.t0;
  fbsched::sky::Conditions& cond = dark.cond;
  fbsched::scheduler::SchedulerParams p = dark.p;
  p.dither = true;
  p.dither_mode = fbsched::scheduler::SchedulerParams::DitherMode::spin;
  p.spin_reach_deg = 1.75;
  fbsched::scheduler::Scheduler s(model->grid, model->footprint, model->observatory, p,
                                  model->site.latitude_deg, model->m5_ref, 5);
  fbsched::scheduler::FeatureState state(model->grid.size(), model->m5_ref, model->footprint.num_dd_fields());
  state.start_night(0, t0 - 0.05);
  const fbsched::observatory::Observatory& obs = model->observatory;
  fbsched::observatory::TelescopeState tel = obs.park(0x1F, 2);
  // alt/az of a direction as the conditions compute them: the frame's horizon matrix.
  auto altaz = [&](double ra, double dec, float& alt, float& az) {
    const fbsched::astro::Vec3 nea =
        fbsched::astro::mul(cond.frame.icrs_to_horizon, fbsched::astro::unit_vector(ra, dec));
    const double a = std::atan2(nea[1], nea[0]);
    alt = static_cast<float>(std::atan2(nea[2], std::hypot(nea[0], nea[1])));
    az = static_cast<float>(a < 0.0 ? a + fbsched::astro::kTwoPi : a);
  };
  auto slew_to = [&](float alt, float az, int band) {
    fbsched::observatory::SlewMap m;
    obs.cell_moves(tel, &alt, &az, 1, m);
    return m.base_s[0] + obs.band_add_s(tel, band);
  };
  double t = t0;
  std::vector<int> fov;
  double largest_offset = 0.0, largest_centre_error_s = 0.0;
  std::map<int, std::pair<double, double>> pointing;  // tonight's pointing of each cell observed
  for (int i = 0; i < 40; ++i) {
    const fbsched::scheduler::Decision d = s.decide({&cond, &state, tel, t, t0 + 0.3, true, 0});
    ASSERT_TRUE(d.ok()) << i;
    const double offset = fbsched::astro::separation(d.ra_rad, d.dec_rad, model->grid.ra_rad(d.cell),
                                                     model->grid.dec_rad(d.cell));
    EXPECT_LE(offset, fbsched::astro::deg2rad(1.75) + 1e-12) << i;
    largest_offset = std::max(largest_offset, offset);
    // One pointing per cell in a night: a pair's second visit covers the first's cells.
    const auto [it, first] = pointing.emplace(d.cell, std::make_pair(d.ra_rad, d.dec_rad));
    if (!first) {
      EXPECT_EQ(it->second.first, d.ra_rad) << i;
      EXPECT_EQ(it->second.second, d.dec_rad) << i;
    }
    float alt = 0.0f, az = 0.0f;
    altaz(d.ra_rad, d.dec_rad, alt, az);
    const float f1 = d.explanation.chosen.features[0];
    EXPECT_NEAR(f1, slew_to(alt, az, d.band), 1e-3) << i;
    largest_centre_error_s = std::max(
        largest_centre_error_s,
        static_cast<double>(std::fabs(f1 - slew_to(cond.alt_rad[d.cell], cond.az_rad[d.cell], d.band))));
    // Take the visit at the pointing.
    const fbsched::observatory::Slew sl = obs.slew(tel, alt, az, d.band);
    tel = obs.arrive(tel, sl, alt, az, d.band);
    fov.clear();
    model->grid.query_disc(d.ra_rad, d.dec_rad, fbsched::astro::deg2rad(1.75), fov);
    t += 40.0 / 86400.0;
    state.add_visit(t, d.band, cond.m5[d.band][d.cell], fov, d.cell, d.dd_field);
  }
  EXPECT_GT(largest_offset, fbsched::astro::deg2rad(0.3));  // the grid really turned
  EXPECT_GT(largest_centre_error_s, 0.05);                  // and the centre would have costed otherwise
  // The next night turns the grid another way.
  state.start_night(1, t0 + 0.95);
  model->conditions.compute(t0 + 1.0, 0.7, 0.0, cond, static_cast<float>(model->scheduler.airmass_max));
  const fbsched::scheduler::Decision next = s.decide({&cond, &state, tel, t0 + 1.0, t0 + 1.3, true, 0});
  ASSERT_TRUE(next.ok());
  if (pointing.count(next.cell)) {
    EXPECT_NE(pointing[next.cell].first, next.ra_rad);
  }
}

}  // namespace
