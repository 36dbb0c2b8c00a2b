#pragma once
// The Feature-Based scheduler (paper sections 2-4): before each visit, features of every (cell, band) pair,
// feasibility by named constraints, basis functions of the feasible pairs, and the linear policy
// argmin sum_k theta_k Phi_k. Deep drilling sequences and (optionally) tracked pairs interrupt it; afterwards
// the memoryless policy simply resumes. Every decision carries its explanation.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/site.hpp"
#include "fbsched/scheduler/alive_cells.hpp"
#include "fbsched/scheduler/context.hpp"
#include "fbsched/scheduler/plugins.hpp"
#include "fbsched/sky/conditions.hpp"

namespace fbsched::scheduler {

struct Candidate {
  int cell = -1, band = -1;
  std::array<float, kNumFeatures> features{};
  std::vector<float> phi;
  double cost = 0.0;  // sum theta_k phi_k
};

struct Explanation {
  Candidate chosen;
  std::vector<Candidate> candidates;  // the next best, best first (SchedulerParams::explain_top_k of them)
  std::vector<int> excluded;          // pairs excluded by each constraint, in the order of constraint_names()
  int feasible = 0;
};

enum class DecisionKind : std::uint8_t { none, survey, pair, deep_drilling, twilight_near_sun, too };
const char* kind_name(DecisionKind kind);

struct Decision {
  DecisionKind kind = DecisionKind::none;
  bool ok() const { return kind != DecisionKind::none; }
  int cell = -1, band = -1;
  double ra_rad = 0.0, dec_rad = 0.0;  // the pointing (the cell centre, dithered if configured)
  int dd_field = -1;
  int too_event = -1;  // a target-of-opportunity follow-up: the event's index (TooParams::events)
  // The visit's own exposure (one exposure of this length; the twilight near-Sun survey's 15 s); NaN: the
  // band's configured exposures.
  double exposure_s = std::numeric_limits<double>::quiet_NaN();
  std::string note;      // e.g. "DD:COSMOS" or "pair"
  std::string why_none;  // with no feasible pair: which constraints excluded what
  Explanation explanation;
};

struct DecisionInput {
  const sky::Conditions* conditions = nullptr;
  const FeatureState* state = nullptr;
  observatory::TelescopeState telescope;
  double mjd = 0.0;
  double night_end_mjd = 0.0;
  bool dome_open = true;
  // Nonzero: decisions given the same id promise the same conditions object, unchanged, so the scheduler may
  // reuse what depends only on it (the snapshot constraints). 0 (hand-built conditions): nothing is reused.
  std::uint64_t snapshot_id = 0;
};

// Per band, the m5 of a reference visit: zenith, dark sky, median seeing (the quality threshold's and f5's
// reference; REFERENCE.md sections 8-9).
std::array<double, sky::kNumBands> reference_m5(const sky::ConditionsParams& params,
                                                double median_fwhm500_arcsec);

// The pointings (cells) that cover a target of opportunity's disc: the fewest a greedy set cover finds.
std::vector<int> too_tiles_for(const sky::SkyGrid& grid, const TooEvent& event, double fov_radius_deg);

// The policy's argmin over m costs: the first index of the lowest (NaN never chosen, unless cost[0] is NaN:
// then 0), as a scan keeping the first strictly lower one finds it; 0 for none.
std::size_t first_argmin(const float* cost, std::size_t m);
// The lowest of m costs, NaN ignored (+inf for none), vectorised as first_argmin's first pass.
float lowest_cost(const float* cost, std::size_t m);
// first_argmin(cost, start.back()) from the lowest cost (lowest_cost) of each of the consecutive ranges
// [start[r], start[r + 1]) that tile it, low[r]: the same index, found by a look into one range instead of a
// pass over every cost (fused_pass_by_band has each band's lowest already).
std::size_t first_argmin_by_range(const float* cost, std::span<const std::size_t> start,
                                  std::span<const float> low);

class Scheduler {
 public:
  // grid, footprint and observatory must outlive the scheduler. seed drives the dithering.
  Scheduler(const sky::SkyGrid& grid, const sky::Footprint& footprint,
            const observatory::Observatory& observatory, SchedulerParams params, double latitude_deg,
            const std::array<double, sky::kNumBands>& m5_best, std::uint64_t seed);

