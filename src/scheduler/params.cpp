#include "fbsched/scheduler/params.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "fbsched/util/error.hpp"

namespace fbsched::scheduler {

void SchedulerParams::validate() const {
  rolling.validate();
  auto fail = [](const std::string& m) { throw Error("scheduler: " + m); };
  if (basis_functions.empty()) fail("no basis functions");
  if (theta.size() != basis_functions.size())
    fail(fmt::format("{} theta values for {} basis functions", theta.size(), basis_functions.size()));
  for (double t : theta)
    if (!std::isfinite(t)) fail("theta values must be finite");
  if (!(w1_min >= 0.0 && w2_min > w1_min)) fail("pair window must satisfy 0 <= W1 < W2");
  if (!(airmass_max >= 1.0)) fail("airmass horizon must be at least 1");
  std::set<std::string> seen;
  for (const RegionRules& r : regions) {
    if (!seen.insert(r.region).second) fail(fmt::format("region '{}' has two sets of rules", r.region));
    if (r.nightly_cap < 1) fail(fmt::format("region '{}': nightly cap must be at least 1", r.region));
    if (r.min_gap_nights < 1) fail(fmt::format("region '{}': min_gap_nights must be at least 1", r.region));
  }
  if (deep_drilling.cadence_nights < 1) fail("deep drilling cadence must be at least one night");
  std::set<int> bands;
  for (const DDStep& s : deep_drilling.sequence) {
    if (s.visits < 1) fail("deep drilling steps need at least one visit");
    if (!bands.insert(s.band).second) fail("a band appears twice in the deep drilling sequence");
  }
  if (!(deep_drilling.wait_margin_min >= 0.0 && std::isfinite(deep_drilling.wait_margin_min)))
    fail("deep drilling wait margin must be finite and not negative");
  const TwilightNearSunParams& tw = twilight;
  for (int b : tw.bands)
    if (b < 0 || b >= sky::kNumBands) fail(fmt::format("twilight near-Sun band {} out of range", b));
  if (tw.enabled && tw.bands.empty()) fail("the twilight near-Sun survey needs at least one band");
  if (!(tw.exposure_s > 0.0 && std::isfinite(tw.exposure_s)))
    fail("twilight near-Sun exposure must be positive");
  if (tw.repeats < 1 || tw.night_every < 1)
    fail("twilight near-Sun repeats and night_every must be at least 1");
  if (!(tw.gap_min >= 0.0 && tw.airmass_max >= 1.0)) fail("twilight near-Sun gap or airmass out of range");
  for (std::size_t k = 0; k < deep_drilling.fields.size(); ++k) {
    const DDFieldPlan& f = deep_drilling.fields[k];
    if (f.with >= static_cast<int>(deep_drilling.fields.size()) || f.with == static_cast<int>(k))
      fail(fmt::format("deep drilling field {} follows field {}, which is not another field", k, f.with));
    // The bands of a field's sequences are disjoint: tonight's visits per band tell how far each got.
    std::set<int> field_bands;
    for (const DDSequence& q : f.sequences) {
      if (q.cadence_nights < 0) fail("deep drilling cadence must be at least one night");
      if (q.night_parity < -1 || q.night_parity > 1) fail("deep drilling night parity must be -1, 0 or 1");
      for (const DDStep& s : q.steps) {
        if (s.band < 0 || s.band >= sky::kNumBands)
          fail(fmt::format("deep drilling band {} out of range", s.band));
        if (s.visits < 1) fail("deep drilling steps need at least one visit");
        if (!field_bands.insert(s.band).second)
          fail(fmt::format("deep drilling field {}: a band appears in two of its sequences (or twice)", k));
      }
    }
  }
}

}  // namespace fbsched::scheduler
