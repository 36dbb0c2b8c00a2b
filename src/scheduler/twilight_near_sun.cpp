// The twilight near-Sun survey (issue 26): in the bright end of each twilight, short visits of the footprint
// near the ecliptic towards the Sun, each field repeated a few minutes apart so that moving near-Earth
// objects show. After rubin_scheduler's generate_twilight_near_sun (example/lsst_surveys.py): bands riz, one
// 15 s exposure, airmass up to 2, solar elongation up to 60 deg, on while the Sun is above -14.8 deg or the
// morning's -12 deg twilight is at most 25 min away, four visits a field about 5 min apart, the area
// |ecliptic latitude| < 40 deg and dec < 30 deg of the footprint (utils/footprints.py ecliptic_area). Like
// deep drilling it interrupts the policy (paper section 4.2), memorylessly: what it does next follows from
// tonight's visits in the feature state, so a resumed survey continues it exactly.
#include <cmath>

#include "fbsched/astro/angles.hpp"
#include "fbsched/scheduler/scheduler.hpp"

namespace fbsched::scheduler {

void Scheduler::init_twilight_near_sun() {
  const TwilightNearSunParams& tw = model_.params.twilight;
  if (!tw.enabled) return;
  const sky::SkyGrid& grid = *model_.grid;
  for (int c = 0; c < grid.size(); ++c)
    if (model_.footprint->region_of(c) != sky::Footprint::kNone &&
        std::abs(grid.ecl_lat_rad(c)) < astro::deg2rad(tw.ecl_lat_max_deg) &&
        grid.dec_rad(c) < astro::deg2rad(tw.dec_max_deg))
      twilight_cells_.push_back(c);
}

bool Scheduler::twilight_near_sun(const DecisionInput& in, Decision& out) {
  const TwilightNearSunParams& tw = model_.params.twilight;
  if (!tw.enabled || !in.dome_open || twilight_cells_.empty()) return false;
  const FeatureState& st = *in.state;
  if (st.night_index() % tw.night_every != 0) return false;
  const sky::Conditions& cond = *in.conditions;
  const double night_left_s = (in.night_end_mjd - in.mjd) * astro::kSecondsPerDay;
  const bool bright =
      cond.sun_moon.sun.alt_rad > astro::deg2rad(tw.sun_alt_min_deg) || night_left_s <= tw.morning_min * 60.0;
  if (!bright) return false;
  // The band in the beam if it is one of the survey's, else the first of them that is loaded.
  int band = -1;
  for (int b : tw.bands) {
    if (!observatory::has_band(in.telescope.loaded, b)) continue;
    if (band < 0 || b == in.telescope.band) band = b;
    if (b == in.telescope.band) break;
  }
  if (band < 0) return false;
  const bool moon_up = cond.sun_moon.moon.alt_rad > 0.0;
  const double moon_min = astro::deg2rad(tw.moon_avoidance_deg);
  const double elong_max = astro::deg2rad(tw.elongation_max_deg);
  const sky::SkyGrid& grid = *model_.grid;
  auto observable = [&](int c) {
    return cond.airmass[c] >= 1.0f && cond.airmass[c] <= tw.airmass_max &&
           (!moon_up || cond.moon_sep_rad[c] >= moon_min) &&
           astro::separation(grid.ra_rad(c), grid.dec_rad(c), cond.sun_moon.sun.ra_rad,
                             cond.sun_moon.sun.dec_rad) <= elong_max;
  };
  // First a field begun tonight whose next visit is due (the oldest first: the fields come round in the
  // order they were begun); else a new field, the nearest, if the night has time for all its visits.
  const double gap_d = tw.gap_min / 1440.0;
  twilight_pick_.clear();
  for (const FeatureState::TwilightField& f : st.twilight_tonight())
    if (f.visits < tw.repeats && in.mjd - f.last_mjd >= gap_d && observable(f.cell))
      twilight_pick_.push_back(f.cell);
  const bool repeat = !twilight_pick_.empty();
  const double visit_s = model_.observatory->visit_time_s(tw.exposure_s, 1);
  if (!repeat) {
    // A new field only if the bright window has time for all its visits: to the night's end in the morning;
    // in the evening until the Sun sinks below sun_alt_min_deg, at the rate dh/dt = omega cos(phi) sin(A)
    // (from sin h = sin phi sin d + cos phi cos d cos H; A from north through east).
    const double omega_rad_s = astro::kTwoPi / astro::kSiderealDay_s;
    const double dh_dt = omega_rad_s * std::cos(model_.latitude_rad) * std::sin(cond.sun_moon.sun.az_rad);
    const double window_s = dh_dt < 0.0 && night_left_s > tw.morning_min * 60.0
                                ? (cond.sun_moon.sun.alt_rad - astro::deg2rad(tw.sun_alt_min_deg)) / -dh_dt
                                : night_left_s;
    if (window_s < (tw.repeats - 1) * tw.gap_min * 60.0 + visit_s) return false;
    for (int c : twilight_cells_) {
      if (!observable(c)) continue;
      bool begun = false;
      for (const FeatureState::TwilightField& f : st.twilight_tonight()) begun = begun || f.cell == c;
      if (!begun) twilight_pick_.push_back(c);
    }
  }
  if (twilight_pick_.empty()) return false;
  compute_slews(twilight_pick_);
  const int n = grid.size();
  int best = -1;
  float best_slew = std::numeric_limits<float>::infinity();
  for (int c : twilight_pick_) {
    const float s = ctx_.slew_s(band * n + c);
    if (ctx_.slew_reason(band * n + c) != 0 || !(s < best_slew)) continue;
    best = c;
    best_slew = s;
    if (repeat) break;  // the oldest reachable one
  }
  if (best < 0) return false;
  interrupt(in, DecisionKind::twilight_near_sun, best, band, out);
  dither(best, out);
  out.exposure_s = tw.exposure_s;
  out.note = "twilight_near_sun";
  return true;
}

}  // namespace fbsched::scheduler