  Decision decide(const DecisionInput& in);
  // New weights, one per basis function, from the next decision on (training); the parameters keep theta.
  void set_theta(const std::vector<double>& theta);
  const std::vector<float>& theta() const { return theta_; }
  // Bands the policy's pass skipped so far because their lower bound could not beat the best pair found.
  std::uint64_t bands_skipped() const { return bands_skipped_; }

  const SchedulerModel& model() const { return model_; }
  // A target of opportunity received while the survey runs (the service's POST /v1/too, Python's add_too):
  // tiled and followed up from the next decision on, as those of too.events are; its index. Throws Error for
  // an id already taken or an unknown sequence.
  int add_too_event(TooEvent event);
  const SchedulerParams& params() const { return model_.params; }
  const std::vector<std::string>& basis_function_names() const { return bf_names_; }
  const std::vector<std::string>& constraint_names() const { return constraint_names_; }

  // What the last decide() evaluated, valid until the next call (the Python module's stepping shows it):
  // whether the policy was evaluated (not for a deep drilling visit or when nothing was feasible), the
  // pairs it chose among (after pair tracking), Phi of basis function k for pair i at [k * pairs + i], the
  // costs, and the context (features of those pairs, the exclusions of every pair).
  bool last_evaluated() const { return evaluated_; }
  std::span<const int> last_pairs() const { return pairs_; }
  // (last_phi() only with keep_phi(true): the fused pass of built-in basis functions keeps no Phi.)
  std::span<const float> last_phi() const { return phi_; }
  void keep_phi(bool on) { keep_phi_ = on; }
  std::span<const float> last_cost() const { return cost_; }
  std::span<const std::uint8_t> last_excluded() const { return excluded_; }
  const DecisionContext& last_context() const { return ctx_; }

  // The result of the leading constraints that depend only on the conditions snapshot (snapshot_only()):
  // the exclusions, alive cells and per-constraint counts every decision of that snapshot starts from.
  struct SnapshotCache {
    std::uint64_t id = 0;
    observatory::BandMask loaded{};
    bool dome_open = false;
    std::vector<std::uint8_t> excluded;
    std::vector<int> alive_cells;
    std::vector<int> counts;
  };
  // That result, and what the basis functions build once per snapshot (BasisFunction::prepare_snapshot), for
  // a snapshot not yet decided on (issue 29: the simulator computes it on the prefetch core with the next
  // snapshot's conditions, while decide() runs on the current one). It reads only the constraints and the
  // model, both fixed, and writes only out and the basis functions' ahead state, so it may run beside
  // decide(), never beside another prepare_snapshot or adopt_snapshot. in names the snapshot (its
  // conditions, id, loaded filters and dome); its state is used for its size.
  void prepare_snapshot(const DecisionInput& in, SnapshotCache& out);
  // Hands a prepared result over (swapped with the one kept), between decisions: the decisions of its
  // snapshot start from it when their id, loaded filters and dome match it, as if the first of them had
  // computed it.
  void adopt_snapshot(SnapshotCache& prepared) {
    std::swap(snapshot_, prepared);
    for (const auto& bf : bfs_) bf->adopt_snapshot();
  }

 private:
  void prepare(const DecisionInput& in);
  // The per-cell features f4 and minutes since the last visit tonight, for these cells only.
  void cell_features(const DecisionInput& in, std::span<const int> cells);
  void compute_slews(const std::vector<int>& cells);
  bool deep_drilling(const DecisionInput& in, Decision& out);
  // An interruption's choice into out: its kind, cell and band, and the explanation of that pair (its
  // features and the policy's cost, for reference); the caller adds the pointing and the rest.
  void interrupt(const DecisionInput& in, DecisionKind kind, int cell, int band, Decision& out);
  bool twilight_near_sun(const DecisionInput& in, Decision& out);  // twilight_near_sun.cpp
  bool too(const DecisionInput& in, Decision& out);                // too.cpp
  void init_too();
  void init_twilight_near_sun();

 public:
  // The tiles of event k (cells whose centres are the pointings), for tests and reports.
  const std::vector<int>& too_tiles(int k) const { return too_tiles_[k]; }

