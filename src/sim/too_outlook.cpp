// A target of opportunity's outlook (issue 26): when its region can first be observed from the site, by the
// same rules the night loop follows (inside the night, no downtime, the dome open, a tile at or below the
// follow-up airmass limit), scanned from the alert at the conditions step until the event expires. A pure
// function of the site, the weather seed and the event, so a resumed survey computes the same outlook.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/frame.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/sim/simulator.hpp"

namespace fbsched::sim {

Simulator::TooOutlook Simulator::too_outlook(int k) {
  const scheduler::TooParams& too = scheduler_.params().too;
  const scheduler::TooEvent& e = too.events.at(k);
  const std::vector<int>& tiles = scheduler_.too_tiles(k);
  const double sin_min = 1.0 / too.airmass_max;  // airmass 1 / sin(alt), as the conditions compute it
  const double lat = astro::deg2rad(m_.site.latitude_deg);
  // The region's best altitude, at transit: 90 deg - |dec - latitude|.
  double best_sin = -1.0;
  for (int c : tiles) best_sin = std::max(best_sin, std::cos(m_.grid.dec_rad(c) - lat));
  TooOutlook o;
  if (best_sin < sin_min) {
    o.text = fmt::format("never observable: it never rises above airmass {:g} at this site (best {:.2f})",
                         too.airmass_max, best_sin > 0.0 ? 1.0 / best_sin : INFINITY);
    return o;
  }
  const double step = params_.conditions_step_min / 1440.0;
  const double expiry = e.mjd + e.expiry_days;
  const astro::Frame ref = astro::make_frame(m_.site, e.mjd, m_.almanac.dut1_s);
  bool dark = false, open = false;
  // Night by night: the part of each night between the alert and the expiry, at the conditions step.
  for (int night = std::max(0, night_of(e.mjd)); night <= night_of(expiry) + 1; ++night) {
    const astro::NightTimes nt = night_times(night);
    if (!(std::isfinite(nt.evening_night_mjd) && std::isfinite(nt.morning_night_mjd))) continue;
    double t = e.mjd;
    if (t < nt.evening_night_mjd) t += std::ceil((nt.evening_night_mjd - t) / step) * step;
    if (!(t < nt.morning_night_mjd && t < expiry)) continue;
    dark = true;
    if (weather_.downtime(night) != weather::DowntimeReason::kNone) continue;
    for (; t < nt.morning_night_mjd && t < expiry; t += step) {
      if (weather_.cloud_fraction(t) >= m_.weather.clouds.close_fraction || weather_.too_windy(t)) continue;
      open = true;
      const astro::Frame f = astro::advance_frame(ref, t);
      for (int c : tiles)
        if (std::sin(astro::altaz_from_icrs(f, m_.grid.ra_rad(c), m_.grid.dec_rad(c)).alt_rad) >= sin_min) {
          o.first_observable_mjd = t;
          o.text = t == e.mjd ? std::string("observable at alert")
                              : fmt::format("observable from {} UTC", astro::format_iso(t));
          return o;
        }
    }
  }
  o.text = !dark   ? "never observable: no night time before it expired"
           : !open ? "never observable: downtime or a closed dome whenever it was night before it expired"
                   : fmt::format(
                         "never observable: below airmass {:g} whenever the dome was open before it "
                         "expired",
                         too.airmass_max);
  return o;
}

TooEventRow Simulator::too_event_row(int k, std::string definition) {
  const scheduler::TooParams& too = scheduler_.params().too;
  const scheduler::TooEvent& e = too.events.at(k);
  TooEventRow r;
  r.id = e.id;
  r.mjd = e.mjd;
  r.ra_deg = e.ra_deg;
  r.dec_deg = e.dec_deg;
  // A disc's cap, or the map's credible region (its pixels at the map's nside).
  constexpr double kSkyDeg2 = 41252.96124941928;
  r.area_deg2 = e.map_nside > 0 ? static_cast<double>(e.map_pixels.size()) * kSkyDeg2 /
                                      (12.0 * static_cast<double>(e.map_nside) * e.map_nside)
                                : kSkyDeg2 / 2.0 * (1.0 - std::cos(astro::deg2rad(e.radius_deg)));
  r.expiry_days = e.expiry_days;
  const scheduler::TooSequence& seq = too.sequences.at(e.sequence);
  r.sequence = seq.name;
  r.kind = e.kind;
  r.source = e.source;
  r.tiles = static_cast<int>(scheduler_.too_tiles(k).size());
  r.visits_planned = seq.visits_per_tile() * r.tiles;
  const TooOutlook o = too_outlook(k);
  r.first_observable_mjd = o.first_observable_mjd;
  r.outlook = o.text;
  r.definition = std::move(definition);
  return r;
}

void Simulator::outlook_too_events(int night, std::vector<TooEventRow>& rows) {
  // The configuration's events alerted by this night, each once (the night's almanac, already computed,
  // serves the nights after it too). Events received while the survey runs have their rows from
  // SurveyRun::add_too_event, definition included.
  const scheduler::TooParams& too = scheduler_.params().too;
  too_outlooked_.resize(too.events.size(), 0);
  for (std::size_t k = 0; k < too.events.size(); ++k) {
    if (too_outlooked_[k] || too.events[k].source != "file" || night_of(too.events[k].mjd) > night) continue;
    too_outlooked_[k] = 1;
    rows.push_back(too_event_row(static_cast<int>(k), ""));
  }
}

}  // namespace fbsched::sim
