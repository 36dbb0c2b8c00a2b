// Targets of opportunity (issue 26): an event's region tiled with the fewest pointings a greedy cover finds,
// and each step of its follow-up sequence an interruption of the policy (paper section 4.2) taken as soon as
// its tiles are observable: from alert + delay until the next step's delay (the last: until the event
// expires), every tile in each of the step's bands `visits` times. After rubin_scheduler's scripted ToO
// surveys (surveys/too_scripted_surveys.py, example/too_surveys.py). What is left of a step follows from the
// follow-up visits in the feature state, so a resumed survey continues it exactly.
#include <fmt/format.h>
#include <healpix_base.h>

#include <algorithm>
#include <cmath>

#include "fbsched/astro/angles.hpp"
#include "fbsched/scheduler/scheduler.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::scheduler {

namespace {

// Greedy set cover (the classical ln n approximation of the minimum): the target cells covered by pointings
// at cell centres near them, each covering the cells within the field-of-view radius. Ties go to the first
// candidate (cells in increasing order), so the cover is deterministic.
std::vector<int> greedy_tiles(const sky::SkyGrid& grid, std::vector<int> target, double fov_rad) {
  std::sort(target.begin(), target.end());
  target.erase(std::unique(target.begin(), target.end()), target.end());
  std::vector<int> candidates, near;
  for (int c : target) grid.query_disc(grid.ra_rad(c), grid.dec_rad(c), fov_rad, candidates);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  auto index = [&](int c) { return std::lower_bound(target.begin(), target.end(), c) - target.begin(); };
  std::vector<std::vector<std::size_t>> covers(candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    near.clear();
    grid.query_disc(grid.ra_rad(candidates[k]), grid.dec_rad(candidates[k]), fov_rad, near);
    for (int c : near)
      if (std::binary_search(target.begin(), target.end(), c)) covers[k].push_back(index(c));
  }
  std::vector<bool> covered(target.size(), false);
  std::size_t left = target.size();
  std::vector<int> tiles;
  while (left > 0) {
    std::size_t best = 0, best_gain = 0;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      std::size_t gain = 0;
      for (std::size_t i : covers[k]) gain += !covered[i];
      if (gain > best_gain) {
        best = k;
        best_gain = gain;
      }
    }
    if (best_gain == 0) break;  // unreachable: every target cell covers itself
    tiles.push_back(candidates[best]);
    for (std::size_t i : covers[best])
      if (!covered[i]) {
        covered[i] = true;
        --left;
      }
  }
  return tiles;
}

// The decision cells of an event's region: those whose centres are inside the disc (or the cell holding a
// disc smaller than a cell), or, for a map, those whose centres fall in a credible pixel together with the
// cells holding each credible pixel's centre (so that a map finer than the grid loses no pixel).
std::vector<int> region_cells(const sky::SkyGrid& grid, const TooEvent& e) {
  std::vector<int> cells;
  if (e.map_nside > 0) {
    const T_Healpix_Base<std::int64_t> base(e.map_nside, RING, SET_NSIDE);
    std::vector<std::int64_t> sorted = e.map_pixels;
    std::sort(sorted.begin(), sorted.end());
    for (int c = 0; c < grid.size(); ++c) {
      const std::int64_t p = base.ang2pix(pointing(0.5 * M_PI - grid.dec_rad(c), grid.ra_rad(c)));
      if (std::binary_search(sorted.begin(), sorted.end(), p)) cells.push_back(c);
    }
    for (std::int64_t p : e.map_pixels) {
      const pointing at = base.pix2ang(p);
      cells.push_back(grid.cell_at(at.phi, 0.5 * M_PI - at.theta));
    }
    return cells;
  }
  grid.query_disc(astro::deg2rad(e.ra_deg), astro::deg2rad(e.dec_deg), astro::deg2rad(e.radius_deg), cells);
  if (cells.empty()) cells.push_back(grid.cell_at(astro::deg2rad(e.ra_deg), astro::deg2rad(e.dec_deg)));
  return cells;
}

}  // namespace

std::vector<int> too_tiles_for(const sky::SkyGrid& grid, const TooEvent& e, double fov_radius_deg) {
  return greedy_tiles(grid, region_cells(grid, e), astro::deg2rad(fov_radius_deg));
}

