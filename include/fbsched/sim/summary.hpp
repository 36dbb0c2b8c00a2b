#pragma once
// The end-of-run summary of a survey database: visits, per band, open-shutter fraction, median airmass,
// nights lost to weather and downtime, and the WFD pair success rate.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fbsched/sim/records.hpp"
#include "fbsched/sim/survey_model.hpp"

namespace fbsched::sim {

struct Summary {
  sky::BandNames band_names;  // the telescope's
  std::int64_t visits = 0;
  std::array<std::int64_t, sky::kNumBands> band_visits{};
  int nights = 0, nights_observed = 0, nights_cloudy = 0, nights_down = 0;
  double exposure_s = 0.0, open_s = 0.0, slew_visit_s = 0.0;
  // The paper's open-shutter fraction (Table 5; REFERENCE.md section 10, as MAF computes it): exposure over
  // slew plus visit time, the same figure `metrics` and the report print.
  double open_shutter_fraction = 0.0;
  // Exposure over all the time the dome was open, idle waits included: a figure of its own.
  double exposure_per_open_dome = 0.0;
  // The areal survey rate (ZTF's figure, Bellm et al. 2019): visits x the field's active area over the slew
  // plus visit time, in deg2 per hour.
  double field_area_deg2 = 0.0, survey_rate_deg2_per_h = 0.0;
  double median_airmass = 0.0;
  double visits_per_observed_night = 0.0;
  double pair_w1_min = 0.0, pair_w2_min = 0.0;  // the scheduler's pair window (scheduler.w1_min, w2_min)
  std::int64_t wfd_first = 0, wfd_paired = 0;  // WFD cells' first covering visits of a night, and paired ones
  double deep_drilling_fraction = 0.0;
  // Survey (non-DD) visits per footprint region (in the footprint's order) and band, by the cell of the
  // pointing; the region's cells and target weights, to compare the balance with the targets.
  std::vector<std::string> region_names;
  std::vector<std::array<std::int64_t, sky::kNumBands>> region_band_visits;
  std::vector<std::array<double, sky::kNumBands>> region_weights;
  std::vector<int> region_cells;

  // Share (0..1) of region r's survey visits in band b, and its target from the weights.
  double band_share(int r, int b) const;
  double band_share_target(int r, int b) const;
  // Visits per cell of region r in band b relative to WFD's (the first region named WFD), and the target.
  double density_ratio(int r, int b) const;
  double density_ratio_target(int r, int b) const;
  int region(const std::string& name) const;  // index or -1
  // The share of WFD cells' first visits of a night that were paired inside [W1, W2].
  double wfd_pair_success() const;
  // 1 - (survey visits short of their region-band targets) / (survey visits), the targets being the footprint
  // weights times the regions' cells: 1 when every region and band has at least its share.
  double footprint_balance() const;
};

// The summary built visit by visit and night by night (visits in time order), so that a run need not keep
// or read back its records to summarise them; summarize() is the same over whole lists.
class SummaryBuilder {
 public:
  explicit SummaryBuilder(const sim::SurveyModel& model);
  void add_visit(const sim::VisitRow& v);
  void add_night(const sim::NightRow& n);
  Summary summary() const;  // of everything added so far

 private:
  void close_night();
  const sim::SurveyModel* model_;
  Summary s_;
  int wfd_;
  double w1_, w2_;
  std::vector<double> airmass_;
  std::int64_t dd_ = 0;
  std::vector<double> first_;  // per cell: its first covering visit tonight (-1: none)
  std::vector<std::uint8_t> paired_;
  std::vector<int> touched_, cells_;
  int night_ = -1;
};

Summary summarize(const std::vector<sim::VisitRow>& visits, const std::vector<sim::NightRow>& nights,
                  const sim::SurveyModel& model);
std::string format_summary(const Summary& s);

}  // namespace fbsched::sim
