// The footprint deficit basis functions (issue 12): the pull toward a (cell, band) pair grows with how far
// its visits lag behind its share of all survey visits so far, without bound, as the production Rubin
// scheduler's footprint basis function does (rubin_scheduler basis_functions.FootprintBasisFunction:
// desired = target share x visits so far, value = desired - visits). The paper's Phi3 = 1 - f5 / max f5 is
// bounded to [0, 1] and scaled by an outlier maximum (a deep drilling cell or one overlap), so after a few
// weeks it can no longer pay for a filter change and the survey collapses onto one or two filters. These keep
// the paper's intent (chase the coverage furthest behind its target) with a pull that keeps growing until the
// target is met, in two parts with their own weights:
//  - footprint: per pair, the visits of the cell in the band behind its target (where within a region);
//  - band_deficit: per region and band, the visits per cell behind the region-band's target density (which
//    band and region: the decision to change filter, which one cell's deficit can rarely pay for).
// Both are costs: negative (a reward) when behind the target.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "fbsched/scheduler/plugins.hpp"
#include "fbsched/sky/footprint.hpp"
#include "fbsched/sky/rolling.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::scheduler {
namespace {

// Survey visits counted per pair the way f2's running total counts them (every cell in the field of view)
// and summed over the footprint and per region and band, kept up to date from the feature state. Deep
// drilling cells are left out of the sums and of the shares: their scripted sequences are not survey visits
// and would otherwise raise every other pair's target.
class FootprintTally {
 public:
  explicit FootprintTally(const SchedulerModel& m)
      : cells_(m.grid->size()), regions_(m.footprint->num_regions()) {
    const std::size_t np = static_cast<std::size_t>(cells_) * sky::kNumBands;
    if (m.params.rolling.enabled) {
      rolling_ = std::make_unique<sky::RollingTargets>(*m.grid, *m.footprint, m.params.rolling);
      weight_.resize(np);
    }
    // With rolling, each strip of the rolling region is a region-band group of its own (after the regions),
    // so that the region-band deficit follows the strips' targets as the per-pair one does; and each strip
    // in its two halves, the cells of one season rates each (rubin's make_rolling_footprints gives each
    // slice two footprints: RA - sun RA in [270, 90] deg and the delayed [90, 270] one, a season apart).
    // One group for a whole strip would mix cells in a high season with cells in a uniform one, and its
    // deficit would be met by either.
    const int groups = regions_ + (rolling_ ? 2 * rolling_->nslice() : 0);
    share_.assign(np, 0.0f);
    region_of_pair_.assign(np, -1);
    region_share_.assign(static_cast<std::size_t>(groups) * sky::kNumBands, 0.0);
    region_visits_.assign(region_share_.size(), 0);
    region_cells_.assign(region_share_.size(), 0);
    double total_weight = 0.0;
    for (int b = 0; b < sky::kNumBands; ++b)
      for (int c = 0; c < cells_; ++c)
        if (m.footprint->dd_of(c) == sky::Footprint::kNone) total_weight += m.weight[b][c];
    if (!(total_weight > 0.0)) throw Error("footprint basis functions: the footprint has no target weight");
    for (int b = 0; b < sky::kNumBands; ++b)
      for (int c = 0; c < cells_; ++c) {
        const std::size_t p = static_cast<std::size_t>(b) * cells_ + c;
        if (rolling_) weight_[p] = m.footprint->dd_of(c) == sky::Footprint::kNone ? m.weight[b][c] : 0.0f;
        share_[p] = static_cast<float>(m.weight[b][c] / total_weight);
        const int r = m.footprint->region_of(c);
        if (m.weight[b][c] > 0.0f && r != sky::Footprint::kNone &&
            m.footprint->dd_of(c) == sky::Footprint::kNone) {
          const int strip = rolling_ ? rolling_->strip_of(c) : -1;
          const int group = strip >= 0 ? regions_ + 2 * strip + (rolling_->delayed(c) ? 1 : 0) : r;
          region_of_pair_[p] = static_cast<std::int16_t>(group * sky::kNumBands + b);
          region_share_[region_of_pair_[p]] += share_[p];
          ++region_cells_[region_of_pair_[p]];
        }
      }
  }

  // Brings the sums up to the state: one visit since the last call adds its counted cells; else a recount.
  // With rolling targets, the shares follow the night (its start).
  void update(const FeatureState& st) {
    if (rolling_ && st.night_index() != shares_night_) reshare(st);
    if (state_ == &st && st.coadd_version() == version_) return;
    if (state_ == &st && st.coadd_version() == version_ + 1) {
      const std::size_t base = static_cast<std::size_t>(st.last_visit_band()) * cells_;
      for (int c : st.last_visit_cells()) add(region_of_pair_[base + c], 1);
    } else {
      std::fill(region_visits_.begin(), region_visits_.end(), 0);
      total_ = 0;
      const std::vector<std::uint32_t>& v = st.visits();
      for (std::size_t p = 0; p < v.size(); ++p) add(region_of_pair_[p], v[p]);
    }
    state_ = &st;
    version_ = st.coadd_version();
  }

