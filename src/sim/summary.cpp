#include "fbsched/sim/summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <vector>

namespace fbsched::sim {

Summary summarize(const io::OpsimDb& db, const io::SurveyModel& model) {
  Summary s;
  const auto visits = db.visits();
  const auto expl = db.explanations();
  std::vector<double> airmass;
  airmass.reserve(visits.size());
  std::int64_t dd = 0;
  for (const io::VisitRow& v : visits) {
    ++s.visits;
    s.band_visits[sky::band_index(sky::band_from_name({v.band}))]++;
    s.exposure_s += v.exposure_s;
    airmass.push_back(v.airmass);
    dd += v.program == "DD";
  }
  for (const io::NightRow& n : db.nights()) {
    ++s.nights;
    s.open_s += n.open_s;
    if (n.status == "downtime")
      ++s.nights_down;
    else if (n.status == "cloudy")
      ++s.nights_cloudy;
    else if (n.visits > 0)
      ++s.nights_observed;
  }
  s.open_shutter_fraction = s.open_s > 0 ? s.exposure_s / s.open_s : 0.0;
  if (!airmass.empty()) {
    std::nth_element(airmass.begin(), airmass.begin() + airmass.size() / 2, airmass.end());
    s.median_airmass = airmass[airmass.size() / 2];
  }
  s.visits_per_observed_night = s.nights_observed ? static_cast<double>(s.visits) / s.nights_observed : 0.0;
  s.deep_drilling_fraction = s.visits ? static_cast<double>(dd) / s.visits : 0.0;
  // WFD pairs: a cell's first visit of a night is paired when the same cell is visited again [W1, W2] later.
  const int wfd = model.footprint.region_index("WFD");
  const double w1 = model.scheduler.w1_min / 1440.0, w2 = model.scheduler.w2_min / 1440.0;
  std::map<std::pair<int, int>, std::vector<double>> times;
  for (std::size_t i = 0; i < visits.size() && i < expl.size(); ++i)
    if (wfd >= 0 && expl[i].cell >= 0 && visits[i].program != "DD" &&
        model.footprint.region_of(expl[i].cell) == wfd)
      times[{visits[i].night, expl[i].cell}].push_back(visits[i].mjd);
  for (const auto& [key, t] : times) {
    ++s.wfd_first;
    for (std::size_t k = 1; k < t.size(); ++k)
      if (t[k] - t[0] >= w1 && t[k] - t[0] <= w2) {
        ++s.wfd_paired;
        break;
      }
  }
  return s;
}

std::string format_summary(const Summary& s) {
  std::string out;
  out += fmt::format("visits                 {}\n", s.visits);
  out += "visits per band       ";
  for (int b = 0; b < sky::kNumBands; ++b) out += fmt::format(" {} {}", sky::kBandNames[b], s.band_visits[b]);
  out += "\n";
  out += fmt::format("open-shutter fraction  {:.3f}\n", s.open_shutter_fraction);
  out += fmt::format("median airmass         {:.3f}\n", s.median_airmass);
  out += fmt::format("nights                 {} ({} observed, {} lost to weather, {} to downtime)\n",
                     s.nights, s.nights_observed, s.nights_cloudy, s.nights_down);
  out += fmt::format("visits per night       {:.1f} (observed nights)\n", s.visits_per_observed_night);
  out += fmt::format("WFD pairs              {:.3f} of {} first visits paired inside the window\n",
                     s.wfd_first ? static_cast<double>(s.wfd_paired) / s.wfd_first : 0.0, s.wfd_first);
  out += fmt::format("deep drilling          {:.3f} of visits\n", s.deep_drilling_fraction);
  return out;
}

}  // namespace fbsched::sim
