#pragma once
// What features, basis functions and constraints read at a decision: the model (grid, footprint, observatory,
// parameters), the conditions, the feature state, the telescope, and the per-decision features that are
// computed once and shared (paper Table 2). Pairs are indexed band * num_cells + cell, as Conditions::m5.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fbsched/observatory/observatory.hpp"
#include "fbsched/scheduler/feature_state.hpp"
#include "fbsched/scheduler/params.hpp"
#include "fbsched/sky/conditions.hpp"
#include "fbsched/sky/footprint.hpp"
#include "fbsched/sky/grid.hpp"

namespace fbsched::scheduler {

inline constexpr int kNumFeatures = 7;

// The read-only model a scheduler is built on, with what depends only on it precomputed.
struct SchedulerModel {
  const sky::SkyGrid* grid = nullptr;
  const sky::Footprint* footprint = nullptr;
  const observatory::Observatory* observatory = nullptr;
  SchedulerParams params;
  double latitude_rad = 0.0;
  std::array<double, sky::kNumBands> m5_best{};  // zenith, dark sky, median seeing: the quality reference
  // Per cell: the index into params.regions of its region's rules (-1: no rules), its target weights per band
  // (0 outside every region), and the hour angle at which it sets below the airmass horizon (pi: never sets,
  // negative: never rises).
  std::vector<int> rules_of_cell;
  std::array<std::vector<float>, sky::kNumBands> weight;
  std::vector<float> ha_set_rad;
  // The rules a cell follows (nullptr for none), with pairs_in_all_regions applied.
  const RegionRules* rules(int cell) const {
    const int r = rules_of_cell[cell];
    return r < 0 ? nullptr : &params.regions[r];
  }
};

struct DecisionContext {
  const SchedulerModel* model = nullptr;
  const sky::Conditions* cond = nullptr;
  const FeatureState* state = nullptr;
  observatory::TelescopeState telescope;
  double mjd = 0.0;
  double night_end_mjd = 0.0;
  bool dome_open = true;
  std::uint64_t seed = 0;
  // DecisionInput::snapshot_id: nonzero promises that cond is the same, unchanged object for every decision
  // of that id, so plug-ins may cache what depends only on it; 0 promises nothing.
  std::uint64_t snapshot_id = 0;

  // Features computed once per decision and shared by the plug-ins.
  std::vector<float> time_to_set_min;         // f4 per cell: minutes until invisible (0 if invisible now)
  std::vector<float> since_last_tonight_min;  // per cell: minutes since its last visit tonight (inf if none)
  // f1 as a cell's move and a band's addition (Observatory::slew_map's sum, kept apart so that a decision
  // writes one value per cell, not one per pair): valid for the cells that reached the slew stage.
  std::vector<float> cell_slew_s;              // per cell: the move, no filter change (NaN: unreachable)
  std::vector<std::uint8_t> cell_slew_reason;  // per cell: observatory::Unreachable of the move
  std::array<float, sky::kNumBands> band_slew_add_s{};  // per band: its filter change (NaN: not loaded)
  // Cells with at least one pair not yet excluded, in increasing order, kept up to date by the scheduler
  // between constraints: a constraint need only look at these.
  std::vector<int> alive_cells;

  int num_cells() const { return state->num_cells(); }
  // pair / num_cells by a multiply and shift (a division per pair is a real cost in the plug-in loops): exact
  // for pairs below 2^40 / num_cells, far above num_cells x 6. Set by the scheduler (set_num_cells).
  std::uint64_t pair_div_magic = 0;
  int pair_div_cells = 1;
  void set_num_cells(int n) {
    pair_div_cells = n;
    pair_div_magic =
        ((std::uint64_t{1} << 40) + static_cast<std::uint64_t>(n) - 1) / static_cast<std::uint64_t>(n);
  }
  int band_of(int pair) const {
    return static_cast<int>((static_cast<std::uint64_t>(pair) * pair_div_magic) >> 40);
  }
  int cell_of(int pair) const { return pair - band_of(pair) * pair_div_cells; }
  // f1 of a pair in s (NaN: unreachable), and why it cannot be reached (observatory::Unreachable, 0: it can).
  float slew_s(int pair) const {
    const int b = band_of(pair);
    return cell_slew_s[pair - b * pair_div_cells] + band_slew_add_s[b];
  }
  std::uint8_t slew_reason(int pair) const {
    const int b = band_of(pair);
    const std::uint8_t r = cell_slew_reason[pair - b * pair_div_cells];
    if (r != 0) return r;
    return std::isnan(band_slew_add_s[b])
               ? static_cast<std::uint8_t>(observatory::Unreachable::band_not_loaded)
               : std::uint8_t{0};
  }
  // Features f1..f7 of one pair (f1 s, f2 count, f3 min, f4 min, f5 reference visits, f6 mag, f7 h).
  std::array<float, kNumFeatures> features(int pair) const;
};

}  // namespace fbsched::scheduler