void Scheduler::init_too() {
  const TooParams& too = model_.params.too;
  const double fov = model_.observatory->params().fov_radius_deg;
  for (const TooEvent& e : too.events) too_tiles_.push_back(too_tiles_for(*model_.grid, e, fov));
}

int Scheduler::add_too_event(TooEvent event) {
  TooParams& too = model_.params.too;
  if (too.event_of(event.id) >= 0) throw Error(fmt::format("event {:.40}: the id is given twice", event.id));
  if (event.sequence < 0 || event.sequence >= static_cast<int>(too.sequences.size()))
    throw Error(fmt::format("event {:.40}: no such sequence", event.id));
  too_tiles_.push_back(too_tiles_for(*model_.grid, event, model_.observatory->params().fov_radius_deg));
  too.events.push_back(std::move(event));
  return static_cast<int>(too.events.size()) - 1;
}

bool Scheduler::too(const DecisionInput& in, Decision& out) {
  const TooParams& too = model_.params.too;
  if (too.events.empty() || !in.dome_open) return false;
  const sky::Conditions& cond = *in.conditions;
  const FeatureState& st = *in.state;
  const int n = model_.grid->size();
  // The earliest alert first: among its (tile, band) pairs still owed by the current step, one in the band in
  // the beam, then the nearest.
  for (std::size_t k = 0; k < too.events.size(); ++k) {
    const TooEvent& e = too.events[k];
    // An event not begun by its expiry is dropped; one begun runs its sequence to the end, each step from
    // its delay until the next one's, the last for a day.
    if (in.mjd < e.mjd) continue;
    if (in.mjd >= e.mjd + e.expiry_days && !st.too_begun(static_cast<int>(k))) continue;
    const TooSequence& seq = too.sequences[e.sequence];
    int step = -1;
    for (std::size_t s = 0; s < seq.steps.size(); ++s)
      if (e.mjd + seq.steps[s].delay_h / 24.0 <= in.mjd) step = static_cast<int>(s);
    if (step < 0) continue;
    if (step + 1 == static_cast<int>(seq.steps.size()) &&
        in.mjd >= e.mjd + seq.steps[step].delay_h / 24.0 + 1.0)
      continue;
    const TooStep& ts = seq.steps[step];
    const double since = e.mjd + ts.delay_h / 24.0;
    const std::vector<int>& tiles = too_tiles_[k];
    std::vector<int> owed;
    for (int c : tiles) {
      if (!(cond.airmass[c] >= 1.0f && cond.airmass[c] <= too.airmass_max)) continue;
      for (int b : ts.bands)
        if (observatory::has_band(in.telescope.loaded, b) &&
            st.too_visits_since(static_cast<int>(k), c, b, since) < ts.visits_in(b)) {
          owed.push_back(c);
          break;
        }
    }
    if (owed.empty()) continue;
    compute_slews(owed);
    int best_cell = -1, best_band = -1;
    float best_slew = std::numeric_limits<float>::infinity();
    bool best_in_beam = false;
    for (int c : owed)
      for (int b : ts.bands) {
        if (!observatory::has_band(in.telescope.loaded, b) ||
            st.too_visits_since(static_cast<int>(k), c, b, since) >= ts.visits_in(b))
          continue;
        const std::size_t p = static_cast<std::size_t>(b) * n + c;
        if (ctx_.slew_reason(static_cast<int>(p)) != 0) continue;
        const bool in_beam = b == in.telescope.band;
        if (best_cell < 0 || (in_beam && !best_in_beam) ||
            (in_beam == best_in_beam && ctx_.slew_s(static_cast<int>(p)) < best_slew)) {
          best_cell = c;
          best_band = b;
          best_slew = ctx_.slew_s(static_cast<int>(p));
          best_in_beam = in_beam;
        }
      }
    if (best_cell < 0) continue;
    interrupt(in, DecisionKind::too, best_cell, best_band, out);
    out.ra_rad = model_.grid->ra_rad(best_cell);  // the tile's pointing: never dithered off the cover
    out.dec_rad = model_.grid->dec_rad(best_cell);
    out.too_event = static_cast<int>(k);
    out.exposure_s = ts.exposure_s;
    out.note = "too:" + seq.name;
    return true;
  }
  return false;
}

}  // namespace fbsched::scheduler
