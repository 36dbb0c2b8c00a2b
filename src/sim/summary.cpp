#include "fbsched/sim/summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <vector>

#include "fbsched/astro/angles.hpp"

namespace fbsched::sim {

Summary summarize(const io::OpsimDb& db, const io::SurveyModel& model) {
  Summary s;
  const auto visits = db.visits();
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
  // WFD pairs, per decision cell as MAF counts them per pixel: the first visit of a night covering a WFD cell
  // (its centre inside the field of view) is paired when another covering visit follows [W1, W2] later.
  const int wfd = model.footprint.region_index("WFD");
  const double w1 = model.scheduler.w1_min / 1440.0, w2 = model.scheduler.w2_min / 1440.0;
  const double fov = astro::deg2rad(model.observatory.params().fov_radius_deg);
  std::vector<double> first(model.grid.size(), -1.0);
  std::vector<std::uint8_t> paired(model.grid.size(), 0);
  std::vector<int> touched, cells;
  int night = -1;
  auto close_night = [&] {
    for (int c : touched) {
      s.wfd_paired += paired[c];
      first[c] = -1.0;
      paired[c] = 0;
    }
    touched.clear();
  };
  for (const io::VisitRow& v : visits) {
    if (v.night != night) {
      close_night();
      night = v.night;
    }
    if (wfd < 0 || v.program == "DD") continue;
    cells.clear();
    model.grid.query_disc(astro::deg2rad(v.ra_deg), astro::deg2rad(v.dec_deg), fov, cells);
    for (int c : cells) {
      if (model.footprint.region_of(c) != wfd) continue;
      if (first[c] < 0.0) {
        first[c] = v.mjd;
        touched.push_back(c);
        ++s.wfd_first;
      } else if (!paired[c] && v.mjd - first[c] >= w1 && v.mjd - first[c] <= w2) {
        paired[c] = 1;
      }
    }
  }
  close_night();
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
  out += fmt::format("WFD pairs              {:.3f} of {} first visits of a cell paired inside the window\n",
                     s.wfd_first ? static_cast<double>(s.wfd_paired) / s.wfd_first : 0.0, s.wfd_first);
  out += fmt::format("deep drilling          {:.3f} of visits\n", s.deep_drilling_fraction);
  return out;
}

}  // namespace fbsched::sim