  float share(int pair) const { return share_[pair]; }
  std::int64_t total() const { return total_; }
  // The region-band of a pair (-1: not counted), its target share and its visits so far.
  int region_band(int pair) const { return region_of_pair_[pair]; }
  double region_share(int rb) const { return region_share_[rb]; }
  std::int64_t region_visits(int rb) const { return region_visits_[rb]; }
  int region_cells(int rb) const { return region_cells_[rb]; }
  int num_region_bands() const { return static_cast<int>(region_cells_.size()); }

 private:
  void add(int rb, std::int64_t n) {
    if (rb < 0) return;
    region_visits_[rb] += n;
    total_ += n;
  }

  // Rolling (footprint.rolling): share = w R(t) / sum of w R(t) over the footprint, R the cell's cumulative
  // target in uniform seasons at the night's start (rubin's desired fraction of the visits so far).
  void reshare(const FeatureState& st) {
    shares_night_ = st.night_index();
    const double mjd = st.night_start_mjd();
    std::vector<double> factor(cells_);
    for (int c = 0; c < cells_; ++c) factor[c] = rolling_->factor(c, mjd);
    double total = 0.0;
    for (std::size_t p = 0; p < weight_.size(); ++p) total += weight_[p] * factor[p % cells_];
    if (!(total > 0.0)) return;  // nothing due anywhere yet: keep the shares as they are
    std::fill(region_share_.begin(), region_share_.end(), 0.0);
    for (std::size_t p = 0; p < weight_.size(); ++p) {
      share_[p] = static_cast<float>(weight_[p] * factor[p % cells_] / total);
      if (region_of_pair_[p] >= 0) region_share_[region_of_pair_[p]] += share_[p];
    }
  }

  int cells_, regions_;
  std::unique_ptr<sky::RollingTargets> rolling_;
  std::vector<float> weight_;
  int shares_night_ = -1;
  std::vector<float> share_;
  std::vector<std::int16_t> region_of_pair_;
  std::vector<double> region_share_;
  std::vector<std::int64_t> region_visits_;
  std::vector<int> region_cells_;
  const FeatureState* state_ = nullptr;
  std::uint64_t version_ = 0;
  std::int64_t total_ = 0;
};

// footprint: (n(c, b) - share(c, b) N) / scale, with n the visits covering the cell in the band, N the same
// summed over the footprint, share the pair's weight as a fraction of all weights and the scale
// scheduler.footprint_scale_visits. With scheduler.footprint_measure = depth, n is the cell's co-added flux
// in the band times the band's visits per unit flux (FeatureState::visits_per_flux, as of the night's
// start): its visits counted at the band's mean depth, so that over a band the n still sum to about its
// visits (the band balance is unchanged) but a cell whose visits were
// shallower than the band's typical one counts fewer of them and is pulled harder. Counting visits leaves
// the co-added depth of the footprint's high-airmass edges behind (WFD variance i 0.021, z 0.023 over ten
// years against the paper's <= 0.02 of Table 6); counting depth is what that table measures.
class FootprintDeficit final : public BasisFunction {
 public:
  explicit FootprintDeficit(const SchedulerModel& m)
      : tally_(m),
        inv_scale_(static_cast<float>(1.0 / m.params.footprint_scale_visits)),
        by_depth_(m.params.footprint_by_depth) {}
  std::string name() const override { return "footprint"; }
  void evaluate(const DecisionContext& ctx, std::span<const int> pairs, float* out) override {
    begin_cost(ctx);
    for (std::size_t i = 0; i < pairs.size(); ++i) out[i] = value(ctx, pairs[i], ctx.band_of(pairs[i]));
  }
  bool fused() const override { return true; }
  void begin_cost(const DecisionContext& ctx) override {
    tally_.update(*ctx.state);
    total_ = static_cast<float>(tally_.total());
    for (int b = 0; b < sky::kNumBands; ++b) ratio_[b] = by_depth_ ? ctx.state->visits_per_flux(b) : 0.0f;
  }
  void add_cost(const DecisionContext& ctx, std::span<const int> pairs, const int*, const int* bands,
                float theta, float* cost, float*) override {
    for (std::size_t j = 0; j < pairs.size(); ++j) cost[j] += theta * value(ctx, pairs[j], bands[j]);
  }
  // Without a pass over the pairs: the band's lowest value over every cell, taken once a night (when the
  // shares and the visits per flux change), less what the visits since can have lowered it. A visit only
  // raises n, and the total N lowers each value by share x the rise of N, so the lowest value falls by at
  // most the band's highest share times that rise (less a float margin).
  bool phi_lower_bound(const DecisionContext& ctx, int band, float& phi_min) override {
    const FeatureState& st = *ctx.state;
    if (&st != bound_state_ || st.night_index() != bound_night_ || st.coadd_version() < bound_version_ ||
        ratio_ != bound_ratio_ || total_ < bound_total_)
      take_bounds(ctx);
    const float low = bound_low_[band] - bound_share_[band] * (total_ - bound_total_) * inv_scale_;
    phi_min = low - 1e-4f * (1.0f + std::fabs(low));
    return true;
  }