 private:
  // The steps of decide(): feasibility by the constraints in order (exclusions and counts into ex); the
  // feasible pairs into pairs_; the pair-tracking process (true: pairs_ narrowed to one due pair); the reason
  // when nothing is feasible; Phi and cost of every feasible pair and the index of the argmin; the
  // explanation of the choice.
  void apply_constraints(const DecisionInput& in, Explanation& ex);
  // The snapshot constraints from every cell alive: exclusions, alive cells and counts (codes 1 to
  // snapshot_prefix_) into ctx, excluded and counts, with alive's scratch.
  void snapshot_constraints(DecisionContext& ctx, AliveCells& alive, std::vector<std::uint8_t>& excluded,
                            std::span<int> counts) const;
  void collect_feasible(Explanation& ex);
  bool track_pair(const DecisionInput& in);
  std::string why_none(const Explanation& ex) const;
  std::size_t evaluate_policy();
  void fused_pass(std::size_t begin, std::size_t end);
  std::size_t fused_pass_by_band();
  void explain(std::size_t best, Explanation& ex);
  Candidate candidate(int pair);
  void dither(int cell, Decision& d);
  // dither_mode spin: where the cell is observed tonight (its centre on the night's turned grid, or the
  // centre itself when that is beyond spin_reach_deg), computed the first time a night asks for it.
  const astro::Vec3& spin_pointing(int cell);

  SchedulerModel model_;
  std::uint64_t seed_;
  std::vector<std::unique_ptr<BasisFunction>> bfs_;
  std::vector<std::unique_ptr<Constraint>> constraints_;
  std::vector<std::string> bf_names_, constraint_names_;
  std::vector<float> theta_;
  std::vector<int> dd_cells_;          // the decision cell of each DD field's centre
  std::vector<DDFieldPlan> dd_plans_;  // each field's sequences, resolved (params.deep_drilling.resolved)
  std::vector<double>
      dd_ha_limit_rad_;              // the hour angle at which each field passes airmass_max (0: never up)
  std::vector<int> twilight_cells_;  // the footprint's cells the twilight near-Sun survey may visit
  std::vector<int> twilight_pick_;   // scratch: one decision's candidates
  std::vector<std::vector<int>> too_tiles_;  // per event, the cells of its pointings
  int snapshot_prefix_ = 0;                  // the leading constraints that are snapshot_only()
  int counted_ = 0;  // constraint codes up to this one counted in the explanation (apply_constraints)

  // The snapshot constraints' result, kept for the decisions of the same snapshot.
  SnapshotCache snapshot_;

  // Scratch reused across decisions.
  DecisionContext ctx_;
  std::vector<std::uint8_t> excluded_;
  std::vector<int> cells_, pairs_;
  AliveCells alive_;
  bool slews_done_ = false;
  bool evaluated_ = false;
  std::vector<float> alt_, az_, phi_, cost_;
  float phi_one_ = 0.0f;
  bool fused_ = false;               // every basis function is fused(): the cost is summed block by block
  bool keep_phi_ = false;            // keep every pair's Phi (last_phi()) even so
  std::uint64_t bands_skipped_ = 0;  // by fused_pass_by_band (a figure for the benchmarks)
  observatory::SlewMap slew_map_;
  // spin_pointing's cache: the night it is for, the night's rotation, and per cell its pointing and the
  // night it was computed in.
  std::int64_t spin_night_ = std::numeric_limits<std::int64_t>::min();
  astro::Mat3 spin_rotation_{};
  std::vector<astro::Vec3> spin_pointing_;
  std::vector<std::int64_t> spin_stamp_;
  // compute_slews' alt/az of those pointings, per cell for the conditions snapshot (its time and night) of
  // spin_altaz_snapshot_.
  double spin_altaz_mjd_ = std::numeric_limits<double>::quiet_NaN();
  std::int64_t spin_altaz_night_ = std::numeric_limits<std::int64_t>::min();
  std::uint32_t spin_altaz_snapshot_ = 0;
  std::vector<std::uint32_t> spin_altaz_stamp_;
  std::vector<float> spin_alt_, spin_az_;
};

}  // namespace fbsched::scheduler
