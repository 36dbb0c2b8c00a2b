#pragma once
// The visits of any OpSim-format database (ours or rubin_scheduler's), column by column, for the metrics
// (read by io::read_visit_table: the metrics know nothing of SQLite).
#include <cstdint>
#include <string>
#include <vector>

namespace fbsched::metrics {

struct VisitTable {
  std::vector<double> ra_deg, dec_deg, mjd, exposure_s, airmass, m5, fwhm_eff, alt_deg, az_deg, slew_s,
      visit_s;
  std::vector<double> rot_sky_deg;  // rotSkyPos (0 where the database has none)
  std::vector<std::int8_t> band;    // 0..5 (u..y)
  std::vector<int> night;
  // observation_reason is the twilight near-Sun survey's (rubin's and fbsched's "twilight_near_sun"), and the
  // solar elongation (deg; NaN where the database has none).
  std::vector<std::uint8_t> twilight;
  std::vector<double> solar_elong_deg;
  // Targets of opportunity (issue 26): observation_reason begins with "too" (rubin's and fbsched's
  // follow-ups); the index into too_events of the event a visit follows up (by target_name; -1: none or not
  // in the table); and the survey's events as its table too_events keeps them (empty for rubin's databases).
  std::vector<std::uint8_t> too;
  // observation_reason is deep drilling (fbsched's "deep_drilling", rubin's "DD..." / "ddf...").
  std::vector<std::uint8_t> dd;
  std::vector<int> too_event;
  struct TooEvent {
    std::string id, kind, sequence;
    double mjd = 0.0, expiry_days = 0.0;
    double first_observable_mjd = 0.0;  // NaN: never observable before it expired
    int tiles = 0;
    long visits_planned = 0;
  };
  std::vector<TooEvent> too_events;
  // Rows left out under ReadOptions::skip_bad_rows, and the message of the first.
  std::size_t skipped_rows = 0;
  std::string first_skipped;
  std::size_t size() const { return mjd.size(); }
  // f(column) for every per-visit column (a vector of one value per visit), so that reserving or reordering
  // the visits touches them all.
  template <typename F>
  void for_each_column(F&& f) {
    for (auto* v : {&ra_deg, &dec_deg, &mjd, &exposure_s, &airmass, &m5, &fwhm_eff, &alt_deg, &az_deg,
                    &slew_s, &visit_s, &rot_sky_deg, &solar_elong_deg})
      f(*v);
    f(band);
    f(night);
    f(twilight);
    f(too);
    f(dd);
    f(too_event);
  }
  // Appends other's visits after these (column by column; other's events and counts are left alone).
  void append_columns(const VisitTable& other) {
    auto add = [](auto& to, const auto& from) { to.insert(to.end(), from.begin(), from.end()); };
    add(ra_deg, other.ra_deg);
    add(dec_deg, other.dec_deg);
    add(mjd, other.mjd);
    add(exposure_s, other.exposure_s);
    add(airmass, other.airmass);
    add(m5, other.m5);
    add(fwhm_eff, other.fwhm_eff);
    add(alt_deg, other.alt_deg);
    add(az_deg, other.az_deg);
    add(slew_s, other.slew_s);
    add(visit_s, other.visit_s);
    add(rot_sky_deg, other.rot_sky_deg);
    add(solar_elong_deg, other.solar_elong_deg);
    add(band, other.band);
    add(night, other.night);
    add(twilight, other.twilight);
    add(too, other.too);
    add(dd, other.dd);
    add(too_event, other.too_event);
  }
};

}  // namespace fbsched::metrics