 private:
  // Phi of pair p (in band b), with begin_cost()'s total and visits per flux.
  float value(const DecisionContext& ctx, int p, int b) const {
    const float n =
        by_depth_ ? ctx.state->coadd()[p] * ratio_[b] : static_cast<float>(ctx.state->visits()[p]);
    return (n - tally_.share(p) * total_) * inv_scale_;
  }

  void take_bounds(const DecisionContext& ctx) {
    const int n = ctx.num_cells();
    for (int b = 0; b < sky::kNumBands; ++b) {
      float low = INFINITY, share = 0.0f;
      for (int p = b * n; p < (b + 1) * n; ++p) {
        const float v = value(ctx, p, b);
        low = v < low ? v : low;
        share = std::max(share, tally_.share(p));
      }
      bound_low_[b] = low;
      bound_share_[b] = share;
    }
    bound_state_ = ctx.state;
    bound_night_ = ctx.state->night_index();
    bound_version_ = ctx.state->coadd_version();
    bound_ratio_ = ratio_;
    bound_total_ = total_;
  }

  FootprintTally tally_;
  float inv_scale_;
  bool by_depth_;
  float total_ = 0.0f;
  std::array<float, sky::kNumBands> ratio_{};
  // phi_lower_bound's per-band lowest value and highest share, as of the state, night, visits per flux and
  // total they were taken at.
  std::array<float, sky::kNumBands> bound_low_{}, bound_share_{};
  const FeatureState* bound_state_ = nullptr;
  int bound_night_ = -1;
  std::uint64_t bound_version_ = 0;
  std::array<float, sky::kNumBands> bound_ratio_{};
  float bound_total_ = 0.0f;
};

// band_deficit: (n(R, b) - share(R, b) N) / (cells(R) scale) for the pair's region R and band b, n(R, b) its
// visits (summed over its cells as above), share(R, b) its weight times its cells as a fraction of all: the
// region-band's visits per cell behind its target density, the mean of footprint over the region, so that
// regions of any size weigh alike per unit area. The scale is scheduler.band_deficit_scale_visits (visits per
// cell); 0 outside the footprint.
class BandDeficit final : public BasisFunction {
 public:
  explicit BandDeficit(const SchedulerModel& m)
      : tally_(m), inv_scale_(1.0 / m.params.band_deficit_scale_visits) {}
  std::string name() const override { return "band_deficit"; }
  void evaluate(const DecisionContext& ctx, std::span<const int> pairs, float* out) override {
    begin_cost(ctx);
    for (std::size_t i = 0; i < pairs.size(); ++i) out[i] = value(pairs[i]);
  }
  bool fused() const override { return true; }
  void add_cost(const DecisionContext&, std::span<const int> pairs, const int*, const int*, float theta,
                float* cost, float*) override {
    for (std::size_t j = 0; j < pairs.size(); ++j) cost[j] += theta * value(pairs[j]);
  }
  // The lowest value of the band's region-bands, or 0 (outside the footprint): no pass over the pairs.
  bool phi_lower_bound(const DecisionContext&, int band, float& phi_min) override {
    float low = 0.0f;
    for (int rb = band; rb < static_cast<int>(value_.size()); rb += sky::kNumBands)
      low = value_[rb] < low ? value_[rb] : low;
    phi_min = low;
    return true;
  }
  void begin_cost(const DecisionContext& ctx) override {
    tally_.update(*ctx.state);
    const double total = static_cast<double>(tally_.total());
    // One value per region-band (a few dozen), the same expression as per pair, then a gather.
    const int groups = tally_.num_region_bands();
    value_.resize(groups);
    for (int rb = 0; rb < groups; ++rb)
      value_[rb] = tally_.region_cells(rb) == 0
                       ? 0.0f
                       : static_cast<float>((static_cast<double>(tally_.region_visits(rb)) -
                                             tally_.region_share(rb) * total) *
                                            inv_scale_ / tally_.region_cells(rb));
  }

 private:
  float value(int pair) const {
    const int rb = tally_.region_band(pair);
    return rb < 0 ? 0.0f : value_[rb];
  }

  FootprintTally tally_;
  double inv_scale_;
  std::vector<float> value_;
};

}  // namespace

void register_footprint_deficit() {
  register_basis_function("footprint",
                          [](const SchedulerModel& m) { return std::make_unique<FootprintDeficit>(m); });
  register_basis_function("band_deficit",
                          [](const SchedulerModel& m) { return std::make_unique<BandDeficit>(m); });
}

}  // namespace fbsched::scheduler
