#pragma once
// The end-of-run summary of a survey database: visits, per band, open-shutter fraction, median airmass,
// nights lost to weather and downtime, and the WFD pair success rate.
#include <array>
#include <cstdint>
#include <string>

#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/survey_model.hpp"

namespace fbsched::sim {

struct Summary {
  std::int64_t visits = 0;
  std::array<std::int64_t, sky::kNumBands> band_visits{};
  int nights = 0, nights_observed = 0, nights_cloudy = 0, nights_down = 0;
  double exposure_s = 0.0, open_s = 0.0;
  double open_shutter_fraction = 0.0;
  double median_airmass = 0.0;
  double visits_per_observed_night = 0.0;
  std::int64_t wfd_first = 0, wfd_paired = 0;  // WFD cells' first covering visits of a night, and paired ones
  double deep_drilling_fraction = 0.0;
};

Summary summarize(const io::OpsimDb& db, const io::SurveyModel& model);
std::string format_summary(const Summary& s);

}  // namespace fbsched::sim
