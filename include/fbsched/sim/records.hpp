#pragma once
// The survey's records (DESIGN.md, storage at the edge): a visit with its OpSim columns (REFERENCE.md
// section 11), the explanation of its decision, and a completed night. Plain values that know nothing of
// where they are stored: the simulator, the service and the metrics make and read them, io stores them.
#include <cmath>
#include <cstdint>
#include <string>

namespace fbsched::sim {

struct VisitRow {
  std::int64_t id = 0;
  double ra_deg = 0, dec_deg = 0, mjd = 0, exposure_s = 0;
  char band = 'r';
  double rot_sky_deg = 0;
  int nexp = 2;
  double airmass = 0, fwhm500 = 0, fwhm_eff = 0, fwhm_geom = 0, sky_mag = 0;
  int night = 0;
  double slew_s = 0, visit_s = 0, slew_distance_deg = 0, m5 = 0, alt_deg = 0, az_deg = 0, pa_deg = 0,
         cloud = 0;
  double moon_alt = 0, sun_alt = 0, moon_az = 0, sun_az = 0, moon_ra = 0, moon_dec = 0, sun_ra = 0,
         sun_dec = 0;
  double moon_distance = 0, solar_elong = 0, moon_phase = 0, lst_deg = 0, cum_tel_az_deg = 0, rot_tel_deg = 0;
  std::string note, target_name, reason, program;
};

struct ExplanationRow {
  std::int64_t id = 0;
  std::string kind;
  int cell = -1;
  int dd_field = -1;
  double cost = 0;
  std::string phi, features, excluded, candidates;  // JSON arrays ("" for candidates when not kept)
};

struct NightRow {
  int night = 0;
  double start_mjd = 0, end_mjd = 0;
  std::string status;  // observed, cloudy, downtime
  // For status downtime: scheduled or unscheduled (the downtime model's reason; empty: not known, as in a
  // database written before the kinds were kept).
  std::string downtime;
  int visits = 0;
  double open_s = 0;  // night time with the dome open
};

// A target of opportunity as the survey database keeps it (table too_events; issue 26): its definition (the
// event's JSON, so that one received by the service survives a restart), what follow-up it owes, and its
// outlook from the site's sky and weather: when its region first became observable (NaN: never before it
// expired) and, if never, why.
struct TooEventRow {
  std::string id;
  double mjd = 0.0;  // the alert
  double ra_deg = 0.0, dec_deg = 0.0, area_deg2 = 0.0;
  double expiry_days = 3.0;
  std::string sequence, kind, source;  // source: file, service or python
  int tiles = 0;
  long visits_planned = 0;  // the whole sequence: every tile, step and band
  double first_observable_mjd = NAN;
  std::string outlook;     // "observable at alert", "observable from ...", or why not
  std::string definition;  // the event as JSON
};

}  // namespace fbsched::sim
